# SPDX-License-Identifier: BSD-3-Clause
"""Estimate F, E and a reconstruction from a synthetic two-view scene and
read every result attribute with its declared type. Runnable
(`python examples/python/typed_results.py`) and checked with
`mypy --strict` by bindings/python/tests/test_typing.py."""
from __future__ import annotations

import warnings
from typing import List, Optional, Tuple

import numpy as np
from numpy.typing import NDArray

import epipolar


def scene(n: int = 60, seed: int = 1) -> Tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Points of a general scene seen by two cameras (f = 800 px), 0.5 px noise."""
    rng = np.random.default_rng(seed)
    K = np.array([[800.0, 0.0, 320.0], [0.0, 800.0, 240.0], [0.0, 0.0, 1.0]])
    X = rng.uniform([-1.5, -1.5, 4.0], [1.5, 1.5, 8.0], (n, 3))
    a = np.radians(12.0)
    R = np.array([[np.cos(a), 0.0, np.sin(a)], [0.0, 1.0, 0.0], [-np.sin(a), 0.0, np.cos(a)]])
    Y = X @ R.T + np.array([-1.0, 0.1, 0.2])
    p1, p2 = X @ K.T, Y @ K.T
    x1 = p1[:, :2] / p1[:, 2:] + 0.5 * rng.standard_normal((n, 2))
    x2 = p2[:, :2] / p2[:, 2:] + 0.5 * rng.standard_normal((n, 2))
    return x1, x2, K


def main() -> None:
    x1, x2, K = scene()

    f = epipolar.find_fundamental(x1, x2, method="efns")
    F: NDArray[np.float64] = f.F
    residual: float = f.residual
    sigma: float = f.sigma
    iterations: int = f.iterations
    converged: bool = f.converged
    method: str = f.method
    method_used: str = f.method_used
    reproj: Optional[float] = f.reprojection_error
    n: int = f.n
    f0: float = f.f0
    rank_ratio: float = f.rank_ratio
    h_res: float = f.homography_residual
    h_pref: bool = f.homography_preferred
    inliers: int = f.inliers
    trials: int = f.trials
    score: Optional[float] = f.robust_score
    threshold: Optional[float] = f.robust_threshold
    degenerate: int = f.degenerate_samples
    mask: Optional[NDArray[np.bool_]] = f.inlier_mask
    cov: NDArray[np.float64] = f.covariance
    status: int = f.status
    message: str = f.message
    print("F (%s, %d iterations, converged %s): sigma %.3f px, J %.4g px^2, n %d, inliers %d"
          % (method_used, iterations, converged, sigma, residual, n, inliers))
    print("  f0 %.1f, rank ratio %.2g, homography %.3g (preferred %s), trials %d, degenerate %d, status %d %r"
          % (f0, rank_ratio, h_res, h_pref, trials, degenerate, status, message))
    print("  method %s, reprojection %s, robust score %s, threshold %s, mask %s, covariance %s, |F| %.3f"
          % (method, reproj, score, threshold, None if mask is None else int(mask.sum()), cov.shape,
             float(np.linalg.norm(F))))

    e = epipolar.find_essential(x1, x2, K)
    E: NDArray[np.float64] = e.E
    R: NDArray[np.float64] = e.R
    t: NDArray[np.float64] = e.t
    e_mask: NDArray[np.bool_] = e.inlier_mask
    e_cov: Optional[NDArray[np.float64]] = e.covariance
    print("E: %d of %d inliers in %d trials (threshold %.2f px), sigma %.3f px, J %.4g, %d iterations, "
          "refined %s, %d in front, status %d %r, |E| %.3f, det R %.3f, |t| %.3f, mask %d, covariance %s"
          % (e.inliers, e.n, e.trials, e.threshold, e.sigma, e.residual, e.iterations, e.refined, e.in_front,
             e.status, e.message, float(np.linalg.norm(E)), float(np.linalg.det(R)), float(np.linalg.norm(t)),
             int(e_mask.sum()), None if e_cov is None else e_cov.shape))

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", epipolar.EpipolarWarning)
        r = epipolar.reconstruct(x1, x2, principal_point=(320.0, 240.0))
    arrays: List[NDArray[np.float64]] = [r.F, r.R, r.t, r.points3d, r.x1_corrected, r.x2_corrected, r.errors,
                                         r.K1, r.K2]
    in_front: NDArray[np.bool_] = r.in_front
    pp: Tuple[NDArray[np.float64], NDArray[np.float64]] = r.principal_points
    scalars: List[float] = [r.f1, r.f2, r.f1_sd, r.f2_sd, r.reprojection_error, r.scale, r.sigma,
                            r.homography_residual, r.fmat_residual]
    counts: List[int] = [r.n, r.n_in_front, r.fmat_status, r.status]
    names: List[str] = [r.focal_method, r.focal_method_used, r.message]
    warned: List[int] = r.warnings
    print("reconstruction: f1 %.1f +- %.1f px, f2 %.1f +- %.1f px (%s), E %.4g px^2, %d of %d in front"
          % (r.f1, r.f1_sd, r.f2, r.f2_sd, r.focal_method, r.reprojection_error, r.n_in_front, r.n))
    print("  %d arrays, %d scalars, %d counts, %d names, warnings %s, %d in front, pp %s"
          % (len(arrays), len(scalars), len(counts), len(names), warned, int(in_front.sum()), pp[0].tolist()))


if __name__ == "__main__":
    main()
