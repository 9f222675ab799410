//! Scenario parsing and validation: any bytes; a scenario that validates
//! (and is small enough to be quick) also yields its positions.
#![no_main]

use cofre::validation::Validation;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = cofre::plan::scenario::ScenarioFile::from_json(text) else {
        return;
    };
    let _ = file.invalidities();
    if file.uavs.len() > 2000 {
        return;
    }
    if let Ok(scenario) = cofre::plan::scenario::Scenario::new(file) {
        let positions = scenario.positions();
        assert!(positions.len() <= cofre::plan::scenario::MAX_POSITIONS);
        assert!(positions.iter().all(|p| p.point.x.is_finite() && p.point.y.is_finite()));
    }
});
