//! The rules a scenario file must keep ([`Validation`] for
//! [`ScenarioFile`]): bounds, regions that do not overlap, layouts that
//! can be built, a fleet that starts apart and can fill the barrier.

use super::file::{Outline, ScenarioFile};
use super::invalid::{Invalidity, id_problem};
use super::{
    MAX_ALTITUDE, MAX_EXTENT, MAX_POSITIONS, MAX_REGIONS, MAX_SPEED, MAX_UAVS, MIN_RANGE,
    MIN_SPEED, SensorError,
};
use crate::barrier::Terrain;
use crate::barrier::potential_positions::{position_count, potential_positions};
use crate::geometry::point_grid::close_pairs;
use crate::validation::Validation;
use std::collections::HashMap;
use std::ops::ControlFlow;

/// Above this many region corners in all, a too small fleet is not told
/// which other layout would fit it (building each is slow there).
pub const FIT_MAX_CORNERS: usize = 256;

/// Above this many positions, the suggested range is the bound's (enough,
/// perhaps not the least): the real count is not bisected.
pub const FIT_MAX_REFINED: usize = 200_000;

impl ScenarioFile {
    /// Validates the regions, area and layouts; returns the terrain when they
    /// are sound.
    fn visit_terrain(
        &self,
        visit: &mut dyn FnMut(Invalidity) -> ControlFlow<()>,
    ) -> Option<Terrain> {
        macro_rules! report {
            ($e:expr) => {
                if visit($e).is_break() {
                    return None;
                }
            };
        }
        match (&self.region, &self.regions) {
            (None, None) => {
                report!(Invalidity::RegionCount("neither"));
                return None;
            }
            (Some(_), Some(_)) => {
                report!(Invalidity::RegionCount("both"));
                return None;
            }
            (None, Some(list)) if list.is_empty() => {
                report!(Invalidity::RegionCount("an empty `regions`"));
                return None;
            }
            (None, Some(list)) if list.len() > MAX_REGIONS => {
                report!(Invalidity::TooManyRegions {
                    count: list.len(),
                    limit: MAX_REGIONS
                });
                return None;
            }
            _ => {}
        }
        let mut ok = true;
        let mut bounded =
            |field: &str, o: &Outline, visit: &mut dyn FnMut(Invalidity) -> ControlFlow<()>| {
                let mut values: Vec<(String, f64, f64)> = Vec::new();
                if let Some(w) = o.width {
                    values.push((format!("{field}.width"), w, 0.0));
                }
                if let Some(h) = o.height {
                    values.push((format!("{field}.height"), h, 0.0));
                }
                for (k, c) in o.polygon.iter().flatten().enumerate() {
                    values.push((format!("{field}.polygon[{k}][0]"), c[0], -MAX_EXTENT));
                    values.push((format!("{field}.polygon[{k}][1]"), c[1], -MAX_EXTENT));
                }
                for (name, value, min) in values {
                    if min == 0.0 && !(value.is_finite() && value > 0.0) {
                        ok = false;
                        if visit(Invalidity::NotPositive { field: name, value }).is_break() {
                            return false;
                        }
                    } else if !(value >= min && value <= MAX_EXTENT) {
                        ok = false;
                        if visit(Invalidity::OutOfBounds {
                            field: name,
                            value,
                            min,
                            max: MAX_EXTENT,
                        })
                        .is_break()
                        {
                            return false;
                        }
                    }
                }
                true
            };
        let outlines = self.outlines();
        for (field, o, _) in &outlines {
            if !bounded(field, o, visit) {
                return None;
            }
        }
        if let Some(a) = &self.area
            && !bounded("area", a, visit)
        {
            return None;
        }
        if !ok {
            return None;
        }
        // Region ids.
        if self.regions.is_some() {
            let mut seen: HashMap<&str, usize> = HashMap::new();
            for (i, (field, o, _)) in outlines.iter().enumerate() {
                let problem = match o.id.as_deref() {
                    None => Some("missing: each of several regions needs an id".to_string()),
                    Some(id) => id_problem(id).map(|p| format!("{p}: {id:?}")).or_else(|| {
                        seen.get(id)
                            .map(|j| format!("\"{id}\" also names regions[{j}]"))
                    }),
                };
                if let Some(problem) = problem {
                    report!(Invalidity::RegionId {
                        field: field.clone(),
                        problem
                    });
                    return None;
                }
                seen.insert(o.id.as_deref().unwrap_or_default(), i);
            }
        } else if let Some(id) = self.region.as_ref().and_then(|o| o.id.as_deref())
            && let Some(p) = id_problem(id)
        {
            report!(Invalidity::RegionId {
                field: "region".into(),
                problem: format!("{p}: {id:?}")
            });
            return None;
        }
        // The area's id is printed too (in GeoJSON messages); it may be
        // empty, as it always could.
        if let Some(id) = self.area.as_ref().and_then(|o| o.id.as_deref())
            && !id.is_empty()
            && let Some(p) = id_problem(id)
        {
            report!(Invalidity::RegionId {
                field: "area".into(),
                problem: format!("{p}: {id:?}")
            });
            return None;
        }
        let terrain = match self.build_terrain() {
            Ok(f) => f,
            Err(e) => {
                report!(e);
                return None;
            }
        };
        // Regions must not overlap: decided exactly
        // ([`crate::geometry::polygon::interiors_meet`]). In a GeoJSON
        // scenario a side is straight in longitude and latitude and a chord
        // in the plane, so fields a GIS snapped together share a boundary
        // that their chords cross by a thin band: regions whose corners as
        // drawn only touch (decided exactly on the longitudes and
        // latitudes of the file) are touching.
        let drawn = self.drawn_polygons(terrain.sites.len());
        for i in 0..terrain.sites.len() {
            for j in i + 1..terrain.sites.len() {
                let (a, b) = (&terrain.sites[i].region, &terrain.sites[j].region);
                if !crate::geometry::polygon::interiors_meet(a.polygon(), b.polygon()) {
                    continue;
                }
                if let Some(drawn) = &drawn
                    && !crate::geometry::polygon::interiors_meet(&drawn[i], &drawn[j])
                {
                    continue;
                }
                report!(Invalidity::Overlap {
                    first: a.id.clone(),
                    second: b.id.clone(),
                    area: crate::geometry::polygon::common_area(a.polygon(), b.polygon()),
                    drawn: drawn.is_some(),
                });
            }
        }
        Some(terrain)
    }

    /// The regions as drawn in longitude and latitude (a GeoJSON
    /// scenario's), as polygons in the plane of `[longitude, latitude]`,
    /// longitudes taken the short way from the frame's origin (across the
    /// antimeridian); `None` without them or when one is not a polygon.
    fn drawn_polygons(&self, count: usize) -> Option<Vec<crate::geometry::polygon::Polygon>> {
        let (rings, frame) = (self.drawn.as_ref()?, self.frame.as_ref()?);
        if rings.len() != count {
            return None;
        }
        rings
            .iter()
            .map(|ring| {
                let corners = ring
                    .iter()
                    .map(|&[lon, lat]| {
                        let mut lon = lon;
                        if lon - frame.longitude > 180.0 {
                            lon -= 360.0;
                        } else if lon - frame.longitude < -180.0 {
                            lon += 360.0;
                        }
                        crate::geometry::Point::new(lon, lat)
                    })
                    .collect();
                crate::geometry::polygon::Polygon::new(corners).ok()
            })
            .collect()
    }

    /// What would let `have` UAVs fill the barrier (every region with
    /// another layout; a longer range, or a sensor cone's larger
    /// footprint), for the message that says they are too few. Only on
    /// that error's path.
    ///
    /// The range: Algorithm 1's count before merges bounds the positions
    /// above and never grows with the range, so bisecting on it gives a
    /// range that is enough; a second bisection on the real count (after
    /// merges) brings it down to where the barrier fills, and the result
    /// is rounded up to three significant digits and checked. The real
    /// count need not fall monotonically (merges), so it is the least the
    /// bisection finds, not a proven least; it is always enough. Other
    /// layouts are tried only up to [`FIT_MAX_CORNERS`] corners in all
    /// (a Steiner tree on a large polygon is slow), and the second
    /// bisection only up to [`FIT_MAX_REFINED`] positions.
    fn fits(&self, have: usize, range: f64) -> Vec<super::Fit> {
        use crate::barrier::layout::LayoutKind;
        use strum::VariantArray;
        let mut fits = Vec::new();
        let mut bare = self.clone();
        bare.uavs.clear();
        let current = bare.build_terrain().ok();
        let corners: usize = current.as_ref().map_or(usize::MAX, |c| {
            c.sites.iter().map(|s| s.region.corners().len()).sum()
        });
        for &kind in LayoutKind::VARIANTS {
            if corners > FIT_MAX_CORNERS {
                break;
            }
            let Ok(terrain) = bare.clone().with_layout(kind).build_terrain() else {
                continue;
            };
            let same = current.as_ref().is_some_and(|c| {
                c.sites
                    .iter()
                    .zip(&terrain.sites)
                    .all(|(a, b)| a.layout.kind == b.layout.kind)
            });
            if same || position_count(&terrain, range) > MAX_POSITIONS {
                continue;
            }
            let positions = potential_positions(&terrain, range, self.safety_distance).len();
            if positions <= have {
                fits.push(super::Fit::Layout { kind, positions });
            }
        }
        let Some(terrain) = &current else {
            return fits;
        };
        if position_count(terrain, MAX_EXTENT) > have {
            return fits;
        }
        let real = |r: f64| potential_positions(terrain, r, self.safety_distance).len();
        let bisect = |mut lo: f64, mut hi: f64, fits: &dyn Fn(f64) -> bool| {
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi || (hi - lo) <= 1e-4 * hi {
                    break;
                }
                if fits(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            hi
        };
        let mut hi = bisect(range, MAX_EXTENT, &|r| position_count(terrain, r) <= have);
        if position_count(terrain, range) <= FIT_MAX_REFINED {
            hi = bisect(range, hi, &|r| real(r) <= have);
        }
        // Integer over a power of ten: correctly rounded, so 41.3 and not
        // 41.300000000000004.
        let digits = hi.log10().floor() as i32 - 2;
        let rounded = if digits < 0 {
            let scale = 10f64.powi(-digits);
            (hi * scale).ceil() / scale
        } else {
            let unit = 10f64.powi(digits);
            (hi / unit).ceil() * unit
        }
        .min(MAX_EXTENT);
        let r = if real(rounded) <= have { rounded } else { hi };
        fits.push(match &self.sensor {
            None => super::Fit::Range(r),
            Some(cone) => super::Fit::Footprint {
                radius: r,
                largest: cone.footprint(cone.best_altitude()),
            },
        });
        fits
    }

    /// Where starts must be, for messages.
    fn start_place(&self, terrain: &Terrain) -> String {
        if self.area.is_some() {
            return "the area".into();
        }
        match terrain.sites.as_slice() {
            [one] => match one.region.extent() {
                Some((w, h)) => format!("the region [0, {w}] × [0, {h}]"),
                None => "the region's polygon".into(),
            },
            _ => "every region".into(),
        }
    }
}

fn positive(field: &str, value: f64) -> Option<Invalidity> {
    (!(value.is_finite() && value > 0.0)).then(|| Invalidity::NotPositive {
        field: field.to_string(),
        value,
    })
}

impl Validation for ScenarioFile {
    type Invalidity = Invalidity;

    fn visit_invalidities(&self, visit: &mut dyn FnMut(Invalidity) -> ControlFlow<()>) {
        self.visit_all(true, visit);
    }
}

impl ScenarioFile {
    /// The file's first problem, or, when it has none, the terrain the
    /// validation built (so that a validated scenario builds its layouts,
    /// Steiner trees included, once).
    pub(super) fn validated_terrain(&self) -> Result<Terrain, Invalidity> {
        self.validated_terrain_but(|_| false, true)
    }

    /// [`ScenarioFile::validated_terrain`], letting pass the problems
    /// `allowed` accepts; `advise`: whether a too small fleet is told what
    /// would fit it (which builds every other layout: wasted where that
    /// problem is let pass).
    pub(super) fn validated_terrain_but(
        &self,
        allowed: impl Fn(&Invalidity) -> bool,
        advise: bool,
    ) -> Result<Terrain, Invalidity> {
        let mut first = None;
        let terrain = self.visit_all(advise, &mut |e| {
            if allowed(&e) {
                return ControlFlow::Continue(());
            }
            first = Some(e);
            ControlFlow::Break(())
        });
        match (first, terrain) {
            (Some(e), _) => Err(e),
            (None, Some(t)) => Ok(t),
            (None, None) => self.build_terrain(),
        }
    }

    /// Every problem, in order, to `visit`; the terrain when the regions,
    /// area and layouts are sound.
    fn visit_all(
        &self,
        advise: bool,
        visit: &mut dyn FnMut(Invalidity) -> ControlFlow<()>,
    ) -> Option<Terrain> {
        macro_rules! report {
            ($e:expr) => {
                if visit($e).is_break() {
                    return None;
                }
            };
        }
        let mut stopped = false;
        let terrain = self.visit_terrain(&mut |e| {
            let flow = visit(e);
            stopped |= flow.is_break();
            flow
        });
        if stopped {
            return None;
        }
        let mut range_ok = true;
        // Unresolved (a file built in code with neither a range nor a
        // sensor): refused, and nothing that needs a range is checked.
        let range = match self.sensing_range {
            Some(r) => r,
            None => {
                range_ok = false;
                report!(Invalidity::Sensor(SensorError::MissingRange));
                0.0
            }
        };
        let given: &[(&str, f64, f64, f64)] = if self.sensing_range.is_some() {
            &[
                ("sensing_range", range, MIN_RANGE, MAX_EXTENT),
                ("speed", self.speed, MIN_SPEED, MAX_SPEED),
            ]
        } else {
            &[("speed", self.speed, MIN_SPEED, MAX_SPEED)]
        };
        for &(name, value, min, max) in given {
            let problem = positive(name, value).or_else(|| {
                (value < min || value > max).then(|| Invalidity::OutOfBounds {
                    field: name.to_string(),
                    value,
                    min,
                    max,
                })
            });
            if let Some(e) = problem {
                range_ok &= name == "speed";
                report!(e);
            }
        }
        let safety = self.safety_distance;
        let safety_ok = (0.0..=MAX_EXTENT).contains(&safety);
        if !(safety.is_finite() && safety >= 0.0) {
            report!(Invalidity::BadSafetyDistance(safety));
        } else if !safety_ok {
            report!(Invalidity::OutOfBounds {
                field: "safety_distance".into(),
                value: safety,
                min: 0.0,
                max: MAX_EXTENT
            });
        }
        if let Some(frame) = &self.frame
            && let Err(problem) = frame.check()
        {
            report!(Invalidity::Frame(problem));
        }
        let altitude = self.altitude.unwrap_or(0.0);
        if !(-MAX_ALTITUDE..=MAX_ALTITUDE).contains(&altitude) {
            report!(Invalidity::OutOfBounds {
                field: "altitude".into(),
                value: altitude,
                min: -MAX_ALTITUDE,
                max: MAX_ALTITUDE
            });
        }
        if let Some(v) = self.vertical_speed
            && let Some(e) = positive("vertical_speed", v).or_else(|| {
                (!(MIN_SPEED..=MAX_SPEED).contains(&v)).then(|| Invalidity::OutOfBounds {
                    field: "vertical_speed".into(),
                    value: v,
                    min: MIN_SPEED,
                    max: MAX_SPEED,
                })
            })
        {
            report!(e);
        }
        if let Some(h) = self.layer_spacing
            && !(h.is_finite() && h >= self.safety_distance.max(MIN_RANGE) && h <= MAX_ALTITUDE)
        {
            report!(Invalidity::OutOfBounds {
                field: "layer_spacing".into(),
                value: h,
                min: self.safety_distance.max(MIN_RANGE),
                max: MAX_ALTITUDE
            });
        }
        if terrain.is_some() && range_ok && safety_ok && range < safety {
            report!(Invalidity::RangeBelowSafety { range, safety });
        }
        let mut positions_needed = None;
        if let Some(terrain) = &terrain
            && range_ok
        {
            let count = position_count(terrain, range);
            if count > MAX_POSITIONS {
                report!(Invalidity::TooManyPositions {
                    range,
                    count,
                    limit: MAX_POSITIONS
                });
            } else if safety_ok && self.uavs.len() < count && !self.mixed_ranges(range) {
                // Merging only removes positions: with at least `count`
                // UAVs there are enough, and nothing need be built here.
                positions_needed =
                    Some(potential_positions(terrain, range, self.safety_distance).len());
            }
        }
        if self.uavs.is_empty() {
            report!(Invalidity::NoUavs);
        }
        if self.uavs.len() > MAX_UAVS {
            report!(Invalidity::TooManyUavs {
                count: self.uavs.len(),
                limit: MAX_UAVS
            });
            return None;
        }
        let mut ids: HashMap<&str, usize> = HashMap::new();
        let mut coordinates_ok = true;
        let place = terrain.as_ref().map(|f| self.start_place(f));
        for (index, uav) in self.uavs.iter().enumerate() {
            if let Some(problem) = id_problem(&uav.id) {
                report!(Invalidity::BadId {
                    index,
                    id: uav.id.chars().take(64).collect(),
                    problem
                });
            }
            if let Some(&first) = ids.get(uav.id.as_str()) {
                report!(Invalidity::DuplicateId {
                    id: uav.id.clone(),
                    first,
                    second: index
                });
            } else {
                ids.insert(&uav.id, index);
            }
            if let Some(a) = uav.altitude
                && !(-MAX_ALTITUDE..=MAX_ALTITUDE).contains(&a)
            {
                report!(Invalidity::OutOfBounds {
                    field: format!("uavs[{index}].altitude"),
                    value: a,
                    min: -MAX_ALTITUDE,
                    max: MAX_ALTITUDE
                });
            }
            if let Some(v) = uav.speed {
                let name = format!("uavs[{index}].speed");
                if let Some(e) = positive(&name, v).or_else(|| {
                    (!(MIN_SPEED..=MAX_SPEED).contains(&v)).then(|| Invalidity::OutOfBounds {
                        field: name.clone(),
                        value: v,
                        min: MIN_SPEED,
                        max: MAX_SPEED,
                    })
                }) {
                    report!(e);
                }
            }
            if uav.sensing_range.is_some() && self.sensor.is_some() {
                report!(Invalidity::RangeBesideSensor { index });
            } else if let Some(r) = uav.sensing_range {
                let name = format!("uavs[{index}].sensing_range");
                let least = MIN_RANGE.max(if safety_ok { safety } else { 0.0 });
                if let Some(e) = positive(&name, r).or_else(|| {
                    (!(least..=MAX_EXTENT).contains(&r)).then(|| Invalidity::OutOfBounds {
                        field: name.clone(),
                        value: r,
                        min: least,
                        max: MAX_EXTENT,
                    })
                }) {
                    report!(e);
                } else if let Some(terrain) = &terrain {
                    let count = position_count(terrain, r);
                    if count > MAX_POSITIONS {
                        report!(Invalidity::UavTooManyPositions {
                            index,
                            range: r,
                            count,
                            limit: MAX_POSITIONS
                        });
                    }
                }
            }
            let mut bounded = true;
            for (axis, value) in [("x", uav.x), ("y", uav.y)] {
                if !value.is_finite() {
                    coordinates_ok = false;
                    bounded = false;
                    report!(Invalidity::NonFiniteCoordinate {
                        index,
                        id: uav.id.clone(),
                        axis,
                        value
                    });
                } else if value.abs() > MAX_EXTENT {
                    bounded = false;
                    report!(Invalidity::OutOfBounds {
                        field: format!("uavs[{index}].{axis}"),
                        value,
                        min: -MAX_EXTENT,
                        max: MAX_EXTENT
                    });
                }
            }
            if let (Some(terrain), Some(place)) = (&terrain, &place)
                && bounded
                && !terrain.may_start_at(uav.start())
            {
                report!(Invalidity::OutsideRegion {
                    index,
                    id: uav.id.clone(),
                    x: uav.x,
                    y: uav.y,
                    place: place.clone()
                });
            }
        }
        if coordinates_ok && safety_ok {
            let mut stop = false;
            close_pairs(
                &self.uavs.iter().map(super::Uav::start).collect::<Vec<_>>(),
                safety,
                &mut |i, j, distance| {
                    let (a, b) = (&self.uavs[i], &self.uavs[j]);
                    let dz = (a.altitude.unwrap_or(0.0) - b.altitude.unwrap_or(0.0)).abs();
                    let e = Invalidity::TooClose {
                        first: a.id.clone(),
                        second: b.id.clone(),
                        distance,
                        vertical: (dz > 0.0).then_some(dz),
                        safety,
                    };
                    stop = visit(e).is_break();
                    if stop {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                },
            );
            if stop {
                return None;
            }
        }
        if let Some(need) = positions_needed
            && !self.uavs.is_empty()
            && self.uavs.len() < need
            && !self.mixed_ranges(range)
        {
            report!(Invalidity::TooFewUavs {
                have: self.uavs.len(),
                need,
                fits: if advise {
                    self.fits(self.uavs.len(), range)
                } else {
                    Vec::new()
                },
            });
        }
        // A mixed fleet: its range classes' positions together within the
        // limit, and one class whose UAVs (those with at least that range)
        // can fill the positions spaced that far apart.
        if let Some(terrain) = &terrain
            && range_ok
            && safety_ok
            && self.mixed_ranges(range)
            && self.uavs.iter().all(|u| {
                u.sensing_range
                    .is_none_or(|r| r >= safety && (MIN_RANGE..=MAX_EXTENT).contains(&r))
            })
        {
            let classes = self.range_classes(range);
            let count = classes
                .iter()
                .fold(0usize, |n, &r| n.saturating_add(position_count(terrain, r)));
            if count > MAX_POSITIONS {
                report!(Invalidity::ClassPositions {
                    classes: classes.len(),
                    count,
                    limit: MAX_POSITIONS
                });
            } else {
                let counts = self.class_counts(terrain, range);
                if counts.iter().all(|&(_, have, need)| have < need) {
                    let (range, have, need) = *counts
                        .iter()
                        .max_by(|a, b| {
                            (a.1 as f64 / a.2 as f64).total_cmp(&(b.1 as f64 / b.2 as f64))
                        })
                        .expect("a class");
                    report!(Invalidity::NoRangeClass { range, have, need });
                }
            }
        }
        terrain
    }
}

impl ScenarioFile {
    /// Per range class (longest first): the range, how many UAVs have at
    /// least that range, and how many positions spaced that far apart
    /// there are.
    fn class_counts(&self, terrain: &Terrain, range: f64) -> Vec<(f64, usize, usize)> {
        let ranges: Vec<f64> = self
            .uavs
            .iter()
            .map(|u| u.sensing_range.unwrap_or(range))
            .collect();
        crate::solvers::mixed_ranges::range_classes(terrain, &ranges, self.safety_distance)
            .into_iter()
            .map(|c| (c.range, c.uavs, c.positions.len()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::scenario::{DEFAULT_SAFETY_DISTANCE, DEFAULT_SPEED, Uav};

    fn scenario(uavs: &[(f64, f64)]) -> ScenarioFile {
        ScenarioFile::rectangle(
            100.0,
            100.0,
            80.0,
            uavs.iter()
                .enumerate()
                .map(|(i, &(x, y))| Uav::new(format!("u{}", i + 1), x, y))
                .collect(),
        )
    }

    /// A fleet too small for its barrier is told what would fit it, and
    /// each suggestion is checked by validating the scenario it names: the
    /// layouts' counts by building them, the range as the least one (to
    /// three significant digits) with which the same fleet passes.
    #[test]
    fn too_few_uavs_are_told_what_fits() {
        use crate::barrier::layout::LayoutKind;
        use crate::plan::scenario::Fit;
        // 1000 × 1000, r = 180: 16 positions on the diagonals; 12 UAVs
        // spread 60 m apart along the bottom.
        let uavs: Vec<(f64, f64)> = (0..12).map(|i| (20.0 + 60.0 * i as f64, 5.0)).collect();
        let mut s = scenario(&uavs);
        s.region = Some(super::super::file::Outline::rectangle(1000.0, 1000.0));
        s.sensing_range = Some(180.0);
        let Err(Invalidity::TooFewUavs { have, need, fits }) = s.check() else {
            panic!("expected too few UAVs: {:?}", s.check());
        };
        assert_eq!((have, need), (12, 16));
        let mut range = None;
        for fit in &fits {
            match *fit {
                Fit::Layout { kind, positions } => {
                    assert_ne!(kind, LayoutKind::Diagonals);
                    let t = s.clone().with_layout(kind);
                    assert!(positions <= 12, "{kind:?}: {positions}");
                    // The count is the layout's own, and the fleet passes with it.
                    let mut bare = t.clone();
                    bare.uavs.clear();
                    let terrain = bare.build_terrain().unwrap();
                    assert_eq!(potential_positions(&terrain, 180.0, 3.0).len(), positions);
                    assert_eq!(t.check(), Ok(()), "{kind:?}");
                }
                Fit::Range(r) => range = Some(r),
                Fit::Footprint { .. } => panic!("no sensor cone here"),
            }
        }
        let r = range.expect("a range that fits");
        let mut longer = s.clone();
        longer.sensing_range = Some(r);
        assert_eq!(longer.check(), Ok(()), "r = {r}");
        let unit = 10f64.powi(r.log10().floor() as i32 - 2);
        let mut shorter = s.clone();
        shorter.sensing_range = Some(r - unit);
        assert!(
            matches!(shorter.check(), Err(Invalidity::TooFewUavs { .. })),
            "r - {unit} = {} still fits",
            r - unit
        );
    }

    #[test]
    fn defaults_apply() {
        let s = ScenarioFile::from_json(
            r#"{"region":{"width":10,"height":10},"sensing_range":5,"uavs":[]}"#,
        )
        .unwrap();
        assert_eq!(s.safety_distance, DEFAULT_SAFETY_DISTANCE);
        assert_eq!(s.speed, DEFAULT_SPEED);
    }

    #[test]
    fn valid_scenario_passes() {
        // 100 × 100, r = 80: D = 141.4, points at 80 and T on each line: 4.
        let s = scenario(&[(10.0, 10.0), (20.0, 10.0), (30.0, 10.0), (40.0, 10.0)]);
        assert_eq!(s.check(), Ok(()));
    }

    #[test]
    fn first_or_all_problems() {
        let mut s = scenario(&[(10.0, 10.0), (11.0, 10.0), (200.0, 5.0)]);
        s.uavs[2].id = "u1".into();
        let all = s.invalidities();
        assert!(matches!(all[0], Invalidity::DuplicateId { .. }), "{all:?}");
        assert!(
            all.iter()
                .any(|e| matches!(e, Invalidity::OutsideRegion { index: 2, .. }))
        );
        assert!(all.iter().any(|e| matches!(e, Invalidity::TooClose { .. })));
        assert!(all.iter().any(|e| matches!(
            e,
            Invalidity::TooFewUavs {
                have: 3,
                need: 4,
                ..
            }
        )));
        assert_eq!(s.check(), Err(all[0].clone()));
    }

    /// Files hold the exact doubles: writing and reading back changes no
    /// bit (serde_json's `float_roundtrip`; without it the parser may land
    /// one ulp off, and a re-read instance is not the same instance).
    #[test]
    fn json_round_trips_every_coordinate_exactly() {
        let mut state = 3;
        let uavs: Vec<(f64, f64)> = (0..500)
            .map(|_| {
                let x = crate::test_rng::splitmix(&mut state) * 1000.0;
                let y = crate::test_rng::splitmix(&mut state) * 1000.0;
                ((x * 1000.0).round() / 1000.0, y)
            })
            .collect();
        let s = scenario(&uavs);
        let back = ScenarioFile::from_json(&s.to_json()).unwrap();
        for (a, b) in s.uavs.iter().zip(&back.uavs) {
            assert_eq!(
                (a.x.to_bits(), a.y.to_bits()),
                (b.x.to_bits(), b.y.to_bits())
            );
        }
        assert_eq!(back, s);
    }

    #[test]
    fn close_pairs_name_both_in_order() {
        let s = scenario(&[(10.0, 10.0), (50.0, 50.0), (12.0, 10.0), (90.0, 90.0)]);
        match s.check() {
            Err(Invalidity::TooClose {
                first,
                second,
                distance,
                ..
            }) => {
                assert_eq!(
                    (first.as_str(), second.as_str(), distance),
                    ("u1", "u3", 2.0)
                );
            }
            other => panic!("{other:?}"),
        }
    }

    fn parse(text: &str) -> Result<(), String> {
        let s = ScenarioFile::from_json(text).map_err(|e| e.to_string())?;
        s.check().map_err(|e| e.to_string())
    }

    #[test]
    fn polygon_and_region_rules_are_named() {
        let uav = r#""uavs": [{"id": "a", "x": 1, "y": 1}]"#;
        let cases = [
            (
                format!(
                    r#"{{"region": {{"polygon": [[0,0],[10,10],[10,0],[0,10]]}}, "sensing_range": 50, {uav}}}"#
                ),
                "field `region`: `polygon`: side 0",
            ),
            (
                format!(
                    r#"{{"region": {{"polygon": [[0,0],[10,0]]}}, "sensing_range": 50, {uav}}}"#
                ),
                "2 corners",
            ),
            (
                format!(
                    r#"{{"region": {{"width": 10, "height": 10, "polygon": [[0,0],[1,0],[0,1]]}}, "sensing_range": 50, {uav}}}"#
                ),
                "either `width` and `height` or `polygon`",
            ),
            (
                format!(r#"{{"sensing_range": 50, {uav}}}"#),
                "give `region`",
            ),
            (
                format!(
                    r#"{{"regions": [{{"id": "a", "width": 10, "height": 10}}, {{"id": "b", "polygon": [[5,5],[20,5],[20,20]]}}], "sensing_range": 50, {uav}}}"#
                ),
                "\"a\" and \"b\" overlap",
            ),
            (
                format!(
                    r#"{{"regions": [{{"id": "a", "width": 10, "height": 10}}, {{"id": "a", "polygon": [[20,0],[30,0],[30,10]]}}], "sensing_range": 50, {uav}}}"#
                ),
                "`regions[1].id`: \"a\" also names regions[0]",
            ),
            (
                format!(
                    r#"{{"regions": [{{"width": 10, "height": 10}}], "sensing_range": 50, {uav}}}"#
                ),
                "`regions[0].id`: missing",
            ),
            (
                format!(
                    r#"{{"region": {{"polygon": [[0,0],[1e9,0],[0,1]]}}, "sensing_range": 50, {uav}}}"#
                ),
                "`region.polygon[1][0]`",
            ),
            (
                format!(
                    r#"{{"region": {{"polygon": [[0,0],[10,0],[10,10],[5,2],[0,10]]}}, "layout": "diagonals", "sensing_range": 50, {uav}}}"#
                ),
                "spoke",
            ),
        ];
        for (text, needle) in cases {
            let e = parse(&text).unwrap_err();
            assert!(e.contains(needle), "{needle}: {e}");
        }
        // Touching regions (a shared side) do not overlap; a start outside
        // both is named.
        let ok = String::from(
            r#"{"regions": [{"id": "a", "width": 10, "height": 10}, {"id": "b", "polygon": [[10,0],[20,0],[20,10],[10,10]]}], "sensing_range": 50, "uavs": [{"id": "u", "x": 30, "y": 1}]}"#,
        );
        let e = parse(&ok).unwrap_err();
        assert!(e.contains("outside every region"), "{e}");
    }
}
