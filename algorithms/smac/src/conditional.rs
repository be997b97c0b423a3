//! `smac_conditional`: per-instance algorithm configuration in SMAC's style, a
//! conditional learner beside GC.
//!
//! One random forest models the cost over a problem's features and a configuration
//! together (an empirical performance model, as in algorithm configuration with
//! instance features); each planner call is one observation. For each problem it is
//! asked about, it maximizes log expected improvement over configurations with the
//! problem's features held fixed (SMAC's local-plus-random search, the incumbent level
//! being the lowest cost predicted for that problem among the tried configurations),
//! with a uniform configuration interleaved with probability `random_prob`, after an
//! unconditional Sobol design of `initial` calls. `generate` gives each problem the tried
//! configuration of lowest predicted cost for it.
//!
//! Features enter the forest as they are (`Flat`) or summarised per item column by
//! their mean and standard deviation (`Set`, a belief's particles), so the rows stay
//! short whatever the set's size. The forest is refitted every `retrain_after` calls on
//! the newest `max_rows` of them.

use std::collections::{BTreeMap, VecDeque};

use opof_sdk::{
    bail,
    rand::Rng,
    space,
    util::{saved, seed},
    Algorithm, AlgorithmFactory, AlgorithmInfo, Args, Diagnostics, DomainInfo, FeatureKind,
    FeatureSpec, ParameterSpace, Parameters, Problem, Record, Result, Signature, Value,
};
use rand_chacha::{rand_core::SeedableRng, ChaCha8Rng};
use serde::{Deserialize, Serialize};

use crate::{
    acquisition::log_scaled,
    forest::Forest,
    maximizer::{maximize, uniform, Effort, Surrogate},
};

/// The newest tried configurations `propose` and `generate` start from, besides the
/// best ones.
const RECENT: usize = 128;
/// The lowest-cost tried configurations `propose` and `generate` start from.
const BEST: usize = 32;

/// SMAC-style per-instance configuration: see the module documentation.
pub struct SmacConditional {
    state: State,
    /// The forest of the last fit (on `state.rows`).
    forest: Option<Forest>,
}

/// The settings of the signature.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Settings {
    trees: usize,
    retrain_after: usize,
    random_prob: f64,
    max_rows: usize,
    candidates: usize,
}

/// One planner call: the problem's summarised features, the configuration, the cost.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Row {
    context: Vec<f64>,
    unit: Vec<f64>,
    cost: f64,
}

/// Everything [`Algorithm::save`] writes.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct State {
    spec: String,
    seed: u64,
    spaces: Vec<ParameterSpace>,
    features: Vec<FeatureSpec>,
    worst: f64,
    settings: Settings,
    /// Initial-design configurations not yet handed out.
    design: VecDeque<Vec<f64>>,
    /// The calls the last fit saw (the newest `max_rows` then), oldest first.
    rows: VecDeque<Row>,
    /// The calls told since the last fit.
    fresh: Vec<Row>,
    /// Calls told in all.
    told: u64,
    /// The calls told when the forest was last fitted, if it was.
    fitted_at: Option<u64>,
    /// Proposals handed out in all.
    proposed: u64,
    /// Proposals whose results are not in: (context, configuration) by proposal.
    pending: BTreeMap<u64, (Vec<f64>, Vec<f64>)>,
    rng: ChaCha8Rng,
}

impl AlgorithmFactory for SmacConditional {
    fn signature() -> Signature {
        Signature::new(
            "smac_conditional",
            "SMAC-style per-instance configuration: one random forest over features and parameters, log EI maximized per problem (conditional)",
        )
        .optional(
            "initial",
            Value::Int(0),
            "Sobol initial design size in calls; 0 is SMAC's 10 per dimension",
        )
        .optional("trees", Value::Int(10), "trees in the random forest")
        .optional(
            "retrain_after",
            Value::Int(16),
            "planner calls between two fits of the forest",
        )
        .optional(
            "random_prob",
            Value::Float(0.2),
            "probability of a uniform configuration instead of the maximizer's",
        )
        .optional(
            "max_rows",
            Value::Int(5000),
            "the newest planner calls the forest is fitted on",
        )
        .optional(
            "candidates",
            Value::Int(8),
            "uniform candidates scored per maximization",
        )
    }

    fn create(args: &Args, domain: &DomainInfo, seed: u64) -> Result<Self> {
        for s in &domain.parameters {
            s.check()?;
        }
        let settings = Settings {
            trees: args.get("trees")?,
            retrain_after: args.get("retrain_after")?,
            random_prob: args.get("random_prob")?,
            max_rows: args.get("max_rows")?,
            candidates: args.get("candidates")?,
        };
        if settings.trees == 0 || settings.retrain_after == 0 || settings.max_rows == 0 {
            bail!("smac_conditional needs trees, retrain_after and max_rows >= 1");
        }
        if !(0.0..=1.0).contains(&settings.random_prob) {
            bail!(
                "smac_conditional's random_prob must lie in [0, 1], got {}",
                settings.random_prob
            );
        }
        let n = space::unit_inputs(&domain.parameters);
        let initial: usize = args.get("initial")?;
        let count = if initial == 0 { 10 * n } else { initial };
        let mut rng = ChaCha8Rng::seed_from_u64(seed::derive(seed, "smac_conditional", 0));
        let design = crate::algorithm::sobol_design(count, n, seed, &mut rng);
        Ok(SmacConditional {
            state: State {
                spec: args.canonical(),
                seed,
                spaces: domain.parameters.clone(),
                features: domain.features.clone(),
                worst: domain.objective_range[0],
                settings,
                design: design.into(),
                rows: VecDeque::new(),
                fresh: Vec::new(),
                told: 0,
                fitted_at: None,
                proposed: 0,
                pending: BTreeMap::new(),
                rng,
            },
            forest: None,
        })
    }
}

/// A problem's features as the forest sees them: `Flat` values as they are, each
/// `Set` as the mean and the standard deviation of each of its item columns.
pub fn summary(features: &[FeatureSpec], problem: &Problem) -> Result<Vec<f64>> {
    if features.len() != problem.features.len() {
        bail!(
            "problem {} has {} feature tensors, the domain declares {}",
            problem.id,
            problem.features.len(),
            features.len()
        );
    }
    let mut out = Vec::new();
    for (spec, tensor) in features.iter().zip(&problem.features) {
        let values = &tensor.data;
        match spec.kind {
            FeatureKind::Flat { len } if values.len() == len => {
                out.extend(values.iter().map(|&v| f64::from(v)));
            }
            FeatureKind::Set { n, d } if values.len() == n * d && n > 0 => {
                for column in 0..d {
                    let items = values.iter().skip(column).step_by(d).map(|&v| f64::from(v));
                    let mean = items.clone().sum::<f64>() / n as f64;
                    let var = items.map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
                    out.extend([mean, var.sqrt()]);
                }
            }
            _ => bail!(
                "problem {}'s feature {} has {} values, which does not fit its declaration",
                problem.id,
                spec.name,
                values.len()
            ),
        }
    }
    Ok(out)
}

impl SmacConditional {
    /// Refits the forest when `retrain_after` calls were told since the last fit (or
    /// none was made), on the newest `max_rows` calls; seeded by the calls told, so a
    /// loaded checkpoint refits the same forest.
    fn refit(&mut self) {
        let s = &mut self.state;
        let due = match s.fitted_at {
            None => !s.fresh.is_empty(),
            Some(at) => s.told >= at + s.settings.retrain_after as u64,
        };
        if !due {
            return;
        }
        s.rows.extend(s.fresh.drain(..));
        while s.rows.len() > s.settings.max_rows {
            s.rows.pop_front();
        }
        s.fitted_at = Some(s.told);
        self.forest = Some(fit(s));
    }

    /// The tried configurations a search for one problem starts from: the newest
    /// [`RECENT`] and the [`BEST`] of lowest cost, each once.
    fn tried(&self) -> Vec<Vec<f64>> {
        let s = &self.state;
        let all: Vec<&Row> = s.rows.iter().chain(&s.fresh).collect();
        let mut by_cost = all.clone();
        by_cost.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        let mut out: Vec<Vec<f64>> = Vec::new();
        for row in (all.iter().rev().take(RECENT).copied()).chain(by_cost.into_iter().take(BEST)) {
            if !out.contains(&row.unit) {
                out.push(row.unit.clone());
            }
        }
        out
    }

    /// The configuration to try on a problem of summarised features `context`.
    fn choose(&mut self, context: &[f64], tried: &[Vec<f64>]) -> Vec<f64> {
        let dimension = space::unit_inputs(&self.state.spaces);
        if let Some(point) = self.state.design.pop_front() {
            return point;
        }
        let rng = &mut self.state.rng;
        let Some(forest) = &self.forest else {
            return uniform(dimension, rng);
        };
        if rng.gen::<f64>() < self.state.settings.random_prob {
            return uniform(dimension, rng);
        }
        let probe = Surrogate {
            forest,
            eta: 0.0,
            context,
        };
        let eta = (tried.iter())
            .map(|c| probe.predict(c).0)
            .fold(f64::INFINITY, f64::min);
        let surrogate = Surrogate {
            forest,
            eta,
            context,
        };
        let effort = Effort {
            random: self.state.settings.candidates,
            starts: 5,
            plateau: 5,
        };
        maximize(&surrogate, tried, dimension, effort, rng)
            .into_iter()
            .next()
            .unwrap_or_else(|| uniform(dimension, rng))
    }

    fn parameters(&self, unit: &[f64]) -> Result<Parameters> {
        let clipped: Vec<f64> = unit.iter().map(|u| u.clamp(0.0, 1.0)).collect();
        Parameters::from_unit(&self.state.spaces, &clipped)
    }
}

/// The forest on `state.rows`, costs log-scaled as SMAC's, seeded by the calls told
/// at the fit: a loaded checkpoint fits the same forest again.
fn fit(state: &State) -> Forest {
    let mut rng = ChaCha8Rng::seed_from_u64(seed::derive(
        state.seed,
        "smac_conditional/forest",
        state.fitted_at.unwrap_or(0),
    ));
    let x: Vec<Vec<f64>> = (state.rows.iter())
        .map(|r| r.context.iter().chain(&r.unit).copied().collect())
        .collect();
    let costs: Vec<f64> = state.rows.iter().map(|r| r.cost).collect();
    Forest::fit(&x, &log_scaled(&costs), state.settings.trees, &mut rng)
}

impl Algorithm for SmacConditional {
    fn info(&self) -> AlgorithmInfo {
        AlgorithmInfo {
            spec: self.state.spec.clone(),
            description: Self::signature().doc,
            conditional: true,
            threads: 0,
        }
    }

    fn propose(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        self.refit();
        let tried = self.tried();
        let mut out = Vec::with_capacity(problems.len());
        for problem in problems {
            let context = summary(&self.state.features, problem)?;
            let unit = self.choose(&context, &tried);
            out.push(self.parameters(&unit)?);
            let s = &mut self.state;
            s.pending.insert(s.proposed, (context, unit));
            s.proposed += 1;
        }
        Ok(out)
    }

    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics> {
        let s = &mut self.state;
        for record in records {
            let Some((context, unit)) = s.pending.remove(&record.proposal) else {
                bail!("a record of proposal {} was not proposed", record.proposal);
            };
            let objective = record.outcome.as_ref().map_or(s.worst, |o| o.objective);
            s.fresh.push(Row {
                context,
                unit,
                cost: -objective,
            });
            s.told += 1;
        }
        let best = (s.rows.iter().chain(&s.fresh))
            .map(|r| -r.cost)
            .fold(f64::NEG_INFINITY, f64::max);
        Ok(vec![
            ("calls".into(), s.told as f64),
            ("rows".into(), s.rows.len() as f64),
            ("design_left".into(), s.design.len() as f64),
            ("best_call".into(), best),
        ])
    }

    fn generate(&self, problems: &[Problem], _seed: u64) -> Result<Vec<Parameters>> {
        let dimension = space::unit_inputs(&self.state.spaces);
        let tried = self.tried();
        problems
            .iter()
            .map(|problem| {
                let unit = match &self.forest {
                    None => vec![0.5; dimension],
                    Some(forest) => {
                        let context = summary(&self.state.features, problem)?;
                        let surrogate = Surrogate {
                            forest,
                            eta: 0.0,
                            context: &context,
                        };
                        (tried.iter())
                            .map(|c| (surrogate.predict(c).0, c))
                            .min_by(|a, b| a.0.total_cmp(&b.0))
                            .map_or_else(|| vec![0.5; dimension], |(_, c)| c.clone())
                    }
                };
                self.parameters(&unit)
            })
            .collect()
    }

    fn save(&self) -> Result<Vec<u8>> {
        saved::encode(&self.state)
    }

    fn load(&mut self, bytes: &[u8]) -> Result<()> {
        let state: State = saved::decode(bytes, "smac_conditional")?;
        if state.spec != self.state.spec
            || state.spaces != self.state.spaces
            || state.features != self.state.features
        {
            bail!(
                "the checkpoint is of {} on other spaces or features; this run is {}",
                state.spec,
                self.state.spec
            );
        }
        // The forest of the last fit, fitted again on the same calls with the same seed.
        self.forest = state.fitted_at.map(|_| fit(&state));
        self.state = state;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::{Outcome, Tensor};

    fn domain() -> DomainInfo {
        opof_sdk::testing::toy_domain(vec![ParameterSpace::Interval { count: 1 }], [-1.0, 0.0])
    }

    fn create(spec: &str) -> SmacConditional {
        let args = SmacConditional::signature().parse(spec).unwrap();
        SmacConditional::create(&args, &domain(), 3).unwrap()
    }

    fn problem(id: u64) -> Problem {
        Problem {
            id,
            features: vec![Tensor::vector(vec![(id % 2) as f32])],
            payload: vec![],
        }
    }

    /// `calls` calls, four at a time, on problems whose best parameter is their
    /// feature (0 or 1).
    fn run(alg: &mut SmacConditional, calls: u64) {
        for round in 0..calls / 4 {
            let problems: Vec<Problem> = (0..4).map(|i| problem(round * 4 + i)).collect();
            let first = alg.state.proposed;
            let params = alg.propose(&problems).unwrap();
            let records: Vec<Record> = (problems.into_iter().zip(params).enumerate())
                .map(|(i, (problem, parameters))| {
                    let target = problem.features[0].data[0];
                    let objective = -(parameters.0[0].data[0] - target).abs() as f64;
                    Record {
                        proposal: first + i as u64,
                        problem,
                        parameters,
                        outcome: Ok(Outcome::new(objective)),
                    }
                })
                .collect();
            alg.observe(&records).unwrap();
        }
    }

    #[test]
    fn features_are_kept_flat_and_sets_summarised_per_column() {
        let features = vec![
            FeatureSpec {
                name: "flat".into(),
                kind: FeatureKind::Flat { len: 2 },
            },
            FeatureSpec {
                name: "set".into(),
                kind: FeatureKind::Set { n: 2, d: 2 },
            },
        ];
        let p = Problem {
            id: 7,
            features: vec![
                Tensor::vector(vec![1.0, 2.0]),
                Tensor::new(vec![2, 2], vec![0.0, 10.0, 2.0, 10.0]).unwrap(),
            ],
            payload: vec![],
        };
        // Columns (0, 2) and (10, 10): means 1 and 10, deviations 1 and 0.
        assert_eq!(
            summary(&features, &p).unwrap(),
            [1.0, 2.0, 1.0, 1.0, 10.0, 0.0]
        );
        let short = Problem {
            features: vec![Tensor::vector(vec![1.0]), p.features[1].clone()],
            ..p
        };
        let err = summary(&features, &short).unwrap_err().to_string();
        assert!(
            err.contains("problem 7's feature flat has 1 values"),
            "{err}"
        );
    }

    #[test]
    fn it_learns_each_problems_own_best_parameter() {
        let mut alg = create("smac_conditional[initial=20]");
        run(&mut alg, 400);
        let generated = alg.generate(&[problem(0), problem(1)], 0).unwrap();
        let (zero, one) = (generated[0].0[0].data[0], generated[1].0[0].data[0]);
        assert!(zero < 0.2 && one > 0.8, "{zero} {one}");
        assert!(alg.info().conditional);
    }

    #[test]
    fn a_loaded_checkpoint_continues_exactly() {
        let mut a = create("smac_conditional[initial=10, retrain_after=8]");
        run(&mut a, 100);
        let mut b = create("smac_conditional[initial=10, retrain_after=8]");
        b.load(&a.save().unwrap()).unwrap();
        let problems: Vec<Problem> = (0..4).map(problem).collect();
        assert_eq!(
            a.generate(&problems, 0).unwrap(),
            b.generate(&problems, 0).unwrap()
        );
        run(&mut a, 40);
        run(&mut b, 40);
        assert_eq!(a.propose(&problems).unwrap(), b.propose(&problems).unwrap());
        let mut other = create("smac_conditional[initial=11]");
        let err = other.load(&a.save().unwrap()).unwrap_err().to_string();
        assert!(err.contains("the checkpoint is of"), "{err}");
    }
}
