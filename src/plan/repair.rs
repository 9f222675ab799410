//! Repairing a standing formation after UAVs drop out (`cofre repair`).
//!
//! The formation stands where a plan left it: every UAV at its final
//! location. Some UAVs fail and leave. The repair is a new plan whose moves
//! start from the survivors' locations:
//! - **spares** — when the survivors still outnumber or match the positions,
//!   the least-total-distance assignment of survivors to *every* position
//!   ([`Solver::Optimal`]): UAVs already on positions stay (their cost is 0)
//!   and, by the triangle inequality, an idle UAV flies straight into each
//!   gap rather than a chain of formation UAVs shifting;
//! - **shift** — with no spare, positions must stay empty. If the barrier
//!   still certifies ([`crate::barrier::certificate`]) nothing moves; otherwise
//!   survivors shift to empty positions one at a time, each time the
//!   cheapest move (of a UAV not yet moved, keeping the safety distance from
//!   the others along its path) that certifies or shrinks the layout's
//!   uncovered length, until the barrier certifies. (With the paper's
//!   spacing `r`, the UAV next to a failed corner UAV moves onto the corner
//!   position.) This is greedy, not proven least; if no move helps, the
//!   repair says so.
//!
//! The base plan is verified first (against the scenario, or for a chained
//! repair against its own bases) and an invalid one is refused: a repair
//! never launders a plan that does not verify. The new plan is verified
//! like any other (timing repaired by delays when needed) against its base
//! chain, and records where it started ([`crate::plan::RepairOrigin`]);
//! `cofre verify --base` checks that record against the base plans, never
//! trusting it.

use crate::barrier::potential_positions::position_id;
use crate::geometry::Point;
use crate::plan::pipeline::{DeconflictOptions, deconflict};
use crate::plan::scenario::{Scenario, Uav};
use crate::plan::verify::{final_fleet, verify_as_planned};
use crate::plan::{Plan, RepairOrigin, Station};
use crate::solvers::{Assignment, Fate, Instance, SolveError, Solver};
use std::collections::{HashMap, HashSet};

/// Why a repair cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum RepairError {
    /// A failed UAV is not in the formation.
    #[error("UAV \"{0}\" is not in the formation")]
    UnknownUav(String),
    /// No UAV failed.
    #[error("name at least one failed UAV")]
    NothingFailed,
    /// The base plan does not verify.
    #[error("the plan to repair does not verify (failed checks: {0}); run `cofre verify` on it")]
    InvalidBase(String),
    /// The solver failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// No shift of the survivors restores the barrier.
    #[error(
        "no shift of the {survivors} surviving UAVs to empty positions restores the barrier; more UAVs are needed"
    )]
    Unrepairable {
        /// How many UAVs are left.
        survivors: usize,
    },
}

/// How the barrier was brought back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// Survivors (spares first, by cost) fill every position.
    Spares,
    /// Survivors shifted to empty positions.
    Shift,
    /// The barrier still certified; nobody moves.
    Unneeded,
}

/// A repair plan and how it was made.
#[derive(Clone, Debug)]
pub struct Repaired {
    /// The new plan, verified.
    pub plan: Plan,
    /// What the repair did.
    pub strategy: Strategy,
}

/// Where `plan` leaves the fleet, given the base plans it builds on
/// (oldest first; none for an ordinary plan): every UAV still in the fleet,
/// at its final place.
pub fn standing_fleet(scenario: &Scenario, plan: &Plan, bases: &[Plan]) -> Vec<Uav> {
    let mut fleet = scenario.uavs().to_vec();
    for p in bases.iter().chain(std::iter::once(plan)) {
        fleet = final_fleet(scenario, p, &fleet);
    }
    fleet
}

/// Repairs the formation `base` leaves after the UAVs `failed` drop out
/// (see the module docs for the strategy). `bases` are the plans `base`
/// itself builds on when it is a repair plan (oldest first), else empty.
/// The plan flies with the base plan's timing model.
///
/// Complexity: one optimal assignment with spares; without, per shift one
/// certificate decision, the moves drawn nearest first from a grid, a
/// merge of one edge's stretches per move tried, and a witness path
/// searched only when a move does not shrink the uncovered length (and
/// kept while later moves miss it); a full certificate only for a move
/// whose disk meets every witness.
///
/// # Errors
/// [`RepairError`] for unknown or no failed UAVs, a base plan that does not
/// verify, or when no shift restores the barrier.
///
/// # Examples
/// ```
/// use cofre::plan::{pipeline::Planner, repair::{repair, Strategy}};
/// use cofre::solvers::{Solver, Timing};
/// # use cofre::plan::generate::*;
/// let s = generate(&GenerateParams { width: 800.0, height: 800.0, sensing_range: 150.0,
///     uavs: Some(24), seed: 2, safety_distance: 3.0, speed: 10.0, ..Default::default() }).unwrap();
/// let base = Planner::new(&s).solver(Solver::Optimal).timing(Timing::SameSpeed).plan().unwrap().plan;
/// let lost = base.moves[0].uav.clone();
/// let fixed = repair(&s, &base, &[], &[lost]).unwrap();
/// assert_eq!(fixed.strategy, Strategy::Spares);
/// assert!(fixed.plan.summary.complete && fixed.plan.summary.certified);
/// ```
pub fn repair(
    scenario: &Scenario,
    base: &Plan,
    bases: &[Plan],
    failed: &[String],
) -> Result<Repaired, RepairError> {
    if failed.is_empty() {
        return Err(RepairError::NothingFailed);
    }
    let checked = verify_as_planned(scenario, base, bases);
    if !checked.passed {
        return Err(RepairError::InvalidBase(checked.failed_names()));
    }
    let fleet = standing_fleet(scenario, base, bases);
    for id in failed {
        if !fleet.iter().any(|u| &u.id == id) {
            return Err(RepairError::UnknownUav(id.clone()));
        }
    }
    let gone: HashSet<&str> = failed.iter().map(String::as_str).collect();
    let survivors = scenario.with_fleet(
        fleet
            .into_iter()
            .filter(|u| !gone.contains(u.id.as_str()))
            .collect(),
    );
    let timing = base.timing;
    // The base's barrier: a mixed fleet keeps its spacing, and only UAVs
    // seeing as far as a position needs may stand on it.
    let spacing = scenario.spacing_of(base);
    let positions = survivors.positions_at(&spacing);
    let able = |i: usize, p: usize| {
        survivors.range_of(&survivors.uavs()[i]) >= spacing.need(&positions[p])
    };
    let spares = if spacing.is_uniform() {
        let members: Vec<usize> = (0..survivors.uavs().len())
            .filter(|&i| survivors.range_of(&survivors.uavs()[i]) >= spacing.base)
            .collect();
        if members.len() >= positions.len() {
            let terrain = survivors.terrain();
            let starts: Vec<Point> = members
                .iter()
                .map(|&i| survivors.uavs()[i].start())
                .collect();
            let instance = Instance {
                terrain,
                starts: &starts,
                positions: &positions,
            };
            let sub = Solver::Optimal.solve(&instance)?;
            let mut fates = vec![Fate::Idle; survivors.uavs().len()];
            for (k, &i) in members.iter().enumerate() {
                fates[i] = sub.fates[k];
            }
            Some(Assignment { fates })
        } else {
            None
        }
    } else {
        // Mixed spacings (small instances): the least total under each
        // position's need, when one exists.
        crate::solvers::lap::assign_costs(positions.len(), survivors.uavs().len(), |p, i| {
            if able(i, p) {
                survivors.uavs()[i].start().distance(positions[p].point)
            } else {
                f64::INFINITY
            }
        })
        .ok()
        .map(|column_of_row| Assignment::from_hosts(&column_of_row, survivors.uavs().len()))
    };
    let (assignment, strategy) = match spares {
        Some(a) => (a, Strategy::Spares),
        None => shift(&survivors, base, &positions, &spacing)?,
    };
    let mut plan = Plan::spaced(
        &survivors,
        &positions,
        &spacing,
        scenario.mixed_ranges(),
        crate::plan::MadeBy::Repair,
        &assignment,
        timing,
    );
    plan.repair = Some(RepairOrigin {
        failed: failed.to_vec(),
        formation: survivors
            .uavs()
            .iter()
            .map(|u| Station {
                uav: u.id.clone(),
                at: [u.x, u.y],
            })
            .collect(),
    });
    let chain: Vec<Plan> = bases.iter().chain(std::iter::once(base)).cloned().collect();
    deconflict(
        &mut plan,
        scenario,
        survivors.uavs(),
        &chain,
        DeconflictOptions::default(),
    );
    Ok(Repaired { plan, strategy })
}

/// The no-spare repair: keep everyone, or the cheapest certifying shift.
fn shift(
    survivors: &Scenario,
    base: &Plan,
    positions: &[crate::barrier::potential_positions::PotentialPosition],
    spacing: &crate::barrier::potential_positions::Spacing,
) -> Result<(Assignment, Strategy), RepairError> {
    let index: HashMap<String, usize> = (0..positions.len()).map(|i| (position_id(i), i)).collect();
    let serving: HashMap<&str, usize> = base
        .moves
        .iter()
        .filter_map(|m| index.get(&m.position).map(|&p| (m.uav.as_str(), p)))
        .collect();
    let fates: Vec<Fate> = survivors
        .uavs()
        .iter()
        .map(|u| match serving.get(u.id.as_str()) {
            Some(&p) => Fate::Serves(p),
            None => Fate::Idle,
        })
        .collect();
    // Every UAV on a position sees at least what the position needs: disks
    // of that radius certifying means the real ones do (for one range, the
    // range itself).
    let radius = |p: usize| crate::barrier::disks::sensing_radius(spacing.need(&positions[p]));
    let formation = |fates: &[Fate]| -> (Vec<Point>, Vec<f64>) {
        fates
            .iter()
            .filter_map(|f| match f {
                Fate::Serves(p) => Some((positions[*p].point, radius(*p))),
                _ => None,
            })
            .unzip()
    };
    let terrain = survivors.terrain();
    let certified = |fates: &[Fate]| {
        let (disks, radii) = formation(fates);
        terrain.sites.iter().all(|s| {
            crate::barrier::certificate::is_certified(&s.region, &disks, &radii).unwrap_or(false)
        })
    };
    if certified(&fates) {
        return Ok((Assignment { fates }, Strategy::Unneeded));
    }
    // Greedy shifts: each time the cheapest move of a UAV not yet moved to
    // an empty position that shrinks the layout's uncovered length or
    // certifies, and keeps clear of the others, until the barrier
    // certifies. The moves are tried in order of (length, UAV, position),
    // as a sort of every pair would give, but drawn ring by ring from a
    // grid of the starts; the uncovered length of a trial is the base's
    // with one disk's stretches taken out and one put in; and a trial whose
    // new disk misses a path that gets through the standing formation
    // (its certificate's witness) cannot certify, since taking a disk away
    // never closes a path: the full certificate is computed only for the
    // others.
    let safety = survivors.safety_distance();
    let uavs = survivors.uavs();
    let starts: Vec<Point> = uavs.iter().map(Uav::start).collect();
    let cell = spacing.base.max(safety).max(1e-3);
    let grid = crate::geometry::point_grid::PointGrid::from_points(&starts, cell);
    let span = {
        let (mut lo, mut hi) = (
            Point::new(f64::INFINITY, f64::INFINITY),
            Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for p in starts.iter().chain(positions.iter().map(|p| &p.point)) {
            (lo.x, lo.y, hi.x, hi.y) = (lo.x.min(p.x), lo.y.min(p.y), hi.x.max(p.x), hi.y.max(p.y));
        }
        lo.distance(hi)
    };
    let edges: Vec<&crate::barrier::edge::Edge> =
        terrain.sites.iter().flat_map(|s| &s.layout.edges).collect();
    let mut fates = fates;
    let mut moved = vec![false; uavs.len()];
    // Paths through the standing formation, found when first needed (the
    // search costs far more than the decision) and kept while the disks
    // added since miss them.
    let mut witnesses: Option<Vec<crate::barrier::certificate::Witness>> = None;
    let misses = |w: &crate::barrier::certificate::Witness, at: Point, r: f64| {
        w.path.windows(2).all(|s| {
            let seg = crate::geometry::Segment::new(
                Point::new(s[0][0], s[0][1]),
                Point::new(s[1][0], s[1][1]),
            );
            seg.distance_to(at) > r * (1.0 + 1e-9) + 1e-9
        })
    };
    while !certified(&fates) {
        let found = std::cell::OnceCell::new();
        let paths = || -> &Vec<crate::barrier::certificate::Witness> {
            found.get_or_init(|| match &witnesses {
                Some(kept) if !kept.is_empty() => kept.clone(),
                _ => {
                    let (disks, radii) = formation(&fates);
                    terrain
                        .sites
                        .iter()
                        .filter_map(|s| {
                            crate::barrier::certificate::certify(&s.region, &disks, &radii).ok()
                        })
                        .filter(|c| !c.certified)
                        .filter_map(|c| c.witness)
                        .collect()
                }
            })
        };
        let cover = Cover::new(&edges, &fates, positions, &radius);
        let now = cover.uncovered(None, None);
        let mut empty = vec![true; positions.len()];
        for f in &fates {
            if let Fate::Serves(p) = f {
                empty[*p] = false;
            }
        }
        let empty: Vec<usize> = (0..positions.len()).filter(|&p| empty[p]).collect();
        let try_move = |d: usize, e: usize| -> bool {
            let (from, to) = (starts[d], positions[e].point);
            let keeps_clear = grid.near_segment(from, to, safety).all(|k| {
                k == d || crate::geometry::Segment::new(from, to).distance_to(starts[k]) >= safety
            });
            if !keeps_clear {
                return false;
            }
            let old = match fates[d] {
                Fate::Serves(p) => Some(p),
                _ => None,
            };
            if cover.uncovered(old.map(|p| (d, p)), Some((d, e))) < now {
                return true;
            }
            let r = radius(e);
            if paths().iter().any(|w| misses(w, to, r)) {
                return false;
            }
            let mut trial = fates.clone();
            trial[d] = Fate::Serves(e);
            certified(&trial)
        };
        let (mut below, mut reach) = (-1.0f64, 2.0 * cell);
        let step = loop {
            let mut ring: Vec<(f64, usize, usize)> = Vec::new();
            for &e in &empty {
                let at = positions[e].point;
                for d in grid.near(at, reach) {
                    let length = starts[d].distance(at);
                    if length > below
                        && length <= reach
                        && !moved[d]
                        && survivors.range_of(&uavs[d]) >= spacing.need(&positions[e])
                    {
                        ring.push((length, d, e));
                    }
                }
            }
            ring.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
            if let Some(&(_, d, e)) = ring.iter().find(|&&(_, d, e)| try_move(d, e)) {
                break Some((d, e));
            }
            if reach > span {
                break None;
            }
            (below, reach) = (reach, reach * 2.0);
        };
        let searched = found.into_inner();
        match step {
            Some((d, e)) => {
                moved[d] = true;
                fates[d] = Fate::Serves(e);
                let (at, r) = (positions[e].point, radius(e));
                witnesses = searched
                    .or_else(|| witnesses.take())
                    .map(|paths| paths.into_iter().filter(|w| misses(w, at, r)).collect());
            }
            None => {
                return Err(RepairError::Unrepairable {
                    survivors: uavs.len(),
                });
            }
        }
    }
    Ok((Assignment { fates }, Strategy::Shift))
}

/// The layout's uncovered length under a formation, with one UAV's disk
/// moved at a time: each edge's covered stretches kept sorted, and the
/// gaps of a trial summed over the edges in the order (and so with the
/// rounding) of summing [`crate::barrier::coverage::edge_gaps`] over them.
struct Cover<'a> {
    edges: &'a [&'a crate::barrier::edge::Edge],
    /// Per edge: the stretches `(from, to, uav)`, by `from`.
    stretches: Vec<Vec<(f64, f64, usize)>>,
    /// Per edge: its gaps' lengths.
    gaps: Vec<Vec<f64>>,
    /// Every `(uav, position)` served.
    served: Vec<(usize, usize)>,
    positions: &'a [crate::barrier::potential_positions::PotentialPosition],
    radius: &'a dyn Fn(usize) -> f64,
}

impl<'a> Cover<'a> {
    fn new(
        edges: &'a [&'a crate::barrier::edge::Edge],
        fates: &[Fate],
        positions: &'a [crate::barrier::potential_positions::PotentialPosition],
        radius: &'a dyn Fn(usize) -> f64,
    ) -> Cover<'a> {
        let served: Vec<(usize, usize)> = fates
            .iter()
            .enumerate()
            .filter_map(|(d, f)| match f {
                Fate::Serves(p) => Some((d, *p)),
                _ => None,
            })
            .collect();
        let mut cover = Cover {
            edges,
            stretches: Vec::with_capacity(edges.len()),
            gaps: Vec::with_capacity(edges.len()),
            served,
            positions,
            radius,
        };
        for e in edges {
            let mut list: Vec<(f64, f64, usize)> = if e.length() == 0.0 {
                Vec::new()
            } else {
                fates
                    .iter()
                    .enumerate()
                    .filter_map(|(d, f)| match f {
                        Fate::Serves(p) => cover.stretch(e, *p).map(|(a, b)| (a, b, d)),
                        _ => None,
                    })
                    .collect()
            };
            list.sort_by(|a, b| a.0.total_cmp(&b.0));
            cover.stretches.push(list);
        }
        for (k, e) in edges.iter().enumerate() {
            let gaps = cover.edge_gaps(k, e, None, None);
            cover.gaps.push(gaps);
        }
        cover
    }

    /// What the disk of position `p` covers of `edge`.
    fn stretch(&self, edge: &crate::barrier::edge::Edge, p: usize) -> Option<(f64, f64)> {
        crate::barrier::coverage::covered_by(edge, self.positions[p].point, (self.radius)(p))
    }

    /// The gaps' lengths of edge `k` with `out` (a UAV and its position)
    /// taken out and `add` put in. A zero-length edge is decided as
    /// [`crate::barrier::coverage::edge_gaps`] decides it.
    fn edge_gaps(
        &self,
        k: usize,
        edge: &crate::barrier::edge::Edge,
        out: Option<(usize, usize)>,
        add: Option<(usize, usize)>,
    ) -> Vec<f64> {
        let d = edge.length();
        if d == 0.0 {
            let mut points: Vec<(Point, f64)> = self
                .served
                .iter()
                .filter(|s| Some(**s) != out)
                .map(|&(_, p)| (self.positions[p].point, (self.radius)(p)))
                .collect();
            if let Some((_, p)) = add {
                points.push((self.positions[p].point, (self.radius)(p)));
            }
            let (centres, radii): (Vec<Point>, Vec<f64>) = points.into_iter().unzip();
            return crate::barrier::coverage::edge_gaps(edge, &centres, &radii)
                .iter()
                .map(|(a, b)| b - a)
                .collect();
        }
        let new = add.and_then(|(_, p)| self.stretch(edge, p));
        let kept = self.stretches[k]
            .iter()
            .filter(|s| out.is_none_or(|(d, _)| s.2 != d))
            .map(|&(a, b, _)| (a, b));
        let merged: Vec<(f64, f64)> = match new {
            None => kept.collect(),
            Some(n) => {
                let mut all: Vec<(f64, f64)> = kept.collect();
                let at = all.partition_point(|s| s.0 < n.0);
                all.insert(at, n);
                all
            }
        };
        crate::barrier::coverage::gaps_between(d, merged)
            .iter()
            .map(|(a, b)| b - a)
            .collect()
    }

    /// The uncovered length with `out` taken out and `add` put in (both
    /// `(uav, position)`; none: the formation as built).
    fn uncovered(&self, out: Option<(usize, usize)>, add: Option<(usize, usize)>) -> f64 {
        let mut total = 0.0;
        for (k, e) in self.edges.iter().enumerate() {
            let touched = |c: Option<(usize, usize)>| {
                c.is_some_and(|(_, p)| e.length() == 0.0 || self.stretch(e, p).is_some())
            };
            if touched(out) || touched(add) {
                for g in self.edge_gaps(k, e, out, add) {
                    total += g;
                }
            } else {
                for g in &self.gaps[k] {
                    total += g;
                }
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::generate::{GenerateParams, generate};
    use crate::plan::verify::{verify, verify_repair};

    fn standing(uavs: Option<usize>) -> (Scenario, Plan) {
        let s = generate(&GenerateParams {
            width: 1000.0,
            height: 1000.0,
            sensing_range: 180.0,
            uavs,
            seed: 4,
            safety_distance: 3.0,
            speed: 10.0,
            ..Default::default()
        })
        .unwrap();
        let plan = crate::plan::pipeline::Planner::new(&s)
            .solver(Solver::Optimal)
            .timing(crate::solvers::Timing::SameSpeed)
            .plan()
            .unwrap()
            .plan;
        (s, plan)
    }

    /// The shift as first written (every pair sorted, every trial certified
    /// from scratch): the reference the fast one must equal.
    fn shift_reference(
        survivors: &Scenario,
        base: &Plan,
        positions: &[crate::barrier::potential_positions::PotentialPosition],
        spacing: &crate::barrier::potential_positions::Spacing,
    ) -> Result<(Assignment, Strategy), RepairError> {
        let index: HashMap<String, usize> =
            (0..positions.len()).map(|i| (position_id(i), i)).collect();
        let serving: HashMap<&str, usize> = base
            .moves
            .iter()
            .filter_map(|m| index.get(&m.position).map(|&p| (m.uav.as_str(), p)))
            .collect();
        let fates: Vec<Fate> = survivors
            .uavs()
            .iter()
            .map(|u| match serving.get(u.id.as_str()) {
                Some(&p) => Fate::Serves(p),
                None => Fate::Idle,
            })
            .collect();
        // Every UAV on a position sees at least what the position needs: disks
        // of that radius certifying means the real ones do (for one range, the
        // range itself).
        let radius = |p: usize| crate::barrier::disks::sensing_radius(spacing.need(&positions[p]));
        let formation = |fates: &[Fate]| -> (Vec<Point>, Vec<f64>) {
            fates
                .iter()
                .filter_map(|f| match f {
                    Fate::Serves(p) => Some((positions[*p].point, radius(*p))),
                    _ => None,
                })
                .unzip()
        };
        let terrain = survivors.terrain();
        let certified = |fates: &[Fate]| {
            let (disks, radii) = formation(fates);
            terrain.sites.iter().all(|s| {
                crate::barrier::certificate::is_certified(&s.region, &disks, &radii)
                    .unwrap_or(false)
            })
        };
        if certified(&fates) {
            return Ok((Assignment { fates }, Strategy::Unneeded));
        }
        // Greedy shifts: each time the cheapest move of a UAV not yet moved to
        // an empty position that shrinks the layout's uncovered length and
        // keeps clear of the others, until the barrier certifies.
        let uncovered = |fates: &[Fate]| -> f64 {
            let (disks, radii) = formation(fates);
            terrain
                .sites
                .iter()
                .flat_map(|s| &s.layout.edges)
                .flat_map(|e| crate::barrier::coverage::edge_gaps(e, &disks, &radii))
                .map(|(from, to)| to - from)
                .sum()
        };
        let safety = survivors.safety_distance();
        let mut fates = fates;
        let mut moved: HashSet<usize> = HashSet::new();
        while !certified(&fates) {
            let filled: HashSet<usize> = fates
                .iter()
                .filter_map(|f| match f {
                    Fate::Serves(p) => Some(*p),
                    _ => None,
                })
                .collect();
            let mut candidates: Vec<(f64, usize, usize)> = Vec::new();
            for e in (0..positions.len()).filter(|p| !filled.contains(p)) {
                for (d, u) in survivors.uavs().iter().enumerate() {
                    if !moved.contains(&d) && survivors.range_of(u) >= spacing.need(&positions[e]) {
                        candidates.push((u.start().distance(positions[e].point), d, e));
                    }
                }
            }
            candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
            let now = uncovered(&fates);
            let step = candidates.into_iter().find_map(|(_, d, e)| {
                let (from, to) = (survivors.uavs()[d].start(), positions[e].point);
                let keeps_clear = survivors.uavs().iter().enumerate().all(|(k, u)| {
                    k == d
                        || crate::geometry::Segment::new(from, to).distance_to(u.start()) >= safety
                });
                let mut trial = fates.clone();
                trial[d] = Fate::Serves(e);
                (keeps_clear && (certified(&trial) || uncovered(&trial) < now))
                    .then_some((d, trial))
            });
            match step {
                Some((d, trial)) => {
                    moved.insert(d);
                    fates = trial;
                }
                None => {
                    return Err(RepairError::Unrepairable {
                        survivors: survivors.uavs().len(),
                    });
                }
            }
        }
        Ok((Assignment { fates }, Strategy::Shift))
    }

    /// The fast shift makes the very moves of the reference, in order, on
    /// random formations that lose 1 to 12 UAVs with no spare (some
    /// unrepairable: then both fail), over both a square and a polygon.
    #[test]
    fn the_shift_equals_the_reference() {
        let (mut compared, mut shifted) = (0, 0);
        for seed in 0..24u64 {
            let shape = if seed % 2 == 0 {
                crate::plan::generate::Shape::Rectangle
            } else {
                crate::plan::generate::Shape::Convex
            };
            let s = generate(&GenerateParams {
                width: 900.0,
                height: 700.0,
                sensing_range: 60.0 + 10.0 * (seed % 5) as f64,
                uavs: None,
                seed,
                safety_distance: 3.0,
                speed: 10.0,
                shape,
                ..Default::default()
            })
            .unwrap();
            let base = crate::plan::pipeline::Planner::new(&s)
                .solver(Solver::Optimal)
                .timing(crate::solvers::Timing::SameSpeed)
                .plan()
                .unwrap()
                .plan;
            let mut state = seed;
            let mut draw =
                |n: usize| (crate::test_rng::splitmix(&mut state) * n as f64) as usize % n;
            let lose = 1 + draw(12);
            let mut failed: Vec<String> = Vec::new();
            while failed.len() < lose {
                let m = &base.moves[draw(base.moves.len())];
                if !failed.contains(&m.uav) {
                    failed.push(m.uav.clone());
                }
            }
            let fleet = standing_fleet(&s, &base, &[]);
            let survivors = s.with_fleet(
                fleet
                    .into_iter()
                    .filter(|u| !failed.contains(&u.id))
                    .collect(),
            );
            let spacing = s.spacing_of(&base);
            let positions = survivors.positions_at(&spacing);
            let fast = shift(&survivors, &base, &positions, &spacing);
            let slow = shift_reference(&survivors, &base, &positions, &spacing);
            match (fast, slow) {
                (Ok((a, sa)), Ok((b, sb))) => {
                    shifted += usize::from(sa == Strategy::Shift);
                    assert_eq!((a.fates, sa), (b.fates, sb), "seed {seed}");
                    compared += 1;
                }
                (Err(_), Err(_)) => {}
                (a, b) => panic!(
                    "seed {seed}: {:?} against {:?}",
                    a.map(|x| x.1),
                    b.map(|x| x.1)
                ),
            }
        }
        assert!(
            compared >= 12 && shifted >= 6,
            "{compared} repairs compared, {shifted} shifts"
        );
    }

    /// The UAV on position `id`.
    fn on(plan: &Plan, id: &str) -> String {
        plan.moves
            .iter()
            .find(|m| m.position == id)
            .unwrap()
            .uav
            .clone()
    }

    #[test]
    fn a_spare_flies_into_the_gap() {
        let (s, plan) = standing(Some(20));
        let lost = on(&plan, "p1");
        let fixed = repair(&s, &plan, &[], std::slice::from_ref(&lost)).unwrap();
        assert_eq!(fixed.strategy, Strategy::Spares);
        let p = &fixed.plan;
        assert!(
            p.summary.complete && p.summary.certified,
            "{}",
            p.summary_line()
        );
        // Only one UAV actually moves: an idle one, onto p1.
        let flying: Vec<_> = p.moves.iter().filter(|m| m.distance > 0.0).collect();
        assert_eq!(flying.len(), 1);
        assert_eq!(flying[0].position, "p1");
        assert!(plan.idle.contains(&flying[0].uav));
        assert!(!p.moves.iter().any(|m| m.uav == lost));
        let v = verify_repair(&s, p, std::slice::from_ref(&plan), &[lost]);
        assert!(v.passed, "{}", v.report());
    }

    #[test]
    fn without_spares_a_neighbour_shifts_onto_the_corner() {
        let (s, plan) = standing(None);
        let lost = on(&plan, "p1");
        let before = crate::barrier::certificate::is_certified(
            &s.terrain().sites[0].region,
            &plan
                .moves
                .iter()
                .filter(|m| m.uav != lost)
                .map(|m| m.to)
                .collect::<Vec<_>>(),
            s.sensing_radius(),
        )
        .unwrap();
        assert!(!before, "losing the corner UAV must break the barrier");
        let fixed = repair(&s, &plan, &[], std::slice::from_ref(&lost)).unwrap();
        assert_eq!(fixed.strategy, Strategy::Shift);
        let p = &fixed.plan;
        assert!(p.summary.certified);
        assert_eq!(p.moves.iter().filter(|m| m.distance > 0.0).count(), 1);
        let v = verify_repair(&s, p, std::slice::from_ref(&plan), &[lost]);
        assert!(v.passed, "{}", v.report());
        assert_eq!(
            v.status(crate::plan::report::CheckName::Filled),
            Some(crate::plan::report::Status::Info)
        );
    }

    #[test]
    fn an_interior_loss_needs_no_move_without_spares() {
        let (s, plan) = standing(None);
        let lost = [on(&plan, "p3")];
        let fixed = repair(&s, &plan, &[], &lost).unwrap();
        assert_eq!(fixed.strategy, Strategy::Unneeded);
        assert!(fixed.plan.moves.iter().all(|m| m.distance == 0.0));
        let bases = std::slice::from_ref(&plan);
        assert!(verify_repair(&s, &fixed.plan, bases, &lost).passed);
        // Which UAVs failed is the operator's fact: without it, or with a
        // healthy UAV added, the repair plan does not pass.
        assert!(!verify(&s, &fixed.plan, bases).passed);
        let more = [lost[0].clone(), on(&plan, "p4")];
        let v = verify_repair(&s, &fixed.plan, bases, &more);
        assert!(!v.passed);
        assert!(
            v.report()
                .contains("but the plan does not list it as failed"),
            "{}",
            v.report()
        );
    }

    #[test]
    fn unknown_and_missing_failures_are_errors() {
        let (s, plan) = standing(None);
        assert!(matches!(
            repair(&s, &plan, &[], &["u999".into()]),
            Err(RepairError::UnknownUav(_))
        ));
        assert!(matches!(
            repair(&s, &plan, &[], &[]),
            Err(RepairError::NothingFailed)
        ));
    }

    #[test]
    fn repairs_chain() {
        let (s, plan) = standing(Some(20));
        let first = repair(&s, &plan, &[], &[on(&plan, "p1")]).unwrap().plan;
        let chain = [plan.clone()];
        let second = repair(&s, &first, &chain, &[on(&first, "p2")])
            .unwrap()
            .plan;
        assert!(second.summary.complete && second.summary.certified);
        let failed = [on(&plan, "p1"), on(&first, "p2")];
        let v = verify_repair(&s, &second, &[plan.clone(), first.clone()], &failed);
        assert!(v.passed, "{}", v.report());
        // The operator's list is every failure of the chain: the second's
        // alone leaves the first's unnamed.
        let v = verify_repair(&s, &second, &[plan.clone(), first.clone()], &failed[1..]);
        assert!(v.report().contains("a base plan records"), "{}", v.report());
        // Without its bases, or with them in the wrong order, it fails.
        assert!(!verify_repair(&s, &second, &[], &failed).passed);
        assert!(!verify_repair(&s, &second, &[first, plan], &failed).passed);
    }
}
