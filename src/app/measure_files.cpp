#include "app/measure_files.h"

#include <set>

#include "common/errors.h"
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
                            const std::vector<std::string>& only) {
  const auto& defs = measurer.definitions();
  std::set<std::string> wanted;
  for (const auto& n : only) wanted.insert(anthropometry::find_definition(defs, n).name);
  MeasuredFiles out;
  std::vector<std::size_t> columns;
  for (std::size_t i = 0; i < defs.size(); ++i)
    if (wanted.empty() || wanted.count(defs[i].name)) out.names.push_back(defs[i].name), columns.push_back(i);
  for (const auto& f : files) {
    const mesh::Points body = read_template_body(f, measurer);
    const std::vector<double> all = measurer.measure_all(body);
    std::vector<double> row;
    row.reserve(columns.size());
    for (std::size_t c : columns) row.push_back(all[c]);
    out.files.push_back(f);
    out.values.push_back(std::move(row));
  }
  return out;
}

}  // namespace bodyspace::app
