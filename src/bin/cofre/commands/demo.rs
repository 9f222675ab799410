//! `cofre demo`: every solver on the embedded scenario like the paper's Fig. 4.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &DemoConfig) -> Result<Outcome> {
    let out = c.out.as_path();
    let scenario =
        Scenario::new(ScenarioFile::from_json(DEMO_SCENARIO)?).context("embedded demo scenario")?;
    // The folders this run creates, deepest first, to take away again if
    // it fails (only while empty: nothing of anyone else's is removed).
    let created: Vec<PathBuf> = out
        .ancestors()
        .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
        .map(Path::to_path_buf)
        .collect();
    let remove_created = || {
        for dir in &created {
            let _ = std::fs::remove_dir(dir);
        }
    };
    if let Err(e) = std::fs::create_dir_all(out) {
        remove_created();
        return Err(e).with_context(|| format!("{}: cannot create folder", out.display()));
    }
    for dir in &created {
        crate::io::record_created_folder(dir);
    }
    let result = demo_into(console, &scenario, out);
    if result.is_err() {
        remove_created();
    }
    result
}

fn demo_into(console: &Console, scenario: &Scenario, out: &Path) -> Result<Outcome> {
    let mut outputs = Outputs::new(&[]);
    let put = |outputs: &mut Outputs, name: &str, text: String| -> Result<()> {
        let id = outputs.reserve(&out.join(name))?;
        outputs.set(id, text.into_bytes());
        Ok(())
    };
    put(&mut outputs, "scenario.json", scenario.to_json() + "\n")?;
    let positions = scenario.positions();
    let (w, h) = scenario
        .file()
        .region
        .as_ref()
        .and_then(|o| o.width.zip(o.height))
        .unwrap_or_default();
    let mut table = format!(
        "cofre demo: {w} × {h} m region, r = {} m, {} potential positions, {} UAVs\n\n",
        scenario.sensing_range(),
        positions.len(),
        scenario.uavs().len()
    );
    table.push_str(&format!(
        "{:<10} {:>13} {:>11} {:>9} {:>8} {:>10} {:>8} {:>9} {:>7} {:>5} {:>9} {:>9}\n",
        "solver",
        "total dist m",
        "max dist m",
        "crossings",
        "touching",
        "unassigned",
        "unfilled",
        "min sep m",
        "delayed",
        "safe",
        "certified",
        "time ms"
    ));
    for solver in Solver::VARIANTS.iter().copied() {
        let started = Instant::now();
        // Each solver with its own timing model (`capt` flies synchronized).
        let plan = match Planner::new(scenario).solver(solver).plan() {
            Ok(p) => p.plan,
            Err(e) => {
                table.push_str(&format!("{:<10} (not run: {e})\n", solver.name()));
                continue;
            }
        };
        let ms = started.elapsed().as_secs_f64() * 1e3;
        let s = &plan.summary;
        table.push_str(&format!(
            "{:<10} {:>13.1} {:>11.1} {:>9} {:>8} {:>10} {:>8} {:>9.2} {:>7} {:>5} {:>9} {:>9.3}\n",
            solver.name(),
            s.total_distance,
            s.max_distance,
            s.crossings,
            s.touching,
            plan.unassigned.len(),
            plan.unfilled.len(),
            s.min_separation.unwrap_or(f64::NAN),
            s.delayed,
            if s.safe { "yes" } else { "NO" },
            if s.certified { "yes" } else { "NO" },
            ms
        ));
        put(
            &mut outputs,
            &format!("plan-{}.json", solver.name()),
            plan.to_json() + "\n",
        )?;
        put(
            &mut outputs,
            &format!("plan-{}.svg", solver.name()),
            cofre::output::svg::render(scenario, &plan),
        )?;
        if solver == Solver::Optimal {
            let v = cofre::plan::verify::verify(scenario, &plan, &[]);
            put(
                &mut outputs,
                "optimal.html",
                cofre::output::viewer::render(scenario, &plan, &v),
            )?;
        }
    }
    table.push_str(&format!(
        "\nwrote the scenario, plans and pictures to {}/ (open optimal.html to watch the optimal plan fly)\n",
        out.display()
    ));
    console.out(&table)?;
    outputs.commit()?;
    Ok(Outcome::Success)
}

/// The embedded demo scenario (a 1000 m square, r = 180 m, 16 UAVs).
const DEMO_SCENARIO: &str = include_str!("../../../../data/demo-scenario.json");
