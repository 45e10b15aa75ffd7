"""Reproduce the paper's Section 3: Scenario A formations and Scenario B stress tests.

Each case flies on its own fresh swarm (spawn grid) and writes a run directory; the summary
table puts the paper's reported figures beside ours so a reader can compare point by point.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from skysim.config import Config
from skysim.experiments.latency import latency_markdown, measure_latency, plot_latency
from skysim.scenario import Step, slugify

CIRCLE_R3 = "Form a circle of radius 3m at height 2m centered at zero."


@dataclass(frozen=True)
class Case:
    """One experiment: a name, the swarm size and the commands flown in order."""

    scenario: str
    name: str
    drones: int
    steps: tuple[Step, ...]
    paper: dict[str, str]
    """What the paper reports for this case, per column."""


SCENARIO_A = (
    ("circle r=2 m", "Form a circle with a radius of 2 meters.", None),
    ("sphere r=2 m", "Form a sphere of radius 2 meters.", None),
    ("5x6 grid at 2 m", "Form a 5x6 grid at a height of 2 meters.", 30),
    ("3D cube", "Form a 3D cube.", None),
    ("Christmas tree", "Form a christmas tree.", None),
    ("star", "Form a star.", None),
    ("triangle (Fig. 2)", "Form a triangle at height 2m centered at zero.", 3),
    ("circle r=3 m (Fig. 2)", CIRCLE_R3, 10),
)

PAPER_LATENCY = {3: "≈34 s", 10: "≈50 s", 30: "≈50 s"}
"""The paper's mean Gemini planning latency by N (Fig. 5; outliers > 100 s)."""


def paper_figures(scenario: str, name: str, n: int) -> dict[str, str]:
    """What the paper reports for a case, per column (— where it reports nothing)."""
    dense = name in ("Christmas tree", "star") and n in (10, 30)
    figures = {"planned": "yes (100 %)", "latency": PAPER_LATENCY.get(n, "—"),
               "outcome": "converged", "d_min": "> 0.11" + (", dips < 0.8" if dense else ""),
               "v_peak": "≈0.42" if n == 10 else "≤ 0.5"}
    if scenario == "B":
        figures.update(latency=PAPER_LATENCY[10], d_min="briefly < 0.8, > 0.11")
        if name.startswith("converge"):
            figures["outcome"] = "repelled"
    return figures


def paper_cases(sizes: Sequence[int]) -> list[Case]:
    """Scenario A for each size (figure cases at their own N) and Scenario B at N = 10."""
    cases = []
    for n in sizes:
        for name, text, only in SCENARIO_A:
            if only is None or only == n:
                cases.append(Case("A", name, n, (Step(text, 60.0),),
                                  paper_figures("A", name, n)))
    converge = "All drones converge on one point."
    swap = "All drones swap positions with the drone directly opposite to you."
    cases.append(Case("B", "converge on one point", 10, (Step(converge, 30.0),),
                      paper_figures("B", "converge", 10)))
    cases.append(Case("B", "swap with opposite", 10,
                      (Step(CIRCLE_R3, 60.0), Step(swap, 90.0)),
                      paper_figures("B", "swap", 10)))
    return cases


def run_paper_experiment(sizes: Sequence[int], out_dir: Path, *, plots: bool = True,
                         config: Config | None = None,
                         progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Fly every case, write one directory each plus summary.md and summary.json."""
    from skysim.run import fly_and_report

    config = config or Config()
    say = progress or (lambda line: None)
    cases = paper_cases(sizes)
    rows = []
    for index, case in enumerate(cases, start=1):
        run_dir = out_dir / f"{case.scenario}-{slugify(case.name)}-n{case.drones}"
        result = fly_and_report(config, case.drones, case.steps, run_dir, plots=plots, gif=False)
        row = _row(case, result.metrics, result.outcomes, run_dir)
        rows.append(row)
        say(f"[{index}/{len(cases)}] {case.scenario} {case.name} N={case.drones}: "
            f"{row['outcome']} · d_min {row['d_min_m']:.2f} m · v_peak {row['v_peak_mps']:.2f}")
    latency = _latency(config, sizes, out_dir, plots)
    report = {"cases": rows, "latency": latency,
              "all_ok": all(r["safe"] and r["planned"] for r in rows)}
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "summary.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    summary = summary_markdown(rows) + "\n## Planning latency vs N (Fig. 5)\n\n"
    summary += latency_markdown(latency) + "\n"
    if plots:
        summary += "\n![planning latency](latency.png)\n"
    (out_dir / "summary.md").write_text(summary, encoding="utf-8")
    return report


def _latency(config: Config, sizes: Sequence[int], out_dir: Path,
             plots: bool) -> list[dict[str, Any]]:
    """Time the Scenario A commands at the paper's sizes and beyond (to N = 1000)."""
    from skysim.control.session import load_components

    planner, _, _ = load_components(config)
    commands = [text for _, text, only in SCENARIO_A if only is None]
    sweep = sorted({*sizes, 3, 4, 10, 30, 100, 1000})
    rows = measure_latency(planner, commands, sweep, repeats=3, config=config)
    if plots:
        out_dir.mkdir(parents=True, exist_ok=True)
        plot_latency(rows, out_dir / "latency.png")
    return rows


def _row(case: Case, metrics: dict[str, Any], outcomes: list, run_dir: Path) -> dict[str, Any]:
    last = outcomes[-1]
    latencies = [o.plan.latency_s for o in outcomes if o.plan is not None]
    return {
        "scenario": case.scenario, "case": case.name, "drones": case.drones,
        "commands": [s.command for s in case.steps],
        "planned": all(o.flown for o in outcomes),
        "outcome": last.outcome,
        "convergence_time_s": last.convergence_time_s,
        "planner_latency_ms": 1e3 * max(latencies, default=math.nan),
        "d_min_m": metrics["d_min_m"], "v_peak_mps": metrics["v_peak_mps"],
        "collisions": metrics["collisions"],
        "safe": metrics["collisions"] == 0 and metrics["v_peak_mps"] <= 0.5 + 1e-9,
        "warnings": [w for o in outcomes if o.plan for w in o.plan.warnings],
        "paper": case.paper, "run_dir": str(run_dir),
    }


def summary_markdown(rows: list[dict[str, Any]]) -> str:
    """The comparison table as markdown: each cell is "ours · paper"."""
    lines = [
        "# SkySim vs the paper, Section 3",
        "",
        "Each cell: **ours** · paper. Ours: offline planner, APF (Kp 1.0, Krep 2.0, r_min "
        "0.8 m, v_max 0.5 m/s), kinematic backend at 20 Hz, spawn grid 1 m apart at 1 m "
        "height. Collision = centre distance < 0.11 m. Paper: Gemini, Gazebo, Crazyflie 2.1.",
        "",
        "| scen. | case | N | planned | planning | outcome | conv. s | d_min m | v_peak m/s "
        "| collisions |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        paper = r["paper"]
        conv = "—" if r["convergence_time_s"] is None else f"{r['convergence_time_s']:.1f}"
        cells = [
            r["scenario"], r["case"], str(r["drones"]),
            f"**{'yes' if r['planned'] else 'no'}** · {paper['planned']}",
            f"**{r['planner_latency_ms']:.1f} ms** · {paper['latency']}",
            f"**{r['outcome']}** · {paper['outcome']}", conv,
            f"**{r['d_min_m']:.2f}** · {paper['d_min']}",
            f"**{r['v_peak_mps']:.2f}** · {paper['v_peak']}",
            f"**{r['collisions']}** · 0",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    notes = sorted({w for r in rows for w in r["warnings"]})
    if notes:
        lines += ["", "Planner warnings:", *(f"- {w}" for w in notes)]
    lines += ["", "Planning: the paper's latency is Gemini over the network; ours is the "
              "offline parser. \"stalled\" means the APF reached an equilibrium short of "
              "the goals (expected where goals are closer than r_min).", ""]
    return "\n".join(lines)
