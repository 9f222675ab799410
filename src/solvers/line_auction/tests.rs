//! The auction against the dense solver and brute force, the line tree
//! and the screen against plain scans, and the orders that change nothing.

use super::*;
use crate::test_rng::splitmix;

/// A line of `count` positions at random arcs, as [`Line::new`] builds it.
fn line(count: usize, state: &mut u64) -> Line {
    let mut arcs: Vec<f64> = (0..count).map(|_| splitmix(state) * 1000.0).collect();
    arcs.sort_by(f64::total_cmp);
    Line::new(Track {
        start: Point::new(0.0, 0.0),
        dir: (1.0, 0.0),
        points: arcs.iter().map(|&a| Point::new(a, 0.0)).collect(),
        position: (0..count).collect(),
        arcs,
    })
}

/// A scenario of `count` squares of side 20 m, 50 m apart, r = 5 m, and
/// one UAV every 7 m over the box around them.
fn many_regions(count: usize) -> crate::plan::scenario::Scenario {
    let regions: Vec<String> = (0..count)
        .map(|i| {
            let (x, y) = ((i % 8) as f64 * 50.0, (i / 8) as f64 * 50.0);
            format!(
                r#"{{"id": "r{i}", "polygon": [[{x}, {y}], [{}, {y}], [{}, {}], [{x}, {}]]}}"#,
                x + 20.0,
                x + 20.0,
                y + 20.0,
                y + 20.0
            )
        })
        .collect();
    let (w, h) = (400.0, (count.div_ceil(8) as f64) * 50.0);
    let mut uavs = Vec::new();
    for gx in 0..(w / 7.0) as usize {
        for gy in 0..(h / 7.0) as usize {
            let id = uavs.len();
            uavs.push(format!(
                r#"{{"id": "u{id}", "x": {}, "y": {}}}"#,
                gx as f64 * 7.0 + 0.5,
                gy as f64 * 7.0 + 1.5
            ));
        }
    }
    let text = format!(
        r#"{{"regions": [{}], "area": {{"width": {w}, "height": {h}}}, "sensing_range": 5.0, "safety_distance": 3.0, "speed": 10.0, "uavs": [{}]}}"#,
        regions.join(", "),
        uavs.join(", ")
    );
    crate::plan::scenario::Scenario::new(
        crate::plan::scenario::ScenarioFile::from_json(&text).unwrap(),
    )
    .unwrap()
}

/// The line index reports every line holding a value below the limit
/// (checked position by position) and skips most of the others, for
/// UAVs on positions, inside regions and between them, as prices rise.
#[test]
fn line_index_keeps_every_line_that_could_answer() {
    let s = many_regions(40);
    let (positions, starts) = (s.positions(), s.starts());
    let terrain = s.terrain();
    let instance = Instance {
        terrain,
        starts: &starts,
        positions: &positions,
    };
    let (tracks, _) = tracks(&instance);
    let mut lines: Vec<Line> = tracks.into_iter().map(Line::new).collect();
    assert!(lines.len() >= INDEX_MIN, "{} lines", lines.len());
    let mut index = LineIndex::new(&lines);
    let mut state = 5;
    let (mut kept, mut tried) = (0, 0);
    for round in 0..6 {
        for (l, line) in lines.iter_mut().enumerate() {
            for leaf in 0..line.arcs.len() {
                if splitmix(&mut state) < 0.3 {
                    let p = line.prices[leaf] + splitmix(&mut state) * 4.0 * round as f64;
                    line.set(leaf, p);
                }
            }
            index.set(l, line.nodes[1].min[0]);
        }
        let uavs = starts
            .iter()
            .copied()
            .chain(positions.iter().map(|p| p.point));
        for u in uavs.step_by(3) {
            let least = |line: &Line| {
                (0..line.arcs.len())
                    .map(|j| cost(u, Point::new(line.xs[j], line.ys[j])) + line.prices[j])
                    .fold(f64::INFINITY, f64::min)
            };
            let cheapest = lines.iter().map(least).fold(f64::INFINITY, f64::min);
            let limit = cheapest + splitmix(&mut state) * 20.0;
            let mut near = vec![false; lines.len()];
            index.near(u, limit, |l| near[l] = true);
            for (l, line) in lines.iter().enumerate() {
                assert!(
                    near[l] || least(line) >= limit,
                    "line {l} skipped for {u:?}"
                );
            }
            kept += near.iter().filter(|&&n| n).count();
            tried += lines.len();
        }
    }
    assert!(kept * 4 < tried, "the index kept {kept} of {tried}");
}

/// Every bid's answer, from a recall, from a walk seeking values below
/// the recalled ones, or from one made again without that limit, is the
/// plain walk's (the check in [`Market::bid_for`]): with idle objects
/// (all of price 0 at first: ties), UAVs at one place and mirrored
/// across a diagonal, and UAVs exactly on positions (whose height from
/// the line is rounding, where bounds need their slack). Each way of
/// answering occurs.
#[test]
fn recalled_answers_are_the_walks() {
    use crate::plan::generate::{GenerateParams, generate};
    let mut counts = [0; 3];
    for (seed, extra) in [(1, 0), (2, 40), (3, 400)] {
        let s = generate(&GenerateParams {
            width: 1000.0,
            height: 1000.0,
            sensing_range: 5.0,
            seed,
            safety_distance: 2.0,
            speed: 10.0,
            ..Default::default()
        })
        .unwrap();
        let positions = s.positions();
        let mut starts = s.starts();
        let n = starts.len();
        for j in 0..extra {
            let p = starts[j % n];
            starts.push(if j % 2 == 0 { p } else { Point::new(p.y, p.x) });
        }
        for j in (0..n).step_by(5) {
            starts[j] = starts[(j + 1) % n];
        }
        for j in (2..n).step_by(7) {
            starts[j] = positions[(j * 13) % positions.len()].point;
        }
        let terrain = s.terrain();
        let instance = Instance {
            terrain,
            starts: &starts,
            positions: &positions,
        };
        let (checked, seen) = auction(&instance, None, true).unwrap();
        assert_eq!(checked, line_auction(&instance).unwrap(), "seed {seed}");
        // The market's order of UAVs changes nothing: in the instance's
        // order, or reversed, the same result and the same counts.
        let k = starts.len() as u32;
        for order in [(0..k).collect::<Vec<u32>>(), (0..k).rev().collect()] {
            let other = auction_in_order(&instance, None, false, order).unwrap();
            assert_eq!(other, (checked.clone(), seen), "seed {seed}");
        }
        assert!(checked.gap <= 1e-9 * checked.solution.total);
        for (c, s) in counts.iter_mut().zip(seen) {
            *c += s;
        }
    }
    let [answered, redone, at_limit] = counts;
    assert!(answered > 1000 && redone > 0 && at_limit > 0, "{counts:?}");
}

/// With many regions, the walks that skip far lines through the index
/// answer every bid as a walk over every line does (the check in
/// [`Market::bid_for`]), with idle UAVs, UAVs at one place and UAVs
/// exactly on positions.
#[test]
fn indexed_walks_are_the_walks_over_every_line() {
    let s = many_regions(24);
    let positions = s.positions();
    let mut starts = s.starts();
    let n = starts.len();
    for j in (0..n).step_by(9) {
        starts[j] = starts[(j + 1) % n];
    }
    for j in (4..n).step_by(11) {
        starts[j] = positions[(j * 7) % positions.len()].point;
    }
    let terrain = s.terrain();
    let instance = Instance {
        terrain,
        starts: &starts,
        positions: &positions,
    };
    assert!(tracks(&instance).0.len() >= INDEX_MIN);
    assert!(starts.len() > positions.len());
    let (checked, _) = auction(&instance, None, true).unwrap();
    assert_eq!(checked, line_auction(&instance).unwrap());
    assert!(checked.gap <= 1e-9 * checked.solution.total);
}

/// A node's lower bound is below every position's value under it, as
/// [`Market::best`] computes values, on a diagonal line (whose points
/// are off the line by rounding) and for UAVs exactly on positions
/// (whose height is rounding) as well as elsewhere.
#[test]
fn bounds_are_below_every_value() {
    let mut state = 11;
    let dir = (0.6, 0.8);
    let start = Point::new(3500.25, -1200.5);
    let count = 700;
    let mut arcs: Vec<f64> = (0..count).map(|_| splitmix(&mut state) * 3000.0).collect();
    arcs.sort_by(f64::total_cmp);
    let points: Vec<Point> = arcs
        .iter()
        .map(|&a| Point::new(start.x + a * dir.0, start.y + a * dir.1))
        .collect();
    let track = Track {
        start,
        dir,
        position: (0..count).collect(),
        points: points.clone(),
        arcs: Vec::new(),
    };
    // Arcs as `tracks` measures them.
    let arcs = points.iter().map(|&p| track.frame(p).0).collect();
    let mut line = Line::new(Track { arcs, ..track });
    for leaf in 0..count {
        line.set(leaf, splitmix(&mut state) * 0.5);
    }
    let mut uavs: Vec<Point> = points.iter().step_by(3).copied().collect();
    uavs.extend((0..200).map(|_| {
        let (a, off) = (
            splitmix(&mut state) * 3000.0,
            splitmix(&mut state) * 40.0 - 20.0,
        );
        Point::new(
            start.x + a * dir.0 - off * dir.1,
            start.y + a * dir.1 + off * dir.0,
        )
    }));
    for u in uavs {
        let (ox, oy) = (u.x - line.start.x, u.y - line.start.y);
        let (s, h) = (
            ox * line.dir.0 + oy * line.dir.1,
            (ox * line.dir.1 - oy * line.dir.0).abs(),
        );
        for node in 1..2 * line.size {
            let (lo, hi) = line.span(node);
            if lo >= count {
                continue;
            }
            let least = (lo..=hi)
                .map(|j| cost(u, Point::new(line.xs[j], line.ys[j])) + line.prices[j])
                .fold(f64::INFINITY, f64::min);
            let (_, lower) = line.bound(node, s, h);
            assert!(lower <= least, "UAV {u:?}, node {node}: {lower} > {least}");
        }
    }
}

/// [`may_beat`] keeps every position whose value is below the limit,
/// at limits just above a value (the next float up), at every scale
/// from 10⁻¹⁶⁰ m to 10¹⁴⁰ m, with UAVs on positions and prices of 0, and
/// with an infinite limit; and it drops most of those clearly above.
#[test]
fn may_beat_keeps_every_value_below_the_limit() {
    let mut state = 3;
    let (mut dropped, mut above) = (0, 0);
    for round in 0..4000 {
        let scale = 10f64.powi((round % 31) * 10 - 160);
        let count = 1 + round as usize % 64;
        let mut coordinate = || (splitmix(&mut state) - 0.5) * scale;
        let u = Point::new(coordinate(), coordinate());
        let mut xs: Vec<f64> = (0..count).map(|_| coordinate()).collect();
        let mut ys: Vec<f64> = (0..count).map(|_| coordinate()).collect();
        if round % 3 == 0 {
            ys[0] = u.y;
        }
        let mut prices: Vec<f64> = (0..count)
            .map(|j| {
                if j % 4 == 0 {
                    0.0
                } else {
                    splitmix(&mut state) * scale
                }
            })
            .collect();
        if round % 5 == 0 {
            (xs[0], ys[0], prices[0]) = (u.x, u.y, 0.0);
        }
        let values: Vec<f64> = (0..count)
            .map(|j| cost(u, Point::new(xs[j], ys[j])) + prices[j])
            .collect();
        let pick = values[round as usize % count];
        for limit in [
            pick.next_up(),
            pick,
            pick * 1.5 + scale * 1e-3,
            f64::INFINITY,
        ] {
            let may = may_beat(u, &xs, &ys, &prices, limit);
            for (j, &v) in values.iter().enumerate() {
                let kept = may >> j & 1 == 1;
                assert!(kept || v >= limit, "round {round}: {v} < {limit} dropped");
                if v >= limit * (1.0 + 1e-6) {
                    above += 1;
                    dropped += usize::from(!kept);
                }
            }
            assert_eq!(
                may.checked_shr(count as u32).unwrap_or(0),
                0,
                "bits past the bucket"
            );
        }
    }
    assert!(dropped * 10 > above * 9, "dropped {dropped} of {above}");
}

/// The AVX screen gives the portable one's mask, bit for bit (where
/// the processor has AVX), on every bucket length and on positions at,
/// just inside and just outside the reach.
#[test]
#[cfg(target_arch = "x86_64")]
fn may_beat_with_avx_is_the_portable_mask() {
    if !std::arch::is_x86_feature_detected!("avx") {
        return;
    }
    let mut state = 9;
    for round in 0..3000 {
        let count = 1 + round % 64;
        let u = Point::new(splitmix(&mut state) * 100.0, splitmix(&mut state) * 100.0);
        let xs: Vec<f64> = (0..count).map(|_| splitmix(&mut state) * 100.0).collect();
        let ys: Vec<f64> = (0..count).map(|_| splitmix(&mut state) * 100.0).collect();
        let mut prices: Vec<f64> = (0..count).map(|_| splitmix(&mut state) * 50.0).collect();
        // A reach some positions meet exactly, or miss by one float.
        let j = round % count;
        let reach = Point::new(xs[j], ys[j]).distance_squared(u).sqrt() + prices[j];
        if round % 3 == 1 {
            prices[j] = prices[j].next_up();
        }
        for reach in [reach, reach.next_down(), reach * 0.5, f64::INFINITY] {
            // SAFETY: AVX is present (checked above).
            let avx = unsafe { may_beat_avx(u, &xs, &ys, &prices, reach) };
            let portable = may_beat_portable(u, &xs, &ys, &prices, reach);
            assert_eq!(avx, portable, "round {round}, reach {reach}");
        }
    }
}

/// `set` stops early (a raised price that was no bucket minimum; a node
/// whose minima do not change): after thousands of raises, as an auction
/// makes them, every node's minima are still those of its prices.
#[test]
fn minima_stay_exact_under_raises() {
    let mut state = 7;
    for count in [1, 63, 64, 65, 300, 1000] {
        let mut line = line(count, &mut state);
        for step in 0..4000 {
            let leaf = (splitmix(&mut state) * count as f64) as usize % count;
            // Small raises often (prices ε apart), large ones now and then.
            let raise = if step % 7 == 0 { 50.0 } else { 1e-3 } * splitmix(&mut state);
            line.set(leaf, line.prices[leaf] + raise);
        }
        let fresh = line.minima();
        for (node, want) in fresh.iter().enumerate().skip(1) {
            assert_eq!(&line.nodes[node].min, want, "count {count}, node {node}");
        }
    }
}
