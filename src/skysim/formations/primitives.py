"""What the shape generators share: checked parameters and geometric building blocks.

Used by `skysim.formations.shapes` (flat figures) and `skysim.formations.solids` (3D ones).
Errors are ``ValueError`` with a message meant for the user.
"""

from __future__ import annotations

import math

import numpy as np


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
    return number


def regular(sides: int, radius: float, phase: float) -> np.ndarray:
    """(sides, 2) vertices of a regular polygon, counter-clockwise from angle ``phase``."""
    theta = phase + 2.0 * math.pi * np.arange(sides) / sides
    return radius * np.column_stack([np.cos(theta), np.sin(theta)])


def outline(corners: np.ndarray, anchors: np.ndarray, n: int) -> np.ndarray:
    """``n`` (n, 2) points on the closed polyline through ``corners`` (M, 2).

    The ``anchors`` (sorted corner indices) come first; the rest are shared out as evenly as
    possible over the stretches between consecutive anchors, each stretch cut into equal
    arc-length steps.
    """
    k = len(anchors)
    if n <= k:
        return corners[anchors[(np.arange(n) * k) // n]]
    closed = np.vstack([corners, corners[:1]])
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    start = cum[anchors]
    stretch = np.diff(np.append(start, start[0] + cum[-1]))
    extra = n - k
    per = np.full(k, extra // k)
    if extra % k:
        per[(np.arange(extra % k) * k) // (extra % k)] += 1
    which = np.repeat(np.arange(k), per)
    step = np.arange(extra) - np.repeat(np.cumsum(per) - per, per) + 1
    s = np.mod(start[which] + stretch[which] * step / (per[which] + 1), cum[-1])
    fill = np.column_stack([np.interp(s, cum, closed[:, 0]), np.interp(s, cum, closed[:, 1])])
    return np.vstack([corners[anchors], fill])


def apportion(total: int, weights: np.ndarray) -> np.ndarray:
    """Split ``total`` into integers proportional to ``weights`` (largest remainder)."""
    share = total * weights / weights.sum()
    counts = np.floor(share).astype(np.int64)
    order = np.argsort(-(share - counts), kind="stable")
    counts[order[: total - counts.sum()]] += 1
    return counts


def cube_lattice(k: int, half: float) -> np.ndarray:
    """(k**3, 3) points of a k×k×k lattice filling [-half, half]^3, x-major order."""
    axis = np.linspace(-half, half, k) if k > 1 else np.zeros(1)
    return np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)
