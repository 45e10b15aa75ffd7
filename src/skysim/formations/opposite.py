"""The drone directly opposite each drone: a minimum-cost matching to the point reflection.

Swap goals are ``positions[perm]`` with perm minimising the squared distances from each
drone's new place to the reflection of its old one through the centroid. Attempts, each
exact, cheapest first: the nearest reflection is already a bijection (centrally symmetric
formations, KD-tree); the lattice matching of ``staircase`` (the spawn grid, grids, stacked
layers: a few milliseconds at N = 1000); a dense assignment (N <= DENSE_ASSIGNMENT_MAX,
~30 ms at N = 1000); above that, a sparse assignment over nearest candidates.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.sparse import csr_array
from scipy.sparse.csgraph import min_weight_full_bipartite_matching
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from skysim.formations.staircase import staircase_matching
from skysim.types import as_points

DENSE_ASSIGNMENT_MAX = 2000
"""Above this many drones the opposite matching uses a sparse nearest-candidate graph."""


def opposite_permutation(positions: Any) -> np.ndarray:
    """(N,) int: ``perm[i]`` is the drone directly opposite drone i.

    The permutation minimises sum_i |positions[perm[i]] - (2c - positions[i])|^2, c the
    centroid. For a centrally symmetric formation (even-N circle, full grid) it is the exact
    involution. Swap goals are ``positions[perm]``.
    """
    points = as_points(positions)
    n = len(points)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    mirrored = 2.0 * points.mean(axis=0) - points
    tree = cKDTree(points)
    _, nearest = tree.query(mirrored, k=1)
    # Each row's minimum is a lower bound on its share, so a bijection of minima is optimal.
    if len(np.unique(nearest)) == n:
        return nearest.astype(np.int64)
    staircase = staircase_matching(points)
    if staircase is not None:
        return staircase
    if n <= DENSE_ASSIGNMENT_MAX:
        cost = cdist(mirrored, points, "sqeuclidean")  # 15x faster than broadcasting
        return linear_sum_assignment(cost)[1].astype(np.int64)
    return _sparse_opposite(points, mirrored, tree)


def _sparse_opposite(points: np.ndarray, mirrored: np.ndarray, tree: cKDTree) -> np.ndarray:
    """Optimal over the graph joining each drone to its k nearest reflections and each
    reflection to its k nearest drones (k grows until a full matching exists)."""
    n = len(points)
    mirror_tree = cKDTree(mirrored)
    k = 8
    while True:
        k = min(k, n)
        _, near_drones = tree.query(mirrored, k=k)
        _, near_mirrors = mirror_tree.query(points, k=k)
        own = np.repeat(np.arange(n), k)
        key = np.unique(np.concatenate([own * n + near_drones.ravel(),
                                        near_mirrors.ravel() * n + own]))
        rows, cols = key // n, key % n
        # +1 keeps zero-cost edges explicit; it adds n to every full matching alike.
        cost = ((mirrored[rows] - points[cols]) ** 2).sum(axis=1) + 1.0
        try:
            graph = csr_array((cost, (rows, cols)), shape=(n, n))
            return min_weight_full_bipartite_matching(graph)[1].astype(np.int64)
        except ValueError:
            if k == n:
                raise
            k *= 4
