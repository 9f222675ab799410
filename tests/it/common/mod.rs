//! A small harness for running the real `cofre` binary in a temporary folder.

#![allow(dead_code)]

pub mod mutate;
// The library's own SplitMix64, one implementation for both test kinds.
#[path = "../../../src/test_rng.rs"]
mod test_rng;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What one run printed and returned.
pub struct Run {
    /// Exit code.
    pub code: i32,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

impl Run {
    /// Asserts a bad-input failure: exit 2, one `error:` line naming `needles`.
    pub fn assert_bad_input(&self, needles: &[&str]) {
        assert_eq!(self.code, 2, "stderr: {}", self.stderr);
        let lines: Vec<&str> = self.stderr.lines().collect();
        assert_eq!(lines.len(), 1, "one line expected, got {:?}", self.stderr);
        assert!(lines[0].starts_with("error: "), "{}", lines[0]);
        for n in needles {
            assert!(lines[0].contains(n), "`{n}` missing from {}", lines[0]);
        }
        assert!(!self.stderr.contains("panicked"), "{}", self.stderr);
    }
}

/// A temporary working folder.
pub struct Sandbox {
    dir: tempfile::TempDir,
}

impl Sandbox {
    /// A fresh empty folder.
    pub fn new() -> Self {
        Sandbox {
            dir: tempfile::tempdir().expect("temporary folder"),
        }
    }

    /// A path inside the folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// Writes a file inside the folder and returns its path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.path(name);
        std::fs::write(&p, text).expect("write");
        p
    }

    /// Reads a file inside the folder.
    pub fn read(&self, name: &str) -> String {
        std::fs::read_to_string(self.path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    /// The names of the files in the folder, sorted.
    pub fn files(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(self.dir.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// Runs `cofre ARGS` with the folder as working directory: this build's
    /// binary, or the one `COFRE_BIN` names (to run the tests against
    /// another version, such as the one before a fix).
    pub fn cofre(&self, args: &[&str]) -> Run {
        let out = Command::new(binary())
            .args(args)
            .current_dir(self.dir.path())
            .output()
            .expect("run cofre");
        Run {
            code: out.status.code().unwrap_or(-1),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    }
}

/// The binary under test: `COFRE_BIN` when set, else this build's.
pub fn binary() -> PathBuf {
    std::env::var_os("COFRE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_cofre")))
}

/// The path of a fixture file under `tests/fixtures`.
pub fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
        .display()
        .to_string()
}

/// Deterministic pseudo-random numbers (SplitMix64), the same on every
/// machine.
pub struct Rng(pub u64);

impl Rng {
    /// The next value in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        test_rng::splitmix(&mut self.0)
    }
}

/// The demo scenario.
pub const DEMO: &str = include_str!("../../../data/demo-scenario.json");

/// The shipped field (GeoJSON).
pub const FIELD: &str = include_str!("../../../data/field.geojson");

/// Plans `scenario` in `sb` into `plan.json` (with `extra` flags) and
/// reads the plan back.
pub fn plan_in(sb: &Sandbox, scenario: &str, extra: &[&str]) -> Value {
    let mut args = vec!["plan", scenario, "-o", "plan.json"];
    args.extend_from_slice(extra);
    let run = sb.cofre(&args);
    assert!(run.code <= 1, "{}", run.stderr);
    serde_json::from_str(&sb.read("plan.json")).unwrap()
}

/// A sandbox with the demo (`d/scenario.json`, `d/plan-optimal.json`).
pub fn demo_sandbox() -> Sandbox {
    let sb = Sandbox::new();
    assert_eq!(sb.cofre(&["demo", "--out", "d"]).code, 0);
    sb
}

/// Reads a JSON file of the sandbox.
pub fn read_json(sb: &Sandbox, name: &str) -> Value {
    serde_json::from_str(&sb.read(name)).unwrap()
}

/// Asserts a run ended with 0, 1 or 2 and did not panic.
pub fn assert_no_panic(run: &Run) {
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    assert!(
        (0..=2).contains(&run.code),
        "exit {}: {}",
        run.code,
        run.stderr
    );
}
