//! The interactive viewer: one self-contained HTML page (inline CSS,
//! JavaScript and data; no network, no CDN) that plays a plan in time.
//!
//! What it shows: the regions, their layouts and zones, the sensing disks
//! (toggle), the positions, the trajectories and every UAV moving along
//! its timed trajectory (waiting, flying, arrived; delays included); a
//! chart of the least separation over time with the safety line, unsafe
//! moments shaded and verified conflicts marked; the closest pair at the
//! current instant; the verification's checks, the certificate per region
//! and its witness path when there is one. Play, pause, a time slider and
//! a speed control; hover a UAV or a position for its id, times and
//! distance; wheel to zoom, drag to pan, double-click to reset.
//!
//! # The page's address
//! The fragment opens the page at a moment: `plan.html#t=12.5` (seconds;
//! paused there). Also `play=1` (start playing), `speed=10` (simulated
//! seconds per second), `disks=0|1`, `zones=0|1`, `full=1` (list every
//! UAV's position in the state below, whatever the fleet's size), joined
//! by `&`: `plan.html#t=40&disks=0`.
//!
//! # What a test can read
//! After each render while paused, the page writes its state as JSON into
//! `<pre id="cofre-state">`: `t`, `closest` (`{"a", "b", "distance"}` at
//! `t`, by UAV id), `uavs` (`[id, x, y]` in metres, exactly what is drawn;
//! for fleets up to 2,000 UAVs or with `full=1`), `errors` (uncaught
//! errors), `load_ms` (from navigation start to the first frame drawn).
//! The same state is `window.cofreViewer.state()`.
//!
//! # What it computes here
//! The least separation is sampled at evenly spaced instants (800, or 400
//! above 5,000 UAVs) plus the instants of the verified closest approach
//! and conflicts, each sample exact for its instant
//! (a closest-pair search); the chart draws straight lines
//! between samples, so it can miss a brief dip between two of them: the
//! verified closest approach is always among the samples. The page
//! recomputes the closest pair at the current instant itself.

use crate::flight::motion::Trajectory;
use crate::geometry::Point;
use crate::geometry::closest_pair::closest_pair;
use crate::plan::Plan;
use crate::plan::report::Verification;
use crate::plan::scenario::Scenario;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;

const TEMPLATE: &str = include_str!("viewer.html");
const SCRIPT: &str = include_str!("viewer.js");
const STYLE: &str = include_str!("viewer.css");

/// One region as drawn.
#[derive(Serialize)]
struct RegionView {
    id: String,
    layout: &'static str,
    outline: Vec<[f64; 2]>,
    edges: Vec<[[f64; 2]; 2]>,
    zones: Vec<Vec<[f64; 2]>>,
}

/// The fleet, as flat arrays (compact for large fleets).
#[derive(Serialize)]
struct Fleet {
    ids: Vec<String>,
    /// `x0, y0, x1, y1, …` of each start.
    from: Vec<f64>,
    /// Of each end.
    to: Vec<f64>,
    depart: Vec<f64>,
    arrive: Vec<f64>,
    delay: Vec<f64>,
    distance: Vec<f64>,
    /// Index into the positions, or −1 for an idle UAV.
    position: Vec<i64>,
    /// Height of the transit layer above the formation (0 in the plane).
    layer: Vec<f64>,
    /// Time of the climb and of the descent, seconds.
    climb: Vec<f64>,
    /// Each UAV's sensing range, metres (the scenario's).
    range: Vec<f64>,
}

/// The positions, flat.
#[derive(Serialize)]
struct Positions {
    ids: Vec<String>,
    xy: Vec<f64>,
    region: Vec<String>,
    edge: Vec<usize>,
    /// Index of the UAV that fills it, or −1.
    uav: Vec<i64>,
}

/// The least separation over time.
#[derive(Serialize)]
struct Separation {
    t: Vec<f64>,
    d: Vec<f64>,
}

/// Everything the page draws.
#[derive(Serialize)]
struct ViewData<'a> {
    title: String,
    solver: &'a str,
    timing: &'a str,
    sensing_range: f64,
    safety_distance: f64,
    speed: f64,
    end: f64,
    regions: Vec<RegionView>,
    area: Option<Vec<[f64; 2]>>,
    positions: Positions,
    uavs: Fleet,
    separation: Separation,
    verification: &'a Verification,
    summary: &'a crate::plan::Summary,
}

fn xy(p: Point) -> [f64; 2] {
    [p.x, p.y]
}

/// Escapes JSON for a `<script>` element: no `<` at all, so neither
/// `</script>` nor `<!--` can appear.
fn script_safe(json: &str) -> String {
    json.replace('<', "\\u003c")
}

/// Escapes text for HTML.
fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The page for `plan` of `scenario`, with `verification` (made by
/// [`crate::plan::verify::verify`] from the scenario, never the plan's own).
///
/// Time: the separation samples cost `O(s · n log n)` for `s` samples of
/// `n` UAVs (spread over the threads); the page is a few hundred bytes per
/// UAV.
///
/// # Examples
/// ```
/// use cofre::{Scenario, Solver, Timing, Uav, Planner};
/// let uavs = vec![Uav::new("u1", 50.0, 90.0), Uav::new("u2", 10.0, 50.0),
///     Uav::new("u3", 50.0, 10.0), Uav::new("u4", 90.0, 50.0), Uav::new("spare", 5.0, 5.0)];
/// let scenario = Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap();
/// let plan = Planner::new(&scenario).solver(Solver::Optimal).timing(Timing::SameSpeed).plan().unwrap().plan;
/// let v = cofre::verify(&scenario, &plan, &[]);
/// let page = cofre::output::viewer::render(&scenario, &plan, &v);
/// assert!(page.starts_with("<!DOCTYPE html>") && page.contains("\"spare\""));
/// assert!(!page.contains("http://") && !page.contains("https://"));
/// ```
pub fn render(scenario: &Scenario, plan: &Plan, verification: &Verification) -> String {
    let terrain = scenario.terrain();
    let regions = terrain
        .sites
        .iter()
        .map(|s| RegionView {
            id: s.region.id.clone(),
            layout: s.layout.kind.name(),
            outline: s
                .region
                .polygon()
                .corners()
                .iter()
                .map(|&p| xy(p))
                .collect(),
            edges: s
                .layout
                .edges
                .iter()
                .map(|e| [xy(e.from), xy(e.to)])
                .collect(),
            zones: s
                .layout
                .faces
                .iter()
                .map(|f| f.outline.iter().map(|&p| xy(p)).collect())
                .collect(),
        })
        .collect();
    let position_index: HashMap<&str, usize> = plan
        .positions
        .iter()
        .enumerate()
        .map(|(i, p)| (p.id.as_str(), i))
        .collect();

    // The fleet: the movers in plan order, then the UAVs that stay put.
    let mut fleet = Fleet {
        ids: Vec::new(),
        from: Vec::new(),
        to: Vec::new(),
        depart: Vec::new(),
        arrive: Vec::new(),
        delay: Vec::new(),
        distance: Vec::new(),
        position: Vec::new(),
        layer: Vec::new(),
        climb: Vec::new(),
        range: Vec::new(),
    };
    let range_of: HashMap<&str, f64> = scenario
        .uavs()
        .iter()
        .map(|u| (u.id.as_str(), scenario.range_of(u)))
        .collect();
    let mut trajectories = Vec::new();
    let mut host = vec![-1i64; plan.positions.len()];
    for m in &plan.moves {
        let p = position_index.get(m.position.as_str()).copied();
        if let Some(p) = p {
            host[p] = fleet.ids.len() as i64;
        }
        fleet.ids.push(m.uav.clone());
        fleet.from.extend(xy(m.from));
        fleet.to.extend(xy(m.to));
        fleet.depart.push(m.depart);
        fleet.arrive.push(m.arrive);
        fleet.delay.push(m.delay);
        fleet.distance.push(m.distance);
        fleet.position.push(p.map_or(-1, |p| p as i64));
        let t = m.trajectory();
        fleet.layer.push(t.layer);
        fleet.climb.push(t.climb);
        fleet.range.push(
            range_of
                .get(m.uav.as_str())
                .copied()
                .unwrap_or(scenario.sensing_range()),
        );
        trajectories.push(t);
    }
    let moved: std::collections::HashSet<&str> =
        plan.moves.iter().map(|m| m.uav.as_str()).collect();
    for u in scenario
        .uavs()
        .iter()
        .filter(|u| !moved.contains(u.id.as_str()))
    {
        fleet.ids.push(u.id.clone());
        fleet.from.extend(xy(u.start()));
        fleet.to.extend(xy(u.start()));
        fleet.depart.push(0.0);
        fleet.arrive.push(0.0);
        fleet.delay.push(0.0);
        fleet.distance.push(0.0);
        fleet.position.push(-1);
        fleet.layer.push(0.0);
        fleet.climb.push(0.0);
        fleet.range.push(scenario.range_of(u));
        trajectories.push(Trajectory::stationary(u.start()));
    }
    let last = plan.moves.iter().map(|m| m.arrive).fold(0.0, f64::max);
    let end = if last > 0.0 { last * 1.02 } else { 1.0 };
    let separation = sample_separation(&trajectories, end, verification);

    let data = ViewData {
        title: format!("cofre — {} plan, {} UAVs", plan.solver, fleet.ids.len()),
        solver: plan.solver.name(),
        timing: plan.timing.name(),
        sensing_range: scenario.sensing_range(),
        safety_distance: scenario.safety_distance(),
        speed: scenario.speed(),
        end,
        regions,
        area: terrain
            .area
            .as_ref()
            .map(|a| a.corners().iter().map(|&p| xy(p)).collect()),
        positions: Positions {
            ids: plan.positions.iter().map(|p| p.id.clone()).collect(),
            xy: plan.positions.iter().flat_map(|p| [p.x, p.y]).collect(),
            region: plan
                .positions
                .iter()
                .map(|p| p.region.clone().unwrap_or_default())
                .collect(),
            edge: plan.positions.iter().map(|p| p.edge.unwrap_or(0)).collect(),
            uav: host,
        },
        uavs: fleet,
        separation,
        verification,
        summary: &plan.summary,
    };
    let json = script_safe(&serde_json::to_string(&data).expect("plain data"));
    fill(
        TEMPLATE,
        &[
            ("{{TITLE}}", &html_escape(&data.title)),
            ("/*{{STYLE}}*/", STYLE),
            ("{{DATA}}", &json),
            ("/*{{SCRIPT}}*/", SCRIPT),
        ],
    )
}

/// Fills the template's placeholders, each once and in the order given,
/// in one pass (so that no value is scanned for placeholders).
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    for (key, value) in values {
        let (before, after) = rest
            .split_once(key)
            .expect("the template holds every placeholder once, in order");
        out.push_str(before);
        out.push_str(value);
        rest = after;
    }
    out.push_str(rest);
    out
}

/// The least separation at evenly spaced instants and at the verified
/// closest approach and conflicts.
fn sample_separation(trajectories: &[Trajectory], end: f64, v: &Verification) -> Separation {
    let count = if trajectories.len() > 5000 { 400 } else { 800 };
    let mut times: Vec<f64> = (0..=count).map(|k| end * k as f64 / count as f64).collect();
    times.extend(v.closest.iter().map(|c| c.time));
    times.extend(v.conflicts.iter().map(|c| c.time));
    times.retain(|t| t.is_finite() && (0.0..=end).contains(t));
    times.sort_by(f64::total_cmp);
    times.dedup();
    let d: Vec<f64> = times
        .par_iter()
        .map(|&t| {
            if trajectories.iter().any(|tr| tr.layer != 0.0) {
                // Off the plane: the exact 3-D distance, pair by pair over
                // the horizontal neighbours of a grid.
                return least_3d(trajectories, t);
            }
            let at: Vec<Point> = trajectories.iter().map(|tr| tr.at(t)).collect();
            closest_pair(&at).map_or(f64::INFINITY, |c| c.2)
        })
        .collect();
    // JSON has no infinity: a lone UAV's "separation" is left out.
    let keep: Vec<bool> = d.iter().map(|x| x.is_finite()).collect();
    Separation {
        t: times
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(t, _)| *t)
            .collect(),
        d: d.into_iter().filter(|x| x.is_finite()).collect(),
    }
}

/// The least 3-D distance between any two UAVs at `t`: a closest pair in
/// the plane bounds it from below; any pair closer in 3-D is closer
/// horizontally, so only pairs horizontally within that bound's 3-D
/// distance need the height.
fn least_3d(trajectories: &[Trajectory], t: f64) -> f64 {
    let at: Vec<Point> = trajectories.iter().map(|tr| tr.at(t)).collect();
    let z: Vec<f64> = trajectories.iter().map(|tr| tr.height(t)).collect();
    let Some((i, j, _)) = closest_pair(&at) else {
        return f64::INFINITY;
    };
    let apart = |a: usize, b: usize| (at[a].distance_squared(at[b]) + (z[a] - z[b]).powi(2)).sqrt();
    let mut best = apart(i, j);
    let grid = crate::geometry::point_grid::PointGrid::from_points(&at, best.max(1e-9));
    for (a, &p) in at.iter().enumerate() {
        for b in grid.near(p, best) {
            if b > a {
                best = best.min(apart(a, b));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hostile_ids_cannot_close_the_script() {
        let s = script_safe(r#"{"id": "</script><script>alert(1)</script>"}"#);
        assert!(!s.contains('<'));
        let back: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(back["id"], "</script><script>alert(1)</script>");
        assert_eq!(html_escape("<b>&\""), "&lt;b&gt;&amp;&quot;");
    }
}
