// What the benchmarks' own option parsers share: a usage error (exit 2 with the usage), "LO,HI"
// pairs and whole numbers checked against their range.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

namespace bodyspace::bench {

struct Usage {
  const char* program;
  const char* text;  ///< printed after every error

  [[noreturn]] void error(const std::string& what) const {
    std::fprintf(stderr, "%s: %s\n%s", program, what.c_str(), text);
    std::exit(2);
  }
  /// "LO,HI" with lo <= hi, both within [least, most].
  std::pair<double, double> pair_of(const char* flag, const char* value, double least, double most) const {
    double a = 0, b = 0;
    char rest = 0;
    if (std::sscanf(value, "%lf,%lf%c", &a, &b, &rest) != 2 || !(a >= least && b <= most && a <= b))
      error(std::string(flag) + " '" + value + "': give LO,HI with " + std::to_string(least) + " <= LO <= HI <= " + std::to_string(most));
    return {a, b};
  }
  /// A whole number in [least, most].
  long whole_number(const char* flag, const char* value, long least, long most) const {
    char* end = nullptr;
    const long v = std::strtol(value, &end, 10);
    if (end == value || *end != 0 || v < least || v > most)
      error(std::string(flag) + " '" + value + "': give a whole number >= " + std::to_string(least));
    return v;
  }
};

}  // namespace bodyspace::bench
