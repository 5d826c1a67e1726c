// Wall-clock seconds since a point in time: what the reports' timings are measured with.
#pragma once
#include <chrono>

namespace bodyspace {

using SteadyTime = std::chrono::steady_clock::time_point;

inline SteadyTime now() { return std::chrono::steady_clock::now(); }

/// Seconds elapsed since t0.
inline double seconds_since(SteadyTime t0) { return std::chrono::duration<double>(now() - t0).count(); }

}  // namespace bodyspace
