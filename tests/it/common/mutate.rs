//! Mutations of JSON files for the property tests: a field deleted, a
//! number perturbed, an element duplicated or a type changed, at any path;
//! seeded, so every run tries the same mutations.

use crate::common::Sandbox;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use serde_json::Value;
use std::sync::OnceLock;

/// Every path into a JSON value (object keys and array indices), the root
/// excluded.
pub fn paths(v: &Value, prefix: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                prefix.push(Step::Key(k.clone()));
                out.push(prefix.clone());
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                prefix.push(Step::Index(i));
                out.push(prefix.clone());
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
pub enum Step {
    Key(String),
    Index(usize),
}

#[derive(Clone, Copy, Debug)]
pub enum Mutation {
    Delete,
    /// Relative perturbation (well above verify's 1e-9 tolerance).
    Scale(f64),
    /// Absolute perturbation.
    Shift(f64),
    /// An extreme value.
    Extreme(u8),
    Duplicate,
    /// Another JSON type in place of the value.
    Retype(u8),
}

pub fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        Just(Mutation::Delete),
        (-0.5f64..0.5)
            .prop_filter("large enough", |f| f.abs() > 1e-6)
            .prop_map(Mutation::Scale),
        (-50.0f64..50.0)
            .prop_filter("large enough", |d| d.abs() > 1e-3)
            .prop_map(Mutation::Shift),
        (0u8..6).prop_map(Mutation::Extreme),
        Just(Mutation::Duplicate),
        (0u8..5).prop_map(Mutation::Retype),
    ]
}

/// Applies `m` at `path`; false when it does not apply there.
pub fn apply(root: &mut Value, path: &[Step], m: Mutation) -> bool {
    let (last, parent_path) = path.split_last().expect("non-empty path");
    let mut parent = root;
    for step in parent_path {
        parent = match step {
            Step::Key(k) => &mut parent[k.as_str()],
            Step::Index(i) => &mut parent[*i],
        };
    }
    match m {
        Mutation::Delete => match (parent, last) {
            (Value::Object(map), Step::Key(k)) => map.remove(k).is_some(),
            (Value::Array(items), Step::Index(i)) => {
                items.remove(*i);
                true
            }
            _ => false,
        },
        Mutation::Duplicate => match (parent, last) {
            (Value::Array(items), Step::Index(i)) => {
                let copy = items[*i].clone();
                items.insert(*i, copy);
                true
            }
            _ => false,
        },
        _ => {
            let target = match last {
                Step::Key(k) => &mut parent[k.as_str()],
                Step::Index(i) => &mut parent[*i],
            };
            match m {
                Mutation::Scale(f) => match target.as_f64() {
                    Some(v) if v != 0.0 => {
                        *target = (v * (1.0 + f)).into();
                        true
                    }
                    _ => false,
                },
                Mutation::Shift(d) => match target.as_f64() {
                    Some(v) => {
                        *target = (v + d).into();
                        true
                    }
                    None => false,
                },
                Mutation::Extreme(k) => {
                    if !target.is_number() {
                        return false;
                    }
                    *target = match k {
                        0 => 1e308.into(),
                        1 => (-1e308).into(),
                        2 => 0.into(),
                        3 => 5e-324.into(),
                        4 => u64::MAX.into(),
                        _ => (-1).into(),
                    };
                    true
                }
                Mutation::Retype(k) => {
                    *target = match k {
                        0 => Value::Null,
                        1 => "x".into(),
                        2 => Value::Array(vec![]),
                        3 => serde_json::json!({}),
                        _ => true.into(),
                    };
                    true
                }
                Mutation::Delete | Mutation::Duplicate => unreachable!(),
            }
        }
    }
}

/// The demo's scenario and optimal plan, made once.
pub fn demo_files() -> &'static (String, String) {
    static FIXTURE: OnceLock<(String, String)> = OnceLock::new();
    FIXTURE.get_or_init(|| {
        let sb = Sandbox::new();
        assert_eq!(sb.cofre(&["demo", "--out", "d"]).code, 0);
        (sb.read("d/scenario.json"), sb.read("d/plan-optimal.json"))
    })
}

/// What a plan says about motion and positions, after parsing: the names,
/// and the numbers (compared with verify's relative tolerance: a change of
/// 10⁻³⁰⁰ s in a departure is no change).
pub fn motion(text: &str) -> Option<(String, Vec<f64>)> {
    let plan = cofre::plan::Plan::from_text("plan", text).ok()?;
    let mut names = format!("{:?} {:?} {:?}", plan.idle, plan.unassigned, plan.repair);
    let mut numbers = Vec::new();
    for m in &plan.moves {
        names.push_str(&format!(" {} {}", m.uav, m.position));
        numbers.extend([
            m.from.x, m.from.y, m.to.x, m.to.y, m.distance, m.depart, m.arrive, m.delay,
        ]);
    }
    for p in &plan.positions {
        names.push_str(&format!(" {} {:?}", p.id, p.barriers));
        numbers.extend([p.x, p.y]);
    }
    Some((names, numbers))
}

/// True when the two readings differ beyond verify's tolerance.
pub fn differ(a: &Option<(String, Vec<f64>)>, b: &Option<(String, Vec<f64>)>) -> bool {
    match (a, b) {
        (Some((na, xa)), Some((nb, xb))) => {
            na != nb
                || xa.len() != xb.len()
                || xa
                    .iter()
                    .zip(xb)
                    .any(|(x, y)| (x - y).abs() > 1e-9 * (1.0 + x.abs().max(y.abs())))
        }
        (None, None) => false,
        _ => true,
    }
}

pub fn seeded(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(20261214),
        failure_persistence: None,
        ..Config::default()
    }
}
