#include "app/coregistration.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "app/fit_storing.h"
#include "app/member_bodies.h"
#include "app/model_actions.h"
#include "app/model_building.h"
#include "common/blas_threads.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/parallel.h"
#include "common/progress.h"
#include "common/stopwatch.h"
#include "common/table.h"
#include "mesh/geometry.h"
#include "mesh/mesh_file.h"
#include "model/evaluation.h"
#include "store/catalogue.h"
#include "store/models.h"
#include "store/registration_rounds.h"
#include "store/scan_paths.h"

namespace bodyspace::app {
namespace {

// A subject whose newest fit is of a stored scan: what a round refits.
struct ScannedSubject {
  std::int64_t subject_id = 0, fit_id = 0, template_id = 0, scan_id = 0;
  std::string external_id, source_path, source_hash, markers_json;
  std::int64_t source_bytes = 0;
  char sex = 'F';
};

std::vector<ScannedSubject> scanned_subjects(const store::Connection& db) {
  store::Statement st = db.prepare(
      "SELECT s.id, s.external_id, s.sex, f.id, f.template_id, sc.id, sc.source_path, sc.source_hash, sc.source_bytes, sc.markers "
      "FROM subjects s JOIN fits f ON f.id = (SELECT max(id) FROM fits WHERE subject_id = s.id) JOIN scans sc ON sc.id = f.scan_id "
      "ORDER BY s.id");
  std::vector<ScannedSubject> out;
  while (st.step("reading the scanned subjects")) {
    ScannedSubject s;
    s.subject_id = st.int64(0);
    s.external_id = st.text(1);
    s.sex = st.text(2).empty() ? 'F' : st.text(2)[0];
    s.fit_id = st.int64(3);
    s.template_id = st.int64(4);
    s.scan_id = st.int64(5);
    s.source_path = st.text(6);
    s.source_hash = st.text(7);
    s.source_bytes = st.int64(8);
    s.markers_json = st.text(9);
    out.push_back(std::move(s));
  }
  return out;
}

std::string sex_people(char sex) { return sex == 'F' ? "women" : "men"; }

std::string round_model_name(int round, char sex) { return "register-r" + std::to_string(round) + "-" + std::string(1, sex); }
constexpr const char* kRoundSelection = "coregistration round ";

// A round closed by abandon_round: its movement says nothing of convergence.
bool abandoned(const store::RoundRecord& r) {
  if (!r.report) return false;
  const nlohmann::json j = nlohmann::json::parse(*r.report, nullptr, false);
  return j.is_object() && j.value("abandoned", false);
}

// Every scan the round will read, before anything is stored: a round must not stop half-way on
// a file that moved, and a scan that changed is another person's (or another session's) data.
void require_scans_unchanged(const std::vector<ScannedSubject>& subjects) {
  std::vector<std::string> problems;
  for (const ScannedSubject& s : subjects)
    if (const std::string why = store::scan_file_change(s.source_path, s.source_bytes, s.source_hash); !why.empty())
      problems.push_back("subject '" + s.external_id + "': " + why);
  if (problems.empty()) return;
  throw_input(std::to_string(problems.size()) + " of the " + std::to_string(subjects.size()) + " scans to refit " +
              (problems.size() == 1 ? "is" : "are") +
              " missing or changed since their fit (nothing stored; the database keeps each scan's path, size and checksum from its "
              "import: restore them there, or, if they moved, bodyspace db relocate-scans DB FROM TO):" + store::listed_problems(problems));
}

// Each sex's subjects, after the checks a round's models need.
std::map<char, std::vector<const ScannedSubject*>> by_sex(const std::vector<ScannedSubject>& subjects, int components) {
  if (subjects.empty()) throw_usage("no subject's newest fit is of a stored scan: nothing to coregister (import scans first)");
  std::map<char, std::vector<const ScannedSubject*>> out;
  for (const ScannedSubject& s : subjects) {
    if (s.template_id != subjects.front().template_id)
      throw_usage("the scanned subjects' fits are of several templates (subject '" + s.external_id + "' and '" +
                  subjects.front().external_id + "'): coregistration keeps one template's fits consistent");
    out[s.sex].push_back(&s);
  }
  // The leave-one-out generalisation of k components needs k + 2 fits.
  for (const auto& [sex, people] : out)
    if (static_cast<int>(people.size()) < components + 2)
      throw_usage("a round's model of " + std::to_string(components) + " components needs at least " + std::to_string(components + 2) +
                  " fits of each sex; the " + sex_people(sex) + " have " + std::to_string(people.size()) +
                  (people.size() >= 3 ? " (--components " + std::to_string(people.size() - 2) + " at most)" : std::string()));
  return out;
}

// One sex's model of the round, built from the newest fits and stored, with its compactness and
// generalisation on those fits.
RoundModel build_round_model(store::Connection& db, int round, char sex, const std::vector<const ScannedSubject*>& people,
                             int components) {
  RoundModel out;
  out.name = round_model_name(round, sex);
  if (store::model_exists(db, out.name)) {
    const store::StoredModel existing = store::load_model(db, out.name);
    if (existing.selection.rfind(kRoundSelection, 0) != 0)
      throw_usage("a model named '" + out.name + "' exists and is not coregistration's: rename or drop it to run round " +
                  std::to_string(round));
  }
  ModelSpec spec;
  spec.name = out.name;
  spec.selection = kRoundSelection + std::to_string(round) + ": the newest fits of the " + std::to_string(people.size()) +
                   " scanned " + sex_people(sex);
  spec.components = components;
  spec.if_exists = ModelSpec::IfExists::replace;  // a round killed before its record was stored
  ModelMembers members;
  members.template_id = people.front()->template_id;
  for (const ScannedSubject* p : people) members.fit_ids.push_back(p->fit_id);
  members.features.resize(static_cast<Eigen::Index>(people.size()), 0);
  const BuiltModel built = build_model(db, spec, members);
  out.members = static_cast<int>(people.size());
  out.variance_explained = built.variance_explained;
  const store::StoredModel stored = store::load_model(db, out.name);
  const double vertices = static_cast<double>(stored.model.mean.size()) / 3;
  out.spread_mm = 1000 * std::sqrt(std::max(0.0, stored.model.total_variance) / vertices);
  MemberBodies bodies(db, members.template_id, members.fit_ids, true);
  bodies.prepare_poses(db);
  model::EvaluationOptions eo;
  eo.max_components = components;
  eo.samples = 20;  // specificity is not reported
  out.generalisation_mm = model::evaluate_model(bodies, eo).generalisation_mm.back();
  return out;
}

nlohmann::json model_json(const RoundModel& m) {
  return {{"name", m.name},
          {"members", m.members},
          {"variance_explained", m.variance_explained},
          {"spread_mm", m.spread_mm},
          {"generalisation_mm", m.generalisation_mm}};
}

RoundModel model_from_json(const nlohmann::json& j) {
  RoundModel m;
  m.name = j.value("name", "");
  m.members = j.value("members", 0);
  m.variance_explained = j.value("variance_explained", 0.0);
  m.spread_mm = j.value("spread_mm", 0.0);
  m.generalisation_mm = j.value("generalisation_mm", 0.0);
  return m;
}

// Starts round `round`: its models, then its record (what a rerun resumes from).
store::RoundRecord begin_round(store::Connection& db, int round, const std::vector<ScannedSubject>& subjects,
                               const CoregistrationOptions& o) {
  const auto people = by_sex(subjects, o.components);
  require_scans_unchanged(subjects);
  store::RoundRecord r;
  r.round = round;
  r.components = o.components;
  r.subjects = static_cast<std::int64_t>(subjects.size());
  nlohmann::json stats = nlohmann::json::object();
  for (const auto& [sex, list] : people) {
    const RoundModel m = build_round_model(db, round, sex, list, o.components);
    r.models[sex] = m.name;
    stats[std::string(1, sex)] = model_json(m);
  }
  std::int64_t last_subject = 0;
  for (const ScannedSubject& s : subjects) last_subject = std::max(last_subject, s.subject_id);
  // The subjects imported later are the next round's (its models know them; this one's do not).
  r.options = nlohmann::json{{"marker_sigma_m", o.marker_sigma_m}, {"until_mm", o.until_mm}, {"last_subject_id", last_subject},
                             {"models", stats}}.dump();
  store::Transaction tx(db);
  if (db.scalar("SELECT count(*) FROM registration_rounds WHERE round = " + std::to_string(round)))
    throw_usage("round " + std::to_string(round) + " was begun by another db register running at the same time: let it finish, or "
                "rerun this one after it to help finish the round");
  store::insert_round(db, r);
  tx.commit();
  return r;
}

// The markers stored with the scan at import. \throw Error(input) for any that is not a named
// point (the failure names the subject).
std::vector<scan::Marker> markers_of(const std::string& json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  if (j.is_discarded()) throw_input("the stored markers are not JSON that this program reads (a number out of range?): " + json.substr(0, 200));
  if (!j.is_array()) throw_input("the stored markers are not a JSON array");
  std::vector<scan::Marker> out;
  for (const auto& m : j) {
    if (!m.is_object() || !m.contains("name") || !m["name"].is_string() || !m.value("x", nlohmann::json()).is_number() ||
        !m.value("y", nlohmann::json()).is_number() || !m.value("z", nlohmann::json()).is_number())
      throw_input("a stored marker without a name and x, y, z: " + m.dump());
    out.push_back({m["name"].get<std::string>(), Eigen::Vector3d(m["x"].get<double>(), m["y"].get<double>(), m["z"].get<double>())});
  }
  return out;
}

// What a worker makes of one subject: the refit, ready to store.
struct Refit {
  std::string error;
  PreparedFit stored;
  nlohmann::json metrics;
};

Refit refit(const ScannedSubject& s, const store::TemplateRecord& tmpl, const store::StoredModel& model, const FitStoring& storing,
            const CoregistrationOptions& o) {
  Refit out;
  try {
    const std::string bytes = read_file(s.source_path);
    if (const std::string why = store::scan_bytes_change(bytes, s.source_bytes, s.source_hash); !why.empty())
      throw_input(s.source_path + ": " + why);
    const mesh::Mesh scan = mesh::read_mesh(s.source_path);
    const std::vector<scan::Marker> markers = markers_of(s.markers_json);
    ModelFit r;
    try {
      r = fit_scan_with_model(tmpl, model, scan, markers, o.marker_sigma_m, {}, true);
    } catch (const Error& e) {
      throw Error(e.kind(), s.source_path + ": " + e.what());
    }
    out.stored = storing.prepare(r.positions);
    out.metrics = {{"model", model.name},
                   {"yaw_deg", r.match.yaw_deg},
                   {"pose_max_deg", r.match.pose_max_deg()},
                   {"search_scan_distance_m", r.match.scan_distance_m}};
    if (!markers.empty()) out.metrics["marker_rms_m"] = r.marker_rms_m;
  } catch (const Error& e) {
    out.error = e.what();
  } catch (const std::exception& e) {
    out.error = std::string("unexpected failure: ") + e.what();
  }
  return out;
}

// Area distortion is judged on all but the worst 1 % of the triangles, where piling vertices up
// shows; the worst triangle is kept beside it, but it is a crumpled toe, finger or nipple (a few
// triangles nearly collapsed, in template fits too: factors of 100 to 1e10).
constexpr double kDistortionQuantile = 0.99;

// Stores one refit with its round's record, in one transaction, measured against the fit before.
// \return false when the subject was refitted in this round by another run at the same time
// (nothing is stored). \throw Error(input) when the subject or its fit was deleted meanwhile.
bool commit_refit(store::Connection& db, store::CodecCache& codecs, const FitStoring& storing, const Eigen::VectorXd& template_areas,
                  const store::TemplateRecord& tmpl, int round, const ScannedSubject& s, Refit& r) {
  if (!db.scalar("SELECT count(*) FROM fits WHERE id = " + std::to_string(s.fit_id)))
    throw_input("its fit " + std::to_string(s.fit_id) + " was deleted while the round ran (the subject too?): nothing stored");
  const mesh::Points previous = store::load_fit_positions(db, codecs, s.fit_id);
  store::RoundFit rf;
  rf.subject_id = s.subject_id;
  rf.previous_fit_id = s.fit_id;
  // Both as stored (decoded), so that a round's "before" is the round before's "after": the
  // codec's 0.1 mm grid alone changes a crumpled toe's triangles by orders of magnitude.
  const mesh::Points& now = r.stored.stored;
  rf.movement_m = (now - previous).rowwise().norm().mean();
  rf.area_distortion = mesh::area_distortion(template_areas, now, tmpl.triangles, kDistortionQuantile);
  rf.previous_area_distortion = mesh::area_distortion(template_areas, previous, tmpl.triangles, kDistortionQuantile);
  rf.worst_area_distortion = mesh::area_distortion(template_areas, now, tmpl.triangles, 1);
  rf.previous_worst_area_distortion = mesh::area_distortion(template_areas, previous, tmpl.triangles, 1);
  store::FitRecord f;
  f.subject_id = s.subject_id;
  f.template_id = tmpl.id;
  f.scan_id = s.scan_id;
  f.method = "fit:coregistration";
  r.metrics["round"] = round;
  r.metrics["previous_fit"] = s.fit_id;
  r.metrics["movement_m"] = rf.movement_m;
  f.metrics_json = r.metrics.dump();
  store::Transaction tx(db);
  // Checked inside the transaction: two runs on one round must not store a subject twice.
  if (db.scalar("SELECT count(*) FROM registration_round_fits WHERE round = " + std::to_string(round) +
                " AND subject_id = " + std::to_string(s.subject_id)))
    return false;
  if (!db.scalar("SELECT count(*) FROM subjects WHERE id = " + std::to_string(s.subject_id)))
    throw_input("the subject was deleted while the round ran: nothing stored");
  rf.fit_id = storing.store(db, f, r.stored);
  store::insert_round_fit(db, round, rf);
  tx.commit();
  return true;
}

// The report of a round from its record and the fits it has made (this run's and earlier ones').
RoundReport round_report(const store::Connection& db, const store::RoundRecord& r) {
  RoundReport out;
  out.round = r.round;
  out.components = r.components;
  out.subjects = static_cast<int>(r.subjects);
  const nlohmann::json options = nlohmann::json::parse(r.options, nullptr, false);
  if (options.is_object() && options.contains("models"))
    for (const auto& [sex, m] : options["models"].items())
      if (sex.size() == 1) out.models[sex[0]] = model_from_json(m);
  std::map<std::int64_t, std::string> names;
  store::Statement st = db.prepare("SELECT subject_id, (SELECT external_id FROM subjects WHERE id = subject_id) FROM registration_round_fits WHERE round = ?");
  st.bind(1, static_cast<std::int64_t>(r.round));
  while (st.step("reading the round's subjects")) names[st.int64(0)] = st.text(1);
  const std::vector<store::RoundFit> fits = store::round_fits(db, r.round);
  double sum = 0;
  for (const store::RoundFit& f : fits) {
    sum += f.movement_m;
    if (1000 * f.movement_m >= out.movement_max_mm) out.movement_max_mm = 1000 * f.movement_m, out.movement_max_subject = names[f.subject_id];
    if (f.area_distortion >= out.area_distortion) out.area_distortion = f.area_distortion, out.area_distortion_subject = names[f.subject_id];
    out.area_distortion_before = std::max(out.area_distortion_before, f.previous_area_distortion);
    out.worst_triangle = std::max(out.worst_triangle, f.worst_area_distortion);
    out.worst_triangle_before = std::max(out.worst_triangle_before, f.previous_worst_area_distortion);
  }
  out.movement_mean_mm = fits.empty() ? 0 : 1000 * sum / static_cast<double>(fits.size());
  out.refitted = static_cast<int>(fits.size());
  out.abandoned = abandoned(r);
  out.finished = r.report.has_value() && !out.abandoned;
  return out;
}

// The round's models, as it stored them: a model of that name that is not the round's (dropped
// and built again by a user) would refit the rest of the round with other bodies than it began
// with.
std::map<char, store::StoredModel> round_models(const store::Connection& db, const store::RoundRecord& r) {
  const nlohmann::json options = nlohmann::json::parse(r.options, nullptr, false);
  std::map<char, store::StoredModel> out;
  for (const auto& [sex, name] : r.models) {
    const std::string way_out = ": round " + std::to_string(r.round) + " cannot be finished without it (db register --abandon closes the round "
                                "with the refits it has, so that the next round can begin)";
    if (!store::model_exists(db, name)) throw_usage("round " + std::to_string(r.round) + "'s model '" + name + "' is gone" + way_out);
    store::StoredModel m = store::load_model(db, name);
    const int members = options.is_object() ? options["models"][std::string(1, sex)].value("members", -1) : -1;
    if (m.selection.rfind(kRoundSelection + std::to_string(r.round) + ":", 0) != 0 || static_cast<int>(m.members.size()) != members)
      throw_usage("the model named '" + name + "' is not the one round " + std::to_string(r.round) + " built (" + m.selection + ", " +
                  std::to_string(m.members.size()) + " members)" + way_out);
    out.emplace(sex, std::move(m));
  }
  return out;
}

// Refits the round's subjects that it has not refitted yet; then, if none is left, its report.
// `scans_checked`: begin_round has just checked every scan (a resumed round checks its own).
RoundReport run_round(store::Connection& db, const store::RoundRecord& r, const CoregistrationOptions& o, bool scans_checked) {
  const SteadyTime t0 = now();
  std::vector<ScannedSubject> todo;
  {
    const std::int64_t last_subject = nlohmann::json::parse(r.options).value("last_subject_id", std::int64_t{0});
    std::set<std::int64_t> done;
    for (const store::RoundFit& f : store::round_fits(db, r.round)) done.insert(f.subject_id);
    for (ScannedSubject& s : scanned_subjects(db))
      if (s.subject_id <= last_subject && !done.count(s.subject_id)) todo.push_back(std::move(s));
  }
  if (!scans_checked) require_scans_unchanged(todo);
  const std::map<char, store::StoredModel> models = round_models(db, r);
  for (const ScannedSubject& s : todo)
    if (!models.count(s.sex))
      throw Error(ErrorKind::database, "round " + std::to_string(r.round) + " has no model of the " + sex_people(s.sex) + ", yet subject '" + s.external_id +
                     "' was scanned when it began");
  const store::TemplateRecord tmpl = todo.empty() ? store::TemplateRecord{} : store::load_template(db, todo.front().template_id);
  const Eigen::VectorXd template_areas = todo.empty() ? Eigen::VectorXd() : mesh::triangle_areas(tmpl.rest_positions, tmpl.triangles);
  std::optional<FitStoring> storing;
  if (!todo.empty()) storing.emplace(tmpl, o.codec);
  store::CodecCache codecs(db);
  const int jobs = std::max(1, o.jobs);
  if (jobs > 1) limit_blas_threads(1);  // parallel over scans, not inside each factorisation
  const std::size_t window = 2 * static_cast<std::size_t>(jobs);
  std::vector<Refit> made(window);
  std::vector<RefitFailure> failures;
  int refitted = 0;
  Progress progress("round " + std::to_string(r.round), static_cast<long>(todo.size()), o.progress);
  auto produce = [&](std::int64_t k, int) {
    const ScannedSubject& s = todo[static_cast<std::size_t>(k)];
    made[static_cast<std::size_t>(k) % window] = refit(s, tmpl, models.at(s.sex), *storing, o);
  };
  auto consume = [&](std::int64_t k) {
    const ScannedSubject& s = todo[static_cast<std::size_t>(k)];
    Refit made_k = std::move(made[static_cast<std::size_t>(k) % window]);
    progress.tick();
    if (!made_k.error.empty()) return failures.push_back({s.external_id, made_k.error});
    try {
      refitted += commit_refit(db, codecs, *storing, template_areas, tmpl, r.round, s, made_k) ? 1 : 0;
    } catch (const Error& e) {
      // A database that cannot be written (a lock held too long, a full disk) would fail every
      // later refit too: the run stops, keeping what it committed, and says how to go on.
      if (store::fatal_database_error(e) || (e.kind() != ErrorKind::input && e.kind() != ErrorKind::database)) throw;
      failures.push_back({s.external_id, e.what()});
    }
  };
  try {
    parallel_in_order(static_cast<std::int64_t>(todo.size()), jobs, static_cast<std::int64_t>(window), produce, consume);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::database) throw;
    throw Error(e.kind(), std::string(e.what()) + " (round " + std::to_string(r.round) + " stopped after " + std::to_string(refitted) +
                              " refits in this run, which are kept; rerun db register to finish it)");
  }
  progress.finish();
  RoundReport out = round_report(db, r);
  out.refitted_now = refitted;
  out.finished = failures.empty();
  out.failures = std::move(failures);
  out.seconds = seconds_since(t0);
  if (out.finished) {
    store::Transaction tx(db);
    store::finish_round(db, r.round, out.json());
    tx.commit();
  }
  return out;
}

void validate(const CoregistrationOptions& o) {
  if (o.rounds < 1) throw_usage("--rounds is at least 1, not " + std::to_string(o.rounds));
  if (o.components < 1) throw_usage("--components is at least 1, not " + std::to_string(o.components));
  if (!(o.until_mm >= 0)) throw_usage("--until-mm is a distance of 0 or more");
  if (o.jobs < 1) throw_usage("--jobs is at least 1, not " + std::to_string(o.jobs));
  if (!(o.marker_sigma_m > 0)) throw_usage("the markers' sigma is a distance above 0");
}
}  // namespace

std::string RoundReport::json() const {
  nlohmann::ordered_json j = {{"round", round},       {"components", components}, {"subjects", subjects},
                              {"refitted", refitted}, {"finished", finished},     {"abandoned", abandoned}};
  nlohmann::json ms = nlohmann::json::object();
  for (const auto& [sex, m] : models) ms[std::string(1, sex)] = model_json(m);
  j["models"] = ms;
  j["movement_mm"] = {{"mean", movement_mean_mm}, {"max", movement_max_mm}, {"max_subject", movement_max_subject}};
  // A collapsed triangle's infinite factor is null in JSON.
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  j["area_distortion"] = {{"p99", area_distortion},
                          {"p99_subject", area_distortion_subject},
                          {"p99_before", area_distortion_before},
                          {"worst_triangle", finite(worst_triangle)},
                          {"worst_triangle_before", finite(worst_triangle_before)}};
  return j.dump();
}

CoregistrationSummary coregister(store::Connection& db, const CoregistrationOptions& o) {
  validate(o);
  CoregistrationSummary out;
  // Whether `r` (a finished round) moved the fits too little to go on; says so in `out`.
  auto converged = [&](const RoundReport& r) {
    if (r.movement_mean_mm >= o.until_mm) return false;
    out.converged = true;
    out.stopped_because = "round " + std::to_string(r.round) + " moved the fits " + fixed(r.movement_mean_mm, 2) + " mm, under --until-mm " +
                          fixed(o.until_mm, 2);
    return true;
  };
  for (int run = 0; run < o.rounds; ++run) {
    const std::vector<store::RoundRecord> rounds = store::load_rounds(db);
    const bool resuming = !rounds.empty() && !rounds.back().report;
    if (resuming && rounds.back().components != o.components)
      out.notes.push_back("round " + std::to_string(rounds.back().round) + " resumes with the " + std::to_string(rounds.back().components) +
                          " components it began with, not --components " + std::to_string(o.components));
    if (!resuming && !rounds.empty() && !abandoned(rounds.back()) && converged(round_report(db, rounds.back()))) return out;
    const store::RoundRecord current =
        resuming ? rounds.back() : begin_round(db, rounds.empty() ? 1 : rounds.back().round + 1, scanned_subjects(db), o);
    out.rounds.push_back(run_round(db, current, o, !resuming));
    const RoundReport& done = out.rounds.back();
    if (!done.finished) {
      out.stopped_because = std::to_string(done.failures.size()) + " refits of round " + std::to_string(done.round) +
                            " failed: fix them and rerun to finish it";
      return out;
    }
    if (converged(done)) return out;
  }
  out.stopped_because = std::to_string(o.rounds) + " round" + (o.rounds == 1 ? "" : "s") + " run (--rounds)";
  return out;
}

int abandon_round(store::Connection& db) {
  const std::vector<store::RoundRecord> rounds = store::load_rounds(db);
  if (rounds.empty() || rounds.back().report) throw_usage("no coregistration round is unfinished: nothing to abandon");
  RoundReport report = round_report(db, rounds.back());
  nlohmann::json j = nlohmann::json::parse(report.json());
  j["abandoned"] = true;
  j["finished"] = false;
  store::Transaction tx(db);
  store::finish_round(db, rounds.back().round, j.dump());
  tx.commit();
  return rounds.back().round;
}

std::vector<RoundReport> stored_rounds(const store::Connection& db) {
  std::vector<RoundReport> out;
  for (const store::RoundRecord& r : store::load_rounds(db)) out.push_back(round_report(db, r));
  return out;
}

}  // namespace bodyspace::app
