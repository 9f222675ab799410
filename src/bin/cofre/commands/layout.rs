//! `cofre layout` and `cofre positions`: a scenario's layouts and positions, before anyone flies.

use super::*;
use cofre::plan::scenario::{Invalidity, MAX_POSITIONS};

/// Runs the command.
pub(super) fn run(console: &Console, c: &LayoutConfig) -> Result<Outcome> {
    let (path, layout, json, svg) = (c.scenario.as_path(), c.layout, c.json, c.svg.as_deref());
    #[derive(serde::Serialize)]
    struct Shown {
        id: String,
        layout: LayoutKind,
        edges: Vec<[[f64; 2]; 2]>,
        length: f64,
        mst_length: f64,
        exact: bool,
        positions: usize,
    }
    let mut outputs = Outputs::new(&[path]);
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_for_layout(path, layout)?;
    note_defaulted_layouts(console, &scenario)?;
    let terrain = scenario.terrain();
    let positions = scenario.positions();
    let regions: Vec<Shown> = terrain
        .sites
        .iter()
        .enumerate()
        .map(|(k, site)| Shown {
            id: site.region.id.clone(),
            layout: site.layout.kind,
            edges: site
                .layout
                .edges
                .iter()
                .map(|e| [[e.from.x, e.from.y], [e.to.x, e.to.y]])
                .collect(),
            length: site.layout.quality.length,
            mst_length: site.layout.mst_length(&site.region),
            exact: site.layout.quality.exact,
            positions: positions.iter().filter(|p| p.region() == k).count(),
        })
        .collect();
    if let Some(id) = svg_out {
        outputs.set(
            id,
            cofre::output::svg::render_layout(terrain, &positions).into_bytes(),
        );
    }
    // What a fleet must fill under each layout (every region with it), to
    // size the fleet: `Err` where the layout cannot be built (`true`: it
    // can, but gives more positions than the limit).
    let by_layout: Vec<(LayoutKind, Result<usize, bool>)> = LayoutKind::VARIANTS
        .iter()
        .map(|&kind| {
            let mut file = scenario.file().clone().with_layout(kind);
            file.uavs.clear();
            let count = match Scenario::for_layout(file) {
                Ok(s) => Ok(s.positions().len()),
                Err(e) => Err(matches!(
                    e,
                    Invalidity::TooManyPositions { .. }
                        | Invalidity::UavTooManyPositions { .. }
                        | Invalidity::ClassPositions { .. }
                )),
            };
            (kind, count)
        })
        .collect();
    let fleet = scenario.uavs().len();
    if json {
        let counts: serde_json::Map<String, serde_json::Value> = by_layout
            .iter()
            .map(|&(kind, n)| (kind.to_string(), serde_json::json!(n.ok())))
            .collect();
        console.out(
            &(serde_json::to_string_pretty(&serde_json::json!({
                "regions": regions,
                "positions": positions.len(),
                "positions_by_layout": counts,
                "uavs": fleet,
            }))? + "\n"),
        )?;
    } else {
        let mut text = String::new();
        for r in &regions {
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
        let counts: Vec<String> = by_layout
            .iter()
            .map(|&(kind, n)| match n {
                Ok(n) => format!("{kind} {n}"),
                Err(true) => format!("{kind} (over the limit of {MAX_POSITIONS} positions)"),
                Err(false) => format!("{kind} (cannot be built)"),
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
