# SPDX-License-Identifier: BSD-3-Clause
"""Geometric verification of a COLMAP database (docs/scale.md).

:func:`verify_database` reads the keypoints and raw matches of a COLMAP
database (SQLite, with the standard library's sqlite3), verifies every
pair with robust F (LO-RANSAC and the optimal refit, one
:func:`~epipolar.find_fundamental_many` call per chunk of pairs), with E
where both cameras are calibrated (a prior focal length and a pinhole-type
model: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV; fx, fy, cx,
cy are used, the distortion is ignored), a robust H and Torr's GRIC between
them (``_colmap_pair``), and writes ``two_view_geometries`` in COLMAP's
format: ``config`` (COLMAP's TwoViewGeometry configuration: CALIBRATED = 2,
UNCALIBRATED = 3, PLANAR = 4, PANORAMIC = 5, PLANAR_OR_PANORAMIC = 6 as in
pycolmap.TwoViewGeometryConfiguration,
DEGENERATE = 1 for a pair that failed or kept fewer than ``min_inliers``
matches), ``F``, ``E``, ``H`` (float64 3x3, row-major, x2^T F x1 = 0 in
COLMAP's keypoint coordinates, x2 ~ H x1) and the inlier matches of the
winning model (uint32 pairs of keypoint indices), so that COLMAP's mapper
runs on it unchanged.

The database is hostile input: everything is read and checked (tables and
columns, blob sizes, match indices within the keypoints, counts) before
anything is written, and each chunk is written in one transaction; a
database that fails a check, is read-only or locked is left unchanged with
a :class:`ColmapDatabaseError` that says why. Pairs that already have a
two-view geometry are skipped unless ``overwrite``: an interrupted run
resumes where it stopped.

Command line: ``python -m epipolar.colmap DATABASE.db [--threads N]
[--overwrite]`` (progress on stderr).
"""
from __future__ import annotations

import argparse
import os
import sqlite3
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, TextIO, Tuple

import numpy as np

from ._batch import find_fundamental_many
from ._colmap_pair import PairVerifier, parse_camera
from ._errors import EpipolarError

__all__ = ["ColmapDatabaseError", "VerifyReport", "verify_database", "pair_id_to_image_ids", "image_ids_to_pair_id"]

#: COLMAP's pair_id = image_id1 * MAX_IMAGE_ID + image_id2, image_id1 < image_id2
MAX_IMAGE_ID = 2147483647
#: COLMAP TwoViewGeometry::ConfigurationType values used here
from ._colmap_pair import (CONFIG_CALIBRATED, CONFIG_DEGENERATE, CONFIG_PANORAMIC,  # noqa: E402
                           CONFIG_PLANAR, CONFIG_PLANAR_OR_PANORAMIC, CONFIG_UNCALIBRATED)
#: robust threshold on the Sampson distance, px: the library's 3 px is for a
#: noise of 1 px; COLMAP's SIFT keypoints are more precise, and 2 px gives the
#: mapper cleaner tracks (docs/scale.md); the same default as colmap-verify
THRESHOLD = 2.0
#: refuse counts above this (rows of one keypoint or match blob)
MAX_ROWS = 1 << 26

_REQUIRED = {
    "images": ("image_id", "camera_id"),
    "cameras": ("camera_id", "model", "width", "height", "params", "prior_focal_length"),
    "keypoints": ("image_id", "rows", "cols", "data"),
    "matches": ("pair_id", "rows", "cols", "data"),
    "two_view_geometries": ("pair_id", "rows", "cols", "data", "config", "F", "E", "H"),
}


class ColmapDatabaseError(EpipolarError, ValueError):
    """The database cannot be verified (missing, read-only, locked, or its
    contents are not a valid COLMAP database); it was left unchanged."""


def pair_id_to_image_ids(pair_id: int) -> Tuple[int, int]:
    image_id2 = pair_id % MAX_IMAGE_ID
    return (pair_id - image_id2) // MAX_IMAGE_ID, image_id2


def image_ids_to_pair_id(image_id1: int, image_id2: int) -> int:
    if image_id1 > image_id2:
        image_id1, image_id2 = image_id2, image_id1
    return image_id1 * MAX_IMAGE_ID + image_id2


@dataclass
class VerifyReport:
    """What :func:`verify_database` did."""

    pairs: int = 0            # pairs with raw matches
    skipped: int = 0          # already verified (without overwrite)
    verified: int = 0         # written with a config other than DEGENERATE
    rejected: int = 0         # written with config DEGENERATE (failed, or too few inliers)
    inlier_matches: int = 0   # matches written, over all verified pairs
    seconds: float = 0.0      # wall time of the verification (reading and writing included)
    configs: Dict[int, int] = field(default_factory=dict)  # config -> pairs written with it


def _fail(msg: str) -> None:
    raise ColmapDatabaseError(msg)


def _connect(path: str, timeout: float) -> sqlite3.Connection:
    if not os.path.isfile(path):
        _fail("%s: no such database file" % path)
    if not os.access(path, os.R_OK):
        _fail("%s: not readable" % path)
    if not os.access(path, os.W_OK):
        _fail("%s: read-only: cannot write two_view_geometries" % path)
    try:
        # mode=rw: never create a database where none was
        con = sqlite3.connect("file:%s?mode=rw" % os.path.abspath(path), uri=True, timeout=timeout,
                              isolation_level=None)
        con.execute("SELECT count(*) FROM sqlite_master").fetchone()
    except sqlite3.Error as exc:
        _fail("%s: not an SQLite database or cannot be opened: %s" % (path, exc))
    return con


def _check_schema(con: sqlite3.Connection, path: str) -> None:
    for table, cols in _REQUIRED.items():
        have = {r[1] for r in con.execute("PRAGMA table_info(%s)" % table)}
        if not have:
            _fail("%s: no table %r: not a COLMAP database" % (path, table))
        missing = [c for c in cols if c not in have]
        if missing:
            _fail("%s: table %r lacks the column(s) %s" % (path, table, ", ".join(missing)))


def _int(v: Any, what: str) -> int:
    if not isinstance(v, int) or isinstance(v, bool):
        _fail("%s is %r, not an integer" % (what, v))
    return v


def _blob(v: Any, what: str) -> bytes:
    if v is None:
        return b""
    if not isinstance(v, bytes):
        _fail("%s is a %s, not a BLOB" % (what, type(v).__name__))
    return v


def _read_cameras(con: sqlite3.Connection, kps: Dict[int, np.ndarray]) -> Dict[int, Optional[np.ndarray]]:
    """K of each image with keypoints whose camera is calibrated, else None
    (the checks of colmap-verify: tools/io/colmap_db.c)."""
    out: Dict[int, Optional[np.ndarray]] = {}
    rows = con.execute("SELECT i.image_id, c.camera_id, c.model, c.params, c.prior_focal_length FROM images i "
                       "LEFT JOIN cameras c ON c.camera_id = i.camera_id")
    for image_id, camera_id, model, params, prior in rows:
        if image_id not in kps:
            continue
        out[image_id] = None
        if camera_id is None:
            continue
        what = "camera %r of image %r" % (camera_id, image_id)
        model, prior = _int(model, what), _int(prior, what)
        params = _blob(params, what)
        try:
            out[image_id] = parse_camera(model, params, prior, what)
        except ValueError as exc:
            _fail(str(exc))
    return out


def _read_keypoints(con: sqlite3.Connection) -> Dict[int, np.ndarray]:
    images = {_int(r[0], "images.image_id") for r in con.execute("SELECT image_id FROM images")}
    kps: Dict[int, np.ndarray] = {}
    for image_id, rows, cols, data in con.execute("SELECT image_id, rows, cols, data FROM keypoints"):
        what = "keypoints of image %r" % (image_id,)
        image_id, rows, cols = _int(image_id, what), _int(rows, what + ": rows"), _int(cols, what + ": cols")
        data = _blob(data, what)
        if image_id not in images:
            _fail("%s: no such image" % what)
        if not 0 <= rows <= MAX_ROWS:
            _fail("%s: rows = %d is outside [0, %d]" % (what, rows, MAX_ROWS))
        if rows > 0 and cols not in (2, 4, 6):
            _fail("%s: cols = %d (COLMAP keypoints have 2, 4 or 6 columns)" % (what, cols))
        if len(data) != rows * cols * 4:
            _fail("%s: the blob has %d bytes, %d x %d float32 need %d" % (what, len(data), rows, cols, rows * cols * 4))
        xy = np.frombuffer(data, dtype="<f4").reshape(rows, cols)[:, :2].astype(np.float64) if rows else \
            np.empty((0, 2))
        if not np.all(np.isfinite(xy)):
            _fail("%s: coordinates are not finite" % what)
        kps[image_id] = xy
    return kps


def _read_matches(con: sqlite3.Connection, kps: Dict[int, np.ndarray],
                  done: set) -> Tuple[List[int], List[np.ndarray], int]:
    ids: List[int] = []
    matches: List[np.ndarray] = []
    total = 0
    for pair_id, rows, cols, data in con.execute("SELECT pair_id, rows, cols, data FROM matches ORDER BY pair_id"):
        what = "matches of pair %r" % (pair_id,)
        pair_id, rows, cols = _int(pair_id, what), _int(rows, what + ": rows"), _int(cols, what + ": cols")
        data = _blob(data, what)
        if pair_id < 0:
            _fail("%s: negative pair_id" % what)
        i1, i2 = pair_id_to_image_ids(pair_id)
        if not 0 <= rows <= MAX_ROWS:
            _fail("%s: rows = %d is outside [0, %d]" % (what, rows, MAX_ROWS))
        if rows > 0 and cols != 2:
            _fail("%s: cols = %d, must be 2" % (what, cols))
        if len(data) != rows * cols * 4:
            _fail("%s: the blob has %d bytes, %d x %d uint32 need %d" % (what, len(data), rows, cols, rows * cols * 4))
        total += 1
        if rows == 0:
            continue  # nothing to verify: COLMAP writes no geometry either
        if i1 not in kps or i2 not in kps:
            _fail("%s: images %d and %d must both have keypoints" % (what, i1, i2))
        m = np.frombuffer(data, dtype="<u4").reshape(rows, 2)
        if int(m[:, 0].max()) >= len(kps[i1]) or int(m[:, 1].max()) >= len(kps[i2]):
            _fail("%s: a match index is beyond the keypoints (%d and %d)" % (what, len(kps[i1]), len(kps[i2])))
        if pair_id in done:
            continue
        ids.append(pair_id)
        matches.append(m)
    return ids, matches, total


def _blob64(M: Optional[np.ndarray]) -> Optional[bytes]:
    return None if M is None else np.ascontiguousarray(M, dtype="<f8").tobytes()


def _geometry_row(pair_id: int, m: np.ndarray, g: Any) -> Tuple:
    """The two_view_geometries row of one pair (a _colmap_pair.PairGeometry)."""
    if g.config == CONFIG_DEGENERATE:
        return (pair_id, 0, 2, b"", CONFIG_DEGENERATE, None, None, None)
    inl = np.ascontiguousarray(m[g.mask], dtype="<u4")
    return (pair_id, inl.shape[0], 2, inl.tobytes(), g.config, _blob64(g.F), _blob64(g.E), _blob64(g.H))


def verify_database(path: str, *, threads: Optional[int] = None, overwrite: bool = False, min_inliers: int = 15,
                    chunk: int = 5000, progress: Optional[TextIO] = sys.stderr, timeout: float = 5.0,
                    **options: Any) -> VerifyReport:
    """Verify every matched pair of the COLMAP database at ``path`` in place.

    Args:
        threads: the library's worker count (see find_fundamental_many).
        overwrite: re-verify pairs that already have a two-view geometry.
        min_inliers: fewer inliers make the pair DEGENERATE (COLMAP's
            min_num_inliers, default 15).
        chunk: pairs per find_fundamental_many call and per transaction.
        progress: where progress lines go (None: silent).
        timeout: seconds to wait for a lock held by another connection.
        options: those of find_fundamental; defaults ``robust="lo_ransac"``,
            ``robust_threshold=2.0`` (px).

    Raises:
        ColmapDatabaseError: the database was left unchanged (for a write
            error after earlier chunks were committed, those chunks stay:
            they are complete, verified pairs).
    """
    t0 = time.perf_counter()
    options.setdefault("robust", "lo_ransac")
    options.setdefault("robust_threshold", THRESHOLD)
    report = VerifyReport()
    verifier = PairVerifier(float(options["robust_threshold"]))
    con = _connect(path, timeout)
    try:
        _check_schema(con, path)
        done = set() if overwrite else {r[0] for r in con.execute("SELECT pair_id FROM two_view_geometries")}
        kps = _read_keypoints(con)
        cams = _read_cameras(con, kps)
        ids, matches, report.pairs = _read_matches(con, kps, done)
        report.skipped = sum(1 for _ in done)
        try:  # fail early, before any work, when the file cannot be written
            con.execute("BEGIN IMMEDIATE")
            con.execute("ROLLBACK")
        except sqlite3.Error as exc:
            _fail("%s: cannot write (%s)" % (path, exc))
        for start in range(0, len(ids), max(1, chunk)):
            sel = range(start, min(start + max(1, chunk), len(ids)))
            pairs = []
            for k in sel:
                i1, i2 = pair_id_to_image_ids(ids[k])
                m = matches[k]
                pairs.append((kps[i1][m[:, 0]], kps[i2][m[:, 1]]))
            results = find_fundamental_many(pairs, threads=threads, first_index=start, **options)
            seed = float(options.get("seed", 0))
            rows = []
            for k, r, (x1, x2) in zip(sel, results, pairs):
                i1, i2 = pair_id_to_image_ids(ids[k])
                g = verifier.verify(x1, x2, cams[i1], cams[i2], r, seed + k, min_inliers)
                rows.append(_geometry_row(ids[k], matches[k], g))
            try:
                con.execute("BEGIN IMMEDIATE")
                con.executemany("INSERT OR REPLACE INTO two_view_geometries (pair_id, rows, cols, data, config, F, E, H)"
                                " VALUES (?, ?, ?, ?, ?, ?, ?, ?)", rows)
                con.execute("COMMIT")
            except sqlite3.Error as exc:
                if con.in_transaction:
                    con.execute("ROLLBACK")
                _fail("%s: writing two_view_geometries failed (%s); %d pairs were written before" %
                      (path, exc, report.verified + report.rejected))
            for r in rows:
                if r[4] != CONFIG_DEGENERATE:
                    report.configs[r[4]] = report.configs.get(r[4], 0) + 1
                    report.verified += 1
                    report.inlier_matches += r[1]
                else:
                    report.rejected += 1
            if progress is not None:
                progress.write("colmap-verify: %d/%d pairs, %d verified, %.1f s\n" %
                               (sel.stop, len(ids), report.verified, time.perf_counter() - t0))
                progress.flush()
    except sqlite3.Error as exc:
        raise ColmapDatabaseError("%s: %s" % (path, exc)) from None
    finally:
        con.close()
    report.seconds = time.perf_counter() - t0
    return report


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m epipolar.colmap",
                                description="Verify the raw matches of a COLMAP database with robust F.")
    p.add_argument("database")
    p.add_argument("--threads", type=int, default=None)
    p.add_argument("--overwrite", action="store_true", help="re-verify pairs already verified")
    p.add_argument("--min-inliers", type=int, default=15)
    p.add_argument("--threshold", type=float, default=None, help="robust threshold, px (Sampson distance; 2)")
    a = p.parse_args(argv)
    opts: Dict[str, Any] = {}
    if a.threshold is not None:
        opts["robust_threshold"] = a.threshold
    try:
        r = verify_database(a.database, threads=a.threads, overwrite=a.overwrite, min_inliers=a.min_inliers, **opts)
    except ColmapDatabaseError as exc:
        sys.stderr.write("colmap-verify: %s\n" % exc)
        return 1
    sys.stdout.write("pairs %d, skipped %d, verified %d, rejected %d, inlier matches %d, %.2f s\n" %
                     (r.pairs, r.skipped, r.verified, r.rejected, r.inlier_matches, r.seconds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
