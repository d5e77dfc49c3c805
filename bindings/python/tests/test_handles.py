# SPDX-License-Identifier: BSD-3-Clause
"""Estimators and reconstructors free their C handles when the last
reference goes (cffi's ffi.gc): abandoning 50000 of each keeps the resident
memory bounded, where the C handles alone (1.35 + 2.25 kB) would take about
180 MB if none were freed."""
from __future__ import annotations

import gc
import os

import pytest

import epipolar

STATUS = "/proc/self/status"


def resident_kb() -> int:
    with open(STATUS) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise OSError("no VmRSS in " + STATUS)


def abandon(n: int) -> None:
    for _ in range(n):
        epipolar.FundamentalEstimator("ls")
        epipolar.Reconstructor()
    gc.collect()


@pytest.mark.skipif(not os.access(STATUS, os.R_OK), reason="needs " + STATUS)
def test_abandoned_handles_are_freed():
    abandon(5000)  # warm-up: allocator arenas, caches
    before = resident_kb()
    abandon(50000)
    grown = resident_kb() - before
    assert grown < 60 * 1024, f"resident memory grew by {grown} kB"
