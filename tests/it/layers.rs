//! Safety beyond delays: a conflict no delay can fix, fixed by a transit
//! layer and, with no layer allowed, by reassignment; the layered moves
//! verified in 3-D (against dense sampling too) and refused when forged;
//! layered moves exported with their climbs.

use crate::common::Sandbox;
use cofre::flight::motion::Trajectory;
use cofre::plan::Plan;
use cofre::plan::pipeline::{DeconflictOptions, Deconfliction, Planner};
use cofre::plan::scenario::geojson::scenario_from_geojson;
use cofre::{Solver, Timing};
use serde_json::{Value, json};

/// 120 UAVs packed 12 m apart in a yard south of a field, 92 positions:
/// the optimal flights pass over idle and waiting UAVs.
const YARD: &str = include_str!("../fixtures/dense-yard.geojson");

fn plan(mode: Deconfliction, max_layers: usize) -> (cofre::Scenario, Plan) {
    let scenario = cofre::Scenario::new(scenario_from_geojson(YARD).unwrap().scenario).unwrap();
    let plan = Planner::new(&scenario)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .deconflict(DeconflictOptions { mode, max_layers })
        .plan()
        .unwrap()
        .plan;
    (scenario, plan)
}

/// The least 3-D distance over a dense grid of instants.
fn sampled_least(flights: &[Trajectory], end: f64) -> f64 {
    let mut best = f64::INFINITY;
    for k in 0..=20_000 {
        let t = end * k as f64 / 20_000.0;
        let at: Vec<(f64, f64, f64)> = flights
            .iter()
            .map(|f| {
                let p = f.at(t);
                (p.x, p.y, f.height(t))
            })
            .collect();
        for i in 0..at.len() {
            for j in i + 1..at.len() {
                let (a, b) = (at[i], at[j]);
                let d = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2) + (a.2 - b.2).powi(2)).sqrt();
                if d < 20.0 {
                    best = best.min(d);
                }
            }
        }
    }
    best
}

#[test]
fn a_conflict_delays_cannot_fix_is_fixed_by_a_layer() {
    let (_, delayed) = plan(Deconfliction::Delays, 8);
    assert!(!delayed.summary.safe, "the fixture needs more than delays");
    let (scenario, layered) = plan(Deconfliction::Auto, 8);
    assert!(
        layered.verified(),
        "{}",
        layered.verification.as_ref().unwrap().report()
    );
    assert!(layered.summary.safe && layered.summary.layers >= 1);
    let d = layered.summary.deconflicted.as_ref().unwrap();
    assert_eq!(d.by.name(), "layers");
    assert!(d.layers >= d.layer_lower_bound && d.layer_lower_bound >= 1);
    // Only what the delays could not fix leaves the plane; the distances
    // and the assignment are the optimum's.
    let lifted = layered
        .moves
        .iter()
        .filter(|m| m.waypoints.is_some())
        .count();
    assert!(lifted >= 1 && lifted < layered.moves.len() / 4, "{lifted}");
    assert_eq!(
        layered.summary.total_distance,
        delayed.summary.total_distance
    );
    for m in layered.moves.iter().filter(|m| m.waypoints.is_some()) {
        let w = m.waypoints.as_ref().unwrap();
        assert_eq!(
            (w[0][2], w[3][2]),
            (40.0, 40.0),
            "starts and ends at the formation altitude"
        );
        assert!(w[1][2] > 40.0);
    }
    // The verifier's exact 3-D closest approach against dense sampling,
    // over the flights as the plan gives them (idle UAVs included).
    let flown: Vec<Trajectory> = layered
        .moves
        .iter()
        .map(|m| m.trajectory())
        .chain(
            scenario
                .uavs()
                .iter()
                .filter(|u| !layered.moves.iter().any(|m| m.uav == u.id))
                .map(|u| Trajectory::stationary(u.start())),
        )
        .collect();
    let exact = layered.summary.min_separation.unwrap();
    let sampled = sampled_least(&flown, layered.summary.makespan);
    assert!(
        exact <= sampled + 1e-9 && sampled - exact < 0.05,
        "{exact} vs {sampled}"
    );
    assert!(exact >= scenario.safety_distance());
}

#[test]
fn with_no_layer_allowed_auto_reassigns() {
    let (_, optimal) = plan(Deconfliction::Delays, 8);
    let (_, reassigned) = plan(Deconfliction::Auto, 0);
    assert!(reassigned.verified() && reassigned.summary.safe);
    assert_eq!(reassigned.summary.layers, 0);
    let d = reassigned.summary.deconflicted.as_ref().unwrap();
    assert_eq!(d.by.name(), "reassign");
    let extra = reassigned.summary.total_distance - optimal.summary.total_distance;
    assert!(
        (d.extra_distance - extra).abs() < 1e-6 && extra >= -1e-6,
        "{extra}"
    );
    // Some UAV serves another position than in the optimum.
    let changed = reassigned
        .moves
        .iter()
        .filter(|m| {
            optimal
                .moves
                .iter()
                .any(|o| o.uav == m.uav && o.position != m.position)
        })
        .count();
    assert!(changed > 0);
}

#[test]
fn forged_layers_fail_verification() {
    let sb = Sandbox::new();
    sb.write("yard.geojson", YARD);
    let run = sb.cofre(&["plan", "yard.geojson", "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stderr.contains("layer(s)"), "{}", run.stderr);
    let plan: Value = serde_json::from_str(&sb.read("plan.json")).unwrap();
    let k = plan["moves"]
        .as_array()
        .unwrap()
        .iter()
        .position(|m| m.get("waypoints").is_some())
        .unwrap();
    let forge = |edit: &dyn Fn(&mut Value)| {
        let mut p = plan.clone();
        edit(&mut p["moves"][k]);
        p.to_string()
    };
    for (name, text, needle) in [
        // Climbs twice as fast as the scenario allows.
        (
            "fast.json",
            forge(&|m| {
                let top = m["waypoints"][1][2].as_f64().unwrap();
                m["waypoints"][1][2] = json!(top + (top - 40.0));
                m["waypoints"][2][2] = json!(top + (top - 40.0));
            }),
            "climbs at",
        ),
        // Ends above the formation.
        (
            "high.json",
            forge(&|m| m["waypoints"][3][2] = json!(41.0)),
            "waypoints",
        ),
        // Drops the climb: a level leg in the plane, through the idle UAVs.
        (
            "flat.json",
            forge(&|m| {
                m.as_object_mut().unwrap().remove("waypoints");
            }),
            "FAIL",
        ),
    ] {
        sb.write(name, &text);
        let run = sb.cofre(&["verify", "yard.geojson", name]);
        assert_eq!(run.code, 1, "{name}: {}", run.stdout);
        assert!(run.stdout.contains(needle), "{name}: {}", run.stdout);
    }
    // The layer count in the summary is a claim like any other.
    let mut lie = plan.clone();
    lie["summary"]["layers"] = json!(0);
    sb.write("lie.json", &lie.to_string());
    let run = sb.cofre(&["verify", "yard.geojson", "lie.json"]);
    assert!(
        run.code == 1 && run.stdout.contains("layers: 0 claimed"),
        "{}",
        run.stdout
    );
}

#[test]
fn layered_moves_are_exported_with_their_climbs() {
    use cofre::output::export::{ExportOptions, Format, export};
    let (_, plan) = plan(Deconfliction::Auto, 8);
    let options = ExportOptions::of(&plan);
    let m = plan.moves.iter().find(|m| m.waypoints.is_some()).unwrap();
    let t = m.trajectory();
    let qgc = export(&plan, Format::Qgc, &options).unwrap();
    let file = qgc
        .iter()
        .find(|f| f.name == format!("{}.plan", m.uav))
        .unwrap();
    let v: Value = serde_json::from_slice(&file.bytes).unwrap();
    let items = v["mission"]["items"].as_array().unwrap();
    let alts: Vec<(u64, f64)> = items
        .iter()
        .filter(|i| i["frame"] == 3)
        .map(|i| {
            (
                i["command"].as_u64().unwrap(),
                i["params"][6].as_f64().unwrap(),
            )
        })
        .collect();
    let top = 40.0 + t.layer;
    let tail: Vec<(u64, f64)> = alts[alts.len() - 3..].to_vec();
    assert_eq!(tail, [(16, top), (16, top), (16, 40.0)], "{alts:?}");
    let climb: Vec<f64> = items
        .iter()
        .filter(|i| i["command"] == 178 && i["params"][0] == 2.0)
        .map(|i| i["params"][1].as_f64().unwrap())
        .collect();
    assert_eq!(climb.len(), 1);
    assert!((climb[0] - t.layer / t.climb).abs() < 1e-9);
    // Skybrush: z follows the climb, the leg and the descent.
    let files = export(&plan, Format::Skybrush, &options).unwrap();
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(files[0].bytes.clone())).unwrap();
    let mut text = String::new();
    std::io::Read::read_to_string(
        &mut zip.by_name(&format!("{}.csv", m.uav)).unwrap(),
        &mut text,
    )
    .unwrap();
    let mut highest: f64 = 0.0;
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let s = v[0] / 1000.0;
        assert!((v[3] - (40.0 + t.height(s))).abs() < 1e-3, "{line}");
        let p = t.at(s);
        assert!((v[1] - p.x).abs() < 1e-3 && (v[2] - p.y).abs() < 1e-3);
        highest = highest.max(v[3]);
    }
    assert!(
        (highest - top).abs() < 1e-3,
        "the leg's rows are on the layer"
    );
}
