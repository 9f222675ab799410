//! `cofre certify`: the exact certificate of a formation (a plan's, or a list of points).

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &CertifyConfig) -> Result<Outcome> {
    let (scenario, input, json, svg) = (
        c.scenario.as_path(),
        c.input.as_path(),
        c.json,
        c.svg.as_deref(),
    );
    let mut outputs = Outputs::new(&[scenario, input]);
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_scenario_at(scenario, None, c.altitude)?;
    let terrain = scenario.terrain();
    let (disks, ranges) = formation_from(input, &scenario)?;
    let radii: Vec<f64> = ranges.iter().copied().map(sensing_radius).collect();
    let shown = input.display();
    let certificates = cofre::barrier::certificate::certify_all(terrain, &disks, &radii)
        .map_err(|e| anyhow!("{shown}: {e}"))?;
    let certified = certificates.iter().all(|c| c.certified);
    if let Some(id) = svg_out {
        let paths: Vec<(Vec<[f64; 2]>, PathStyle)> = certificates
            .iter()
            .flat_map(|c| &c.witness)
            .map(|w| (w.path.clone(), PathStyle::Witness))
            .collect();
        let mut lines = vec![Caption::plain(format!(
            "{} sensing disks, r = {} m",
            disks.len(),
            cofre::plan::scenario::ranges_text(&ranges)
        ))];
        for c in &certificates {
            let prefix = if certificates.len() > 1 {
                format!("{}: ", c.region)
            } else {
                String::new()
            };
            lines.push(if c.certified {
                Caption::plain(format!("{prefix}certified: no path crosses unseen"))
            } else {
                Caption::alarm(format!("{prefix}NOT certified: a path gets through"))
            });
            lines.push(Caption::plain(format!(
                "{prefix}free boundary stretches: {}",
                c.free_arcs.len()
            )));
            if let Some(w) = &c.witness {
                lines.push(Caption::plain(format!(
                    "{prefix}witness (red): {} → {}",
                    w.from.name(),
                    w.to.name()
                )));
            }
        }
        let regions: Vec<_> = terrain.sites.iter().map(|s| s.region.clone()).collect();
        outputs.set(
            id,
            cofre::output::svg::render_barrier(
                &regions,
                &disks,
                &ranges,
                &paths,
                "cofre certify",
                &lines,
            )
            .into_bytes(),
        );
    }
    let verdict = |c: &cofre::barrier::certificate::Certificate| {
        format!(
            "{}: {}",
            if c.certified {
                "certified"
            } else {
                "NOT certified"
            },
            cofre::barrier::certificate::describe(c, disks.len())
        )
    };
    if json {
        let text = if certificates.len() == 1 {
            serde_json::to_string_pretty(&certificates[0])?
        } else {
            serde_json::to_string_pretty(&serde_json::json!({
                "certified": certified,
                "regions": certificates,
            }))?
        };
        console.out(&(text + "\n"))?;
    } else if certificates.len() == 1 {
        console.out(&(verdict(&certificates[0]) + "\n"))?;
    } else {
        let mut text = String::new();
        for c in &certificates {
            text.push_str(&format!("{}: {}\n", c.region, verdict(c)));
        }
        console.out(&text)?;
    }
    outputs.commit()?;
    Ok(Outcome::from_ok(certified))
}

/// A plan's formation, or a JSON array of points `[[x, y], …]`, with each
/// disk's sensing range: a plan's moves take their UAV's own range from
/// `scenario` (the scenario's for an unknown id), points the scenario's.
fn formation_from(path: &Path, scenario: &Scenario) -> Result<(Vec<Point>, Vec<f64>)> {
    Ok(match points_from(path)? {
        Disks::Points(p) => {
            let ranges = vec![scenario.sensing_range(); p.len()];
            (p, ranges)
        }
        Disks::Plan(plan) => {
            made_for(path, scenario, &plan)?;
            (plan.formation(), scenario.move_ranges(&plan))
        }
    })
}

/// What `certify` reads: points, or a plan.
enum Disks {
    Points(Vec<Point>),
    Plan(Box<Plan>),
}

/// Reads a JSON array of points `[[x, y], …]` or a plan.
fn points_from(path: &Path) -> Result<Disks> {
    let shown = path.display().to_string();
    let text = read_text(path)?;
    if text.trim_start().starts_with('[') {
        let points: Vec<[f64; 2]> = parse_json(&text)
            .map_err(|e| anyhow!("{shown}: expected an array of [x, y] points: {e}"))?;
        if points.len() > MAX_POSITIONS {
            bail!(
                "{shown}: {} points, more than the limit of {MAX_POSITIONS}",
                points.len()
            );
        }
        let limit = cofre::plan::scenario::MAX_EXTENT;
        if let Some((i, p)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| !(p[0].abs() <= limit && p[1].abs() <= limit))
        {
            bail!(
                "{shown}: point [{i}] [{}, {}] is outside ±{limit} m",
                cofre::plan::input::Num(p[0]),
                cofre::plan::input::Num(p[1])
            );
        }
        Ok(Disks::Points(
            points.iter().map(|p| Point::new(p[0], p[1])).collect(),
        ))
    } else {
        Ok(Disks::Plan(Box::new(Plan::from_text(&shown, &text)?)))
    }
}
