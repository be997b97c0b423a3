//! The original's own problems against our collision model with the original's robots
//! (`docs/original/sbmp.md` §6.1): every start and goal of the package's 3 × 1000 problems
//! must be valid, and the waypoints and motions of their bases (the first 200 problems'
//! here, all of them with `examples/audit_data.rs`), and the smallest clearance shows the
//! original's effective margin (a few millimetres, not Bullet's 2 cm). With the package's
//! robot and Bullet's contact rule our generator finds no goal where the original's found
//! none (`docs/original/sbmp.md` §4.4's truncated distribution).
//!
//! Needs the original package's files, which the project does not ship:
//! `OPOF_SBMP_ORIGINAL=$(plugins/sbmp/scripts/fetch-original.sh) cargo test -p
//! opof-sbmp-tools --test original_data -- --ignored` (`.ci/run` does so).

use std::path::PathBuf;

use opof_sbmp::{
    collision::Contacts,
    dataset::{original_problems, Basis, OriginalProblems, World},
    env::Env,
    profile::Profile,
    robot::source::RobotSource,
};
use opof_sbmp_tools::audit::Audit;

/// The unpacked package, from `OPOF_SBMP_ORIGINAL`.
fn original() -> PathBuf {
    let dir = std::env::var_os("OPOF_SBMP_ORIGINAL").expect(
        "set OPOF_SBMP_ORIGINAL to the folder plugins/sbmp/scripts/fetch-original.sh prints",
    );
    PathBuf::from(dir)
}

/// The audit of `env`'s problems with the package's robot, shapes colliding as
/// `contacts` says, the bases of the first `with_bases` problems included.
fn audit(env: Env, with_bases: usize, contacts: Contacts) -> Audit {
    let dir = original();
    let source = RobotSource::original(env.robot(), &dir);
    let world =
        World::from_source(env, Profile::Package, &source, Basis::Waypoints, contacts).unwrap();
    let d = world.robot().dof();
    let folder = OriginalProblems::read(&original_problems(&dir, env), env, d).unwrap();
    assert_eq!((folder.train.len(), folder.test.len()), (900, 100));
    let problems = folder.into_all();
    Audit::of(&world, &problems, with_bases).unwrap()
}

fn check(env: Env, with_bases: usize, contacts: Contacts) {
    let audit = audit(env, with_bases, contacts);
    assert!(audit.all_valid(), "{env:?}: {audit}");
    assert!(audit.waypoints > 0 && audit.motions > 0, "{env:?}: {audit}");
    // The original's states keep at least a couple of millimetres clear; none touches.
    for clearance in [audit.scene_clearance, audit.self_clearance] {
        assert!((0.002..0.02).contains(&clearance), "{env:?}: {audit}");
    }
}

#[test]
#[ignore = "needs the original package's files: see the module comment"]
fn the_originals_cage_problems_are_valid() {
    check(Env::Cage, 200, Contacts::default());
}

#[test]
#[ignore = "needs the original package's files: see the module comment"]
fn the_originals_table_problems_are_valid() {
    check(Env::Table, 200, Contacts::default());
}

#[test]
#[ignore = "needs the original package's files: see the module comment"]
fn the_originals_bookshelf_problems_are_valid() {
    // The package's Bookshelf bases are interpolated densely (730,000 waypoints): the
    // first 50, the experience library, are enough here.
    check(Env::Bookshelf, 50, Contacts::default());
}

#[test]
#[ignore = "needs the original package's files: see the module comment"]
fn the_originals_cage_problems_are_valid_under_bullets_contact_rule() {
    // PyBullet's near contacts (`Contacts::Bullet`) reject none of the original's Cage
    // states either: it accepted them under that rule.
    check(Env::Cage, 200, Contacts::Bullet);
}

/// The cage radii of the candidates (a valid start and an IK goal, before planning)
/// drawn from scenes `0..scenes` with the package's robot, shapes colliding as
/// `contacts` says.
fn candidate_radii(scenes: u64, contacts: Contacts) -> Vec<f64> {
    let source = RobotSource::original(Env::Cage.robot(), &original());
    let world = World::from_source(
        Env::Cage,
        Profile::Paper,
        &source,
        Basis::Waypoints,
        contacts,
    )
    .unwrap();
    (0..scenes)
        .filter_map(|seed| world.candidate(seed).unwrap())
        .map(|instance| {
            let at = instance.scene.objects[0].1.translation.vector;
            at.x.hypot(at.y)
        })
        .collect()
}

#[test]
#[ignore = "needs the original package's files: see the module comment"]
fn under_bullets_contact_rule_no_goal_is_found_beyond_the_originals_farthest_cage() {
    // The original's Cage radii end at 0.828 though its scenes reach 0.9: beyond, every
    // goal touches the cage within Bullet's threshold. Ours finds none there either
    // under that rule, and finds some when only overlaps count.
    let bullet = candidate_radii(150, Contacts::Bullet);
    assert!(bullet.len() >= 10, "{} candidates", bullet.len());
    assert!(bullet.iter().all(|&r| r < 0.83), "{bullet:?}");
    let exact = candidate_radii(150, Contacts::default());
    assert!(exact.iter().any(|&r| r > 0.85), "{exact:?}");
}
