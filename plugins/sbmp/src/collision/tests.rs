use std::f64::consts::PI;

use nalgebra::Isometry3;
use opof_sdk::rand::{rngs::SmallRng, SeedableRng};
use parry3d::shape::SharedShape;

use super::*;
use crate::{
    env::{Env, Layout},
    profile::Profile,
    robot::builtin::Builtin,
};

fn checker(env: Env, scene: &Layout) -> Checker {
    let robot = Arc::new(env.robot().robot().unwrap());
    let obstacles = env.obstacles(scene, Profile::Paper).unwrap();
    Checker::new(
        Arc::new(RobotShapes::new(robot, SELF_ALLOWANCE)),
        &obstacles,
        0.0,
    )
}

fn cage_at(r: f64) -> Layout {
    Layout {
        objects: vec![
            ("cage".into(), Isometry3::translation(r, 0.0, 0.0)),
            ("cube".into(), Isometry3::translation(r, 0.0, 0.0825)),
        ],
    }
}

#[test]
fn random_states_are_often_valid_in_an_empty_world() {
    for b in [Builtin::Ur5, Builtin::Fetch, Builtin::Baxter] {
        let robot = Arc::new(b.robot().unwrap());
        let mut c = Checker::new(
            Arc::new(RobotShapes::new(robot.clone(), SELF_ALLOWANCE)),
            &[],
            0.0,
        );
        let mut rng = SmallRng::seed_from_u64(1);
        let valid = (0..2000)
            .filter(|_| c.valid(&robot.random_configuration(&mut rng)))
            .count();
        println!(
            "{b:?}: {valid}/2000 valid, {} self pairs, always colliding {:?}",
            c.shapes.self_pairs(),
            c.shapes.always_colliding()
        );
        assert!(
            valid > 400,
            "{b:?}: only {valid}/2000 random states are valid"
        );
    }
}

#[test]
fn the_arm_pushed_through_the_cage_collides_and_the_arm_held_up_does_not() {
    let mut c = checker(Env::Cage, &cage_at(0.7));
    // Shoulder lift 0: the arm lies along +x at z ≈ 0.5, through the cage's bars.
    assert!(!c.valid(&[0.0; 6]));
    let hits = c.collisions(&[0.0; 6]);
    assert!(
        !hits.is_empty() && hits.iter().all(|(_, object)| object == "cage"),
        "{hits:?}"
    );
    // The same pose turned away from the cage is free.
    assert!(c.valid(&[3.0, 0.0, 0.0, 0.0, 0.0, 0.0]));
    assert!(c.collisions(&[3.0, 0.0, 0.0, 0.0, 0.0, 0.0]).is_empty());
    // Arm straight up.
    assert!(c.valid(&[0.0, -PI / 2.0, 0.0, 0.0, 0.0, 0.0]));
}

#[test]
fn joint_limits_make_states_invalid_before_geometry() {
    let mut c = checker(Env::Cage, &cage_at(0.7));
    assert!(!c.valid(&[0.0, -PI / 2.0, 3.2, 0.0, 0.0, 0.0]));
}

#[test]
fn bullet_contacts_count_near_misses_as_the_original_did() {
    let robot = Arc::new(Builtin::Ur5.robot().unwrap());
    let up = [0.0, -PI / 2.0, 0.0, 0.0, 0.0, 0.0];
    // A wide wall beside the raised arm, turned 30° about the vertical so that its
    // box overlaps the arm's; placed `gap` metres from the arm's nearest link.
    let wall = |x: f64| {
        let shape = SharedShape::cuboid(0.005, 1.0, 1.0);
        Obstacle {
            object: "wall",
            extent: shape.compute_local_aabb(),
            shape,
            // Moved along its own normal, so the gap changes as `x` does.
            pose: Isometry3::new(
                nalgebra::Vector3::new(x * (PI / 6.0).cos(), x * (PI / 6.0).sin(), 1.0),
                nalgebra::Vector3::z() * (PI / 6.0),
            ),
        }
    };
    let exact = Arc::new(RobotShapes::new(robot.clone(), SELF_ALLOWANCE));
    let bullet = Arc::new(RobotShapes::with_contacts(robot, Contacts::Bullet));
    let at_gap = |gap: f64| {
        let (d, _) = Checker::new(exact.clone(), &[wall(0.5)], 0.0).clearance(&up);
        let x = 0.5 - (d - gap);
        let mut e = Checker::new(exact.clone(), &[wall(x)], 0.0);
        let mut b = Checker::new(bullet.clone(), &[wall(x)], 0.0);
        (e.valid(&up), b.valid(&up))
    };
    // 3 mm away: touching for Bullet (the margins alone make 2 mm, the link's size
    // adds more), free for the exact rule; 5 cm away: free for both.
    assert_eq!(at_gap(0.003), (true, false));
    assert_eq!(at_gap(0.05), (true, true));
    assert!(at_gap(-0.003) == (false, false));
}
