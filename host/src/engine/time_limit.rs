//! `--call-timeout` without `--isolate`: the domain's own planners, each call given the
//! limit, for planners that keep a time limit themselves ([`Planner::keeps_time_limits`],
//! as a Python domain's planner processes do).

use std::time::Duration;

use opof_sdk::{bail, Domain, Outcome, Parameters, Planner, Problem, Result};

use super::PlannerSource;

/// The domain's planners, each call limited to `limit`.
pub struct TimeLimit {
    limit: Duration,
    spec: String,
}

impl TimeLimit {
    /// Planners of the domain `spec` whose calls may take `limit` at most.
    pub fn new(limit: Duration, spec: &str) -> TimeLimit {
        TimeLimit {
            limit,
            spec: spec.to_string(),
        }
    }
}

impl PlannerSource for TimeLimit {
    fn planner(&self, domain: &dyn Domain) -> Result<Box<dyn Planner>> {
        let planner = domain.planner()?;
        if !planner.keeps_time_limits() {
            bail!(
                "--call-timeout needs --isolate or --broker for {}: its planners run in the host's threads, where a call cannot be stopped",
                self.spec
            );
        }
        Ok(Box::new(Limited {
            planner,
            limit: self.limit,
        }))
    }
}

/// A planner whose every call is given the limit.
struct Limited {
    planner: Box<dyn Planner>,
    limit: Duration,
}

impl Planner for Limited {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        self.planner
            .plan_within(problem, parameters, seed, self.limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::{testing::toy_domain, DomainInfo, ParameterSpace, ProblemSet, Split};

    /// A domain whose planner keeps time limits or not, and says which limit it got.
    struct Timed(bool);

    struct Answer(bool);

    impl Planner for Answer {
        fn plan(&mut self, _: &Problem, _: &Parameters, _: u64) -> Result<Outcome> {
            Ok(Outcome::new(-1.0))
        }

        fn keeps_time_limits(&self) -> bool {
            self.0
        }

        fn plan_within(
            &mut self,
            _: &Problem,
            _: &Parameters,
            _: u64,
            limit: Duration,
        ) -> Result<Outcome> {
            Ok(Outcome::new(limit.as_secs_f64()))
        }
    }

    impl Domain for Timed {
        fn info(&self) -> DomainInfo {
            toy_domain(vec![ParameterSpace::Interval { count: 1 }], [-1.0, 10.0])
        }

        fn problem_set(&self, _: Split, _: u64) -> Result<Box<dyn ProblemSet>> {
            bail!("no problems")
        }

        fn planner(&self) -> Result<Box<dyn Planner>> {
            Ok(Box::new(Answer(self.0)))
        }
    }

    #[test]
    fn every_call_gets_the_limit_and_a_planner_that_cannot_keep_it_is_refused() {
        let source = TimeLimit::new(Duration::from_millis(2500), "Toy");
        let problem = Problem {
            id: 0,
            features: vec![],
            payload: vec![],
        };
        let outcome = (source.planner(&Timed(true)).unwrap())
            .plan(&problem, &Parameters(vec![]), 0)
            .unwrap();
        assert_eq!(outcome.objective, 2.5);
        let err = source.planner(&Timed(false)).err().expect("refused");
        assert_eq!(
            err.to_string(),
            "--call-timeout needs --isolate or --broker for Toy: its planners run in the host's threads, where a call cannot be stopped"
        );
    }
}
