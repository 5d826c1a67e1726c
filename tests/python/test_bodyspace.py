"""`import bodyspace` in Debian's python3, against a database the bodyspace program made.

Run by CTest: python3 -m pytest tests/python, with the module on PYTHONPATH and the program
in BODYSPACE_CLI.
"""
import os
import subprocess

import numpy as np
import pytest

import bodyspace

CLI = os.environ["BODYSPACE_CLI"]


def cli(*args):
    subprocess.run([CLI, "-q", *args], check=True, capture_output=True)


@pytest.fixture(scope="session")
def db_path(tmp_path_factory):
    d = tmp_path_factory.mktemp("db")
    cli("makehuman", "-n", "8", "--seed", "5", "--no-table", "-o", str(d / "pop"))
    cli("import", str(d / "x.bodydb"), "--create", "--manifest", str(d / "pop" / "manifest.csv"))
    cli("query", str(d / "x.bodydb"),
        "CREATE MODEL everyone OPTIONS (components = 4, features = (height_m, weight_kg)) AS SELECT * FROM bodies")
    return str(d / "x.bodydb")


@pytest.fixture
def db(db_path):
    return bodyspace.open(db_path)


def test_bodies_are_one_array_with_their_demographics(db):
    bodies, records = db.bodies()
    assert bodies.shape == (8, 13380, 3) and bodies.dtype == np.float64
    assert [r["subject"] for r in records] == sorted(r["subject"] for r in records)
    # MakeHuman's recorded height is the body's height: the array is the body.
    stature = bodies[:, :, 1].max(axis=1) - bodies[:, :, 1].min(axis=1)
    assert np.allclose(stature, [r["height_m"] for r in records], atol=1e-3)
    assert {r["sex"] for r in records} <= {"F", "M"}


def test_where_filters_on_the_bodies_view(db):
    _, everyone = db.bodies()
    middle = float(np.median([r["height_m"] for r in everyone]))
    bodies, records = db.bodies(f"height_m > {middle!r}")
    assert 0 < len(records) < len(everyone) and len(records) == bodies.shape[0]
    assert all(r["height_m"] > middle for r in records)
    one = db.body(records[0]["subject"])
    assert np.array_equal(one, bodies[0])


def test_query_gives_columns_and_meshes(db):
    r = db.query("SELECT subject, stature(mesh) AS stature, mesh FROM bodies ORDER BY subject")
    assert r["mesh"].shape == (8, 13380, 3)
    mesh_stature = r["mesh"][:, :, 1].max(axis=1) - r["mesh"][:, :, 1].min(axis=1)
    assert np.allclose(mesh_stature, r["stature"], atol=1e-12)


def test_model_arrays(db):
    m = db.model("everyone")
    k = m["variances"].shape[0]
    assert m["mean"].shape == (13380, 3) and m["components"].shape == (k, 13380, 3) and k == 4
    flat = m["components"].reshape(k, -1)
    assert np.allclose(flat @ flat.T, np.eye(k), atol=1e-9)  # orthonormal components
    assert np.all(np.diff(m["variances"]) <= 0)
    assert m["features"] == ["height_m", "weight_kg"] and m["feature_map"].shape == (k, 3)
    # The bodies' own weights: projecting and rebuilding a member recovers it as far as k allow.
    bodies, _ = db.bodies()
    w = (bodies - m["mean"]).reshape(8, -1) @ flat.T
    rebuilt = m["mean"] + np.tensordot(w, m["components"], axes=1)
    assert np.sqrt(((rebuilt - bodies) ** 2).sum(-1)).mean() < np.sqrt(((m["mean"] - bodies) ** 2).sum(-1)).mean()


def test_synthesize_as_the_query_language_does(db):
    a = db.synthesize("everyone", 5, seed=7)
    assert a.shape == (5, 13380, 3)
    assert np.array_equal(a, db.synthesize("everyone", 5, seed=7))  # seeded
    same = db.query("SELECT mesh FROM synthesize('everyone', 5, 7)")["mesh"]
    assert np.array_equal(a, same)
    tall = db.synthesize("everyone", 3, seed=2, height_m=1.85, weight_kg=80)
    assert np.all(tall[:, :, 1].max(axis=1) - tall[:, :, 1].min(axis=1) > 1.7)


def test_measure_is_the_stored_measurements(db):
    bodies, records = db.bodies()
    stored = db.query("SELECT waist_girth_m, crotch_height_m FROM bodies ORDER BY subject")
    got = db.measure(bodies[0])
    assert len(got) == 26
    assert got["waist_girth"] == pytest.approx(stored["waist_girth_m"][0], abs=1e-12)
    assert got["crotch_height"] == pytest.approx(stored["crotch_height_m"][0], abs=1e-12)


def test_template(db):
    t = db.template()
    assert t["positions"].shape == (13380, 3) and t["triangles"].shape[1] == 3
    assert t["triangles"].max() == 13379
    assert "sellion" in t["landmarks"] and 0 <= t["landmarks"]["sellion"] < 13380
    assert len(t["joints"]) == len(t["parents"]) and t["parents"][0] == -1


def test_errors_are_bodyspace_errors_with_their_messages(db, tmp_path):
    with pytest.raises(bodyspace.Error, match="no such database"):
        bodyspace.open(str(tmp_path / "missing.bodydb"))
    with pytest.raises(bodyspace.Error, match="no model named 'nobody'"):
        db.model("nobody")
    with pytest.raises(bodyspace.Error, match="nope"):
        db.bodies("nope > 1")
    with pytest.raises(bodyspace.Error, match="no subject 'x'"):
        db.body("x")
    with pytest.raises(bodyspace.Error, match="weight_kg"):
        db.synthesize("everyone", 2, height_m=1.8)
    with pytest.raises(bodyspace.Error, match="statements that change the database are not allowed here"):
        db.query("DELETE FROM subjects")
    with pytest.raises(bodyspace.Error, match=r"\(n, 3\)"):
        db.measure(np.zeros((5, 2)))
    with pytest.raises(bodyspace.Error, match="13380"):
        db.measure(np.zeros((5, 3)))


def test_the_worked_analysis_in_docs_python_md_writes_its_png(db_path, tmp_path):
    doc = open(os.path.join(os.environ["BODYSPACE_SOURCE_DIR"], "docs", "python.md")).read()
    example = doc.split("## A worked analysis", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    assert 15 <= len(example.strip().splitlines()) <= 30
    script = tmp_path / "example.py"
    script.write_text(example.replace('"survey.bodydb"', repr(db_path)))
    subprocess.run(["/usr/bin/python3", str(script)], cwd=tmp_path, check=True,
                   env={**os.environ, "MPLBACKEND": "Agg"})
    png = (tmp_path / "pc1_stature.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 5000


@pytest.fixture(scope="session")
def scan(db_path, tmp_path_factory):
    d = tmp_path_factory.mktemp("scan")
    cli("makehuman", "-n", "1", "--seed", "79", "--no-table", "-o", str(d / "held"))
    cli("scan-sim", str(d / "held" / "bodies" / "mh79_0001.ply"), "-o", str(d / "scan"))
    return d


def read_ply_vertices(path):
    # The truth's vertices, from its binary PLY.
    raw = open(path, "rb").read()
    head, body = raw.split(b"end_header\n", 1)
    n = int(next(l.split()[2] for l in head.split(b"\n") if l.startswith(b"element vertex")))
    props = [l.split()[-1] for l in head.split(b"\n") if l.startswith(b"property") and b"list" not in l]
    assert b"ascii" not in head and all(b"float" in l or b"double" in l
                                        for l in head.split(b"\n") if l.startswith(b"property") and b"list" not in l)
    dtype = np.float64 if b"double" in head else np.float32
    return np.frombuffer(body, dtype=dtype, count=n * len(props)).reshape(n, len(props))[:, :3].astype(np.float64)


def test_fit_a_scan_from_a_file_and_from_arrays(db, scan):
    truth = read_ply_vertices(scan / "held" / "bodies" / "mh79_0001.ply")[:13380]
    r = db.fit(str(scan / "scan" / "scan.ply"), markers=str(scan / "scan" / "markers.csv"))
    assert r["positions"].shape == (13380, 3) and r["summary"]["markers_used"] > 10
    error = np.linalg.norm(r["positions"] - truth, axis=1)
    assert np.median(error) < 0.012  # the registration's accuracy on a virtual scan (docs/registration.md)
    # The same scan as arrays, its markers as a dict: the same fit.
    import csv as csvmod
    markers = {row["name"]: (float(row["x"]), float(row["y"]), float(row["z"])) for row in csvmod.DictReader(open(scan / "scan" / "markers.csv"))}
    raw = open(scan / "scan" / "scan.ply", "rb").read()
    head, body = raw.split(b"end_header\n", 1)
    n = int(next(l.split()[2] for l in head.split(b"\n") if l.startswith(b"element vertex")))
    f = int(next(l.split()[2] for l in head.split(b"\n") if l.startswith(b"element face")))
    # x y z nx ny nz quality (float32), red green blue (uint8); faces: uchar count, 3 int32
    vertex = np.dtype([("p", "<f4", 7), ("c", "u1", 3)])
    v = np.frombuffer(body, dtype=vertex, count=n)
    faces = np.frombuffer(body, dtype=np.dtype([("k", "u1"), ("i", "<i4", 3)]), count=f, offset=n * vertex.itemsize)
    again = db.fit(v["p"][:, :3].astype(np.float64), triangles=faces["i"], markers=markers, confidence=v["p"][:, 6])
    assert np.abs(again["positions"] - r["positions"]).max() < 1e-6
    with pytest.raises(bodyspace.Error, match="triangles"):
        db.fit(v["p"][:, :3].astype(np.float64))
    with pytest.raises(bodyspace.Error, match="nowhere_marker"):
        db.fit(str(scan / "scan" / "scan.ply"), markers={**markers, "nowhere_marker": (0, 0, 0)})


def test_edit_fit_markers_fit_scan_and_build(db, scan):
    subject = db.bodies()[1][0]["subject"]
    edited = db.edit("everyone", subject, height_m=0.05, weight_kg=0)
    assert len(edited) == 1 and edited[0]["subject"] == subject
    grown = edited[0]["mesh"][:, 1].ptp() - edited[0]["original"][:, 1].ptp()
    # 5 cm taller: docs/performance.md's +5 cm edits move stature by 4.95-5.06 cm (this
    # fixture's 8 bodies give 5.00-5.05).
    assert 0.0495 < grown < 0.0506
    m = db.fit_markers("everyone", str(scan / "scan" / "markers.csv"))
    # The 116 markers' residual on this 4-component model of 8 people: 9.8 mm when written.
    assert m["mesh"].shape == (13380, 3) and m["rms_mm"] < 11
    s = db.fit_scan("everyone", str(scan / "scan" / "scan.ply"), refine=False)
    assert s["mesh"].shape == (13380, 3) and s["refined"] == 0
    summary = db.build_model("tall", where="height_m > 1.7", components=2)
    assert summary["model"] == "tall" and summary["components"] == 2
    assert db.model("tall")["components"].shape[0] == 2


def test_a_subjects_scan(scan, tmp_path):
    manifest = tmp_path / "scans.csv"
    manifest.write_text("subject,sex,age_years,height_m,weight_kg,scan,markers\n"
                        f"s79,M,30,1.759,80,{scan / 'scan' / 'scan.ply'},{scan / 'scan' / 'markers.csv'}\n")
    cli("import", str(tmp_path / "s.bodydb"), "--create", "--manifest", str(manifest))
    db = bodyspace.open(str(tmp_path / "s.bodydb"))
    s = db.scan("s79")
    assert s["source_path"].endswith("scan.ply") and len(s["markers"]) > 10
    assert s["vertices"].shape[1] == 3 and s["vertices"].shape[0] > 10000 and s["triangles"].max() < s["vertices"].shape[0]
    assert db.body("s79").shape == (13380, 3)
    with pytest.raises(bodyspace.Error, match="no scan of subject 'nobody'"):
        db.scan("nobody")
