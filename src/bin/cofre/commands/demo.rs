//! `cofre demo`: every solver on the embedded scenario like the paper's Fig. 4.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &DemoConfig) -> Result<Outcome> {
    let out = c.out.as_path();
    let scenario =
        Scenario::new(ScenarioFile::from_json(DEMO_SCENARIO)?).context("embedded demo scenario")?;
    in_new_folder(out, || demo_into(console, &scenario, out))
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
    let (rows, plans) = super::compare::table(scenario, None, Default::default());
    table.push_str(&rows);
    for (solver, plan) in &plans {
        put(
            &mut outputs,
            &format!("plan-{}.json", solver.name()),
            plan.to_json() + "\n",
        )?;
        put(
            &mut outputs,
            &format!("plan-{}.svg", solver.name()),
            cofre::output::svg::render(scenario, plan),
        )?;
        if *solver == Solver::Optimal {
            let v = cofre::plan::verify::verify(scenario, plan, &[]);
            put(
                &mut outputs,
                "optimal.html",
                cofre::output::viewer::render(scenario, plan, &v),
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
