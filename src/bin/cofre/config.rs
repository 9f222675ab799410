//! The typed configuration the command line is upgraded into: one
//! struct per command, every value parsed and checked (`args.rs` builds
//! them; `commands/` runs them).

use cofre::barrier::layout::LayoutKind;
use cofre::geometry::frame::GeoFrame;
use cofre::output::export::Format;
use cofre::plan::generate::GenerateParams;
use cofre::plan::scenario::Altitude;
use cofre::solvers::{Solver, Timing};
use std::path::PathBuf;

/// Where `cofre export` writes.
#[derive(Debug, Clone, PartialEq)]
pub enum ExportTarget {
    /// `--out DIR`.
    Folder(PathBuf),
    /// `-o FILE`.
    File(PathBuf),
    /// `-o -`: the one file on standard output.
    Stdout,
}

/// Where `generate --geojson` puts the box's corner by default: farmland
/// in the Beauce, France (longitude, latitude).
pub const DEFAULT_ORIGIN: &str = "1.6,48.3";

/// The most intruder paths per type.
pub const MAX_PATHS: usize = 10_000_000;

/// A validated command: one typed configuration per command.
#[derive(Debug)]
pub enum Config {
    /// `cofre plan`.
    Plan(PlanConfig),
    /// `cofre plan --solver all`.
    Compare(CompareConfig),
    /// `cofre verify`.
    Verify(VerifyConfig),
    /// `cofre certify`.
    Certify(CertifyConfig),
    /// `cofre intrude`.
    Intrude(IntrudeConfig),
    /// `cofre repair`.
    Repair(RepairConfig),
    /// `cofre experiment`.
    Experiment(ExperimentConfig),
    /// `cofre positions`.
    Positions(PositionsConfig),
    /// `cofre layout`.
    Layout(LayoutConfig),
    /// `cofre generate`.
    Generate(GenerateConfig),
    /// `cofre export`.
    Export(ExportConfig),
    /// `cofre view`.
    View(ViewConfig),
    /// `cofre demo`.
    Demo(DemoConfig),
}

/// `cofre plan`.
#[derive(Debug)]
pub struct PlanConfig {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Solver.
    pub solver: Solver,
    /// Timing model.
    pub timing: Timing,
    /// Plan output (standard output when `None`).
    pub output: Option<PathBuf>,
    /// SVG output.
    pub svg: Option<PathBuf>,
    /// `--layout`.
    pub layout: Option<LayoutKind>,
    /// `--altitude`.
    pub altitude: Option<Altitude>,
    /// `--deconflict` and `--max-layers`.
    pub deconflict: cofre::plan::pipeline::DeconflictOptions,
}

/// `cofre plan --solver all`.
#[derive(Debug)]
pub struct CompareConfig {
    /// Scenario file.
    pub scenario: PathBuf,
    /// `--timing`, for every solver that does not fix its own.
    pub timing: Option<Timing>,
    /// The folder for every plan, when given.
    pub out: Option<PathBuf>,
    /// `--layout`.
    pub layout: Option<LayoutKind>,
    /// `--altitude`.
    pub altitude: Option<Altitude>,
    /// `--deconflict` and `--max-layers`.
    pub deconflict: cofre::plan::pipeline::DeconflictOptions,
}

/// `cofre verify`.
#[derive(Debug)]
pub struct VerifyConfig {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Plan file.
    pub plan: PathBuf,
    /// JSON report.
    pub json: bool,
    /// Failure sets to test (`--failures K`).
    pub failures: Option<usize>,
    /// For a repair plan: its bases and failures.
    pub chain: Chain,
    /// `--layout`.
    pub layout: Option<LayoutKind>,
    /// `--altitude`.
    pub altitude: Option<Altitude>,
}

/// What a repair plan stands on, for the commands that verify one
/// (`verify`, `export`, `view`): `--base` and `--failed`.
#[derive(Debug, Default)]
pub struct Chain {
    /// Base plans, oldest first (`--base`, repeated).
    pub bases: Vec<PathBuf>,
    /// Every UAV that failed since the first plan (`--failed`).
    pub failed: Vec<String>,
}

/// `cofre certify`.
#[derive(Debug)]
pub struct CertifyConfig {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Plan or points file.
    pub input: PathBuf,
    /// JSON output.
    pub json: bool,
    /// SVG output.
    pub svg: Option<PathBuf>,
    /// `--altitude`.
    pub altitude: Option<Altitude>,
}

/// `cofre intrude`.
#[derive(Debug)]
pub struct IntrudeConfig {
    /// Scenario file (the region and range to use), when given.
    pub scenario: Option<PathBuf>,
    /// Plan file.
    pub plan: PathBuf,
    /// Paths per type (at least 1).
    pub paths: usize,
    /// Seed.
    pub seed: u64,
    /// SVG output.
    pub svg: Option<PathBuf>,
    /// JSON output.
    pub json: bool,
    /// `--altitude`.
    pub altitude: Option<Altitude>,
}

/// `cofre repair`.
#[derive(Debug)]
pub struct RepairConfig {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Standing plan.
    pub plan: PathBuf,
    /// Failed UAV ids (at least one, none empty).
    pub failed: Vec<String>,
    /// Base plans of the standing plan, oldest first.
    pub bases: Vec<PathBuf>,
    /// `--layout`.
    pub layout: Option<LayoutKind>,
    /// Plan output (standard output when `None`).
    pub output: Option<PathBuf>,
    /// SVG output.
    pub svg: Option<PathBuf>,
    /// `--altitude`.
    pub altitude: Option<Altitude>,
}

/// `cofre experiment`.
#[derive(Debug)]
pub struct ExperimentConfig {
    /// Sweep file.
    pub config: Option<PathBuf>,
    /// Command-line values, applied after the file.
    pub overrides: Box<cofre::experiment::config::Overrides>,
    /// Start from the quick sweep.
    pub quick: bool,
    /// Output folder.
    pub out: PathBuf,
    /// Worker threads (at least 1).
    pub threads: Option<usize>,
    /// The slice of the sweep to run.
    pub shard: cofre::experiment::Shard,
    /// Experiment folders to merge instead of running (empty: run).
    pub merge: Vec<PathBuf>,
}

/// `cofre positions`.
#[derive(Debug)]
pub struct PositionsConfig {
    /// Scenario file.
    pub scenario: PathBuf,
    /// `--layout`.
    pub layout: Option<LayoutKind>,
}

/// `cofre layout`.
#[derive(Debug)]
pub struct LayoutConfig {
    /// Scenario file.
    pub scenario: PathBuf,
    /// `--layout`.
    pub layout: Option<LayoutKind>,
    /// JSON output.
    pub json: bool,
    /// SVG output.
    pub svg: Option<PathBuf>,
}

/// `cofre generate`.
#[derive(Debug)]
pub struct GenerateConfig {
    /// Generator parameters.
    pub params: GenerateParams,
    /// `--geojson`: write GeoJSON with this frame (origin at the box's
    /// corner).
    pub geojson: Option<GeoFrame>,
    /// Output (standard output when `None`).
    pub output: Option<PathBuf>,
}

/// `cofre export`.
#[derive(Debug)]
pub struct ExportConfig {
    /// Scenario file, when given.
    pub scenario: Option<PathBuf>,
    /// Plan file.
    pub plan: PathBuf,
    /// Format.
    pub format: Format,
    /// Where to write.
    pub target: ExportTarget,
    /// The options beyond the files.
    pub flags: ExportFlags,
}

/// `cofre view`.
#[derive(Debug)]
pub struct ViewConfig {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Plan file.
    pub plan: PathBuf,
    /// Page output (standard output when `None`).
    pub output: Option<PathBuf>,
    /// For a repair plan: its bases and failures.
    pub chain: Chain,
    /// `--layout`.
    pub layout: Option<LayoutKind>,
    /// `--altitude`.
    pub altitude: Option<Altitude>,
}

/// `cofre demo`.
#[derive(Debug)]
pub struct DemoConfig {
    /// Output folder.
    pub out: PathBuf,
}

/// `cofre export`'s options beyond the files.
#[derive(Debug)]
pub struct ExportFlags {
    /// `--origin`, for plans without a frame.
    pub origin: Option<GeoFrame>,
    /// `--altitude`.
    pub altitude: Option<f64>,
    /// `--hold`.
    pub hold: f64,
    /// `--rate`.
    pub rate: f64,
    /// `--fence-margin`.
    pub fence_margin: f64,
    /// `--unverified`.
    pub unverified: bool,
    /// `--layout`.
    pub layout: Option<LayoutKind>,
    /// For a repair plan: its bases and failures.
    pub chain: Chain,
}
