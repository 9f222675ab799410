#!/usr/bin/env python3
"""cofre's exact certificate against what one would otherwise do: rasterize
the free space and label its components with scipy.ndimage.

Usage:  python3 benches/raster_compare.py

Installs numpy and scipy into target/scipy-venv on first use (as
benches/scipy_compare.py), builds cofre in release mode and, on the same
disk sets, times
  - raster: pixels of side r/4 and r/8, a disk marks the pixels whose centre
    it covers, scipy.ndimage.label (4-connected), then which labels touch
    two sides — an approximation that misses gaps thinner than a pixel;
  - cofre: `cofre certify` wall-clock (process start and JSON reading
    included), exact.
Medians of 3 runs. The disk sets: the paper's formation of 1,000 and 10,000
UAVs on a 1000 m square (r = D/(n/2)), and 10,000 disks uniform over it with
r = 6 m (cofre generate, seed 3).
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scipy_compare import ROOT, ensure_venv  # noqa: E402

RASTER = r"""
import json, sys, time
import numpy as np
from scipy import ndimage
disks = np.array(json.load(open(sys.argv[1])), dtype=float)
r, side, pixel = float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
t0 = time.perf_counter()
n = int(np.ceil(side / pixel))
centres = (np.arange(n) + 0.5) * side / n
covered = np.zeros((n, n), dtype=bool)
for x, y in disks:
    i0, i1 = np.searchsorted(centres, [x - r, x + r])
    j0, j1 = np.searchsorted(centres, [y - r, y + r])
    if i0 >= i1 or j0 >= j1:
        continue
    dx = centres[i0:i1, None] - x
    dy = centres[None, j0:j1] - y
    covered[i0:i1, j0:j1] |= dx * dx + dy * dy <= r * r
labels, _ = ndimage.label(~covered)
sides = [set(labels[:, 0].ravel()), set(labels[-1, :].ravel()), set(labels[:, -1].ravel()), set(labels[0, :].ravel())]
sides = [s - {0} for s in sides]
open_ = any(sides[a] & sides[b] for a in range(4) for b in range(a + 1, 4))
t1 = time.perf_counter()
print(json.dumps({"seconds": t1 - t0, "certified": not open_, "pixels": n * n}))
"""


def main():
    python = ensure_venv()
    subprocess.run(["cargo", "build", "--release", "-q"], cwd=ROOT, check=True)
    cofre = os.path.join(ROOT, "target", "release", "cofre")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        raster = os.path.join(tmp, "raster.py")
        open(raster, "w").write(RASTER)
        cases = []
        for n in (1000, 10000):
            r = (2 * 1000.0**2) ** 0.5 / (n // 2)
            scen = os.path.join(tmp, f"f{n}.json")
            subprocess.run([cofre, "generate", "--width", "1000", "--height", "1000", "--range", repr(r),
                            "--safety-distance", "0.05", "--seed", "1", "-o", scen], check=True)
            out = subprocess.run([cofre, "positions", scen], capture_output=True, text=True, check=True).stdout
            pts = os.path.join(tmp, f"f{n}-points.json")
            json.dump([[p["x"], p["y"]] for p in json.loads(out)], open(pts, "w"))
            cases.append((f"formation, {n} UAVs", scen, pts, r))
        scen = os.path.join(tmp, "random.json")
        subprocess.run([cofre, "generate", "--width", "1000", "--height", "1000", "--range", "1000",
                        "--uavs", "10000", "--seed", "3", "--safety-distance", "0", "-o", scen], check=True)
        s = json.load(open(scen))
        pts = os.path.join(tmp, "random-points.json")
        json.dump([[u["x"], u["y"]] for u in s["uavs"]], open(pts, "w"))
        s["sensing_range"] = 6.0
        json.dump(s, open(scen, "w"))
        cases.append(("10,000 random disks, r = 6 m", scen, pts, 6.0))
        for name, scen, pts, r in cases:
            times, certified = [], None
            for _ in range(3):
                t0 = time.perf_counter()
                run = subprocess.run([cofre, "certify", scen, pts], capture_output=True, text=True)
                times.append(time.perf_counter() - t0)
                certified = run.returncode == 0
            c = statistics.median(times)
            for div in (4, 8):
                pixel = r / div
                if (1000 / pixel) ** 2 > 4e8:
                    rows.append((name, f"r/{div}", None, None, c, certified))
                    continue
                rs = [json.loads(subprocess.run([python, raster, pts, repr(r), "1000", repr(pixel)],
                                                capture_output=True, text=True, check=True).stdout) for _ in range(3)]
                rows.append((name, f"r/{div}", statistics.median(x["seconds"] for x in rs), rs[0], c, certified))
                print(f"{name}, pixel r/{div}: raster {rows[-1][2]:.3f} s, cofre {c:.3f} s", file=sys.stderr)
    print("| disks | raster pixel | pixels | raster + ndimage.label | raster says | cofre certify (exact) | cofre says | ratio |")
    print("|---|---|---:|---:|---|---:|---|---:|")
    for name, div, secs, info, c, certified in rows:
        says = lambda b: "certified" if b else "not certified"
        if secs is None:
            print(f"| {name} | {div} | > 4e8 | (too large) | — | {c:.3f} s | {says(certified)} | — |")
        else:
            print(f"| {name} | {div} | {info['pixels']:,} | {secs:.3f} s | {says(info['certified'])} | {c:.3f} s | {says(certified)} | {secs / c:.0f}× |")


if __name__ == "__main__":
    main()
