#include "app/slurm_jobs.h"

#include <sys/stat.h>

#include <sstream>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/process.h"
#include "store/manifest.h"

namespace bodyspace::app {
namespace {

// A word for the shell, whatever it holds.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
std::string quoted(const std::filesystem::path& p) { return quoted(p.string()); }

void write_script(const std::filesystem::path& path, const std::string& text) {
  write_file_atomic(path, text);
  ::chmod(path.c_str(), 0755);
}

// The lines every script starts with: what wrote it, and the settings both jobs share.
std::string preamble(const std::string& what) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by bodyspace slurm: " << what << "\n";
  return s.str();
}

std::string common_settings(const SlurmJobOptions& o, const SlurmJobFiles& f) {
  std::ostringstream s;
  s << "bodyspace=" << quoted(o.program) << "\n"
    << "shards=" << quoted(f.shard_dir) << "\n"
    << "export BODYSPACE_MAKEHUMAN_DATA=" << quoted(o.data_dir) << "\n"
    << "# Node-local scratch: SQLite is written there, never on the shared file system.\n"
    << "scratch_root=\"" << o.scratch << "\"\n";
  return s.str();
}

std::string sbatch_lines(const SlurmJobOptions& o) {
  std::ostringstream s;
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time_limit.empty()) s << "#SBATCH --time=" << o.time_limit << "\n";
  if (!o.memory.empty()) s << "#SBATCH --mem=" << o.memory << "\n";
  for (const std::string& extra : o.sbatch_options) s << "#SBATCH " << extra << "\n";
  return s.str();
}

std::string fit_script(const SlurmJobOptions& o, const SlurmJobFiles& f) {
  const std::string n = std::to_string(o.shards);
  std::ostringstream s;
  s << preamble("task I of this array fits shard I/" + n + " of " + o.manifest.string())
    << "# Rerun a task that failed or was cancelled with: sbatch --array=I " << f.fit_script.string() << "\n"
    << "# (it resumes from the partial shard its last attempt saved), then submit the merge:\n"
    << "#   sbatch " << f.merge_script.string() << "\n"
    << "#SBATCH --job-name=" << o.job_name << "-fit\n"
    << "#SBATCH --array=1-" << n << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << o.jobs_per_task << "\n"
    << "#SBATCH --output=" << (f.log_dir / ("fit-%a.log")).string() << "\n"
    << "#SBATCH --open-mode=append\n"
    << sbatch_lines(o) << "set -uo pipefail\n"
    << common_settings(o, f) << "manifest=" << quoted(o.manifest) << "\n"
    << "shard=${SLURM_ARRAY_TASK_ID:?submit this script with sbatch: it is an array job}\n"
    << "name=shard-$shard-of-" << n << ".bodydb\n"
    << "done_copy=$shards/$name\n"
    << "partial=$shards/$name.partial\n"
    << "echo \"== shard $shard/" << n << ", job ${SLURM_JOB_ID:-?} on $(hostname), $(date -u +%FT%TZ)\"\n"
    << "if [ -f \"$done_copy\" ]; then echo \"shard $shard/" << n << " is done already: $done_copy\"; exit 0; fi\n"
    << "scratch=$scratch_root/" << o.job_name << "-shard-$shard-of-" << n << "-${SLURM_JOB_ID:-$$}\n"
    << "work=$scratch/$name\n"
    << "rm -rf \"$scratch\" && mkdir -p \"$scratch\" || { echo \"cannot make the scratch folder $scratch\"; exit 1; }\n"
    << "if [ -f \"$partial\" ]; then\n"
    << "  \"$bodyspace\" -q db copy \"$partial\" \"$work\" || exit 1\n"
    << "  echo \"resuming from the partial shard $partial\"\n"
    << "fi\n"
    << "# What this attempt committed goes to the shared folder, for the next attempt to resume.\n"
    << "save_partial() {\n"
    << "  if [ -f \"$work\" ]; then \"$bodyspace\" -q db copy \"$work\" \"$partial\" --replace && echo \"saved the partial shard $partial\"; fi\n"
    << "  rm -rf \"$scratch\"\n"
    << "}\n"
    << "# scancel, a time limit or a preemption: Slurm sends TERM, then KILL after KillWait.\n"
    << "on_term() {\n"
    << "  echo \"stopped by a signal\"\n"
    << "  if [ -n \"$child\" ]; then kill -TERM \"$child\" 2>/dev/null; wait \"$child\"; fi\n"
    << "  save_partial\n"
    << "  exit 143\n"
    << "}\n"
    << "child=\n"
    << "trap on_term TERM INT\n"
    << "\"$bodyspace\" -q import \"$work\" --create --manifest \"$manifest\" --shard \"$shard/" << n << "\" --jobs "
    << o.jobs_per_task;
  if (!o.model.empty()) s << " --model " << quoted(o.model);
  if (!o.models_from.empty()) s << " --models-from " << quoted(o.models_from);
  if (o.marker_sigma_mm > 0) s << " --sigma-mm " << o.marker_sigma_mm;
  s << " &\n"
    << "child=$!\n"
    << "wait \"$child\"\n"
    << "status=$?\n"
    << "if [ \"$status\" -ne 0 ]; then\n"
    << "  save_partial\n"
    << "  echo \"shard $shard/" << n << " failed (exit $status); rerun it with: sbatch --array=$shard " << f.fit_script.string() << "\"\n"
    << "  exit \"$status\"\n"
    << "fi\n"
    << "\"$bodyspace\" -q db copy \"$work\" \"$done_copy\" || { save_partial; exit 1; }\n"
    << "rm -f \"$partial\"\n"
    << "rm -rf \"$scratch\"\n"
    << "echo \"shard $shard/" << n << " done: $done_copy\"\n";
  return s.str();
}

std::string merge_script(const SlurmJobOptions& o, const SlurmJobFiles& f) {
  const std::string n = std::to_string(o.shards);
  std::ostringstream s;
  s << preamble("merges the " + n + " shards into " + o.output.string())
    << "#SBATCH --job-name=" << o.job_name << "-merge\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --output=" << (f.log_dir / "merge.log").string() << "\n"
    << "#SBATCH --open-mode=append\n"
    << sbatch_lines(o) << "set -euo pipefail\n"
    << common_settings(o, f) << "output=" << quoted(o.output) << "\n"
    << "echo \"== merge, job ${SLURM_JOB_ID:-?} on $(hostname), $(date -u +%FT%TZ)\"\n"
    << "inputs=()\n"
    << "missing=()\n"
    << "for i in $(seq 1 " << n << "); do\n"
    << "  f=$shards/shard-$i-of-" << n << ".bodydb\n"
    << "  if [ -f \"$f\" ]; then inputs+=(\"$f\"); else missing+=(\"$i\"); fi\n"
    << "done\n"
    << "if [ ${#missing[@]} -gt 0 ]; then\n"
    << "  echo \"shards not done: ${missing[*]} (rerun each with: sbatch --array=I " << f.fit_script.string() << ")\" >&2\n"
    << "  exit 1\n"
    << "fi\n"
    << "scratch=$scratch_root/" << o.job_name << "-merge-${SLURM_JOB_ID:-$$}\n"
    << "rm -rf \"$scratch\" && mkdir -p \"$scratch\"\n"
    << "trap 'rm -rf \"$scratch\"' EXIT\n"
    << "\"$bodyspace\" -q db merge \"$scratch/merged.bodydb\" \"${inputs[@]}\"\n"
    << "\"$bodyspace\" -q db copy \"$scratch/merged.bodydb\" \"$output\"\n"
    << "echo \"merged into $output\"\n";
  return s.str();
}

std::string submit_script(const SlurmJobOptions& o, const SlurmJobFiles& f) {
  std::ostringstream s;
  s << preamble("submits the fit array and, after it, the merge") << "set -euo pipefail\n"
    << "fit=$(sbatch --parsable " << quoted(f.fit_script) << ")\n"
    << "fit=${fit%%;*}\n"
    << "merge=$(sbatch --parsable --dependency=afterok:$fit " << quoted(f.merge_script) << ")\n"
    << "merge=${merge%%;*}\n"
    << "echo \"fit array job $fit (" << o.shards << " tasks), merge job $merge (after every task succeeds)\"\n";
  return s.str();
}

// sbatch --parsable prints "id" or "id;cluster".
std::string job_id(const ProcessResult& r, const std::filesystem::path& script) {
  std::string out = r.output;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  std::string id = out.substr(0, out.find(';'));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw_usage("sbatch refused " + script.string() + " (exit " + std::to_string(r.exit_code) + "): " + out);
  return id;
}
}  // namespace

std::string shard_file_name(int index, int count) {
  return "shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".bodydb";
}

SlurmJobFiles write_slurm_jobs(const SlurmJobOptions& o) {
  if (o.shards < 1) throw_usage("slurm: --shards must be at least 1");
  if (o.jobs_per_task < 1) throw_usage("slurm: --jobs must be at least 1");
  if (std::filesystem::exists(o.output))
    throw_usage(o.output.string() + " exists: the merge job writes a new database (choose another --out, or remove it)");
  for (const auto* p : {&o.manifest, &o.output, &o.work_dir, &o.program, &o.data_dir})
    if (!p->is_absolute()) throw Error(ErrorKind::internal, "slurm: " + p->string() + " is not an absolute path");
  const store::Manifest manifest = store::read_manifest(o.manifest);  // unreadable: the error names it now, not in every task
  if (o.job_name.empty() || o.job_name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") != std::string::npos)
    throw_usage("slurm: job name '" + o.job_name + "' must be letters, digits, '_', '-' or '.'");
  SlurmJobFiles f;
  f.manifest_rows = manifest.rows.size();
  f.fit_script = o.work_dir / "fit.sbatch";
  f.merge_script = o.work_dir / "merge.sbatch";
  f.submit_script = o.work_dir / "submit.sh";
  f.shard_dir = o.work_dir / "shards";
  f.log_dir = o.work_dir / "logs";
  std::error_code ec;
  for (const auto& d : {f.shard_dir, f.log_dir})
    if (std::filesystem::create_directories(d, ec); ec)
      throw_usage("slurm: cannot make the folder " + d.string() + ": " + ec.message());
  write_script(f.fit_script, fit_script(o, f));
  write_script(f.merge_script, merge_script(o, f));
  write_script(f.submit_script, submit_script(o, f));
  return f;
}

SubmittedJobs submit_slurm_jobs(const SlurmJobFiles& f) {
  SubmittedJobs jobs;
  jobs.fit_job = job_id(run_process({"sbatch", "--parsable", f.fit_script.string()}), f.fit_script);
  jobs.merge_job =
      job_id(run_process({"sbatch", "--parsable", "--dependency=afterok:" + jobs.fit_job, f.merge_script.string()}), f.merge_script);
  return jobs;
}

}  // namespace bodyspace::app
