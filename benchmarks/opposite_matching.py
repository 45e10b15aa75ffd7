"""The swap with the drone opposite at every swarm size: the exact matching against a dense
assignment, on the spawn grid the swarm starts from.

    python benchmarks/opposite_matching.py [--max-drones 1000] [--step 1] [--json PATH]

For each N the permutation of `skysim.formations.opposite_permutation` is timed (best of
three) beside scipy's dense `linear_sum_assignment` on the same cost matrix in the same
process, its cost is checked equal to the dense optimum, and the table gives, per band of
N, the worst time of each and their ratio. Target: under 10 ms at every N up to 1000, met
at all 1000 sizes: ~2 ms at N = 1000 (the greedy lattice matching meets the per-axis
bound), 3-7 ms at the 41 sizes 535-623 (a part-filled second layer: the drones the
allowed pairs leave over are matched by shortest augmenting paths), dense 10-40 ms.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

from skysim.bench.output import add_json_option, emit_report, progress
from skysim.formations.opposite import opposite_permutation
from skysim.spawn import spawn_grid


def best_ms(solve, repeats: int = 3) -> float:
    """Best wall time of ``solve()`` over ``repeats`` runs, ms."""
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        solve()
        times.append((time.perf_counter() - started) * 1e3)
    return min(times)


def dense_opposite(points: np.ndarray) -> np.ndarray:
    """The baseline: the full (N, N) squared-distance assignment to the reflections."""
    cost = cdist(2.0 * points.mean(axis=0) - points, points, "sqeuclidean")
    return linear_sum_assignment(cost)[1]


def measure(n: int) -> dict:
    """One swarm size: both times, ms, and whether the costs agree."""
    points = spawn_grid(n)
    mirrored = 2.0 * points.mean(axis=0) - points
    ours, dense = opposite_permutation(points), dense_opposite(points)
    cost = [float(((points[p] - mirrored) ** 2).sum()) for p in (ours, dense)]
    return {"drones": n, "ms": best_ms(lambda: opposite_permutation(points)),
            "dense_ms": best_ms(lambda: dense_opposite(points)),
            "exact": bool(abs(cost[0] - cost[1]) <= 1e-6 * max(1.0, cost[1]))}


def band_rows(runs: list[dict], width: int) -> list[dict]:
    """Worst case per band of ``width`` swarm sizes."""
    rows = []
    for start in range(0, runs[-1]["drones"], width):
        band = [r for r in runs if start < r["drones"] <= start + width]
        if band:
            worst = max(band, key=lambda r: r["ms"])
            rows.append({"from": band[0]["drones"], "to": band[-1]["drones"],
                         "max_ms": worst["ms"], "at": worst["drones"],
                         "dense_max_ms": max(r["dense_ms"] for r in band),
                         "exact": all(r["exact"] for r in band)})
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max-drones", type=int, default=1000)
    parser.add_argument("--step", type=int, default=1, help="every STEP-th swarm size")
    add_json_option(parser)
    args = parser.parse_args(argv)
    runs = []
    for n in range(1, args.max_drones + 1, args.step):
        runs.append(measure(n))
        if n % 100 == 0:
            progress(f"{n} drones done")
    rows = band_rows(runs, 100)
    lines = ["| drones | worst ms | at N | dense worst ms | dense / ours | exact | under 10 ms |",
             "|---|---|---|---|---|---|---|"]
    for row in rows:
        lines.append(f"| {row['from']}-{row['to']} | {row['max_ms']:.2f} | {row['at']} | "
                     f"{row['dense_max_ms']:.2f} | {row['dense_max_ms'] / row['max_ms']:.1f}× | "
                     f"{'yes' if row['exact'] else 'NO'} | "
                     f"{'yes' if row['max_ms'] < 10 else 'no'} |")
    over = [r["drones"] for r in runs if r["ms"] >= 10]
    lines.append(f"\n{len(runs)} sizes, {sum(r['exact'] for r in runs)} exact, "
                 f"{len(over)} at or over 10 ms{': ' + str(over) if over else ''}")
    emit_report({"runs": runs, "bands": rows, "over_10_ms": over}, "\n".join(lines), args.json)
    return 0 if all(r["exact"] for r in runs) else 1


if __name__ == "__main__":
    raise SystemExit(main())
