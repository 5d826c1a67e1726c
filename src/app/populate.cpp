#include "app/populate.h"

#include <array>
#include <cmath>
#include <map>
#include <tuple>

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

namespace {
// One populate run: the model it draws from, the people it makes (their ids, who exists
// already), and the blocks it draws, encodes, measures and stores.
class Populating {
 public:
  Populating(store::Connection& db, const PopulateOptions& o, const Conditions* conditions)
      : db_(db),
        o_(o),
        m_(store::load_model(db, o.model)),
        t_(store::load_template(db, m_.template_id)),
        codec_(t_.rest_positions, t_.triangles),
        measuring_(t_.triangles, static_cast<int>(t_.rest_positions.rows()), t_.landmarks),
        at_rest_(options_unposed(m_.options_json)),
        csv_(o.people),
        count_(csv_ ? static_cast<long>(csv_->rows.size()) : o.count) {
    check_people(conditions);
    find_existing();
    so_.seed = o.seed;
    so_.truncate_sigma = o.truncate_sigma;
    if (!csv_) sampler_.emplace(m_.model, so_);
  }

  PopulateSummary run() {
    Progress progress("populate", count_, o_.progress);
    for (long first = 0; first < count_; first += kBlock) {
      const long rows = std::min(kBlock, count_ - first);
      draw_block(first, rows);
      encode_block(first, rows);
      try {
        store_block(first, rows);
      } catch (const Error& e) {
        if (!store::fatal_database_error(e)) throw;
        throw Error(ErrorKind::database, std::string(e.what()) + " (populate stopped: " + std::to_string(out_.created + out_.skipped) +
                                             " people of " + std::to_string(count_) +
                                             " are stored; the same command with --resume finishes)");
      }
      for (long r = 0; r < rows; ++r) progress.tick();
    }
    progress.finish();
    out_.seconds = seconds_since(t0_);
    return out_;
  }

 private:
  // The people asked for against the model: their features (conditioned draws), their count,
  // their sex; and their ids.
  void check_people(const Conditions* conditions) {
    if (csv_ && !m_.features) throw_usage("model '" + m_.name + "' has no feature map to condition on");
    if (csv_ && !conditions) throw_internal("populate: people to condition on, and nothing to evaluate their features");
    if (csv_) features_ = conditions->features_of_people(m_, *csv_);
    if (csv_ && features_.rows() != count_) throw_internal("populate: the features do not match the people");
    if (csv_ && o_.count > 0 && o_.count != count_)
      throw_usage("--count " + std::to_string(o_.count) + " but " + csv_->path.string() + " has " + std::to_string(count_) + " people");
    if (count_ < 1 || count_ > kMaxPeople)
      throw_usage("the count must be from 1 to " + std::to_string(kMaxPeople) + ", not " + std::to_string(count_));
    std::tie(members_sex_, members_age_) = members_sex_and_age(db_, m_);
    if (!o_.sex && (!csv_ || csv_->column("sex") < 0) && !members_sex_)
      throw_usage("model '" + m_.name + "' has members of both sexes: give the people's sex (--sex F|M, or a sex column in the CSV)");
    prefix_ = o_.prefix.empty() ? m_.name + "-s" + std::to_string(o_.seed) + "-" : o_.prefix;
    digits_ = std::max(6, static_cast<int>(std::to_string(count_).size()));
    if (csv_)
      columns_ = {csv_->column("sex"), csv_->column("age_years"), csv_->column("height_m"), csv_->column("weight_kg"),
                  csv_->column("ethnicity")};
  }

  std::string id_of(long i) const { return prefix_ + padded(i + 1, digits_); }

  // Which people exist already: none may (a second run would duplicate them) unless resuming.
  void find_existing() {
    exists_.assign(static_cast<std::size_t>(count_), 0);
    store::Statement st = db_.prepare("SELECT 1 FROM subjects WHERE external_id = ?");
    for (long i = 0; i < count_; ++i) {
      st.reset();
      st.bind(1, id_of(i));
      if (st.step()) exists_[static_cast<std::size_t>(i)] = 1, ++out_.skipped;
    }
    if (out_.skipped > 0 && !o_.resume)
      throw_usage(db_.path().string() + ": " + std::to_string(out_.skipped) + " of these people exist already (subjects " + id_of(0) +
                  " to " + id_of(count_ - 1) + "): resume the run, or give another prefix or seed");
  }

  // The block's weights: every person's draw is made, skipped or not, so that a resumed run
  // makes the same people.
  void draw_block(long first, long rows) {
    const int k = m_.model.component_count();
    Eigen::VectorXd draw(k);
    w_.resize(rows, k);
    for (long r = 0; r < rows; ++r) {
      const long i = first + r;
      if (sampler_) {
        sampler_->next(draw);
      } else {
        model::SynthesisOptions one = so_;
        one.seed = Random::stream(o_.seed, static_cast<std::uint64_t>(i)).next();
        model::WeightSampler conditioned(m_.model, *m_.features, features_.row(i).transpose(), one);
        conditioned.next(draw);
      }
      w_.row(r) = draw.transpose();
    }
  }

  // The block's bodies (one GEMM), encoded and measured as stored (as a query decodes them).
  void encode_block(long first, long rows) {
    model::synthesize_into(m_.model, w_, bodies_);
    encoded_.assign(static_cast<std::size_t>(rows), {});
    measured_.assign(static_cast<std::size_t>(rows), {});
    const Eigen::Index n = t_.rest_positions.rows();
    parallel_for(rows, 0, [&](std::int64_t r, int) {
      if (exists_[static_cast<std::size_t>(first + r)]) return;
      const auto row = bodies_.row(r);
      const mesh::Points body = Eigen::Map<const mesh::Points>(row.data(), n, 3);
      mesh::Points stored;
      encoded_[static_cast<std::size_t>(r)] = codec_.encode(body, {}, &stored);
      measured_[static_cast<std::size_t>(r)] = measuring_.take(stored);
    });
  }

  // Person i's subject row: demographics from the body's own measurements and the members,
  // overridden by the CSV's row when there is one.
  store::SubjectRecord subject_of(long i, const std::vector<double>& me) const {
    static const std::size_t stature_column = anthropometry::measurement_column_index("stature_m"),
                             area_column = anthropometry::measurement_column_index("surface_area_m2");
    store::SubjectRecord s;
    s.external_id = id_of(i);
    s.height_m = me[stature_column];
    s.weight_kg = body::mosteller_weight_kg(me[area_column], me[stature_column]);
    s.age_years = members_age_;
    s.sex = o_.sex ? *o_.sex : members_sex_.value_or('F');
    nlohmann::json attributes = {{"synthesized", {{"model", m_.name}, {"seed", o_.seed}, {"index", i + 1}}}};
    if (csv_) csv_demographics(csv_->rows[static_cast<std::size_t>(i)], s, attributes);
    s.attributes_json = attributes.dump();
    return s;
  }

  void csv_demographics(const People::Row& p, store::SubjectRecord& s, nlohmann::json& attributes) const {
    const std::string where = csv_->path.string() + ":" + std::to_string(p.line);
    auto number = [&](int column, const char* name) {
      const auto v = number_field(p.fields[static_cast<std::size_t>(column)]);
      if (!v) throw_input(where + ": " + name + " '" + p.fields[static_cast<std::size_t>(column)] + "' is not a number");
      return *v;
    };
    const auto [sex_column, age_column, height_column, weight_column, ethnicity_column] = columns_;
    if (sex_column >= 0 && !o_.sex) {
      const std::string& v = p.fields[static_cast<std::size_t>(sex_column)];
      if (v != "F" && v != "M") throw_input(where + ": sex '" + v + "' is not F or M");
      s.sex = v[0];
    }
    if (age_column >= 0) s.age_years = number(age_column, "age_years");
    if (height_column >= 0) s.height_m = number(height_column, "height_m");
    if (weight_column >= 0) s.weight_kg = number(weight_column, "weight_kg");
    if (ethnicity_column >= 0) s.ethnicity = p.fields[static_cast<std::size_t>(ethnicity_column)];
    for (std::size_t c = 0; c < csv_->columns.size(); ++c) {
      const std::string& name = csv_->columns[c];
      if (name == "sex" || name == "age_years" || name == "height_m" || name == "weight_kg" || name == "ethnicity") continue;
      const auto v = number_field(p.fields[c]);
      if (v)
        attributes[name] = *v;
      else
        attributes[name] = p.fields[c];
    }
  }

  // One block's people into the database, in one transaction (whole people or none).
  void store_block(long first, long rows) {
    store::Transaction tx(db_);
    long made = 0;
    std::string first_id, last_id;
    for (long r = 0; r < rows; ++r) {
      const long i = first + r;
      if (exists_[static_cast<std::size_t>(i)]) continue;
      const std::vector<double>& me = measured_[static_cast<std::size_t>(r)];
      const store::SubjectRecord s = subject_of(i, me);
      store::FitRecord f;
      f.subject_id = store::insert_subject(db_, s);
      f.template_id = m_.template_id;
      f.method = "synthesized";
      f.metrics_json = nlohmann::json{{"model", m_.name}}.dump();
      const std::int64_t fit = store::insert_encoded_fit(db_, f, encoded_[static_cast<std::size_t>(r)]);
      if (at_rest_) store::save_rest_pose(db_, fit);
      store::save_measurements(db_, fit, anthropometry::measurement_column_names(), me);
      if (first_id.empty()) first_id = s.external_id;
      last_id = s.external_id;
      ++made;
    }
    tx.commit();
    // Counted once committed: a block that fails leaves nothing behind.
    out_.created += made;
    if (out_.first_id.empty()) out_.first_id = first_id;
    if (!last_id.empty()) out_.last_id = last_id;
  }

  const SteadyTime t0_ = now();
  store::Connection& db_;
  const PopulateOptions& o_;
  const store::StoredModel m_;
  const store::TemplateRecord t_;
  const store::BodyCodec codec_;
  const anthropometry::StoredMeasurements measuring_;
  const bool at_rest_;
  const People* csv_;
  const long count_;
  Eigen::MatrixXd features_;  // the people's features, a row each (conditioned draws)
  // The CSV's demographic columns (sex, age_years, height_m, weight_kg, ethnicity), -1 where absent.
  std::array<int, 5> columns_{-1, -1, -1, -1, -1};
  std::optional<char> members_sex_;
  double members_age_ = 40;
  std::string prefix_;
  int digits_ = 6;
  std::vector<char> exists_;
  PopulateSummary out_;
  model::SynthesisOptions so_;
  std::optional<model::WeightSampler> sampler_;
  // The block being made: its weights, bodies, encoded bytes and measurements (a person each).
  Eigen::MatrixXd w_;
  body::BodyMatrix bodies_;
  std::vector<store::EncodedBody> encoded_;
  std::vector<std::vector<double>> measured_;
};
}  // namespace

PopulateSummary populate(store::Connection& db, const PopulateOptions& o, const Conditions* conditions) {
  return Populating(db, o, conditions).run();
}

}  // namespace bodyspace::app
