//! What can be wrong with a scenario, naming the field and the value.

use super::MAX_ID_BYTES;
use super::file::{ParseError, RegionError};
use crate::plan::input::{InputError, Num};

/// One problem with a scenario, naming the field and the value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Invalidity {
    /// A quantity that must be finite and positive is not.
    #[error("field `{field}`: must be a finite number greater than 0, got {}", Num(*.value))]
    NotPositive {
        /// Field path.
        field: String,
        /// Offending value.
        value: f64,
    },
    /// The frame's origin is not a place on the Earth.
    #[error("field `frame`: {0}")]
    Frame(crate::geometry::frame::FrameError),
    /// The sensor cone gives no sensing range.
    #[error(transparent)]
    Sensor(#[from] super::SensorError),
    /// A number outside the bounds cofre accepts.
    #[error("field `{field}`: {} is outside [{}, {}]", Num(*.value), Num(*.min), Num(*.max))]
    OutOfBounds {
        /// Field path.
        field: String,
        /// Offending value.
        value: f64,
        /// Least accepted.
        min: f64,
        /// Largest accepted.
        max: f64,
    },
    /// Neither `region` nor `regions`, or both.
    #[error("field `region`: give `region` (one region) or `regions` (several), not {0}")]
    RegionCount(&'static str),
    /// More regions than cofre plans for.
    #[error("field `regions`: {count} regions, more than the limit of {limit}")]
    TooManyRegions {
        /// Regions given.
        count: usize,
        /// The limit, [`MAX_REGIONS`](super::MAX_REGIONS).
        limit: usize,
    },
    /// An outline that is not a region.
    #[error("field `{field}`: {problem}")]
    Region {
        /// Field path (`region`, `regions[2]`, `area`).
        field: String,
        /// What is wrong.
        problem: RegionError,
    },
    /// A region id that is missing, repeated or malformed.
    #[error("field `{field}.id`: {problem}")]
    RegionId {
        /// Field path.
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// Two regions overlap.
    #[error("fields `regions`: \"{first}\" and \"{second}\" overlap ({})", overlap_text(*.area, *.drawn))]
    Overlap {
        /// The earlier region.
        first: String,
        /// The later region.
        second: String,
        /// Their common area in the plane (floating point).
        area: f64,
        /// A GeoJSON scenario's: they overlap as drawn in longitude and
        /// latitude too.
        drawn: bool,
    },
    /// The layout cannot be built on a region.
    #[error("field `{field}`: {problem}")]
    Layout {
        /// Field path.
        field: String,
        /// Why.
        problem: crate::barrier::layout::LayoutError,
    },
    /// A UAV id that is empty, too long, or holds control characters.
    #[error("field `uavs[{index}].id`: {problem}: {id:?}")]
    BadId {
        /// Index in `uavs`.
        index: usize,
        /// The id (its first characters), escaped.
        id: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A UAV's own sensing range gives too many positions.
    #[error(
        "field `uavs[{index}].sensing_range`: {} gives {count} potential positions, more than the limit of {limit}", Num(*.range)
    )]
    UavTooManyPositions {
        /// The UAV's index.
        index: usize,
        /// Its sensing range.
        range: f64,
        /// Positions it would make (saturating).
        count: usize,
        /// The limit, [`MAX_POSITIONS`](super::MAX_POSITIONS).
        limit: usize,
    },
    /// A UAV's own sensing range beside the scenario's sensor cone, which
    /// sets every UAV's range (its footprint at the formation altitude).
    #[error(
        "field `uavs[{index}].sensing_range`: the scenario's `sensor` sets every UAV's range (its ground footprint at the formation altitude); a UAV's own range beside it is refused"
    )]
    RangeBesideSensor {
        /// The UAV's index.
        index: usize,
    },
    /// A mixed fleet's range classes give too many positions together.
    #[error(
        "field `uavs`: the fleet's {classes} sensing ranges give {count} potential positions over all their range classes, more than the limit of {limit}"
    )]
    ClassPositions {
        /// Distinct ranges.
        classes: usize,
        /// Positions over all classes (saturating, before merging).
        count: usize,
        /// The limit, [`MAX_POSITIONS`](super::MAX_POSITIONS).
        limit: usize,
    },
    /// No range class of a mixed fleet can fill its positions.
    #[error(
        "field `uavs`: no sensing range of the fleet has enough UAVs to hold a barrier; closest: {have} UAVs see {} m or more, and positions that far apart need {need}", Num(*.range)
    )]
    NoRangeClass {
        /// The class that comes closest.
        range: f64,
        /// UAVs with at least that range.
        have: usize,
        /// Its positions.
        need: usize,
    },
    /// More UAVs than cofre plans for.
    #[error("field `uavs`: {count} UAVs, more than the limit of {limit}")]
    TooManyUavs {
        /// UAVs given.
        count: usize,
        /// The limit, [`MAX_UAVS`](super::MAX_UAVS).
        limit: usize,
    },
    /// The safety distance is negative or not finite.
    #[error("field `safety_distance`: must be a finite number at least 0, got {}", Num(*.0))]
    BadSafetyDistance(f64),
    /// The sensing range is below the safety distance.
    #[error(
        "field `sensing_range`: {} is below `safety_distance` {}; positions r apart could not host UAVs", Num(*.range), Num(*.safety)
    )]
    RangeBelowSafety {
        /// Sensing range.
        range: f64,
        /// Safety distance.
        safety: f64,
    },
    /// Too many potential positions would be generated.
    #[error(
        "field `sensing_range`: {} gives {count} potential positions, more than the limit of {limit}", Num(*.range)
    )]
    TooManyPositions {
        /// Sensing range.
        range: f64,
        /// Positions it would make (saturating).
        count: usize,
        /// The limit, [`MAX_POSITIONS`](super::MAX_POSITIONS).
        limit: usize,
    },
    /// The fleet is empty.
    #[error("field `uavs`: the list is empty")]
    NoUavs,
    /// A UAV coordinate is not finite.
    #[error("field `uavs[{index}].{axis}` (id \"{id}\"): must be finite, got {value}")]
    NonFiniteCoordinate {
        /// Index in `uavs`.
        index: usize,
        /// UAV id.
        id: String,
        /// `x` or `y`.
        axis: &'static str,
        /// Offending value.
        value: f64,
    },
    /// Two UAVs share an id.
    #[error("field `uavs[{second}].id`: duplicate id \"{id}\" (also uavs[{first}])")]
    DuplicateId {
        /// The id.
        id: String,
        /// Earlier index.
        first: usize,
        /// Later index.
        second: usize,
    },
    /// A UAV starts outside where UAVs may start.
    #[error("field `uavs[{index}]` (id \"{id}\"): start ({}, {}) is outside {place}", Num(*.x), Num(*.y))]
    OutsideRegion {
        /// Index in `uavs`.
        index: usize,
        /// UAV id.
        id: String,
        /// Start x.
        x: f64,
        /// Start y.
        y: f64,
        /// Where starts must be (`the region [0, W] × [0, H]`, `the
        /// area`, `every region`).
        place: String,
    },
    /// Two UAVs start closer than the safety distance.
    #[error(
        "field `uavs`: \"{first}\" and \"{second}\" start {} m apart{}, closer than `safety_distance` {}",
        Num(*.distance),
        vertical.map(|dz| format!(" in the plane ({} m apart in altitude, but flights are planned in the formation plane)", Num(dz))).unwrap_or_default(),
        Num(*.safety)
    )]
    TooClose {
        /// Earlier UAV id.
        first: String,
        /// Later UAV id.
        second: String,
        /// Their distance in the plane.
        distance: f64,
        /// How far apart their given altitudes are, when they differ.
        vertical: Option<f64>,
        /// The safety distance.
        safety: f64,
    },
    /// Not enough UAVs to fill every potential position.
    #[error(
        "field `uavs`: {have} UAVs, but the barrier has {need} potential positions; at least {need} UAVs are needed{}",
        fits_text(fits)
    )]
    TooFewUavs {
        /// UAVs given.
        have: usize,
        /// Positions to fill.
        need: usize,
        /// What would let this fleet fill the barrier (empty when nothing
        /// was looked for).
        fits: Vec<Fit>,
    },
}

/// A change to a scenario under which a fleet too small for its barrier
/// would fill it ([`Invalidity::TooFewUavs`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Fit {
    /// Every region with this layout: the barrier then has `positions`.
    Layout {
        /// The layout.
        kind: crate::barrier::layout::LayoutKind,
        /// The positions it needs.
        positions: usize,
    },
    /// A sensing range of at least this many metres (with the layouts as
    /// they are).
    Range(f64),
    /// A scenario whose range is a sensor cone's footprint: a footprint
    /// of at least this radius, metres.
    Footprint {
        /// The footprint radius that would do.
        radius: f64,
        /// The cone's largest footprint, at its best altitude.
        largest: f64,
    },
}

/// `; this fleet fills it with layout `steiner` (38 positions) or a
/// sensing range of at least 41.3 m`.
fn fits_text(fits: &[Fit]) -> String {
    if fits.is_empty() {
        return String::new();
    }
    let ways: Vec<String> = fits
        .iter()
        .map(|f| match f {
            Fit::Layout { kind, positions } => {
                format!("layout `{kind}` ({positions} positions; `--layout {kind}`)")
            }
            Fit::Range(r) => format!("a sensing range of at least {} m", Num(*r)),
            Fit::Footprint { radius, largest } if radius <= largest => format!(
                "a sensor footprint of radius at least {} m (fly higher: `--altitude auto` flies this cone's largest, {:.1} m)",
                Num(*radius),
                largest
            ),
            Fit::Footprint { radius, largest } => format!(
                "a sensor footprint of radius at least {} m (this cone's largest is {:.1} m: a longer `max_range` or a wider cone)",
                Num(*radius),
                largest
            ),
        })
        .collect();
    format!("; this fleet fills it with {}", ways.join(" or "))
}

/// Distinct sensing ranges for a message, longest first: `250, 180`.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::ranges_text;
/// assert_eq!(ranges_text(&[180.0, 250.0, 180.0]), "250, 180");
/// ```
pub fn ranges_text(ranges: &[f64]) -> String {
    let mut distinct = ranges.to_vec();
    distinct.sort_by(|a, b| b.total_cmp(a));
    distinct.dedup();
    distinct
        .iter()
        .map(|r| Num(*r).to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Reading a scenario failed.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The file is not a well-formed scenario (syntax, missing or unknown field, wrong type).
    #[error("{path}: {error}")]
    Parse {
        /// The file.
        path: String,
        /// serde's description, with line and column; or what the sensor
        /// cannot give.
        error: ParseError,
    },
    /// The scenario parsed but breaks a rule.
    #[error(
        "{path}: {invalidity}{}{}{}",
        feature.as_ref().map(|f| format!(", in {f}")).unwrap_or_default(),
        place.as_ref().map(|p| format!(" ({p} as drawn)")).unwrap_or_default(),
        hint.as_ref().map(|h| format!("; {h}")).unwrap_or_default()
    )]
    Invalid {
        /// The file.
        path: String,
        /// The first problem (boxed: a large value on the error path only).
        invalidity: Box<Invalidity>,
        /// For GeoJSON scenarios: the feature the problem lies in.
        feature: Option<String>,
        /// For GeoJSON scenarios: where it lies, in the longitude and
        /// latitude the file gives ([`super::geojson::Drawn::place_of`]).
        place: Option<String>,
        /// What would mend it, when there is a usual mend.
        hint: Option<String>,
    },
    /// A GeoJSON scenario that cannot be read as one.
    #[error("{path}: {error}")]
    GeoJson {
        /// The file.
        path: String,
        /// What is wrong.
        error: super::geojson::GeoJsonError,
    },
    /// A scenario naming a field ([`super::field`]) whose files do not
    /// give one.
    #[error("{path}: {error}")]
    Field {
        /// The scenario.
        path: String,
        /// What is wrong (boxed: it holds read errors).
        error: Box<super::field::FieldError>,
    },
    /// A field file (KML, Shapefile, CSV) given where a scenario goes.
    #[error(
        "{path}: a .{kind} file holds a field or a fleet but no scenario parameters; name it in a scenario, e.g. {{\"field\": \"field.kml\", \"fleet\": \"fleet.csv\", \"sensing_range\": 90}}, and give that"
    )]
    FieldAlone {
        /// The file.
        path: String,
        /// Its extension, in lower case.
        kind: String,
    },
}

impl Invalidity {
    /// True for a problem of the fleet alone (none, too few, a start
    /// outside, two too close, no range class that can fill the barrier):
    /// what [`super::Scenario::for_layout`] lets pass.
    pub fn is_the_fleets(&self) -> bool {
        use Invalidity::*;
        matches!(
            self,
            NoUavs
                | TooFewUavs { .. }
                | NoRangeClass { .. }
                | OutsideRegion { .. }
                | TooClose { .. }
        )
    }

    /// The field path the problem lies in (`uavs[3]`, `regions[1]`,
    /// `sensing_range`), when it names one.
    pub fn field(&self) -> Option<String> {
        use Invalidity::*;
        match self {
            NotPositive { field, .. }
            | OutOfBounds { field, .. }
            | Region { field, .. }
            | RegionId { field, .. }
            | Layout { field, .. } => Some(field.clone()),
            BadId { index, .. }
            | NonFiniteCoordinate { index, .. }
            | OutsideRegion { index, .. } => Some(format!("uavs[{index}]")),
            DuplicateId { second, .. } => Some(format!("uavs[{second}]")),
            UavTooManyPositions { index, .. } | RangeBesideSensor { index } => {
                Some(format!("uavs[{index}].sensing_range"))
            }
            BadSafetyDistance(_) => Some("safety_distance".into()),
            RangeBelowSafety { .. } | TooManyPositions { .. } => Some("sensing_range".into()),
            NoUavs | TooManyUavs { .. } | TooClose { .. } | TooFewUavs { .. } => {
                Some("uavs".into())
            }
            ClassPositions { .. } | NoRangeClass { .. } => Some("uavs".into()),
            Frame(_) => Some("frame".into()),
            _ => None,
        }
    }
}

/// An id's first problem, if any.
pub(super) fn id_problem(id: &str) -> Option<&'static str> {
    if id.is_empty() {
        Some("empty")
    } else if id.len() > MAX_ID_BYTES {
        Some("longer than 256 bytes")
    } else if id.chars().any(char::is_control) {
        Some("holds a control character")
    } else if id.chars().any(crate::plan::input::is_invisible) {
        Some(
            "holds an invisible format character (a zero-width space, a bidirectional override, …), which would make look-alike ids",
        )
    } else {
        None
    }
}

/// `about 247 m² in common`, `an overlap too thin to measure`.
fn overlap_text(area: f64, drawn: bool) -> String {
    // Three significant digits: `247 m²`, `0.114 m²`, `3.2e-7 m²`.
    struct Sig3(f64);
    impl std::fmt::Display for Sig3 {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            let v = self.0;
            if (1e-3..1e6).contains(&v) {
                let decimals = (2 - v.log10().floor() as i32).max(0) as usize;
                write!(f, "{v:.decimals$}")
            } else {
                write!(f, "{v:.2e}")
            }
        }
    }
    let mut text = if area <= 0.0 {
        "an overlap too thin to measure".to_string()
    } else {
        format!("about {} m² in common", Sig3(area))
    };
    if drawn {
        text.push_str(", as drawn in longitude and latitude too");
    }
    text
}
