"""The issue's acceptance case: CBF against APF on the N = 30 antipodal swap (circle, r = 6 m)."""

from __future__ import annotations

import numpy as np
import pytest

from skysim.config import Config
from skysim.run import fly
from skysim.scenario import Step
from skysim.telemetry.metrics import intervention_series
from skysim.telemetry.recorder import Recording

SWAP = "All drones swap positions with the drone directly opposite to you."
R_SAFE = Config().apf.r_min + Config().cbf.margin_m  # 0.805 m: what the CBF promises


def circle(n: int = 30, radius: float = 6.0, height: float = 2.0) -> np.ndarray:
    angle = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([radius * np.cos(angle), radius * np.sin(angle),
                            np.full(n, height)])


def test_cbf_keeps_every_pair_apart_and_everyone_arrives_where_apf_dips_below_r_min():
    results = {name: fly(Config(filter=name), 30, [Step(SWAP)], positions=circle()).metrics
               for name in ("cbf", "apf")}
    cbf, apf = results["cbf"], results["apf"]
    assert cbf["d_min_m"] >= R_SAFE - 1e-6 and cbf["collisions"] == 0
    assert cbf["converged"] and cbf["segments"][-1]["converged"]
    assert apf["d_min_m"] < 0.79  # the paper's APF lets pairs inside its safety radius
    assert cbf["d_min_m"] > apf["d_min_m"] + 0.3
    assert cbf["intervention_mps"]["mean"] > 0.0


def test_intervention_series_is_the_change_from_the_clamped_attraction():
    times = np.array([0.0, 0.05])
    positions = np.array([[[0.0, 0.0, 1.0]], [[0.0, 0.0, 1.0]]])
    goals = np.array([[[3.0, 4.0, 1.0]]] * 2)  # attraction saturates to (0.3, 0.4, 0)
    commands = np.array([[[0.3, 0.4, 0.0]], [[0.0, 0.0, 0.0]]])
    rec = Recording.from_arrays(times, positions, goals=goals, commands=commands)
    np.testing.assert_allclose(intervention_series(rec), [[0.0], [0.5]], atol=1e-12)


@pytest.mark.parametrize("name", ["orca"])
def test_orca_peer_flies_a_crossing_without_collision(name):
    pytest.importorskip("rvo23d")
    start = np.array([[-2.0, 0.3, 2.0], [2.0, -0.3, 2.0], [0.3, 2.0, 2.0]])
    result = fly(Config(filter=name), 3, [Step("Rotate the formation by 180 degrees.", 60.0)],
                 positions=start)
    assert result.metrics["collisions"] == 0
    assert result.metrics["d_min_m"] >= 0.7


def test_orca_without_its_binding_says_how_to_install(monkeypatch):
    import sys

    from skysim.errors import BackendUnavailable
    from skysim.plugins import load_plugins
    from skysim.safety.base import FILTERS

    load_plugins()
    monkeypatch.setitem(sys.modules, "rvo23d", None)  # import rvo23d now raises ImportError
    with pytest.raises(BackendUnavailable, match=r"pip install 'skysim\[safety\]'"):
        FILTERS.create("orca", Config())
