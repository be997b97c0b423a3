//! The bounds the host puts on numbers it is given (flags, `config.json`, what planners
//! return), each checked before anything is written, so that an absurd value is a
//! one-line error and never a panic, an allocation the machine cannot make, or a run
//! directory that cannot be resumed.

use std::time::Duration;

use opof_sdk::{DomainInfo, Error, Result};

/// The most planner workers of one host. Each is a thread with its own planner (with
/// `--isolate`, a process), so far more than a machine's cores only costs memory and
/// start-up time; beyond one machine, workers belong on brokered worker processes.
pub const MAX_WORKERS: usize = 1024;

/// The longest duration the host takes (`--minutes`, `--call-timeout`): a year.
pub const MAX_SECONDS: f64 = 365.0 * 24.0 * 3600.0;

/// The most seeds a bench runs per pair: each is a whole training run.
pub const MAX_BENCH_SEEDS: u64 = 100;

/// The largest magnitude of an objective or metric a planner may return; a larger one
/// (or a non-finite one) makes the call fail. Sums and squares of that many values stay
/// finite, so means and spreads over any run are numbers, and every file that holds
/// them is readable.
pub const MAX_OBJECTIVE: f64 = 1e150;

/// `value` seconds of the flag or setting `what`, refused unless positive, finite and
/// at most [`MAX_SECONDS`].
pub fn seconds(what: &str, value: f64) -> Result<Duration> {
    if !(value.is_finite() && value > 0.0) {
        return Err(Error::new(format!(
            "{what} must be a positive number of seconds, got {value}"
        )));
    }
    if value > MAX_SECONDS {
        return Err(Error::new(format!(
            "{what} of {value} s is longer than the limit of a year ({MAX_SECONDS} s)"
        )));
    }
    Ok(Duration::from_secs_f64(value))
}

/// `--workers`, refused unless between 1 and [`MAX_WORKERS`].
pub fn workers(value: usize) -> Result<usize> {
    if !(1..=MAX_WORKERS).contains(&value) {
        return Err(Error::new(format!(
            "--workers must be between 1 and {MAX_WORKERS}, got {value} (to use more, run brokered workers)"
        )));
    }
    Ok(value)
}

/// Why a planner's `value` for `what` (the objective or a metric) cannot be counted, if
/// it cannot.
pub fn unusable_value(what: &str, value: f64) -> Option<String> {
    if !value.is_finite() {
        return Some(format!(
            "the planner returned a non-finite {what} ({value})"
        ));
    }
    if value.abs() > MAX_OBJECTIVE {
        return Some(format!(
            "the planner returned a {what} of {value}, beyond the limit of ±{MAX_OBJECTIVE:e}"
        ));
    }
    None
}

/// Refuses a domain whose declared objective range is not finite or reaches beyond
/// [`MAX_OBJECTIVE`]: its worst objective stands in for every failed call, so it must
/// be a number the host can average.
pub fn check_objective_range(info: &DomainInfo) -> Result<()> {
    let [worst, best] = info.objective_range;
    let usable = |v: f64| v.is_finite() && v.abs() <= MAX_OBJECTIVE;
    if usable(worst) && usable(best) && worst <= best {
        return Ok(());
    }
    Err(Error::new(format!(
        "domain {} declares the objective range [{worst}, {best}], which is not an ordered pair of numbers within ±{MAX_OBJECTIVE:e}: give it settings with a smaller range, or fix the domain",
        info.spec
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_durations_are_refused_in_words() {
        assert_eq!(seconds("--minutes", 90.0).unwrap(), Duration::from_secs(90));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = seconds("--call-timeout", bad).unwrap_err().to_string();
            assert!(e.contains("must be a positive number of seconds"), "{e}");
        }
        let e = seconds("--minutes", 6e19).unwrap_err().to_string();
        assert!(e.contains("longer than the limit of a year"), "{e}");
    }

    #[test]
    fn worker_counts_are_bounded() {
        assert_eq!(workers(2).unwrap(), 2);
        assert!(workers(0).is_err());
        let e = workers(usize::MAX).unwrap_err().to_string();
        assert!(e.contains("between 1 and 1024"), "{e}");
    }

    #[test]
    fn objectives_must_be_finite_and_bounded() {
        assert_eq!(unusable_value("objective", -1e150), None);
        assert!(unusable_value("objective", f64::NEG_INFINITY).is_some());
        let why = unusable_value("metric steps", 1e307).unwrap();
        assert!(why.contains("beyond the limit of ±1e150"), "{why}");
    }
}
