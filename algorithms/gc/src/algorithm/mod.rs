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
mod tests;
