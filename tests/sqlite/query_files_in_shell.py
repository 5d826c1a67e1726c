#!/usr/bin/python3
"""tests/queries/*.test through the SQLite extension, in Debian's sqlite3 shell.

Each file gets the fixture the C++ runner (tests/query/query_files_test.cpp) gives it: 20
people (seed 5) imported as fitted bodies, and a virtual scan when the file asks. Its records
are taken in order:
- a `query csv` or `statement ok` record in plain SQL runs in `sqlite3` with the extension
  loaded, and must print what the record expects (cell by cell: the same text, or the same
  number; within the record's tolerance when it has one); an `error` record must fail with
  the record's lines, in order, in what the shell says;
- one that needs bodyspace's own language (CREATE/DROP MODEL, EXPORT, EXPLAIN, named
  arguments `=>`, dot commands) runs in `bodyspace query` instead, as the file's setup (the
  models later records read);
- the records that test bodyspace's shell and sandbox (safety.test, limits, files written by
  EXPORT, errors in bodyspace's own statements) are the C++ runner's, and are counted here,
  not run;
- where a query has no rows, the shell prints nothing and bodyspace the header line;
- a query that prints a mesh (a BLOB: `[mesh: N vertices]` in bodyspace, raw bytes in the
  shell) is counted, not compared.
usage: query_files_in_shell.py BODYSPACE EXTENSION SOURCE_DIR
"""
import csv
import io
import os
import re
import shutil
import subprocess
import sys
import tempfile

bodyspace, extension, source_dir = (os.path.abspath(a) for a in sys.argv[1:4])
extension = re.sub(r"\.so$", "", os.path.abspath(extension))
# safety.test is the query shell's sandbox (read-only, no attach, no pragmas that write), and
# shell.test its shell (scripts, dot commands, what it prints around errors): the extension
# installs neither, by design (docs/sqlite.md).
SANDBOX_FILES = {"safety.test", "shell.test"}
BODYSPACE_ONLY = re.compile(r"\b(CREATE\s+(OR\s+REPLACE\s+)?MODEL|DROP\s+MODEL|EXPORT|EXPLAIN)\b|=>|^\s*\.", re.I | re.M)


def records(text):
    out, cur, expected = [], None, False
    for number, line in enumerate(text.split("\n"), 1):
        if not line:
            if cur:
                out.append(cur)
            cur, expected = None, False
            continue
        if cur is None:
            if line.startswith("#"):
                continue
            cur = {"directive": line, "line": number, "input": [], "expected": []}
            continue
        if line == "----" and not expected:
            expected = True
            continue
        cur["expected" if expected else "input"].append(line)
    if cur:
        out.append(cur)
    return out


def run(args, cwd, stdin=None):
    return subprocess.run(args, cwd=cwd, input=stdin, capture_output=True, text=True, errors="replace")


def fixture(directory, with_scan):
    pop = os.path.join(directory, "pop")
    db = os.path.join(directory, "db.bodydb")
    steps = [[bodyspace, "-q", "makehuman", "-n", "20", "--seed", "5", "--no-table", "-o", pop],
             [bodyspace, "-q", "import", db, "--create", "--manifest", pop + "/manifest.csv"]]
    if with_scan:
        held = os.path.join(directory, "held")
        steps += [[bodyspace, "-q", "makehuman", "-n", "1", "--seed", "79", "--no-table", "-o", held],
                  [bodyspace, "-q", "scan-sim", held + "/bodies/mh79_0001.ply", "-o", os.path.join(directory, "scan")]]
    for s in steps:
        r = run(s, directory)
        if r.returncode != 0:
            sys.exit("FAIL: fixture: %s: %s" % (" ".join(s), r.stderr))
    return db


def same_cell(got, want, tolerance):
    if got == want:
        return True
    try:
        a, b = float(got), float(want)
    except ValueError:
        return False
    return abs(a - b) <= tolerance


def same_csv(got, want, tolerance):
    g = list(csv.reader(io.StringIO(got)))
    w = list(csv.reader(io.StringIO(want)))
    if not g and len(w) == 1:
        return True  # no rows: the shell prints no header line, bodyspace prints the columns
    return len(g) == len(w) and all(len(x) == len(y) and all(same_cell(a, b, tolerance) for a, b in zip(x, y)) for x, y in zip(g, w))


totals = {"shell": 0, "bodyspace": 0, "not here": 0, "mesh": 0}
failures = []
# The fixture is made once (with the scan) and copied for each file: each file may write to its
# database, and making it eight times was most of this test's time.
made = tempfile.TemporaryDirectory()
fixture(made.name, True)
for name in sorted(f for f in os.listdir(os.path.join(source_dir, "tests", "queries")) if f.endswith(".test")):
    text = open(os.path.join(source_dir, "tests", "queries", name)).read()
    with tempfile.TemporaryDirectory() as directory:
        shutil.copytree(made.name, directory, dirs_exist_ok=True)
        db = os.path.join(directory, "db.bodydb")
        limited = False  # after a `limits` record, the rest of the file runs under the sandbox's limits
        for r in records(text):
            words = r["directive"].split()
            kind, arg = words[0], words[1] if len(words) > 1 else ""
            limited = limited or kind == "limits"
            sql = "\n".join(r["input"]) + "\n"
            where = "%s:%d" % (name, r["line"])
            plain = (kind == "query" and arg == "csv") or (kind == "statement" and arg == "ok") or kind == "error"
            if not plain or name in SANDBOX_FILES or limited:
                totals["not here"] += 1  # the shell's and the sandbox's own: the C++ runner's
                continue
            if BODYSPACE_ONLY.search(sql):
                if kind == "error":
                    totals["not here"] += 1  # an error of bodyspace's own language
                    continue
                got = run([bodyspace, "query", db, "--format", "csv", "--base-dir", directory], directory, sql)
                totals["bodyspace"] += 1
                if got.returncode != 0 and kind == "statement":
                    failures.append("%s: bodyspace query (setup) failed: %s" % (where, got.stderr))
                continue
            want = "\n".join(r["expected"]) + ("\n" if r["expected"] else "")
            if "[mesh:" in want:
                totals["mesh"] += 1
                continue
            got = run(["sqlite3", "-batch", "-bail", "-csv", "-header", db], directory, ".load %s\n%s" % (extension, sql))
            totals["shell"] += 1
            tolerance = float(words[2].split("=")[1]) if len(words) > 2 and words[2].startswith("tolerance=") else 0.0
            if kind == "error":
                # The record's lines, in order, in what the shell says (bodyspace's messages,
                # through sqlite3_result_error), and a non-zero exit.
                at, missing = 0, None
                for line in r["expected"]:
                    found = got.stderr.find(line, at)
                    if found < 0:
                        missing = line
                        break
                    at = found + len(line)
                if got.returncode == 0 or missing is not None:
                    failures.append("%s: expected an error with %r:\n%s--- sqlite3 (exit %d) said:\n%s" % (where, missing, sql, got.returncode, got.stderr))
            elif got.returncode != 0:
                failures.append("%s: sqlite3 failed:\n%s%s" % (where, sql, got.stderr))
            elif kind == "query" and not same_csv(got.stdout, want, tolerance):
                failures.append("%s:\n%s--- sqlite3 printed:\n%s--- the record expects:\n%s" % (where, sql, got.stdout, want))

print("through the extension in sqlite3: %d records; run by bodyspace query (its own statements): %d; "
      "the shell's and sandbox's own (not here): %d; printing meshes (not compared): %d"
      % (totals["shell"], totals["bodyspace"], totals["not here"], totals["mesh"]))
for f in failures:
    print("FAIL: " + f, file=sys.stderr)
if failures:
    sys.exit("%d record(s) failed in the shell" % len(failures))
print("all passed")
