"""Shared assertion for default-sized formations: inside the fence, above the floor, spaced."""

import numpy as np

from skysim.config import Geofence
from skysim.formations import Formation


def assert_fits_and_spaced(formation: Formation, fence: Geofence) -> None:
    """Every point inside ``fence`` and at or above its safe altitude, no fence warning, and
    neighbours at least 1 m apart unless the note says the fence capped the size."""
    points = formation.points
    assert np.all(points >= np.array(fence.lower)) and np.all(points <= np.array(fence.upper))
    assert points[:, 2].min() >= fence.min_safe_altitude_m - 1e-9
    assert not any("geofence" in w or "fit" in w for w in formation.warnings)
    if not any("largest that fits" in note for note in formation.notes):
        assert formation.min_spacing_m >= 1.0 - 1e-9
