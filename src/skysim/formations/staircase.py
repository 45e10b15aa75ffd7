"""The opposite matching on a lattice, exact in milliseconds: a per-axis bound and prices.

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
paths: about 2 ms at N = 1000 where a dense assignment takes 30 ms.

Where no such matching exists (on the spawn grid, 41 of the sizes up to 1000: 535-623, a
part-filled second layer) a few drones are left over, and the matching is finished as a
Hungarian method would. Up to terms in i or j alone, C_ij is 2 q_i . q_j, and each axis
gives prices u(a) + v(b) <= a b for all values, with equality on its staircase
(`_axis_prices`). Their sums U_i + V_j are feasible dual prices for the whole problem,
tight exactly on the allowed pairs, so the matching so far is optimal for what it covers.
Each left-over drone then takes the shortest augmenting path in the reduced costs
q_i . q_j - U_i - V_j >= 0 (a Dijkstra that walks the zero-cost steps through the
allowed pairs in Python and relaxes each distance level in one numpy block), and the
prices are raised along it so the new matching stays tight: exact, 3-7 ms at those sizes
where the dense assignment takes 10-28 ms. The answer is checked against the dual bound
before it is returned; off a lattice, or with more than MAX_LEFT_OVER drones left over,
None is returned and a dense solver takes over.
"""

from __future__ import annotations

import itertools
from collections import deque

import numpy as np

MAX_RANGE_VALUES = 27
"""Partner values per drone (product over axes) above which the lattice path is not tried."""

MAX_LEFT_OVER = 16
"""Drones left over by the allowed pairs above which the dense solver is left to finish."""


def staircase_matching(points: np.ndarray) -> np.ndarray | None:
    """(N,) int, the optimal opposite permutation of ``points`` (N, 3) m, or None when the
    points are not lattice-like (see MAX_RANGE_VALUES) or the allowed pairs leave more than
    MAX_LEFT_OVER drones unmatched."""
    n = len(points)
    centred = points - points.mean(axis=0)
    axes = [_axis_staircase(centred[:, k]) for k in range(3)]
    pairs = _allowed_pairs(axes, n)
    if pairs is None:
        return None
    col_of, row_of, partners = _greedy_matching(points, *pairs)
    left = [i for i in range(n) if col_of[i] < 0 and not _augment(i, partners, col_of, row_of)]
    if len(left) > MAX_LEFT_OVER:
        return None
    perm = np.asarray(col_of, dtype=np.int64)
    bound = sum(axis.bound for axis in axes)
    if left:
        prices = [_axis_prices(centred[:, k]) for k in range(3)]
        rows, cols = (sum(p[side] for p in prices) for side in (0, 1))
        _finish(centred, perm, np.asarray(row_of, dtype=np.int64), rows, cols, partners, left)
        bound = 2.0 * float((centred ** 2).sum() + rows.sum() + cols.sum())
    cost = float(((centred + centred[perm]) ** 2).sum())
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


def _axis_prices(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row and column prices (N,) m^2 of each drone on one axis, ``values`` (N,) m centred:
    u(a) + v(b) <= a b for every two values, with equality exactly on the staircase.

    Walking the staircase from (lowest value, its partner) on, each step to the next value
    a' along partner b moves u by (a' - a) b, and v is then set tight. Where both values
    step at once (a corner) u moves by (a' - a) times the mean of the two partners, so
    both pairs beside the corner are strictly positive. a b is Monge on anti-sorted values,
    so prices tight on a staircase are feasible everywhere.
    """
    distinct, group, count = np.unique(values, return_inverse=True, return_counts=True)
    ranked = np.repeat(np.arange(len(distinct)), count)
    steps = np.column_stack([ranked, ranked[::-1]])        # (value, partner) by rank
    steps = steps[np.r_[True, (np.diff(steps, axis=0) != 0).any(axis=1)]].tolist()
    a = distinct.tolist()
    u, v = [0.0] * len(a), [0.0] * len(a)
    g, h = steps[0]
    v[h] = a[g] * a[h]
    for g2, h2 in steps[1:]:
        if g2 != g:
            u[g2] = u[g] + (a[g2] - a[g]) * (a[h] if h2 == h else 0.5 * (a[h] + a[h2]))
        if h2 != h:
            v[h2] = a[g2] * a[h2] - u[g2]
        g, h = g2, h2
    return np.asarray(u)[group], np.asarray(v)[group]


def _finish(q: np.ndarray, col_of: np.ndarray, row_of: np.ndarray, rows: np.ndarray,
            cols: np.ndarray, partners: list[list[int]], left: list[int]) -> None:
    """Match each ``left`` drone by a shortest augmenting path in the reduced costs
    q_i . q_j - rows_i - cols_j (all >= 0, 0 on the matching), then raise the prices by
    delta - distance on everything the search settled, so the path and the matching are
    tight again (the Hungarian step). Updates col_of, row_of, rows and cols in place."""
    tol = 1e-9 * (1.0 + float((q ** 2).sum(axis=1).max()))
    for start in left:
        end, delta, dist, settled, pred = _shortest_path(
            start, q, rows, cols, row_of, partners, tol)
        reached = np.flatnonzero(settled)
        gain = delta - dist[reached]
        matched = row_of[reached] >= 0
        rows[start] += delta
        rows[row_of[reached[matched]]] += gain[matched]
        cols[reached] -= gain
        while True:
            i = pred[end]
            row_of[end], end, col_of[i] = i, col_of[i], end
            if i == start:
                break


def _shortest_path(start: int, q: np.ndarray, rows: np.ndarray, cols: np.ndarray,
                   row_of: np.ndarray, partners: list[list[int]], tol: float
                   ) -> tuple[int, float, np.ndarray, np.ndarray, np.ndarray]:
    """Dijkstra from drone ``start`` to the nearest free place, by distance levels.

    At each level the zero-cost steps (mostly allowed pairs) are walked in Python; then
    every drone settled at the level is relaxed against all places in one block, which
    also catches zero-cost edges outside the allowed pairs. Returns the free place, its
    distance delta, the distances (N,), the settled places (N,) bool and their
    predecessors (N,)."""
    n = len(q)
    dist, pred = np.full(n, np.inf), np.full(n, -1)
    done = bytearray(n)                    # settled places, shared with the bool view
    settled = np.frombuffer(done, dtype=bool)
    walk = _ZeroSteps(q, rows, cols, row_of, partners, tol, done)
    level, queue = 0.0, [start]
    while True:
        end = walk(queue)                  # appends each drone it reaches to queue
        dist[walk.places], pred[walk.places] = level, walk.drones
        if end >= 0:
            return end, level, dist, settled, pred
        drones = np.asarray(queue)
        block = q[drones] @ q.T
        block += (level - rows[drones])[:, None]
        reach = block.min(axis=0) - cols
        better = np.flatnonzero((reach < dist - tol) & ~settled)
        dist[better] = reach[better]
        pred[better] = drones[block[:, better].argmin(axis=0)]
        level = float(dist[~settled].min())
        new = np.flatnonzero(~settled & (dist <= level + tol))
        settled[new] = True
        free = new[row_of[new] < 0]
        if len(free):
            return int(free[0]), level, dist, settled, pred
        queue = row_of[new].tolist()


class _ZeroSteps:
    """Breadth-first walk of the zero reduced-cost steps inside the allowed pairs."""

    def __init__(self, q: np.ndarray, rows: np.ndarray, cols: np.ndarray,
                 row_of: np.ndarray, partners: list[list[int]], tol: float,
                 done: bytearray) -> None:
        self.points, self.rows, self.cols = q.tolist(), rows.tolist(), cols.tolist()
        self.row_of, self.partners, self.tol, self.done = row_of.tolist(), partners, tol, done
        self.places: list[int] = []
        self.drones: list[int] = []

    def __call__(self, queue: list[int]) -> int:
        """Settle every place reached from ``queue`` at no cost (recorded in places and
        drones), appending their drones to queue; the free place reached, or -1."""
        points, cols, row_of, done = self.points, self.cols, self.row_of, self.done
        self.places, self.drones = [], []
        for i in queue:                    # the queue grows while it is walked
            x, y, z = points[i]
            price = self.rows[i] + self.tol
            for j in self.partners[i]:
                if done[j]:
                    continue
                a, b, c = points[j]
                if x * a + y * b + z * c - cols[j] > price:
                    continue
                done[j] = 1
                self.places.append(j)
                self.drones.append(i)
                if row_of[j] < 0:
                    return j
                queue.append(row_of[j])
        return -1
