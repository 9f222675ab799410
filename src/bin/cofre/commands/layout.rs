//! `cofre layout` and `cofre positions`: a scenario's layouts and positions, before anyone flies.

use super::*;
use cofre::plan::scenario::MAX_POSITIONS;
use cofre::plan::scenario::sizing::{Count, sizing};

/// Runs the command.
pub(super) fn run(console: &Console, c: &LayoutConfig) -> Result<Outcome> {
    let (path, layout, json, svg) = (c.scenario.as_path(), c.layout, c.json, c.svg.as_deref());
    let mut outputs = Outputs::new(&[path]);
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_for_layout(path, layout)?;
    note_defaulted_layouts(console, &scenario)?;
    let terrain = scenario.terrain();
    let positions = scenario.positions();
    let sizing = sizing(&scenario);
    let regions = &sizing.regions;
    if let Some(id) = svg_out {
        outputs.set(
            id,
            cofre::output::svg::render_layout(terrain, &positions).into_bytes(),
        );
    }
    let fleet = sizing.uavs;
    if json {
        console.out(&(serde_json::to_string_pretty(&sizing.to_json())? + "\n"))?;
    } else {
        let mut text = String::new();
        for r in regions {
            text.push_str(&format!(
                "{}: {} layout, {} edges, {:.2} m ({:.1}% of the MST's {:.2} m{}), {} positions\n",
                r.id,
                r.layout,
                r.edges.len(),
                r.length,
                100.0 * r.length / r.mst_length,
                r.mst_length,
                if r.exact {
                    ", proven shortest of its kind"
                } else {
                    ""
                },
                r.positions
            ));
        }
        let counts: Vec<String> = sizing
            .by_layout
            .iter()
            .map(|&(kind, n)| match n {
                Count::Positions(n) => format!("{kind} {n}"),
                Count::OverLimit => format!("{kind} (over the limit of {MAX_POSITIONS} positions)"),
                Count::CannotBuild => format!("{kind} (cannot be built)"),
            })
            .collect();
        text.push_str(&format!(
            "positions: {} to fill, {fleet} {}{}; with every region's layout: {}\n",
            positions.len(),
            plural(fleet, "UAV", "UAVs"),
            if fleet < positions.len() {
                " (too few to plan)"
            } else {
                ""
            },
            counts.join(", ")
        ));
        console.out(&text)?;
    }
    outputs.commit()?;
    Ok(Outcome::Success)
}

/// `cofre positions`.
pub(super) fn positions(console: &Console, c: &PositionsConfig) -> Result<Outcome> {
    let scenario = load_for_layout(&c.scenario, c.layout)?;
    note_defaulted_layouts(console, &scenario)?;
    let positions = PlanPosition::list(scenario.terrain(), &scenario.positions());
    console.out(&(serde_json::to_string_pretty(&positions)? + "\n"))?;
    Ok(Outcome::Success)
}
