# SPDX-License-Identifier: BSD-3-Clause
"""Image pairs with ground-truth poses, and their SIFT matches (cached).

Sets (../shared/data, see each folder's README.txt):

- strecha_herz_jesu_p25 (25 images) and strecha_castle_p30 (30 images):
  ``cameras/NNNN.jpg.camera`` holds K (3 lines), the distortion line
  (0 0 0), R (camera-to-world, 3 lines), the centre C and the image size.
  A world point projects to ``K R^T (X - C)``, so from camera i to camera j
  (``X_j = R_ij X_i + t_ij``): ``R_ij = R_j^T R_i``, ``t_ij = R_j^T (C_i - C_j)``.
- merton_college_1 (3 images): ``2D/00k.P``, x ~ P X with P = K [R | t];
  K, R, t by an RQ decomposition, ``R_ij = R_j R_i^T``, ``t_ij = t_j - R_ij t_i``.

Pairs: every i < j with j - i <= GAP (default 2) within each set: 47 pairs of
Herz-Jesu, 57 of Castle, 3 of Merton (107).

Matches: OpenCV SIFT (default settings) on the grey image, 2 nearest
neighbours by L2, Lowe's ratio test (0.8), then one-to-one (of several
matches to one keypoint of image 2, the one of smallest distance stays).
Features and matches are cached as .npz under CACHE, keyed by the SHA-256
of the image bytes and of the settings, so a changed image or setting is
recomputed and nothing else.
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from typing import Dict, List, Tuple

import numpy as np

RATIO = 0.8
SIFT_SETTINGS = {"detector": "cv2.SIFT_create()", "ratio": RATIO, "one_to_one": True, "version": 1}


@dataclass
class View:
    image: str
    K: np.ndarray  # 3x3
    R: np.ndarray  # world-to-camera rotation: X_cam = R X + t
    t: np.ndarray
    size: Tuple[int, int]


@dataclass
class Pair:
    set: str
    i: int
    j: int
    a: View
    b: View

    @property
    def name(self) -> str:
        return "%s %d-%d" % (self.set, self.i, self.j)

    def relative(self) -> Tuple[np.ndarray, np.ndarray]:
        """Ground truth X_b = R X_a + t, |t| = 1."""
        R = self.b.R @ self.a.R.T
        t = self.b.t - R @ self.a.t
        return R, t / np.linalg.norm(t)


def _strecha(folder: str) -> List[View]:
    views = []
    names = sorted(f for f in os.listdir(os.path.join(folder, "images")) if f.endswith(".jpg"))
    for name in names:
        rows = [list(map(float, line.split())) for line in open(os.path.join(folder, "cameras", name + ".camera"))
                if line.strip()]
        K = np.array(rows[0:3])
        Rcw = np.array(rows[4:7])  # camera-to-world
        C = np.array(rows[7])
        w, h = int(rows[8][0]), int(rows[8][1])
        R = Rcw.T  # world-to-camera: X_cam = R^T (X - C)
        views.append(View(os.path.join(folder, "images", name), K, R, -R @ C, (w, h)))
    return views


def rq(M: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """M = K R, K upper triangular with positive diagonal, R orthonormal."""
    P = np.flipud(np.eye(3))
    Q, U = np.linalg.qr((P @ M).T)
    K = P @ U.T @ P
    R = P @ Q.T
    D = np.diag(np.sign(np.diag(K)))
    return K @ D, D @ R


def _merton(folder: str) -> List[View]:
    views = []
    for k in (1, 2, 3):
        P = np.loadtxt(os.path.join(folder, "2D", "%03d.P" % k))
        if np.linalg.det(P[:, :3]) < 0:
            P = -P
        K, R = rq(P[:, :3])
        t = np.linalg.solve(K, P[:, 3])
        s = K[2, 2]
        views.append(View(os.path.join(folder, "images", "%03d.jpg" % k), K / s, R, t, (1024, 768)))
    return views


SETS = {"herz_jesu": ("strecha_herz_jesu_p25", _strecha), "castle": ("strecha_castle_p30", _strecha),
        "merton": ("merton_college_1", _merton)}


def pairs(data: str, names: List[str], gap: int) -> List[Pair]:
    out = []
    for name in names:
        folder, reader = SETS[name]
        path = os.path.join(data, folder)
        if not os.path.isdir(path):
            raise FileNotFoundError(path)
        views = reader(path)
        for i in range(len(views)):
            for j in range(i + 1, min(len(views), i + gap + 1)):
                out.append(Pair(name, i, j, views[i], views[j]))
    return out


# ---------------------------------------------------------------- matching
def _digest(*parts: bytes) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(hashlib.sha256(p).digest())
    return h.hexdigest()[:24]


class Matcher:
    """SIFT features and matches, cached under ``cache``."""

    def __init__(self, cache: str) -> None:
        import cv2  # the venv's OpenCV

        self.cv2 = cv2
        self.cache = cache
        os.makedirs(cache, exist_ok=True)
        self.settings = json.dumps(SIFT_SETTINGS, sort_keys=True).encode() + cv2.__version__.encode()
        self._image_keys: Dict[str, str] = {}

    def _key(self, image: str) -> str:
        if image not in self._image_keys:
            with open(image, "rb") as f:
                self._image_keys[image] = _digest(f.read(), self.settings)
        return self._image_keys[image]

    def features(self, image: str) -> Tuple[np.ndarray, np.ndarray]:
        path = os.path.join(self.cache, "feat-%s.npz" % self._key(image))
        if os.path.exists(path):
            z = np.load(path)
            return z["xy"], z["desc"]
        cv2 = self.cv2
        grey = cv2.imread(image, cv2.IMREAD_GRAYSCALE)
        if grey is None:
            raise OSError("cannot read %s" % image)
        kp, desc = cv2.SIFT_create().detectAndCompute(grey, None)
        xy = np.array([k.pt for k in kp], dtype=np.float64).reshape(-1, 2)
        desc = np.zeros((0, 128), np.float32) if desc is None else desc
        np.savez(path, xy=xy, desc=desc)
        return xy, desc

    def match(self, pair: Pair) -> Tuple[np.ndarray, np.ndarray]:
        """(x1, x2), (N, 2) float64 px, N one-to-one ratio-test matches."""
        key = _digest(self._key(pair.a.image).encode(), self._key(pair.b.image).encode(), self.settings)
        path = os.path.join(self.cache, "match-%s.npz" % key)
        if os.path.exists(path):
            z = np.load(path)
            return z["x1"], z["x2"]
        xy1, d1 = self.features(pair.a.image)
        xy2, d2 = self.features(pair.b.image)
        knn = self.cv2.BFMatcher(self.cv2.NORM_L2).knnMatch(d1, d2, k=2)
        best: Dict[int, Tuple[float, int]] = {}
        for m in knn:
            if len(m) == 2 and m[0].distance < RATIO * m[1].distance:
                q, tr, dist = m[0].queryIdx, m[0].trainIdx, m[0].distance
                if tr not in best or dist < best[tr][0]:
                    best[tr] = (dist, q)
        idx = sorted((q, tr) for tr, (_, q) in best.items())
        x1 = np.array([xy1[q] for q, _ in idx], dtype=np.float64).reshape(-1, 2)
        x2 = np.array([xy2[tr] for _, tr in idx], dtype=np.float64).reshape(-1, 2)
        np.savez(path, x1=x1, x2=x2)
        return x1, x2
