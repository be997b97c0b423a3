//! `Gc`: the Generator-Critic algorithm (`docs/original/algorithms.md` §3) behind the SDK's
//! ask/tell interface.
//!
//! `propose` samples the generator (no gradient) for the waiting workers' problems;
//! `observe` appends each result to the replay buffer and, once it holds `min_buffer`
//! results, takes `updates` training steps per result: a critic step (maximum
//! likelihood of the objective), a generator step (the critic's predicted mean plus
//! the entropy bonus, through the reparameterized samples) and a temperature step.
//! Every random draw is seeded from the run seed and a counter, so a resumed run draws
//! exactly what an uninterrupted one would. `defaults=true` starts the generator's
//! distributions centred on the domain's default parameters ([`Head::centred_on`],
//! [`FcResNet::start_at`]).
//!
//! The original's bugs (`docs/original/algorithms.md` §3.11) are fixed: a step whose
//! gradient is not finite is
//! skipped (1); the temperature is not updated from a non-finite entropy (2); an
//! optional hard clamp bounds `log_alpha` (3); `min_buffer > max_buffer` is refused
//! (11); the buffer is a ring (10).

mod checkpoint;
mod train;

use opof_sdk::{
    bail, util::seed, Algorithm, AlgorithmFactory, AlgorithmInfo, Args, Diagnostics, DomainInfo,
    Error, Parameters, Problem, Record, Result, Signature, Tensor as SdkTensor,
};
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor};

use crate::{
    adam::Adam,
    config::{self, Config},
    heads::{softplus_pos, Draw, Head},
    network::{feature_len, Encoder, FcResNet, Params},
    replay::Replay,
    rng,
};

/// Problems per forward pass in `generate`.
const GENERATE_CHUNK: usize = 1024;

/// An encoder and an FCResNet, with their parameters.
struct Net {
    params: Params,
    encoder: Encoder,
    trunk: FcResNet,
}

/// Counters that seed every draw and say where training is.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Counters {
    proposals: u64,
    results: u64,
    steps: u64,
    /// Fractional training steps owed (for `updates` other than whole numbers).
    credit: f64,
}

/// The last values of what training reports.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Last {
    critic_ll: f64,
    perf: f64,
    entropy: f64,
    skipped_steps: u64,
}

/// GC: see the module documentation.
pub struct Gc {
    spec: String,
    config: Config,
    seed: u64,
    worst: f64,
    heads: Vec<Head>,
    domain: DomainInfo,
    feature_len: usize,
    param_len: usize,
    generator: Net,
    critic: Net,
    generator_adam: Adam,
    critic_adam: Adam,
    log_alpha: Tensor,
    alpha_adam: Adam,
    target_entropy: Tensor,
    buffer: Replay,
    counters: Counters,
    last: Last,
}

impl AlgorithmFactory for Gc {
    fn signature() -> Signature {
        config::signature()
    }

    fn create(args: &Args, domain: &DomainInfo, seed: u64) -> Result<Self> {
        let config = Config::from_args(args)?;
        tch::set_num_threads(config.threads as i32);
        crate::allocator::keep_freed_memory();
        let _rng = rng::seeded(seed::derive(seed, "gc/init", 0));
        let heads = domain
            .parameters
            .iter()
            .map(|s| Head::new(*s))
            .collect::<Result<Vec<_>>>()?;
        let raw: usize = heads.iter().map(Head::raw_inputs).sum();
        let targets: Vec<f64> = heads.iter().flat_map(Head::target_entropy).collect();
        let param_len: usize = domain.parameters.iter().map(|s| s.size()).sum();
        let feature_len = feature_len(&domain.features);
        let net = |extra: usize, outputs: usize| -> Result<Net> {
            let mut params = Params::default();
            let encoder = Encoder::new(&mut params, &domain.features, config.set_width)?;
            let trunk = FcResNet::new(&mut params, encoder.width() + extra, outputs, config.shape);
            params.finish();
            Ok(Net {
                params,
                encoder,
                trunk,
            })
        };
        let mut generator = net(0, raw)?;
        if config.defaults {
            let defaults = domain.required_defaults("gc[defaults=true]")?;
            let start: Vec<f32> = heads
                .iter()
                .zip(&defaults.0)
                .flat_map(|(head, values)| head.centred_on(&values.data))
                .collect();
            generator.trunk.start_at(&mut generator.params, &start)?;
        }
        let critic = net(param_len, 2)?;
        let log_alpha = Tensor::full(
            [targets.len() as i64],
            config.log_alpha,
            (Kind::Float, tch::Device::Cpu),
        );
        Ok(Gc {
            spec: args.canonical(),
            generator_adam: Adam::new(config.lr, &generator.params.flat()),
            critic_adam: Adam::new(config.lr, &critic.params.flat()),
            alpha_adam: Adam::new(config.alpha_lr, &log_alpha),
            target_entropy: Tensor::from_slice(
                &targets.iter().map(|&t| t as f32).collect::<Vec<_>>(),
            ),
            buffer: Replay::new(feature_len, param_len, config.max_buffer),
            log_alpha,
            heads,
            domain: domain.clone(),
            feature_len,
            param_len,
            generator,
            critic,
            config,
            seed,
            worst: domain.objective_range[0],
            counters: Counters::default(),
            last: Last::default(),
        })
    }
}

impl Gc {
    /// Problems' features as one `(B, F)` tensor.
    fn features<'a>(&self, problems: impl Iterator<Item = &'a Problem>) -> Result<Tensor> {
        let mut data = Vec::new();
        let mut rows = 0;
        for p in problems {
            let before = data.len();
            for f in &p.features {
                data.extend_from_slice(&f.data);
            }
            if data.len() - before != self.feature_len {
                bail!(
                    "problem {} has {} feature values, but {} declares {}",
                    p.id,
                    data.len() - before,
                    self.domain.spec,
                    self.feature_len
                );
            }
            rows += 1;
        }
        Ok(Tensor::from_slice(&data).view([rows, self.feature_len as i64]))
    }

    /// Parameters per space `(B, count, width)` and entropies `(B, K)`; `items` as in
    /// [`Encoder::forward`].
    fn sample(&self, features: &Tensor, items: Option<usize>, draw: Draw) -> (Vec<Tensor>, Tensor) {
        let g = &self.generator;
        let raw = g
            .trunk
            .forward(&g.params, &g.encoder.forward(&g.params, features, items));
        let mut offset = 0;
        let (mut values, mut entropies) = (Vec::new(), Vec::new());
        for head in &self.heads {
            let n = head.raw_inputs() as i64;
            let (x, h) = head.draw(&raw.narrow(1, offset, n), draw);
            offset += n;
            values.push(x);
            entropies.push(h);
        }
        (values, Tensor::cat(&entropies, 1))
    }

    /// The critic's `(loc, scale)` for flattened parameters `(B, P)`; `items` as in
    /// [`Encoder::forward`].
    fn criticise(
        &self,
        features: &Tensor,
        items: Option<usize>,
        params: &Tensor,
    ) -> (Tensor, Tensor) {
        let c = &self.critic;
        let input = Tensor::cat(
            &[
                c.encoder.forward(&c.params, features, items),
                params.shallow_clone(),
            ],
            1,
        );
        let out = c.trunk.forward(&c.params, &input);
        (out.select(1, 0), softplus_pos(&out.select(1, 1)))
    }

    /// Converts sampled tensors to one `Parameters` per problem.
    fn to_parameters(&self, values: &[Tensor], batch: usize) -> Result<Vec<Parameters>> {
        let mut per_space = Vec::with_capacity(values.len());
        for v in values {
            per_space.push(
                Vec::<f32>::try_from(v.contiguous().view([-1]))
                    .map_err(|e| Error::new(e.to_string()))?,
            );
        }
        (0..batch)
            .map(|b| {
                let tensors = self
                    .domain
                    .parameters
                    .iter()
                    .zip(&per_space)
                    .map(|(space, data)| {
                        let n = space.size();
                        SdkTensor::new(space.shape().to_vec(), data[b * n..(b + 1) * n].to_vec())
                    })
                    .collect::<Result<Vec<_>>>()?;
                Ok(Parameters(tensors))
            })
            .collect()
    }

    fn diagnostics(&self) -> Diagnostics {
        let mut d = vec![
            ("buffer".to_string(), self.buffer.len() as f64),
            ("steps".to_string(), self.counters.steps as f64),
            ("recent_objective".to_string(), self.buffer.recent_mean(100)),
        ];
        if self.counters.steps > 0 {
            // Results since the buffer first held `min_buffer`, the one that started
            // training included.
            let trained_on = self.counters.results + 1
                - self.config.min_buffer.min(self.counters.results as usize) as u64;
            d.extend([
                (
                    "steps_per_result".to_string(),
                    self.counters.steps as f64 / trained_on.max(1) as f64,
                ),
                ("critic_log_likelihood".to_string(), self.last.critic_ll),
                ("predicted_objective".to_string(), self.last.perf),
                ("entropy".to_string(), self.last.entropy),
                (
                    "log_alpha".to_string(),
                    self.log_alpha.mean(Kind::Float).double_value(&[]),
                ),
                ("skipped_steps".to_string(), self.last.skipped_steps as f64),
            ]);
        }
        d
    }
}

impl Algorithm for Gc {
    fn info(&self) -> AlgorithmInfo {
        AlgorithmInfo {
            spec: self.spec.clone(),
            description: config::signature().doc,
            conditional: true,
            threads: self.config.threads,
        }
    }

    fn propose(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        let _guard = tch::no_grad_guard();
        let _rng = rng::seeded(seed::derive(
            self.seed,
            "gc/propose",
            self.counters.proposals,
        ));
        self.counters.proposals += problems.len() as u64;
        let features = self.features(problems.iter())?;
        let (values, _) = self.sample(&features, None, Draw::Sample);
        self.to_parameters(&values, problems.len())
    }

    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics> {
        for record in records {
            let features: Vec<f32> = record
                .problem
                .features
                .iter()
                .flat_map(|f| f.data.iter().copied())
                .collect();
            let params: Vec<f32> = record
                .parameters
                .0
                .iter()
                .flat_map(|t| t.data.iter().copied())
                .collect();
            if features.len() != self.feature_len || params.len() != self.param_len {
                bail!(
                    "a record does not fit {}: {} features and {} parameters",
                    self.domain.spec,
                    features.len(),
                    params.len()
                );
            }
            // A failed call teaches the critic the domain's worst objective.
            let objective = record.outcome.as_ref().map_or(self.worst, |o| o.objective);
            self.buffer.push(&features, &params, objective as f32);
            self.counters.results += 1;
            if self.buffer.len() >= self.config.min_buffer {
                self.counters.credit += self.config.updates;
                while self.counters.credit >= 1.0 {
                    self.counters.credit -= 1.0;
                    self.train_step();
                }
            }
        }
        Ok(self.diagnostics())
    }

    fn generate(&self, problems: &[Problem], seed: u64) -> Result<Vec<Parameters>> {
        let _guard = tch::no_grad_guard();
        let _rng = rng::seeded(seed::derive(seed, "gc/generate", 0));
        let mut out = Vec::with_capacity(problems.len());
        for chunk in problems.chunks(GENERATE_CHUNK) {
            let features = self.features(chunk.iter())?;
            let (values, _) = self.sample(&features, None, self.config.draw);
            out.extend(self.to_parameters(&values, chunk.len())?);
        }
        Ok(out)
    }

    fn save(&self) -> Result<Vec<u8>> {
        self.save_state()
    }

    fn load(&mut self, state: &[u8]) -> Result<()> {
        self.load_state(state)
    }
}

#[cfg(test)]
mod tests {
    use super::{train::temperature_step, *};
    use crate::config::LOG_ALPHA_MIN;
    use opof_sdk::{Outcome, ParameterSpace};

    fn domain() -> DomainInfo {
        opof_sdk::testing::toy_domain(
            vec![
                ParameterSpace::Interval { count: 2 },
                ParameterSpace::Simplex { count: 1, dim: 3 },
            ],
            [-1.0, 0.0],
        )
    }

    fn gc(spec: &str) -> Gc {
        Gc::create(&config::signature().parse(spec).unwrap(), &domain(), 5).unwrap()
    }

    fn problems(n: usize, offset: u64) -> Vec<Problem> {
        (0..n as u64)
            .map(|i| Problem {
                id: i + offset,
                features: vec![SdkTensor::vector(vec![((i + offset) % 2) as f32])],
                payload: vec![],
            })
            .collect()
    }

    /// One round of ask/tell; the objective rewards the first interval value near the
    /// problem's feature (0 or 1).
    fn round(alg: &mut Gc, n: usize, offset: u64) -> Diagnostics {
        let ps = problems(n, offset);
        let params = alg.propose(&ps).unwrap();
        let records: Vec<Record> = ps
            .into_iter()
            .zip(params)
            .enumerate()
            .map(|(i, (problem, parameters))| {
                let target = problem.features[0].data[0];
                let objective = -((parameters.0[0].data[0] - target).abs() as f64);
                Record {
                    proposal: offset + i as u64,
                    problem,
                    parameters,
                    outcome: Ok(Outcome::new(objective)),
                }
            })
            .collect();
        alg.observe(&records).unwrap()
    }

    fn value(d: &Diagnostics, name: &str) -> f64 {
        d.iter().find(|(n, _)| n == name).map(|(_, v)| *v).unwrap()
    }

    #[test]
    fn proposals_fit_the_spaces() {
        let mut alg = gc("gc[latent=16, blocks=1, min_buffer=8, batch=4]");
        let params = alg.propose(&problems(5, 0)).unwrap();
        for p in &params {
            p.validate(&domain().parameters).unwrap();
        }
    }

    #[test]
    fn training_steps_start_at_min_buffer_and_learn_a_conditional_generator() {
        let mut alg = gc("gc[latent=32, blocks=1, lr=0.003, min_buffer=64, batch=32]");
        let d = round(&mut alg, 63, 0);
        assert_eq!(value(&d, "steps"), 0.0);
        let d = round(&mut alg, 1, 63);
        assert_eq!(value(&d, "steps"), 1.0);
        assert_eq!(value(&d, "steps_per_result"), 1.0);
        for r in 0..150 {
            round(&mut alg, 8, 64 + 8 * r);
        }
        let d = alg.diagnostics();
        assert_eq!(value(&d, "steps_per_result"), 1.0, "one step per result");
        let mut half = gc("gc[latent=8, blocks=1, min_buffer=10, updates=0.5]");
        let d = round(&mut half, 110, 0);
        assert_eq!(value(&d, "steps"), 50.0);
        assert!((value(&d, "steps_per_result") - 50.0 / 101.0).abs() < 1e-12);
        // The generator's first interval value now follows the feature.
        let ps = problems(200, 0);
        let generated = alg.generate(&ps, 0).unwrap();
        let error: f64 = ps
            .iter()
            .zip(&generated)
            .map(|(p, g)| (g.0[0].data[0] - p.features[0].data[0]).abs() as f64)
            .sum::<f64>()
            / 200.0;
        assert!(error < 0.3, "mean distance to the target {error}");
    }

    #[test]
    fn save_and_load_continue_exactly() {
        let mut a = gc("gc[latent=16, blocks=1, min_buffer=16, batch=8]");
        for r in 0..5 {
            round(&mut a, 8, 8 * r);
        }
        let mut b = gc("gc[latent=16, blocks=1, min_buffer=16, batch=8]");
        b.load(&a.save().unwrap()).unwrap();
        let (da, db) = (round(&mut a, 8, 40), round(&mut b, 8, 40));
        assert_eq!(da, db);
        assert_eq!(
            a.generate(&problems(4, 0), 1).unwrap(),
            b.generate(&problems(4, 0), 1).unwrap()
        );
        let mut other = gc("gc[latent=32, blocks=1, min_buffer=16, batch=8]");
        assert!(other
            .load(&a.save().unwrap())
            .unwrap_err()
            .message()
            .contains("the checkpoint is of"));
        assert!(other.load(b"junk").is_err());
    }

    #[test]
    fn temperatures_follow_the_entropy_and_ignore_non_finite_entropy() {
        let target = Tensor::from_slice(&[-3.0f32, -3.0]);
        let mut log_alpha = Tensor::from_slice(&[-1.0f32, -1.0]);
        let mut adam = Adam::new(0.1, &log_alpha);
        // Entropy above target on the first, below on the second.
        let entropy = Tensor::from_slice(&[0.0f32, -5.0, 0.0, -5.0]).view([2, 2]);
        assert!(temperature_step(
            &mut log_alpha,
            &mut adam,
            &entropy,
            &target,
            false
        ));
        let (a, b) = (log_alpha.double_value(&[0]), log_alpha.double_value(&[1]));
        assert!(a < -1.0 && b > -1.0, "{a} {b}");
        let nan = Tensor::from_slice(&[f32::NAN, 0.0, 0.0, 0.0]).view([2, 2]);
        assert!(!temperature_step(
            &mut log_alpha,
            &mut adam,
            &nan,
            &target,
            false
        ));
        assert_eq!(log_alpha.double_value(&[0]), a, "unchanged, and not NaN");
    }

    #[test]
    fn temperature_bounds_are_soft_unless_clamped() {
        let target = Tensor::from_slice(&[-3.0f32]);
        let entropy = Tensor::from_slice(&[10.0f32]).view([1, 1]);
        // Below the lower bound, a downward gradient is dropped...
        let mut low = Tensor::from_slice(&[-60.0f32]);
        let mut adam = Adam::new(0.1, &low);
        temperature_step(&mut low, &mut adam, &entropy, &target, false);
        assert_eq!(low.double_value(&[0]), -60.0);
        // ...and a hard clamp brings it back inside.
        temperature_step(&mut low, &mut adam, &entropy, &target, true);
        assert_eq!(low.double_value(&[0]), LOG_ALPHA_MIN);
    }

    #[test]
    fn defaults_true_centres_the_untrained_generator_on_the_defaults() {
        let mut with = domain();
        with.parameters
            .push(ParameterSpace::Sphere { count: 1, dim: 3 });
        let defaults = Parameters(vec![
            SdkTensor::new(vec![2, 1], vec![0.2, 0.9]).unwrap(),
            SdkTensor::new(vec![1, 3], vec![0.5, 0.3, 0.2]).unwrap(),
            SdkTensor::new(vec![1, 3], vec![0.0, 0.6, -0.8]).unwrap(),
        ]);
        with.defaults = Some(defaults.clone());
        let spec = "gc[latent=16, blocks=1, defaults=true, draw=mean]";
        let mut alg = Gc::create(&config::signature().parse(spec).unwrap(), &with, 5).unwrap();
        // Whatever the features, the means are the defaults.
        for generated in alg.generate(&problems(4, 0), 0).unwrap() {
            for (got, want) in generated.0.iter().zip(&defaults.0) {
                for (g, w) in got.data.iter().zip(&want.data) {
                    assert!((g - w).abs() < 1e-5, "{generated:?} vs {defaults:?}");
                }
            }
        }
        // Proposals are samples around them.
        let proposals = alg.propose(&problems(400, 0)).unwrap();
        let mean = |space: usize, i: usize| {
            proposals.iter().map(|p| p.0[space].data[i]).sum::<f32>() / 400.0
        };
        assert!((mean(0, 0) - 0.2).abs() < 0.03 && (mean(0, 1) - 0.9).abs() < 0.03);
        assert!((mean(1, 0) - 0.5).abs() < 0.03 && (mean(1, 2) - 0.2).abs() < 0.03);
        assert!(mean(2, 2) < -0.6, "samples near the default direction");
        let spread = proposals
            .iter()
            .map(|p| (p.0[0].data[0] - 0.2).powi(2))
            .sum::<f32>()
            / 400.0;
        assert!(spread.sqrt() > 0.03, "samples, not the mean: {spread}");

        let err = Gc::create(
            &config::signature().parse("gc[defaults=true]").unwrap(),
            &domain(),
            5,
        )
        .err()
        .unwrap()
        .to_string();
        assert!(
            err.contains("gc[defaults=true] starts from the domain's default parameters, but Toy declares none"),
            "{err}"
        );
    }

    #[test]
    fn a_minimum_above_the_capacity_is_refused() {
        let err = Gc::create(
            &config::signature()
                .parse("gc[min_buffer=10, max_buffer=5]")
                .unwrap(),
            &domain(),
            0,
        )
        .err()
        .unwrap();
        assert!(err.message().contains("would never train"));
    }

    #[test]
    fn log_alpha_sets_the_initial_temperatures_within_the_bounds() {
        let alg = gc("gc[latent=16, blocks=1, log_alpha=-4.5]");
        let values = Vec::<f64>::try_from(alg.log_alpha.to_kind(Kind::Double)).unwrap();
        assert_eq!(
            values,
            vec![-4.5; 3],
            "one per distribution: 2 Betas, 1 Dirichlet"
        );
        let err = Gc::create(
            &config::signature().parse("gc[log_alpha=30]").unwrap(),
            &domain(),
            0,
        )
        .err()
        .unwrap();
        assert!(
            err.message()
                .contains("gc's log_alpha must lie in [-50, 20], got 30"),
            "{err}"
        );
    }
}
