// Parts of a cut's loop that measurements read: the arc of a profile between two levels (the
// spine from the cervicale to the waist), its corners (where the neck meets the back), and
// the creases of a loop (where the arms meet the back). Loops are in a plane's (u, v)
// coordinates; "levels" here are v.
#pragma once
#include <optional>

#include "anthropometry/plane_slice.h"

namespace bodyspace::anthropometry {

/// Which side of the loop, by u against a split value: behind (u < split), in front, or all.
enum class Side { below_split, above_split, all };

/// The longest run of the loop with v in [v_low, v_high] on `side` of `split_u`, as an open
/// polyline whose ends are interpolated onto the band's edges (so that it does not depend
/// on where the loop's points happen to fall). Empty when no part of the loop is in the band.
Loop band_arc(const Loop& loop, double v_low, double v_high, Side side, double split_u);

/// The point of an open polyline where it bends most sharply around a tip pointing along
/// `apex` (a convex corner pointing out of the body, or a notch pointing into it): the
/// curvature's peak after smoothing over `smoothing` metres of arc, away from the ends (where
/// smoothing has too little to go on). A property of the curve's shape, so that the points a
/// cut happens to fall on do not move it. Parabolic refinement over the samples.
/// Empty when the curve never bends that way, unless `or_least_against`: then the point where
/// it bends least the other way (a flat chest's front still has an underbust level: where its
/// profile comes nearest to a notch).
std::optional<Point2> sharpest_bend(const Loop& arc, const Point2& apex, double smoothing = 0.008, bool or_least_against = false);

/// The length of an open polyline: as a tape (its convex hull less the chord between its
/// ends) or along it.
double arc_length(const Loop& arc, bool tape);

/// The deepest point of the loop inside its convex hull among the points `accept` admits;
/// the index into loop, or -1.
template <typename Accept>
int deepest_crease(const Loop& loop, const Loop& hull, Accept accept);

/// The loop's points from index `from` to index `to`, going forward (wrapping).
Loop loop_run(const Loop& loop, int from, int to);

template <typename Accept>
int deepest_crease(const Loop& loop, const Loop& hull, Accept accept) {
  int best = -1;
  double depth = -1;
  for (int i = 0; i < static_cast<int>(loop.size()); ++i) {
    if (!accept(loop[static_cast<std::size_t>(i)])) continue;
    if (const double d = distance_to_boundary(hull, loop[static_cast<std::size_t>(i)]); d > depth) depth = d, best = i;
  }
  return best;
}

}  // namespace bodyspace::anthropometry
