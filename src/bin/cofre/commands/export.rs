//! `cofre export`: a plan as flight files (GeoJSON, QGroundControl, Skybrush, WPL).

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &ExportConfig) -> Result<Outcome> {
    let (scenario, plan_path, format, target, flags) = (
        c.scenario.as_deref(),
        c.plan.as_path(),
        c.format,
        &c.target,
        &c.flags,
    );
    use cofre::output::export::{ExportError, ExportOptions, export_to, preflight};
    let inputs: Vec<&Path> = scenario
        .into_iter()
        .chain([plan_path])
        .chain(flags.chain.bases.iter().map(PathBuf::as_path))
        .collect();
    let mut outputs = Outputs::new(&inputs);
    let (file, staged) = match target {
        ExportTarget::File(path) => (Some(outputs.reserve(path)?), None),
        ExportTarget::Stdout => (None, None),
        ExportTarget::Folder(dir) => {
            if format.single_file() && dir.is_file() {
                bail!(
                    "--out {}: is a file, and --out names the folder for the files; give -o {0} to write the one {} file",
                    dir.display(),
                    format.name()
                );
            }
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
    let explain = |e: ExportError| match e {
        ExportError::Option { name, value, rule } => {
            anyhow!("--{} {}: {rule}", name.replace('_', "-"), Num(value))
        }
        ExportError::NoFrame(format) => anyhow!(
            "{}: the plan has no geographic frame (its scenario was in metres); `{format}` files need longitude and latitude: give --origin LON,LAT for the plan's (0, 0)",
            plan_path.display()
        ),
        ExportError::Grounded(altitude) => anyhow!(
            "{}: the formation altitude is {} m, at or below the frame's height: give --altitude M (or `altitude` in the scenario) for missions that fly",
            plan_path.display(),
            Num(altitude)
        ),
        ExportError::TooManySamples(_) => anyhow!("{}: {e} (--rate)", plan_path.display()),
        ExportError::Write { .. } => anyhow!("{e}"),
        _ => anyhow!("{}: {e}", plan_path.display()),
    };
    // Every check on the plan and the options before the verification (a
    // bad flag is bad input whatever the plan), the files after it.
    preflight(&plan, format, &options).map_err(explain)?;
    // Said once the files are written (an error is then the one line).
    let note = match scenario {
        Some(path) => {
            let scenario = load_scenario(path, flags.layout)?;
            // A sensor cone sees what its altitude lets it: flying the
            // formation elsewhere than it was verified breaks the barrier.
            if let (Some(asked), Some(_)) = (flags.altitude, scenario.sensor()) {
                let verified = scenario.altitude().unwrap_or(0.0);
                if asked != verified {
                    bail!(
                        "--altitude {}: {} flies a sensor cone whose footprint is verified at {} m; another altitude changes what the sensors see (plan again with --altitude {0})",
                        Num(asked),
                        path.display(),
                        Num(verified)
                    );
                }
            }
            let v = verify_on(&scenario, &plan, &flags.chain)?;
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
                Some(format!("warning: {what}; exporting it as asked"))
            } else {
                None
            }
        }
        None => Some(format!(
            "note: {} is not verified against a scenario (give SCENARIO PLAN to verify it first)",
            plan_path.display()
        )),
    };
    // The files go straight to their staged places, one at a time.
    let mut sink = Sink {
        place: match (file, &staged) {
            (Some(id), _) => Place::File(&mut outputs, id),
            (None, Some(dir)) => Place::Folder(dir),
            (None, None) => Place::Stdout,
        },
        first: None,
        flights: 0,
    };
    export_to(&plan, format, &options, &mut sink).map_err(|e| match e {
        // The sink's own failure: name the file the user gave.
        ExportError::Write {
            file: name,
            message,
        } => match target {
            ExportTarget::File(path) => anyhow!("{}: cannot write: {message}", path.display()),
            ExportTarget::Folder(dir) => {
                anyhow!("--out {}: cannot write {name}: {message}", dir.display())
            }
            ExportTarget::Stdout => anyhow!("standard output: {message}"),
        },
        e => explain(e),
    })?;
    let (flights, first) = (sink.flights, sink.first.take());
    let place = match (file, staged) {
        (Some(_), _) => {
            outputs.commit()?;
            format!("in {}", target_path(target))
        }
        (None, Some(staged)) => {
            staged.replace().map_err(|e| anyhow!("--out {e}"))?;
            format!(
                "in {} (with its {})",
                target_path(target),
                cofre::output::export::INDEX
            )
        }
        (None, None) => {
            outputs.check_stdout()?;
            console.out_bytes(&first.unwrap_or_default())?;
            "on standard output".to_string()
        }
    };
    if let Some(note) = note {
        console.note(&note)?;
    }
    console.note(&format!(
        "export: {} {} {} for {} {} {place}",
        flights,
        format.name(),
        plural(flights, "file", "files"),
        plan.moves.len(),
        plural(plan.moves.len(), "UAV", "UAVs"),
    ))?;
    // A UAV that serves no position gets no flight file: say which.
    let grounded: Vec<&String> = plan.idle.iter().chain(&plan.unassigned).collect();
    if !grounded.is_empty() {
        const SHOWN: usize = 10;
        let mut ids: Vec<String> = grounded
            .iter()
            .take(SHOWN)
            .map(|id| cofre::plan::report::printable(id))
            .collect();
        if grounded.len() > SHOWN {
            ids.push(format!("… ({} more)", grounded.len() - SHOWN));
        }
        console.note(&format!(
            "export: {} {} no flight and {} where {} (idle or unassigned): {}",
            grounded.len(),
            plural(grounded.len(), "UAV gets", "UAVs get"),
            plural(grounded.len(), "stays", "stay"),
            plural(grounded.len(), "it stands", "they stand"),
            ids.join(", ")
        ))?;
    }
    Ok(Outcome::Success)
}

/// Where a file or folder export went.
fn target_path(target: &ExportTarget) -> String {
    match target {
        ExportTarget::File(p) | ExportTarget::Folder(p) => p.display().to_string(),
        ExportTarget::Stdout => "standard output".into(),
    }
}

/// Where the export's files go.
enum Place<'a> {
    /// `-o FILE`: the first file (the flight file), not the index.
    File(&'a mut Outputs, OutputId),
    /// `--out DIR`: every file, staged.
    Folder(&'a StagedDir),
    /// `-o -`: the first file, kept for standard output.
    Stdout,
}

/// The command's [`cofre::output::export::Sink`].
struct Sink<'a> {
    place: Place<'a>,
    /// For standard output: the flight file's bytes.
    first: Option<Vec<u8>>,
    /// How many flight files (not the index) were written.
    flights: usize,
}

impl cofre::output::export::Sink for Sink<'_> {
    fn file(
        &mut self,
        name: &str,
        write: &mut dyn FnMut(
            &mut dyn cofre::output::export::WriteSeek,
        ) -> Result<(), cofre::output::export::ExportError>,
    ) -> Result<(), cofre::output::export::ExportError> {
        use cofre::output::export::{ExportError, INDEX};
        let failed = |what: &str, e: &dyn std::fmt::Display| ExportError::Write {
            file: what.to_string(),
            message: e.to_string(),
        };
        let index = name == INDEX;
        if !index {
            self.flights += 1;
        }
        match &mut self.place {
            Place::File(outputs, id) => {
                if index || self.flights > 1 {
                    return Ok(());
                }
                match outputs.staged_file(*id) {
                    Some(f) => write(f),
                    None => {
                        // A device: its bytes, at commit.
                        let mut bytes = std::io::Cursor::new(Vec::new());
                        write(&mut bytes)?;
                        outputs.set(*id, bytes.into_inner());
                        Ok(())
                    }
                }
            }
            Place::Folder(dir) => {
                let mut f = dir.create(name).map_err(|e| failed(name, &e))?;
                write(&mut f)?;
                f.sync_all().map_err(|e| failed(name, &e))
            }
            Place::Stdout => {
                if !index && self.first.is_none() {
                    let mut bytes = std::io::Cursor::new(Vec::new());
                    write(&mut bytes)?;
                    self.first = Some(bytes.into_inner());
                }
                Ok(())
            }
        }
    }
}
