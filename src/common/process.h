// Running another program and reading what it printed: for the few places the library hands
// work to a tool users already have (Slurm's sbatch). No shell is involved, so arguments are
// passed as they are, whatever they contain.
#pragma once
#include <string>
#include <vector>

namespace bodyspace {

struct ProcessResult {
  int exit_code = 0;   ///< the program's exit status; 128 + N when signal N ended it
  std::string output;  ///< what it wrote to stdout and stderr, together
};

/// Runs argv[0] (searched for on PATH) with the arguments and waits for it.
/// \throw Error(usage) naming the program when it cannot be started (not installed).
ProcessResult run_process(const std::vector<std::string>& argv);

}  // namespace bodyspace
