//! The MUCofRE assignment at fleet scale: an ε-scaling auction in which UAVs
//! bid for positions, each bid answered exactly over **every** position by a
//! best-position query that uses the fact that positions lie on a few
//! lines: the layout's edges (the paper's two diagonals, a Steiner tree's
//! five edges, a perimeter's sides).
//!
//! # The query
//! A UAV at arc `s` along a line and at distance `h` from it is at
//! `√(h² + (s′ − s)²)` from the position at arc `s′`. Each line keeps its
//! positions sorted by arc in a segment tree holding the least price below
//! each node; a node spanning arcs `[a, b]` costs at least
//! `√(h² + gap²) + min price`, with `gap` the distance from `s` to `[a, b]`.
//! A depth-first walk of both trees, the child with the lower bound first
//! and every node pruned against the second cheapest found so far, yields
//! the two cheapest positions (cost + price) exactly, visiting only nodes
//! that could beat them (a best-first walk over a heap visits fewer nodes
//! but spent more time in the heap than it saved: 18 s against 25 s for the
//! auction at 40,000 UAVs). Prices
//! of nearby positions are close at equilibrium, so walks stay short.
//!
//! # Many lines
//! With many regions (or layouts of many edges), trying every line's root
//! would cost each bid as much as the lines are many: 2,000 lines for
//! 1,000 square regions. A `LineIndex` over the lines keeps each
//! subtree's box and least price, and a walk takes only the lines whose
//! bound (distance to the box + least price) is below the `K`-th value it
//! has after the idle objects. A skipped line holds no value that could
//! enter the answer, and the lines walked keep their order, so answers are
//! unchanged, ties included (a test checks every bid of an auction over 48
//! lines against a walk over every line).
//!
//! # A leaf, and where data sits
//! A walk that reaches a leaf first screens its `BUCKET` (64) positions
//! without square roots: `d² ≤ r²` with `r` the room left below the walk's
//! limit after the price, widened by `10⁻¹²` of the limit so that rounding
//! never drops a position whose value is below the limit (`may_beat`
//! carries the proof; four positions at a time with AVX, the same mask).
//! Only those screened in are priced exactly and offered, in arc order as
//! before, so answers are unchanged. Inside the auction, UAVs are numbered
//! along a Z-curve of their starts, so that UAVs that outbid each other
//! sit near each other in memory; each phase still lets them bid first in
//! the instance's order, and every result is given in it (a test checks
//! that the market's order changes nothing).
//!
//! # Recall: answers without a walk
//! Prices only rise, so an object's cost + price for a UAV never falls. A
//! walk for the `K` cheapest objects (`K` = `RECALL`, 16) therefore leaves a
//! lasting fact: every other object costs at least the `K`-th value found,
//! the UAV's *floor*. At its next bid, the UAV re-prices its `K` recalled
//! objects (`K` square roots); if the two cheapest of them are below the
//! floor and differ, they are the two cheapest of all, and the cheapest is
//! the one a walk would return (nothing ties with it), so no walk is
//! needed. Otherwise it walks, seeking only values below its `K`-th recalled
//! value: `K` real objects cost at most that, so the answer is among the
//! values below it, or else the second value *is* it, or else the cheapest
//! ties, and only then is the walk made without that limit (`Market::walk`).
//! The answers are those of a plain walk in every case, ties included (a
//! test checks every bid of several auctions against one), so plans are
//! unchanged. Recalls pay in the last phases, once prices settle: on the
//! dense 40,000-UAV instance, from ε ≈ 10⁻⁶·scale on, 60–99% of the bids are
//! answered so, against almost none before (where ε-sized raises lift a
//! UAV's recalled objects over its floor between its bids); so walks keep
//! `K` objects only in a phase after one in which a sixth of the tries were
//! answered, and one UAV in `SAMPLE` (8) tries in every phase.
//!
//! # The auction and its certificate
//! Bertsekas' forward auction in cost-minimising form, Gauss–Seidel, with ε
//! shrinking by [`SHRINK`] per phase down to `TARGET_GAP · scale / 2`: a UAV
//! without a position takes its cheapest, raising that position's price by
//! the gap to its second cheapest plus ε. With more UAVs than positions,
//! `k − n` interchangeable "stay idle" objects of cost 0 make the problem
//! square. At the end every UAV holds an object within ε of its cheapest over
//! all pairs, and the prices give a dual solution whose objective is within
//! `k · ε` of the total: the returned gap is computed from exact per-UAV
//! minima, and [`super::lap::duality_check`] re-checks it pair by pair.

mod index;
mod line;
mod market;
mod order;
mod points;
mod recall;
mod screen;
mod track;

use super::lap::{LapSolution, cost};
use super::{Instance, lap::LapError};
use crate::geometry::{Point, Total};
use index::*;
use line::*;
use market::*;
use order::*;
pub use points::point_auction;
use rayon::prelude::*;
use recall::*;
use screen::*;
use std::collections::BTreeSet;
pub(crate) use track::*;

/// The relative optimality gap the auction aims to prove.
pub const TARGET_GAP: f64 = 1e-10;
/// The factor by which ε shrinks per phase.
pub const SHRINK: f64 = 3.0;

const FREE: usize = usize::MAX;

/// The result of [`line_auction`].
#[derive(Clone, Debug, PartialEq)]
pub struct AuctionResult {
    /// The assignment (rows = positions, columns = UAVs) with dual prices.
    pub solution: LapSolution,
    /// Total minus the dual objective: an upper bound on total − optimum.
    pub gap: f64,
    /// Bids made.
    pub bids: usize,
}

/// Assigns UAVs to every position of `instance` at least total distance, to a
/// proven relative gap of about [`TARGET_GAP`].
///
/// Returns the matching with its prices and the proven gap. Complexity:
/// `O(bids · q)` where a best-position query `q` is `O(log n)` node visits
/// times the walk's width; the bids number a few per UAV per phase on
/// uniform instances, over `log_SHRINK(1/TARGET_GAP)` phases.
///
/// # Errors
/// [`LapError::TooFewColumns`] with fewer UAVs than positions.
///
/// # Panics
/// On a non-finite coordinate (prices would loop on NaN).
///
/// # Examples
/// ```
/// use cofre::plan::generate::{generate, GenerateParams};
/// use cofre::solvers::{Instance, lap, line_auction::line_auction};
/// let s = generate(&GenerateParams { width: 1000.0, height: 1000.0, sensing_range: 20.0,
///     uavs: None, seed: 3, safety_distance: 3.0, speed: 10.0, ..Default::default() }).unwrap();
/// let (positions, starts) = (s.positions(), s.starts());
/// let terrain = s.terrain();
/// let r = line_auction(&Instance { terrain: &terrain, starts: &starts, positions: &positions }).unwrap();
/// assert!(r.gap <= 1e-9 * r.solution.total);
/// // The same total as the dense solver, to the proven gap.
/// let targets: Vec<_> = positions.iter().map(|p| p.point).collect();
/// let dense = lap::assign(&targets, &starts, f64::INFINITY).unwrap();
/// assert!((r.solution.total - dense.total).abs() <= 1e-9 * dense.total);
/// ```
pub fn line_auction(instance: &Instance<'_>) -> Result<AuctionResult, LapError> {
    line_auction_within(instance, None)
}

/// [`line_auction`] with each UAV `i` allowed only the positions of index
/// range `within[i][l]` (`[lo, hi)`) on track `l` of [`tracks`] (and idle
/// objects): the least total over those pairs, to the same proven gap.
/// The restricted problem must have a complete assignment (or the auction
/// would raise prices forever).
pub(crate) fn line_auction_within(
    instance: &Instance<'_>,
    within: Option<&[Vec<(u32, u32)>]>,
) -> Result<AuctionResult, LapError> {
    auction(instance, within, false).map(|(result, _)| result)
}

/// [`line_auction_within`], checking every bid's answer against a plain
/// walk when `check` is set; with the counts of bids answered by recalls,
/// walks made again without their limit, and walks whose second value was
/// the limit.
fn auction(
    instance: &Instance<'_>,
    within: Option<&[Vec<(u32, u32)>]>,
    check: bool,
) -> Result<(AuctionResult, [usize; 3]), LapError> {
    auction_in_order(instance, within, check, uav_order(instance.starts))
}

/// [`auction`] with the market's UAVs in the order `original` (instance
/// indices; any order gives the same result, only the memory layout
/// differs).
fn auction_in_order(
    instance: &Instance<'_>,
    within: Option<&[Vec<(u32, u32)>]>,
    check: bool,
    original: Vec<u32>,
) -> Result<(AuctionResult, [usize; 3]), LapError> {
    let (tracks, leaves) = tracks(instance);
    let lines: Vec<Line> = tracks.into_iter().map(Line::new).collect();
    let points = instance.positions.iter().map(|p| p.point).collect();
    let lined = Lined {
        starts: instance.starts,
        points,
        lines,
        leaves,
    };
    auction_on_lines(lined, within, check, original, 1e-9)
}

/// What an auction runs on: the UAVs' starts, the positions' points, the
/// lines holding them, and each position's (line, leaf) places.
struct Lined<'a> {
    starts: &'a [Point],
    points: Vec<Point>,
    lines: Vec<Line>,
    leaves: Vec<Vec<(usize, usize)>>,
}

/// The auction of [`auction_in_order`] over any lines (a layout's edges,
/// or the strips of [`point_auction`]), its scale (from which ε starts and
/// to which the final ε is relative) at least `scale_floor`.
fn auction_on_lines(
    lined: Lined<'_>,
    within: Option<&[Vec<(u32, u32)>]>,
    check: bool,
    original: Vec<u32>,
    scale_floor: f64,
) -> Result<(AuctionResult, [usize; 3]), LapError> {
    let Lined {
        starts,
        points,
        lines,
        leaves,
    } = lined;
    let (n, k) = (points.len(), starts.len());
    if k < n {
        return Err(LapError::TooFewColumns {
            rows: n,
            columns: k,
        });
    }
    for p in starts {
        assert!(p.x.is_finite() && p.y.is_finite(), "non-finite start {p:?}");
    }
    let index = LineIndex::new(&lines);
    let mut place_start = Vec::with_capacity(n + 1);
    let mut places = Vec::with_capacity(n);
    place_start.push(0u32);
    for at in &leaves {
        places.extend(at.iter().map(|&(l, leaf)| (l as u32, leaf as u32)));
        place_start.push(u32::try_from(places.len()).expect("fewer than 2³² places"));
    }
    let mut first_bids = vec![0; k];
    for (i, &o) in original.iter().enumerate() {
        first_bids[o as usize] = i;
    }
    let mut market = Market {
        starts: original.iter().map(|&o| starts[o as usize]).collect(),
        original,
        first_bids,
        points,
        lines,
        index,
        place_start,
        places,
        price: vec![0.0; k],
        owner: vec![FREE; k],
        held: vec![FREE; k],
        idle: (n..k).map(|o| (Total(0.0), o as u32)).collect(),
        bids: 0,
        within,
    };
    // Per UAV of the instance, in its order, a value per UAV of the market.
    let by_instance = |values: Vec<f64>, market: &Market<'_>| {
        let mut out = vec![0.0; k];
        for (i, value) in values.into_iter().enumerate() {
            out[market.original[i] as usize] = value;
        }
        out
    };
    // Scale: the mean distance of a UAV to its nearest position.
    let scale = if k == 0 || n == 0 {
        1.0
    } else {
        // (Over the UAVs that may take some position: with a restriction,
        // the others can only stay idle. Each UAV's nearest in parallel,
        // summed in UAV order.)
        let nearest: Vec<f64> = (0..k)
            .into_par_iter()
            .map_init(Vec::new, |stack, i| {
                market.best::<1>(i, &[], stack, f64::INFINITY)[0].1
            })
            .collect();
        let (sum, count) = by_instance(nearest, &market)
            .into_iter()
            .filter(|m| m.is_finite())
            .fold((0.0, 0usize), |(s, c), m| (s + m, c + 1));
        (sum / count.max(1) as f64).max(scale_floor)
    };
    let final_epsilon = TARGET_GAP * scale / 2.0;
    let mut epsilon = scale * 2.0;
    let mut recall = Recall::new(k, check);
    loop {
        market.phase(epsilon, &mut recall);
        recall.close_phase();
        if epsilon <= final_epsilon {
            break;
        }
        epsilon = (epsilon / SHRINK).max(final_epsilon);
    }
    // Duals. Objects: u = −price; UAVs: v = exact least cost + price. Shift
    // so that the cheapest idle object (or, with none, nothing) sits at 0.
    let idle = market.cheapest_idle::<1>();
    let minima: Vec<f64> = (0..k)
        .into_par_iter()
        .map_init(Vec::new, |heap, i| {
            market.best::<1>(i, &idle, heap, f64::INFINITY)[0].1
        })
        .collect();
    let minima = by_instance(minima, &market);
    let floor = market.price[n..]
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let shift = if floor.is_finite() { floor } else { 0.0 };
    let mut column_of_row = vec![FREE; n];
    for (p, c) in column_of_row.iter_mut().enumerate() {
        *c = market.original[market.owner[p]] as usize;
    }
    let u: Vec<f64> = market.price[..n].iter().map(|p| shift - p).collect();
    let v: Vec<f64> = minima.iter().map(|m| m - shift).collect();
    let total: f64 = column_of_row
        .iter()
        .enumerate()
        .map(|(p, &i)| cost(market.points[p], starts[i]))
        .sum();
    // Square dual: Σ minima − Σ prices (idle objects cost 0).
    let dual = minima.iter().sum::<f64>() - market.price.iter().sum::<f64>();
    let result = AuctionResult {
        solution: LapSolution {
            column_of_row,
            u,
            v,
            total,
        },
        gap: (total - dual).max(0.0),
        bids: market.bids,
    };
    Ok((result, [recall.answered, recall.redone, recall.at_limit]))
}

#[cfg(test)]
mod tests;
