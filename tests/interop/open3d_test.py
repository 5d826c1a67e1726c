#!/usr/bin/python3
"""Open3D (Debian's python3-open3d) reads the PLY files bodyspace writes: a virtual scan with
its colours and confidence, and a fitted body; what it reads is what bodyspace measures.
usage: open3d_test.py BODYSPACE
"""
import csv
import io
import subprocess
import sys
import tempfile

import numpy as np
import open3d as o3d

bodyspace = sys.argv[1]
failures = []


def check(what, ok):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def run(*args):
    return subprocess.run([bodyspace, "-q", *args], check=True, capture_output=True, text=True).stdout


def ply_header(path):
    header = {}
    with open(path, "rb") as f:
        for line in f:
            words = line.decode("ascii").split()
            if words[:1] == ["element"]:
                header[words[1]] = int(words[2])
            if words[:1] == ["property"]:
                header.setdefault("properties", []).append(words[-1])
            if words == ["end_header"]:
                return header


with tempfile.TemporaryDirectory() as d:
    run("makehuman", "-n", "1", "--seed", "6", "--no-table", "-o", d + "/pop")
    run("scan-sim", d + "/pop/bodies/mh6_0001.ply", "--seed", "2", "-o", d + "/scan")
    run("fit", "--scan", d + "/scan/scan.ply", "--markers", d + "/scan/markers.csv", "--out", d + "/fit.ply")

    fit = o3d.io.read_triangle_mesh(d + "/fit.ply")
    header = ply_header(d + "/fit.ply")
    check("the fit: Open3D reads its %d vertices and %d triangles" % (header["vertex"], header["face"]),
          len(fit.vertices) == header["vertex"] == 13380 and len(fit.triangles) == header["face"])
    v = np.asarray(fit.vertices)
    measured = next(csv.DictReader(io.StringIO(run("measure", d + "/fit.ply", "--only", "stature", "--csv"))))
    stature = float([value for key, value in measured.items() if key != "body"][-1])
    check("  ... and its height is the stature bodyspace measures (%.4f m)" % stature, abs((v[:, 1].max() - v[:, 1].min()) - stature) < 5e-5)  # the CSV's 4 decimals
    check("  ... every triangle names vertices it has",
          np.asarray(fit.triangles).max() < len(v) and np.asarray(fit.triangles).min() >= 0)

    scan_header = ply_header(d + "/scan/scan.ply")
    scan = o3d.io.read_triangle_mesh(d + "/scan/scan.ply")
    check("the scan: Open3D reads its %d points" % scan_header["vertex"], len(scan.vertices) == scan_header["vertex"] > 10000)
    colours = np.asarray(scan.vertex_colors)
    check("  ... with their colours (%d distinct)" % len(np.unique(colours.round(3), axis=0)),
          scan.has_vertex_colors() and len(np.unique(colours.round(3), axis=0)) > 1)
    cloud = o3d.t.io.read_point_cloud(d + "/scan/scan.ply")
    has_confidence = "quality" in cloud.point  # the confidence, as MeshLab names it
    check("  ... and their confidence (the PLY property quality)", has_confidence)
    if has_confidence:
        c = cloud.point["quality"].numpy().ravel()
        check("  ... between 0 and 1 (%.2f to %.2f)" % (c.min(), c.max()), len(c) == scan_header["vertex"] and 0 <= c.min() <= c.max() <= 1)

if failures:
    sys.exit("%d check(s) failed" % len(failures))
print("all checks passed")
