//! `results.csv`: one row per instance, solver and timing model.

use super::{Outcome, Row};

/// The columns, in order. The first twenty are the contract of issue 6;
/// `fleet_factor`, `safe`, `complete` and `status` (`ok`, `too-large`,
/// `infeasible`, or the error) follow, then `shape` and `layout`, then
/// `deconflict` (the mode), `layers`, `extra_distance` and
/// `extra_makespan` (see [`super::Measures`]), then the fleet mix:
/// `fast_fraction` and `fast_factor`, then the range mix: `long_fraction`,
/// `long_factor`, `spacing` and `serving`. A file of the 32 columns before
/// the range mix still reads (one range for all).
pub const COLUMNS: [&str; 36] = [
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
    "fast_fraction",
    "fast_factor",
    "long_fraction",
    "long_factor",
    "spacing",
    "serving",
];

/// How many columns a file had before the range mix.
const BEFORE_RANGE_MIX: usize = 32;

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
        cells.push(j.fast_fraction.to_string());
        cells.push(j.fast_factor.to_string());
        cells.push(j.long_fraction.to_string());
        cells.push(j.long_factor.to_string());
        match &row.outcome {
            Outcome::Solved(m) => cells.extend([m.spacing.to_string(), m.serving.to_string()]),
            _ => cells.extend([String::new(), String::new()]),
        }
        let line: Vec<String> = cells.into_iter().map(field).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}

/// Why a `results.csv` does not read back.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// The header is not [`COLUMNS`].
    #[error("line 1: the header is not cofre's results.csv header")]
    Header,
    /// A line with the wrong number of fields or a bad quote.
    #[error("line {line}: {found} fields, results.csv has {}", COLUMNS.len())]
    Fields {
        /// Line number (from 1).
        line: usize,
        /// Fields found.
        found: usize,
    },
    /// A field that does not read as its column's type.
    #[error("line {line}, column `{column}`: {value:?} {rule}")]
    Value {
        /// Line number (from 1).
        line: usize,
        /// Column name.
        column: &'static str,
        /// The field.
        value: String,
        /// What it should be.
        rule: &'static str,
    },
}

/// Splits one line into fields, undoing [`to_csv`]'s quoting (`None` on an
/// unterminated quote).
fn split(line: &str) -> Option<Vec<String>> {
    let mut fields = vec![String::new()];
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (false, ',') => fields.push(String::new()),
            (false, '"') if fields.last().is_some_and(String::is_empty) => quoted = true,
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                fields.last_mut()?.push('"');
            }
            (true, '"') => quoted = false,
            (_, c) => fields.last_mut()?.push(c),
        }
    }
    (!quoted).then_some(fields)
}

/// Reads a `results.csv` written by [`to_csv`] back into rows (numbers come
/// back exactly: they were written in shortest round-trip form; solve times
/// to the microsecond they were written with).
///
/// # Errors
/// [`CsvError`] naming the line and column of the first field that does not
/// read.
///
/// # Examples
/// ```
/// use cofre::experiment::{Sweep, csv::{from_csv, to_csv}, run};
/// let sweep = Sweep { seeds: 1, sensing_ranges: vec![250.0], ..Sweep::quick() };
/// let text = to_csv(&run(&sweep, &|_, _| {}));
/// assert_eq!(to_csv(&from_csv(&text).unwrap()), text);
/// ```
pub fn from_csv(text: &str) -> Result<Vec<Row>, CsvError> {
    use super::{Job, Measures};
    let mut lines = text.lines();
    let header = lines.next();
    let width = if header == Some(COLUMNS.join(",").as_str()) {
        COLUMNS.len()
    } else if header == Some(COLUMNS[..BEFORE_RANGE_MIX].join(",").as_str()) {
        BEFORE_RANGE_MIX
    } else {
        return Err(CsvError::Header);
    };
    let mut rows = Vec::new();
    for (n, line) in lines.enumerate() {
        let line_no = n + 2;
        let mut f = split(line).ok_or(CsvError::Fields {
            line: line_no,
            found: 0,
        })?;
        if f.len() != width {
            return Err(CsvError::Fields {
                line: line_no,
                found: f.len(),
            });
        }
        let range_mix = width == COLUMNS.len();
        if !range_mix {
            // One range for all: the columns the range mix added.
            f.extend(["0", "1.5", "", "0"].map(String::from));
        }
        fn get<T: std::str::FromStr>(
            f: &[String],
            line: usize,
            c: usize,
            rule: &'static str,
        ) -> Result<T, CsvError> {
            f[c].parse().map_err(|_| bad(f, line, c, rule))
        }
        fn bad(f: &[String], line: usize, c: usize, rule: &'static str) -> CsvError {
            // At most 80 characters of a hostile field in a message.
            let mut value: String = f[c].chars().take(80).collect();
            if value.len() < f[c].len() {
                value.push('…');
            }
            CsvError::Value {
                line,
                column: COLUMNS[c],
                value,
                rule,
            }
        }
        let at = |name: &str| COLUMNS.iter().position(|c| *c == name).expect("a column");
        let num = |name: &str| get::<f64>(&f, line_no, at(name), "is not a number");
        // A measure: a finite number, at least 0 unless `signed` (+∞ only
        // for a least separation: a plan with one UAV has no pair).
        let measure = |name: &str, signed: bool| -> Result<f64, CsvError> {
            let v = num(name)?;
            let ok = if name == "min_separation" {
                v >= 0.0
            } else {
                v.is_finite() && (signed || v >= 0.0)
            };
            if ok {
                Ok(v)
            } else {
                Err(bad(
                    &f,
                    line_no,
                    at(name),
                    if signed {
                        "is not a finite number"
                    } else {
                        "is not a finite number of at least 0"
                    },
                ))
            }
        };
        let count = |name: &str| get::<usize>(&f, line_no, at(name), "is not a count");
        let flag = |name: &str| get::<bool>(&f, line_no, at(name), "is not true or false");
        let job = Job {
            shape: get(&f, line_no, at("shape"), "is not a shape")?,
            layout: get(&f, line_no, at("layout"), "is not a layout")?,
            width: num("width")?,
            height: num("height")?,
            sensing_range: num("sensing_range")?,
            fleet_factor: num("fleet_factor")?,
            safety_distance: num("safety_distance")?,
            speed: num("speed")?,
            positions: count("positions")?,
            uavs: count("uavs")?,
            seed: get(&f, line_no, at("seed"), "is not a seed")?,
            fast_fraction: num("fast_fraction")?,
            fast_factor: num("fast_factor")?,
            long_fraction: num("long_fraction")?,
            long_factor: num("long_factor")?,
        };
        let status = &f[at("status")];
        let outcome = match status.as_str() {
            "ok" => Outcome::Solved(Measures {
                total_distance: measure("total_distance", false)?,
                max_distance: measure("max_distance", false)?,
                makespan: measure("makespan", false)?,
                crossings: count("crossings")?,
                unassigned: count("unassigned")?,
                unfilled: count("unfilled")?,
                min_separation: measure("min_separation", false)?,
                delayed: count("delayed")?,
                certified: flag("certified")?,
                safe: flag("safe")?,
                complete: flag("complete")?,
                solve_seconds: measure("solve_seconds", false)?,
                layers: count("layers")?,
                extra_distance: measure("extra_distance", true)?,
                extra_makespan: measure("extra_makespan", false)?,
                spacing: if range_mix {
                    measure("spacing", false)?
                } else {
                    num("sensing_range")?
                },
                serving: if range_mix {
                    count("serving")?
                } else {
                    count("positions")?.saturating_sub(count("unfilled")?)
                },
            }),
            "too-large" => Outcome::TooLarge,
            "infeasible" => Outcome::Infeasible,
            other => match other.strip_prefix("error: ") {
                Some(e) => Outcome::Error(e.to_string()),
                None => {
                    return Err(bad(
                        &f,
                        line_no,
                        at("status"),
                        "is not ok, too-large, infeasible or error: …",
                    ));
                }
            },
        };
        rows.push(Row {
            job,
            solver: get(&f, line_no, at("solver"), "is not a solver")?,
            timing: get(&f, line_no, at("timing"), "is not a timing model")?,
            deconflict: get(&f, line_no, at("deconflict"), "is not a deconfliction mode")?,
            outcome,
        });
    }
    Ok(rows)
}
