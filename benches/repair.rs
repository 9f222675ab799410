//! Repair beside planning from scratch: `cargo bench --bench repair`.
//!
//! The dense formation of `benches/end_to_end.py` (UAVs uniform over a
//! square whose diagonals hold `n` positions 3 m apart, safety distance
//! 2.5 m, seed 1), planned with `optimal`; then every hundredth UAV of the
//! plan fails (1%, no spare: the shift repair) and `repair` brings the
//! barrier back, beside `Planner::plan` of the same scenario. Filter with
//! `cargo bench --bench repair -- 4000` for the small size alone.

use cofre::plan::generate::{GenerateParams, generate};
use cofre::plan::pipeline::Planner;
use cofre::plan::repair::repair;
use cofre::solvers::{Solver, Timing};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("repair");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    for n in [4_000usize, 40_000] {
        let side = n as f64 * 3.0 / (2.0 * 2f64.sqrt());
        let scenario = generate(&GenerateParams {
            width: side,
            height: side,
            sensing_range: 3.0,
            uavs: None,
            seed: 1,
            safety_distance: 2.5,
            speed: 10.0,
            ..Default::default()
        })
        .expect("scenario");
        let planner = || {
            Planner::new(&scenario)
                .solver(Solver::Optimal)
                .timing(Timing::SameSpeed)
                .plan()
                .expect("plan")
                .plan
        };
        let base = planner();
        let failed: Vec<String> = base
            .moves
            .iter()
            .step_by(100)
            .map(|m| m.uav.clone())
            .collect();
        group.bench_with_input(BenchmarkId::new("repair_1pct", n), &failed, |b, failed| {
            b.iter(|| black_box(repair(&scenario, &base, &[], failed).expect("repair")))
        });
        group.bench_function(BenchmarkId::new("plan", n), |b| {
            b.iter(|| black_box(planner()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
