"""The mean, median, 99th percentile and maximum of a stream of values >= 0, in bounded memory.

`Distribution` keeps the values themselves up to a count (then its percentiles are
``np.percentile``'s, bit for bit), and beyond it folds them into a histogram of
logarithmic bins: fixed memory (~1 MB), percentiles within `RELATIVE_ERROR` of the exact
ones for values from `SMALLEST` up (smaller values count as 0), up to `LARGEST`.
"""

from __future__ import annotations

import math

import numpy as np

RELATIVE_ERROR = 1e-4
"""Half the relative width of a histogram bin: how far a histogram percentile may be off."""
SMALLEST = 1e-9
"""Histogram values below this fall in the bin of 0."""
LARGEST = 1e3
"""Histogram values above this fall in the top bin (reported as at most the maximum)."""
_GROWTH = (1 + RELATIVE_ERROR) / (1 - RELATIVE_ERROR)  # bin i spans SMALLEST g^(i-1) .. g^i
_BINS = math.ceil(math.log(LARGEST / SMALLEST) / math.log(_GROWTH)) + 2


class Distribution:
    """Adds values chunk by chunk; ``summary()`` gives {mean, p50, p99, max}.

    exact: how many values are kept as they are (None: all of them, the exact answer for
    any count; 0: the histogram from the start). NaN/inf values enter the mean only, as
    in ``values.mean()``; the percentiles and the maximum are over the finite values.
    """

    def __init__(self, exact: int | None = None) -> None:
        self.exact = exact
        self.count = 0
        self._total = 0.0
        self._values: list[np.ndarray] = []
        self._kept = 0
        self._histogram: np.ndarray | None = None
        self._max = -math.inf

    def add(self, values: np.ndarray) -> None:
        """Add the values of an array of any shape (>= 0 where finite)."""
        values = np.asarray(values, dtype=np.float64).ravel()
        self.count += values.size
        self._total += float(values.sum())
        if self._histogram is None and (self.exact is None
                                        or self._kept + values.size <= self.exact):
            self._values.append(values)
            self._kept += values.size
            return
        if self._histogram is None:  # the exact buffer is spent: fold it in
            self._histogram = np.zeros(_BINS, np.int64)
            self._fold(np.concatenate([*self._values, values]))
            self._values = []
        else:
            self._fold(values)

    def summary(self) -> dict[str, float | None]:
        """{mean, p50, p99, max}; None for what is undefined (no values, NaN)."""
        if self._histogram is None:
            values = np.concatenate(self._values) if self._values else np.zeros(0)
            finite = values[np.isfinite(values)]
            mean = float(values.mean()) if values.size else math.nan
            if finite.size == 0:
                return {"mean": _finite(mean), "p50": None, "p99": None, "max": None}
            p50, p99 = np.percentile(finite, [50, 99])
            return {"mean": _finite(mean), "p50": float(p50), "p99": float(p99),
                    "max": float(finite.max())}
        mean = self._total / self.count
        if not math.isfinite(self._max):
            return {"mean": _finite(mean), "p50": None, "p99": None, "max": None}
        return {"mean": _finite(mean), "p50": self._percentile(50),
                "p99": self._percentile(99), "max": self._max}

    def _fold(self, values: np.ndarray) -> None:
        finite = values[np.isfinite(values)]
        if finite.size == 0:
            return
        self._max = max(self._max, float(finite.max()))
        bins = np.zeros(finite.size, np.int64)
        positive = finite >= SMALLEST
        bins[positive] = np.minimum(
            1 + np.floor(np.log(finite[positive] / SMALLEST) / math.log(_GROWTH)),
            _BINS - 1)
        self._histogram += np.bincount(bins, minlength=_BINS)

    def _percentile(self, q: float) -> float:
        """np.percentile's linear interpolation between order statistics, each read as
        its bin's centre (the bin of 0 as 0), capped at the maximum."""
        cumulative = np.cumsum(self._histogram)
        rank = (cumulative[-1] - 1) * q / 100
        low, high = math.floor(rank), math.ceil(rank)
        bins = np.searchsorted(cumulative, [low, high], side="right")
        centre = np.where(bins == 0, 0.0, SMALLEST * _GROWTH ** (bins - 0.5))
        value = centre[0] + (rank - low) * (centre[1] - centre[0])
        return min(float(value), self._max)


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None
