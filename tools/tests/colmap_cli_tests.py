# SPDX-License-Identifier: BSD-3-Clause
"""epipolar colmap-verify on synthetic COLMAP databases (ctest cli_colmap_verify;
standard library only): the rows it writes, resumption, and hostile
databases, which must be left byte-identical with exit code 3 and a message
that says why.

    colmap_cli_tests.py --exe build/tools/epipolar --workdir DIR
"""
import argparse
import hashlib
import math
import os
import random
import shutil
import sqlite3
import struct
import subprocess
import sys

SCHEMA = """
CREATE TABLE cameras (camera_id INTEGER PRIMARY KEY, model INTEGER NOT NULL, width INTEGER NOT NULL,
  height INTEGER NOT NULL, params BLOB, prior_focal_length INTEGER NOT NULL);
CREATE TABLE images (image_id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, camera_id INTEGER NOT NULL);
CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY, rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE matches (pair_id INTEGER PRIMARY KEY, rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE two_view_geometries (pair_id INTEGER PRIMARY KEY, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB, config INTEGER NOT NULL, F BLOB, E BLOB, H BLOB, qvec BLOB, tvec BLOB);
"""
MAX_ID = 2147483647
N = 120


def project(X, ang, tx):
    c, s = math.cos(ang), math.sin(ang)
    out = []
    for x, y, z in X:
        xr, zr = c * x + s * z + tx, -s * x + c * z
        out.append((800 * xr / zr + 320, 800 * y / zr + 240))
    return out


def make_db(path):
    rnd = random.Random(5)
    X = [(rnd.uniform(-1.5, 1.5), rnd.uniform(-1.5, 1.5), rnd.uniform(4, 8)) for _ in range(N)]
    views = [project(X, 0.0, 0.0), project(X, 0.15, -1.0), project(X, 0.3, -2.0)]
    con = sqlite3.connect(path)
    con.executescript(SCHEMA)
    con.execute("INSERT INTO cameras VALUES (1, 2, 640, 480, NULL, 0)")
    for i, v in enumerate(views, 1):
        con.execute("INSERT INTO images VALUES (?, ?, 1)", (i, "%d.jpg" % i))
        data = b"".join(struct.pack("<6f", x + rnd.gauss(0, 0.5), y + rnd.gauss(0, 0.5), 1, 0, 0, 1) for x, y in v)
        con.execute("INSERT INTO keypoints VALUES (?, ?, 6, ?)", (i, N, data))
    for a, b in ((1, 2), (1, 3), (2, 3)):
        m = [(k, k if rnd.random() > 0.3 else rnd.randrange(N)) for k in range(N)]
        con.execute("INSERT INTO matches VALUES (?, ?, 2, ?)",
                    (a * MAX_ID + b, N, b"".join(struct.pack("<2I", p, q) for p, q in m)))
    con.commit()
    con.close()


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def run(exe, *args):
    p = subprocess.run([exe, "colmap-verify"] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stdout, p.stderr


def check(cond, msg):
    if not cond:
        print("FAIL: " + msg)
        sys.exit(1)


HOSTILE = {
    "keypoint blob too short": ("UPDATE keypoints SET data = substr(data, 1, 100) WHERE image_id = 2", "bytes"),
    "keypoint rows huge": ("UPDATE keypoints SET rows = 1099511627776 WHERE image_id = 2", "rows"),
    "keypoint cols odd": ("UPDATE keypoints SET cols = 3 WHERE image_id = 1", "cols"),
    "keypoint data text": ("UPDATE keypoints SET data = 'text' WHERE image_id = 1", "BLOB"),
    "match blob too long": ("UPDATE matches SET data = CAST(data || x'00000000' AS BLOB) WHERE pair_id = %d"
                            % (MAX_ID + 2), "bytes"),
    "match rows negative": ("UPDATE matches SET rows = -5 WHERE pair_id = %d" % (MAX_ID + 2), "rows"),
    "match index beyond": ("UPDATE matches SET data = CAST(x'FFFFFF7F00000000' || substr(data, 9) AS BLOB)", "beyond"),
    "image without keypoints": ("DELETE FROM keypoints WHERE image_id = 3", "keypoints"),
    "keypoints of no image": ("UPDATE keypoints SET image_id = 99 WHERE image_id = 3", "image"),
    "missing table": ("DROP TABLE two_view_geometries", "two_view_geometries"),
    "missing column": ("ALTER TABLE matches RENAME COLUMN data TO payload", "data"),
    "rows text": ("UPDATE matches SET rows = 'many' WHERE pair_id = %d" % (MAX_ID + 2), "integer"),
    "camera params short": ("UPDATE cameras SET prior_focal_length = 1", "params"),
    "camera focal NaN": ("UPDATE cameras SET prior_focal_length = 1, model = 1, params = "
                         "x'000000000000f87f000000000000894000000000000074400000000000006e40'", "params"),
    "camera focal negative": ("UPDATE cameras SET prior_focal_length = 1, model = 0, params = "
                              "x'00000000000089c000000000000074400000000000006e40'", "params"),
    "camera model text": ("UPDATE cameras SET model = 'PINHOLE'", "integer"),
}


def calibrated_checks(exe, pristine, w):
    """PINHOLE cameras with a prior focal length: E and CALIBRATED (F = K^-T E K^-1);
    an unknown model with a prior focal length: F as without cameras."""
    path = os.path.join(w, "calibrated.db")
    shutil.copy(pristine, path)
    con = sqlite3.connect(path)
    con.execute("UPDATE cameras SET model = 1, prior_focal_length = 1, params = ?",
                (struct.pack("<4d", 800.0, 800.0, 320.0, 240.0),))
    con.commit()
    con.close()
    rc, out, err = run(exe, path)
    check(rc == 0 and "calibrated 3," in out, "calibrated: rc %d %s %s" % (rc, out, err))
    rows = sqlite3.connect(path).execute("SELECT config, E, F FROM two_view_geometries").fetchall()
    for config, E, F in rows:
        e = struct.unpack("<9d", E)
        f = struct.unpack("<9d", F)
        # F = K^-T E K^-1 for K = [800 0 320; 0 800 240; 0 0 1], up to scale
        ki = [[1 / 800.0, 0, -0.4], [0, 1 / 800.0, -0.3], [0, 0, 1]]
        t = [[sum(e[3 * i + k] * ki[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
        g = [sum(ki[k][i] * t[k][j] for k in range(3)) for i in range(3) for j in range(3)]
        s = math.sqrt(sum(v * v for v in g)) * (1 if g[8] * f[8] > 0 else -1)
        check(config == 2 and max(abs(g[i] / s - f[i]) for i in range(9)) < 1e-9, "E and F: %r" % (rows,))
    con = sqlite3.connect(path)
    con.execute("UPDATE cameras SET model = 11, params = x'00'")
    con.commit()
    con.close()
    rc, out, _ = run(exe, "--overwrite", path)
    check(rc == 0 and "uncalibrated 3," in out, "unknown model: %s" % out)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--exe", required=True)
    p.add_argument("--workdir", required=True)
    a = p.parse_args()
    w = os.path.join(a.workdir, "colmap")
    shutil.rmtree(w, ignore_errors=True)
    os.makedirs(w)
    good = os.path.join(w, "good.db")
    make_db(good)
    pristine = os.path.join(w, "pristine.db")
    shutil.copy(good, pristine)

    rc, out, err = run(a.exe, "--threads", "2", good)
    check(rc == 0 and "verified 3" in out, "first run: rc %d, %s %s" % (rc, out, err))
    check("colmap-verify: 3/3 pairs" in err, "progress on stderr: %r" % err)
    con = sqlite3.connect(good)
    rows = con.execute("SELECT pair_id, rows, cols, length(data), config, length(F), E, length(H) "
                       "FROM two_view_geometries")
    rows = rows.fetchall()
    con.close()
    check(len(rows) == 3, "3 geometries")
    for pid, nrows, cols, nbytes, config, nF, E, H in rows:
        check(config == 3 and cols == 2 and nbytes == 8 * nrows and nF == 72 and E is None and H in (None, 72),
              "row %r" % (rows,))
        check(nrows >= 0.6 * N, "pair %d keeps %d inliers" % (pid, nrows))
    before = digest(good)
    rc, out, _ = run(a.exe, good)
    check(rc == 0 and "skipped 3" in out and digest(good) == before, "resumption: %s" % out)
    q = "SELECT * FROM two_view_geometries ORDER BY pair_id"
    rows2 = sqlite3.connect(good).execute(q).fetchall()
    rc, out, _ = run(a.exe, "--overwrite", "--threads", "1", good)
    check(rc == 0 and "verified 3" in out and sqlite3.connect(good).execute(q).fetchall() == rows2,
          "overwrite on 1 thread gives the same rows: %s" % out)
    rc, out, _ = run(a.exe, "--min-inliers", "100000", "--overwrite", good)
    check(rc == 0 and "rejected 3" in out, "min-inliers: %s" % out)

    for name, (sql, word) in sorted(HOSTILE.items()):
        path = os.path.join(w, "hostile.db")
        shutil.copy(pristine, path)
        con = sqlite3.connect(path)
        con.execute(sql)
        con.commit()
        con.close()
        h = digest(path)
        rc, out, err = run(a.exe, path)
        check(rc == 3 and word in err and "unchanged" in err, "%s: rc %d, %r" % (name, rc, err))
        check(digest(path) == h, "%s: the database was changed" % name)

    calibrated_checks(a.exe, pristine, w)

    junk = os.path.join(w, "junk.db")
    with open(junk, "wb") as f:
        f.write(b"not a database " * 100)
    rc, _, err = run(a.exe, junk)
    check(rc == 3 and "not an SQLite database" in err, "junk: %r" % err)
    rc, _, err = run(a.exe, os.path.join(w, "absent.db"))
    check(rc == 3 and not os.path.exists(os.path.join(w, "absent.db")), "absent: %r" % err)
    locked = os.path.join(w, "locked.db")
    shutil.copy(pristine, locked)
    holder = sqlite3.connect(locked, isolation_level=None)
    holder.execute("BEGIN EXCLUSIVE")
    rc, _, err = run(a.exe, locked)
    holder.execute("ROLLBACK")
    holder.close()
    check(rc == 3 and "locked" in err and digest(locked) == digest(pristine), "locked: rc %d %r" % (rc, err))
    rc, _, err = run(a.exe, "--threads", "9999", good)
    check(rc == 2, "bad --threads: rc %d" % rc)
    rc, _, err = run(a.exe, "--threshold", "0", good)
    check(rc == 2 and "robust_threshold must lie in" in err, "bad --threshold: rc %d %r" % (rc, err))
    print("colmap-verify: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
