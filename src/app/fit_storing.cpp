#include "app/fit_storing.h"

#include "store/measurements.h"
#include "store/poses.h"

namespace bodyspace::app {

FitStoring::FitStoring(const store::TemplateRecord& tmpl, const store::CodecOptions& codec)
    : tmpl_(tmpl),
      options_(codec),
      codec_(tmpl.rest_positions, tmpl.triangles),
      measuring_(tmpl.triangles, static_cast<int>(tmpl.rest_positions.rows()), tmpl.landmarks) {
  if (tmpl.rig) poses_.emplace(*tmpl.rig, tmpl.rest_positions, tmpl.triangles);
}

FitStoring::~FitStoring() = default;

PreparedFit FitStoring::prepare(const mesh::Points& positions) const {
  PreparedFit out;
  if (poses_) out.pose = poses_->estimate(positions);
  out.encoded = codec_.encode(positions, options_, &out.stored);
  out.measurements = measuring_.take(out.stored);
  return out;
}

std::int64_t FitStoring::store(store::Connection& db, const store::FitRecord& fit, const PreparedFit& prepared) const {
  const std::int64_t fit_id = store::insert_encoded_fit(db, fit, prepared.encoded);
  if (prepared.pose) store::save_fit_pose(db, fit_id, *tmpl_.rig, *prepared.pose);
  store::save_measurements(db, fit_id, anthropometry::measurement_column_names(), prepared.measurements);
  return fit_id;
}

}  // namespace bodyspace::app
