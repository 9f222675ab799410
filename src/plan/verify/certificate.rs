//! The `certificate` check: the formation's exact penetration certificate
//! ([`crate::barrier::certificate`]), one per region, with each UAV's own
//! range from the scenario; it passes when every region is certified.

use super::context::Context;
use super::verdict;
use crate::barrier::certificate::{Certificate, certify, describe};
use crate::barrier::disks::sensing_radius;
use crate::geometry::Point;
use crate::plan::report::{Check, CheckName, Problem, Status};

/// The certificate check, and the certificates, in region order.
pub(super) fn check(ctx: &Context<'_>) -> (Check, Vec<Certificate>) {
    // The formation is where the moves end.
    let formation: Vec<Point> = ctx.plan.moves.iter().map(|m| ctx.derived(m).1).collect();
    let radii: Vec<f64> = ctx
        .plan
        .moves
        .iter()
        .map(|m| sensing_radius(ctx.own_range(&m.uav)))
        .collect();
    let mut certificates = Vec::new();
    let mut problems = Vec::new();
    for site in &ctx.terrain.sites {
        match certify(&site.region, &formation, &radii) {
            Ok(c) => certificates.push(c),
            Err(e) => problems.push(Problem::new(format!("region {}: {e}", site.region.id))),
        }
    }
    if !problems.is_empty() {
        return (
            verdict(CheckName::Certificate, problems, String::new()),
            certificates,
        );
    }
    let describe = |c: &Certificate| describe(c, formation.len());
    let detail = if certificates.len() == 1 {
        describe(&certificates[0])
    } else {
        certificates
            .iter()
            .map(|c| format!("{}: {}", c.region, describe(c)))
            .collect::<Vec<_>>()
            .join("; ")
    };
    let certified = certificates.iter().all(|c| c.certified);
    let check = Check {
        problems: certificates
            .iter()
            .filter(|c| !c.certified)
            .map(|c| Problem::new(format!("{}: {}", c.region, describe(c))))
            .collect(),
        ..Check::new(
            CheckName::Certificate,
            if certified {
                Status::Pass
            } else {
                Status::Fail
            },
            detail,
        )
    };
    (check, certificates)
}
