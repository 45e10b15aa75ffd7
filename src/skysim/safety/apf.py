"""The paper's artificial potential field safety filter (Section 2.2, Eqs. 2-5), vectorised.

For drone i at p_i with goal g_i (all vectors world frame, X forward, Y left, Z up):

    v_att,i  = Kp (g_i - p_i)                                   (3)
    v_rep,ij = Krep (r_min - d_ij) n_ij   if d_ij < r_min       (4)
    v_tot,i  = v_att,i + sum_{j != i} v_rep,ij                   (2)
    v_cmd,i  = min(|v_tot,i|, v_max) v_tot,i / |v_tot,i|         (5)

with d_ij = |p_i - p_j| and n_ij = (p_i - p_j) / d_ij pointing away from neighbour j.

Attraction clamp (`ApfParams.clamp_attraction`): when True, v_att is saturated at v_max
before repulsion is added, so one neighbour inside r_min can always out-push the goal pull.
When False, the raw v_att of Eq. 3 enters Eq. 2. The published ROS node
(``swarm_controller_node.py``) computes the clamp but, with APF on, adds v_rep to the raw
attraction, i.e. behaves as ``clamp_attraction=False``.

Deadlocks (`ApfFilter`, ``ApfParams.deadlock``, on by default): Eqs. 2-5 have exact
equilibria short of the goals (the antipodal swap from a circle: every attraction balanced by
the repulsion), so the filter applies `skysim.safety.deadlock`'s right-hand rule to the
attraction of blocked drones; with no drone blocked the output is exactly Eqs. 2-5, and
``deadlock = false`` is the paper's filter. `apf_velocities` is always the pure Eqs. 2-5.

Coincident drones: for d_ij < COINCIDENT_M, n_ij is undefined; we use n_ij = sign(i - j) X,
so the lower-index drone of the pair is pushed towards -X and the higher-index one towards
+X with the full Krep (r_min - d_ij). This keeps n_ij = -n_ji and never produces NaN. (The
paper's node instead ignores pairs closer than 1 cm.)

Neighbours come from `scipy.spatial.cKDTree.query_pairs`; each pair is evaluated once and
its push is added to i and subtracted from j with one `np.bincount`.

Uncertain drones (``SwarmState.uncertainty_m``, `skysim.safety.uncertainty`): a pair acts
below r_min + u_i + u_j instead of r_min, with Krep (r_min + u_i + u_j - d_ij), and a drone
with u_i > 0 is commanded zero velocity. Without uncertainty the maths above is unchanged.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from skysim.config import ApfParams, Config
from skysim.safety.base import FILTERS
from skysim.safety.deadlock import DeadlockResolver
from skysim.safety.uncertainty import grown_pairs, uncertainty_of
from skysim.types import FilterResult, SwarmState, as_points

COINCIDENT_M = 1e-9
"""Below this centre distance, m, two drones count as coincident (see module docstring)."""


def check_inputs(positions: Any, goals: Any) -> tuple[np.ndarray, np.ndarray]:
    """Return positions and goals as float64 (N, 3) arrays, m, or raise ``ValueError``."""
    p = as_points(positions, "positions")
    g = as_points(goals, "goals")
    if g.shape != p.shape:
        raise ValueError(f"goals shape {g.shape} does not match positions shape {p.shape}")
    if not (np.isfinite(p).all() and np.isfinite(g).all()):
        raise ValueError("positions and goals must be finite")
    return p, g


def row_norms(v: np.ndarray) -> np.ndarray:
    """Euclidean norm of each row of v (N, 3) -> (N,)."""
    return np.sqrt(np.einsum("ij,ij->i", v, v))


def saturate(v: np.ndarray, v_max: float) -> np.ndarray:
    """Eq. 5 in place: scale rows of v (N, 3) m/s with |v| > v_max onto |v| = v_max.

    Rows at or below v_max (including zero rows) are multiplied by exactly 1.0, i.e. left
    unchanged. Returns the (N,) bool mask of rows that were scaled.
    """
    speed = row_norms(v)
    v *= (v_max / np.maximum(speed, v_max))[:, None]
    return speed > v_max


def attraction(p: np.ndarray, g: np.ndarray, params: ApfParams) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 3: v_att = Kp (g - p), (N, 3) m/s, clamped at v_max if ``params.clamp_attraction``.

    Returns (v_att, clamped) where clamped (N,) bool marks rows the clamp shortened.
    """
    v = params.kp * (g - p)
    if params.clamp_attraction:
        return v, saturate(v, params.v_max)
    return v, np.zeros(p.shape[0], dtype=bool)


def candidate_pairs(p: np.ndarray, r: float) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs (i, j), i < j, of drones with centre distance up to about r, m.

    p: (N, 3) m. Returns two (P,) int arrays. The search radius is widened by a relative
    1e-9 so no pair at d < r is lost to rounding; `repulsion` applies the exact test.
    An unbalanced tree builds fastest; measured, it beats all-pairs distances from N ~ 15
    and a sorted cell list by ~4x at N = 1000.
    """
    if p.shape[0] < 2:
        empty = np.empty(0, dtype=np.intp)
        return empty, empty
    tree = cKDTree(p, balanced_tree=False, compact_nodes=False)
    pairs = tree.query_pairs(r * (1.0 + 1e-9), output_type="ndarray")
    return pairs[:, 0], pairs[:, 1]


def repulsion(p: np.ndarray, i: np.ndarray, j: np.ndarray, params: ApfParams,
              radius: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eqs. 4 and 2: summed repulsion on every drone from candidate pairs (i, j).

    Candidates at d_ij >= r_min (or their own ``radius`` (P,) m, where uncertainty grew
    it) are dropped here, so the boundary is exactly Eq. 4's strict inequality. Returns
    (v_rep (N, 3) m/s, pair i, pair j) for the pairs that acted.
    """
    diff = p.take(i, axis=0)
    diff -= p.take(j, axis=0)
    d = row_norms(diff)
    r: float | np.ndarray = params.r_min if radius is None else radius
    acting = d < r
    if not acting.all():
        i, j, diff, d = i[acting], j[acting], diff[acting], d[acting]
        r = r if radius is None else r[acting]
    coincident = d < COINCIDENT_M
    if coincident.any():
        diff[coincident] = (-1.0, 0.0, 0.0)  # n_ij = sign(i - j) X, as i < j
        scale = params.krep * (r - d) / np.where(coincident, 1.0, d)
    else:
        scale = params.krep * (r - d) / d
    diff *= scale[:, None]  # now push_ij = v_rep,ij; it acts on i and -push_ij on j
    n = p.shape[0]
    v_rep = np.empty((n, 3))
    for axis in range(3):  # three bincounts beat np.add.at by ~10x
        push = diff[:, axis]
        v_rep[:, axis] = np.bincount(i, push, n) - np.bincount(j, push, n)
    return v_rep, i, j


def apf_velocities(positions: Any, goals: Any, params: ApfParams,
                   uncertainty: np.ndarray | None = None
                   ) -> tuple[np.ndarray, np.ndarray, dict[str, int]]:
    """The APF safety filter, Eqs. 2-5, for the whole swarm at once.

    positions: (N, 3) m, world. goals: (N, 3) m, world, row i is drone i's goal.
    uncertainty: (N,) m or None (see the module docstring).
    Returns (velocities (N, 3) m/s world, active (N,) bool, info) where active is True for
    drones that felt repulsion or whose command a v_max saturation changed, and info is
    ``{"pairs": pairs inside r_min, "saturated": drones whose command was saturated}``.
    Raises ValueError for mismatched shapes or non-finite input.
    """
    p, g = check_inputs(positions, goals)
    v, clamped = attraction(p, g, params)
    v, active, _, info = apf_command(p, v, clamped, params, uncertainty)
    return v, active, info


def apf_command(p: np.ndarray, v_att: np.ndarray, clamped: np.ndarray, params: ApfParams,
                uncertainty: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[str, int]]:
    """Eqs. 4, 2 and 5 on a given attraction: v_cmd = sat(v_att + sum_j v_rep,ij, v_max).

    p: (N, 3) m, world. v_att: (N, 3) m/s, overwritten with the command. clamped: (N,) bool,
    rows the attraction clamp shortened. uncertainty: (N,) m or None: pairs act inside
    r_min + u_i + u_j and drones with u_i > 0 get zero. Returns (velocities (N, 3) m/s,
    active (N,) bool, repelled (N,) bool: drones with a neighbour inside their pair's
    radius, info as `apf_velocities`).
    """
    v = v_att
    radius = None
    if uncertainty is None:
        i, j = candidate_pairs(p, params.r_min)
    else:
        i, j, radius = grown_pairs(p, params.r_min, uncertainty)
    repelled = np.zeros(p.shape[0], dtype=bool)
    pairs = 0
    if i.size:
        v_rep, i, j = repulsion(p, i, j, params, radius)
        pairs = int(i.size)
        if pairs:
            v += v_rep
            repelled[i] = True
            repelled[j] = True
    saturated = saturate(v, params.v_max) | clamped
    active = repelled | saturated
    if uncertainty is not None:
        fixed = uncertainty > 0
        v[fixed] = 0.0
        active |= fixed
    return v, active, repelled, {"pairs": pairs, "saturated": int(saturated.sum())}


def apf_params(settings: Config | ApfParams | None) -> ApfParams:
    """The validated APF parameters of a Config, an ApfParams, or the paper's defaults."""
    params = settings.apf if isinstance(settings, Config) else settings or ApfParams()
    params.validate()
    return params


@FILTERS.register("apf")
class ApfFilter:
    """The paper's APF safety filter as a `SafetyFilter`; build with a Config or ApfParams.

    With ``apf.deadlock`` (the default) it keeps `skysim.safety.deadlock`'s per-drone blocked
    timers, the same resolver the CBF uses (thresholds from ``Config.cbf``; the defaults when
    built from bare ApfParams): a drone the repulsion holds short of its goal has its
    attraction turned to the right, so the symmetric equilibrium of an antipodal swap becomes
    a roundabout. Only the attraction entering Eq. 2 changes; while no drone is blocked the
    output is exactly Eqs. 2-5. With the raw attraction (``clamp_attraction = false``) the
    resolver sees the clamped one and its change is added to the raw one.
    """

    name = "apf"

    def __init__(self, settings: Config | ApfParams | None = None) -> None:
        self.params = apf_params(settings)
        self.deadlock: DeadlockResolver | None = None
        if self.params.deadlock:
            config = settings if isinstance(settings, Config) else Config()
            self.deadlock = DeadlockResolver(config.cbf, self.params.r_min,
                                             config.sim.goal_tolerance_m, config.geofence.z_max)

    def filter(self, state: SwarmState, goals: np.ndarray, dt: float) -> FilterResult:
        """goals: (N, 3) m, world; dt: s (advances the deadlock timers; Eqs. 2-5 do not
        use it). Returns velocities (N, 3) m/s world, bounded by v_max."""
        uncertainty = uncertainty_of(state)
        if self.deadlock is None:
            velocities, active, info = apf_velocities(state.positions, goals, self.params,
                                                      uncertainty)
            return FilterResult(velocities, active, info)
        p, g = check_inputs(state.positions, goals)
        v_att, clamped = attraction(p, g, self.params)
        clamp = self.params.clamp_attraction
        nominal = v_att.copy()  # the resolver keeps it (and its bias); apf_command does not
        if not clamp:
            saturate(nominal, self.params.v_max)  # the resolver judges the clamped one
        biased = self.deadlock.bias(p, g, nominal)
        if biased is not nominal:
            v_att = biased.copy() if clamp else v_att + (biased - nominal)
        velocities, active, repelled, info = apf_command(p, v_att, clamped, self.params,
                                                         uncertainty)
        info.update(self.deadlock.update(p, g, nominal, velocities, dt, crowded=repelled))
        if uncertainty is not None:
            self.deadlock.blocked_s[uncertainty > 0] = 0.0  # held on purpose, not blocked
        return FilterResult(velocities, active, info)
