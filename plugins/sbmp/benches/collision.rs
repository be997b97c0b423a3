//! Validity checks per second per robot, in its environment's random scenes; and, when
//! `OPOF_SBMP_ORIGINAL` names the original package's files
//! (`plugins/sbmp/scripts/fetch-original.sh`), with the package's robots (their meshes
//! as convex hulls) on the package's first problem of each environment, under both
//! contact rules, along its solution path as a planner's checks run.

use std::{path::PathBuf, sync::Arc};

use criterion::{criterion_group, criterion_main, Criterion};
use opof_sbmp::{
    collision::{Checker, Contacts, RobotShapes, SELF_ALLOWANCE},
    dataset::{original_problems, Basis, OriginalProblems, World},
    env::Env,
    profile::Profile,
    robot::source::RobotSource,
};
use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

fn checks(c: &mut Criterion) {
    for env in [Env::Cage, Env::Bookshelf, Env::Table] {
        let robot = Arc::new(env.robot().robot().unwrap());
        let shapes = Arc::new(RobotShapes::new(robot.clone(), SELF_ALLOWANCE));
        let mut rng = SmallRng::seed_from_u64(1);
        let scene = env.random_scene(&mut rng, Profile::Paper);
        let checker = Checker::new(shapes, &env.obstacles(&scene, Profile::Paper).unwrap(), 0.0);
        let states: Vec<Vec<f64>> = (0..1024)
            .map(|_| robot.random_configuration(&mut rng))
            .collect();
        bench_states(c, &format!("valid/{:?}", env.robot()), checker, &states);
    }
}

fn original_checks(c: &mut Criterion) {
    let Some(dir) = std::env::var_os("OPOF_SBMP_ORIGINAL").map(PathBuf::from) else {
        eprintln!("OPOF_SBMP_ORIGINAL is not set: no benchmarks with the original's robots");
        return;
    };
    for env in [Env::Cage, Env::Bookshelf, Env::Table] {
        let source = RobotSource::original(env.robot(), &dir);
        for (rule, contacts) in [("exact", Contacts::default()), ("bullet", Contacts::Bullet)] {
            let world =
                World::from_source(env, Profile::Package, &source, Basis::Waypoints, contacts)
                    .unwrap();
            let folder =
                OriginalProblems::read(&original_problems(&dir, env), env, world.robot().dof())
                    .unwrap();
            let problem = &folder.train[0];
            // The solution path at a hundred states per segment: consecutive checks
            // close together, as a planner's motion checks are.
            let path: Vec<Vec<f64>> = problem
                .basis
                .windows(2)
                .flat_map(|w| {
                    (0..100).map(move |k| {
                        let t = k as f64 / 100.0;
                        w[0].iter()
                            .zip(&w[1])
                            .map(|(a, b)| a + t * (b - a))
                            .collect()
                    })
                })
                .collect();
            let checker = world.checker(&problem.instance.scene).unwrap();
            let name = format!("valid along a path/{:?} hulls, {rule}", env.robot());
            bench_states(c, &name, checker, &path);
        }
    }
}

/// Benchmarks `checker` on `states`, one after another and round again.
fn bench_states(c: &mut Criterion, name: &str, mut checker: Checker, states: &[Vec<f64>]) {
    let mut i = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) % states.len();
            checker.valid(&states[i])
        })
    });
}

criterion_group!(benches, checks, original_checks);
criterion_main!(benches);
