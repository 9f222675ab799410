//! Fleets of mixed sensing ranges: where the barrier's positions go and
//! who stands on them, chosen together (the paper's future work, "each UAV
//! has different sensing ranges").
//!
//! # The rule
//! Along each layout edge, from its `from` end to its `to` end, the UAVs
//! standing on it must keep the paper's spacing rule, generalised: two
//! consecutive UAVs `i`, `j` stand at most `min(rᵢ, rⱼ)` apart (each
//! within the other's range, so every point between them is seen twice
//! over), the first stands within its own range of the edge's `from`
//! corner, and the edge's `to` end is a position. With one range `r` this
//! is Algorithm 1's every-`r` placement; with several, which UAV stands
//! where decides how far apart they may stand.
//!
//! # The fleet-scale heuristic ([`place_by_class`])
//! For a *range class* `c` (one of the fleet's ranges), Algorithm 1 with
//! range `c` places positions `c` apart, and every UAV of range at least
//! `c` may stand on any of them: the rule holds whoever stands where. The
//! heuristic solves the assignment exactly (any [`crate::solvers`]
//! solver) over those UAVs for the classes whose UAVs can fill their
//! positions, longest range first, at most [`MAX_CLASSES`] of them (more
//! while every one solved has a blocked position, below, up to
//! [`MAX_BLOCKED_CLASSES`]; a class the
//! solver refuses, such as the ILP's size limit, is passed over), and
//! keeps the best by: fewest positions with a shorter-range UAV standing
//! within the safety distance (that UAV stays put, and whoever flies there
//! would come too close to it: no wait fixes that), fewest unfilled, then
//! the objective (least total distance, or least makespan then least
//! total), ties to the longer range (fewer UAVs fly).
//! The UAVs of shorter range stay idle: a fleet whose long-range UAVs alone
//! can hold the barrier leaves the others on the ground when that is no
//! dearer. Since every class's UAVs can take every one of its positions,
//! the least-total assignment never crosses two trajectories (the
//! uncrossing argument of [`crate::solvers::optimal`](mod@crate::solvers::optimal) applies unchanged).
//!
//! # Mixed spacings, edge by edge ([`refine_by_edge`])
//! `cofre plan` with `optimal` then tries giving one layout edge at a
//! time another class's spacing (a long-range stretch where the long-range
//! UAVs are, a short one elsewhere): a position then needs a UAV seeing the
//! largest spacing of the edges it serves, the assignment is the exact
//! least total under those needs, and a change is kept when it flies less.
//! The rule holds edge by edge as before. On instances up to
//! [`REFINE_MAX_PAIRS`] pairs; at fleet scale the plan keeps one spacing.
//! A UAV may not swap onto a position it cannot hold, so the uncrossing
//! argument no longer applies: such plans may cross trajectories (they
//! count them; the deconfliction keeps them safe in time).
//!
//! # The exact solution on small instances ([`ilp_mixed`])
//! An integer program over the union of every class's positions (exactly
//! equal points are one candidate): binary `y[c]` (candidate `c` is a
//! position), `x[i,c]` (UAV `i` stands on it), `Σᵢ x[i,c] = y[c]`,
//! `Σ_c x[i,c] ≤ 1`, `y = 1` at every edge's `to`, candidates closer than
//! the safety distance exclusive, no two trajectories meeting (the paper's
//! constraint, as [`crate::solvers::ilp`](mod@crate::solvers::ilp)), and the rule as windows: for
//! UAV `i` on candidate `c` at arcs `[lo, hi]` of edge `e`, some chosen
//! candidate lies on `e` in `(hi, hi + rᵢ]` unless `hi` is the edge's end,
//! and in `[lo − rᵢ, lo)` unless `lo ≤ rᵢ` (the next chosen one on a side
//! is the nearest, so "some within `rᵢ`" is "the next within `rᵢ`").
//! Minimise the total distance. Every plan of the heuristic is a feasible
//! point of it (each edge's positions those of one class, each UAV of
//! range at least what its position needs; but for positions merged across
//! edges of different spacings, whose kept point no class grid may hold),
//! so the program's optimum is never above the heuristic's:
//! the gap the tests and `docs/evaluation.md` report. It is exact over its
//! candidates, the positions some class would use; a placement off every
//! class's grid could be shorter still.
//!
//! # Tolerances
//! Windows are widened by [`crate::barrier::edge::ARC_TOLERANCE`]
//! relative to the range, as Algorithm 1's own arc tests are.

use super::{Assignment, Fate, Instance, SolveError};
use crate::barrier::Terrain;
use crate::barrier::potential_positions::{PotentialPosition, Spacing, potential_positions};
use crate::geometry::Point;

/// The most range classes [`place_by_class`] solves for.
pub const MAX_CLASSES: usize = 4;

/// The most range classes [`place_by_class`] solves while every one has a
/// blocked position (each costs a whole solve).
pub const MAX_BLOCKED_CLASSES: usize = 16;

/// The most UAV × candidate pairs [`ilp_mixed`] accepts.
pub const MAX_PAIRS: usize = 400;

/// What a placement minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criterion {
    /// Least total distance (MUCofRE).
    Distance,
    /// Least time until the last UAV arrives, then least total distance.
    Makespan,
}

/// A barrier for a mixed fleet: its positions and who stands on them.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// How far apart the positions are, edge by edge; `None` for the
    /// exact program's placement ([`ilp_mixed`]), whose positions keep no
    /// one spacing along an edge.
    pub spacing: Option<Spacing>,
    /// The positions, numbered as Algorithm 1 numbers them.
    pub positions: Vec<PotentialPosition>,
    /// One fate per UAV, into `positions`.
    pub assignment: Assignment,
}

impl Placement {
    /// Total distance flown from `starts`.
    pub fn total(&self, starts: &[Point]) -> f64 {
        self.flights(starts, &vec![1.0; starts.len()]).0
    }

    /// `(total distance, makespan)` for UAVs flying at `speeds`.
    fn flights(&self, starts: &[Point], speeds: &[f64]) -> (f64, f64) {
        let (mut total, mut makespan) = (0.0, 0.0f64);
        for (i, f) in self.assignment.fates.iter().enumerate() {
            if let Fate::Serves(p) = *f {
                let d = starts[i].distance(self.positions[p].point);
                total += d;
                makespan = makespan.max(d / speeds[i]);
            }
        }
        (total, makespan)
    }

    /// How many UAVs stand on a position.
    pub fn serving(&self) -> usize {
        self.assignment
            .fates
            .iter()
            .filter(|f| matches!(f, Fate::Serves(_)))
            .count()
    }
}

/// The fleet's distinct ranges, longest first.
fn classes(ranges: &[f64]) -> Vec<f64> {
    let mut c = ranges.to_vec();
    c.sort_by(|a, b| b.total_cmp(a));
    c.dedup();
    c
}

/// The range classes whose UAVs (range at least the class) can fill the
/// positions spaced that far apart, longest first; when none can, the one
/// that fills the largest share of its positions. [`place_by_class`]
/// solves the first [`MAX_CLASSES`] of them, and more while every class
/// solved has a blocked position.
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::mixed_ranges::candidate_classes;
/// let terrain = Terrain::single(Region::new(1000.0, 1000.0), LayoutKind::Diagonals).unwrap();
/// // 16 positions at 180 m, 12 at 250 m: twelve long-range UAVs hold the barrier.
/// let mut ranges = vec![250.0; 12];
/// ranges.extend([180.0; 10]);
/// assert_eq!(candidate_classes(&terrain, &ranges, 3.0), vec![250.0, 180.0]);
/// // Eleven cannot: only 180 m is left.
/// assert_eq!(candidate_classes(&terrain, &ranges[1..], 3.0), vec![180.0]);
/// ```
pub fn candidate_classes(terrain: &Terrain, ranges: &[f64], safety: f64) -> Vec<f64> {
    class_table(terrain, ranges, safety)
        .into_iter()
        .map(|(c, _)| c)
        .collect()
}

/// One of a fleet's range classes: its range, how many UAVs see at least
/// that far, and the positions Algorithm 1 spaces by it.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeClass {
    /// The range, metres.
    pub range: f64,
    /// UAVs whose range is at least `range`.
    pub uavs: usize,
    /// The positions spaced `range` apart.
    pub positions: Vec<PotentialPosition>,
}

/// Every range class of a fleet whose UAV `i` sees `ranges[i]`, longest
/// first (one Algorithm 1 per distinct range).
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::mixed_ranges::range_classes;
/// let terrain = Terrain::single(Region::new(1000.0, 1000.0), LayoutKind::Diagonals).unwrap();
/// let c = range_classes(&terrain, &[180.0, 250.0, 180.0], 3.0);
/// assert_eq!((c[0].range, c[0].uavs, c[0].positions.len()), (250.0, 1, 12));
/// assert_eq!((c[1].range, c[1].uavs, c[1].positions.len()), (180.0, 3, 16));
/// ```
pub fn range_classes(terrain: &Terrain, ranges: &[f64], safety: f64) -> Vec<RangeClass> {
    let mut sorted = ranges.to_vec();
    sorted.sort_by(|a, b| b.total_cmp(a));
    classes(ranges)
        .into_iter()
        .map(|range| RangeClass {
            range,
            uavs: sorted.partition_point(|&r| r >= range),
            positions: potential_positions(terrain, range, safety),
        })
        .collect()
}

/// [`candidate_classes`] with each class's positions (built once).
fn class_table(
    terrain: &Terrain,
    ranges: &[f64],
    safety: f64,
) -> Vec<(f64, Vec<PotentialPosition>)> {
    let all: Vec<(f64, usize, Vec<PotentialPosition>)> = range_classes(terrain, ranges, safety)
        .into_iter()
        .map(|c| (c.range, c.uavs, c.positions))
        .collect();
    if all.iter().any(|(_, have, p)| *have >= p.len()) {
        return all
            .into_iter()
            .filter(|(_, have, p)| *have >= p.len())
            .map(|(c, _, p)| (c, p))
            .collect();
    }
    let share = |have: usize, p: &[PotentialPosition]| have as f64 / p.len().max(1) as f64;
    let mut best: Option<(f64, usize, Vec<PotentialPosition>)> = None;
    for entry in all {
        if best
            .as_ref()
            .is_none_or(|b| share(entry.1, &entry.2) > share(b.1, &b.2))
        {
            best = Some(entry);
        }
    }
    best.map(|(c, _, p)| vec![(c, p)]).unwrap_or_default()
}

/// The fleet-scale heuristic (see the module docs): per candidate class,
/// positions spaced by it and `solve` over the UAVs of at least that
/// range (the others idle), keeping the best by `criterion`.
///
/// `solve` gets the class's instance and its UAVs' speeds. A class `solve`
/// refuses is passed over. Complexity: at most [`MAX_CLASSES`] solves
/// (more only while every class solved has a position a shorter-range UAV
/// stands on, up to [`MAX_BLOCKED_CLASSES`]) plus one Algorithm 1 per
/// distinct range.
///
/// # Errors
/// The first error `solve` returns, when it refuses every class.
///
/// # Panics
/// Unless `ranges` and `speeds` have one entry per start, ranges positive.
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::geometry::Point;
/// use cofre::solvers::{Solver, mixed_ranges::{Criterion, place_by_class}};
/// let terrain = Terrain::single(Region::new(1000.0, 1000.0), LayoutKind::Diagonals).unwrap();
/// let starts: Vec<Point> = (0..30).map(|i| Point::new(30.0 * i as f64 + 10.0, 500.0)).collect();
/// // Every third UAV sees 250 m, the rest 180 m.
/// let ranges: Vec<f64> = (0..30).map(|i| if i % 3 == 0 { 250.0 } else { 180.0 }).collect();
/// let p = place_by_class(&terrain, &starts, &ranges, &vec![10.0; 30], 3.0, Criterion::Distance,
///     |inst, _| Solver::Optimal.solve(inst)).unwrap();
/// // Ten long-range UAVs cannot fill the twelve positions of 250 m.
/// assert_eq!(p.spacing.as_ref().unwrap().base, 180.0);
/// assert_eq!(p.serving(), p.positions.len());
/// ```
pub fn place_by_class<F>(
    terrain: &Terrain,
    starts: &[Point],
    ranges: &[f64],
    speeds: &[f64],
    safety: f64,
    criterion: Criterion,
    mut solve: F,
) -> Result<Placement, SolveError>
where
    F: FnMut(&Instance<'_>, &[f64]) -> Result<Assignment, SolveError>,
{
    assert!(ranges.len() == starts.len() && speeds.len() == starts.len());
    let mut best: Option<(Placement, [f64; 4])> = None;
    let mut refused: Option<SolveError> = None;
    // Longest first; once the first few are all blocked, the shortest (on
    // which every UAV may stand, so none blocks) before the ones between.
    let mut table: Vec<Option<(f64, Vec<PotentialPosition>)>> =
        class_table(terrain, ranges, safety)
            .into_iter()
            .map(Some)
            .collect();
    let n = table.len();
    let mut order: Vec<usize> = (0..n.min(MAX_CLASSES)).collect();
    if n > MAX_CLASSES {
        order.push(n - 1);
        order.extend(MAX_CLASSES..n - 1);
    }
    for (tried, (c, positions)) in order
        .into_iter()
        .filter_map(|k| table[k].take())
        .enumerate()
    {
        let unblocked = best.as_ref().is_some_and(|(_, key)| key[0] == 0.0);
        if tried >= MAX_CLASSES && unblocked || tried >= MAX_BLOCKED_CLASSES {
            break;
        }
        let members: Vec<usize> = (0..starts.len()).filter(|&i| ranges[i] >= c).collect();
        let sub_starts: Vec<Point> = members.iter().map(|&i| starts[i]).collect();
        let sub_speeds: Vec<f64> = members.iter().map(|&i| speeds[i]).collect();
        let instance = Instance {
            terrain,
            starts: &sub_starts,
            positions: &positions,
        };
        let sub = match solve(&instance, &sub_speeds) {
            Ok(sub) => sub,
            Err(e) => {
                refused.get_or_insert(e);
                continue;
            }
        };
        let mut fates = vec![Fate::Idle; starts.len()];
        for (k, &i) in members.iter().enumerate() {
            fates[i] = sub.fates[k];
        }
        let placement = Placement {
            spacing: Some(Spacing::uniform(c)),
            positions,
            assignment: Assignment { fates },
        };
        let (total, makespan) = placement.flights(starts, speeds);
        let unfilled = (placement.positions.len() - placement.serving()) as f64;
        // A UAV too short-sighted to serve, standing on a position, stays
        // where it is, and whoever flies there comes too close to it.
        let blocked = blocked(
            &placement.positions,
            placement.spacing.as_ref().expect("a class"),
            starts,
            ranges,
            safety,
        ) as f64;
        // Compared in order; a tie keeps the longer range, tried first.
        let key = match criterion {
            Criterion::Distance => [blocked, unfilled, total, 0.0],
            Criterion::Makespan => [blocked, unfilled, makespan, total],
        };
        if best.as_ref().is_none_or(|(_, b)| key < *b) {
            best = Some((placement, key));
        }
    }
    match (best, refused) {
        (Some((p, _)), _) => Ok(p),
        (None, Some(e)) => Err(e),
        (None, None) => Err(SolveError::Infeasible {
            solver: "mixed ranges",
        }),
    }
}

/// The most position × UAV pairs [`refine_by_edge`] works on (each trial
/// is a dense assignment).
pub const REFINE_MAX_PAIRS: usize = 250_000;

/// The most placements [`refine_by_edge`] tries.
pub const REFINE_MAX_TRIALS: usize = 64;

/// Mixed spacings, edge by edge (see the module docs): from `start`, a
/// complete placement of one spacing, gives one layout edge at a time
/// another of the fleet's ranges and keeps the change when it lowers the
/// total distance by more than 10⁻⁹ of it without a blocked position;
/// sweeps the edges again until no change helps, at most
/// [`REFINE_MAX_TRIALS`] trials. A position then needs a UAV seeing the
/// largest spacing of the edges it serves
/// ([`Spacing::need`]), and each trial's assignment is the exact least
/// total under those needs (a dense shortest-augmenting-path solve); a
/// UAV may not swap onto a position it cannot hold, so two trajectories
/// may cross (plans count them).
///
/// Returns `start` unchanged when it is not complete, or beyond
/// [`REFINE_MAX_PAIRS`] pairs. Complexity: at most [`REFINE_MAX_TRIALS`]
/// dense assignments, `O(n²·k)` each.
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::geometry::Point;
/// use cofre::solvers::{Solver, mixed_ranges::{Criterion, place_by_class, refine_by_edge}};
/// let terrain = Terrain::single(Region::new(1000.0, 1000.0), LayoutKind::Diagonals).unwrap();
/// // Six long-range UAVs near L1 (S1 (0, 1000) → T1 (1000, 0)), ten short-range ones near L2.
/// let mut starts = Vec::new();
/// let mut ranges = Vec::new();
/// for i in 0..6 {
///     let t = 150.0 + 140.0 * i as f64;
///     starts.push(Point::new(t + 20.0, 1000.0 - t));
///     ranges.push(300.0);
/// }
/// for i in 0..10 {
///     let t = 60.0 + 100.0 * i as f64;
///     starts.push(Point::new(t + 20.0, t));
///     ranges.push(180.0);
/// }
/// let speeds = vec![10.0; 16];
/// let uniform = place_by_class(&terrain, &starts, &ranges, &speeds, 3.0, Criterion::Distance,
///     |inst, _| Solver::Optimal.solve(inst)).unwrap();
/// let mixed = refine_by_edge(&terrain, &starts, &ranges, 3.0, uniform.clone());
/// assert!(mixed.total(&starts) < uniform.total(&starts));
/// assert!(!mixed.spacing.unwrap().is_uniform());
/// ```
pub fn refine_by_edge(
    terrain: &Terrain,
    starts: &[Point],
    ranges: &[f64],
    safety: f64,
    start: Placement,
) -> Placement {
    let Some(first) = start.spacing.clone() else {
        return start;
    };
    let complete = start.serving() == start.positions.len();
    if !complete
        || start.positions.len().saturating_mul(starts.len()) > REFINE_MAX_PAIRS
        || blocked(&start.positions, &first, starts, ranges, safety) > 0
    {
        return start;
    }
    let edges: Vec<(usize, usize)> = terrain
        .sites
        .iter()
        .enumerate()
        .flat_map(|(k, s)| (0..s.layout.edges.len()).map(move |e| (k, e)))
        .collect();
    let all = classes(ranges);
    let mut best = start;
    let mut best_total = best.total(starts);
    let mut trials = 0;
    let mut improved = true;
    while improved && trials < REFINE_MAX_TRIALS {
        improved = false;
        for &(k, e) in &edges {
            let current = best.spacing.clone().expect("a spacing");
            for &c in &all {
                if c == current.of(k, e) || trials >= REFINE_MAX_TRIALS {
                    continue;
                }
                trials += 1;
                let spacing = current.clone().with_edge(k, e, c);
                let Some(trial) = assign_under_needs(terrain, starts, ranges, safety, &spacing)
                else {
                    continue;
                };
                let total = trial.total(starts);
                if total < best_total * (1.0 - 1e-9) {
                    best = trial;
                    best_total = total;
                    improved = true;
                    break;
                }
            }
        }
    }
    best
}

/// The least-total complete assignment to the positions of `spacing`,
/// each position held by a UAV seeing what it needs; `None` when there is
/// none, too many pairs, or a position is blocked.
fn assign_under_needs(
    terrain: &Terrain,
    starts: &[Point],
    ranges: &[f64],
    safety: f64,
    spacing: &Spacing,
) -> Option<Placement> {
    let positions =
        crate::barrier::potential_positions::potential_positions(terrain, spacing, safety);
    if positions.len().saturating_mul(starts.len()) > REFINE_MAX_PAIRS
        || blocked(&positions, spacing, starts, ranges, safety) > 0
    {
        return None;
    }
    let needs: Vec<f64> = positions.iter().map(|p| spacing.need(p)).collect();
    let column_of_row = super::lap::assign_costs(positions.len(), starts.len(), |p, i| {
        if ranges[i] >= needs[p] {
            starts[i].distance(positions[p].point)
        } else {
            f64::INFINITY
        }
    })
    .ok()?;
    Some(Placement {
        spacing: Some(spacing.clone()),
        assignment: Assignment::from_hosts(&column_of_row, starts.len()),
        positions,
    })
}

/// How many positions have a UAV that cannot hold them (its range below
/// the position's need) starting within `safety` of them.
fn blocked(
    positions: &[PotentialPosition],
    spacing: &Spacing,
    starts: &[Point],
    ranges: &[f64],
    safety: f64,
) -> usize {
    if safety <= 0.0 {
        return 0;
    }
    let grid = crate::geometry::point_grid::PointGrid::from_points(starts, safety);
    positions
        .iter()
        .filter(|p| {
            let need = spacing.need(p);
            grid.near(p.point, safety)
                .any(|i| ranges[i] < need && starts[i].distance(p.point) < safety)
        })
        .count()
}

/// The candidates of [`ilp_mixed`]: the union of every range class's
/// positions (Algorithm 1 with each of the fleet's ranges), exactly equal
/// points merged (every class puts a position at each edge's `to` end).
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::mixed_ranges::candidate_positions;
/// let terrain = Terrain::single(Region::new(300.0, 400.0), LayoutKind::Diagonals).unwrap();
/// // Diagonals of 500 m: 250 m apart (the centre, shared, and both ends)
/// // and 100 m apart (5 a line, the same ends): 3 + 8 points.
/// assert_eq!(candidate_positions(&terrain, &[100.0, 250.0], 3.0).len(), 11);
/// ```
pub fn candidate_positions(
    terrain: &Terrain,
    ranges: &[f64],
    safety: f64,
) -> Vec<PotentialPosition> {
    let mut all: Vec<PotentialPosition> = Vec::new();
    for c in classes(ranges) {
        for p in potential_positions(terrain, c, safety) {
            match all.iter_mut().find(|q| q.point == p.point) {
                Some(q) => {
                    q.origins.extend(p.origins);
                    q.zones.extend(p.zones);
                    q.zones.sort_unstable();
                    q.zones.dedup();
                }
                None => all.push(p),
            }
        }
    }
    all
}

/// Per candidate, per edge it lies on: `(region, edge, least arc, greatest arc)`.
#[cfg(feature = "ilp")]
fn spans(c: &PotentialPosition) -> Vec<(usize, usize, f64, f64)> {
    let mut out: Vec<(usize, usize, f64, f64)> = Vec::new();
    for o in &c.origins {
        match out.iter_mut().find(|s| (s.0, s.1) == (o.region, o.edge)) {
            Some(s) => {
                s.2 = s.2.min(o.arc_length);
                s.3 = s.3.max(o.arc_length);
            }
            None => out.push((o.region, o.edge, o.arc_length, o.arc_length)),
        }
    }
    out
}

/// The exact joint placement and assignment over every class's positions
/// (see the module docs), minimising total distance.
///
/// Returns the chosen positions (in candidate order, numbered afresh) and
/// who stands on each; `spacing` is `None`. Complexity: exponential in the
/// worst case (branch and bound), `O((k·m)²)` constraints for `k` UAVs and
/// `m` candidates.
///
/// # Errors
/// [`SolveError::TooLarge`] beyond [`MAX_PAIRS`] UAV × candidate pairs;
/// [`SolveError::Infeasible`] when no placement keeps the rule;
/// [`SolveError::Backend`] without the `ilp` feature.
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::geometry::Point;
/// use cofre::solvers::mixed_ranges::ilp_mixed;
/// let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
/// let starts = [Point::new(10.0, 50.0), Point::new(90.0, 50.0), Point::new(50.0, 10.0),
///     Point::new(50.0, 90.0), Point::new(20.0, 20.0)];
/// let p = ilp_mixed(&terrain, &starts, &[80.0, 80.0, 80.0, 80.0, 40.0], 3.0).unwrap();
/// assert_eq!(p.serving(), p.positions.len());
/// ```
pub fn ilp_mixed(
    terrain: &Terrain,
    starts: &[Point],
    ranges: &[f64],
    safety: f64,
) -> Result<Placement, SolveError> {
    let cands = candidate_positions(terrain, ranges, safety);
    let size = starts.len().saturating_mul(cands.len());
    if size > MAX_PAIRS {
        return Err(SolveError::TooLarge {
            solver: "ilp (mixed ranges)",
            what: "UAV × candidate pairs",
            size,
            limit: MAX_PAIRS,
        });
    }
    let chosen = solve_ilp(terrain, starts, ranges, safety, &cands)?;
    let mut positions = Vec::new();
    let mut index = vec![usize::MAX; cands.len()];
    for (c, cand) in cands.iter().enumerate() {
        if chosen.iter().any(|&(_, k)| k == c) {
            index[c] = positions.len();
            positions.push(cand.clone());
        }
    }
    let mut fates = vec![Fate::Idle; starts.len()];
    for &(i, c) in &chosen {
        fates[i] = Fate::Serves(index[c]);
    }
    Ok(Placement {
        spacing: None,
        positions,
        assignment: Assignment { fates },
    })
}

#[cfg(not(feature = "ilp"))]
fn solve_ilp(
    _: &Terrain,
    _: &[Point],
    _: &[f64],
    _: f64,
    _: &[PotentialPosition],
) -> Result<Vec<(usize, usize)>, SolveError> {
    Err(SolveError::Backend {
        solver: "ilp (mixed ranges)",
        message: "cofre was built without the `ilp` feature".into(),
    })
}

/// The program of the module docs; `(UAV, candidate)` pairs chosen.
#[cfg(feature = "ilp")]
fn solve_ilp(
    terrain: &Terrain,
    starts: &[Point],
    ranges: &[f64],
    safety: f64,
    cands: &[PotentialPosition],
) -> Result<Vec<(usize, usize)>, SolveError> {
    use crate::barrier::edge::ARC_TOLERANCE;
    use crate::barrier::potential_positions::MERGE_TOLERANCE;
    use crate::geometry::{Segment, segment_relation};
    use good_lp::{
        Expression, ProblemVariables, Solution, SolverModel, Variable, constraint, microlp,
        variable,
    };
    let (k, m) = (starts.len(), cands.len());
    let mut vars = ProblemVariables::new();
    let y: Vec<Variable> = (0..m).map(|_| vars.add(variable().binary())).collect();
    let x: Vec<Vec<Variable>> = (0..k)
        .map(|_| (0..m).map(|_| vars.add(variable().binary())).collect())
        .collect();
    let objective: Expression = (0..k)
        .flat_map(|i| (0..m).map(move |c| (i, c)))
        .map(|(i, c)| starts[i].distance(cands[c].point) * x[i][c])
        .sum();
    let mut model = vars.minimise(objective).using(microlp);
    let spans: Vec<Vec<(usize, usize, f64, f64)>> = cands.iter().map(spans).collect();
    let length = |region: usize, edge: usize| terrain.sites[region].layout.edges[edge].length();
    for c in 0..m {
        let hosted: Expression = x.iter().map(|row| row[c]).sum();
        model = model.with(constraint!(hosted == y[c]));
        let is_end = spans[c].iter().any(|&(r, e, _, hi)| {
            let l = length(r, e);
            (hi - l).abs() <= ARC_TOLERANCE * l.max(1.0)
        });
        if is_end {
            model = model.with(constraint!(y[c] == 1));
        }
        for d in c + 1..m {
            let gap = cands[c].point.distance(cands[d].point);
            if gap < safety * (1.0 - MERGE_TOLERANCE) {
                model = model.with(constraint!(y[c] + y[d] <= 1));
            }
        }
    }
    for row in &x {
        let used: Expression = row.iter().copied().sum();
        model = model.with(constraint!(used <= 1));
    }
    // The spacing rule as windows.
    for i in 0..k {
        let reach = ranges[i] * (1.0 + ARC_TOLERANCE);
        for c in 0..m {
            for &(r, e, lo, hi) in &spans[c] {
                let l = length(r, e);
                // The chosen candidates with an arc on this edge in `window`.
                let on = |window: (f64, f64), open_low: bool| -> Expression {
                    (0..m)
                        .filter(|&d| d != c)
                        .filter(|&d| {
                            cands[d].origins.iter().any(|o| {
                                let a = o.arc_length;
                                (o.region, o.edge) == (r, e)
                                    && if open_low {
                                        a > window.0 && a <= window.1
                                    } else {
                                        a >= window.0 && a < window.1
                                    }
                            })
                        })
                        .map(|d| y[d])
                        .sum()
                };
                if (hi - l).abs() > ARC_TOLERANCE * l.max(1.0) {
                    let ahead = on((hi, hi + reach), true);
                    model = model.with(constraint!(x[i][c] <= ahead));
                }
                if lo > reach {
                    let behind = on((lo - reach, lo), false);
                    model = model.with(constraint!(x[i][c] <= behind));
                }
            }
        }
    }
    // No two trajectories meet (the paper's constraint).
    for i in 0..k {
        for j in i + 1..k {
            for c in 0..m {
                for d in 0..m {
                    let (a, b) = (
                        Segment::new(starts[i], cands[c].point),
                        Segment::new(starts[j], cands[d].point),
                    );
                    if c != d && segment_relation(&a, &b).intersects() {
                        model = model.with(constraint!(x[i][c] + x[j][d] <= 1));
                    }
                }
            }
        }
    }
    let solution = model.solve().map_err(|e| match e {
        good_lp::ResolutionError::Infeasible => SolveError::Infeasible {
            solver: "ilp (mixed ranges)",
        },
        other => SolveError::Backend {
            solver: "ilp (mixed ranges)",
            message: other.to_string(),
        },
    })?;
    let mut chosen = Vec::new();
    for (i, row) in x.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            if solution.value(v) > 0.5 {
                chosen.push((i, c));
            }
        }
    }
    Ok(chosen)
}
