//! Calls the host holds at once (a probe's, an evaluation's), planned in the batches a
//! planner takes ([`Planner::batch_size`]).

use opof_sdk::{util::one_per_call, Outcome, Parameters, Planner, PlannerCall, Problem};

use super::checked;

/// Plans the calls `call(i)` for every `i` of `range` on `planner`, in batches of at
/// most its [`Planner::batch_size`], and hands each result, [`checked`], to `each` in
/// the order of `range`. A planner that takes one call at a time is given references,
/// never copies.
pub fn plan_each<'a>(
    planner: &mut dyn Planner,
    range: std::ops::Range<usize>,
    call: impl Fn(usize) -> (&'a Problem, &'a Parameters, u64),
    mut each: impl FnMut(Result<Outcome, String>),
) {
    let batch = planner.batch_size().max(1);
    if batch == 1 {
        for i in range {
            let (problem, parameters, seed) = call(i);
            each(checked(planner.plan(problem, parameters, seed)));
        }
        return;
    }
    let indices: Vec<usize> = range.collect();
    for chunk in indices.chunks(batch) {
        let calls: Vec<PlannerCall> = (chunk.iter())
            .map(|&i| {
                let (problem, parameters, seed) = call(i);
                PlannerCall {
                    problem: problem.clone(),
                    parameters: parameters.clone(),
                    seed,
                }
            })
            .collect();
        let planned = one_per_call(planner.plan_batch(&calls), calls.len(), "the planner");
        planned.into_iter().map(checked).for_each(&mut each);
    }
}

/// [`plan_each`]'s results, collected in order.
pub fn plan_all<'a>(
    planner: &mut dyn Planner,
    range: std::ops::Range<usize>,
    call: impl Fn(usize) -> (&'a Problem, &'a Parameters, u64),
) -> Vec<Result<Outcome, String>> {
    let mut results = Vec::with_capacity(range.len());
    plan_each(planner, range, call, |r| results.push(r));
    results
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::Result;

    /// Objectives that say how the planner was called: 1 for a call on its own, the
    /// batch's length for a call of a batch; one call in `fail_every` fails.
    struct Counting {
        batch: usize,
        batches: Vec<usize>,
        fail_every: u64,
    }

    impl Planner for Counting {
        fn plan(&mut self, _: &Problem, _: &Parameters, seed: u64) -> Result<Outcome> {
            match seed % self.fail_every {
                0 => Err(opof_sdk::Error::new("no")),
                _ => Ok(Outcome::new(1.0)),
            }
        }

        fn batch_size(&self) -> usize {
            self.batch
        }

        fn plan_batch(&mut self, calls: &[PlannerCall]) -> Vec<Result<Outcome>> {
            self.batches.push(calls.len());
            let n = calls.len() as f64;
            (calls.iter())
                .map(|c| match c.seed % self.fail_every {
                    0 => Err(opof_sdk::Error::new("no")),
                    _ => Ok(Outcome::new(n)),
                })
                .collect()
        }
    }

    fn run(batch: usize) -> (Vec<Result<Outcome, String>>, Vec<usize>) {
        let problem = Problem {
            id: 0,
            features: vec![],
            payload: vec![],
        };
        let parameters = Parameters(vec![]);
        let mut planner = Counting {
            batch,
            batches: vec![],
            fail_every: 7,
        };
        let results = plan_all(&mut planner, 3..73, |i| (&problem, &parameters, i as u64));
        (results, planner.batches)
    }

    #[test]
    fn calls_go_in_batches_of_the_planners_size_with_one_result_each() {
        let (results, batches) = run(32);
        assert_eq!(batches, vec![32, 32, 6]);
        assert_eq!(results.len(), 70);
        for (k, result) in results.iter().enumerate() {
            let seed = 3 + k as u64;
            match seed % 7 {
                0 => assert_eq!(result.as_ref().unwrap_err(), "no"),
                _ => assert!(result.as_ref().unwrap().objective >= 6.0),
            }
        }
    }

    #[test]
    fn a_planner_of_single_calls_is_called_one_by_one() {
        let (results, batches) = run(1);
        assert!(batches.is_empty());
        assert_eq!(results.len(), 70);
        let failed = results.iter().filter(|r| r.is_err()).count();
        assert_eq!(failed, 10);
        assert!(results.iter().flatten().all(|o| o.objective == 1.0));
    }
}
