#include "app/measure_files.h"

#include <cmath>
#include <optional>
#include <set>

#include "app/standard_posture.h"
#include "common/errors.h"
#include "common/table.h"
#include "match/body_pose.h"
#include "mesh/mesh_file.h"

namespace bodyspace::app {

mesh::Points read_template_body(const std::string& file, const anthropometry::Measurer& measurer) {
  mesh::Mesh m = mesh::read_mesh(file);
  const mesh::Triangles& t = measurer.triangles();
  if (m.vertex_count() != measurer.vertex_count() || (m.triangle_count() > 0 && m.triangles != t))
    throw_input(file + ": a mesh of another topology (" + std::to_string(m.vertex_count()) + " vertices, " +
                std::to_string(m.triangle_count()) + " triangles); the measurements are defined on the template's (" +
                std::to_string(measurer.vertex_count()) + " vertices, " + std::to_string(t.rows()) +
                " triangles): fit it to the template first (bodyspace fit)");
  return std::move(m.positions);
}

MeasuredFiles measure_files(const std::vector<std::string>& files, const anthropometry::Measurer& measurer,
                            const std::vector<std::string>& only, const StandardPosture& standard) {
  std::optional<match::PoseEstimator> poses;
  if (standard.rig) poses.emplace(*standard.rig, *standard.reference, *standard.triangles);
  const auto& defs = measurer.definitions();
  std::set<std::string> wanted;
  for (const auto& n : only) wanted.insert(anthropometry::find_definition(defs, n).name);
  MeasuredFiles out;
  std::vector<std::size_t> columns;
  for (std::size_t i = 0; i < defs.size(); ++i)
    if (wanted.empty() || wanted.count(defs[i].name)) out.names.push_back(defs[i].name), columns.push_back(i);
  for (const auto& f : files) {
    mesh::Points body = read_template_body(f, measurer);
    std::string posture = "as given";
    if (poses) {
      try {
        const body::BodyPose pose = poses->estimate(body);
        // Past this no joint of a person standing turns: the body is mirrored, flattened or of
        // other units, and unposing it would measure a wreck.
        constexpr double kHumanStanceDeg = 60;
        if (pose.max_angle_deg() > kHumanStanceDeg)
          throw_input("its estimated pose turns a joint " + fixed(pose.max_angle_deg(), 0) +
                      " degrees: not a person in a human stance (mirrored, flattened, or in other units?); measure it as given, "
                      "without --standard-posture");
        body = in_standard_posture(*standard.rig, body, pose, *standard.reference, posture);
      } catch (const Error& e) {
        throw Error(e.kind(), f + ": " + e.what());
      }
    }
    const std::vector<double> all = measurer.measure_all(body);
    std::vector<double> row;
    std::vector<std::string> why;
    row.reserve(columns.size());
    for (std::size_t c : columns) {
      row.push_back(all[c]);
      why.emplace_back();
      if (std::isfinite(all[c])) continue;
      // A measurement not taken says why: measure() names what it lacks.
      try {
        measurer.measure(body, defs[c].name);
        why.back() = "not taken";
      } catch (const Error& e) {
        why.back() = e.what();
      }
    }
    out.files.push_back(f);
    out.values.push_back(std::move(row));
    out.why_not.push_back(std::move(why));
    out.postures.push_back(posture);
  }
  return out;
}

}  // namespace bodyspace::app
