//! What each command does, over the library: one module a command.
//!
//! Every command follows one order: reserve its output files (so that an
//! unwritable or clobbering target fails before any work), read its inputs,
//! compute, print to standard output and error, and only then commit the
//! files ([`Outputs::commit`]), all together. An error at any step exits 2
//! with no file of the run written.

mod certify;
mod compare;
mod demo;
mod experiment;
mod export;
mod generate;
mod intrude;
mod layout;
mod plan;
mod repair;
mod verify;
mod view;

pub(crate) use crate::args::*;
pub(crate) use crate::console::{Console, Outcome};
pub(crate) use crate::io::{OutputId, Outputs, StagedDir};
use anyhow::{Context, Result, anyhow, bail};
use cofre::barrier::disks::sensing_radius;
use cofre::barrier::layout::LayoutKind;
use cofre::geometry::{Num, Point};
use cofre::output::svg::{Caption, PathStyle};
use cofre::plan::input::{parse_json, read_text};
use cofre::plan::pipeline::{self, Planner};
use cofre::plan::report::{Check, CheckName, Status};
use cofre::plan::scenario::{
    Altitude, AltitudeError, Loaded, MAX_POSITIONS, Scenario, ScenarioFile, Uav,
};
use cofre::plan::{Plan, PlanPosition};
use cofre::solvers::Solver;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;
use strum::VariantArray;

/// Runs a validated command.
pub fn run(config: Config, console: &Console) -> Result<Outcome> {
    match &config {
        Config::Plan(c) => plan::run(console, c),
        Config::Compare(c) => compare::run(console, c),
        Config::Verify(c) => verify::run(console, c),
        Config::Certify(c) => certify::run(console, c),
        Config::Intrude(c) => intrude::run(console, c),
        Config::Repair(c) => repair::run(console, c),
        Config::Experiment(c) => experiment::run(console, c),
        Config::Positions(c) => layout::positions(console, c),
        Config::Layout(c) => layout::run(console, c),
        Config::Generate(c) => generate::run(console, c),
        Config::Export(c) => export::run(console, c),
        Config::View(c) => view::run(console, c),
        Config::Demo(c) => demo::run(console, c),
    }
}

/// Runs `work` with `out` made a folder: the folders this creates are
/// taken away again (deepest first, only while empty: nothing of anyone
/// else's is removed) when it fails, or when the run is interrupted.
fn in_new_folder(out: &Path, work: impl FnOnce() -> Result<Outcome>) -> Result<Outcome> {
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
        crate::io::record_created_folder(dir);
    }
    let result = work();
    if result.is_err() {
        remove_created();
    }
    result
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
        None => {
            outputs.check_stdout()?;
            console.out(&text)
        }
    }
}

/// Reads and validates a scenario; with `--layout`, every region takes that
/// layout (before validation: a file valid only with it is judged with it).
fn load_scenario(path: &Path, layout: Option<LayoutKind>) -> Result<Scenario> {
    load_scenario_at(path, layout, None)
}

/// [`load_scenario`], with `--altitude` the formation at that altitude
/// ([`ScenarioFile::with_altitude`]): the file is edited, then validated.
fn load_scenario_at(
    path: &Path,
    layout: Option<LayoutKind>,
    altitude: Option<Altitude>,
) -> Result<Scenario> {
    load(path, layout, altitude, Loaded::validate)
}

/// [`load_scenario`] for `layout` and `positions`: any fleet passes
/// ([`Loaded::validate_for_layout`]), as they show what a fleet must fill.
fn load_for_layout(path: &Path, layout: Option<LayoutKind>) -> Result<Scenario> {
    load(path, layout, None, Loaded::validate_for_layout)
}

fn load(
    path: &Path,
    layout: Option<LayoutKind>,
    altitude: Option<Altitude>,
    validate: fn(Loaded) -> Result<Scenario, cofre::plan::scenario::ScenarioError>,
) -> Result<Scenario> {
    let mut loaded = Loaded::read(path)?;
    if layout.is_none() && altitude.is_none() {
        return Ok(validate(loaded)?);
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
    let edited = match validate(loaded) {
        Ok(s) => return Ok(s),
        Err(e) => e,
    };
    // Only `--layout`, and the file is valid without it: the flag is the
    // problem, and the message says so.
    if let (Some(kind), None, cofre::plan::scenario::ScenarioError::Invalid { invalidity, .. }) =
        (layout, altitude, &edited)
        && validate(original).is_ok()
    {
        bail!("{}: with --layout {kind}: {invalidity}", path.display());
    }
    Err(edited.into())
}

/// `one` for 1, `many` otherwise.
fn plural(n: usize, one: &'static str, many: &'static str) -> &'static str {
    if n == 1 { one } else { many }
}

/// Says on standard error which regions got `steiner` because they name
/// no layout and cannot carry the default diagonals (one line each).
fn note_defaulted_layouts(console: &Console, scenario: &Scenario) -> Result<()> {
    let single = scenario.file().region.is_some();
    for id in scenario.file().defaulted_layouts() {
        // A lone `region` without an id of its own is "the region".
        let which = if single && id == "region" {
            "the region".to_string()
        } else {
            format!("region \"{}\"", cofre::plan::report::printable(&id))
        };
        console.note(&format!(
            "note: {which}: no layout given, and the default `diagonals` leaves this concave polygon: using `steiner` (set \"layout\" to choose another)"
        ))?;
    }
    Ok(())
}

/// Refuses a plan made for another scenario (or another `--altitude`): its
/// formation would be judged with the wrong ranges.
fn made_for(path: &Path, scenario: &Scenario, plan: &Plan) -> Result<()> {
    let check = cofre::plan::verify::made_for(scenario, plan);
    if check.status == Status::Fail {
        bail!(
            "{}: not a plan of this scenario ({}); give the scenario and --altitude it was made with",
            path.display(),
            check.detail
        );
    }
    Ok(())
}

/// Loads the base plans of a repair, oldest first.
fn load_bases(bases: &[PathBuf]) -> Result<Vec<Plan>> {
    bases.iter().map(|b| Ok(Plan::load(b)?)).collect()
}

/// Verifies `plan` against `scenario` on the chain it stands on: a repair
/// plan's bases and the failures the operator lists (`--base`, `--failed`).
fn verify_on(
    scenario: &Scenario,
    plan: &Plan,
    chain: &Chain,
) -> Result<cofre::plan::report::Verification> {
    let bases = load_bases(&chain.bases)?;
    Ok(if chain.failed.is_empty() {
        cofre::plan::verify::verify(scenario, plan, &bases)
    } else {
        cofre::plan::verify::verify_repair(scenario, plan, &bases, &chain.failed)
    })
}

fn inputs<'a>(first: &'a Path, rest: &'a [PathBuf]) -> Vec<&'a Path> {
    std::iter::once(first)
        .chain(rest.iter().map(PathBuf::as_path))
        .collect()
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
