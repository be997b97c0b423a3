//! Problem instances: generated the way the original made its datasets
//! (`docs/original/sbmp.md` §4.4), one instance per (data seed, split, index) so that any
//! instance can be made on its own, or read from a folder of the original's YAML files
//! (`docs/original/sbmp.md` §5).

use serde::{Deserialize, Serialize};

use crate::env::Layout;

/// A motion-planning problem: a scene, a start and a goal configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    /// Where the objects are.
    pub scene: Layout,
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

/// Candidate problems rejected while making one (`docs/original/sbmp.md` §4.4's rejection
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

mod cache;
mod original;
mod world;

pub use cache::{disk_dir, Cache};
pub use original::{original_problems, OriginalProblems};
pub use world::*;
