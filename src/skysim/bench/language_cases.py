"""Loading language-benchmark cases from TOML, validated once, with one-line errors.

A file is an array of tables ``[[case]]`` (docs/language.md). Every error is an
`InvalidInput` naming the file, the case id and the field: ``cases.toml: case 'neg-017':
check.radius must be a positive number, got -1``.
"""

from __future__ import annotations

import math
import re
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from skysim.bench.language_judge import EXPECTS, STARTS, Case, start_positions
from skysim.errors import InvalidInput

CATEGORIES = ("paper", "paraphrase", "negation", "condition", "question", "flight", "resize",
              "spacing", "shapes_new", "plane", "range", "numbers", "units", "verbs",
              "relative", "sequence", "refusal")
CASE_KEYS = ("id", "category", "command", "drones", "start", "expect", "check")
MAX_CASE_DRONES = 1000
_ID = re.compile(r"[A-Za-z][A-Za-z0-9_]*-[0-9]+")
DEFAULT_CASES = Path(__file__).parent / "data" / "language_cases.toml"


def _number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and \
        math.isfinite(value)


def _numbers(count: int) -> Callable[[object], str | None]:
    def check(value: object) -> str | None:
        if isinstance(value, list) and len(value) == count and all(map(_number, value)):
            return None
        return f"must be a list of {count} numbers"
    return check


def _real(value: object) -> str | None:
    return None if _number(value) else "must be a number"


def _positive(value: object) -> str | None:
    return None if _number(value) and value > 0 else "must be a positive number"


def _non_negative(value: object) -> str | None:
    return None if _number(value) and value >= 0 else "must be a number >= 0"


def _true(value: object) -> str | None:
    return None if value is True else "must be true"


def _one_of(*names: str) -> Callable[[object], str | None]:
    def check(value: object) -> str | None:
        return None if value in names else f"must be one of {', '.join(map(repr, names))}"
    return check


def _whole(count: int) -> Callable[[object], str | None]:
    def check(value: object) -> str | None:
        items = value if isinstance(value, list) and len(value) == count else None
        if items and all(isinstance(v, int) and not isinstance(v, bool) and v >= 1
                         for v in items):
            return None
        return f"must be a list of {count} whole numbers >= 1" if count > 1 else \
            "must be a whole number >= 1"
    return check


def _near(value: object) -> str | None:
    return _numbers(4)(value) or (None if value[3] >= 0 else "distance d must be >= 0")


def _steps(value: object) -> str | None:
    return _whole(1)([value])


CHECK_VALUES: dict[str, Callable[[object], str | None]] = {
    "centroid_xy": _numbers(2), "centroid_z": _real, "z": _real, "z_min": _real,
    "z_max": _real, "radius": _positive, "max_radius": _positive, "equidistant": _true,
    "plane": _one_of("xy", "xz", "yz"), "spacing": _positive, "min_spacing": _non_negative,
    "extent_x": _non_negative, "extent_y": _non_negative, "extent_z": _non_negative,
    "grid": _whole(2), "offset": _numbers(3), "xy_unchanged": _true, "rotation_deg": _real,
    "scale": _real, "mirror_y": _true, "reflect_xy": _true, "near": _near, "steps": _steps,
    "same_as": _one_of("start"),
}
"""Each check's value rule (one per key of `CHECK_KEYS`): value -> None if valid, else what
it must be."""


def _fail(where: str, field: str, message: str, value: object = None) -> InvalidInput:
    got = "" if value is None else f", got {value!r}"
    return InvalidInput(f"{where}: {field} {message}{got}"[:300])


def _text(table: dict[str, Any], key: str, where: str) -> str:
    value = table.get(key)
    if not isinstance(value, str) or not value.strip():
        raise _fail(where, key, "must be a non-empty string", value)
    return value.strip()


def _start(value: object, drones: int, where: str) -> str | tuple:
    if isinstance(value, str):
        if value not in STARTS:
            raise _fail(where, "start", f"must be one of {', '.join(STARTS)} or a list of "
                        "[x, y, z]", value)
        return value
    if not isinstance(value, list) or len(value) != drones:
        count = len(value) if isinstance(value, list) else "no"
        raise _fail(where, "start", f"must list {drones} [x, y, z] rows (one per drone), "
                    f"got {count} rows")
    for i, row in enumerate(value):
        if _numbers(3)(row):
            raise _fail(where, f"start[{i}]", "must be [x, y, z] numbers", row)
    return tuple(tuple(float(v) for v in row) for row in value)


def _check(value: object, expect: str, where: str) -> dict[str, Any]:
    if value is None:
        return {}
    if expect != "fly":
        raise _fail(where, "check", f"is only allowed with expect = 'fly', not {expect!r}")
    if not isinstance(value, dict):
        raise _fail(where, "check", "must be a table", value)
    for key, item in value.items():
        if key not in CHECK_VALUES:
            raise _fail(where, f"check.{key}", "is not a known check; known: "
                        + ", ".join(sorted(CHECK_VALUES)))
        problem = CHECK_VALUES[key](item)
        if problem:
            raise _fail(where, f"check.{key}", problem, item)
    return dict(value)


def parse_case(table: object, source: str, index: int) -> Case:
    """The ``index``-th ``[[case]]`` table (from 1) of the file ``source`` as a `Case`."""
    if not isinstance(table, dict):
        raise InvalidInput(f"{source}: case {index}: must be a table [[case]]")
    case_id = table.get("id")
    named = isinstance(case_id, str) and case_id
    where = f"{source}: case {case_id!r}" if named else f"{source}: case {index}"
    if not isinstance(case_id, str) or not _ID.fullmatch(case_id):
        raise _fail(where, "id", "must look like <category prefix>-<number>", case_id)
    unknown = sorted(set(table) - set(CASE_KEYS))
    if unknown:
        raise _fail(where, unknown[0], f"is not a case field; fields: {', '.join(CASE_KEYS)}")
    category = table.get("category")
    if category not in CATEGORIES:
        raise _fail(where, "category", f"must be one of {', '.join(CATEGORIES)}", category)
    drones = table.get("drones", 10)
    if isinstance(drones, bool) or not isinstance(drones, int) or \
            not 1 <= drones <= MAX_CASE_DRONES:
        raise _fail(where, "drones", f"must be a whole number in 1..{MAX_CASE_DRONES}", drones)
    expect = table.get("expect")
    if expect not in EXPECTS:
        raise _fail(where, "expect", f"must be one of {', '.join(EXPECTS)}", expect)
    case = Case(id=case_id, category=category, command=_text(table, "command", where),
                expect=expect, drones=drones,
                start=_start(table.get("start", "spawn"), drones, where),
                check=_check(table.get("check"), expect, where))
    try:
        start_positions(case)
    except ValueError as error:
        raise _fail(where, "start", f"is impossible: {error}") from None
    return case


def parse_cases(data: dict[str, Any], source: str) -> list[Case]:
    """Every case of a parsed TOML document; ids must be unique."""
    extra = sorted(set(data) - {"case"})
    if extra:
        raise InvalidInput(f"{source}: unknown top-level key {extra[0]!r}; cases are [[case]]")
    tables = data.get("case")
    if not isinstance(tables, list) or not tables:
        raise InvalidInput(f"{source}: no [[case]] tables")
    cases, seen = [], set()
    for index, table in enumerate(tables, start=1):
        case = parse_case(table, source, index)
        if case.id in seen:
            raise InvalidInput(f"{source}: case {case.id!r}: id is used by an earlier case")
        seen.add(case.id)
        cases.append(case)
    return cases


def load_cases(path: str | Path | None = None) -> list[Case]:
    """The cases of the TOML file ``path`` (default: the packaged `DEFAULT_CASES`)."""
    path = Path(path) if path else DEFAULT_CASES
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise InvalidInput(f"cannot read cases file {path}: {error.strerror or error}") \
            from None
    except tomllib.TOMLDecodeError as error:
        raise InvalidInput(f"{path.name}: not valid TOML: {error}") from None
    return parse_cases(data, path.name)
