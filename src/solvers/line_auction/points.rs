//! Positions anywhere in the plane: the auction over lines found in them,
//! and strips.
//!
//! The auction asks for its positions on lines, as a layout's are, and
//! its bounds hold just as well for positions *near* a line: a position
//! within `width` of a line is at least `max(h − width, 0)` below a UAV at
//! height `h` above the line, so the walk's bound `√(h′² + gap²)` with
//! `h′ = max(h − width, 0)` is still a lower bound on its cost. Every step
//! of the module's proof holds, and the leaves are priced from the real
//! coordinates, so the answers are exact, as on a layout's edges, however
//! the points are grouped: the grouping decides the speed only.
//!
//! # Found lines, then strips
//! Points that come from a layout (`cofre positions`, the paper's
//! diagonals) lie on a few lines: each point's nearest neighbour gives a
//! direction and an offset, and points that agree on both (rounded) form a
//! *found line*, whose width is the distance of its farthest point from it
//! (some 10⁻¹³ m on a layout's edge, so the walk is as tight as there).
//! The rest are cut into horizontal *strips*: sorted by `y` (ties by
//! index), every [`STRIP`] consecutive points form one line along `x`
//! through the middle of their `y` range, whose width is half that range.
//! Widths are rounded up by `10⁻¹²` of the line's coordinates, above the
//! rounding of the offsets. Points on a horizontal line make strips of
//! width 0; on a vertical one, strips whose positions share one arc, each
//! bounded by its box in the line index.
//!
//! # The scale
//! The auction starts ε at twice its *scale*, the mean distance of a UAV
//! to its nearest position, and ends at 10⁻¹⁰ of it. Points may sit on
//! each other (a fleet that is already in place, ties on a grid): the mean
//! is then about 0, ε would start far below the price differences that
//! settle a tie (a price war of billions of bids) and end below the
//! rounding of the prices (raises of ε would change nothing, and bidding
//! would not end). So here the scale is at least 10⁻³ of the diagonal of
//! the box around every point: ε starts within a few phases of the costs'
//! range, and its final value, 5·10⁻¹⁴ of that diagonal or more, is some
//! 200 units in the last place of the largest cost.

use super::*;

/// Points per strip: sixteen leaf buckets (on the paper's geometry at
/// 5,000 points, 0.78 s against 1.07 s with four and 1.10 s with one strip
/// for all; `cargo bench --bench optimal -- points`).
pub(super) const STRIP: usize = 16 * BUCKET;

/// Assigns the UAVs starting at `starts` to every point of `targets` at
/// least total distance, to a proven relative gap of about [`TARGET_GAP`],
/// for points anywhere in the plane: [`line_auction`] over strips of the
/// targets (module docs), without a cost matrix.
///
/// Returns the matching (`column_of_row[t]` is the UAV serving target
/// `t`), its dual prices and the proven gap. Memory is `O(n + k)`; time as
/// [`line_auction`]'s, with walks a little wider where strips are wide.
///
/// # Errors
/// [`LapError::TooFewColumns`] with fewer starts than targets.
///
/// # Panics
/// On a non-finite coordinate.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::solvers::{lap, line_auction::point_auction};
/// let targets = [Point::new(0.0, 0.0), Point::new(10.0, 3.0), Point::new(-4.0, 7.5)];
/// let starts = [Point::new(9.0, 4.0), Point::new(1.0, 1.0), Point::new(50.0, 50.0), Point::new(-4.0, 8.0)];
/// let r = point_auction(&starts, &targets).unwrap();
/// assert_eq!(r.solution.column_of_row, vec![1, 0, 3]);
/// let dense = lap::assign(&targets, &starts, f64::INFINITY).unwrap();
/// assert!((r.solution.total - dense.total).abs() <= 1e-9 * dense.total);
/// ```
pub fn point_auction(starts: &[Point], targets: &[Point]) -> Result<AuctionResult, LapError> {
    for p in targets {
        assert!(
            p.x.is_finite() && p.y.is_finite(),
            "non-finite target {p:?}"
        );
    }
    let (lines, leaves) = lines_of(targets);
    let lined = Lined {
        starts,
        points: targets.to_vec(),
        lines,
        leaves,
    };
    // The scale: at least 10⁻³ of the points' extent (see the module docs).
    let (lo, hi) = bounds(starts.iter().chain(targets));
    let extent = if lo.0 <= hi.0 {
        (hi.0 - lo.0).hypot(hi.1 - lo.1)
    } else {
        0.0
    };
    let floor = (1e-3 * extent).max(1e-9);
    auction_on_lines(lined, None, false, uav_order(starts), floor).map(|(result, _)| result)
}

/// Fewest points a found line must hold to be one (fewer go to strips).
const MIN_FOUND: usize = BUCKET;

/// The lines of `points`: those found ([`found_lines`]), then strips of the
/// rest; with each point's one (line, leaf) place.
pub(super) fn lines_of(points: &[Point]) -> (Vec<Line>, Vec<Vec<(usize, usize)>>) {
    let (mut lines, rest) = found_lines(points);
    let mut leaves = vec![Vec::new(); points.len()];
    for (l, line) in lines.iter().enumerate() {
        for (leaf, &p) in line.position.iter().enumerate() {
            leaves[p].push((l, leaf));
        }
    }
    let (strips, _) = strips(points, &rest);
    for line in strips {
        let l = lines.len();
        for (leaf, &p) in line.position.iter().enumerate() {
            leaves[p].push((l, leaf));
        }
        lines.push(line);
    }
    (lines, leaves)
}

/// Lines through many of the points, found from each point's nearest
/// neighbour: the direction to it and the line's offset from the origin,
/// rounded (10⁻⁷ rad, 10⁻⁷ of the points' extent), group the points; a
/// group of at least [`MIN_FOUND`] is a line along its first pair's
/// direction, whose width is the farthest of its points from it (exact
/// whatever the grouping: a poor one only widens lines). Returns them and
/// the points left over. Positions of a layout's edges are found as their
/// edges (a point where edges meet on one of them).
fn found_lines(points: &[Point]) -> (Vec<Line>, Vec<usize>) {
    let all: Vec<usize> = (0..points.len()).collect();
    let Some(nearest) = nearest_neighbours(points) else {
        return (Vec::new(), all);
    };
    let (lo, hi) = bounds(points);
    let extent = (hi.0 - lo.0).hypot(hi.1 - lo.1).max(1e-300);
    let mut groups: std::collections::HashMap<(i64, i64), Vec<usize>> =
        std::collections::HashMap::new();
    let mut rest = Vec::new();
    for (i, &j) in nearest.iter().enumerate() {
        let (a, b) = (points[i], points[j]);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let length = dx.hypot(dy);
        if length == 0.0 || !length.is_finite() {
            rest.push(i);
            continue;
        }
        // The direction as an angle in [0, π), the offset along its normal.
        let mut angle = dy.atan2(dx);
        if angle < 0.0 {
            angle += std::f64::consts::PI;
        }
        if angle >= std::f64::consts::PI {
            angle -= std::f64::consts::PI;
        }
        let (c, s) = (angle.cos(), angle.sin());
        let offset = (a.x - lo.0) * s - (a.y - lo.1) * c;
        let key = (
            (angle * 1e7).round() as i64,
            (offset / extent * 1e7).round() as i64,
        );
        groups.entry(key).or_default().push(i);
    }
    let mut keys: Vec<(i64, i64)> = groups.keys().copied().collect();
    keys.sort_unstable();
    let mut lines = Vec::new();
    for key in keys {
        let members = &groups[&key];
        if members.len() < MIN_FOUND {
            rest.extend_from_slice(members);
            continue;
        }
        let start = points[members[0]];
        let towards = points[nearest[members[0]]];
        let length = start.distance(towards);
        let dir = (
            (towards.x - start.x) / length,
            (towards.y - start.y) / length,
        );
        let frame = |p: Point| {
            let (ox, oy) = (p.x - start.x, p.y - start.y);
            (ox * dir.0 + oy * dir.1, (ox * dir.1 - oy * dir.0).abs())
        };
        let mut entries: Vec<(f64, usize)> =
            members.iter().map(|&p| (frame(points[p]).0, p)).collect();
        entries.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let far = members
            .iter()
            .map(|&p| frame(points[p]).1)
            .fold(0.0, f64::max);
        let magnitude =
            start.x.abs() + start.y.abs() + entries.iter().fold(0.0f64, |m, e| m.max(e.0.abs()));
        let track = Track {
            start,
            dir,
            arcs: entries.iter().map(|e| e.0).collect(),
            position: entries.iter().map(|e| e.1).collect(),
            points: entries.iter().map(|e| points[e.1]).collect(),
        };
        let mut line = Line::new(track);
        line.width = far + 1e-12 * magnitude;
        lines.push(line);
    }
    rest.sort_unstable();
    (lines, rest)
}

/// Each point's nearest other point (the lowest index among equals), by a
/// grid of about one point per cell; `None` for fewer than two points or
/// a box of no area in either direction (points on one axis-parallel line:
/// the strips take them as they are).
fn nearest_neighbours(points: &[Point]) -> Option<Vec<usize>> {
    let n = points.len();
    if n < 2 {
        return None;
    }
    let (lo, hi) = bounds(points);
    let (w, h) = (hi.0 - lo.0, hi.1 - lo.1);
    if !(w > 0.0 && h > 0.0) {
        return None;
    }
    let cell = (w * h / n as f64).sqrt().max(w.max(h) / 4096.0);
    let (cols, rows) = (
        ((w / cell) as usize + 1).min(4096),
        ((h / cell) as usize + 1).min(4096),
    );
    let at = |p: Point| {
        (
            (((p.x - lo.0) / cell) as usize).min(cols - 1),
            (((p.y - lo.1) / cell) as usize).min(rows - 1),
        )
    };
    // Points by cell (counting sort).
    let mut start = vec![0usize; cols * rows + 1];
    for &p in points {
        let (cx, cy) = at(p);
        start[cy * cols + cx + 1] += 1;
    }
    for c in 0..cols * rows {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut members = vec![0usize; n];
    for (i, &p) in points.iter().enumerate() {
        let (cx, cy) = at(p);
        members[fill[cy * cols + cx]] = i;
        fill[cy * cols + cx] += 1;
    }
    Some(
        (0..n)
            .map(|i| {
                let p = points[i];
                let (cx, cy) = at(p);
                let mut best = (f64::INFINITY, usize::MAX);
                let mut ring = 0usize;
                loop {
                    // Every point outside rings 0..=ring is farther than
                    // `ring · cell` from p.
                    let (x0, x1) = (cx.saturating_sub(ring), (cx + ring).min(cols - 1));
                    let (y0, y1) = (cy.saturating_sub(ring), (cy + ring).min(rows - 1));
                    for y in y0..=y1 {
                        for x in x0..=x1 {
                            if ring > 0 && x != x0 && x != x1 && y != y0 && y != y1 {
                                continue;
                            }
                            let c = y * cols + x;
                            for &j in &members[start[c]..start[c + 1]] {
                                if j != i {
                                    let d = p.distance_squared(points[j]);
                                    if (d, j) < best {
                                        best = (d, j);
                                    }
                                }
                            }
                        }
                    }
                    let covered = ring as f64 * cell;
                    if best.1 != usize::MAX && best.0 <= covered * covered {
                        break;
                    }
                    if x0 == 0 && y0 == 0 && x1 == cols - 1 && y1 == rows - 1 {
                        break;
                    }
                    ring += 1;
                }
                best.1
            })
            .collect(),
    )
}

/// The strips (module docs) of the points `chosen` as lines, and each
/// point's one (line, leaf) place.
pub(super) fn strips(points: &[Point], chosen: &[usize]) -> (Vec<Line>, Vec<Vec<(usize, usize)>>) {
    let mut by_y: Vec<usize> = chosen.to_vec();
    by_y.sort_by(|&a, &b| points[a].y.total_cmp(&points[b].y).then(a.cmp(&b)));
    let mut leaves = vec![Vec::new(); points.len()];
    let mut lines = Vec::with_capacity(points.len().div_ceil(STRIP));
    for chunk in by_y.chunks(STRIP) {
        let mut members = chunk.to_vec();
        members.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x).then(a.cmp(&b)));
        let (lo, hi) = (points[chunk[0]].y, points[chunk[chunk.len() - 1]].y);
        let middle = lo + (hi - lo) / 2.0;
        let width = (hi - lo) / 2.0 + 1e-12 * (lo.abs() + hi.abs());
        let track = Track {
            start: Point::new(0.0, middle),
            dir: (1.0, 0.0),
            arcs: members.iter().map(|&p| points[p].x).collect(),
            position: members.clone(),
            points: members.iter().map(|&p| points[p]).collect(),
        };
        let mut line = Line::new(track);
        line.width = width;
        let l = lines.len();
        for (leaf, &p) in members.iter().enumerate() {
            leaves[p].push((l, leaf));
        }
        lines.push(line);
    }
    (lines, leaves)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solvers::lap::{assign, duality_check};
    use crate::test_rng::splitmix;

    fn random_points(rng: &mut u64, count: usize, side: f64) -> Vec<Point> {
        (0..count)
            .map(|_| Point::new(splitmix(rng) * side, splitmix(rng) * side))
            .collect()
    }

    /// Against the dense solver on random points, on points of a few
    /// distinct values (ties), on vertical and horizontal lines, and on
    /// one target: the same total to the proven gap, and a pair-by-pair
    /// duality check of the auction's own prices.
    #[test]
    fn point_auction_matches_the_dense_optimum() {
        let mut rng = 7u64;
        let mut cases: Vec<(Vec<Point>, Vec<Point>)> = Vec::new();
        for &(n, k) in &[(1, 1), (1, 9), (40, 40), (300, 300), (300, 420), (700, 800)] {
            cases.push((
                random_points(&mut rng, n, 1000.0),
                random_points(&mut rng, k, 1000.0),
            ));
        }
        // Ties: coordinates on a coarse grid, duplicates included.
        let coarse = |rng: &mut u64, count: usize| -> Vec<Point> {
            (0..count)
                .map(|_| {
                    let (x, y) = ((splitmix(rng) * 5.0).floor(), (splitmix(rng) * 5.0).floor());
                    Point::new(x * 10.0, y * 10.0)
                })
                .collect()
        };
        cases.push((coarse(&mut rng, 300), coarse(&mut rng, 330)));
        // A vertical line of targets (one arc for a whole strip), and a
        // horizontal one (strips of width 0).
        let vertical: Vec<Point> = (0..600).map(|i| Point::new(50.0, i as f64 * 0.7)).collect();
        let horizontal: Vec<Point> = (0..600)
            .map(|i| Point::new(i as f64 * 0.7, -20.0))
            .collect();
        cases.push((vertical, random_points(&mut rng, 650, 500.0)));
        cases.push((horizontal, random_points(&mut rng, 600, 500.0)));
        for (targets, starts) in cases {
            let r = point_auction(&starts, &targets).unwrap();
            let dense = assign(&targets, &starts, f64::INFINITY).unwrap();
            let tolerance = 1e-9 * dense.total.max(1.0);
            assert!(
                (r.solution.total - dense.total).abs() <= tolerance,
                "{} targets: auction {} dense {}",
                targets.len(),
                r.solution.total,
                dense.total
            );
            let mut served = r.solution.column_of_row.clone();
            served.sort_unstable();
            served.dedup();
            assert_eq!(served.len(), targets.len(), "each UAV serves one target");
            // (The gap is proven against ε-scaled prices: `k·ε`, ε about
            // 10⁻¹⁰ of the mean distance to the nearest target.)
            let bound = 1e-9 * r.solution.total.max(1.0) * starts.len() as f64;
            assert!(r.gap <= bound, "gap {} above {bound}", r.gap);
            assert!(duality_check(&targets, &starts, &r.solution).proves_optimal(1e-9));
        }
    }

    #[test]
    fn too_few_starts_is_an_error() {
        let targets = [Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
        assert_eq!(
            point_auction(&[Point::new(0.0, 0.0)], &targets),
            Err(LapError::TooFewColumns {
                rows: 2,
                columns: 1
            })
        );
    }

    /// The paper's diagonals are found as two lines (a point where they
    /// cross on one of them), of a width of rounding.
    #[test]
    fn layout_positions_are_found_as_their_lines() {
        let t: Vec<f64> = (0..500).map(|i| i as f64 * 1000.0 / 499.0).collect();
        let mut points: Vec<Point> = t.iter().map(|&v| Point::new(v, v)).collect();
        points.extend(t.iter().map(|&v| Point::new(v, 1000.0 - v)));
        let (found, rest) = found_lines(&points);
        assert_eq!(found.len(), 2, "{} lines, {} left", found.len(), rest.len());
        assert!(rest.len() < 10, "{} left over", rest.len());
        for line in &found {
            assert!(line.width < 1e-6, "width {}", line.width);
        }
        let (lines, leaves) = lines_of(&points);
        assert!(leaves.iter().all(|at| at.len() == 1));
        assert_eq!(
            lines.iter().map(|l| l.position.len()).sum::<usize>(),
            points.len()
        );
    }

    #[test]
    fn strips_hold_their_points_within_their_width() {
        let mut rng = 3u64;
        let points = random_points(&mut rng, 1000, 1e6);
        let (lines, leaves) = strips(&points, &(0..points.len()).collect::<Vec<_>>());
        assert_eq!(lines.len(), 1000usize.div_ceil(STRIP));
        for (p, at) in leaves.iter().enumerate() {
            assert_eq!(at.len(), 1);
            let line = &lines[at[0].0];
            assert_eq!(line.position[at[0].1], p);
            assert!((points[p].y - line.start.y).abs() <= line.width);
        }
    }
}
