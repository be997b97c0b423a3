//! GC training steps per second on RandomWalk2D[5]'s shapes (29 features, one
//! Simplex(1, 4)): `cargo bench -p opof-gc`. One iteration is one `observe` of one
//! record once the buffer is warm, i.e. one critic, generator and temperature update.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use opof_gc::Gc;
use opof_sdk::{
    Algorithm, AlgorithmFactory, DomainInfo, FeatureKind, FeatureSpec, Outcome, ParameterSpace,
    Problem, Record, Tensor,
};

fn domain() -> DomainInfo {
    DomainInfo {
        spec: "RandomWalk2D[5]".into(),
        description: String::new(),
        parameters: vec![ParameterSpace::Simplex { count: 1, dim: 4 }],
        features: vec![FeatureSpec {
            name: "board".into(),
            kind: FeatureKind::Flat { len: 29 },
        }],
        objective_range: [-1.0, -0.01],
        defaults: None,
        references: Vec::new(),
    }
}

fn record(gc: &mut Gc, i: u64) -> Record {
    let problem = Problem {
        id: i,
        features: vec![Tensor::vector(
            (0..29).map(|k| ((k + i) % 5) as f32).collect(),
        )],
        payload: vec![],
    };
    let parameters = gc
        .propose(std::slice::from_ref(&problem))
        .unwrap()
        .remove(0);
    Record {
        proposal: i,
        problem,
        parameters,
        outcome: Ok(Outcome::new(-((i % 7) as f64) / 7.0)),
    }
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("gc_train_step");
    g.throughput(Throughput::Elements(1));
    g.sample_size(20);
    for latent in [64, 128, 256, 512] {
        let spec = format!("gc[latent={latent}, min_buffer=100]");
        let mut gc = Gc::create(&Gc::signature().parse(&spec).unwrap(), &domain(), 0).unwrap();
        let warm: Vec<Record> = (0..100).map(|i| record(&mut gc, i)).collect();
        gc.observe(&warm).unwrap();
        let mut i = 100;
        g.bench_with_input(BenchmarkId::from_parameter(latent), &latent, |b, _| {
            b.iter(|| {
                i += 1;
                let r = record(&mut gc, i);
                gc.observe(std::slice::from_ref(&r)).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
