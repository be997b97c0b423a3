//! Planner throughput at sizes 5, 11 and 21 with uniform random parameters, one call
//! per iteration on the test problems in turn: `cargo bench -p opof-grid2d`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use opof_grid2d::{Maze2D, RandomWalk2D};
use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    DomainFactory, Parameters, Split,
};

fn bench_domain<D: DomainFactory>(c: &mut Criterion, group: &str) {
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(1));
    for size in [5, 11, 21] {
        let spec = format!("{}[{size}, count=200]", D::signature().name);
        let domain = D::create(&D::signature().parse(&spec).unwrap()).unwrap();
        let info = domain.info();
        let mut set = domain.problem_set(Split::Test, 0).unwrap();
        let problems: Vec<_> = (0..200).map(|_| set.next(None).unwrap()).collect();
        let mut rng = SmallRng::seed_from_u64(1);
        let params: Vec<Parameters> = (0..200)
            .map(|_| Parameters::sample(&info.parameters, &mut rng))
            .collect();
        let mut planner = domain.planner().unwrap();
        let mut i = 0usize;
        g.bench_with_input(BenchmarkId::from_parameter(size), &size, |b, _| {
            b.iter(|| {
                i = (i + 1) % problems.len();
                planner.plan(&problems[i], &params[i], i as u64).unwrap()
            })
        });
    }
    g.finish();
}

fn planners(c: &mut Criterion) {
    bench_domain::<RandomWalk2D>(c, "RandomWalk2D");
    bench_domain::<Maze2D>(c, "Maze2D");
}

criterion_group!(benches, planners);
criterion_main!(benches);
