//! The scenario: the regions, the UAVs and their parameters; reading it,
//! validating it, and the validated [`Scenario`] every planner and checker
//! takes.
//!
//! ```json
//! {"region": {"width": 1000, "height": 1000}, "sensing_range": 180,
//!  "safety_distance": 3.0, "speed": 10.0,
//!  "uavs": [{"id": "u1", "x": 12.5, "y": 900.1}]}
//! ```
//! - `region` is an outline ([`Outline`]): `{"width", "height"}` or
//!   `{"polygon": [[x, y], …]}`; or, instead, `regions`: a list of outlines
//!   with unique `id`s that must not overlap.
//! - `area` (optional): an outline where UAVs may start; without it every
//!   UAV starts in a region.
//! - `layout` (optional, also per region): `diagonals` (the default),
//!   `mst`, `steiner` or `perimeter` ([`crate::barrier::layout`]).
//! - `safety_distance` (minimum centre-to-centre distance, metres) defaults
//!   to 3.0 and `speed` (m/s) to 10.0. Unknown fields are rejected, and
//!   every object must be written as one (not as an array).
//! - A UAV may carry its own `speed` and `sensing_range` (a mixed fleet:
//!   [`Scenario::speed_of`], [`Scenario::range_of`],
//!   [`crate::solvers::mixed_ranges`]); a `sensor` cone may stand in for
//!   `sensing_range` ([`ScenarioFile::resolve_sensor`]).
//!
//! # Two types
//! [`ScenarioFile`] is the file as written: plain data, any values, read
//! by serde ([`ScenarioFile::from_json`], and from GeoJSON by
//! [`geojson`]). [`Scenario`] is a file that passed validation
//! ([`ScenarioFile::visit_invalidities`](crate::validation::Validation)),
//! and can only be made so ([`Scenario::new`], [`Scenario::load`]); it owns
//! what validation derives — the regions with their layouts
//! ([`Scenario::terrain`], Steiner trees included, built once) and the
//! sensing range its sensor gives — so that nothing downstream rebuilds or
//! re-checks them, and nothing can hold an unvalidated scenario.
//!
//! # Bounds
//! Every coordinate and extent within ±[`MAX_EXTENT`] (10,000 km),
//! `sensing_range` in [[`MIN_RANGE`], [`MAX_EXTENT`]] (a UAV's at least the
//! safety distance too), `speed` in
//! [[`MIN_SPEED`], [`MAX_SPEED`]], at most [`MAX_POSITIONS`] positions
//! (for a mixed fleet, over all its range classes together),
//! [`MAX_UAVS`] UAVs and [`crate::geometry::polygon::MAX_CORNERS`] corners
//! per polygon; ids non-empty, at most [`MAX_ID_BYTES`] bytes, without
//! control characters.

pub mod field;
mod file;
pub mod geojson;
mod invalid;
mod sensor;
pub mod sizing;
mod validate;

pub use file::{Outline, ParseError, RegionError, ScenarioFile, Uav};
pub use invalid::{Fit, Invalidity, ScenarioError, ranges_text};
pub use sensor::{Altitude, AltitudeError, SensorError};

use crate::barrier::Terrain;
use crate::barrier::disks::Disks;
use crate::barrier::layout::LayoutKind;
use crate::barrier::potential_positions::{
    PotentialPosition, Spacing, position_id, potential_positions,
};
use crate::geometry::Point;
use crate::geometry::frame::GeoFrame;
use crate::plan::input::read_text;
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// Default minimum centre-to-centre distance between UAVs, metres.
pub const DEFAULT_SAFETY_DISTANCE: f64 = 3.0;
/// Default UAV speed, m/s.
pub const DEFAULT_SPEED: f64 = 10.0;
/// Default climb and descent speed, m/s (Skybrush's default).
pub const DEFAULT_VERTICAL_SPEED: f64 = 2.0;
/// The most potential positions a scenario may produce.
pub const MAX_POSITIONS: usize = 2_000_000;
/// The most UAVs a scenario may hold.
pub const MAX_UAVS: usize = 2_000_000;
/// The most regions.
pub const MAX_REGIONS: usize = 1000;
/// The largest coordinate or extent, metres (10,000 km: a continent).
pub const MAX_EXTENT: f64 = 1e7;
/// The least sensing range, metres (a millimetre).
pub const MIN_RANGE: f64 = 1e-3;
/// The largest speed, m/s.
pub const MAX_SPEED: f64 = 1e4;
/// The least speed, m/s.
pub const MIN_SPEED: f64 = 1e-3;
/// The largest formation or UAV altitude, metres above or below the
/// frame's height (10 km).
pub const MAX_ALTITUDE: f64 = 1e4;
/// The longest UAV or region id, in bytes.
pub const MAX_ID_BYTES: usize = 256;

/// A validated scenario: a [`ScenarioFile`] that breaks no rule, with
/// what validation derived from it (see the module docs).
///
/// # Examples
/// ```
/// use cofre::plan::scenario::{Scenario, ScenarioFile, Uav};
/// let file = ScenarioFile::rectangle(100.0, 100.0, 80.0, vec![
///     Uav::new("a", 10.0, 10.0), Uav::new("b", 20.0, 10.0),
///     Uav::new("c", 30.0, 10.0), Uav::new("d", 40.0, 10.0)]);
/// let s = Scenario::new(file).unwrap();
/// assert_eq!((s.terrain().sites.len(), s.positions().len()), (1, 4));
/// // An invalid file is an error, not a scenario.
/// assert!(Scenario::new(ScenarioFile::rectangle(100.0, 100.0, 80.0, vec![])).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The file, its sensor resolved (`sensing_range` and `altitude` set).
    file: ScenarioFile,
    /// The resolved sensing range.
    sensing_range: f64,
    /// The regions with their layouts, and where UAVs may start.
    terrain: Terrain,
}

impl Scenario {
    /// Validates `file`: resolves its sensor ([`ScenarioFile::resolve_sensor`]),
    /// checks every rule ([`crate::validation::Validation`]), and builds
    /// its regions and layouts once.
    ///
    /// # Errors
    /// The first [`Invalidity`].
    pub fn new(file: ScenarioFile) -> Result<Scenario, Invalidity> {
        Scenario::built(file, ScenarioFile::validated_terrain)
    }

    /// `file` with its sensor resolved and its terrain as `terrain`
    /// validates and builds it.
    fn built(
        mut file: ScenarioFile,
        terrain: impl FnOnce(&ScenarioFile) -> Result<Terrain, Invalidity>,
    ) -> Result<Scenario, Invalidity> {
        file.resolve_sensor().map_err(Invalidity::Sensor)?;
        let terrain = terrain(&file)?;
        let sensing_range = file
            .sensing_range
            .expect("a resolved scenario has a sensing range");
        Ok(Scenario {
            file,
            sensing_range,
            terrain,
        })
    }

    /// Validates `file` as [`Scenario::new`] does, except its fleet: no
    /// UAVs, too few for the positions, starts outside the regions or too
    /// close together all pass (the regions, layouts, ranges and
    /// parameters, and the UAVs' ids and numbers, are checked as ever).
    /// For showing a barrier's layout and
    /// positions, which are the same for every fleet, before the fleet is
    /// sized: such a scenario cannot be planned.
    ///
    /// # Errors
    /// The first [`Invalidity`] that is not the fleet's.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Scenario, ScenarioFile};
    /// let file = ScenarioFile::rectangle(100.0, 100.0, 80.0, vec![]);
    /// assert!(Scenario::new(file.clone()).is_err());
    /// assert_eq!(Scenario::for_layout(file).unwrap().positions().len(), 4);
    /// ```
    pub fn for_layout(file: ScenarioFile) -> Result<Scenario, Invalidity> {
        // The fleet's size and places do not stop it, and nothing is spent
        // on what a too small fleet would need; its data (ids, numbers)
        // are checked as ever: a file with a bad id is a bad file.
        Scenario::built(file, |f| {
            f.validated_terrain_but(Invalidity::is_the_fleets, false)
        })
    }

    /// A scenario of one `width × height` rectangle with the paper's
    /// layout and the default parameters, validated
    /// ([`ScenarioFile::rectangle`], then [`Scenario::new`]).
    ///
    /// # Errors
    /// The first [`Invalidity`]: too few UAVs for the positions, a start
    /// outside the rectangle, …
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Scenario, Uav};
    /// let uavs = (0..4).map(|i| Uav::new(format!("u{i}"), 10.0 + 20.0 * i as f64, 5.0)).collect();
    /// let s = Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap();
    /// assert_eq!(s.positions().len(), 4);
    /// ```
    pub fn rectangle(
        width: f64,
        height: f64,
        sensing_range: f64,
        uavs: Vec<Uav>,
    ) -> Result<Scenario, Invalidity> {
        Scenario::new(ScenarioFile::rectangle(width, height, sensing_range, uavs))
    }

    /// This scenario with another fleet that stands where this one may
    /// (the survivors of a repair, where they stand): the regions, layouts
    /// and parameters stay, validated; the fleet is not checked again.
    pub(crate) fn with_fleet(&self, uavs: Vec<crate::plan::scenario::Uav>) -> Scenario {
        Scenario {
            file: ScenarioFile {
                uavs,
                ..self.file.clone()
            },
            ..self.clone()
        }
    }

    /// Reads and validates a scenario file.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the file and the first problem.
    ///
    /// A file whose top-level `type` is `FeatureCollection`, or whose name
    /// ends in `.geojson`, is read as GeoJSON ([`geojson`]); any other as
    /// cofre's JSON.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        Loaded::read(path)?.validate()
    }

    /// The file as validated (its sensor resolved).
    pub fn file(&self) -> &ScenarioFile {
        &self.file
    }

    /// The regions with their layouts and where UAVs may start.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// The fleet, in input order.
    pub fn uavs(&self) -> &[Uav] {
        &self.file.uavs
    }

    /// Sensing range `r` of every UAV without a range of its own, metres
    /// (given, or the ground footprint of the `sensor` at the altitude).
    pub fn sensing_range(&self) -> f64 {
        self.sensing_range
    }

    /// Minimum centre-to-centre distance between two UAVs, metres.
    pub fn safety_distance(&self) -> f64 {
        self.file.safety_distance
    }

    /// Speed of every UAV without a speed of its own, m/s.
    pub fn speed(&self) -> f64 {
        self.file.speed
    }

    /// The formation altitude, when the scenario gives one (or its sensor
    /// sets one), metres above the frame's height.
    pub fn altitude(&self) -> Option<f64> {
        self.file.altitude
    }

    /// Where the metres are on the Earth, when the scenario says.
    pub fn frame(&self) -> Option<GeoFrame> {
        self.file.frame
    }

    /// The downward sensor cone, when the scenario has one.
    pub fn sensor(&self) -> Option<crate::barrier::sensor::Cone> {
        self.file.sensor
    }

    /// Height between transit layers: `layer_spacing`, else the safety
    /// distance (at least a millimetre).
    pub fn layer_spacing(&self) -> f64 {
        self.file
            .layer_spacing
            .unwrap_or(self.file.safety_distance)
            .max(MIN_RANGE)
    }

    /// The speed of `uav`: its own `speed`, else the scenario's.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Scenario, ScenarioFile, Uav};
    /// let mut fast = Uav::new("u2", 1.0, 1.0);
    /// fast.speed = Some(15.0);
    /// let s = ScenarioFile::rectangle(10.0, 10.0, 5.0, vec![Uav::new("u1", 1.0, 2.0), fast]);
    /// assert_eq!((s.speed_of(&s.uavs[0]), s.speed_of(&s.uavs[1])), (s.speed, 15.0));
    /// ```
    pub fn speed_of(&self, uav: &Uav) -> f64 {
        self.file.speed_of(uav)
    }

    /// The sensing range of `uav`: its own `sensing_range`, else the
    /// scenario's.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Scenario, Uav};
    /// // Four UAVs fill the four positions of a 100 m square at r = 80 m;
    /// // the last also sees farther.
    /// let mut uavs: Vec<Uav> =
    ///     (0..4).map(|i| Uav::new(format!("u{i}"), 10.0 + 20.0 * i as f64, 5.0)).collect();
    /// uavs[3].sensing_range = Some(95.0);
    /// let s = Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap();
    /// assert_eq!((s.range_of(&s.uavs()[0]), s.range_of(&s.uavs()[3])), (80.0, 95.0));
    /// assert_eq!(s.range_classes(), vec![95.0, 80.0]);
    /// ```
    pub fn range_of(&self, uav: &Uav) -> f64 {
        uav.sensing_range.unwrap_or(self.sensing_range)
    }

    /// The sensing range of each move's UAV, in move order, from this
    /// scenario (never the plan's copies; the scenario's range for an id
    /// it does not know).
    pub fn move_ranges(&self, plan: &crate::plan::Plan) -> Vec<f64> {
        let range: HashMap<&str, f64> = self
            .uavs()
            .iter()
            .map(|u| (u.id.as_str(), self.range_of(u)))
            .collect();
        plan.moves
            .iter()
            .map(|m| {
                range
                    .get(m.uav.as_str())
                    .copied()
                    .unwrap_or(self.sensing_range)
            })
            .collect()
    }

    /// The distinct sensing ranges of the fleet, longest first. Each is a
    /// possible spacing of the barrier's positions (see
    /// [`crate::plan::pipeline`]).
    pub fn range_classes(&self) -> Vec<f64> {
        self.file.range_classes(self.sensing_range)
    }

    /// True when some UAV carries a sensing range other than the
    /// scenario's: the barrier is then placed for the fleet's ranges
    /// ([`crate::plan::pipeline`]) and plans record their spacing.
    pub fn mixed_ranges(&self) -> bool {
        self.file.mixed_ranges(self.sensing_range)
    }

    /// The fastest speed in the fleet.
    pub fn fastest(&self) -> f64 {
        self.uavs()
            .iter()
            .map(|u| self.speed_of(u))
            .fold(self.speed(), f64::max)
    }

    /// Climb and descent speed: `vertical_speed`, else
    /// [`DEFAULT_VERTICAL_SPEED`].
    pub fn vertical_speed(&self) -> f64 {
        self.file.vertical_speed.unwrap_or(DEFAULT_VERTICAL_SPEED)
    }

    /// The outlines plans record: as the scenario gives them, each with its
    /// layout when that is not `diagonals` (in `region` or `regions`, as
    /// the scenario has them).
    pub fn resolved_outlines(&self) -> (Option<Outline>, Option<Vec<Outline>>) {
        self.file.resolved_outlines()
    }

    /// The layout a region gets: its own, else the scenario's, else
    /// `diagonals`.
    pub fn layout_of(&self, outline: &Outline) -> LayoutKind {
        self.file.layout_of(outline)
    }

    /// The UAVs' starts, in input order.
    pub fn starts(&self) -> Vec<Point> {
        self.uavs().iter().map(Uav::start).collect()
    }

    /// The potential positions of this scenario's barrier (Algorithm 1
    /// along every layout).
    pub fn positions(&self) -> Vec<PotentialPosition> {
        self.positions_at(self.sensing_range)
    }

    /// The potential positions spaced as `spacing` says: `r` apart
    /// everywhere (an `f64`: Algorithm 1 with range `r`, a mixed fleet's
    /// barrier served by the UAVs whose range is at least `r`), or edge by
    /// edge ([`Spacing`]).
    ///
    /// # Panics
    /// When a spacing is not positive.
    pub fn positions_at(&self, spacing: impl Into<Spacing>) -> Vec<PotentialPosition> {
        potential_positions(&self.terrain, spacing, self.safety_distance())
    }

    /// The formation `plan` leaves, as the scenario says it stands: each
    /// serving UAV's id, and its sensing disk — on the scenario's position
    /// (never the plan's claim of where that is), with the UAV's own range
    /// from the scenario, enlarged by the sensing tolerance
    /// ([`crate::barrier::disks::Disks::sensing`]). Moves naming an unknown
    /// position are left out (verification reports them).
    ///
    /// # Examples
    /// ```
    /// use cofre::{Planner, Scenario};
    /// let s = Scenario::load("data/demo-scenario.json".as_ref()).unwrap();
    /// let plan = Planner::new(&s).plan().unwrap().plan;
    /// let (ids, disks) = s.formation(&plan);
    /// assert_eq!((ids.len(), disks.len()), (16, 16));
    /// assert_eq!(disks.radii[0], s.sensing_radius());
    /// ```
    pub fn formation(&self, plan: &crate::plan::Plan) -> (Vec<String>, Disks) {
        let positions = self.positions_at(self.spacing_of(plan));
        let at: HashMap<String, Point> = positions
            .iter()
            .enumerate()
            .map(|(i, p)| (position_id(i), p.point))
            .collect();
        let (members, (centres, ranges)): (Vec<String>, (Vec<Point>, Vec<f64>)) = plan
            .moves
            .iter()
            .zip(self.move_ranges(plan))
            .filter_map(|(m, r)| at.get(&m.position).map(|p| (m.uav.clone(), (*p, r))))
            .unzip();
        (members, Disks::sensing(centres, ranges))
    }

    /// How far apart `plan`'s positions are: its `spacing` when it is one
    /// of the fleet's [`Scenario::range_classes`], else the scenario's
    /// sensing range, and each of its `edge_spacings` that names an edge
    /// of this scenario and one of the fleet's ranges (claims verification
    /// checks, never trusts: [`crate::plan::verify`] fails the others).
    pub fn spacing_of(&self, plan: &crate::plan::Plan) -> Spacing {
        let classes = self.range_classes();
        // Longest first: found by bisection (a plan may list many claims).
        let is_class = |r: f64| classes.binary_search_by(|c| r.total_cmp(c)).is_ok();
        let base = plan
            .spacing
            .filter(|&s| is_class(s))
            .unwrap_or(self.sensing_range);
        let mut spacing = Spacing::uniform(base);
        if !self.mixed_ranges() {
            return spacing;
        }
        let terrain = &self.terrain;
        let site: HashMap<&str, usize> = terrain
            .sites
            .iter()
            .enumerate()
            .map(|(k, s)| (s.region.id.as_str(), k))
            .collect();
        // The last claim of an edge wins (verify fails repeated ones).
        let mut edges: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
        for claim in &plan.edge_spacings {
            if let Some(&k) = site.get(claim.region.as_str())
                && (1..=terrain.sites[k].layout.edges.len()).contains(&claim.edge)
                && is_class(claim.spacing)
            {
                edges.insert((k, claim.edge - 1), claim.spacing);
            }
        }
        spacing.edges = edges
            .into_iter()
            .filter(|&(_, r)| r != base)
            .map(|((k, e), r)| (k, e, r))
            .collect();
        spacing
    }

    /// The radius every barrier check uses: the sensing range enlarged by
    /// [`crate::barrier::disks::SENSING_TOLERANCE`], so that
    /// positions computed in floating point exactly `r` apart (or `r` from a
    /// corner) still touch.
    pub fn sensing_radius(&self) -> f64 {
        crate::barrier::disks::sensing_radius(self.sensing_range)
    }

    /// The scenario as pretty JSON (its file, the sensor resolved).
    pub fn to_json(&self) -> String {
        self.file.to_json()
    }
}

impl fmt::Display for Scenario {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} region(s), r = {} m, {} UAVs",
            self.terrain.sites.len(),
            self.sensing_range,
            self.uavs().len()
        )
    }
}

/// A scenario serializes as its file (the sensor resolved).
impl serde::Serialize for Scenario {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.file.serialize(serializer)
    }
}

impl TryFrom<ScenarioFile> for Scenario {
    type Error = Invalidity;

    fn try_from(file: ScenarioFile) -> Result<Scenario, Invalidity> {
        Scenario::new(file)
    }
}

/// A scenario file read but not yet validated, with where it came from
/// (its path, and for GeoJSON which feature each field was drawn from):
/// the stage at which a caller may edit it ([`Loaded::file`]) before
/// [`Loaded::validate`], as the command line does for `--layout` and
/// `--altitude`.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The file as read (its sensor resolved).
    pub file: ScenarioFile,
    /// The path, as errors name it.
    pub path: String,
    /// For GeoJSON: the features the fields came from.
    drawn: Option<geojson::Drawn>,
}

impl Loaded {
    /// Reads a scenario file (JSON or GeoJSON, as [`Scenario::load`]
    /// decides) without validating it.
    ///
    /// # Errors
    /// [`ScenarioError`]: the file cannot be read or parsed.
    pub fn read(path: &Path) -> Result<Loaded, ScenarioError> {
        let shown = path.display().to_string();
        let extension = path.extension().and_then(|e| e.to_str());
        // A field file alone has no parameters: say how to give them.
        if let Some(e) = extension.filter(|e| {
            ["kml", "kmz", "shp", "dbf", "shx", "csv"]
                .iter()
                .any(|f| e.eq_ignore_ascii_case(f))
        }) {
            return Err(ScenarioError::FieldAlone {
                path: shown,
                kind: e.to_ascii_lowercase(),
            });
        }
        let text = read_text(path)?;
        let geojson_name = extension.is_some_and(|e| e.eq_ignore_ascii_case("geojson"));
        let folder = path.parent().unwrap_or(Path::new(""));
        Loaded::parse(&shown, &text, geojson_name, folder)
    }

    /// Parses scenario text read from `shown` (the name errors use): GeoJSON
    /// when it is a GeoJSON object ([`geojson::is_geojson`]), a scenario
    /// naming a field when it has a `field` key ([`field`]; its relative
    /// paths from the working folder), cofre's JSON otherwise, without
    /// validating it.
    ///
    /// # Errors
    /// [`ScenarioError`]: the text cannot be parsed.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::Loaded;
    /// let text = r#"{"region": {"width": 100, "height": 100}, "sensing_range": 30,
    ///     "uavs": [{"id": "a", "x": 1, "y": 2}]}"#;
    /// let loaded = Loaded::from_text("inline", text).unwrap();
    /// assert_eq!(loaded.path, "inline");
    /// assert!(loaded.validate_for_layout().is_ok());
    /// ```
    pub fn from_text(shown: &str, text: &str) -> Result<Loaded, ScenarioError> {
        Loaded::parse(shown, text, false, Path::new(""))
    }

    fn parse(
        shown: &str,
        text: &str,
        geojson_name: bool,
        folder: &Path,
    ) -> Result<Loaded, ScenarioError> {
        let shown = shown.to_string();
        if !geojson_name && field::names_a_field(text) {
            let drawn =
                field::scenario_from_field(text, folder).map_err(|error| ScenarioError::Field {
                    path: shown.clone(),
                    error: Box::new(error),
                })?;
            return Ok(Loaded {
                file: drawn.scenario.clone(),
                path: shown,
                drawn: Some(drawn),
            });
        }
        if geojson_name || geojson::is_geojson(text) {
            let drawn =
                geojson::scenario_from_geojson(text).map_err(|error| ScenarioError::GeoJson {
                    path: shown.clone(),
                    error,
                })?;
            Ok(Loaded {
                file: drawn.scenario.clone(),
                path: shown,
                drawn: Some(drawn),
            })
        } else {
            let file = ScenarioFile::from_json(text).map_err(|error| ScenarioError::Parse {
                path: shown.clone(),
                error,
            })?;
            Ok(Loaded {
                file,
                path: shown,
                drawn: None,
            })
        }
    }

    /// Validates the file as [`Scenario::for_layout`] does: any fleet
    /// passes.
    ///
    /// # Errors
    /// As [`Loaded::validate`].
    pub fn validate_for_layout(self) -> Result<Scenario, ScenarioError> {
        self.validate_with(Scenario::for_layout)
    }

    /// Validates the file as it now stands.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`], naming the file, the first problem and,
    /// for GeoJSON, the feature it lies in.
    pub fn validate(self) -> Result<Scenario, ScenarioError> {
        self.validate_with(Scenario::new)
    }

    fn validate_with(
        self,
        validate: impl FnOnce(ScenarioFile) -> Result<Scenario, Invalidity>,
    ) -> Result<Scenario, ScenarioError> {
        let Loaded { file, path, drawn } = self;
        let has_area = file.area.is_some();
        validate(file).map_err(|invalidity| {
            // A fleet in a launch yard beside the field is the usual case.
            let hint = match (&invalidity, has_area, &drawn) {
                (Invalidity::OutsideRegion { .. }, false, Some(_)) => Some(
                    "without an area UAVs start inside a region; to start them in a launch yard, draw an area around every start as a Polygon feature with \"properties\": {\"role\": \"area\"}".to_string(),
                ),
                (Invalidity::OutsideRegion { .. }, false, None) => Some(
                    "without an area UAVs start inside a region; to start them in a launch yard, give an area around every start, \"area\": {\"polygon\": [[x, y], …]}".to_string(),
                ),
                _ => None,
            };
            ScenarioError::Invalid {
                path,
                feature: drawn
                    .as_ref()
                    .zip(invalidity.field())
                    .and_then(|(d, f)| d.feature_of(&f)),
                place: drawn.as_ref().and_then(|d| d.place_of(&invalidity)),
                hint,
                invalidity: Box::new(invalidity),
            }
        })
    }
}
