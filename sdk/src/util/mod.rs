//! Helpers that plugins share, apart from the contract: a fixed problem list dealt in
//! a seeded order ([`ProblemList`]), candidates' batches of calls for unconditional
//! optimizers ([`Trials`]), derived seeds ([`seed`]), versioned algorithm states
//! ([`saved`]), planner processes that end with their parent ([`child`], which the
//! host uses too) and a batch's results checked against its calls ([`one_per_call`]).
//! A plugin may use them or not.

pub mod child;
mod problem_list;
pub mod saved;
pub mod seed;
pub mod trials;

pub use problem_list::ProblemList;
pub use trials::{Scored, Trials};

/// `results` of a batch of `calls` planner calls when there is one per call; otherwise
/// every call fails, saying that `answerer` answered with another number of results.
pub fn one_per_call<T>(
    results: Vec<crate::Result<T>>,
    calls: usize,
    answerer: &str,
) -> Vec<crate::Result<T>> {
    if results.len() == calls {
        return results;
    }
    let why = crate::Error::new(format!(
        "{answerer} answered {calls} calls with {} results",
        results.len()
    ));
    (0..calls).map(|_| Err(why.clone())).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_batch_answered_with_another_number_of_results_fails_every_call() {
        let kept = super::one_per_call(vec![Ok(1), Ok(2)], 2, "the planner");
        assert_eq!(kept, vec![Ok(1), Ok(2)]);
        let failed = super::one_per_call(vec![Ok(1)], 3, "the planner");
        assert_eq!(failed.len(), 3);
        for f in failed {
            let why = f.unwrap_err().to_string();
            assert_eq!(why, "the planner answered 3 calls with 1 results");
        }
    }
}
