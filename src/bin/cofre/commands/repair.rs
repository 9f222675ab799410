//! `cofre repair`: the barrier back after UAVs of a standing formation fail.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &RepairConfig) -> Result<Outcome> {
    let (scenario_path, base_path, base_paths, failed, output, svg) = (
        c.scenario.as_path(),
        c.plan.as_path(),
        &c.bases[..],
        &c.failed[..],
        c.output.as_deref(),
        c.svg.as_deref(),
    );
    let mut read = inputs(scenario_path, base_paths);
    read.push(base_path);
    let mut outputs = Outputs::new(&read);
    let plan_out = reserve(&mut outputs, output)?;
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_scenario_at(scenario_path, c.layout, c.altitude)?;
    let shown = base_path.display().to_string();
    let base = Plan::load(base_path)?;
    let bases = load_bases(base_paths)?;
    let repaired = match cofre::plan::repair::repair(&scenario, &base, &bases, failed) {
        Ok(r) => r,
        Err(e @ cofre::plan::repair::RepairError::Unrepairable { .. }) => {
            console.note(&format!("cannot repair: {e}"))?;
            return Ok(Outcome::Failed);
        }
        Err(
            e @ (cofre::plan::repair::RepairError::UnknownUav(_)
            | cofre::plan::repair::RepairError::NothingFailed),
        ) => bail!("{shown}: --failed: {e}"),
        Err(e) => bail!("{shown}: {e}"),
    };
    let plan = &repaired.plan;
    if let Some(id) = svg_out {
        let standing: Vec<Uav> = plan
            .repair
            .iter()
            .flat_map(|r| &r.formation)
            .map(|s| Uav::new(s.uav.clone(), s.at[0], s.at[1]))
            .collect();
        outputs.set(
            id,
            cofre::output::svg::render_fleet(&scenario, &standing, plan).into_bytes(),
        );
    }
    deliver(console, &mut outputs, plan_out, plan.to_json() + "\n")?;
    let how = match repaired.strategy {
        cofre::plan::repair::Strategy::Spares => "spares and survivors fill every position",
        cofre::plan::repair::Strategy::Shift => {
            "survivors shifted onto empty positions; some stay empty"
        }
        cofre::plan::repair::Strategy::Unneeded => "the barrier still certifies; nobody moves",
    };
    outputs.commit()?;
    console.note(&format!("{} ({how})", plan.summary_line()))?;
    Ok(Outcome::from_ok(plan.verified()))
}
