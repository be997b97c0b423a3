//! Which robot a domain plans for: the environment's built-in model, the original
//! package's own description (`original=DIR`), or the user's URDF (`robot=FILE`).

use std::path::Path;

use nalgebra::Isometry3;
use opof_sdk::{bail, Args, Result};

use super::Profile;
use crate::{
    dataset::original_problems,
    env::Env,
    robot::{source::RobotSource, Setup},
};

/// The robot of `SBMPHyp[env, ..., original=DIR]`: the original package's own description
/// of the environment's robot, set up as ours (`docs/original/sbmp.md` §3.1). `original`
/// replaces `data`, `robot` and the arguments that describe a robot file; the package's
/// Bookshelf data was made with the package's shelf (`profile=package`).
pub(super) fn original_robot(
    args: &Args,
    env: Env,
    dir: &Path,
    profile: Profile,
) -> Result<RobotSource> {
    let given = [
        ("data", args.get::<Option<String>>("data")?.is_some()),
        ("robot", args.get::<Option<String>>("robot")?.is_some()),
        ("srdf", args.get::<Option<String>>("srdf")?.is_some()),
        ("group", args.get::<Option<Vec<String>>>("group")?.is_some()),
        ("tips", args.get::<Option<Vec<String>>>("tips")?.is_some()),
        ("base", args.get::<Option<Vec<f64>>>("base")?.is_some()),
    ];
    if let Some((name, _)) = given.iter().find(|(_, g)| *g) {
        bail!("original=DIR brings its own data and robot: leave out {name}=");
    }
    if env == Env::Bookshelf && profile == Profile::Paper {
        bail!("the original package's Bookshelf problems stand on its lowered shelf: add profile=package");
    }
    if !original_problems(dir, env).is_dir() {
        bail!(
            "{} is not the unpacked opof_sbmp package (no datasets/{} in it): run plugins/sbmp/scripts/fetch-original.sh and pass the folder it prints",
            dir.display(),
            env.name()
        );
    }
    Ok(RobotSource::original(env.robot(), dir))
}

/// The robot of `SBMPHyp[env, ..., robot=FILE, srdf=, group=, tips=, base=]`: the
/// environment's own without `robot=`; else the file, set up as the environment's robot
/// except where the arguments say otherwise (a given `group` holds no other joint).
pub(super) fn robot_source(args: &Args, env: Env) -> Result<RobotSource> {
    let srdf: Option<String> = args.get("srdf")?;
    let group: Option<Vec<String>> = args.get("group")?;
    let tips: Option<Vec<String>> = args.get("tips")?;
    let base: Option<Vec<f64>> = args.get("base")?;
    let Some(urdf) = args.get::<Option<String>>("robot")? else {
        if srdf.is_some() || group.is_some() || tips.is_some() || base.is_some() {
            bail!("srdf, group, tips and base describe a robot file: pass robot=FILE.urdf too");
        }
        return Ok(RobotSource::Builtin(env.robot()));
    };
    let own = env.robot().setup();
    let base = match base.as_deref() {
        None => own.base,
        Some(&[x, y, z]) => Isometry3::translation(x, y, z),
        Some(&[x, y, z, roll, pitch, yaw]) => {
            crate::robot::urdf::pose([x, y, z], [roll, pitch, yaw])
        }
        Some(other) => bail!(
            "base takes [x, y, z] or [x, y, z, roll, pitch, yaw], got {} numbers",
            other.len()
        ),
    };
    let end_effectors = tips.unwrap_or(own.end_effectors.clone());
    if end_effectors.len() != own.end_effectors.len() {
        bail!(
            "{} has IK targets for {} link(s), but tips names {}",
            env.name(),
            own.end_effectors.len(),
            end_effectors.len()
        );
    }
    let setup = Setup {
        held: if group.is_some() {
            Vec::new()
        } else {
            own.held
        },
        group: group.unwrap_or(own.group),
        base,
        end_effectors,
    };
    Ok(RobotSource::File {
        urdf: urdf.into(),
        srdf: srdf.map(Into::into),
        setup,
    })
}
