//! GC training steps per second: `cargo bench -p opof-gc`. One iteration is one
//! `observe` of one record once the buffer is warm, i.e. one critic, generator and
//! temperature update. Two shapes: RandomWalk2D[5]'s (29 flat features, one
//! Simplex(1, 4)) across widths, and POMDPMacro[LightDark, 8]'s (3 flat features and a
//! set of 10,000 particles of 3 values, Sphere(8, 6)) across `set_items`.
//! `OPOF_GC_BENCH_DEVICE=cuda` runs them on the GPU (`scripts/check-gpu.sh`).

use criterion::{
    criterion_group, criterion_main, measurement::WallTime, BenchmarkGroup, BenchmarkId, Criterion,
    Throughput,
};
use opof_gc::Gc;
use opof_sdk::{
    Algorithm, AlgorithmFactory, DomainInfo, FeatureKind, FeatureSpec, Outcome, ParameterSpace,
    Problem, Record, Tensor,
};

fn domain(spec: &str, parameters: ParameterSpace, features: Vec<FeatureKind>) -> DomainInfo {
    DomainInfo {
        spec: spec.into(),
        description: String::new(),
        parameters: vec![parameters],
        features: features
            .into_iter()
            .enumerate()
            .map(|(i, kind)| FeatureSpec {
                name: format!("feature {i}"),
                kind,
            })
            .collect(),
        objective_range: [-1.0, -0.01],
        defaults: None,
        references: Vec::new(),
    }
}

fn grid() -> DomainInfo {
    domain(
        "RandomWalk2D[5]",
        ParameterSpace::Simplex { count: 1, dim: 4 },
        vec![FeatureKind::Flat { len: 29 }],
    )
}

fn light_dark() -> DomainInfo {
    domain(
        "POMDPMacro[LightDark, 8]",
        ParameterSpace::Sphere { count: 8, dim: 6 },
        vec![
            FeatureKind::Flat { len: 3 },
            FeatureKind::Set { n: 10_000, d: 3 },
        ],
    )
}

/// A problem of `domain`'s shapes whose values depend on `i`.
fn problem(domain: &DomainInfo, i: u64) -> Problem {
    let features = domain
        .features
        .iter()
        .map(|f| {
            let shape = f.kind.shape();
            let len: usize = shape.iter().product();
            let data = (0..len as u64)
                .map(|k| ((k * 7 + i) % 11) as f32 / 11.0)
                .collect();
            Tensor::new(shape.to_vec(), data).unwrap()
        })
        .collect();
    Problem {
        id: i,
        features,
        payload: vec![],
    }
}

fn record(gc: &mut Gc, domain: &DomainInfo, i: u64) -> Record {
    let problem = problem(domain, i);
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

/// `spec` with the device of `OPOF_GC_BENCH_DEVICE` (default: the CPU).
fn on_device(spec: &str) -> String {
    let device = std::env::var("OPOF_GC_BENCH_DEVICE").unwrap_or_else(|_| "cpu".into());
    spec.replace(']', &format!(", device={device}]"))
}

/// A GC of `spec` on `domain` whose buffer holds 100 records, ready to train.
fn warm(spec: &str, domain: &DomainInfo) -> Gc {
    let spec = on_device(spec);
    let mut gc = Gc::create(&Gc::signature().parse(&spec).unwrap(), domain, 0).unwrap();
    let warm: Vec<Record> = (0..100).map(|i| record(&mut gc, domain, i)).collect();
    gc.observe(&warm).unwrap();
    gc
}

/// Benchmarks one training step (a proposal and the `observe` of its record) of a GC
/// of `spec` on `domain`, warmed up as [`warm`] does.
fn bench_step(
    g: &mut BenchmarkGroup<'_, WallTime>,
    id: BenchmarkId,
    spec: &str,
    domain: &DomainInfo,
) {
    let mut gc = warm(spec, domain);
    let mut i = 100;
    g.bench_function(id, |b| {
        b.iter(|| {
            i += 1;
            let r = record(&mut gc, domain, i);
            gc.observe(std::slice::from_ref(&r)).unwrap()
        })
    });
}

fn grid_steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("gc_train_step");
    g.throughput(Throughput::Elements(1));
    g.sample_size(20);
    let domain = grid();
    for latent in [64, 128, 256, 512] {
        let spec = format!("gc[latent={latent}, min_buffer=100]");
        bench_step(&mut g, BenchmarkId::from_parameter(latent), &spec, &domain);
    }
    g.finish();
}

/// The same step on a belief of 10,000 particles, encoding `set_items` of them.
fn set_steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("gc_train_step_light_dark");
    g.throughput(Throughput::Elements(1));
    g.sample_size(10);
    let domain = light_dark();
    for items in [32, 256] {
        let spec = format!("gc[latent=64, min_buffer=100, set_items={items}]");
        bench_step(&mut g, BenchmarkId::new("set_items", items), &spec, &domain);
    }
    g.finish();
}

/// One proposal for one LightDark problem: the encoder over all 10,000 particles.
fn set_proposals(c: &mut Criterion) {
    let mut g = c.benchmark_group("gc_propose_light_dark");
    g.throughput(Throughput::Elements(1));
    g.sample_size(10);
    let domain = light_dark();
    let spec = on_device("gc[latent=64]");
    let mut gc = Gc::create(&Gc::signature().parse(&spec).unwrap(), &domain, 0).unwrap();
    let problem = problem(&domain, 0);
    g.bench_function("one", |b| {
        b.iter(|| gc.propose(std::slice::from_ref(&problem)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, grid_steps, set_steps, set_proposals);
criterion_main!(benches);
