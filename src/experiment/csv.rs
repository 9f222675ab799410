//! `results.csv`: one row per instance, solver and timing model.

use super::{Outcome, Row};

/// The columns, in order. The first twenty are the contract of issue 6;
/// `fleet_factor`, `safe`, `complete` and `status` (`ok`, `too-large`,
/// `infeasible`, or the error) follow, then `shape` and `layout`, then
/// `deconflict` (the mode), `layers`, `extra_distance` and
/// `extra_makespan` (see [`super::Measures`]).
pub const COLUMNS: [&str; 30] = [
    "seed",
    "width",
    "height",
    "sensing_range",
    "uavs",
    "positions",
    "safety_distance",
    "speed",
    "timing",
    "solver",
    "total_distance",
    "max_distance",
    "makespan",
    "crossings",
    "unassigned",
    "unfilled",
    "min_separation",
    "delayed",
    "certified",
    "solve_seconds",
    "fleet_factor",
    "safe",
    "complete",
    "status",
    "shape",
    "layout",
    "deconflict",
    "layers",
    "extra_distance",
    "extra_makespan",
];

/// Quotes a field when it holds a comma, quote or line break.
fn field(text: String) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text
    }
}

/// The whole file: header, then one line per row. Numbers use Rust's
/// shortest round-trip form, so a reader gets the exact doubles back.
///
/// # Examples
/// ```
/// use cofre::experiment::{Sweep, csv::{COLUMNS, to_csv}, run};
/// let sweep = Sweep { seeds: 1, sensing_ranges: vec![300.0], solvers: vec![cofre::solvers::Solver::Greedy], ..Sweep::quick() };
/// let text = to_csv(&run(&sweep, &|_, _| {}));
/// assert!(text.starts_with(&COLUMNS.join(",")));
/// ```
pub fn to_csv(rows: &[Row]) -> String {
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for row in rows {
        let j = &row.job;
        let mut cells: Vec<String> = vec![
            j.seed.to_string(),
            j.width.to_string(),
            j.height.to_string(),
            j.sensing_range.to_string(),
            j.uavs.to_string(),
            j.positions.to_string(),
            j.safety_distance.to_string(),
            j.speed.to_string(),
            row.timing.name().to_string(),
            row.solver.name().to_string(),
        ];
        let status = match &row.outcome {
            Outcome::Solved(m) => {
                cells.extend([
                    m.total_distance.to_string(),
                    m.max_distance.to_string(),
                    m.makespan.to_string(),
                    m.crossings.to_string(),
                    m.unassigned.to_string(),
                    m.unfilled.to_string(),
                    m.min_separation.to_string(),
                    m.delayed.to_string(),
                    m.certified.to_string(),
                    format!("{:.6}", m.solve_seconds),
                ]);
                "ok".to_string()
            }
            other => {
                cells.extend(std::iter::repeat_n(String::new(), 10));
                match other {
                    Outcome::TooLarge => "too-large".to_string(),
                    Outcome::Infeasible => "infeasible".to_string(),
                    Outcome::Error(e) => format!("error: {e}"),
                    Outcome::Solved(_) => unreachable!(),
                }
            }
        };
        cells.push(j.fleet_factor.to_string());
        match &row.outcome {
            Outcome::Solved(m) => cells.extend([m.safe.to_string(), m.complete.to_string()]),
            _ => cells.extend([String::new(), String::new()]),
        }
        cells.push(status);
        cells.push(j.shape.name().to_string());
        cells.push(j.layout.name().to_string());
        cells.push(row.deconflict.name().to_string());
        match &row.outcome {
            Outcome::Solved(m) => cells.extend([
                m.layers.to_string(),
                m.extra_distance.to_string(),
                m.extra_makespan.to_string(),
            ]),
            _ => cells.extend(std::iter::repeat_n(String::new(), 3)),
        }
        let line: Vec<String> = cells.into_iter().map(field).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}
