//! `cofre experiment`: sweeps over generated instances, and merging their slices.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &ExperimentConfig) -> Result<Outcome> {
    if !c.merge.is_empty() {
        return merge_experiments(console, &c.merge, &c.out);
    }
    let (config, overrides, quick, out) =
        (c.config.as_deref(), &*c.overrides, c.quick, c.out.as_path());
    let (threads, shard) = (c.threads, c.shard);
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
    sweep = sweep.with(overrides).map_err(|e| anyhow!(explain(&e)))?;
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

/// A sweep error about a value given on the command line, naming its
/// flag.
fn explain(e: &cofre::experiment::config::ConfigError) -> String {
    use cofre::experiment::config::ConfigError;
    let flag = |key: &str| format!("--{}", key.replace('_', "-"));
    match e {
        ConfigError::Value { field, value, rule } => format!("{}: {value} {rule}", flag(field)),
        ConfigError::Empty(field) => format!("{}: the list is empty", flag(field)),
        ConfigError::RangeBelowSafety { range, safety } => format!(
            "--sensing-ranges: {range} is below the safety distance {safety} (from --safety-distances)"
        ),
        ConfigError::TooManyInstances { count, limit } => {
            format!("{count} instances (cells × --seeds), more than the limit of {limit}")
        }
        other => other.to_string(),
    }
}

/// True when `name` is a file `cofre experiment` writes.
fn experiment_file(name: &str) -> bool {
    name == "results.csv" || name == "summary.md" || name == "sweep.toml" || name.ends_with(".svg")
}

fn check_experiment_folder(out: &Path, inputs: &[&Path]) -> Result<()> {
    check_owned_folder(out, "experiment", &experiment_file, inputs)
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
    let command = command.replacen(&std::env::args().next().unwrap_or_default(), "cofre", 1);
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
