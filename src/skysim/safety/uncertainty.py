"""Per-drone position uncertainty in the safety filters: grown pair radii, fixed drones.

A drone whose reported position may be off by u_i m (``SwarmState.uncertainty_m``; on the
ROS 2 backend u_i = v_max x the age of its stale odometry) is an obstacle grown by u_i:
the APF repels and the CBF keeps every pair (i, j) at

    r_ij = r + u_i + u_j        (r = apf.r_min, or the CBF's r_safe),

and the drone itself is commanded zero velocity: it is not steered on data that old.
Without uncertainty (None, or all zero) the filters run their exact uncertain-free maths.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from skysim.types import SwarmState


def uncertainty_of(state: SwarmState) -> np.ndarray | None:
    """``state.uncertainty_m`` as a float64 (N,) array of m, or None when absent or all
    zero. Raises ValueError for a wrong shape or a negative or non-finite value."""
    raw = getattr(state, "uncertainty_m", None)
    if raw is None:
        return None
    u = np.asarray(raw, dtype=np.float64).reshape(-1)
    if u.shape != (state.n,):
        raise ValueError(f"uncertainty_m must have shape ({state.n},), got {u.shape}")
    if not (np.isfinite(u).all() and (u >= 0).all()):
        raise ValueError("uncertainty_m must be finite and >= 0")
    return u if u.any() else None


def grown_pairs(p: np.ndarray, r: float, u: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Index pairs (i, j), i < j, of drones at p (N, 3) m whose centre distance is up to
    about r + u_i + u_j, and that radius (P,) m per pair; u: (N,) m, uncertainties.

    The pairs within r come from one KD-tree query; the few uncertain drones add a ball
    query each, of radius r + u_k + max(u), so the cost grows with their neighbours only.
    Radii are widened by a relative 1e-9, as `skysim.safety.apf.candidate_pairs` does.
    """
    empty = np.empty(0, dtype=np.intp)
    if p.shape[0] < 2:
        return empty, empty, np.empty(0)
    tree = cKDTree(p, balanced_tree=False, compact_nodes=False)
    base = tree.query_pairs(r * (1.0 + 1e-9), output_type="ndarray")
    grown = np.flatnonzero(u > 0)
    hits = tree.query_ball_point(p[grown], (r + u[grown] + u.max()) * (1.0 + 1e-9))
    counts = np.fromiter((len(h) for h in hits), dtype=np.intp, count=grown.size)
    a = np.repeat(grown, counts)
    b = np.concatenate([np.asarray(h, dtype=np.intp) for h in hits]) if a.size else empty
    other = a != b
    extra = np.stack([np.minimum(a, b)[other], np.maximum(a, b)[other]], axis=1)
    pairs = np.unique(np.concatenate([base.reshape(-1, 2), extra]), axis=0)
    i, j = pairs[:, 0], pairs[:, 1]
    return i, j, r + u[i] + u[j]
