//! The world problems are made in and planned in: the environment, its robot, the
//! collision tables and the configuration space; and the making of a problem
//! (`docs/original/sbmp.md` §4.4).

use std::sync::Arc;

use nalgebra::{Isometry3, UnitQuaternion};
use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, SeedableRng},
    Result,
};

use super::{Instance, Rejected, Solved};
use crate::{
    collision::{Checker, Contacts, RobotShapes},
    env::{Env, Layout},
    planner::{interpolate_path, lbkpiece, Budget, Query, Termination},
    profile::Profile,
    robot::{
        ik::IkSettings,
        source::{fnv1a, RobotSource},
        Robot,
    },
    space::Space,
};

/// What generating a problem needs: the environment, its robot and checker tables.
pub struct World {
    /// The environment.
    pub env: Env,
    /// The profile its geometry follows.
    pub geometry: Profile,
    /// The robot's collision tables.
    pub shapes: Arc<RobotShapes>,
    /// Everything that decides the robot model ([`RobotSource::description`](crate::robot::source::RobotSource::description)).
    pub robot_description: String,
    /// The robot's configuration space.
    pub space: Space,
    /// LBKPIECE1 iterations allowed for the solve that accepts a problem.
    pub solve_iterations: u64,
    /// How the solution path that accepts a problem is kept.
    pub basis: Basis,
}

/// How a generated problem's basis (the solution path that accepted it) is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Basis {
    /// The planner's waypoints.
    Waypoints,
    /// Interpolated at the validity resolution, as the package's Bookshelf keeps them.
    Interpolated,
}

/// Start draws per scene, IK attempts per start (`docs/original/sbmp.md` §4.4).
const START_DRAWS: usize = 100;
const IK_ATTEMPTS: usize = 100;

/// LBKPIECE1 iterations within which a generated problem must be solved to be accepted:
/// the stand-in for the paper version's 5 s budget, which would depend on the machine.
pub const ACCEPT_ITERATIONS: u64 = 50_000;

impl World {
    /// The world of `env`'s problems with `robot` (described by `robot_description`,
    /// see [`World::robot_description`]), its shapes colliding by the default rule
    /// ([`Contacts::default`]), accepting within [`ACCEPT_ITERATIONS`].
    pub fn new(
        env: Env,
        geometry: Profile,
        robot: Arc<Robot>,
        robot_description: String,
        basis: Basis,
    ) -> World {
        let exact = Contacts::default();
        Self::with_contacts(env, geometry, robot, robot_description, basis, exact)
    }

    /// As [`World::new`], shapes colliding as `contacts` says.
    pub fn with_contacts(
        env: Env,
        geometry: Profile,
        robot: Arc<Robot>,
        robot_description: String,
        basis: Basis,
        contacts: Contacts,
    ) -> World {
        let space = robot.space();
        World {
            env,
            geometry,
            shapes: Arc::new(RobotShapes::with_contacts(robot, contacts)),
            robot_description,
            space,
            solve_iterations: ACCEPT_ITERATIONS,
            basis,
        }
    }

    /// As [`World::with_contacts`], with the robot of `source` (loaded and described).
    pub fn from_source(
        env: Env,
        geometry: Profile,
        source: &RobotSource,
        basis: Basis,
        contacts: Contacts,
    ) -> Result<World> {
        let robot = Arc::new(source.load()?);
        let description = source.description()?;
        Ok(Self::with_contacts(
            env,
            geometry,
            robot,
            description,
            basis,
            contacts,
        ))
    }

    /// The robot.
    pub fn robot(&self) -> &Arc<Robot> {
        self.shapes.robot()
    }

    /// A name for everything that decides what [`World::make`] makes: the generator's
    /// version, the environment, geometry, robot model, budget and the data seed.
    pub fn fingerprint(&self, data_seed: u64) -> String {
        let contacts = match self.shapes.contacts() {
            Contacts::Exact { allowance } => allowance.to_string(),
            Contacts::Bullet => "bullet".to_string(),
        };
        let text = format!(
            "{}{:?}{}{}{}",
            self.robot_description,
            self.geometry,
            self.solve_iterations,
            // Written as the flag it replaced, so that cached problems keep their keys.
            self.basis == Basis::Interpolated,
            contacts
        );
        format!(
            "v2-{}-{data_seed}-{:016x}",
            self.env.name(),
            fnv1a(text.as_bytes())
        )
    }

    /// A checker for `scene`.
    pub fn checker(&self, scene: &Layout) -> Result<Checker> {
        Ok(Checker::new(
            self.shapes.clone(),
            &self.env.obstacles(scene, self.geometry)?,
            0.0,
        ))
    }

    /// Makes an accepted, solved problem from `seed`: scenes are drawn until one has a
    /// valid start, a goal found by IK on its targets, and an LBKPIECE1 solution.
    pub fn make(&self, seed: u64) -> Result<Solved> {
        let mut rng = SmallRng::seed_from_u64(seed);
        let mut rejected = Rejected::default();
        for _ in 0..10_000 {
            let Some((instance, mut checker)) = self.draw(&mut rng, &mut rejected)? else {
                continue;
            };
            let mut query = Query {
                space: &self.space,
                checker: &mut checker,
                start: instance.start.clone(),
                goal: instance.goal.clone(),
            };
            let settings = lbkpiece::Settings::defaults(self.space.dim());
            let mut stop = Termination::new(Budget::Iterations(self.solve_iterations));
            let solution = lbkpiece::solve(&mut query, &settings, &mut stop, &mut rng);
            if !solution.success {
                rejected.unsolved += 1;
                continue;
            }
            let basis = if self.basis == Basis::Interpolated {
                interpolate_path(&self.space, &solution.path)
            } else {
                solution.path
            };
            return Ok(Solved {
                instance,
                basis,
                rejected,
            });
        }
        bail!(
            "no solvable {} problem in 10000 scenes: the environment or robot model is broken",
            self.env.name()
        )
    }

    /// The first candidate that [`World::make`] draws from `seed`, before LBKPIECE1
    /// decides whether to accept it: `None` when its scene has no valid start or its
    /// targets no valid goal (then `make` goes on to the next scene).
    pub fn candidate(&self, seed: u64) -> Result<Option<Instance>> {
        let mut rng = SmallRng::seed_from_u64(seed);
        Ok(self
            .draw(&mut rng, &mut Rejected::default())?
            .map(|(instance, _)| instance))
    }

    /// One candidate: a scene, a valid start and an IK goal, with the scene's checker;
    /// `None` (counted in `rejected`) when the scene has no valid start or no goal.
    fn draw(
        &self,
        rng: &mut SmallRng,
        rejected: &mut Rejected,
    ) -> Result<Option<(Instance, Checker)>> {
        let robot = self.robot().clone();
        let scene = self.env.random_scene(rng, self.geometry);
        let mut checker = self.checker(&scene)?;
        let Some(start) = (0..START_DRAWS)
            .map(|_| robot.random_configuration(rng))
            .find(|q| checker.valid(q))
        else {
            rejected.no_start += 1;
            return Ok(None);
        };
        let targets = self.env.targets(&scene, rng);
        let Some(goal) = self.goal(&robot, &mut checker, &targets, rng) else {
            rejected.no_goal += 1;
            return Ok(None);
        };
        Ok(Some((Instance { scene, start, goal }, checker)))
    }

    /// Up to 100 IK attempts from random seeds and rest poses; the first accepted
    /// configuration (within limits, every end effector within 0.1 m per axis and
    /// 0.05 rad of its target, collision-free).
    ///
    /// When the end effectors' chains share no joint (Baxter's two arms), an attempt
    /// whose first arm already misses cannot be accepted, so the later arms' solves are
    /// skipped; their random seeds and rest poses are still drawn, which keeps every
    /// later draw, and so every problem made, the same as without the shortcut.
    fn goal(
        &self,
        robot: &Robot,
        checker: &mut Checker,
        targets: &[Isometry3<f64>],
        rng: &mut SmallRng,
    ) -> Option<Vec<f64>> {
        let settings = IkSettings::default();
        let chains: Vec<Vec<usize>> = robot
            .end_effectors
            .iter()
            .map(|&ee| robot.chain(ee))
            .collect();
        let disjoint = chains_disjoint(&chains);
        let mut poses = Vec::new();
        for _ in 0..IK_ATTEMPTS {
            let mut q = robot.random_configuration(rng);
            let mut missed = false;
            for ((&ee, target), chain) in robot.end_effectors.iter().zip(targets).zip(&chains) {
                let mut seed_q = robot.random_configuration(rng);
                let rest = robot.random_configuration(rng);
                if missed {
                    continue;
                }
                robot.solve_ik(ee, target, &mut seed_q, &rest, &settings);
                for &k in chain {
                    q[k] = seed_q[k];
                }
                if disjoint {
                    robot.link_poses(&q, &mut poses);
                    missed = !(robot.within_limits_at(&q, chain.iter().copied())
                        && on_target(&poses[ee], target, 0.1, 0.05));
                }
            }
            if !missed
                && robot.within_limits(&q)
                && reaches(robot, &q, targets, 0.1, 0.05)
                && checker.valid(&q)
            {
                return Some(q);
            }
        }
        None
    }
}

/// Whether no two of `chains` share a joint.
fn chains_disjoint(chains: &[Vec<usize>]) -> bool {
    let mut seen = std::collections::HashSet::new();
    chains.iter().flatten().all(|k| seen.insert(*k))
}

/// The angle between two orientations, `arccos(2⟨q₁, q₂⟩² − 1)`.
pub fn angle_between(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let dot = a.coords.dot(&b.coords);
    (2.0 * dot * dot - 1.0).clamp(-1.0, 1.0).acos()
}

/// Whether every end effector at `q` is within `tolerance` metres per axis and
/// `angle` radians of its target.
pub fn reaches(
    robot: &Robot,
    q: &[f64],
    targets: &[Isometry3<f64>],
    tolerance: f64,
    angle: f64,
) -> bool {
    let mut poses = Vec::new();
    robot.link_poses(q, &mut poses);
    robot
        .end_effectors
        .iter()
        .zip(targets)
        .all(|(&ee, t)| on_target(&poses[ee], t, tolerance, angle))
}

/// Whether `pose` is within `tolerance` metres per axis and `angle` radians of `target`.
fn on_target(pose: &Isometry3<f64>, target: &Isometry3<f64>, tolerance: f64, angle: f64) -> bool {
    let dp = pose.translation.vector - target.translation.vector;
    dp.iter().all(|v| v.abs() <= tolerance)
        && angle_between(&pose.rotation, &target.rotation) <= angle
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use opof_sdk::rand::Rng;

    pub(crate) fn world(env: Env) -> World {
        let source = crate::robot::source::RobotSource::Builtin(env.robot());
        let robot = Arc::new(source.load().unwrap());
        World::new(
            env,
            Profile::Paper,
            robot,
            source.description().unwrap(),
            Basis::Waypoints,
        )
    }

    #[test]
    fn a_candidate_is_the_first_problem_make_draws() {
        let m = world(Env::Cage);
        let (mut first_accepted, mut first_rejected) = (false, false);
        for seed in 0..8 {
            let made = m.make(seed).unwrap();
            let candidate = m.candidate(seed).unwrap();
            let r = made.rejected;
            if r.no_start + r.no_goal + r.unsolved == 0 {
                assert_eq!(candidate.as_ref(), Some(&made.instance), "seed {seed}");
                first_accepted = true;
            } else {
                assert_ne!(candidate.as_ref(), Some(&made.instance), "seed {seed}");
                if r.no_start + r.no_goal == 0 {
                    // Only LBKPIECE1 rejected: the first scene had a start and a goal.
                    assert!(candidate.is_some(), "seed {seed}");
                }
                first_rejected = true;
            }
        }
        assert!(
            first_accepted && first_rejected,
            "both cases among seeds 0..8"
        );
    }

    /// [`World::goal`] without the shortcut: every arm solved in every attempt.
    fn goal_solving_every_arm(
        robot: &Robot,
        checker: &mut Checker,
        targets: &[Isometry3<f64>],
        rng: &mut SmallRng,
    ) -> Option<Vec<f64>> {
        let settings = IkSettings::default();
        for _ in 0..IK_ATTEMPTS {
            let mut q = robot.random_configuration(rng);
            for (&ee, target) in robot.end_effectors.iter().zip(targets) {
                let mut seed_q = robot.random_configuration(rng);
                let rest = robot.random_configuration(rng);
                robot.solve_ik(ee, target, &mut seed_q, &rest, &settings);
                for k in robot.chain(ee) {
                    q[k] = seed_q[k];
                }
            }
            if robot.within_limits(&q)
                && reaches(robot, &q, targets, 0.1, 0.05)
                && checker.valid(&q)
            {
                return Some(q);
            }
        }
        None
    }

    #[test]
    fn skipping_the_second_arm_after_a_miss_changes_no_goal() {
        let m = world(Env::Table);
        let robot = m.robot().clone();
        // Seed 11's first scene has a goal, seed 12's none in 100 attempts.
        for (seed, has_goal) in [(11, true), (12, false)] {
            let mut rng = SmallRng::seed_from_u64(seed);
            let scene = m.env.random_scene(&mut rng, m.geometry);
            let mut checker = m.checker(&scene).unwrap();
            let targets = m.env.targets(&scene, &mut rng);
            let (mut a, mut b) = (rng.clone(), rng);
            let fast = m.goal(&robot, &mut checker, &targets, &mut a);
            let plain = goal_solving_every_arm(&robot, &mut checker, &targets, &mut b);
            assert_eq!(fast, plain);
            assert_eq!(fast.is_some(), has_goal, "seed {seed}");
            assert_eq!(
                a.gen::<u64>(),
                b.gen::<u64>(),
                "the same numbers were drawn"
            );
        }
        assert!(chains_disjoint(&[vec![0, 1], vec![2]]));
        assert!(!chains_disjoint(&[vec![0, 1], vec![1]]));
    }

    #[test]
    fn generated_problems_are_valid_and_reach_their_targets() {
        for env in [Env::Cage, Env::Bookshelf] {
            let m = world(env);
            for s in 0..2 {
                let solved = m.make(s).unwrap();
                let i = &solved.instance;
                let mut c = m.checker(&i.scene).unwrap();
                assert!(c.valid(&i.start) && c.valid(&i.goal), "{env:?}");
                assert!(solved.basis.iter().all(|w| c.valid(w)), "{env:?}");
                assert_eq!(solved.basis.first(), Some(&i.start));
                assert_eq!(solved.basis.last(), Some(&i.goal));
            }
        }
    }
}
