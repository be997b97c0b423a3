//! Our candidate problems and validity check behind a C ABI, so that OMPL's own planners
//! (the `ompl` Python package) can plan them with exactly our collision model and be
//! compared with ours: `scripts/ompl_oracle.py` loads this library with `ctypes`.
//!
//! Built with `cargo build --release -p opof-sbmp-tools --example ompl_oracle` (a `cdylib`,
//! `target/release/examples/libompl_oracle.so`). One problem is current at a time; every
//! function returns a negative value (or 0 for validity) on bad input instead of
//! panicking across the boundary.

use std::{
    ffi::{c_char, CStr},
    panic::{catch_unwind, AssertUnwindSafe},
    sync::{Arc, Mutex},
};

use opof_sbmp::{
    collision::{Checker, Contacts},
    dataset::{original_problems, Basis, Instance, OriginalProblems, World},
    env::{Env, Obstacle},
    planner::{lbkpiece, rrt_connect, Budget, Query, Termination},
    profile::Profile,
    robot::source::RobotSource,
    space::Component,
};
use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

/// The current problem and what checks it.
struct Current {
    world: Arc<World>,
    instance: Instance,
    obstacles: Vec<Obstacle>,
    checker: Checker,
}

static CURRENT: Mutex<Option<Current>> = Mutex::new(None);

/// One world per environment, made on first use (loading the robot and finding its
/// always-colliding self pairs is the same work for every candidate).
static WORLDS: Mutex<Vec<Arc<World>>> = Mutex::new(Vec::new());

/// The world of `env`'s problems with its built-in robot (paper geometry).
fn world(env: Env) -> Option<Arc<World>> {
    let mut worlds = WORLDS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(m) = worlds.iter().find(|m| m.env == env) {
        return Some(m.clone());
    }
    let source = RobotSource::Builtin(env.robot());
    let exact = Contacts::default();
    let m =
        Arc::new(World::from_source(env, Profile::Paper, &source, Basis::Waypoints, exact).ok()?);
    worlds.push(m.clone());
    Some(m)
}

/// Runs `f` on the current problem; `fallback` when there is none or `f` panics.
fn with_current<T>(fallback: T, f: impl FnOnce(&mut Current) -> T) -> T {
    catch_unwind(AssertUnwindSafe(|| {
        let mut guard = CURRENT.lock().unwrap_or_else(|e| e.into_inner());
        guard.as_mut().map(f)
    }))
    .ok()
    .flatten()
    .unwrap_or(fallback)
}

/// Makes a problem made for a `dim`-joint robot current and writes its start and goal:
/// 1; 0 when there was none to make; −1 when making it failed or panicked.
///
/// # Safety
/// `start` and `goal` point to `dim` writable doubles each; a made problem's
/// configurations have `dim` values.
unsafe fn make_current(
    made: std::thread::Result<Option<Option<Current>>>,
    start: *mut f64,
    goal: *mut f64,
    dim: usize,
) -> i32 {
    let Ok(Some(made)) = made else {
        return -1;
    };
    let Some(current) = made else {
        return 0;
    };
    // SAFETY: the caller passes `dim` writable doubles at each, and `dim` is the robot's
    // joint count, the length of both configurations.
    unsafe {
        std::ptr::copy_nonoverlapping(current.instance.start.as_ptr(), start, dim);
        std::ptr::copy_nonoverlapping(current.instance.goal.as_ptr(), goal, dim);
    }
    *CURRENT.lock().unwrap_or_else(|e| e.into_inner()) = Some(current);
    1
}

/// Draws the candidate problem of `seed` in environment `env` (`Cage`, `Bookshelf` or
/// `Table`, paper geometry, built-in robot), as the generator draws it before LBKPIECE1
/// decides whether to accept it, and makes it current. `skip` names scene objects left
/// out of the collision check (a comma-separated list, e.g. `bars_left,bars_right`; may
/// be null). Writes the start and goal (`dim` values each) and returns 1, or 0 when the
/// seed's scene has no valid start or goal, or −1 on bad input (unknown environment,
/// `dim` not the robot's joint count).
///
/// # Safety
/// `env` and `skip` are null or NUL-terminated strings; `start` and `goal` point to
/// `dim` writable doubles each.
#[no_mangle]
pub unsafe extern "C" fn oracle_candidate(
    env: *const c_char,
    seed: u64,
    skip: *const c_char,
    start: *mut f64,
    goal: *mut f64,
    dim: usize,
) -> i32 {
    let text = |p: *const c_char| -> String {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the caller passes a NUL-terminated string.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let (env, skip) = (text(env), text(skip));
    let made = catch_unwind(|| -> Option<Option<Current>> {
        let env = Env::parse(&env).ok()?;
        let world = world(env)?;
        if world.space.dim() != dim {
            return None;
        }
        let Some(instance) = world.candidate(seed).ok()? else {
            return Some(None);
        };
        let skipped: Vec<&str> = skip.split(',').map(str::trim).collect();
        let mut obstacles = env.obstacles(&instance.scene, Profile::Paper).ok()?;
        obstacles.retain(|o| !skipped.contains(&o.object));
        let checker = Checker::new(world.shapes.clone(), &obstacles, 0.0);
        Some(Some(Current {
            world,
            instance,
            obstacles,
            checker,
        }))
    });
    // SAFETY: passed on from the caller.
    unsafe { make_current(made, start, goal, dim) }
}

/// The original package's problems of one environment, read once, with the world of
/// its own robot (the package's URDF and SRDF, meshes as convex hulls).
struct Original {
    dir: String,
    world: Arc<World>,
    problems: Vec<Instance>,
}

static ORIGINALS: Mutex<Vec<Arc<Original>>> = Mutex::new(Vec::new());

/// `env`'s problems in the unpacked original package at `dir` (train then test), its
/// shapes colliding as `contacts` says.
fn original(env: Env, dir: &str, contacts: Contacts) -> Option<Arc<Original>> {
    let mut originals = ORIGINALS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(o) = originals
        .iter()
        .find(|o| o.world.env == env && o.dir == dir && o.world.shapes.contacts() == contacts)
    {
        return Some(o.clone());
    }
    let root = std::path::Path::new(dir);
    let source = RobotSource::original(env.robot(), root);
    let world = Arc::new(
        World::from_source(env, Profile::Package, &source, Basis::Waypoints, contacts).ok()?,
    );
    let d = world.robot().dof();
    let problems = OriginalProblems::read(&original_problems(root, env), env, d)
        .ok()?
        .into_all()
        .into_iter()
        .map(|s| s.instance)
        .collect();
    let o = Arc::new(Original {
        dir: dir.to_owned(),
        world,
        problems,
    });
    originals.push(o.clone());
    Some(o)
}

/// Makes problem `index` (train files first, then test) of environment `env` in the
/// unpacked original package at `dir` current (`plugins/sbmp/scripts/fetch-original.sh`),
/// checked with the package's own robot, its meshes as convex hulls, and the package's
/// geometry, states closer than `margin` metres to a collision counting as invalid
/// (0: touching only), and shapes colliding as PyBullet reported contacts when `bullet`
/// is 1 (`Contacts::Bullet`), when they overlap when 0. Writes its start and goal
/// (`dim` values each) and returns 1, or 0 past the last problem, or −1 on bad input
/// (unknown environment, unreadable folder, `dim` not the robot's joint count).
///
/// # Safety
/// `env` and `dir` are NUL-terminated strings; `start` and `goal` point to `dim`
/// writable doubles each.
#[no_mangle]
pub unsafe extern "C" fn oracle_original(
    env: *const c_char,
    dir: *const c_char,
    index: usize,
    margin: f64,
    bullet: i32,
    start: *mut f64,
    goal: *mut f64,
    dim: usize,
) -> i32 {
    if env.is_null() || dir.is_null() {
        return -1;
    }
    // SAFETY: the caller passes NUL-terminated strings.
    let (env, dir) = unsafe {
        (
            CStr::from_ptr(env).to_string_lossy().into_owned(),
            CStr::from_ptr(dir).to_string_lossy().into_owned(),
        )
    };
    let made = catch_unwind(|| -> Option<Option<Current>> {
        let env = Env::parse(&env).ok()?;
        let contacts = if bullet == 1 {
            Contacts::Bullet
        } else {
            Contacts::Exact { allowance: 0.0 }
        };
        let original = original(env, &dir, contacts)?;
        if original.world.space.dim() != dim {
            return None;
        }
        let Some(instance) = original.problems.get(index).cloned() else {
            return Some(None);
        };
        let obstacles = env.obstacles(&instance.scene, Profile::Package).ok()?;
        let checker = Checker::new(original.world.shapes.clone(), &obstacles, margin);
        Some(Some(Current {
            world: original.world.clone(),
            instance,
            obstacles,
            checker,
        }))
    });
    // SAFETY: passed on from the caller.
    unsafe { make_current(made, start, goal, dim) }
}

/// The current problem's configuration space, one component per joint: an SO(2) angle
/// (`lo` and `hi` NaN) or a bounded interval [`lo`, `hi`] (a prismatic joint). Returns
/// 1, or −1 with no current problem or a wrong `dim`.
///
/// # Safety
/// `lo` and `hi` point to `dim` writable doubles each.
#[no_mangle]
pub unsafe extern "C" fn oracle_space(lo: *mut f64, hi: *mut f64, dim: usize) -> i32 {
    let bounds = with_current(None, |c| {
        let components = c.world.space.components();
        (components.len() == dim).then(|| {
            components
                .iter()
                .map(|component| match *component {
                    Component::So2 => (f64::NAN, f64::NAN),
                    Component::Interval { lo, hi } => (lo, hi),
                })
                .collect::<Vec<_>>()
        })
    });
    let Some(bounds) = bounds else {
        return -1;
    };
    for (k, (l, h)) in bounds.into_iter().enumerate() {
        // SAFETY: the caller passes `dim` writable doubles at each; `k < dim`.
        unsafe {
            *lo.add(k) = l;
            *hi.add(k) = h;
        }
    }
    1
}

/// Our validity check of configuration `q` (`dim` values) in the current problem:
/// 1 valid, 0 invalid (also with no current problem or a wrong `dim`).
///
/// # Safety
/// `q` points to `dim` readable doubles.
#[no_mangle]
pub unsafe extern "C" fn oracle_valid(q: *const f64, dim: usize) -> i32 {
    // SAFETY: the caller passes `dim` readable doubles.
    let q = unsafe { std::slice::from_raw_parts(q, dim) };
    with_current(0, |c| {
        (q.len() == c.world.space.dim() && c.checker.valid(q)) as i32
    })
}

/// Validity checks made on the current problem so far (−1 with none).
#[no_mangle]
pub extern "C" fn oracle_checks() -> i64 {
    with_current(-1, |c| c.checker.checks() as i64)
}

/// Plans the current problem with our planner (`0` RRTConnect, `1` LBKPIECE1) at its
/// default settings (OMPL's range; LBKPIECE1's fractions 0.9 and 0.5, projected on the
/// first two joints; RRTConnect sampling uniformly) within `iterations`, randomness from
/// `seed`: the iterations used when solved, −1 when not, −2 on bad input.
#[no_mangle]
pub extern "C" fn oracle_plan(planner: u32, iterations: u64, seed: u64) -> i64 {
    with_current(-2, |c| {
        let mut checker = Checker::new(c.world.shapes.clone(), &c.obstacles, 0.0);
        let space = &c.world.space;
        let mut query = Query {
            space,
            checker: &mut checker,
            start: c.instance.start.clone(),
            goal: c.instance.goal.clone(),
        };
        let mut stop = Termination::new(Budget::Iterations(iterations));
        let mut rng = SmallRng::seed_from_u64(seed);
        let solution = match planner {
            0 => rrt_connect::solve(&mut query, 0.0, &mut stop, &mut rng, |s, r, out| {
                s.sample_uniform(r, out)
            }),
            1 => {
                let settings = lbkpiece::Settings::defaults(space.dim());
                lbkpiece::solve(&mut query, &settings, &mut stop, &mut rng)
            }
            _ => return -2,
        };
        if solution.success {
            solution.iterations as i64
        } else {
            -1
        }
    })
}

/// Writes the current problem's scene as JSON (object name → pose) into `out` (at most
/// `len` bytes, not NUL-terminated) and returns its full length, or −1 with none.
///
/// # Safety
/// `out` points to `len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn oracle_scene(out: *mut u8, len: usize) -> i64 {
    let json = with_current(None, |c| serde_json::to_vec(&c.instance.scene).ok());
    let Some(json) = json else {
        return -1;
    };
    // SAFETY: the caller passes `len` writable bytes; at most that many are written.
    unsafe { std::ptr::copy_nonoverlapping(json.as_ptr(), out, json.len().min(len)) };
    json.len() as i64
}
