"""Shows: a storyboard of scenes planned offline into collision-free, time-parameterised
trajectories, validated at fine time steps, exported and flown (`skysim show`).

    spec = load_show("show.toml")          # spec.py: the file (or show_from_command(text):
                                           #   one scene per step of a command)
    plan = plan_show(spec, n=100)          # planning.py + resolve.py: planner, guard,
                                           #   assignment, staggers and detours
    series = show_series(plan.timeline, 0.05)  # validate.py: closest pair, speed, accel
    flight = fly_show(plan, "out")         # fly.py: Session + safety filter as the net
    write_show(plan, series, flight, "out")    # export.py: show.json, CSVs, figure
"""

from skysim.show.planning import ShowPlan, plan_show
from skysim.show.spec import (
    SceneSpec,
    ShowLimits,
    ShowSpec,
    load_show,
    show_from_command,
    show_from_dict,
)
from skysim.show.validate import Limits, Series, show_series

__all__ = ["Limits", "SceneSpec", "Series", "ShowLimits", "ShowPlan", "ShowSpec",
           "load_show", "plan_show", "show_from_command", "show_from_dict", "show_series"]
