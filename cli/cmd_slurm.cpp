// bodyspace slurm OUT.bodydb --manifest M.csv --shards N --dir SHARED [--jobs J] [--model NAME --models-from DB]
//                  [--scratch DIR] [--partition P] [--time T] [--mem M] [--sbatch-option OPT]... [--submit]
#include <unistd.h>

#include <iostream>

#include "app/slurm_jobs.h"
#include "common/errors.h"
#include "context.h"

namespace bodyspace::cli {
namespace {
std::filesystem::path absolute_clean(const std::string& p) { return std::filesystem::absolute(p).lexically_normal(); }

// The program that is running, so the tasks run this same bodyspace.
std::filesystem::path this_program() {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw_usage("slurm: cannot tell where this bodyspace program is (" + ec.message() + "); give --program");
  return p;
}
}  // namespace

void attach_slurm(CLI::App& sub, Context& ctx) {
  static std::string out, manifest, dir, model, models_from, program;
  static app::SlurmJobOptions o;
  static bool submit = false;
  sub.add_option("OUT", out, "The merged database the merge job writes (must not exist yet)")->required();
  sub.add_option("--manifest", manifest, "The import manifest, on the file system every node sees")->required()->check(CLI::ExistingFile);
  sub.add_option("--shards", o.shards, "Array tasks: the manifest is cut into this many contiguous runs of rows")
      ->required()
      ->check(CLI::Range(1, 100000));
  sub.add_option("--dir", dir, "Shared folder for the scripts, logs/ and shards/ (every node must see it)")->required();
  sub.add_option("--jobs,-j", o.jobs_per_task, "Rows fitted at once in each task (its --cpus-per-task)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub.add_option("--model", o.model, "Fit the scans with this model (import --model)");
  sub.add_option("--models-from", models_from, "The database the model is read from, on the shared file system")->check(CLI::ExistingFile);
  sub.add_option("--sigma-mm", o.marker_sigma_mm, "The markers' noise, for fits with a model");
  sub.add_option("--scratch", o.scratch, "Node-local scratch folder, expanded by the task's shell on its node")->capture_default_str();
  sub.add_option("--partition", o.partition, "sbatch --partition");
  sub.add_option("--time", o.time_limit, "sbatch --time, per task (e.g. 02:00:00)");
  sub.add_option("--mem", o.memory, "sbatch --mem, per task (e.g. 4G)");
  sub.add_option("--sbatch-option", o.sbatch_options, "Another #SBATCH line for both jobs, e.g. --account=lab (repeatable)");
  sub.add_option("--job-name", o.job_name, "The jobs' name prefix")->capture_default_str();
  sub.add_option("--program", program, "The bodyspace the tasks run (default: this one)");
  sub.add_flag("--submit", submit, "Submit the jobs with sbatch (otherwise run DIR/submit.sh when ready)");
  sub.callback([&ctx] {
    if (!o.model.empty() && models_from.empty())
      throw_usage("--model on a cluster needs --models-from DB: each task fits into a new shard database, which holds no models");
    if (o.model.empty() && !models_from.empty()) throw_usage("--models-from is for --model; give --model too");
    o.manifest = absolute_clean(manifest);
    o.output = absolute_clean(out);
    o.work_dir = absolute_clean(dir);
    if (!models_from.empty()) o.models_from = absolute_clean(models_from);
    o.program = program.empty() ? this_program() : absolute_clean(program);
    o.data_dir = ctx.data_location().path;
    const app::SlurmJobFiles f = app::write_slurm_jobs(o);
    std::cout << "wrote " << f.fit_script.string() << " (" << o.shards << " tasks over " << f.manifest_rows << " manifest rows), "
              << f.merge_script.string() << " and " << f.submit_script.string() << "\n";
    if (!submit) {
      std::cout << "submit with: " << f.submit_script.string() << "\n";
      return;
    }
    const app::SubmittedJobs j = app::submit_slurm_jobs(f);
    std::cout << "submitted: fit array job " << j.fit_job << " (" << o.shards << " tasks), merge job " << j.merge_job
              << " (after every task succeeds); logs in " << f.log_dir.string() << "\n";
  });
}

}  // namespace bodyspace::cli
