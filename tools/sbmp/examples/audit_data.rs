//! Audits a folder of the original's problems with a collision model
//! (`docs/original/sbmp.md` §6.1): how many starts, goals, basis waypoints and motions it
//! rejects, which pairs collide, and the smallest clearance.
//!
//! ```text
//! cargo run --release -p opof-sbmp-tools --example audit_data -- ENV ORIGINAL [--meshes | --robot=FILE.urdf] [--bullet]
//! ```
//!
//! `ORIGINAL` is the unpacked original package (`scripts/fetch-original.sh`); `ENV` is
//! Cage, Bookshelf or Table. Without `--meshes` the crate's own robot (primitives) is
//! audited, with it the package's robot (its meshes as convex hulls), with `--robot` the
//! given URDF and the SRDF beside it (`FILE.srdf`), set up as the environment's robot (a
//! `describe_robot` output, say); `--bullet` counts shapes closer than PyBullet's contact
//! threshold as colliding (`Contacts::Bullet`), as the original did. The package's
//! geometry is used (its Bookshelf problems stand on the lowered shelf).

use std::path::Path;

use opof_sbmp::{
    collision::Contacts,
    dataset::{original_problems, Basis, OriginalProblems, World},
    env::Env,
    profile::Profile,
    robot::source::RobotSource,
};
use opof_sbmp_tools::audit::Audit;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let meshes = args.iter().any(|a| a == "--meshes");
    let file = args.iter().find_map(|a| a.strip_prefix("--robot="));
    let contacts = if args.iter().any(|a| a == "--bullet") {
        Contacts::Bullet
    } else {
        Contacts::default()
    };
    let positional: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let [env, dir] = positional[..] else {
        eprintln!("usage: audit_data ENV ORIGINAL [--meshes | --robot=FILE.urdf] [--bullet]");
        std::process::exit(2);
    };
    if let Err(e) = run(env, Path::new(dir), meshes, file, contacts) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run(
    env: &str,
    dir: &Path,
    meshes: bool,
    file: Option<&str>,
    contacts: Contacts,
) -> opof_sdk::Result<()> {
    let env = Env::parse(env)?;
    let source = if let Some(urdf) = file {
        RobotSource::File {
            urdf: urdf.into(),
            srdf: Some(Path::new(urdf).with_extension("srdf")),
            setup: env.robot().setup(),
        }
    } else if meshes {
        RobotSource::original(env.robot(), dir)
    } else {
        RobotSource::Builtin(env.robot())
    };
    let world = World::from_source(env, Profile::Package, &source, Basis::Waypoints, contacts)?;
    let d = world.robot().dof();
    let problems = OriginalProblems::read(&original_problems(dir, env), env, d)?.into_all();
    let audit = Audit::of(&world, &problems, problems.len())?;
    println!("{audit}");
    Ok(())
}
