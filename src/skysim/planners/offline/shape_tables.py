"""Which wording sets which parameter of each shape (``skysim.formations.shapes`` keywords).

``PARAM_MAP[shape][role] = (parameter, factor)``: a quantity labelled ``role`` ("radius",
"diameter", "extent", ...) sets ``parameter`` to factor × its value; a role missing for a
shape does not apply to it (the parser refuses and lists what the shape takes).
"""

from __future__ import annotations

import math

# role -> (parameter, factor) per shape; roles missing here do not apply to that shape
_RADIAL = {"radius": ("radius", 1.0), "diameter": ("radius", 0.5), "extent": ("radius", 0.5)}
_OUTLINE = {**_RADIAL, "side": ("side", 1.0), "extent": ("side", 1.0)}
PARAM_MAP: dict[str, dict[str, tuple[str, float]]] = {
    "circle": {**_RADIAL, "spacing": ("spacing", 1.0)},
    "sphere": _RADIAL,
    "polygon": {**_RADIAL, "side": ("side", 1.0), "sides": ("sides", 1.0),
                "spacing": ("spacing", 1.0)},
    "triangle": {**_OUTLINE, "spacing": ("spacing", 1.0)},
    "square": {**_OUTLINE, "spacing": ("spacing", 1.0)},
    "star": {"radius": ("outer_radius", 1.0), "outer_radius": ("outer_radius", 1.0),
             "diameter": ("outer_radius", 0.5), "extent": ("outer_radius", 0.5),
             "inner_radius": ("inner_radius", 1.0), "points": ("points", 1.0),
             "spacing": ("spacing", 1.0)},
    "line": {"length": ("length", 1.0), "extent": ("length", 1.0),
             "spacing": ("spacing", 1.0)},
    "grid": {"spacing": ("spacing", 1.0), "rows": ("rows", 1.0), "cols": ("cols", 1.0)},
    "cube": {"side": ("side", 1.0), "extent": ("side", 1.0), "diameter": ("side", 1.0),
             "radius": ("side", 2.0), "length": ("side", 1.0)},
    "tree": {"height": ("height", 1.0), "base_radius": ("base_radius", 1.0),
             "radius": ("base_radius", 1.0), "diameter": ("base_radius", 0.5),
             "extent": ("base_radius", 0.5), "base": ("base_radius", 0.5),
             "tiers": ("tiers", 1.0)},
    "pyramid": {"base": ("base", 1.0), "side": ("base", 1.0), "extent": ("base", 1.0),
                "height": ("height", 1.0), "tiers": ("layers", 1.0)},
    "helix": {**_RADIAL, "height": ("height", 1.0), "turns": ("turns", 1.0)},
    "v": {"spacing": ("spacing", 1.0), "angle": ("angle_deg", 1.0)},
    "rectangle": {"length": ("length", 1.0), "extent": ("width", 1.0), "depth": ("width", 1.0),
                  "side": ("length", 1.0), "spacing": ("spacing", 1.0)},
    "ellipse": {"extent": ("width", 1.0), "depth": ("depth", 1.0), "length": ("depth", 1.0),
                "diameter": ("width", 1.0), "spacing": ("spacing", 1.0)},
    "rings": {**_RADIAL, "outer_radius": ("radius", 1.0), "spacing": ("spacing", 1.0),
              "rings": ("rings", 1.0)},
    "arc": {**_RADIAL, "angle": ("angle_deg", 1.0), "spacing": ("spacing", 1.0)},
    "heart": {"extent": ("size", 1.0), "diameter": ("size", 1.0), "spacing": ("spacing", 1.0)},
    "letter": {"height": ("height", 1.0), "tall": ("height", 1.0), "extent": ("height", 1.0)},
    "cylinder": {**_RADIAL, "height": ("height", 1.0), "tiers": ("rings", 1.0),
                 "rings": ("rings", 1.0)},
    "torus": {"radius": ("major_radius", 1.0), "diameter": ("major_radius", 0.5),
              "extent": ("major_radius", 0.5), "outer_radius": ("major_radius", 1.0),
              "inner_radius": ("minor_radius", 1.0), "minor_radius": ("minor_radius", 1.0)},
    "tetrahedron": {"side": ("side", 1.0), "extent": ("side", 1.0), "length": ("side", 1.0)},
    "octahedron": {"side": ("side", 1.0), "extent": ("side", math.sqrt(0.5)),
                   "length": ("side", 1.0), "radius": ("side", math.sqrt(2.0)),
                   "diameter": ("side", math.sqrt(0.5))},
}
COUNT_PARAMS = {"sides", "points", "rows", "cols", "tiers", "layers", "rings"}
