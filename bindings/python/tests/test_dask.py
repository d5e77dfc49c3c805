# SPDX-License-Identifier: BSD-3-Clause
"""epipolar.dask on a real dask.distributed LocalCluster: a scheduler and two
worker processes on the loopback interface. Its results are those of one
find_fundamental_many call in this process, bit for bit (the python_dask
ctest; the other Python tests run without it)."""
from __future__ import annotations

import numpy as np
import pytest

import epipolar

distributed = pytest.importorskip("distributed")
dask_bag = pytest.importorskip("dask.bag")
dd = pytest.importorskip("dask.dataframe")
pd = pytest.importorskip("pandas")
import epipolar.dask as edask  # noqa: E402

from scenes import make_scene  # noqa: E402

pytestmark = pytest.mark.dask

N_PAIRS = 2000
OPTIONS = {"robust": "lo_ransac", "seed": 3}


def pair(k: int):
    n = 30 + (k * 17) % 40
    s = make_scene(n=n, noise=1.0, seed=k)
    rng = np.random.default_rng(10_000 + k)
    x2 = s.x2.copy()
    bad = rng.random(n) < 0.3
    x2[bad] = rng.uniform([0, 0], [640, 480], (int(bad.sum()), 2))
    if k % 397 == 5:  # a few bad pairs: they must fail the same way everywhere
        return s.x1[:6], x2[:6]
    return s.x1, x2


@pytest.fixture(scope="module")
def pairs():
    return [pair(k) for k in range(N_PAIRS)]


@pytest.fixture(scope="module")
def reference(pairs):
    return epipolar.find_fundamental_many(pairs, **OPTIONS)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, silence_logs=40)
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def same(a, b) -> bool:
    if isinstance(a, Exception) or isinstance(b, Exception):
        return type(a) is type(b) and a.status == b.status
    return (a.F.tobytes() == b.F.tobytes() and a.inlier_mask.tobytes() == b.inlier_mask.tobytes()
            and a.residual == b.residual and a.status == b.status and a.seed == b.seed)


def test_bag_on_local_cluster_is_bit_identical(client, pairs, reference):
    ref = reference
    bag = dask_bag.from_sequence(pairs, npartitions=13)
    out = edask.verify_bag(bag, **OPTIONS).compute()
    assert len(out) == N_PAIRS
    workers = client.run(lambda: 1)
    assert len(workers) == 2 and all(addr.startswith("tcp://127.0.0.1:") for addr in workers)
    failures = sum(isinstance(r, Exception) for r in ref)
    assert 0 < failures < 20
    diff = [k for k in range(N_PAIRS) if not same(ref[k], out[k])]
    assert not diff, "pairs differ: %s" % diff[:10]


def test_dataframe_on_local_cluster_is_bit_identical(client, pairs, reference):
    sub = pairs[:400]
    ref = reference[:400]
    frames = [pd.DataFrame({"pair": k, "x1": a[:, 0], "y1": a[:, 1], "x2": b[:, 0], "y2": b[:, 1]})
              for k, (a, b) in enumerate(sub)]
    long = pd.concat(frames, ignore_index=True).set_index("pair")
    ddf = dd.from_pandas(long, npartitions=5, sort=True)
    table = edask.verify_dataframe(ddf, **OPTIONS).compute().sort_values("pair").reset_index(drop=True)
    assert list(table["pair"]) == list(range(len(sub)))
    for k, r in enumerate(ref):
        row = table.iloc[k]
        if isinstance(r, Exception):
            assert row["status"] == r.status
            continue
        assert np.array(row["F"]).reshape(3, 3).tobytes() == r.F.tobytes(), k
        assert row["inlier_mask"] == r.inlier_mask.astype(np.uint8).tobytes()
        assert row["residual"] == r.residual and row["inliers"] == r.inliers
