//! Argument parsing in two stages: what was typed ([`Cli`], by clap), then a
//! validated [`Config`] that the commands run from.

pub use crate::config::*;
use clap::{Parser, Subcommand};
use cofre::barrier::layout::LayoutKind;
use cofre::geometry::frame::GeoFrame;
use cofre::output::export::Format;
use cofre::plan::generate::{GenerateParams, Shape};
use cofre::plan::pipeline::Deconfliction;
use cofre::plan::scenario::{Altitude, DEFAULT_SAFETY_DISTANCE, DEFAULT_SPEED};
use cofre::solvers::{Objective, Solver, Timing};
use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Plan collision-free UAV reinforced barriers.
#[derive(Parser, Debug)]
#[command(name = "cofre", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// What `experiment --help` says of the sweep's defaults, from the sweep
/// itself (so that it cannot drift).
fn sweep_defaults() -> String {
    use cofre::experiment::Sweep;
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| cofre::geometry::Num(*x).to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let names = |v: Vec<&str>| v.join(",");
    let d = Sweep::default_sweep();
    let q = Sweep::quick();
    format!(
        "\
The default sweep (docs/evaluation.md); each list or value not given keeps its default, and one given replaces it whole:
  --sides {}  --aspect-ratios {}  --sensing-ranges {}
  --fleet-factors {}  --safety-distances {}  --speed {}
  --solvers {}  --timings {}
  --seeds {}  --first-seed {}  --shapes {}  --layouts {}  --deconflicts {}
  --fast-fractions {}  --fast-factor {}  --long-fractions {}  --long-factor {}
--quick starts from: --aspect-ratios {}  --sensing-ranges {}  --seeds {} (the rest as above).",
        list(&d.sides),
        list(&d.aspect_ratios),
        list(&d.sensing_ranges),
        list(&d.fleet_factors),
        list(&d.safety_distances),
        cofre::geometry::Num(d.speed),
        names(d.solvers.iter().map(|s| s.name()).collect()),
        names(d.timings.iter().map(|t| t.name()).collect()),
        d.seeds,
        d.first_seed,
        names(d.shapes.iter().map(|s| s.name()).collect()),
        names(d.layouts.iter().map(|l| l.name()).collect()),
        names(d.deconflicts.iter().map(|c| c.name()).collect()),
        list(&d.fast_fractions),
        cofre::geometry::Num(d.fast_factor),
        list(&d.long_fractions),
        cofre::geometry::Num(d.long_factor),
        list(&q.aspect_ratios),
        list(&q.sensing_ranges),
        q.seeds,
    )
}

/// `plan --solver`: one solver, or all of them compared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverChoice {
    /// One solver.
    One(Solver),
    /// Every solver, in one table.
    All,
}

impl clap::ValueEnum for SolverChoice {
    fn value_variants<'a>() -> &'a [Self] {
        use SolverChoice::*;
        &[
            One(Solver::Optimal),
            One(Solver::Greedy),
            One(Solver::Bottleneck),
            One(Solver::Ilp),
            One(Solver::Capt),
            All,
        ]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        match self {
            SolverChoice::One(s) => s.to_possible_value(),
            SolverChoice::All => Some(clap::builder::PossibleValue::new("all").help(
                "Every solver on this scenario, compared in one table (the demo's); skips those that refuse its size",
            )),
        }
    }
}

/// What `plan --help` says of the summary line.
const PLAN_SUMMARY: &str = "\
The summary line (standard error) reads, in order:
  moves            UAVs that fly to a position (one each)
  total, max       the flying, in metres: all moves together, and the longest
  makespan         seconds until the last UAV arrives
  crossings        pairs of straight paths that cross in the plane (the paper's criterion;
                   safety is judged in time, so a crossing flown apart in time is safe)
  unfilled         positions no UAV fills (then the barrier is INCOMPLETE)
  unassigned       UAVs the solver could not send anywhere (the paper's greedy)
  idle             spare UAVs, not needed, that stay where they are
  delayed          moves whose departure waits, so as to pass others safely
  N on K layer(s)  N moves climb to one of K transit layers above the formation, cross
                   there and descend onto their positions (layer k flies at k × layer_spacing,
                   by default the safety distance), because no delay keeps them apart in the plane
  min separation   the closest two UAVs ever come (centre to centre, in 3-D)
Exit 0 only when the plan is complete, safe and certified; 1 when it was written but is not.";

// Parsed once per run and upgraded into `Config` at once: its size does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
enum Command {
    /// Plan the flights of a scenario's fleet into the barrier.
    #[command(after_long_help = PLAN_SUMMARY)]
    Plan {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV).
        scenario: PathBuf,
        /// Solver to run (default: optimal; with --objective makespan, bottleneck), or all: every solver compared in one table.
        #[arg(long, value_enum)]
        solver: Option<SolverChoice>,
        /// Timing model: same-speed (default) or synchronized (`capt` always flies synchronized).
        #[arg(long, value_enum)]
        timing: Option<Timing>,
        /// Write the plan here instead of standard output (with --solver all, a folder for every solver's plan and picture).
        #[arg(short = 'o', long = "output")]
        output: Option<PathBuf>,
        /// Also draw the plan as SVG.
        #[arg(long, value_parser = svg_file)]
        svg: Option<PathBuf>,
        /// Layout of every region: diagonals (the paper's), mst, steiner or perimeter; replaces the scenario's.
        #[arg(long, value_enum)]
        layout: Option<LayoutKind>,
        /// How conflicts are resolved: delays, layers (transit layers above the formation), reassign (a safety-aware assignment) or auto (delays, then layers for what they cannot fix).
        #[arg(long, value_enum, default_value_t = Deconfliction::Auto)]
        deconflict: Deconfliction,
        /// The most transit layers (0: none; auto then reassigns instead).
        #[arg(long = "max-layers", default_value_t = cofre::plan::pipeline::DEFAULT_MAX_LAYERS)]
        max_layers: usize,
        /// What to minimise: distance (total flying, MUCofRE; the default) or makespan (the time until the last UAV arrives, at each UAV's own speed, then the total; solved exactly by bottleneck).
        #[arg(long, value_enum)]
        objective: Option<Objective>,
        /// Formation altitude in metres, or auto: with a sensor cone, the altitude of its largest footprint (the fewest positions); replaces the scenario's (give verify the same).
        #[arg(long, allow_negative_numbers = true)]
        altitude: Option<Altitude>,
    },
    /// Check a plan against its scenario, independently of the planners.
    Verify {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV).
        scenario: PathBuf,
        /// Plan file (JSON, cofre-plan/1).
        plan: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        /// Also test the barrier against the loss of any K UAVs (1 or 2).
        #[arg(long, value_name = "K")]
        failures: Option<usize>,
        /// For a repair plan: the plan it repairs (repeat for chained
        /// repairs, oldest first). Each is verified first.
        #[arg(long = "base", value_name = "BASE_PLAN")]
        bases: Vec<PathBuf>,
        /// For a repair plan: every UAV that failed since the first plan,
        /// comma-separated (compared with the plan's own list).
        #[arg(long, value_delimiter = ',', requires = "bases")]
        failed: Vec<String>,
        /// Layout of every region: diagonals (the paper's), mst, steiner or perimeter; replaces the scenario's.
        #[arg(long, value_enum)]
        layout: Option<LayoutKind>,
        /// Formation altitude in metres, or auto, as `plan --altitude` was given.
        #[arg(long, allow_negative_numbers = true)]
        altitude: Option<Altitude>,
    },
    /// Decide exactly whether any path crosses the region unseen.
    Certify {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV): the region and the sensing range.
        scenario: PathBuf,
        /// A plan file (its formation), or a JSON array of points `[[x, y], …]`.
        input: PathBuf,
        /// Print the certificate as JSON.
        #[arg(long)]
        json: bool,
        /// Draw the disks and the witness path as SVG.
        #[arg(long, value_parser = svg_file)]
        svg: Option<PathBuf>,
        /// Formation altitude in metres, or auto, as `plan --altitude` was given.
        #[arg(long, allow_negative_numbers = true)]
        altitude: Option<Altitude>,
    },
    /// Fly random intruders of the paper's penetration types past a plan's formation.
    Intrude {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV), then the plan file; or the plan file alone
        /// (then the region and range are the plan's own, unchecked).
        #[arg(num_args = 1..=2, required = true, value_name = "[SCENARIO] PLAN")]
        files: Vec<PathBuf>,
        /// Paths per penetration type (at most 10,000,000).
        #[arg(long, default_value_t = 1000)]
        paths: usize,
        /// Random seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Draw the undetected paths (and some detected ones) as SVG.
        #[arg(long, value_parser = svg_file)]
        svg: Option<PathBuf>,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        /// Formation altitude in metres, or auto, as `plan --altitude` was given.
        #[arg(long, allow_negative_numbers = true)]
        altitude: Option<Altitude>,
    },
    /// Bring the barrier back after UAVs of a standing formation fail.
    Repair {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV).
        scenario: PathBuf,
        /// The plan whose formation stands.
        plan: PathBuf,
        /// The failed UAVs, comma-separated (`u7,u9`).
        #[arg(long, value_delimiter = ',', required = true)]
        failed: Vec<String>,
        /// When PLAN is itself a repair plan: the plans it builds on
        /// (repeat, oldest first).
        #[arg(long = "base", value_name = "BASE_PLAN")]
        bases: Vec<PathBuf>,
        /// Layout of every region: diagonals (the paper's), mst, steiner or perimeter; replaces the scenario's.
        #[arg(long, value_enum)]
        layout: Option<LayoutKind>,
        /// Write the repair plan here instead of standard output.
        #[arg(short = 'o', long = "output")]
        output: Option<PathBuf>,
        /// Also draw the repair plan as SVG.
        #[arg(long, value_parser = svg_file)]
        svg: Option<PathBuf>,
        /// Formation altitude in metres, or auto, as `plan --altitude` was given.
        #[arg(long, allow_negative_numbers = true)]
        altitude: Option<Altitude>,
    },
    /// Sweep solvers over generated instances: results.csv, summary.md, SVG plots.
    #[command(after_help = sweep_defaults())]
    Experiment {
        /// Sweep file (TOML): the flags' names as keys, with underscores (`sensing_ranges = [60, 30]`); flags given override it.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "cofre-experiment")]
        out: PathBuf,
        /// A small sweep that finishes in seconds.
        #[arg(long)]
        quick: bool,
        /// Region widths, metres.
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
        sides: Option<Vec<f64>>,
        /// Height / width ratios.
        #[arg(
            long = "aspect-ratios",
            value_delimiter = ',',
            allow_negative_numbers = true
        )]
        aspect_ratios: Option<Vec<f64>>,
        /// Sensing ranges, metres.
        #[arg(
            long = "sensing-ranges",
            value_delimiter = ',',
            allow_negative_numbers = true
        )]
        sensing_ranges: Option<Vec<f64>>,
        /// UAVs per position (1 is k = n).
        #[arg(
            long = "fleet-factors",
            value_delimiter = ',',
            allow_negative_numbers = true
        )]
        fleet_factors: Option<Vec<f64>>,
        /// Safety distances, metres.
        #[arg(
            long = "safety-distances",
            value_delimiter = ',',
            allow_negative_numbers = true
        )]
        safety_distances: Option<Vec<f64>>,
        /// UAV speed, m/s.
        #[arg(long, allow_negative_numbers = true)]
        speed: Option<f64>,
        /// Solvers, comma-separated.
        #[arg(long, value_enum, value_delimiter = ',')]
        solvers: Option<Vec<Solver>>,
        /// Timing models, comma-separated.
        #[arg(long, value_enum, value_delimiter = ',')]
        timings: Option<Vec<Timing>>,
        /// Seeds per cell.
        #[arg(long)]
        seeds: Option<u64>,
        /// The first seed.
        #[arg(long = "first-seed")]
        first_seed: Option<u64>,
        /// Worker threads (default: one per core; at most 256).
        #[arg(long)]
        threads: Option<usize>,
        /// Region shapes: rectangle, convex, concave, regions.
        #[arg(long, value_enum, value_delimiter = ',')]
        shapes: Option<Vec<Shape>>,
        /// Layouts: diagonals, mst, steiner, perimeter.
        #[arg(long, value_enum, value_delimiter = ',')]
        layouts: Option<Vec<LayoutKind>>,
        /// Deconfliction modes: delays, layers, reassign, auto (the first feeds the main tables).
        #[arg(long, value_enum, value_delimiter = ',')]
        deconflicts: Option<Vec<Deconfliction>>,
        /// Fleet mixes: fractions of the fleet that fly --fast-factor times faster (0: one speed).
        #[arg(
            long = "fast-fractions",
            value_delimiter = ',',
            allow_negative_numbers = true
        )]
        fast_fractions: Option<Vec<f64>>,
        /// How much faster the fast UAVs fly (default 2.5).
        #[arg(long = "fast-factor", allow_negative_numbers = true)]
        fast_factor: Option<f64>,
        /// Range mixes: fractions of the fleet that see --long-factor times farther (0: one range).
        #[arg(
            long = "long-fractions",
            value_delimiter = ',',
            allow_negative_numbers = true
        )]
        long_fractions: Option<Vec<f64>>,
        /// How much farther the long-range UAVs see (default 1.5).
        #[arg(long = "long-factor", allow_negative_numbers = true)]
        long_factor: Option<f64>,
        /// Run only slice I of N of the sweep (I from 1; instance i is in slice i mod N + 1).
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Combine the results of these experiment folders (slices of one sweep) instead of running.
        #[arg(long, num_args = 1.., value_name = "DIR", conflicts_with_all = [
            "config", "quick", "sides", "aspect_ratios", "sensing_ranges", "fleet_factors",
            "safety_distances", "speed", "solvers", "timings", "seeds", "first_seed",
            "shapes", "layouts", "deconflicts", "shard", "threads", "fast_fractions", "fast_factor",
            "long_fractions", "long_factor"])]
        merge: Vec<PathBuf>,
    },
    /// Print the potential positions of a scenario's barrier as JSON.
    Positions {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV).
        scenario: PathBuf,
        /// Layout of every region: diagonals (the paper's), mst, steiner or perimeter; replaces the scenario's.
        #[arg(long, value_enum)]
        layout: Option<LayoutKind>,
    },
    /// Show each region's layout: its edges, length and positions.
    Layout {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV).
        scenario: PathBuf,
        /// Layout of every region: diagonals (the paper's), mst, steiner or perimeter; replaces the scenario's.
        #[arg(long, value_enum)]
        layout: Option<LayoutKind>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Draw the regions, layouts and positions as SVG.
        #[arg(long, value_parser = svg_file)]
        svg: Option<PathBuf>,
    },
    /// Generate a random scenario from a seed.
    #[command(allow_negative_numbers = true)]
    Generate {
        /// Region width, metres.
        #[arg(long)]
        width: f64,
        /// Region height, metres.
        #[arg(long)]
        height: f64,
        /// Sensing range, metres.
        #[arg(long)]
        range: f64,
        /// Fleet size (default: one UAV per potential position).
        #[arg(long)]
        uavs: Option<usize>,
        /// Random seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Minimum distance between UAVs, metres.
        #[arg(long = "safety-distance", default_value_t = DEFAULT_SAFETY_DISTANCE)]
        safety_distance: f64,
        /// UAV speed, m/s.
        #[arg(long, default_value_t = DEFAULT_SPEED)]
        speed: f64,
        /// Region shape in the box: rectangle (default), convex, concave, regions.
        #[arg(long, value_enum)]
        shape: Option<Shape>,
        /// Layout of every region (written into the scenario).
        #[arg(long, value_enum)]
        layout: Option<LayoutKind>,
        /// Write GeoJSON in longitude and latitude (the box's corner (0, 0) at --origin) instead of cofre's JSON in metres.
        #[arg(long)]
        geojson: bool,
        /// With --geojson: where the box's (0, 0) corner lies, LON,LAT in degrees.
        #[arg(
            long,
            value_name = "LON,LAT",
            requires = "geojson",
            allow_hyphen_values = true
        )]
        origin: Option<String>,
        /// Write the scenario here instead of standard output.
        #[arg(short = 'o', long = "output")]
        output: Option<PathBuf>,
    },
    /// Write a plan as flight files: geojson, qgc (QGroundControl .plan), skybrush (zipped CSV) or wpl (QGC WPL 110).
    #[command(allow_negative_numbers = true)]
    Export {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV), then the plan file; or the plan file alone. With
        /// a scenario the plan is verified first, and a plan that fails is
        /// not exported.
        #[arg(num_args = 1..=2, required = true, value_name = "[SCENARIO] PLAN")]
        files: Vec<PathBuf>,
        /// geojson, qgc, skybrush or wpl.
        #[arg(long, value_enum)]
        format: Format,
        /// Folder for the files (replaced as a whole; one file per UAV for qgc and wpl).
        #[arg(long, conflicts_with = "output")]
        out: Option<PathBuf>,
        /// The file, for the single-file formats (geojson, skybrush).
        #[arg(short = 'o', long = "output")]
        output: Option<PathBuf>,
        /// For a plan in metres without a frame: where its (0, 0) lies, LON,LAT in degrees.
        #[arg(long, value_name = "LON,LAT", allow_hyphen_values = true)]
        origin: Option<String>,
        /// Layout of every region, as the plan was made with (verification against SCENARIO).
        #[arg(long, value_enum)]
        layout: Option<LayoutKind>,
        /// Formation altitude, metres above home (default: the plan's; with a sensor cone in SCENARIO only its verified altitude).
        #[arg(long)]
        altitude: Option<f64>,
        /// How long each UAV holds at its position, seconds.
        #[arg(long, default_value_t = 0.0)]
        hold: f64,
        /// Skybrush samples per second while a UAV flies.
        #[arg(long, default_value_t = 4.0)]
        rate: f64,
        /// How far the geofence lies outside the region and the start, metres.
        #[arg(long = "fence-margin", default_value_t = 10.0)]
        fence_margin: f64,
        /// Export even when the plan fails verification against SCENARIO.
        #[arg(long)]
        unverified: bool,
        /// For a repair plan: the plan it repairs (repeat for chained
        /// repairs, oldest first). Each is verified first.
        #[arg(long = "base", value_name = "BASE_PLAN")]
        bases: Vec<PathBuf>,
        /// For a repair plan: every UAV that failed since the first plan,
        /// comma-separated (compared with the plan's own list).
        #[arg(long, value_delimiter = ',', requires = "bases")]
        failed: Vec<String>,
    },
    /// Write an interactive page (one self-contained HTML file) that plays the plan in time.
    View {
        /// Scenario file (JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV).
        scenario: PathBuf,
        /// Plan file.
        plan: PathBuf,
        /// Write the page here instead of standard output.
        #[arg(short = 'o', long = "output")]
        output: Option<PathBuf>,
        /// For a repair plan: the plan it repairs (repeat for chained
        /// repairs, oldest first). Each is verified first.
        #[arg(long = "base", value_name = "BASE_PLAN")]
        bases: Vec<PathBuf>,
        /// For a repair plan: every UAV that failed since the first plan,
        /// comma-separated (compared with the plan's own list).
        #[arg(long, value_delimiter = ',', requires = "bases")]
        failed: Vec<String>,
        /// Layout of every region: diagonals (the paper's), mst, steiner or perimeter; replaces the scenario's.
        #[arg(long, value_enum)]
        layout: Option<LayoutKind>,
        /// Formation altitude in metres, or auto, as `plan --altitude` was given.
        #[arg(long, allow_negative_numbers = true)]
        altitude: Option<Altitude>,
    },
    /// Run every solver on an embedded scenario like the paper's Fig. 4.
    Demo {
        /// Folder for the scenario, plans and pictures.
        #[arg(long = "out", default_value = "cofre-demo")]
        out: PathBuf,
    },
}

/// Reads `--origin LON,LAT`.
fn origin_flag(text: &str) -> Result<GeoFrame, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let numbers: Option<Vec<f64>> = parts.iter().map(|p| p.parse().ok()).collect();
    match numbers.as_deref() {
        Some(&[lon, lat]) => {
            GeoFrame::new(lon, lat, 0.0).map_err(|e| format!("--origin {text:?}: {e}"))
        }
        _ => Err(format!(
            "--origin {text:?}: expected LON,LAT in degrees, such as {DEFAULT_ORIGIN}"
        )),
    }
}

/// Reads `--failed u7,u9`: ids trimmed, none empty, none twice.
fn failed_list(failed: &[String]) -> Result<Vec<String>, String> {
    if failed.iter().any(|f| f.trim().is_empty()) {
        return Err(format!("--failed {}: an empty UAV id", failed.join(",")));
    }
    let mut seen = std::collections::HashSet::new();
    if let Some(twice) = failed.iter().map(|f| f.trim()).find(|f| !seen.insert(*f)) {
        return Err(format!(
            "--failed {}: {twice:?} is listed twice",
            failed.join(",")
        ));
    }
    Ok(failed.iter().map(|f| f.trim().to_string()).collect())
}

/// Parses the command line. On `--help` or `--version` prints and returns
/// exit 0; on a usage error prints the first line of clap's `error:` message
/// and returns exit 2.
pub fn parse(args: impl IntoIterator<Item = OsString>) -> Result<Config, ExitCode> {
    let args: Vec<OsString> = args.into_iter().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() => {
            // One line, as for every other bad input; `--help` has the rest.
            let text = e.render().to_string();
            let message: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let message = message.join(" ");
            // The command's own usage and help, when a command was named.
            let command = args.get(1).and_then(|a| a.to_str()).filter(|a| {
                <Cli as clap::CommandFactory>::command()
                    .find_subcommand(a)
                    .is_some()
            });
            let usage = text
                .lines()
                .find_map(|l| l.trim().strip_prefix("Usage: "))
                .filter(|_| command.is_some());
            let line = if message.starts_with("error:") {
                match usage {
                    Some(u) => format!("{message}; usage: {u}"),
                    None => message,
                }
            } else {
                // No subcommand: clap shows the help, whose first line is
                // the program's description.
                "error: no command given".to_string()
            };
            let help = match command {
                Some(c) => format!("cofre {c} --help"),
                None => "cofre --help".to_string(),
            };
            let _ = writeln!(std::io::stderr(), "{line} (see `{help}`)");
            return Err(ExitCode::from(2));
        }
        Err(e) => {
            // --help and --version: their text on standard output, whose
            // failure (other than a closed pipe) is an error like any other.
            let text = e.render().to_string();
            let mut out = std::io::stdout().lock();
            let written = out.write_all(text.as_bytes()).and_then(|()| out.flush());
            return Err(match written {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    let _ = writeln!(std::io::stderr(), "error: standard output: {e}");
                    ExitCode::from(2)
                }
            });
        }
    };
    validate(cli.command).map_err(|message| {
        let _ = writeln!(std::io::stderr(), "error: {message}");
        ExitCode::from(2)
    })
}

fn validate(command: Command) -> Result<Config, String> {
    Ok(match command {
        Command::Plan {
            scenario,
            solver,
            timing,
            output,
            svg,
            layout,
            deconflict,
            max_layers,
            objective,
            altitude,
        } => {
            if solver == Some(SolverChoice::All) {
                if objective == Some(Objective::Makespan) {
                    return Err("--solver all: compares the solvers of total distance; --objective makespan has one, bottleneck".into());
                }
                if svg.is_some() {
                    return Err("--solver all: every plan's SVG goes into the -o folder; --svg is for one solver".into());
                }
                if output.as_deref() == Some(Path::new("-")) {
                    return Err(
                        "--solver all: -o names a folder for the plans, not standard output".into(),
                    );
                }
                if max_layers > 1000 {
                    return Err(format!("--max-layers {max_layers}: at most 1000"));
                }
                return Ok(Config::Compare(CompareConfig {
                    scenario,
                    timing,
                    out: output,
                    layout,
                    altitude,
                    deconflict: cofre::plan::pipeline::DeconflictOptions {
                        mode: deconflict,
                        max_layers,
                    },
                }));
            }
            let solver = solver.map(|c| match c {
                SolverChoice::One(s) => s,
                SolverChoice::All => unreachable!("handled above"),
            });
            let solver = Solver::for_objective(objective, solver).map_err(|s| match s {
                Solver::Bottleneck => "--objective distance: --solver bottleneck minimises the time to form; use optimal, greedy, ilp or capt".to_string(),
                s => format!("--objective makespan: solved by bottleneck; --solver {s} minimises distance"),
            })?;
            if max_layers > 1000 {
                return Err(format!("--max-layers {max_layers}: at most 1000"));
            }
            let deconflict = cofre::plan::pipeline::DeconflictOptions {
                mode: deconflict,
                max_layers,
            };
            let timing = solver.timing_for(timing).map_err(|fixed| {
                format!(
                    "--timing {}: solver `{solver}` flies {} only",
                    timing.expect("a timing was asked for").name(),
                    fixed.name()
                )
            })?;
            Config::Plan(PlanConfig {
                scenario,
                solver,
                timing,
                output: dash_is_stdout(output),
                svg,
                layout,
                altitude,
                deconflict,
            })
        }
        Command::Verify {
            scenario,
            plan,
            json,
            failures,
            bases,
            failed,
            layout,
            altitude,
        } => {
            if let Some(k) = failures
                && !(1..=cofre::barrier::failures::MAX_FAILURES).contains(&k)
            {
                return Err(format!(
                    "--failures {k}: only 1 or {} simultaneous failures are supported",
                    cofre::barrier::failures::MAX_FAILURES
                ));
            }
            Config::Verify(VerifyConfig {
                scenario,
                plan,
                json,
                failures,
                chain: Chain {
                    bases,
                    failed: failed_list(&failed)?,
                },
                layout,
                altitude,
            })
        }
        Command::Certify {
            scenario,
            input,
            json,
            svg,
            altitude,
        } => Config::Certify(CertifyConfig {
            scenario,
            input,
            json,
            svg,
            altitude,
        }),
        Command::Intrude {
            mut files,
            paths,
            seed,
            svg,
            json,
            altitude,
        } => {
            if paths == 0 || paths > MAX_PATHS {
                return Err(format!(
                    "--paths {paths}: fly at least 1 and at most {MAX_PATHS} paths per type"
                ));
            }
            let plan = files.pop().expect("clap requires a plan");
            if altitude.is_some() && files.is_empty() {
                return Err(
                    "--altitude: give SCENARIO PLAN (a plan alone has no sensor to fly)".into(),
                );
            }
            Config::Intrude(IntrudeConfig {
                scenario: files.pop(),
                plan,
                paths,
                seed,
                svg,
                json,
                altitude,
            })
        }
        Command::Repair {
            scenario,
            plan,
            failed,
            bases,
            output,
            svg,
            layout,
            altitude,
        } => Config::Repair(RepairConfig {
            scenario,
            plan,
            failed: failed_list(&failed)?,
            bases,
            output: dash_is_stdout(output),
            svg,
            layout,
            altitude,
        }),
        Command::Positions { scenario, layout } => {
            Config::Positions(PositionsConfig { scenario, layout })
        }
        Command::Layout {
            scenario,
            layout,
            json,
            svg,
        } => Config::Layout(LayoutConfig {
            scenario,
            layout,
            json,
            svg,
        }),
        Command::Experiment {
            config,
            out,
            quick,
            sides,
            aspect_ratios,
            sensing_ranges,
            fleet_factors,
            safety_distances,
            speed,
            solvers,
            timings,
            seeds,
            first_seed,
            threads,
            shapes,
            layouts,
            deconflicts,
            shard,
            merge,
            fast_fractions,
            fast_factor,
            long_fractions,
            long_factor,
        } => {
            let shard = match shard {
                None => cofre::experiment::Shard::WHOLE,
                Some(text) => text.parse().map_err(|e| format!("--shard {e}"))?,
            };
            if let Some(n) = threads
                && !(1..=cofre::experiment::config::MAX_THREADS).contains(&n)
            {
                return Err(format!(
                    "--threads {n}: use at least 1 and at most {} threads",
                    cofre::experiment::config::MAX_THREADS
                ));
            }
            Config::Experiment(ExperimentConfig {
                config,
                overrides: Box::new(cofre::experiment::config::Overrides {
                    sides,
                    aspect_ratios,
                    sensing_ranges,
                    fleet_factors,
                    safety_distances,
                    speed,
                    solvers,
                    timings,
                    seeds,
                    first_seed,
                    shapes,
                    layouts,
                    deconflicts,
                    fast_fractions,
                    fast_factor,
                    long_fractions,
                    long_factor,
                }),
                quick,
                out,
                threads,
                shard,
                merge,
            })
        }
        Command::Generate {
            width,
            height,
            range,
            uavs,
            seed,
            safety_distance,
            speed,
            shape,
            layout,
            geojson,
            origin,
            output,
        } => Config::Generate(GenerateConfig {
            geojson: geojson
                .then(|| origin_flag(origin.as_deref().unwrap_or(DEFAULT_ORIGIN)))
                .transpose()?,
            params: GenerateParams {
                width,
                height,
                sensing_range: range,
                uavs,
                seed,
                safety_distance,
                speed,
                shape: shape.unwrap_or_default(),
                layout: layout.unwrap_or_default(),
            },
            output: dash_is_stdout(output),
        }),
        Command::Export {
            mut files,
            format,
            out,
            output,
            origin,
            altitude,
            hold,
            rate,
            fence_margin,
            unverified,
            layout,
            bases,
            failed,
        } => {
            let target = match (out, output) {
                (Some(dir), None) => ExportTarget::Folder(dir),
                (None, Some(file)) if file.as_os_str() == "-" && format.single_file() => {
                    ExportTarget::Stdout
                }
                (None, Some(file)) if format.single_file() => ExportTarget::File(file),
                (None, Some(_)) => {
                    return Err(format!(
                        "-o: `{}` writes one file per UAV; give --out DIR",
                        format.name()
                    ));
                }
                _ => return Err("give --out DIR (or -o FILE for geojson and skybrush)".into()),
            };
            let plan = files.pop().expect("clap requires a plan");
            if files.is_empty() && !bases.is_empty() {
                return Err(
                    "--base: give SCENARIO PLAN (a plan alone is exported unverified)".into(),
                );
            }
            Config::Export(ExportConfig {
                scenario: files.pop(),
                plan,
                format,
                target,
                flags: ExportFlags {
                    origin: origin.as_deref().map(origin_flag).transpose()?,
                    altitude,
                    hold,
                    rate,
                    fence_margin,
                    unverified,
                    layout,
                    chain: Chain {
                        bases,
                        failed: failed_list(&failed)?,
                    },
                },
            })
        }
        Command::View {
            scenario,
            plan,
            output,
            bases,
            failed,
            layout,
            altitude,
        } => Config::View(ViewConfig {
            scenario,
            plan,
            output: dash_is_stdout(output),
            chain: Chain {
                bases,
                failed: failed_list(&failed)?,
            },
            layout,
            altitude,
        }),
        Command::Demo { out } => Config::Demo(DemoConfig { out }),
    })
}

/// `-o -` is standard output, as it is for most command-line tools (a file
/// named `-` is still reachable as `./-`).
fn dash_is_stdout(output: Option<PathBuf>) -> Option<PathBuf> {
    output.filter(|p| p.as_os_str() != "-")
}

/// An `--svg` target: a file (`-` is refused: standard output may hold
/// the command's main output, and a picture is not text to pipe).
fn svg_file(value: &str) -> Result<PathBuf, String> {
    if value == "-" {
        return Err("the picture goes to a file: give its name (a file named `-` is ./-)".into());
    }
    Ok(PathBuf::from(value))
}
