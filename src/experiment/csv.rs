//! `results.csv`: one row per instance, solver and timing model, written and
//! read by the `csv` crate through one serde record (`Record`), so that a
//! field holding a comma, a quote or a line break (an error's text) reads
//! back as it was written.

use super::{Job, Measures, Outcome, Row};
use crate::barrier::layout::LayoutKind;
use crate::plan::generate::Shape;
use crate::plan::pipeline::Deconfliction;
use crate::solvers::{Solver, Timing};
use serde::{Deserialize, Serialize};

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

/// A field written with its type's `Display` (for numbers, Rust's
/// shortest round-trip form: `1000`, `0.1`, `inf`, so that a reader gets
/// the exact double back; enums by name) and read with its `FromStr`.
mod text {
    use serde::{Deserialize, Deserializer, Serializer};
    use std::fmt::Display;
    use std::str::FromStr;

    pub fn serialize<T: Display, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(v)
    }

    pub fn deserialize<'de, T: FromStr, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        let text = String::deserialize(d)?;
        text.parse()
            .map_err(|_| serde::de::Error::custom("does not read"))
    }

    /// An optional field: an empty field is `None`.
    pub mod optional {
        use super::*;

        pub fn serialize<T: Display, S: Serializer>(
            v: &Option<T>,
            s: S,
        ) -> Result<S::Ok, S::Error> {
            match v {
                Some(v) => s.collect_str(v),
                None => s.serialize_str(""),
            }
        }

        pub fn deserialize<'de, T: FromStr, D: Deserializer<'de>>(
            d: D,
        ) -> Result<Option<T>, D::Error> {
            let text = String::deserialize(d)?;
            if text.is_empty() {
                return Ok(None);
            }
            text.parse()
                .map(Some)
                .map_err(|_| serde::de::Error::custom("does not read"))
        }
    }
}

/// An optional solve time, written to the microsecond.
mod micros {
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => s.collect_str(&format_args!("{v:.6}")),
            None => s.serialize_str(""),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        super::text::optional::deserialize(d)
    }
}

/// One line of `results.csv`, field by field in [`COLUMNS`] order; the
/// measures are empty unless the run was solved.
#[derive(Serialize, Deserialize)]
struct Record {
    #[serde(with = "text")]
    seed: u64,
    #[serde(with = "text")]
    width: f64,
    #[serde(with = "text")]
    height: f64,
    #[serde(with = "text")]
    sensing_range: f64,
    #[serde(with = "text")]
    uavs: usize,
    #[serde(with = "text")]
    positions: usize,
    #[serde(with = "text")]
    safety_distance: f64,
    #[serde(with = "text")]
    speed: f64,
    #[serde(with = "text")]
    timing: Timing,
    #[serde(with = "text")]
    solver: Solver,
    #[serde(with = "text::optional")]
    total_distance: Option<f64>,
    #[serde(with = "text::optional")]
    max_distance: Option<f64>,
    #[serde(with = "text::optional")]
    makespan: Option<f64>,
    #[serde(with = "text::optional")]
    crossings: Option<usize>,
    #[serde(with = "text::optional")]
    unassigned: Option<usize>,
    #[serde(with = "text::optional")]
    unfilled: Option<usize>,
    #[serde(with = "text::optional")]
    min_separation: Option<f64>,
    #[serde(with = "text::optional")]
    delayed: Option<usize>,
    #[serde(with = "text::optional")]
    certified: Option<bool>,
    #[serde(with = "micros")]
    solve_seconds: Option<f64>,
    #[serde(with = "text")]
    fleet_factor: f64,
    #[serde(with = "text::optional")]
    safe: Option<bool>,
    #[serde(with = "text::optional")]
    complete: Option<bool>,
    #[serde(with = "text")]
    status: String,
    #[serde(with = "text")]
    shape: Shape,
    #[serde(with = "text")]
    layout: LayoutKind,
    #[serde(with = "text")]
    deconflict: Deconfliction,
    #[serde(with = "text::optional")]
    layers: Option<usize>,
    #[serde(with = "text::optional")]
    extra_distance: Option<f64>,
    #[serde(with = "text::optional")]
    extra_makespan: Option<f64>,
    #[serde(with = "text")]
    fast_fraction: f64,
    #[serde(with = "text")]
    fast_factor: f64,
    // The range mix: absent in files from before it (one range for all).
    #[serde(with = "text", default)]
    long_fraction: f64,
    #[serde(with = "text", default = "default_long_factor")]
    long_factor: f64,
    #[serde(with = "text::optional", default)]
    spacing: Option<f64>,
    #[serde(with = "text::optional", default)]
    serving: Option<usize>,
}

fn default_long_factor() -> f64 {
    1.5
}

impl Record {
    fn of(row: &Row) -> Record {
        let j = &row.job;
        let m = match &row.outcome {
            Outcome::Solved(m) => Some(m),
            _ => None,
        };
        Record {
            seed: j.seed,
            width: j.width,
            height: j.height,
            sensing_range: j.sensing_range,
            uavs: j.uavs,
            positions: j.positions,
            safety_distance: j.safety_distance,
            speed: j.speed,
            timing: row.timing,
            solver: row.solver,
            total_distance: m.map(|m| m.total_distance),
            max_distance: m.map(|m| m.max_distance),
            makespan: m.map(|m| m.makespan),
            crossings: m.map(|m| m.crossings),
            unassigned: m.map(|m| m.unassigned),
            unfilled: m.map(|m| m.unfilled),
            min_separation: m.map(|m| m.min_separation),
            delayed: m.map(|m| m.delayed),
            certified: m.map(|m| m.certified),
            solve_seconds: m.map(|m| m.solve_seconds),
            fleet_factor: j.fleet_factor,
            safe: m.map(|m| m.safe),
            complete: m.map(|m| m.complete),
            status: match &row.outcome {
                Outcome::Solved(_) => "ok".to_string(),
                Outcome::TooLarge => "too-large".to_string(),
                Outcome::Infeasible => "infeasible".to_string(),
                Outcome::Error(e) => format!("error: {e}"),
            },
            shape: j.shape,
            layout: j.layout,
            deconflict: row.deconflict,
            layers: m.map(|m| m.layers),
            extra_distance: m.map(|m| m.extra_distance),
            extra_makespan: m.map(|m| m.extra_makespan),
            fast_fraction: j.fast_fraction,
            fast_factor: j.fast_factor,
            long_fraction: j.long_fraction,
            long_factor: j.long_factor,
            spacing: m.map(|m| m.spacing),
            serving: m.map(|m| m.serving),
        }
    }
}

/// The whole file: header, then one line per row. Numbers use Rust's
/// shortest round-trip form, so a reader gets the exact doubles back;
/// fields holding a comma, a quote or a line break are quoted.
///
/// # Examples
/// ```
/// use cofre::experiment::{Sweep, csv::{COLUMNS, to_csv}, run};
/// let sweep = Sweep { seeds: 1, sensing_ranges: vec![300.0], solvers: vec![cofre::solvers::Solver::Greedy], ..Sweep::quick() };
/// let text = to_csv(&run(&sweep, &|_, _| {}));
/// assert!(text.starts_with(&COLUMNS.join(",")));
/// ```
pub fn to_csv(rows: &[Row]) -> String {
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    if rows.is_empty() {
        writer.write_record(COLUMNS).expect("writing to memory");
    }
    for row in rows {
        writer
            .serialize(Record::of(row))
            .expect("a record always serializes");
    }
    String::from_utf8(writer.into_inner().expect("writing to memory")).expect("the fields are text")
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

/// What each column must read as, for messages.
fn rule_of(column: &str) -> &'static str {
    match column {
        "shape" => "is not a shape",
        "layout" => "is not a layout",
        "seed" => "is not a seed",
        "solver" => "is not a solver",
        "timing" => "is not a timing model",
        "deconflict" => "is not a deconfliction mode",
        "certified" | "safe" | "complete" => "is not true or false",
        "uavs" | "positions" | "crossings" | "unassigned" | "unfilled" | "delayed" | "layers"
        | "serving" => "is not a count",
        _ => "is not a number",
    }
}

/// A bad field of `record` (at most 80 characters of a hostile field in a
/// message).
fn bad(record: &csv::StringRecord, line: usize, c: usize, rule: &'static str) -> CsvError {
    let field = record.get(c).unwrap_or_default();
    let mut value: String = field.chars().take(80).collect();
    if value.len() < field.len() {
        value.push('…');
    }
    CsvError::Value {
        line,
        column: COLUMNS[c],
        value,
        rule,
    }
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
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(text.as_bytes());
    let header = reader.headers().map_err(|_| CsvError::Header)?.clone();
    let width = header.len();
    let names: Vec<&str> = header.iter().collect();
    if !(width == COLUMNS.len() || width == BEFORE_RANGE_MIX) || names != COLUMNS[..width] {
        return Err(CsvError::Header);
    }
    let mut rows = Vec::new();
    let mut record = csv::StringRecord::new();
    loop {
        let line = reader.position().line() as usize;
        match reader.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(_) => return Err(CsvError::Fields { line, found: 0 }),
        }
        if record.len() != width {
            return Err(CsvError::Fields {
                line,
                found: record.len(),
            });
        }
        let fields = names.iter().copied().zip(record.iter());
        let map = serde::de::value::MapDeserializer::<_, serde::de::value::Error>::new(fields);
        let r: Record = serde_path_to_error::deserialize(map).map_err(|e| {
            let c = COLUMNS
                .iter()
                .position(|c| *c == e.path().to_string())
                .unwrap_or(0);
            bad(&record, line, c, rule_of(COLUMNS[c]))
        })?;
        rows.push(row_of(r, &record, line, width == COLUMNS.len())?);
    }
    Ok(rows)
}

/// The row a record holds, its measures checked (finite, at least 0 unless
/// signed; +∞ only for a least separation: a plan with one UAV has no
/// pair). `range_mix`: the file has the range mix's columns.
fn row_of(
    r: Record,
    record: &csv::StringRecord,
    line: usize,
    range_mix: bool,
) -> Result<Row, CsvError> {
    let at = |name: &str| COLUMNS.iter().position(|c| *c == name).expect("a column");
    let missing = |name: &str, rule| bad(record, line, at(name), rule);
    let measure = |name: &str, v: Option<f64>, signed: bool| -> Result<f64, CsvError> {
        let rule = if signed {
            "is not a finite number"
        } else {
            "is not a finite number of at least 0"
        };
        let v = v.ok_or_else(|| missing(name, "is not a number"))?;
        let ok = if name == "min_separation" {
            v >= 0.0
        } else {
            v.is_finite() && (signed || v >= 0.0)
        };
        if ok { Ok(v) } else { Err(missing(name, rule)) }
    };
    let count = |name: &str, v: Option<usize>| v.ok_or_else(|| missing(name, "is not a count"));
    let flag = |name: &str, v: Option<bool>| v.ok_or_else(|| missing(name, "is not true or false"));
    let job = Job {
        shape: r.shape,
        layout: r.layout,
        width: r.width,
        height: r.height,
        sensing_range: r.sensing_range,
        fleet_factor: r.fleet_factor,
        safety_distance: r.safety_distance,
        speed: r.speed,
        positions: r.positions,
        uavs: r.uavs,
        seed: r.seed,
        fast_fraction: r.fast_fraction,
        fast_factor: r.fast_factor,
        long_fraction: r.long_fraction,
        long_factor: r.long_factor,
    };
    let outcome = match r.status.as_str() {
        "ok" => Outcome::Solved(Measures {
            total_distance: measure("total_distance", r.total_distance, false)?,
            max_distance: measure("max_distance", r.max_distance, false)?,
            makespan: measure("makespan", r.makespan, false)?,
            crossings: count("crossings", r.crossings)?,
            unassigned: count("unassigned", r.unassigned)?,
            unfilled: count("unfilled", r.unfilled)?,
            min_separation: measure("min_separation", r.min_separation, false)?,
            delayed: count("delayed", r.delayed)?,
            certified: flag("certified", r.certified)?,
            safe: flag("safe", r.safe)?,
            complete: flag("complete", r.complete)?,
            solve_seconds: measure("solve_seconds", r.solve_seconds, false)?,
            layers: count("layers", r.layers)?,
            extra_distance: measure("extra_distance", r.extra_distance, true)?,
            extra_makespan: measure("extra_makespan", r.extra_makespan, false)?,
            spacing: if range_mix {
                measure("spacing", r.spacing, false)?
            } else {
                r.sensing_range
            },
            serving: if range_mix {
                count("serving", r.serving)?
            } else {
                r.positions.saturating_sub(count("unfilled", r.unfilled)?)
            },
        }),
        "too-large" => Outcome::TooLarge,
        "infeasible" => Outcome::Infeasible,
        other => match other.strip_prefix("error: ") {
            Some(e) => Outcome::Error(e.to_string()),
            None => {
                return Err(missing(
                    "status",
                    "is not ok, too-large, infeasible or error: …",
                ));
            }
        },
    };
    Ok(Row {
        job,
        solver: r.solver,
        timing: r.timing,
        deconflict: r.deconflict,
        outcome,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An error's text with a comma, quotes and a line break reads back as
    /// it was (the old reader split lines first and lost it).
    #[test]
    fn a_field_with_a_line_break_reads_back() {
        let sweep = crate::experiment::Sweep {
            seeds: 1,
            sensing_ranges: vec![300.0],
            solvers: vec![Solver::Greedy],
            ..crate::experiment::Sweep::quick()
        };
        let mut rows = crate::experiment::run(&sweep, &|_, _| {});
        rows[0].outcome = Outcome::Error("two, \"quoted\"\nlines".into());
        let text = to_csv(&rows);
        let back = from_csv(&text).unwrap();
        assert_eq!(back[0].outcome, rows[0].outcome);
        assert_eq!(to_csv(&back), text);
    }

    #[test]
    fn bad_fields_are_named_by_line_and_column() {
        let sweep = crate::experiment::Sweep {
            seeds: 1,
            sensing_ranges: vec![300.0],
            solvers: vec![Solver::Greedy],
            ..crate::experiment::Sweep::quick()
        };
        let text = to_csv(&crate::experiment::run(&sweep, &|_, _| {}));
        let bad = text.replacen(",greedy,", ",fastest,", 1);
        let e = from_csv(&bad).unwrap_err().to_string();
        assert!(e.contains("line 2, column `solver`: \"fastest\""), "{e}");
        let e = from_csv("a,b\n1,2\n").unwrap_err();
        assert_eq!(e, CsvError::Header);
        let short = text.replacen(",ok,", ",ok", 1);
        assert!(matches!(
            from_csv(&short),
            Err(CsvError::Fields { line: 2, .. })
        ));
    }
}
