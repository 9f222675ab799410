//! What made a plan: a solver or a repair (a plan file's `solver` field).

use serde::{Deserialize, Serialize};

/// What made a plan: a solver, or `cofre repair` (a plan's `solver`
/// field: the solver's name, or `repair`).
///
/// # Examples
/// ```
/// use cofre::plan::MadeBy;
/// use cofre::solvers::Solver;
/// assert_eq!(MadeBy::from(Solver::Greedy).to_string(), "greedy");
/// assert_eq!("repair".parse::<MadeBy>(), Ok(MadeBy::Repair));
/// assert_eq!(serde_json::to_string(&MadeBy::Solver(Solver::Capt)).unwrap(), "\"capt\"");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MadeBy {
    /// One of the solvers.
    Solver(crate::solvers::Solver),
    /// A repair of a standing formation ([`super::repair`]).
    Repair,
}

impl MadeBy {
    /// The name a plan file gives it.
    pub fn name(self) -> &'static str {
        match self {
            MadeBy::Solver(s) => s.name(),
            MadeBy::Repair => "repair",
        }
    }

    /// The solver, when a solver made the plan.
    pub fn solver(self) -> Option<crate::solvers::Solver> {
        match self {
            MadeBy::Solver(s) => Some(s),
            MadeBy::Repair => None,
        }
    }
}

impl From<crate::solvers::Solver> for MadeBy {
    fn from(s: crate::solvers::Solver) -> Self {
        MadeBy::Solver(s)
    }
}

impl std::fmt::Display for MadeBy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no solver's and not `repair`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown solver {0:?} (expected a solver's name or repair)")]
pub struct UnknownMaker(pub String);

impl std::str::FromStr for MadeBy {
    type Err = UnknownMaker;
    fn from_str(s: &str) -> Result<MadeBy, UnknownMaker> {
        match s {
            "repair" => Ok(MadeBy::Repair),
            _ => s
                .parse()
                .map(MadeBy::Solver)
                .map_err(|_| UnknownMaker(s.chars().take(40).collect())),
        }
    }
}

impl Serialize for MadeBy {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for MadeBy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<MadeBy, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}
