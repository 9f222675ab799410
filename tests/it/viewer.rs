//! The viewer in a real browser: Debian's Chromium, headless, on the page
//! `cofre view` writes. At several instants the UAVs the page draws must
//! stand where the plan's timed trajectories put them (within 0.5 m), the
//! closest pair it shows at the verified closest approach must be
//! `verify`'s, and nothing may be logged as an error. A screenshot is left
//! in `target/tmp/viewer.png`.
//!
//! Chromium is `$CHROME`, else `chromium` or `chromium-browser` on the
//! path. The test is ignored by a plain `cargo test`; `cargo test --
//! --ignored` runs it, and then a missing Chromium fails it when
//! `COFRE_REQUIRE_BROWSER` is set (as `.ci/run` sets it) and otherwise
//! says it was skipped and why.

use crate::common::Sandbox;
use cofre::plan::scenario::{Scenario, ScenarioFile, Uav};
use cofre::{Planner, Solver, Timing};
use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROME") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// What the page reports after loading `page#fragment`, and the console
/// lines Chromium logged.
fn load(
    browser: &Path,
    page: &Path,
    fragment: &str,
    screenshot: Option<&Path>,
) -> (serde_json::Value, Vec<String>) {
    let url = format!("file://{}#{fragment}", page.display());
    let profile = tempfile::tempdir().unwrap();
    let mut cmd = Command::new(browser);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--enable-logging=stderr",
        "--window-size=1400,900",
        "--virtual-time-budget=3000",
        "--dump-dom",
    ])
    .arg(format!("--user-data-dir={}", profile.path().display()));
    if let Some(s) = screenshot {
        cmd.arg(format!("--screenshot={}", s.display()));
    }
    let out = cmd.arg(&url).output().expect("run chromium");
    let dom = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let console: Vec<String> = stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("CONSOLE("))
        .map(str::to_string)
        .collect();
    let start = dom
        .find("<pre id=\"cofre-state\" hidden=\"\">")
        .unwrap_or_else(|| panic!("no state in the page for #{fragment}; stderr: {stderr}"));
    let body = &dom[start..];
    let body = &body[body.find('>').unwrap() + 1..body.find("</pre>").unwrap()];
    let text = body
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let state: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("state {text:?}: {e}"));
    (state, console)
}

#[test]
#[ignore = "needs chromium: run with `cargo test -- --ignored` (.ci/run does)"]
fn the_viewer_draws_the_plan_in_a_real_browser() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("COFRE_REQUIRE_BROWSER").is_none(),
            "COFRE_REQUIRE_BROWSER is set but no Chromium was found ($CHROME, chromium, chromium-browser)"
        );
        println!(
            "skipped: no Chromium found ($CHROME, chromium or chromium-browser on the path); install Debian's `chromium` to run this test"
        );
        return;
    };
    // Ten UAVs on the paper's square, one of them spare; ids a browser
    // must not execute.
    let starts = [
        (50.0, 95.0),
        (20.0, 60.0),
        (55.0, 8.0),
        (92.0, 45.0),
        (12.0, 12.0),
        (85.0, 88.0),
        (40.0, 40.0),
        (70.0, 25.0),
        (30.0, 80.0),
        (60.0, 60.0),
    ];
    let uavs: Vec<Uav> = starts
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| {
            let id = if i == 3 {
                "</script><b>x</b>".to_string()
            } else {
                format!("u{}", i + 1)
            };
            Uav::new(id, x, y)
        })
        .collect();
    let scenario = Scenario::new(ScenarioFile::rectangle(100.0, 100.0, 40.0, uavs)).unwrap();
    let planned = Planner::new(&scenario)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap();
    let plan = planned.plan;
    let v = cofre::verify(&scenario, &plan, &[]);
    let closest = v.closest.clone().expect("two UAVs or more");
    let sb = Sandbox::new();
    let page = sb.path("plan.html");
    std::fs::write(&page, cofre::output::viewer::render(&scenario, &plan, &v)).unwrap();
    // The binary writes the same page.
    sb.write("s.json", &scenario.to_json());
    sb.write("p.json", &plan.to_json());
    let run = sb.cofre(&["view", "s.json", "p.json", "-o", "cli.html"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(sb.read("cli.html"), std::fs::read_to_string(&page).unwrap());

    let end = plan.summary.makespan;
    let shot = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("viewer.png");
    for (k, t) in [0.0, end * 0.37, closest.time, end * 0.8, end + 5.0]
        .into_iter()
        .enumerate()
    {
        let fragment = format!("t={t}&full=1");
        let (state, console) = load(
            &browser,
            &page,
            &fragment,
            (k == 1).then_some(shot.as_path()),
        );
        let errors: Vec<&String> = console
            .iter()
            .filter(|l| l.contains("Uncaught") || l.to_lowercase().contains("error"))
            .collect();
        assert!(errors.is_empty(), "console errors at t = {t}: {errors:?}");
        assert_eq!(
            state["errors"],
            serde_json::json!([]),
            "page errors at t = {t}"
        );
        let shown_t = state["t"].as_f64().unwrap();
        assert!(
            (shown_t - t.min(end * 1.02)).abs() < 1e-9,
            "{shown_t} vs {t}"
        );
        // Every UAV where its trajectory puts it.
        let drawn = state["uavs"].as_array().unwrap();
        assert_eq!(drawn.len(), scenario.uavs().len());
        for d in drawn {
            let id = d[0].as_str().unwrap();
            let (x, y) = (d[1].as_f64().unwrap(), d[2].as_f64().unwrap());
            let want = match plan.moves.iter().find(|m| m.uav == id) {
                Some(m) => m.trajectory().at(shown_t),
                None => scenario.uavs().iter().find(|u| u.id == id).unwrap().start(),
            };
            assert!(
                (x - want.x).hypot(y - want.y) < 0.5,
                "{id} at t = {t}: drawn ({x}, {y}), plan ({}, {})",
                want.x,
                want.y
            );
        }
        if t == closest.time {
            let shown = &state["closest"];
            let pair = [shown["a"].as_str().unwrap(), shown["b"].as_str().unwrap()];
            let mut want = [closest.first.as_str(), closest.second.as_str()];
            let mut got = pair;
            want.sort();
            got.sort();
            assert_eq!(
                got, want,
                "the closest pair shown at the verified closest approach"
            );
            assert!((shown["distance"].as_f64().unwrap() - closest.distance).abs() < 1e-6);
        }
    }
    assert!(shot.is_file(), "screenshot written");
    println!("screenshot: {}", shot.display());
}
