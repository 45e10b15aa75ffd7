"""Sweep throughput: episodes per minute on 1 and 2 pool workers and on a local Ray
instance, and each one's per-episode overhead; prints a table and writes JSON.

    .venv/bin/python benchmarks/sweep_throughput.py --json runs/sweep_throughput.json

Three sweeps, each run three ways (1 worker, 2 workers, Ray with 2 CPUs):
- ``example``: the 8 episodes of issue 16 (benchmarks/sweep_example.toml); the rows must be
  identical (apart from the timing columns) all three ways;
- ``long``: 16 equal episodes of about 1 s each (swap at N = 100, APF, seeds 0-15 with spawn
  jitter), long enough that starting the processes does not dominate: the 2-worker speedup;
- ``tiny``: 100 episodes of a few ms (a plan the guard rejects at N = 3): what each episode
  costs the machinery (pool IPC or a Ray task) beyond its own work.

``wall_s`` includes starting the pool or Ray; ``steady_epm`` counts from the first row to the
last (startup excluded). The load average is read before and after each run: other people's
work on the same cores slows the 2-worker runs most.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from skysim.sweep import LOCAL, identity, load_sweep, run_sweep, sweep_from_dict

HERE = Path(__file__).resolve().parent
SWAP = "All drones swap positions with the drone directly opposite to you."
LONG = {"commands": [SWAP], "drones": [100], "filters": ["apf"], "seeds": list(range(16)),
        "config": {"sim": {"spawn_jitter_m": 0.1}}}
TINY = {"commands": ["Form a sphere of radius 4 m at 2.5 m height"], "drones": [3],
        "seeds": list(range(100))}
WAYS = (("1 worker", {"workers": 1}), ("2 workers", {"workers": 2}),
        ("ray (2 CPUs)", {"workers": 2, "ray_address": LOCAL}))


def measure(spec: Any, options: dict[str, Any], out: Path) -> dict[str, Any]:
    """Run ``spec`` one way into ``out``; its timings and rows."""
    stamps: list[float] = []
    first_work: list[float] = []
    load_before = os.getloadavg()[0]
    began = time.perf_counter()
    result = run_sweep(spec, out, progress=False, plots=False,
                       on_row=lambda row: (stamps.append(time.perf_counter()),
                                           first_work.append(row.get("wall_s") or 0.0)),
                       **options)
    wall = time.perf_counter() - began
    n = len(result.rows)
    work = sum(row.get("wall_s") or 0.0 for row in result.rows)
    cpu = sum(row.get("cpu_s") or 0.0 for row in result.rows)
    steady = (n - 1) / (stamps[-1] - stamps[0]) * 60 if n > 1 and stamps[-1] > stamps[0] \
        else None
    lanes = options.get("workers", 1)
    return {"episodes": n, "wall_s": wall, "episodes_per_min": n / wall * 60,
            "steady_epm": steady, "episode_work_s": work / n, "episode_cpu_s": cpu / n,
            "startup_s": stamps[0] - began - first_work[0] if stamps else None,
            "overhead_per_episode_s": max(0.0, (wall * lanes - work) / n),
            "load_before": load_before, "load_after": os.getloadavg()[0],
            "rows": result.rows}


def bench(name: str, spec: Any, root: Path, repeat: int = 1,
          ways: tuple[tuple[str, dict[str, Any]], ...] = WAYS) -> dict[str, Any]:
    """One sweep three ways, ``repeat`` rounds taken in turn (1 worker, 2, Ray, 1, 2, ...)
    so a burst of other people's load hits every way alike; each way's fastest round is
    kept. Identical-rows check over every round; the 2-worker and Ray speedups."""
    rounds: dict[str, list[dict[str, Any]]] = {label: [] for label, _ in ways}
    for r in range(repeat):
        for index, (label, options) in enumerate(ways):
            rounds[label].append(measure(spec, options, root / f"{name}-{r}-{index}"))
    reference = [identity(row) for row in rounds["1 worker"][0]["rows"]]
    identical = all([identity(row) for row in run["rows"]] == reference
                    for runs in rounds.values() for run in runs)
    best = {}
    for label, runs in rounds.items():
        best[label] = min(runs, key=lambda run: run["wall_s"])
        best[label]["all_wall_s"] = [run["wall_s"] for run in runs]
        for run in runs:
            run.pop("rows", None)
    one = best["1 worker"]["wall_s"]
    return {"sweep": name, "identical_rows": identical, "runs": best,
            "speedup_2_workers": one / best["2 workers"]["wall_s"] if "2 workers" in best
            else None,
            "speedup_ray": one / best["ray (2 CPUs)"]["wall_s"] if "ray (2 CPUs)" in best
            else None}


def spin(_: int) -> float:
    """A fixed amount of pure CPU work (about a second); its own wall time."""
    began = time.perf_counter()
    total = 0
    for i in range(12_000_000):
        total += i & 7
    return time.perf_counter() - began


def machine_parallelism() -> dict[str, float]:
    """What 2 processes can gain on this machine right now: 4 spins on 1 process against 4
    on 2 (the ceiling for the 2-worker speedup, with other people's load as it is)."""
    import multiprocessing

    context = multiprocessing.get_context("spawn")
    timings = {}
    for workers in (1, 2):
        with context.Pool(workers) as pool:
            pool.map(spin, range(workers))  # started and warm
            began = time.perf_counter()
            pool.map(spin, range(4), chunksize=1)
            timings[workers] = time.perf_counter() - began
    return {"one_s": timings[1], "two_s": timings[2], "speedup": timings[1] / timings[2],
            "load": os.getloadavg()[0]}


def warm_fork_server() -> float:
    """Start the pool's fork server (SkySim preloaded) before timing anything, so the first
    way measured does not carry its one-time start (about 0.7 s, paid once per `skysim
    sweep` whatever the worker count); the time to ask for it, s (it imports SkySim in the
    background)."""
    import multiprocessing
    from multiprocessing import forkserver

    from skysim.sweep.pool import PRELOAD, single_threaded

    began = time.perf_counter()
    multiprocessing.get_context("forkserver").set_forkserver_preload(PRELOAD)
    with single_threaded():
        forkserver.ensure_running()
    return time.perf_counter() - began


def table(results: list[dict[str, Any]]) -> str:
    """The report as a plain-text table."""
    lines = [f"{'sweep':8} {'way':13} {'eps':>4} {'wall s':>7} {'ep/min':>7} {'steady':>7} "
             f"{'work s':>7} {'cpu s':>6} {'ovh s/ep':>8} {'load':>9}"]
    for result in results:
        for label, run in result["runs"].items():
            steady = f"{run['steady_epm']:7.1f}" if run["steady_epm"] else f"{'—':>7}"
            lines.append(f"{result['sweep']:8} {label:13} {run['episodes']:4d} "
                         f"{run['wall_s']:7.1f} {run['episodes_per_min']:7.1f} {steady} "
                         f"{run['episode_work_s']:7.3f} {run['episode_cpu_s']:6.3f} "
                         f"{run['overhead_per_episode_s']:8.3f} "
                         f"{run['load_before']:4.1f}>{run['load_after']:<4.1f}")
        speedups = ", ".join(f"{way} {result[key]:.2f}x" for way, key in
                             (("2 workers", "speedup_2_workers"), ("ray", "speedup_ray"))
                             if result[key] is not None)
        lines.append(f"{'':8} identical rows: {result['identical_rows']} · {speedups} "
                     "faster than 1 worker (wall, startup included)")
    return "\n".join(lines)


def main() -> None:
    """Run the chosen sweeps, print the table, write the JSON."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sweeps", default="example,long,tiny",
                        help="comma-separated: example, long, tiny")
    parser.add_argument("--ways", default="1,2,ray",
                        help="comma-separated: 1 (worker), 2 (workers), ray; 1 is always run")
    parser.add_argument("--repeat", type=int, default=2,
                        help="rounds per way, taken in turn; the fastest is kept (default 2)")
    parser.add_argument("--json", metavar="PATH", help="write the report here")
    args = parser.parse_args()
    specs = {"example": lambda: load_sweep(HERE / "sweep_example.toml"),
             "long": lambda: sweep_from_dict(LONG, "long"),
             "tiny": lambda: sweep_from_dict(TINY, "tiny")}
    fork_server_s = warm_fork_server()  # imports in the background during the probe
    ceiling = machine_parallelism()
    with tempfile.TemporaryDirectory() as root:
        chosen = {"1", *args.ways.split(",")}
        ways = tuple(way for way, key in zip(WAYS, ("1", "2", "ray"), strict=True)
                     if key in chosen)
        results = [bench(name, specs[name](), Path(root), args.repeat, ways)
                   for name in args.sweeps.split(",")]
    report = {"cpus": os.cpu_count(), "repeat": args.repeat, "machine_parallelism": ceiling,
              "fork_server_start_s": fork_server_s,
              "load_end": os.getloadavg(), "results": results}
    print(f"machine: {os.cpu_count()} CPUs; 2 processes of pure CPU work ran "
          f"{ceiling['speedup']:.2f}x faster than 1 (load {ceiling['load']:.1f})")
    print(table(results))
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
