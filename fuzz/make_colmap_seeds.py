# SPDX-License-Identifier: BSD-3-Clause
"""Seeds of the colmap_db fuzz target (fuzz/corpora/colmap_db/): small COLMAP
databases (512-byte pages), valid and with the hostile edits of
bindings/python/tests/test_colmap.py, prefixed with the mode byte 0, and a
few keypoint (1) and match (2) blobs.

    python3 fuzz/make_colmap_seeds.py fuzz/corpora/colmap_db
"""
import os
import sqlite3
import struct
import sys
import tempfile

import numpy as np

SCHEMA = """
CREATE TABLE cameras (camera_id INTEGER PRIMARY KEY, model INTEGER, width INTEGER, height INTEGER, params BLOB,
  prior_focal_length INTEGER);
CREATE TABLE images (image_id INTEGER PRIMARY KEY, name TEXT, camera_id INTEGER);
CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY, rows INTEGER, cols INTEGER, data BLOB);
CREATE TABLE matches (pair_id INTEGER PRIMARY KEY, rows INTEGER, cols INTEGER, data BLOB);
CREATE TABLE two_view_geometries (pair_id INTEGER PRIMARY KEY, rows INTEGER, cols INTEGER, data BLOB,
  config INTEGER, F BLOB, E BLOB, H BLOB);
"""
EDITS = {
    "valid": None,
    "short_keypoints": "UPDATE keypoints SET data = substr(data, 1, 10) WHERE image_id = 2",
    "huge_rows": "UPDATE matches SET rows = 1099511627776",
    "index_beyond": "UPDATE matches SET data = CAST(x'FFFFFF7F00000000' || substr(data, 9) AS BLOB)",
    "text_blob": "UPDATE keypoints SET data = 'text' WHERE image_id = 1",
    "no_table": "DROP TABLE two_view_geometries",
    "verified": "INSERT INTO two_view_geometries VALUES (2147483650, 0, 2, NULL, 1, NULL, NULL, NULL)",
}


def database(edit):
    fd, path = tempfile.mkstemp()
    os.close(fd)
    os.remove(path)
    con = sqlite3.connect(path)
    con.execute("PRAGMA page_size = 512")
    con.executescript(SCHEMA)
    rng = np.random.default_rng(1)
    n = 12
    for i in (1, 2):
        con.execute("INSERT INTO images VALUES (?, ?, 1)", (i, "%d.jpg" % i))
        kp = rng.uniform(0, 100, (n, 2)).astype("<f4")
        con.execute("INSERT INTO keypoints VALUES (?, ?, 2, ?)", (i, n, kp.tobytes()))
    m = np.column_stack([np.arange(n), rng.permutation(n)]).astype("<u4")
    con.execute("INSERT INTO matches VALUES (2147483649, ?, 2, ?)", (n, m.tobytes()))
    if edit:
        con.execute(edit)
    con.commit()
    con.execute("VACUUM")
    con.close()
    with open(path, "rb") as f:
        data = f.read()
    os.remove(path)
    return data


def main(out):
    os.makedirs(out, exist_ok=True)
    for name, edit in EDITS.items():
        with open(os.path.join(out, "db_" + name), "wb") as f:
            f.write(b"\x00" + database(edit))
    kp = np.array([[1.5, 2.5], [3.0, 4.0]], dtype="<f4").tobytes()
    blobs = {
        "kp_valid": b"\x01" + struct.pack("<ii", 2, 2) + kp,
        "kp_short": b"\x01" + struct.pack("<ii", 3, 2) + kp,
        "kp_nan": b"\x01" + struct.pack("<ii", 1, 2) + struct.pack("<ff", float("nan"), 0.0),
        "m_valid": b"\x02" + struct.pack("<iiII", 2, 2, 3, 3) + struct.pack("<4I", 0, 1, 2, 0),
        "m_beyond": b"\x02" + struct.pack("<iiII", 1, 2, 3, 3) + struct.pack("<2I", 0, 7),
        "m_negative": b"\x02" + struct.pack("<iiII", -1, 2, 3, 3),
    }
    for name, data in blobs.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main(sys.argv[1])
