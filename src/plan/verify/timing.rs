//! The `timing` check: times follow the plan's timing model and no UAV
//! flies faster than it can, horizontally or vertically; a layered move
//! has the shape [`crate::plan::Move::waypoints`] describes.

use super::context::Context;
use super::{TOLERANCE, close, verdict};
use crate::geometry::Num;
use crate::plan::layer_of;
use crate::plan::report::{Check, CheckName, Problem};
use crate::solvers::Timing;

/// The timing check, and the distinct heights of the transit layers the
/// moves use (to the tolerance, ascending).
pub(super) fn check(ctx: &Context<'_>) -> (Check, Vec<f64>) {
    let (scenario, plan) = (ctx.scenario, ctx.plan);
    let mut timing = Vec::new();
    let mut fastest = 0.0f64;
    let mut fastest_vertical = 0.0f64;
    let mut heights: Vec<f64> = Vec::new();
    let latest = plan
        .moves
        .iter()
        .map(|m| {
            let (a, b) = ctx.derived(m);
            a.distance(b) / ctx.own_speed(m)
        })
        .fold(0.0, f64::max);
    for m in &plan.moves {
        let (from, to) = ctx.derived(m);
        let length = from.distance(to);
        let problem = |text: String| Problem::uav(&m.uav, text);
        let flight = m.arrive - m.depart;
        if !(m.depart >= 0.0 && m.depart.is_finite() && m.arrive.is_finite() && flight >= 0.0) {
            timing.push(problem(format!(
                "{}: depart {} arrive {}",
                m.uav, m.depart, m.arrive
            )));
            continue;
        }
        // A move on a layer: its shape, its vertical speed, and its climb
        // and descent in the flight time.
        let mut climbs = 0.0;
        if let Some(w) = &m.waypoints {
            match layer_of(w, m.from, m.to, m.depart, m.arrive, ctx.altitude) {
                Ok((h, c)) => {
                    // A layer `k × layer_spacing` above the formation, k ≥ 1.
                    let spacing = scenario.layer_spacing();
                    let k = (h / spacing).round();
                    if !(h > 0.0 && k >= 1.0 && close(h, k * spacing)) {
                        timing.push(problem(format!(
                            "{}: transit layer {h} m above the formation altitude; layers are k × {spacing} m above it (k ≥ 1)",
                            m.uav
                        )));
                        continue;
                    }
                    let vertical = h.abs() / c;
                    fastest_vertical = fastest_vertical.max(vertical);
                    if vertical > scenario.vertical_speed() * (1.0 + TOLERANCE) {
                        timing.push(problem(format!(
                            "{}: climbs at {vertical:.3} m/s, above the limit {}",
                            m.uav,
                            scenario.vertical_speed()
                        )));
                    }
                    climbs = 2.0 * c;
                    heights.push(h);
                }
                Err(e) => {
                    timing.push(problem(format!("{}: {e}", m.uav)));
                    continue;
                }
            }
        }
        let flight = flight - climbs;
        let e = match plan.timing {
            Timing::SameSpeed => length / ctx.own_speed(m),
            Timing::Synchronized => latest,
        };
        if !close(flight, e) {
            timing.push(problem(format!(
                "{}: flies {flight} s, but {} timing gives {e} s",
                m.uav, plan.timing
            )));
        }
        if length > 0.0 {
            let speed = if flight > 0.0 {
                length / flight
            } else {
                f64::INFINITY
            };
            fastest = fastest.max(speed);
            if speed > ctx.own_speed(m) * (1.0 + TOLERANCE) {
                timing.push(problem(format!(
                    "{}: {} m/s above the limit {}",
                    m.uav,
                    Num(speed),
                    ctx.own_speed(m)
                )));
            }
        }
    }
    // The layers: distinct heights (to the tolerance).
    heights.sort_by(f64::total_cmp);
    heights.dedup_by(|a, b| close(*a, *b));
    let pass = if heights.is_empty() {
        format!(
            "{} timing; fastest flight {fastest:.3} m/s, limit {}",
            plan.timing,
            scenario.fastest()
        )
    } else {
        format!(
            "{} timing; fastest flight {fastest:.3} m/s, limit {}; fastest climb {fastest_vertical:.3} m/s, limit {}; every layered move ends at the formation altitude",
            plan.timing,
            scenario.fastest(),
            scenario.vertical_speed()
        )
    };
    (verdict(CheckName::Timing, timing, pass), heights)
}
