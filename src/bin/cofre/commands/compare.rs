//! `cofre plan --solver all` and the demo's table: every solver on one
//! scenario, side by side.

use super::*;

/// Plans `scenario` with every solver (each with its own timing model
/// unless `timing` is given; `capt` always flies synchronized), and
/// returns the comparison table (the header and one row per solver; a
/// solver that refuses the scenario gets its reason instead) and the plans
/// made.
pub(super) fn table(
    scenario: &Scenario,
    timing: Option<cofre::solvers::Timing>,
    deconflict: pipeline::DeconflictOptions,
) -> (String, Vec<(Solver, Plan)>) {
    let mut table = format!(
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
    );
    let mut plans = Vec::new();
    for solver in Solver::VARIANTS.iter().copied() {
        let started = Instant::now();
        let mut planner = Planner::new(scenario).solver(solver).deconflict(deconflict);
        if let Some(t) = timing
            && solver.timing().is_none()
        {
            planner = planner.timing(t);
        }
        let plan = match planner.plan() {
            Ok(p) => p.plan,
            Err(e) => {
                table.push_str(&format!("{:<10} (not run: {e})\n", solver.name()));
                continue;
            }
        };
        let ms = started.elapsed().as_secs_f64() * 1e3;
        let s = &plan.summary;
        table.push_str(&format!(
            "{:<10} {:>13.1} {:>11.1} {:>9} {:>8} {:>10} {:>8} {:>9} {:>7} {:>5} {:>9} {:>9.3}\n",
            solver.name(),
            s.total_distance,
            s.max_distance,
            s.crossings,
            s.touching,
            plan.unassigned.len(),
            plan.unfilled.len(),
            // One UAV has no closest pair.
            s.min_separation.map_or("-".into(), |m| format!("{m:.2}")),
            s.delayed,
            if s.safe { "yes" } else { "NO" },
            if s.certified { "yes" } else { "NO" },
            ms
        ));
        plans.push((solver, plan));
    }
    (table, plans)
}

/// Runs `cofre plan --solver all`: the table on standard output; with
/// `-o DIR`, `plan-SOLVER.json` and `plan-SOLVER.svg` for every solver that
/// ran, in `DIR` (made if missing). Exit 0 when some plan is complete,
/// safe and certified.
pub(super) fn run(console: &Console, c: &CompareConfig) -> Result<Outcome> {
    let path = c.scenario.as_path();
    let scenario = load_scenario_at(path, c.layout, c.altitude)?;
    note_defaulted_layouts(console, &scenario)?;
    let (table, plans) = table(&scenario, c.timing, c.deconflict);
    let good = plans.iter().any(|(_, p)| {
        let s = &p.summary;
        s.complete && s.safe && s.certified && p.verified()
    });
    let Some(out) = c.out.as_deref() else {
        console.out(&table)?;
        super::plan::note_frame(console, &scenario)?;
        return Ok(Outcome::from_ok(good));
    };
    in_new_folder(out, || {
        let mut outputs = Outputs::new(&[path]);
        for (solver, plan) in &plans {
            let id = outputs.reserve(&out.join(format!("plan-{}.json", solver.name())))?;
            outputs.set(id, (plan.to_json() + "\n").into_bytes());
            let id = outputs.reserve(&out.join(format!("plan-{}.svg", solver.name())))?;
            outputs.set(id, cofre::output::svg::render(&scenario, plan).into_bytes());
        }
        outputs.commit()?;
        console.out(&format!(
            "{table}\nwrote {} plans and their pictures to {}/\n",
            plans.len(),
            out.display()
        ))?;
        super::plan::note_frame(console, &scenario)?;
        Ok(Outcome::from_ok(good))
    })
}
