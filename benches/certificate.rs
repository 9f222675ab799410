//! The barrier guarantees at scale: `cargo bench --bench certificate`.
//!
//! - the exact certificate of the paper's formation (Algorithm 1's
//!   positions, `r = D/(n/2)` on a 1000 m square) at 1,000 and 10,000 UAVs;
//! - a hard case: 10,000 disks uniform over the square, `r = 6 m` (near the
//!   percolation threshold, so many boundary contacts, and a witness path
//!   to find);
//! - `failure_tolerance` with K = 1 on the 10,000-UAV formation;
//! - 1,000 intruders of each type past the 1,000-UAV formation.

mod common;

use cofre::barrier::certificate::certify;
use cofre::barrier::region::Region;
use cofre::geometry::Point;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn formation(n: usize) -> (Vec<Point>, f64) {
    let sq = common::square(n, 1);
    let r = sq.scenario.sensing_radius();
    (sq.positions.iter().map(|p| p.point).collect(), r)
}

fn benches(c: &mut Criterion) {
    let region = Region::new(1000.0, 1000.0);
    let mut group = c.benchmark_group("certificate");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    for n in [1000, 10_000] {
        let (disks, r) = formation(n);
        group.bench_with_input(BenchmarkId::new("formation", n), &disks, |b, d| {
            b.iter(|| assert!(certify(&region, black_box(d), r).unwrap().certified))
        });
    }
    let random: Vec<Point> =
        cofre::plan::generate::generate(&cofre::plan::generate::GenerateParams {
            width: 1000.0,
            height: 1000.0,
            sensing_range: 1000.0,
            uavs: Some(10_000),
            seed: 3,
            safety_distance: 0.0,
            speed: 10.0,
            ..Default::default()
        })
        .unwrap()
        .starts();
    group.bench_function("random-10000-r6", |b| {
        b.iter(|| certify(&region, black_box(&random), 6.0).unwrap())
    });
    let (disks, r) = formation(10_000);
    let named: Vec<(String, Point)> = disks
        .iter()
        .enumerate()
        .map(|(i, p)| (format!("u{i}"), *p))
        .collect();
    group.bench_function("failures-k1-10000", |b| {
        b.iter(|| {
            cofre::barrier::failures::failure_tolerance(&region, black_box(&named), r, 1).unwrap()
        })
    });
    let (disks, r) = formation(1000);
    group.bench_function("intruders-4x1000-on-1000", |b| {
        b.iter(|| cofre::barrier::intruders::simulate(&region, black_box(&disks), r, 1000, 1))
    });
    group.finish();
}

criterion_group!(certificate, benches);
criterion_main!(certificate);
