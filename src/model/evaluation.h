// Model evaluation as the statistical shape-model literature reports it (Styner et al.
// 2003; Davies): compactness (share of variance in the first k components), generalisation
// (leave-one-out reconstruction error of unseen bodies with k components) and specificity
// (distance of random samples to their nearest training body), each against k.
//
// Everything runs in the m x m Gram matrix of the centred data: a left-out body's weights,
// its reconstruction error and a sample's distance to every training body are inner
// products, so no 3n-vector is ever formed (300 leave-one-out models cost 300 eigen
// decompositions of 299 x 299).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "model/body_source.h"
#include "model/shape_model.h"

namespace bodyspace::model {

struct EvaluationOptions {
  int max_components = 30;
  int samples = 1000;       ///< for specificity
  std::uint64_t seed = 1;
};

struct Evaluation {
  std::vector<int> k;                         ///< 1..max_components
  std::vector<double> compactness;            ///< cumulative variance share
  std::vector<double> generalisation_mm;      ///< mean over left-out bodies of the RMS per-vertex error
  std::vector<double> generalisation_sd_mm;   ///< its standard deviation
  std::vector<double> specificity_mm;         ///< mean over samples of the RMS per-vertex distance to the nearest body
  std::vector<double> specificity_sd_mm;
};

/// \throw Error(usage) with fewer than 3 bodies or max_components >= bodies - 1.
Evaluation evaluate_model(const body::BodyMatrix& bodies, const EvaluationOptions& options = {});
/// The same, streamed: the bodies are read in blocks (model/body_source.h) into the Gram
/// matrix, so m x m doubles are held, not m x 3n. The leave-one-out costs m eigen
/// decompositions of (m - 1) x (m - 1), so evaluate a few hundred bodies (an even sample of a
/// large model's members), not 100,000.
Evaluation evaluate_model(const BodySource& bodies, const EvaluationOptions& options = {});

/// k,compactness,generalisation_mm,generalisation_sd_mm,specificity_mm,specificity_sd_mm
std::string evaluation_csv(const Evaluation& e);

}  // namespace bodyspace::model
