//! Barrier guarantees end to end: certificates of optimal plans, critical
//! UAVs and their holes, intruders, repair — library and real binary.

use crate::common::Sandbox;
use cofre::barrier::certificate::{certify, is_certified};
use cofre::barrier::disks::SENSING_TOLERANCE;
use cofre::geometry::Point;
use cofre::plan::Plan;
use cofre::plan::generate::{GenerateParams, generate};
use cofre::plan::scenario::Scenario;
use cofre::solvers::Solver;
use cofre::solvers::Timing;
use serde_json::{Value, json};
use strum::VariantArray;

fn scenario(side: f64, range: f64, uavs: Option<usize>, seed: u64) -> Scenario {
    generate(&GenerateParams {
        width: side,
        height: side * 0.75,
        sensing_range: range,
        uavs,
        seed,
        safety_distance: 3.0,
        speed: 10.0,
        ..Default::default()
    })
    .unwrap()
}

fn optimal(s: &Scenario) -> Plan {
    cofre::Planner::new(s)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap()
        .plan
}

fn radius(s: &Scenario) -> f64 {
    s.sensing_range() * (1.0 + SENSING_TOLERANCE)
}

/// Every optimal plan over a spread of regions, ranges and seeds certifies;
/// each critical UAV's loss opens a hole the witness path goes through.
#[test]
fn optimal_plans_certify_and_their_critical_uavs_open_holes() {
    for (k, (side, range)) in [
        (1000.0, 180.0),
        (800.0, 95.0),
        (1200.0, 310.0),
        (500.0, 60.0),
    ]
    .into_iter()
    .enumerate()
    {
        for seed in 0..4 {
            let s = scenario(side, range, None, seed + 10 * k as u64);
            let plan = optimal(&s);
            assert!(plan.summary.certified, "{side} {range} seed {seed}");
            let formation: Vec<(String, Point)> =
                plan.moves.iter().map(|m| (m.uav.clone(), m.to)).collect();
            let report = cofre::barrier::failures::failure_tolerance(
                &s.terrain().sites[0].region,
                &formation,
                radius(&s),
                1,
            )
            .unwrap();
            // The paper's spacing leaves the two S-corner UAVs critical.
            assert_eq!(
                report.critical.len(),
                2,
                "{side} {range}: {:?}",
                report.critical
            );
            for lost in &report.critical {
                let gone = formation.iter().find(|f| &f.0 == lost).unwrap().1;
                let rest: Vec<Point> = formation
                    .iter()
                    .filter(|f| &f.0 != lost)
                    .map(|f| f.1)
                    .collect();
                let c = certify(&s.terrain().sites[0].region, &rest, radius(&s)).unwrap();
                assert!(!c.certified);
                let w = c.witness.expect("a witness path");
                // Through the hole: with the lost disk back, the witness is seen.
                let through = w.path.windows(2).any(|seg| {
                    cofre::geometry::Segment::new(
                        Point::new(seg[0][0], seg[0][1]),
                        Point::new(seg[1][0], seg[1][1]),
                    )
                    .distance_to(gone)
                        <= s.sensing_range()
                });
                assert!(through, "witness {:?} misses the hole at {gone:?}", w.path);
            }
        }
    }
}

#[test]
fn repair_restores_a_broken_barrier_and_verifies() {
    for (uavs, strategy) in [
        (None, cofre::plan::repair::Strategy::Shift),
        (Some(22), cofre::plan::repair::Strategy::Spares),
    ] {
        let s = scenario(1000.0, 180.0, uavs, 3);
        let plan = optimal(&s);
        let formation: Vec<(String, Point)> =
            plan.moves.iter().map(|m| (m.uav.clone(), m.to)).collect();
        let critical = cofre::barrier::failures::failure_tolerance(
            &s.terrain().sites[0].region,
            &formation,
            radius(&s),
            1,
        )
        .unwrap()
        .critical;
        let fixed = cofre::plan::repair::repair(&s, &plan, &[], &critical).unwrap();
        assert_eq!(fixed.strategy, strategy);
        let bases = std::slice::from_ref(&plan);
        let v = cofre::plan::verify::verify_repair(&s, &fixed.plan, bases, &critical);
        assert!(v.passed, "{}", v.report());
        assert!(
            is_certified(
                &s.terrain().sites[0].region,
                &fixed.plan.formation(),
                radius(&s)
            )
            .unwrap()
        );
    }
}

/// Thousands of intruders, all detected by a certified formation.
#[test]
fn certified_formations_detect_every_intruder() {
    for seed in 0..3 {
        let s = scenario(1000.0, 150.0, None, seed);
        let plan = optimal(&s);
        assert!(plan.summary.certified);
        let report = cofre::barrier::intruders::simulate(
            &s.terrain().sites[0].region,
            &plan.formation(),
            radius(&s),
            1500,
            seed,
        );
        assert!(report.all_detected, "{:?}", report.kinds);
        assert_eq!(report.kinds.iter().map(|k| k.tried).sum::<usize>(), 6000);
    }
}

/// An empty position at a corner: undetected intruders, all through the hole.
#[test]
fn an_empty_corner_position_lets_intruders_through_it() {
    let s = scenario(1000.0, 180.0, None, 5);
    let plan = optimal(&s);
    let corner = plan.moves.iter().find(|m| m.position == "p1").unwrap();
    let hole = corner.to;
    let rest: Vec<Point> = plan
        .moves
        .iter()
        .filter(|m| m.position != "p1")
        .map(|m| m.to)
        .collect();
    let report = cofre::barrier::intruders::simulate(
        &s.terrain().sites[0].region,
        &rest,
        radius(&s),
        2000,
        1,
    );
    let missed: Vec<&Vec<[f64; 2]>> = report.kinds.iter().flat_map(|k| &k.undetected).collect();
    assert!(!missed.is_empty());
    for path in missed {
        let near = path.windows(2).any(|seg| {
            cofre::geometry::Segment::new(
                Point::new(seg[0][0], seg[0][1]),
                Point::new(seg[1][0], seg[1][1]),
            )
            .distance_to(hole)
                <= s.sensing_range()
        });
        assert!(near, "{path:?} got through elsewhere than the hole");
    }
}

/// The commands: exit codes, outputs, and bad input.
#[test]
fn certify_intrude_verify_failures_and_repair_through_the_binary() {
    let sb = Sandbox::new();
    assert_eq!(sb.cofre(&["demo", "--out", "d"]).code, 0);
    let plan: Value = serde_json::from_str(&sb.read("d/plan-optimal.json")).unwrap();
    assert_eq!(plan["summary"]["certified"], Value::Bool(true));

    let run = sb.cofre(&[
        "certify",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let c: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(c["certified"], Value::Bool(true));

    // Drop the UAV on p1 (r from S1): a points file with a hole.
    let moves = plan["moves"].as_array().unwrap();
    let corner_uav = moves.iter().find(|m| m["position"] == "p1").unwrap()["uav"]
        .as_str()
        .unwrap()
        .to_string();
    let points: Vec<Value> = moves
        .iter()
        .filter(|m| m["uav"] != corner_uav.as_str())
        .map(|m| m["to"].clone())
        .collect();
    sb.write("hole.json", &serde_json::to_string(&points).unwrap());
    let run = sb.cofre(&[
        "certify",
        "d/scenario.json",
        "hole.json",
        "--svg",
        "hole.svg",
    ]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.starts_with("NOT certified"), "{}", run.stdout);
    let svg = sb.read("hole.svg");
    assert!(svg.starts_with("<svg") && svg.contains("<polyline"));

    let run = sb.cofre(&[
        "verify",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--failures",
        "1",
    ]);
    assert_eq!(run.code, 0);
    assert!(run.stdout.contains("PASS certificate"), "{}", run.stdout);
    assert!(
        run.stdout
            .contains("INFO failures: K = 1: 2 of 16 UAVs are critical alone"),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains(&corner_uav));

    let run = sb.cofre(&["intrude", "d/plan-optimal.json", "--paths", "500", "--json"]);
    assert_eq!(run.code, 0);
    let report: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(report["all_detected"], Value::Bool(true));
    assert_eq!(report["kinds"].as_array().unwrap().len(), 4);

    let run = sb.cofre(&[
        "repair",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--failed",
        &corner_uav,
        "-o",
        "r.json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let run = sb.cofre(&[
        "verify",
        "d/scenario.json",
        "r.json",
        "--base",
        "d/plan-optimal.json",
        "--failed",
        &corner_uav,
    ]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    assert!(run.stdout.contains("PASS repair"));
    // Without its base, a repair plan cannot verify, and says what it needs.
    let run = sb.cofre(&["verify", "d/scenario.json", "r.json"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.contains("FAIL repair") && run.stdout.contains("--base"));
    let run = sb.cofre(&["intrude", "d/scenario.json", "r.json", "--paths", "500"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    // The older form, plan alone, still runs, and says whose values it uses.
    let run = sb.cofre(&["intrude", "r.json", "--paths", "500"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    assert!(run.stderr.contains("no scenario given"), "{}", run.stderr);

    // Bad input: exit 2, one line, nothing written.
    sb.write("bad-points.json", "[[1, 2], [3, \"x\"]]");
    sb.cofre(&["certify", "d/scenario.json", "bad-points.json"])
        .assert_bad_input(&["bad-points.json", "[1][1]"]);
    sb.cofre(&["intrude", "d/plan-optimal.json", "--paths", "0"])
        .assert_bad_input(&["--paths 0"]);
    sb.cofre(&[
        "verify",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--failures",
        "3",
    ])
    .assert_bad_input(&["--failures 3"]);
    let run = sb.cofre(&[
        "repair",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--failed",
        "u99",
        "-o",
        "r2.json",
    ]);
    run.assert_bad_input(&["u99", "plan-optimal.json"]);
    assert!(!sb.path("r2.json").exists());
    // A doctored repair plan: its formation names a UAV the scenario lacks.
    let mut doctored: Value = serde_json::from_str(&sb.read("r.json")).unwrap();
    doctored["repair"]["formation"][0]["uav"] = "u77".into();
    sb.write("doctored.json", &doctored.to_string());
    let run = sb.cofre(&[
        "verify",
        "d/scenario.json",
        "doctored.json",
        "--base",
        "d/plan-optimal.json",
        "--failed",
        &corner_uav,
    ]);
    assert_eq!(run.code, 1);
    assert!(run.stdout.contains("FAIL repair"), "{}", run.stdout);
}

/// A point merged into a position up to the safety distance away once left
/// its edge's `from` corner more than `r` from every position: 432 gaps
/// over 400 random convex hexagons (a side shorter than the safety
/// distance, two corners' first points merged), every layout, r = 500 and
/// d = 3, 100 or 300 m. Every edge of every layout is now covered.
#[test]
fn merges_leave_no_edge_uncovered() {
    use cofre::barrier::{
        Terrain, coverage::edge_gaps, layout::LayoutKind, potential_positions::potential_positions,
        region::Region,
    };
    let mut state = 1u64;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut checked, mut gaps) = (0, Vec::new());
    for trial in 0..400 {
        let mut angles: Vec<f64> = (0..6).map(|_| next() * std::f64::consts::TAU).collect();
        angles.sort_by(f64::total_cmp);
        let radius = 1000.0 + 2000.0 * next();
        let corners: Vec<Point> = angles
            .iter()
            .map(|a| Point::new(5000.0 + radius * a.cos(), 5000.0 + radius * a.sin()))
            .collect();
        let Ok(region) = Region::from_corners("h", corners) else {
            continue;
        };
        for kind in LayoutKind::VARIANTS.iter().copied() {
            let Ok(field) = Terrain::single(region.clone(), kind) else {
                continue;
            };
            for d in [3.0, 100.0, 300.0] {
                let centres: Vec<Point> = potential_positions(&field, 500.0, d)
                    .iter()
                    .map(|p| p.point)
                    .collect();
                for (k, e) in field.sites[0].layout.edges.iter().enumerate() {
                    checked += 1;
                    let g = edge_gaps(e, &centres, 500.0);
                    if !g.is_empty() {
                        gaps.push(format!("hexagon {trial} {kind:?} d {d} edge {k}: {g:?}"));
                    }
                }
            }
        }
    }
    assert!(checked > 10_000, "{checked} edges checked");
    assert!(
        gaps.is_empty(),
        "{} of {checked} edges: {:?}",
        gaps.len(),
        &gaps[..gaps.len().min(5)]
    );
}

#[test]
fn a_u_shaped_region_that_leaks_has_a_witness() {
    let sb = Sandbox::new();
    sb.write(
        "u.json",
        &json!({"region": {"polygon": [[0,0],[120,0],[120,90],[90,90],[90,30],[30,30],[30,90],[0,90]]},
                "layout": "perimeter", "sensing_range": 15, "safety_distance": 0.0,
                "uavs": (0..36).map(|k| json!({"id": format!("u{k}"), "x": 0, "y": 0})).collect::<Vec<_>>()})
        .to_string(),
    );
    sb.write("pts.json", "[[79.8,34.9],[99.5,17.5],[119.2,-0.6]]");
    let run = sb.cofre(&["certify", "u.json", "pts.json", "--json"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    let c: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(c["certified"], json!(false));
    assert!(
        c["witness"]["path"]
            .as_array()
            .is_some_and(|p| p.len() >= 2),
        "{c}"
    );
}
