// What every fit is stored with, whoever made it (an import's row, a coregistration round's
// refit): the codec's bytes, the measurements of the body as stored (not as fitted: what a
// reader decodes is what was measured) and its pose with the template's rig (what
// pose-normalised models unpose it by). Made on the worker; stored by the writer in the
// caller's transaction.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "anthropometry/stored_measurements.h"
#include "body/pose.h"
#include "match/body_pose.h"
#include "mesh/mesh.h"
#include "store/body_codec.h"
#include "store/catalogue.h"
#include "store/sqlite.h"

namespace bodyspace::app {

struct PreparedFit {
  store::EncodedBody encoded;
  mesh::Points stored;                 ///< the body as it decodes (what is measured, and what a reader gets)
  std::vector<double> measurements;    ///< anthropometry::measurement_columns, on the stored body
  std::optional<body::BodyPose> pose;  ///< none for a template without a rig
};

/// The template's codec, measurer and pose estimator, built once for many fits.
class FitStoring {
 public:
  FitStoring(const store::TemplateRecord& tmpl, const store::CodecOptions& codec);
  ~FitStoring();
  /// Encoded, measured and posed. Safe to call from several threads at once.
  PreparedFit prepare(const mesh::Points& positions) const;
  /// Inserts the fit with its pose and measurements (the caller's transaction holds them
  /// together). \return the fit's id.
  std::int64_t store(store::Connection& db, const store::FitRecord& fit, const PreparedFit& prepared) const;

 private:
  const store::TemplateRecord& tmpl_;
  store::CodecOptions options_;
  store::BodyCodec codec_;
  anthropometry::StoredMeasurements measuring_;
  std::optional<match::PoseEstimator> poses_;
};

}  // namespace bodyspace::app
