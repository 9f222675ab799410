//! What each command does, over the library.

use crate::args::Config;
use anyhow::{Context, Result, bail};
use cofre::barrier::potential_positions::PotentialPosition;
use cofre::geometry::Point;
use cofre::output::svg::PathStyle;
use cofre::plan::scenario::Scenario;
use cofre::plan::verify::{Check, Status};
use cofre::plan::{Plan, PlanPosition, Timing};
use cofre::solvers::Solver;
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
            failures,
        } => verify(&scenario, &plan, json, failures),
        Config::Certify {
            scenario,
            input,
            json,
            svg,
        } => certify(&scenario, &input, json, svg.as_deref()),
        Config::Intrude {
            plan,
            paths,
            seed,
            svg,
            json,
        } => intrude(&plan, paths, seed, svg.as_deref(), json),
        Config::Repair {
            scenario,
            plan,
            failed,
            output,
            svg,
        } => repair(&scenario, &plan, &failed, output.as_deref(), svg.as_deref()),
        Config::Experiment {
            config,
            overrides,
            quick,
            out,
            threads,
        } => experiment(config.as_deref(), &overrides, quick, &out, threads),
        Config::Positions { scenario } => {
            let scenario = Scenario::load(&scenario)?;
            let positions = PlanPosition::list(&scenario.positions());
            println!("{}", serde_json::to_string_pretty(&positions)?);
            Ok(Outcome::Success)
        }
        Config::Generate { params, output } => {
            let scenario = cofre::plan::generate::generate(&params)
                .map_err(|e| anyhow::anyhow!(with_flags(&e.to_string())))?;
            emit(output.as_deref(), &(scenario.to_json() + "\n"))?;
            Ok(Outcome::Success)
        }
        Config::Demo { out } => demo(&out),
    }
}

/// `message` with each `(from, to)` replacement made, in order.
fn replace_all(message: &str, pairs: &[(&str, &str)]) -> String {
    pairs
        .iter()
        .fold(message.to_string(), |m, (from, to)| m.replace(from, to))
}

/// Names the command-line flag beside each scenario field in a message.
fn with_flags(message: &str) -> String {
    replace_all(
        message,
        &[
            ("`region.width`", "`region.width` (--width)"),
            ("`region.height`", "`region.height` (--height)"),
            ("`sensing_range`", "`sensing_range` (--range)"),
            ("`safety_distance`", "`safety_distance` (--safety-distance)"),
            ("`speed`", "`speed` (--speed)"),
            ("`uavs`", "`uavs` (--uavs)"),
        ],
    )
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
            cofre::output::io::write_atomic(p, text.as_bytes())
                .with_context(|| format!("{}: cannot write", p.display()))
        }
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// Solves, builds the plan with `timing`, verifies it and repairs its timing
/// when UAVs come too close ([`Plan::solve`]).
fn solve(
    scenario: &Scenario,
    positions: &[PotentialPosition],
    solver: Solver,
    timing: Timing,
) -> Result<Plan> {
    Ok(Plan::solve(scenario, positions, solver, timing)?.0)
}

/// Reads a plan file, naming the file in every error.
fn load_plan(path: &Path) -> Result<Plan> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("{shown}: cannot read"))?;
    plan_from_text(&shown, &text)
}

fn plan_from_text(shown: &str, text: &str) -> Result<Plan> {
    let plan: Plan =
        cofre::plan::scenario::parse_json(text).map_err(|e| anyhow::anyhow!("{shown}: {e}"))?;
    if plan.format != cofre::plan::PLAN_FORMAT {
        bail!(
            "{shown}: field `format`: expected \"{}\", got \"{}\"",
            cofre::plan::PLAN_FORMAT,
            plan.format
        );
    }
    Ok(plan)
}

/// The formation with UAV ids, as the failure analysis takes it.
fn named_formation(plan: &Plan) -> Vec<(String, Point)> {
    plan.moves
        .iter()
        .map(|m| (m.uav.clone(), Point::new(m.to[0], m.to[1])))
        .collect()
}

fn sensing_radius(scenario: &Scenario) -> f64 {
    scenario.sensing_range * (1.0 + cofre::barrier::certificate::SENSING_TOLERANCE)
}

fn verify(scenario: &Path, plan: &Path, json: bool, failures: Option<usize>) -> Result<Outcome> {
    let scenario = Scenario::load(scenario)?;
    let plan = load_plan(plan)?;
    let mut v = cofre::plan::verify::verify(&scenario, &plan);
    if let Some(k) = failures {
        let report = cofre::barrier::failures::failure_tolerance(
            &scenario.region,
            &named_formation(&plan),
            sensing_radius(&scenario),
            k,
        )?;
        v.checks.push(Check {
            name: "failures",
            status: Status::Info,
            detail: failures_detail(&report),
        });
        v.failures = Some(report);
    }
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

/// `K = 1: 2 of 16 UAVs are critical (u1, u9); …`
fn failures_detail(r: &cofre::barrier::failures::FailureReport) -> String {
    if !r.intact {
        return "the whole formation does not certify, so every loss leaves it open".into();
    }
    let list = |items: &[String]| cofre::plan::verify::abbreviate(items, 8);
    let mut text = if r.critical.is_empty() {
        format!("no single loss among {} UAVs breaks the barrier", r.uavs)
    } else {
        format!(
            "{} of {} UAVs are critical alone ({})",
            r.critical.len(),
            r.uavs,
            list(&r.critical)
        )
    };
    if r.k == 2 {
        let pairs: Vec<String> = r
            .critical_pairs
            .iter()
            .map(|[a, b]| format!("{a}+{b}"))
            .collect();
        text.push_str(&if pairs.is_empty() {
            "; no pair of the others breaks it".to_string()
        } else {
            format!(
                "; {} pairs of the others break it together ({})",
                pairs.len(),
                list(&pairs)
            )
        });
    }
    format!("K = {}: {text}; {} failure sets decided", r.k, r.tested)
}

fn certify(scenario: &Path, input: &Path, json: bool, svg: Option<&Path>) -> Result<Outcome> {
    if let Some(p) = svg {
        check_writable(p)?;
    }
    let scenario = Scenario::load(scenario)?;
    let shown = input.display().to_string();
    let text = std::fs::read_to_string(input).with_context(|| format!("{shown}: cannot read"))?;
    let disks: Vec<Point> = if text.trim_start().starts_with('[') {
        let points: Vec<[f64; 2]> = cofre::plan::scenario::parse_json(&text)
            .map_err(|e| anyhow::anyhow!("{shown}: expected an array of [x, y] points: {e}"))?;
        points.iter().map(|p| Point::new(p[0], p[1])).collect()
    } else {
        plan_from_text(&shown, &text)?.formation()
    };
    let radius = sensing_radius(&scenario);
    let c = cofre::barrier::certificate::certify(&scenario.region, &disks, radius)
        .map_err(|e| anyhow::anyhow!("{shown}: {e}"))?;
    if let Some(p) = svg {
        let paths: Vec<(Vec<[f64; 2]>, PathStyle)> = c
            .witness
            .iter()
            .map(|w| (w.path.clone(), PathStyle::Witness))
            .collect();
        let lines = vec![
            format!(
                "{} sensing disks, r = {} m",
                disks.len(),
                scenario.sensing_range
            ),
            if c.certified {
                "certified: no path crosses unseen".to_string()
            } else {
                "NOT certified: a path gets through".to_string()
            },
            format!("free boundary stretches: {}", c.free_arcs.len()),
            match &c.witness {
                Some(w) => format!("witness (red): {} → {}", w.from.name(), w.to.name()),
                None => String::new(),
            },
        ];
        emit(
            Some(p),
            &cofre::output::svg::render_barrier(
                &scenario.region,
                &disks,
                scenario.sensing_range,
                &paths,
                "cofre certify",
                &lines,
            ),
        )?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&c)?);
    } else {
        println!(
            "{}: {}",
            if c.certified {
                "certified"
            } else {
                "NOT certified"
            },
            cofre::barrier::certificate::describe(&c, disks.len())
        );
    }
    Ok(if c.certified {
        Outcome::Success
    } else {
        Outcome::Failed
    })
}

fn intrude(
    path: &Path,
    paths: usize,
    seed: u64,
    svg: Option<&Path>,
    json: bool,
) -> Result<Outcome> {
    if let Some(p) = svg {
        check_writable(p)?;
    }
    let plan = load_plan(path)?;
    let formation = plan.formation();
    let report = cofre::barrier::intruders::simulate(
        &plan.region,
        &formation,
        plan.sensing_radius(),
        paths,
        seed,
    );
    if let Some(p) = svg {
        let mut drawn = Vec::new();
        let mut lines = vec![format!(
            "{} UAVs, r = {} m, seed {seed}",
            formation.len(),
            plan.sensing_range
        )];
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
            lines.push(format!(
                "{}: {} of {} undetected",
                k.kind.name(),
                k.tried - k.detected,
                k.tried
            ));
        }
        lines.push("I1 top to bottom, I2 left to right,".into());
        lines.push("I3 turning, random: any side to another".into());
        lines.push("red: undetected (first few)".into());
        lines.push("grey: some detected ones".into());
        emit(
            Some(p),
            &cofre::output::svg::render_barrier(
                &plan.region,
                &formation,
                plan.sensing_range,
                &drawn,
                "cofre intrude",
                &lines,
            ),
        )?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "{:<7} {:<40} {:>7} {:>9} {:>10}",
            "type", "", "tried", "detected", "undetected"
        );
        for k in &report.kinds {
            println!(
                "{:<7} {:<40} {:>7} {:>9} {:>10}",
                k.kind.name(),
                k.kind.description(),
                k.tried,
                k.detected,
                k.tried - k.detected
            );
            for u in k.undetected.iter().take(3) {
                let points: Vec<String> = u
                    .iter()
                    .map(|p| format!("({:.1}, {:.1})", p[0], p[1]))
                    .collect();
                println!("        undetected: {}", points.join(" → "));
            }
        }
        println!(
            "{}",
            if report.all_detected {
                "every path was detected"
            } else {
                "some paths got through undetected"
            }
        );
    }
    Ok(if report.all_detected {
        Outcome::Success
    } else {
        Outcome::Failed
    })
}

fn repair(
    scenario: &Path,
    base: &Path,
    failed: &[String],
    output: Option<&Path>,
    svg: Option<&Path>,
) -> Result<Outcome> {
    for p in output.iter().chain(svg.iter()) {
        check_writable(p)?;
    }
    let scenario = Scenario::load(scenario)?;
    let shown = base.display().to_string();
    let base = load_plan(base)?;
    let repaired = match cofre::plan::repair::repair(&scenario, &base, failed) {
        Ok(r) => r,
        Err(e @ cofre::plan::repair::RepairError::Unrepairable { .. }) => {
            eprintln!("cannot repair: {e}");
            return Ok(Outcome::Failed);
        }
        Err(e) => bail!("{shown}: {e}"),
    };
    let plan = &repaired.plan;
    if let Some(p) = svg {
        let standing = cofre::plan::repair::starting_scenario(&scenario, plan)?;
        emit(Some(p), &cofre::output::svg::render(&standing, plan))?;
    }
    emit(output, &(plan.to_json() + "\n"))?;
    let how = match repaired.strategy {
        cofre::plan::repair::Strategy::Spares => "spares and survivors fill every position",
        cofre::plan::repair::Strategy::Shift => {
            "survivors shifted onto empty positions; some stay empty"
        }
        cofre::plan::repair::Strategy::Unneeded => "the barrier still certifies; nobody moves",
    };
    eprintln!("{} ({how})", plan.summary_line());
    let verified = plan
        .verification
        .as_ref()
        .and_then(|v| v.get("passed"))
        .and_then(serde_json::Value::as_bool)
        .unwrap_or(false);
    Ok(if verified {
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
        emit(Some(svg), &cofre::output::svg::render(&scenario, &plan))?;
    }
    emit(output, &(plan.to_json() + "\n"))?;
    eprintln!("{} (solved in {seconds:.3} s)", plan.summary_line());
    Ok(if plan.summary.complete && plan.summary.safe {
        Outcome::Success
    } else {
        Outcome::Failed
    })
}

/// Names the command-line flag for a sweep key in a message.
fn with_sweep_flags(message: &str) -> String {
    replace_all(
        message,
        &[
            ("`sides`", "--sides"),
            ("`aspect_ratios`", "--aspect-ratios"),
            ("`sensing_ranges`", "--sensing-ranges"),
            ("`fleet_factors`", "--fleet-factors"),
            ("`safety_distances`", "--safety-distances"),
            ("`speed`", "--speed"),
            ("`solvers`", "--solvers"),
            ("`timings`", "--timings"),
            ("`seeds`", "--seeds"),
            ("`first_seed`", "--first-seed"),
        ],
    )
}

fn experiment(
    config: Option<&Path>,
    overrides: &cofre::experiment::config::Overrides,
    quick: bool,
    out: &Path,
    threads: Option<usize>,
) -> Result<Outcome> {
    use cofre::experiment::{self, Sweep};
    use std::io::IsTerminal;
    let mut sweep = if quick {
        Sweep::quick()
    } else {
        Sweep::default_sweep()
    };
    if let Some(file) = config {
        let shown = file.display();
        let text =
            std::fs::read_to_string(file).with_context(|| format!("{shown}: cannot read"))?;
        let o = Sweep::parse_overrides(&text).map_err(|e| anyhow::anyhow!("{shown}: {e}"))?;
        sweep = sweep
            .with(&o)
            .map_err(|e| anyhow::anyhow!("{shown}: {e}"))?;
    }
    sweep = sweep
        .with(overrides)
        .map_err(|e| anyhow::anyhow!("{}", with_sweep_flags(&e.to_string())))?;
    if out.exists() && !out.is_dir() {
        bail!("--out {}: exists and is not a folder", out.display());
    }
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty())
        && !parent.is_dir()
    {
        bail!(
            "--out {}: folder {} does not exist",
            out.display(),
            parent.display()
        );
    }

    let total = experiment::jobs(&sweep).len();
    eprintln!(
        "experiment: {total} instances × {} solver runs",
        experiment::runs(&sweep).len()
    );
    let started = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let bar = terminal.then(|| {
        let bar = indicatif::ProgressBar::new(total as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} instances, {elapsed} elapsed, about {eta} left",
            )
            .expect("a valid template"),
        );
        bar
    });
    let last_line = std::sync::Mutex::new(0usize);
    let progress = |done: usize, total: usize| {
        if let Some(bar) = &bar {
            bar.set_position(done as u64);
            return;
        }
        // Plain lines, about every tenth of the way.
        let mut last = last_line.lock().expect("progress lock");
        if done == total || done * 10 / total.max(1) > *last * 10 / total.max(1) {
            *last = done;
            let elapsed = started.elapsed().as_secs_f64();
            let left = elapsed / done as f64 * (total - done) as f64;
            eprintln!(
                "experiment: {done}/{total} instances ({}%), {elapsed:.1} s elapsed, about {left:.0} s left",
                100 * done / total.max(1)
            );
        }
    };
    let rows = match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("cannot start worker threads")?
            .install(|| experiment::run(&sweep, &progress)),
        None => experiment::run(&sweep, &progress),
    };
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }

    std::fs::create_dir_all(out)
        .with_context(|| format!("{}: cannot create folder", out.display()))?;
    let command = std::env::args()
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect::<Vec<_>>()
        .join(" ");
    let command = command.replacen(
        &std::env::args().next().unwrap_or_default(),
        "cargo run --release --",
        1,
    );
    let write = |name: &str, text: &str| -> Result<()> {
        let path = out.join(name);
        cofre::output::io::write_atomic(&path, text.as_bytes())
            .with_context(|| format!("{}: cannot write", path.display()))
    };
    write("results.csv", &experiment::csv::to_csv(&rows))?;
    write(
        "summary.md",
        &experiment::summary::markdown(&sweep, &rows, &command),
    )?;
    for (name, chart) in experiment::summary::charts(&sweep, &rows) {
        write(name, &chart.to_svg())?;
    }
    let errors = rows
        .iter()
        .filter(|r| matches!(r.outcome, experiment::Outcome::Error(_)))
        .count();
    eprintln!(
        "experiment: {} rows in {:.1} s; wrote results.csv, summary.md and plots to {}/{}",
        rows.len(),
        started.elapsed().as_secs_f64(),
        out.display(),
        if errors > 0 {
            format!(" — {errors} rows failed (see the status column)")
        } else {
            String::new()
        }
    );
    Ok(if errors == 0 {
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
        "{:<10} {:>13} {:>11} {:>9} {:>8} {:>10} {:>8} {:>9} {:>7} {:>5} {:>9} {:>9}",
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
            "{:<10} {:>13.1} {:>11.1} {:>9} {:>8} {:>10} {:>8} {:>9.2} {:>7} {:>5} {:>9} {:>9.3}",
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
        );
        emit(
            Some(&file(&format!("plan-{}.json", solver.name()))),
            &(plan.to_json() + "\n"),
        )?;
        emit(
            Some(&file(&format!("plan-{}.svg", solver.name()))),
            &cofre::output::svg::render(&scenario, &plan),
        )?;
    }
    println!();
    println!(
        "wrote the scenario, plans and pictures to {}/",
        out.display()
    );
    Ok(Outcome::Success)
}
