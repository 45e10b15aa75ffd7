"""MuJoCo model of a swarm, generated in code: a ground plane and one free body per drone.

Each drone is a free body with the airframe's mass and inertia and one collision sphere of
the airframe's collision radius (spheres collide with each other and the plane in closed
form, the cheapest pair MuJoCo has). Nothing else: even four rotor sites per drone cost
20 % of a step at N = 300 (measured 214 against 173 us), as MuJoCo places every site every
step. Parent-child contact filtering is off: every drone is a child of the world, which
that filter never applies to, so it only cost its test (8 % of a step at N = 300).
Body i + 1 is drone i; the world body holds the ground plane and any static boxes. The
ground plane lies one collision radius below z = 0, so a drone resting on it has its centre
at z = 0: ground level, as everywhere else in SkySim (landing goals, the kinematic backend).

The motors are not MuJoCo actuators: a site actuator needs a site Jacobian every step,
which MuJoCo fills densely over all 6 N degrees of freedom, so 4 N of them cost O(N^2) per
step (measured: 8.6 ms per step at N = 300 against 0.2 ms without). Instead the motor
wrench is written into ``qfrc_applied`` as the free joint's generalized force, [force
(world), torque (body)], see `controller.apply_wrench`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from skysim.backends.quadrotor.airframe import GRAVITY_MPS2, Airframe

Box = tuple[tuple[float, float, float], tuple[float, float, float]]
"""A static obstacle: (centre (x, y, z) m, half-sizes (x, y, z) m), world frame."""


def swarm_xml(frame: Airframe, positions: np.ndarray, physics_hz: float,
              obstacles: Sequence[Box] = ()) -> str:
    """MJCF text for drones starting at positions (N, 3) m, world, stepped at physics_hz."""
    inertia = " ".join(f"{v:.6g}" for v in frame.inertia_kg_m2)
    body = "\n".join(_drone(i, p, frame, inertia) for i, p in enumerate(positions))
    boxes = "\n".join(
        f'    <geom name="obstacle{k}" type="box" pos="{_v(c)}" size="{_v(h)}" rgba=".5 .5 .5 1"/>'
        for k, (c, h) in enumerate(obstacles))
    return f"""<mujoco model="skysim swarm">
  <option timestep="{1.0 / physics_hz:.9g}" gravity="0 0 {-GRAVITY_MPS2}" integrator="Euler"
          cone="pyramidal" iterations="20" ls_iterations="10">
    <flag energy="disable" eulerdamp="disable" spring="disable" damper="disable"
          frictionloss="disable" limit="disable" equality="disable" sensor="disable"
          filterparent="disable"/>
  </option>
  <default>
    <geom contype="1" conaffinity="1" condim="3" friction="0.6 0.005 0.0001"
          solref="0.005 1"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" pos="0 0 {-frame.collision_radius_m:.9g}" size="0 0 1"
          rgba=".3 .35 .3 1"/>
    <light pos="0 0 8" dir="0 0 -1" directional="true"/>
{boxes}
{body}
  </worldbody>
</mujoco>
"""


def _drone(i: int, p: np.ndarray, frame: Airframe, inertia: str) -> str:
    return f"""    <body name="d{i}" pos="{_v(p)}">
      <freejoint/>
      <inertial pos="0 0 0" mass="{frame.mass_kg:.6g}" diaginertia="{inertia}"/>
      <geom name="d{i}" type="sphere" size="{frame.collision_radius_m:.6g}" mass="0"
            rgba=".1 .4 .9 1"/>
    </body>"""


def _v(values: Sequence[float] | np.ndarray) -> str:
    return " ".join(f"{float(v):.9g}" for v in values)
