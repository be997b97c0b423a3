//! The cost of building one planner call's 8 macro-actions from a `Sphere(8, 6)`
//! parameter (`docs/original/pomdp.md` §5), which runs outside DESPOT's time budget.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use opof_pomdp::macro_action::curve_headings;
use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    ParameterSpace,
};

fn macro_actions(c: &mut Criterion) {
    let space = ParameterSpace::Sphere { count: 8, dim: 6 };
    let mut rng = SmallRng::seed_from_u64(0);
    let parameters = space.sample(&mut rng);
    for length in [5, 8] {
        c.bench_function(&format!("macro_actions/L={length}"), |b| {
            b.iter(|| curve_headings(black_box(&parameters.data), length).unwrap())
        });
    }
}

criterion_group!(benches, macro_actions);
criterion_main!(benches);
