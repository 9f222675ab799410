#!/usr/bin/env python3
"""How long `cofre view`'s page takes to draw its first frame in Chromium.

Usage:  python3 benches/viewer_load.py [N ...]      (default: 10 1000 10000)

Builds cofre in release mode; for each N generates a square scenario whose
diagonals hold about N positions (k = n, seed 1, safety distance 3 m, the
range chosen so that 2·D/r ≈ N), plans it with `optimal`, writes the page
with `cofre view`, and loads it --repeat times (default 3) in headless
Chromium (`$CHROME`, else `chromium`). Prints the page size, the time
`cofre view` took, and the page's own `load_ms` (navigation start to the
first frame drawn, read from its state) with the median, plus the wall
time of the browser process (start-up included).
"""
import json
import math
import os
import re
import html
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    args = sys.argv[1:]
    repeat = 3
    if "--repeat" in args:
        i = args.index("--repeat")
        repeat = int(args[i + 1])
        del args[i : i + 2]
    sizes = [int(a) for a in args] or [10, 1000, 10000]
    browser = os.environ.get("CHROME") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not browser:
        sys.exit("no Chromium: install Debian's `chromium` or set $CHROME")
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    cofre = os.path.join(ROOT, "target", "release", "cofre")
    print(f"{'UAVs':>6} {'page MB':>8} {'view s':>7} {'load_ms (median, runs)':>32} {'browser wall s':>15}")
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            side = max(100.0, 2.0 * n)  # positions about 2·√2·side / r
            r = 2.0 * math.sqrt(2.0) * side / n
            scenario = os.path.join(tmp, f"s{n}.json")
            plan = os.path.join(tmp, f"p{n}.json")
            page = os.path.join(tmp, f"v{n}.html")
            subprocess.run([cofre, "generate", "--width", str(side), "--height", str(side), "--range", str(r),
                            "--seed", "1", "-o", scenario], check=True)
            subprocess.run([cofre, "plan", scenario, "-o", plan], check=True, stderr=subprocess.DEVNULL)
            started = time.perf_counter()
            subprocess.run([cofre, "view", scenario, plan, "-o", page], check=True, stderr=subprocess.DEVNULL)
            view_s = time.perf_counter() - started
            loads, walls = [], []
            for _ in range(repeat):
                with tempfile.TemporaryDirectory() as profile:
                    started = time.perf_counter()
                    out = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                                          f"--user-data-dir={profile}", "--window-size=1400,900",
                                          "--dump-dom", f"file://{page}#t=1"],
                                         capture_output=True, text=True, check=True)
                    walls.append(time.perf_counter() - started)
                m = re.search(r'<pre id="cofre-state" hidden="">(.*?)</pre>', out.stdout, re.S)
                state = json.loads(html.unescape(m.group(1)))
                if state["errors"]:
                    sys.exit(f"page errors at {n} UAVs: {state['errors']}")
                loads.append(state["load_ms"])
            uavs = state["uav_count"]
            runs = ", ".join(f"{x:.0f}" for x in loads)
            print(f"{uavs:>6} {os.path.getsize(page) / 1e6:>8.2f} {view_s:>7.2f} "
                  f"{statistics.median(loads):>10.0f} ms ({runs}) {statistics.median(walls):>15.2f}")


if __name__ == "__main__":
    main()
