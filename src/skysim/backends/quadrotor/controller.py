"""The onboard cascade, as in the Crazyflie firmware, vectorised over the swarm (pure numpy).

    velocity loop (100 Hz): v_cmd, v  ->  acceleration -> tilt-limited attitude + thrust
    attitude loop (500 Hz): attitude error -> body-rate setpoint   (P, gain ka)
    rate loop     (500 Hz): body-rate error -> torque              (P, gain kr, times J)
    mixer         (500 Hz): [thrust, torque] -> four motor thrusts, clamped to the limits
    motors        (500 Hz): first-order lag, then the body wrench [thrust, torque]

Layout: component-major, one column per drone, so every numpy loop runs along N: velocities
(3, N) m/s world, rotations (9, N) (row-major 3x3 body-to-world, flattened, transposed),
free-joint velocities (6, N) (linear world m/s, angular body rad/s), motors (4, N) N.
These are transposed views of MuJoCo's own (N, k) buffers; no copies on the hot path.

Attitude is measured by three rotation-matrix entries of the ZYX (yaw-pitch-roll) attitude,
a = (R21, R20, R10) = (cos(pitch) sin(roll), -sin(pitch), cos(pitch) sin(yaw)), which equal
the firmware's Euler angles to first order and need no trigonometry. Because the attitude
and rate loops are both linear, the inner cascade folds into two small matrices:

    motors = bias - K_att @ R9 - K_rate @ w6,    bias = A @ [thrust; G_att * a_target]

with A the (4, 4) allocation (inverse mixer) and G_att, G_rate the per-axis gains times
inertia. Yaw is held at zero.

The functions below are the reference forms (and what the unit tests pin down);
`FusedCascade` and `FusedVelocityLoop` compute the same laws for the backend's hot loop in
fewer numpy calls (each call costs about a microsecond at small N, which dominated a step).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skysim.backends.quadrotor.airframe import GRAVITY_MPS2, Airframe

_ATT_INDEX = (7, 6, 3)  # R21, R20, R10 in a row-major flattened 3x3
_ATT_SIGN = np.array([1.0, -1.0, 1.0])
_SWAP_SIGN = np.array([[1.0], [-1.0]])  # +roll, +pitch, +yaw errors from those entries


@dataclass(frozen=True)
class Gains:
    """Cascade gains (per axis roll, pitch, yaw where a triple)."""

    kv: tuple[float, float, float] = (4.5, 4.5, 10.0)
    """Velocity P gains x, y, z, 1/s (acceleration per m/s of error)."""
    ki: tuple[float, float, float] = (1.0, 1.0, 8.0)
    """Velocity I gains x, y, z, 1/s^2."""
    integral_limit_m: float = 0.5
    """Clamp of the integrated velocity error per axis, m."""
    tilt_max_deg: float = 20.0
    """Largest commanded tilt, deg (the firmware's roll/pitch limit)."""
    thrust_headroom: float = 0.85
    """Collective thrust is capped at this share of all motors at full thrust, so the
    attitude loop keeps torque authority while climbing at full power."""
    ka: tuple[float, float, float] = (8.0, 8.0, 4.0)
    """Attitude P gains, 1/s (rate setpoint per rad of error)."""
    kr: tuple[float, float, float] = (45.0, 45.0, 12.0)
    """Rate P gains, 1/s (angular acceleration per rad/s of error, times inertia)."""


@dataclass(frozen=True)
class Tables:
    """Everything the loops need, precomputed from an airframe and gains.

    allocation: (4, 4) maps [thrust N, torque x y z N m] to motor thrusts M1..M4, N.
    mixer: (4, 4) motor thrusts -> [thrust, torque x, y, z] (body frame).
    k_att: (4, 9) R9 -> motor thrust; k_rate: (4, 6) free-joint velocity -> motor thrust.
    g_att: (3, 1) attitude-error gains times inertia, N m per unit of a.
    kv, ki: (3, 1) velocity-loop gains.
    """

    allocation: np.ndarray
    mixer: np.ndarray
    k_att: np.ndarray
    k_rate: np.ndarray
    g_att: np.ndarray
    kv: np.ndarray
    ki: np.ndarray
    mass_kg: float
    thrust_min_n: float
    thrust_max_n: float
    gains: Gains


def mixer(frame: Airframe) -> np.ndarray:
    """(4, 4): motor thrusts f (4,) N -> [thrust N, torque x, y, z N m], body frame."""
    pos = frame.motor_positions()
    return np.stack([np.ones(4), pos[:, 1], -pos[:, 0],
                     frame.motor_spin() * frame.torque_per_thrust_m])


def make_tables(frame: Airframe, gains: Gains | None = None) -> Tables:
    """Precompute the folded cascade of the module docstring for ``frame``."""
    gains = gains or Gains()
    mix = mixer(frame)
    allocation = np.linalg.inv(mix)
    torque_to_motor = allocation[:, 1:]  # (4, 3)
    inertia = np.asarray(frame.inertia_kg_m2)
    g_rate = inertia * np.asarray(gains.kr)
    g_att = g_rate * np.asarray(gains.ka) * _ATT_SIGN
    k_att = np.zeros((4, 9))
    k_att[:, list(_ATT_INDEX)] = torque_to_motor * g_att
    k_rate = np.zeros((4, 6))
    k_rate[:, 3:] = torque_to_motor * g_rate
    column = lambda values: np.asarray(values, dtype=np.float64).reshape(3, 1)  # noqa: E731
    return Tables(allocation, mix, k_att, k_rate, column(g_att), column(gains.kv),
                  column(gains.ki), frame.mass_kg, frame.thrust_min_n, frame.thrust_max_n,
                  gains)


def attitude(rotations: np.ndarray) -> np.ndarray:
    """rotations: (9, N). Returns a (3, N) (see the module docstring)."""
    return rotations[list(_ATT_INDEX)]


def desired_acceleration(v_cmd: np.ndarray, v: np.ndarray, integral: np.ndarray,
                         tables: Tables, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """PI velocity loop with anti-windup and the tilt limit.

    v_cmd, v: (3, N) m/s, world; integral: (3, N) m, the integrated error. Returns the
    acceleration the thrust must produce (3, N) m/s^2 world (gravity included) and the new
    integral.
    """
    g = tables.gains
    error = v_cmd - v
    integral = integral + error * dt
    np.minimum(np.maximum(integral, -g.integral_limit_m, out=integral), g.integral_limit_m,
               out=integral)
    acc = tables.kv * error
    acc += tables.ki * integral
    acc[2] = np.maximum(acc[2] + GRAVITY_MPS2, 0.3 * GRAVITY_MPS2)
    horizontal = np.hypot(acc[0], acc[1])
    limit = acc[2] * math.tan(math.radians(g.tilt_max_deg))
    acc[:2] *= np.minimum(1.0, limit / np.maximum(horizontal, 1e-9))
    return acc, integral


def attitude_target(acc: np.ndarray, rotations: np.ndarray, tables: Tables
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Thrust direction and magnitude for acceleration ``acc`` (3, N) m/s^2 world.

    rotations: (9, N) current attitude (its yaw sets the heading frame). Returns the target
    a (3, N) (yaw target zero) and the collective thrust (N,) N within the motor limits
    (capped at ``thrust_headroom`` of full power).
    """
    norm = np.sqrt(np.einsum("kn,kn->n", acc, acc))
    unit = acc / norm  # thrust direction, world
    heading = np.maximum(np.hypot(rotations[0], rotations[3]), 1e-9)  # cos(pitch)
    c, s = rotations[0] / heading, rotations[3] / heading  # cos, sin of yaw
    bx = c * unit[0] + s * unit[1]  # thrust direction in the heading frame
    by = c * unit[1] - s * unit[0]
    inv_cos_roll = -1.0 / np.sqrt(np.maximum(1.0 - by * by, 1e-12))
    target = np.zeros_like(acc)
    np.multiply(by * unit[2], inv_cos_roll, out=target[0])
    np.multiply(bx, inv_cos_roll, out=target[1])
    thrust = np.minimum(np.maximum(tables.mass_kg * norm, 4 * tables.thrust_min_n),
                        4 * tables.thrust_max_n * tables.gains.thrust_headroom)
    return target, thrust


def motor_bias(target: np.ndarray, thrust: np.ndarray, tables: Tables) -> np.ndarray:
    """The constant part of the inner loop (4, N) N: A @ [thrust; G_att * target]."""
    return tables.allocation @ np.vstack([thrust, target * tables.g_att])


def inner_loop(rotations: np.ndarray, joint_velocity: np.ndarray, bias: np.ndarray,
               tables: Tables, out: np.ndarray, scratch: np.ndarray) -> np.ndarray:
    """Attitude + rate loops and mixer, one physics step: motor commands (4, N) N, clamped
    to [thrust_min_n, thrust_max_n], written into ``out``.

    rotations: (9, N); joint_velocity: (6, N); bias: `motor_bias`; scratch: (4, N).
    """
    np.matmul(tables.k_att, rotations, out=out)
    np.subtract(bias, out, out=out)
    np.matmul(tables.k_rate, joint_velocity, out=scratch)
    np.subtract(out, scratch, out=out)
    np.maximum(out, tables.thrust_min_n, out=out)
    return np.minimum(out, tables.thrust_max_n, out=out)


def motor_lag(command: np.ndarray, thrust: np.ndarray, alpha: float) -> np.ndarray:
    """First-order motor response over one physics step, in place on ``thrust`` (4, N) N:
    thrust += alpha (command - thrust), alpha = 1 - exp(-dt / motor_tau) (exact for a held
    command). Overwrites ``command`` (scratch)."""
    np.subtract(command, thrust, out=command)
    command *= alpha
    thrust += command
    return thrust


def apply_wrench(thrust: np.ndarray, rotations: np.ndarray, tables: Tables,
                 generalized_force: np.ndarray, wrench: np.ndarray) -> np.ndarray:
    """Motor thrusts (4, N) N -> free-joint generalized force (6, N), in place:
    [collective thrust along body z, in world (N); torque x, y, z in body (N m)].

    rotations: (9, N), body z in world is its rows 2, 5, 8; wrench: (4, N) scratch, left
    holding [thrust, torque x, y, z] in the body frame.
    """
    np.matmul(tables.mixer, thrust, out=wrench)
    np.multiply(rotations[2::3], wrench[0], out=generalized_force[:3])
    generalized_force[3:] = wrench[1:]
    return generalized_force


def tilt_deg(rotations: np.ndarray) -> np.ndarray:
    """(N,) deg: angle between each body's z axis and world up, from rotations (9, N)."""
    return np.degrees(np.arccos(np.clip(rotations[8], -1.0, 1.0)))


class FusedCascade:
    """`inner_loop`, `motor_lag` and `apply_wrench` of one physics step, fused for the hot
    loop: the same arithmetic in fewer, cheaper numpy calls, with every view bound once.

    It works on MuJoCo's own drone-major (N, k) buffers, where ``np.dot`` with a C-ordered
    output is the cheapest small product numpy has, and folds the motor lag's alpha into the
    gains: since alpha > 0, alpha * clip(c, lo, hi) = clip(alpha c, alpha lo, alpha hi), so

        thrust = (1 - alpha) thrust + clip(alpha (bias - K_att R9 - K_rate w6),
                                           alpha thrust_min, alpha thrust_max)

    is `motor_lag(inner_loop(...))` exactly (to rounding). The wrench is one product into
    the free joint's generalized force, [T, T, T, torque x, y, z], whose first three are
    then scaled by [body z in world, 1, 1, 1]. Arguments, all (N, k) C-ordered: rotations (N, 9),
    joint_velocity (N, 6), thrust (N, 4) N (updated in place), generalized_force (N, 6)
    (written); gains (N, 4), if given, scales each motor's produced thrust (mismatch);
    external (N, 6), if given, is added to the generalized force every step (drag and
    downwash as [force N, world; 0 torque]: the free joint's linear generalized force is
    the world force at the body origin, here the centre of mass, and is much cheaper than
    MuJoCo's ``xfrc_applied``).
    `set_bias` takes `motor_bias`'s (4, N) output; `set_motors` stops and restarts motors
    (a stopped motor produces no thrust and spins up again through the lag); ``step()``
    runs one physics step's loops.
    """

    def __init__(self, tables: Tables, rotations: np.ndarray, joint_velocity: np.ndarray,
                 thrust: np.ndarray, generalized_force: np.ndarray, alpha: float,
                 gains: np.ndarray | None = None, external: np.ndarray | None = None
                 ) -> None:
        n = rotations.shape[0]
        self.alpha = alpha
        self.bias = np.zeros((n, 4))  # alpha * motor_bias, drone-major
        out, scratch = np.zeros((n, 4)), np.zeros((n, 4))
        produced = np.zeros((n, 4)) if gains is not None else thrust
        k_att = np.ascontiguousarray(alpha * tables.k_att.T)  # (9, 4)
        k_rate = np.ascontiguousarray(alpha * tables.k_rate.T)  # (6, 4)
        mix = np.ascontiguousarray(tables.mixer[[0, 0, 0, 1, 2, 3]].T)  # (4, 6)
        lo, hi, keep = alpha * tables.thrust_min_n, alpha * tables.thrust_max_n, 1.0 - alpha
        bias, body_z = self.bias, rotations[:, 2::3]
        # [z, 1, 1, 1]: operations on (N, 3) column slices cost a loop per drone in numpy,
        # so body z is copied once into this contiguous (N, 6) and used whole
        scale = np.ones((n, 6))
        scale_z = scale[:, :3]
        dot, subtract, multiply, add = np.dot, np.subtract, np.multiply, np.add
        maximum, minimum, copyto = np.maximum, np.minimum, np.copyto
        self._gate: list[np.ndarray | None] = [None]  # (N, 1) 1.0 / 0.0 while a motor is off
        gate = self._gate

        def step() -> None:
            dot(rotations, k_att, out=out)
            subtract(bias, out, out=out)
            dot(joint_velocity, k_rate, out=scratch)
            subtract(out, scratch, out=out)
            maximum(out, lo, out=out)
            minimum(out, hi, out=out)
            multiply(thrust, keep, out=thrust)
            add(thrust, out, out=thrust)
            if gate[0] is not None:
                multiply(thrust, gate[0], out=thrust)
            if gains is not None:
                multiply(thrust, gains, out=produced)
            copyto(scale_z, body_z)
            dot(produced, mix, out=generalized_force)
            multiply(generalized_force, scale, out=generalized_force)
            if external is not None:
                add(generalized_force, external, out=generalized_force)

        self.step = step

    def set_bias(self, bias: np.ndarray) -> None:
        """Hold ``bias`` (4, N) N (see `motor_bias`) until the next call."""
        np.multiply(bias.T, self.alpha, out=self.bias)

    def set_motors(self, on: np.ndarray) -> None:
        """Run the motors of drones where on (N,) bool is True; the others produce 0 N."""
        on = np.asarray(on, dtype=bool)
        self._gate[0] = None if on.all() else on[:, None].astype(np.float64)


class FusedVelocityLoop:
    """`desired_acceleration`, `attitude_target` and `motor_bias` fused for the hot loop:
    the same control law in fewer numpy calls on preallocated buffers.

    The velocity error, the integral and a row of ones share one (7, N) buffer, so the PI
    law plus gravity is a single product; the tilt-limited horizontal acceleration has
    magnitude min(|a_xy|, limit), so |acc| is one hypot; the heading-frame thrust direction
    is the horizontal acceleration rotated by -yaw, divided by |acc|; and the bias is
    one (4, 3) product of [thrust; target roll; target pitch] (yaw target zero).
    ``integral`` (3, N) m is the loop's state (a view into its buffer).
    """

    def __init__(self, tables: Tables, n: int, dt: float) -> None:
        g = tables.gains
        self.tables, self.dt = tables, dt
        self._state = np.zeros((7, n))
        self._state[6] = 1.0
        self.integral = self._state[3:6]
        law = np.zeros((3, 7))
        law[:, :3] = np.diag(tables.kv[:, 0])
        law[:, 3:6] = np.diag(tables.ki[:, 0])
        law[2, 6] = GRAVITY_MPS2
        self._law = law
        self._tan = math.tan(math.radians(g.tilt_max_deg))
        self._acc, self._rows = np.zeros((3, n)), np.zeros((3, n))  # rows: thrust, t0, t1
        self._tmp = np.zeros((7, n))
        self._xy = np.zeros((2, n))
        self._swapped = self._acc[1::-1]  # [ay; ax]
        self._mix = np.ascontiguousarray(
            tables.allocation[:, :3] * np.array([1.0, tables.g_att[0, 0], tables.g_att[1, 0]]))
        self._limits = (4 * tables.thrust_min_n,
                        4 * tables.thrust_max_n * g.thrust_headroom)
        self.bias = np.zeros((4, n))

    def __call__(self, v_cmd: np.ndarray, v: np.ndarray, rotations: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
        """v_cmd, v: (3, N) m/s world; rotations (9, N). Returns the motor bias (4, N) N
        and the collective thrust (N,) N (both buffers, overwritten by the next call)."""
        np_, limit_m = np, self.tables.gains.integral_limit_m
        state, acc, rows, tmp = self._state, self._acc, self._rows, self._tmp
        error, integral = state[:3], state[3:6]
        np_.subtract(v_cmd, v, out=error)
        np_.multiply(error, self.dt, out=tmp[:3])
        np_.add(integral, tmp[:3], out=integral)
        np_.maximum(integral, -limit_m, out=integral)
        np_.minimum(integral, limit_m, out=integral)
        np_.matmul(self._law, state, out=acc)
        ax, ay, az = acc
        np_.maximum(az, 0.3 * GRAVITY_MPS2, out=az)
        horizontal, limit, scale, norm, head = tmp[:5]
        x2 = tmp[5:7]
        np_.hypot(ax, ay, out=horizontal)
        np_.multiply(az, self._tan, out=limit)
        np_.maximum(horizontal, 1e-9, out=scale)
        np_.divide(limit, scale, out=scale)
        np_.minimum(scale, 1.0, out=scale)
        np_.minimum(horizontal, limit, out=horizontal)  # |a_xy| after the tilt limit
        np_.hypot(horizontal, az, out=norm)
        # heading frame: b = R(-yaw) a_xy / |acc|, with R0, R3 = cos(pitch) (cos, sin) yaw:
        # [bx; by] = (R0 [ax; ay] + R3 [ay; -ax]) * scale / (cos(pitch) |acc|)
        r0, r3, xy, swapped = rotations[0], rotations[3], self._xy, self._swapped
        np_.hypot(r0, r3, out=head)
        np_.maximum(head, 1e-9, out=head)
        np_.multiply(head, norm, out=head)
        np_.divide(scale, head, out=scale)
        np_.multiply(swapped, r3, out=xy)
        np_.multiply(xy, _SWAP_SIGN, out=xy)
        np_.multiply(acc[:2], r0, out=x2)
        np_.add(x2, xy, out=xy)
        np_.multiply(xy, scale, out=xy)
        bx, by = xy
        icr = head  # -1 / sqrt(max(1 - by^2, 1e-12))
        np_.multiply(by, by, out=icr)
        np_.subtract(1.0, icr, out=icr)
        np_.maximum(icr, 1e-12, out=icr)
        np_.sqrt(icr, out=icr)
        np_.divide(-1.0, icr, out=icr)
        np_.divide(az, norm, out=limit)  # unit z
        np_.multiply(by, limit, out=by)
        thrust = rows[0]
        np_.multiply(xy[::-1], icr, out=rows[1:])  # target roll, pitch: by uz icr, bx icr
        np_.multiply(norm, self.tables.mass_kg, out=thrust)
        np_.maximum(thrust, self._limits[0], out=thrust)
        np_.minimum(thrust, self._limits[1], out=thrust)
        np_.matmul(self._mix, rows, out=self.bias)
        return self.bias, thrust
