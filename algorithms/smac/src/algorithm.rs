//! `Smac`: SMAC3 2.0's hyperparameter-optimization facade as OPOF runs it, behind the
//! SDK's ask/tell interface.
//!
//! One trial is one configuration (a point of the unit cube) on one racing key, scored
//! by the mean objective of `batch` planner calls; the cost is minus that. Trials run
//! one at a time as in OPOF (one SMAC worker, the batch's calls in parallel): `propose`
//! hands out the current trial's calls and then waits for its results. Configurations
//! come from a scrambled Sobol design, then from the surrogate: a random forest on
//! log-scaled costs, log expected improvement, the local-plus-random-search maximizer,
//! with a uniform configuration interleaved with probability `random_prob`.
//!
//! Deliberate departures, each a parameter: the forest is fitted on at most `max_rows`
//! trials (a uniform subsample beyond; 0 = all, as SMAC), so the cost per trial stops
//! growing; the run history lives in memory with hash lookups and is written only with
//! checkpoints; `seed` is the run's seed (OPOF fixed SMAC's at 0); `defaults=true`
//! tries the domain's declared defaults first, where SMAC3's `use_default_config`
//! appends them after the initial design, which a short run never reaches. When SMAC
//! would end the run (its selector finds only known configurations), the remaining
//! budget goes to uniform configurations, raced like the others.

use opof_sdk::{
    bail,
    util::{saved, seed, Trials},
    Algorithm, AlgorithmFactory, AlgorithmInfo, Args, Diagnostics, DomainInfo, Parameters, Problem,
    Record, Result, Signature, Value,
};
use rand_chacha::{rand_core::SeedableRng, ChaCha8Rng};
use serde::{Deserialize, Serialize};

use crate::{
    maximizer::uniform,
    race::{History, Race, KEYS},
    selector::{Selector, SurrogateSettings},
};

/// Sobol's scrambled sequence is tabulated up to this many dimensions.
const SOBOL_DIMENSIONS: usize = 256;

/// SMAC-style Bayesian optimization.
pub struct Smac {
    state: State,
}

/// Everything [`Algorithm::save`] writes.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct State {
    spec: String,
    trials: Trials,
    history: History,
    race: Race,
    selector: Selector,
    /// Whether SMAC's own selector has run out.
    exhausted: bool,
    /// Whether trials with the same racing key run on the same problems.
    common_problems: bool,
    /// The trial whose calls are out: (configuration, key).
    running: Option<(usize, u64)>,
    rng: ChaCha8Rng,
}

impl AlgorithmFactory for Smac {
    fn signature() -> Signature {
        Signature::new(
            "smac",
            "SMAC3-style Bayesian optimization: random forest, log EI, racing (unconditional)",
        )
        .optional("batch", Value::Int(50), "planner calls averaged per trial")
        .optional(
            "initial",
            Value::Int(0),
            "Sobol initial design size; 0 is SMAC's 10 per dimension",
        )
        .optional("trees", Value::Int(10), "trees in the random forest")
        .optional(
            "retrain_after",
            Value::Int(8),
            "configurations taken from one maximizer list before refitting",
        )
        .optional(
            "random_prob",
            Value::Float(0.2),
            "probability of interleaving a uniform configuration",
        )
        .optional(
            "max_rows",
            Value::Int(5000),
            "trials the forest is fitted on at most (0: all, as SMAC3)",
        )
        .optional(
            "keys",
            Value::Int(KEYS as i64),
            "racing keys a configuration runs on at most (SMAC3's max_config_calls)",
        )
        .optional(
            "crn",
            Value::Bool(true),
            "common random numbers: a racing key is a fixed set of training problems",
        )
        .optional(
            "candidates",
            Value::Int(8),
            "uniform candidates scored per maximization (SMAC3 2.0 scores 8)",
        )
        .optional(
            "defaults",
            Value::Bool(false),
            "try the domain's default parameters first (SMAC3's use_default_config, moved before the design)",
        )
    }

    fn create(args: &Args, domain: &DomainInfo, seed: u64) -> Result<Self> {
        let trials = Trials::for_domain(args, domain)?;
        let n = trials.dimension();
        let initial: usize = args.get("initial")?;
        let settings = SurrogateSettings {
            trees: args.get("trees")?,
            retrain_after: args.get("retrain_after")?,
            random_prob: args.get("random_prob")?,
            max_rows: args.get("max_rows")?,
            candidates: args.get("candidates")?,
        };
        if settings.trees == 0 || settings.retrain_after == 0 {
            bail!("smac needs trees >= 1 and retrain_after >= 1");
        }
        if !(0.0..=1.0).contains(&settings.random_prob) {
            bail!(
                "random_prob must lie in [0, 1], got {}",
                settings.random_prob
            );
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed::derive(seed, "smac", 0));
        let keys: usize = args.get("keys")?;
        if keys == 0 {
            bail!("smac needs keys >= 1");
        }
        let race = Race::new(keys, &mut rng);
        let count = if initial == 0 { 10 * n } else { initial };
        let mut design = sobol_design(count, n, seed, &mut rng);
        if args.get("defaults")? {
            design.insert(0, domain.defaults_in_unit_cube("smac[defaults=true]")?);
        }
        Ok(Smac {
            state: State {
                spec: args.canonical(),
                trials,
                history: History::default(),
                race,
                selector: Selector::new(settings, seed, n, design),
                exhausted: false,
                common_problems: args.get("crn")?,
                running: None,
                rng,
            },
        })
    }
}

/// `count` scrambled Sobol points in `[0, 1)^n` (uniform points beyond 256 dimensions).
pub(crate) fn sobol_design(
    count: usize,
    n: usize,
    seed: u64,
    rng: &mut ChaCha8Rng,
) -> Vec<Vec<f64>> {
    if n > SOBOL_DIMENSIONS {
        return (0..count).map(|_| uniform(n, rng)).collect();
    }
    let scramble = seed::derive(seed, "smac/sobol", 0) as u32;
    (0..count as u32)
        .map(|i| {
            (0..n as u32)
                .map(|d| sobol_burley::sample(i, d, scramble) as f64)
                .collect()
        })
        .collect()
}

impl Smac {
    /// Starts the next trial, if `may_start`: one trial at a time, a new one only
    /// when the last one is told. Returns its configuration and racing key.
    fn start_trial(&mut self, may_start: &mut bool) -> Option<(Vec<f64>, u64)> {
        if !std::mem::take(may_start) {
            return None;
        }
        let (config, key) = self.next_trial();
        self.state.running = Some((config, key));
        Some((self.state.history.configs[config].clone(), key))
    }

    /// The incumbent's configuration, if any trial was told.
    pub fn incumbent(&self) -> Option<&[f64]> {
        self.state
            .race
            .incumbent
            .map(|i| self.state.history.configs[i].as_slice())
    }

    /// The race's next trial; once SMAC's selector is exhausted, uniform ones.
    fn next_trial(&mut self) -> (usize, u64) {
        let State {
            race,
            history,
            selector,
            rng,
            exhausted,
            ..
        } = &mut self.state;
        if !*exhausted {
            if let Some(trial) = race.next(history, rng, |h, r| selector.select(h, r)) {
                return trial;
            }
            *exhausted = true;
        }
        let config = history.add(uniform(selector.dimension(), rng));
        (config, 0)
    }
}

impl Algorithm for Smac {
    fn info(&self) -> AlgorithmInfo {
        AlgorithmInfo {
            spec: self.state.spec.clone(),
            description: Self::signature().doc,
            conditional: false,
            threads: 0,
        }
    }

    fn propose(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        let mut may_start = self.state.trials.open() == 0;
        let mut trials = self.state.trials.clone();
        let out = trials.propose(problems.len(), |_| {
            Ok(self.start_trial(&mut may_start).map(|(unit, _)| unit))
        })?;
        self.state.trials = trials;
        Ok(out)
    }

    fn propose_indexed(
        &mut self,
        count: usize,
        available: usize,
    ) -> Result<Option<Vec<(usize, Parameters)>>> {
        if !self.state.common_problems {
            return Ok(None);
        }
        let mut may_start = self.state.trials.open() == 0;
        let mut trials = self.state.trials.clone();
        let out =
            trials.propose_indexed(count, available, |_| Ok(self.start_trial(&mut may_start)))?;
        self.state.trials = trials;
        Ok(Some(out))
    }

    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics> {
        let mut diagnostics = Vec::new();
        for scored in self.state.trials.observe(records)? {
            let Some((config, key)) = self.state.running.take() else {
                bail!("trial {} finished but none was running", scored.trial);
            };
            self.state.history.tell(config, key, -scored.mean);
            self.state.race.update(&self.state.history, config);
            diagnostics.push(("trial_mean".to_string(), scored.mean));
        }
        if let Some(inc) = self.state.race.incumbent {
            let h = &self.state.history;
            diagnostics.push(("incumbent_mean".into(), -h.mean_cost(inc)));
            diagnostics.push(("incumbent_trials".into(), h.runs[inc].len() as f64));
        }
        diagnostics.push(("configs".into(), self.state.history.configs.len() as f64));
        diagnostics.push(("trials".into(), self.state.history.rows.len() as f64));
        Ok(diagnostics)
    }

    fn generate(&self, problems: &[Problem], _seed: u64) -> Result<Vec<Parameters>> {
        let centre = vec![0.5; self.state.trials.dimension()];
        let point = self.incumbent().unwrap_or(&centre);
        Ok(vec![self.state.trials.parameters(point)?; problems.len()])
    }

    fn save(&self) -> Result<Vec<u8>> {
        saved::encode(&self.state)
    }

    fn load(&mut self, bytes: &[u8]) -> Result<()> {
        let mut state: State = saved::decode(bytes, "smac")?;
        self.state
            .trials
            .check_resumes(&self.state.spec, &state.spec, &state.trials)?;
        state.history.reindex();
        self.state = state;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::{Outcome, ParameterSpace};

    fn domain() -> DomainInfo {
        opof_sdk::testing::toy_domain(vec![ParameterSpace::Interval { count: 3 }], [-3.0, 0.0])
    }

    fn smac(spec: &str) -> Smac {
        Smac::create(&Smac::signature().parse(spec).unwrap(), &domain(), 5).unwrap()
    }

    /// One call at a time on a bowl around (0.3, 0.6, 0.9) plus a per-problem offset.
    fn run(alg: &mut Smac, calls: usize) {
        for _ in 0..calls {
            let chosen = alg.propose_indexed(1, 20).unwrap().unwrap();
            let (index, parameters) = chosen.into_iter().next().unwrap();
            let x = &parameters.0[0].data;
            let objective = -(x[0] - 0.3).powi(2)
                - (x[1] - 0.6).powi(2)
                - (x[2] - 0.9).powi(2)
                - index as f32 * 0.01;
            let record = Record {
                proposal: alg.state.trials.proposed() - 1,
                problem: Problem {
                    id: index as u64,
                    features: vec![],
                    payload: vec![],
                },
                parameters,
                outcome: Ok(Outcome::new(objective as f64)),
            };
            alg.observe(&[record]).unwrap();
        }
    }

    #[test]
    fn it_approaches_the_optimum_of_a_bowl() {
        let mut alg = smac("smac[batch=2]");
        run(&mut alg, 600);
        let best = alg.incumbent().unwrap();
        let d = (best[0] - 0.3).powi(2) + (best[1] - 0.6).powi(2) + (best[2] - 0.9).powi(2);
        assert!(d < 0.02, "incumbent {best:?}");
    }

    #[test]
    fn save_and_load_continue_exactly() {
        let mut a = smac("smac[batch=2]");
        run(&mut a, 200);
        let mut b = smac("smac[batch=2]");
        b.load(&a.save().unwrap()).unwrap();
        run(&mut a, 200);
        run(&mut b, 200);
        let (sa, sb) = (a.save().unwrap(), b.save().unwrap());
        assert!(sa == sb, "the states differ after loading");
        let mut other = smac("smac[batch=3]");
        assert!(other
            .load(&a.save().unwrap())
            .unwrap_err()
            .message()
            .contains("smac[batch=2]"));
        assert!(other.load(b"junk").is_err());
    }

    #[test]
    fn defaults_are_the_first_configuration_tried_when_asked_for() {
        let mut with = domain();
        with.defaults = Some(Parameters(vec![opof_sdk::Tensor::new(
            vec![3, 1],
            vec![0.3, 0.6, 0.9],
        )
        .unwrap()]));
        let args = Smac::signature()
            .parse("smac[batch=2, defaults=true]")
            .unwrap();
        let mut alg = Smac::create(&args, &with, 5).unwrap();
        let (_, first) = alg.propose_indexed(1, 20).unwrap().unwrap().remove(0);
        assert_eq!(first, with.defaults.clone().unwrap());
        // Its trial of two calls scores the optimum, so the defaults become the incumbent.
        let mut plain = smac("smac[batch=2]");
        let (_, sobol) = plain.propose_indexed(1, 20).unwrap().unwrap().remove(0);
        assert_ne!(
            sobol, first,
            "without the option the Sobol design comes first"
        );
        let mut alg = Smac::create(&args, &with, 5).unwrap();
        run(&mut alg, 2);
        let defaults = [0.3f32, 0.6, 0.9].map(f64::from);
        assert_eq!(alg.state.history.configs[0], defaults);
        assert_eq!(alg.incumbent().unwrap(), &defaults[..]);
        let err = Smac::create(&args, &domain(), 5).err().unwrap().to_string();
        assert!(err.contains("but Toy declares none"), "{err}");
    }
}
