"""Sweep files: axes whose product is a set of independent episodes.

```toml
name = "filters at scale"              # optional (default: the file's stem)
commands = ["Form a sphere of radius 4 m at 2.5 m height", "scenarios/swap.toml"]
drones = [10, 100]                     # default: a command file's own drones, else 10
filters = ["apf", "cbf"]               # default: the config's (apf)
backends = ["kinematic"]               # default: the config's
planners = ["offline"]                 # default: the config's
seeds = [0, 1]                         # default: the config's (0)
[overrides]                            # config fields, each a list of values (an axis)
"sim.spawn_jitter_m" = [0.0, 0.2]
[config]                               # the base config of every episode (docs/config.md)
sim = { max_time_s = 90 }
```
A command ending in ``.toml`` is a scenario (``[[step]]``) or a show (``[[scene]]``) file,
relative to the sweep file; it is read once, on the driver, and shipped to the workers.
Every mistake raises `InvalidInput` with one line naming the file, the key and why.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skysim.config import Config, config_from_dict, read_toml
from skysim.errors import InvalidInput, SkySimError

AXES = {"commands": "command", "drones": "drones", "filters": "filter",
        "backends": "backend", "planners": "planner", "seeds": "seed"}
"""Sweep-file axis -> its column in the results."""
SWEEP_KEYS = ("name", *AXES, "overrides", "config")
MAX_EPISODES = 1_000_000
DEFAULT_DRONES = 10


@dataclass(frozen=True)
class Episode:
    """One point of the product: everything a worker needs, nothing shared.

    axes: the column values (command, drones, filter, backend, planner, seed, then each
    override by its dotted name). config: the TOML-shaped base config. file: the parsed
    command file (scenario or show), None for a text command.
    """

    index: int
    axes: dict[str, Any]
    config: dict[str, Any] = field(default_factory=dict)
    file: dict[str, Any] | None = None

    @property
    def key(self) -> str:
        """A stable id of what the episode is (its axes, base config and file content)."""
        text = json.dumps([self.axes, self.config, self.file], sort_keys=True, default=str)
        return hashlib.sha1(text.encode("utf-8")).hexdigest()[:16]

    def build_config(self) -> Config:
        """The validated `Config`: the base, then the overrides, then the axes."""
        data = _merge(self.config, _nested({k: v for k, v in self.axes.items()
                                            if "." in k}))
        data = _merge(data, {"filter": self.axes["filter"], "backend": self.axes["backend"],
                             "seed": self.axes["seed"],
                             "planner": {"name": self.axes["planner"]}})
        return config_from_dict(data)


@dataclass(frozen=True)
class SweepSpec:
    """A parsed sweep file: its axes (lists of values), overrides and base config."""

    name: str
    axes: dict[str, list[Any]]
    overrides: dict[str, list[Any]]
    config: dict[str, Any]
    files: dict[str, dict[str, Any]]
    """Command file name (as written) -> its parsed TOML."""

    def episodes(self) -> list[Episode]:
        """Every combination, in file order (commands outermost, overrides innermost)."""
        names = [*AXES.values(), *self.overrides]
        lists = [*self.axes.values(), *self.overrides.values()]
        episodes = []
        for index, values in enumerate(itertools.product(*lists)):
            axes = dict(zip(names, values, strict=True))
            file = self.files.get(axes["command"])
            if axes["drones"] is None:
                axes["drones"] = (file or {}).get("drones") or DEFAULT_DRONES
            episodes.append(Episode(index, axes, self.config, file))
        return episodes


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep file (see the module docstring)."""
    data = read_toml(path, "sweep file", InvalidInput)
    try:
        return sweep_from_dict(data, Path(path).stem, Path(path).parent)
    except SkySimError as error:
        raise InvalidInput(f"sweep file {path}: {error}") from None


def sweep_from_dict(data: dict[str, Any], default_name: str = "sweep",
                    base_dir: Path = Path(".")) -> SweepSpec:
    """Validate a TOML-shaped dict into a `SweepSpec`; errors name the key and why."""
    unknown = sorted(set(data) - set(SWEEP_KEYS))
    if unknown:
        raise InvalidInput(f"unknown key(s) {', '.join(unknown)}; valid: {', '.join(SWEEP_KEYS)}")
    config_data = _base_config(data.get("config", {}), base_dir)
    base = config_from_dict(config_data)
    defaults = {"drones": [None], "filters": [base.filter], "backends": [base.backend],
                "planners": [base.planner.name], "seeds": [base.seed]}
    axes = {}
    for axis in AXES:
        if axis in data:
            axes[axis] = [_check(axis, value) for value in _values(axis, data[axis])]
        elif axis in defaults:
            axes[axis] = defaults[axis]
        else:
            raise InvalidInput('needs commands = ["...", ...]')
    _check_names(axes)
    overrides = _overrides(data.get("overrides", {}), config_data)
    files = {c: _command_file(c, base_dir) for c in axes["commands"] if c.endswith(".toml")}
    count = 1
    for values in [*axes.values(), *overrides.values()]:
        count *= len(values)
    if count > MAX_EPISODES:
        raise InvalidInput(f"{count} episodes; the limit is {MAX_EPISODES}")
    return SweepSpec(str(data.get("name", default_name)), axes, overrides, config_data, files)


def _values(key: str, raw: object) -> list[Any]:
    """A non-empty list without repeats (a scalar is a list of one)."""
    values = raw if isinstance(raw, list) else [raw]
    if not values:
        raise InvalidInput(f"{key} is an empty list")
    seen = [json.dumps(v, sort_keys=True) for v in values]
    for text in seen:
        if seen.count(text) > 1:
            raise InvalidInput(f"{key} lists {text} more than once")
    return values


def _check(axis: str, value: object) -> Any:
    if axis == "commands":
        from skysim.inputs import command_text

        if not isinstance(value, str):
            raise InvalidInput(f"commands must be strings, got {value!r}")
        return command_text(value)
    if axis in ("drones", "seeds"):
        if isinstance(value, bool) or not isinstance(value, int):
            raise InvalidInput(f"{axis} must be whole numbers, got {value!r}")
        if axis == "drones" and value < 1:
            raise InvalidInput(f"drones must be at least 1, got {value}")
        return value
    if value is None or isinstance(value, str) and value:
        return value
    raise InvalidInput(f"{axis} must be names, got {value!r}")


def _check_names(axes: dict[str, list[Any]]) -> None:
    """Every filter, backend and planner name is registered (one line lists the valid)."""
    from skysim.backends import BACKENDS
    from skysim.planners import PLANNERS
    from skysim.plugins import load_plugins
    from skysim.safety.base import FILTERS

    load_plugins()
    for axis, registry in (("filters", FILTERS), ("backends", BACKENDS),
                           ("planners", PLANNERS)):
        for name in axes[axis]:
            if name not in registry.names():
                raise InvalidInput(f"{axis}: unknown {registry.seam} {name!r}; valid: "
                                   f"{', '.join(registry.names())}")


def _overrides(raw: object, config_data: dict[str, Any]) -> dict[str, list[Any]]:
    """``[overrides]`` as dotted config field -> values, each value checked on the base."""
    if not isinstance(raw, dict):
        raise InvalidInput("[overrides] must be a table of config fields")
    overrides = {}
    for name, value in _dotted(raw).items():
        if name.count(".") != 1:
            raise InvalidInput(f"overrides: {name!r} must be section.field, e.g. "
                               "\"sim.spawn_jitter_m\"")
        values = _values(f"overrides {name}", value)
        for item in values:
            config_from_dict(_merge(config_data, _nested({name: item})))
        overrides[name] = values
    return overrides


def _base_config(raw: object, base_dir: Path) -> dict[str, Any]:
    """``config = "file.toml"`` (relative to the sweep file) or a ``[config]`` table."""
    if isinstance(raw, str):
        raw = read_toml(base_dir / raw, "config", InvalidInput)
    if not isinstance(raw, dict):
        raise InvalidInput("config must be a table or a TOML file name")
    config_from_dict(raw)
    return raw


def _command_file(name: str, base_dir: Path) -> dict[str, Any]:
    """Read and validate a scenario or show file named in ``commands``."""
    from skysim.scenario import scenario_from_dict
    from skysim.show.spec import show_from_dict

    path = Path(name) if Path(name).is_absolute() else base_dir / name
    data = read_toml(path, "command file", InvalidInput)
    if "scene" in data:
        show_from_dict(data, default_name=path.stem)
    else:
        scenario_from_dict(data, default_name=path.stem)
    return {"name": path.stem, **data}


def _dotted(table: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """{"sim": {"a": [1]}} -> {"sim.a": [1]} (TOML dotted keys nest)."""
    flat: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(_dotted(value, f"{name}."))
        else:
            flat[name] = value
    return flat


def _nested(flat: dict[str, Any]) -> dict[str, Any]:
    """{"sim.a": 1} -> {"sim": {"a": 1}}."""
    nested: dict[str, Any] = {}
    for name, value in flat.items():
        section, _, key = name.partition(".")
        nested.setdefault(section, {})[key] = value
    return nested


def _merge(base: dict[str, Any], extra: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``extra`` laid over it, one level of tables deep."""
    merged = dict(base)
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = {**merged[key], **value}
        else:
            merged[key] = value
    return merged
