"""Distribution: exact percentiles while small, a bounded histogram beyond."""

import math

import numpy as np
import pytest

from skysim.telemetry.quantiles import RELATIVE_ERROR, Distribution


def _summary(values, exact, chunk=1000):
    distribution = Distribution(exact)
    for start in range(0, values.size, chunk):
        distribution.add(values[start:start + chunk])
    return distribution.summary()


def test_exact_mode_is_numpy_bit_for_bit():
    values = np.random.default_rng(1).exponential(0.1, (400, 30))
    summary = _summary(values.ravel(), exact=None, chunk=777)
    p50, p99 = np.percentile(values, [50, 99])
    assert summary == {"mean": values.mean(), "p50": p50, "p99": p99, "max": values.max()}


@pytest.mark.parametrize("exact", [0, 5000])
def test_histogram_percentiles_are_within_the_bin_width(exact):
    rng = np.random.default_rng(2)
    values = np.concatenate([np.zeros(3000), rng.lognormal(-3, 2, 200_000),
                             rng.uniform(0, 0.5, 50_000)])
    rng.shuffle(values)
    summary = _summary(values, exact)
    p50, p99 = np.percentile(values, [50, 99])
    assert summary["p50"] == pytest.approx(p50, rel=RELATIVE_ERROR)
    assert summary["p99"] == pytest.approx(p99, rel=RELATIVE_ERROR)
    assert summary["max"] == values.max()
    assert summary["mean"] == pytest.approx(values.mean(), rel=1e-12)


def test_zeros_nans_and_nothing():
    assert Distribution().summary() == {"mean": None, "p50": None, "p99": None, "max": None}
    assert _summary(np.zeros(10_000), exact=0) == {"mean": 0.0, "p50": 0.0, "p99": 0.0,
                                                    "max": 0.0}
    values = np.array([1.0, math.nan, 3.0])
    for exact in (None, 0):
        summary = _summary(values, exact)
        assert summary["mean"] is None and summary["max"] == 3.0
        assert summary["p50"] == pytest.approx(2.0, rel=RELATIVE_ERROR)
