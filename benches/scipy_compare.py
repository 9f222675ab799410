#!/usr/bin/env python3
"""cofre's `optimal` against SciPy's linear_sum_assignment on the same instances.

Usage:  python3 benches/scipy_compare.py [N ...]      (default: 1000 5000 10000)

Installs numpy and scipy into target/scipy-venv on first use (pip, from PyPI),
builds cofre in release mode, generates each instance with `cofre generate`
(a 1000 m square, range D/(N/2) so each diagonal has N/2 positions, k = n,
seed 1, safety distance 0.05 m), and times:
  - SciPy: the distance matrix (cdist) and linear_sum_assignment, separately;
  - cofre: `cofre plan --solver optimal`, the solve time it reports.
Prints a table with medians over --repeat runs (default 3; 1 above 5,000).
"""
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
import venv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(ROOT, "target", "scipy-venv")


def ensure_venv():
    python = os.path.join(VENV, "bin", "python")
    if not os.path.exists(python):
        venv.create(VENV, with_pip=True)
        subprocess.run([python, "-m", "pip", "install", "-q", "numpy", "scipy"], check=True)
    return python


SCIPY_TIMER = r"""
import json, sys, time
import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist
scenario = json.load(open(sys.argv[1]))
positions = json.load(open(sys.argv[2]))
uavs = np.array([[u["x"], u["y"]] for u in scenario["uavs"]])
targets = np.array([[p["x"], p["y"]] for p in positions])
t0 = time.perf_counter()
cost = cdist(targets, uavs)
t1 = time.perf_counter()
rows, cols = linear_sum_assignment(cost)
t2 = time.perf_counter()
print(json.dumps({"matrix": t1 - t0, "solve": t2 - t1, "total": float(cost[rows, cols].sum())}))
"""


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    sizes = [int(a) for a in args] or [1000, 5000, 10000]
    repeat = 3
    for a in sys.argv[1:]:
        if a.startswith("--repeat="):
            repeat = int(a.split("=", 1)[1])
    python = ensure_venv()
    subprocess.run(["cargo", "build", "--release", "-q"], cwd=ROOT, check=True)
    cofre = os.path.join(ROOT, "target", "release", "cofre")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        timer = os.path.join(tmp, "scipy_timer.py")
        open(timer, "w").write(SCIPY_TIMER)
        for n in sizes:
            diagonal = (2 * 1000.0**2) ** 0.5
            r = diagonal / (n // 2)
            scenario = os.path.join(tmp, f"s{n}.json")
            positions = os.path.join(tmp, f"p{n}.json")
            plan = os.path.join(tmp, f"plan{n}.json")
            # First generate with k = n by default, then count positions.
            subprocess.run([cofre, "generate", "--width", "1000", "--height", "1000", "--range", repr(r),
                            "--safety-distance", "0.05", "--seed", "1", "-o", scenario], check=True)
            with open(positions, "w") as f:
                subprocess.run([cofre, "positions", scenario], stdout=f, check=True)
            runs = repeat if n <= 5000 else 1
            scipy_runs, cofre_runs = [], []
            for _ in range(runs):
                out = subprocess.run([python, timer, scenario, positions], capture_output=True, text=True, check=True)
                scipy_runs.append(json.loads(out.stdout))
                run = subprocess.run([cofre, "plan", scenario, "--solver", "optimal", "-o", plan],
                                     capture_output=True, text=True)
                m = re.search(r"solved in ([0-9.]+) s", run.stderr)
                cofre_runs.append(float(m.group(1)))
            total_cofre = json.load(open(plan))["summary"]["total_distance"]
            s_solve = statistics.median(r["solve"] for r in scipy_runs)
            s_matrix = statistics.median(r["matrix"] for r in scipy_runs)
            c_solve = statistics.median(cofre_runs)
            total_scipy = scipy_runs[0]["total"]
            rows.append((n, s_matrix, s_solve, c_solve, s_solve / c_solve,
                         abs(total_cofre - total_scipy) / total_scipy))
            print(f"n={n}: scipy {s_solve:.3f} s (+{s_matrix:.3f} s matrix), cofre {c_solve:.3f} s", file=sys.stderr)
    print("| UAVs | SciPy cdist | SciPy linear_sum_assignment | cofre optimal | speed-up | relative total difference |")
    print("|---:|---:|---:|---:|---:|---:|")
    for n, m, s, c, ratio, diff in rows:
        print(f"| {n:,} | {m:.3f} s | {s:.3f} s | {c:.3f} s | {ratio:.0f}× | {diff:.1e} |")


if __name__ == "__main__":
    main()
