//! Min-max movement: the least possible longest move (with same-speed
//! flight, the time until the barrier stands — the paper's §VI asks for it),
//! then the least total among assignments with that longest move.
//!
//! The threshold `λ*` is the smallest pair cost at which a matching filling
//! every position exists using only pairs of cost at most `λ*`; it is found
//! by binary search over the sorted distinct pair costs, each probe a
//! Hopcroft–Karp maximum matching. Then [`super::lap::assign`] finds the
//! minimum total with the cap `λ*`. Unlike `optimal`, the result may cross;
//! the plan reports crossings honestly.
//!
//! # Mixed speeds: the time to form
//! With a speed per UAV, [`makespan`] does the same over flight times
//! `t = d / v` (the UAV's own speed): the least possible time until the
//! last UAV arrives (the barrier stands), then the least total *distance*
//! among the assignments that meet it. The probe at a threshold `T` keeps
//! the pairs with `d / v ≤ T`, computed exactly as the candidate times are,
//! so the threshold found is one of them and the capped assignment uses the
//! same pairs. With one speed for all, `t` is a monotone function of `d`
//! and [`makespan`] is [`bottleneck`] (it calls it: the same assignment to
//! the bit).

use super::lap::{LapError, assign, cost};
use super::{Assignment, Instance};
use crate::geometry::Point;
use std::collections::VecDeque;

/// Whether every row can be matched using only pairs of cost at most
/// `threshold` (Hopcroft–Karp, `O(E·√V)`; edges are enumerated on the fly).
pub fn complete_matching_exists(rows: &[Point], columns: &[Point], threshold: f64) -> bool {
    matching_within(rows.len(), columns.len(), threshold, &|r, c| {
        cost(rows[r], columns[c])
    })
}

/// Whether every row `0..n` can be matched to a distinct column `0..m`
/// using only pairs with `weight(r, c) ≤ threshold`.
fn matching_within(
    n: usize,
    m: usize,
    threshold: f64,
    weight: &(dyn Fn(usize, usize) -> f64 + Sync),
) -> bool {
    let adjacency: Vec<Vec<u32>> = (0..n)
        .map(|r| {
            (0..m)
                .filter(|&c| weight(r, c) <= threshold)
                .map(|c| c as u32)
                .collect()
        })
        .collect();
    hopcroft_karp(&adjacency, m) == n
}

/// The size of a maximum matching of a bipartite graph given as row adjacency.
fn hopcroft_karp(adjacency: &[Vec<u32>], columns: usize) -> usize {
    const FREE: usize = usize::MAX;
    let n = adjacency.len();
    let mut row_match = vec![FREE; n];
    let mut col_match = vec![FREE; columns];
    let mut dist = vec![0usize; n];
    let mut matched = 0;
    loop {
        // BFS layers from the free rows.
        let mut queue = VecDeque::new();
        for r in 0..n {
            if row_match[r] == FREE {
                dist[r] = 0;
                queue.push_back(r);
            } else {
                dist[r] = usize::MAX;
            }
        }
        let mut found = false;
        while let Some(r) = queue.pop_front() {
            for &c in &adjacency[r] {
                let owner = col_match[c as usize];
                if owner == FREE {
                    found = true;
                } else if dist[owner] == usize::MAX {
                    dist[owner] = dist[r] + 1;
                    queue.push_back(owner);
                }
            }
        }
        if !found {
            return matched;
        }
        // DFS along the layers (iterative, with per-row edge cursors).
        let mut cursor = vec![0usize; n];
        for root in 0..n {
            if row_match[root] != FREE {
                continue;
            }
            let mut stack = vec![root];
            while let Some(&r) = stack.last() {
                if cursor[r] == adjacency[r].len() {
                    dist[r] = usize::MAX;
                    stack.pop();
                    continue;
                }
                let c = adjacency[r][cursor[r]] as usize;
                cursor[r] += 1;
                let owner = col_match[c];
                if owner == FREE {
                    // Augment along the stack.
                    let mut col = c;
                    for &row in stack.iter().rev() {
                        let previous = row_match[row];
                        row_match[row] = col;
                        col_match[col] = row;
                        col = previous;
                    }
                    matched += 1;
                    break;
                } else if dist[owner] == dist[r] + 1 {
                    stack.push(owner);
                }
            }
        }
    }
}

/// Solves min-max movement, then min total at that maximum.
///
/// Returns an assignment filling every position whose longest move is the
/// least possible, and whose total is the least among those. Complexity:
/// `O(n·k·log(n·k))` to sort the pair costs, `O(log(n·k))` Hopcroft–Karp
/// probes of `O(n·k·√(n+k))` each, and one capped assignment.
///
/// # Errors
/// [`LapError::TooFewColumns`] for fewer UAVs than positions.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::barrier::potential_positions::potential_positions;
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::{bottleneck, Instance};
/// let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
/// let positions = potential_positions(&terrain, 80.0, 3.0);
/// let starts = [Point::new(60.0, 90.0), Point::new(95.0, 40.0), Point::new(40.0, 5.0), Point::new(10.0, 50.0)];
/// let a = bottleneck(&Instance { terrain: &terrain, starts: &starts, positions: &positions }).unwrap();
/// assert_eq!(a.fates.len(), 4);
/// ```
pub fn bottleneck(instance: &Instance<'_>) -> Result<Assignment, LapError> {
    let rows: Vec<Point> = instance.positions.iter().map(|p| p.point).collect();
    let column_of_row = bottleneck_points(&rows, instance.starts)?;
    Ok(Assignment::from_hosts(
        &column_of_row,
        instance.starts.len(),
    ))
}

/// [`bottleneck`] on bare points: the column (start) serving each row
/// (target).
fn bottleneck_points(rows: &[Point], columns: &[Point]) -> Result<Vec<usize>, LapError> {
    if columns.len() < rows.len() {
        return Err(LapError::TooFewColumns {
            rows: rows.len(),
            columns: columns.len(),
        });
    }
    let threshold = least_threshold(rows.len(), columns.len(), &|r, c| cost(rows[r], columns[c]));
    Ok(assign(rows, columns, threshold)?.column_of_row)
}

/// The least pair weight `w` such that every row `0..n` can be matched to
/// a distinct column `0..m` using only pairs of weight at most `w`: binary
/// search over the sorted distinct weights, a Hopcroft–Karp probe each (0
/// with no pair).
fn least_threshold(n: usize, m: usize, weight: &(dyn Fn(usize, usize) -> f64 + Sync)) -> f64 {
    let mut weights: Vec<f64> = (0..n)
        .flat_map(|r| (0..m).map(move |c| (r, c)))
        .map(|(r, c)| weight(r, c))
        .collect();
    weights.sort_unstable_by(f64::total_cmp);
    weights.dedup();
    // The smallest index whose weight admits a complete matching.
    let (mut lo, mut hi) = (0usize, weights.len().saturating_sub(1));
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if matching_within(n, m, weights[mid], weight) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    weights.get(lo).copied().unwrap_or(0.0)
}

/// Solves the time to form for a fleet of mixed speeds: the least possible
/// time until the last UAV arrives, flying straight at its own speed
/// (`speeds[j]` for UAV `j`, m/s), then the least total distance among the
/// assignments that meet it.
///
/// Returns an assignment filling every position. With one speed for every
/// UAV it is [`bottleneck`]'s assignment exactly (see the module docs).
/// Complexity as [`bottleneck`].
///
/// # Errors
/// [`LapError::TooFewColumns`] for fewer UAVs than positions.
///
/// # Panics
/// When `speeds` does not have one positive speed per UAV.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::barrier::potential_positions::potential_positions;
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::{bottleneck::makespan, Fate, Instance};
/// let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
/// // r > D: two positions, the corners (100, 0) and (100, 100).
/// let positions = potential_positions(&terrain, 200.0, 0.0);
/// // A slow UAV near (100, 0) and a fast one far away.
/// let starts = [Point::new(90.0, 10.0), Point::new(0.0, 50.0), Point::new(95.0, 60.0)];
/// let a = makespan(&Instance { terrain: &terrain, starts: &starts, positions: &positions }, &[1.0, 50.0, 1.0]).unwrap();
/// // The fast UAV takes the far corner; the nearer slow one the other corner.
/// assert_eq!(a.fates[1], Fate::Serves(1));
/// assert_eq!(a.fates[0], Fate::Serves(0));
/// assert_eq!(a.fates[2], Fate::Idle);
/// ```
pub fn makespan(instance: &Instance<'_>, speeds: &[f64]) -> Result<Assignment, LapError> {
    let rows: Vec<Point> = instance.positions.iter().map(|p| p.point).collect();
    let column_of_row = makespan_points(&rows, instance.starts, speeds)?;
    Ok(Assignment::from_hosts(
        &column_of_row,
        instance.starts.len(),
    ))
}

/// [`makespan`] on bare points: the start serving each target (`rows`
/// the targets, `columns` the starts, `speeds[j]` start `j`'s speed), by
/// the same dense search (`O(n·k)` memory).
///
/// # Errors
/// [`LapError::TooFewColumns`] for fewer starts than targets.
///
/// # Panics
/// When `speeds` does not have one positive speed per start.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::solvers::bottleneck::makespan_points;
/// let targets = [Point::new(100.0, 0.0), Point::new(100.0, 100.0)];
/// let starts = [Point::new(90.0, 10.0), Point::new(0.0, 50.0), Point::new(95.0, 60.0)];
/// assert_eq!(makespan_points(&targets, &starts, &[1.0, 50.0, 1.0]).unwrap(), vec![0, 1]);
/// ```
pub fn makespan_points(
    rows: &[Point],
    columns: &[Point],
    speeds: &[f64],
) -> Result<Vec<usize>, LapError> {
    assert_eq!(speeds.len(), columns.len(), "one speed per UAV");
    assert!(
        speeds.iter().all(|v| v.is_finite() && *v > 0.0),
        "speeds must be positive"
    );
    if speeds.windows(2).all(|w| w[0] == w[1]) {
        return bottleneck_points(rows, columns);
    }
    let (n, m) = (rows.len(), columns.len());
    if m < n {
        return Err(LapError::TooFewColumns {
            rows: n,
            columns: m,
        });
    }
    let time = |r: usize, c: usize| cost(rows[r], columns[c]) / speeds[c];
    let threshold = least_threshold(n, m, &time);
    let capped: Vec<f64> = (0..n)
        .flat_map(|r| (0..m).map(move |c| (r, c)))
        .map(|(r, c)| {
            if time(r, c) <= threshold {
                cost(rows[r], columns[c])
            } else {
                f64::INFINITY
            }
        })
        .collect();
    super::lap::assign_costs(n, m, |r, c| capped[r * m + c])
}
