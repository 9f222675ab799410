//! Exact fleet separation at scale: `cargo bench --bench separation`.
//!
//! Fleets of 10,000 and 100,000 UAVs, uniform over a square (1,000 UAVs per
//! km², at least 3 m apart), each flying at 10 m/s to the foot of its
//! perpendicular on the nearer diagonal — the shape of a barrier fleet
//! moving in — plus the 10,000-UAV `optimal` plan of `benches/optimal.rs`.

mod common;

use cofre::flight::motion::Trajectory;
use cofre::flight::separation::separation;
use cofre::geometry::Point;
use cofre::plan::generate::{GenerateParams, generate};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn toward_the_diagonals(n: usize) -> Vec<Trajectory> {
    let side = (n as f64 / 1000.0).sqrt() * 1000.0;
    let s = generate(&GenerateParams {
        width: side,
        height: side,
        sensing_range: side,
        uavs: Some(n),
        seed: 1,
        safety_distance: 3.0,
        speed: 10.0,
        ..Default::default()
    })
    .expect("fleet");
    s.starts()
        .into_iter()
        .map(|p| {
            // Feet on L2 (y = x) and L1 (y = side − x); take the nearer.
            let f2 = Point::new((p.x + p.y) / 2.0, (p.x + p.y) / 2.0);
            let f1 = Point::new((p.x - p.y + side) / 2.0, (p.y - p.x + side) / 2.0);
            let to = if p.distance(f2) <= p.distance(f1) {
                f2
            } else {
                f1
            };
            Trajectory::planar(p, to, 0.0, p.distance(to) / 10.0)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("separation");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(30));
    for n in [10_000usize, 100_000] {
        let fleet = toward_the_diagonals(n);
        group.bench_with_input(
            BenchmarkId::new("toward_diagonals", n),
            &fleet,
            |b, fleet| b.iter(|| black_box(separation(fleet, 3.0))),
        );
    }
    let square = common::square(10_000, 1);
    let plan = cofre::solvers::optimal(&square.instance()).expect("optimal");
    let fleet: Vec<Trajectory> = plan
        .fates
        .iter()
        .zip(&square.starts)
        .filter_map(|(f, &from)| match f {
            cofre::solvers::Fate::Serves(p) => {
                let to = square.positions[*p].point;
                Some(Trajectory::planar(from, to, 0.0, from.distance(to) / 10.0))
            }
            _ => None,
        })
        .collect();
    group.bench_with_input(
        BenchmarkId::new("optimal_plan", fleet.len()),
        &fleet,
        |b, fleet| b.iter(|| black_box(separation(fleet, 0.05))),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
