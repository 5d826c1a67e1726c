// MakeHuman's own shape space, as the registration's first stage (issue 35): for one sex, a
// PCA of people of the project's population at rest (MakeHuman's macros and measure
// modifiers, body/population.h). A scan's person is first fitted in it (shape, pose and
// placement, to the scan and its markers), and the non-rigid registration starts from that
// body, so that what the scan does not say (along its surface, in its holes) is a person's
// shape rather than the template's stretched smoothly over them: the bias every template
// fit shares (docs/performance.md, bench_bias: the shared field 4.4-5.6 -> 1.5-2.3 mm).
//
// The space is built once (150 bodies a sex: 3-5 s on 2 cores) and kept in the cache folder
// (common/cache_folder.h), keyed by the template, the sex, the settings and the first body
// the data makes (other MakeHuman data, another entry).
#pragma once
#include <filesystem>

#include "body/makehuman.h"
#include "body/shape_model.h"
#include "common/cache_folder.h"

namespace bodyspace::app {

struct MakeHumanSpaceOptions {
  int bodies = 150;     ///< people of the population a sex
  int components = 30;  ///< principal components kept
};

/// The space of sex 'F' or 'M'. A missing, unreadable or damaged cache entry is made again;
/// a folder that cannot be written only costs the next run the building.
/// \throw Error(usage) for another sex, fewer than 2 bodies or components not in [1, bodies - 1].
body::ShapeModel makehuman_space(body::MakeHuman& model, char sex, const MakeHumanSpaceOptions& options = {},
                                 const std::filesystem::path& cache = cache_folder());

}  // namespace bodyspace::app
