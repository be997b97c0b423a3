//! DESPOT on LightDark: one planner call of 1 and of 100 trials from a fresh initial
//! belief of 10,000 particles, with uniformly random macro-action parameters (L = 8).

use criterion::{criterion_group, criterion_main, Criterion};
use opof_pomdp::{
    belief::{Belief, PARTICLES},
    despot::Budget,
    light_dark::LightDark,
    planner::solve,
};
use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    ParameterSpace,
};

fn despot(c: &mut Criterion) {
    let mut rng = SmallRng::seed_from_u64(0);
    let (task, _) = LightDark::random(&mut rng);
    let belief = Belief::initial(&task, PARTICLES, &mut rng);
    let parameters = ParameterSpace::Sphere { count: 8, dim: 6 }.sample(&mut rng);
    // One trial: what a call costs besides the search (macro-actions, the belief's
    // copy and resampling, the scenarios) plus the first trial's root expansion.
    for trials in [1, 100] {
        let mut seed = 0;
        c.bench_function(&format!("despot/light_dark/L=8/{trials}_trials"), |b| {
            b.iter(|| {
                seed += 1;
                solve(
                    &task,
                    &belief,
                    &parameters.data,
                    8,
                    Budget::Trials(trials),
                    seed,
                )
                .unwrap()
            })
        });
    }
}

criterion_group!(benches, despot);
criterion_main!(benches);
