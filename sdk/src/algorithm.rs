//! The trait an optimizer implements: ask ([`Algorithm::propose`]) and tell
//! ([`Algorithm::observe`]).

use crate::{AlgorithmInfo, Args, DomainInfo, Parameters, Problem, Record, Result, Signature};

/// Named numbers an algorithm reports after learning (losses, temperatures...).
pub type Diagnostics = Vec<(String, f64)>;

/// An ask/tell optimizer of planner parameters. It never runs a planner itself: the
/// host asks it for parameters, runs the planners and tells it the results.
pub trait Algorithm: Send {
    /// What the algorithm is.
    fn info(&self) -> AlgorithmInfo;

    /// Parameters for training calls on `problems`, one per problem, or for a prefix
    /// of them when the algorithm cannot propose more before it sees results (an
    /// evolution strategy at the end of a generation): the other problems' workers
    /// wait for the next [`observe`](Self::observe) and ask again. Returning none while
    /// no call is in flight is an error, since nothing would ever come. Proposals are
    /// numbered in the order they are returned, over the whole run; every [`Record`]
    /// carries the number of the proposal it used.
    fn propose(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>>;

    /// For algorithms that compare candidates on the same problems (common random
    /// numbers): parameters for up to `count` calls, each with the index, below
    /// `available`, of the problem of the domain's fixed training list
    /// ([`crate::ProblemSet::get`]) it must be planned on. The host calls it instead of
    /// [`propose`](Self::propose) when the training set is such a list; the same
    /// prefix-and-wait rule applies. `Ok(None)`, the default, declines: the host then
    /// uses `propose` for the rest of the run.
    fn propose_indexed(
        &mut self,
        count: usize,
        available: usize,
    ) -> Result<Option<Vec<(usize, Parameters)>>> {
        let _ = (count, available);
        Ok(None)
    }

    /// Learns from finished calls (in any order, failed calls included) and returns
    /// diagnostics.
    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics>;

    /// The trained generator: parameters for each problem, for evaluation and
    /// deployment. `seed` seeds any sampling, so an evaluation can be repeated.
    fn generate(&self, problems: &[Problem], seed: u64) -> Result<Vec<Parameters>>;

    /// The complete state, such that [`load`](Self::load) on a freshly created
    /// instance continues exactly where this one is.
    fn save(&self) -> Result<Vec<u8>>;

    /// Restores a state written by [`save`](Self::save).
    fn load(&mut self, state: &[u8]) -> Result<()>;

    /// Uses a moment in which the host has nothing to hand the algorithm: calls are
    /// planning and no result or ask is waiting. An algorithm that can learn more from
    /// what it already has (a further training step on its data) does one short piece
    /// of that work, a few milliseconds at most since results wait for it, and returns
    /// `true`; the host then calls it again until something arrives. `false`, the
    /// default, lets the host sleep until the next message, and it asks again only
    /// after the next result. What the work achieves depends on the planners' timing,
    /// so an algorithm that uses it bounds it (GC's `max_updates`) where a run must be
    /// repeatable.
    fn idle(&mut self) -> Result<bool> {
        Ok(false)
    }
}

/// An algorithm type that can be created from a spec string: what
/// [`crate::export_plugin!`] exports.
pub trait AlgorithmFactory: Algorithm + Sized + 'static {
    /// The name and parameters, with their defaults (`random[batch=50, ...]`).
    fn signature() -> Signature;

    /// Creates the algorithm for `domain` from arguments bound to
    /// [`signature`](Self::signature), seeded by `seed`.
    fn create(args: &Args, domain: &DomainInfo, seed: u64) -> Result<Self>;

    /// The spec used when a user names only the library; the bare name by default.
    fn default_spec() -> String {
        Self::signature().name
    }
}
