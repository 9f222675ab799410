//! What each command does, over the library.
//!
//! Every command follows one order: reserve its output files (so that an
//! unwritable or clobbering target fails before any work), read its inputs,
//! compute, print to standard output and error, and only then commit the
//! files ([`Outputs::commit`]), all together. An error at any step exits 2
//! with no file of the run written.

use crate::args::{Config, ExportFlags, ExportTarget};
use anyhow::{Context, Result, anyhow, bail};
use cofre::barrier::disks::sensing_radius;
use cofre::barrier::layout::LayoutKind;
use cofre::geometry::Point;
use cofre::output::io::{OutputId, Outputs, StagedDir};
use cofre::output::svg::{Caption, PathStyle};
use cofre::plan::input::{parse_json, read_text};
use cofre::plan::pipeline::{self, Planner};
use cofre::plan::report::{Check, CheckName, Status};
use cofre::plan::scenario::{
    Altitude, AltitudeError, Loaded, MAX_POSITIONS, Scenario, ScenarioFile, Uav,
};
use cofre::plan::{Plan, PlanPosition};
use cofre::solvers::{Solver, Timing};
use cofre::validation::Validation;
use std::cell::Cell;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use strum::VariantArray;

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

    fn from_ok(ok: bool) -> Outcome {
        if ok {
            Outcome::Success
        } else {
            Outcome::Failed
        }
    }
}

/// Standard output and standard error. A closed pipe ends output quietly
/// (the reader has what it wanted, as with ripgrep); any other write
/// failure — a full disk, `/dev/full` — is an error (exit 2).
#[derive(Default)]
pub struct Console {
    out_closed: Cell<bool>,
    err_closed: Cell<bool>,
}

impl Console {
    fn write(closed: &Cell<bool>, mut stream: impl Write, what: &str, text: &str) -> Result<()> {
        if closed.get() {
            return Ok(());
        }
        match stream
            .write_all(text.as_bytes())
            .and_then(|()| stream.flush())
        {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                closed.set(true);
                Ok(())
            }
            Err(e) => Err(anyhow!("{what}: {e}")),
        }
    }

    /// Prints to standard output.
    ///
    /// # Errors
    /// A write error other than a closed pipe.
    pub fn out(&self, text: &str) -> Result<()> {
        Self::write(
            &self.out_closed,
            std::io::stdout().lock(),
            "standard output",
            text,
        )
    }

    /// Prints a line to standard error.
    pub fn note(&self, line: &str) -> Result<()> {
        Self::write(
            &self.err_closed,
            std::io::stderr().lock(),
            "standard error",
            &format!("{line}\n"),
        )
    }

    /// Prints the final error line, ignoring failure (there is no one left
    /// to tell).
    pub fn error(&self, line: &str) {
        let _ = self.note(line);
    }
}

/// Reserves an optional output.
fn reserve(outputs: &mut Outputs, path: Option<&Path>) -> Result<Option<OutputId>> {
    Ok(match path {
        Some(p) => Some(outputs.reserve(p)?),
        None => None,
    })
}

/// Puts `text` into the reserved output, or prints it when there is none.
fn deliver(
    console: &Console,
    outputs: &mut Outputs,
    id: Option<OutputId>,
    text: String,
) -> Result<()> {
    match id {
        Some(id) => {
            outputs.set(id, text.into_bytes());
            Ok(())
        }
        None => console.out(&text),
    }
}

/// Runs a validated command.
pub fn run(config: Config, console: &Console) -> Result<Outcome> {
    match config {
        Config::Plan {
            scenario,
            solver,
            timing,
            output,
            svg,
            layout,
            altitude,
            deconflict,
        } => plan(
            console,
            &scenario,
            (layout, altitude),
            (solver, timing, deconflict),
            output.as_deref(),
            svg.as_deref(),
        ),
        Config::Verify {
            scenario,
            plan,
            json,
            failures,
            bases,
            layout,
            altitude,
        } => verify(
            console,
            &scenario,
            (layout, altitude),
            &plan,
            &bases,
            json,
            failures,
        ),
        Config::Certify {
            scenario,
            input,
            json,
            svg,
            altitude,
        } => certify(console, (&scenario, altitude), &input, json, svg.as_deref()),
        Config::Intrude {
            scenario,
            plan,
            paths,
            seed,
            svg,
            json,
            altitude,
        } => intrude(
            console,
            (scenario.as_deref(), altitude),
            &plan,
            paths,
            seed,
            svg.as_deref(),
            json,
        ),
        Config::Repair {
            scenario,
            plan,
            failed,
            bases,
            output,
            svg,
            layout,
            altitude,
        } => repair(
            console,
            &scenario,
            (layout, altitude),
            &plan,
            &bases,
            &failed,
            output.as_deref(),
            svg.as_deref(),
        ),
        Config::Experiment {
            config,
            overrides,
            quick,
            out,
            threads,
            shard,
            merge,
        } => {
            if merge.is_empty() {
                experiment(
                    console,
                    config.as_deref(),
                    &overrides,
                    quick,
                    &out,
                    (threads, shard),
                )
            } else {
                merge_experiments(console, &merge, &out)
            }
        }
        Config::Positions { scenario, layout } => {
            let scenario = load_scenario(&scenario, layout)?;
            let field = scenario.field();
            let positions = PlanPosition::list(field, &scenario.positions());
            console.out(&(serde_json::to_string_pretty(&positions)? + "\n"))?;
            Ok(Outcome::Success)
        }
        Config::Layout {
            scenario,
            layout,
            json,
            svg,
        } => show_layout(console, &scenario, layout, json, svg.as_deref()),
        Config::Generate {
            params,
            geojson,
            output,
        } => {
            let mut outputs = Outputs::new(&[]);
            let id = reserve(&mut outputs, output.as_deref())?;
            let scenario = cofre::plan::generate::generate(&params)
                .map_err(|e| anyhow!(with_flags(&e.to_string())))?;
            let text = match geojson {
                None => scenario.to_json() + "\n",
                Some(corner) => {
                    // The box's corner at --origin; the frame at the box's
                    // centre, so that it reaches MAX_RADIUS in every direction.
                    let centre = corner.to_geodetic(cofre::geometry::Point::new(
                        params.width / 2.0,
                        params.height / 2.0,
                    ));
                    let half = params.width.hypot(params.height) / 2.0;
                    if half > cofre::geometry::frame::MAX_RADIUS {
                        bail!(
                            "--width/--height: a {} × {} m box reaches {half:.0} m from its centre; --geojson scenarios stay within {} m of their frame's origin",
                            params.width,
                            params.height,
                            cofre::geometry::frame::MAX_RADIUS
                        );
                    }
                    let frame = cofre::geometry::frame::GeoFrame::new(centre.0, centre.1, 0.0)?;
                    let shift = frame.to_local(corner.longitude, corner.latitude);
                    let mut file = scenario.file().clone();
                    file.translate(shift);
                    file.frame = Some(frame);
                    cofre::plan::scenario::geojson::scenario_to_geojson(&file)
                        .expect("the scenario has a frame")
                }
            };
            deliver(console, &mut outputs, id, text)?;
            outputs.commit()?;
            Ok(Outcome::Success)
        }
        Config::Export {
            scenario,
            plan,
            format,
            target,
            flags,
        } => export(console, scenario.as_deref(), &plan, format, &target, flags),
        Config::View {
            scenario,
            plan,
            output,
            layout,
            altitude,
        } => view(
            console,
            &scenario,
            (layout, altitude),
            &plan,
            output.as_deref(),
        ),
        Config::Demo { out } => demo(console, &out),
    }
}

/// Reads and validates a scenario; with `--layout`, every region takes that
/// layout (before validation: a file valid only with it is judged with it).
fn load_scenario(path: &Path, layout: Option<LayoutKind>) -> Result<Scenario> {
    load_scenario_at(path, (layout, None))
}

/// [`load_scenario`], with `--altitude` the formation at that altitude
/// ([`ScenarioFile::with_altitude`]): the file is edited, then validated.
fn load_scenario_at(
    path: &Path,
    (layout, altitude): (Option<LayoutKind>, Option<Altitude>),
) -> Result<Scenario> {
    let mut loaded = Loaded::read(path)?;
    if layout.is_none() && altitude.is_none() {
        return Ok(loaded.validate()?);
    }
    let original = loaded.clone();
    if let Some(kind) = layout {
        loaded.file = loaded.file.with_layout(kind);
    }
    if let Some(h) = altitude {
        loaded.file = loaded.file.with_altitude(h).map_err(|e| match e {
            AltitudeError::AutoWithoutSensor => anyhow!("{}: --altitude auto: {e}", path.display()),
            AltitudeError::Sensor(e) => anyhow!("{}: with --altitude: {e}", path.display()),
        })?;
    }
    let edited = match loaded.validate() {
        Ok(s) => return Ok(s),
        Err(e) => e,
    };
    // Only `--layout`, and the file is valid without it: the flag is the
    // problem, and the message says so.
    if let (Some(kind), None, cofre::plan::scenario::ScenarioError::Invalid { invalidity, .. }) =
        (layout, altitude, &edited)
        && original.validate().is_ok()
    {
        bail!("{}: with --layout {kind}: {invalidity}", path.display());
    }
    Err(edited.into())
}

/// `cofre layout`: per region its layout, edges, length and positions.
fn show_layout(
    console: &Console,
    path: &Path,
    layout: Option<LayoutKind>,
    json: bool,
    svg: Option<&Path>,
) -> Result<Outcome> {
    #[derive(serde::Serialize)]
    struct Shown {
        id: String,
        layout: LayoutKind,
        edges: Vec<[[f64; 2]; 2]>,
        length: f64,
        mst_length: f64,
        exact: bool,
        positions: usize,
    }
    let mut outputs = Outputs::new(&[path]);
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_scenario(path, layout)?;
    let field = scenario.field();
    let positions = scenario.positions();
    let regions: Vec<Shown> = field
        .sites
        .iter()
        .enumerate()
        .map(|(k, site)| Shown {
            id: site.region.id.clone(),
            layout: site.layout.kind,
            edges: site
                .layout
                .edges
                .iter()
                .map(|e| [[e.from.x, e.from.y], [e.to.x, e.to.y]])
                .collect(),
            length: site.layout.quality.length,
            mst_length: site.layout.mst_length(&site.region),
            exact: site.layout.quality.exact,
            positions: positions.iter().filter(|p| p.region() == k).count(),
        })
        .collect();
    if let Some(id) = svg_out {
        outputs.set(
            id,
            cofre::output::svg::render_layout(field, &positions).into_bytes(),
        );
    }
    if json {
        console.out(
            &(serde_json::to_string_pretty(&serde_json::json!({ "regions": regions }))? + "\n"),
        )?;
    } else {
        let mut text = String::new();
        for r in &regions {
            text.push_str(&format!(
                "{}: {} layout, {} edges, {:.2} m ({:.1}% of the MST's {:.2} m{}), {} positions\n",
                r.id,
                r.layout,
                r.edges.len(),
                r.length,
                100.0 * r.length / r.mst_length,
                r.mst_length,
                if r.exact {
                    ", proven shortest of its kind"
                } else {
                    ""
                },
                r.positions
            ));
        }
        console.out(&text)?;
    }
    outputs.commit()?;
    Ok(Outcome::Success)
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

/// Loads the base plans of a repair, oldest first.
fn load_bases(bases: &[PathBuf]) -> Result<Vec<Plan>> {
    bases.iter().map(|b| Ok(Plan::load(b)?)).collect()
}

fn inputs<'a>(first: &'a Path, rest: &'a [PathBuf]) -> Vec<&'a Path> {
    std::iter::once(first)
        .chain(rest.iter().map(PathBuf::as_path))
        .collect()
}

fn verify(
    console: &Console,
    scenario: &Path,
    edits: (Option<LayoutKind>, Option<cofre::plan::scenario::Altitude>),
    plan: &Path,
    bases: &[PathBuf],
    json: bool,
    failures: Option<usize>,
) -> Result<Outcome> {
    let scenario = load_scenario_at(scenario, edits)?;
    let plan = Plan::load(plan)?;
    let bases = load_bases(bases)?;
    let mut v = cofre::plan::verify::verify(&scenario, &plan, &bases);
    if let Some(k) = failures {
        let (ids, disks) = scenario.formation(&plan);
        let formation: Vec<(String, Point)> = ids.into_iter().zip(disks.centres).collect();
        let radii = disks.radii;
        let report =
            cofre::barrier::failures::field_tolerance(scenario.field(), &formation, &radii, k)?;
        v.push(Check::new(
            CheckName::Failures,
            Status::Info,
            failures_detail(&report),
        ));
        v.failures = Some(report);
    }
    if json {
        console.out(&(serde_json::to_string_pretty(&v)? + "\n"))?;
    } else {
        console.out(&v.report())?;
    }
    Ok(Outcome::from_ok(v.passed))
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

/// A plan's formation, or a JSON array of points `[[x, y], …]`, with each
/// disk's sensing range: a plan's moves take their UAV's own range from
/// `scenario` (the scenario's for an unknown id), points the scenario's.
fn formation_from(path: &Path, scenario: &Scenario) -> Result<(Vec<Point>, Vec<f64>)> {
    Ok(match points_from(path)? {
        Disks::Points(p) => {
            let ranges = vec![scenario.sensing_range(); p.len()];
            (p, ranges)
        }
        Disks::Plan(plan) => (plan.formation(), scenario.move_ranges(&plan)),
    })
}

/// What `certify` reads: points, or a plan.
enum Disks {
    Points(Vec<Point>),
    Plan(Box<Plan>),
}

/// Reads a JSON array of points `[[x, y], …]` or a plan.
fn points_from(path: &Path) -> Result<Disks> {
    let shown = path.display().to_string();
    let text = read_text(path)?;
    if text.trim_start().starts_with('[') {
        let points: Vec<[f64; 2]> = parse_json(&text)
            .map_err(|e| anyhow!("{shown}: expected an array of [x, y] points: {e}"))?;
        if points.len() > MAX_POSITIONS {
            bail!(
                "{shown}: {} points, more than the limit of {MAX_POSITIONS}",
                points.len()
            );
        }
        let limit = cofre::plan::scenario::MAX_EXTENT;
        if let Some((i, p)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| !(p[0].abs() <= limit && p[1].abs() <= limit))
        {
            bail!(
                "{shown}: point [{i}] [{}, {}] is outside ±{limit} m",
                cofre::plan::input::Num(p[0]),
                cofre::plan::input::Num(p[1])
            );
        }
        Ok(Disks::Points(
            points.iter().map(|p| Point::new(p[0], p[1])).collect(),
        ))
    } else {
        Ok(Disks::Plan(Box::new(Plan::from_text(&shown, &text)?)))
    }
}

fn certify(
    console: &Console,
    (scenario, altitude): (&Path, Option<cofre::plan::scenario::Altitude>),
    input: &Path,
    json: bool,
    svg: Option<&Path>,
) -> Result<Outcome> {
    let mut outputs = Outputs::new(&[scenario, input]);
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_scenario_at(scenario, (None, altitude))?;
    let field = scenario.field();
    let (disks, ranges) = formation_from(input, &scenario)?;
    let radii: Vec<f64> = ranges.iter().copied().map(sensing_radius).collect();
    let shown = input.display();
    let certificates = cofre::barrier::certificate::certify_all(field, &disks, &radii)
        .map_err(|e| anyhow!("{shown}: {e}"))?;
    let certified = certificates.iter().all(|c| c.certified);
    if let Some(id) = svg_out {
        let paths: Vec<(Vec<[f64; 2]>, PathStyle)> = certificates
            .iter()
            .flat_map(|c| &c.witness)
            .map(|w| (w.path.clone(), PathStyle::Witness))
            .collect();
        let mut lines = vec![Caption::plain(format!(
            "{} sensing disks, r = {} m",
            disks.len(),
            cofre::plan::scenario::ranges_text(&ranges)
        ))];
        for c in &certificates {
            let prefix = if certificates.len() > 1 {
                format!("{}: ", c.region)
            } else {
                String::new()
            };
            lines.push(if c.certified {
                Caption::plain(format!("{prefix}certified: no path crosses unseen"))
            } else {
                Caption::alarm(format!("{prefix}NOT certified: a path gets through"))
            });
            lines.push(Caption::plain(format!(
                "{prefix}free boundary stretches: {}",
                c.free_arcs.len()
            )));
            if let Some(w) = &c.witness {
                lines.push(Caption::plain(format!(
                    "{prefix}witness (red): {} → {}",
                    w.from.name(),
                    w.to.name()
                )));
            }
        }
        let regions: Vec<_> = field.sites.iter().map(|s| s.region.clone()).collect();
        outputs.set(
            id,
            cofre::output::svg::render_barrier(
                &regions,
                &disks,
                &ranges,
                &paths,
                "cofre certify",
                &lines,
            )
            .into_bytes(),
        );
    }
    let verdict = |c: &cofre::barrier::certificate::Certificate| {
        format!(
            "{}: {}",
            if c.certified {
                "certified"
            } else {
                "NOT certified"
            },
            cofre::barrier::certificate::describe(c, disks.len())
        )
    };
    if json {
        let text = if certificates.len() == 1 {
            serde_json::to_string_pretty(&certificates[0])?
        } else {
            serde_json::to_string_pretty(&serde_json::json!({
                "certified": certified,
                "regions": certificates,
            }))?
        };
        console.out(&(text + "\n"))?;
    } else if certificates.len() == 1 {
        console.out(&(verdict(&certificates[0]) + "\n"))?;
    } else {
        let mut text = String::new();
        for c in &certificates {
            text.push_str(&format!("{}: {}\n", c.region, verdict(c)));
        }
        console.out(&text)?;
    }
    outputs.commit()?;
    Ok(Outcome::from_ok(certified))
}

fn intrude(
    console: &Console,
    (scenario, altitude): (Option<&Path>, Option<cofre::plan::scenario::Altitude>),
    path: &Path,
    paths: usize,
    seed: u64,
    svg: Option<&Path>,
    json: bool,
) -> Result<Outcome> {
    let read: Vec<&Path> = scenario.into_iter().chain([path]).collect();
    let mut outputs = Outputs::new(&read);
    let svg_out = reserve(&mut outputs, svg)?;
    let plan = Plan::load(path)?;
    // The regions and range come from the scenario; a plan alone is trusted
    // for them only when no scenario is given (the older form), and says so.
    let (regions, ranges) = match scenario {
        Some(s) => {
            let s = load_scenario_at(s, (None, altitude))?;
            let field = s.field();
            // Each UAV's own range, from the scenario.
            let ranges = s.move_ranges(&plan);
            (
                field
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
            // The plan's regions and range, checked as a scenario's are
            // (with no fleet to check).
            let claimed = ScenarioFile {
                region: plan.region.clone(),
                regions: plan.regions.clone(),
                area: None,
                layout: None,
                sensing_range: Some(plan.sensing_range),
                safety_distance: 0.0,
                speed: 1.0,
                uavs: Vec::new(),
                frame: None,
                altitude: None,
                layer_spacing: None,
                vertical_speed: None,
                sensor: None,
            };
            if let Some(problem) = claimed
                .invalidities()
                .into_iter()
                .find(|e| !matches!(e, cofre::plan::scenario::Invalidity::NoUavs))
            {
                bail!("{}: {problem}", path.display());
            }
            let field = claimed.build_field()?;
            // The plan's own claims: each move's range, else the plan's.
            let ranges: Vec<f64> = plan
                .moves
                .iter()
                .map(|m| m.sensing_range.unwrap_or(plan.sensing_range))
                .collect();
            if let Some((i, r)) = ranges.iter().enumerate().find(|(_, r)| {
                !(r.is_finite() && **r > 0.0 && **r <= cofre::plan::scenario::MAX_EXTENT)
            }) {
                bail!(
                    "{}: field `moves[{i}].sensing_range`: {} is not a range in (0, {}] m",
                    path.display(),
                    cofre::plan::input::Num(*r),
                    cofre::plan::scenario::MAX_EXTENT
                );
            }
            (field.sites.into_iter().map(|s| s.region).collect(), ranges)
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

#[allow(clippy::too_many_arguments)]
fn repair(
    console: &Console,
    scenario_path: &Path,
    edits: (Option<LayoutKind>, Option<cofre::plan::scenario::Altitude>),
    base_path: &Path,
    base_paths: &[PathBuf],
    failed: &[String],
    output: Option<&Path>,
    svg: Option<&Path>,
) -> Result<Outcome> {
    let mut read = inputs(scenario_path, base_paths);
    read.push(base_path);
    let mut outputs = Outputs::new(&read);
    let plan_out = reserve(&mut outputs, output)?;
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_scenario_at(scenario_path, edits)?;
    let shown = base_path.display().to_string();
    let base = Plan::load(base_path)?;
    let bases = load_bases(base_paths)?;
    let repaired = match cofre::plan::repair::repair(&scenario, &base, &bases, failed) {
        Ok(r) => r,
        Err(e @ cofre::plan::repair::RepairError::Unrepairable { .. }) => {
            console.note(&format!("cannot repair: {e}"))?;
            return Ok(Outcome::Failed);
        }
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

fn plan(
    console: &Console,
    path: &Path,
    edits: (Option<LayoutKind>, Option<cofre::plan::scenario::Altitude>),
    (solver, timing, deconflict): (Solver, Timing, pipeline::DeconflictOptions),
    output: Option<&Path>,
    svg: Option<&Path>,
) -> Result<Outcome> {
    let mut outputs = Outputs::new(&[path]);
    let plan_out = reserve(&mut outputs, output)?;
    let svg_out = reserve(&mut outputs, svg)?;
    let scenario = load_scenario_at(path, edits)?;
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
    Ok(Outcome::from_ok(plan.summary.complete && plan.summary.safe))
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
            ("`deconflicts`", "--deconflicts"),
            ("`fast_fractions`", "--fast-fractions"),
            ("`fast_factor`", "--fast-factor"),
        ],
    )
}

/// True when `name` is a file `cofre experiment` writes.
fn experiment_file(name: &str) -> bool {
    name == "results.csv" || name == "summary.md" || name == "sweep.toml" || name.ends_with(".svg")
}

/// Refuses an `--out` folder that holds anything `command` did not write
/// (`ours` says what it writes): replacing the folder as a unit would
/// delete it.
///
/// Also refused: a folder holding one of `inputs` (replacing it would
/// delete the input), and one that cannot be swapped out whole (`.`, `..`,
/// `/`, or the working folder or one of its parents).
fn check_owned_folder(
    out: &Path,
    command: &str,
    ours: &dyn Fn(&str) -> bool,
    inputs: &[&Path],
) -> Result<()> {
    let shown = out.display();
    let name_ok = out
        .file_name()
        .is_some_and(|n| n != std::ffi::OsStr::new("."));
    let canonical = out.canonicalize().ok();
    let holds_cwd = canonical.as_ref().is_some_and(|c| {
        std::env::current_dir()
            .and_then(|d| d.canonicalize())
            .is_ok_and(|d| d.starts_with(c))
    });
    if !name_ok || holds_cwd {
        bail!(
            "--out {shown}: the folder is replaced as a whole, so it must be a named folder other than the working folder and its parents"
        );
    }
    if let Some(c) = &canonical {
        for input in inputs {
            if input.canonicalize().is_ok_and(|i| i.starts_with(c)) {
                bail!(
                    "--out {shown}: holds the input {}; the folder is replaced as a whole",
                    input.display()
                );
            }
        }
    }
    match std::fs::symlink_metadata(out) {
        Err(_) => Ok(()),
        Ok(m) if !m.is_dir() => bail!("--out {shown}: exists and is not a folder"),
        Ok(_) => {
            let entries =
                std::fs::read_dir(out).with_context(|| format!("--out {shown}: cannot list"))?;
            for entry in entries {
                let entry = entry.with_context(|| format!("--out {shown}: cannot list"))?;
                let name = entry.file_name().to_string_lossy().into_owned();
                let plain = entry.file_type().is_ok_and(|t| t.is_file());
                if !(plain && ours(&name)) {
                    bail!(
                        "--out {shown}: holds {name:?}, which cofre {command} does not write; the folder is replaced as a whole, so give an empty, new or earlier {command} folder"
                    );
                }
            }
            Ok(())
        }
    }
}

fn export(
    console: &Console,
    scenario: Option<&Path>,
    plan_path: &Path,
    format: cofre::output::export::Format,
    target: &ExportTarget,
    flags: ExportFlags,
) -> Result<Outcome> {
    use cofre::output::export::{ExportError, ExportOptions, export};
    let inputs: Vec<&Path> = scenario.into_iter().chain([plan_path]).collect();
    let mut outputs = Outputs::new(&inputs);
    let (file, staged) = match target {
        ExportTarget::File(path) => (Some(outputs.reserve(path)?), None),
        ExportTarget::Folder(dir) => {
            // Only the files an earlier export listed in its index are its
            // own: a hand-made `.plan` or a `backup.zip` is not.
            let owned = cofre::output::export::owned_files(dir).unwrap_or_default();
            check_owned_folder(dir, "export", &|name| owned.contains(name), &inputs)?;
            (
                None,
                Some(StagedDir::beside(dir).map_err(|e| anyhow!("--out {e}"))?),
            )
        }
    };
    let plan = Plan::load(plan_path)?;
    let frame = match (plan.frame, flags.origin) {
        (Some(_), Some(_)) => bail!(
            "--origin: {} has its own geographic frame; --origin is for plans in metres without one",
            plan_path.display()
        ),
        (frame, origin) => frame.or(origin),
    };
    let options = ExportOptions {
        frame,
        altitude: flags.altitude.unwrap_or(plan.altitude.unwrap_or(0.0)),
        hold: flags.hold,
        rate: flags.rate,
        fence_margin: flags.fence_margin,
    };
    let files = export(&plan, format, &options).map_err(|e| match e {
        ExportError::Option { .. } => anyhow!("{e}"),
        _ => anyhow!("{}: {e}", plan_path.display()),
    })?;
    match scenario {
        Some(path) => {
            let scenario = load_scenario(path, flags.layout)?;
            let v = cofre::plan::verify::verify(&scenario, &plan, &[]);
            if !v.passed {
                let failed: Vec<String> = v
                    .checks
                    .iter()
                    .filter(|c| c.status == Status::Fail)
                    .map(|c| c.name.to_string())
                    .collect();
                let what = format!(
                    "{}: does not verify against {} (failed: {})",
                    plan_path.display(),
                    path.display(),
                    failed.join(", ")
                );
                if !flags.unverified {
                    console.note(&format!(
                        "export: {what}; nothing written (--unverified exports it anyway)"
                    ))?;
                    return Ok(Outcome::Failed);
                }
                console.note(&format!("warning: {what}; exporting it as asked"))?;
            }
        }
        None => console.note(&format!(
            "note: {} is not verified against a scenario (give SCENARIO PLAN to verify it first)",
            plan_path.display()
        ))?,
    }
    let count = files.len();
    match (file, staged) {
        (Some(id), _) => {
            // -o FILE: the one file, without the folder's index.
            let one = files.into_iter().next().expect("one file");
            outputs.set(id, one.bytes);
            outputs.commit()?;
        }
        (None, Some(staged)) => {
            for f in &files {
                staged
                    .write(&f.name, &f.bytes)
                    .map_err(|e| anyhow!("--out {e}"))?;
            }
            staged.replace().map_err(|e| anyhow!("--out {e}"))?;
        }
        (None, None) => unreachable!("a file or a folder"),
    }
    let place = match target {
        ExportTarget::File(p) | ExportTarget::Folder(p) => p.display(),
    };
    console.note(&format!(
        "export: {} {} file(s) for {} UAV(s) in {place}",
        count,
        format.name(),
        plan.moves.len()
    ))?;
    Ok(Outcome::Success)
}

/// `cofre view`: the plan as an interactive page, verified afresh.
fn view(
    console: &Console,
    scenario: &Path,
    edits: (Option<LayoutKind>, Option<cofre::plan::scenario::Altitude>),
    plan_path: &Path,
    output: Option<&Path>,
) -> Result<Outcome> {
    let mut outputs = Outputs::new(&[scenario, plan_path]);
    let id = reserve(&mut outputs, output)?;
    let scenario = load_scenario_at(scenario, edits)?;
    let plan = Plan::load(plan_path)?;
    let v = cofre::plan::verify::verify(&scenario, &plan, &[]);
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

fn check_experiment_folder(out: &Path, inputs: &[&Path]) -> Result<()> {
    check_owned_folder(out, "experiment", &experiment_file, inputs)
}

fn experiment(
    console: &Console,
    config: Option<&Path>,
    overrides: &cofre::experiment::config::Overrides,
    quick: bool,
    out: &Path,
    (threads, shard): (Option<usize>, cofre::experiment::Shard),
) -> Result<Outcome> {
    use cofre::experiment::{self, Sweep};
    use std::io::IsTerminal;
    let mut sweep = if quick {
        Sweep::quick()
    } else {
        Sweep::default_sweep()
    };
    if let Some(file) = config {
        sweep = read_sweep(file, &sweep)?;
    }
    sweep = sweep
        .with(overrides)
        .map_err(|e| anyhow!("{}", with_sweep_flags(&e.to_string())))?;
    check_experiment_folder(out, &config.into_iter().collect::<Vec<_>>())?;
    let staged = StagedDir::beside(out).map_err(|e| anyhow!("--out {e}"))?;

    let total = (0..experiment::job_count(&sweep))
        .filter(|&i| shard.holds(i))
        .count();
    console.note(&format!(
        "experiment: {total} instances × {} solver runs{}",
        experiment::runs(&sweep).len(),
        if shard == experiment::Shard::WHOLE {
            String::new()
        } else {
            format!(" (slice {}/{})", shard.index, shard.count)
        }
    ))?;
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
        // Plain lines, about every tenth of the way; a closed stderr stops them.
        let Ok(mut last) = last_line.lock() else {
            return;
        };
        if done == total || done * 10 / total.max(1) > *last * 10 / total.max(1) {
            *last = done;
            let elapsed = started.elapsed().as_secs_f64();
            let left = elapsed / done as f64 * (total - done) as f64;
            let _ = writeln!(
                std::io::stderr(),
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
            .install(|| experiment::run_shard(&sweep, shard, &progress)),
        None => experiment::run_shard(&sweep, shard, &progress),
    };
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }

    let errors = write_experiment(&staged, &sweep, &rows)?;
    console.note(&format!(
        "experiment: {} rows in {:.1} s; wrote results.csv, summary.md, sweep.toml and plots to {}/{}",
        rows.len(),
        started.elapsed().as_secs_f64(),
        out.display(),
        if errors > 0 {
            format!(" — {errors} rows failed (see the status column)")
        } else {
            String::new()
        }
    ))?;
    staged.replace()?;
    Ok(Outcome::from_ok(errors == 0))
}

/// Writes an experiment folder's files into `staged`: results.csv,
/// summary.md (naming this run's command line), sweep.toml and the plots.
/// Returns how many rows failed.
fn write_experiment(
    staged: &StagedDir,
    sweep: &cofre::experiment::Sweep,
    rows: &[cofre::experiment::Row],
) -> Result<usize> {
    use cofre::experiment;
    let command = std::env::args()
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect::<Vec<_>>()
        .join(" ");
    let command = command.replacen(
        &std::env::args().next().unwrap_or_default(),
        "cargo run --release --",
        1,
    );
    staged.write("results.csv", experiment::csv::to_csv(rows).as_bytes())?;
    staged.write(
        "summary.md",
        experiment::summary::markdown(sweep, rows, &command).as_bytes(),
    )?;
    staged.write("sweep.toml", sweep.to_toml().as_bytes())?;
    for (name, chart) in experiment::summary::charts(sweep, rows) {
        debug_assert!(experiment_file(name));
        staged.write(name, chart.to_svg().as_bytes())?;
    }
    Ok(rows
        .iter()
        .filter(|r| matches!(r.outcome, experiment::Outcome::Error(_)))
        .count())
}

/// The sweep file `file` (TOML) applied to `base`, validated.
fn read_sweep(file: &Path, base: &cofre::experiment::Sweep) -> Result<cofre::experiment::Sweep> {
    let shown = file.display();
    let text = read_text(file)?;
    let o =
        cofre::experiment::Sweep::parse_overrides(&text).map_err(|e| anyhow!("{shown}: {e}"))?;
    base.with(&o).map_err(|e| anyhow!("{shown}: {e}"))
}

/// `cofre experiment --merge DIR… --out DIR`: the slices' rows back in the
/// order of one run of the whole sweep, and the tables and plots of it.
fn merge_experiments(console: &Console, parts: &[PathBuf], out: &Path) -> Result<Outcome> {
    use cofre::experiment::{self, Sweep};
    let mut inputs: Vec<PathBuf> = Vec::new();
    for dir in parts {
        inputs.push(dir.join("sweep.toml"));
        inputs.push(dir.join("results.csv"));
    }
    check_experiment_folder(
        out,
        &inputs.iter().map(PathBuf::as_path).collect::<Vec<_>>(),
    )?;
    let mut sweep: Option<(Sweep, &Path)> = None;
    let mut rows = Vec::new();
    for dir in parts {
        let file = dir.join("sweep.toml");
        let shown = file.display();
        let this = read_sweep(&file, &Sweep::default_sweep())?;
        match &sweep {
            None => sweep = Some((this, dir)),
            Some((first, at)) if *first != this => bail!(
                "{shown}: not the sweep of {}; only slices of one sweep merge",
                at.join("sweep.toml").display()
            ),
            Some(_) => {}
        }
        let file = dir.join("results.csv");
        let text = read_text(&file)?;
        rows.push(
            experiment::csv::from_csv(&text).map_err(|e| anyhow!("{}: {e}", file.display()))?,
        );
    }
    let (sweep, _) = sweep.expect("clap requires at least one folder");
    let rows = experiment::merge(&sweep, &rows).map_err(|e| {
        anyhow!(
            "--merge: {e} (give every slice of the sweep once: {})",
            parts
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })?;
    let staged = StagedDir::beside(out).map_err(|e| anyhow!("--out {e}"))?;
    let errors = write_experiment(&staged, &sweep, &rows)?;
    console.note(&format!(
        "experiment: merged {} folders, {} rows; wrote results.csv, summary.md, sweep.toml and plots to {}/",
        parts.len(),
        rows.len(),
        out.display()
    ))?;
    staged.replace()?;
    Ok(Outcome::from_ok(errors == 0))
}

fn demo(console: &Console, out: &Path) -> Result<Outcome> {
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
        cofre::output::io::record_created_folder(dir);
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
        let timing = solver.timing().unwrap_or(Timing::SameSpeed);
        let plan = match Planner::new(scenario).solver(solver).timing(timing).plan() {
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
