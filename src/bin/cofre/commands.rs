//! What each command does, over the library.

use crate::args::Config;
use anyhow::{Context, Result, bail};
use cofre::plan::{Plan, PlanPosition, Timing};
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
    /// A plan was written, but it leaves positions empty or is unsafe; or a
    /// verified plan failed a check.
    Failed,
}

impl Outcome {
    /// The process exit code.
    pub fn exit_code(self) -> ExitCode {
        match self {
            Outcome::Success => ExitCode::SUCCESS,
            Outcome::Failed => ExitCode::from(1),
        }
    }
}

/// Runs a validated command.
pub fn run(config: Config) -> Result<Outcome> {
    match config {
        Config::Plan {
            scenario,
            solver,
            timing,
            output,
            svg,
        } => plan(&scenario, solver, timing, output.as_deref(), svg.as_deref()),
        Config::Verify {
            scenario,
            plan,
            json,
        } => verify(&scenario, &plan, json),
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

/// Solves, builds the plan with `timing`, verifies it and repairs its timing
/// when UAVs come too close.
fn solve(
    scenario: &Scenario,
    positions: &[PotentialPosition],
    solver: Solver,
    timing: Timing,
) -> Result<Plan> {
    let starts = scenario.starts();
    let instance = Instance {
        region: scenario.region,
        starts: &starts,
        positions,
    };
    let assignment = solver.solve(&instance)?;
    let mut plan = Plan::new(scenario, positions, solver.name(), &assignment, timing);
    plan.verify_and_repair(scenario);
    if solver == Solver::Capt {
        let flying: Vec<cofre::geometry::Point> = plan
            .moves
            .iter()
            .map(|m| cofre::geometry::Point::new(m.from[0], m.from[1]))
            .collect();
        let goals: Vec<cofre::geometry::Point> = positions.iter().map(|p| p.point).collect();
        plan.summary.capt_guarantee = Some(cofre::solvers::capt::capt_condition(
            &flying,
            &goals,
            scenario.safety_distance,
        ));
    }
    Ok(plan)
}

fn verify(scenario: &Path, plan: &Path, json: bool) -> Result<Outcome> {
    let scenario = Scenario::load(scenario)?;
    let shown = plan.display().to_string();
    let text = std::fs::read_to_string(plan).with_context(|| format!("{shown}: cannot read"))?;
    let plan: Plan =
        cofre::scenario::parse_json(&text).map_err(|e| anyhow::anyhow!("{shown}: {e}"))?;
    if plan.format != cofre::plan::PLAN_FORMAT {
        bail!(
            "{shown}: field `format`: expected \"{}\", got \"{}\"",
            cofre::plan::PLAN_FORMAT,
            plan.format
        );
    }
    let v = cofre::verify::verify(&scenario, &plan);
    if json {
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!("{}", v.report());
    }
    Ok(if v.passed {
        Outcome::Success
    } else {
        Outcome::Failed
    })
}

fn plan(
    path: &Path,
    solver: Solver,
    timing: Timing,
    output: Option<&Path>,
    svg: Option<&Path>,
) -> Result<Outcome> {
    for p in output.iter().chain(svg.iter()) {
        check_writable(p)?;
    }
    let scenario = Scenario::load(path)?;
    let positions = scenario.positions();
    let started = Instant::now();
    let plan = solve(&scenario, &positions, solver, timing)?;
    let seconds = started.elapsed().as_secs_f64();
    if let Some(svg) = svg {
        emit(Some(svg), &cofre::svg::render(&scenario, &plan))?;
    }
    emit(output, &(plan.to_json() + "\n"))?;
    eprintln!("{} (solved in {seconds:.3} s)", plan.summary_line());
    Ok(if plan.summary.complete && plan.summary.safe {
        Outcome::Success
    } else {
        Outcome::Failed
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
        "{:<10} {:>13} {:>11} {:>9} {:>8} {:>10} {:>8} {:>9} {:>7} {:>5} {:>9}",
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
        "time ms"
    );
    for solver in Solver::ALL {
        let started = Instant::now();
        let timing = solver.timing().unwrap_or(Timing::SameSpeed);
        let plan = match solve(&scenario, &positions, solver, timing) {
            Ok(plan) => plan,
            Err(e) => {
                println!("{:<10} (not run: {e})", solver.name());
                continue;
            }
        };
        let ms = started.elapsed().as_secs_f64() * 1e3;
        let s = &plan.summary;
        println!(
            "{:<10} {:>13.1} {:>11.1} {:>9} {:>8} {:>10} {:>8} {:>9.2} {:>7} {:>5} {:>9.3}",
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
