"""``skysim bench language``: each check on hand-made geometry, the verdicts, the loader's
errors and an end-to-end run of the CLI on a small fixture."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from skysim.bench.language import outcome_of_plan, run_case, run_planner, summarise
from skysim.bench.language_cases import CHECK_VALUES, DEFAULT_CASES, load_cases
from skysim.bench.language_checks import match_deviation
from skysim.bench.language_judge import CHECK_KEYS, Case, Outcome, judge, start_positions
from skysim.cli import main as cli_main
from skysim.config import Config, Geofence
from skysim.errors import CommandNotUnderstood, InvalidInput, PlannerTimeout, PlanRejected
from skysim.types import Plan

FIXTURE = Path(__file__).with_name("language_cases_small.toml")


def circle(r: float = 2.0, z: float = 2.0, n: int = 8) -> np.ndarray:
    a = 2 * np.pi * np.arange(n) / n
    return np.column_stack([r * np.cos(a), r * np.sin(a), np.full(n, z)])


GRID = np.array([[x, y, 1.0] for x in (0.0, 1.0) for y in (0.0, 1.0, 2.0)])  # 2 x 3, 1 m
TOWER = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 2.0], [0.0, 1.0, 3.0]])
LINE = np.array([[0.0, y, 2.0] for y in range(5)])
START = np.array([[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [0.0, 1.0, 1.0]])  # an L: no symmetry


def rotated(points: np.ndarray, degrees: float) -> np.ndarray:
    c = points.mean(axis=0)
    t = np.radians(degrees)
    rz = np.array([[np.cos(t), -np.sin(t), 0], [np.sin(t), np.cos(t), 0], [0, 0, 1]])
    return c + (points - c) @ rz.T


def mirrored(points: np.ndarray, axes: tuple[int, ...]) -> np.ndarray:
    out = points.copy()
    for a in axes:
        out[:, a] = 2 * points[:, a].mean() - points[:, a]
    return out


def verdict(check: dict, goals: np.ndarray, start: np.ndarray = START, ordered: bool = True,
            steps: int = 1) -> tuple[bool, str]:
    case = Case("t-1", "paper", "test", "fly", drones=len(start),
                start=tuple(map(tuple, start)), check=check)
    return judge(case, Outcome("flew", goals=goals, ordered=ordered, steps=steps))


# (check, value, goals that pass, goals or value that fail)
SHAPE = [
    ("centroid_xy", [0, 0], circle(), circle() + [1, 0, 0]),
    ("centroid_z", 2, circle(), circle(z=2.5)),
    ("z", 2, circle(), np.vstack([circle()[:-1], [0, 0, 2.2]])),
    ("z_min", 1, TOWER, TOWER + [0, 0, 0.2]),
    ("z_max", 3, TOWER, TOWER - [0, 0, 0.2]),
    ("radius", 2, circle(r=2), circle(r=2.5)),
    ("max_radius", 2, np.vstack([circle(r=2), [0, 0, 2]]), circle(r=2.2)),
    ("equidistant", True, circle(r=3.7), GRID),
    ("plane", "xy", circle(), circle() + np.outer(np.linspace(0, 0.5, 8), [0, 0, 1])),
    ("plane", "xz", circle()[:, [0, 2, 1]], circle()),
    ("plane", "xy", circle(), LINE),
    ("spacing", 1, GRID, GRID * [1.2, 1.2, 1]),
    ("min_spacing", 1, GRID, GRID * [0.9, 1, 1]),
    ("extent_x", 1, GRID, GRID * [2, 1, 1]),
    ("extent_y", 2, GRID, GRID * [1, 1.1, 1]),
    ("extent_z", 2, TOWER, GRID),
    ("grid", [3, 2], GRID, circle(n=6)),
    ("grid", [2, 3], GRID, GRID * [1, 0, 1]),
    ("near", [0, 0, 2, 2.01], circle(r=2), circle(r=2.5)),
]


@pytest.mark.parametrize(("key", "value", "good", "bad"), SHAPE,
                         ids=[f"{s[0]}-{i}" for i, s in enumerate(SHAPE)])
def test_each_shape_check_passes_and_fails(key, value, good, bad):
    assert verdict({key: value}, good, start=good) == (True, "flew: 1 check(s) passed")
    passed, reason = verdict({key: value}, bad, start=bad)
    assert not passed and reason


def test_a_circle_of_radius_2_passes_radius_2_and_fails_2_5():
    assert verdict({"radius": 2, "z": 2}, circle(), start=circle())[0]
    passed, reason = verdict({"radius": 2.5}, circle(), start=circle())
    assert not passed and "radius" in reason and "2.5" in reason


# (check, value, goals from START that pass, goals that fail)
DRONE = [
    ("offset", [2, 0, 0], START + [2, 0, 0], START + [2, 0.05, 0]),
    ("xy_unchanged", True, START * [1, 1, 3], START + [0.1, 0, 0]),
    ("rotation_deg", 90, rotated(START, 90), rotated(START, -90)),
    ("rotation_deg", -90, rotated(START, -90), rotated(START, 90)),
    ("scale", 2, START.mean(axis=0) + 2 * (START - START.mean(axis=0)), START),
    ("mirror_y", True, mirrored(START, (1,)), START),
    ("reflect_xy", True, mirrored(START, (0, 1)), mirrored(START, (1,))),
    ("same_as", "start", START[::-1], START + [0.1, 0, 0]),
]


@pytest.mark.parametrize(("key", "value", "good", "bad"), DRONE,
                         ids=[f"{d[0]}-{i}" for i, d in enumerate(DRONE)])
def test_each_per_drone_check_passes_and_fails(key, value, good, bad):
    assert verdict({key: value}, good)[0]
    passed, reason = verdict({key: value}, bad)
    assert not passed and key.split("_")[0] in reason


def test_per_drone_checks_compare_sets_when_the_plan_is_unordered():
    moved = (START + [2, 0, 0])[[2, 0, 1]]
    assert not verdict({"offset": [2, 0, 0]}, moved, ordered=True)[0]
    assert verdict({"offset": [2, 0, 0]}, moved, ordered=False)[0]
    assert match_deviation(moved, START + [2, 0, 0], False, 0.01)[0] < 1e-12


def test_steps_counts_the_sequential_steps():
    assert verdict({"steps": 2, "z": 1}, START, steps=2)[0]
    assert not verdict({"steps": 3}, START, steps=2)[0]


def test_expect_hold_and_refuse_verdicts():
    hold = Case("neg-1", "negation", "Don't climb", "hold", drones=3,
                start=tuple(map(tuple, START)))
    refuse = Case("ref-1", "refusal", "Form a 5x6 grid", "refuse", drones=3,
                  start=tuple(map(tuple, START)))
    refused = Outcome("refused", reason="no", proper_refusal=True)
    timeout = Outcome("refused", reason="timeout", proper_refusal=False)
    held = Outcome("held", goals=START, ordered=True)
    flew = Outcome("flew", goals=START + 1, ordered=True)
    crashed = Outcome("refused", reason="KeyError: 'x'", crashed=True)
    assert judge(hold, refused)[0] and judge(hold, held)[0] and judge(hold, timeout)[0]
    assert not judge(hold, flew)[0] and not judge(hold, crashed)[0]
    assert judge(refuse, refused)[0]
    assert not judge(refuse, timeout)[0] and not judge(refuse, held)[0]
    assert judge(refuse, crashed) == (False, "planner error: KeyError: 'x'")
    fly = Case("paper-1", "paper", "circle", "fly", check={"radius": 2})
    assert not judge(fly, refused)[0]


def test_start_layouts():
    spawn = start_positions(Case("a-1", "paper", "x", "fly", drones=4))
    assert np.allclose(spawn.mean(axis=0), [0, 0, 1]) and np.allclose(spawn[:, 2], 1)
    ground = start_positions(Case("a-1", "paper", "x", "fly", drones=4, start="ground"))
    assert np.allclose(ground[:, :2], spawn[:, :2]) and np.allclose(ground[:, 2], 0)
    ring = start_positions(Case("a-1", "paper", "x", "fly", drones=4, start="circle"))
    assert np.allclose(ring, [[3, 0, 2], [0, 3, 2], [-3, 0, 2], [0, -3, 2]])
    line = start_positions(Case("a-1", "paper", "x", "fly", drones=3, start="line"))
    assert np.allclose(line, [[0, -1, 2], [0, 0, 2], [0, 1, 2]])


def _plan(goals: np.ndarray, ordered: bool = True, **extra: object) -> Plan:
    plan = Plan("x", "fake", np.asarray(goals, dtype=float), ordered=ordered)
    return SimpleNamespace(**{**vars(plan), **extra}) if extra else plan


def test_outcome_of_a_plan_held_flew_and_steps():
    fence = Geofence()
    assert outcome_of_plan(_plan(START[::-1], ordered=False), START, fence).kind == "held"
    assert outcome_of_plan(_plan(START[::-1], ordered=True), START, fence).kind == "flew"
    steps = (SimpleNamespace(goals=START + [0, 0, 1]), SimpleNamespace(goals=START + [1, 0, 0]))
    out = outcome_of_plan(_plan(START + [1, 0, 0], steps=steps), START, fence)
    assert (out.kind, out.steps) == ("flew", 2) and np.allclose(out.goals, START + [1, 0, 0])
    with pytest.raises(PlanRejected):
        outcome_of_plan(_plan(START + [0, 0, 9]), START, fence)


class FakePlanner:
    name = "fake"

    def __init__(self, behaviour):
        self.behaviour = behaviour

    def plan(self, command, state, ctx):
        return self.behaviour(state)


def _raise(error):
    def behaviour(state):
        raise error
    return behaviour


def test_run_case_refusals_guard_and_crashes_never_escape():
    case = Case("ref-1", "refusal", "x", "refuse", drones=3, start=tuple(map(tuple, START)))
    config = Config()
    out, latency = run_case(FakePlanner(_raise(CommandNotUnderstood("what?"))), case, config)
    assert (out.kind, out.reason, out.proper_refusal) == ("refused", "what?", True)
    assert latency >= 0
    out, _ = run_case(FakePlanner(_raise(PlannerTimeout("slow"))), case, config)
    assert out.kind == "refused" and not out.proper_refusal
    fence = FakePlanner(lambda s: _plan(s.positions + [20, 0, 0]))
    out, _ = run_case(fence, case, config)
    assert out.kind == "refused" and out.proper_refusal and "geofence" in out.reason
    out, _ = run_case(FakePlanner(_raise(KeyError("x"))), case, config)
    assert out.crashed and out.reason == "KeyError: 'x'"
    assert not judge(case, out)[0]


def test_progress_every_50_cases_and_summary():
    cases = [Case(f"neg-{i}", "negation", "x", "hold") for i in range(120)]
    lines = []
    rows = run_planner("fake", FakePlanner(lambda s: _plan(s.positions)), cases, Config(),
                       lines.append)
    assert len(lines) == 2 and lines[0].startswith("bench language: fake 50/120")
    report = summarise(rows)
    assert report["results"] == [{"planner": "fake", "category": "negation", "passed": 120,
                                  "total": 120}]
    assert report["overall"] == {"fake": {"passed": 120, "total": 120}}


def test_every_check_has_a_value_rule():
    assert set(CHECK_VALUES) == CHECK_KEYS


GOOD = 'id = "paper-001"\ncategory = "paper"\ncommand = "Form a circle"\n'
LOADER_ERRORS = [
    (GOOD + 'expect = "fly"\n[case.check]\nradius = 2\nwobble = 1\n',
     "case 'paper-001': check.wobble is not a known check"),
    (GOOD.replace('"paper"\n', '"poetry"\n') + 'expect = "fly"\n',
     "case 'paper-001': category must be one of"),
    (GOOD + 'expect = "fly"\ndrones = 3\nstart = [[0, 0, 1], [1, 0, 1]]\n',
     "case 'paper-001': start must list 3 [x, y, z] rows"),
    (GOOD + 'expect = "fly"\ndrones = 1\nstart = [[0, 0]]\n', "start[0] must be [x, y, z]"),
    (GOOD + 'expect = "fly"\n[case.check]\ngrid = [5, 6, 7]\n',
     "check.grid must be a list of 2 whole numbers"),
    (GOOD + 'expect = "fly"\n[case.check]\nradius = -1\n',
     "check.radius must be a positive number, got -1"),
    (GOOD + 'expect = "fly"\n[case.check]\noffset = [1, 2]\n', "check.offset must be a list"),
    (GOOD + 'expect = "hold"\n[case.check]\nz = 2\n', "check is only allowed with expect"),
    (GOOD + 'expect = "maybe"\n', "expect must be one of fly, hold, refuse"),
    (GOOD + 'expect = "fly"\ndrones = 0\n', "drones must be a whole number in 1..1000"),
    (GOOD + 'expect = "fly"\nstart = "moon"\n', "start must be one of"),
    (GOOD + 'expect = "fly"\ndrones = 1000\nstart = "ground"\n',
     "start is impossible: a ground start fits one layer"),
    (GOOD + 'expect = "fly"\ncolour = "red"\n', "colour is not a case field"),
    (GOOD.replace("paper-001", "p 1") + 'expect = "fly"\n', "case 'p 1': id must look like"),
    (GOOD + 'expect = "fly"\n[[case]]\n' + GOOD + 'expect = "fly"\n', "id is used by an"),
    (GOOD.replace('command = "Form a circle"\n', "") + 'expect = "fly"\n',
     "command must be a non-empty string"),
]


@pytest.mark.parametrize(("body", "message"), LOADER_ERRORS)
def test_loader_errors_are_one_line_naming_case_and_field(tmp_path, body, message):
    path = tmp_path / "cases.toml"
    path.write_text("[[case]]\n" + body, encoding="utf-8")
    with pytest.raises(InvalidInput) as info:
        load_cases(path)
    text = str(info.value)
    assert message in text and "\n" not in text and text.startswith("cases.toml: ")


def test_loader_file_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[[case]\n", encoding="utf-8")
    with pytest.raises(InvalidInput, match="bad.toml: not valid TOML"):
        load_cases(bad)
    bad.write_text("[[cases]]\nid = 1\n", encoding="utf-8")
    with pytest.raises(InvalidInput, match="unknown top-level key 'cases'"):
        load_cases(bad)
    with pytest.raises(InvalidInput, match="cannot read cases file"):
        load_cases(tmp_path / "absent.toml")


def test_fixture_and_packaged_cases_load():
    cases = load_cases(FIXTURE)
    assert [c.id for c in cases][:2] == ["paper-001", "paper-002"]
    assert cases[0].check == {"radius": 2, "z": 2, "plane": "xy", "equidistant": True}
    if DEFAULT_CASES.exists():
        assert load_cases()


def test_cli_end_to_end_json(tmp_path, capsys):
    path = tmp_path / "lang.json"
    assert cli_main(["bench", "language", "--cases", str(FIXTURE), "--json", str(path),
                     "--failures"]) == 0
    table = capsys.readouterr().out
    assert "overall" in table and "paper-002" in table and f"wrote {path}" in table
    report = json.loads(path.read_text())
    assert set(report) == {"results", "cases", "overall"}
    for row in report["results"]:
        assert set(row) == {"planner", "category", "passed", "total"}
    cases = {c["id"]: c for c in report["cases"]}
    for case in cases.values():
        assert set(case) == {"id", "planner", "category", "command", "expect", "outcome",
                             "passed", "reason", "latency_s"}
        assert case["outcome"] in ("flew", "held", "refused") and case["planner"] == "offline"
    assert cases["paper-001"]["passed"] and cases["paper-001"]["outcome"] == "flew"
    assert not cases["paper-002"]["passed"] and "radius" in cases["paper-002"]["reason"]
    paper = next(r for r in report["results"] if r["category"] == "paper")
    assert (paper["passed"], paper["total"]) == (1, 2)
    assert report["overall"]["offline"]["total"] == len(cases)


def test_cli_category_filter_and_json_to_stdout(capsys):
    assert cli_main(["bench", "language", "--cases", str(FIXTURE), "--category", "paper",
                     "--json"]) == 0
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert {c["category"] for c in report["cases"]} == {"paper"}
    assert "overall" in captured.err
    assert cli_main(["bench", "language", "--cases", str(FIXTURE), "--category",
                     "poetry"]) == 2
    assert "unknown category 'poetry'" in capsys.readouterr().err


def test_per_category_sampling_is_even_and_stable():
    from skysim.bench.language import sample_cases
    from skysim.bench.language_cases import load_cases

    cases = load_cases()
    sample = sample_cases(cases, 8)
    counts = {}
    for case in sample:
        counts[case.category] = counts.get(case.category, 0) + 1
    assert set(counts.values()) == {8} and sample == sample_cases(cases, 8)
