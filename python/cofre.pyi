"""cofre: collision-free UAV reinforced barriers.

Exact fleet-scale assignment of points in the plane, and the planner,
verifier and certificate of the `cofre` command line, over NumPy arrays and
dicts. A *scenario* or *plan* argument is a dict, a JSON string or a path
(``str`` or ``os.PathLike``) to a JSON or GeoJSON file; a scenario may
name GIS files instead of drawing them (``{"field": "field.shp", "fleet":
"fleet.csv", "sensing_range": 90}``: paths from the file's folder, or from
the working folder for a dict or text). Bad input raises
``ValueError`` with the command line's one-line message; an internal fault
raises ``RuntimeError``. Work runs with the GIL released; Ctrl-C raises
``KeyboardInterrupt`` at once (an interrupted solve finishes in the
background and its result is dropped).
"""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Source = Union[Dict[str, Any], str, "os.PathLike[str]"]
Points = npt.ArrayLike

def assign(
    uavs: Points,
    positions: Points,
    *,
    speeds: Optional[npt.ArrayLike] = None,
    objective: str = "distance",
) -> Tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """The least-total-distance (or least-makespan) assignment of UAVs to
    positions in the plane.

    ``uavs`` is an ``(n, 2)`` and ``positions`` an ``(m, 2)`` array of
    coordinates (finite, at most 1e7 in magnitude), ``n >= m``. Returns
    ``(row_ind, col_ind)`` exactly as ``scipy.optimize.linear_sum_assignment``
    returns them for the cost matrix ``cdist(uavs, positions)``: ``row_ind``
    the ``m`` UAVs that fly, ascending, ``col_ind[i]`` the position of
    ``row_ind[i]``. With ``objective="distance"`` (default) it is the
    fleet-scale auction of cofre's ``optimal`` solver, without a cost
    matrix: the least total to a proven relative gap of about 1e-10.
    ``objective="makespan"`` minimises the time until the last UAV arrives
    (``speeds``, one per UAV, default 1), then the total distance; it is
    solved densely and refused above 25,000,000 pairs.

    >>> import numpy as np, cofre
    >>> uavs = np.array([[9.0, 4.0], [1.0, 1.0], [50.0, 50.0], [-4.0, 8.0]])
    >>> positions = np.array([[0.0, 0.0], [10.0, 3.0], [-4.0, 7.5]])
    >>> rows, cols = cofre.assign(uavs, positions)
    >>> rows.tolist(), cols.tolist()
    ([0, 1, 3], [1, 0, 2])

    """

def plan(
    scenario: Source,
    *,
    solver: Optional[str] = None,
    timing: Optional[str] = None,
    deconflict: Optional[str] = None,
    objective: Optional[str] = None,
    layout: Optional[str] = None,
    altitude: Union[None, float, str] = None,
    max_layers: int = 8,
) -> Dict[str, Any]:
    """Plans a scenario as ``cofre plan`` does and returns the plan file
    (``cofre-plan/1``) as a dict. The keywords are the command's flags:
    ``solver`` optimal (default), greedy, ilp, capt or bottleneck;
    ``timing`` same-speed or synchronized; ``deconflict`` auto, delays,
    layers, reassign or off; ``objective`` distance or makespan; ``layout``
    every region's layout; ``altitude`` metres or "auto". The plan is
    usable when ``plan["summary"]`` says ``complete``, ``safe`` and
    ``certified`` (the command exits 0 only then).

    >>> import cofre
    >>> p = cofre.plan("data/demo-scenario.json")
    >>> p["summary"]["certified"], len(p["moves"])
    (True, 16)

    """

def verify(
    scenario: Source,
    plan: Source,
    *,
    bases: Sequence[Source] = (),
    layout: Optional[str] = None,
    altitude: Union[None, float, str] = None,
) -> Dict[str, Any]:
    """Verifies a plan against its scenario, trusting nothing in the plan,
    as ``cofre verify --json`` does: the report, ``report["passed"]`` its
    verdict and ``report["checks"]`` every check. ``bases`` are the plans a
    repair plan continues, oldest first."""

def certify(
    scenario: Source,
    points: Points,
    radii: Optional[npt.ArrayLike] = None,
) -> Dict[str, Any]:
    """The exact certificate of sensing disks at ``points`` (an ``(n, 2)``
    array) over the scenario's regions, as ``cofre certify --json`` gives
    it: ``certified``, and where not, a witness path that crosses unseen.
    ``radii`` are the disks' sensing ranges in metres, one per point
    (default: the scenario's ``sensing_range``)."""

def layout(scenario: Source, *, layout: Optional[str] = None) -> Dict[str, Any]:
    """The regions' layouts and the positions a fleet must fill, as
    ``cofre layout --json`` lists them (any fleet, even none)."""

def positions(
    scenario: Source, *, layout: Optional[str] = None
) -> Tuple[npt.NDArray[np.float64], List[str]]:
    """The barrier's potential positions (Algorithm 1 along every layout
    edge): an ``(m, 2)`` array of their coordinates and their ids
    (``p1``, ...), in the order plans number them."""

def generate(
    *,
    width: float,
    height: float,
    range: float,
    uavs: Optional[int] = None,
    seed: int = 0,
    safety_distance: float = 3.0,
    speed: float = 10.0,
    shape: str = "rectangle",
    layout: str = "diagonals",
) -> Dict[str, Any]:
    """A seeded random scenario, as ``cofre generate`` writes it (the same
    seed gives the same scenario on every machine); ``uavs`` defaults to
    one per potential position."""
