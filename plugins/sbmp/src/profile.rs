//! The two releases of the original the domain can follow (`docs/original/sbmp.md` §1),
//! their budgets, and the paper's figures for the release it measured them with.

use opof_sdk::Reference;
use serde::{Deserialize, Serialize};

use crate::env::Env;

/// Which planner the parameters drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlannerKind {
    /// RRTConnect with the experience sampler.
    RrtConnect,
    /// LBKPIECE1 with a learned projection.
    Lbkpiece1,
}

/// Which release of the original the domain follows (`docs/original/sbmp.md` §1): its
/// parameters and budgets, and its geometry (only Bookshelf's differs: v0.3.0 lowers
/// the shelves by 0.175 m from the paper's z 0.70 / 1.00 / 1.30 / 1.60).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Profile {
    /// v0.2.0: the paper's. RRTConnect learns its range too; time budgets.
    Paper,
    /// v0.3.0: RRTConnect's range fixed per robot; iteration budgets.
    Package,
}

/// The time budget of an environment in the paper profile.
pub fn seconds(env: Env) -> f64 {
    match env {
        Env::Cage => 1.0,
        Env::Bookshelf => 2.0,
        Env::Table => 3.0,
    }
}

/// The iteration budget of the package profile.
pub fn iterations(env: Env, planner: PlannerKind) -> u64 {
    let base = match env {
        Env::Cage => 1000,
        Env::Bookshelf => 3000,
        Env::Table => 5000,
    };
    match planner {
        PlannerKind::RrtConnect => base,
        PlannerKind::Lbkpiece1 => 2 * base,
    }
}

/// The OPOF paper's Table 2 for the paper profile under its time budgets
/// (`docs/original/sbmp.md` §11): (env, planner, GC objective, GC hours, SMAC objective,
/// SMAC hours), 100K calls on 16 workers.
const PAPER_TABLE: [(Env, PlannerKind, f64, f64, f64, f64); 6] = [
    (Env::Cage, PlannerKind::RrtConnect, -0.473, 1.1, -0.604, 3.0),
    (Env::Cage, PlannerKind::Lbkpiece1, -0.695, 1.5, -0.619, 2.3),
    (
        Env::Bookshelf,
        PlannerKind::RrtConnect,
        -1.21,
        2.4,
        -1.31,
        4.9,
    ),
    (
        Env::Bookshelf,
        PlannerKind::Lbkpiece1,
        -1.09,
        2.2,
        -1.04,
        3.6,
    ),
    (Env::Table, PlannerKind::RrtConnect, -1.24, 2.7, -2.05, 6.4),
    (Env::Table, PlannerKind::Lbkpiece1, -2.88, 6.1, -2.92, 8.1),
];

/// The package profile's fixed RRTConnect range (0 means OMPL's automatic range).
pub fn package_range(env: Env) -> f64 {
    match env {
        Env::Cage => 0.0,
        Env::Bookshelf => 0.7611,
        Env::Table => 0.5,
    }
}

/// The paper's GC and SMAC figures of `env` with `planner`.
pub fn paper_references(env: Env, planner: PlannerKind) -> Vec<Reference> {
    PAPER_TABLE
        .iter()
        .filter(|row| row.0 == env && row.1 == planner)
        .flat_map(|&(_, _, gc, gc_hours, smac, smac_hours)| {
            [("gc", gc, gc_hours), ("smac", smac, smac_hours)]
        })
        .map(|(algorithm, objective, hours)| Reference {
            source: "OPOF paper, Table 2".into(),
            algorithm: algorithm.into(),
            objective,
            calls: 100_000,
            workers: 16,
            hours: Some(hours),
        })
        .collect()
}
