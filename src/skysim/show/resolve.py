"""One transition planned clear of conflicts: staggered departures and vertical detours.

Every drone first gets the same minimum-jerk profile over one duration tau, the shortest
that keeps the longest path within the speed and acceleration limits (so all drones leave
and arrive together, on straight lines). The swarm is sampled every ``plan_dt_s`` and a KD-
tree per sample finds the pairs closer than the clearance. For each such pair one drone (the
one in more conflicts) picks the cheapest option, tried against every drone whose bounding
box comes near, that keeps it clear: a later departure (k stagger steps, a step being the
time the drone takes to fly one clearance at its mean speed) and/or a vertical detour of up to 2.5
clearances up or down (a mid-path bump, `skysim.show.profile.BUMP`) that stays in the fence
and within the limits. Rounds repeat until no conflict is left; after ``max_rounds`` the
whole transition is retried slower (tau x STRETCHES), unless every pair left is still at
least r_min apart (tight: only the margin is used); if no attempt gets there, the one with
the largest closest distance is returned with its remaining conflicts (the caller reports
them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from skysim.show import profile
from skysim.show.segments import Transition, sample_paths
from skysim.telemetry.series import LANDED_HEIGHT_M

STRETCHES = (1.0, 1.4, 2.0)
"""Factors on tau tried in turn when a transition does not resolve."""
DELAY_STEPS = (0, 0.5, 1, 2, 3, 4, 6, 8)
"""Departure delays tried, in stagger steps."""
DETOUR_LEVELS = (0, 0.4, -0.4, 0.8, -0.8, 1.25, -1.25, 2.5, -2.5)
"""Vertical detours tried (mid-path height), in clearances (+ up, - down)."""
TIGHT_SLACK_M = 0.01
"""A pair left inside the clearance is accepted only this far above r_min, m (what the
validation's finer time step may still find between two planning samples)."""
_U = np.linspace(0.0, 1.0, 129)


@dataclass(frozen=True)
class PathLimits:
    """Planning limits: v_mps (planned speed) m/s, a_mps2 m/s^2, clearance m (keep at
    least this apart), dt_s the conflict search step s, z range m for detours."""

    v_mps: float
    a_mps2: float
    clearance_m: float
    dt_s: float
    z_min_m: float
    z_max_m: float
    max_rounds: int = 8
    r_min_m: float = 0.0
    """Pairs left between r_min and the clearance after max_rounds are accepted as tight
    (the validation's limit is r_min; the margin only absorbs tracking error)."""


@dataclass(frozen=True)
class Resolution:
    """A planned transition; ``conflicts`` (K, 3): i, j, closest distance m of the pairs
    left closer than the clearance (empty when resolved)."""

    transition: Transition
    conflicts: np.ndarray
    staggered: int
    detoured: int
    rounds: int
    stretch: float


def needed_tau(delta: np.ndarray, bumps: np.ndarray, v_mps: float, a_mps2: float) -> float:
    """Shortest tau, s, at which every path delta (N, 3) m with bumps (N,) m stays within
    v_mps and a_mps2 (checked on a grid of u)."""
    if not len(delta):
        return 0.0
    v, a = _peaks(delta, bumps)
    return float(max((v / v_mps).max(), np.sqrt(a / a_mps2).max()))


def _peaks(delta: np.ndarray, bumps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Peak |dp/du| and |d2p/du2| per path, (N,) each."""
    out = []
    for order in (1, 2):
        shape = profile.evaluate(profile.MIN_JERK, _U, order)
        bump = profile.evaluate(profile.BUMP, _U, order)
        d = shape[None, :, None] * delta[:, None, :]
        d[..., 2] += bumps[:, None] * bump[None, :]
        out.append(np.sqrt(np.einsum("nuk,nuk->nu", d, d)).max(axis=1))
    return out[0], out[1]


def plan_transition(start: np.ndarray, end: np.ndarray, limits: PathLimits,
                    min_duration_s: float = 0.0, resolve: bool = True) -> Resolution:
    """Paths from start (N, 3) m to end (N, 3) m taking at least min_duration_s s, with
    conflicts resolved (``resolve``) as the module docstring says."""
    delta = end - start
    base = max(needed_tau(delta, np.zeros(len(start)), limits.v_mps, limits.a_mps2),
               limits.dt_s)
    best: Resolution | None = None
    for stretch in STRETCHES if resolve else (1.0,):
        search = _Search(start, end, max(base * stretch, min_duration_s), limits)
        rounds = 0
        conflicts = search.conflicts()
        while resolve and len(conflicts) and rounds < limits.max_rounds:
            search.resolve_round(conflicts, flip=rounds % 2 == 1)
            rounds += 1
            conflicts = search.conflicts()
        result = search.result(conflicts, rounds, stretch, min_duration_s)
        if not len(conflicts) or _tight(conflicts, limits):
            return result
        if best is None or _worse(best, result):
            best = result
    assert best is not None
    return best


def _tight(conflicts: np.ndarray, limits: PathLimits) -> bool:
    """True if every pair left is at least r_min + TIGHT_SLACK_M apart (only the margin
    is eaten)."""
    return bool((conflicts[:, 2] >= limits.r_min_m + TIGHT_SLACK_M).all())


def _worse(old: Resolution, new: Resolution) -> bool:
    """True if ``new`` leaves a larger closest distance (or as close, fewer pairs)."""
    old_d, new_d = old.conflicts[:, 2].min(), new.conflicts[:, 2].min()
    return bool(new_d > old_d or (new_d == old_d and len(new.conflicts) < len(old.conflicts)))


class _Search:
    """The state of one attempt: per-drone delay and bump, and positions on the grid."""

    def __init__(self, start: np.ndarray, end: np.ndarray, tau: float,
                 limits: PathLimits) -> None:
        self.start, self.end, self.tau, self.limits = start, end, tau, limits
        n = len(start)
        # stagger step of each drone: the time it takes to fly one clearance at its own
        # mean speed (all paths share tau, so short paths are slow), within [the time at
        # the planned speed, tau / 8]
        length = np.linalg.norm(end - start, axis=1)
        fastest = limits.clearance_m / limits.v_mps
        self.step_s = np.clip(limits.clearance_m * tau / np.maximum(length, 1e-9), fastest,
                              max(fastest, tau / 8))
        self.delays, self.bumps = np.zeros(n), np.zeros(n)
        self.times = np.arange(0.0, tau + self.step_s.max() * DELAY_STEPS[-1] + limits.dt_s,
                               limits.dt_s)
        self.x = sample_paths(start, end, self.delays, self.bumps, tau, self.times)[0]
        self.lo, self.hi = self.x.min(axis=0), self.x.max(axis=0)

    def conflicts(self) -> np.ndarray:
        """(K, 3) i, j, closest distance of pairs that come closer than their requirement
        (`_required`: the clearance, or less where the formations themselves are closer)."""
        n, r = len(self.start), self.limits.clearance_m
        keys, dists = [], []
        last = np.searchsorted(self.times, self.delays.max() + self.tau) + 1
        for p in self.x[:last]:
            pairs = cKDTree(p).query_pairs(r, output_type="ndarray")
            if not len(pairs):
                continue
            i, j = pairs[:, 0], pairs[:, 1]
            d = np.linalg.norm(p[i] - p[j], axis=1)
            down = p[:, 2] <= LANDED_HEIGHT_M
            keep = ~(down[i] & down[j]) & (d < self._required(i, j))
            keys.append(i[keep] * n + j[keep])
            dists.append(d[keep])
        key = np.concatenate(keys) if keys else np.zeros(0, dtype=np.intp)
        if not len(key):
            return np.zeros((0, 3))
        dist = np.concatenate(dists)
        order = np.lexsort((dist, key))
        key, dist = key[order], dist[order]
        first = np.r_[True, key[1:] != key[:-1]]
        return np.column_stack([key[first] // n, key[first] % n, dist[first]])

    def _required(self, i: np.ndarray, j: np.ndarray | int) -> np.ndarray:
        """(P,) m: how far apart pairs (i, j) must stay: the clearance, or a pair's distance
        in the start or end formation where that is less (no path can do better there;
        validation judges those against r_min). 1 um slack for rounding."""
        d0 = np.linalg.norm(self.start[i] - self.start[j], axis=-1)
        d1 = np.linalg.norm(self.end[i] - self.end[j], axis=-1)
        return np.minimum(self.limits.clearance_m, np.minimum(d0, d1)) - 1e-6

    def resolve_round(self, conflicts: np.ndarray, flip: bool = False) -> None:
        """Move one drone of each conflicting pair (worst pairs first) to its best option:
        the one in more conflicts (``flip``: fewer), the other if that one finds none."""
        pairs = conflicts[np.argsort(conflicts[:, 2])][:, :2].astype(np.intp)
        count = np.bincount(pairs.ravel(), minlength=len(self.start))
        moved = np.zeros(len(self.start), dtype=bool)
        for i, j in pairs:
            if moved[i] or moved[j]:
                continue
            first, second = (i, j) if ((count[i], i) > (count[j], j)) != flip else (j, i)
            moved[first] = True
            if not self._move(first):
                self._move(second)
                moved[second] = True

    def _move(self, i: int) -> bool:
        """Give drone i the cheapest clear option (else the clearest), update the grid;
        True if that option is clear of every other drone."""
        options = self._options(i)
        tracks = sample_paths(np.repeat(self.start[i:i + 1], len(options), 0),
                              np.repeat(self.end[i:i + 1], len(options), 0),
                              options[:, 0], options[:, 1], self.tau, self.times)[0]
        lo, hi = tracks.min(axis=0), tracks.max(axis=0)  # (O, 3) boxes per option
        r = self.limits.clearance_m
        near = np.all((self.lo[None] <= hi[:, None] + r) & (self.hi[None] >= lo[:, None] - r),
                      axis=2)  # (O, N)
        near[:, i] = False
        best, best_margin = 0, -np.inf
        for k in range(len(options)):
            others = np.flatnonzero(near[k])
            margin = _margin(tracks[:, k], self.x[:, others], self._required(others, i))
            if margin > best_margin:
                best, best_margin = k, margin
            if margin >= 0:
                break
        self.delays[i], self.bumps[i] = options[best]
        self.x[:, i] = tracks[:, best]
        self.lo[i], self.hi[i] = tracks[:, best].min(axis=0), tracks[:, best].max(axis=0)
        return best_margin >= 0

    def _options(self, i: int) -> np.ndarray:
        """(O, 2) delay s, bump m for drone i, cheapest first, feasible for the limits."""
        lim = self.limits
        level = lim.clearance_m
        opts = [(k * self.step_s[i], h * level, k + 1.5 * abs(h)) for k in DELAY_STEPS
                for h in DETOUR_LEVELS]
        opts.sort(key=lambda o: o[2])
        table = np.array([o[:2] for o in opts])
        bumps = table[:, 1]
        delta = np.repeat((self.end[i] - self.start[i])[None], len(table), 0)
        v, a = _peaks(delta, bumps)
        ok = (v / self.tau <= lim.v_mps * (1 + 1e-9)) & (a / self.tau**2 <= lim.a_mps2
                                                         * (1 + 1e-9))
        z = (self.start[i, 2] + profile.evaluate(profile.MIN_JERK, _U)[None]
             * (self.end[i, 2] - self.start[i, 2]) + bumps[:, None]
             * profile.evaluate(profile.BUMP, _U)[None])
        floor = min(lim.z_min_m, self.start[i, 2], self.end[i, 2])
        ok &= (z.min(axis=1) >= floor - 1e-9) & (z.max(axis=1) <= lim.z_max_m + 1e-9)
        ok[0] = True  # no change is always possible
        return table[ok]

    def result(self, conflicts: np.ndarray, rounds: int, stretch: float,
               min_duration_s: float) -> Resolution:
        """The attempt as a `Resolution`."""
        duration = max(float(self.delays.max()) + self.tau, min_duration_s)
        transition = Transition(self.start, self.end, self.delays.copy(), self.bumps.copy(),
                                self.tau, duration)
        return Resolution(transition, conflicts, int((self.delays > 0).sum()),
                          int((self.bumps != 0).sum()), rounds, stretch)


def _margin(track: np.ndarray, others: np.ndarray, required: np.ndarray) -> float:
    """min over others of (closest distance over time - required), m: track (T, 3),
    others (T, M, 3), required (M,) m; times where both are landed are left out; inf for
    M = 0."""
    if not others.shape[1]:
        return float("inf")
    diff = others - track[:, None, :]
    squared = np.einsum("tmk,tmk->tm", diff, diff)
    if (track[:, 2] <= LANDED_HEIGHT_M).any():
        down = (track[:, 2] <= LANDED_HEIGHT_M)[:, None] & (others[..., 2] <= LANDED_HEIGHT_M)
        squared[down] = np.inf
    return float((np.sqrt(squared.min(axis=0)) - required).min())
