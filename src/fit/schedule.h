// The registration's schedule of term weights at two resolutions (Allen et al. 2003, 3.3):
// data, not code. The default is the paper's; a JSON file may replace it.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace bodyspace::fit {

enum class Resolution { low, high };

struct Stage {
  Resolution resolution = Resolution::high;
  double alpha = 1;   ///< data term weight
  double beta = 1;    ///< smoothness term weight
  double gamma = 10;  ///< marker term weight
  int max_iterations = 30;  ///< correspondence updates (fast solver) or L-BFGS-B iterations x 10
};

struct Schedule {
  std::vector<Stage> stages;
  int low_resolution_vertices = 2500;  ///< the decimated template's size
  int scan_smoothing_iterations = 10;  ///< Laplacian smoothing of the scan used at low resolution

  /// Low: (0,1,10) then (1,1,10); high: (1,1,10) then (10,1,1).
  static Schedule paper();
  /// Parses `{"low_resolution_vertices": N, "stages": [{"resolution": "low", "alpha": 0,
  /// "beta": 1, "gamma": 10, "max_iterations": 30}, ...]}`.
  /// \throw Error(input) naming the file and the bad field.
  static Schedule read(const std::filesystem::path& path);
  void validate(const std::string& source) const;
};

}  // namespace bodyspace::fit
