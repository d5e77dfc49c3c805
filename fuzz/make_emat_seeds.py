#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Seeds of the emat_estimate fuzz target (fuzz/emat_estimate_fuzzer.c):
synthetic calibrated scenes in the target's layout (payload of doubles,
then the tail choices in reverse order of consumption, one byte each).
Usage: python3 fuzz/make_emat_seeds.py fuzz/corpora/emat_estimate"""
import math
import os
import random
import struct
import sys

K1 = [800.0, 1.0, 320.0, 0.0, 780.0, 240.0, 0.0, 0.0, 1.0]
K2 = [700.0, 0.0, 300.0, 0.0, 710.0, 250.0, 0.0, 0.0, 1.0]


def scene(n, outliers, sigma, rng):
    th = 0.2
    c, s = math.cos(th), math.sin(th)
    R = [c, 0, s, 0, 1, 0, -s, 0, c]
    t = [-0.95, 0.1, 0.3]
    pts = []
    for _ in range(n):
        X = [rng.uniform(-2, 2), rng.uniform(-1.5, 1.5), rng.uniform(4, 9)]
        Y = [sum(R[3 * k + j] * X[j] for j in range(3)) + t[k] for k in range(3)]
        u1 = (K1[0] * X[0] + K1[1] * X[1]) / X[2] + K1[2] + rng.gauss(0, sigma)
        v1 = K1[4] * X[1] / X[2] + K1[5] + rng.gauss(0, sigma)
        u2 = K2[0] * Y[0] / Y[2] + K2[2] + rng.gauss(0, sigma)
        v2 = K2[4] * Y[1] / Y[2] + K2[5] + rng.gauss(0, sigma)
        if rng.random() < outliers:
            u2, v2 = rng.uniform(0, 640), rng.uniform(0, 480)
        pts += [u1, v1, u2, v2]
    return pts


def write(path, payload, robust, thr, drop, cam, shape):
    with open(path, "wb") as f:
        f.write(struct.pack("<%dd" % len(payload), *payload))
        f.write(bytes([shape, cam, drop, thr, robust]))


def main(d):
    os.makedirs(d, exist_ok=True)
    rng = random.Random(5)
    k = 0
    for robust in range(4):
        for n, out, sig in ((12, 0.0, 0.0), (40, 0.3, 0.5), (80, 0.5, 1.0)):
            write(os.path.join(d, "seed-%02d" % k), scene(n, out, sig, rng), robust, robust % 4, k % 2, 0, 0)
            k += 1
    write(os.path.join(d, "seed-%02d" % k), K1 + K2 + scene(30, 0.2, 0.5, rng), 3, 0, 1, 1, 0)
    k += 1
    bad = list(K1)
    bad[8] = 2.0
    write(os.path.join(d, "seed-%02d" % k), bad + K2 + scene(30, 0.0, 0.5, rng), 2, 0, 0, 1, 0)
    k += 1
    write(os.path.join(d, "seed-%02d" % k), scene(30, 0.0, 0.0, rng)[:40] * 6, 1, 0, 1, 0, 0)  # repeats
    k += 1
    for shape in (1, 2, 3):
        write(os.path.join(d, "seed-%02d" % k), scene(20, 0.0, 0.3, rng), 3, 0, 1, 0, shape)
        k += 1


if __name__ == "__main__":
    main(sys.argv[1])
