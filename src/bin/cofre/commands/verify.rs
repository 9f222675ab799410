//! `cofre verify`: a plan against its scenario, trusting nothing in it.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &VerifyConfig) -> Result<Outcome> {
    let (scenario, plan, json, failures) =
        (c.scenario.as_path(), c.plan.as_path(), c.json, c.failures);
    let scenario = load_scenario_at(scenario, c.layout, c.altitude)?;
    let plan = Plan::load(plan)?;
    let mut v = verify_on(&scenario, &plan, &c.chain)?;
    if let Some(k) = failures {
        let (ids, disks) = scenario.formation(&plan);
        let formation: Vec<(String, Point)> = ids.into_iter().zip(disks.centres).collect();
        let radii = disks.radii;
        let report =
            cofre::barrier::failures::field_tolerance(scenario.terrain(), &formation, &radii, k)
                .with_context(|| format!("--failures {k}"))?;
        v.push(Check::new(
            CheckName::Failures,
            Status::Info,
            failures_detail(&report),
        ));
        v.failures = Some(report);
    }
    if json {
        console.out(&(serde_json::to_string_pretty(&v)? + "\n"))?;
    } else {
        console.out(&v.report())?;
    }
    Ok(Outcome::from_ok(v.passed))
}

/// `K = 1: 2 of 16 UAVs are critical (u1, u9); …`
fn failures_detail(r: &cofre::barrier::failures::FailureReport) -> String {
    if !r.intact {
        return "the whole formation does not certify, so every loss leaves it open".into();
    }
    let list = |items: &[String]| cofre::plan::verify::abbreviate(items, 8);
    let mut text = if r.critical.is_empty() {
        format!("no single loss among {} UAVs breaks the barrier", r.uavs)
    } else {
        format!(
            "{} of {} UAVs are critical alone ({})",
            r.critical.len(),
            r.uavs,
            list(&r.critical)
        )
    };
    if r.k == 2 {
        let pairs: Vec<String> = r
            .critical_pairs
            .iter()
            .map(|[a, b]| format!("{a}+{b}"))
            .collect();
        text.push_str(&if pairs.is_empty() {
            "; no pair of the others breaks it".to_string()
        } else {
            format!(
                "; {} pairs of the others break it together ({})",
                pairs.len(),
                list(&pairs)
            )
        });
    }
    format!("K = {}: {text}; {} failure sets decided", r.k, r.tested)
}
