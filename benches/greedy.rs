//! Greedy-Point-Movement at fleet scale: `cargo bench --bench greedy`.

mod common;

use cofre::solvers::greedy_point_movement;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("greedy_point_movement");
    group.sample_size(10);
    for n in [1_000usize, 10_000] {
        let square = common::square(n, 1);
        let instance = square.instance();
        group.bench_with_input(BenchmarkId::from_parameter(n), &instance, |b, instance| {
            b.iter(|| black_box(greedy_point_movement(instance)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
