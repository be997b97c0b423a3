//! Evaluation: a generator, uniform random parameters or the domain's default parameters,
//! on the fixed test problems.

use std::collections::BTreeMap;

use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    util::seed,
    Algorithm, Domain, DomainInfo, Error, Generator, Outcome, Parameters, PlannerCall, Planners,
    Problem, Result, Split,
};

use super::{batches::plan_all, Pool};
use std::sync::Arc;

use super::PlannerSource;
use crate::run::state::Evaluation;

/// Problems evaluated when the domain's test set is not a finite list.
pub const DYNAMIC_TEST_PROBLEMS: usize = 100;

/// The test problems and a pool of evaluation planners, separate from training's.
pub struct Evaluator {
    info: DomainInfo,
    problems: Vec<Problem>,
    pool: Pool,
}

impl Evaluator {
    /// Draws the domain's whole `test` split (or [`DYNAMIC_TEST_PROBLEMS`] of it)
    /// and starts `workers` evaluation planners.
    pub fn new(
        domain: &dyn Domain,
        workers: usize,
        source: Option<Arc<dyn PlannerSource>>,
    ) -> Result<Self> {
        let mut set = domain.problem_set(Split::Test, 0)?;
        let n = set.len().unwrap_or(DYNAMIC_TEST_PROBLEMS);
        if n == 0 {
            return Err(Error::new(
                "the domain's test split is empty: evaluation needs at least one problem",
            ));
        }
        let problems = (0..n).map(|_| set.next(None)).collect::<Result<_>>()?;
        Ok(Evaluator {
            info: domain.info(),
            problems,
            pool: Pool::new(domain, workers, "eval", source)?,
        })
    }

    /// The test problems.
    pub fn problems(&self) -> &[Problem] {
        &self.problems
    }

    /// Evaluates `algorithm`'s generator, with its sampling seeded by `seed`: through
    /// the domain's own evaluation if it has one, else one planner call per test problem.
    pub fn generator(
        &mut self,
        domain: &dyn Domain,
        algorithm: &dyn Algorithm,
        seed: u64,
    ) -> Result<Evaluation> {
        let info = self.info.clone();
        let mut generator = AlgorithmGenerator {
            algorithm,
            info: &info,
            seed,
            calls: 0,
        };
        if let Some(own) = self.own(domain, &mut generator, seed)? {
            return Ok(own);
        }
        let params = checked_generate(algorithm, &self.info, &self.problems, seed)?;
        self.run(&params, seed)
    }

    /// Evaluates uniform random parameters, one draw per problem (or per call of the
    /// domain's own evaluation).
    pub fn baseline(&mut self, domain: &dyn Domain, seed: u64) -> Result<Evaluation> {
        let spaces = self.info.parameters.clone();
        let mut uniform = UniformGenerator {
            spaces: &spaces,
            rng: SmallRng::seed_from_u64(seed::derive(seed, "baseline/own", 0)),
        };
        if let Some(own) = self.own(domain, &mut uniform, seed)? {
            return Ok(own);
        }
        let params: Vec<Parameters> = (0..self.problems.len() as u64)
            .map(|i| {
                let mut rng = SmallRng::seed_from_u64(seed::derive(seed, "baseline", i));
                Parameters::sample(&self.info.parameters, &mut rng)
            })
            .collect();
        self.run(&params, seed)
    }

    /// Evaluates the domain's default parameters ([`DomainInfo::defaults`]), the same
    /// on every test problem; `None` if the domain declares none.
    pub fn defaults(&mut self, domain: &dyn Domain, seed: u64) -> Result<Option<Evaluation>> {
        let Some(defaults) = self.info.checked_defaults()?.cloned() else {
            return Ok(None);
        };
        let mut fixed = FixedGenerator(&defaults);
        if let Some(own) = self.own(domain, &mut fixed, seed)? {
            return Ok(Some(own));
        }
        let params = vec![defaults; self.problems.len()];
        self.run(&params, seed).map(Some)
    }

    /// The domain's own evaluation of `generator`, if it has one, its planner calls
    /// made on this evaluator's pool.
    fn own(
        &mut self,
        domain: &dyn Domain,
        generator: &mut dyn Generator,
        seed: u64,
    ) -> Result<Option<Evaluation>> {
        let mut planners = PoolPlanners(&mut self.pool);
        let evaluated = domain
            .evaluate(generator, &mut planners, seed)
            .map_err(|e| e.context(format!("domain {} failed to evaluate", self.info.spec)))?;
        if let Some(e) = self.pool.fatal() {
            return Err(e);
        }
        Ok(evaluated.map(|e| Evaluation {
            calls: 0,
            wall_s: 0.0,
            objective: e.objective,
            metrics: e.metrics.into_iter().collect(),
        }))
    }

    fn run(&mut self, params: &[Parameters], seed: u64) -> Result<Evaluation> {
        let problems = &self.problems;
        let outcomes: Vec<std::result::Result<Outcome, String>> = self
            .pool
            .split(problems.len(), |_, planner, range| {
                plan_all(planner, range, |i| {
                    let call_seed = seed::derive(seed, "eval/call", i as u64);
                    (&problems[i], &params[i], call_seed)
                })
            })
            .into_iter()
            .flatten()
            .collect();
        if let Some(e) = self.pool.fatal() {
            return Err(e);
        }
        Ok(summarize(&outcomes, self.info.objective_range[0]))
    }
}

/// `algorithm.generate` with its answer checked: one parameter set per problem, each
/// fitting the space.
pub fn checked_generate(
    algorithm: &dyn Algorithm,
    info: &DomainInfo,
    problems: &[Problem],
    seed: u64,
) -> Result<Vec<Parameters>> {
    let params = algorithm.generate(problems, seed)?;
    let name = algorithm.info().spec;
    if params.len() != problems.len() {
        return Err(Error::new(format!(
            "algorithm {name} generated {} parameter sets for {} problems: fix the algorithm",
            params.len(),
            problems.len()
        )));
    }
    for p in &params {
        p.validate(&info.parameters).map_err(|e| {
            Error::new(format!(
                "algorithm {name} generated parameters that do not fit {}: {e}: fix the algorithm",
                info.spec
            ))
        })?;
    }
    Ok(params)
}

/// An algorithm's generator as a domain's own evaluation calls it: each call seeded
/// afresh from the evaluation's seed.
struct AlgorithmGenerator<'a> {
    algorithm: &'a dyn Algorithm,
    info: &'a DomainInfo,
    seed: u64,
    calls: u64,
}

impl Generator for AlgorithmGenerator<'_> {
    fn generate(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        let seed = seed::derive(self.seed, "eval/generate", self.calls);
        self.calls += 1;
        checked_generate(self.algorithm, self.info, problems, seed)
    }
}

/// An evaluator's pool, lent to a domain's own evaluation: every batch of calls is
/// spread over the pool's planners.
struct PoolPlanners<'a>(&'a mut Pool);

impl Planners for PoolPlanners<'_> {
    fn plan(&mut self, calls: &[PlannerCall]) -> Vec<Result<Outcome>> {
        self.0
            .split(calls.len(), |_, planner, range| {
                plan_all(planner, range, |i| {
                    (&calls[i].problem, &calls[i].parameters, calls[i].seed)
                })
            })
            .into_iter()
            .flatten()
            .map(|outcome| outcome.map_err(Error::new))
            .collect()
    }
}

/// Uniform random parameters, the baseline, for a domain's own evaluation.
struct UniformGenerator<'a> {
    spaces: &'a [opof_sdk::ParameterSpace],
    rng: SmallRng,
}

impl Generator for UniformGenerator<'_> {
    fn generate(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        Ok(problems
            .iter()
            .map(|_| Parameters::sample(self.spaces, &mut self.rng))
            .collect())
    }
}

/// The same parameters for every problem, for a domain's own evaluation.
struct FixedGenerator<'a>(&'a Parameters);

impl Generator for FixedGenerator<'_> {
    fn generate(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        Ok(vec![self.0.clone(); problems.len()])
    }
}

/// The mean objective (a failure counts as `worst`), the mean of each metric over the
/// calls that reported it, and the number of failures.
pub fn summarize(outcomes: &[std::result::Result<Outcome, String>], worst: f64) -> Evaluation {
    let mut sums: BTreeMap<String, (f64, u64)> = BTreeMap::new();
    let mut objective = 0.0;
    let mut failures = 0;
    for outcome in outcomes {
        match outcome {
            Ok(o) => {
                objective += o.objective;
                for (k, v) in &o.metrics {
                    if v.is_finite() {
                        let e = sums.entry(k.clone()).or_default();
                        e.0 += v;
                        e.1 += 1;
                    }
                }
            }
            Err(_) => {
                objective += worst;
                failures += 1;
            }
        }
    }
    let mut metrics: BTreeMap<String, f64> = sums
        .into_iter()
        .map(|(k, (s, n))| (k, s / n as f64))
        .collect();
    metrics.insert("failures".into(), failures as f64);
    Evaluation {
        calls: 0,
        wall_s: 0.0,
        objective: objective / outcomes.len().max(1) as f64,
        metrics,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_count_as_the_worst_objective() {
        let outcomes = vec![
            Ok(Outcome::new(-0.5).with_metric("steps", 2.0)),
            Err("boom".to_string()),
            Ok(Outcome::new(-0.25)),
        ];
        let e = summarize(&outcomes, -1.0);
        assert!((e.objective - (-1.75 / 3.0)).abs() < 1e-12);
        assert_eq!(e.metrics["steps"], 2.0);
        assert_eq!(e.metrics["failures"], 1.0);
    }
}
