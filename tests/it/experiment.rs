//! `cofre experiment` through the real binary: the CSV's shape and numbers
//! against `cofre plan`, reproducibility, the plots, and bad sweeps.

use crate::common::Sandbox;
use std::collections::HashMap;

/// A tiny sweep: one range, k = n and k = 1.5n, two seeds, every solver,
/// both timing models. Runs through a config file plus a flag override.
fn tiny(sb: &Sandbox, out: &str) -> crate::common::Run {
    sb.write(
        "sweep.toml",
        "aspect_ratios = [1.0]\nsensing_ranges = [250.0]\nfleet_factors = [1.0, 1.5]\nseeds = 2\nfirst_seed = 7\n",
    );
    sb.cofre(&[
        "experiment",
        "--config",
        "sweep.toml",
        "--sides",
        "900",
        "--out",
        out,
    ])
}

/// The rows of a results.csv, each without its solve time (the one column
/// that differs between runs of one sweep).
fn without_solve_times(text: &str) -> Vec<HashMap<String, String>> {
    rows(text)
        .into_iter()
        .map(|mut r| {
            r.remove("solve_seconds").expect("a solve time");
            r
        })
        .collect()
}

fn rows(text: &str) -> Vec<HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), header.len(), "{l}");
            header
                .iter()
                .cloned()
                .zip(cells.iter().map(|c| c.to_string()))
                .collect()
        })
        .collect()
}

#[test]
fn a_tiny_sweep_matches_cofre_plan_and_repeats_exactly() {
    let sb = Sandbox::new();
    let run = tiny(&sb, "one");
    assert_eq!(run.code, 0, "{}", run.stderr);
    let csv = sb.read("one/results.csv");
    let table = rows(&csv);
    // 2 fleet sizes × 2 seeds instances; per instance optimal, greedy,
    // bottleneck and ilp under both timings, capt synchronized only.
    assert_eq!(table.len(), 4 * 9);
    let required = "seed,width,height,sensing_range,uavs,positions,safety_distance,speed,timing,solver,total_distance,max_distance,makespan,crossings,unassigned,unfilled,min_separation,delayed,certified,solve_seconds";
    assert!(csv.starts_with(required));
    let mut per_solver: HashMap<(String, String), usize> = HashMap::new();
    for r in &table {
        *per_solver
            .entry((r["solver"].clone(), r["timing"].clone()))
            .or_default() += 1;
        assert_eq!(r["width"], "900");
        assert_eq!(r["sensing_range"], "250");
    }
    assert_eq!(per_solver.len(), 9);
    assert!(per_solver.values().all(|&n| n == 4));

    // Each row's numbers are what `cofre plan` says for the same instance.
    for r in table.iter().filter(|r| r["status"] == "ok") {
        let g = sb.cofre(&[
            "generate",
            "--width",
            &r["width"],
            "--height",
            &r["height"],
            "--range",
            &r["sensing_range"],
            "--uavs",
            &r["uavs"],
            "--seed",
            &r["seed"],
            "--safety-distance",
            &r["safety_distance"],
            "--speed",
            &r["speed"],
            "-o",
            "s.json",
        ]);
        assert_eq!(g.code, 0, "{}", g.stderr);
        let p = sb.cofre(&[
            "plan",
            "s.json",
            "--solver",
            &r["solver"],
            "--timing",
            &r["timing"],
            "-o",
            "p.json",
        ]);
        assert!(p.code <= 1, "{}", p.stderr);
        let plan: serde_json::Value = serde_json::from_str(&sb.read("p.json")).unwrap();
        let s = &plan["summary"];
        let f = |k: &str| r[k].parse::<f64>().unwrap();
        for key in [
            "total_distance",
            "max_distance",
            "makespan",
            "min_separation",
        ] {
            assert_eq!(f(key), s[key].as_f64().unwrap(), "{key} of {r:?}");
        }
        for key in ["crossings", "delayed"] {
            assert_eq!(r[key], s[key].to_string(), "{key}");
        }
        assert_eq!(r["certified"], s["certified"].to_string());
        assert_eq!(
            r["unfilled"],
            plan["unfilled"].as_array().unwrap().len().to_string()
        );
        assert_eq!(
            r["unassigned"],
            plan["unassigned"].as_array().unwrap().len().to_string()
        );
        assert_eq!(
            r["positions"],
            plan["positions"].as_array().unwrap().len().to_string()
        );
    }

    // Same sweep again: identical but for the solve times.
    assert_eq!(tiny(&sb, "two").code, 0);
    assert_eq!(
        without_solve_times(&csv),
        without_solve_times(&sb.read("two/results.csv"))
    );

    // The plots parse as XML and carry the expected series.
    let expect: &[(&str, &[&str])] = &[
        (
            "total-distance.svg",
            &["optimal", "greedy", "bottleneck", "ilp", "capt"],
        ),
        ("greedy-unfilled.svg", &["k = n", "k = 1.5n"]),
        (
            "solve-time.svg",
            &["optimal", "greedy", "bottleneck", "ilp", "capt"],
        ),
        (
            "min-separation.svg",
            &[
                "optimal, same-speed",
                "optimal, synchronized",
                "capt, synchronized",
            ],
        ),
        (
            "delays.svg",
            &["greedy, same-speed", "bottleneck, synchronized"],
        ),
    ];
    for (file, series) in expect {
        let text = sb.read(&format!("one/{file}"));
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        // A chart whose every value is 0 says so and draws no line; its
        // series are still in the legend.
        let all_zero = doc
            .descendants()
            .any(|n| n.attribute("class") == Some("all-zero"));
        let names: Vec<&str> = if all_zero {
            doc.descendants().filter_map(|n| n.text()).collect()
        } else {
            doc.descendants()
                .filter_map(|n| n.attribute("data-name"))
                .collect()
        };
        for s in *series {
            assert!(names.contains(s), "{file}: no series {s} in {names:?}");
        }
        // Every series has points drawn, or the chart says they are all 0.
        assert!(
            all_zero || doc.descendants().any(|n| n.tag_name().name() == "circle"),
            "{file}"
        );
        assert_eq!(
            all_zero,
            !doc.descendants().any(|n| n.tag_name().name() == "polyline"),
            "{file}"
        );
    }
    let summary = sb.read("one/summary.md");
    assert!(summary.contains("## Greedy-Point-Movement against the optimum"));
    assert!(summary.contains("| 900 × 900 | 250 |"));
    assert!(
        run.stderr.contains("experiment: 4/4 instances (100%)"),
        "{}",
        run.stderr
    );
}

#[test]
fn bad_sweeps_are_refused_and_nothing_is_written() {
    let cases: &[(&str, &[&str])] = &[
        ("colour = \"red\"", &["bad.toml", "unknown field `colour`"]),
        (
            "sensing_ranges = []",
            &["bad.toml", "`sensing_ranges`", "empty"],
        ),
        ("sides = [-100.0]", &["bad.toml", "`sides`", "-100"]),
        ("seeds = \"many\"", &["bad.toml", "invalid type"]),
        (
            "solvers = [\"fastest\"]",
            &["bad.toml", "`solvers`", "fastest"],
        ),
    ];
    for (text, needles) in cases {
        let sb = Sandbox::new();
        sb.write("bad.toml", text);
        let run = sb.cofre(&["experiment", "--config", "bad.toml", "--out", "out"]);
        run.assert_bad_input(needles);
        assert!(!sb.path("out").exists(), "{text}: out/ was created");
    }
    // A flag's bad value names the flag; an existing folder is left as it was.
    let sb = Sandbox::new();
    std::fs::create_dir(sb.path("out")).unwrap();
    sb.write("out/keep.txt", "mine");
    sb.cofre(&[
        "experiment",
        "--quick",
        "--fleet-factors",
        "0.5",
        "--out",
        "out",
    ])
    .assert_bad_input(&["--fleet-factors", "0.5"]);
    sb.cofre(&["experiment", "--quick", "--sides", "-3", "--out", "out"])
        .assert_bad_input(&["--sides", "-3"]);
    sb.cofre(&["experiment", "--config", "missing.toml", "--out", "out"])
        .assert_bad_input(&["missing.toml"]);
    let mut left: Vec<String> = std::fs::read_dir(sb.path("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, vec!["keep.txt"]);
}

/// `--shard I/N` slices and `--merge` puts them back: the merged folder
/// holds the rows, tables and plots of one run of the whole sweep (solve
/// times and the command line aside), and a slice missing or given twice
/// is refused.
#[test]
fn shards_merge_into_the_whole_sweep() {
    let sb = Sandbox::new();
    assert_eq!(tiny(&sb, "whole").code, 0);
    for (i, name) in ["s1", "s2", "s3"].iter().enumerate() {
        sb.write(
            "sweep.toml",
            "aspect_ratios = [1.0]\nsensing_ranges = [250.0]\nfleet_factors = [1.0, 1.5]\nseeds = 2\nfirst_seed = 7\n",
        );
        let shard = format!("{}/3", i + 1);
        let run = sb.cofre(&[
            "experiment",
            "--config",
            "sweep.toml",
            "--sides",
            "900",
            "--shard",
            &shard,
            "--out",
            name,
        ]);
        assert_eq!(run.code, 0, "{}", run.stderr);
    }
    // The slices are disjoint and of about equal size (4 instances in 3).
    let sizes: Vec<usize> = ["s1", "s2", "s3"]
        .iter()
        .map(|s| rows(&sb.read(&format!("{s}/results.csv"))).len())
        .collect();
    let whole = rows(&sb.read("whole/results.csv"));
    assert_eq!(sizes.iter().sum::<usize>(), whole.len());
    assert!(sizes.iter().all(|&n| n > 0 && n < whole.len()), "{sizes:?}");
    // Given in any order.
    let run = sb.cofre(&["experiment", "--merge", "s3", "s1", "s2", "--out", "merged"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(
        without_solve_times(&sb.read("merged/results.csv")),
        without_solve_times(&sb.read("whole/results.csv"))
    );
    // summary.md: every line but the command and the solve-time table.
    let steady = |name: &str| -> Vec<String> {
        let text = sb.read(name);
        let mut keep = Vec::new();
        let mut in_times = false;
        for line in text.lines() {
            if line.starts_with("## ") {
                in_times = line.starts_with("## Solve time");
            }
            if !in_times && !line.starts_with("Regenerate with") {
                keep.push(line.to_string());
            }
        }
        keep
    };
    assert_eq!(steady("merged/summary.md"), steady("whole/summary.md"));
    assert_eq!(sb.read("merged/sweep.toml"), sb.read("whole/sweep.toml"));
    for chart in ["total-distance.svg", "min-separation.svg", "delays.svg"] {
        assert_eq!(
            sb.read(&format!("merged/{chart}")),
            sb.read(&format!("whole/{chart}")),
            "{chart}"
        );
    }
    // A slice missing, or one given twice: refused, nothing written.
    for parts in [&["s1", "s2"][..], &["s1", "s2", "s3", "s3"][..]] {
        let mut args = vec!["experiment", "--merge"];
        args.extend_from_slice(parts);
        args.extend_from_slice(&["--out", "bad"]);
        sb.cofre(&args)
            .assert_bad_input(&["--merge", "rows in the parts"]);
        assert!(!sb.path("bad").exists());
    }
    // A slice of another sweep.
    let run = sb.cofre(&["experiment", "--quick", "--shard", "1/2", "--out", "other"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    sb.cofre(&["experiment", "--merge", "s1", "other", "--out", "bad"])
        .assert_bad_input(&["other/sweep.toml", "not the sweep of"]);
    // Bad slices.
    for bad in ["0/3", "4/3", "1/0", "x", "1/2000000"] {
        sb.cofre(&["experiment", "--quick", "--shard", bad, "--out", "bad"])
            .assert_bad_input(&["--shard", bad]);
    }
}

/// A fleet-mix cell: its rows are what `cofre plan` gives for the
/// generated scenario with the first `round(fraction × uavs)` UAVs flying
/// `fast_factor` times faster, and the summary has the time to form.
/// The scenario `cofre generate` makes from a row's parameters.
fn generated(sb: &Sandbox, row: &HashMap<String, String>) -> serde_json::Value {
    let out = sb.cofre(&[
        "generate",
        "--width",
        &row["width"],
        "--height",
        &row["height"],
        "--range",
        &row["sensing_range"],
        "--uavs",
        &row["uavs"],
        "--seed",
        &row["seed"],
        "--safety-distance",
        &row["safety_distance"],
        "--speed",
        &row["speed"],
    ]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    serde_json::from_str(&out.stdout).unwrap()
}

#[test]
fn fleet_mixes_are_generated_scenarios_with_fast_uavs() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "experiment",
        "--quick",
        "--seeds",
        "1",
        "--sensing-ranges",
        "180",
        "--fleet-factors",
        "1.5",
        "--fast-fractions",
        "0.5",
        "--fast-factor",
        "3",
        "--solvers",
        "bottleneck,optimal",
        "--timings",
        "same-speed",
        "--out",
        "mix",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let rows = rows(&sb.read("mix/results.csv"));
    assert_eq!(rows.len(), 2);
    let summary = sb.read("mix/summary.md");
    assert!(summary.contains("## Time to form (s): mean"), "{summary}");
    assert!(summary.contains("50% at 3×"), "{summary}");
    for row in &rows {
        assert_eq!(
            (row["fast_fraction"].as_str(), row["fast_factor"].as_str()),
            ("0.5", "3")
        );
        let mut s = generated(&sb, row);
        let uavs = s["uavs"].as_array_mut().unwrap();
        let fast = (0.5 * uavs.len() as f64).round() as usize;
        let speed: f64 = row["speed"].parse().unwrap();
        for u in uavs.iter_mut().take(fast) {
            u["speed"] = serde_json::json!(speed * 3.0);
        }
        sb.write("mixed.json", &s.to_string());
        let plan = sb.cofre(&[
            "plan",
            "mixed.json",
            "--solver",
            &row["solver"],
            "-o",
            "p.json",
        ]);
        assert_eq!(plan.code, 0, "{}", plan.stderr);
        let p: serde_json::Value = serde_json::from_str(&sb.read("p.json")).unwrap();
        for key in ["total_distance", "makespan"] {
            let want: f64 = row[key].parse().unwrap();
            let got = p["summary"][key].as_f64().unwrap();
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "{} {key}: {got} against {want}",
                row["solver"]
            );
        }
    }
    let time = |solver: &str| -> f64 {
        rows.iter().find(|r| r["solver"] == solver).unwrap()["makespan"]
            .parse()
            .unwrap()
    };
    assert!(time("bottleneck") <= time("optimal"));
}

/// A range mix: the last UAVs generated see farther; each row is what
/// `cofre plan` makes of that scenario, and a results file from before the
/// range mix (32 columns) still reads.
#[test]
fn range_mixes_are_generated_scenarios_with_long_range_uavs() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "experiment",
        "--quick",
        "--seeds",
        "2",
        "--sensing-ranges",
        "120",
        "--fleet-factors",
        "1.5",
        "--long-fractions",
        "0.75",
        "--long-factor",
        "1.5",
        "--solvers",
        "optimal",
        "--timings",
        "same-speed",
        "--out",
        "mix",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let text = sb.read("mix/results.csv");
    let rows = rows(&text);
    assert_eq!(rows.len(), 2);
    let summary = sb.read("mix/summary.md");
    assert!(summary.contains("## Mixed ranges"), "{summary}");
    assert!(summary.contains("75% see 1.5×"), "{summary}");
    for row in &rows {
        let mut s = generated(&sb, row);
        let uavs = s["uavs"].as_array_mut().unwrap();
        let long = (0.75 * uavs.len() as f64).round() as usize;
        for u in uavs.iter_mut().rev().take(long) {
            u["sensing_range"] = serde_json::json!(180.0);
        }
        sb.write("mixed.json", &s.to_string());
        let plan = sb.cofre(&["plan", "mixed.json", "-o", "p.json"]);
        assert_eq!(plan.code, 0, "{}", plan.stderr);
        let p: serde_json::Value = serde_json::from_str(&sb.read("p.json")).unwrap();
        let want: f64 = row["total_distance"].parse().unwrap();
        let got = p["summary"]["total_distance"].as_f64().unwrap();
        assert!((got - want).abs() <= 1e-9 * want, "{got} against {want}");
        assert_eq!(p["spacing"].as_f64().unwrap().to_string(), row["spacing"]);
        assert_eq!(
            p["moves"].as_array().unwrap().len().to_string(),
            row["serving"]
        );
    }
    // The 32 columns of the file before the range mix read back.
    let old: Vec<String> = text
        .lines()
        .map(|l| l.split(',').take(32).collect::<Vec<_>>().join(","))
        .collect();
    let back = cofre::experiment::csv::from_csv(&old.join("\n")).unwrap();
    assert_eq!(back.len(), 2);
    assert!(back.iter().all(|r| r.job.long_fraction == 0.0));
}

/// Review findings on `--merge`: a sweep whose list repeats a value merges
/// (it panicked), a row of another run in an instance's place is refused
/// (it was merged), and non-finite or negative measures are refused.
#[test]
fn merge_takes_repeated_cells_and_refuses_wrong_rows() {
    let sb = Sandbox::new();
    for (i, out) in ["d1", "d2"].iter().enumerate() {
        let shard = format!("{}/2", i + 1);
        let run = sb.cofre(&[
            "experiment",
            "--quick",
            "--sensing-ranges",
            "250,250",
            "--solvers",
            "optimal,greedy",
            "--shard",
            &shard,
            "--out",
            out,
        ]);
        assert_eq!(run.code, 0, "{}", run.stderr);
    }
    let run = sb.cofre(&["experiment", "--merge", "d1", "d2", "--out", "dm"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let whole = sb.cofre(&[
        "experiment",
        "--quick",
        "--sensing-ranges",
        "250,250",
        "--solvers",
        "optimal,greedy",
        "--out",
        "dw",
    ]);
    assert_eq!(whole.code, 0, "{}", whole.stderr);
    assert_eq!(
        without_solve_times(&sb.read("dm/results.csv")),
        without_solve_times(&sb.read("dw/results.csv"))
    );
    // Another run's row where optimal's should be.
    let text = sb.read("d1/results.csv");
    let swapped = text.replacen("same-speed,optimal", "same-speed,greedy", 1);
    assert_ne!(swapped, text);
    std::fs::create_dir_all(sb.path("e1")).unwrap();
    sb.write("e1/results.csv", &swapped);
    sb.write("e1/sweep.toml", &sb.read("d1/sweep.toml"));
    sb.cofre(&["experiment", "--merge", "e1", "d2", "--out", "bad"])
        .assert_bad_input(&[
            "--merge",
            "a row of greedy same-speed",
            "optimal same-speed",
        ]);
    // Measures that are not finite, or negative.
    for bad in ["NaN", "inf", "-5"] {
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut cells: Vec<String> = lines[1].split(',').map(String::from).collect();
        cells[10] = bad.to_string(); // total_distance
        lines[1] = cells.join(",");
        sb.write("e1/results.csv", &(lines.join("\n") + "\n"));
        sb.cofre(&["experiment", "--merge", "e1", "d2", "--out", "bad"])
            .assert_bad_input(&["e1/results.csv", "line 2", "total_distance", bad]);
        assert!(!sb.path("bad").exists());
    }
}
