//! `cofre plan`: a scenario planned, verified, deconflicted and written.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &PlanConfig) -> Result<Outcome> {
    let (path, output, svg) = (c.scenario.as_path(), c.output.as_deref(), c.svg.as_deref());
    let (solver, timing, deconflict) = (c.solver, c.timing, c.deconflict);
    let mut outputs = Outputs::new(&[path]);
    let plan_out = reserve(&mut outputs, output)?;
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_scenario_at(path, c.layout, c.altitude)?;
    note_defaulted_layouts(console, &scenario)?;
    let started = Instant::now();
    let planned = pipeline::Planner::new(&scenario)
        .solver(solver)
        .timing(timing)
        .deconflict(deconflict)
        .plan()
        .map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let seconds = started.elapsed().as_secs_f64();
    let plan = &planned.plan;
    if let Some(id) = svg_out {
        outputs.set(id, cofre::output::svg::render(&scenario, plan).into_bytes());
    }
    deliver(console, &mut outputs, plan_out, plan.to_json() + "\n")?;
    // The files first: a summary is only printed for a run that wrote them.
    outputs.commit()?;
    console.note(&format!(
        "{} (solved in {:.3} s, planned in {seconds:.3} s)",
        plan.summary_line(),
        planned.solve_seconds
    ))?;
    note_frame(console, &scenario)?;
    // A plan is a success only when it forms the barrier: every position
    // filled, every pair apart, the formation certified, and every check
    // of its verification passed.
    let s = &plan.summary;
    Ok(Outcome::from_ok(
        s.complete && s.safe && s.certified && plan.verified(),
    ))
}

/// Names the frame's origin in degrees, for a scenario drawn on a map:
/// swapped coordinates put a field on another continent, and this shows it
/// at once.
pub(super) fn note_frame(console: &Console, scenario: &Scenario) -> Result<()> {
    if let Some(frame) = scenario.frame() {
        console.note(&format!(
            "frame: the plan's (0, 0) is lon {:.6}, lat {:.6}; x is metres east, y metres north",
            frame.longitude, frame.latitude
        ))?;
    }
    Ok(())
}
