#!/usr/bin/env python3
"""cofre.assign beside SciPy, OR-Tools and lap on the paper's geometry.

Usage:
    python3 -m venv /tmp/v && /tmp/v/bin/pip install ./python scipy ortools lap
    /tmp/v/bin/python benches/python_assign.py [N ...]     (default: 1000 5000 20000)

Instances: UAVs uniform in a 1000 m square (seed 1) onto the positions of
both diagonals, N/2 evenly spaced on each, n = m = N. Each solver gets what
a user would write:
  - cofre.assign(uavs, positions): no cost matrix;
  - SciPy: cdist(uavs, positions), then linear_sum_assignment (both timed);
  - OR-Tools: SimpleLinearSumAssignment over every arc, costs in integer
    millimetres (its costs are integers), matrix and arcs included;
  - lap: lap.lapjv on the cdist matrix (matrix included).
Medians over --repeat runs (default 3) for cofre, and for the peers at
N <= 1000; the peers run once above that, and not at all above --peers-max
(default 5000: a 20,000² matrix is 3.2 GB and SciPy's time grows about
as N³ here). Totals are compared with cofre's (relative difference).
"""
import statistics
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

import cofre


def instance(n, seed=1):
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1000.0, n // 2)
    positions = np.concatenate([np.stack([t, t], 1), np.stack([t, 1000.0 - t], 1)])
    uavs = rng.uniform(0.0, 1000.0, (len(positions), 2))
    return uavs, positions


def total(uavs, positions, rows, cols):
    return float(np.linalg.norm(uavs[rows] - positions[cols], axis=1).sum())


def run_cofre(uavs, positions):
    rows, cols = cofre.assign(uavs, positions)
    return total(uavs, positions, rows, cols)


def run_scipy(uavs, positions):
    cost = cdist(uavs, positions)
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].sum())


def run_ortools(uavs, positions):
    from ortools.graph.python import linear_sum_assignment as ola
    cost = np.rint(cdist(uavs, positions) * 1000.0).astype(np.int64)
    n, m = cost.shape
    solver = ola.SimpleLinearSumAssignment()
    solver.add_arcs_with_cost(np.repeat(np.arange(n), m), np.tile(np.arange(m), n), cost.ravel())
    if solver.solve() != solver.OPTIMAL:
        raise RuntimeError("OR-Tools found no optimum")
    cols = np.array([solver.right_mate(i) for i in range(n)])
    return total(uavs, positions, np.arange(n), cols)


def run_lap(uavs, positions):
    import lap
    cost = cdist(uavs, positions)
    _, x, _ = lap.lapjv(cost, extend_cost=True)
    return total(uavs, positions, np.arange(len(x)), x)


def timed(fn, uavs, positions, repeat):
    times, result = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn(uavs, positions)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    options = dict(a[2:].split("=", 1) for a in sys.argv[1:] if a.startswith("--") and "=" in a)
    repeat = int(options.get("repeat", 3))
    peers_max = int(options.get("peers-max", 5000))
    sizes = [int(a) for a in args] or [1000, 5000, 20000]
    peers = [("SciPy", run_scipy), ("OR-Tools", run_ortools), ("lap.lapjv", run_lap)]
    print("| UAVs | cofre.assign | " + " | ".join(name for name, _ in peers)
          + " | fastest peer ÷ cofre | largest total difference |")
    print("|---:|---:|" + "---:|" * len(peers) + "---:|---:|")
    for n in sizes:
        uavs, positions = instance(n)
        ours, ours_total = timed(run_cofre, uavs, positions, repeat)
        cells, fastest, worst = [], None, 0.0
        for name, fn in peers:
            if n > peers_max:
                cells.append("—")
                continue
            seconds, their_total = timed(fn, uavs, positions, repeat if n <= 1000 else 1)
            cells.append(f"{seconds:.3f} s")
            fastest = seconds if fastest is None else min(fastest, seconds)
            worst = max(worst, abs(their_total - ours_total) / ours_total)
        ratio = f"{fastest / ours:.0f}×" if fastest else "—"
        diff = f"{worst:.1e}" if fastest else "—"
        print(f"| {n:,} | {ours:.3f} s | " + " | ".join(cells) + f" | {ratio} | {diff} |",
              flush=True)


if __name__ == "__main__":
    main()
