//! The verification report: what [`crate::plan::verify`] finds, as plans
//! record it and `cofre verify --json` prints it.
//!
//! The types live apart from the verifier so that the plan format can hold
//! a report without depending on the code that makes one.

use crate::barrier::certificate::Certificate;
use crate::barrier::failures::FailureReport;
use serde::{Deserialize, Serialize};

/// The outcome of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Status {
    /// The plan keeps this property.
    Pass,
    /// It does not.
    Fail,
    /// Reported only (the paper's crossing criterion: flights in time may
    /// cross safely).
    Info,
}

impl Status {
    /// `PASS`, `FAIL` or `INFO`.
    pub fn tag(self) -> &'static str {
        match self {
            Status::Pass => "PASS",
            Status::Fail => "FAIL",
            Status::Info => "INFO",
        }
    }
}

/// Which property a check is about, in report order; named in lower case
/// in reports.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Serialize,
    Deserialize,
    strum::Display,
    strum::IntoStaticStr,
)]
#[serde(rename_all = "lowercase")]
#[strum(serialize_all = "lowercase")]
pub enum CheckName {
    /// A repair plan: its base plans verified, and its recorded formation
    /// equal to where they left the fleet.
    Repair,
    /// The plan's copies of scenario facts (region, range, safety distance,
    /// speed, timing model) and every delay against its times.
    Scenario,
    /// The potential positions equal those the scenario gives.
    Positions,
    /// Every position hosts exactly one UAV; `unfilled` lists the rest.
    Filled,
    /// Every UAV of the fleet appears exactly once.
    Uavs,
    /// Moves start where their UAVs are.
    Starts,
    /// Moves end on their positions.
    Targets,
    /// Distances match the moves.
    Distances,
    /// Times follow the timing model and keep the speed limit.
    Timing,
    /// The paper's crossing criterion (reported only).
    Crossings,
    /// The transit layers the moves use (reported only; their safety is
    /// in the separation check).
    Layers,
    /// No two UAVs closer than the safety distance at any instant.
    Separation,
    /// A fleet of mixed sensing ranges: the positions' spacing is one of
    /// its ranges, every UAV on a position sees at least that far, and the
    /// plan's copies of the ranges are the scenario's.
    Ranges,
    /// The sensing disks cover every barrier line.
    Barrier,
    /// The exact penetration certificate.
    Certificate,
    /// The plan's summary agrees with what was verified.
    Summary,
    /// The solver the plan names has its defining property (least total
    /// distance, least longest flight, least squared distance), re-solved.
    Solver,
    /// Fields of the plan file this version does not read, listed as
    /// unchecked (reported only when there are some).
    Fields,
    /// The failure analysis (`--failures K`).
    Failures,
}

impl CheckName {
    /// The name as reports print it.
    pub fn as_str(self) -> &'static str {
        self.into()
    }
}

/// One line of the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Which property.
    pub name: CheckName,
    /// Pass, fail or info.
    pub status: Status,
    /// The numbers, and the first offenders when it fails.
    pub detail: String,
    /// Every offender a failing check found, with what it concerns (the
    /// text's first few are in `detail`), so that a library user need not
    /// parse the text. Not written to files: the detail is the record.
    #[serde(skip)]
    pub problems: Vec<Problem>,
}

impl Check {
    /// A check with no structured problems.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::report::{Check, CheckName, Status};
    /// let c = Check::new(CheckName::Crossings, Status::Info, "0 proper crossings");
    /// assert!(c.problems.is_empty());
    /// ```
    pub fn new(name: CheckName, status: Status, detail: impl Into<String>) -> Check {
        Check {
            name,
            status,
            detail: detail.into(),
            problems: Vec::new(),
        }
    }
}

/// One thing a failing check found: its text, and the UAV, position and
/// time it concerns when it concerns one.
///
/// # Examples
/// ```
/// use cofre::plan::report::Problem;
/// let p = Problem::uav("u7", "u7: 12 m/s above the limit 10");
/// assert_eq!((p.uav.as_deref(), p.position), (Some("u7"), None));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Problem {
    /// What is wrong, as the report words it.
    pub text: String,
    /// The UAV it concerns.
    pub uav: Option<String>,
    /// The position it concerns (`p12`).
    pub position: Option<String>,
    /// When, seconds, for a problem in time.
    pub time: Option<f64>,
}

impl Problem {
    /// A problem of no one UAV or position.
    pub fn new(text: impl Into<String>) -> Problem {
        Problem {
            text: text.into(),
            ..Problem::default()
        }
    }

    /// A problem of UAV `uav`.
    pub fn uav(uav: &str, text: impl Into<String>) -> Problem {
        Problem {
            uav: Some(uav.to_string()),
            ..Problem::new(text)
        }
    }

    /// A problem of position `position`.
    pub fn position(position: &str, text: impl Into<String>) -> Problem {
        Problem {
            position: Some(position.to_string()),
            ..Problem::new(text)
        }
    }

    /// This problem, also of position `position`.
    pub fn at_position(self, position: &str) -> Problem {
        Problem {
            position: Some(position.to_string()),
            ..self
        }
    }

    /// This problem, at time `t`.
    pub fn at_time(self, t: f64) -> Problem {
        Problem {
            time: Some(t),
            ..self
        }
    }
}

/// The closest pair over the whole flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosestPair {
    /// One UAV id.
    pub first: String,
    /// The other.
    pub second: String,
    /// Their least distance, metres.
    pub distance: f64,
    /// When, seconds.
    pub time: f64,
}

/// A stretch of a barrier line no sensing disk covers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gap {
    /// The region's id.
    #[serde(default)]
    pub region: String,
    /// The line's number within its region's layout, from 1 (1 for L1, 2
    /// for L2 in the paper's layout).
    pub barrier: usize,
    /// Arc length from the line's start where the gap starts, metres.
    pub from: f64,
    /// Where it ends.
    pub to: f64,
}

/// The whole report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verification {
    /// True when no check failed.
    pub passed: bool,
    /// One entry per check, in [`CheckName`] order.
    pub checks: Vec<Check>,
    /// The closest approach of any two UAVs (idle ones included).
    pub closest: Option<ClosestPair>,
    /// Pairs closer than the safety distance, the first
    /// [`crate::flight::separation::MAX_LISTED`] of them.
    pub conflicts: Vec<ClosestPair>,
    /// How many pairs are closer than the safety distance in all (listed
    /// or not).
    #[serde(default)]
    pub conflict_count: usize,
    /// Uncovered stretches of the barrier lines.
    pub gaps: Vec<Gap>,
    /// The exact penetration certificate of the formation (the UAVs on
    /// positions), with a witness path when it fails: for a one-region
    /// scenario (see `certificates` for every region).
    pub certificate: Option<Certificate>,
    /// One certificate per region, in scenario order.
    #[serde(default)]
    pub certificates: Vec<Certificate>,
    /// Transit layers the moves use (0: all in the plane).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub layers: usize,
    /// The failure analysis, when asked for (`cofre verify --failures K`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failures: Option<FailureReport>,
}

impl Verification {
    /// The status of the named check.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::report::{Check, CheckName, Status, Verification};
    /// let v = Verification::from_checks(vec![Check::new(CheckName::Timing, Status::Pass, "")]);
    /// assert_eq!(v.status(CheckName::Timing), Some(Status::Pass));
    /// assert_eq!(v.status(CheckName::Separation), None);
    /// assert!(v.passed);
    /// ```
    pub fn status(&self, name: CheckName) -> Option<Status> {
        self.checks
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.status)
    }

    /// True when the named check passed.
    pub fn passes(&self, name: CheckName) -> bool {
        self.status(name) == Some(Status::Pass)
    }

    /// True when check `name` was run and failed.
    pub fn fails(&self, name: CheckName) -> bool {
        self.status(name) == Some(Status::Fail)
    }

    /// A report holding just `checks` (passed unless one fails).
    pub fn from_checks(checks: Vec<Check>) -> Verification {
        Verification {
            passed: checks.iter().all(|c| c.status != Status::Fail),
            checks,
            closest: None,
            conflicts: Vec::new(),
            conflict_count: 0,
            gaps: Vec::new(),
            certificate: None,
            certificates: Vec::new(),
            failures: None,
            layers: 0,
        }
    }

    /// Adds a check, keeping `passed` true to the checks.
    pub fn push(&mut self, check: Check) {
        self.passed &= check.status != Status::Fail;
        self.checks.push(check);
    }

    /// The failed checks' names, comma-separated.
    pub fn failed_names(&self) -> String {
        self.checks
            .iter()
            .filter(|c| c.status == Status::Fail)
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// One line per check: `PASS name: detail`, then the verdict.
    ///
    /// Every detail is made [`printable`]: ids and names a hostile plan
    /// supplies cannot move the cursor, hide text or start a line.
    pub fn report(&self) -> String {
        let mut out = String::new();
        for c in &self.checks {
            out.push_str(&format!(
                "{} {}: {}\n",
                c.status.tag(),
                c.name,
                printable(&c.detail)
            ));
        }
        out.push_str(if self.passed {
            "verified: every check passed\n"
        } else {
            "NOT verified: some check failed\n"
        });
        out
    }
}

/// `text` with every control character (escape, bell, carriage return,
/// line feed, …) and every invisible format character (a zero-width space,
/// a bidirectional override: [`crate::plan::input::is_invisible`]) written
/// as a Rust escape (`\u{1b}`), for printing text that comes from an
/// untrusted file on a terminal.
///
/// # Examples
/// ```
/// use cofre::plan::report::printable;
/// assert_eq!(printable("u1\u{1b}[2J\nPASS"), "u1\\u{1b}[2J\\nPASS");
/// assert_eq!(printable("u\u{202e}2"), "u\\u{202e}2");
/// assert_eq!(printable("plain ünïcode"), "plain ünïcode");
/// ```
pub fn printable(text: &str) -> String {
    let hidden = |c: char| c.is_control() || crate::plan::input::is_invisible(c);
    if !text.chars().any(hidden) {
        return text.to_string();
    }
    text.chars()
        .map(|c| {
            if hidden(c) {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Reads a plan's `verification` block when it is one this version
/// understands, and otherwise ignores it: the block is the planner's record,
/// never trusted, and a later version may write a richer one.
pub(crate) fn lenient<'de, D>(deserializer: D) -> Result<Option<Verification>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    let value: Option<serde_json::Value> = Option::deserialize(deserializer)?;
    Ok(value.and_then(|v| serde_json::from_value(v).ok()))
}
