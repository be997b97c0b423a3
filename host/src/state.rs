//! The host's state of a run: what a checkpoint restores and the summary reports.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// One evaluation of a generator on the test problems.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Training planner calls done when it was taken.
    pub calls: u64,
    /// Run wall-clock seconds when it was taken.
    pub wall_s: f64,
    /// Mean objective over the test problems (a failed call counts as the domain's
    /// worst objective).
    pub objective: f64,
    /// Mean of each metric over the calls that reported it, plus `failures`.
    pub metrics: BTreeMap<String, f64>,
}

/// The host's side of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HostState {
    /// Training planner calls done.
    pub calls: u64,
    /// Of those, calls whose planner failed.
    pub failed_calls: u64,
    /// Segments (stretches between evaluations) done; seeds the next segment's problem sets.
    pub segment: u64,
    /// Wall-clock seconds spent, over every session of the run.
    pub wall_s: f64,
    /// Every evaluation, in order.
    pub evals: Vec<Evaluation>,
    /// Uniform random parameters on the same test problems.
    pub baseline: Option<Evaluation>,
    /// The domain's default parameters on the same test problems, if it declares them.
    #[serde(default)]
    pub defaults: Option<Evaluation>,
    /// The algorithm's last diagnostics.
    pub diagnostics: Vec<(String, f64)>,
    /// The first [`FAILURES_KEPT`] failed training calls: proposal number and message.
    #[serde(default)]
    pub failures: Vec<(u64, String)>,
}

/// How many failed calls a run keeps the message of.
pub const FAILURES_KEPT: usize = 10;
