# SPDX-License-Identifier: BSD-3-Clause
"""epipolar.colmap with calibrated cameras and planar scenes: E and
CALIBRATED where the cameras have a prior focal length, H and
PLANAR_OR_PANORAMIC / PLANAR / PANORAMIC where Torr's GRIC prefers H, and
the camera rows checked as hostile input."""
from __future__ import annotations

import os
import shutil
import sqlite3
import struct
import subprocess

import numpy as np
import pytest

from scenes import make_scene, rotation

colmap = pytest.importorskip("epipolar.colmap")

SCHEMA = """
CREATE TABLE cameras (camera_id INTEGER PRIMARY KEY, model INTEGER NOT NULL, width INTEGER NOT NULL,
  height INTEGER NOT NULL, params BLOB, prior_focal_length INTEGER NOT NULL);
CREATE TABLE images (image_id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, camera_id INTEGER NOT NULL);
CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY, rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE matches (pair_id INTEGER PRIMARY KEY, rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE two_view_geometries (pair_id INTEGER PRIMARY KEY, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB, config INTEGER NOT NULL, F BLOB, E BLOB, H BLOB, qvec BLOB, tvec BLOB);
"""


def two_view_db(path, scene, calibrated, outliers=0.2, seed=1):
    """One pair: the scene's two views, 20% mismatches; camera PINHOLE
    (800, 800, 320, 240) with or without a prior focal length."""
    rng = np.random.default_rng(seed)
    n = scene.x1.shape[0]
    con = sqlite3.connect(path)
    con.executescript(SCHEMA)
    con.execute("INSERT INTO cameras VALUES (1, 1, 640, 480, ?, ?)",
                (struct.pack("<4d", 800.0, 800.0, 320.0, 240.0), 1 if calibrated else 0))
    for i, xy in ((1, scene.x1), (2, scene.x2)):
        con.execute("INSERT INTO images VALUES (?, ?, 1)", (i, "%d.jpg" % i))
        con.execute("INSERT INTO keypoints VALUES (?, ?, 2, ?)", (i, n, np.asarray(xy, dtype="<f4").tobytes()))
    m2 = np.arange(n)
    bad = rng.random(n) < outliers
    m2[bad] = rng.integers(0, n, int(bad.sum()))
    m = np.column_stack([np.arange(n), m2]).astype("<u4")
    con.execute("INSERT INTO matches VALUES (?, ?, 2, ?)", (colmap.image_ids_to_pair_id(1, 2), n, m.tobytes()))
    con.commit()
    con.close()
    return ~bad | (m2 == np.arange(n))


def row(path):
    con = sqlite3.connect(path)
    r = con.execute("SELECT rows, data, config, F, E, H FROM two_view_geometries").fetchone()
    con.close()
    return r


def mat(blob):
    return None if blob is None else np.frombuffer(blob, dtype="<f8").reshape(3, 3)


def test_calibrated_pair_gets_e(tmp_path):
    path = str(tmp_path / "cal.db")
    s = make_scene(n=200, noise=0.5, seed=3)
    good = two_view_db(path, s, calibrated=True)
    report = colmap.verify_database(path, progress=None)
    nrows, data, config, F, E, H = row(path)
    assert config == colmap.CONFIG_CALIBRATED and report.configs == {colmap.CONFIG_CALIBRATED: 1}
    K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
    Em, Fm = mat(E), mat(F)
    # F = K^-T E K^-1 (up to scale) and the true F
    Fe = np.linalg.inv(K).T @ Em @ np.linalg.inv(K)
    Fe /= np.linalg.norm(Fe)
    assert min(np.linalg.norm(Fe - Fm), np.linalg.norm(Fe + Fm)) < 1e-9
    assert min(np.linalg.norm(Fm - s.F), np.linalg.norm(Fm + s.F)) < 0.02
    inl = np.frombuffer(data, dtype="<u4").reshape(nrows, 2)
    assert nrows >= 0.9 * good.sum() and good[inl[:, 0]].mean() > 0.98


def test_uncalibrated_pair_gets_f(tmp_path):
    path = str(tmp_path / "uncal.db")
    two_view_db(path, make_scene(n=200, noise=0.5, seed=3), calibrated=False)
    colmap.verify_database(path, progress=None)
    _, _, config, F, E, _ = row(path)
    assert config == colmap.CONFIG_UNCALIBRATED and E is None and len(F) == 72


@pytest.mark.parametrize("calibrated, expected", [(False, 6), (True, 4)])
def test_planar_scene_gets_h(tmp_path, calibrated, expected):
    path = str(tmp_path / "plane.db")
    s = make_scene(n=200, noise=0.5, seed=4, planar=True)
    good = two_view_db(path, s, calibrated=calibrated)
    colmap.verify_database(path, progress=None)
    nrows, data, config, F, E, H = row(path)
    assert config == expected
    Hm = mat(H)
    inl = np.frombuffer(data, dtype="<u4").reshape(nrows, 2)
    x1 = np.column_stack([s.x1[inl[:, 0]], np.ones(nrows)])
    y = x1 @ Hm.T
    err = np.linalg.norm(y[:, :2] / y[:, 2:] - s.x2[inl[:, 1]], axis=1)
    assert nrows >= 0.9 * good.sum() and np.median(err) < 1.5


def test_pure_rotation_is_panoramic(tmp_path):
    path = str(tmp_path / "rot.db")
    s = make_scene(n=200, noise=0.5, seed=5, R=rotation([0.1, 1.0, 0.2], 15.0), baseline=1e-9)
    two_view_db(path, s, calibrated=True)
    colmap.verify_database(path, progress=None)
    _, _, config, _, _, H = row(path)
    assert config == colmap.CONFIG_PANORAMIC and len(H) == 72


@pytest.mark.parametrize("params, prior, word", [
    (struct.pack("<3d", 800.0, 320.0, 240.0), 1, "params"),              # PINHOLE needs 4
    (struct.pack("<4d", float("nan"), 800.0, 320.0, 240.0), 1, "focal"),
    (struct.pack("<4d", -800.0, 800.0, 320.0, 240.0), 1, "focal"),
    (struct.pack("<4d", 800.0, 800.0, float("inf"), 240.0), 1, "principal"),
])
def test_hostile_camera_rows(tmp_path, params, prior, word):
    path = str(tmp_path / "bad.db")
    two_view_db(path, make_scene(n=60, seed=3), calibrated=True)
    con = sqlite3.connect(path)
    con.execute("UPDATE cameras SET params = ?, prior_focal_length = ?", (params, prior))
    con.commit()
    con.close()
    with open(path, "rb") as f:
        before = f.read()
    with pytest.raises(colmap.ColmapDatabaseError, match=word):
        colmap.verify_database(path, progress=None)
    with open(path, "rb") as f:
        assert f.read() == before


def test_unknown_model_or_no_prior_is_uncalibrated(tmp_path):
    path = str(tmp_path / "unk.db")
    two_view_db(path, make_scene(n=200, noise=0.5, seed=3), calibrated=True)
    con = sqlite3.connect(path)
    con.execute("UPDATE cameras SET model = 11, params = x'00'")  # a fisheye model, any params
    con.commit()
    con.close()
    colmap.verify_database(path, progress=None)
    assert row(path)[2] == colmap.CONFIG_UNCALIBRATED


def _cli() -> str:
    """The epipolar tool of this build (ctest runs pytest in build/bindings/python), or $EPIPOLAR_CLI."""
    return os.environ.get("EPIPOLAR_CLI", os.path.join(os.getcwd(), "..", "..", "tools", "epipolar"))


@pytest.mark.parametrize("planar, calibrated", [(False, False), (False, True), (True, False), (True, True)])
def test_same_rows_as_the_c_tool(tmp_path, planar, calibrated):
    exe = _cli()
    if not os.access(exe, os.X_OK):
        pytest.skip("no epipolar tool at %s" % exe)
    a, b = str(tmp_path / "py.db"), str(tmp_path / "c.db")
    two_view_db(a, make_scene(n=150, noise=0.5, seed=6, planar=planar), calibrated=calibrated)
    shutil.copy(a, b)
    colmap.verify_database(a, progress=None)
    subprocess.run([exe, "colmap-verify", "--quiet", b], check=True, stdout=subprocess.DEVNULL)
    q = "SELECT * FROM two_view_geometries ORDER BY pair_id"
    assert sqlite3.connect(a).execute(q).fetchall() == sqlite3.connect(b).execute(q).fetchall()
