//! The `scenario` check: the plan's copies of scenario facts (regions,
//! frame, altitude, range, safety distance, speed, spacing, timing model)
//! and every delay against its departure.

use super::context::Context;
use super::{close, verdict};
use crate::geometry::Num;
use crate::geometry::frame::GeoFrame;
use crate::plan::report::{Check, CheckName, Problem};
use crate::plan::scenario::{Outline, ranges_text};
use std::collections::{HashMap, HashSet};

/// The plan's copies of scenario facts, and its delays against its times.
pub(super) fn check(ctx: &Context<'_>) -> Check {
    let (scenario, plan) = (ctx.scenario, ctx.plan);
    let mut wrong = Vec::new();
    let (region, regions) = scenario.resolved_outlines();
    if (&plan.region, &plan.regions) != (&region, &regions) {
        let shown = |r: &Option<Outline>, rs: &Option<Vec<Outline>>| {
            serde_json::to_string(&(r, rs)).unwrap_or_default()
        };
        wrong.push(Problem::new(format!(
            "regions {} but the scenario's are {}",
            shown(&plan.region, &plan.regions),
            shown(&region, &regions)
        )));
    }
    for (field, claimed, truth) in [
        (
            "sensing_range",
            plan.sensing_range,
            scenario.sensing_range(),
        ),
        (
            "safety_distance",
            plan.safety_distance,
            scenario.safety_distance(),
        ),
        ("speed", plan.speed, scenario.speed()),
    ] {
        if !close(claimed, truth) {
            wrong.push(Problem::new(format!(
                "{field} {claimed} but the scenario's is {truth}"
            )));
        }
    }
    let frames_agree = match (&plan.frame, &scenario.frame()) {
        (None, None) => true,
        // Derived from the same regions by the same arithmetic: equal to
        // within a micrometre (1e-11°), not the relative tolerance, which
        // would let a plan shift its frame by decimetres.
        (Some(a), Some(b)) => {
            (a.longitude - b.longitude).abs() <= 1e-11
                && (a.latitude - b.latitude).abs() <= 1e-11
                && (a.height - b.height).abs() <= 1e-6
        }
        _ => false,
    };
    if !frames_agree {
        let shown = |f: &Option<GeoFrame>| serde_json::to_string(f).unwrap_or_default();
        wrong.push(Problem::new(format!(
            "frame {} but the scenario's is {}",
            shown(&plan.frame),
            shown(&scenario.frame())
        )));
    }
    let (claimed, truth) = (plan.altitude.unwrap_or(0.0), ctx.altitude);
    if !close(claimed, truth) {
        wrong.push(Problem::new(format!(
            "altitude {claimed} but the scenario's is {truth}"
        )));
    }
    wrong.extend(spacing_problems(ctx));
    for m in &plan.moves {
        if !(m.delay.is_finite() && m.delay >= 0.0 && close(m.depart, m.delay)) {
            wrong.push(Problem::uav(
                &m.uav,
                format!(
                    "{}: delay {} but it departs at {}",
                    m.uav, m.delay, m.depart
                ),
            ));
        }
    }
    verdict(
        CheckName::Scenario,
        wrong,
        "region, frame, altitude, range, safety distance, speed and timing model as in the scenario; delays match departures".into(),
    )
}

/// The plan's spacing claims: a mixed fleet's spacing is one of its
/// ranges; each edge spacing names an edge of the scenario, once, at
/// another of the fleet's ranges; a one-range fleet has none.
fn spacing_problems(ctx: &Context<'_>) -> Vec<Problem> {
    let (scenario, plan) = (ctx.scenario, ctx.plan);
    let mut wrong = Vec::new();
    let classes = scenario.range_classes();
    let mixed = scenario.mixed_ranges();
    // Longest first: found by bisection (a plan may list many claims).
    let is_class = |r: f64| classes.binary_search_by(|c| r.total_cmp(c)).is_ok();
    match plan.spacing {
        None if mixed => wrong.push(format!(
            "no spacing, but the fleet's ranges are mixed ({})",
            ranges_text(&classes)
        )),
        Some(s) if mixed && !is_class(s) => wrong.push(format!(
            "spacing {} is not one of the fleet's ranges ({})",
            Num(s),
            ranges_text(&classes)
        )),
        Some(s) if !mixed => wrong.push(format!(
            "spacing {} but the fleet has one range, {} (a one-range plan records none)",
            Num(s),
            scenario.sensing_range()
        )),
        _ => {}
    }
    let edges_of: HashMap<&str, usize> = ctx
        .terrain
        .sites
        .iter()
        .map(|s| (s.region.id.as_str(), s.layout.edges.len()))
        .collect();
    let mut seen: HashSet<(&str, usize)> = HashSet::new();
    for claim in &plan.edge_spacings {
        let edges = edges_of.get(claim.region.as_str()).copied();
        let problem = if !mixed {
            Some("the fleet has one range".to_string())
        } else if edges.is_none_or(|n| !(1..=n).contains(&claim.edge)) {
            Some("no such edge in the scenario".to_string())
        } else if !is_class(claim.spacing) {
            Some(format!(
                "not one of the fleet's ranges ({})",
                ranges_text(&classes)
            ))
        } else if plan.spacing == Some(claim.spacing) {
            Some("the plan's own spacing".to_string())
        } else if !seen.insert((claim.region.as_str(), claim.edge)) {
            Some("given twice".to_string())
        } else {
            None
        };
        if let Some(why) = problem {
            wrong.push(format!(
                "edge spacing {} for region {:?} edge {}: {why}",
                Num(claim.spacing),
                claim.region.chars().take(40).collect::<String>(),
                claim.edge
            ));
        }
    }
    wrong.into_iter().map(Problem::new).collect()
}
