//! The time to form at fleet scale: [`super::bottleneck::makespan`]
//! without ever listing the `n·k` pairs, using the fact that positions lie
//! on a few lines (the layout's edges), as [`super::line_auction`] does.
//!
//! # The threshold
//! UAV `j` (speed `v_j`) may take a position within time `T` when it lies
//! within `T·v_j` of its start: on a line, an arc interval around the foot
//! of its perpendicular. The interval is found by binary search over the
//! line's sorted arcs, widened by a relative `1e-9` and then trimmed at both
//! ends with the exact pair test `d / v ≤ T` (the same expression the dense
//! solver uses), so its ends agree with the dense test. (Inside an interval
//! every position is strictly nearer than its ends, by convexity of the
//! distance along a line; a position there that rounds past `T` would need
//! a rounding error larger than the gap to the ends, which is not checked.)
//!
//! Whether every position can be served within `T` is a bipartite matching
//! on these intervals: augmenting paths from the free UAVs (Kuhn's search,
//! phase by phase: each phase one pass over the free UAVs with a fresh
//! visited set, until a phase finds no path), each line's unvisited
//! positions kept in a "next unvisited" union-find so that a phase touches
//! every position once: `O((n + k·L)·α)` per phase for `L` lines. The least
//! feasible `T` is found by bisection over the bit patterns of the positive
//! doubles (at most 64 probes, each reusing the last feasible matching); as
//! feasibility only changes at pair times, the least feasible double is a
//! pair time: `T*`, exactly.
//!
//! # The total at the threshold
//! Then [`super::line_auction`] restricted to the admissible intervals finds
//! the least total distance among assignments within `T*`, to its proven
//! relative gap of about 1e-10.

use super::lap::{LapError, cost};
use super::line_auction::{Track, line_auction_within, tracks};
use super::{Assignment, Fate, Instance};
use crate::union_find::UnionFind;

const FREE: usize = usize::MAX;

/// The instance seen as tracks, with each UAV's (arc, height) per track.
struct Lines<'a> {
    instance: &'a Instance<'a>,
    speeds: &'a [f64],
    tracks: Vec<Track>,
    /// Per position, its (track, index) places.
    leaves: Vec<Vec<(usize, usize)>>,
    /// Per UAV, per track: (arc, height).
    frames: Vec<Vec<(f64, f64)>>,
}

impl Lines<'_> {
    fn time(&self, uav: usize, position: usize) -> f64 {
        cost(
            self.instance.positions[position].point,
            self.instance.starts[uav],
        ) / self.speeds[uav]
    }

    /// Per UAV and track, the index range `[lo, hi)` of the positions it
    /// reaches within `t`.
    fn intervals(&self, t: f64) -> Vec<Vec<(u32, u32)>> {
        (0..self.instance.starts.len())
            .map(|j| {
                self.tracks
                    .iter()
                    .enumerate()
                    .map(|(l, track)| {
                        let (s, h) = self.frames[j][l];
                        let reach = t * self.speeds[j];
                        let half = ((reach - h).max(0.0) * (reach + h)).sqrt();
                        let slack = 1e-9 * (reach + s.abs() + h) + 1e-9;
                        let lo_arc = s - half - slack;
                        let hi_arc = s + half + slack;
                        let mut lo = track.arcs.partition_point(|&a| a < lo_arc);
                        let mut hi = track.arcs.partition_point(|&a| a <= hi_arc);
                        while lo < hi && self.time(j, track.position[lo]) > t {
                            lo += 1;
                        }
                        while hi > lo && self.time(j, track.position[hi - 1]) > t {
                            hi -= 1;
                        }
                        (lo as u32, hi as u32)
                    })
                    .collect()
            })
            .collect()
    }
}

/// "Next unvisited index at or after `i`" per track: a union-find per
/// track whose visited elements hang under their successor.
struct Unvisited {
    next: Vec<UnionFind<u32>>,
}

impl Unvisited {
    fn new(tracks: &[Track]) -> Unvisited {
        Unvisited {
            next: tracks
                .iter()
                .map(|t| UnionFind::new(t.arcs.len() + 1))
                .collect(),
        }
    }

    fn reset(&mut self) {
        for track in &mut self.next {
            track.reset();
        }
    }

    fn find(&mut self, l: usize, i: usize) -> usize {
        self.next[l].find(i)
    }

    fn visit(&mut self, leaves: &[(usize, usize)]) {
        for &(l, i) in leaves {
            self.next[l].link(i, i + 1);
        }
    }
}

/// A matching of positions to UAVs.
#[derive(Clone)]
struct Matching {
    uav_of: Vec<usize>,
    position_of: Vec<usize>,
    matched: usize,
}

/// Completes `m` to serve every position within the intervals `within`, if
/// possible (Kuhn's augmenting paths in phases; see the module docs).
fn complete(lines: &Lines<'_>, within: &[Vec<(u32, u32)>], m: &mut Matching) -> bool {
    let n = lines.instance.positions.len();
    let mut unvisited = Unvisited::new(&lines.tracks);
    let track_count = lines.tracks.len();
    while m.matched < n {
        unvisited.reset();
        let mut progress = false;
        let free: Vec<usize> = (0..m.position_of.len())
            .filter(|&j| m.position_of[j] == FREE)
            .collect();
        for root in free {
            if m.matched == n {
                break;
            }
            // Depth-first: per level the UAV and the track it is scanning;
            // `path` the positions taken to reach each level.
            let mut stack: Vec<(usize, usize)> = vec![(root, 0)];
            let mut path: Vec<usize> = Vec::new();
            let mut found = None;
            while let Some(&mut (uav, ref mut l)) = stack.last_mut() {
                if *l == track_count {
                    stack.pop();
                    path.pop();
                    continue;
                }
                let (lo, hi) = within[uav][*l];
                let i = unvisited.find(*l, lo as usize);
                if i >= hi as usize {
                    *l += 1;
                    continue;
                }
                let p = lines.tracks[*l].position[i];
                unvisited.visit(&lines.leaves[p]);
                path.push(p);
                match m.uav_of[p] {
                    FREE => {
                        found = Some(());
                        break;
                    }
                    owner => stack.push((owner, 0)),
                }
            }
            if found.is_some() {
                // Level d's UAV takes path[d].
                for (d, &(uav, _)) in stack.iter().enumerate() {
                    let p = path[d];
                    m.uav_of[p] = uav;
                    m.position_of[uav] = p;
                }
                m.matched += 1;
                progress = true;
            }
        }
        if !progress {
            return false;
        }
    }
    true
}

/// The time to form, at fleet scale: as [`super::bottleneck::makespan`]
/// (the least possible time until the last UAV arrives, then the least
/// total distance at it), with UAV `j` flying at `speeds[j]`.
///
/// Returns an assignment filling every position. Complexity: at most 64
/// matching probes of a few `O((n + k·L)·α)` phases each, then one
/// restricted [`super::line_auction`]; memory `O(k·L + n)`.
///
/// # Errors
/// [`LapError::TooFewColumns`] for fewer UAVs than positions.
///
/// # Panics
/// When `speeds` does not have one positive, finite speed per UAV, or a
/// start is not finite.
///
/// # Examples
/// ```
/// use cofre::plan::generate::{generate, GenerateParams};
/// use cofre::solvers::{Instance, bottleneck::makespan, line_bottleneck::line_makespan};
/// let s = generate(&GenerateParams { width: 600.0, height: 600.0, sensing_range: 12.0,
///     uavs: None, seed: 3, safety_distance: 3.0, speed: 10.0, ..Default::default() }).unwrap();
/// let (positions, starts, terrain) = (s.positions(), s.starts(), s.terrain());
/// let instance = Instance { terrain: &terrain, starts: &starts, positions: &positions };
/// let speeds: Vec<f64> = (0..starts.len()).map(|j| [5.0, 10.0, 20.0][j % 3]).collect();
/// let time = |a: &cofre::solvers::Assignment| a.fates.iter().enumerate()
///     .filter_map(|(j, f)| match f { cofre::solvers::Fate::Serves(p) =>
///         Some(starts[j].distance(positions[*p].point) / speeds[j]), _ => None })
///     .fold(0.0, f64::max);
/// let fleet = line_makespan(&instance, &speeds).unwrap();
/// let dense = makespan(&instance, &speeds).unwrap();
/// assert_eq!(time(&fleet), time(&dense));
/// ```
pub fn line_makespan(instance: &Instance<'_>, speeds: &[f64]) -> Result<Assignment, LapError> {
    let (n, k) = (instance.positions.len(), instance.starts.len());
    assert_eq!(speeds.len(), k, "one speed per UAV");
    assert!(
        speeds.iter().all(|v| v.is_finite() && *v > 0.0),
        "speeds must be positive"
    );
    if k < n {
        return Err(LapError::TooFewColumns {
            rows: n,
            columns: k,
        });
    }
    let (tracks, leaves) = tracks(instance);
    let frames = instance
        .starts
        .iter()
        .map(|&u| {
            assert!(u.x.is_finite() && u.y.is_finite(), "non-finite start {u:?}");
            tracks.iter().map(|t| t.frame(u)).collect()
        })
        .collect();
    let lines = Lines {
        instance,
        speeds,
        tracks,
        leaves,
        frames,
    };
    let empty = Matching {
        uav_of: vec![FREE; n],
        position_of: vec![FREE; k],
        matched: 0,
    };
    if n == 0 {
        return Ok(Assignment {
            fates: vec![Fate::Idle; k],
        });
    }
    // An upper bound every pair meets: the farthest pair over the slowest.
    let (mut lo_x, mut lo_y, mut hi_x, mut hi_y) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for p in instance
        .starts
        .iter()
        .chain(instance.positions.iter().map(|p| &p.point))
    {
        (lo_x, lo_y, hi_x, hi_y) = (lo_x.min(p.x), lo_y.min(p.y), hi_x.max(p.x), hi_y.max(p.y));
    }
    let slowest = speeds.iter().copied().fold(f64::INFINITY, f64::min);
    let mut hi_t = (2.0 * (hi_x - lo_x).hypot(hi_y - lo_y) / slowest).max(f64::MIN_POSITIVE);
    let mut best = empty.clone();
    let within = lines.intervals(hi_t);
    assert!(
        complete(&lines, &within, &mut best),
        "every pair is within the farthest-over-slowest time"
    );
    // Bisection over the bit patterns of the non-negative doubles: the
    // least feasible one (feasibility only changes at pair times).
    let (mut lo_bits, mut hi_bits) = (0u64, hi_t.to_bits());
    while hi_bits - lo_bits > 1 {
        let mid = f64::from_bits(lo_bits + (hi_bits - lo_bits) / 2);
        let within = lines.intervals(mid);
        // The last feasible matching, less the pairs now too slow.
        let mut m = best.clone();
        for p in 0..n {
            let j = m.uav_of[p];
            if j != FREE && lines.time(j, p) > mid {
                m.uav_of[p] = FREE;
                m.position_of[j] = FREE;
                m.matched -= 1;
            }
        }
        if complete(&lines, &within, &mut m) {
            hi_bits = mid.to_bits();
            best = m;
        } else {
            lo_bits = mid.to_bits();
        }
    }
    hi_t = f64::from_bits(hi_bits);
    // The exact threshold is the slowest pair of the feasible matching.
    let threshold = (0..n)
        .map(|p| lines.time(best.uav_of[p], p))
        .fold(0.0, f64::max);
    debug_assert!(threshold <= hi_t);
    if threshold == 0.0 {
        // Every position has a UAV standing on it: that matching is the
        // least total too (0), and the auction, whose costs would all tie
        // at 0 with the idle objects, need not run (with spares it fought
        // price wars of tiny ε for minutes).
        return Ok(Assignment::from_hosts(&best.uav_of, k));
    }
    let within = lines.intervals(threshold);
    let solution = line_auction_within(instance, Some(&within))?.solution;
    Ok(Assignment::from_hosts(&solution.column_of_row, k))
}
