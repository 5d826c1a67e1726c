#include "body/target.h"

#include <charconv>
#include <cmath>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/text.h"

namespace bodyspace::body {

Target parse_target(std::string_view text, std::string_view source, int vertex_count) {
  const std::string src(source);
  std::vector<int> ids;
  std::vector<double> offs;
  for_each_line(text, [&](std::string_view line, int line_no) {
    const char* p = line.data();
    const char* e = line.data() + line.size();
    auto skip = [&] {
      while (p < e && (*p == ' ' || *p == '\t')) ++p;
    };
    skip();
    if (p == e || *p == '#') return;
    auto fail = [&](const std::string& what) { throw_input(src + ":" + std::to_string(line_no) + ": " + what); };
    long long id = 0;
    auto r = std::from_chars(p, e, id);
    if (r.ec != std::errc()) fail("expected a vertex id");
    if (id < 0 || id >= vertex_count)
      fail("vertex id " + std::to_string(id) + " does not exist (the base mesh has " + std::to_string(vertex_count) +
           " vertices)");
    p = r.ptr;
    double d[3];
    for (double& v : d) {
      skip();
      // MakeHuman writes offsets like ".002" and "-.013"; from_chars takes both.
      r = std::from_chars(p, e, v);
      if (r.ec != std::errc() || p == r.ptr) fail("expected three offsets after the vertex id");
      if (!std::isfinite(v)) fail("offset is not finite");
      p = r.ptr;
    }
    skip();
    if (p != e) fail("unexpected text after the offsets");
    ids.push_back(static_cast<int>(id));
    for (double v : d) offs.push_back(v * kMakeHumanUnit);
  });
  Target t;
  t.vertices = std::move(ids);
  t.offsets.resize(static_cast<Eigen::Index>(t.vertices.size()), 3);
  for (size_t i = 0; i < offs.size(); ++i) t.offsets(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = offs[i];
  return t;
}

Target read_target(const std::filesystem::path& path, int vertex_count) {
  return parse_target(read_file(path), path.string(), vertex_count);
}

void apply_target(const Target& target, double weight, mesh::Points& positions) {
  if (weight == 0.0) return;
  for (size_t k = 0; k < target.vertices.size(); ++k)
    positions.row(target.vertices[k]) += weight * target.offsets.row(static_cast<Eigen::Index>(k));
}

}  // namespace bodyspace::body
