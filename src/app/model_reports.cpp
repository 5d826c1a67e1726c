#include "app/model_reports.h"

#include <cmath>
#include <cstdio>

#include "app/member_bodies.h"
#include "app/model_building.h"
#include "common/errors.h"
#include "mesh/mesh_file.h"
#include "store/catalogue.h"

namespace bodyspace::app {

ComponentSpread component_spread(const store::StoredModel& m) {
  ComponentSpread out;
  const double n = static_cast<double>(m.model.vertex_count());
  double kept = 0;
  for (Eigen::Index i = 0; i < m.model.variances.size(); ++i) {
    out.sigma_vertex_rms_mm.push_back(1000 * std::sqrt(m.model.variances(i) / n));
    kept += m.model.variances(i);
    out.cumulative_variance.push_back(kept / m.model.total_variance);
  }
  return out;
}

long write_random_bodies(const store::Connection& db, const store::StoredModel& m, const model::SynthesisOptions& options,
                         const std::filesystem::path& dir) {
  const body::BodyMatrix bodies = model::synthesize(m.model, model::sample_weights(m.model, options));
  if (std::filesystem::exists(dir) && !std::filesystem::is_directory(dir))
    throw_usage(dir.string() + ": exists and is not a folder (the bodies are written into a folder)");
  std::filesystem::create_directories(dir);
  const store::TemplateRecord t = store::load_template(db, m.template_id);
  mesh::Mesh mm;
  mm.triangles = t.triangles;
  for (Eigen::Index i = 0; i < bodies.rows(); ++i) {
    mm.positions = body::as_body(bodies.row(i).transpose());
    char file[32];
    std::snprintf(file, sizeof file, "synth_%04ld.ply", static_cast<long>(i + 1));
    mesh::write_mesh(mm, dir / file);
  }
  return static_cast<long>(bodies.rows());
}

MemberEvaluation evaluate_members(store::Connection& db, const store::StoredModel& m, std::size_t max_bodies,
                                  const model::EvaluationOptions& options) {
  std::vector<std::int64_t> chosen = m.members;
  if (chosen.size() > max_bodies) {
    chosen.clear();
    for (std::size_t i = 0; i < max_bodies; ++i) chosen.push_back(m.members[i * m.members.size() / max_bodies]);
  }
  MemberBodies members(db, m.template_id, chosen, options_unposed(m.options_json));
  members.prepare_poses(db);
  return {model::evaluate_model(members, options), chosen.size()};
}

}  // namespace bodyspace::app
