//! Outputs are all-or-nothing: writes cannot be hijacked by a planted
//! symlink or clobber an input, a failed or interrupted run leaves nothing
//! behind, folders are replaced whole, and full disks and closed pipes end
//! cleanly. Each test failed before the fix it pins.

use crate::common::*;
use serde_json::{Value, json};

/// Outputs: a symlink planted at the target is replaced, not followed; an
/// input is never an output; two outputs cannot name one file; a run that
/// fails writes nothing, the SVG included.
#[cfg(unix)]
#[test]
fn writes_cannot_be_hijacked_or_clobber_inputs() {
    let sb = demo_sandbox();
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

/// `plan s.json > /dev/full` and `intrude … | head -c1` panicked.
#[cfg(unix)]
#[test]
fn full_disks_and_closed_pipes_end_cleanly() {
    use std::process::{Command, Stdio};
    let sb = demo_sandbox();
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
    let sb = demo_sandbox();
    // The demo plan's moves, copied under new ids: one flight file each.
    let mut plan = read_json(&sb, "d/plan-optimal.json");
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

#[test]
fn experiment_never_deletes_its_config_or_the_working_folder() {
    let sb = Sandbox::new();
    std::fs::create_dir(sb.path("e")).unwrap();
    sb.write("e/sweep.svg", "seeds = 1\n");
    sb.cofre(&[
        "experiment",
        "--quick",
        "--config",
        "e/sweep.svg",
        "--out",
        "e",
    ])
    .assert_bad_input(&["--out", "e/sweep.svg"]);
    assert_eq!(sb.read("e/sweep.svg"), "seeds = 1\n");
    sb.cofre(&["experiment", "--quick", "--out", "."])
        .assert_bad_input(&["--out ."]);
}

#[test]
fn help_to_a_full_disk_is_an_error() {
    let out = std::process::Command::new(crate::common::binary())
        .arg("--help")
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("error: standard output"));
}

#[test]
fn demo_leaves_no_folder_behind_on_failure() {
    let sb = Sandbox::new();
    let out = std::process::Command::new(crate::common::binary())
        .args(["demo", "--out", "a/b/c"])
        .current_dir(sb.path(""))
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(!sb.path("a").exists(), "a/ left behind");
}

#[test]
fn generate_handles_tiny_convex_boxes_and_read_only_outputs_stay_so() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "generate",
        "--width",
        "0.002",
        "--height",
        "0.002",
        "--range",
        "0.001",
        "--safety-distance",
        "0",
        "--shape",
        "convex",
        "-o",
        "tiny.json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        sb.write("ro.json", "old");
        std::fs::set_permissions(sb.path("ro.json"), std::fs::Permissions::from_mode(0o444))
            .unwrap();
        sb.write("s.json", DEMO);
        assert_eq!(sb.cofre(&["plan", "s.json", "-o", "ro.json"]).code, 0);
        let mode = std::fs::metadata(sb.path("ro.json"))
            .unwrap()
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o444);
    }
}

/// `-o -` is standard output (`export` and `view` wrote a file named `-`),
/// and nothing named `-` is left behind; `export` counts the flight files
/// it wrote (it said "2 geojson file(s)" for one, counting the folder's
/// index); `--out FILE` over a file says to use `-o` (it read "exists and
/// is not a folder").
#[test]
fn a_dash_is_standard_output_and_export_counts_what_it_wrote() {
    let sb = demo_sandbox();
    // `export SCENARIO PLAN ARGS…` on the demo's optimal plan.
    let export = |args: &[&str]| {
        sb.cofre(
            &[
                &["export", "d/scenario.json", "d/plan-optimal.json"][..],
                args,
            ]
            .concat(),
        )
    };
    let run = export(&["--format", "geojson", "-o", "-"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let written: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(written["type"], "FeatureCollection");
    assert!(run.stderr.contains("on standard output"), "{}", run.stderr);
    let run = sb.cofre(&["view", "d/scenario.json", "d/plan-optimal.json", "-o", "-"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout.starts_with("<!DOCTYPE html>"),
        "{}",
        &run.stdout[..40]
    );
    let run = sb.cofre(&["plan", "d/scenario.json", "-o", "-"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("cofre-plan/1"));
    // A picture is not sent to standard output (it wrote a file `-`).
    sb.cofre(&["plan", "d/scenario.json", "-o", "-", "--svg", "-"])
        .assert_bad_input(&["--svg", "give its name"]);
    assert!(!sb.files().contains(&"-".to_string()), "{:?}", sb.files());

    let run = export(&["--format", "geojson", "-o", "one.geojson"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("export: 1 geojson file for 16 UAVs in one.geojson"),
        "{}",
        run.stderr
    );
    let run = export(&[
        "--format",
        "qgc",
        "--origin",
        "8.5,47.4",
        "--altitude",
        "30",
        "--out",
        "missions",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("export: 16 qgc files for 16 UAVs in missions (with its index.json)"),
        "{}",
        run.stderr
    );
    export(&["--format", "geojson", "--out", "one.geojson"])
        .assert_bad_input(&["--out one.geojson", "give -o one.geojson"]);
}

/// Numbers in messages are in scientific notation when long: `--hold
/// 1e300` was printed with 301 digits.
#[test]
fn long_numbers_in_messages_are_short() {
    let sb = demo_sandbox();
    for flag in ["--hold", "--rate", "--altitude", "--fence-margin"] {
        let run = sb.cofre(&[
            "export",
            "d/plan-optimal.json",
            "--format",
            "skybrush",
            "-o",
            "s.zip",
            flag,
            "1e300",
        ]);
        run.assert_bad_input(&[&format!("{flag} 1e300")]);
        assert!(run.stderr.len() < 200, "{}", run.stderr);
    }
}

/// Found by a hostile review of the streaming export: a write that fails
/// mid-archive (a file-size limit standing in for a full disk) is one
/// `error:` line naming the file given, with nothing left behind (the zip
/// writer printed its own complaint, glued to the error, which named
/// `skybrush.zip`); a note is not printed before a failing write; and
/// `-o -` refuses a standard output that is an input (`1<>input`).
#[cfg(unix)]
#[test]
fn a_failing_write_is_one_line_and_stdout_is_no_input() {
    let sb = demo_sandbox();
    let run = |script: &str| {
        let out = std::process::Command::new("sh")
            .arg("-c")
            .arg(script)
            .env("COFRE", binary())
            .current_dir(sb.path("."))
            .output()
            .unwrap();
        Run {
            code: out.status.code().unwrap_or(-1),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    };
    run("trap '' XFSZ; ulimit -f 64; exec \"$COFRE\" export d/scenario.json d/plan-optimal.json --format skybrush --rate 200 -o big.zip")
        .assert_bad_input(&["big.zip: cannot write"]);
    assert!(
        !sb.files()
            .iter()
            .any(|f| f.starts_with("big") || f.starts_with(".cofre")),
        "{:?}",
        sb.files()
    );
    run("trap '' XFSZ; ulimit -f 64; exec \"$COFRE\" export d/scenario.json d/plan-optimal.json --format skybrush --rate 200 --out dir")
        .assert_bad_input(&["--out dir: cannot write skybrush.zip"]);
    sb.cofre(&[
        "export",
        "d/plan-optimal.json",
        "--format",
        "skybrush",
        "-o",
        "/dev/full",
    ])
    .assert_bad_input(&["/dev/full"]);
    let scenario = sb.read("d/scenario.json");
    run("exec \"$COFRE\" plan d/scenario.json -o - 1<>d/scenario.json")
        .assert_bad_input(&["standard output", "input file d/scenario.json"]);
    assert_eq!(sb.read("d/scenario.json"), scenario);
}
