#include "query/model_tables.h"

#include <cmath>
#include <functional>

#include <sqlite3.h>

#include "common/errors.h"
#include "common/file_util.h"
#include "mesh/mesh_file.h"
#include "model/synthesis.h"
#include "query/body_context.h"
#include "query/feature_values.h"
#include "app/export.h"
#include "app/measured_features.h"
#include "common/parallel.h"
#include "app/model_actions.h"

namespace bodyspace::query {
namespace {

// Weights in standard deviations of their components (what a user compares across models).
std::string z_scores(const store::StoredModel& m, const Eigen::VectorXd& w) {
  Eigen::VectorXd z = w.head(std::min(w.size(), m.model.variances.size()));
  z = z.cwiseQuotient(m.model.variances.head(z.size()).cwiseSqrt());
  return json_numbers(z.data(), static_cast<std::size_t>(z.size()));
}

// One row, made when the function is opened.
class SingleRow : public RowSource {
 public:
  bool next() override {
    const bool first = !done_;
    done_ = true;
    return first;
  }

 private:
  bool done_ = false;
};

class ModelTable : public TableFunction {
 public:
  explicit ModelTable(BodyContext& c) : c_(c) {}

 protected:
  const store::StoredModel& model(const Arguments& a) { return c_.model(text_argument(name(), a, 0)); }
  // The landmarks => argument: a name,vertex CSV naming the markers' template vertices
  // (resolved like the other files), a landmark set stored in the database, or none (the
  // template's own landmarks).
  app::LandmarkChoice landmark_choice(const Arguments& a, const store::StoredModel& m) const {
    const auto it = a.named.find("landmarks");
    if (it == a.named.end()) return app::LandmarkChoice(c_.db(), m, "");
    if (it->second.type != SqlValue::text)
      throw_usage(name() + "(): landmarks must be a file or landmark set name, not " + it->second.type_name());
    return app::LandmarkChoice(c_.db(), m, it->second.s, c_.resolve(it->second.s));
  }
  BodyContext& c_;
};

// ---- synthesize(model, count [, seed] [, truncate => s] [, <feature column> => value ...])
class Synthesis : public RowSource {
 public:
  // `conform`, when given, makes each drawn body to measure (app/measured_features.h).
  using Conform = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;
  Synthesis(const store::StoredModel& m, std::int64_t count, model::WeightSampler sampler, Conform conform = {})
      : m_(m), count_(count), sampler_(std::move(sampler)), conform_(std::move(conform)) {}
  bool next() override {
    if (++index_ > count_) return false;
    const Eigen::Index in_block = (index_ - 1) % kBlock;
    if (in_block == 0) {
      const Eigen::Index rows = std::min<Eigen::Index>(kBlock, count_ - index_ + 1);
      weights_.resize(rows, sampler_.components());
      Eigen::VectorXd w(sampler_.components());
      for (Eigen::Index i = 0; i < rows; ++i) {
        sampler_.next(w);
        weights_.row(i) = w.transpose();
      }
      if (conform_)  // each body measured again and moved, on every core
        parallel_for(rows, 0, [&](std::int64_t i, int) { weights_.row(i) = conform_(weights_.row(i).transpose()).transpose(); });
      model::synthesize_into(m_.model, weights_, bodies_);
    }
    row_ = in_block;
    return true;
  }
  void column(sqlite3_context* ctx, int i) override {
    if (i == 0) sqlite3_result_int64(ctx, index_);
    else if (i == 1) result_mesh(ctx, m_.template_id, bodies_.row(row_).data(), static_cast<std::size_t>(bodies_.cols() / 3));
    else result_text(ctx, z_scores(m_, weights_.row(row_).transpose()));
  }

 private:
  static constexpr Eigen::Index kBlock = 64;  // bodies made at once: one GEMM, 20 MB
  const store::StoredModel& m_;
  std::int64_t count_, index_ = 0;
  model::WeightSampler sampler_;
  Conform conform_;
  Eigen::MatrixXd weights_;
  body::BodyMatrix bodies_;
  Eigen::Index row_ = 0;
};

class SynthesizeTable : public ModelTable {
 public:
  using ModelTable::ModelTable;
  std::string name() const override { return "synthesize"; }
  std::vector<std::string> columns() const override { return {"id INTEGER", "mesh BLOB", "weights TEXT"}; }
  std::vector<std::string> parameters() const override { return {"model", "count", "seed"}; }
  std::size_t required() const override { return 2; }
  std::unique_ptr<RowSource> open(const Arguments& a) override {
    const store::StoredModel& m = model(a);
    const double count = number_argument(name(), a, 1);
    if (count < 0 || count != std::floor(count)) throw_usage("synthesize(): the count must be a whole number >= 0");
    if (count > static_cast<double>(c_.max_synthesize))
      throw_usage("synthesize(): " + std::to_string(static_cast<std::int64_t>(count)) + " bodies is more than the limit of " +
                  std::to_string(c_.max_synthesize) + " a call (--max-synthesize)");
    model::SynthesisOptions o;
    o.seed = 1;
    if (a.positional.size() > 2) {
      const double seed = number_argument(name(), a, 2);
      if (seed < 0 || seed != std::floor(seed) || seed > 9.0e15) throw_usage("synthesize(): the seed must be a whole number from 0 to 9e15");
      o.seed = static_cast<std::uint64_t>(seed);
    }
    o.truncate_sigma = named_number(name(), a, "truncate", 0);
    if (o.truncate_sigma < 0) throw_usage("synthesize(): truncate must be >= 0 (standard deviations)");
    std::map<std::string, double> features;
    for (const auto& [key, v] : a.named) {
      if (key == "truncate") continue;
      if (!v.is_number()) throw_usage("synthesize(): " + key + " must be a number, not " + v.type_name());
      features[key] = v.number();
    }
    if (features.empty()) return std::make_unique<Synthesis>(m, static_cast<std::int64_t>(count), model::WeightSampler(m.model, o));
    const Eigen::VectorXd f = features_at(c_.db(), m, features, name());
    model::WeightSampler sampler(m.model, *m.features, f, o);
    const auto which = app::measured_features(*m.features);
    if (which.empty()) return std::make_unique<Synthesis>(m, static_cast<std::int64_t>(count), std::move(sampler));
    // Measurements requested: each body is measured again until it has them. The average
    // person with them first: if even it cannot be made, the request is outside the model.
    const anthropometry::Measurer& measurer = c_.measurer(m.template_id);
    const app::Conformed mean = app::made_to_measure(c_.db(), m, measurer, which, f, "synthesize()");
    const body::FeatureMap& map = *m.features;
    auto conform = [&m, &map, &measurer, which, f, fallback = mean.weights](const Eigen::VectorXd& w) {
      const app::Conformed c = app::conform_to_measurements(m.model, map, measurer, which, f, w);
      // A person drawn far out among those of these features may not come within reach:
      // then the average person with them, which does.
      return c.worst_miss() <= app::kMeasuredReachMetres ? c.weights : fallback;
    };
    return std::make_unique<Synthesis>(m, static_cast<std::int64_t>(count), std::move(sampler), conform);
  }
};

// ---- edit(model, subject, <column> => change ...)
class EditTable : public ModelTable {
 public:
  using ModelTable::ModelTable;
  std::string name() const override { return "edit"; }
  std::vector<std::string> columns() const override { return {"subject TEXT", "mesh BLOB", "original BLOB", "weights TEXT"}; }
  std::vector<std::string> parameters() const override { return {"model", "subject"}; }
  std::size_t required() const override { return 2; }
  std::unique_ptr<RowSource> open(const Arguments& a) override {
    const store::StoredModel& m = model(a);
    const std::string subject = text_argument(name(), a, 1);
    std::map<std::string, double> changes;
    for (const auto& [key, v] : a.named) {
      if (!v.is_number()) throw_usage("edit(): the change to " + key + " must be a number, not " + v.type_name());
      changes[key] = v.number();
    }
    if (changes.empty()) throw_usage("edit(): name the changes, e.g. edit('model', 'subject', height_m => 0.05)");
    const FeatureChange f = features_changed(c_.db(), m, subject, changes, name());
    auto row = std::make_unique<Row>();
    row->subject = subject;
    row->template_id = m.template_id;
    row->original = app::subject_body(c_.db(), c_.codecs(), subject).positions;
    if (row->original.rows() != m.model.vertex_count()) throw_usage("edit(): subject '" + subject + "' is not of model '" + m.name + "''s template");
    const app::ModelMove moved = app::move_along_model(c_.codecs().template_record(m.template_id), m, row->original,
                                                       model::delta_weights(*m.features, f.after - f.before));
    row->edited = moved.positions;
    row->weights = z_scores(m, moved.weights);
    return row;
  }

 private:
  struct Row : SingleRow {
    std::string subject, weights;
    std::int64_t template_id = 0;
    mesh::Points original, edited;
    void column(sqlite3_context* ctx, int i) override {
      if (i == 0) result_text(ctx, subject);
      else if (i == 1) result_mesh(ctx, template_id, edited.data(), static_cast<std::size_t>(edited.rows()));
      else if (i == 2) result_mesh(ctx, template_id, original.data(), static_cast<std::size_t>(original.rows()));
      else result_text(ctx, weights);
    }
  };
};

// ---- fit_markers(model, 'markers.csv' [, sigma_mm => 5]) and fit_scan(model, 'scan.ply' [, refine => 1])
struct FitRow : SingleRow {
  std::int64_t template_id = 0;
  mesh::Points positions;
  std::string weights;
  double rms_mm = 0;
  std::int64_t count = 0;
  void column(sqlite3_context* ctx, int i) override {
    if (i == 0) result_mesh(ctx, template_id, positions.data(), static_cast<std::size_t>(positions.rows()));
    else if (i == 1) result_text(ctx, weights);
    else if (i == 2) sqlite3_result_double(ctx, rms_mm);
    else sqlite3_result_int64(ctx, count);
  }
};

class FitMarkersTable : public ModelTable {
 public:
  using ModelTable::ModelTable;
  std::string name() const override { return "fit_markers"; }
  std::vector<std::string> columns() const override { return {"mesh BLOB", "weights TEXT", "rms_mm REAL", "markers INTEGER"}; }
  std::vector<std::string> parameters() const override { return {"model", "markers_csv"}; }
  std::size_t required() const override { return 2; }
  std::unique_ptr<RowSource> open(const Arguments& a) override {
    check_named(name(), a, {"sigma_mm", "landmarks"});
    const store::StoredModel& m = model(a);
    const auto path = c_.resolve(text_argument(name(), a, 1));
    const double sigma_mm = named_number(name(), a, "sigma_mm", 5);
    if (!(sigma_mm > 0)) throw_usage("fit_markers(): sigma_mm must be > 0");
    const auto markers = scan::parse_markers(read_file(path), path.string());
    const app::LandmarkChoice names = landmark_choice(a, m);
    const app::ModelFit r = app::fit_markers_result(c_.db(), m, markers, sigma_mm / 1000, names.names(), c_.cancelled);
    auto row = std::make_unique<FitRow>();
    row->template_id = m.template_id;
    row->positions = r.positions;
    row->weights = z_scores(m, r.weights);
    row->rms_mm = 1000 * r.marker_rms_m;
    row->count = static_cast<std::int64_t>(markers.size());
    return row;
  }
};

class FitScanTable : public ModelTable {
 public:
  using ModelTable::ModelTable;
  std::string name() const override { return "fit_scan"; }
  std::vector<std::string> columns() const override { return {"mesh BLOB", "weights TEXT", "search_distance_mm REAL", "refined INTEGER"}; }
  std::vector<std::string> parameters() const override { return {"model", "scan"}; }
  std::size_t required() const override { return 2; }
  std::unique_ptr<RowSource> open(const Arguments& a) override {
    check_named(name(), a, {"refine", "markers", "sigma_mm", "landmarks"});
    const store::StoredModel& m = model(a);
    const auto path = c_.resolve(text_argument(name(), a, 1));
    const bool refine = named_number(name(), a, "refine", 1) != 0;
    app::ModelFit r;
    if (const auto mk = a.named.find("markers"); mk != a.named.end()) {
      // With the scan's markers, the model's fit to them is the start (no search).
      if (mk->second.type != SqlValue::text) throw_usage("fit_scan(): markers must be a file name, not " + mk->second.type_name());
      if (!refine) throw_usage("fit_scan(): refine => 0 is for the markerless search; fit_markers() gives the markers' fit alone");
      const auto mpath = c_.resolve(mk->second.s);
      const double sigma_mm = named_number(name(), a, "sigma_mm", 5);
      if (!(sigma_mm > 0)) throw_usage("fit_scan(): sigma_mm must be > 0");
      const app::LandmarkChoice names = landmark_choice(a, m);
      r = app::fit_scan_markers_result(c_.db(), m, mesh::read_mesh(path), scan::parse_markers(read_file(mpath), mpath.string()), sigma_mm / 1000,
                                          names.names(), c_.cancelled);
    } else {
      if (a.named.count("landmarks")) throw_usage("fit_scan(): landmarks => names the markers of markers => (give both)");
      if (a.named.count("sigma_mm")) throw_usage("fit_scan(): sigma_mm => is the noise of markers => (give both)");
      r = app::fit_scan_result(c_.db(), m, mesh::read_mesh(path), refine, c_.cancelled);
    }
    auto row = std::make_unique<FitRow>();
    row->template_id = m.template_id;
    row->positions = r.positions;
    row->weights = z_scores(m, r.weights);
    row->rms_mm = 1000 * r.match.scan_distance_m;
    row->count = refine ? 1 : 0;
    return row;
  }
};

// ---- components(model): one row per principal component.
class ComponentsTable : public ModelTable {
 public:
  using ModelTable::ModelTable;
  std::string name() const override { return "components"; }
  std::vector<std::string> columns() const override {
    return {"component INTEGER", "sigma_mm REAL", "variance_share REAL", "cumulative_share REAL"};
  }
  std::vector<std::string> parameters() const override { return {"model"}; }
  std::size_t required() const override { return 1; }
  std::unique_ptr<RowSource> open(const Arguments& a) override {
    check_named(name(), a, {});
    return std::make_unique<Rows>(model(a));
  }

 private:
  struct Rows : RowSource {
    explicit Rows(const store::StoredModel& model) : m(model) {}
    const store::StoredModel& m;
    Eigen::Index i = -1;
    double cumulative = 0;
    bool next() override {
      if (++i >= m.model.component_count()) return false;
      cumulative += m.model.variances(i);
      return true;
    }
    void column(sqlite3_context* ctx, int c) override {
      const double total = m.model.total_variance > 0 ? m.model.total_variance : 1;
      if (c == 0) sqlite3_result_int64(ctx, i + 1);
      // The RMS displacement of a vertex at one standard deviation along the component.
      else if (c == 1) sqlite3_result_double(ctx, 1000 * std::sqrt(m.model.variances(i) / m.model.vertex_count()));
      else if (c == 2) sqlite3_result_double(ctx, m.model.variances(i) / total);
      else sqlite3_result_double(ctx, cumulative / total);
    }
  };
};

}  // namespace

std::vector<std::unique_ptr<TableFunction>> make_model_tables(BodyContext& context) {
  std::vector<std::unique_ptr<TableFunction>> out;
  out.push_back(std::make_unique<SynthesizeTable>(context));
  out.push_back(std::make_unique<EditTable>(context));
  out.push_back(std::make_unique<FitMarkersTable>(context));
  out.push_back(std::make_unique<FitScanTable>(context));
  out.push_back(std::make_unique<ComponentsTable>(context));
  return out;
}

}  // namespace bodyspace::query
