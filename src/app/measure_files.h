// `bodyspace measure BODY...`: the measurement set taken on body files (fits, synthesized
// bodies, the template itself), each checked to be in the template's topology first.
#pragma once
#include <string>
#include <vector>

#include "anthropometry/measurer.h"
#include "body/rig.h"

namespace bodyspace::app {

struct MeasuredFiles {
  std::vector<std::string> names;  ///< the measurements taken, in the set's order
  std::vector<std::string> files;
  std::vector<std::vector<double>> values;  ///< per file, per name: metres (NaN: not takeable on it)
  std::vector<std::vector<std::string>> why_not;  ///< per file, per name: why a NaN is one (empty where taken)
  std::vector<std::string> postures;  ///< per file: "as given", or what in_standard_posture did
};

/// With a rig, each body's pose is estimated against `reference` and the body measured unposed
/// to the template's stance (app/standard_posture.h); without, each is measured as given.
struct StandardPosture {
  const body::BodyRig* rig = nullptr;
  const mesh::Points* reference = nullptr;
  const mesh::Triangles* triangles = nullptr;
};

/// Measures each file with `measurer` (all of its set, or the names in `only`, in their set
/// order). \throw Error(usage) naming an unknown measurement; Error(input) naming the file
/// that does not read, or whose mesh is of another topology (vertex or triangle counts, or
/// triangles, not the template's).
MeasuredFiles measure_files(const std::vector<std::string>& files, const anthropometry::Measurer& measurer,
                            const std::vector<std::string>& only = {}, const StandardPosture& standard_posture = {});

/// Reads a body file and checks it against the measurer's template. \throw Error(input) as above.
mesh::Points read_template_body(const std::string& file, const anthropometry::Measurer& measurer);

}  // namespace bodyspace::app
