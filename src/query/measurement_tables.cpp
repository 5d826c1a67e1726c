#include "query/measurement_tables.h"

#include <cmath>

#include <sqlite3.h>

#include "common/errors.h"
#include "query/body_context.h"
#include "query/mesh_value.h"

namespace bodyspace::query {
namespace {

class MeasurementRows : public RowSource {
 public:
  MeasurementRows(const anthropometry::Measurer& m, std::vector<double> values) : m_(m), values_(std::move(values)) {}
  bool next() override { return ++row_ < values_.size(); }
  void column(sqlite3_context* ctx, int i) override {
    const auto& d = m_.definitions()[row_];
    switch (i) {
      case 0: result_text(ctx, d.name); break;
      case 1:
        if (std::isfinite(values_[row_])) sqlite3_result_double(ctx, values_[row_]);
        else sqlite3_result_null(ctx);
        break;
      case 2: result_text(ctx, std::string(anthropometry::to_string(d.kind))); break;
      case 3: result_text(ctx, d.standard); break;
      default: result_text(ctx, d.description); break;
    }
  }

 private:
  const anthropometry::Measurer& m_;
  std::vector<double> values_;
  std::size_t row_ = static_cast<std::size_t>(-1);
};

class MeasurementsTable : public TableFunction {
 public:
  explicit MeasurementsTable(BodyContext& c) : c_(c) {}
  std::string name() const override { return "measurements"; }
  std::vector<std::string> columns() const override {
    return {"name TEXT", "value REAL", "kind TEXT", "standard TEXT", "description TEXT"};
  }
  std::vector<std::string> parameters() const override { return {"mesh"}; }
  std::size_t required() const override { return 1; }
  std::unique_ptr<RowSource> open(const Arguments& a) override {
    check_named(name(), a, {});
    const std::string what = "measurements(): argument 1";
    if (a.positional.empty() || a.positional[0].type != SqlValue::blob || !is_mesh_value(a.positional[0].s))
      throw_usage(what + " must be a mesh, not " + (a.positional.empty() ? std::string("nothing") : a.positional[0].type_name()));
    const std::string& value = a.positional[0].s;
    const MeshHeader h = read_mesh_header(value, what);
    const anthropometry::Measurer& m = c_.measurer(h.template_id);
    // measure_all leaves NaN (NULL) where a measurement cannot be taken on this body.
    return std::make_unique<MeasurementRows>(m, m.measure_all(c_.positions(value, what)));
  }

 private:
  BodyContext& c_;
};

}  // namespace

std::unique_ptr<TableFunction> make_measurements_table(BodyContext& context) { return std::make_unique<MeasurementsTable>(context); }

}  // namespace bodyspace::query
