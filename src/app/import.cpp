#include "app/import.h"

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/hash.h"
#include "common/blas_threads.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/parallel.h"
#include "common/progress.h"
#include "mesh/mesh_file.h"
#include "scan/markers.h"
#include "app/model_actions.h"
#include "app/fit_storing.h"
#include "app/parametric_fit.h"
#include "store/manifest.h"
#include "store/models.h"

namespace bodyspace::app {
// The records, statements and codecs this use case reads and writes.
using namespace store;
namespace {

// What the parallel part makes of a row: the body, and the scan it came from.
struct Prepared {
  std::string error;
  mesh::Points positions;
  PreparedFit stored;  ///< the codec's bytes, measurements and pose of `positions`
  std::string method = "imported";
  std::string metrics = "{}";
  std::optional<ScanRecord> scan;
};

// A scan row fitted in MakeHuman's space of the row's sex first (import --prior makehuman).
void fit_with_prior(const MakeHumanPrior& prior, const fit::FitOptions& fit_options, const ManifestRow& row, const mesh::Mesh& scan,
                    const std::vector<scan::Marker>& markers, Prepared& out) {
  ParametricFit r;
  try {
    r = prior.fit(fit_options, scan, markers, row.record.sex);
  } catch (const Error& e) {
    throw Error(e.kind(), row.scan->string() + ": " + e.what());
  }
  out.positions = std::move(r.registration.positions);
  out.method = "fit:makehuman-prior";
  nlohmann::json metrics = r.registration.to_json();
  metrics["prior"] = "makehuman";
  metrics["first_stage"] = {{"space", std::string("makehuman ") + r.sex}, {"scan_distance_m", r.start_scan_distance_m}};
  out.metrics = metrics.dump();
}

// `registration`: the worker's own, built at its first scan (the template's edges, coarse
// mesh and solver analysis are then reused for every row it fits).
// The models the rows are fitted with, loaded once before the workers start (a worker cannot
// read the database).
using Models = std::map<std::string, StoredModel>;

Prepared prepare_row(const ManifestRow& row, const TemplateRecord& tmpl, const FitStoring& storing, const fit::FitOptions& fit_options,
                     const ImportOptions& o, const Models& models, const MakeHumanPrior* prior,
                     std::optional<fit::Registration>& registration) {
  Prepared out;
  try {
    if (row.fitted) {
      const mesh::Mesh body = mesh::read_mesh(*row.fitted);
      if (body.vertex_count() != tmpl.rest_positions.rows())
        throw_input(row.fitted->string() + ": " + std::to_string(body.vertex_count()) + " vertices, the template '" +
                    tmpl.name + "' has " + std::to_string(tmpl.rest_positions.rows()) + " (not in template topology)");
      if (body.triangle_count() > 0 && body.triangles != tmpl.triangles)
        throw_input(row.fitted->string() + ": its triangles differ from the template's (not in template topology)");
      out.positions = body.positions;
      out.stored = storing.prepare(out.positions);
      return out;
    }
    const std::string bytes = read_file(*row.scan);
    const mesh::Mesh scan = mesh::read_mesh(*row.scan);
    const std::vector<scan::Marker> markers =
        row.markers ? scan::parse_markers(read_file(*row.markers), row.markers->string()) : std::vector<scan::Marker>{};
    if (prior && !row.model.empty())
      throw_input("the row names model '" + row.model + "' and the import fits with --prior makehuman: give one (a manifest of its own)");
    const std::string& model_name = row.model.empty() ? o.model : row.model;
    if (!model_name.empty()) {
      // With a model: the prior (markers) or the markerless search, then the non-rigid fit.
      const StoredModel& m = models.at(model_name);
      ModelFit r;
      try {
        r = fit_scan_with_model(tmpl, m, scan, markers, o.marker_sigma_m, {}, true);
      } catch (const Error& e) {
        throw Error(e.kind(), row.scan->string() + ": " + e.what());
      }
      out.positions = std::move(r.positions);
      out.method = std::string(markers.empty() ? "fit:markerless:" : "fit:model-prior:") + model_name;
      nlohmann::json metrics = {{"model", model_name},
                                {"yaw_deg", r.match.yaw_deg},
                                {"pose_max_deg", r.match.pose_max_deg()},
                                {"search_scan_distance_m", r.match.scan_distance_m},
                                {"search_seconds", r.match.seconds}};
      if (!markers.empty()) metrics["marker_rms_m"] = r.marker_rms_m;
      out.metrics = metrics.dump();
    } else {
      if (markers.empty()) throw_input(row.scan->string() + ": a scan without markers needs a model (import --model NAME, or a 'model' column)");
      if (prior) {
        fit_with_prior(*prior, fit_options, row, scan, markers, out);
      } else {
        if (!registration)
          registration.emplace(
              fit::RegistrationTemplate{tmpl.rest_positions, tmpl.triangles, tmpl.landmarks, tmpl.poor_region},
              fit_options);
        fit::FitSummary r;
        try {
          r = registration->fit(scan, markers);
        } catch (const Error& e) {
          throw Error(e.kind(), row.scan->string() + ": " + e.what());
        }
        out.positions = r.positions;
        out.method = fit_options.solver == fit::SolverKind::lbfgsb ? "fit:lbfgsb" : "fit:fast";
        out.metrics = r.to_json().dump();
      }
    }
    out.stored = storing.prepare(out.positions);
    ScanRecord s;
    // Absolute, so that a later refit (db register) finds it from any directory.
    s.source_path = std::filesystem::absolute(*row.scan).lexically_normal().string();
    s.source_hash = fnv1a64_hex(bytes);
    s.source_bytes = static_cast<std::int64_t>(bytes.size());
    s.vertex_count = scan.vertex_count();
    s.triangle_count = scan.triangle_count();
    nlohmann::json mj = nlohmann::json::array();
    for (const auto& m : markers)
      mj.push_back({{"name", m.name}, {"x", m.position(0)}, {"y", m.position(1)}, {"z", m.position(2)}});
    s.markers_json = mj.dump();
    out.scan = s;
  } catch (const Error& e) {
    out.error = e.what();
  } catch (const std::exception& e) {
    out.error = std::string("unexpected failure: ") + e.what();
  }
  return out;
}
}  // namespace

namespace {
// Which rows need work: not bad, not already stored (that is what makes a rerun resume).
std::vector<char> rows_to_do(const Connection& db, const Manifest& manifest, size_t first, size_t last) {
  std::vector<char> todo(manifest.rows.size(), 0);
  for (size_t i = first; i < last; ++i) {
    const ManifestRow& row = manifest.rows[i];
    if (!row.error.empty()) continue;
    const auto id = find_subject(db, row.subject);
    if (id && subject_has_fit(db, *id)) continue;
    todo[i] = 1;
  }
  return todo;
}

// The models the rows name, each loaded once (an unknown one fails the import before any row).
Models models_of_rows(const Connection& db, const TemplateRecord& tmpl, const ImportOptions& o, const Manifest& manifest,
                      const std::vector<char>& todo, size_t first, size_t last) {
  Models models;
  auto need_model = [&](const std::string& name) {
    if (name.empty() || models.count(name)) return;
    StoredModel m = load_model(o.models_from ? *o.models_from : db, name);
    bool same_template = m.template_id == tmpl.id;
    if (o.models_from) {
      // From another database, the template is the same when its name and triangles are.
      const TemplateRecord theirs = load_template(*o.models_from, m.template_id);
      same_template = theirs.name == tmpl.name && theirs.connectivity_hash == tmpl.connectivity_hash;
    }
    if (!same_template) throw_usage("model '" + name + "' is of another template than the import's ('" + tmpl.name + "')");
    models.emplace(name, std::move(m));
  };
  need_model(o.model);
  for (size_t i = first; i < last; ++i)
    if (todo[i] && manifest.rows[i].scan) need_model(manifest.rows[i].model);
  return models;
}

// The registration's options for the import's workers, checked before any row: bad options
// are the command's error, not each row's.
fit::FitOptions worker_fit_options(const ImportOptions& o) {
  fit::FitOptions fit_options = o.fit;
  fit_options.validate();
  if (o.jobs > 1) {
    fit_options.threads = 1;  // parallel over rows, not inside each fit
    limit_blas_threads(1);    // nor inside each factorisation
  }
  return fit_options;
}

// Stores one prepared row in one transaction. \return false when the subject turned out to have
// a fit already (nothing is written).
bool store_row(Connection& db, const TemplateRecord& tmpl, const FitStoring& storing, const ManifestRow& row, Prepared& p) {
  Transaction tx(db);
  // Checked again inside the transaction: the same subject twice in one manifest, or another
  // importer on the same file, must not make duplicates.
  std::optional<std::int64_t> subject = find_subject(db, row.subject);
  if (subject && subject_has_fit(db, *subject)) return false;  // the transaction rolls back
  if (!subject) subject = insert_subject(db, row.record);
  FitRecord f;
  f.subject_id = *subject;
  f.template_id = tmpl.id;
  f.method = p.method;
  f.metrics_json = p.metrics;
  if (p.scan) {
    p.scan->subject_id = *subject;
    f.scan_id = insert_scan(db, *p.scan);
  }
  storing.store(db, f, p.stored);
  tx.commit();
  return true;
}

// Commits row i (in manifest order) or counts it as skipped or failed.
void commit_row(Connection& db, const TemplateRecord& tmpl, const FitStoring& storing, const ManifestRow& row, bool todo, Prepared& p,
                ImportSummary& summary) {
  auto fail = [&](const std::string& why) {
    ++summary.failed;
    summary.failures.push_back({row.line, row.subject, why});
  };
  if (!row.error.empty()) return fail(row.error);
  if (!todo) {
    ++summary.skipped;
    return;
  }
  if (!p.error.empty()) return fail(p.error);
  try {
    if (store_row(db, tmpl, storing, row, p))
      ++summary.imported;
    else
      ++summary.skipped;
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::database && e.kind() != ErrorKind::input) throw;
    // A database that cannot be written at all (disk full, an I/O error, a read-only file, a
    // lost lock) would fail every later row the same way, after fitting it: the import stops
    // here, keeping what was committed. A row the database refuses (a constraint) fails alone.
    if (store::fatal_database_error(e))
      throw Error(ErrorKind::database, std::string(e.what()) + " (import stopped at line " + std::to_string(row.line) + ", subject '" +
                                           row.subject + "': " + std::to_string(summary.imported) +
                                           " rows imported before it are kept; rerun the import to finish)");
    fail(e.what());
  }
}
}  // namespace

ImportSummary import_manifest(Connection& db, const std::filesystem::path& manifest_path, TemplateRecord tmpl,
                              const ImportOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Manifest manifest = read_manifest(manifest_path);
  {
    Transaction tx(db);
    ensure_template(db, tmpl);
    tx.commit();
  }
  const FitStoring storing(tmpl, o.codec);
  ImportSummary summary;
  // A shard covers its rows only; the rest of the manifest is another task's.
  const size_t n = manifest.rows.size();
  const std::pair<size_t, size_t> rows = o.shard ? shard_rows(n, *o.shard) : std::pair<size_t, size_t>{0, n};
  const size_t first = rows.first, last = rows.second;
  summary.first_row = first;
  summary.last_row = last;
  const std::vector<char> todo = rows_to_do(db, manifest, first, last);
  const Models models = models_of_rows(db, tmpl, o, manifest, todo, first, last);
  const fit::FitOptions fit_options = worker_fit_options(o);
  const int jobs = std::max(1, o.jobs);
  // MakeHuman's spaces, loaded (or built) once for every worker: those of the sexes of the
  // scan rows this import fits, so that a survey of men neither builds nor reads the women's.
  std::optional<MakeHumanPrior> prior;
  if (o.makehuman_prior) {
    if (!o.makehuman) throw_internal("import_manifest: makehuman_prior without a MakeHuman model");
    std::string sexes;
    for (const char sex : {'F', 'M'})
      for (size_t i = first; i < last; ++i)
        if (todo[i] && manifest.rows[i].scan && manifest.rows[i].record.sex == sex) {
          sexes += sex;
          break;
        }
    if (!sexes.empty())
      prior.emplace(*o.makehuman,
                    fit::RegistrationTemplate{tmpl.rest_positions, tmpl.triangles, tmpl.landmarks, tmpl.poor_region}, sexes,
                    o.makehuman_space);
  }

  // Rows are prepared (read and fitted) by `jobs` workers, each with its own registration
  // kept across rows; this thread commits each row, in manifest order, one transaction a row,
  // as soon as it and every row before it are ready. So an import that is stopped loses only
  // the rows being fitted. The window bounds the bodies held in memory; a commit takes
  // milliseconds against seconds a fit, so the workers hardly wait for the writer.
  std::vector<std::optional<fit::Registration>> registrations(static_cast<size_t>(jobs));
  const size_t window = 4 * static_cast<size_t>(jobs);
  std::vector<Prepared> prepared(window);
  Progress progress("import", static_cast<long>(last - first), o.progress);
  auto produce = [&](std::int64_t k, int worker) {
    const size_t i = first + static_cast<size_t>(k);
    prepared[i % window] =
        todo[i] ? prepare_row(manifest.rows[i], tmpl, storing, fit_options, o, models, prior ? &*prior : nullptr,
                              registrations[static_cast<size_t>(worker)])
                : Prepared{};
  };
  auto commit = [&](std::int64_t k) {
    const size_t i = first + static_cast<size_t>(k);
    Prepared p = std::move(prepared[i % window]);
    progress.tick();
    commit_row(db, tmpl, storing, manifest.rows[i], todo[i] != 0, p, summary);
  };
  parallel_in_order(static_cast<std::int64_t>(last - first), jobs, static_cast<std::int64_t>(window), produce, commit);
  progress.finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace bodyspace::app
