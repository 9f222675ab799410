//! `cofre view`: the page that plays a plan in time.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &ViewConfig) -> Result<Outcome> {
    let (scenario, plan_path, output) =
        (c.scenario.as_path(), c.plan.as_path(), c.output.as_deref());
    let mut read = inputs(scenario, &c.chain.bases);
    read.push(plan_path);
    let mut outputs = Outputs::new(&read);
    let id = reserve(&mut outputs, output)?;
    let scenario = load_scenario_at(scenario, c.layout, c.altitude)?;
    let plan = Plan::load(plan_path)?;
    let v = verify_on(&scenario, &plan, &c.chain)?;
    let page = cofre::output::viewer::render(&scenario, &plan, &v);
    deliver(console, &mut outputs, id, page)?;
    outputs.commit()?;
    if let Some(path) = output {
        console.note(&format!(
            "view: {} ({}; open it in a browser, or add #t=SECONDS to open at a time)",
            path.display(),
            if v.passed {
                "the plan verifies"
            } else {
                "the plan does NOT verify: the page shows why"
            }
        ))?;
    }
    Ok(Outcome::Success)
}
