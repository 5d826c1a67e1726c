#!/usr/bin/env bash
# Fitting on a real Slurm cluster (one node, started here from Debian's slurm-wlm and munge):
#  1. 8 virtual scans, imported on this machine: the reference;
#  2. `bodyspace slurm --shards 4 --submit`: a 4-task array and the merge after it; the merged
#     database holds the reference's subjects and fit blobs, byte for byte, in manifest order;
#  3. the array again with shard 2 to redo: its task is cancelled (scancel) after it committed
#     one of its two rows, and saves that partial shard; the rerun resumes it (the committed row
#     is skipped, not fitted again) and the merge equals the reference again, with no duplicates.
# Usage: slurm_import_test.sh BODYSPACE. A cluster that cannot start fails the test.
set -euo pipefail
bodyspace=$(realpath "${1:?usage: slurm_import_test.sh path/to/bodyspace}")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
dir=$(mktemp -d "${TMPDIR:-/tmp}/bodyspace-slurm-test.XXXXXX")
cluster=$dir/cluster
fail() {
  echo "FAIL: $*" >&2
  for f in "$dir"/work/logs/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
  exit 1
}
cleanup() {
  "$here/one_node_slurm.sh" stop "$cluster" || true
  rm -rf "$dir"
}
trap cleanup EXIT
cd "$dir"

echo "== 8 virtual scans and their manifest"
"$bodyspace" -q makehuman --count 8 --seed 31 --no-table --out population >/dev/null
"$bodyspace" -q scan-sim population --seed 7 --out scans >/dev/null
{
  echo "subject,sex,age_years,height_m,weight_kg,scan,markers"
  # subject,ethnicity,fitted,sex,age_years,height_m,weight_kg,... (the population's own manifest)
  tail -n +2 population/manifest.csv | while IFS=, read -r subject _ _ sex age height weight _; do
    echo "$subject,$sex,$age,$height,$weight,scans/$subject/scan.ply,scans/$subject/markers.csv"
  done
} > manifest.csv
[ "$(tail -n +2 manifest.csv | wc -l)" -eq 8 ] || fail "the manifest has $(tail -n +2 manifest.csv | wc -l) rows, not 8"

echo "== the reference: one machine, import --jobs 2"
"$bodyspace" -q import reference.bodydb --create --manifest manifest.csv --jobs 2

echo "== a one-node Slurm"
"$here/one_node_slurm.sh" start "$cluster" || fail "Slurm did not start (see above)"
export SLURM_CONF=$cluster/slurm.conf

# Waits until none of the given jobs is queued or running (squeue forgets finished jobs).
wait_jobs() {
  local i
  for i in $(seq 1 600); do
    [ -z "$(squeue -h -j "$1" -o %i 2>/dev/null)" ] && return 0
    # A job whose dependency can never be met stays pending for ever: that is a failure here.
    squeue -h -j "$1" -o %r | grep -q DependencyNeverSatisfied && fail "job $1 can never run: $(squeue -j "$1")"
    sleep 0.5
  done
  fail "jobs $1 did not finish in 300 s: $(squeue)"
}
# subjects, demographics and fit blobs, in id order: what must equal the reference
contents() {
  sqlite3 "file:$1?mode=ro" "SELECT s.external_id, s.sex, s.age_years, s.height_m, s.weight_kg, s.ethnicity, s.attributes,
    hex(f.positions), f.codec, f.quantization_bits, sc.source_hash FROM subjects s JOIN fits f ON f.subject_id = s.id
    LEFT JOIN scans sc ON sc.id = f.scan_id ORDER BY s.id, f.id"
}
same_as_reference() {
  [ -f "$1" ] || fail "$1 was not written"
  diff <(contents reference.bodydb) <(contents "$1") > /dev/null || fail "$1 differs from the single-machine import"
  local subjects fits distinct
  subjects=$(sqlite3 "file:$1?mode=ro" "SELECT count(*) FROM subjects")
  distinct=$(sqlite3 "file:$1?mode=ro" "SELECT count(DISTINCT external_id) FROM subjects")
  fits=$(sqlite3 "file:$1?mode=ro" "SELECT count(*) FROM fits")
  [ "$subjects" = 8 ] && [ "$distinct" = 8 ] && [ "$fits" = 8 ] || fail "$1: $subjects subjects ($distinct distinct), $fits fits; 8 of each expected"
  "$bodyspace" -q db check "$1" > /dev/null || fail "db check refused $1"
}
job_of() { sed -n "s/.*$1 \([0-9][0-9]*\).*/\1/p"; }

echo "== the array of 4 shards and the merge after it"
submitted=$("$bodyspace" slurm merged.bodydb --manifest manifest.csv --shards 4 --dir work --scratch "$dir/scratch" --submit)
echo "$submitted"
fit_job=$(echo "$submitted" | job_of "fit array job")
merge_job=$(echo "$submitted" | job_of "merge job")
[ -n "$fit_job" ] && [ -n "$merge_job" ] || fail "no job ids in: $submitted"
[ "$(squeue -h -j "$merge_job" -o %r)" = Dependency ] || fail "the merge job does not wait for the array: $(squeue -j "$merge_job")"
wait_jobs "$fit_job,$merge_job"
for i in 1 2 3 4; do grep -q "shard $i/4 done" "work/logs/fit-$i.log" || fail "task $i did not finish its shard"; done
same_as_reference merged.bodydb
echo "merged = single-machine: 8 subjects, 8 fit blobs byte for byte, manifest order"

echo "== shard 2 again, cancelled after its first row, then rerun"
rm -f merged.bodydb work/shards/shard-2-of-4.bodydb
# The shard's second scan is a FIFO for now: reading it blocks, so the task is cancelled
# while it holds exactly one committed row (its first).
second=$(sed -n 5p manifest.csv | cut -d, -f1)
mv "scans/$second/scan.ply" "scans/$second/scan.ply.held"
mkfifo "scans/$second/scan.ply"
submitted=$("$bodyspace" slurm merged.bodydb --manifest manifest.csv --shards 4 --dir work --scratch "$dir/scratch" --submit)
fit_job=$(echo "$submitted" | job_of "fit array job")
merge_job=$(echo "$submitted" | job_of "merge job")
fits_in_scratch=0
for _ in $(seq 1 300); do
  shard=$(ls "$dir"/scratch/*/shard-2-of-4.bodydb 2>/dev/null | head -1 || true)
  if [ -n "$shard" ]; then
    fits_in_scratch=$(sqlite3 "file:$shard?mode=ro" "SELECT count(*) FROM fits" 2>/dev/null || echo 0)
    [ "$fits_in_scratch" = 1 ] && break
  fi
  sleep 0.2
done
[ "$fits_in_scratch" = 1 ] || fail "shard 2's task never committed its first row"
scancel "${fit_job}_2"
wait_jobs "$fit_job"
grep -q "saved the partial shard" work/logs/fit-2.log || fail "the cancelled task saved no partial shard"
[ "$(sqlite3 "file:work/shards/shard-2-of-4.bodydb.partial?mode=ro" "SELECT count(*) FROM fits")" = 1 ] ||
  fail "the partial shard does not hold the one committed row"
for i in 1 3 4; do grep -q "shard $i/4 is done already" "work/logs/fit-$i.log" || fail "task $i redid a finished shard"; done
# The merge can never run now (a task of its array was cancelled): Slurm says so; it goes.
scancel "$merge_job"
rm "scans/$second/scan.ply"
mv "scans/$second/scan.ply.held" "scans/$second/scan.ply"
rerun=$(sbatch --parsable --array=2 work/fit.sbatch)
wait_jobs "${rerun%%;*}"
grep -q "resuming from the partial shard" work/logs/fit-2.log || fail "the rerun did not resume the partial shard"
grep -q "imported 1, skipped 1" work/logs/fit-2.log || fail "the rerun did not skip the committed row: $(grep imported work/logs/fit-2.log)"
[ ! -e work/shards/shard-2-of-4.bodydb.partial ] || fail "the partial shard is still there after the shard was done"
merge=$(sbatch --parsable work/merge.sbatch)
wait_jobs "${merge%%;*}"
same_as_reference merged.bodydb
leftovers=$(find "$dir/scratch" -mindepth 1 2>/dev/null | head -3)
[ -z "$leftovers" ] || fail "scratch not cleaned: $leftovers"
echo "cancelled and rerun: no duplicates, merged = single-machine"
echo "PASS"
