"""`RelativeSpec`: what a command asks of the formation flying now, in SI units."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline.quantities import Quantity
from skysim.planners.offline.roles import Point

Vector = tuple[float, float, float]


@dataclass(frozen=True)
class RelativeSpec:
    """A command on the current formation.

    action: "move" (offset (3,) m), "move_to" (point: centroid goes there, m), "altitude"
        (mean altitude, m), "rotate" (angle_deg about the vertical through point or the
        centroid), "scale" (factor about the centroid), "swap" (with the opposite drone),
        "converge" (point m; None = current centroid; a None z = current mean altitude),
        "hold" (stay), "land" (each drone straight down to z = 0), "takeoff" (each drone
        straight up to ``altitude``), "home" (each drone back to its start), "mirror"
        (each drone reflected through the centroid's plane normal to ``axis``, "x" or "y").
        A "scale" may instead name a ``measure`` of the current formation ("radius",
        "diameter", "width", "spacing") and its new value ``target`` or its ``change``, m:
        the factor then comes from the formation as it is. For "altitude", ``axis = "each"``
        means every drone goes to that height ("bring every drone to 3 m"); otherwise a flat
        swarm does and a taller formation moves its centre there, keeping its shape.
        "heights": x, y kept, heights spread evenly from ``altitude`` to ``target`` m (around
        the formation, or along it).
    """

    action: str
    offset: Vector | None = None
    altitude: float | None = None
    angle_deg: float | None = None
    factor: float | None = None
    point: Point | None = None
    axis: str | None = None
    measure: str | None = None
    target: float | None = None
    change: float | None = None

    def to_dict(self) -> dict[str, object]:
        """JSON-able form: {"kind": "relative", "action": ..., "offset_m": [...], ...}."""
        out: dict[str, object] = {"kind": "relative", "action": self.action}
        names = {"offset": "offset_m", "altitude": "altitude_m", "point": "point_m"}
        for key, value in asdict(self).items():
            if key != "action" and value is not None:
                out[names.get(key, key)] = list(value) if isinstance(value, tuple) else value
        return out


def length_m(q: Quantity, name: str, allow_zero: bool = False, signed: bool = False) -> float:
    if q.dim not in (None, "length"):
        raise CommandNotUnderstood(f"the {name} must be a length, got {q.value:g} {q.unit}")
    if not signed and (q.value < 0 or (q.value == 0 and not allow_zero)):
        raise CommandNotUnderstood(f"the {name} must be positive, got {q.value:g} m")
    return q.value
