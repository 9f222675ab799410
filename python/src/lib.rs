//! The Python module `cofre`: the library's assignment, planning,
//! verification and certificates over NumPy arrays and dicts.
//!
//! Every function takes its inputs as Python objects, turns them into the
//! library's types while holding the GIL (a scenario or plan given as a
//! dict, a JSON string or a path), then runs the work on a thread of its
//! own with the GIL released ([`run`]): the caller's thread waits in
//! short slices, checking for signals between them, so that Ctrl-C raises
//! `KeyboardInterrupt` at once. (The library has no cancellation points:
//! an interrupted solve runs on to its end in the background, its result
//! dropped.) A panic on the worker becomes a `RuntimeError`; bad input a
//! `ValueError` with the command line's one-line message.

use cofre::barrier::disks::sensing_radius;
use cofre::barrier::layout::LayoutKind;
use cofre::geometry::Point;
use cofre::plan::generate::{GenerateParams, Shape, generate as generate_scenario};
use cofre::plan::pipeline::{DEFAULT_MAX_LAYERS, DeconflictOptions, Deconfliction, Planner};
use cofre::plan::scenario::{
    Altitude, DEFAULT_SAFETY_DISTANCE, DEFAULT_SPEED, Loaded, MAX_EXTENT, MAX_SPEED, MAX_UAVS,
    MIN_SPEED, Scenario, ScenarioError,
};
use cofre::plan::{Plan, PlanPosition};
use cofre::solvers::{Objective, Solver, Timing};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

/// Pairs above which `objective="makespan"` on bare points is refused: it
/// is solved densely (every pair's time sorted), as the library's
/// `bottleneck::makespan` does.
const MAX_MAKESPAN_PAIRS: usize = 25_000_000;

/// Runs `work` on a thread of its own with the GIL released, waking every
/// 50 ms to check for signals (module docs).
fn run<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce() -> Result<T, String> + Send + 'static,
) -> PyResult<T> {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("cofre".into())
        .spawn(move || {
            let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
            let _ = tx.send(outcome);
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a thread: {e}")))?;
    let mut rx = rx;
    loop {
        let (got, back) = py.detach(move || {
            let got = rx.recv_timeout(Duration::from_millis(50));
            (got, rx)
        });
        rx = back;
        match got {
            Ok(Ok(Ok(value))) => return Ok(value),
            Ok(Ok(Err(message))) => return Err(PyValueError::new_err(message)),
            Ok(Err(panic)) => {
                let what = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "a panic".into());
                return Err(PyRuntimeError::new_err(format!("cofre failed: {what}")));
            }
            Err(mpsc::RecvTimeoutError::Timeout) => py.check_signals()?,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "cofre's worker thread ended without a result",
                ));
            }
        }
    }
}

/// A `ValueError` with `message`.
fn bad(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// Text and the name errors give it: a dict (as JSON), a JSON string, or a
/// path (`str` or `os.PathLike`) to a file.
enum Source {
    Text { shown: String, text: String },
    Path(PathBuf),
}

fn source(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Source> {
    let py = obj.py();
    if obj.is_instance_of::<PyDict>() {
        let text: String = py
            .import("json")?
            .call_method1("dumps", (obj,))?
            .extract()?;
        return Ok(Source::Text {
            shown: format!("<{what} dict>"),
            text,
        });
    }
    if let Ok(s) = obj.cast::<PyString>() {
        let s: String = s.extract()?;
        if s.trim_start().starts_with('{') {
            return Ok(Source::Text {
                shown: format!("<{what} string>"),
                text: s,
            });
        }
        return Ok(Source::Path(PathBuf::from(s)));
    }
    if let Ok(path) = obj.extract::<PathBuf>() {
        return Ok(Source::Path(path));
    }
    Err(bad(format!(
        "{what}: expected a dict, a JSON string or a path, got {}",
        obj.get_type().name()?
    )))
}

/// A scenario read (not yet validated).
fn loaded(obj: &Bound<'_, PyAny>) -> PyResult<Loaded> {
    match source(obj, "scenario")? {
        Source::Text { shown, text } => Loaded::from_text(&shown, &text),
        Source::Path(path) => Loaded::read(&path),
    }
    .map_err(|e| bad(e.to_string()))
}

/// A scenario read and validated, with the command line's `--layout` and
/// `--altitude`; `for_layout`: any fleet passes (as `cofre layout`).
fn scenario(
    obj: &Bound<'_, PyAny>,
    layout: Option<&str>,
    altitude: Option<&Bound<'_, PyAny>>,
    for_layout: bool,
) -> PyResult<(Scenario, String)> {
    let mut loaded = loaded(obj)?;
    let shown = loaded.path.clone();
    if let Some(kind) = layout {
        let kind: LayoutKind = kind.parse().map_err(|_| {
            bad(format!(
                "layout={kind:?}: not one of {}",
                names::<LayoutKind>()
            ))
        })?;
        loaded.file = loaded.file.with_layout(kind);
    }
    if let Some(a) = altitude {
        let text = a.str()?.to_string();
        let h: Altitude = text
            .parse()
            .map_err(|e| bad(format!("altitude={text}: {e}")))?;
        loaded.file = loaded
            .file
            .with_altitude(h)
            .map_err(|e| bad(format!("{shown}: altitude={text}: {e}")))?;
    }
    let validated = if for_layout {
        loaded.validate_for_layout()
    } else {
        loaded.validate()
    };
    validated
        .map(|s| (s, shown))
        .map_err(|e: ScenarioError| bad(e.to_string()))
}

/// A plan: a dict, a JSON string or a path.
fn plan_of(obj: &Bound<'_, PyAny>) -> PyResult<Plan> {
    match source(obj, "plan")? {
        Source::Text { shown, text } => Plan::from_text(&shown, &text),
        Source::Path(path) => Plan::load(&path),
    }
    .map_err(|e| bad(e.to_string()))
}

/// The names of an enum's values, for messages.
fn names<T: strum::VariantArray + Into<&'static str> + Copy>() -> String {
    T::VARIANTS
        .iter()
        .map(|&v| v.into())
        .collect::<Vec<&str>>()
        .join(", ")
}

fn parse<T: std::str::FromStr + strum::VariantArray + Into<&'static str> + Copy>(
    name: &str,
    value: &str,
) -> PyResult<T> {
    value
        .parse()
        .map_err(|_| bad(format!("{name}={value:?}: not one of {}", names::<T>())))
}

/// JSON text as a Python object (`json.loads`).
fn to_python(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// `obj` as a float64 NumPy array (`numpy.asarray`), named `name` in errors.
fn float_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
    let array = obj
        .py()
        .import("numpy")?
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| bad(format!("{name}: not an array of numbers ({e})")))?;
    array
        .cast_into::<numpy::PyArrayDyn<f64>>()
        .map_err(|e| bad(format!("{name}: {e}")))
}

/// `obj` as `count` floats (a one-dimensional array), `each` saying what
/// one is for in the error.
fn one_each(obj: &Bound<'_, PyAny>, name: &str, count: usize, each: &str) -> PyResult<Vec<f64>> {
    let array = float_array(obj, name)?;
    if array.shape() != [count] {
        return Err(bad(format!(
            "{name}: expected {each} ({count}), got shape {:?}",
            array.shape()
        )));
    }
    Ok(array.readonly().as_array().iter().copied().collect())
}

/// An `(n, 2)` float array of points, checked: finite, within the
/// scenarios' bound on coordinates.
fn points(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Point>> {
    let array = float_array(obj, name)?;
    let shape = array.shape().to_vec();
    let empty = shape.len() == 1 && shape[0] == 0;
    if !(empty || shape.len() == 2 && shape[1] == 2) {
        return Err(bad(format!(
            "{name}: expected an (n, 2) array of points, got shape {shape:?}"
        )));
    }
    if shape[0] > MAX_UAVS {
        return Err(bad(format!(
            "{name}: {} points, more than the limit of {MAX_UAVS}",
            shape[0]
        )));
    }
    let readonly = array.readonly();
    let view = readonly.as_array();
    let mut out = Vec::with_capacity(if empty { 0 } else { shape[0] });
    if empty {
        return Ok(out);
    }
    for (i, row) in view.outer_iter().enumerate() {
        let (x, y) = (row[0], row[1]);
        for v in [x, y] {
            if !v.is_finite() || v.abs() > MAX_EXTENT {
                return Err(bad(format!(
                    "{name}[{i}]: ({x}, {y}): coordinates must be finite and at most {MAX_EXTENT:e} in magnitude"
                )));
            }
        }
        out.push(Point::new(x, y));
    }
    Ok(out)
}

/// Positive speeds, one per UAV.
fn speeds_of(obj: &Bound<'_, PyAny>, count: usize) -> PyResult<Vec<f64>> {
    let values = one_each(obj, "speeds", count, "one speed per UAV")?;
    for (i, &v) in values.iter().enumerate() {
        if !(v.is_finite() && (MIN_SPEED..=MAX_SPEED).contains(&v)) {
            return Err(bad(format!(
                "speeds[{i}]: {v}: a speed is between {MIN_SPEED} and {MAX_SPEED} m/s"
            )));
        }
    }
    Ok(values)
}

/// `(row_ind, col_ind)`, as SciPy's `linear_sum_assignment` returns them.
type Indices<'py> = (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>);

/// The least-total (or least-makespan) assignment of UAVs to positions in
/// the plane, returned as SciPy's `linear_sum_assignment` returns it for
/// the cost matrix `cdist(uavs, positions)`.
#[pyfunction]
#[pyo3(signature = (uavs, positions, *, speeds=None, objective="distance"))]
fn assign<'py>(
    py: Python<'py>,
    uavs: &Bound<'py, PyAny>,
    positions: &Bound<'py, PyAny>,
    speeds: Option<&Bound<'py, PyAny>>,
    objective: &str,
) -> PyResult<Indices<'py>> {
    let objective: Objective = parse("objective", objective)?;
    let starts = points(uavs, "uavs")?;
    let targets = points(positions, "positions")?;
    let (k, n) = (starts.len(), targets.len());
    if k < n {
        return Err(bad(format!(
            "uavs: {k} UAVs for {n} positions; every position needs a UAV (n >= m)"
        )));
    }
    let speeds = match (speeds, objective) {
        (None, _) => None,
        (Some(s), Objective::Makespan) => Some(speeds_of(s, k)?),
        (Some(_), Objective::Distance) => {
            return Err(bad(
                "speeds: only objective=\"makespan\" uses them (the least total distance does not depend on speed)",
            ));
        }
    };
    if objective == Objective::Makespan && n.saturating_mul(k) > MAX_MAKESPAN_PAIRS {
        return Err(bad(format!(
            "objective=\"makespan\": {n} positions × {k} UAVs is more than the {MAX_MAKESPAN_PAIRS} pairs of the dense makespan solver; plan a scenario with objective=\"makespan\" for fleet scale"
        )));
    }
    let column_of_row = run(py, move || {
        if n == 0 {
            return Ok(Vec::new());
        }
        match objective {
            Objective::Distance => cofre::solvers::line_auction::point_auction(&starts, &targets)
                .map(|r| r.solution.column_of_row)
                .map_err(|e| e.to_string()),
            Objective::Makespan => {
                let speeds = speeds.unwrap_or_else(|| vec![1.0; k]);
                cofre::solvers::bottleneck::makespan_points(&targets, &starts, &speeds)
                    .map_err(|e| e.to_string())
            }
        }
    })?;
    // SciPy's order: rows (UAVs) ascending, with their columns.
    let mut pairs: Vec<(i64, i64)> = column_of_row
        .iter()
        .enumerate()
        .map(|(p, &u)| (u as i64, p as i64))
        .collect();
    pairs.sort_unstable();
    let rows: Vec<i64> = pairs.iter().map(|p| p.0).collect();
    let cols: Vec<i64> = pairs.iter().map(|p| p.1).collect();
    Ok((PyArray1::from_vec(py, rows), PyArray1::from_vec(py, cols)))
}

/// The solver for `objective` and `solver`, as `cofre plan` chooses it
/// ([`Solver::for_objective`]).
fn solver_for(objective: Option<&str>, solver: Option<&str>) -> PyResult<Solver> {
    let objective: Option<Objective> = objective.map(|o| parse("objective", o)).transpose()?;
    let solver: Option<Solver> = solver.map(|s| parse("solver", s)).transpose()?;
    Solver::for_objective(objective, solver).map_err(|s| match s {
        Solver::Bottleneck => bad(
            "objective=\"distance\": solver=\"bottleneck\" minimises the time to form; use optimal, greedy, ilp or capt",
        ),
        s => bad(format!(
            "objective=\"makespan\": solved by bottleneck; solver=\"{s}\" minimises distance"
        )),
    })
}

/// Plans a scenario as `cofre plan` does; returns the plan file as a dict.
#[pyfunction]
#[pyo3(signature = (scenario, *, solver=None, timing=None, deconflict=None, objective=None, layout=None, altitude=None, max_layers=DEFAULT_MAX_LAYERS))]
#[allow(clippy::too_many_arguments)]
fn plan(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    solver: Option<&str>,
    timing: Option<&str>,
    deconflict: Option<&str>,
    objective: Option<&str>,
    layout: Option<&str>,
    altitude: Option<&Bound<'_, PyAny>>,
    max_layers: usize,
) -> PyResult<Py<PyAny>> {
    let solver = solver_for(objective, solver)?;
    let asked: Option<Timing> = timing.map(|t| parse("timing", t)).transpose()?;
    let timing = solver.timing_for(asked).map_err(|fixed| {
        bad(format!(
            "timing=\"{}\": solver \"{solver}\" flies {} only",
            asked.expect("a timing was asked for").name(),
            fixed.name()
        ))
    })?;
    let mode: Deconfliction = match deconflict {
        Some(d) => parse("deconflict", d)?,
        None => DeconflictOptions::default().mode,
    };
    if max_layers > 1000 {
        return Err(bad(format!("max_layers={max_layers}: at most 1000")));
    }
    let (scenario, shown) = self::scenario(scenario, layout, altitude, false)?;
    let text = run(py, move || {
        let planned = Planner::new(&scenario)
            .solver(solver)
            .timing(timing)
            .deconflict(DeconflictOptions { mode, max_layers })
            .plan()
            .map_err(|e| format!("{shown}: {e}"))?;
        Ok(planned.plan.to_json())
    })?;
    to_python(py, &text)
}

/// Verifies a plan against its scenario as `cofre verify --json` does;
/// returns the report as a dict (`report["passed"]`).
#[pyfunction]
#[pyo3(signature = (scenario, plan, *, bases=Vec::new(), layout=None, altitude=None))]
fn verify(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    plan: &Bound<'_, PyAny>,
    bases: Vec<Bound<'_, PyAny>>,
    layout: Option<&str>,
    altitude: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let (scenario, _) = self::scenario(scenario, layout, altitude, false)?;
    let plan = plan_of(plan)?;
    let bases = bases.iter().map(plan_of).collect::<PyResult<Vec<Plan>>>()?;
    let text = run(py, move || {
        let v = cofre::verify(&scenario, &plan, &bases);
        serde_json::to_string(&v).map_err(|e| e.to_string())
    })?;
    to_python(py, &text)
}

/// The exact certificate of disks at `points` (an `(n, 2)` array) over the
/// scenario's regions, as `cofre certify --json` gives it; `radii` are the
/// sensing ranges, one per point (default: the scenario's).
#[pyfunction]
#[pyo3(signature = (scenario, points, radii=None))]
fn certify(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    points: &Bound<'_, PyAny>,
    radii: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let (scenario, _) = self::scenario(scenario, None, None, false)?;
    let centres = self::points(points, "points")?;
    let ranges = match radii {
        None => vec![scenario.sensing_range(); centres.len()],
        Some(r) => {
            let values = one_each(r, "radii", centres.len(), "one per point")?;
            if let Some((i, v)) = values
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && **v > 0.0 && **v <= MAX_EXTENT))
            {
                return Err(bad(format!(
                    "radii[{i}]: {v}: a sensing range is positive, finite and at most {MAX_EXTENT:e} m"
                )));
            }
            values
        }
    };
    let text = run(py, move || {
        let radii: Vec<f64> = ranges.iter().copied().map(sensing_radius).collect();
        let certificates =
            cofre::barrier::certificate::certify_all(scenario.terrain(), &centres, &radii)
                .map_err(|e| format!("points: {e}"))?;
        let value = if certificates.len() == 1 {
            serde_json::to_value(&certificates[0])
        } else {
            let certified = certificates.iter().all(|c| c.certified);
            serde_json::to_value(&certificates)
                .map(|regions| serde_json::json!({"certified": certified, "regions": regions}))
        };
        value.map(|v| v.to_string()).map_err(|e| e.to_string())
    })?;
    to_python(py, &text)
}

/// The regions' layouts, as `cofre layout --json` lists them.
#[pyfunction]
#[pyo3(signature = (scenario, *, layout=None))]
fn layout(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    layout: Option<&str>,
) -> PyResult<Py<PyAny>> {
    let (scenario, _) = self::scenario(scenario, layout, None, true)?;
    let text = run(py, move || {
        Ok(cofre::plan::scenario::sizing::sizing(&scenario)
            .to_json()
            .to_string())
    })?;
    to_python(py, &text)
}

/// The potential positions: an `(m, 2)` array of their points and the list
/// of their ids (`p1`, … as plans name them).
#[pyfunction]
#[pyo3(signature = (scenario, *, layout=None))]
fn positions<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    layout: Option<&str>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Vec<String>)> {
    let (scenario, _) = self::scenario(scenario, layout, None, true)?;
    let listed = run(py, move || {
        Ok(PlanPosition::list(
            scenario.terrain(),
            &scenario.positions(),
        ))
    })?;
    let rows: Vec<Vec<f64>> = listed.iter().map(|p| vec![p.x, p.y]).collect();
    let ids = listed.into_iter().map(|p| p.id).collect();
    let array = if rows.is_empty() {
        PyArray1::<f64>::from_vec(py, Vec::new()).reshape([0, 2])?
    } else {
        PyArray2::from_vec2(py, &rows).map_err(|e| PyRuntimeError::new_err(e.to_string()))?
    };
    Ok((array, ids))
}

/// A seeded random scenario, as `cofre generate` writes it (a dict).
#[pyfunction]
#[pyo3(signature = (*, width, height, range, uavs=None, seed=0, safety_distance=DEFAULT_SAFETY_DISTANCE, speed=DEFAULT_SPEED, shape="rectangle", layout="diagonals"))]
#[allow(clippy::too_many_arguments)]
fn generate(
    py: Python<'_>,
    width: f64,
    height: f64,
    range: f64,
    uavs: Option<usize>,
    seed: u64,
    safety_distance: f64,
    speed: f64,
    shape: &str,
    layout: &str,
) -> PyResult<Py<PyAny>> {
    let params = GenerateParams {
        width,
        height,
        sensing_range: range,
        uavs,
        seed,
        safety_distance,
        speed,
        shape: parse::<Shape>("shape", shape)?,
        layout: parse::<LayoutKind>("layout", layout)?,
    };
    let text = run(py, move || {
        generate_scenario(&params)
            .map(|s| s.to_json())
            .map_err(|e| e.to_string())
    })?;
    to_python(py, &text)
}

/// cofre: collision-free UAV reinforced barriers (see `help(cofre)`).
#[pymodule(name = "cofre")]
fn cofre_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(assign, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(verify, m)?)?;
    m.add_function(wrap_pyfunction!(certify, m)?)?;
    m.add_function(wrap_pyfunction!(layout, m)?)?;
    m.add_function(wrap_pyfunction!(positions, m)?)?;
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
