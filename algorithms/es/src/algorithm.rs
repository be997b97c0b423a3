//! `Es<S>`: runs any [`Strategy`] (CMA-ES, MMES) behind the SDK's ask/tell interface.
//!
//! The strategy asks for a batch of points of the unit cube (a generation, or a single
//! start point); each point becomes one trial of `batch` planner calls, scored by its
//! mean objective ([`Trials`]). Points are handed to the workers as they ask; when the
//! batch is all handed out and its results are not all in, `propose` answers what it
//! can and the host waits, so every generation is told complete and in order. Every
//! draw is seeded from the run seed and the number of the batch, and the state is
//! plain serde data, so a resumed run continues exactly.

use opof_sdk::{
    bail,
    util::{saved, seed, Trials},
    Algorithm, AlgorithmFactory, AlgorithmInfo, Args, Diagnostics, DomainInfo, Parameters, Problem,
    Record, Result, Signature, Value,
};
use rand_chacha::{rand_core::SeedableRng, ChaCha8Rng};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// An evolution strategy over `[0, 1]^n` that minimises a cost.
pub trait Strategy: Clone + Serialize + DeserializeOwned + Send + 'static {
    /// The algorithm's name and its strategy parameters, besides the driver's
    /// `batch` and `report`.
    fn signature() -> Signature;

    /// The report the generator uses by default.
    const DEFAULT_REPORT: Report;

    /// Whether the points of one ask run on the same problems by default. Right for
    /// a strategy that ranks the points of one generation; wrong for one that also
    /// compares a generation's costs with the previous one's (MMES), since a change of
    /// problems then shifts every cost at once.
    const DEFAULT_CRN: bool;

    /// A strategy on `n` unit-cube coordinates from bound arguments.
    fn create(args: &Args, n: usize, rng: &mut ChaCha8Rng) -> Result<Self>;

    /// The points to evaluate next: a generation, or a single start point.
    fn ask(&mut self, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>>;

    /// The costs of the points of the last [`ask`](Self::ask), in its order; may
    /// restart the strategy, drawing from `rng`.
    fn tell(&mut self, points: &[Vec<f64>], costs: &[f64], rng: &mut ChaCha8Rng);

    /// The search distribution's mean.
    fn mean(&self) -> Vec<f64>;

    /// Moves the first run's mean to `mean` (a point of the cube), before any ask.
    fn start_at(&mut self, mean: Vec<f64>);

    /// Extra cost for a point outside the cube (it is evaluated clipped).
    fn penalty(&self, point: &[f64]) -> f64 {
        let _ = point;
        0.0
    }

    /// Step size, population, restarts...
    fn diagnostics(&self) -> Diagnostics;
}

/// Which point the trained generator returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Report {
    /// The point with the best trial mean so far (biased by the winner's curse).
    Best,
    /// The search distribution's mean.
    Mean,
}

impl Report {
    fn parse(name: &str) -> Result<Self> {
        match name {
            "best" => Ok(Report::Best),
            "mean" => Ok(Report::Mean),
            other => bail!("report must be best or mean, not {other}"),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Report::Best => "best",
            Report::Mean => "mean",
        }
    }
}

/// A strategy behind the [`Algorithm`] interface.
pub struct Es<S: Strategy> {
    state: State<S>,
}

/// Everything [`Algorithm::save`] writes.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "S: Strategy")]
struct State<S: Strategy> {
    spec: String,
    seed: u64,
    report: Report,
    /// Whether the points of one ask run on the same problems.
    common_problems: bool,
    strategy: S,
    trials: Trials,
    /// The points of the current ask, the trial of the first, and their costs.
    points: Vec<Vec<f64>>,
    first_trial: u64,
    costs: Vec<Option<f64>>,
    /// Asks so far: seeds the next one.
    asks: u64,
    /// The best point so far and its trial mean objective.
    best: Option<(Vec<f64>, f64)>,
}

impl<S: Strategy + std::fmt::Debug> AlgorithmFactory for Es<S> {
    fn signature() -> Signature {
        S::signature()
            .optional(
                "batch",
                Value::Int(50),
                "planner calls averaged per candidate",
            )
            .optional(
                "crn",
                Value::Bool(S::DEFAULT_CRN),
                "common random numbers: the candidates of a generation run on the same problems",
            )
            .optional(
                "report",
                Value::Str(S::DEFAULT_REPORT.name().into()),
                "the generator's point: best (best trial so far) or mean (of the distribution)",
            )
            .optional(
                "defaults",
                Value::Bool(false),
                "start the search at the domain's default parameters",
            )
    }

    fn create(args: &Args, domain: &DomainInfo, seed: u64) -> Result<Self> {
        let name = Self::signature().name;
        let report = Report::parse(&args.get::<String>("report")?)?;
        let trials = Trials::for_domain(args, domain)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed::derive(seed, "es/create", 0));
        let mut strategy =
            S::create(args, trials.dimension(), &mut rng).map_err(|e| e.context(name.clone()))?;
        if args.get("defaults")? {
            strategy.start_at(domain.defaults_in_unit_cube(&format!("{name}[defaults=true]"))?);
        }
        Ok(Es {
            state: State {
                spec: args.canonical(),
                seed,
                report,
                common_problems: args.get("crn")?,
                strategy,
                trials,
                points: Vec::new(),
                first_trial: 0,
                costs: Vec::new(),
                asks: 0,
                best: None,
            },
        })
    }
}

impl<S: Strategy> State<S> {
    /// The point for `trial`, asking the strategy for more when the last ask is told;
    /// `None` while the last ask still waits for results.
    fn point(&mut self, trial: u64) -> Option<Vec<f64>> {
        let handed = (trial - self.first_trial) as usize;
        if handed < self.points.len() {
            return Some(self.points[handed].clone());
        }
        if self.costs.iter().any(Option::is_none) {
            return None;
        }
        let mut rng = self.rng("es/ask");
        self.points = self.strategy.ask(&mut rng);
        self.costs = vec![None; self.points.len()];
        self.first_trial = trial;
        self.asks += 1;
        self.points.first().cloned()
    }

    fn rng(&self, stream: &str) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(seed::derive(self.seed, stream, self.asks))
    }
}

impl<S: Strategy> Algorithm for Es<S> {
    fn info(&self) -> AlgorithmInfo {
        AlgorithmInfo {
            spec: self.state.spec.clone(),
            description: S::signature().doc,
            conditional: false,
            threads: 0,
        }
    }

    fn propose(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        let state = &mut self.state;
        let mut trials = state.trials.clone();
        let out = trials.propose(problems.len(), |trial| Ok(state.point(trial)))?;
        state.trials = trials;
        Ok(out)
    }

    fn propose_indexed(
        &mut self,
        count: usize,
        available: usize,
    ) -> Result<Option<Vec<(usize, Parameters)>>> {
        let state = &mut self.state;
        if !state.common_problems {
            return Ok(None);
        }
        let mut trials = state.trials.clone();
        let out = trials.propose_indexed(count, available, |trial| {
            // Every point of one ask runs on the same problems.
            Ok(state
                .point(trial)
                .map(|p| (p, seed::derive(state.seed, "es/problems", state.asks))))
        })?;
        state.trials = trials;
        Ok(Some(out))
    }

    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics> {
        let state = &mut self.state;
        let mut diagnostics = Vec::new();
        for scored in state.trials.observe(records)? {
            let Some(slot) = scored
                .trial
                .checked_sub(state.first_trial)
                .and_then(|i| state.costs.get_mut(i as usize))
            else {
                bail!("trial {} is not of the current generation", scored.trial);
            };
            *slot = Some(-scored.mean + state.strategy.penalty(&scored.unit));
            if state.best.as_ref().is_none_or(|(_, b)| scored.mean > *b) {
                state.best = Some((scored.unit.clone(), scored.mean));
            }
            diagnostics.push(("candidate_mean".to_string(), scored.mean));
            if state.costs.iter().all(Option::is_some) {
                let costs: Vec<f64> = state.costs.iter().map(|c| c.expect("all in")).collect();
                let mut rng = state.rng("es/tell");
                state.strategy.tell(&state.points, &costs, &mut rng);
            }
        }
        if let Some((_, best)) = &state.best {
            diagnostics.push(("best_mean".into(), *best));
        }
        diagnostics.extend(state.strategy.diagnostics());
        Ok(diagnostics)
    }

    fn generate(&self, problems: &[Problem], _seed: u64) -> Result<Vec<Parameters>> {
        let state = &self.state;
        let point = match (&state.best, state.report) {
            (Some((best, _)), Report::Best) => best.clone(),
            _ => state.strategy.mean(),
        };
        Ok(vec![state.trials.parameters(&point)?; problems.len()])
    }

    fn save(&self) -> Result<Vec<u8>> {
        saved::encode(&self.state)
    }

    fn load(&mut self, bytes: &[u8]) -> Result<()> {
        let state: State<S> = saved::decode(bytes, &S::signature().name)?;
        self.state
            .trials
            .check_resumes(&self.state.spec, &state.spec, &state.trials)?;
        self.state = state;
        Ok(())
    }
}

/// A uniform point of `[0, 1)^n`: a strategy's start or restart.
pub fn uniform(n: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    use rand_chacha::rand_core::RngCore;
    (0..n)
        .map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
        .collect()
}

/// The `sigma` argument: the initial step size, positive and finite.
pub fn initial_sigma(args: &Args) -> Result<f64> {
    let sigma: f64 = args.get("sigma")?;
    if !(sigma > 0.0 && sigma.is_finite()) {
        bail!("sigma must be positive, got {sigma}");
    }
    Ok(sigma)
}

/// Recombination weights `w_i ∝ ln((λ+1)/2) − ln i` for the best `⌊λ/2⌋`, normalised,
/// and their variance-effective mass `μ_eff = 1/Σw²`.
pub fn weights(lambda: usize) -> (Vec<f64>, f64) {
    let mu = lambda / 2;
    let raw: Vec<f64> = (1..=mu)
        .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
        .collect();
    let sum: f64 = raw.iter().sum();
    let w: Vec<f64> = raw.iter().map(|r| r / sum).collect();
    let mueff = 1.0 / w.iter().map(|x| x * x).sum::<f64>();
    (w, mueff)
}

/// The indices of `costs` from best (lowest) to worst; NaN sorts last.
pub fn ranking(costs: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[a].total_cmp(&costs[b]));
    order
}

/// The default population `4 + ⌊3 ln n⌋`.
pub fn default_lambda(n: usize) -> usize {
    4 + (3.0 * (n as f64).ln()).floor() as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_match_the_spec_examples() {
        let (w, mueff) = weights(10);
        assert_eq!(w.len(), 5);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(w.windows(2).all(|p| p[0] > p[1]));
        assert!((mueff - 3.1672).abs() < 1e-3, "{mueff}");
        assert_eq!(default_lambda(4), 8);
        assert_eq!(default_lambda(8), 10);
        assert_eq!(default_lambda(12), 11);
        assert_eq!(default_lambda(20), 12);
    }
}

#[cfg(test)]
mod algorithm_tests {
    use super::*;
    use crate::{cmaes::CmaEs, mmes::Mmes};
    use opof_sdk::{Outcome, ParameterSpace};

    fn domain() -> DomainInfo {
        opof_sdk::testing::toy_domain(
            vec![
                ParameterSpace::Interval { count: 2 },
                ParameterSpace::Simplex { count: 1, dim: 3 },
            ],
            [-5.0, 0.0],
        )
    }

    fn create<S: Strategy + std::fmt::Debug>(spec: &str) -> Es<S> {
        Es::<S>::create(&Es::<S>::signature().parse(spec).unwrap(), &domain(), 11).unwrap()
    }

    /// Three calls per round, observed in reverse order; the objective prefers a
    /// first interval value of 0.8 and a simplex leaning on its last entry.
    fn run<S: Strategy>(alg: &mut Es<S>, rounds: usize, indexed: bool) {
        for _ in 0..rounds {
            let proposals: Vec<(usize, Parameters)> = if indexed {
                alg.propose_indexed(3, 40).unwrap().unwrap()
            } else {
                alg.propose(&[problem(0), problem(0), problem(0)])
                    .unwrap()
                    .into_iter()
                    .map(|p| (0, p))
                    .collect()
            };
            let first = alg.state.trials.proposed() - proposals.len() as u64;
            let mut records: Vec<Record> = proposals
                .into_iter()
                .enumerate()
                .map(|(i, (index, parameters))| {
                    let x = &parameters.0;
                    let objective = -(x[0].data[0] - 0.8).powi(2)
                        - (1.0 - x[1].data[2]).powi(2)
                        - index as f32 * 0.001;
                    Record {
                        proposal: first + i as u64,
                        problem: problem(index as u64),
                        parameters,
                        outcome: Ok(Outcome::new(objective as f64)),
                    }
                })
                .collect();
            records.reverse();
            alg.observe(&records).unwrap();
        }
    }

    fn problem(id: u64) -> Problem {
        Problem {
            id,
            features: vec![],
            payload: vec![],
        }
    }

    fn resumes_exactly<S: Strategy + std::fmt::Debug>(spec: &str, indexed: bool) {
        let mut a: Es<S> = create(spec);
        run(&mut a, 100, indexed);
        let mut b: Es<S> = create(spec);
        b.load(&a.save().unwrap()).unwrap();
        run(&mut a, 100, indexed);
        run(&mut b, 100, indexed);
        assert!(a.save().unwrap() == b.save().unwrap(), "{spec}");
        let mut other: Es<S> = create(&spec.replace("batch=4", "batch=5"));
        assert!(other.load(&a.save().unwrap()).is_err());
        assert!(other.load(b"junk").is_err());
    }

    #[test]
    fn save_and_load_continue_exactly() {
        resumes_exactly::<CmaEs>("cmaes[batch=4]", true);
        resumes_exactly::<Mmes>("mmes[batch=4]", false);
    }

    #[test]
    fn cmaes_moves_its_mean_towards_the_optimum_and_generates_it() {
        let mut alg: Es<CmaEs> = create("cmaes[batch=4]");
        run(&mut alg, 1500, true);
        let generated = alg.generate(&[problem(0)], 0).unwrap();
        let x = &generated[0].0;
        assert!((x[0].data[0] - 0.8).abs() < 0.05, "{x:?}");
        assert!(x[1].data[2] > 0.9, "{x:?}");
    }

    fn starts_at_the_defaults<S: Strategy + std::fmt::Debug>(name: &str) {
        let mut with = domain();
        let defaults = Parameters(vec![
            opof_sdk::Tensor::new(vec![2, 1], vec![0.8, 0.2]).unwrap(),
            opof_sdk::Tensor::new(vec![1, 3], vec![0.1, 0.2, 0.7]).unwrap(),
        ]);
        with.defaults = Some(defaults.clone());
        let args = Es::<S>::signature()
            .parse(&format!("{name}[defaults=true, report=mean]"))
            .unwrap();
        let alg = Es::<S>::create(&args, &with, 11).unwrap();
        let generated = alg.generate(&[problem(0)], 0).unwrap().remove(0);
        for (a, b) in generated.0.iter().zip(&defaults.0) {
            for (x, y) in a.data.iter().zip(&b.data) {
                assert!((x - y).abs() < 1e-5, "{name}: {generated:?}");
            }
        }
        let err = Es::<S>::create(&args, &domain(), 11)
            .err()
            .unwrap()
            .to_string();
        assert!(
            err.contains(&format!("{name}[defaults=true] starts from the domain's default parameters, but Toy declares none")),
            "{err}"
        );
    }

    #[test]
    fn defaults_true_starts_the_search_at_the_domains_defaults() {
        starts_at_the_defaults::<CmaEs>("cmaes");
        starts_at_the_defaults::<Mmes>("mmes");
    }
}
