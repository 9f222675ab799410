//! The solvers against independent methods: brute force over every
//! assignment, the paper's ILP, and each other; and the degenerate layouts
//! where ties and shared lines decide what "collision-free" can mean.

use cofre::barrier::potential_positions::{PotentialPosition, potential_positions};
use cofre::barrier::{Terrain, layout::LayoutKind, region};

/// A `w × h` rectangle with the paper's layout, as these tests use it.
#[derive(Clone, Copy, Debug)]
struct Region {
    width: f64,
    height: f64,
}

impl Region {
    fn new(width: f64, height: f64) -> Region {
        Region { width, height }
    }
    fn terrain(self) -> Terrain {
        Terrain::single(
            region::Region::new(self.width, self.height),
            LayoutKind::Diagonals,
        )
        .unwrap()
    }
    fn diagonal_length(self) -> f64 {
        self.width.hypot(self.height)
    }
}
use crate::common::Rng;
use cofre::geometry::{Point, Segment, SegmentRelation, point_on_segment, segment_relation};
use cofre::solvers::{Assignment, Fate, Instance, bottleneck, greedy_point_movement, ilp, optimal};

/// `k` starts uniform over `region`.
trait Starts {
    fn starts(&mut self, region: Region, k: usize) -> Vec<Point>;
}
impl Starts for Rng {
    fn starts(&mut self, region: Region, k: usize) -> Vec<Point> {
        (0..k)
            .map(|_| Point::new(self.unit() * region.width, self.unit() * region.height))
            .collect()
    }
}

struct Case {
    terrain: Terrain,
    positions: Vec<PotentialPosition>,
    starts: Vec<Point>,
}

impl Case {
    fn new(region: Region, r: f64, starts: Vec<Point>) -> Case {
        let terrain = region.terrain();
        Case {
            positions: potential_positions(&terrain, r, 0.0),
            terrain,
            starts,
        }
    }
    fn instance(&self) -> Instance<'_> {
        Instance {
            terrain: &self.terrain,
            starts: &self.starts,
            positions: &self.positions,
        }
    }
    fn moves(&self, a: &Assignment) -> Vec<(Point, Point)> {
        a.fates
            .iter()
            .enumerate()
            .filter_map(|(u, f)| match f {
                Fate::Serves(p) => Some((self.starts[u], self.positions[*p].point)),
                _ => None,
            })
            .collect()
    }
    fn total(&self, a: &Assignment) -> f64 {
        self.moves(a).iter().map(|(s, t)| s.distance(*t)).sum()
    }
    fn longest(&self, a: &Assignment) -> f64 {
        self.moves(a)
            .iter()
            .map(|(s, t)| s.distance(*t))
            .fold(0.0, f64::max)
    }
    fn filled(&self, a: &Assignment) -> bool {
        let mut hosts = a.hosts(self.positions.len());
        hosts.sort();
        hosts.dedup();
        self.moves(a).len() == self.positions.len() && hosts.iter().all(Option::is_some)
    }
    fn proper_crossings(&self, a: &Assignment) -> usize {
        let m = self.moves(a);
        let mut count = 0;
        for i in 0..m.len() {
            for j in i + 1..m.len() {
                let (s, t) = (Segment::new(m[i].0, m[i].1), Segment::new(m[j].0, m[j].1));
                count += (segment_relation(&s, &t) == SegmentRelation::ProperCrossing) as usize;
            }
        }
        count
    }
    /// Pairs where a UAV flies through the position of another that is
    /// already hovering there when it passes (same speed, all depart at 0).
    fn flies_through_hovering(&self, a: &Assignment) -> usize {
        let m = self.moves(a);
        let mut count = 0;
        for (i, &(a0, p)) in m.iter().enumerate() {
            for (j, &(b0, q)) in m.iter().enumerate() {
                if i != j
                    && q != p
                    && point_on_segment(q, &Segment::new(a0, p))
                    && b0.distance(q) < a0.distance(q)
                {
                    count += 1;
                }
            }
        }
        count
    }
}

/// Every injective map of positions to UAVs: (least total, least longest
/// move, least total among those with the least longest move).
fn brute_force(case: &Case) -> (f64, f64, f64) {
    fn go(
        case: &Case,
        p: usize,
        used: &mut [bool],
        total: f64,
        longest: f64,
        out: &mut Vec<(f64, f64)>,
    ) {
        if p == case.positions.len() {
            out.push((total, longest));
            return;
        }
        for u in 0..case.starts.len() {
            if !used[u] {
                used[u] = true;
                let d = case.starts[u].distance(case.positions[p].point);
                go(case, p + 1, used, total + d, longest.max(d), out);
                used[u] = false;
            }
        }
    }
    let mut all = Vec::new();
    go(
        case,
        0,
        &mut vec![false; case.starts.len()],
        0.0,
        0.0,
        &mut all,
    );
    let best_total = all.iter().map(|a| a.0).fold(f64::INFINITY, f64::min);
    let best_longest = all.iter().map(|a| a.1).fold(f64::INFINITY, f64::min);
    let total_at_longest = all
        .iter()
        .filter(|a| a.1 <= best_longest)
        .map(|a| a.0)
        .fold(f64::INFINITY, f64::min);
    (best_total, best_longest, total_at_longest)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Small random instances with 4, 6 and 8 positions (r = 80, 50, 40 on a
/// 100 m square), square (k = n) and rectangular (k > n).
fn small_cases() -> Vec<Case> {
    let region = Region::new(100.0, 100.0);
    let mut rng = Rng(20261214);
    let mut cases = Vec::new();
    for (r, extra) in [
        (80.0, 0),
        (80.0, 3),
        (50.0, 0),
        (50.0, 2),
        (40.0, 0),
        (40.0, 1),
    ] {
        for _ in 0..6 {
            let n = potential_positions(&region.terrain(), r, 0.0).len();
            cases.push(Case::new(region, r, rng.starts(region, n + extra)));
        }
    }
    cases
}

#[test]
fn optimal_equals_brute_force_and_never_crosses() {
    for (i, case) in small_cases().iter().enumerate() {
        let a = optimal(&case.instance()).unwrap();
        let (best, _, _) = brute_force(case);
        assert!(case.filled(&a), "case {i}");
        assert!(
            close(case.total(&a), best),
            "case {i}: {} vs {best}",
            case.total(&a)
        );
        assert_eq!(case.proper_crossings(&a), 0, "case {i}");
        let idle = a.fates.iter().filter(|f| **f == Fate::Idle).count();
        assert_eq!(idle, case.starts.len() - case.positions.len(), "case {i}");
    }
}

#[test]
fn bottleneck_equals_brute_force() {
    for (i, case) in small_cases().iter().enumerate() {
        let b = bottleneck(&case.instance()).unwrap();
        let o = optimal(&case.instance()).unwrap();
        let (_, longest, total_at_longest) = brute_force(case);
        assert!(case.filled(&b), "case {i}");
        assert!(
            close(case.longest(&b), longest),
            "case {i}: {} vs {longest}",
            case.longest(&b)
        );
        assert!(close(case.total(&b), total_at_longest), "case {i}");
        assert!(case.longest(&b) <= case.longest(&o) + 1e-9, "case {i}");
        assert!(case.total(&b) >= case.total(&o) - 1e-9, "case {i}");
    }
}

#[test]
fn optimal_equals_the_papers_ilp() {
    // Small enough for the ILP; random starts are in general
    // position, so the optimum has no meeting trajectories at all and the
    // ILP's constrained optimum must equal it.
    let region = Region::new(100.0, 100.0);
    let mut rng = Rng(99);
    for (r, extra) in [(80.0, 0), (80.0, 2), (50.0, 0), (50.0, 2), (40.0, 0)] {
        for trial in 0..4 {
            let n = potential_positions(&region.terrain(), r, 0.0).len();
            let case = Case::new(region, r, rng.starts(region, n + extra));
            let o = optimal(&case.instance()).unwrap();
            let x = ilp(&case.instance()).unwrap();
            assert!(case.filled(&x));
            assert!(
                close(case.total(&o), case.total(&x)),
                "r {r} +{extra} trial {trial}: optimal {} ilp {}",
                case.total(&o),
                case.total(&x)
            );
        }
    }
}

#[test]
fn optimal_is_never_worse_than_a_complete_greedy() {
    let region = Region::new(1000.0, 1000.0);
    let mut rng = Rng(5);
    let mut compared = 0;
    for _ in 0..40 {
        let positions = potential_positions(&region.terrain(), 180.0, 3.0);
        let case = Case::new(region, 180.0, rng.starts(region, positions.len() + 2));
        let g = greedy_point_movement(&case.instance());
        let o = optimal(&case.instance()).unwrap();
        if case.filled(&g) {
            compared += 1;
            assert!(case.total(&o) <= case.total(&g) + 1e-9);
        }
    }
    assert!(
        compared > 5,
        "too few complete greedy plans to compare: {compared}"
    );
}

#[test]
fn ilp_refuses_large_instances_and_infeasible_ones() {
    let region = Region::new(1000.0, 1000.0);
    // r = 100: 15 per line (14 interior points and T), 30 positions; 30 × 30 pairs exceed 256.
    let case = Case::new(region, 100.0, Rng(1).starts(region, 30));
    assert_eq!(case.positions.len(), 30);
    assert!(matches!(
        ilp(&case.instance()),
        Err(cofre::solvers::SolveError::TooLarge {
            limit: 256,
            size: 900,
            ..
        })
    ));
    // Two positions on a line and two UAVs behind both on the same line:
    // either way round the paths overlap, so no assignment is collision-free
    // in the ILP's sense (positions built by hand, not by Algorithm 1).
    let small = Region::new(100.0, 100.0);
    let mut case = Case::new(
        small,
        200.0,
        vec![Point::new(10.0, 10.0), Point::new(20.0, 20.0)],
    );
    case.positions[0].point = Point::new(50.0, 50.0);
    case.positions[1].point = Point::new(60.0, 60.0);
    assert!(matches!(
        ilp(&case.instance()),
        Err(cofre::solvers::SolveError::Infeasible { .. })
    ));
    // Off the line, the same fleet has a collision-free assignment.
    case.positions[1].point = Point::new(60.0, 10.0);
    assert!(ilp(&case.instance()).is_ok());
}

// ---------------------------------------------------------------------------
// Degenerate layouts.

fn degenerate(name: &str, region: Region, r: f64, starts: Vec<Point>) {
    let case = Case::new(region, r, starts);
    let a = optimal(&case.instance()).unwrap();
    let (best, _, _) = brute_force(&case);
    assert!(case.filled(&a), "{name}");
    assert!(
        close(case.total(&a), best),
        "{name}: {} vs {best}",
        case.total(&a)
    );
    assert_eq!(case.proper_crossings(&a), 0, "{name}");
    assert_eq!(
        case.flies_through_hovering(&a),
        0,
        "{name}: {:?}",
        case.moves(&a)
    );
}

#[test]
fn uavs_exactly_on_the_diagonals() {
    let region = Region::new(100.0, 100.0);
    let starts = vec![
        Point::new(10.0, 10.0),
        Point::new(20.0, 80.0),
        Point::new(70.0, 70.0),
        Point::new(90.0, 10.0),
        Point::new(50.0, 50.0),
        Point::new(30.0, 30.0),
    ];
    degenerate("on diagonals", region, 50.0, starts);
}

#[test]
fn two_uavs_on_a_diagonal_before_its_first_position() {
    // 100 × 100, r = 80: L1's positions are p1 (56.6, 43.4) and p2 = T1,
    // L2's p3 (56.6, 56.6) and p4 = T2. Two UAVs sit next to L1's positions;
    // two more on L2 behind both of its positions, so whichever goes where
    // they share a stretch of L2, at equal cost. The one in front (20, 20)
    // must fly on to T2; the one behind stops at p3.
    let region = Region::new(100.0, 100.0);
    let starts = vec![
        Point::new(10.0, 10.0),
        Point::new(20.0, 20.0),
        Point::new(57.0, 43.0),
        Point::new(99.0, 1.0),
    ];
    let case = Case::new(region, 80.0, starts.clone());
    let a = optimal(&case.instance()).unwrap();
    assert_eq!(a.fates[1], Fate::Serves(3), "the front UAV flies on to T2");
    assert_eq!(a.fates[0], Fate::Serves(2), "the one behind stops at p3");
    degenerate("two on a diagonal", region, 80.0, starts);
}

#[test]
fn uavs_in_a_row() {
    let region = Region::new(100.0, 100.0);
    let starts = (0..6)
        .map(|i| Point::new(10.0 + 15.0 * i as f64, 50.0))
        .collect();
    degenerate("in a row", region, 50.0, starts);
    let starts = (0..6)
        .map(|i| Point::new(100.0, 5.0 + 18.0 * i as f64))
        .collect();
    degenerate("on the right side", region, 50.0, starts);
}

#[test]
fn uavs_already_on_positions() {
    let region = Region::new(100.0, 100.0);
    let positions = potential_positions(&region.terrain(), 50.0, 0.0);
    // Every UAV on a position, in a shuffled order: nobody moves.
    let mut starts: Vec<Point> = positions.iter().map(|p| p.point).collect();
    starts.reverse();
    let case = Case::new(region, 50.0, starts.clone());
    let a = optimal(&case.instance()).unwrap();
    assert_eq!(case.total(&a), 0.0);
    degenerate("all on positions", region, 50.0, starts);
    // One UAV on a position with another behind it on the same line: the
    // one on the position flies on, the other takes its place.
    let on_l2 = positions[3].point; // L2's first position
    let starts = vec![
        Point::new(on_l2.x * 0.5, on_l2.y * 0.5),
        on_l2,
        Point::new(5.0, 95.0),
        Point::new(60.0, 95.0),
        Point::new(95.0, 5.0),
        Point::new(95.0, 60.0),
    ];
    degenerate("one on a position, one behind", region, 50.0, starts);
}

#[test]
fn symmetric_layouts_with_ties() {
    let region = Region::new(100.0, 100.0);
    // Mirror-symmetric about both diagonals and the centre lines.
    let starts = vec![
        Point::new(50.0, 90.0),
        Point::new(50.0, 10.0),
        Point::new(10.0, 50.0),
        Point::new(90.0, 50.0),
        Point::new(30.0, 70.0),
        Point::new(70.0, 30.0),
    ];
    degenerate("symmetric", region, 50.0, starts);
    let starts = vec![
        Point::new(50.0, 50.0),
        Point::new(50.0, 60.0),
        Point::new(50.0, 40.0),
        Point::new(40.0, 50.0),
        Point::new(60.0, 50.0),
        Point::new(50.0, 70.0),
    ];
    degenerate("around the centre", region, 50.0, starts);
}

// ---------------------------------------------------------------------------
// Fleet scale: the auction with best-position queries against the dense
// shortest-augmenting-path solver, two independent exact methods.

fn fleet(side: f64, positions_wanted: usize, extra: f64, seed: u64, on_lines: bool) -> Case {
    let region = Region::new(side, side * 0.8);
    let r = region.diagonal_length() / (positions_wanted / 2) as f64;
    let n = potential_positions(&region.terrain(), r, 0.0).len();
    let k = n + (n as f64 * extra) as usize;
    let mut rng = Rng(seed);
    let mut starts = rng.starts(region, k);
    if on_lines {
        // A third of the fleet exactly on the diagonals.
        for (i, s) in starts.iter_mut().enumerate().filter(|(i, _)| i % 3 == 0) {
            let t = rng.unit();
            *s = if i % 2 == 0 {
                Point::new(t * region.width, t * region.height)
            } else {
                Point::new(t * region.width, (1.0 - t) * region.height)
            };
        }
    }
    Case::new(region, r, starts)
}

#[test]
fn line_auction_matches_the_dense_solver_and_proves_its_gap() {
    use cofre::solvers::lap::{assign, duality_check};
    use cofre::solvers::line_auction::line_auction;
    for (i, (extra, on_lines)) in [(0.0, false), (0.25, false), (0.0, true), (0.1, true)]
        .into_iter()
        .enumerate()
    {
        let case = fleet(1000.0, 360, extra, 40 + i as u64, on_lines);
        let targets: Vec<Point> = case.positions.iter().map(|p| p.point).collect();
        let dense = assign(&targets, &case.starts, f64::INFINITY).unwrap();
        let auction = line_auction(&case.instance()).unwrap();
        let a = &auction.solution;
        assert!(
            close(a.total, dense.total),
            "case {i}: auction {} dense {}",
            a.total,
            dense.total
        );
        assert!(
            auction.gap <= 1e-9 * a.total,
            "case {i}: gap {}",
            auction.gap
        );
        let cert = duality_check(&targets, &case.starts, a);
        assert!(cert.proves_optimal(1e-9), "case {i}: {cert:?}");
        assert!(
            duality_check(&targets, &case.starts, &dense).proves_optimal(1e-9),
            "case {i}"
        );
    }
}

#[test]
fn optimal_at_fleet_scale_never_crosses() {
    let case = fleet(1000.0, 500, 0.1, 7, true);
    assert!(case.positions.len() > cofre::solvers::optimal::DENSE_LIMIT);
    let a = optimal(&case.instance()).unwrap();
    assert!(case.filled(&a));

    let segments: Vec<Segment> = case
        .moves(&a)
        .iter()
        .map(|&(s, t)| Segment::new(s, t))
        .collect();
    let counts = cofre::flight::crossings::count_intersections(&segments);
    assert_eq!(counts.crossings, 0);
    assert_eq!(case.flies_through_hovering(&a), 0);
}
