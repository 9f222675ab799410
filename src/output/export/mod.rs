//! Flight files: a plan written in the formats operators fly with.
//!
//! | format | files | coordinates |
//! |---|---|---|
//! | [`Format::Geojson`] | one FeatureCollection: regions, layout edges, positions, one LineString per move | longitude/latitude with a frame, else the plan's metres (said in the `cofre` member) |
//! | [`Format::Qgc`] | one QGroundControl `.plan` per UAV ([`qgc`]) | longitude/latitude |
//! | [`Format::Wpl`] | one `QGC WPL 110` text mission per UAV ([`wpl`]) | longitude/latitude |
//! | [`Format::Skybrush`] | a zip of one CSV per UAV, `Time_msec,x,y,z` ([`skybrush`]) | the plan's metres, east and north |
//!
//! One file per UAV that serves a position, named by its id
//! ([`file_stems`]); idle and unassigned UAVs stay where they are and get
//! none. The missions ([`mission`]) share one item list: take off over the
//! start to the formation altitude, set the speed, hold at the start for
//! the departure delay (a `NAV_LOITER_TIME`), fly to the position and hold
//! there. Every mission starts at the same instant; the plan's clock
//! starts when each UAV is at the formation altitude over its start.
//!
//! Nothing here trusts the plan: every coordinate must be finite and,
//! with a frame, within [`crate::geometry::frame::MAX_RADIUS`] of its
//! origin; every time finite, non-negative and at most [`MAX_TIME`]; the
//! number of samples bounded ([`MAX_SAMPLES`]).

pub mod geojson;
pub mod mission;
pub mod qgc;
pub mod skybrush;
pub mod wpl;

use crate::barrier::Terrain;
use crate::geometry::Point;
use crate::geometry::frame::{GeoFrame, MAX_RADIUS};
use crate::plan::Plan;
use crate::plan::scenario::MAX_EXTENT;
use std::collections::HashSet;

/// The latest time a plan may name, seconds (about 11.6 days).
pub const MAX_TIME: f64 = 1e6;
/// The most samples a Skybrush export writes over all UAVs.
pub const MAX_SAMPLES: usize = 20_000_000;
/// The longest file stem, bytes.
pub const MAX_STEM_BYTES: usize = 100;

/// An export format, named in lower case on the command line.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    strum::Display,
    strum::EnumString,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[strum(serialize_all = "lowercase")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Format {
    /// GeoJSON (RFC 7946).
    Geojson,
    /// QGroundControl `.plan` files.
    Qgc,
    /// Skybrush Studio zipped CSV.
    Skybrush,
    /// MAVLink `QGC WPL 110` text.
    Wpl,
}

impl Format {
    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// True when the export is one file (`-o FILE` works).
    pub fn single_file(self) -> bool {
        matches!(self, Format::Geojson | Format::Skybrush)
    }

    /// True when the files need longitude and latitude.
    pub fn needs_frame(self) -> bool {
        matches!(self, Format::Qgc | Format::Wpl)
    }

    /// The name of the file a single-file format writes into `--out DIR`,
    /// or the extension of each per-UAV file.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Geojson => "geojson",
            Format::Qgc => "plan",
            Format::Skybrush => "zip",
            Format::Wpl => "waypoints",
        }
    }
}

/// How to export.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Where the metres are on the Earth: the plan's frame, or one given
    /// for a plan that has none.
    pub frame: Option<GeoFrame>,
    /// The formation altitude, metres above the frame's height.
    pub altitude: f64,
    /// How long each UAV holds at its position, seconds (a waypoint's hold
    /// time).
    pub hold: f64,
    /// Skybrush samples per second while a UAV flies.
    pub rate: f64,
    /// How far the geofence lies outside the region and the start, metres.
    pub fence_margin: f64,
}

impl ExportOptions {
    /// The options a plan implies: its frame and altitude, no hold, 4
    /// samples a second, a 10 m fence margin.
    ///
    /// # Examples
    /// ```
    /// # use cofre::output::export::ExportOptions;
    /// # use cofre::{Scenario, Solver, Timing, Uav, Planner};
    /// # let uavs = vec![Uav::new("u1", 50.0, 90.0), Uav::new("u2", 10.0, 50.0),
    /// #     Uav::new("u3", 50.0, 10.0), Uav::new("u4", 90.0, 50.0)];
    /// # let plan = Planner::new(&Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap()).solver(Solver::Optimal).timing(Timing::SameSpeed).plan().unwrap().plan;
    /// let o = ExportOptions::of(&plan);
    /// assert_eq!((o.altitude, o.rate), (0.0, 4.0));
    /// ```
    pub fn of(plan: &Plan) -> ExportOptions {
        ExportOptions {
            frame: plan.frame,
            altitude: plan.altitude.unwrap_or(0.0),
            hold: 0.0,
            rate: 4.0,
            fence_margin: 10.0,
        }
    }
}

/// One file of an export.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportFile {
    /// Its name (no folder).
    pub name: String,
    /// Its contents.
    pub bytes: Vec<u8>,
}

/// Why a plan cannot be exported.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExportError {
    /// Longitude and latitude are needed, and the plan has no frame.
    #[error(
        "the plan has no geographic frame (its scenario was in metres); `{0}` files need longitude and latitude: give an origin for the plan's (0, 0)"
    )]
    NoFrame(&'static str),
    /// A mission at or below the ground.
    #[error(
        "the formation altitude is {0} m, at or below the frame's height: give an altitude above it (or `altitude` in the scenario) for missions that fly"
    )]
    Grounded(f64),
    /// A format this build leaves out (built without its feature).
    #[error("`{0}` exports need cofre built with the `{1}` feature")]
    Unavailable(&'static str, &'static str),
    /// An option out of range.
    #[error("`{name}` {}: {rule}", crate::geometry::Num(*.value))]
    Option {
        /// The option ([`ExportOptions`]' field).
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        rule: &'static str,
    },
    /// A coordinate no flight file can hold.
    #[error("field `moves[{index}]` (uav \"{uav}\"): {problem}")]
    Move {
        /// Index in `moves`.
        index: usize,
        /// The UAV.
        uav: String,
        /// What is wrong.
        problem: String,
    },
    /// A place that is not where the plan says.
    #[error("{0}")]
    Plan(String),
    /// Too many samples.
    #[error(
        "the Skybrush export would write {0} samples, more than the limit of {MAX_SAMPLES}: lower the sample rate"
    )]
    TooManySamples(usize),
    /// The sink could not take a file ([`export_to`]).
    #[error("{file}: {message}")]
    Write {
        /// The file being written.
        file: String,
        /// What the system said.
        message: String,
    },
}

/// A writer an export can seek back in (a zip archive writes its entries'
/// sizes after them): a file, or a `Cursor` over bytes.
pub trait WriteSeek: std::io::Write + std::io::Seek {}
impl<T: std::io::Write + std::io::Seek> WriteSeek for T {}

/// Where [`export_to`] puts its files, one at a time: a folder, one file,
/// memory ([`export`]).
pub trait Sink {
    /// Writes the file `name`: `write` produces its bytes into the writer
    /// given (and its error is returned as it is).
    ///
    /// # Errors
    /// `write`'s error, or the sink's own as [`ExportError::Write`].
    fn file(
        &mut self,
        name: &str,
        write: &mut dyn FnMut(&mut dyn WriteSeek) -> Result<(), ExportError>,
    ) -> Result<(), ExportError>;
}

/// A [`Sink`] that keeps every file in memory, in order.
///
/// # Examples
/// ```
/// use cofre::output::export::{Memory, Sink};
/// let mut m = Memory::default();
/// m.file("a.txt", &mut |w| Ok(w.write_all(b"hi").unwrap())).unwrap();
/// assert_eq!((m.0[0].name.as_str(), m.0[0].bytes.as_slice()), ("a.txt", &b"hi"[..]));
/// ```
#[derive(Debug, Default)]
pub struct Memory(pub Vec<ExportFile>);

impl Sink for Memory {
    fn file(
        &mut self,
        name: &str,
        write: &mut dyn FnMut(&mut dyn WriteSeek) -> Result<(), ExportError>,
    ) -> Result<(), ExportError> {
        let mut bytes = std::io::Cursor::new(Vec::new());
        write(&mut bytes)?;
        self.0.push(ExportFile {
            name: name.to_string(),
            bytes: bytes.into_inner(),
        });
        Ok(())
    }
}

/// Writes `bytes` whole, for a [`Sink`] closure.
fn put(w: &mut dyn WriteSeek, name: &str, bytes: &[u8]) -> Result<(), ExportError> {
    w.write_all(bytes).map_err(|e| ExportError::Write {
        file: name.to_string(),
        message: e.to_string(),
    })
}

/// Checks a plan's moves and a place set before exporting (see the module
/// docs).
fn check_plan(plan: &Plan, options: &ExportOptions) -> Result<(), ExportError> {
    for (name, value, ok, rule) in [
        (
            "altitude",
            options.altitude,
            options.altitude.abs() <= crate::plan::scenario::MAX_ALTITUDE,
            "must be finite, within ±10,000 m",
        ),
        (
            "hold",
            options.hold,
            (0.0..=MAX_TIME).contains(&options.hold),
            "must be within [0, 1e6] seconds",
        ),
        (
            "rate",
            options.rate,
            (0.01..=1000.0).contains(&options.rate),
            "must be within [0.01, 1000] samples a second",
        ),
        (
            "fence_margin",
            options.fence_margin,
            (0.0..=10_000.0).contains(&options.fence_margin),
            "must be within [0, 10000] metres",
        ),
    ] {
        if !ok {
            return Err(ExportError::Option { name, value, rule });
        }
    }
    if let Some(frame) = &options.frame {
        frame
            .check()
            .map_err(|e| ExportError::Plan(format!("field `frame`: {e}")))?;
    }
    for (name, value, max) in [
        ("speed", plan.speed, crate::plan::scenario::MAX_SPEED),
        ("sensing_range", plan.sensing_range, MAX_EXTENT),
        ("safety_distance", plan.safety_distance, MAX_EXTENT),
    ] {
        let floor_ok = if name == "safety_distance" {
            value >= 0.0
        } else {
            value > 0.0
        };
        if !(floor_ok && value <= max) {
            return Err(ExportError::Plan(format!(
                "field `{name}`: {} is not a number in (0, {max}]",
                crate::geometry::Num(value)
            )));
        }
    }
    let limit = place_limit(options);
    for (index, p) in plan.positions.iter().enumerate() {
        let d = p.x.hypot(p.y);
        if d.is_nan() || d > limit {
            return Err(ExportError::Plan(format!(
                "field `positions[{index}]` ({}): [{}, {}] lies {d} m from the frame's origin, beyond the limit of {limit} m",
                crate::plan::report::printable(&p.id),
                p.x,
                p.y
            )));
        }
    }
    let mut seen = HashSet::new();
    for (index, m) in plan.moves.iter().enumerate() {
        if !seen.insert(m.uav.as_str()) {
            return Err(ExportError::Move {
                index,
                uav: m.uav.clone(),
                problem: "the UAV has another move before this one".into(),
            });
        }
        if let Some(w) = &m.waypoints {
            let z0 = w.first().map_or(f64::NAN, |w| w[2]);
            if let Err(e) = crate::plan::layer_of(w, m.from, m.to, m.depart, m.arrive, z0) {
                return Err(ExportError::Move {
                    index,
                    uav: m.uav.clone(),
                    problem: e.to_string(),
                });
            }
        }
        if !(m.distance.is_finite() && m.distance >= 0.0) {
            return Err(ExportError::Move {
                index,
                uav: m.uav.clone(),
                problem: format!("`distance` {} is not a length", m.distance),
            });
        }
        let fail = |problem: String| ExportError::Move {
            index,
            uav: m.uav.clone(),
            problem,
        };
        for (name, p) in [("from", m.from), ("to", m.to)] {
            let d = p.x.hypot(p.y);
            if d.is_nan() || d > limit {
                return Err(fail(format!(
                    "`{name}` [{}, {}] lies {d} m from the frame's origin, beyond the limit of {limit} m",
                    p.x, p.y
                )));
            }
        }
        let times_ok = (0.0..=MAX_TIME).contains(&m.depart)
            && (m.depart..=MAX_TIME).contains(&m.arrive)
            && (0.0..=MAX_TIME).contains(&m.delay);
        if !times_ok {
            return Err(fail(format!(
                "departs at {}, arrives at {}, delay {}: times must satisfy 0 ≤ depart ≤ arrive ≤ {MAX_TIME} s",
                m.depart, m.arrive, m.delay
            )));
        }
    }
    Ok(())
}

/// How far from the origin a place may be: [`MAX_RADIUS`] with a frame,
/// [`MAX_EXTENT`] without.
fn place_limit(options: &ExportOptions) -> f64 {
    if options.frame.is_some() {
        MAX_RADIUS
    } else {
        MAX_EXTENT
    }
}

/// Checks the regions the plan claims against the same limit as its moves,
/// and, for the formats in longitude and latitude (`lon_lat`), that each
/// can be written so ([`crate::geometry::frame::ring_is_plain`]).
fn check_field(
    terrain: &Terrain,
    options: &ExportOptions,
    lon_lat: bool,
) -> Result<(), ExportError> {
    let limit = place_limit(options);
    for site in &terrain.sites {
        if let Some(frame) = options.frame.filter(|_| lon_lat) {
            let ring: Vec<[f64; 2]> = site
                .region
                .polygon()
                .corners()
                .iter()
                .map(|&c| {
                    let (lon, lat) = frame.to_geodetic(c);
                    [lon, lat]
                })
                .collect();
            crate::geometry::frame::ring_is_plain(&ring).map_err(|e| {
                ExportError::Plan(format!(
                    "region {:?} {e}: flight files in longitude and latitude cannot hold it",
                    site.region.id
                ))
            })?;
        }
        for c in site.region.polygon().corners() {
            let d = c.x.hypot(c.y);
            if d.is_nan() || d > limit {
                return Err(ExportError::Plan(format!(
                    "region {:?}: corner [{}, {}] lies {d} m from the frame's origin, beyond the limit of {limit} m",
                    site.region.id, c.x, c.y
                )));
            }
        }
    }
    Ok(())
}

/// File stems for `ids`, one each, in order: the id with every character
/// outside `[A-Za-z0-9._-]` replaced by `_`, no leading dot, at most
/// [`MAX_STEM_BYTES`] bytes, and a `-2`, `-3`, … suffix where two would
/// otherwise be equal ignoring case (so that no file system merges them).
///
/// # Examples
/// ```
/// use cofre::output::export::file_stems;
/// assert_eq!(file_stems(&["u7", "../etc", "U7", "a b"]), ["u7", "_.._etc", "U7-2", "a_b"]);
/// ```
pub fn file_stems(ids: &[&str]) -> Vec<String> {
    let mut taken = HashSet::new();
    ids.iter()
        .map(|id| {
            let mut stem: String = id
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            if stem.starts_with('.') || stem.is_empty() {
                stem.insert(0, '_');
            }
            stem.truncate(MAX_STEM_BYTES);
            let mut candidate = stem.clone();
            let mut n = 1;
            while !taken.insert(candidate.to_ascii_lowercase()) {
                n += 1;
                candidate = format!("{stem}-{n}");
            }
            candidate
        })
        .collect()
}

/// The regions and layouts a plan claims (for drawing, never for a
/// verdict).
fn claimed_terrain(plan: &Plan) -> Result<Terrain, ExportError> {
    plan.claimed_terrain()
        .map_err(|e| ExportError::Plan(format!("the plan's regions: {e}")))
}

/// Converts plan metres to `[longitude, latitude]` (or leaves them as
/// metres without a frame).
#[derive(Clone, Copy, Debug)]
struct Place(Option<GeoFrame>);

impl Place {
    fn of(&self, p: Point) -> [f64; 2] {
        match self.0 {
            Some(f) => {
                let (lon, lat) = f.to_geodetic(p);
                [lon, lat]
            }
            None => [p.x, p.y],
        }
    }
}

/// Exports `plan` in `format`.
///
/// Returns the files, named (for the per-UAV formats, by
/// [`file_stems`] plus the format's extension, and an `index.json`
/// listing which file flies which UAV).
///
/// # Errors
/// [`ExportError`] for a plan or options that cannot be exported (see the
/// module docs).
///
/// # Examples
/// ```
/// use cofre::output::export::{export, ExportOptions, Format};
/// # use cofre::{Scenario, Solver, Timing, Uav, Planner};
/// # let uavs = vec![Uav::new("u1", 50.0, 90.0), Uav::new("u2", 10.0, 50.0),
/// #     Uav::new("u3", 50.0, 10.0), Uav::new("u4", 90.0, 50.0)];
/// # let plan = Planner::new(&Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap()).solver(Solver::Optimal).timing(Timing::SameSpeed).plan().unwrap().plan;
/// let files = export(&plan, Format::Skybrush, &ExportOptions::of(&plan)).unwrap();
/// assert_eq!((files[0].name.as_str(), files[1].name.as_str()), ("skybrush.zip", "index.json"));
/// // A metre plan has no longitude and latitude for a QGroundControl mission.
/// assert!(export(&plan, Format::Qgc, &ExportOptions::of(&plan)).is_err());
/// ```
pub fn export(
    plan: &Plan,
    format: Format,
    options: &ExportOptions,
) -> Result<Vec<ExportFile>, ExportError> {
    let mut memory = Memory::default();
    export_to(plan, format, options, &mut memory)?;
    Ok(memory.0)
}

/// The checks [`export_to`] makes before it writes anything: the plan's
/// numbers and places, the options, a frame and an altitude for the
/// missions, the number of Skybrush samples. Returns the plan's terrain.
/// (A move whose fence cannot be written in plain longitude and latitude
/// is found only as its mission is written.)
///
/// # Errors
/// As [`export`].
///
/// # Examples
/// ```
/// use cofre::output::export::{preflight, ExportOptions, Format};
/// # use cofre::{Scenario, Solver, Timing, Uav, Planner};
/// # let uavs = vec![Uav::new("u1", 50.0, 90.0), Uav::new("u2", 10.0, 50.0),
/// #     Uav::new("u3", 50.0, 10.0), Uav::new("u4", 90.0, 50.0)];
/// # let plan = Planner::new(&Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap()).solver(Solver::Optimal).timing(Timing::SameSpeed).plan().unwrap().plan;
/// let options = ExportOptions { rate: 0.0, ..ExportOptions::of(&plan) };
/// assert!(preflight(&plan, Format::Skybrush, &options).is_err());
/// ```
pub fn preflight(
    plan: &Plan,
    format: Format,
    options: &ExportOptions,
) -> Result<Terrain, ExportError> {
    check_plan(plan, options)?;
    let field = claimed_terrain(plan)?;
    check_field(&field, options, format != Format::Skybrush)?;
    match format {
        Format::Qgc | Format::Wpl => {
            if options.frame.is_none() {
                return Err(ExportError::NoFrame(format.name()));
            }
            if options.altitude <= 0.0 {
                return Err(ExportError::Grounded(options.altitude));
            }
        }
        Format::Skybrush => skybrush::check(plan, options)?,
        Format::Geojson => {}
    }
    Ok(field)
}

/// [`export`] into a [`Sink`], one file at a time: the Skybrush archive
/// streams one UAV's samples at a time, so that a long, finely sampled
/// show never sits in memory whole. Every check comes before the first
/// file; the sink gets the files in order, [`INDEX`] last.
///
/// # Errors
/// As [`export`], and the sink's.
///
/// # Examples
/// ```
/// use cofre::output::export::{export, export_to, ExportOptions, Format, Memory};
/// # use cofre::{Scenario, Solver, Timing, Uav, Planner};
/// # let uavs = vec![Uav::new("u1", 50.0, 90.0), Uav::new("u2", 10.0, 50.0),
/// #     Uav::new("u3", 50.0, 10.0), Uav::new("u4", 90.0, 50.0)];
/// # let plan = Planner::new(&Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap()).solver(Solver::Optimal).timing(Timing::SameSpeed).plan().unwrap().plan;
/// let mut sink = Memory::default();
/// export_to(&plan, Format::Geojson, &ExportOptions::of(&plan), &mut sink).unwrap();
/// assert_eq!(sink.0, export(&plan, Format::Geojson, &ExportOptions::of(&plan)).unwrap());
/// ```
pub fn export_to(
    plan: &Plan,
    format: Format,
    options: &ExportOptions,
    sink: &mut dyn Sink,
) -> Result<(), ExportError> {
    let field = preflight(plan, format, options)?;
    let ids: Vec<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let stems = file_stems(&ids);
    let mut names: Vec<String> = Vec::with_capacity(plan.moves.len() + 1);
    let mut entries = Vec::with_capacity(plan.moves.len());
    let entry = |m: &crate::plan::Move, file: &str| {
        serde_json::json!({
            "uav": m.uav, "file": file, "position": m.position,
            "depart": m.depart, "arrive": m.arrive,
        })
    };
    let note = match format {
        Format::Qgc | Format::Wpl => {
            let frame = options.frame.expect("checked by preflight");
            for (m, stem) in plan.moves.iter().zip(&stems) {
                let mission =
                    mission::Mission::of(plan, m, &field, frame, options, format == Format::Qgc)?;
                let name = format!("{stem}.{}", format.extension());
                let bytes = match format {
                    Format::Qgc => qgc::write(&mission),
                    _ => wpl::write(&mission),
                };
                entries.push(entry(m, &name));
                sink.file(&name, &mut |w| put(w, &name, &bytes))?;
                names.push(name);
            }
            "one mission per UAV that serves a position; start them together"
        }
        Format::Geojson => {
            let bytes = geojson::write(plan, &field, Place(options.frame));
            sink.file("plan.geojson", &mut |w| put(w, "plan.geojson", &bytes))?;
            names.push("plan.geojson".into());
            entries.extend(plan.moves.iter().map(|m| entry(m, "plan.geojson")));
            "every move is a LineString of plan.geojson"
        }
        Format::Skybrush => {
            sink.file("skybrush.zip", &mut |w| {
                skybrush::write_to(plan, options, w)
            })?;
            names.push("skybrush.zip".into());
            for (m, stem) in plan.moves.iter().zip(&stems) {
                entries.push(entry(m, &format!("skybrush.zip:{stem}.csv")));
            }
            "one CSV per UAV in skybrush.zip, named by its id"
        }
    };
    let mut index = serde_json::json!({
        "format": format.name(), "plan_solver": plan.solver, "note": note,
        "files": names, "uavs": entries,
    });
    if format == Format::Skybrush {
        // The CSVs are in metres: where their (0, 0) lies, and which way
        // their axes point, for a show tool to place them on the map.
        index["axes"] = serde_json::json!(if options.frame.is_some() {
            "x metres east, y metres north, z metres up from the origin's height"
        } else {
            "x, y metres in the plan's own frame (it has no geographic origin), z metres up"
        });
        index["origin"] = match options.frame {
            Some(f) => serde_json::json!({
                "longitude": f.longitude, "latitude": f.latitude, "height": f.height,
            }),
            None => serde_json::Value::Null,
        };
    }
    let bytes = (serde_json::to_string_pretty(&index).expect("plain data") + "\n").into_bytes();
    sink.file(INDEX, &mut |w| put(w, INDEX, &bytes))
}

/// The name of the list of an export's files, written last into `--out`.
pub const INDEX: &str = "index.json";

/// The files an earlier export wrote into a folder, as its [`INDEX`] lists
/// them (with the index itself); `None` when there is no readable index.
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// std::fs::write(dir.path().join("index.json"), r#"{"files": ["u1.plan"]}"#).unwrap();
/// let owned = cofre::output::export::owned_files(dir.path()).unwrap();
/// assert!(owned.contains("u1.plan") && owned.contains("index.json"));
/// ```
pub fn owned_files(folder: &std::path::Path) -> Option<HashSet<String>> {
    #[derive(serde::Deserialize)]
    struct Index {
        files: Vec<String>,
    }
    let text = crate::plan::input::read_text(&folder.join(INDEX)).ok()?;
    let index: Index = serde_json::from_str(&text).ok()?;
    let mut owned: HashSet<String> = index.files.into_iter().collect();
    owned.insert(INDEX.to_string());
    Some(owned)
}
