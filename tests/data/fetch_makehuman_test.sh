#!/usr/bin/env bash
# scripts/fetch-makehuman against a local mirror: a git repository made here from the
# MakeHuman data folder, laid out as upstream's (makehuman/data/..., base.obj in 3dobjs/).
# - the fetch installs every file of the manifest, and bodyspace builds people from them;
# - a mirror with one file changed is refused, naming the file, and installs nothing;
# - a mirror missing a file is refused, naming it;
# - a folder that is not empty is never written into.
# usage: fetch_makehuman_test.sh BODYSPACE DATA_DIR... (the first that holds the data is used)
set -euo pipefail
bodyspace=$1
shift
data=
for d in "$@"; do [ -f "$d/base.obj" ] && { data=$d; break; }; done
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
fetch=$source_dir/scripts/fetch-makehuman
manifest=$source_dir/data/makehuman.manifest
[ -n "$data" ] || { echo "FAIL: no MakeHuman data in any of $* to make the mirror from" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
check() {  # check DESCRIPTION COMMAND...
  if "${@:2}"; then echo "ok: $1"; else echo "FAIL: $1" >&2; fails=$((fails + 1)); fi
}

# The mirror: each manifest file at its upstream path.
mirror=$tmp/mirror
git init -q "$mirror"
# Stored, not compressed: the test's time is the copies, not zlib's.
git -C "$mirror" config core.compression 0
git -C "$mirror" config pack.compression 0
awk 'length($1) == 64 && NF == 4 {print $3 "\t" $4}' "$manifest" | while IFS=$'\t' read -r path upstream; do
  mkdir -p "$mirror/$(dirname "$upstream")"
  cp "$data/$path" "$mirror/$upstream"
done
echo "not read by bodyspace" >"$mirror/makehuman/data/unlisted.txt"
commit_all() {
  git -C "$mirror" add -A
  git -C "$mirror" -c user.name=test -c user.email=test@example.invalid commit -q -m "$1"
  git -C "$mirror" rev-parse HEAD
}
good=$(commit_all "assets")
# What GitHub allows: a want by commit id, and partial clones.
git -C "$mirror" config uploadpack.allowAnySHA1InWant true
git -C "$mirror" config uploadpack.allowFilter true
export BODYSPACE_MAKEHUMAN_URL=file://$mirror

# 1. A whole fetch.
out=$tmp/a/makehuman
BODYSPACE_MAKEHUMAN_COMMIT=$good "$fetch" "$out" >"$tmp/fetch.log" 2>&1 || { cat "$tmp/fetch.log"; echo "FAIL: the fetch from the mirror" >&2; exit 1; }
cat "$tmp/fetch.log"
count=$(awk 'length($1) == 64 && NF == 4' "$manifest" | wc -l)
check "it says what it fetches and how large it is" grep -q "$count files (130 MB)" "$tmp/fetch.log"
check "every file of the manifest is installed, with the licence" test "$(find "$out" -type f -not -name README.md | wc -l)" -eq "$count"
check "base.obj comes from 3dobjs/" cmp -s "$out/base.obj" "$data/base.obj"
check "files the manifest does not list are not installed" test ! -e "$out/unlisted.txt"
check "nothing is left of the fetch's work" test -z "$(find "$tmp/a" -maxdepth 1 -name '.fetch-makehuman.*')"
people() { "$bodyspace" --data "$out" makehuman --count 2 --seed 3 --out "$tmp/pop" >"$tmp/people.log" 2>&1; }
check "bodyspace builds people from the fetched data" people
check "  ... two bodies" test -f "$tmp/pop/bodies/mh3_0002.ply"

# 2. Into a folder that is not empty: refused, left alone.
if BODYSPACE_MAKEHUMAN_COMMIT=$good "$fetch" "$out" >"$tmp/again.log" 2>&1; then
  echo "FAIL: a fetch into a full folder succeeded" >&2; fails=$((fails + 1))
else
  check "a fetch into a folder that is not empty is refused, naming it" grep -q "$out exists and is not empty" "$tmp/again.log"
fi

# The refusals need no 130 MB fetch each: a manifest of a few of the real one's lines (the
# base mesh, the skeleton, the target that is changed below) is fetched from the same mirror.
victim=targets/armslegs/l-hand-fingers-diameter-decr.target
grep -q "  $victim  " "$manifest" || victim=$(awk 'length($1) == 64 && $3 ~ /\.target$/ {print $3; exit}' "$manifest")
small=$tmp/small.manifest
awk -v victim="$victim" '!(length($1) == 64 && NF == 4) || $3 == "base.obj" || $3 == "rigs/default.mhskel" || $3 == victim' "$manifest" >"$small"
check "the small manifest has its three files" test "$(awk 'length($1) == 64 && NF == 4' "$small" | wc -l)" -eq 3
export BODYSPACE_MAKEHUMAN_MANIFEST=$small

# 3. One file changed upstream: refused by name, nothing installed.
echo "0 0.1 0.1 0.1" >>"$mirror/makehuman/data/$victim"
bad=$(commit_all "one target changed")
if BODYSPACE_MAKEHUMAN_COMMIT=$bad "$fetch" "$tmp/b/makehuman" >"$tmp/bad.log" 2>&1; then
  echo "FAIL: a corrupted file was installed" >&2; fails=$((fails + 1))
else
  cat "$tmp/bad.log"
  check "the corrupted file is refused by name" grep -q "$victim (makehuman/data/$victim in the repository): its checksum is not the manifest's" "$tmp/bad.log"
  check "  ... and nothing is installed" test ! -e "$tmp/b/makehuman"
  check "  ... nor left half-made" test -z "$(find "$tmp/b" -maxdepth 1 -name '.fetch-makehuman.*')"
fi

# 4. A file missing upstream: refused by name.
git -C "$mirror" rm -q "makehuman/data/rigs/default.mhskel"
gone=$(commit_all "skeleton removed")
if BODYSPACE_MAKEHUMAN_COMMIT=$gone "$fetch" "$tmp/c/makehuman" >"$tmp/gone.log" 2>&1; then
  echo "FAIL: a fetch without the skeleton succeeded" >&2; fails=$((fails + 1))
else
  check "a missing file is refused by name" grep -q "makehuman/data/rigs/default.mhskel: not in" "$tmp/gone.log"
  check "  ... and nothing is installed" test ! -e "$tmp/c/makehuman"
fi

# 5. A commit the mirror does not have.
if BODYSPACE_MAKEHUMAN_COMMIT=0123456789abcdef0123456789abcdef01234567 "$fetch" "$tmp/d/makehuman" >"$tmp/nocommit.log" 2>&1; then
  echo "FAIL: a fetch of an unknown commit succeeded" >&2; fails=$((fails + 1))
else
  check "an unknown commit is refused, naming it and the repository" grep -q "could not fetch commit 0123456789abcdef0123456789abcdef01234567 from file://$mirror" "$tmp/nocommit.log"
fi

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed" >&2; exit 1; }
echo "all checks passed"
