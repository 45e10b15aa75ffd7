"""The opposite matching on a lattice, exact in milliseconds: a per-axis bound.

With c the centroid and q = p - c, sending drone i to drone j's place costs

    C_ij = |p_j - (2c - p_i)|^2 = |q_i + q_j|^2 = sum over axes k of (q_ik + q_jk)^2,

a sum of one-axis costs. On one axis a permutation costs least when the values are paired
anti-sorted (largest with smallest), which pairs each run of equal values with a run of one
or two partner values: a staircase. The three one-axis optima add up to a lower bound on
the matching, and a permutation that reaches it is optimal. It is reached exactly when
every drone is matched inside the pairs that all three staircases allow (on a staircase
the transport between value groups is unique, so any perfect matching there has the
anti-sorted pairing on each axis). On a lattice (the spawn grid, grids, stacked layers)
such a matching is found greedily, each drone in lexicographic order taking its free
partner latest in that order (the one-axis anti-sort, generalised), then by augmenting
paths: about 2 ms at N = 1000 where a dense assignment takes 30 ms. The answer is checked
against the bound before it is returned.

Where no such matching exists (on the spawn grid, 41 of the sizes up to 1000: 535-623, a
part-filled second layer) or off a lattice, None is returned and a dense solver takes over.
"""

from __future__ import annotations

import itertools
from collections import deque

import numpy as np

MAX_RANGE_VALUES = 27
"""Partner values per drone (product over axes) above which the lattice path is not tried."""


def staircase_matching(points: np.ndarray) -> np.ndarray | None:
    """(N,) int, the optimal opposite permutation of ``points`` (N, 3) m, or None when no
    perfect matching lies inside the pairs every axis allows (the bound is out of reach, or
    the points are not lattice-like: see MAX_RANGE_VALUES)."""
    n = len(points)
    centred = points - points.mean(axis=0)
    axes = [_axis_staircase(centred[:, k]) for k in range(3)]
    pairs = _allowed_pairs(axes, n)
    if pairs is None:
        return None
    col_of, row_of, partners = _greedy_matching(points, *pairs)
    if not all(_augment(i, partners, col_of, row_of) for i in range(n) if col_of[i] < 0):
        return None
    perm = np.asarray(col_of, dtype=np.int64)
    cost = float(((centred + centred[perm]) ** 2).sum())
    bound = sum(axis.bound for axis in axes)
    return perm if cost <= bound + 1e-9 * (1.0 + bound) else None


class _Axis:
    """One axis: each drone's value group and each group's run of partner groups."""

    def __init__(self, group: np.ndarray, first: np.ndarray, last: np.ndarray,
                 bound: float) -> None:
        self.group = group                   # (N,) index of each drone's value, ascending
        self.first, self.last = first, last  # (G,) partner groups allowed, inclusive run
        self.bound = bound                   # m^2, the one-axis optimum


def _axis_staircase(values: np.ndarray) -> _Axis:
    """The anti-sorted pairing of ``values`` (N,) m (centred) as runs of value groups."""
    distinct, group, count = np.unique(values, return_inverse=True, return_counts=True)
    ends = np.cumsum(count)
    partner_of_rank = np.repeat(np.arange(len(distinct)), count)[::-1]
    first = partner_of_rank[ends - 1]      # partner groups descend as ranks ascend
    last = partner_of_rank[ends - count]
    ordered = distinct[np.repeat(np.arange(len(distinct)), count)]
    bound = float(((ordered + ordered[::-1]) ** 2).sum())
    return _Axis(group, first, last, bound)


def _allowed_pairs(axes: list[_Axis], n: int) -> tuple[np.ndarray, np.ndarray] | None:
    """(rows, cols) of every drone pair allowed on all three axes, or
    None if a run spans too many values or some drone has no allowed partner."""
    starts = [axis.first[axis.group] for axis in axes]     # (N,) per axis, per drone
    widths = [(axis.last - axis.first + 1)[axis.group] for axis in axes]
    widest = [int(w.max()) for w in widths]
    if np.prod(widest) > MAX_RANGE_VALUES:
        return None
    sizes = [len(axis.first) for axis in axes]

    def code(g0: np.ndarray, g1: np.ndarray, g2: np.ndarray) -> np.ndarray:
        return (g0 * sizes[1] + g1) * sizes[2] + g2

    keys = code(*(axis.group for axis in axes))
    order = np.argsort(keys)
    sorted_keys = keys[order]
    rows, cols = [], []
    for offset in itertools.product(*(range(w) for w in widest)):
        fits = np.logical_and.reduce([o < w for o, w in zip(offset, widths, strict=True)])
        want = code(*(start + o for start, o in zip(starts, offset, strict=True)))
        at = np.minimum(np.searchsorted(sorted_keys, want), n - 1)
        fits &= sorted_keys[at] == want
        rows.append(np.nonzero(fits)[0])
        cols.append(order[at[fits]])
    rows_all, cols_all = np.concatenate(rows), np.concatenate(cols)
    if len(np.unique(rows_all)) < n:
        return None
    return rows_all, cols_all


def _greedy_matching(points: np.ndarray, rows: np.ndarray, cols: np.ndarray
                     ) -> tuple[list[int], list[int], list[list[int]]]:
    """Greedy matching inside the allowed pairs: col_of (N,), row_of (N,) (-1 unmatched) and
    each row's partners, latest first in lexicographic (y, x, z) order."""
    n = len(points)
    order = np.lexsort((points[:, 2], points[:, 0], points[:, 1]))
    rank = np.empty(n, dtype=np.int64)
    rank[order] = np.arange(n)
    by_row_then_latest = np.lexsort((-rank[cols], rows))
    rows, cols = rows[by_row_then_latest], cols[by_row_then_latest]
    bounds = np.searchsorted(rows, np.arange(n + 1)).tolist()
    flat = cols.tolist()
    partners = [flat[bounds[i]:bounds[i + 1]] for i in range(n)]
    col_of, row_of = [-1] * n, [-1] * n
    for i in order.tolist():
        for j in partners[i]:
            if row_of[j] < 0:
                col_of[i], row_of[j] = j, i
                break
    return col_of, row_of, partners


def _augment(start: int, partners: list[list[int]], col_of: list[int],
             row_of: list[int]) -> bool:
    """Breadth-first augmenting path from the unmatched row ``start`` inside the allowed
    pairs; flips it and returns True if one exists."""
    came_from: dict[int, int] = {}
    queue, seen = deque([start]), {start}
    while queue:
        row = queue.popleft()
        for col in partners[row]:
            if col in came_from:
                continue
            came_from[col] = row
            if row_of[col] < 0:
                while True:
                    row = came_from[col]
                    col_of[row], row_of[col], col = col, row, col_of[row]
                    if row == start:
                        return True
            if row_of[col] not in seen:
                seen.add(row_of[col])
                queue.append(row_of[col])
    return False
