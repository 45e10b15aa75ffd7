"""The two QP solvers of the CBF filter (maths in `skysim.safety.cbf`), and their certificate.

Both solve   min_u sum_i |u_i - u0_i|^2   subject to linear barrier rows and a box.

- `solve_decentralised`: each drone's own 3-variable QP (its half of every pair row, its
  geofence box), all drones at once. Hildreth's dual coordinate ascent, vectorised over
  drones: constraint slot k of every drone is updated in one numpy step (a documented
  per-slot loop, K <= ~20 slots, not a per-drone loop), the box by exact coordinate-wise
  dual steps. After a fixed number of sweeps the iterate is *certified*: each drone's
  velocity is scaled towards zero just enough to satisfy all its rows (possible because
  every row has c <= 0 (recovery rows are certified as c = 0), so u = 0 is feasible and
  the feasible set is convex), then
  saturated radially to |u| <= v_max (scaling again keeps every row). So the output is
  feasible whatever the convergence; only optimality is approximate.
- `solve_osqp`: the centralised sparse QP over all 3N velocities with OSQP (the ``osqp``
  package, imported here only when called). The speed ball is replaced by a polytope
  inside it (see `speed_polytope_rows`); the OSQP answer is certified by one global
  scaling towards zero.
"""

from __future__ import annotations

from typing import Any

import numpy as np

_PAD_C = -1e9  # padding rows a = 0, c = -1e9 never bind


def slots(owner: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Order rows by owner and number them within it: (order, slot (R,), K = max slots)."""
    order = np.argsort(owner, kind="stable")
    sorted_owner = owner[order]
    counts = np.bincount(sorted_owner, minlength=n)
    starts = np.cumsum(counts) - counts
    slot = np.arange(owner.size) - starts[sorted_owner]
    return order, slot, int(counts.max(initial=0))


def solve_decentralised(u0: np.ndarray, owner: np.ndarray, a: np.ndarray, c: np.ndarray,
                        lo: np.ndarray, hi: np.ndarray, v_max: float, sweeps: int
                        ) -> tuple[np.ndarray, dict[str, Any]]:
    """Per-drone QPs: min |u_i - u0_i|^2 s.t. a_r . u_owner(r) >= c_r, lo_i <= u_i <= hi_i.

    u0, lo, hi: (N, 3) m/s; owner: (R,) int; a: (R, 3) unit normals; c: (R,) m/s.
    Returns (u (N, 3) m/s with |u_i| <= v_max, info) where info has ``sweeps`` (run),
    ``residual_mps`` (worst row violation before the certificate) and ``certified``
    (drones the certificate slowed).
    """
    u = np.clip(u0, lo, hi)
    info: dict[str, Any] = {"sweeps": 0, "residual_mps": 0.0, "certified": 0}
    if owner.size == 0:
        return _saturate(u, v_max), info
    counts = np.bincount(owner, minlength=u0.shape[0])
    drones = np.argsort(-counts, kind="stable")[: int((counts > 0).sum())]
    rank = np.empty(u0.shape[0], dtype=np.intp)
    rank[drones] = np.arange(drones.size)
    local = rank[owner]  # drones with the most rows first: slot k is a prefix of them
    order, slot, k = slots(local, drones.size)
    A = np.zeros((k, 3, drones.size))
    C = np.full((k, drones.size), _PAD_C)
    A[slot, :, local[order]] = a[order]
    C[slot, local[order]] = c[order]
    prefix = np.array([(counts[drones] > s).sum() for s in range(k)])
    w, done = _hildreth(u0[drones].T.copy(), A, C, lo[drones].T, hi[drones].T, prefix,
                        sweeps)
    values = np.einsum("kjm,jm->km", A, w)
    info.update(sweeps=done, residual_mps=float(max((C - values).max(initial=0.0), 0.0)))
    scale = certificate_scale(values.T, C.T)
    info["certified"] = int((scale < 1.0).sum())
    u[drones] = (w * scale).T
    return _saturate(u, v_max), info


def _hildreth(u: np.ndarray, A: np.ndarray, C: np.ndarray, lo: np.ndarray, hi: np.ndarray,
              prefix: np.ndarray, sweeps: int, tol: float = 1e-5) -> tuple[np.ndarray, int]:
    """Dual coordinate ascent for M small QPs, component-major: u, lo, hi (3, M) m/s,
    A (K, 3, M) unit or zero rows, C (K, M); slot k concerns drones [:prefix[k]] only.
    Stops early once a sweep leaves every row within ``tol`` m/s. Returns (u, sweeps)."""
    lam = np.zeros(C.shape)
    nu = np.zeros(u.shape)  # box multipliers (signed): u = u0 + sum_k lam_k a_k + nu
    for sweep in range(1, sweeps + 1):
        worst = 0.0
        for k, m in enumerate(prefix):
            ak, uk = A[k, :, :m], u[:, :m]
            step = C[k, :m] - (ak[0] * uk[0] + ak[1] * uk[1] + ak[2] * uk[2])
            worst = max(worst, float(step.max()))
            np.maximum(step, -lam[k, :m], out=step)
            lam[k, :m] += step
            uk += step * ak
        free = u - nu
        np.clip(free, lo, hi, out=u)
        nu = u - free
        if worst <= tol:
            return u, sweep
    return u, sweeps


def certificate_scale(values: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Largest s in [0, 1] per drone with s * values >= min(bounds, 0) on every row.

    values, bounds: (M, K) m/s (a . u and c per slot). A recovery row (bound > 0: a pair
    already closer than r_safe) is certified as bound 0, "do not approach", which u = 0
    meets; moving apart at the requested rate stays best effort.
    """
    bounds = np.minimum(bounds, 0.0)
    bad = values < bounds
    ratio = np.where(bad, bounds / np.where(bad, values, -1.0), 1.0)
    return np.clip(ratio.min(axis=1, initial=1.0), 0.0, 1.0)


def _saturate(u: np.ndarray, v_max: float) -> np.ndarray:
    speed = np.sqrt(np.einsum("ij,ij->i", u, u))
    u *= (v_max / np.maximum(speed, v_max))[:, None]
    return u


def speed_polytope_rows(u0: np.ndarray, v_max: float
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A polytope inside the ball |u| <= v_max whose boundary holds u0_i/|u0_i| v_max.

    In the frame e1 = u0/|u0| (X if u0 = 0), e2 = e1 x Z-ish, e3 = e1 x e2, with t = 0.6,
    a = 0.5 v_max, b = 0.7 v_max: e1.u + t|e2.u| <= v_max, e1.u + t|e3.u| <= v_max,
    |e2.u| <= a, |e3.u| <= a, e1.u >= -b. Its vertices (v_max - t a, +-a, +-a) and
    (-b, +-a, +-a) have |u|^2 = 0.99 v_max^2, so it lies inside the ball; it holds u0 when
    |u0| <= v_max. Returns (rows (N, 7, 3), lower (7,), upper (7,)) in m/s.
    """
    speed = np.linalg.norm(u0, axis=1, keepdims=True)
    e1 = np.where(speed > 1e-12, u0 / np.maximum(speed, 1e-300), (1.0, 0.0, 0.0))
    helper = np.where(np.abs(e1[:, 2:3]) < 0.9, (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))
    e2 = np.cross(helper, e1)
    e2 /= np.linalg.norm(e2, axis=1, keepdims=True)
    e3 = np.cross(e1, e2)
    t, a, b = 0.6, 0.5 * v_max, 0.7 * v_max
    rows = np.stack([e1 + t * e2, e1 - t * e2, e1 + t * e3, e1 - t * e3, e2, e3, e1], axis=1)
    inf = np.inf
    lower = np.array([-inf, -inf, -inf, -inf, -a, -a, -b])
    upper = np.array([v_max, v_max, v_max, v_max, a, a, v_max])
    return rows, lower, upper


def solve_osqp(u0: np.ndarray, pair_i: np.ndarray, pair_j: np.ndarray, normal: np.ndarray,
               rel_c: np.ndarray, lo: np.ndarray, hi: np.ndarray, v_max: float,
               fixed: np.ndarray | None = None) -> tuple[np.ndarray | None, dict[str, Any]]:
    """The centralised QP: min |u - u0|^2 s.t. normal_p . (u_i - u_j) >= rel_c_p, the box,
    and `speed_polytope_rows`; fixed: (N,) bool, drones whose box is closed at 0 (their
    answer is set to exactly 0 before the certificate, which OSQP's tolerance would
    otherwise turn into a zero scale for everyone). Returns (u (N, 3) m/s or None if OSQP
    failed, info)."""
    import osqp
    from scipy import sparse

    n, p = u0.shape[0], pair_i.size
    rows, poly_lo, poly_hi = speed_polytope_rows(u0, v_max)
    r = np.arange(p)
    pair_rows = sparse.csc_matrix(
        (np.concatenate([normal, -normal], axis=1).ravel(),
         (np.repeat(r, 6), np.concatenate([3 * pair_i[:, None] + np.arange(3),
                                           3 * pair_j[:, None] + np.arange(3)], 1).ravel())),
        shape=(p, 3 * n))
    poly = sparse.block_diag(list(rows), format="csc") if n else sparse.csc_matrix((0, 0))
    A = sparse.vstack([pair_rows, sparse.identity(3 * n, format="csc"), poly], format="csc")
    lower = np.concatenate([rel_c, lo.ravel(), np.tile(poly_lo, n)])
    upper = np.concatenate([np.full(p, np.inf), hi.ravel(), np.tile(poly_hi, n)])
    solver = osqp.OSQP()
    solver.setup(P=sparse.identity(3 * n, format="csc"), q=-u0.ravel(), A=A, l=lower,
                 u=upper, verbose=False, eps_abs=1e-6, eps_rel=1e-6, max_iter=4000,
                 polishing=False)
    result = solver.solve(raise_error=False)
    status = str(result.info.status)
    if result.x is None or "solved" not in status.lower() or "inaccurate" in status.lower():
        return None, {"osqp_status": status}
    x = np.asarray(result.x, dtype=np.float64)
    if fixed is not None:
        x.reshape(n, 3)[fixed] = 0.0
    values = A @ x
    s = _global_scale(values, np.minimum(lower, 0.0), np.maximum(upper, 0.0))
    return (x * s).reshape(n, 3), {"osqp_status": status, "osqp_iter": int(result.info.iter),
                                   "certified_scale": s}


def _global_scale(values: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> float:
    """Largest s in [0, 1] with lower <= s * values <= upper (all lower <= 0 <= upper)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        low = np.where(values < lower, lower / values, 1.0)
        high = np.where(values > upper, upper / values, 1.0)
    return float(np.clip(min(low.min(initial=1.0), high.min(initial=1.0)), 0.0, 1.0))
