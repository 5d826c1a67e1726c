#include "app/populate.h"

#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "app/model_building.h"
#include "anthropometry/stored_measurements.h"
#include "body/measurements.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/parallel.h"
#include "common/progress.h"
#include "common/random.h"
#include "common/stopwatch.h"
#include "common/text.h"
#include "model/features.h"
#include "model/synthesis.h"
#include "store/body_codec.h"
#include "store/catalogue.h"
#include "store/manifest.h"
#include "store/measurements.h"
#include "store/models.h"
#include "store/poses.h"

namespace bodyspace::app {
namespace {

constexpr long kMaxPeople = 10'000'000;
// People made and committed together: one GEMM for their bodies, one transaction (~6 MB of fits).
constexpr long kBlock = 256;

bool identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

// The members' sex when they share one, and their mean age.
std::pair<std::optional<char>, double> members_sex_and_age(const store::Connection& db, const store::StoredModel& m) {
  store::Statement st = db.prepare(
      "SELECT count(DISTINCT s.sex), min(s.sex), avg(s.age_years) FROM json_each(?) j JOIN fits f ON f.id = j.value "
      "JOIN subjects s ON s.id = f.subject_id");
  st.bind(1, nlohmann::json(m.members).dump());
  st.step();
  std::optional<char> sex;
  if (st.int64(0) == 1) sex = st.text(1)[0];
  return {sex, st.is_null(2) ? 40.0 : st.real(2)};
}

std::string padded(long i, int digits) {
  std::string s = std::to_string(i);
  return std::string(static_cast<std::size_t>(std::max(0, digits - static_cast<int>(s.size()))), '0') + s;
}

}  // namespace

int People::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

std::optional<double> number_field(const std::string& s) {
  if (s.empty()) return std::nullopt;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

People read_people_csv(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  People csv;
  csv.path = path;
  for_each_line(text, [&](std::string_view line, int no) {
    const std::string where = path.string() + ":" + std::to_string(no);
    if (line.find_first_not_of(" \t") == std::string_view::npos) return;
    std::vector<std::string> fields = store::split_csv_line(line, where);
    if (csv.columns.empty()) {
      for (const auto& c : fields)
        if (!identifier(c)) throw_input(where + ": the column '" + c + "' is not a name of letters, digits and '_'");
      csv.columns = std::move(fields);
      return;
    }
    if (fields.size() != csv.columns.size())
      throw_input(where + ": " + std::to_string(fields.size()) + " fields where the header has " + std::to_string(csv.columns.size()));
    csv.rows.push_back({no, std::move(fields)});
  });
  if (csv.columns.empty()) throw_input(path.string() + ": no header line");
  if (csv.rows.empty()) throw_input(path.string() + ": no people after the header");
  return csv;
}

PopulateSummary populate(store::Connection& db, const PopulateOptions& o, const Conditions* conditions) {
  const SteadyTime t0 = now();
  const store::StoredModel m = store::load_model(db, o.model);
  const store::TemplateRecord t = store::load_template(db, m.template_id);
  const store::BodyCodec codec(t.rest_positions, t.triangles);
  const bool at_rest = options_unposed(m.options_json);

  const People* csv = o.people;
  const long count = csv ? static_cast<long>(csv->rows.size()) : o.count;
  if (csv && !m.features) throw_usage("model '" + m.name + "' has no feature map to condition on");
  if (csv && !conditions) throw_internal("populate: people to condition on, and nothing to evaluate their features");
  const Eigen::MatrixXd features = csv ? conditions->features_of_people(m, *csv) : Eigen::MatrixXd();
  if (csv && features.rows() != count) throw_internal("populate: the features do not match the people");
  if (csv && o.count > 0 && o.count != count)
    throw_usage("--count " + std::to_string(o.count) + " but " + csv->path.string() + " has " + std::to_string(count) + " people");
  if (count < 1 || count > kMaxPeople) throw_usage("the count must be from 1 to " + std::to_string(kMaxPeople) + ", not " + std::to_string(count));

  // Not a structured binding: the block's lambda below captures them (clang 14 cannot).
  const std::pair<std::optional<char>, double> members = members_sex_and_age(db, m);
  const std::optional<char> members_sex = members.first;
  const double members_age = members.second;
  const int sex_column = csv ? csv->column("sex") : -1;
  if (!o.sex && sex_column < 0 && !members_sex)
    throw_usage("model '" + m.name + "' has members of both sexes: give the people's sex (--sex F|M, or a sex column in the CSV)");
  const std::string prefix = o.prefix.empty() ? m.name + "-s" + std::to_string(o.seed) + "-" : o.prefix;
  const int digits = std::max(6, static_cast<int>(std::to_string(count).size()));
  auto id_of = [&](long i) { return prefix + padded(i + 1, digits); };

  // Which people exist already: none may (a second run would duplicate them) unless resuming.
  std::vector<char> exists(static_cast<std::size_t>(count), 0);
  long existing = 0;
  {
    store::Statement st = db.prepare("SELECT 1 FROM subjects WHERE external_id = ?");
    for (long i = 0; i < count; ++i) {
      st.reset();
      st.bind(1, id_of(i));
      if (st.step()) exists[static_cast<std::size_t>(i)] = 1, ++existing;
    }
  }
  if (existing > 0 && !o.resume)
    throw_usage(db.path().string() + ": " + std::to_string(existing) + " of these people exist already (subjects " + id_of(0) + " to " +
                id_of(count - 1) + "): resume the run, or give another prefix or seed");

  const int k = m.model.component_count();
  model::SynthesisOptions so;
  so.seed = o.seed;
  so.truncate_sigma = o.truncate_sigma;
  std::optional<model::WeightSampler> sampler;
  if (!csv) sampler.emplace(m.model, so);
  const int age_column = csv ? csv->column("age_years") : -1, height_column = csv ? csv->column("height_m") : -1;
  const int weight_column = csv ? csv->column("weight_kg") : -1, ethnicity_column = csv ? csv->column("ethnicity") : -1;

  PopulateSummary out;
  out.skipped = existing;
  const Eigen::Index n = t.rest_positions.rows();
  const anthropometry::StoredMeasurements measuring(t.triangles, static_cast<int>(n), t.landmarks);
  Progress progress("populate", count, o.progress);
  body::BodyMatrix bodies;
  Eigen::MatrixXd w;
  Eigen::VectorXd draw(k);
  std::vector<store::EncodedBody> encoded;
  std::vector<std::vector<double>> measured;  // measurement_columns() a person
  // One block's people into the database, in one transaction (whole people or none).
  auto store_block = [&](long first, long rows) {
    store::Transaction tx(db);
    long made = 0;
    std::string first_id, last_id;
    static const std::size_t stature_column = anthropometry::measurement_column_index("stature_m"),
                             area_column = anthropometry::measurement_column_index("surface_area_m2");
    for (long r = 0; r < rows; ++r) {
      const long i = first + r;
      if (exists[static_cast<std::size_t>(i)]) continue;
      const std::vector<double>& me = measured[static_cast<std::size_t>(r)];
      store::SubjectRecord s;
      s.external_id = id_of(i);
      s.height_m = me[stature_column];
      s.weight_kg = body::mosteller_weight_kg(me[area_column], me[stature_column]);
      s.age_years = members_age;
      s.sex = o.sex ? *o.sex : members_sex.value_or('F');
      nlohmann::json attributes = {{"synthesized", {{"model", m.name}, {"seed", o.seed}, {"index", i + 1}}}};
      if (csv) {
        const People::Row& p = csv->rows[static_cast<std::size_t>(i)];
        const std::string where = csv->path.string() + ":" + std::to_string(p.line);
        auto number = [&](int column, const char* name) {
          const auto v = number_field(p.fields[static_cast<std::size_t>(column)]);
          if (!v) throw_input(where + ": " + name + " '" + p.fields[static_cast<std::size_t>(column)] + "' is not a number");
          return *v;
        };
        if (sex_column >= 0 && !o.sex) {
          const std::string& v = p.fields[static_cast<std::size_t>(sex_column)];
          if (v != "F" && v != "M") throw_input(where + ": sex '" + v + "' is not F or M");
          s.sex = v[0];
        }
        if (age_column >= 0) s.age_years = number(age_column, "age_years");
        if (height_column >= 0) s.height_m = number(height_column, "height_m");
        if (weight_column >= 0) s.weight_kg = number(weight_column, "weight_kg");
        if (ethnicity_column >= 0) s.ethnicity = p.fields[static_cast<std::size_t>(ethnicity_column)];
        for (std::size_t c = 0; c < csv->columns.size(); ++c) {
          const std::string& name = csv->columns[c];
          if (name == "sex" || name == "age_years" || name == "height_m" || name == "weight_kg" || name == "ethnicity") continue;
          const auto v = number_field(p.fields[c]);
          if (v) attributes[name] = *v;
          else attributes[name] = p.fields[c];
        }
      }
      s.attributes_json = attributes.dump();
      store::FitRecord f;
      f.subject_id = store::insert_subject(db, s);
      f.template_id = m.template_id;
      f.method = "synthesized";
      f.metrics_json = nlohmann::json{{"model", m.name}}.dump();
      const std::int64_t fit = store::insert_encoded_fit(db, f, encoded[static_cast<std::size_t>(r)]);
      if (at_rest) store::save_rest_pose(db, fit);
      store::save_measurements(db, fit, anthropometry::measurement_column_names(), me);
      if (first_id.empty()) first_id = s.external_id;
      last_id = s.external_id;
      ++made;
    }
    tx.commit();
    // Counted once committed: a block that fails leaves nothing behind.
    out.created += made;
    if (out.first_id.empty()) out.first_id = first_id;
    if (!last_id.empty()) out.last_id = last_id;
  };
  for (long first = 0; first < count; first += kBlock) {
    const long rows = std::min(kBlock, count - first);
    w.resize(rows, k);
    for (long r = 0; r < rows; ++r) {
      const long i = first + r;
      // Every person's draw is made, skipped or not, so a resumed run makes the same people.
      if (sampler) {
        sampler->next(draw);
      } else {
        model::SynthesisOptions one = so;
        one.seed = Random::stream(o.seed, static_cast<std::uint64_t>(i)).next();
        model::WeightSampler conditioned(m.model, *m.features, features.row(i).transpose(), one);
        conditioned.next(draw);
      }
      w.row(r) = draw.transpose();
    }
    model::synthesize_into(m.model, w, bodies);
    encoded.assign(static_cast<std::size_t>(rows), {});
    measured.assign(static_cast<std::size_t>(rows), {});
    parallel_for(rows, 0, [&](std::int64_t r, int) {
      if (exists[static_cast<std::size_t>(first + r)]) return;
      const auto row = bodies.row(r);
      const mesh::Points body = Eigen::Map<const mesh::Points>(row.data(), n, 3);
      // Measured as stored (as a query decodes it), and stored with its measurements.
      mesh::Points stored;
      encoded[static_cast<std::size_t>(r)] = codec.encode(body, {}, &stored);
      measured[static_cast<std::size_t>(r)] = measuring.take(stored);
    });
    try {
      store_block(first, rows);
    } catch (const Error& e) {
      if (!store::fatal_database_error(e)) throw;
      throw Error(ErrorKind::database, std::string(e.what()) + " (populate stopped: " + std::to_string(out.created + out.skipped) +
                                           " people of " + std::to_string(count) + " are stored; the same command with --resume finishes)");
    }
    for (long r = 0; r < rows; ++r) progress.tick();
  }
  progress.finish();
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace bodyspace::app
