//! The original's own problems: a folder of its YAML files (`docs/original/sbmp.md` §5).

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use opof_sdk::{bail, Error, Result};

use super::{Instance, Rejected, Solved};
use crate::env::{Env, Layout};

/// Problems read from a folder of the original's files.
pub struct OriginalProblems {
    /// Training problems with their bases, in file order.
    pub train: Vec<Solved>,
    /// Test problems.
    pub test: Vec<Solved>,
}

impl OriginalProblems {
    /// Reads `dir` in the paper's layout (`train/` and `test/`, the first 100 test
    /// files) or the package's (one folder, files 000–899 train and 900–999 test).
    pub fn read(dir: &Path, env: Env, d: usize) -> Result<OriginalProblems> {
        if dir.join("train").is_dir() {
            let train = read_list(&dir.join("train"), env, d, None)?;
            let test = read_list(&dir.join("test"), env, d, Some(100))?;
            Ok(OriginalProblems { train, test })
        } else {
            let mut all = read_list(dir, env, d, None)?;
            if all.len() < 2 {
                bail!(
                    "{} holds {} problems: a package-layout folder needs at least 2",
                    dir.display(),
                    all.len()
                );
            }
            let cut = (all.len() * 9 / 10).max(1);
            let test = all.split_off(cut);
            Ok(OriginalProblems { train: all, test })
        }
    }
}

impl OriginalProblems {
    /// Every problem: the training problems, then the test problems.
    pub fn into_all(self) -> Vec<Solved> {
        self.train.into_iter().chain(self.test).collect()
    }
}

/// Where the unpacked original package at `dir` keeps `env`'s problems.
pub fn original_problems(dir: &Path, env: Env) -> PathBuf {
    dir.join("datasets").join(env.name())
}

fn read_list(dir: &Path, env: Env, d: usize, most: Option<usize>) -> Result<Vec<Solved>> {
    let mut indices: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| {
            Error::new(format!(
                "cannot read the dataset folder {}: {e}",
                dir.display()
            ))
        })?
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.strip_prefix("task")
                .and_then(|n| n.strip_suffix(".yaml"))
                .map(str::to_owned)
        })
        .collect();
    indices.sort();
    if let Some(most) = most {
        indices.truncate(most);
    }
    if indices.is_empty() {
        bail!("{} has no taskNNN.yaml files", dir.display());
    }
    indices
        .iter()
        .map(|n| read_problem(dir, n, env, d))
        .collect()
}

fn yaml(path: &Path) -> Result<serde_norway::Value> {
    let text = crate::robot::urdf::read_text(path)?;
    serde_norway::from_str(&text)
        .map_err(|e| Error::new(format!("{}: not YAML: {e}", path.display())))
}

fn floats(
    v: &serde_norway::Value,
    len: usize,
    what: &str,
) -> std::result::Result<Vec<f64>, String> {
    let list = v
        .as_sequence()
        .ok_or_else(|| format!("{what} is not a list"))?;
    let out: Vec<f64> = list
        .iter()
        .map(|x| {
            x.as_f64()
                .ok_or_else(|| format!("{what} holds a non-number"))
        })
        .collect::<std::result::Result<_, _>>()?;
    if out.len() != len {
        return Err(format!("{what} has {} numbers, expected {len}", out.len()));
    }
    Ok(out)
}

fn pose_of(v: &serde_norway::Value, what: &str) -> std::result::Result<Isometry3<f64>, String> {
    let p = floats(&v["position"], 3, &format!("{what}.position"))?;
    let q = floats(&v["orientation"], 4, &format!("{what}.orientation"))?;
    let rotation = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]));
    Ok(Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        rotation,
    ))
}

fn read_problem(dir: &Path, n: &str, env: Env, d: usize) -> Result<Solved> {
    let file = |kind: &str| dir.join(format!("{kind}{n}.yaml"));
    let bad = |kind: &str, e: String| Error::new(format!("{}: {e}", file(kind).display()));
    let task = yaml(&file("task"))?;
    let start = floats(&task["start"], d, "start").map_err(|e| bad("task", e))?;
    let goal = floats(&task["goal"], d, "goal").map_err(|e| bad("task", e))?;
    let scene_yaml = yaml(&file("scene"))?;
    let objects = match env {
        Env::Bookshelf => {
            let mut o = vec![(
                "bookshelf".to_string(),
                pose_of(&scene_yaml["bookshelf"], "bookshelf").map_err(|e| bad("scene", e))?,
            )];
            let cans = scene_yaml["cans"]
                .as_sequence()
                .filter(|c| c.len() == 9)
                .ok_or_else(|| bad("scene", "cans must be a list of 9 poses".into()))?;
            for (i, c) in cans.iter().enumerate() {
                o.push((
                    format!("can{i}"),
                    pose_of(c, "can").map_err(|e| bad("scene", e))?,
                ));
            }
            o
        }
        _ => env
            .objects()
            .into_iter()
            .map(|name| {
                pose_of(&scene_yaml[name.as_str()], &name)
                    .map(|p| (name, p))
                    .map_err(|e| bad("scene", e))
            })
            .collect::<Result<_>>()?,
    };
    let basis_yaml = yaml(&file("basis"))?;
    let basis = basis_yaml
        .as_sequence()
        .ok_or_else(|| bad("basis", "not a list of waypoints".into()))?
        .iter()
        .map(|w| floats(w, d, "a waypoint").map_err(|e| bad("basis", e)))
        .collect::<Result<Vec<_>>>()?;
    if basis.is_empty() {
        return Err(bad("basis", "no waypoints".into()));
    }
    Ok(Solved {
        instance: Instance {
            scene: Layout { objects },
            start,
            goal,
        },
        basis,
        rejected: Rejected::default(),
    })
}
