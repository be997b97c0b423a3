//! The surrogate's costs: fitting the forest and maximizing EI, at growing histories.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use opof_smac::{
    acquisition::log_scaled,
    forest::Forest,
    maximizer::{maximize, uniform, Effort, Surrogate},
};
use rand_chacha::{rand_core::SeedableRng, ChaCha8Rng};

fn history(rows: usize, n: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let x: Vec<Vec<f64>> = (0..rows).map(|_| uniform(n, &mut rng)).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|p| p.iter().map(|v| (v - 0.3).powi(2)).sum::<f64>() + 0.1 * p[0].sin())
        .collect();
    (x, log_scaled(&y))
}

fn surrogate(c: &mut Criterion) {
    let n = 12;
    let mut group = c.benchmark_group("smac");
    group.sample_size(10);
    for rows in [1000, 5000] {
        let (x, y) = history(rows, n);
        group.bench_with_input(BenchmarkId::new("fit", rows), &rows, |b, _| {
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            b.iter(|| Forest::fit(&x, &y, 10, &mut rng))
        });
        let forest = Forest::fit(&x, &y, 10, &mut ChaCha8Rng::seed_from_u64(1));
        let configs: Vec<Vec<f64>> = x.iter().step_by(3).cloned().collect();
        let eta = configs
            .iter()
            .map(|c| forest.predict(c).0)
            .fold(f64::INFINITY, f64::min);
        let s = Surrogate {
            forest: &forest,
            eta,
            context: &[],
        };
        let effort = Effort {
            random: 8,
            starts: 10,
            plateau: 10,
        };
        group.bench_with_input(BenchmarkId::new("maximize", rows), &rows, |b, _| {
            let mut rng = ChaCha8Rng::seed_from_u64(2);
            b.iter(|| maximize(&s, &configs, n, effort, &mut rng))
        });
    }
    group.finish();
}

criterion_group!(benches, surrogate);
criterion_main!(benches);
