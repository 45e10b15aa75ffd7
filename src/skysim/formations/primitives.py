"""What the shape generators share: checked parameters and geometric building blocks.

Used by `skysim.formations.shapes` (flat figures) and `skysim.formations.solids` (3D ones).
Errors are ``ValueError`` with a message meant for the user.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np
from scipy.spatial import cKDTree


def count(n: int) -> int:
    """n as an int, or ValueError unless it is a whole number >= 1."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"the number of drones must be a whole number >= 1, got {n!r}")
    return int(n)


def whole(name: str, value: object, minimum: int = 1) -> int:
    """value as an int, or ValueError naming ``name`` unless it is whole and >= minimum."""
    ok = isinstance(value, int | np.integer) or (isinstance(value, float) and value.is_integer())
    if isinstance(value, bool) or not ok or value < minimum:
        raise ValueError(f"{name} must be a whole number >= {minimum}, got {value!r}")
    return int(value)


def positive(name: str, value: object, unit: str = " m") -> float:
    """value as a float, or ValueError naming ``name`` unless finite and positive."""
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if isinstance(value, bool) or not math.isfinite(number) or number <= 0.0:
        raise ValueError(f"{name} must be positive, got {value!r}{unit}")
    if unit == " m" and number > MAX_SIZE_M:
        raise ValueError(f"{name} of {number:g} m is larger than any geofence (the limit is "
                         f"{MAX_SIZE_M:g} m)")
    return number


MAX_SIZE_M = 1e4
"""Larger sizes are refused outright (an LLM's 1e300 would overflow to inf and NaN)."""


def regular(sides: int, radius: float, phase: float) -> np.ndarray:
    """(sides, 2) vertices of a regular polygon, counter-clockwise from angle ``phase``."""
    theta = phase + 2.0 * math.pi * np.arange(sides) / sides
    return radius * np.column_stack([np.cos(theta), np.sin(theta)])


def outline(corners: np.ndarray, anchors: np.ndarray, n: int,
            per: np.ndarray | None = None) -> np.ndarray:
    """``n`` (n, 2) points on the closed polyline through ``corners`` (M, 2).

    The ``anchors`` (sorted corner indices) come first; the rest go on the stretches between
    consecutive anchors, ``per`` (k,) drones each (default: shared as evenly as possible,
    `share`), each stretch cut into equal arc-length steps.
    """
    k = len(anchors)
    if n <= k:
        return corners[anchors[(np.arange(n) * k) // n]]
    closed = np.vstack([corners, corners[:1]])
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    start = cum[anchors]
    stretch = np.diff(np.append(start, start[0] + cum[-1]))
    extra = n - k
    per = share(extra, k) if per is None else per
    which = np.repeat(np.arange(k), per)
    step = np.arange(extra) - np.repeat(np.cumsum(per) - per, per) + 1
    s = np.mod(start[which] + stretch[which] * step / (per[which] + 1), cum[-1])
    fill = np.column_stack([np.interp(s, cum, closed[:, 0]), np.interp(s, cum, closed[:, 1])])
    return np.vstack([corners[anchors], fill])


def share(total: int, k: int) -> np.ndarray:
    """(k,) counts summing to ``total``, as equal as possible, the larger ones spread evenly."""
    per = np.full(k, total // k)
    if total % k:
        per[(np.arange(total % k) * k) // (total % k)] += 1
    return per


def apportion(total: int, weights: np.ndarray) -> np.ndarray:
    """Split ``total`` into integers proportional to ``weights`` (largest remainder).

    Shares are rounded to 1e-9 first, so that ties (19.5 and 6.5) go to the first weights
    whatever the float noise (and the split of scaled weights is the same).
    """
    share = np.round(total * weights / weights.sum(), 9)
    counts = np.floor(share).astype(np.int64)
    order = np.argsort(-(share - counts), kind="stable")
    counts[order[: total - counts.sum()]] += 1
    return counts


def apportion_each(total: int, weights: np.ndarray) -> np.ndarray:
    """`apportion`, but every share at least 1 (needs ``total >= len(weights)``)."""
    counts = apportion(total, weights)
    if counts.min() == 0:
        counts = 1 + apportion(total - len(weights), weights)
    return counts


def cube_lattice(k: int, half: float) -> np.ndarray:
    """(k**3, 3) points of a k×k×k lattice filling [-half, half]^3, x-major order."""
    axis = np.linspace(-half, half, k) if k > 1 else np.zeros(1)
    return np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)


def edges(vertices: np.ndarray, pairs: np.ndarray, n: int) -> np.ndarray:
    """``n`` (n, 3) points on the edges ``pairs`` (E, 2) of a solid with ``vertices`` (V, 3).

    The vertices come first (n <= V: the first n); the other n - V drones are shared out as
    evenly as possible over the edges (`share`), each edge cut into equal steps.
    """
    if n <= len(vertices):
        return vertices[:n].copy()
    per = share(n - len(vertices), len(pairs))
    which = np.repeat(np.arange(len(pairs)), per)
    step = np.arange(n - len(vertices)) - np.repeat(np.cumsum(per) - per, per) + 1
    t = (step / (per[which] + 1))[:, None]
    a, b = vertices[pairs[which, 0]], vertices[pairs[which, 1]]
    return np.vstack([vertices, a + t * (b - a)])


def even_on_curve(curve: Callable[[np.ndarray], np.ndarray], n: int,
                  samples: int = 1 << 14) -> np.ndarray:
    """``n`` (n, 2) points at equal arc-length steps around a closed curve, the first at t = 0.

    curve: t (M,) rad in [0, 2 pi] -> (M, 2) points; sampled ``samples`` times to tabulate
    arc length, then evaluated exactly at the interpolated parameters (so every point lies
    on the curve; the steps are equal to about 1e-8 of the perimeter).
    """
    t = np.linspace(0.0, 2.0 * math.pi, samples + 1)
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(curve(t), axis=0), axis=1))])
    return curve(np.interp(cum[-1] * np.arange(n) / n, cum, t))


def min_spacing(points: np.ndarray) -> float:
    """Smallest distance between two of ``points`` (n, 3) m; inf when n < 2 (KD-tree).

    Remembered for the last few point sets: one plan asks it of the same goals several times
    (parser, warnings, read-back), 0.6 ms each at N = 1000."""
    points = np.ascontiguousarray(points, dtype=np.float64)
    if len(points) < 2:
        return math.inf
    return _min_spacing(points.shape, points.tobytes())


@functools.lru_cache(maxsize=16)
def _min_spacing(shape: tuple[int, ...], data: bytes) -> float:
    points = np.frombuffer(data, dtype=np.float64).reshape(shape)
    distances, _ = cKDTree(points).query(points, k=2)
    return float(distances[:, 1].min())


def either(spacing: object, **sizes: object) -> None:
    """ValueError when ``spacing`` and any of the ``sizes`` (keyword: value) are both given."""
    given = [key.replace("_", " ") for key, value in sizes.items() if value is not None]
    if spacing is not None and given:
        raise ValueError(f"give either the spacing or the {' and '.join(given)}, not both")


def size_for_spacing(make: Callable[[int, float], np.ndarray], n: int, spacing: object) -> float:
    """The size at which the closest two of ``make(n, size)`` are ``spacing`` m apart.

    make(n, size) -> (n, 3) m must scale linearly with ``size``; it is evaluated once at
    size 1. A single drone has no neighbour: it gets the size that two drones would.
    """
    spacing = positive("spacing", spacing)
    gap = min_spacing(make(max(n, 2), 1.0))
    if not 0.0 < gap < math.inf:
        raise ValueError("this shape cannot be sized by a spacing")
    return spacing / gap


def flat(xy: np.ndarray) -> np.ndarray:
    """(n, 3) float64 points in the XY plane (z = 0) from (n, 2) ``xy``."""
    return np.column_stack([xy, np.zeros(len(xy))]).astype(np.float64)


def centre_box(points: np.ndarray) -> np.ndarray:
    """``points`` (n, 3) shifted so that their bounding box is centred on the origin."""
    return points - (points.min(axis=0) + points.max(axis=0)) / 2.0


min_spacing.cache_clear = _min_spacing.cache_clear  # type: ignore[attr-defined]
