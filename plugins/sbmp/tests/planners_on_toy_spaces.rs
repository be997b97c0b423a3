//! The planners on a toy space: SO(2) × SO(2) with a box obstacle in joint space
//! (`docs/original/sbmp.md` §12). Every returned path must be a valid motion from start
//! to goal.

use opof_sbmp::{
    motion::check_motion,
    planner::{lbkpiece, rrt_connect, Budget, Query, Solution, Termination},
    space::{Component, Space},
};
use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

/// Free unless inside the box [−0.5, 0.5] × [−2.5, 2.5] (a wall across the first
/// joint that the second joint's wrap-around cannot avoid).
fn free(q: &[f64]) -> bool {
    !(q[0].abs() < 0.5 && q[1].abs() < 2.5)
}

fn space() -> Space {
    Space::new(vec![Component::So2; 2])
}

/// The query from `start` to `goal` on the toy space, planned by `plan` under an
/// iteration budget with randomness from `seed`.
fn plan_toy(
    start: &[f64],
    goal: &[f64],
    budget: u64,
    seed: u64,
    plan: impl FnOnce(&mut Query<'_>, &mut Termination, &mut SmallRng) -> Solution,
) -> Solution {
    let space = space();
    let mut valid = free;
    let mut query = Query {
        space: &space,
        checker: &mut valid,
        start: start.to_vec(),
        goal: goal.to_vec(),
    };
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut stop = Termination::new(Budget::Iterations(budget));
    plan(&mut query, &mut stop, &mut rng)
}

/// RRTConnect with uniform sampling on the toy space.
fn rrt(start: &[f64], goal: &[f64], range: f64, budget: u64, seed: u64) -> Solution {
    plan_toy(start, goal, budget, seed, |query, stop, rng| {
        rrt_connect::solve(query, range, stop, rng, |sp, r, out| {
            sp.sample_uniform(r, out)
        })
    })
}

fn assert_path(space: &Space, path: &[Vec<f64>], start: &[f64], goal: &[f64]) {
    assert_eq!(path.first().unwrap(), start);
    assert_eq!(path.last().unwrap(), goal);
    let mut valid = free;
    for w in path.windows(2) {
        assert!(check_motion(space, &mut valid, &w[0], &w[1]), "{w:?}");
    }
}

#[test]
fn rrt_connect_goes_round_the_wall() {
    let space = space();
    let (start, goal) = (vec![-1.5, 0.0], vec![1.5, 0.0]);
    let mut solved = 0;
    let mut iterations = Vec::new();
    for seed in 0..50 {
        let s = rrt(&start, &goal, 0.5, 1000, seed);
        if s.success {
            solved += 1;
            iterations.push(s.iterations);
            assert_path(&space, &s.path, &start, &goal);
        }
    }
    iterations.sort_unstable();
    assert!(solved >= 48, "{solved}/50 solved");
    assert!(iterations[iterations.len() / 2] < 200, "{iterations:?}");
}

#[test]
fn lbkpiece_goes_round_the_wall() {
    let space = space();
    let (start, goal) = (vec![-1.5, 0.0], vec![1.5, 0.0]);
    let settings = lbkpiece::Settings {
        range: 0.5,
        border_fraction: 0.9,
        min_valid_path_fraction: 0.5,
        projection: [vec![1.0, 0.0], vec![0.0, 1.0]],
    };
    let mut solved = 0;
    for seed in 0..50 {
        let s = plan_toy(&start, &goal, 5000, seed, |query, stop, rng| {
            lbkpiece::solve(query, &settings, stop, rng)
        });
        if s.success {
            solved += 1;
            assert_path(&space, &s.path, &start, &goal);
        }
    }
    assert!(solved >= 45, "{solved}/50 solved");
}

#[test]
fn invalid_ends_fail_as_ompl_does() {
    for (start, goal, iterations) in [
        (vec![0.0, 0.0], vec![1.5, 0.0], 0),
        (vec![-1.5, 0.0], vec![0.0, 0.0], 100),
    ] {
        let s = rrt(&start, &goal, 0.5, 100, 1);
        assert!(!s.success);
        assert_eq!(s.iterations, iterations);
    }
}

#[test]
fn an_iteration_budget_is_deterministic() {
    let run = || rrt(&[-1.5, 0.0], &[1.5, 0.3], 0.3, 1000, 7);
    assert_eq!(run(), run());
}
