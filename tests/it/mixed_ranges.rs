//! Fleets of mixed sensing ranges: the joint placement and assignment
//! (`cofre::solvers::mixed_ranges`) against brute force and the exact
//! program, plans certified with each UAV's own range, and a verifier that
//! derives the ranges from the scenario.

use crate::common::{Rng, Sandbox};
use cofre::barrier::certificate::is_certified;
use cofre::barrier::edge::ARC_TOLERANCE;
use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
use cofre::geometry::{Point, Segment, segment_relation};
use cofre::plan::Plan;
use cofre::plan::generate::{GenerateParams, generate};
use cofre::plan::pipeline::Planner;
use cofre::plan::report::{CheckName, Status};
use cofre::plan::scenario::{Scenario, ScenarioFile, Uav};
use cofre::plan::verify::verify;
use cofre::solvers::mixed_ranges::{
    Criterion, Placement, candidate_positions, ilp_mixed, place_by_class, refine_by_edge,
};
use cofre::solvers::{Fate, Solver, Timing};

/// True when `chosen` (UAV, candidate) pairs keep the spacing rule, the
/// safety distance between positions and the paper's no-meeting rule —
/// checked by sorting each edge's chosen arcs, not by the program's
/// windows.
fn keeps_the_rule(
    terrain: &Terrain,
    cands: &[cofre::barrier::potential_positions::PotentialPosition],
    starts: &[Point],
    ranges: &[f64],
    safety: f64,
    chosen: &[(usize, usize)],
) -> bool {
    let slack = |r: f64| r * (1.0 + ARC_TOLERANCE);
    for (k, site) in terrain.sites.iter().enumerate() {
        for (e, edge) in site.layout.edges.iter().enumerate() {
            let mut arcs: Vec<(f64, f64)> = chosen
                .iter()
                .flat_map(|&(u, c)| {
                    cands[c]
                        .origins
                        .iter()
                        .filter(move |o| (o.region, o.edge) == (k, e))
                        .map(move |o| (o.arc_length, ranges[u]))
                })
                .collect();
            arcs.sort_by(|a, b| a.0.total_cmp(&b.0));
            let l = edge.length();
            let Some(&(first, r)) = arcs.first() else {
                return false;
            };
            if first > slack(r) || (arcs.last().unwrap().0 - l).abs() > 1e-9 * l {
                return false;
            }
            if arcs
                .windows(2)
                .any(|w| w[1].0 - w[0].0 > slack(w[0].1.min(w[1].1)))
            {
                return false;
            }
        }
    }
    for (a, &(u, c)) in chosen.iter().enumerate() {
        for &(v, d) in &chosen[a + 1..] {
            if cands[c].point.distance(cands[d].point) < safety * (1.0 - 1e-9) {
                return false;
            }
            let (s, t) = (
                Segment::new(starts[u], cands[c].point),
                Segment::new(starts[v], cands[d].point),
            );
            if segment_relation(&s, &t).intersects() {
                return false;
            }
        }
    }
    true
}

/// The least total of every injective map of UAVs to candidates (or none)
/// that keeps the rule.
fn brute_force(terrain: &Terrain, starts: &[Point], ranges: &[f64], safety: f64) -> Option<f64> {
    let cands = candidate_positions(terrain, ranges, safety);
    let mut best: Option<f64> = None;
    let mut pick: Vec<Option<usize>> = vec![None; starts.len()];
    fn go(
        i: usize,
        pick: &mut Vec<Option<usize>>,
        ctx: &(
            &Terrain,
            &[cofre::barrier::potential_positions::PotentialPosition],
            &[Point],
            &[f64],
            f64,
        ),
        best: &mut Option<f64>,
    ) {
        let (terrain, cands, starts, ranges, safety) = *ctx;
        if i == starts.len() {
            let chosen: Vec<(usize, usize)> = pick
                .iter()
                .enumerate()
                .filter_map(|(u, c)| c.map(|c| (u, c)))
                .collect();
            if keeps_the_rule(terrain, cands, starts, ranges, safety, &chosen) {
                let total: f64 = chosen
                    .iter()
                    .map(|&(u, c)| starts[u].distance(cands[c].point))
                    .sum();
                if best.is_none_or(|b| total < b) {
                    *best = Some(total);
                }
            }
            return;
        }
        for c in (0..cands.len()).map(Some).chain([None]) {
            if c.is_some() && pick[..i].contains(&c) {
                continue;
            }
            pick[i] = c;
            go(i + 1, pick, ctx, best);
        }
        pick[i] = None;
    }
    let ctx = (terrain, cands.as_slice(), starts, ranges, safety);
    go(0, &mut pick, &ctx, &mut best);
    best
}

fn random_instance(
    rng: &mut Rng,
    terrain: &Terrain,
    k: usize,
    classes: &[f64],
) -> (Vec<Point>, Vec<f64>) {
    let (lo, hi) = terrain.bounds();
    let starts = (0..k)
        .map(|_| {
            Point::new(
                lo.x + (hi.x - lo.x) * rng.unit(),
                lo.y + (hi.y - lo.y) * rng.unit(),
            )
        })
        .collect();
    let ranges = (0..k)
        .map(|_| classes[(rng.unit() * classes.len() as f64) as usize % classes.len()])
        .collect();
    (starts, ranges)
}

fn chosen_pairs(
    p: &Placement,
    terrain: &Terrain,
    ranges: &[f64],
    safety: f64,
) -> Vec<(usize, usize)> {
    // Map the placement's positions back to candidate indices.
    let cands = candidate_positions(terrain, ranges, safety);
    p.assignment
        .fates
        .iter()
        .enumerate()
        .filter_map(|(u, f)| match *f {
            Fate::Serves(q) => Some((
                u,
                cands
                    .iter()
                    .position(|c| c.point == p.positions[q].point)
                    .expect("a candidate"),
            )),
            _ => None,
        })
        .collect()
}

/// The exact program equals brute force over the same candidates, on
/// small instances of two layouts.
#[test]
fn the_program_is_exact_against_brute_force() {
    let mut rng = Rng(41);
    let fields = [
        Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap(),
        Terrain::single(Region::new(120.0, 60.0), LayoutKind::Steiner).unwrap(),
    ];
    let mut compared = 0;
    for trial in 0..36 {
        let field = &fields[trial % 2];
        let k = 5;
        let (starts, ranges) = random_instance(&mut rng, field, k, &[50.0, 75.0]);
        let exact = ilp_mixed(field, &starts, &ranges, 3.0);
        let brute = brute_force(field, &starts, &ranges, 3.0);
        match (exact, brute) {
            (Ok(p), Some(b)) => {
                let t = p.total(&starts);
                assert!(
                    (t - b).abs() <= 1e-6 * (1.0 + b),
                    "trial {trial}: {t} vs {b}"
                );
                let pairs = chosen_pairs(&p, field, &ranges, 3.0);
                let cands = candidate_positions(field, &ranges, 3.0);
                assert!(keeps_the_rule(field, &cands, &starts, &ranges, 3.0, &pairs));
                compared += 1;
            }
            (Err(_), None) => {}
            (e, b) => panic!("trial {trial}: program {e:?}, brute force {b:?}"),
        }
    }
    println!("the exact program equals brute force on {compared} feasible instances");
    assert!(compared >= 12, "{compared} feasible instances compared");
}

/// The heuristic's plans keep the rule and are never shorter than the
/// exact program's; the gap is printed (and reported in
/// `docs/evaluation.md`).
#[test]
fn the_heuristic_is_never_below_the_program() {
    let mut rng = Rng(7);
    let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
    let mut gaps = Vec::new();
    let (mut gaps_uniform, mut refined) = (Vec::new(), 0);
    for trial in 0..30 {
        let (starts, ranges) = random_instance(&mut rng, &terrain, 7, &[50.0, 75.0]);
        // No class able to fill its positions: the solver refuses.
        let Ok(uniform) = place_by_class(
            &terrain,
            &starts,
            &ranges,
            &[10.0; 7],
            3.0,
            Criterion::Distance,
            |instance, _| Solver::Optimal.solve(instance),
        ) else {
            continue;
        };
        if uniform.serving() < uniform.positions.len() {
            continue;
        }
        // What `cofre plan` does: then spacings mixed edge by edge.
        let one_spacing = uniform.total(&starts);
        let heuristic = refine_by_edge(&terrain, &starts, &ranges, 3.0, uniform);
        assert!(heuristic.total(&starts) <= one_spacing);
        if heuristic.total(&starts) < one_spacing {
            refined += 1;
        }
        gaps_uniform.push(one_spacing);
        let pairs = chosen_pairs(&heuristic, &terrain, &ranges, 3.0);
        let cands = candidate_positions(&terrain, &ranges, 3.0);
        assert!(
            keeps_the_rule(&terrain, &cands, &starts, &ranges, 3.0, &pairs),
            "trial {trial}: the heuristic breaks the rule"
        );
        let exact = ilp_mixed(&terrain, &starts, &ranges, 3.0).unwrap();
        let (h, e) = (heuristic.total(&starts), exact.total(&starts));
        assert!(e <= h * (1.0 + 1e-9), "trial {trial}: exact {e} above {h}");
        gaps.push(h / e - 1.0);
        let last = gaps_uniform.len() - 1;
        gaps_uniform[last] = gaps_uniform[last] / e - 1.0;
    }
    let mean_uniform = gaps_uniform.iter().sum::<f64>() / gaps_uniform.len() as f64;
    println!(
        "one spacing over exact: mean {:.2}%; mixed spacings improved {refined} of {}",
        100.0 * mean_uniform,
        gaps_uniform.len()
    );
    assert!(gaps.len() >= 20, "{} complete instances", gaps.len());
    gaps.sort_by(f64::total_cmp);
    let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
    println!(
        "heuristic over exact, {} instances: mean {:.2}%, median {:.2}%, worst {:.2}%, optimal in {}",
        gaps.len(),
        100.0 * mean,
        100.0 * gaps[gaps.len() / 2],
        100.0 * gaps.last().unwrap(),
        gaps.iter().filter(|&&g| g < 1e-9).count()
    );
}

fn scenario(range: f64, uavs: Vec<Uav>) -> ScenarioFile {
    let mut s = ScenarioFile::rectangle(1000.0, 1000.0, range, uavs);
    s.safety_distance = 3.0;
    s
}

/// Fourteen long-range UAVs near the middle, thirty short-range ones along
/// a side: the long-range ones alone hold the barrier.
fn long_and_short() -> Scenario {
    let mut rng = Rng(11);
    let mut uavs = Vec::new();
    for i in 0..14 {
        let mut u = Uav::new(
            format!("L{}", i + 1),
            100.0 + 800.0 * rng.unit(),
            100.0 + 800.0 * rng.unit(),
        );
        u.sensing_range = Some(250.0);
        uavs.push(u);
    }
    // Along the bottom side, clear of every position.
    for i in 0..30 {
        uavs.push(Uav::new(
            format!("s{}", i + 1),
            100.0 + 26.0 * i as f64,
            10.0 + 20.0 * rng.unit(),
        ));
    }
    Scenario::new(scenario(120.0, uavs)).unwrap()
}

#[test]
fn one_range_given_per_uav_plans_exactly_as_before() {
    let s = generate(&GenerateParams {
        width: 800.0,
        height: 800.0,
        sensing_range: 90.0,
        uavs: None,
        seed: 3,
        safety_distance: 3.0,
        speed: 10.0,
        ..Default::default()
    })
    .unwrap();
    let mut same = s.file().clone();
    for u in &mut same.uavs {
        u.sensing_range = Some(s.sensing_range());
    }
    let same = Scenario::new(same).unwrap();
    assert!(!same.mixed_ranges());
    for solver in [Solver::Optimal, Solver::Greedy, Solver::Bottleneck] {
        let (a, b) = (
            Planner::new(&s)
                .solver(solver)
                .timing(Timing::SameSpeed)
                .plan()
                .unwrap()
                .plan,
            Planner::new(&same)
                .solver(solver)
                .timing(Timing::SameSpeed)
                .plan()
                .unwrap()
                .plan,
        );
        assert_eq!(a, b, "{solver}");
        assert!(a.spacing.is_none() && a.summary.ranges.is_empty());
    }
}

#[test]
fn long_range_uavs_alone_hold_the_barrier_and_the_rest_stay_idle() {
    let s = long_and_short();
    let planned = Planner::new(&s)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap()
        .plan;
    assert_eq!(planned.spacing, Some(250.0));
    assert_eq!(planned.positions.len(), 12);
    let ranges = &planned.summary.ranges;
    assert_eq!(ranges.len(), 2);
    assert_eq!(
        (ranges[0].range, ranges[0].uavs, ranges[0].serving),
        (250.0, 14, 12)
    );
    assert_eq!((ranges[1].range, ranges[1].serving), (120.0, 0));
    assert!(planned.verified(), "{:?}", planned.verification);
    assert!(planned.summary.certified && planned.summary.barrier_covered);
    // The same formation with the scenario's range alone does not hold:
    // the verifier certified it with each UAV's own.
    let formation = planned.formation();
    assert!(!is_certified(&Region::new(1000.0, 1000.0), &formation, 120.0).unwrap());
    assert!(planned.moves.iter().all(|m| m.sensing_range == Some(250.0)));
}

/// The short-range UAVs stand on the barrier and the long-range ones far
/// away: the heuristic takes the short spacing (more UAVs, less flying).
#[test]
fn a_distant_long_range_class_is_passed_over_for_less_flying() {
    let mut rng = Rng(5);
    let mut uavs = Vec::new();
    for i in 0..14 {
        let mut u = Uav::new(format!("L{}", i + 1), 1500.0 + 10.0 * i as f64, 1500.0);
        u.sensing_range = Some(250.0);
        uavs.push(u);
    }
    for i in 0..40 {
        // Along one diagonal, 5.7 m off it: clear of its positions.
        let _ = rng.unit();
        let t = 25.0 * i as f64;
        uavs.push(Uav::new(format!("s{}", i + 1), t + 10.0, t + 2.0));
    }
    let mut s = scenario(120.0, uavs);
    s.area = Some(cofre::plan::scenario::Outline::rectangle(2000.0, 2000.0));
    let s = Scenario::new(s).unwrap();
    let p = Planner::new(&s)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap()
        .plan;
    assert_eq!(p.spacing, Some(120.0));
    assert!(p.verified(), "{:?}", p.verification);
}

fn check_status(plan: &Plan, s: &Scenario, name: CheckName) -> Status {
    let v = verify(s, plan, &[]);
    v.checks
        .iter()
        .find(|c| c.name == name)
        .map(|c| c.status)
        .unwrap_or_else(|| panic!("no {name} check"))
}

#[test]
fn the_verifier_takes_ranges_from_the_scenario() {
    let s = long_and_short();
    let good = Planner::new(&s)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap()
        .plan;
    assert!(verify(&s, &good, &[]).passed);

    // A spacing that is no range of the fleet.
    let mut bad = good.clone();
    bad.spacing = Some(123.0);
    assert_eq!(check_status(&bad, &s, CheckName::Scenario), Status::Fail);
    // Another range's spacing: other positions.
    let mut bad = good.clone();
    bad.spacing = Some(120.0);
    assert_eq!(check_status(&bad, &s, CheckName::Positions), Status::Fail);
    // A copy of a range that is not the scenario's.
    let mut bad = good.clone();
    bad.moves[0].sensing_range = Some(400.0);
    assert_eq!(check_status(&bad, &s, CheckName::Ranges), Status::Fail);
    // A claimed tally of serving UAVs that is not the plan's.
    let mut bad = good.clone();
    bad.summary.ranges[1].serving = 3;
    assert_eq!(check_status(&bad, &s, CheckName::Ranges), Status::Fail);
    // The plan against a scenario in which one serving UAV sees less: it
    // cannot keep positions 250 m apart.
    let mut weaker = s.file().clone();
    let who = good.moves[0].uav.clone();
    for u in &mut weaker.uavs {
        if u.id == who {
            u.sensing_range = Some(120.0);
        }
    }
    let weaker = Scenario::new(weaker).unwrap();
    let v = verify(&weaker, &good, &[]);
    assert!(!v.passed);
    let failed: Vec<CheckName> = v
        .checks
        .iter()
        .filter(|c| c.status == Status::Fail)
        .map(|c| c.name)
        .collect();
    assert!(failed.contains(&CheckName::Ranges), "{failed:?}");
}

#[test]
fn the_command_line_plans_reads_and_refuses_mixed_ranges() {
    let sb = Sandbox::new();
    let s = long_and_short();
    sb.write("s.json", &s.to_json());
    let run = sb.cofre(&["plan", "s.json", "-o", "p.json", "--svg", "p.svg"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let verified = sb.cofre(&["verify", "s.json", "p.json"]);
    assert_eq!(verified.code, 0, "{}", verified.stdout);
    assert!(
        verified.stdout.contains("PASS ranges"),
        "{}",
        verified.stdout
    );
    let svg = sb.read("p.svg");
    assert!(svg.contains("sensing disks (r = 250 m)"), "legend");
    assert!(svg.contains("12 of 14 UAVs of range 250 m"));
    // A range below the safety distance, named by field.
    let mut bad = s.file().clone();
    bad.uavs[1].sensing_range = Some(2.0);
    sb.write("bad.json", &bad.to_json());
    sb.cofre(&["plan", "bad.json", "-o", "q.json"])
        .assert_bad_input(&["bad.json", "uavs[1].sensing_range", "2"]);
    assert!(!sb.path("q.json").exists());
    // Too few long-range UAVs and too few UAVs in all: no class can fill.
    let mut few = scenario(50.0, Vec::new());
    for i in 0..8 {
        let mut u = Uav::new(format!("u{i}"), 100.0 + 50.0 * i as f64, 500.0);
        u.sensing_range = Some(if i < 3 { 400.0 } else { 50.0 });
        few.uavs.push(u);
    }
    sb.write("few.json", &few.to_json());
    sb.cofre(&["plan", "few.json", "-o", "q.json"])
        .assert_bad_input(&["few.json", "uavs"]);
}

#[test]
fn geojson_uavs_carry_their_own_range() {
    let text = r#"{"type": "FeatureCollection",
      "cofre": {"sensing_range": 90, "safety_distance": 3, "speed": 10},
      "features": [
        {"type": "Feature", "properties": {"role": "region", "id": "f"},
         "geometry": {"type": "Polygon", "coordinates": [[[11.0, 45.0], [11.01, 45.0], [11.01, 45.01], [11.0, 45.01]]]}},
        {"type": "Feature", "properties": {"role": "uav", "id": "a", "sensing_range": 150},
         "geometry": {"type": "Point", "coordinates": [11.005, 45.005]}},
        {"type": "Feature", "properties": {"role": "uav", "id": "b"},
         "geometry": {"type": "Point", "coordinates": [11.004, 45.005]}}
      ]}"#;
    let s = cofre::plan::scenario::geojson::scenario_from_geojson(text)
        .unwrap()
        .scenario;
    assert_eq!(s.uavs[0].sensing_range, Some(150.0));
    assert_eq!(
        (s.uavs[1].sensing_range, s.sensing_range),
        (None, Some(90.0))
    );
    let back = cofre::plan::scenario::geojson::scenario_to_geojson(&s).unwrap();
    assert!(back.contains("\"sensing_range\":150"), "{back}");
}

/// Findings of a hostile review, each failing on the binary before its fix.
mod review {
    use crate::common::{Sandbox, fixture};

    fn json(sb: &Sandbox, name: &str) -> serde_json::Value {
        serde_json::from_str(&sb.read(name)).unwrap()
    }

    /// `repair` kept the scenario's range as the spacing and let UAVs of
    /// a shorter range stand on the positions: its plans failed `verify`.
    #[test]
    fn repair_keeps_the_spacing_and_its_ranges() {
        for name in ["mixed-long.json", "mixed-all-own.json"] {
            let sb = Sandbox::new();
            let s = fixture(name);
            assert_eq!(sb.cofre(&["plan", &s, "-o", "base.json"]).code, 0);
            let base = json(&sb, "base.json");
            let lost = base["moves"][3]["uav"].as_str().unwrap().to_string();
            let run = sb.cofre(&["repair", &s, "base.json", "--failed", &lost, "-o", "r.json"]);
            assert_eq!(run.code, 0, "{name}: {}", run.stderr);
            let fixed = json(&sb, "r.json");
            assert_eq!(fixed["spacing"], base["spacing"], "{name}");
            let spacing = fixed["spacing"].as_f64().unwrap();
            for m in fixed["moves"].as_array().unwrap() {
                assert!(
                    m["sensing_range"].as_f64().unwrap() >= spacing,
                    "{name}: {m}"
                );
            }
            let v = sb.cofre(&[
                "verify",
                &s,
                "r.json",
                "--base",
                "base.json",
                "--failed",
                &lost,
            ]);
            assert_eq!(v.code, 0, "{name}: {}", v.stdout);
        }
    }

    /// Sixteen 180 m UAVs hover next to the 180 m positions and five
    /// longer ranges (296–300 m) each have enough UAVs: the four longest
    /// classes all put a UAV in flight past a hovering one, and the cut at
    /// four classes left the one safe plan out.
    #[test]
    fn a_safe_class_beyond_the_first_four_is_found() {
        let sb = Sandbox::new();
        let run = sb.cofre(&["plan", &fixture("mixed-crowd.json"), "-o", "p.json"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let p = json(&sb, "p.json");
        assert_eq!(p["spacing"].as_f64(), Some(180.0));
        assert_eq!(p["summary"]["safe"], true);
    }

    /// The ILP refuses the 180 m class (too many pairs) but takes the
    /// 250 m one: the plan used to fail with the refusal.
    #[test]
    fn a_class_the_solver_refuses_is_passed_over() {
        let sb = Sandbox::new();
        let run = sb.cofre(&[
            "plan",
            &fixture("mixed-ilp.json"),
            "--solver",
            "ilp",
            "-o",
            "p.json",
        ]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        assert_eq!(json(&sb, "p.json")["spacing"].as_f64(), Some(250.0));
    }

    /// `verify --failures`, `certify` and `intrude` took the scenario's
    /// positions and one range: they named the wrong UAVs, passed a plan
    /// with a hole and failed a sound one.
    #[test]
    fn failures_certify_and_intrude_use_each_uav_range() {
        let sb = Sandbox::new();
        let s = fixture("mixed-all-own.json");
        assert_eq!(sb.cofre(&["plan", &s, "-o", "p.json"]).code, 0);
        let moves = json(&sb, "p.json")["moves"].as_array().unwrap().len();
        let v = sb.cofre(&["verify", &s, "p.json", "--failures", "1"]);
        assert!(
            v.stdout.contains(&format!("of {moves} UAVs")),
            "{moves} moves: {}",
            v.stdout
        );
        assert_eq!(sb.cofre(&["certify", &s, "p.json"]).code, 0);
        let intruded = sb.cofre(&["intrude", &s, "p.json", "--paths", "200"]);
        assert_eq!(intruded.code, 0, "{}", intruded.stdout);
        // Two UAVs gone from the formation: a hole, which certify sees.
        let mut holed = json(&sb, "p.json");
        let list = holed["moves"].as_array_mut().unwrap();
        list.remove(8);
        list.remove(6);
        sb.write("holed.json", &holed.to_string());
        assert_eq!(sb.cofre(&["certify", &s, "holed.json"]).code, 1);
    }

    /// Four long-range UAVs fail and eleven are left for twelve 250 m
    /// positions (26 survivors in all): the repair leaves one empty and
    /// still certifies, and `verify` took the whole fleet's count and
    /// failed it.
    #[test]
    fn a_short_handed_mixed_repair_verifies() {
        let sb = Sandbox::new();
        let s = fixture("mixed-long.json");
        assert_eq!(sb.cofre(&["plan", &s, "-o", "base.json"]).code, 0);
        let run = sb.cofre(&[
            "repair",
            &s,
            "base.json",
            "--failed",
            "u0,u2,u8,u4",
            "-o",
            "r.json",
        ]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let v = sb.cofre(&[
            "verify",
            &s,
            "r.json",
            "--base",
            "base.json",
            "--failed",
            "u0,u2,u8,u4",
        ]);
        assert_eq!(v.code, 0, "{}", v.stdout);
        assert!(
            v.stdout.contains("INFO filled: 11 (of 26) able"),
            "{}",
            v.stdout
        );
    }

    /// A sensor scenario valid only at another altitude: `--altitude`
    /// was applied after the file was validated at its own.
    #[test]
    fn the_altitude_asked_for_is_validated_not_the_file_one() {
        let sb = Sandbox::new();
        let s = fixture("sensor-alt50.json");
        assert_eq!(sb.cofre(&["plan", &s, "-o", "x.json"]).code, 2);
        let run = sb.cofre(&["plan", &s, "--altitude", "auto", "-o", "p.json"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        assert_eq!(
            sb.cofre(&["verify", &s, "p.json", "--altitude", "auto"])
                .code,
            0
        );
    }

    /// The safety-aware reassignment put short-range UAVs on long-spaced
    /// positions: `plan` wrote (and exited 0 on) a plan `verify` failed.
    #[test]
    fn reassignment_keeps_every_uav_on_a_position_it_can_hold() {
        let sb = Sandbox::new();
        let s = fixture("mixed-reassign.json");
        for mode in ["reassign", "auto"] {
            let run = sb.cofre(&[
                "plan",
                &s,
                "--deconflict",
                mode,
                "--max-layers",
                "0",
                "-o",
                "p.json",
            ]);
            assert!(run.code <= 1, "{}", run.stderr);
            let v = sb.cofre(&["verify", &s, "p.json"]);
            assert!(!v.stdout.contains("FAIL ranges"), "{mode}: {}", v.stdout);
            if run.code == 0 {
                assert_eq!(v.code, 0, "{mode}: {}", v.stdout);
            }
        }
    }

    /// Once the failed UAVs were the fleet's only other range, the repair
    /// plan dropped the spacing and the ranges (the survivors have one
    /// range), and `verify`, judging the scenario's whole fleet, failed it.
    #[test]
    fn a_repair_records_the_ranges_of_the_whole_fleet() {
        let sb = Sandbox::new();
        let s = fixture("mixed-one-left.json");
        assert_eq!(sb.cofre(&["plan", &s, "-o", "base.json"]).code, 0);
        let run = sb.cofre(&["repair", &s, "base.json", "--failed", "s0", "-o", "r.json"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let r = json(&sb, "r.json");
        assert!(r["spacing"].is_number(), "{r}");
        let v = sb.cofre(&[
            "verify",
            &s,
            "r.json",
            "--base",
            "base.json",
            "--failed",
            "s0",
        ]);
        assert_eq!(v.code, 0, "{}", v.stdout);
    }

    /// A plan of mixed spacings, two long-range UAVs failed in turn: no
    /// complete assignment under the needs is left though short-range UAVs
    /// idle; the repair keeps the barrier with a position empty, which
    /// `verify` failed (it only counted heads).
    #[test]
    fn a_chained_repair_of_mixed_spacings_verifies_short_handed() {
        let sb = Sandbox::new();
        let s = fixture("mixed-edges.json");
        assert_eq!(sb.cofre(&["plan", &s, "-o", "p.json"]).code, 0);
        assert!(
            !json(&sb, "p.json")["edge_spacings"]
                .as_array()
                .unwrap()
                .is_empty()
        );
        assert_eq!(
            sb.cofre(&["repair", &s, "p.json", "--failed", "L0", "-o", "r1.json"])
                .code,
            0
        );
        let run = sb.cofre(&[
            "repair", &s, "r1.json", "--base", "p.json", "--failed", "L2", "-o", "r2.json",
        ]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let v = sb.cofre(&[
            "verify", &s, "r2.json", "--base", "p.json", "--base", "r1.json", "--failed", "L0,L2",
        ]);
        assert_eq!(v.code, 0, "{}", v.stdout);
        assert!(v.stdout.contains("INFO filled"), "{}", v.stdout);
    }

    /// A one-range scenario's plan claiming ranges (a move's copy, a
    /// tally) passed `verify`.
    #[test]
    fn range_claims_in_a_one_range_plan_fail() {
        let sb = Sandbox::new();
        let s = fixture("mixed-homog.json");
        assert_eq!(sb.cofre(&["plan", &s, "-o", "p.json"]).code, 0);
        let mut p = json(&sb, "p.json");
        p["moves"][0]["sensing_range"] = serde_json::json!(999.0);
        sb.write("claim.json", &p.to_string());
        let v = sb.cofre(&["verify", &s, "claim.json"]);
        assert_eq!(v.code, 1);
        assert!(v.stdout.contains("FAIL ranges"), "{}", v.stdout);
        let mut p = json(&sb, "p.json");
        p["summary"]["ranges"] = serde_json::json!([{"range": 180.0, "uavs": 30, "serving": 16}]);
        sb.write("tally.json", &p.to_string());
        assert_eq!(sb.cofre(&["verify", &s, "tally.json"]).code, 1);
        // Even its own range as a spacing.
        let mut p = json(&sb, "p.json");
        p["spacing"] = serde_json::json!(180.0);
        sb.write("own.json", &p.to_string());
        assert_eq!(sb.cofre(&["verify", &s, "own.json"]).code, 1);
    }

    /// A handful of tiny ranges made validation build millions of
    /// positions per range (34 s for 20 ranges); now the total over the
    /// range classes is bounded first. A fleet no class can serve says
    /// which range comes closest.
    #[test]
    fn range_classes_are_bounded_and_named() {
        let sb = Sandbox::new();
        let mut uavs: Vec<String> = (0..30)
            .map(|i| format!(r#"{{"id": "u{i}", "x": {}, "y": 500}}"#, 10 + 30 * i))
            .collect();
        for i in 0..20 {
            uavs.push(format!(
                r#"{{"id": "t{i}", "x": {}, "y": 100, "sensing_range": {}}}"#,
                10 + 30 * i,
                0.002 + 0.0001 * i as f64
            ));
        }
        sb.write(
            "tiny.json",
            &format!(
                r#"{{"region": {{"width": 1000, "height": 1000}}, "sensing_range": 180,
                "safety_distance": 0, "uavs": [{}]}}"#,
                uavs.join(", ")
            ),
        );
        sb.cofre(&["plan", "tiny.json", "-o", "x.json"])
            .assert_bad_input(&["tiny.json", "uavs", "range classes", "2000000"]);
        sb.write(
            "few.json",
            r#"{"region": {"width": 1000, "height": 1000}, "sensing_range": 50,
            "uavs": [{"id": "a", "x": 10, "y": 10, "sensing_range": 400},
                     {"id": "b", "x": 990, "y": 10, "sensing_range": 400},
                     {"id": "c", "x": 500, "y": 700}]}"#,
        );
        sb.cofre(&["plan", "few.json"])
            .assert_bad_input(&["few.json", "uavs", "400"]);
        assert!(!sb.path("x.json").exists());
    }
}

/// Six long-range UAVs near L1 and ten short-range ones near L2: `optimal`
/// spaces L1 by the long range and L2 by the short one; the plan verifies,
/// the verifier refuses false edge spacings, and a repair keeps them.
#[test]
fn spacings_mixed_edge_by_edge_verify_and_repair() {
    let mut uavs = Vec::new();
    for i in 0..6 {
        let t = 150.0 + 140.0 * i as f64;
        let mut u = Uav::new(format!("L{i}"), t + 20.0, 1000.0 - t);
        u.sensing_range = Some(300.0);
        uavs.push(u);
    }
    for i in 0..11 {
        let t = 60.0 + 90.0 * i as f64;
        uavs.push(Uav::new(format!("s{i}"), t + 20.0, t));
    }
    let s = Scenario::new(scenario(180.0, uavs)).unwrap();
    let p = Planner::new(&s)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap()
        .plan;
    assert_eq!(p.spacing, Some(180.0));
    assert_eq!(p.edge_spacings.len(), 1, "{:?}", p.edge_spacings);
    assert_eq!(
        (p.edge_spacings[0].edge, p.edge_spacings[0].spacing),
        (1, 300.0)
    );
    assert!(p.verified(), "{:?}", p.verification);
    // Claims the scenario does not back.
    let mut bad = p.clone();
    bad.edge_spacings[0].spacing = 250.0;
    assert_eq!(check_status(&bad, &s, CheckName::Scenario), Status::Fail);
    let mut bad = p.clone();
    bad.edge_spacings[0].edge = 3;
    assert_eq!(check_status(&bad, &s, CheckName::Scenario), Status::Fail);
    let mut bad = p.clone();
    bad.edge_spacings.push(bad.edge_spacings[0].clone());
    assert_eq!(check_status(&bad, &s, CheckName::Scenario), Status::Fail);
    let mut bad = p.clone();
    bad.edge_spacings.clear();
    assert_eq!(check_status(&bad, &s, CheckName::Positions), Status::Fail);
    // A repair keeps the mixed spacings and verifies against its base.
    let lost = [p.moves[0].uav.clone()];
    let fixed = cofre::plan::repair::repair(&s, &p, &[], &lost)
        .unwrap()
        .plan;
    assert_eq!(fixed.edge_spacings, p.edge_spacings);
    let bases = std::slice::from_ref(&p);
    assert!(cofre::plan::verify::verify_repair(&s, &fixed, bases, &lost).passed);
}

/// The review's case, shrunk: a spoke 50.0022 m long spaced at 50 m left
/// its corner 2.2 mm out of reach (the gap fill took a 30 m UAV's
/// neighbouring position as seeing 50 m), and `plan` exited 0 on the
/// uncertified barrier. The plan is now certified, and it verifies.
#[test]
fn a_spoke_just_longer_than_its_spacing_is_still_covered() {
    let sb = Sandbox::new();
    sb.write(
        "tri.json",
        r#"{"regions": [{"id": "tri", "layout": "diagonals",
              "polygon": [[70.0022, 35], [-50.0022, 0], [-20, -35]]}],
            "sensing_range": 30, "safety_distance": 3, "speed": 10,
            "uavs": [{"id": "big", "x": 0, "y": 0, "sensing_range": 50},
                     {"id": "u1", "x": 43.1692, "y": 21.5839},
                     {"id": "u2", "x": 16.3362, "y": 8.1679},
                     {"id": "u3", "x": -5.1158, "y": -8.9527},
                     {"id": "extra", "x": -15.0022, "y": 5.0}]}"#,
    );
    let run = sb.cofre(&["plan", "tri.json", "-o", "p.json"]);
    let plan: serde_json::Value = serde_json::from_str(&sb.read("p.json")).unwrap();
    assert_eq!(plan["summary"]["certified"], true, "{}", run.stdout);
    assert_eq!(run.code, 0, "{}", run.stdout);
    let run = sb.cofre(&["verify", "tri.json", "p.json"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
}
