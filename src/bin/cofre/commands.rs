//! What each command does, over the library.

use crate::args::Config;
use anyhow::{Context, Result, bail};
use cofre::plan::{Plan, PlanPosition};
use cofre::potential_positions::PotentialPosition;
use cofre::scenario::Scenario;
use cofre::solvers::{Instance, Solver};
use cofre::validation::Validation;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The embedded demo scenario (a 1000 m square, r = 180 m, 16 UAVs).
const DEMO_SCENARIO: &str = include_str!("../../../data/demo-scenario.json");

/// How a command that did its job ended.
pub enum Outcome {
    /// Everything is as asked.
    Success,
    /// A plan was written, but it leaves positions empty.
    Incomplete,
}

impl Outcome {
    /// The process exit code.
    pub fn exit_code(self) -> ExitCode {
        match self {
            Outcome::Success => ExitCode::SUCCESS,
            Outcome::Incomplete => ExitCode::from(1),
        }
    }
}

/// Runs a validated command.
pub fn run(config: Config) -> Result<Outcome> {
    match config {
        Config::Plan {
            scenario,
            solver,
            output,
            svg,
        } => plan(&scenario, solver, output.as_deref(), svg.as_deref()),
        Config::Positions { scenario } => {
            let scenario = Scenario::load(&scenario)?;
            let positions = PlanPosition::list(&scenario.positions());
            println!("{}", serde_json::to_string_pretty(&positions)?);
            Ok(Outcome::Success)
        }
        Config::Generate { params, output } => {
            let scenario = cofre::generate::generate(&params)
                .map_err(|e| anyhow::anyhow!(with_flags(&e.to_string())))?;
            emit(output.as_deref(), &(scenario.to_json() + "\n"))?;
            Ok(Outcome::Success)
        }
        Config::Demo { out } => demo(&out),
    }
}

/// Names the command-line flag beside each scenario field in a message.
fn with_flags(message: &str) -> String {
    [
        ("`region.width`", "`region.width` (--width)"),
        ("`region.height`", "`region.height` (--height)"),
        ("`sensing_range`", "`sensing_range` (--range)"),
        ("`safety_distance`", "`safety_distance` (--safety-distance)"),
        ("`speed`", "`speed` (--speed)"),
        ("`uavs`", "`uavs` (--uavs)"),
    ]
    .iter()
    .fold(message.to_string(), |m, (field, flagged)| {
        m.replace(field, flagged)
    })
}

/// Fails unless the folder `path` would be written into exists.
fn check_writable(path: &Path) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        bail!(
            "{}: folder {} does not exist",
            path.display(),
            dir.display()
        );
    }
    Ok(())
}

/// Writes `text` to `path` atomically, or prints it when `path` is `None`.
fn emit(path: Option<&Path>, text: &str) -> Result<()> {
    match path {
        Some(p) => {
            check_writable(p)?;
            cofre::io::write_atomic(p, text.as_bytes())
                .with_context(|| format!("{}: cannot write", p.display()))
        }
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

fn solve(scenario: &Scenario, positions: &[PotentialPosition], solver: Solver) -> Result<Plan> {
    let starts = scenario.starts();
    let instance = Instance {
        region: scenario.region,
        starts: &starts,
        positions,
    };
    let assignment = solver.solve(&instance)?;
    Ok(Plan::new(scenario, positions, solver.name(), &assignment))
}

fn plan(path: &Path, solver: Solver, output: Option<&Path>, svg: Option<&Path>) -> Result<Outcome> {
    for p in output.iter().chain(svg.iter()) {
        check_writable(p)?;
    }
    let scenario = Scenario::load(path)?;
    let positions = scenario.positions();
    let started = Instant::now();
    let plan = solve(&scenario, &positions, solver)?;
    let seconds = started.elapsed().as_secs_f64();
    if let Some(svg) = svg {
        emit(Some(svg), &cofre::svg::render(&scenario, &plan))?;
    }
    emit(output, &(plan.to_json() + "\n"))?;
    eprintln!("{} (solved in {seconds:.3} s)", plan.summary_line());
    Ok(if plan.summary.complete {
        Outcome::Success
    } else {
        Outcome::Incomplete
    })
}

fn demo(out: &Path) -> Result<Outcome> {
    let scenario = Scenario::from_json(DEMO_SCENARIO).map_err(anyhow::Error::msg)?;
    scenario.check().context("embedded demo scenario")?;
    std::fs::create_dir_all(out)
        .with_context(|| format!("{}: cannot create folder", out.display()))?;
    let file = |name: &str| -> PathBuf { out.join(name) };
    emit(Some(&file("scenario.json")), &(scenario.to_json() + "\n"))?;
    let positions = scenario.positions();
    println!(
        "cofre demo: {} × {} m region, r = {} m, {} potential positions, {} UAVs",
        scenario.region.width,
        scenario.region.height,
        scenario.sensing_range,
        positions.len(),
        scenario.uavs.len()
    );
    println!();
    println!(
        "{:<10} {:>14} {:>12} {:>9} {:>9} {:>10} {:>8} {:>10}",
        "solver",
        "total dist m",
        "max dist m",
        "crossings",
        "touching",
        "unassigned",
        "unfilled",
        "time ms"
    );
    for solver in Solver::ALL {
        let started = Instant::now();
        let plan = match solve(&scenario, &positions, solver) {
            Ok(plan) => plan,
            Err(e) => {
                println!("{:<10} (not run: {e})", solver.name());
                continue;
            }
        };
        let ms = started.elapsed().as_secs_f64() * 1e3;
        let s = &plan.summary;
        println!(
            "{:<10} {:>14.1} {:>12.1} {:>9} {:>9} {:>10} {:>8} {:>10.3}",
            solver.name(),
            s.total_distance,
            s.max_distance,
            s.crossings,
            s.touching,
            plan.unassigned.len(),
            plan.unfilled.len(),
            ms
        );
        emit(
            Some(&file(&format!("plan-{}.json", solver.name()))),
            &(plan.to_json() + "\n"),
        )?;
        emit(
            Some(&file(&format!("plan-{}.svg", solver.name()))),
            &cofre::svg::render(&scenario, &plan),
        )?;
    }
    println!();
    println!(
        "wrote the scenario, plans and pictures to {}/",
        out.display()
    );
    Ok(Outcome::Success)
}
