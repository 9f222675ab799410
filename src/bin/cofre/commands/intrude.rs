//! `cofre intrude`: random intruders of the paper's penetration types past a formation.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &IntrudeConfig) -> Result<Outcome> {
    let (scenario, path, paths, seed, svg, json) = (
        c.scenario.as_deref(),
        c.plan.as_path(),
        c.paths,
        c.seed,
        c.svg.as_deref(),
        c.json,
    );
    let read: Vec<&Path> = scenario.into_iter().chain([path]).collect();
    let mut outputs = Outputs::new(&read);
    let svg_out = reserve(&mut outputs, svg)?;
    let plan = Plan::load(path)?;
    // The regions and range come from the scenario; a plan alone is trusted
    // for them only when no scenario is given (the older form), and says so.
    let (regions, ranges) = match scenario {
        Some(s) => {
            let s = load_scenario_at(s, None, c.altitude)?;
            made_for(path, &s, &plan)?;
            let terrain = s.terrain();
            // Each UAV's own range, from the scenario.
            let ranges = s.move_ranges(&plan);
            (
                terrain
                    .sites
                    .iter()
                    .map(|s| s.region.clone())
                    .collect::<Vec<_>>(),
                ranges,
            )
        }
        None => {
            console.note(&format!(
                "note: no scenario given; using the regions and sensing range that {} claims (give SCENARIO PLAN to use the scenario's)",
                path.display()
            ))?;
            let (terrain, ranges) = plan
                .claimed_barrier()
                .map_err(|e| anyhow!("{}: {e}", path.display()))?;
            (
                terrain.sites.into_iter().map(|s| s.region).collect(),
                ranges,
            )
        }
    };
    let formation = plan.formation();
    if formation.len() > MAX_POSITIONS {
        bail!(
            "{}: {} moves, more than the limit of {MAX_POSITIONS}",
            path.display(),
            formation.len()
        );
    }
    if let Some(i) = formation
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite()))
    {
        bail!(
            "{}: field `moves[{i}].to`: not a finite point",
            path.display()
        );
    }
    let radii: Vec<f64> = ranges.iter().copied().map(sensing_radius).collect();
    let reports: Vec<_> = regions
        .iter()
        .map(|region| cofre::barrier::intruders::simulate(region, &formation, &radii, paths, seed))
        .collect();
    let all_detected = reports.iter().all(|r| r.all_detected);
    if let Some(id) = svg_out {
        let mut drawn = Vec::new();
        let mut lines = vec![Caption::plain(format!(
            "{} UAVs, r = {} m, seed {seed}",
            formation.len(),
            cofre::plan::scenario::ranges_text(&ranges)
        ))];
        for (region, report) in regions.iter().zip(&reports) {
            for k in &report.kinds {
                drawn.extend(
                    k.undetected
                        .iter()
                        .map(|u| (u.clone(), PathStyle::Undetected)),
                );
                drawn.extend(
                    k.detected_sample
                        .iter()
                        .take(3)
                        .map(|d| (d.clone(), PathStyle::Detected)),
                );
                let missed = k.tried - k.detected;
                let prefix = if regions.len() > 1 {
                    format!("{}: ", region.id)
                } else {
                    String::new()
                };
                let text = format!(
                    "{prefix}{}: {missed} of {} undetected",
                    k.kind.name(),
                    k.tried
                );
                lines.push(if missed > 0 {
                    Caption::alarm(text)
                } else {
                    Caption::plain(text)
                });
            }
        }
        let rectangles = regions.iter().all(|r| r.extent().is_some());
        for text in [
            if rectangles {
                "I1 top to bottom, I2 left to right,"
            } else {
                "I1 straight across, I2 to a far side,"
            },
            "I3 turning, random: any side to another",
            "red: undetected (first few)",
            "grey: some detected ones",
        ] {
            lines.push(Caption::plain(text));
        }
        outputs.set(
            id,
            cofre::output::svg::render_barrier(
                &regions,
                &formation,
                &ranges,
                &drawn,
                "cofre intrude",
                &lines,
            )
            .into_bytes(),
        );
    }
    if json {
        let text = if reports.len() == 1 {
            serde_json::to_string_pretty(&reports[0])?
        } else {
            let per: Vec<serde_json::Value> = regions
                .iter()
                .zip(&reports)
                .map(|(r, rep)| serde_json::json!({"region": r.id, "report": rep}))
                .collect();
            serde_json::to_string_pretty(&serde_json::json!({
                "all_detected": all_detected,
                "regions": per,
            }))?
        };
        console.out(&(text + "\n"))?;
    } else {
        let mut text = String::new();
        for (region, report) in regions.iter().zip(&reports) {
            if regions.len() > 1 {
                text.push_str(&format!("region {}\n", region.id));
            }
            text.push_str(&format!(
                "{:<7} {:<40} {:>7} {:>9} {:>10}\n",
                "type", "", "tried", "detected", "undetected"
            ));
            for k in &report.kinds {
                text.push_str(&format!(
                    "{:<7} {:<40} {:>7} {:>9} {:>10}\n",
                    k.kind.name(),
                    k.kind.description_in(region),
                    k.tried,
                    k.detected,
                    k.tried - k.detected
                ));
                for u in k.undetected.iter().take(3) {
                    let points: Vec<String> = u
                        .iter()
                        .map(|p| format!("({:.1}, {:.1})", p[0], p[1]))
                        .collect();
                    text.push_str(&format!("        undetected: {}\n", points.join(" → ")));
                }
            }
        }
        text.push_str(if all_detected {
            "every path was detected\n"
        } else {
            "some paths got through undetected\n"
        });
        console.out(&text)?;
    }
    outputs.commit()?;
    Ok(Outcome::from_ok(all_detected))
}
