//! Where a pool's planners come from when they are not the domain's own in-process
//! planners as they are: worker processes of this host (`--isolate`), workers reached
//! through a broker (`--broker`), or the domain's own with a time limit on each call.

use opof_sdk::{Domain, Error, Planner, Result};

/// A maker of planners that stand in for the domain's own.
pub trait PlannerSource: Send + Sync {
    /// A new planner; `domain` is the run's, for a source that wraps its planners.
    fn planner(&self, domain: &dyn Domain) -> Result<Box<dyn Planner>>;

    /// An error that ends the run rather than one call (the broker gone for longer
    /// than its timeout). The engine asks after every call; planners of a source that
    /// has failed return at once with this error.
    fn fatal(&self) -> Option<Error> {
        None
    }

    /// Told `true` when the engine's workers wait on the calls in flight alone (the
    /// end of a training segment or of an evaluation, or a learner that waits for
    /// results before it proposes again), where one slow call holds every worker, and
    /// `false` when they work again: a source may then run a call that waits far
    /// longer than calls take a second time elsewhere.
    fn draining(&self, _draining: bool) {}
}
