//! Where a pool's planners come from when they are not the domain's own in-process
//! planners: worker processes of this host (`--isolate`) or workers reached through a
//! broker (`--broker`).

use opof_sdk::{Error, Planner, Result};

/// A maker of planners that stand in for the domain's own.
pub trait PlannerSource: Send + Sync {
    /// A new planner.
    fn planner(&self) -> Result<Box<dyn Planner>>;

    /// An error that ends the run rather than one call (the broker gone for longer
    /// than its timeout). The engine asks after every call; planners of a source that
    /// has failed return at once with this error.
    fn fatal(&self) -> Option<Error> {
        None
    }
}
