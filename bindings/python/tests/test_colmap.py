# SPDX-License-Identifier: BSD-3-Clause
"""epipolar.colmap on synthetic COLMAP databases (sqlite3 only, no pycolmap):
the rows it writes, resumption, and hostile databases, which must be left
unchanged byte for byte with a clear ColmapDatabaseError."""
from __future__ import annotations

import hashlib
import os
import sqlite3
import stat

import numpy as np
import pytest

import epipolar
from scenes import epipolar_residuals, make_scene

colmap = pytest.importorskip("epipolar.colmap")

SCHEMA = """
CREATE TABLE cameras (camera_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, model INTEGER NOT NULL,
  width INTEGER NOT NULL, height INTEGER NOT NULL, params BLOB, prior_focal_length INTEGER NOT NULL);
CREATE TABLE images (image_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, name TEXT NOT NULL UNIQUE,
  camera_id INTEGER NOT NULL);
CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE matches (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE two_view_geometries (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB, config INTEGER NOT NULL, F BLOB, E BLOB, H BLOB, qvec BLOB, tvec BLOB);
"""


def make_db(path: str, n_images: int = 3, n: int = 150) -> dict:
    """Images seeing one random scene from different poses; raw matches
    with 30% mismatches. Returns the true F of each pair_id."""
    con = sqlite3.connect(path)
    con.executescript(SCHEMA)
    con.execute("INSERT INTO cameras VALUES (1, 2, 640, 480, ?, 0)", (np.zeros(4).tobytes(),))
    rng = np.random.default_rng(0)
    pts = []
    for i in range(n_images):
        s = make_scene(n=n, noise=0.5, seed=0, t=[-1.0 - 0.3 * i, 0.1 * i, 0.2])  # one X
        pts.append((s.x1, s.x2))
    # image 1 is camera 1 of every scene; image i+1 camera 2 of scene i: pairs (1, i+1) share points
    kp = {1: pts[0][0]}
    for i in range(1, n_images):
        kp[i + 1] = pts[i][1]
    for image_id, xy in kp.items():
        con.execute("INSERT INTO images VALUES (?, ?, 1)", (image_id, "%03d.jpg" % image_id))
        data = np.column_stack([xy, np.ones((n, 4))]).astype("<f4")
        con.execute("INSERT INTO keypoints VALUES (?, ?, 6, ?)", (image_id, n, data.tobytes()))
    truth = {}
    for i in range(2, n_images + 1):
        idx = np.arange(n)
        m2 = idx.copy()
        bad = rng.random(n) < 0.3
        m2[bad] = rng.integers(0, n, int(bad.sum()))
        m = np.column_stack([idx, m2]).astype("<u4")
        pid = colmap.image_ids_to_pair_id(1, i)
        con.execute("INSERT INTO matches VALUES (?, ?, 2, ?)", (pid, n, m.tobytes()))
        truth[pid] = (i, m, ~bad)
    con.commit()
    con.close()
    return {"kp": kp, "pairs": truth}


def digest(path: str) -> str:
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


@pytest.fixture
def db(tmp_path):
    path = str(tmp_path / "database.db")
    info = make_db(path)
    return path, info


def test_writes_colmap_rows(db):
    path, info = db
    report = colmap.verify_database(path, threads=2, progress=None)
    assert report.pairs == 2 and report.verified == 2 and report.rejected == 0
    con = sqlite3.connect(path)
    rows = con.execute("SELECT pair_id, rows, cols, data, config, F, E, H FROM two_view_geometries").fetchall()
    assert len(rows) == 2
    for pid, nrows, cols, data, config, F, E, H in rows:
        i2, m, good = info["pairs"][pid]
        assert config == colmap.CONFIG_UNCALIBRATED and cols == 2 and E is None and (H is None or len(H) == 72)
        inl = np.frombuffer(data, dtype="<u4").reshape(nrows, 2)
        Fm = np.frombuffer(F, dtype="<f8").reshape(3, 3)
        # the inliers are matches of the raw set, nearly all of them true ones, on F
        raw = {tuple(r) for r in m.tolist()}
        assert all(tuple(r) in raw for r in inl.tolist())
        assert nrows >= 0.9 * good.sum()
        x1 = info["kp"][1][inl[:, 0]]
        x2 = info["kp"][i2][inl[:, 1]]
        d = np.abs(epipolar.sampson_errors(Fm, x1, x2)) ** 0.5
        assert d.max() <= 3.0
    assert report.inlier_matches == sum(r[1] for r in rows)


def test_resumes_and_overwrites(db):
    path, _ = db
    colmap.verify_database(path, progress=None)
    before = digest(path)
    again = colmap.verify_database(path, progress=None)
    assert again.skipped == 2 and again.verified == 0
    assert digest(path) == before
    over = colmap.verify_database(path, overwrite=True, progress=None)
    assert over.verified == 2


def test_same_rows_for_any_thread_count(db, tmp_path):
    path, _ = db
    other = str(tmp_path / "copy.db")
    with open(path, "rb") as f, open(other, "wb") as g:
        g.write(f.read())
    colmap.verify_database(path, threads=1, progress=None)
    colmap.verify_database(other, threads=2, progress=None, chunk=1)
    q = "SELECT pair_id, rows, data, config, F FROM two_view_geometries ORDER BY pair_id"
    assert sqlite3.connect(path).execute(q).fetchall() == sqlite3.connect(other).execute(q).fetchall()


def test_too_few_inliers_is_degenerate(db):
    path, _ = db
    report = colmap.verify_database(path, min_inliers=10 ** 6, progress=None)
    assert report.rejected == 2
    configs = [r[0] for r in sqlite3.connect(path).execute("SELECT config FROM two_view_geometries")]
    assert configs == [colmap.CONFIG_DEGENERATE] * 2


def corrupt(path: str, sql: str, *args) -> None:
    con = sqlite3.connect(path)
    con.execute(sql, args)
    con.commit()
    con.close()


HOSTILE = {
    "keypoint blob too short": ("UPDATE keypoints SET data = substr(data, 1, 100) WHERE image_id = 2", "bytes"),
    "keypoint rows huge": ("UPDATE keypoints SET rows = 1099511627776 WHERE image_id = 2", "rows"),
    "keypoint cols odd": ("UPDATE keypoints SET cols = 3 WHERE image_id = 1", "cols"),
    "keypoint data not a blob": ("UPDATE keypoints SET data = 'text' WHERE image_id = 1", "BLOB"),
    "match blob too long": ("UPDATE matches SET data = CAST(data || x'00000000' AS BLOB) WHERE pair_id = (SELECT min(pair_id) FROM matches)", "bytes"),
    "match rows negative": ("UPDATE matches SET rows = -5 WHERE pair_id = (SELECT min(pair_id) FROM matches)", "rows"),
    "match cols wrong": ("UPDATE matches SET cols = 3 WHERE pair_id = (SELECT min(pair_id) FROM matches)", "cols"),
    "match index beyond keypoints": ("UPDATE matches SET data = CAST(x'FFFFFF7F00000000' || substr(data, 9) AS BLOB) WHERE pair_id = (SELECT min(pair_id) FROM matches)",
                                     "beyond"),
    "match of an image without keypoints": ("DELETE FROM keypoints WHERE image_id = 3", "keypoints"),
    "missing table": ("DROP TABLE two_view_geometries", "two_view_geometries"),
    "missing column": ("ALTER TABLE matches RENAME COLUMN data TO payload", "data"),
    "keypoints of an unknown image": ("UPDATE keypoints SET image_id = 99 WHERE image_id = 3", "image"),
    "calibrated camera, params blob short": ("UPDATE cameras SET prior_focal_length = 1", "params"),
    "calibrated camera, focal length zero": ("UPDATE cameras SET prior_focal_length = 1, model = 0, params = "
                                             "x'000000000000000000000000000074400000000000006e40'",
                                             "focal"),
    "calibrated camera, model not an integer": ("UPDATE cameras SET model = 'PINHOLE'", "integer"),
}


@pytest.mark.parametrize("case", sorted(HOSTILE))
def test_hostile_database_left_unchanged(db, case):
    path, _ = db
    sql, words = HOSTILE[case]
    corrupt(path, sql)
    before = digest(path)
    with pytest.raises(colmap.ColmapDatabaseError) as e:
        colmap.verify_database(path, progress=None)
    assert words in str(e.value), str(e.value)
    assert digest(path) == before


def test_not_a_database(tmp_path):
    path = str(tmp_path / "junk.db")
    with open(path, "wb") as f:
        f.write(b"this is not sqlite" * 100)
    with pytest.raises(colmap.ColmapDatabaseError, match="not an SQLite database"):
        colmap.verify_database(path, progress=None)
    with pytest.raises(colmap.ColmapDatabaseError, match="no such database"):
        colmap.verify_database(str(tmp_path / "absent.db"), progress=None)
    assert not os.path.exists(tmp_path / "absent.db")


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write read-only files")
def test_read_only(db):
    path, _ = db
    os.chmod(path, stat.S_IRUSR)
    with pytest.raises(colmap.ColmapDatabaseError, match="read-only"):
        colmap.verify_database(path, progress=None)


def test_locked(db):
    path, _ = db
    before = digest(path)
    holder = sqlite3.connect(path, isolation_level=None)
    holder.execute("BEGIN EXCLUSIVE")
    try:
        with pytest.raises(colmap.ColmapDatabaseError, match="locked"):
            colmap.verify_database(path, progress=None, timeout=0.1)
    finally:
        holder.execute("ROLLBACK")
        holder.close()
    assert digest(path) == before


def test_command_line(db, capsys):
    path, _ = db
    assert colmap.main([path, "--threads", "2"]) == 0
    assert "verified 2" in capsys.readouterr().out
    assert colmap.main([path + ".absent"]) == 1
    assert "no such database" in capsys.readouterr().err
