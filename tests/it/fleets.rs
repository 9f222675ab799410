//! Mixed fleets: UAVs with speeds of their own, and the time to form
//! (`--objective makespan`), against brute force, the distance objective and
//! the verifier.

use crate::common::{Rng, Sandbox};
use cofre::barrier::potential_positions::potential_positions;
use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
use cofre::geometry::Point;
use cofre::plan::generate::{GenerateParams, generate, generate_file};
use cofre::plan::pipeline::{DeconflictOptions, Planner};
use cofre::plan::scenario::Scenario;
use cofre::solvers::{Assignment, Fate, Instance, Solver, Timing, bottleneck, optimal};

/// (time of the last arrival, total distance) of an assignment.
fn score(a: &Assignment, starts: &[Point], targets: &[Point], speeds: &[f64]) -> (f64, f64) {
    let (mut last, mut total) = (0.0f64, 0.0);
    for (u, f) in a.fates.iter().enumerate() {
        if let Fate::Serves(p) = f {
            let d = starts[u].distance(targets[*p]);
            last = last.max(d / speeds[u]);
            total += d;
        }
    }
    (last, total)
}

/// Every injective map of positions to UAVs: the least makespan, then the
/// least total at it.
fn brute_force(starts: &[Point], targets: &[Point], speeds: &[f64]) -> (f64, f64) {
    fn go(
        p: usize,
        used: &mut Vec<bool>,
        chosen: &mut Vec<usize>,
        ctx: (&[Point], &[Point], &[f64]),
        best: &mut (f64, f64),
    ) {
        let (starts, targets, speeds) = ctx;
        if p == targets.len() {
            let mut fates = vec![Fate::Idle; starts.len()];
            for (q, &u) in chosen.iter().enumerate() {
                fates[u] = Fate::Serves(q);
            }
            let s = score(&Assignment { fates }, starts, targets, speeds);
            if s.0 < best.0 || (s.0 == best.0 && s.1 < best.1) {
                *best = s;
            }
            return;
        }
        for u in 0..starts.len() {
            if !used[u] {
                used[u] = true;
                chosen.push(u);
                go(p + 1, used, chosen, ctx, best);
                chosen.pop();
                used[u] = false;
            }
        }
    }
    let mut best = (f64::INFINITY, f64::INFINITY);
    go(
        0,
        &mut vec![false; starts.len()],
        &mut Vec::new(),
        (starts, targets, speeds),
        &mut best,
    );
    best
}

#[test]
fn makespan_is_the_brute_force_optimum_on_small_mixed_fleets() {
    let mut rng = Rng(41);
    let terrain = Terrain::single(Region::new(100.0, 60.0), LayoutKind::Diagonals).unwrap();
    let mut checked = 0;
    for case in 0..60 {
        // 3 to 5 positions, one or two spare UAVs, speeds 1 to 20 m/s.
        let r = [120.0, 70.0][case % 2];
        let positions = potential_positions(&terrain, r, 0.0);
        let n = positions.len();
        if n > 5 {
            continue;
        }
        let k = n + case % 3;
        let starts: Vec<Point> = (0..k)
            .map(|_| Point::new(rng.unit() * 100.0, rng.unit() * 60.0))
            .collect();
        let speeds: Vec<f64> = (0..k).map(|_| 1.0 + 19.0 * rng.unit()).collect();
        let targets: Vec<Point> = positions.iter().map(|p| p.point).collect();
        let instance = Instance {
            terrain: &terrain,
            starts: &starts,
            positions: &positions,
        };
        let a = bottleneck::makespan(&instance, &speeds).unwrap();
        let got = score(&a, &starts, &targets, &speeds);
        let want = brute_force(&starts, &targets, &speeds);
        assert_eq!(got.0, want.0, "case {case}: makespan");
        assert!(
            (got.1 - want.1).abs() <= 1e-9 * want.1,
            "case {case}: total {} against {}",
            got.1,
            want.1
        );
        // Every position filled once.
        let filled: usize = a
            .fates
            .iter()
            .filter(|f| matches!(f, Fate::Serves(_)))
            .count();
        assert_eq!(filled, n);
        // The distance optimum never forms sooner.
        let o = optimal(&instance).unwrap();
        assert!(score(&o, &starts, &targets, &speeds).0 >= got.0);
        checked += 1;
    }
    assert!(checked >= 40, "only {checked} cases were small enough");
}

#[test]
fn one_speed_for_all_is_the_bottleneck_exactly() {
    let mut rng = Rng(5);
    let terrain = Terrain::single(Region::new(300.0, 300.0), LayoutKind::Diagonals).unwrap();
    let positions = potential_positions(&terrain, 25.0, 0.0);
    let starts: Vec<Point> = (0..positions.len() + 6)
        .map(|_| Point::new(rng.unit() * 300.0, rng.unit() * 300.0))
        .collect();
    let instance = Instance {
        terrain: &terrain,
        starts: &starts,
        positions: &positions,
    };
    let same = bottleneck::makespan(&instance, &vec![7.5; starts.len()]).unwrap();
    assert_eq!(same, bottleneck(&instance).unwrap());
}

/// A generated scenario whose UAVs get speeds: every third flies at 25 m/s,
/// every third at 4 m/s, the rest at the scenario's 10 m/s.
fn mixed(seed: u64, range: f64) -> Scenario {
    let mut s = generate_file(&GenerateParams {
        width: 1000.0,
        height: 1000.0,
        sensing_range: range,
        uavs: None,
        seed,
        safety_distance: 3.0,
        speed: 10.0,
        ..Default::default()
    })
    .unwrap();
    let extra = s.uavs.len() / 3;
    // More UAVs than positions, so that speed can choose who flies.
    for i in 0..extra {
        let u = s.uavs[i].clone();
        let mut spare = cofre::plan::scenario::Uav::new(format!("s{i}"), u.y, u.x);
        spare.speed = None;
        s.uavs.push(spare);
    }
    for (i, u) in s.uavs.iter_mut().enumerate() {
        u.speed = match i % 3 {
            0 => Some(25.0),
            1 => Some(4.0),
            _ => None,
        };
    }
    Scenario::new(s).unwrap()
}

#[test]
fn mixed_fleets_plan_verify_and_form_sooner_with_the_makespan_objective() {
    for seed in 0..4 {
        let s = mixed(seed, 120.0);
        let fast = Planner::new(&s)
            .solver(Solver::Bottleneck)
            .timing(Timing::SameSpeed)
            .deconflict(DeconflictOptions::default())
            .plan()
            .unwrap()
            .plan;
        let short = Planner::new(&s)
            .solver(Solver::Optimal)
            .timing(Timing::SameSpeed)
            .deconflict(DeconflictOptions::default())
            .plan()
            .unwrap()
            .plan;
        for p in [&fast, &short] {
            let v = cofre::plan::verify::verify(&s, p, &[]);
            assert!(v.passed, "seed {seed}: {:?}", v.checks);
            // Each move at its own UAV's speed (before any delay).
            for m in &p.moves {
                let u = s.uavs().iter().find(|u| u.id == m.uav).unwrap();
                let flight = m.arrive - m.depart;
                if m.waypoints.is_none() && m.distance > 0.0 {
                    let v = m.distance / flight;
                    assert!(
                        (v - s.speed_of(u)).abs() <= 1e-9 * s.speed_of(u),
                        "{} at {v}",
                        m.uav
                    );
                }
            }
        }
        // Without delays or layers the makespan is the slowest arrival.
        let undelayed = |p: &cofre::plan::Plan| {
            p.moves
                .iter()
                .map(|m| {
                    let u = s.uavs().iter().find(|u| u.id == m.uav).unwrap();
                    m.distance / s.speed_of(u)
                })
                .fold(0.0, f64::max)
        };
        assert!(
            undelayed(&fast) <= undelayed(&short) * (1.0 + 1e-12),
            "seed {seed}"
        );
        assert!(fast.summary.total_distance >= short.summary.total_distance * (1.0 - 1e-9));
    }
    // The objective matters on these fleets: at least one seed forms
    // strictly sooner.
    let s = mixed(1, 120.0);
    let t = |solver| {
        let p = Planner::new(&s)
            .solver(solver)
            .timing(Timing::SameSpeed)
            .deconflict(DeconflictOptions::default())
            .plan()
            .unwrap()
            .plan;
        p.moves
            .iter()
            .map(|m| m.distance / s.speed_of(s.uavs().iter().find(|u| u.id == m.uav).unwrap()))
            .fold(0.0, f64::max)
    };
    assert!(t(Solver::Bottleneck) < 0.9 * t(Solver::Optimal));
}

#[test]
fn synchronized_flights_arrive_when_the_slowest_needed_uav_can() {
    let s = mixed(2, 180.0);
    let p = Planner::new(&s)
        .solver(Solver::Optimal)
        .timing(Timing::Synchronized)
        .deconflict(DeconflictOptions::default())
        .plan()
        .unwrap()
        .plan;
    let latest = p
        .moves
        .iter()
        .map(|m| m.distance / s.speed_of(s.uavs().iter().find(|u| u.id == m.uav).unwrap()))
        .fold(0.0, f64::max);
    for m in &p.moves {
        if m.waypoints.is_none() {
            assert_eq!(m.arrive - m.delay, latest, "{}", m.uav);
        }
    }
    assert!(cofre::plan::verify::verify(&s, &p, &[]).passed);
}

#[test]
fn the_verifier_holds_each_uav_to_its_own_speed_and_the_cli_checks_it() {
    let sb = Sandbox::new();
    let s = mixed(3, 180.0);
    sb.write("mixed.json", &serde_json::to_string(&s).unwrap());
    let run = sb.cofre(&[
        "plan",
        "mixed.json",
        "--objective",
        "makespan",
        "-o",
        "plan.json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let run = sb.cofre(&["verify", "mixed.json", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    // The same plan against a fleet where a UAV that moves is slower: its
    // move is now too fast.
    let plan: serde_json::Value = serde_json::from_str(&sb.read("plan.json")).unwrap();
    let mover = plan["moves"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["distance"].as_f64().unwrap() > 1.0)
        .unwrap()["uav"]
        .as_str()
        .unwrap()
        .to_string();
    let mut slow = s.file().clone();
    slow.uavs.iter_mut().find(|u| u.id == mover).unwrap().speed = Some(1.0);
    sb.write("slow.json", &serde_json::to_string(&slow).unwrap());
    let run = sb.cofre(&["verify", "slow.json", "plan.json"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(
        run.stdout.contains(&format!("{mover}: ")) && run.stdout.contains("above the limit 1"),
        "{}",
        run.stdout
    );
    // A bad speed names its UAV.
    let mut bad = s.file().clone();
    bad.uavs[4].speed = Some(-2.0);
    sb.write("bad.json", &serde_json::to_string(&bad).unwrap());
    sb.cofre(&["plan", "bad.json", "-o", "x.json"])
        .assert_bad_input(&["bad.json", "uavs[4].speed", "-2"]);
    assert!(!sb.path("x.json").exists());
    // The makespan objective is the bottleneck's; other solvers minimise distance.
    sb.cofre(&[
        "plan",
        "mixed.json",
        "--objective",
        "makespan",
        "--solver",
        "greedy",
    ])
    .assert_bad_input(&["--objective makespan", "bottleneck"]);
    sb.cofre(&["plan", "mixed.json", "--objective", "speed"])
        .assert_bad_input(&["--objective", "distance, makespan"]);
    sb.cofre(&[
        "plan",
        "mixed.json",
        "--objective",
        "makespan",
        "--solver",
        "optimal",
    ])
    .assert_bad_input(&["--objective makespan", "--solver optimal"]);
    sb.cofre(&[
        "plan",
        "mixed.json",
        "--objective",
        "distance",
        "--solver",
        "bottleneck",
    ])
    .assert_bad_input(&["--objective distance", "bottleneck"]);
    // `--solver bottleneck` alone keeps working, as it always did.
    assert_eq!(
        sb.cofre(&[
            "plan",
            "mixed.json",
            "--solver",
            "bottleneck",
            "-o",
            "b.json"
        ])
        .code,
        0
    );
}

/// A sensor cone instead of a range: the range is the footprint at the
/// altitude, the altitude without one is the best in the band, and the plan
/// is the plan of the disk scenario with that range and altitude.
#[test]
fn a_sensor_cone_plans_as_its_footprint_at_the_best_altitude() {
    let sb = Sandbox::new();
    let disk = generate(&GenerateParams {
        width: 800.0,
        height: 600.0,
        sensing_range: 100.0,
        uavs: Some(40),
        seed: 9,
        safety_distance: 3.0,
        speed: 10.0,
        ..Default::default()
    })
    .unwrap();
    let mut cone: serde_json::Value = serde_json::to_value(&disk).unwrap();
    cone.as_object_mut().unwrap().remove("sensing_range");
    // θ = 30°, R = 200 m: the best height is R·cos θ ≈ 173.2 m, the
    // footprint R·sin θ = 100 m.
    cone["sensor"] = serde_json::json!({"half_angle_deg": 30, "max_range": 200});
    sb.write("cone.json", &cone.to_string());
    let run = sb.cofre(&["plan", "cone.json", "-o", "cone-plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan: serde_json::Value = serde_json::from_str(&sb.read("cone-plan.json")).unwrap();
    let h = plan["altitude"].as_f64().unwrap();
    assert!((h - 200.0 * 30f64.to_radians().cos()).abs() < 1e-9, "{h}");
    let r = plan["sensing_range"].as_f64().unwrap();
    assert!((r - 100.0).abs() < 1e-9, "{r}");
    // The disk scenario with that range and altitude: the same moves.
    let mut same = disk.file().clone();
    same.sensing_range = Some(r);
    same.altitude = Some(h);
    sb.write("disk.json", &serde_json::to_string(&same).unwrap());
    let run = sb.cofre(&["plan", "disk.json", "-o", "disk-plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let disk_plan: serde_json::Value = serde_json::from_str(&sb.read("disk-plan.json")).unwrap();
    assert_eq!(plan["moves"], disk_plan["moves"]);
    assert_eq!(plan["positions"], disk_plan["positions"]);
    // The cone scenario verifies its plan (and the disk one's: same facts).
    assert_eq!(sb.cofre(&["verify", "cone.json", "cone-plan.json"]).code, 0);
    assert_eq!(sb.cofre(&["verify", "cone.json", "disk-plan.json"]).code, 0);
    // A band that excludes the best height: its nearer end.
    cone["sensor"]["max_altitude"] = serde_json::json!(120);
    sb.write("low.json", &cone.to_string());
    let run = sb.cofre(&["plan", "low.json", "-o", "low-plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let low: serde_json::Value = serde_json::from_str(&sb.read("low-plan.json")).unwrap();
    assert_eq!(low["altitude"].as_f64(), Some(120.0));
    let want = 120.0 * 30f64.to_radians().tan();
    assert!((low["sensing_range"].as_f64().unwrap() - want).abs() < 1e-9);
    // Bad sensors and altitudes: one line naming the field.
    for (patch, needles) in [
        (
            serde_json::json!({"sensor": {"half_angle_deg": 95, "max_range": 200}}),
            vec!["sensor.half_angle_deg", "95"],
        ),
        (
            serde_json::json!({"sensor": {"half_angle_deg": 30, "max_range": -1}}),
            vec!["sensor.max_range", "-1"],
        ),
        (
            serde_json::json!({"sensor": {"half_angle_deg": 30, "max_range": 200}, "altitude": 250}),
            vec!["altitude", "250", "band"],
        ),
        (
            serde_json::json!({"sensor": {"half_angle_deg": 30, "max_range": 200}, "sensing_range": 50}),
            vec!["sensing_range", "50", "footprint"],
        ),
        (
            serde_json::json!({"sensor": {"half_angle_deg": 30, "max_range": 200, "colour": 1}}),
            vec!["colour"],
        ),
        (
            serde_json::json!({"sensor": [30, 200]}),
            vec!["sensor", "expected an object"],
        ),
        (
            serde_json::json!({"sensor": {"half_angle_deg": 40, "max_range": 1e7}}),
            vec!["sensor.max_range", "max_altitude"],
        ),
    ] {
        let mut bad = cone.clone();
        bad.as_object_mut().unwrap().remove("sensor");
        for (k, v) in patch.as_object().unwrap() {
            bad[k] = v.clone();
        }
        sb.write("bad.json", &bad.to_string());
        sb.cofre(&["plan", "bad.json", "-o", "bad-plan.json"])
            .assert_bad_input(&[&["bad.json"][..], &needles[..]].concat());
        assert!(!sb.path("bad-plan.json").exists());
    }
}

/// The fleet-scale threshold search against the dense one: the same time to
/// form exactly, and the same total to the auction's gap, on instances with
/// mixed and with equal speeds, several layouts and spare UAVs.
#[test]
fn the_line_makespan_agrees_with_the_dense_one() {
    use cofre::solvers::line_bottleneck::line_makespan;
    let mut checked = 0;
    for (seed, range, layout, spare, mixed) in [
        (1, 8.0, LayoutKind::Diagonals, 0, true),
        (2, 7.0, LayoutKind::Diagonals, 40, true),
        (3, 9.0, LayoutKind::Steiner, 10, true),
        (4, 14.0, LayoutKind::Perimeter, 0, true),
        (5, 9.0, LayoutKind::Diagonals, 0, false),
        (6, 9.0, LayoutKind::Mst, 25, false),
    ] {
        let s = generate(&GenerateParams {
            width: 700.0,
            height: 500.0,
            sensing_range: range,
            uavs: None,
            seed,
            safety_distance: 3.0,
            speed: 10.0,
            layout,
            ..Default::default()
        })
        .unwrap();
        let positions = s.positions();
        let terrain = s.terrain();
        let mut rng = Rng(seed);
        let mut starts = s.starts();
        for _ in 0..spare {
            starts.push(Point::new(rng.unit() * 700.0, rng.unit() * 500.0));
        }
        let speeds: Vec<f64> = (0..starts.len())
            .map(|j| {
                if mixed {
                    [4.0, 10.0, 23.0][j % 3]
                } else {
                    10.0
                }
            })
            .collect();
        let instance = Instance {
            terrain,
            starts: &starts,
            positions: &positions,
        };
        let targets: Vec<Point> = positions.iter().map(|p| p.point).collect();
        let fleet = line_makespan(&instance, &speeds).unwrap();
        let dense = bottleneck::makespan(&instance, &speeds).unwrap();
        let (f, d) = (
            score(&fleet, &starts, &targets, &speeds),
            score(&dense, &starts, &targets, &speeds),
        );
        assert_eq!(f.0, d.0, "seed {seed}: time to form");
        assert!(
            (f.1 - d.1).abs() <= 1e-9 * d.1,
            "seed {seed}: total {} against {}",
            f.1,
            d.1
        );
        let mut hosts = vec![0; positions.len()];
        for fate in &fleet.fates {
            if let Fate::Serves(p) = fate {
                hosts[*p] += 1;
            }
        }
        assert!(
            hosts.iter().all(|&h| h == 1),
            "seed {seed}: every position once"
        );
        checked += positions.len();
    }
    assert!(checked > 1000, "{checked} positions in all");
}

/// Flight files fly each UAV at its own speed: a mixed fleet's fast UAVs
/// are not slowed to the scenario's speed in their missions.
#[test]
fn exported_missions_keep_each_uavs_own_speed() {
    let sb = Sandbox::new();
    let s = mixed(3, 180.0);
    sb.write("mixed.json", &serde_json::to_string(&s).unwrap());
    let run = sb.cofre(&["plan", "mixed.json", "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let run = sb.cofre(&[
        "export",
        "mixed.json",
        "plan.json",
        "--format",
        "qgc",
        "--origin",
        "1.6,48.3",
        "--altitude",
        "30",
        "--out",
        "qgc",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan: serde_json::Value = serde_json::from_str(&sb.read("plan.json")).unwrap();
    let mut fast_checked = 0;
    for m in plan["moves"].as_array().unwrap() {
        let id = m["uav"].as_str().unwrap();
        let own = s.speed_of(s.uavs().iter().find(|u| u.id == id).unwrap());
        if m["distance"].as_f64().unwrap() < 1.0 || m.get("waypoints").is_some() || own <= s.speed()
        {
            continue;
        }
        let qgc: serde_json::Value =
            serde_json::from_str(&sb.read(&format!("qgc/{id}.plan"))).unwrap();
        let set: Vec<f64> = qgc["mission"]["items"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|i| i["command"] == 178)
            .map(|i| i["params"][1].as_f64().unwrap())
            .collect();
        assert!(!set.is_empty(), "{id}: no speed item");
        for v in set {
            assert!(
                (v - own).abs() <= 1e-6 * own,
                "{id}: mission speed {v}, its own {own}"
            );
        }
        fast_checked += 1;
    }
    assert!(fast_checked > 0);
}

/// Every position already has a UAV on it, and there are spares: the time
/// to form is 0 and nothing flies (the restricted auction once fought a
/// price war of tiny ε here for minutes).
#[test]
fn the_line_makespan_of_a_fleet_already_in_place_is_zero() {
    use cofre::solvers::line_bottleneck::line_makespan;
    let terrain = Terrain::single(Region::new(600.0, 400.0), LayoutKind::Diagonals).unwrap();
    let positions = potential_positions(&terrain, 6.0, 3.0);
    let mut starts: Vec<Point> = positions.iter().map(|p| p.point).collect();
    let mut rng = Rng(8);
    for _ in 0..40 {
        starts.push(Point::new(rng.unit() * 600.0, rng.unit() * 400.0));
    }
    let instance = Instance {
        terrain: &terrain,
        starts: &starts,
        positions: &positions,
    };
    let a = line_makespan(&instance, &vec![10.0; starts.len()]).unwrap();
    let targets: Vec<Point> = positions.iter().map(|p| p.point).collect();
    assert_eq!(
        score(&a, &starts, &targets, &vec![10.0; starts.len()]),
        (0.0, 0.0)
    );
    let idle = a.fates.iter().filter(|f| matches!(f, Fate::Idle)).count();
    assert_eq!(idle, 40);
}

/// `--altitude auto` flies a sensor cone at the altitude of its largest
/// footprint (the fewest positions); `verify` given the same flag agrees,
/// without it the plan's altitude is not the scenario's; a number is held
/// to the sensor's band; `auto` without a sensor is refused.
#[test]
fn altitude_auto_takes_the_largest_footprint() {
    let sb = Sandbox::new();
    let mut rng = Rng(9);
    let uavs: Vec<String> = (0..60)
        .map(|i| {
            format!(
                r#"{{"id": "u{i}", "x": {}, "y": {}}}"#,
                1000.0 * rng.unit(),
                1000.0 * rng.unit()
            )
        })
        .collect();
    let scenario = format!(
        r#"{{"region": {{"width": 1000, "height": 1000}}, "safety_distance": 3,
        "sensor": {{"half_angle_deg": 40, "max_range": 200}}, "altitude": 60,
        "uavs": [{}]}}"#,
        uavs.join(", ")
    );
    sb.write("cone.json", &scenario);
    let low = sb.cofre(&["plan", "cone.json", "-o", "low.json"]);
    assert_eq!(low.code, 0, "{}", low.stderr);
    let best = sb.cofre(&["plan", "cone.json", "--altitude", "auto", "-o", "best.json"]);
    assert_eq!(best.code, 0, "{}", best.stderr);
    let read = |f: &str| -> serde_json::Value { serde_json::from_str(&sb.read(f)).unwrap() };
    let (low, best) = (read("low.json"), read("best.json"));
    let h = best["altitude"].as_f64().unwrap();
    assert!((h - 200.0 * 40f64.to_radians().cos()).abs() < 1e-9, "{h}");
    let (r_low, r_best) = (
        low["sensing_range"].as_f64().unwrap(),
        best["sensing_range"].as_f64().unwrap(),
    );
    assert!((r_low - 60.0 * 40f64.to_radians().tan()).abs() < 1e-9);
    assert!((r_best - 200.0 * 40f64.to_radians().sin()).abs() < 1e-9);
    assert!(
        best["positions"].as_array().unwrap().len() < low["positions"].as_array().unwrap().len()
    );
    assert_eq!(
        sb.cofre(&["verify", "cone.json", "best.json", "--altitude", "auto"])
            .code,
        0
    );
    assert_eq!(sb.cofre(&["verify", "cone.json", "best.json"]).code, 1);
    // Every command that reads the plan's scenario takes the flag too
    // (repair refused it, and view and certify judged the plan at the
    // file's altitude).
    let lost = best["moves"][0]["uav"].as_str().unwrap().to_string();
    let auto = ["--altitude", "auto"];
    let with = |args: &[&str]| -> Vec<String> {
        args.iter().chain(&auto).map(|a| a.to_string()).collect()
    };
    let run = |args: Vec<String>| sb.cofre(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let repaired = run(with(&[
        "repair",
        "cone.json",
        "best.json",
        "--failed",
        &lost,
        "-o",
        "r.json",
    ]));
    assert_eq!(repaired.code, 0, "{}", repaired.stderr);
    assert_eq!(
        run(with(&[
            "verify",
            "cone.json",
            "r.json",
            "--base",
            "best.json",
            "--failed",
            &lost
        ]))
        .code,
        0
    );
    let viewed = run(with(&["view", "cone.json", "best.json", "-o", "v.html"]));
    assert!(
        viewed.stderr.contains("the plan verifies"),
        "{}",
        viewed.stderr
    );
    assert_eq!(run(with(&["certify", "cone.json", "best.json"])).code, 0);
    assert_eq!(
        run(with(&[
            "intrude",
            "cone.json",
            "best.json",
            "--paths",
            "100"
        ]))
        .code,
        0
    );
    sb.cofre(&["intrude", "best.json", "--altitude", "auto"])
        .assert_bad_input(&["--altitude", "SCENARIO"]);
    sb.cofre(&["plan", "cone.json", "--altitude", "500", "-o", "x.json"])
        .assert_bad_input(&["cone.json", "altitude", "500"]);
    sb.cofre(&["plan", "cone.json", "--altitude", "high", "-o", "x.json"])
        .assert_bad_input(&["--altitude", "high"]);
    assert!(!sb.path("x.json").exists());
    sb.write(
        "disk.json",
        r#"{"region": {"width": 100, "height": 100}, "sensing_range": 80,
        "uavs": [{"id": "a", "x": 1, "y": 1}, {"id": "b", "x": 50, "y": 50},
                 {"id": "c", "x": 99, "y": 1}, {"id": "d", "x": 1, "y": 99}]}"#,
    );
    sb.cofre(&["plan", "disk.json", "--altitude", "auto"])
        .assert_bad_input(&["disk.json", "--altitude auto", "sensor"]);
}
