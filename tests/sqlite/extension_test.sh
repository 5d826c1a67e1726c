#!/usr/bin/env bash
# The SQLite extension in real clients: Debian's sqlite3 shell (.load) and Debian's python3
# (sqlite3's load_extension), on a database bodyspace imported. Each answer is checked
# against `bodyspace query` on the same file, or against what the file stores.
# usage: extension_test.sh BODYSPACE EXTENSION(.so)
set -euo pipefail
bodyspace=$1
extension=$2
command -v sqlite3 >/dev/null || { echo "FAIL: the sqlite3 shell is not installed (apt-get install sqlite3)" >&2; exit 1; }
[ -x /usr/bin/python3 ] || { echo "FAIL: Debian's python3 is not installed" >&2; exit 1; }
[ -f "$extension" ] || { echo "FAIL: no extension at $extension" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
pass() { echo "ok: $1"; }
fail() { echo "FAIL: $1" >&2; fails=$((fails + 1)); }
same() {  # same DESCRIPTION FILE_A FILE_B
  if cmp -s "$2" "$3"; then pass "$1"; else fail "$1"; diff "$2" "$3" | head -20 >&2 || true; fi
}
shell() { sqlite3 -batch -bail -csv -header "$db" ".load ${extension%.so}" "$@"; }

db=$tmp/x.bodydb
"$bodyspace" -q makehuman -n 4 --seed 5 --no-table -o "$tmp/pop"
"$bodyspace" -q import "$db" --create --manifest "$tmp/pop/manifest.csv" >/dev/null
"$bodyspace" -q query "$db" "CREATE MODEL everyone OPTIONS (components = 3, features = (height_m, weight_kg)) AS SELECT * FROM bodies" >/dev/null

# 1. The acceptance query, in the shell, is what bodyspace's own query answers.
q="SELECT subject, round(stature(mesh), 6) AS stature FROM bodies ORDER BY subject;"
shell "$q" >"$tmp/shell.csv"
"$bodyspace" query "$db" --format csv "$q" >"$tmp/bodyspace.csv"
same "sqlite3 .load: SELECT subject, stature(mesh) FROM bodies answers as bodyspace query does" "$tmp/shell.csv" "$tmp/bodyspace.csv"
[ "$(wc -l <"$tmp/shell.csv")" -eq 5 ] && pass "  ... a row a subject" || fail "  ... a row a subject"

# 2. measure() is what the file stores for every fit (the same definitions, the same code).
n=$(shell "SELECT count(*) AS n FROM bodies WHERE abs(measure(mesh, 'waist_girth') - waist_girth_m) < 1e-9 AND abs(measure(mesh, 'inside_leg') - crotch_height_m) < 1e-9;" | tail -1)
[ "$n" = 4 ] && pass "measure() agrees with the stored measurements" || fail "measure() agrees with the stored measurements ($n of 4)"

# 3. Table functions and the aggregate, as bodyspace query answers them.
for q in "SELECT count(*) AS n, sum(kind = 'girth') AS girths FROM bodies b, measurements(b.mesh) m;" \
         "SELECT count(*) AS n, round(avg(stature(mesh)), 6) AS mean FROM synthesize('everyone', 5, 7);" \
         "SELECT round(stature(mean_mesh(mesh)), 6) AS mean_stature FROM bodies;" \
         "SELECT component, round(sigma_mm, 6) AS sigma FROM components('everyone') ORDER BY component;" \
         "SELECT subject, round(pca_weight(mesh, 'everyone', 1), 6) AS w1 FROM bodies ORDER BY subject;"; do
  shell "$q" >"$tmp/shell.csv"
  "$bodyspace" query "$db" --format csv "$q" >"$tmp/bodyspace.csv"
  same "sqlite3 .load: $q" "$tmp/shell.csv" "$tmp/bodyspace.csv"
done

# Named arguments: `height_m => 1.70` in bodyspace's language is _named_args('height_m', 1.70)
# in plain SQL (what bodyspace's parser writes for it).
shell "SELECT count(*) AS n, round(avg(stature(mesh)), 6) AS mean FROM synthesize('everyone', 3, 7, _named_args('height_m', 1.70, 'weight_kg', 70));" >"$tmp/shell.csv"
"$bodyspace" query "$db" --format csv "SELECT count(*) AS n, round(avg(stature(mesh)), 6) AS mean FROM synthesize('everyone', 3, 7, height_m => 1.70, weight_kg => 70)" >"$tmp/bodyspace.csv"
same "sqlite3 .load: named arguments as _named_args(name, value, ...)" "$tmp/shell.csv" "$tmp/bodyspace.csv"

# 4. Python's sqlite3.
cat >"$tmp/py.py" <<'EOF'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
db.enable_load_extension(True)
db.load_extension(sys.argv[2])
db.enable_load_extension(False)
print("subject,stature")
for subject, stature in db.execute("SELECT subject, round(stature(mesh), 6) FROM bodies ORDER BY subject"):
    print(f"{subject},{stature!r}")
try:
    db.execute("SELECT stature(x'00112233')").fetchall()
    print("no error")
except sqlite3.Error as e:
    print("error:", e)
EOF
/usr/bin/python3 "$tmp/py.py" "$db" "${extension%.so}" >"$tmp/py.out" 2>&1 || { cat "$tmp/py.out" >&2; fail "python3: load_extension"; }
head -5 "$tmp/py.out" >"$tmp/py.csv"
"$bodyspace" query "$db" --format csv "SELECT subject, round(stature(mesh), 6) AS stature FROM bodies ORDER BY subject" >"$tmp/bodyspace.csv"
same "python3 load_extension: stature(mesh) FROM bodies answers as bodyspace query does" "$tmp/py.csv" "$tmp/bodyspace.csv"
grep -q "^error: stature(): argument 1" "$tmp/py.out" && pass "python3: a bad mesh is an sqlite3.Error naming the function and argument" ||
  { fail "python3: a bad mesh is an sqlite3.Error naming the function and argument"; cat "$tmp/py.out" >&2; }

# 5. Errors in the shell: clear, and the exit is non-zero.
if shell "SELECT stature(x'00112233');" >"$tmp/err.out" 2>&1; then fail "a bad mesh fails the shell"; else
  grep -q "stature(): argument 1" "$tmp/err.out" && pass "a bad mesh is an error naming the function and argument" ||
    { fail "a bad mesh is an error naming the function and argument"; cat "$tmp/err.out" >&2; }
fi
if shell "SELECT count(*) FROM synthesize('nobody', 3);" >"$tmp/err.out" 2>&1; then fail "an unknown model fails"; else
  grep -q "nobody" "$tmp/err.out" && pass "an unknown model is an error naming it" || { fail "an unknown model is an error naming it"; cat "$tmp/err.out" >&2; }
fi
cp "$db" "$tmp/old.bodydb"
sqlite3 "$tmp/old.bodydb" "PRAGMA user_version = 6"
if sqlite3 -batch -bail "$tmp/old.bodydb" ".load ${extension%.so}" "SELECT 1;" >"$tmp/err.out" 2>&1; then fail "a file of an older schema is refused"; else
  grep -q "schema version 6.*db migrate" "$tmp/err.out" && pass "a file of an older schema is refused, saying to migrate it" ||
    { fail "a file of an older schema is refused, saying to migrate it"; cat "$tmp/err.out" >&2; }
fi

# 6. Any SQLite database gets the functions; its own tables are left alone.
sqlite3 "$tmp/plain.db" "CREATE TABLE t (x)"
v=$(sqlite3 -batch "$tmp/plain.db" ".load ${extension%.so}" "SELECT bodyspace_version(), (SELECT count(*) FROM sqlite_temp_schema);")
[ -n "${v%%|*}" ] && [ "${v##*|}" = 0 ] && pass "a plain database gets the functions and no bodies table ($v)" || fail "a plain database gets the functions and no bodies table ($v)"

# 7. The file's plain bodies view is still there for clients without the extension.
sqlite3 -batch -csv "$db" "SELECT count(*) FROM bodies WHERE stature_m > 1" | grep -qx 4 && pass "without the extension, bodies is the file's plain view" ||
  fail "without the extension, bodies is the file's plain view"

# 8. A client with its own SQLite (Debian's libsqlite3.a linked in) is refused by name: its
# connections are not the system library's that bodyspace calls.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cc "$here/own_sqlite_host.c" -o "$tmp/own_sqlite_host" /usr/lib/x86_64-linux-gnu/libsqlite3.a -lm -ldl -lpthread
if "$tmp/own_sqlite_host" "$extension" >"$tmp/host.out" 2>&1; then fail "a host with its own SQLite is refused"; else
  grep -q "this program has its own SQLite" "$tmp/host.out" && pass "a host with its own SQLite is refused, saying so" ||
    { fail "a host with its own SQLite is refused, saying so"; cat "$tmp/host.out" >&2; }
fi

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed" >&2; exit 1; }
echo "all checks passed"
