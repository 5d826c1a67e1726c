#include "model/pca.h"

#include "common/errors.h"
#include "common/progress.h"
#include "common/table.h"
#include "model/randomized_pca.h"

namespace bodyspace::model {

PcaMethod resolve_pca_method(Eigen::Index m, Eigen::Index d, const PcaOptions& o) {
  if (o.method != PcaMethod::automatic) return o.method;
  const double bytes = static_cast<double>(m) * static_cast<double>(d) * sizeof(double);
  return m <= kGramMaxBodies && bytes <= static_cast<double>(kGramBytes) ? PcaMethod::gram : PcaMethod::randomized;
}

std::string pca_method_name(PcaMethod method) {
  switch (method) {
    case PcaMethod::gram: return "gram";
    case PcaMethod::randomized: return "randomized";
    case PcaMethod::automatic: return "automatic";
  }
  return "automatic";
}

PcaMethod parse_pca_method(const std::string& name) {
  if (name == "gram" || name == "exact") return PcaMethod::gram;
  if (name == "randomized") return PcaMethod::randomized;
  if (name == "automatic" || name == "auto") return PcaMethod::automatic;
  throw_usage("PCA method '" + name + "': give gram (exact), randomized or automatic");
}

std::string describe_pca_method(PcaMethod method, const PcaOptions& o) {
  if (method == PcaMethod::gram) return "exact: the Gram matrix of all the bodies by BLAS, its eigenpairs by Spectra";
  if (method == PcaMethod::randomized)
    return "randomized block subspace iteration, streamed in blocks of bodies (oversampling " + std::to_string(o.oversampling) + ", " +
           std::to_string(o.power_iterations) + " power iterations, seed " + std::to_string(o.seed) + ")";
  return "exact (Gram) for up to " + std::to_string(kGramMaxBodies) + " bodies that fit " + std::to_string(kGramBytes >> 20) +
         " MB, else randomized and streamed";
}

PcaResult principal_components(const BodySource& bodies, const PcaOptions& o, bool want_weights) {
  PcaResult out;
  out.method = resolve_pca_method(bodies.count(), bodies.dimension(), o);
  if (out.method == PcaMethod::gram) {
    // Read a block at a time into the one matrix the exact method needs, so that the read,
    // most of its time, shows progress.
    body::BodyMatrix all(bodies.count(), bodies.dimension());
    Progress shown("PCA (exact): reading the bodies", static_cast<long>(bodies.count()), o.progress);
    for_each_block(bodies, 256, [&](Eigen::Index first, const body::BodyMatrix& block) {
      all.middleRows(first, block.rows()) = block;
      for (Eigen::Index r = 0; r < block.rows(); ++r) shown.tick();
    });
    shown.finish();
    out.model = build_model_in_place(all, o, want_weights ? &out.training_weights : nullptr);
    return out;
  }
  if (o.components > 0) {
    out.model = randomized_model(bodies, o, want_weights ? &out.training_weights : nullptr);
    return out;
  }
  if (!(o.variance_fraction > 0 && o.variance_fraction <= 1)) throw_usage("the variance fraction must lie in (0, 1]");
  PcaOptions wide = o;
  wide.components = static_cast<int>(std::min<Eigen::Index>({bodies.count() - 1, bodies.dimension(), kMaxRandomizedByVariance}));
  out.model = randomized_model(bodies, wide, want_weights ? &out.training_weights : nullptr);
  const Eigen::VectorXd& v = out.model.variances;
  double kept = 0;
  Eigen::Index k = 0;
  while (k < v.size() && kept < o.variance_fraction * out.model.total_variance * (1 - 1e-12)) kept += v(k++);
  if (kept < o.variance_fraction * out.model.total_variance * (1 - 1e-12))
    throw_usage("the leading " + std::to_string(v.size()) + " components keep " + fixed(100 * kept / out.model.total_variance, 1) +
                " % of the variance, less than the " + fixed(100 * o.variance_fraction, 1) +
                " % asked: give a component count, or the exact method");
  k = std::max<Eigen::Index>(k, 1);
  out.model.components = out.model.components.leftCols(k).eval();
  out.model.variances = v.head(k).eval();
  if (want_weights) out.training_weights = out.training_weights.leftCols(k).eval();
  return out;
}

}  // namespace bodyspace::model
