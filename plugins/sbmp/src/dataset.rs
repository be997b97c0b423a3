//! Problem instances: generated the way the original made its datasets
//! (`docs/original/sbmp.md` §3.4), one instance per (data seed, split, index) so that any
//! instance can be made on its own, or read from a folder of the original's YAML files
//! (`docs/original/sbmp.md` §4).

use std::{
    collections::HashMap,
    path::{Path, PathBuf},
    sync::{Arc, Mutex, OnceLock},
};

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, SeedableRng},
    seed, Error, Result,
};
use serde::{Deserialize, Serialize};

use crate::{
    collision::{Checker, Contacts, RobotShapes},
    env::{Env, Geometry, Scene},
    planner::{interpolate_path, lbkpiece, Budget, Query, Termination},
    robot::{
        ik::IkSettings,
        source::{fnv1a, RobotSource},
        Robot,
    },
    space::Space,
};

/// A motion-planning problem: a scene, a start and a goal configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    /// Where the objects are.
    pub scene: Scene,
    /// Start configuration, planning-group order.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
}

/// An instance with the solution path that made it acceptable (its `basis`).
#[derive(Clone, Debug, PartialEq)]
pub struct Solved {
    /// The problem.
    pub instance: Instance,
    /// A solution path, start to goal.
    pub basis: Vec<Vec<f64>>,
    /// How many candidates were rejected on the way (zero for read problems).
    pub rejected: Rejected,
}

/// Candidate problems rejected while making one (`docs/original/sbmp.md` §3.4's rejection
/// scheme).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rejected {
    /// Scenes without a valid start in 100 draws.
    pub no_start: u32,
    /// Scenes whose targets no IK attempt reached validly.
    pub no_goal: u32,
    /// Problems LBKPIECE1 did not solve in its budget.
    pub unsolved: u32,
}

/// What generating a problem needs: the environment, its robot and checker tables.
pub struct Maker {
    /// The environment.
    pub env: Env,
    /// Its geometry release.
    pub geometry: Geometry,
    /// The robot's collision tables.
    pub shapes: Arc<RobotShapes>,
    /// Everything that decides the robot model ([`RobotSource::description`](crate::robot::source::RobotSource::description)).
    pub robot_description: String,
    /// The robot's configuration space.
    pub space: Space,
    /// LBKPIECE1 iterations allowed for the solve that accepts a problem.
    pub solve_iterations: u64,
    /// Whether bases are interpolated at the validity resolution (the package's Bookshelf).
    pub interpolate: bool,
}

/// Start draws per scene, IK attempts per start (`docs/original/sbmp.md` §3.4).
const START_DRAWS: usize = 100;
const IK_ATTEMPTS: usize = 100;

/// LBKPIECE1 iterations within which a generated problem must be solved to be accepted:
/// the stand-in for the paper version's 5 s budget, which would depend on the machine.
pub const ACCEPT_ITERATIONS: u64 = 50_000;

impl Maker {
    /// The maker of `env`'s problems with `robot` (described by `robot_description`,
    /// see [`Maker::robot_description`]), its shapes colliding by the default rule
    /// ([`Contacts::default`]), accepting within [`ACCEPT_ITERATIONS`].
    pub fn new(
        env: Env,
        geometry: Geometry,
        robot: Arc<Robot>,
        robot_description: String,
        interpolate: bool,
    ) -> Maker {
        let exact = Contacts::default();
        Self::with_contacts(env, geometry, robot, robot_description, interpolate, exact)
    }

    /// As [`Maker::new`], shapes colliding as `contacts` says.
    pub fn with_contacts(
        env: Env,
        geometry: Geometry,
        robot: Arc<Robot>,
        robot_description: String,
        interpolate: bool,
        contacts: Contacts,
    ) -> Maker {
        let space = robot.space();
        Maker {
            env,
            geometry,
            shapes: Arc::new(RobotShapes::with_contacts(robot, contacts)),
            robot_description,
            space,
            solve_iterations: ACCEPT_ITERATIONS,
            interpolate,
        }
    }

    /// As [`Maker::with_contacts`], with the robot of `source` (loaded and described).
    pub fn from_source(
        env: Env,
        geometry: Geometry,
        source: &RobotSource,
        interpolate: bool,
        contacts: Contacts,
    ) -> Result<Maker> {
        let robot = Arc::new(source.load()?);
        let description = source.description()?;
        Ok(Self::with_contacts(
            env,
            geometry,
            robot,
            description,
            interpolate,
            contacts,
        ))
    }

    /// The robot.
    pub fn robot(&self) -> &Arc<Robot> {
        self.shapes.robot()
    }

    /// A name for everything that decides what [`Maker::make`] makes: the generator's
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
            self.interpolate,
            contacts
        );
        format!(
            "v2-{}-{data_seed}-{:016x}",
            self.env.name(),
            fnv1a(text.as_bytes())
        )
    }

    /// A checker for `scene`.
    pub fn checker(&self, scene: &Scene) -> Result<Checker> {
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
            let basis = if self.interpolate {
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

    /// The first candidate that [`Maker::make`] draws from `seed`, before LBKPIECE1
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

/// Which list of problems.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum List {
    /// Training problems.
    Train,
    /// Test problems.
    Test,
}

/// Generated problems shared by every planner and problem set of the process: a
/// problem is made once per (maker key, list, index).
#[derive(Default)]
pub struct Cache {
    made: Mutex<HashMap<(String, List, usize), Arc<Slot>>>,
}

/// One problem, made once (or the error of making it).
type Slot = OnceLock<Result<Arc<Solved>, String>>;

impl Cache {
    /// The process-wide cache.
    pub fn global() -> &'static Cache {
        static CACHE: OnceLock<Cache> = OnceLock::new();
        CACHE.get_or_init(Cache::default)
    }

    /// Problem `index` of `list`, made by `maker` from `data_seed` if not yet made.
    /// `key` is the maker's [fingerprint](Maker::fingerprint) for `data_seed`: it names
    /// the problems in memory and their folder on disk.
    pub fn get(
        &self,
        key: &str,
        maker: &Maker,
        data_seed: u64,
        list: List,
        index: usize,
    ) -> Result<Arc<Solved>> {
        let slot = {
            let mut made = self.made.lock().unwrap_or_else(|p| p.into_inner());
            made.entry((key.to_owned(), list, index))
                .or_default()
                .clone()
        };
        let stream = match list {
            List::Train => "sbmp/train",
            List::Test => "sbmp/test",
        };
        slot.get_or_init(|| {
            let file = disk_dir().map(|d| {
                d.join(key)
                    .join(format!("{stream}-{index}.json").replace('/', "-"))
            });
            if let Some(solved) = file.as_deref().and_then(read_cached) {
                return Ok(Arc::new(solved));
            }
            let solved = maker
                .make(seed::derive(data_seed, stream, index as u64))
                .map_err(|e| e.message().to_owned())?;
            if let Some(file) = &file {
                write_cached(file, &solved);
            }
            Ok(Arc::new(solved))
        })
        .clone()
        .map_err(Error::new)
    }
}

/// Where generated problems are kept between processes: `OPOF_SBMP_CACHE`, else the
/// user's cache folder (`~/.cache/opof-rs/sbmp`); `OPOF_SBMP_CACHE=` (empty) turns it off.
pub fn disk_dir() -> Option<std::path::PathBuf> {
    match std::env::var_os("OPOF_SBMP_CACHE") {
        Some(v) if v.is_empty() => None,
        Some(v) => Some(v.into()),
        None => dirs::cache_dir().map(|d| d.join("opof-rs").join("sbmp")),
    }
}

/// A problem as the disk cache stores it.
#[derive(Serialize, Deserialize)]
struct Stored {
    instance: Instance,
    basis: Vec<Vec<f64>>,
}

/// A cached problem, or `None` when the file is missing or unreadable (it is then made
/// again and rewritten).
fn read_cached(file: &Path) -> Option<Solved> {
    let stored: Stored = serde_json::from_slice(&std::fs::read(file).ok()?).ok()?;
    Some(Solved {
        instance: stored.instance,
        basis: stored.basis,
        rejected: Rejected::default(),
    })
}

/// Writes a problem to the cache (atomically: a temporary file renamed); a cache that
/// cannot be written is skipped.
fn write_cached(file: &Path, solved: &Solved) {
    let stored = Stored {
        instance: solved.instance.clone(),
        basis: solved.basis.clone(),
    };
    let (Some(dir), Ok(bytes)) = (file.parent(), serde_json::to_vec(&stored)) else {
        return;
    };
    let tmp = file.with_extension(format!("tmp{}", std::process::id()));
    if std::fs::create_dir_all(dir).is_ok() && std::fs::write(&tmp, bytes).is_ok() {
        let _ = std::fs::rename(&tmp, file);
    }
}

/// Problems read from a folder of the original's files.
pub struct Folder {
    /// Training problems with their bases, in file order.
    pub train: Vec<Solved>,
    /// Test problems.
    pub test: Vec<Solved>,
}

impl Folder {
    /// Reads `dir` in the paper's layout (`train/` and `test/`, the first 100 test
    /// files) or the package's (one folder, files 000–899 train and 900–999 test).
    pub fn read(dir: &Path, env: Env, d: usize) -> Result<Folder> {
        if dir.join("train").is_dir() {
            let train = read_list(&dir.join("train"), env, d, None)?;
            let test = read_list(&dir.join("test"), env, d, Some(100))?;
            Ok(Folder { train, test })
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
            Ok(Folder { train: all, test })
        }
    }
}

impl Folder {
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
            scene: Scene { objects },
            start,
            goal,
        },
        basis,
        rejected: Rejected::default(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::rand::Rng;

    pub(crate) fn maker(env: Env) -> Maker {
        let source = crate::robot::source::RobotSource::Builtin(env.robot());
        let robot = Arc::new(source.load().unwrap());
        Maker::new(
            env,
            Geometry::Paper,
            robot,
            source.description().unwrap(),
            false,
        )
    }

    #[test]
    fn a_candidate_is_the_first_problem_make_draws() {
        let m = maker(Env::Cage);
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

    #[test]
    fn the_disk_cache_gives_back_what_was_made() {
        let dir = tempfile::tempdir().unwrap();
        let m = maker(Env::Cage);
        let solved = m.make(7).unwrap();
        let file = dir.path().join(m.fingerprint(0)).join("p.json");
        write_cached(&file, &solved);
        let back = read_cached(&file).unwrap();
        assert_eq!(back.instance, solved.instance);
        assert_eq!(back.basis, solved.basis);
        std::fs::write(&file, b"{ not json").unwrap();
        assert!(read_cached(&file).is_none(), "a corrupt file is made again");
        assert_ne!(m.fingerprint(0), m.fingerprint(1));
    }

    /// [`Maker::goal`] without the shortcut: every arm solved in every attempt.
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
        let m = maker(Env::Table);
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
            let m = maker(env);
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
