#!/usr/bin/env python3
"""`cofre plan` end to end against SciPy's bare assignment, in one run.

Usage:  python3 benches/end_to_end.py [N ...] [--repeat=R] [--scipy=N]
        (default sizes: 1000 10000 40000 100000; SciPy at 5000 UAVs)

For each size N and each kind of instance it generates, with
`cofre generate --seed 1`, N UAVs uniform over a square whose two diagonals
hold N positions 3 m apart (k = n):
  - dense:  safety distance 2.5 m (the formation is nearly at the limit);
  - sparse: safety distance 0.3 m (well below the spacing);
and times `cofre plan SCENARIO -o PLAN` as a whole (solve, verify,
certify, deconflict, write): wall time, the solve time cofre reports, peak
resident memory (from the kernel's rusage), and whether the plan is complete
and safe. Beside it, SciPy's `linear_sum_assignment` on the bare dense
assignment of the --scipy size (the dense instance; the distance matrix
timed apart), which is what a user would otherwise run. Prints a Markdown
table with medians over --repeat runs (default 3 up to 10,000 UAVs, 1
above) and each wall time as a ratio of SciPy's time.

Installs numpy and scipy into target/scipy-venv on first use (see
scipy_compare.py) and builds cofre in release mode.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scipy_compare import ROOT, SCIPY_TIMER, ensure_venv  # noqa: E402

SPACING = 3.0
KINDS = [("dense", 2.5), ("sparse", 0.3)]


def side_for(n):
    """The square whose two diagonals hold n positions SPACING apart."""
    return n * SPACING / (2 * 2**0.5)


def run_plan(cofre, scenario, plan):
    """One `cofre plan`, measured through wait4 for its peak memory."""
    started = time.perf_counter()
    proc = subprocess.Popen([cofre, "plan", scenario, "-o", plan],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    stderr = proc.stderr.read().decode()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - started
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 1):
        sys.exit(f"error: cofre plan {scenario} exited {code}: {stderr.strip()}")
    solve = float(stderr.split("solved in ")[1].split(" s")[0])
    return wall, solve, usage.ru_maxrss / 1024.0


def main():
    sizes = [int(a) for a in sys.argv[1:] if not a.startswith("--")] or [1000, 10000, 40000, 100000]
    repeat, scipy_n = None, 5000
    for a in sys.argv[1:]:
        if a.startswith("--repeat="):
            repeat = int(a.split("=", 1)[1])
        if a.startswith("--scipy="):
            scipy_n = int(a.split("=", 1)[1])
    python = ensure_venv()
    subprocess.run(["cargo", "build", "--release", "-q"], cwd=ROOT, check=True)
    cofre = os.path.join(ROOT, "target", "release", "cofre")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        def generate(n, safety):
            path = os.path.join(tmp, f"s{n}-{safety}.json")
            side = repr(side_for(n))
            subprocess.run([cofre, "generate", "--width", side, "--height", side, "--range", repr(SPACING),
                            "--safety-distance", repr(safety), "--seed", "1", "-o", path], check=True)
            return path

        # SciPy first, on the dense instance of its size.
        scenario = generate(scipy_n, KINDS[0][1])
        positions = os.path.join(tmp, "positions.json")
        with open(positions, "w") as f:
            subprocess.run([cofre, "positions", scenario], stdout=f, check=True)
        timer = os.path.join(tmp, "scipy_timer.py")
        with open(timer, "w") as f:
            f.write(SCIPY_TIMER)
        runs = [json.loads(subprocess.run([python, timer, scenario, positions], capture_output=True,
                                          text=True, check=True).stdout)
                for _ in range(repeat or (3 if scipy_n <= 2000 else 1))]
        scipy_solve = statistics.median(r["solve"] for r in runs)
        scipy_matrix = statistics.median(r["matrix"] for r in runs)
        print(f"SciPy linear_sum_assignment, {scipy_n} UAVs: {scipy_solve:.2f} s "
              f"(+ {scipy_matrix:.2f} s for the distance matrix)", file=sys.stderr)
        for n in sizes:
            for kind, safety in KINDS:
                scenario = generate(n, safety)
                plan = os.path.join(tmp, "plan.json")
                times = [run_plan(cofre, scenario, plan) for _ in range(repeat or (3 if n <= 10000 else 1))]
                with open(plan) as f:
                    summary = json.load(f)["summary"]
                wall = statistics.median(t[0] for t in times)
                solve = statistics.median(t[1] for t in times)
                memory = max(t[2] for t in times)
                safe = summary["complete"] and summary["safe"]
                layers = summary.get("layers", 1)
                rows.append((n, kind, safety, solve, wall, memory, safe, layers))
                print(f"n={n} {kind}: plan {wall:.2f} s (solve {solve:.2f} s), {memory:.0f} MiB, "
                      f"safe {safe}", file=sys.stderr)
    print(f"SciPy `linear_sum_assignment` on the bare {scipy_n:,}-UAV assignment: "
          f"**{scipy_solve:.2f} s** (+ {scipy_matrix:.2f} s `cdist`).\n")
    print("| UAVs | instance | safety | cofre solve | `cofre plan` end to end | ÷ SciPy "
          f"{scipy_n // 1000}k | peak memory | safe plan | layers |")
    print("|---:|---|---:|---:|---:|---:|---:|---|---:|")
    for n, kind, safety, solve, wall, memory, safe, layers in rows:
        print(f"| {n:,} | {kind} | {safety} m | {solve:.2f} s | {wall:.2f} s | {wall / scipy_solve:.2f} | "
              f"{memory:.0f} MiB | {'yes' if safe else 'NO'} | {layers} |")


if __name__ == "__main__":
    main()
