# SPDX-License-Identifier: BSD-3-Clause
"""COLMAP end to end: COLMAP's geometric verification against
``epipolar.colmap.verify_database`` on the same raw matches, each followed
by COLMAP's incremental mapper (docs/scale.md).

With pycolmap from the package index: SIFT features and exhaustive matching
without verification into one database; two copies of it; (a)
pycolmap.geometric_verification on one, (b) `epipolar colmap-verify` (--cli) or
epipolar.colmap.verify_database on the other, both with the same thread count; pycolmap.incremental_mapping
on each. It prints, for each: verified pairs, inlier matches, registered
images, 3-D points, mean reprojection error and verification time.

    python bench/python/colmap_e2e.py --images DIR [--threads 2] [--max-features 8192] [--work DIR] [--check]
                                      [--cli build/tools/epipolar]

--check (the ctest / .ci/colmap.sh use): exit 1 unless ours registers
every image COLMAP registers with a mean reprojection error no higher;
the times are printed, not checked (a timing is a benchmark,
not a test). Exit 77 when pycolmap or the images are missing.
"""
from __future__ import annotations

import argparse
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import time

try:
    import pycolmap
except ImportError:
    print("colmap_e2e: pycolmap is not installed: skipped")
    sys.exit(77)

import epipolar
import epipolar.colmap


def prepare(images: str, work: str, threads: int, max_features: int) -> str:
    db = os.path.join(work, "raw.db")
    eo = pycolmap.FeatureExtractionOptions()
    eo.num_threads = threads
    eo.sift.max_num_features = max_features
    t = time.perf_counter()
    pycolmap.extract_features(db, images, extraction_options=eo, device=pycolmap.Device.cpu,
                              camera_mode=pycolmap.CameraMode.SINGLE)
    te = time.perf_counter() - t
    mo = pycolmap.FeatureMatchingOptions()
    mo.num_threads = threads
    mo.skip_geometric_verification = True
    t = time.perf_counter()
    pycolmap.match_exhaustive(db, matching_options=mo, device=pycolmap.Device.cpu)
    print("features %.1f s, exhaustive matching %.1f s (%d threads)" % (te, time.perf_counter() - t, threads))
    return db


def verify_colmap(db: str, threads: int) -> float:
    vo = pycolmap.GeometricVerifierOptions()
    vo.num_threads = threads
    t = time.perf_counter()
    pycolmap.geometric_verification(db, verifier_options=vo)
    return time.perf_counter() - t


def verify_ours(db: str, threads: int, cli: str = "", threshold: float = epipolar.colmap.THRESHOLD) -> float:
    """`epipolar colmap-verify` when the tool is given, else the same in Python."""
    t = time.perf_counter()
    if cli:
        subprocess.run([cli, "colmap-verify", "--quiet", "--threads", str(threads), "--threshold", repr(threshold),
                        db], check=True, stdout=subprocess.DEVNULL)
    else:
        epipolar.colmap.verify_database(db, threads=threads, progress=None, robust_threshold=threshold)
    return time.perf_counter() - t


def geometry_stats(db: str):
    con = sqlite3.connect(db)
    rows = [r[0] for r in con.execute("SELECT rows FROM two_view_geometries WHERE config > 1 AND rows >= 15")]
    con.close()
    return len(rows), sum(rows)


def mapper(db: str, images: str, out: str, threads: int):
    opts = pycolmap.IncrementalPipelineOptions()
    opts.num_threads = threads
    opts.min_model_size = 3
    opts.random_seed = 0
    os.makedirs(out, exist_ok=True)
    recs = pycolmap.incremental_mapping(db, images, out, options=opts)
    if not recs:
        return set(), 0, float("nan")
    rec = max(recs.values(), key=lambda r: r.num_reg_images())
    names = {rec.images[i].name for i in rec.reg_image_ids()}
    return names, rec.num_points3D(), rec.compute_mean_reprojection_error()


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--images", required=True)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--max-features", type=int, default=8192)
    p.add_argument("--work", default=None)
    p.add_argument("--check", action="store_true")
    p.add_argument("--threshold", type=float, default=epipolar.colmap.THRESHOLD, help="ours, px (default 2)")
    p.add_argument("--raw", default="", help="reuse the unverified database of an earlier run (its --work/raw.db)")
    p.add_argument("--cli", default="", help="the epipolar tool: verify with `epipolar colmap-verify` (else Python)")
    a = p.parse_args()
    if not os.path.isdir(a.images):
        print("colmap_e2e: %s not found: skipped" % a.images)
        return 77
    work = a.work or tempfile.mkdtemp(prefix="epi-colmap-")
    os.makedirs(work, exist_ok=True)
    n_images = len([f for f in os.listdir(a.images) if f.lower().endswith((".jpg", ".jpeg", ".png"))])
    print("colmap_e2e: %s (%d images), pycolmap %s, libepipolar %s, %d threads" %
          (a.images, n_images, pycolmap.__version__, epipolar.library_version, a.threads))
    raw = a.raw or prepare(a.images, work, a.threads, a.max_features)
    rows = {}
    for name in ("COLMAP", "epipolar"):
        db = os.path.join(work, name + ".db")
        shutil.copy(raw, db)
        seconds = verify_colmap(db, a.threads) if name == "COLMAP" else verify_ours(db, a.threads, a.cli, a.threshold)
        pairs, inl = geometry_stats(db)
        reg, npts, err = mapper(db, a.images, os.path.join(work, name + "-sparse"), a.threads)
        rows[name] = (pairs, inl, reg, npts, err, seconds)
    print("%-10s %8s %10s %10s %10s %12s %10s" % ("", "pairs", "inliers", "registered", "3-D points", "reproj (px)",
                                               "verify (s)"))
    for name, (pairs, inl, reg, npts, err, seconds) in rows.items():
        print("%-10s %8d %10d %7d/%-2d %10d %12.4f %10.3f" % (name, pairs, inl, len(reg), n_images, npts, err, seconds))
    c, o = rows["COLMAP"], rows["epipolar"]
    print("verification time ratio epipolar / COLMAP: %.2f" % (o[5] / c[5]))
    missing = sorted(c[2] - o[2])
    ok = not missing and o[4] <= c[4]
    print("ours registers every image COLMAP registers: %s%s; reprojection error no higher: %s" %
          ("yes" if not missing else "NO", "" if not missing else " (missing %s)" % missing,
           "yes" if o[4] <= c[4] else "NO"))
    if a.work is None:
        shutil.rmtree(work, ignore_errors=True)
    return 0 if ok or not a.check else 1


if __name__ == "__main__":
    sys.exit(main())
