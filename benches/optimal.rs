//! The exact solvers at fleet scale: `cargo bench --bench optimal`.
//!
//! `optimal` on uniform instances of 1,000, 5,000 and 10,000 UAVs (k = n),
//! against the dense shortest-augmenting-path solver (`lap::assign`, the
//! textbook route, O(n²·k)) where it finishes in reasonable time; and
//! the same instances as bare points (`point_auction`, what the Python
//! package's `cofre.assign` runs: the targets cut into strips rather than
//! taken along the layout's lines), at 5,000 and 20,000 too.

mod common;

use cofre::geometry::Point;
use cofre::solvers::lap::assign;
use cofre::solvers::line_auction::{line_auction, point_auction};
use cofre::solvers::optimal;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("optimal");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    for n in [1_000usize, 5_000, 10_000] {
        let square = common::square(n, 1);
        let instance = square.instance();
        group.bench_with_input(BenchmarkId::new("optimal", n), &instance, |b, instance| {
            b.iter(|| black_box(optimal(instance).unwrap()))
        });
        if n <= 2_000 {
            let targets: Vec<Point> = square.positions.iter().map(|p| p.point).collect();
            group.bench_with_input(BenchmarkId::new("dense_sap", n), &targets, |b, targets| {
                b.iter(|| black_box(assign(targets, &square.starts, f64::INFINITY).unwrap()))
            });
        }
    }
    group.finish();
    let mut group = c.benchmark_group("points");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    for n in [5_000usize, 20_000] {
        let square = common::square(n, 1);
        let instance = square.instance();
        let targets: Vec<Point> = square.positions.iter().map(|p| p.point).collect();
        group.bench_with_input(
            BenchmarkId::new("line_auction", n),
            &instance,
            |b, instance| b.iter(|| black_box(line_auction(instance).unwrap())),
        );
        group.bench_with_input(
            BenchmarkId::new("point_auction", n),
            &targets,
            |b, targets| b.iter(|| black_box(point_auction(&square.starts, targets).unwrap())),
        );
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
