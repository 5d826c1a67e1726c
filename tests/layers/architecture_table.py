"""docs/architecture.md's layer table against the build's: the same modules, in the same order.

usage: architecture_table.py DOC SRC_DIR common,mesh,...   (the last: CMake's BODYSPACE_LAYERS)
The build enforces its order (each module compiles against the earlier modules' headers only),
so a table that disagrees with it misleads the next engineer; every folder of src/ is a module
of both.
"""
import os
import re
import sys

doc, src, layers = sys.argv[1], sys.argv[2], sys.argv[3].split(",")
rows = re.findall(r"^\| `([a-z_]+)/` \|", open(doc, encoding="utf-8").read(), re.M)
folders = sorted(d for d in os.listdir(src) if os.path.isdir(os.path.join(src, d)))
failures = []
if rows != layers:
    failures.append(f"the table's order {rows} is not the build's {layers}")
if sorted(layers) != folders:
    failures.append(f"src/ holds {folders}, the build's layers are {sorted(layers)}")
for f in failures:
    print("FAIL:", f)
if failures:
    sys.exit(1)
print(f"ok: {len(rows)} modules, in the build's order: {' < '.join(rows)}")
