//! The run engine: planner workers, the learner loop, evaluation and probing. It knows
//! the SDK traits only, never a domain's or an algorithm's types.

mod batches;
pub mod cpu;
mod evaluate;
mod pool;
mod probe;
mod source;
mod time_limit;
mod train;

pub use evaluate::{checked_generate, Evaluator, DYNAMIC_TEST_PROBLEMS};
pub use pool::Pool;
pub use probe::{probe, ProbeReport};
pub use source::PlannerSource;
pub use time_limit::TimeLimit;
pub use train::{Engine, RunSink, TrainSettings, DIAGNOSTICS_PER_SECOND};

use opof_sdk::{Outcome, Result};

use crate::limits;

/// A planner's result as recorded: a failure, or an objective that is not finite or
/// beyond [`crate::limits::MAX_OBJECTIVE`], becomes the error message of a failed call;
/// a metric of that kind is left out of the call's metrics.
pub fn checked(outcome: Result<Outcome>) -> std::result::Result<Outcome, String> {
    let mut outcome = outcome.map_err(|e| e.to_string())?;
    if let Some(why) = limits::unusable_value("objective", outcome.objective) {
        return Err(why);
    }
    outcome
        .metrics
        .retain(|(name, value)| limits::unusable_value(name, *value).is_none());
    Ok(outcome)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unusable_objectives_fail_the_call_and_unusable_metrics_are_left_out() {
        let mut outcome = Outcome::new(-0.5);
        outcome.metrics = vec![
            ("steps".into(), 3.0),
            ("error".into(), f64::INFINITY),
            ("huge".into(), -1e300),
        ];
        let kept = checked(Ok(outcome)).unwrap();
        assert_eq!(kept.metrics, vec![("steps".to_string(), 3.0)]);
        let why = checked(Ok(Outcome::new(-1e307))).unwrap_err();
        assert!(why.contains("beyond the limit"), "{why}");
        let why = checked(Ok(Outcome::new(f64::NAN))).unwrap_err();
        assert!(why.contains("non-finite objective"), "{why}");
    }
}
