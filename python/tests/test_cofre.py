"""The Python package against SciPy, the command line's files, and bad input.

Run: pip install ./python && python -m pytest python/tests
(the CLI round trips use target/debug/cofre or $COFRE when it exists).
"""
import doctest
import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

import cofre

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEMO = ROOT / "data" / "demo-scenario.json"


def scipy_total(uavs, positions):
    cost = cdist(uavs, positions)
    rows, cols = linear_sum_assignment(cost)
    return cost[rows, cols].sum()


def check_assignment(uavs, positions, rows, cols):
    """A valid SciPy-shaped answer: m distinct UAVs ascending, each
    position once."""
    m = len(positions)
    assert rows.shape == (m,) and cols.shape == (m,)
    assert list(rows) == sorted(set(rows.tolist()))
    assert sorted(cols.tolist()) == list(range(m))
    assert rows.min(initial=0) >= 0 and rows.max(initial=0) < max(len(uavs), 1)


@pytest.mark.parametrize("seed", range(8))
def test_assign_equals_scipy_on_random_instances(seed):
    rng = np.random.default_rng(seed)
    m = int(rng.integers(1, 400))
    n = m + int(rng.integers(0, 200))
    uavs = rng.uniform(-500, 500, (n, 2))
    positions = rng.uniform(-500, 500, (m, 2))
    rows, cols = cofre.assign(uavs, positions)
    check_assignment(uavs, positions, rows, cols)
    total = cdist(uavs, positions)[rows, cols].sum()
    assert total == pytest.approx(scipy_total(uavs, positions), rel=1e-9)


def test_assign_with_ties_has_the_optimal_total():
    # Points on a coarse grid: many equal costs, duplicates, UAVs on
    # positions; any optimum will do, its total must be SciPy's.
    rng = np.random.default_rng(5)
    uavs = rng.integers(0, 6, (300, 2)).astype(float) * 10
    positions = rng.integers(0, 6, (250, 2)).astype(float) * 10
    rows, cols = cofre.assign(uavs, positions)
    check_assignment(uavs, positions, rows, cols)
    total = cdist(uavs, positions)[rows, cols].sum()
    assert total == pytest.approx(scipy_total(uavs, positions), rel=1e-9, abs=1e-9)


def test_assign_on_the_paper_geometry_and_square():
    # UAVs uniform in a square onto both diagonals, n = m.
    rng = np.random.default_rng(1)
    t = np.linspace(0, 1000, 300)
    positions = np.concatenate([np.stack([t, t], 1), np.stack([t, 1000 - t], 1)])
    uavs = rng.uniform(0, 1000, (len(positions), 2))
    rows, cols = cofre.assign(uavs, positions)
    assert list(rows) == list(range(len(uavs)))
    total = cdist(uavs, positions)[rows, cols].sum()
    assert total == pytest.approx(scipy_total(uavs, positions), rel=1e-9)


def test_assign_one_position_takes_the_nearest_uav():
    uavs = np.array([[5.0, 5.0], [1.0, 0.0], [-3.0, 2.0]])
    rows, cols = cofre.assign(uavs, [[0.0, 0.0]])
    assert rows.tolist() == [1] and cols.tolist() == [0]


def test_assign_accepts_lists_and_integers_and_empty_positions():
    rows, cols = cofre.assign([[0, 0], [10, 0]], [[9, 1]])
    assert rows.tolist() == [1] and cols.tolist() == [0]
    rows, cols = cofre.assign([[0.0, 0.0]], np.empty((0, 2)))
    assert rows.tolist() == [] and cols.tolist() == []


@pytest.mark.parametrize(
    "uavs, positions, fragment",
    [
        ([[0.0, 0.0]], [[1.0, 1.0], [2.0, 2.0]], "n >= m"),
        ([[0.0, float("nan")], [1.0, 1.0]], [[1.0, 1.0]], "uavs[0]"),
        ([[0.0, 0.0], [1.0, 1.0]], [[float("inf"), 1.0]], "positions[0]"),
        ([[0.0, 0.0], [1e300, 1.0]], [[1.0, 1.0]], "uavs[1]"),
        ([[0.0, 0.0, 0.0]], [[1.0, 1.0]], "(n, 2)"),
        ([0.0, 1.0], [[1.0, 1.0]], "(n, 2)"),
        ([["a", "b"]], [[1.0, 1.0]], "uavs"),
    ],
)
def test_assign_refuses_bad_input(uavs, positions, fragment):
    with pytest.raises(ValueError) as e:
        cofre.assign(uavs, positions)
    assert fragment in str(e.value)


def test_assign_makespan_with_speeds():
    # The fast UAV takes the far position; the slow near one the other.
    uavs = np.array([[90.0, 10.0], [0.0, 50.0], [95.0, 60.0]])
    positions = np.array([[100.0, 0.0], [100.0, 100.0]])
    rows, cols = cofre.assign(uavs, positions, speeds=[1.0, 50.0, 1.0], objective="makespan")
    assert dict(zip(rows.tolist(), cols.tolist())) == {0: 0, 1: 1}
    with pytest.raises(ValueError, match="makespan"):
        cofre.assign(uavs, positions, speeds=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="speeds"):
        cofre.assign(uavs, positions, speeds=[1.0, -2.0, 3.0], objective="makespan")
    with pytest.raises(ValueError, match="objective"):
        cofre.assign(uavs, positions, objective="fastest")


def cli():
    for candidate in [os.environ.get("COFRE"), ROOT / "target" / "debug" / "cofre",
                      ROOT / "target" / "release" / "cofre", shutil.which("cofre")]:
        if candidate and pathlib.Path(candidate).exists():
            return str(candidate)
    pytest.skip("no cofre binary (cargo build, or set COFRE)")


def without_times(plan):
    """A plan without what differs from run to run (the solve time)."""
    plan = json.loads(json.dumps(plan))
    plan.get("made_by", {}).pop("solve_seconds", None)
    plan.pop("solve_seconds", None)
    return plan


def test_plan_equals_the_command_lines_file(tmp_path):
    out = tmp_path / "plan.json"
    subprocess.run([cli(), "plan", str(DEMO), "-o", str(out)], check=True,
                   capture_output=True)
    from_cli = json.loads(out.read_text())
    for scenario in [DEMO, str(DEMO), json.loads(DEMO.read_text()), DEMO.read_text()]:
        assert without_times(cofre.plan(scenario)) == without_times(from_cli)


def test_verify_equals_the_command_lines_report(tmp_path):
    out = tmp_path / "plan.json"
    subprocess.run([cli(), "plan", str(DEMO), "-o", str(out)], check=True,
                   capture_output=True)
    report = subprocess.run([cli(), "verify", str(DEMO), str(out), "--json"],
                            capture_output=True, text=True)
    assert report.returncode == 0
    assert cofre.verify(DEMO, out) == json.loads(report.stdout)


def test_a_forged_plan_fails_verify():
    plan = cofre.plan(DEMO)
    assert cofre.verify(DEMO, plan)["passed"]
    forged = json.loads(json.dumps(plan))
    forged["moves"][0]["to"] = [forged["moves"][0]["to"][0] + 50.0,
                                forged["moves"][0]["to"][1]]
    report = cofre.verify(DEMO, forged)
    assert not report["passed"]
    assert any(c["status"] == "FAIL" for c in report["checks"])


def test_a_scenario_naming_gis_files_plans_as_its_geojson(tmp_path):
    # The shipped field's region as KML, its yard and UAVs as a fleet CSV
    # beside a GeoJSON area: the same scenario, drawn in three files.
    field = json.loads((ROOT / "data" / "field.geojson").read_text())
    region, area = [f for f in field["features"] if f["properties"]["role"] != "uav"]
    ring = " ".join(f"{x},{y}" for x, y in region["geometry"]["coordinates"][0])
    (tmp_path / "field.kml").write_text(
        '<kml xmlns="http://www.opengis.net/kml/2.2"><Document>'
        '<Placemark><name>field</name><ExtendedData>'
        '<Data name="role"><value>region</value></Data>'
        '<Data name="layout"><value>steiner</value></Data></ExtendedData>'
        f'<Polygon><outerBoundaryIs><LinearRing><coordinates>{ring}'
        '</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>'
        '<Placemark><name>yard</name><ExtendedData><Data name="role"><value>area</value>'
        '</Data></ExtendedData><Polygon><outerBoundaryIs><LinearRing><coordinates>'
        + " ".join(f"{x},{y}" for x, y in area["geometry"]["coordinates"][0])
        + '</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>'
        '</Document></kml>')
    rows = ["id;longitude;latitude;altitude"] + [
        f'{f["properties"]["id"]};{f["geometry"]["coordinates"][0]};'
        f'{f["geometry"]["coordinates"][1]};{f["properties"]["altitude"]}'
        for f in field["features"] if f["properties"]["role"] == "uav"]
    (tmp_path / "fleet.csv").write_text("\n".join(rows) + "\n")
    mission = dict(field["cofre"], field="field.kml", fleet="fleet.csv")
    (tmp_path / "mission.json").write_text(json.dumps(mission))
    expected = without_times(cofre.plan(ROOT / "data" / "field.geojson"))
    assert without_times(cofre.plan(tmp_path / "mission.json")) == expected
    # As a dict, the paths are read from the working folder.
    absolute = dict(mission, field=str(tmp_path / "field.kml"),
                    fleet=str(tmp_path / "fleet.csv"))
    assert without_times(cofre.plan(absolute)) == expected
    with pytest.raises(ValueError, match="fleet.csv: line 2: column `lat`"):
        (tmp_path / "fleet.csv").write_text("id,lon,lat\nu1,1.63,north\n")
        cofre.plan(tmp_path / "mission.json")


def test_positions_layout_certify_generate():
    points, ids = cofre.positions(DEMO)
    assert points.shape == (len(ids), 2) and ids[0] == "p1"
    summary = cofre.layout(DEMO)
    assert summary["positions"] == len(ids)
    # The positions' own disks certify; without one corner's disk, not.
    assert cofre.certify(DEMO, points)["certified"]
    assert not cofre.certify(DEMO, points[1:])["certified"]
    small = cofre.certify(DEMO, points, radii=np.full(len(ids), 1.0))
    assert not small["certified"]
    s = cofre.generate(width=500, height=400, range=60, seed=3)
    assert s == cofre.generate(width=500, height=400, range=60, seed=3)
    assert cofre.plan(s)["summary"]["certified"]


def test_bad_scenarios_raise_the_command_lines_message(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"region": {"width": -5, "height": 10}, "sensing_range": 3, "uavs": []}')
    with pytest.raises(ValueError) as e:
        cofre.plan(bad)
    assert str(bad) in str(e.value) and "\n" not in str(e.value)
    result = subprocess.run([cli(), "plan", str(bad)], capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.strip() == "error: " + str(e.value)
    with pytest.raises(ValueError):
        cofre.plan(tmp_path / "missing.json")
    with pytest.raises(ValueError):
        cofre.plan(42)
    with pytest.raises(ValueError, match="solver"):
        cofre.plan(DEMO, solver="fastest")
    with pytest.raises(ValueError, match="makespan"):
        cofre.plan(DEMO, objective="makespan", solver="greedy")


def test_the_stubs_examples_run():
    stub = (pathlib.Path(__file__).resolve().parents[1] / "cofre.pyi").read_text()
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        test = parser.get_doctest(stub, {}, "cofre.pyi", "cofre.pyi", 0)
        assert test.examples, "the stubs carry examples"
        result = runner.run(test)
    finally:
        os.chdir(cwd)
    assert result.failed == 0


def diagonals(n, seed=1):
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1000, n // 2)
    positions = np.concatenate([np.stack([t, t], 1), np.stack([t, 1000 - t], 1)])
    return rng.uniform(0, 1000, (len(positions), 2)), positions


def test_the_gil_is_released_while_solving():
    import threading
    uavs, positions = diagonals(6000)
    done = threading.Event()
    ticks = 0

    def solve():
        cofre.assign(uavs, positions)
        done.set()

    worker = threading.Thread(target=solve)
    worker.start()
    while not done.is_set():
        ticks += 1
        done.wait(0.001)
    worker.join()
    # The solve takes a good fraction of a second; this thread ran all along.
    assert ticks > 20


def test_ctrl_c_interrupts_a_long_solve():
    import signal
    import sys
    import time
    script = (
        "import numpy as np, cofre, sys\n"
        "rng = np.random.default_rng(1)\n"
        "t = np.linspace(0, 1000, 20000)\n"
        "p = np.concatenate([np.stack([t, t], 1), np.stack([t, 1000 - t], 1)])\n"
        "u = rng.uniform(0, 1000, (len(p), 2))\n"
        "print('solving', flush=True)\n"
        "try:\n"
        "    cofre.assign(u, p)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
        "    sys.exit(7)\n"
    )
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "solving"
    time.sleep(0.5)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    waited = time.monotonic() - sent
    # 40,000 UAVs take many seconds to assign; the interrupt lands at once.
    assert child.returncode == 7 and out.strip() == "interrupted", out
    assert waited < 3.0, f"{waited:.1f} s after Ctrl-C"
