"""A discrete-time control-barrier-function (CBF) safety filter: ``--filter cbf``.

Every tick it returns the velocities closest to the nominal ones (the APF attraction
u0_i = sat(Kp (g_i - p_i), v_max), plus the deadlock resolver's bias) that keep the swarm
safe *over the whole 20 Hz step*, not only in continuous time.

Model: the backend holds u_i for dt (single integrator), p_i+ = p_i + u_i dt.

Pairs. With p_ij = p_i - p_j, d_ij = |p_ij|, n_ij = p_ij / d_ij and h_ij = d_ij - r_safe,
every unit vector n gives |x| >= n . x, so

    d_ij(s) = |p_ij + s (u_i - u_j)| >= d_ij + s n_ij . (u_i - u_j)      for s in [0, dt].

Hence the *linear* constraint

    n_ij . (u_i - u_j) >= -gamma (d_ij - r_safe) / dt =: -b_ij                    (1)

gives d_ij(s) >= d_ij - (s/dt) gamma h_ij >= r_safe + (1 - gamma) h_ij at every s in the
step: h(p+) >= (1 - gamma) h(p), the discrete CBF condition, conservatively linearised, and
separation holds between ticks too (the bound is linear in s). From a safe state (h >= 0)
u = 0 satisfies (1). Pairs with b_ij >= 2 v_max can never bind once |u_i| <= v_max; those
beyond the sensing radius are all such when sensing_radius >= r_safe + 2 v_max dt / gamma
(checked at construction), so neighbours come from one `cKDTree.query_pairs`.
A pair already closer than r_safe (b_ij < 0: start states, float rounding, lagged
backends) gets the recovery row (1) with b_ij >= -v_max, "move apart", which the solvers
try; what they guarantee for it is b_ij = 0, "do not approach" (d+ >= d by the same
bound), which u = 0 meets. So from *any* state being at rest is feasible, and a pair's
distance never falls below min(its distance now, r_safe).

Geofence and ground (the `Geofence` box, z_min being the ground barrier): per axis k,
x_k+ - lower_k >= (1 - gamma_f)(x_k - lower_k) and the same for the upper face, i.e. the box

    -gamma_f (x_k - lower_k) / dt <= u_k <= gamma_f (upper_k - x_k) / dt,       (2)

intersected with |u_k| <= v_max (`skysim.safety.fence_box`). A face a drone is already
beyond bounds it at 0 ("no further out"), so a drone resting on the ground below z_min may
stay or climb; a drone whose goal is below z_min (a landing) has the ground z = 0 as its
floor instead of z_min. Speed limit: |u_i| <= v_max (3).

Solvers (`skysim.safety.cbf_solvers`):
- decentralised (any N, the default above ``cbf.osqp_max_drones``): row (1) is shared
  out, n_ij . u_i >= -w b_ij for drone i and -n_ij . u_j >= -(1 - w) b_ij for j, which add
  up to (1) for any w in [0, 1]; w follows how fast each nominal closes the gap
  (`split_rows`), so a drone flying away from a follower keeps only "do not approach" and
  the follower may use the rest (reciprocal halves, w = 1/2, when neither closes it).
  Each drone then solves its own QP min |u_i - u0_i|^2 s.t. its shares and (2); the
  ball (3) is applied by radial scaling afterwards, which keeps
  every row because each row's feasible set is convex and holds u = 0. A certificate step
  scales any drone whose approximate solution misses a row, so the output is always
  feasible.
- osqp (N <= ``cbf.osqp_max_drones`` when the ``osqp`` package is installed): the
  centralised sparse QP over all 3N velocities with rows (1) whole, (2), and a 7-face
  polytope inside the ball (3) aligned with each nominal velocity; certified by one global
  scaling. If OSQP fails, ``info["solver_failed"]`` says so and the decentralised answer
  (always feasible) is flown instead.

Traffic (`skysim.safety.routes`): from ``cbf.route_min_drones`` drones up, when the
positions and goals sit on distinct cells of one lattice and a PIBT plan on it is quick
enough (or the swarm turns about its centre: `skysim.safety.rings`), the nominal of each
drone is its next lattice waypoint instead of the attraction; the rows above certify those
commands exactly as they certify the attraction. While a plan flies, the deadlock resolver
rests for every drone, also those that have left the lattice for their exact goals: its
yield pushes moved drones settled next to a late one off their goals and onto the cells
of drones still routing (N = 1000 swap: 97 % home and stalled, against all in 111 s).

Uncertain drones (``SwarmState.uncertainty_m``, `skysim.safety.uncertainty`): the pair
row (1) uses r_safe + u_i + u_j, pairs are sought within the sensing radius + u_i + u_j,
and a drone with u_i > 0 is fixed at u_i = 0 (box (2) closed): its neighbours take each
whole row (share w = 0 for it), as for a static obstacle.

Report: ``info`` carries ``intervention_mps`` (N,) = |u_out - u_nominal| per drone, m/s,
pair and active-row counts, ``neighbour_rows`` (N,) (pair rows per drone), the solver
used and its residuals, ``routes`` (the traffic mode) and ``on_route`` (drones flying a
lattice route); ``active`` marks drones
whose command the filter changed by more than ACTIVE_EPS_MPS.
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass
from typing import Any

import numpy as np

from skysim.config import ApfParams, Config, Geofence
from skysim.config.cbf import CbfParams
from skysim.errors import ConfigError
from skysim.safety.apf import attraction, candidate_pairs, check_inputs, row_norms
from skysim.safety.base import FILTERS
from skysim.safety.cbf_solvers import solve_decentralised, solve_osqp
from skysim.safety.deadlock import DeadlockResolver
from skysim.safety.fence_box import fence_box, landing_floor
from skysim.safety.route_builder import RouteBuilder, start_routes
from skysim.safety.routes import RoutePlan
from skysim.safety.uncertainty import grown_pairs, uncertainty_of
from skysim.types import FilterResult, SwarmState

SHARE_EPS_MPS = 0.05
"""Closing speeds this small count as equal when a pair row is shared out, m/s."""
ACTIVE_EPS_MPS = 1e-6
"""A command changed by more than this counts as a filter intervention, m/s."""


@dataclass(frozen=True)
class CbfProblem:
    """The barrier rows of one tick. pairs: i, j (P,) int; normal: (P, 3) unit n_ij;
    b: (P,) m/s, the right-hand side of (1); lo, hi: (N, 3) m/s, the box (2); fixed: (N,)
    bool, drones held at rest (uncertain), or None."""

    i: np.ndarray
    j: np.ndarray
    normal: np.ndarray
    b: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    fixed: np.ndarray | None = None


def min_sensing_radius(r_safe: float, v_max: float, dt: float, gamma: float) -> float:
    """The smallest sensing radius, m, beyond which no row (1) can bind."""
    return r_safe + 2.0 * v_max * dt / gamma


def barrier_problem(p: np.ndarray, dt: float, apf: ApfParams, cbf: CbfParams,
                    fence: Geofence, floor: np.ndarray | None = None,
                    uncertainty: np.ndarray | None = None) -> CbfProblem:
    """Rows (1) and box (2) for positions p (N, 3) m at period dt s; floor: (N,) m, each
    drone's lower z face (default z_min; the ground for landing drones); uncertainty: (N,)
    m or None (see the module docstring)."""
    r_safe: float | np.ndarray = apf.r_min + cbf.margin_m
    fixed = None
    if uncertainty is None:
        i, j = candidate_pairs(p, cbf.sensing_radius_m)
    else:
        i, j, _ = grown_pairs(p, cbf.sensing_radius_m, uncertainty)
        r_safe = r_safe + uncertainty[i] + uncertainty[j]
        fixed = uncertainty > 0
    diff = p[i] - p[j]
    d = row_norms(diff)
    coincident = d < 1e-9
    diff[coincident] = (-1.0, 0.0, 0.0)  # i < j: the APF's sign(i - j) X convention
    d_safe = np.where(coincident, 1.0, d)
    b = np.maximum(cbf.gamma * (d - r_safe) / dt, -apf.v_max)
    binding = b < 2.0 * apf.v_max
    lo, hi = fence_box(p, dt, apf.v_max, cbf.geofence_gamma, fence, floor)
    if fixed is not None:
        binding &= ~(fixed[i] & fixed[j])  # two drones at rest: nothing to decide
        lo[fixed] = hi[fixed] = 0.0
    return CbfProblem(i[binding], j[binding], (diff / d_safe[:, None])[binding], b[binding],
                      lo, hi, fixed)


def split_rows(problem: CbfProblem, nominal: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The two shares of rows (1): (owner (2P,), a (2P, 3), c (2P,) m/s).

    Drone i gets n_ij . u_i >= -w b_ij and drone j gets -n_ij . u_j >= -(1 - w) b_ij, which
    add up to (1) for any w in [0, 1] and are each met by u = 0. Without ``nominal`` (N, 3)
    m/s, w = 1/2 (reciprocal); with it, w = (a_i + e) / (a_i + a_j + 2 e) where a_i, a_j >=
    0 are how fast each nominal closes the gap (e = SHARE_EPS_MPS): a drone leaving a
    neighbour keeps only "do not approach" and the one following it may use the rest.
    """
    owner = np.concatenate([problem.i, problem.j])
    a = np.concatenate([problem.normal, -problem.normal])
    share = np.full(problem.b.size, 0.5)
    if nominal is not None and problem.b.size:
        close_i = np.maximum(0.0, -np.einsum("pk,pk->p", problem.normal, nominal[problem.i]))
        close_j = np.maximum(0.0, np.einsum("pk,pk->p", problem.normal, nominal[problem.j]))
        share = (close_i + SHARE_EPS_MPS) / (close_i + close_j + 2.0 * SHARE_EPS_MPS)
    fixed = problem.fixed
    if fixed is not None:  # a drone at rest keeps no share: its neighbour takes it all
        share = np.where(fixed[problem.i], 0.0, np.where(fixed[problem.j], 1.0, share))
    c = -np.concatenate([share, 1.0 - share]) * np.tile(problem.b, 2)
    if fixed is not None:
        moving = ~fixed[owner]
        owner, a, c = owner[moving], a[moving], c[moving]
    return owner, a, c


def cbf_velocities(positions: Any, nominal: Any, dt: float, apf: ApfParams,
                   cbf: CbfParams, fence: Geofence, solver: str = "decentralised",
                   floor: np.ndarray | None = None, uncertainty: np.ndarray | None = None
                   ) -> tuple[np.ndarray, dict[str, Any]]:
    """The filter's maths: safe velocities (N, 3) m/s closest to ``nominal`` (N, 3) m/s.

    positions: (N, 3) m, world; solver: "decentralised" or "osqp"; floor: (N,) m and
    uncertainty: (N,) m or None, as in `barrier_problem`. Returns (u, info).
    """
    p, u0 = check_inputs(positions, nominal)
    problem = barrier_problem(p, dt, apf, cbf, fence, floor, uncertainty)
    if problem.fixed is not None:
        u0 = u0.copy()
        u0[problem.fixed] = 0.0
    u: np.ndarray | None = None
    info: dict[str, Any] = {"solver": solver, "solver_failed": False}
    owner, a, c = split_rows(problem, u0)
    rows_per_drone = np.bincount(owner, minlength=p.shape[0])
    if solver == "osqp" and problem.i.size:  # without pair rows the box answer is exact
        u, extra = solve_osqp(u0, problem.i, problem.j, problem.normal, -problem.b,
                              problem.lo, problem.hi, apf.v_max, problem.fixed)
        info.update(extra, solver_failed=u is None)
    if u is None:
        u, extra = solve_decentralised(u0, owner, a, c, problem.lo, problem.hi, apf.v_max,
                                       cbf.sweeps)
        info.update(extra, solver="decentralised")
    else:  # drones in no pair row: the exact box answer instead of OSQP's rounding
        free = rows_per_drone == 0
        u[free] = solve_decentralised(u0[free], owner[:0], a[:0], c[:0], problem.lo[free],
                                      problem.hi[free], apf.v_max, 1)[0]
    info.update(pairs=int(problem.i.size), recovering=int((problem.b < 0).sum()),
                neighbour_rows=rows_per_drone)
    slack = np.einsum("pk,pk->p", problem.normal, u[problem.i] - u[problem.j]) + problem.b
    info["active_rows"] = int((slack < 1e-6).sum())
    return u, info


def osqp_available() -> bool:
    """True when the ``osqp`` package can be imported."""
    return importlib.util.find_spec("osqp") is not None


class CbfFilter:
    """The CBF filter as a `SafetyFilter`, with deadlock resolution; build with a Config."""

    name = "cbf"

    def __init__(self, settings: Config | None = None) -> None:
        config = (settings or Config()).validate()
        self.apf, self.cbf, self.fence = config.apf, config.cbf, config.geofence
        self.r_safe = self.apf.r_min + self.cbf.margin_m
        need = min_sensing_radius(self.r_safe, self.apf.v_max, config.sim.dt, self.cbf.gamma)
        if self.cbf.sensing_radius_m < need:
            raise ConfigError(f"cbf.sensing_radius_m must be at least {need:.3f} m for "
                              f"gamma {self.cbf.gamma:g} at {config.sim.rate_hz:g} Hz, got "
                              f"{self.cbf.sensing_radius_m:g}")
        if self.cbf.solver == "osqp" and not osqp_available():
            from skysim.errors import BackendUnavailable

            raise BackendUnavailable("cbf.solver = 'osqp' needs osqp: pip install "
                                     "'skysim[safety]'")
        for name in ("route_spacing_m", "route_level_spacing_m"):
            if getattr(self.cbf, name) < self.r_safe:
                raise ConfigError(f"cbf.{name} must be at least r_safe = {self.r_safe:g} m, "
                                  f"got {getattr(self.cbf, name):g}")
        self.deadlock = DeadlockResolver(self.cbf, self.apf.r_min, config.sim.goal_tolerance_m,
                                         self.fence.z_max)
        self.routes: RoutePlan | None = None
        self.route_builder: RouteBuilder | None = None
        self.route_note = "reactive"
        self._routes_key: bytes | None = None

    def solver_for(self, n: int) -> str:
        """The solver used for n drones."""
        if self.cbf.solver == "auto":
            small = n <= self.cbf.osqp_max_drones
            return "osqp" if small and osqp_available() else "decentralised"
        return self.cbf.solver

    def filter(self, state: SwarmState, goals: np.ndarray, dt: float) -> FilterResult:
        """goals: (N, 3) m, world; dt: s. Returns safe velocities (N, 3) m/s, world."""
        p, g = check_inputs(state.positions, goals)
        nominal, _ = attraction(p, g, _clamped(self.apf))
        on_route = self._route(p, g, nominal, dt)
        biased = self.deadlock.bias(p, g, nominal) if self.cbf.deadlock else nominal
        uncertainty = uncertainty_of(state)
        u, info = cbf_velocities(p, biased, dt, self.apf, self.cbf, self.fence,
                                 self.solver_for(p.shape[0]), landing_floor(g, self.fence),
                                 uncertainty)
        change = row_norms(u - nominal)
        if self.cbf.deadlock:
            info.update(self.deadlock.update(p, g, nominal, u, dt,
                                             crowded=info["neighbour_rows"] > 0))
            if self.routes is not None and not self.routes.abandoned:
                self.deadlock.blocked_s[:] = 0.0  # the plan, not the resolver, steers
            else:
                self.deadlock.blocked_s[on_route] = 0.0  # holding while a plan is made
            if uncertainty is not None:
                self.deadlock.blocked_s[uncertainty > 0] = 0.0  # held on purpose
        info["intervention_mps"] = change
        info.update(on_route=int(on_route.sum()), routes=self.route_note)
        return FilterResult(u, change > ACTIVE_EPS_MPS, info)

    def _route(self, p: np.ndarray, g: np.ndarray, nominal: np.ndarray, dt: float
               ) -> np.ndarray:
        """Replace the nominal (in place) of drones flying a lattice route; returns the
        (N,) bool mask of those drones."""
        key = g.tobytes()
        if key != self._routes_key:
            self._routes_key, self.routes, self.route_note = key, None, "reactive"
            self.route_builder = None
            dense = self.cbf.route == "auto" and p.shape[0] >= self.cbf.route_min_drones
            if dense:
                self.route_builder, why = start_routes(p, g, self.cbf, self.fence)
                self.route_note = why
        builder = self.route_builder
        if builder is not None:  # planning: the swarm holds position
            builder.work()
            self.route_note = builder.note
            if not builder.finished:
                nominal[:] = 0.0
                return np.ones(p.shape[0], dtype=bool)
            self.routes, self.route_builder = builder.plan, None
        plan = self.routes
        if plan is None or plan.abandoned:
            if plan is not None:
                self.route_note = "plan abandoned: no drone advanced for a while"
            return np.zeros(p.shape[0], dtype=bool)
        plan.advance(p, dt)
        on_route = ~plan.released(self.r_safe)
        nominal[on_route] = plan.nominal(p, self.apf.v_max, dt)[on_route]
        return on_route


def _clamped(apf: ApfParams) -> ApfParams:
    from dataclasses import replace

    return apf if apf.clamp_attraction else replace(apf, clamp_attraction=True)


FILTERS.register("cbf")(CbfFilter)
