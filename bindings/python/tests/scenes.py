# SPDX-License-Identifier: BSD-3-Clause
"""Synthetic two-view scenes with known ground truth, in the library's
conventions: pixels x right, y down; camera frame x right, y down, z
forward; X2 = R X1 + t; x2_h^T F x1_h = 0; F unit norm, largest entry > 0."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np


def skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rotation(axis: Sequence[float], degrees: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    S = skew(a)
    th = np.deg2rad(degrees)
    return np.eye(3) + np.sin(th) * S + (1.0 - np.cos(th)) * S @ S


def intrinsics(f: float, pp: Sequence[float]) -> np.ndarray:
    return np.array([[f, 0.0, pp[0]], [0.0, f, pp[1]], [0.0, 0.0, 1.0]])


def normalise_F(F: np.ndarray) -> np.ndarray:
    """Unit Frobenius norm, the entry of largest magnitude positive (the library's sign rule)."""
    F = np.asarray(F, dtype=float) / np.linalg.norm(F)
    return -F if F.flat[np.argmax(np.abs(F))] < 0 else F


def same_up_to_scale(A: np.ndarray, B: np.ndarray) -> float:
    """max |a - b| of the two matrices after normalise_F."""
    return float(np.max(np.abs(normalise_F(A) - normalise_F(B))))


@dataclass
class Scene:
    X: np.ndarray  # (N, 3) points, camera-1 coordinates
    R: np.ndarray
    t: np.ndarray  # |t| = 1
    K1: np.ndarray
    K2: np.ndarray
    x1: np.ndarray  # (N, 2) pixels (noise added when noise > 0)
    x2: np.ndarray
    x1_true: np.ndarray
    x2_true: np.ndarray
    F: np.ndarray  # true F, normalised

    @property
    def f1(self) -> float:
        return float(self.K1[0, 0])

    @property
    def f2(self) -> float:
        return float(self.K2[0, 0])

    @property
    def pp1(self) -> np.ndarray:
        return self.K1[:2, 2].copy()

    @property
    def pp2(self) -> np.ndarray:
        return self.K2[:2, 2].copy()


def project(K: np.ndarray, X: np.ndarray) -> np.ndarray:
    p = X @ K.T
    return p[:, :2] / p[:, 2:]


def make_scene(
    n: int = 60,
    noise: float = 0.0,
    seed: int = 0,
    f1: float = 800.0,
    f2: Optional[float] = None,
    pp: Sequence[float] = (320.0, 240.0),
    R: Optional[np.ndarray] = None,
    t: Optional[Sequence[float]] = None,
    planar: bool = False,
    baseline: float = 1.0,
) -> Scene:
    """N random points in a box 4..8 units in front of camera 1, seen by a
    second camera rotated 12 degrees about a generic axis and translated
    mostly sideways (a general, non-fixating configuration). ``|t|`` is
    ``baseline`` (1 by default; F is computed for the unit t)."""
    rng = np.random.default_rng(seed)
    if planar:
        uv = rng.uniform(-1.5, 1.5, (n, 2))
        X = np.column_stack([uv, 6.0 + 0.3 * uv[:, 0] - 0.2 * uv[:, 1]])
    else:
        X = rng.uniform([-1.5, -1.5, 4.0], [1.5, 1.5, 8.0], (n, 3))
    R = rotation([0.2, 1.0, 0.1], 12.0) if R is None else np.asarray(R, dtype=float)
    t = np.asarray([-1.0, 0.1, 0.2] if t is None else t, dtype=float)
    t = t / np.linalg.norm(t)
    K1 = intrinsics(f1, pp)
    K2 = intrinsics(f1 if f2 is None else f2, pp)
    x1t = project(K1, X)
    x2t = project(K2, X @ R.T + baseline * t)
    F = normalise_F(np.linalg.inv(K2).T @ skew(t) @ R @ np.linalg.inv(K1))
    x1 = x1t + noise * rng.standard_normal(x1t.shape)
    x2 = x2t + noise * rng.standard_normal(x2t.shape)
    return Scene(X, R, t, K1, K2, x1, x2, x1t, x2t, F)


def epipolar_residuals(F: np.ndarray, x1: np.ndarray, x2: np.ndarray) -> np.ndarray:
    """x2_h^T F x1_h for each correspondence."""
    h1 = np.column_stack([x1, np.ones(len(x1))])
    h2 = np.column_stack([x2, np.ones(len(x2))])
    return np.einsum("ij,jk,ik->i", h2, F, h1)


def observe_with_mismatches(rng: np.random.Generator, X: np.ndarray, K1: np.ndarray, K2: np.ndarray,
                            R: np.ndarray, t: np.ndarray, sigma: float,
                            outliers: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Both images of the camera-1 points X (X2 = R X1 + t) with N(0, sigma^2)
    pixel noise, then the image-2 points of a share ``outliers`` replaced by
    uniform points of a 640 x 480 image. Returns (x1, x2, bad)."""
    n = X.shape[0]
    p1 = X @ K1.T
    p2 = (X @ R.T + t) @ K2.T
    x1 = p1[:, :2] / p1[:, 2:] + sigma * rng.standard_normal((n, 2))
    x2 = p2[:, :2] / p2[:, 2:] + sigma * rng.standard_normal((n, 2))
    bad = np.zeros(n, dtype=bool)
    bad[rng.choice(n, int(outliers * n), replace=False)] = True
    x2[bad] = rng.uniform([0, 0], [640, 480], (int(bad.sum()), 2))
    return x1, x2, bad


def rot_deg(A: np.ndarray, B: np.ndarray) -> float:
    """The angle of A^T B, degrees."""
    return float(np.degrees(np.arccos(np.clip((np.trace(A.T @ B) - 1) / 2, -1, 1))))
