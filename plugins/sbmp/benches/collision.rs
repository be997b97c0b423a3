//! Validity checks per second per robot, in its environment's random scenes.

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion};
use opof_sbmp::{
    collision::{Checker, RobotShapes, SELF_ALLOWANCE},
    env::{Env, Geometry},
};
use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

fn checks(c: &mut Criterion) {
    for env in [Env::Cage, Env::Bookshelf, Env::Table] {
        let robot = Arc::new(env.robot().robot().unwrap());
        let shapes = Arc::new(RobotShapes::new(robot.clone(), SELF_ALLOWANCE));
        let mut rng = SmallRng::seed_from_u64(1);
        let scene = env.random_scene(&mut rng, Geometry::Paper);
        let mut checker = Checker::new(
            shapes,
            &env.obstacles(&scene, Geometry::Paper).unwrap(),
            0.0,
        );
        let states: Vec<Vec<f64>> = (0..1024)
            .map(|_| robot.random_configuration(&mut rng))
            .collect();
        let mut i = 0;
        c.bench_function(&format!("valid/{:?}", env.robot()), |b| {
            b.iter(|| {
                i = (i + 1) % states.len();
                checker.valid(&states[i])
            })
        });
    }
}

criterion_group!(benches, checks);
criterion_main!(benches);
