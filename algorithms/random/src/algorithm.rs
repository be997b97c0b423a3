//! `RandomSearch`: the state, the ask/tell loop and the checkpoint format.

use opof_sdk::{
    rand::{rngs::SmallRng, Rng, SeedableRng},
    util::{saved, seed, Trials},
    Algorithm, AlgorithmFactory, AlgorithmInfo, Args, Diagnostics, DomainInfo, Parameters, Problem,
    Record, Result, Signature, Value,
};
use serde::{Deserialize, Serialize};

/// Uniform random search over a domain's parameter space.
///
/// Candidate `j` is the unit-cube point drawn from the seed `(seed, j)`, so the state
/// is a handful of counters and sums, and a run resumed from a checkpoint draws the
/// same candidates it would have drawn.
pub struct RandomSearch {
    spec: String,
    state: State,
}

/// Everything that changes during a run: what [`Algorithm::save`] writes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    spec: String,
    seed: u64,
    /// Candidate `j` is trial `j`.
    trials: Trials,
    /// Candidates fully scored.
    scored: u64,
    /// The best scored candidate: (index, mean objective).
    best: Option<(u64, f64)>,
}

impl AlgorithmFactory for RandomSearch {
    fn signature() -> Signature {
        Signature::new(
            "random",
            "uniform random search, the floor every algorithm must beat",
        )
        .optional(
            "batch",
            Value::Int(50),
            "planner calls averaged per candidate",
        )
    }

    fn create(args: &Args, domain: &DomainInfo, seed: u64) -> Result<Self> {
        let trials = Trials::for_domain(args, domain)?;
        let spec = args.canonical();
        Ok(RandomSearch {
            state: State {
                spec: spec.clone(),
                seed,
                trials,
                scored: 0,
                best: None,
            },
            spec,
        })
    }
}

impl RandomSearch {
    /// The unit-cube point of candidate `index`.
    fn unit(seed: u64, dimension: usize, index: u64) -> Vec<f64> {
        let mut rng = SmallRng::seed_from_u64(seed::derive(seed, "random/candidate", index));
        (0..dimension).map(|_| rng.gen::<f64>()).collect()
    }

    /// The parameters of candidate `index`.
    pub fn candidate(&self, index: u64) -> Parameters {
        let trials = &self.state.trials;
        let unit = Self::unit(self.state.seed, trials.dimension(), index);
        trials
            .parameters(&unit)
            .expect("draws in [0, 1) map into the space")
    }

    /// The best candidate so far and its mean objective, if any candidate is scored.
    pub fn best(&self) -> Option<(u64, f64)> {
        self.state.best
    }
}

impl Algorithm for RandomSearch {
    fn info(&self) -> AlgorithmInfo {
        AlgorithmInfo {
            spec: self.spec.clone(),
            description: Self::signature().doc,
            conditional: false,
            threads: 0,
        }
    }

    fn propose(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        let (seed, dimension) = (self.state.seed, self.state.trials.dimension());
        self.state.trials.propose(problems.len(), |trial| {
            Ok(Some(Self::unit(seed, dimension, trial)))
        })
    }

    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics> {
        let mut diagnostics = Vec::new();
        for scored in self.state.trials.observe(records)? {
            self.state.scored += 1;
            if self.state.best.is_none_or(|(_, b)| scored.mean > b) {
                self.state.best = Some((scored.trial, scored.mean));
            }
            diagnostics.push(("candidate_mean".to_string(), scored.mean));
        }
        if let Some((_, best)) = self.state.best {
            diagnostics.push(("best_mean".into(), best));
        }
        diagnostics.push(("candidates_scored".into(), self.state.scored as f64));
        Ok(diagnostics)
    }

    fn generate(&self, problems: &[Problem], _seed: u64) -> Result<Vec<Parameters>> {
        // Before any candidate is scored, the generator is candidate 0: a uniform draw.
        let params = self.candidate(self.state.best.map_or(0, |(i, _)| i));
        Ok(vec![params; problems.len()])
    }

    fn save(&self) -> Result<Vec<u8>> {
        saved::encode(&self.state)
    }

    fn load(&mut self, bytes: &[u8]) -> Result<()> {
        let state: State = saved::decode(bytes, "random-search")?;
        self.state
            .trials
            .check_resumes(&self.state.spec, &state.spec, &state.trials)?;
        self.state = state;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::{Outcome, ParameterSpace, Tensor};

    fn domain() -> DomainInfo {
        opof_sdk::testing::toy_domain(
            vec![ParameterSpace::Simplex { count: 1, dim: 4 }],
            [-1.0, 0.0],
        )
    }

    fn create(spec: &str) -> RandomSearch {
        RandomSearch::create(
            &RandomSearch::signature().parse(spec).unwrap(),
            &domain(),
            7,
        )
        .unwrap()
    }

    fn problems(n: usize) -> Vec<Problem> {
        (0..n as u64)
            .map(|id| Problem {
                id,
                features: vec![Tensor::vector(vec![0.0])],
                payload: vec![],
            })
            .collect()
    }

    /// Scores each proposal by its first probability: the best candidate is the one
    /// with the largest.
    fn run(alg: &mut RandomSearch, calls: usize) {
        for _ in 0..calls / 3 {
            let ps = problems(3);
            let params = alg.propose(&ps).unwrap();
            let first = alg.state.trials.proposed() - 3;
            let records: Vec<Record> = ps
                .into_iter()
                .zip(params)
                .enumerate()
                .map(|(i, (problem, parameters))| Record {
                    proposal: first + i as u64,
                    outcome: Ok(Outcome::new(parameters.0[0].data[0] as f64 - 1.0)),
                    problem,
                    parameters,
                })
                .collect();
            alg.observe(&records).unwrap();
        }
    }

    #[test]
    fn candidates_are_scored_over_their_batch_and_the_best_is_generated() {
        let mut alg = create("random[batch=3]");
        run(&mut alg, 300);
        assert_eq!(alg.state.scored, 100);
        let (index, mean) = alg.best().unwrap();
        let best = alg.candidate(index);
        assert!((best.0[0].data[0] as f64 - 1.0 - mean).abs() < 1e-6);
        let all_means: Vec<f64> = (0..100)
            .map(|i| alg.candidate(i).0[0].data[0] as f64 - 1.0)
            .collect();
        assert!(all_means.iter().all(|&m| m <= mean + 1e-9));
        assert_eq!(
            alg.generate(&problems(2), 0).unwrap(),
            vec![best.clone(), best]
        );
    }

    #[test]
    fn save_and_load_continue_exactly() {
        let mut a = create("random[batch=3]");
        run(&mut a, 30);
        let mut b = create("random[batch=3]");
        b.load(&a.save().unwrap()).unwrap();
        run(&mut a, 30);
        run(&mut b, 30);
        assert_eq!(a.state, b.state);
        let mut other = create("random[batch=5]");
        assert!(other
            .load(&a.save().unwrap())
            .unwrap_err()
            .message()
            .contains("random[batch=3]"));
        assert!(other
            .load(b"junk")
            .unwrap_err()
            .message()
            .starts_with("not a random-search checkpoint"));
    }

    #[test]
    fn failed_calls_score_the_worst_objective() {
        let mut alg = create("random[batch=2]");
        let ps = problems(2);
        let params = alg.propose(&ps).unwrap();
        let records = vec![
            Record {
                proposal: 0,
                problem: ps[0].clone(),
                parameters: params[0].clone(),
                outcome: Ok(Outcome::new(0.0)),
            },
            Record {
                proposal: 1,
                problem: ps[1].clone(),
                parameters: params[1].clone(),
                outcome: Err("crashed".into()),
            },
        ];
        alg.observe(&records).unwrap();
        assert_eq!(alg.best(), Some((0, -0.5)));
    }
}
