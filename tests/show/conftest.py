"""Shared show fixtures: the example show planned once per session."""

from pathlib import Path

import pytest

from skysim.show import load_show, plan_show

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "shows" / "five_shapes.toml"


@pytest.fixture(scope="session")
def five_shapes():
    """The five-scene example show planned for its 100 drones."""
    return plan_show(load_show(EXAMPLE))
