#include "app/measure.h"

#include "app/member_bodies.h"
#include "app/sound_fits.h"
#include "anthropometry/stored_measurements.h"
#include "common/parallel.h"
#include "common/progress.h"
#include "common/stopwatch.h"
#include "store/measurements.h"

namespace bodyspace::app {

MeasureSummary measure_fits(store::Connection& db, const MeasureOptions& o) {
  const SteadyTime t0 = now();
  std::vector<store::FitsToMeasure> todo = store::fits_to_measure(db, o.all);
  MeasureSummary out;
  long total = 0;
  for (auto& t : todo) {
    t.fit_ids = sound_fits(db, t.fit_ids, o.skip_damaged, out.skipped);
    total += static_cast<long>(t.fit_ids.size());
  }
  Progress progress("measure", total, o.progress);
  constexpr Eigen::Index kBlock = 256;
  for (const auto& group : todo) {
    const MemberBodies fits(db, group.template_id, group.fit_ids, false);
    const store::TemplateRecord& t = fits.template_record();
    const anthropometry::StoredMeasurements measuring(t.triangles, static_cast<int>(t.rest_positions.rows()), t.landmarks);
    const Eigen::Index n = t.rest_positions.rows();
    body::BodyMatrix block;
    std::vector<std::vector<double>> values;
    for (Eigen::Index first = 0; first < fits.count(); first += kBlock) {
      const Eigen::Index rows = std::min(kBlock, fits.count() - first);
      fits.read(first, rows, block);
      values.assign(static_cast<std::size_t>(rows), {});
      parallel_for(rows, 0, [&](std::int64_t r, int) {
        const auto row = block.row(r);
        const mesh::Points body = Eigen::Map<const mesh::Points>(row.data(), n, 3);
        values[static_cast<std::size_t>(r)] = measuring.take(body);
      });
      store::Transaction tx(db);
      for (Eigen::Index r = 0; r < rows; ++r)
        store::save_measurements(db, group.fit_ids[static_cast<std::size_t>(first + r)], anthropometry::measurement_column_names(), values[static_cast<std::size_t>(r)]);
      tx.commit();
      out.measured += rows;
      for (Eigen::Index r = 0; r < rows; ++r) progress.tick();
    }
  }
  progress.finish();
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace bodyspace::app
