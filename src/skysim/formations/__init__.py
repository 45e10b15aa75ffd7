"""Formation geometry: exact shapes for any N, placement in the geofence, and transforms.

- ``shapes``: local-frame generators ``shape(n, **params) -> (n, 3)`` and ``SHAPES``
  (the first flat figures; more outlines in ``curves``, text in ``letters``, the solid
  ones in ``solids``, their shared checks and building blocks in ``primitives``).
- ``layout``: ``build_formation(FormationSpec, n, geofence, r_min) -> Formation``, the
  sensible defaults (orientation, placement; sizes in ``sizing``) and the
  spacing/geofence warnings.
- ``transforms``: relative commands (translate, rotate, scale, mirror, heights).
- ``opposite``: the drone directly opposite each drone (the swap's exact matching).
"""

from skysim.formations.layout import (
    DEFAULT_ALTITUDE_M,
    DEFAULT_SPACING_M,
    Formation,
    FormationSpec,
    build_formation,
    min_spacing,
)
from skysim.formations.opposite import opposite_permutation
from skysim.formations.shapes import BASED_SHAPES, FLAT_SHAPES, SHAPE_ALIASES, SHAPES
from skysim.formations.transforms import (
    converge,
    rotate_about_vertical,
    scale_about_centre,
    set_altitude,
    translate,
)

__all__ = [
    "BASED_SHAPES", "DEFAULT_ALTITUDE_M", "DEFAULT_SPACING_M", "FLAT_SHAPES", "SHAPES",
    "SHAPE_ALIASES", "Formation", "FormationSpec", "build_formation", "converge",
    "min_spacing", "opposite_permutation", "rotate_about_vertical", "scale_about_centre",
    "set_altitude", "translate",
]
