# SPDX-License-Identifier: BSD-3-Clause
"""Bad input from Python raises a clear exception, never crashes, and a
failing call returns nothing (issue item 3)."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import epipolar
from epipolar import _fmat
from scenes import make_scene


class CountingLib:
    """Stands in for the cffi lib inside epipolar._fmat and counts C calls."""

    def __init__(self, lib):
        self._lib = lib
        self.calls = []

    def __getattr__(self, name):
        target = getattr(self._lib, name)
        if not callable(target):
            return target

        def call(*args):
            self.calls.append(name)
            return target(*args)

        return call


@pytest.fixture
def counting(monkeypatch):
    spy = CountingLib(_fmat.lib)
    monkeypatch.setattr(_fmat, "lib", spy)
    return spy


@pytest.fixture(scope="module")
def good():
    return make_scene(n=30, noise=0.3, seed=21)


BAD_SHAPES = [
    np.zeros((10, 4)),
    np.zeros((10,)),
    np.zeros((2, 10)),
    np.zeros((10, 2, 1)),
    np.zeros((0,)),
    5.0,
    [[1.0, 2.0, 3.0, 4.0]] * 10,
    np.zeros((2, 10, 2)),
]


@pytest.mark.parametrize("bad", BAD_SHAPES, ids=lambda b: "shape%s" % (np.shape(b),))
def test_wrong_shape_raises_value_error_before_c_is_called(good, counting, bad):
    est = epipolar.FundamentalEstimator()
    counting.calls.clear()
    with pytest.raises(ValueError, match=r"x1 must have shape \(N, 2\)"):
        epipolar.find_fundamental(bad, good.x2)
    with pytest.raises(ValueError, match=r"x2 must have shape \(N, 2\)"):
        est.estimate(good.x1, bad)
    assert counting.calls == []


def test_unequal_lengths_raise_value_error_before_c_is_called(good, counting):
    with pytest.raises(ValueError, match="same number of points, got 30 and 29"):
        epipolar.find_fundamental(good.x1, good.x2[:-1])
    with pytest.raises(ValueError, match="same number of points"):
        epipolar.sampson_errors(good.F, good.x1, good.x2[:-1])
    with pytest.raises(ValueError, match="same number of points"):
        epipolar.kcr_bound(good.x1[:-1], good.x2, good.F, 1.0)
    assert counting.calls == []


def test_ragged_input_raises_value_error(good):
    ragged = [[1.0, 2.0]] * 9 + [[1.0]]
    with pytest.raises(ValueError, match="rectangular array of numbers"):
        epipolar.find_fundamental(ragged, good.x2[:10])


@pytest.mark.parametrize(
    "bad",
    [
        [["1", "2"]] * 10,
        [["a", "b"]] * 10,
        [[None, 1.0]] * 10,
        [[1 + 2j, 0.0]] * 10,
        np.ones((10, 2), dtype=bool),
        [[object(), object()]] * 10,
        "0123456789",
    ],
    ids=["numeric strings", "strings", "None", "complex", "bool", "objects", "a string"],
)
def test_non_numeric_input_raises_type_error(good, counting, bad):
    with pytest.raises(TypeError, match="x1 must hold real numbers"):
        epipolar.find_fundamental(bad, good.x2[:10])
    assert counting.calls == []


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_values_raise_nonfinite_error(good, value):
    x1 = good.x1.copy()
    x1[7, 1] = value
    with pytest.raises(epipolar.NonFiniteError) as info:
        epipolar.find_fundamental(x1, good.x2)
    err = info.value
    assert isinstance(err, ValueError) and isinstance(err, epipolar.EpipolarError)
    assert err.status == epipolar.lib.EPI_E_NONFINITE
    assert err.message and str(err) == err.message  # the library's own message
    with pytest.raises(epipolar.NonFiniteError):
        epipolar.sampson_errors(good.F, good.x1, np.where(np.arange(30)[:, None] == 3, value, good.x2))


@pytest.mark.parametrize("n", [0, 1, 7])
def test_too_few_points(good, n):
    with pytest.raises(epipolar.TooFewPointsError, match=str(n)) as info:
        epipolar.find_fundamental(good.x1[:n], good.x2[:n])
    assert isinstance(info.value, ValueError)
    assert info.value.status == epipolar.lib.EPI_E_TOO_FEW_POINTS


def test_degenerate_configurations(good):
    same = np.tile([[100.0, 200.0]], (20, 1))
    with pytest.raises(epipolar.DegenerateConfigurationError) as info:
        epipolar.find_fundamental(same, same + 1.0)
    assert info.value.status == epipolar.lib.EPI_E_DEGENERATE and info.value.message
    line = np.column_stack([np.linspace(0, 500, 20), np.linspace(10, 300, 20)])
    with pytest.raises(epipolar.DegenerateConfigurationError):
        epipolar.find_fundamental(line, line[::-1])


def test_a_failed_call_leaves_no_half_written_result(good):
    est = epipolar.FundamentalEstimator("gold_standard")
    first = est.estimate(good.x1, good.x2)
    F_before, cov_before = first.F.copy(), first.covariance.copy()
    bad = good.x1.copy()
    bad[0, 0] = np.nan
    result = "untouched"
    with pytest.raises(epipolar.NonFiniteError):
        result = est.estimate(bad, good.x2)
    assert result == "untouched"  # nothing was returned
    # earlier results are independent arrays: the failure did not touch them
    assert first.F.tobytes() == F_before.tobytes() and first.covariance.tobytes() == cov_before.tobytes()
    # the handle holds no result after the failure ...
    d = epipolar.ffi.new("double *")
    assert epipolar.lib.epi_fmat_get_info(est._h, epipolar.lib.EPI_FMAT_INFO_RESIDUAL, d) == epipolar.lib.EPI_E_NO_RESULT
    # ... and works as before on the next call
    again = est.estimate(good.x1, good.x2)
    assert again.F.tobytes() == F_before.tobytes()


def test_raw_c_failure_leaves_the_output_untouched(good):
    """The property the Python layer relies on, checked at the C level."""
    ffi, lib = epipolar.ffi, epipolar.lib
    est = epipolar.FundamentalEstimator()
    F = np.full((3, 3), 12345.0)
    x1 = good.x1.copy()
    x1[3, 0] = np.inf
    st = lib.epi_fmat_estimate(est._h, ffi.from_buffer("double[]", x1), ffi.from_buffer("double[]", good.x2),
                               len(x1), ffi.from_buffer("double[]", F, require_writable=True))
    assert st == lib.EPI_E_NONFINITE
    assert np.all(F == 12345.0)


def test_bad_arguments_of_the_utilities(good):
    with pytest.raises(ValueError, match=r"F must have shape \(3, 3\)"):
        epipolar.sampson_errors(np.eye(2), good.x1, good.x2)
    with pytest.raises(TypeError, match="sigma must be a real number"):
        epipolar.kcr_bound(good.x1, good.x2, good.F, "1")
    with pytest.raises(epipolar.EpipolarError):
        epipolar.kcr_bound(good.x1, good.x2, good.F, -1.0)
    with pytest.raises(epipolar.NonFiniteError):
        epipolar.kcr_bound(good.x1, good.x2, np.full((3, 3), np.nan), 1.0)


def test_exception_hierarchy():
    E = epipolar
    assert issubclass(E.FocalLengthError, E.ReconstructionError)
    assert issubclass(E.FixatingConfigurationError, E.FocalLengthError)
    assert issubclass(E.ReconstructionError, E.EpipolarError)
    assert issubclass(E.OutOfMemoryError, MemoryError)
    assert issubclass(E.EpipolarWarning, UserWarning)
    err = E.DegenerateConfigurationError("x")
    assert err.status == epipolar.lib.EPI_E_DEGENERATE  # the status follows the class
    assert "identical" in E.status_message(epipolar.lib.EPI_E_DEGENERATE) or E.status_message(-21)
    assert E.status_message(-9999)  # never empty, even for unknown codes


def test_random_garbage_never_crashes():
    """Random shapes and values: every call returns a finite result or raises
    one of the documented exceptions."""
    rng = np.random.default_rng(99)
    expected = (epipolar.EpipolarError, ValueError, TypeError)
    specials = np.array([0.0, -0.0, 1e-310, 1e300, -1e300, 1e154, np.nan, np.inf, 1.0, 2.0])
    methods = list(epipolar.METHODS)
    for trial in range(150):
        n = int(rng.integers(0, 20))
        x1 = rng.normal(0, 10.0 ** rng.integers(-3, 6), (n, 2))
        x2 = rng.normal(0, 10.0 ** rng.integers(-3, 6), (n, 2))
        if n and rng.random() < 0.5:
            mask = rng.random((n, 2)) < 0.2
            x1[mask] = rng.choice(specials, size=int(mask.sum()))
        if n and rng.random() < 0.3:
            x2 = x1 + rng.choice([0.0, 1e-12, 1.0])
        method = methods[trial % len(methods)]
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", epipolar.EpipolarWarning)
                r = epipolar.find_fundamental(x1, x2, method=method, max_iter=20)
        except expected:
            continue
        assert np.all(np.isfinite(r.F)) and abs(np.linalg.norm(r.F) - 1) < 1e-9
        try:
            assert np.all(np.isfinite(r.covariance))
        except epipolar.NumericalError:
            pass
