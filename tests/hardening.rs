//! Hostile input, through the real binary: forged plans never verify,
//! writes cannot be hijacked or clobber an input, bad runs write nothing,
//! no input panics, aborts or hangs cofre. Each test here failed before the
//! fix it pins (run them against an older binary with `COFRE_BIN=…`).

mod common;

use common::{Sandbox, binary};
use serde_json::{Value, json};

/// A sandbox with the demo (`d/scenario.json`, `d/plan-optimal.json`).
fn demo() -> Sandbox {
    let sb = Sandbox::new();
    assert_eq!(sb.cofre(&["demo", "--out", "d"]).code, 0);
    sb
}

fn read(sb: &Sandbox, name: &str) -> Value {
    serde_json::from_str(&sb.read(name)).unwrap()
}

fn assert_no_panic(run: &common::Run) {
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    assert!(
        (0..=2).contains(&run.code),
        "exit {}: {}",
        run.code,
        run.stderr
    );
}

/// The review's forgery: a plan with its own `repair` block (`failed: []`,
/// every UAV already at its target, zero-length moves) passed `verify`,
/// because the verifier took the starting formation from the plan.
#[test]
fn a_plan_carrying_its_own_starting_state_never_verifies() {
    let sb = demo();
    let mut p = read(&sb, "d/plan-optimal.json");
    let moves = p["moves"].as_array().unwrap().clone();
    p["repair"] = json!({
        "failed": [],
        "formation": moves.iter().map(|m| json!({"uav": m["uav"], "at": m["to"]})).collect::<Vec<_>>(),
    });
    for m in p["moves"].as_array_mut().unwrap() {
        m["from"] = m["to"].clone();
        m["distance"] = 0.0.into();
        m["depart"] = 0.0.into();
        m["arrive"] = 0.0.into();
    }
    sb.write("forged.json", &p.to_string());
    let run = sb.cofre(&["verify", "d/scenario.json", "forged.json"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.contains("FAIL repair") && run.stdout.contains("--base"));
    // With the real plan as its base: `failed` is empty and the recorded
    // places are not where the base left the UAVs.
    let run = sb.cofre(&[
        "verify",
        "d/scenario.json",
        "forged.json",
        "--base",
        "d/plan-optimal.json",
    ]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(
        run.stdout.contains("`repair.failed` is empty"),
        "{}",
        run.stdout
    );
}

/// The same trick placed a UAV 5 km outside the region, or left one out.
#[test]
fn a_repair_formation_must_be_where_the_base_left_it() {
    let sb = demo();
    let base = read(&sb, "d/plan-optimal.json");
    let lost = base["moves"][0]["uav"].as_str().unwrap().to_string();
    let run = sb.cofre(&[
        "repair",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--failed",
        &lost,
        "-o",
        "r.json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let honest = read(&sb, "r.json");
    let verify = |plan: &Value| {
        sb.write("edited.json", &plan.to_string());
        sb.cofre(&[
            "verify",
            "d/scenario.json",
            "edited.json",
            "--base",
            "d/plan-optimal.json",
        ])
    };
    assert_eq!(verify(&honest).code, 0);
    let mut far = honest.clone();
    far["repair"]["formation"][1]["at"] = json!([6000.0, 500.0]);
    let run = verify(&far);
    assert_eq!(run.code, 1);
    assert!(run.stdout.contains("FAIL repair"), "{}", run.stdout);
    let mut short = honest.clone();
    short["repair"]["formation"]
        .as_array_mut()
        .unwrap()
        .remove(2);
    let run = verify(&short);
    assert_eq!(run.code, 1);
    assert!(
        run.stdout.contains("missing from `repair.formation`"),
        "{}",
        run.stdout
    );
    let mut none = honest.clone();
    none["repair"]["failed"] = json!([]);
    assert_eq!(verify(&none).code, 1);
    // An ordinary plan given a base is refused too.
    let run = sb.cofre(&[
        "verify",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--base",
        "d/plan-optimal.json",
    ]);
    assert_eq!(run.code, 1);
    assert!(run.stdout.contains("no `repair` block"), "{}", run.stdout);
}

/// The plan's copies of scenario facts, its delays and its summary are
/// claims: each disagreement fails.
#[test]
fn the_plans_copies_of_scenario_facts_are_checked() {
    let sb = demo();
    let plan = read(&sb, "d/plan-optimal.json");
    type Edit = Box<dyn Fn(&mut Value)>;
    let cases: Vec<(&str, Edit)> = vec![
        (
            "scenario",
            Box::new(|p| p["region"]["width"] = 2000.0.into()),
        ),
        ("scenario", Box::new(|p| p["sensing_range"] = 5000.0.into())),
        ("scenario", Box::new(|p| p["safety_distance"] = 0.5.into())),
        ("scenario", Box::new(|p| p["speed"] = 99.0.into())),
        ("scenario", Box::new(|p| p["timing"] = "teleport".into())),
        (
            "scenario",
            Box::new(|p| p["moves"][3]["delay"] = 7.0.into()),
        ),
        (
            "summary",
            Box::new(|p| p["summary"]["total_distance"] = 10.0.into()),
        ),
        (
            "summary",
            Box::new(|p| p["summary"]["crossings"] = 3.into()),
        ),
        ("filled", Box::new(|p| p["unfilled"] = json!(["p3"]))),
        (
            "uavs",
            Box::new(|p| {
                p["idle"] = json!(["u1"]);
            }),
        ),
    ];
    for (check, edit) in cases {
        let mut p = plan.clone();
        edit(&mut p);
        sb.write("edited.json", &p.to_string());
        let run = sb.cofre(&["verify", "d/scenario.json", "edited.json"]);
        assert_eq!(run.code, 1, "{check}: {}", run.stdout);
        assert!(
            run.stdout.contains(&format!("FAIL {check}")),
            "{check}: {}",
            run.stdout
        );
    }
    // Same-speed timing is the model, not just a speed limit: flying slower
    // than the model says is a different plan.
    let mut slow = plan.clone();
    let a = slow["moves"][0]["arrive"].as_f64().unwrap();
    slow["moves"][0]["arrive"] = (a * 2.0 + 1.0).into();
    sb.write("slow.json", &slow.to_string());
    let run = sb.cofre(&["verify", "d/scenario.json", "slow.json"]);
    assert!(run.stdout.contains("FAIL timing"), "{}", run.stdout);
}

/// `intrude` and `certify` take the region and range from the scenario: a
/// plan claiming a huge sensing range no longer hides a hole.
#[test]
fn intrude_and_certify_use_the_scenarios_range() {
    let sb = demo();
    let mut p = read(&sb, "d/plan-optimal.json");
    // Drop the move onto p9 (r from S2): a hole opens by the corner.
    p["moves"]
        .as_array_mut()
        .unwrap()
        .retain(|m| m["position"] != "p9");
    p["sensing_range"] = 5000.0.into();
    sb.write("holed.json", &p.to_string());
    let run = sb.cofre(&["intrude", "d/scenario.json", "holed.json", "--paths", "300"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    let run = sb.cofre(&["certify", "d/scenario.json", "holed.json"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
}

/// `repair` turned a plan that does not verify into one that does.
#[test]
fn repair_refuses_a_base_that_does_not_verify() {
    let sb = demo();
    let mut p = read(&sb, "d/plan-optimal.json");
    p["moves"][0]["from"] = json!([1.0, 1.0]);
    let uav = p["moves"][1]["uav"].as_str().unwrap().to_string();
    sb.write("bad-base.json", &p.to_string());
    let run = sb.cofre(&[
        "repair",
        "d/scenario.json",
        "bad-base.json",
        "--failed",
        &uav,
        "-o",
        "r.json",
    ]);
    run.assert_bad_input(&["bad-base.json", "does not verify", "starts"]);
    assert!(!sb.path("r.json").exists());
}

/// Outputs: a symlink planted at the target is replaced, not followed; an
/// input is never an output; two outputs cannot name one file; a run that
/// fails writes nothing, the SVG included.
#[cfg(unix)]
#[test]
fn writes_cannot_be_hijacked_or_clobber_inputs() {
    let sb = demo();
    sb.write("victim.txt", "precious");
    std::os::unix::fs::symlink(sb.path("victim.txt"), sb.path("plan.json")).unwrap();
    let run = sb.cofre(&["plan", "d/scenario.json", "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(sb.read("victim.txt"), "precious");
    assert!(sb.read("plan.json").contains("cofre-plan/1"));

    let scenario = sb.read("d/scenario.json");
    for args in [
        vec!["plan", "d/scenario.json", "-o", "d/scenario.json"],
        vec!["plan", "d/scenario.json", "--svg", "d/./scenario.json"],
        vec!["plan", "d/scenario.json", "-o", "x.json", "--svg", "x.json"],
        vec![
            "repair",
            "d/scenario.json",
            "d/plan-optimal.json",
            "--failed",
            "u1",
            "-o",
            "d/plan-optimal.json",
        ],
    ] {
        let run = sb.cofre(&args);
        run.assert_bad_input(&[]);
        assert!(!sb.path("x.json").exists(), "{args:?}");
    }
    assert_eq!(sb.read("d/scenario.json"), scenario);
    // -o fails (no such folder) after --svg was accepted: no SVG either.
    let run = sb.cofre(&[
        "plan",
        "d/scenario.json",
        "--svg",
        "p.svg",
        "-o",
        "no/such/p.json",
    ]);
    run.assert_bad_input(&["no/such/p.json"]);
    assert!(!sb.path("p.svg").exists());
    // The solver refuses (ilp, too large): neither file.
    assert_eq!(
        sb.cofre(&[
            "generate", "--width", "1000", "--height", "1000", "--range", "100", "-o", "big.json"
        ])
        .code,
        0
    );
    let run = sb.cofre(&[
        "plan", "big.json", "--solver", "ilp", "-o", "i.json", "--svg", "i.svg",
    ]);
    run.assert_bad_input(&["big.json", "at most 256"]);
    assert!(!sb.path("i.json").exists() && !sb.path("i.svg").exists());
    let stray: Vec<String> = sb
        .files()
        .into_iter()
        .filter(|f| f.starts_with(".cofre"))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
}

/// `experiment --out` replaces the folder as a unit and refuses a folder
/// holding files it did not write.
#[test]
fn experiment_folders_are_replaced_whole() {
    let sb = Sandbox::new();
    let tiny = [
        "experiment",
        "--quick",
        "--sensing-ranges",
        "250",
        "--seeds",
        "1",
        "--solvers",
        "optimal",
        "--timings",
        "same-speed",
        "--out",
        "out",
    ];
    assert_eq!(sb.cofre(&tiny).code, 0);
    std::fs::write(sb.path("out/old-chart.svg"), "<svg/>").unwrap();
    assert_eq!(sb.cofre(&tiny).code, 0);
    // The stale chart is gone: the folder is the new set, whole.
    assert!(!sb.path("out/old-chart.svg").exists());
    assert!(sb.path("out/results.csv").exists());
    std::fs::write(sb.path("out/notes.txt"), "mine").unwrap();
    let run = sb.cofre(&tiny);
    run.assert_bad_input(&["--out out", "notes.txt"]);
    assert_eq!(sb.read("out/notes.txt"), "mine");
    assert_eq!(sb.files(), ["out"]);
}

/// Extreme numbers are refused by name instead of panicking in exact
/// arithmetic, wrapping a count to zero, or planning "successfully" with
/// no positions.
#[test]
fn extreme_numbers_are_refused_by_name() {
    let sb = Sandbox::new();
    let scenario = |region: Value, r: f64, speed: f64, x: f64| {
        json!({"region": region, "sensing_range": r, "speed": speed,
               "uavs": [{"id": "a", "x": x, "y": 1.0}, {"id": "b", "x": 10.0, "y": 1.0}]})
        .to_string()
    };
    let square = json!({"width": 1000, "height": 1000});
    let cases = [
        (
            scenario(square.clone(), 1e308, 10.0, 1.0),
            "`sensing_range`",
        ),
        (
            scenario(square.clone(), 1e-17, 10.0, 1.0),
            "`sensing_range`",
        ),
        (
            scenario(json!({"width": 1e308, "height": 1000}), 180.0, 10.0, 1.0),
            "`region.width`",
        ),
        (scenario(square.clone(), 180.0, 1e300, 1.0), "`speed`"),
        (scenario(square.clone(), 180.0, 10.0, 1e300), "`uavs[0].x`"),
    ];
    for (text, field) in cases {
        sb.write("s.json", &text);
        for command in ["plan", "positions"] {
            let run = sb.cofre(
                &[command, "s.json", "-o", "p.json"][..if command == "plan" { 4 } else { 2 }],
            );
            run.assert_bad_input(&["s.json", field]);
        }
    }
    assert!(!sb.path("p.json").exists());
}

/// Limits hold everywhere a barrier is built: a sweep cell asking for
/// 10¹² positions aborted asking for 135 GB; `generate` drew for hours.
#[test]
fn limits_apply_to_sweeps_generate_and_flags() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "experiment",
        "--quick",
        "--sensing-ranges",
        "0.001",
        "--safety-distances",
        "0",
        "--out",
        "o",
    ]);
    run.assert_bad_input(&["range 0.001", "potential positions, more than the limit"]);
    for (args, needle) in [
        (
            vec!["experiment", "--quick", "--threads", "100000"],
            "--threads 100000",
        ),
        (
            vec!["experiment", "--quick", "--seeds", "1000000000"],
            "--seeds",
        ),
        (
            vec![
                "generate",
                "--width",
                "100",
                "--height",
                "100",
                "--range",
                "20",
                "--uavs",
                "1000000000000",
            ],
            "--uavs",
        ),
        (
            vec![
                "generate", "--width", "100", "--height", "100", "--range", "20", "--uavs",
                "100000",
            ],
            "at most",
        ),
        (
            vec!["intrude", "x.json", "--paths", "1000000000000"],
            "--paths",
        ),
    ] {
        sb.cofre(&args).assert_bad_input(&[needle]);
    }
    assert!(sb.files().is_empty(), "{:?}", sb.files());
}

/// `plan s.json > /dev/full` and `intrude … | head -c1` panicked.
#[cfg(unix)]
#[test]
fn full_disks_and_closed_pipes_end_cleanly() {
    use std::process::{Command, Stdio};
    let sb = demo();
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = Command::new(binary())
        .args(["plan", "d/scenario.json"])
        .current_dir(sb.path("."))
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.starts_with("error: standard output"), "{stderr}");
    assert!(!stderr.contains("panicked"));
    // A reader that goes away at once.
    for args in [
        vec![
            "intrude",
            "d/scenario.json",
            "d/plan-optimal.json",
            "--paths",
            "2000",
        ],
        vec!["verify", "d/scenario.json", "d/plan-optimal.json", "--json"],
        vec!["positions", "d/scenario.json"],
    ] {
        let mut child = Command::new(binary())
            .args(&args)
            .current_dir(sb.path("."))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{args:?}: {:?} {stderr}",
            out.status
        );
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

/// Pathological but valid inputs stay bounded: 10,000 identical moves once
/// made `verify` ask for 3.2 GB (every conflicting pair listed); 10,000
/// coincident sensing points made `certify` quadratic.
#[test]
fn copies_are_counted_not_enumerated() {
    let sb = demo();
    let mut p = read(&sb, "d/plan-optimal.json");
    let first = p["moves"][0].clone();
    p["moves"] = Value::Array(vec![first; 10_000]);
    sb.write("copies.json", &p.to_string());
    let run = sb.cofre(&["verify", "d/scenario.json", "copies.json", "--json"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    let v: Value = serde_json::from_str(&run.stdout).unwrap();
    // The copies, plus the idle UAVs they pass, all within 3 m of each other.
    assert!(v["conflict_count"].as_u64().unwrap() >= 49_995_000);
    assert_eq!(v["conflicts"].as_array().unwrap().len(), 1000);
    let points: Vec<[f64; 2]> = vec![[500.0, 500.0]; 10_000];
    sb.write("points.json", &serde_json::to_string(&points).unwrap());
    let run = sb.cofre(&["certify", "d/scenario.json", "points.json"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert_no_panic(&run);
}

/// Readers: a byte-order mark is skipped; `region` as an array, control
/// characters in ids and oversized ids are refused by name; OS errors are
/// printed once; every error names the file.
#[test]
fn readers_refuse_what_they_cannot_trust() {
    let sb = demo();
    let scenario = sb.read("d/scenario.json");
    sb.write("bom.json", &format!("\u{feff}{scenario}"));
    assert_eq!(sb.cofre(&["positions", "bom.json"]).code, 0);
    let mut s: Value = serde_json::from_str(&scenario).unwrap();
    s["region"] = json!([1000, 1000]);
    sb.write("array.json", &s.to_string());
    sb.cofre(&["positions", "array.json"]).assert_bad_input(&[
        "array.json",
        "`region`",
        "an object",
    ]);
    let mut s: Value = serde_json::from_str(&scenario).unwrap();
    s["uavs"][2]["id"] = "u3\u{1b}[31m".into();
    sb.write("ctl.json", &s.to_string());
    sb.cofre(&["positions", "ctl.json"]).assert_bad_input(&[
        "ctl.json",
        "`uavs[2].id`",
        "control character",
    ]);
    let mut s: Value = serde_json::from_str(&scenario).unwrap();
    s["uavs"][0]["id"] = "x".repeat(300).into();
    sb.write("long.json", &s.to_string());
    sb.cofre(&["positions", "long.json"])
        .assert_bad_input(&["long.json", "longer than 256 bytes"]);
    let run = sb.cofre(&["verify", "nowhere.json", "d/plan-optimal.json"]);
    run.assert_bad_input(&["nowhere.json", "cannot read"]);
    assert_eq!(
        run.stderr.matches("No such file").count(),
        1,
        "{}",
        run.stderr
    );
    let run = sb.cofre(&["verify", "d/scenario.json", "d"]);
    run.assert_bad_input(&["d", "is a folder"]);
    sb.write("bin.json", "\u{0}\u{1}");
    let run = sb.cofre(&["certify", "d/scenario.json", "bin.json"]);
    run.assert_bad_input(&["bin.json"]);
}

/// Runs cofre with `args` in the sandbox, waits until `ready` holds, sends
/// `signal` (`TERM`, `INT`) and returns the exit code.
#[cfg(unix)]
fn interrupt(sb: &Sandbox, args: &[&str], signal: &str, ready: &dyn Fn() -> bool) -> Option<i32> {
    use std::process::{Command, Stdio};
    let child = Command::new(binary())
        .args(args)
        .current_dir(sb.path("."))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while !ready() {
        assert!(
            started.elapsed().as_secs() < 60,
            "{args:?}: not ready in 60 s"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let kill = std::process::Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    child.wait_with_output().unwrap().status.code()
}

/// A run stopped by SIGTERM or SIGINT while it works leaves nothing behind:
/// its temporary `.cofre-*.tmp` files once stayed in the output folder.
#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_no_staging_files() {
    let sb = Sandbox::new();
    // Large enough to be still solving when the signal comes (in a debug
    // build, seconds).
    let run = sb.cofre(&[
        "generate", "--width", "4243", "--height", "4243", "--range", "3", "--seed", "5", "-o",
        "big.json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    // The output is reserved (its temporary file made) before solving.
    let staging = || sb.files().iter().any(|f| f.starts_with(".cofre-"));
    for signal in ["TERM", "INT"] {
        let code = interrupt(
            &sb,
            &["plan", "big.json", "-o", "plan.json"],
            signal,
            &staging,
        );
        assert_eq!(code, Some(130), "SIG{signal}");
        assert_eq!(sb.files(), ["big.json"], "SIG{signal}");
    }
}

/// An interrupted `export --out DIR` once left its staged folder half full:
/// the cleanup listed the folder while the run went on writing into it, so
/// the folder was no longer empty when removed (15 of 19 runs of a review).
/// Files are now created under the lock the cleanup holds. And `demo`
/// interrupted left the empty folder it had made.
#[cfg(unix)]
#[test]
fn an_interrupted_export_or_demo_leaves_no_folder() {
    let sb = demo();
    // The demo plan's moves, copied under new ids: one flight file each.
    let mut plan = read(&sb, "d/plan-optimal.json");
    let moves = plan["moves"].as_array().unwrap().clone();
    let copies: Vec<Value> = (0..6000)
        .map(|i| {
            let mut m = moves[i % moves.len()].clone();
            m["uav"] = json!(format!("c{i}"));
            m
        })
        .collect();
    plan["moves"] = Value::Array(copies);
    sb.write("many.json", &plan.to_string());
    std::fs::remove_dir_all(sb.path("d")).unwrap();
    // Interrupted while flight files are being written into the staging folder.
    let writing = || {
        sb.files()
            .iter()
            .filter(|f| f.starts_with(".D.cofre-"))
            .any(|f| std::fs::read_dir(sb.path(f)).is_ok_and(|mut d| d.next().is_some()))
    };
    let export = [
        "export",
        "--format",
        "qgc",
        "--out",
        "D",
        "--origin",
        "2.35,48.85",
        "--altitude",
        "50",
        "many.json",
    ];
    for _ in 0..3 {
        assert_eq!(interrupt(&sb, &export, "INT", &writing), Some(130));
        assert_eq!(sb.files(), ["many.json"], "export");
    }
    let made = || sb.path("fresh/demo").exists();
    let code = interrupt(&sb, &["demo", "--out", "fresh/demo"], "INT", &made);
    assert_eq!(code, Some(130));
    assert_eq!(sb.files(), ["many.json"], "demo");
}
