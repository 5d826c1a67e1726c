#!/usr/bin/env bash
# Debian's Blender (3.4) opens the .glb files bodyspace writes (`convert` of a body with a
# texture, `export` of a stored subject) and animates them: tests/interop/blender_inspect.py
# runs inside Blender, headless, and reports; this checks the report against the file itself
# (its accessors), MakeHuman's skeleton and the texture given.
# usage: blender_test.sh BODYSPACE DATA_DIR... (the first that holds MakeHuman's skeleton)
set -euo pipefail
bodyspace=$1
shift
data=
for d in "$@"; do [ -f "$d/rigs/default.mhskel" ] && { data=$d; break; }; done
[ -n "$data" ] || { echo "FAIL: no MakeHuman data in any of $*" >&2; exit 1; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
command -v blender >/dev/null || { echo "FAIL: Blender is not installed (apt-get install blender; ./run interop does)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$bodyspace" -q makehuman -n 2 --seed 4 --no-table -o "$tmp/pop"
"$bodyspace" -q import "$tmp/x.bodydb" --create --manifest "$tmp/pop/manifest.csv" >/dev/null
# A 256 x 128 texture in the template's UV space (a gradient): any PNG will do.
/usr/bin/python3 - "$tmp/texture.png" <<'EOF'
import struct, sys, zlib
w, h = 256, 128
rows = b"".join(b"\0" + bytes(c for x in range(w) for c in (x, y * 2, 128)) for y in range(h))
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                              + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
EOF
"$bodyspace" -q convert "$tmp/pop/bodies/mh4_0001.ply" "$tmp/converted.glb" --texture "$tmp/texture.png"
"$bodyspace" -q export "$tmp/x.bodydb" --subject mh4_0002 --out "$tmp/exported.glb"

fails=0
for glb in converted exported; do
  started=$SECONDS
  blender -b --factory-startup --python-exit-code 1 --python "$here/blender_inspect.py" -- "$tmp/$glb.glb" upperarm01.L \
    >"$tmp/$glb.log" 2>&1 || { tail -30 "$tmp/$glb.log" >&2; echo "FAIL: Blender could not import $glb.glb" >&2; exit 1; }
  grep '^BODYSPACE_REPORT ' "$tmp/$glb.log" | sed 's/^BODYSPACE_REPORT //' >"$tmp/$glb.json"
  echo "== $glb.glb in $(blender -v 2>/dev/null | head -1) ($((SECONDS - started)) s)"
  /usr/bin/python3 - "$tmp/$glb.glb" "$tmp/$glb.json" "$data/rigs/default.mhskel" "$glb" <<'EOF' || fails=$((fails + 1))
import json, struct, sys
glb, report, skeleton, which = sys.argv[1:5]
r = json.load(open(report))
raw = open(glb, "rb").read()
length = struct.unpack_from("<I", raw, 12)[0]
gltf = json.loads(raw[20:20 + length])
prim = gltf["meshes"][0]["primitives"][0]
vertices = gltf["accessors"][prim["attributes"]["POSITION"]]["count"]
triangles = gltf["accessors"][prim["indices"]]["count"] // 3
parents = {name: bone["parent"] or None for name, bone in json.load(open(skeleton))["bones"].items()}
checks = [
    ("the mesh has the file's %d vertices" % vertices, r["vertices"] == vertices),
    ("  ... and its %d triangles" % triangles, r["faces"] == triangles == r["triangles"]),
    ("  ... and one UV layer", len(r["uv_layers"]) == 1),
    ("the armature has MakeHuman's %d bones" % len(parents), r["bones"] == len(parents)),
    ("  ... in MakeHuman's hierarchy", r["parents"] == parents),
    ("a vertex group a bone", r["vertex_groups"] == len(parents)),
    ("every vertex is weighted, the weights summing to 1", r["unweighted"] == 0 and 0.99 < r["weights_sum_min"] <= r["weights_sum_max"] < 1.01),
    ("turning upperarm01.L moves the vertices it and the bones below it weigh (%d of %d)" % (r["moved"], r["weighted_below"]),
     r["weighted_below"] > 1000 and r["moved"] >= 0.95 * r["weighted_below"]),
    ("  ... and no others", r["moved_not_weighted"] == 0),
    # (MakeHuman's arm weights reach a few vertices by the sternum.)
    ("  ... on the left arm's side (%d of them)" % r["moved_on_the_bone_side"], r["moved_on_the_bone_side"] >= 0.99 * r["moved"]),
    ("  ... by up to %.0f cm" % (100 * r["largest_move_m"]), r["largest_move_m"] > 0.1),
]
if which == "converted":
    checks.append(("the texture is the material's image, 256 x 128", any(w == 256 and h == 128 for _, w, h in r["images"]) and r["material_textures"]))
failed = [c for c, ok in checks if not ok]
for c, ok in checks:
    print(("ok: " if ok else "FAIL: ") + c)
if failed:
    print(json.dumps({k: v for k, v in r.items() if k != "parents"}, indent=1), file=sys.stderr)
    sys.exit(1)
EOF
done
# docs/interop.md's script, as it stands there: import, pose, render.
awk '/^```python$/ {on = 1; next} /^```$/ {on = 0} on' "$here/../../docs/interop.md" >"$tmp/pose.py"
if blender -b --factory-startup --python-exit-code 1 --python "$tmp/pose.py" -- "$tmp/converted.glb" "$tmp/posed.png" >"$tmp/pose.log" 2>&1 &&
   head -c 8 "$tmp/posed.png" | grep -q PNG; then
  echo "ok: docs/interop.md's script imports, poses and renders a body"
else
  tail -20 "$tmp/pose.log" >&2; echo "FAIL: docs/interop.md's script" >&2; fails=$((fails + 1))
fi

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed" >&2; exit 1; }
echo "all checks passed"
