# SPDX-License-Identifier: BSD-3-Clause
"""epipolar essential and epipolar homography (ctest cli_essential_homography;
standard library only): the printed E, pose, H, motion from H and inliers on
synthetic scenes, and bad input (wrong K, unknown method, out-of-range value,
too few points, missing file) with its message and exit code.

    estimator_cli_tests.py --exe build/tools/epipolar --workdir DIR
"""
import argparse
import math
import os
import random
import re
import subprocess
import sys

K = (800.0, 780.0, 320.0, 240.0)


def rot(axis, deg):
    n = math.sqrt(sum(a * a for a in axis))
    x, y, z = (a / n for a in axis)
    c, s, C = math.cos(math.radians(deg)), math.sin(math.radians(deg)), 1 - math.cos(math.radians(deg))
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s], [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


R = rot((0.2, 1.0, 0.1), 12.0)
T = (-1.0, 0.1, 0.2)


def project(X):
    return (K[0] * X[0] / X[2] + K[2], K[1] * X[1] / X[2] + K[3])


def view2(X):
    return [sum(R[i][k] * X[k] for k in range(3)) + T[i] for i in range(3)]


def write(path, X, rnd, outliers=0):
    with open(path, "w") as f:
        for i, P in enumerate(X):
            a, b = project(P), project(view2(P))
            if i < outliers:
                b = (rnd.uniform(0, 640), rnd.uniform(0, 480))
            f.write("%.6f %.6f %.6f %.6f\n" % (a[0] + rnd.gauss(0, 0.5), a[1] + rnd.gauss(0, 0.5),
                                               b[0] + rnd.gauss(0, 0.5), b[1] + rnd.gauss(0, 0.5)))


def run(exe, *args):
    p = subprocess.run([exe] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stdout, p.stderr


def check(cond, msg):
    if not cond:
        print("FAIL: " + msg)
        sys.exit(1)


def vector(out, label):
    m = re.search(r"^%s\s+\[([^\]]*)\]" % re.escape(label), out, re.M)
    check(m is not None, "no %s in %r" % (label, out))
    return [float(v) for v in m.group(1).split()]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--exe", required=True)
    p.add_argument("--workdir", required=True)
    a = p.parse_args()
    w = os.path.join(a.workdir, "estimators")
    os.makedirs(w, exist_ok=True)
    rnd = random.Random(3)
    pts = os.path.join(w, "points.txt")
    write(pts, [(rnd.uniform(-1.5, 1.5), rnd.uniform(-1.5, 1.5), rnd.uniform(4, 8)) for _ in range(120)], rnd, 24)
    plane = os.path.join(w, "plane.txt")
    uv = [(rnd.uniform(-1.5, 1.5), rnd.uniform(-1.5, 1.5)) for _ in range(120)]
    write(plane, [(u, v, 6.0 + 0.3 * u - 0.2 * v) for u, v in uv], rnd, 12)
    few = os.path.join(w, "few.txt")
    with open(pts) as f, open(few, "w") as g:
        g.writelines(f.readlines()[30:34])
    kk = "%g,%g,%g,%g" % K

    rc, out, err = run(a.exe, "essential", "--K1", kk, "--threshold", "2", "--inliers", os.path.join(w, "m.txt"), pts)
    check(rc == 0, "essential: rc %d %s" % (rc, err))
    t = vector(out, "t")
    tn = math.sqrt(sum(v * v for v in T))
    check(sum(t[i] * T[i] / tn for i in range(3)) > math.cos(math.radians(3)), "t direction %r" % t)
    m = re.search(r"^Inliers\s+(\d+) of 120", out, re.M)
    check(m is not None and 90 <= int(m.group(1)) <= 98, "inliers: %r" % out)
    mask = open(os.path.join(w, "m.txt")).read().split()
    check(len(mask) == 120 and mask[:24].count("1") <= 2, "mask file")
    check("Covariance     (w, t)" in out and "Sigma" in out, "covariance and sigma printed")

    rc, out, err = run(a.exe, "homography", "--robust", "lo-ransac", "--method", "gold_standard", "--threshold", "2",
                       "--K1", kk, plane)
    check(rc == 0, "homography: rc %d %s" % (rc, err))
    m = re.search(r"^Inliers\s+(\d+) of 120", out, re.M)
    check(m is not None and 104 <= int(m.group(1)) <= 112, "homography inliers: %r" % out)
    check(re.search(r"^Solutions\s+[12] ", out, re.M) is not None, "decomposition: %r" % out)
    td = vector(out, "t/d[1]")
    n = math.sqrt(sum(v * v for v in td))
    check(sum(td[i] * T[i] / tn for i in range(3)) / n > math.cos(math.radians(5)), "t/d direction %r" % td)
    rc, out, _ = run(a.exe, "homography", plane)
    check(rc == 0 and "Solutions" not in out and "Covariance" in out, "homography without cameras")

    bad = [
        (("essential", pts), 2, "--K1 is required"),
        (("essential", "--K1", "800,780,320", pts), 2, "fx,fy,cx,cy"),
        (("essential", "--K1", "-800,780,320,240", pts), 2, "positive"),
        (("essential", "--K1", kk, "--robust", "magic", pts), 2, "expected none"),
        (("essential", "--K1", kk, few), 1, "EPI_E_TOO_FEW_POINTS"),
        (("essential", "--K1", kk, os.path.join(w, "absent.txt")), 3, "absent.txt"),
        (("homography", "--method", "foo", plane), 2, "expected dlt"),
        (("homography", "--threshold", "-1", plane), 2, "bad value '-1'"),
        (("homography", "--bogus", "1", plane), 2, "unknown option '--bogus'"),
        (("homography", few + ".none"), 3, "none"),
        (("homography", "--K1", kk, "--K2", "1,1,1", plane), 2, "--K2"),
    ]
    for args, code, word in bad:
        rc, out, err = run(a.exe, *args)
        check(rc == code and word in err, "%r: rc %d (want %d), %r" % (args, rc, code, err))
    rc, out, _ = run(a.exe, "essential", "--help")
    check(rc == 0 and "robust_threshold" in out and "lo_ransac" in out, "help lists the table")
    with open(few) as f:
        three = f.readlines()[:3]
    with open(few, "w") as f:
        f.writelines(three)
    rc, _, err = run(a.exe, "homography", few)
    check(rc == 1 and "EPI_E_TOO_FEW_POINTS" in err, "homography, 3 points: rc %d %r" % (rc, err))
    print("essential, homography: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
