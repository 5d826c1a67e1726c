#!/usr/bin/env bash
# bench_calibration: calibration as a user runs it, end to end, on people the project's fits
# have not seen. A population is generated (fresh seed), scanned by the virtual scanner, and
# fitted on import with its markers; the truth's measurements play the tape's part. Half the
# people calibrate, the other half are judged by ISO 20685-1 before and after.
#
# usage: bench/bench_calibration.sh [BODYSPACE (build/bodyspace)] [PEOPLE (64)] [SEED (5100)]
# Prints the calibrate table; about 2 minutes for 64 people on 2 cores.
set -euo pipefail
bin=${1:-build/bodyspace}
people=${2:-64}
seed=${3:-5100}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$(date +%s)
"$bin" -q makehuman -n "$people" --seed "$seed" --no-table -o "$work/pop"
"$bin" -q scan-sim "$work/pop" -o "$work/scans" --seed $((seed + 1))
# The import's manifest: each person's demographics with its scan and markers (no fitted body).
/usr/bin/python3 - "$work" <<'PY'
import csv, os, sys
work = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(work, "pop", "manifest.csv"))))
with open(os.path.join(work, "scans.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["subject", "sex", "age_years", "height_m", "weight_kg", "scan", "markers"])
    for r in rows:
        d = os.path.join(work, "scans", r["subject"])
        w.writerow([r["subject"], r["sex"], r["age_years"], r["height_m"], r["weight_kg"],
                    os.path.join(d, "scan.ply"), os.path.join(d, "markers.csv")])
PY
"$bin" -q import "$work/fits.bodydb" --create --manifest "$work/scans.csv" --jobs 2
fitted=$(date +%s)
# The reference: every measurement of the true bodies, as a tape would give them.
"$bin" measure "$work"/pop/bodies/*.ply --csv 2>/dev/null | /usr/bin/python3 -c '
import csv, os, sys
rows = list(csv.reader(sys.stdin))
out = csv.writer(sys.stdout)
out.writerow(["subject"] + rows[0][1:])
for r in rows[1:]:
    out.writerow([os.path.splitext(os.path.basename(r[0]))[0]] + r[1:])
' > "$work/reference.csv"
echo "bench_calibration: $people people (seed $seed), scanned and fitted with markers in $((fitted - start)) s; half calibrate, half are judged"
"$bin" calibrate "$work/fits.bodydb" --reference "$work/reference.csv" --hold-out 0.5 --seed "$seed"
