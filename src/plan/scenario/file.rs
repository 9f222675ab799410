//! The scenario file as written: plain data, read by serde, with the
//! edits the command line makes before validation.

use super::invalid::Invalidity;
use super::{DEFAULT_SAFETY_DISTANCE, DEFAULT_SPEED};
use crate::barrier::layout::{Layout, LayoutKind};
use crate::barrier::region::{MIN_SIDE, Region};
use crate::barrier::{Site, Terrain};
use crate::geometry::Point;
use crate::geometry::frame::GeoFrame;
use crate::geometry::polygon::PolygonError;
use crate::plan::input::{JsonError, parse_json};
use serde::{Deserialize, Serialize};

fn default_safety_distance() -> f64 {
    DEFAULT_SAFETY_DISTANCE
}
fn default_speed() -> f64 {
    DEFAULT_SPEED
}

/// One UAV's identity and start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uav {
    /// Unique name.
    pub id: String,
    /// Start x, metres.
    pub x: f64,
    /// Start y, metres.
    pub y: f64,
    /// The altitude the UAV reports, metres above the frame's height (from
    /// a GeoJSON `altitude`). Planning is in the plane at the formation
    /// [`ScenarioFile::altitude`]; the flight files climb or descend to it
    /// at the start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// This UAV's own speed, m/s (overrides the scenario's `speed`: mixed
    /// fleets; see [`super::Scenario::speed_of`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// This UAV's own sensing range, m (overrides the scenario's
    /// `sensing_range`: mixed fleets; see [`super::Scenario::range_of`] and
    /// [`crate::plan::pipeline`] for how a barrier of mixed ranges is
    /// placed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensing_range: Option<f64>,
}

impl Uav {
    /// A UAV at `(x, y)` with no reported altitude.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::Uav;
    /// assert_eq!(Uav::new("u1", 3.0, 4.0).start().x, 3.0);
    /// ```
    pub fn new(id: impl Into<String>, x: f64, y: f64) -> Uav {
        Uav {
            id: id.into(),
            x,
            y,
            altitude: None,
            speed: None,
            sensing_range: None,
        }
    }

    /// The start as a point.
    pub fn start(&self) -> Point {
        Point::new(self.x, self.y)
    }
}

/// A region's outline as files write it: `{"width": W, "height": H}` (the
/// rectangle `(0, 0)–(W, H)`, the paper's case) or `{"polygon": [[x, y],
/// …]}` (a simple polygon, either orientation), with an optional `"id"`
/// and `"layout"` ([`crate::barrier::region`] for the region it makes).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outline {
    /// The region's name (several regions: required and unique).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// Rectangle width, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    /// Rectangle height, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Polygon corners `[x, y]`, either orientation.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::geometry::xy::optional_pairs"
    )]
    pub polygon: Option<Vec<[f64; 2]>>,
    /// This region's layout (else the scenario's, else `diagonals` where
    /// it can be built and `steiner` where it cannot:
    /// [`LayoutKind::default_for`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layout: Option<LayoutKind>,
}

/// Why an outline is not a region.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RegionError {
    /// Neither a rectangle nor a polygon, or both.
    #[error("give either `width` and `height` or `polygon`")]
    Shape,
    /// A rectangle side is not a positive finite number.
    #[error(
        "`{field}`: must be a finite number of at least {MIN_SIDE} m (a millimetre), got {}",
        crate::geometry::Num(*.value)
    )]
    Side {
        /// `width` or `height`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// The polygon is not simple.
    #[error("`polygon`: {0}")]
    Polygon(#[from] PolygonError),
}

impl Outline {
    /// The rectangle `(0, 0)–(w, h)`.
    pub fn rectangle(width: f64, height: f64) -> Outline {
        Outline {
            width: Some(width),
            height: Some(height),
            ..Outline::default()
        }
    }

    /// A polygon.
    pub fn polygon(corners: &[Point]) -> Outline {
        Outline {
            polygon: Some(corners.iter().map(|p| [p.x, p.y]).collect()),
            ..Outline::default()
        }
    }

    /// The region this outline describes, named `id` unless it names
    /// itself.
    ///
    /// # Errors
    /// [`RegionError`] for a missing or doubled shape, a bad side, or a
    /// polygon that is not simple.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::Outline;
    /// let r = Outline::rectangle(30.0, 20.0).region("field").unwrap();
    /// assert!(r.is_rectangle() && r.id == "field");
    /// assert!(Outline::rectangle(0.0, 20.0).region("field").is_err());
    /// ```
    pub fn region(&self, id: &str) -> Result<Region, RegionError> {
        let id = self.id.as_deref().unwrap_or(id);
        match (self.width, self.height, &self.polygon) {
            (Some(w), Some(h), None) => {
                for (field, value) in [("width", w), ("height", h)] {
                    if !(value.is_finite() && value >= MIN_SIDE) {
                        return Err(RegionError::Side { field, value });
                    }
                }
                Ok(Region::rectangle(id, w, h))
            }
            (None, None, Some(corners)) => Ok(Region::from_corners(
                id,
                corners.iter().map(|c| Point::new(c[0], c[1])).collect(),
            )?),
            _ => Err(RegionError::Shape),
        }
    }
}

/// A planning problem as read from a scenario file, before validation
/// (see the module docs; [`super::Scenario`] is the validated one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// The one region (or use `regions`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub region: Option<Outline>,
    /// Several regions (or use `region`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_objects"
    )]
    pub regions: Option<Vec<Outline>>,
    /// Where UAVs may start; without it, in any region.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub area: Option<Outline>,
    /// The layout of every region that names none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layout: Option<LayoutKind>,
    /// Sensing range `r` of every UAV, metres: given, or (`None` in the
    /// file) the ground footprint of `sensor` at the formation altitude,
    /// which [`ScenarioFile::resolve_sensor`] puts in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensing_range: Option<f64>,
    /// Minimum centre-to-centre distance between two UAVs, metres.
    #[serde(default = "default_safety_distance")]
    pub safety_distance: f64,
    /// Speed of every UAV, m/s.
    #[serde(default = "default_speed")]
    pub speed: f64,
    /// The fleet, in input order (missing: none, for `layout` and
    /// `positions`, which size a fleet; planning refuses an empty one).
    #[serde(default, deserialize_with = "crate::plan::input::objects")]
    pub uavs: Vec<Uav>,
    /// Where the metres are on the Earth (scenarios drawn in GeoJSON have
    /// one; see [`crate::geometry::frame`]).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub frame: Option<GeoFrame>,
    /// For a scenario read from GeoJSON: each region's corners as drawn,
    /// `[longitude, latitude]`, in the order of the regions (not written:
    /// a scenario file is in metres). Two regions that only touch as drawn
    /// are not refused for the thin band their chords in the plane share.
    #[serde(skip)]
    pub drawn: Option<Vec<Vec<[f64; 2]>>>,
    /// The formation altitude, metres above the frame's height (default 0:
    /// the plane of the paper's model). Flight files fly at it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// Height between transit layers, metres (default: the safety
    /// distance; see [`crate::flight::layers`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer_spacing: Option<f64>,
    /// Climb and descent speed, m/s (default
    /// [`super::DEFAULT_VERTICAL_SPEED`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_speed: Option<f64>,
    /// A downward sensor cone instead of a disk: the sensing range is then
    /// its ground footprint at `altitude`, and without an `altitude` the
    /// formation flies at the height of the largest footprint
    /// ([`crate::barrier::sensor`]; see [`ScenarioFile::resolve_sensor`]).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub sensor: Option<crate::barrier::sensor::Cone>,
}

/// Why a scenario's JSON text is not a scenario file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParseError {
    /// Malformed JSON, a missing or unknown field, or a value of the wrong
    /// type.
    #[error(transparent)]
    Json(#[from] JsonError),
    /// The sensor cone gives no sensing range.
    #[error(transparent)]
    Sensor(#[from] super::SensorError),
}

impl ScenarioFile {
    /// A scenario of one `width × height` rectangle with the paper's
    /// layout.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{ScenarioFile, Uav};
    /// let s = ScenarioFile::rectangle(100.0, 100.0, 80.0, vec![Uav::new("a", 10.0, 10.0)]);
    /// assert_eq!(s.build_terrain().unwrap().sites.len(), 1);
    /// ```
    pub fn rectangle(width: f64, height: f64, sensing_range: f64, uavs: Vec<Uav>) -> ScenarioFile {
        ScenarioFile {
            region: Some(Outline::rectangle(width, height)),
            regions: None,
            area: None,
            layout: None,
            sensing_range: Some(sensing_range),
            safety_distance: DEFAULT_SAFETY_DISTANCE,
            speed: DEFAULT_SPEED,
            uavs,
            frame: None,
            drawn: None,
            altitude: None,
            layer_spacing: None,
            vertical_speed: None,
            sensor: None,
        }
    }

    /// Parses a scenario from JSON text, resolving its sensor
    /// ([`ScenarioFile::resolve_sensor`]) but not validating it.
    ///
    /// # Errors
    /// [`ParseError`]: serde's message (naming the line, column and field)
    /// on malformed JSON, a missing or unknown field, or a value of the
    /// wrong type; or what the sensor cannot give.
    pub fn from_json(text: &str) -> Result<ScenarioFile, ParseError> {
        #[derive(Deserialize)]
        #[serde(transparent)]
        struct File(#[serde(deserialize_with = "crate::plan::input::object")] ScenarioFile);
        let mut scenario =
            parse_json::<File>(text.strip_prefix('\u{feff}').unwrap_or(text)).map(|f| f.0)?;
        scenario.resolve_sensor()?;
        Ok(scenario)
    }

    /// The scenario as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serializes")
    }

    /// The speed of `uav`: its own `speed`, else the scenario's.
    pub fn speed_of(&self, uav: &Uav) -> f64 {
        uav.speed.unwrap_or(self.speed)
    }

    /// The distinct sensing ranges of the fleet (each UAV's own, else
    /// `default`), longest first; `default` alone without UAVs.
    pub(crate) fn range_classes(&self, default: f64) -> Vec<f64> {
        let mut classes: Vec<f64> = self
            .uavs
            .iter()
            .map(|u| u.sensing_range.unwrap_or(default))
            .collect();
        if classes.is_empty() {
            classes.push(default);
        }
        classes.sort_by(|a, b| b.total_cmp(a));
        classes.dedup();
        classes
    }

    /// True when some UAV carries a sensing range other than `default`.
    pub(crate) fn mixed_ranges(&self, default: f64) -> bool {
        self.uavs
            .iter()
            .any(|u| u.sensing_range.is_some_and(|r| r != default))
    }

    /// Moves everything by `shift` (rectangles become polygons: a
    /// rectangle outline always has its corner at the origin).
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// use cofre::plan::scenario::{ScenarioFile, Uav};
    /// let mut s = ScenarioFile::rectangle(10.0, 10.0, 5.0, vec![Uav::new("u1", 1.0, 2.0)]);
    /// s.translate(Point::new(-5.0, -5.0));
    /// assert_eq!((s.uavs[0].x, s.uavs[0].y), (-4.0, -3.0));
    /// assert_eq!(s.region.unwrap().polygon.unwrap()[2], [5.0, 5.0]);
    /// ```
    pub fn translate(&mut self, shift: Point) {
        let moved = |o: &mut Outline| {
            let corners: Vec<[f64; 2]> = match (&o.polygon, o.width, o.height) {
                (Some(c), _, _) => c.clone(),
                (None, Some(w), Some(h)) => vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]],
                _ => return,
            };
            o.width = None;
            o.height = None;
            o.polygon = Some(
                corners
                    .into_iter()
                    .map(|[x, y]| [x + shift.x, y + shift.y])
                    .collect(),
            );
        };
        self.region.iter_mut().for_each(moved);
        self.regions.iter_mut().flatten().for_each(moved);
        self.area.iter_mut().for_each(moved);
        for u in &mut self.uavs {
            u.x += shift.x;
            u.y += shift.y;
        }
    }

    /// This scenario with every region's layout replaced by `kind` (what
    /// `--layout` does, before validation).
    pub fn with_layout(mut self, kind: LayoutKind) -> ScenarioFile {
        self.layout = Some(kind);
        for o in self
            .region
            .iter_mut()
            .chain(self.regions.iter_mut().flatten())
        {
            o.layout = None;
        }
        self
    }

    /// The outlines of the regions, each with its field path and the id it
    /// goes by.
    pub(crate) fn outlines(&self) -> Vec<(String, &Outline, String)> {
        match (&self.region, &self.regions) {
            (Some(o), _) => vec![(
                "region".to_string(),
                o,
                o.id.clone().unwrap_or_else(|| "region".to_string()),
            )],
            (None, Some(list)) => list
                .iter()
                .enumerate()
                .map(|(i, o)| (format!("regions[{i}]"), o, o.id.clone().unwrap_or_default()))
                .collect(),
            (None, None) => Vec::new(),
        }
    }

    /// The outlines plans record: as the scenario gives them, each with its
    /// layout when that is not `diagonals` (in `region` or `regions`, as
    /// the scenario has them).
    pub fn resolved_outlines(&self) -> (Option<Outline>, Option<Vec<Outline>>) {
        let resolve = |o: &Outline| {
            let kind = self.layout_of(o);
            Outline {
                layout: (kind != LayoutKind::Diagonals).then_some(kind),
                ..o.clone()
            }
        };
        (
            self.region.as_ref().map(resolve),
            self.regions
                .as_ref()
                .map(|list| list.iter().map(resolve).collect()),
        )
    }

    /// The layout a region gets: its own, else the scenario's, else
    /// [`LayoutKind::default_for`] its shape (`diagonals`, or `steiner`
    /// on a concave polygon that cannot carry them).
    pub fn layout_of(&self, outline: &Outline) -> LayoutKind {
        outline
            .layout
            .or(self.layout)
            .unwrap_or_else(|| match outline.region("") {
                Ok(region) => LayoutKind::default_for(&region),
                Err(_) => LayoutKind::default(),
            })
    }

    /// The regions (their ids, as reports name them) that name no layout,
    /// in a scenario that names none, and cannot carry the default
    /// `diagonals`: they get `steiner` ([`ScenarioFile::layout_of`]), and
    /// the command line says so.
    pub fn defaulted_layouts(&self) -> Vec<String> {
        if self.layout.is_some() {
            return Vec::new();
        }
        self.outlines()
            .into_iter()
            .filter(|(_, o, _)| o.layout.is_none() && self.layout_of(o) != LayoutKind::Diagonals)
            .map(|(_, _, id)| id)
            .collect()
    }

    /// The regions with their layouts and where UAVs may start, or the
    /// first problem with them (the regions alone: overlaps, bounds and the
    /// fleet are [`crate::validation::Validation`]'s).
    ///
    /// # Errors
    /// The first [`Invalidity`] of the regions, the area or the layouts.
    pub fn build_terrain(&self) -> Result<Terrain, Invalidity> {
        let mut sites = Vec::new();
        for (field, outline, id) in self.outlines() {
            let region = outline.region(&id).map_err(|problem| Invalidity::Region {
                field: field.clone(),
                problem,
            })?;
            let named = outline.layout.or(self.layout);
            let layout = match Layout::build(&region, named.unwrap_or_default()) {
                // No layout named, and the default cannot be built: the
                // shape's default ([`LayoutKind::default_for`]).
                Err(_) if named.is_none() => Layout::build(&region, LayoutKind::Steiner),
                built => built,
            }
            .map_err(|problem| Invalidity::Layout {
                field: if outline.layout.is_some() {
                    format!("{field}.layout")
                } else {
                    "layout".into()
                },
                problem,
            })?;
            sites.push(Site { region, layout });
        }
        let area = match &self.area {
            Some(o) => Some(
                o.region("area")
                    .map_err(|problem| Invalidity::Region {
                        field: "area".into(),
                        problem,
                    })?
                    .polygon()
                    .clone(),
            ),
            None => None,
        };
        Ok(Terrain::new(sites, area))
    }
}
