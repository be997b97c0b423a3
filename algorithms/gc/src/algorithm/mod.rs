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
//! The original's bugs (`docs/original/algorithms.md` §3.8) are fixed: a step whose
//! gradient is not finite is
//! skipped (1); the temperature is not updated from a non-finite entropy (2); an
//! optional hard clamp bounds `log_alpha` (3); `min_buffer > max_buffer` is refused
//! (11); the buffer is a ring (10).

mod checkpoint;
mod elites;
mod holdout;
mod measured;
mod train;

use opof_sdk::rand::{rngs::SmallRng, SeedableRng};
use opof_sdk::{
    bail, util::seed, Algorithm, AlgorithmFactory, AlgorithmInfo, Args, Diagnostics, DomainInfo,
    Error, Parameters, Problem, Record, Result, Signature, Tensor as SdkTensor,
};
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor};

use crate::{
    adam::Adam,
    config::{self, Config, Deploy, Preset},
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

/// One critic and its optimizer.
struct Critic {
    net: Net,
    adam: Adam,
}

/// Counters that seed every draw and say where training is.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Counters {
    proposals: u64,
    results: u64,
    steps: u64,
    /// Of the steps, those taken while calls ran ([`Algorithm::idle`]).
    #[serde(default)]
    idle_steps: u64,
    /// Results of calls on held-out problems (`holdout`), kept out of training.
    #[serde(default)]
    held_out: u64,
}

/// What a training call runs ([`Gc::role`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// A sample of the generator.
    Sample,
    /// The critics' pick of the generator's mean and the elites.
    Exploit,
    /// The current challenger.
    Explore,
}

/// Results between two measurements of the critic's error on unseen calls.
const UNSEEN_EVERY: u64 = 8;
/// Weight of the newest measurement in the running mean of that error.
const UNSEEN_WEIGHT: f64 = 0.05;
/// Training steps between two measurements of the generator's spread (and of the
/// judge's prediction).
const SPREAD_EVERY: u64 = 200;
/// Problems, from the replay buffer, the spread is measured on.
const SPREAD_PROBLEMS: usize = 32;

/// The last values of what training reports.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Last {
    critic_ll: f64,
    perf: f64,
    /// The judge's prediction of the generator's samples, with `judge` (NaN without),
    /// measured every [`SPREAD_EVERY`] steps.
    #[serde(default = "nan", deserialize_with = "nan_if_null")]
    judged: f64,
    entropy: f64,
    skipped_steps: u64,
    /// A running mean of the critic's absolute error on results before it trains on
    /// them, in the objective's units (NaN until measured).
    #[serde(default = "nan", deserialize_with = "nan_if_null")]
    unseen_error: f64,
    /// The standard deviation over problems of the generator's mean parameters,
    /// averaged over the parameter values: how much the generator is conditional.
    #[serde(default = "nan", deserialize_with = "nan_if_null")]
    spread: f64,
    /// A running share of the training calls that run the critics' pick in which the
    /// pick is an elite, not the generator's mean (NaN until measured).
    #[serde(default = "nan", deserialize_with = "nan_if_null")]
    elite_share: f64,
}

fn nan() -> f64 {
    f64::NAN
}

/// A float of the header, where JSON writes a NaN (not measured yet) as `null`.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Option::<f64>::deserialize(d).map(|v| v.unwrap_or(f64::NAN))
}

/// The values of `tensors` one after the other: a problem's features or a parameter
/// set flattened, as the critic and the buffer take them.
fn flat_values(tensors: &[opof_sdk::Tensor]) -> Vec<f32> {
    tensors
        .iter()
        .flat_map(|t| t.data.iter().copied())
        .collect()
}

/// One flattened parameter set `row` as the parameters of `spaces`.
fn row_parameters(spaces: &[opof_sdk::ParameterSpace], row: &[f32]) -> Result<Parameters> {
    let mut at = 0;
    let tensors = (spaces.iter())
        .map(|space| {
            let n = space.size();
            at += n;
            SdkTensor::new(space.shape().to_vec(), row[at - n..at].to_vec())
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Parameters(tensors))
}

/// Where challengers are drawn: the whole space, and with `explore_near` above 0 near
/// the elite the last refresh rated best.
struct ChallengerDraw<'a> {
    seed: u64,
    spaces: &'a [opof_sdk::ParameterSpace],
    /// The best-rated elite, flattened (`None` before the first refresh).
    best: Option<&'a [f32]>,
    near: f64,
    radius: f64,
}

impl ChallengerDraw<'_> {
    /// Challenger `n`'s parameters, flattened, drawn from the run's seed and `n`: with
    /// probability `near` (once there is an elite) the best elite's point of the unit
    /// cube moved by a normal step of standard deviation `radius` in every input,
    /// reflected at the cube's faces, as a configurator's local search draws
    /// neighbours of its incumbent; else a uniform point of the whole space.
    fn draw(&self, n: u64) -> Result<Vec<f32>> {
        use opof_sdk::rand::Rng;
        use rand_distr::{Distribution, StandardNormal};
        let mut rng = SmallRng::seed_from_u64(seed::derive(self.seed, "gc/challenger", n));
        // Decided on a stream of its own, so that a uniform challenger is the same
        // draw whatever the share near the best.
        let mut decide = SmallRng::seed_from_u64(seed::derive(self.seed, "gc/challenger-near", n));
        let near = decide.gen::<f64>() < self.near;
        let unit: Vec<f64> = match self.best.filter(|_| near) {
            Some(best) => {
                let centre = row_parameters(self.spaces, best)?.to_unit(self.spaces)?;
                (centre.into_iter())
                    .map(|u| {
                        let z: f64 = StandardNormal.sample(&mut rng);
                        reflect_into_unit(u + self.radius * z)
                    })
                    .collect()
            }
            None => (0..opof_sdk::space::unit_inputs(self.spaces))
                .map(|_| rng.gen::<f64>())
                .collect(),
        };
        Ok(flat_values(&Parameters::from_unit(self.spaces, &unit)?.0))
    }
}

/// `x` folded into `[0, 1]` by reflection at 0 and 1.
fn reflect_into_unit(x: f64) -> f64 {
    let folded = x.rem_euclid(2.0);
    if folded > 1.0 {
        2.0 - folded
    } else {
        folded
    }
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
    generator_adam: Adam,
    /// The moving average of the generator's parameters, with `average`.
    average: Option<Params>,
    /// The elites and what their calls scored (`elites.rs`).
    elites: elites::Elites,
    /// What the answers `generate` can give scored, with `deploy=measured`
    /// (`measured.rs`).
    measured: measured::Measured,
    /// Which problems are held out of training, with `holdout` (`holdout.rs`).
    holdout: holdout::Holdout,
    /// The critics the generator ascends (`critics` of them), then the judge, with
    /// `judge`.
    critics: Vec<Critic>,
    log_alpha: Tensor,
    alpha_adam: Adam,
    target_entropy: Tensor,
    buffer: Replay,
    counters: Counters,
    last: Last,
    preset: Preset,
}

impl AlgorithmFactory for Gc {
    fn signature() -> Signature {
        config::signature(Preset::Default)
    }

    fn create(args: &Args, domain: &DomainInfo, seed: u64) -> Result<Self> {
        Gc::with_preset(args, domain, seed, Preset::Default)
    }
}

impl Gc {
    /// A `Gc` from arguments bound to the signature of `preset`.
    pub fn with_preset(
        args: &Args,
        domain: &DomainInfo,
        seed: u64,
        preset: Preset,
    ) -> Result<Self> {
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
            params.to_device(config.device);
            Ok(Net {
                params,
                encoder,
                trunk,
            })
        };
        let mut generator = net(0, raw)?;
        if config.defaults {
            let start: Vec<f32> = match domain.checked_defaults()? {
                Some(defaults) => heads
                    .iter()
                    .zip(&defaults.0)
                    .flat_map(|(head, values)| head.centred_on(&values.data))
                    .collect(),
                None => heads.iter().flat_map(Head::uniform).collect(),
            };
            generator.trunk.start_at(&mut generator.params, &start)?;
        }
        let critics = (0..config.critics + usize::from(config.judge))
            .map(|_| {
                net(param_len, 2).map(|net| Critic {
                    adam: Adam::new(config.lr, &net.params.flat()),
                    net,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let log_alpha = Tensor::full(
            [targets.len() as i64],
            config.log_alpha,
            (Kind::Float, config.device),
        );
        Ok(Gc {
            spec: args.canonical(),
            generator_adam: Adam::new(config.lr, &generator.params.flat()),
            average: (config.average > 0.0).then(|| generator.params.detached_copy()),
            elites: elites::Elites::default(),
            measured: measured::Measured::default(),
            holdout: holdout::Holdout::default(),
            alpha_adam: Adam::new(config.alpha_lr, &log_alpha),
            target_entropy: Tensor::from_slice(
                &targets.iter().map(|&t| t as f32).collect::<Vec<_>>(),
            )
            .to_device(config.device),
            buffer: Replay::new(
                feature_len,
                param_len,
                config.buffer_rows(feature_len + param_len + 1),
            ),
            log_alpha,
            heads,
            domain: domain.clone(),
            feature_len,
            param_len,
            generator,
            critics,
            config,
            seed,
            worst: domain.objective_range[0],
            counters: Counters::default(),
            last: Last {
                unseen_error: f64::NAN,
                spread: f64::NAN,
                judged: f64::NAN,
                elite_share: f64::NAN,
                ..Last::default()
            },
            preset,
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
        Ok(self.on_device(&data).view([rows, self.feature_len as i64]))
    }

    /// Parameters per space `(B, count, width)` and entropies `(B, K)`; `items` as in
    /// [`Encoder::forward`].
    fn sample(&self, features: &Tensor, items: Option<usize>, draw: Draw) -> (Vec<Tensor>, Tensor) {
        self.sample_with(&self.generator.params, features, items, draw)
    }

    /// [`sample`](Self::sample) with the generator's network on `params`: its own,
    /// or their average.
    fn sample_with(
        &self,
        params: &Params,
        features: &Tensor,
        items: Option<usize>,
        draw: Draw,
    ) -> (Vec<Tensor>, Tensor) {
        let g = &self.generator;
        let raw = g
            .trunk
            .forward(params, &g.encoder.forward(params, features, items));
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

    /// A critic's `(loc, scale)` for flattened parameters `(B, P)`; `items` as in
    /// [`Encoder::forward`].
    fn criticise(
        c: &Net,
        features: &Tensor,
        items: Option<usize>,
        params: &Tensor,
    ) -> (Tensor, Tensor) {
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

    /// One parameter set `set` (P values) for each problem of `like` `(B, P)`.
    fn for_every_problem(&self, set: &[f32], like: &Tensor) -> Tensor {
        self.on_device(set).unsqueeze(0).expand_as(like).copy()
    }

    /// `values` as a tensor on the run's device: one transfer.
    fn on_device(&self, values: &[f32]) -> Tensor {
        Tensor::from_slice(values).to_device(self.config.device)
    }

    /// Sampled tensors (one per space, `(B, ...)`) as one `(B, P)` tensor, the
    /// parameters flattened as the critic and the buffer take them.
    fn flatten(values: &[Tensor], batch: usize) -> Tensor {
        let rows: Vec<Tensor> = values
            .iter()
            .map(|v| v.reshape([batch as i64, -1]))
            .collect();
        Tensor::cat(&rows, 1)
    }

    /// A tensor's values, row after row, in one transfer from the device.
    fn values_of(t: &Tensor) -> Result<Vec<f32>> {
        let on_cpu = t.to_device(tch::Device::Cpu).contiguous();
        Vec::<f32>::try_from(on_cpu.view([-1])).map_err(|e| Error::new(e.to_string()))
    }

    /// Converts flattened parameters `(B, P)` to one `Parameters` per problem, in one
    /// transfer from the device for the whole batch.
    fn to_parameters(&self, flat: &Tensor, batch: usize) -> Result<Vec<Parameters>> {
        let all = Gc::values_of(flat)?;
        let width = self.param_len;
        (0..batch)
            .map(|b| row_parameters(&self.domain.parameters, &all[b * width..(b + 1) * width]))
            .collect()
    }

    /// The generator's parameters that `generate` uses: their average with `average`,
    /// else the current ones.
    fn deployed(&self) -> &Params {
        self.average.as_ref().unwrap_or(&self.generator.params)
    }

    /// Results since the buffer first held `min_buffer`, the one that started training
    /// included (0 before).
    fn trained_on(&self) -> u64 {
        let min = self.config.min_buffer as u64;
        (self.counters.results + 1).saturating_sub(min.min(self.counters.results + 1))
    }

    /// Whether calls race the answers `generate` can give (`measured.rs`).
    fn races(&self) -> bool {
        self.config.deploy == Deploy::Measured || self.config.holdout > 0.0
    }

    /// Whether the problem with these features is held out of training (`holdout.rs`).
    fn held_out(&self, features: &[f32]) -> bool {
        // Without a share, no problem's features are hashed.
        self.config.holdout > 0.0
            && (self.holdout).is_held(
                self.config.holdout,
                holdout::problem_hash(self.seed, features),
            )
    }

    /// The training steps a ratio of `per_result` steps per result comes to so far.
    fn steps_at(&self, per_result: f64) -> u64 {
        (per_result * self.trained_on() as f64 + 1e-9).floor() as u64
    }

    /// The critic's `(mean, scale)` of the objective's standardisation: the buffer's
    /// mean and standard deviation with `normalize`, `(0, 1)` without.
    fn standardisation(&self) -> (f64, f64) {
        if !self.config.normalize {
            return (0.0, 1.0);
        }
        let (mean, std) = self.buffer.objective_stats();
        if !mean.is_finite() {
            return (0.0, 1.0);
        }
        // A buffer of equal objectives has no spread: any scale serves.
        (mean, if std > 1e-12 { std } else { 1.0 })
    }

    /// Updates the running mean of the critic's error on `records` before it trains
    /// on them (every [`UNSEEN_EVERY`]th result, once training has started).
    fn measure_unseen(&mut self, features: &[f32], params: &[f32], objective: f64) {
        if self.counters.steps == 0 || !self.counters.results.is_multiple_of(UNSEEN_EVERY) {
            return;
        }
        let _guard = tch::no_grad_guard();
        let f = self.on_device(features).view([1, -1]);
        let p = self.on_device(params).view([1, -1]);
        let predicted = (self.critics.iter())
            .map(|c| Gc::criticise(&c.net, &f, None, &p).0.double_value(&[0]))
            .sum::<f64>()
            / self.critics.len() as f64;
        let (mean, scale) = self.standardisation();
        let error = (predicted * scale + mean - objective).abs();
        self.last.unseen_error = if self.last.unseen_error.is_finite() {
            self.last.unseen_error + UNSEEN_WEIGHT * (error - self.last.unseen_error)
        } else {
            error
        };
    }

    /// `objective` less the critics' (lowest) prediction for a problem's `features` and
    /// `params`, standardised: what a call tells about the critics' error on its set.
    fn residual(&self, features: &[f32], params: &[f32], objective: f64) -> f64 {
        let _guard = tch::no_grad_guard();
        let f = self.on_device(features).view([1, -1]);
        let p = self.on_device(params).view([1, 1, -1]);
        let predicted = self.rate(&f, None, &p).double_value(&[0, 0]);
        let (mean, scale) = self.standardisation();
        (objective - mean) / scale - predicted
    }

    /// Measures the generator's spread over problems of the buffer, after the first
    /// step and every [`SPREAD_EVERY`] steps.
    fn measure_spread(&mut self) {
        // After the first step, then every SPREAD_EVERY.
        if !(self.counters.steps - 1).is_multiple_of(SPREAD_EVERY) || self.buffer.is_empty() {
            return;
        }
        let _guard = tch::no_grad_guard();
        let mut rng = SmallRng::seed_from_u64(seed::derive(self.seed, "gc/spread", 0));
        let features = self
            .buffer
            .sample_features(SPREAD_PROBLEMS, self.feature_len, &mut rng);
        let features = self
            .on_device(&features)
            .view([SPREAD_PROBLEMS as i64, self.feature_len as i64]);
        let (values, _) = self.sample_with(self.deployed(), &features, None, Draw::Mean);
        let spread = Gc::flatten(&values, SPREAD_PROBLEMS)
            .std_dim([0].as_slice(), false, false)
            .mean(Kind::Float);
        self.last.spread = spread.double_value(&[]);
    }

    /// What training call `k` (counting from 0) runs: `explore` of the calls a
    /// challenger, `exploit` the critics' pick, the others a sample of the generator,
    /// spread evenly (by the golden ratio's sequence).
    fn role(&self, k: u64) -> Role {
        let u = ((k + 1) as f64 * 0.618_033_988_749_894_8).fract();
        if u < self.config.explore {
            Role::Explore
        } else if u < self.config.explore + self.config.exploit {
            Role::Exploit
        } else {
            Role::Sample
        }
    }

    /// The critics the generator ascends.
    fn ascended(&self) -> &[Critic] {
        &self.critics[..self.config.critics]
    }

    /// The judge, with `judge`: the critic after those the generator ascends.
    fn judge(&self) -> Option<&Critic> {
        self.critics.get(self.config.critics)
    }

    /// The critics that rate the generator's output against the elites: the judge
    /// where there is one, else the critics the generator ascends.
    fn raters(&self) -> &[Critic] {
        self.judge()
            .map_or_else(|| self.ascended(), std::slice::from_ref)
    }

    /// One training step, with the measurements and the refreshes that follow steps.
    fn step(&mut self) {
        self.train_step();
        self.measure_spread();
        self.refresh_elites();
    }

    fn diagnostics(&self) -> Diagnostics {
        let mut d = vec![
            ("buffer".to_string(), self.buffer.len() as f64),
            ("steps".to_string(), self.counters.steps as f64),
            ("recent_objective".to_string(), self.buffer.recent_mean(100)),
        ];
        if self.counters.steps > 0 {
            d.extend([
                (
                    "steps_per_result".to_string(),
                    self.counters.steps as f64 / self.trained_on().max(1) as f64,
                ),
                ("idle_steps".to_string(), self.counters.idle_steps as f64),
                ("critic_log_likelihood".to_string(), self.last.critic_ll),
                ("critic_error_unseen".to_string(), self.last.unseen_error),
                ("objective_std".to_string(), self.buffer.objective_stats().1),
                ("predicted_objective".to_string(), self.last.perf),
                ("entropy".to_string(), self.last.entropy),
                ("spread".to_string(), self.last.spread),
                (
                    "log_alpha".to_string(),
                    self.log_alpha.mean(Kind::Float).double_value(&[]),
                ),
                ("skipped_steps".to_string(), self.last.skipped_steps as f64),
            ]);
            if self.config.judge {
                d.push(("judged_objective".to_string(), self.last.judged));
            }
            if self.config.elites > 0 {
                d.push(("elites".to_string(), self.elites.len() as f64));
                let challengers = self.elites.challengers as f64;
                d.push(("challengers".to_string(), challengers));
            }
            if self.config.debias {
                d.push(("race_prior".to_string(), self.race_prior()));
                let generator = self.generator_correction();
                d.push(("generator_correction".to_string(), generator));
            }
            if self.config.holdout > 0.0 {
                d.push(("held_out".to_string(), self.counters.held_out as f64));
            }
            if self.races() {
                if let Some((answer, mean)) = self.measured.best(&self.elites.sets, self.param_len)
                {
                    let which = match answer {
                        measured::Answer::Generator => 0.0,
                        measured::Answer::Pick => 1.0,
                        measured::Answer::Elite(_) => 2.0,
                    };
                    d.push(("deployed".to_string(), which));
                    d.push(("deployed_objective".to_string(), mean));
                }
            }
            if self.last.elite_share.is_finite() {
                d.push(("elite_share".to_string(), self.last.elite_share));
            }
        }
        d
    }
}

impl Algorithm for Gc {
    fn info(&self) -> AlgorithmInfo {
        AlgorithmInfo {
            spec: self.spec.clone(),
            description: config::signature(self.preset).doc,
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
        let first = self.counters.proposals;
        self.counters.proposals += problems.len() as u64;
        let n = problems.len();
        let features = self.features(problems.iter())?;
        let (values, _) = self.sample(&features, None, Draw::Sample);
        let mut proposed = Gc::flatten(&values, n);
        let roles: Vec<Role> = (0..n as u64).map(|i| self.role(first + i)).collect();
        let exploit: Vec<bool> = roles.iter().map(|r| *r == Role::Exploit).collect();
        // The calls that race the answers `generate` can give: with `holdout`, those on
        // held-out problems; otherwise, with `deploy=measured`, the exploit calls once
        // there are elites. The other exploit calls run the critics' pick.
        let race: Vec<bool> = if self.config.holdout > 0.0 {
            let (seed, share) = (self.seed, self.config.holdout);
            (problems.iter())
                .map(|p| {
                    let hash = holdout::problem_hash(seed, &flat_values(&p.features));
                    self.holdout.assign(share, hash)
                })
                .collect()
        } else if self.config.deploy == Deploy::Measured && !self.elites.is_empty() {
            exploit.clone()
        } else {
            vec![false; n]
        };
        let pick: Vec<bool> = (exploit.iter().zip(&race))
            .map(|(&e, &r)| e && !r && !self.elites.is_empty())
            .collect();
        let mut answers = Vec::new();
        if race.contains(&true) {
            let (proposed_rows, turns) = self.measure_answers(&features, &proposed, &race)?;
            proposed = proposed_rows;
            answers = turns;
        }
        if pick.contains(&true) {
            let (picked, is_elite) = match self.defaults_to_race() {
                Some(defaults) => (
                    self.for_every_problem(&defaults, &proposed),
                    Tensor::ones([n as i64], (Kind::Bool, self.config.device)),
                ),
                None => {
                    let (means, _) = self.sample(&features, None, Draw::Mean);
                    self.pick(&features, &Gc::flatten(&means, n))
                }
            };
            let mask = Tensor::from_slice(&pick).to_device(self.config.device);
            proposed = picked.where_self(&mask.view([n as i64, 1]), &proposed);
            let chose =
                Vec::<i64>::try_from(is_elite.to_kind(Kind::Int64).to_device(tch::Device::Cpu))
                    .map_err(|e| Error::new(e.to_string()))?;
            for (_, elite) in pick.iter().zip(chose).filter(|(e, _)| **e) {
                let x = elite as f64;
                let s = &mut self.last.elite_share;
                *s = if s.is_finite() {
                    *s + 0.02 * (x - *s)
                } else {
                    x
                };
            }
        }
        let challenged = |i: usize| roles[i] == Role::Explore && !race[i];
        if (0..n).any(challenged) {
            let mut rows = Gc::values_of(&proposed)?;
            let p = self.param_len;
            let best = self.elites.best().map(<[f32]>::to_vec);
            let challengers = ChallengerDraw {
                seed: self.seed,
                spaces: &self.domain.parameters,
                best: best.as_deref(),
                near: self.config.explore_near,
                radius: self.config.explore_radius,
            };
            for i in (0..n).filter(|&i| challenged(i)) {
                let draw = |n| challengers.draw(n);
                let set = self.elites.challenge(self.config.explore_calls, draw)?;
                rows[i * p..(i + 1) * p].copy_from_slice(&set);
            }
            proposed = self.on_device(&rows).view([n as i64, p as i64]);
        }
        let parameters = self.to_parameters(&proposed, n)?;
        for (i, answer) in answers {
            self.measured
                .hand_out(flat_values(&parameters[i].0), answer);
        }
        Ok(parameters)
    }

    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics> {
        for record in records {
            let features = flat_values(&record.problem.features);
            let params = flat_values(&record.parameters.0);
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
            self.measure_unseen(&features, &params, objective);
            // With `holdout`, a held-out problem's result is for the race alone, and the
            // race counts nothing else (a training call may run the same set as a
            // raced elite).
            let held = self.held_out(&features);
            if held || self.config.holdout == 0.0 {
                self.measured.count(&params, objective);
            }
            if held {
                self.counters.held_out += 1;
                continue;
            }
            // The elites' and challengers' calls, and with `debias` the generator's,
            // against a critic that has trained (before that, its predictions say
            // nothing).
            if self.config.race && self.counters.steps > 0 {
                let tracked = self.elites.tracks(&params);
                if tracked || self.config.debias {
                    let residual = self.residual(&features, &params, objective);
                    if tracked {
                        self.elites.count(&params, residual);
                    } else {
                        self.elites.count_generator(residual);
                    }
                }
            }
            self.buffer.push(&features, &params, objective as f32);
            self.counters.results += 1;
            // At least `updates` steps per result; those taken while calls ran count.
            let due = self.steps_at(self.config.updates);
            while self.counters.steps < due {
                self.step();
            }
        }
        Ok(self.diagnostics())
    }

    fn idle(&mut self) -> Result<bool> {
        if self.counters.steps >= self.steps_at(self.config.max_updates) {
            return Ok(false);
        }
        self.counters.idle_steps += 1;
        self.step();
        Ok(true)
    }

    fn generate(&self, problems: &[Problem], seed: u64) -> Result<Vec<Parameters>> {
        let _guard = tch::no_grad_guard();
        let _rng = rng::seeded(seed::derive(seed, "gc/generate", 0));
        let mut out = Vec::with_capacity(problems.len());
        for chunk in problems.chunks(GENERATE_CHUNK) {
            let features = self.features(chunk.iter())?;
            let (values, _) = self.sample_with(self.deployed(), &features, None, self.config.draw);
            let generated = Gc::flatten(&values, chunk.len());
            let deployed = match self.config.deploy {
                Deploy::Pick => self.pick(&features, &generated).0,
                Deploy::Elite => match self.elites.best() {
                    Some(best) => self.for_every_problem(best, &generated),
                    None => generated,
                },
                Deploy::Generator => generated,
                Deploy::Measured => match self.measured.best(&self.elites.sets, self.param_len) {
                    Some((measured::Answer::Generator, _)) => generated,
                    Some((measured::Answer::Elite(set), _)) => {
                        self.for_every_problem(&set, &generated)
                    }
                    Some((measured::Answer::Pick, _)) | None => self.pick(&features, &generated).0,
                },
            };
            out.extend(self.to_parameters(&deployed, chunk.len())?);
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

/// `gc_paper[...]`: [`Gc`] with the OPOF paper's configuration as its defaults (the
/// paper's width, learning rate and warm-up, one step per result, no warm start, the
/// raw objectives), for comparisons with the original.
pub struct GcPaper(Gc);

impl AlgorithmFactory for GcPaper {
    fn signature() -> Signature {
        config::signature(Preset::Paper)
    }

    fn create(args: &Args, domain: &DomainInfo, seed: u64) -> Result<Self> {
        Gc::with_preset(args, domain, seed, Preset::Paper).map(GcPaper)
    }
}

impl Algorithm for GcPaper {
    fn info(&self) -> AlgorithmInfo {
        self.0.info()
    }

    fn propose(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        self.0.propose(problems)
    }

    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics> {
        self.0.observe(records)
    }

    fn idle(&mut self) -> Result<bool> {
        self.0.idle()
    }

    fn generate(&self, problems: &[Problem], seed: u64) -> Result<Vec<Parameters>> {
        self.0.generate(problems, seed)
    }

    fn save(&self) -> Result<Vec<u8>> {
        self.0.save()
    }

    fn load(&mut self, state: &[u8]) -> Result<()> {
        self.0.load(state)
    }
}
