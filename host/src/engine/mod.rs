//! The run engine: planner workers, the learner loop, evaluation and probing. It knows
//! the SDK traits only, never a domain's or an algorithm's types.

mod evaluate;
mod pool;
mod probe;
mod train;

pub use evaluate::{Evaluator, DYNAMIC_TEST_PROBLEMS};
pub use pool::Pool;
pub use probe::{probe, ProbeReport};
pub use train::{Engine, RunSink, TrainSettings, DIAGNOSTICS_PER_SECOND};

use opof_sdk::{Outcome, Result};

/// A planner's result as recorded: a failure, or a non-finite objective, becomes the
/// error message of a failed call.
pub fn checked(outcome: Result<Outcome>) -> std::result::Result<Outcome, String> {
    match outcome {
        Ok(o) if o.objective.is_finite() => Ok(o),
        Ok(o) => Err(format!(
            "the planner returned a non-finite objective ({})",
            o.objective
        )),
        Err(e) => Err(e.to_string()),
    }
}
