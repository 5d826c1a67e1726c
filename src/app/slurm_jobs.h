// Fitting a manifest on a Slurm cluster: an array job with one task a shard (import --shard
// I/N) and a merge job that runs `db merge` once every task has succeeded
// (--dependency=afterok). Each task builds its shard in node-local scratch and copies it,
// whole, into the shared folder when it is done; a task that fails or is cancelled saves
// what it committed there as a partial shard, which its rerun (on any node) resumes. SQLite
// is written on local disks only: its locks are not safe on network file systems.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace bodyspace::app {

struct SlurmJobOptions {
  std::filesystem::path manifest;  ///< the import manifest (on the shared file system)
  std::filesystem::path output;    ///< the merged database the merge job writes (must not exist)
  std::filesystem::path work_dir;  ///< shared folder: the scripts, shards/ and logs/
  int shards = 1;                  ///< array tasks
  int jobs_per_task = 1;           ///< import --jobs in each task (and its --cpus-per-task)
  std::string model;               ///< fit the scans with this model (import --model)...
  std::filesystem::path models_from;  ///< ... read from this database (import --models-from)
  double marker_sigma_mm = 0;      ///< import --sigma-mm when > 0
  /// Node-local scratch, as the task's shell on its node expands it (so "$TMPDIR" or
  /// "/local/$USER" mean that node's).
  std::string scratch = "${TMPDIR:-/tmp}";
  std::string partition, time_limit, memory;  ///< --partition, --time, --mem; empty: the site's default
  std::vector<std::string> sbatch_options;    ///< more #SBATCH lines, e.g. "--account=lab"
  std::filesystem::path program;   ///< the bodyspace program the tasks run
  std::filesystem::path data_dir;  ///< the MakeHuman data the tasks read
  std::string job_name = "bodyspace";
};

struct SlurmJobFiles {
  std::filesystem::path fit_script, merge_script, submit_script;
  std::filesystem::path shard_dir, log_dir;
  size_t manifest_rows = 0;
};

/// Writes fit.sbatch, merge.sbatch and submit.sh into work_dir (created if missing).
/// \throw Error(usage) for options that cannot make a run (no shards, an output that exists);
/// Error(input) naming the manifest when it cannot be read.
SlurmJobFiles write_slurm_jobs(const SlurmJobOptions& options);

/// The name of shard `index` of `count` in shard_dir, the same in every script.
std::string shard_file_name(int index, int count);

struct SubmittedJobs {
  std::string fit_job, merge_job;  ///< the ids sbatch gave
};

/// Submits the array job, then the merge job after it (sbatch --parsable, on PATH).
/// \throw Error(usage) with sbatch's own message when it refuses either.
SubmittedJobs submit_slurm_jobs(const SlurmJobFiles& files);

}  // namespace bodyspace::app
