# SPDX-License-Identifier: BSD-3-Clause
"""Shared fixtures. The tests import the *installed* package (ctest runs
them from the build tree); EPIPOLAR_HEADER names the epipolar.h the
package was built from (ctest sets it; otherwise the source tree's)."""
from __future__ import annotations

import os

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))


def header_path() -> str:
    path = os.environ.get("EPIPOLAR_HEADER") or os.path.join(HERE, "..", "..", "..", "include", "epipolar.h")
    return os.path.abspath(path)


@pytest.fixture(scope="session")
def header_text() -> str:
    path = header_path()
    if not os.path.exists(path):
        pytest.skip("epipolar.h not found (set EPIPOLAR_HEADER)")
    with open(path) as f:
        return f.read()
