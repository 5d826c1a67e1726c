// Seeded, portable randomness: the same seed gives the same numbers on every platform
// (std::mt19937_64 is fully specified; the distributions here are written out, since
// the standard library's are not).
#pragma once
#include <cstdint>
#include <random>

namespace bodyspace {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// A stream for item `index` of a run seeded with `seed`, independent of other items
  /// (so parallel work gives the same numbers as serial work).
  static Random stream(std::uint64_t seed, std::uint64_t index);

  double uniform();                          ///< [0, 1)
  double uniform(double lo, double hi);      ///< [lo, hi)
  double normal(double mean = 0, double sigma = 1);  ///< Box-Muller
  std::uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace bodyspace
