// Merging shards: databases fitted on many machines (one Slurm array job per shard, each
// writing its own file) become one. All or nothing: the result is built in a temporary file
// beside OUT and renamed into place only when every input went in.
#pragma once
#include <filesystem>
#include <vector>

namespace bodyspace::store {

struct MergeSummary {
  int inputs = 0;
  long templates = 0, subjects = 0, scans = 0, fits = 0, models = 0;  ///< in the result
  long shared_subjects = 0;  ///< subjects found in more than one input (same demographics), kept once
};

/// Row ids are renumbered (every input counts from 1); templates are matched by name and
/// must have the same triangles and rest shape; a subject in several inputs must have the
/// same demographics there, and then holds all their fits; model names must not clash.
/// \throw Error(usage) when OUT exists; Error(database) naming the input and record at fault.
/// `progress`: the inputs merged, on a terminal.
MergeSummary merge_databases(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs, bool progress = false);

}  // namespace bodyspace::store
