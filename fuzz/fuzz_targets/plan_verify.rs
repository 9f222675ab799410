//! Plan parsing and verification against the embedded demo scenario: any
//! bytes; `verify` must answer without panicking, and never pass a plan
//! that does not fill the positions.
#![no_main]

use libfuzzer_sys::fuzz_target;

static SCENARIO: &str = include_str!("../../data/demo-scenario.json");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scenario = cofre::plan::scenario::Scenario::new(
        cofre::plan::scenario::ScenarioFile::from_json(SCENARIO).unwrap(),
    )
    .unwrap();
    let Ok(plan) = cofre::plan::Plan::from_text("fuzz", text) else {
        return;
    };
    if plan.moves.len() > 5000 {
        return;
    }
    let v = cofre::plan::verify::verify(&scenario, &plan, &[]);
    if v.passed {
        assert_eq!(plan.moves.len(), scenario.positions().len());
    }
});
