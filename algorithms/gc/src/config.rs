//! The spec of `gc[...]` and `gc_paper[...]`: every hyperparameter of
//! `docs/original/algorithms.md` §3.1, with this project's defaults for small budgets
//! (`gc`) or the original's (`gc_paper`).

use opof_sdk::{bail, Args, Result, Signature, Value};

use crate::{heads::Draw, network::Shape};

/// The soft bounds of `log_alpha` (the original's), hard with `alpha_clamp`.
pub const LOG_ALPHA_MIN: f64 = -50.0;
/// See [`LOG_ALPHA_MIN`].
pub const LOG_ALPHA_MAX: f64 = 20.0;

/// GC's hyperparameters.
#[derive(Clone, Debug)]
pub struct Config {
    /// Both networks' sizes.
    pub shape: Shape,
    /// Adam learning rate of both networks.
    pub lr: f64,
    /// Adam learning rate of the temperatures.
    pub alpha_lr: f64,
    /// Replay samples per training step.
    pub replay_batch: usize,
    /// No training until the buffer holds this many results.
    pub min_buffer: usize,
    /// Buffer capacity in rows.
    pub max_buffer: usize,
    /// Buffer memory at most, in MiB (`None`: no cap).
    pub buffer_mib: Option<usize>,
    /// Training steps per planner result once the buffer is warm, at least
    /// (update-to-data ratio), taken as results arrive.
    pub updates: f64,
    /// Training steps per planner result at most: the steps beyond `updates` are taken
    /// while planner calls run and the learner would otherwise wait.
    pub max_updates: f64,
    /// libtorch intra-op threads.
    pub threads: usize,
    /// Width of the embedding of a `Set` feature.
    pub set_width: usize,
    /// Items of each `Set` feature a training step encodes, drawn afresh per step
    /// (`None`: all of them, the original's).
    pub set_items: Option<usize>,
    /// How `generate` draws parameters.
    pub draw: Draw,
    /// What `generate` gives each problem, with elites.
    pub deploy: Deploy,
    /// Whether checkpoints hold the replay buffer (needed for an exact resume).
    pub save_buffer: bool,
    /// Clamp `log_alpha` to [−50, 20] after each step (the original's bounds are soft).
    pub alpha_clamp: bool,
    /// The initial `log_alpha` of every distribution (the original's −1).
    pub log_alpha: f64,
    /// Start the generator's distributions centred on the domain's default parameters
    /// where it declares them and uniform elsewhere, for every problem (OPOF starts
    /// them anywhere).
    pub defaults: bool,
    /// Train the critic on objectives standardised by the replay buffer's mean and
    /// standard deviation (OPOF fits the raw objectives).
    pub normalize: bool,
    /// The power of the predicted variance that weights each result's term of the
    /// critics' likelihood (β-NLL; 0: the plain likelihood, the original's). Above 0 the
    /// mean is fitted where the objective is noisy as well as where it is not, instead
    /// of being given up there for a larger predicted variance.
    pub nll_beta: f64,
    /// Critics trained side by side on the same batches from their own random starts;
    /// the generator ascends the lowest of their predictions (pessimism against a
    /// critic's upward errors, which the generator would otherwise seek out).
    pub critics: usize,
    /// A further critic, trained on the same batches, that the generator never
    /// ascends: where it is on, it alone rates the generator's output against the
    /// elites (the pick, the elites' refresh, the race's residuals), so the generator's
    /// output is not rated by the critics whose upward errors it sought out.
    pub judge: bool,
    /// The weight an exponential moving average of the generator's parameters keeps at
    /// each step; `generate` (evaluations, deployment) uses the average where it is
    /// above 0, proposals the current generator.
    pub average: f64,
    /// Tried parameter sets kept as elites, offered beside the generator's output for
    /// every problem (0: none, the original's).
    pub elites: usize,
    /// How far the pick between the generator's output and the elites trusts the
    /// raters' prediction for each problem: 1 rates every candidate on that problem
    /// alone, 0 over the newest problems of the buffer (what a candidate scores on
    /// problems in general), and values between weigh the two.
    pub pick_trust: f64,
    /// The share of training calls that run the critics' pick of the generator's mean
    /// and the elites instead of a sample of the generator.
    pub exploit: f64,
    /// Whether an elite's rating moves by its calls' residuals against the critics.
    pub race: bool,
    /// With the race, whether a set's rating starts from the critics' measured
    /// optimism (the mean residual of the elites' first calls) instead of none, and
    /// the generator's output is moved by its own calls' residuals.
    pub debias: bool,
    /// Whether the planner's defaults (where the domain declares them) stay among the
    /// elites whatever the critics rate higher; with the race, the pick runs them on
    /// its first calls, then weighs them as any elite.
    pub keep_defaults: bool,
    /// The share of training calls that run challengers, uniform parameter sets raced
    /// for the elites.
    pub explore: f64,
    /// Calls a challenger runs on.
    pub explore_calls: u64,
    /// The share of challengers drawn near the elite rated best instead of uniformly.
    pub explore_near: f64,
    /// The standard deviation, in the unit cube of the parameters, of the step from
    /// the best elite to a challenger drawn near it.
    pub explore_radius: f64,
    /// The share of problems held out of training: their calls race the answers
    /// `generate` can give, and their results reach only the race's tallies.
    pub holdout: f64,
    /// Where the tensors live.
    pub device: tch::Device,
}

/// Which defaults a signature carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// `gc`: the defaults for small budgets on one machine, the same for every domain.
    Default,
    /// `gc_paper`: the OPOF paper's configuration, every value the original's.
    Paper,
}

impl Preset {
    /// The algorithm name of the preset.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Default => "gc",
            Preset::Paper => "gc_paper",
        }
    }
}

/// The signature of `gc[...]` or `gc_paper[...]`: the same parameters, each with its
/// preset's default.
pub fn signature(preset: Preset) -> Signature {
    let paper = preset == Preset::Paper;
    let pick = |ours: Value, original: Value| if paper { original } else { ours };
    let doc = if paper {
        "Generator-Critic with the OPOF paper's configuration (latent 512, one step per result, no warm start)"
    } else {
        "Generator-Critic: a conditional generator trained through a learned critic"
    };
    Signature::new(preset.name(), doc)
        .optional(
            "latent",
            pick(Value::Int(128), Value::Int(512)),
            "width of the hidden layers of both networks",
        )
        .optional("blocks", Value::Int(4), "residual blocks per network")
        .optional(
            "block_size",
            Value::Int(2),
            "linear layers per residual block",
        )
        .optional(
            "lr",
            pick(Value::Float(3e-4), Value::Float(1e-4)),
            "Adam learning rate of both networks",
        )
        .optional(
            "alpha_lr",
            Value::None,
            "Adam learning rate of the temperatures (3·lr)",
        )
        .optional(
            "replay_batch",
            Value::Int(64),
            "replay samples per training step",
        )
        .alias("batch")
        .optional(
            "min_buffer",
            pick(Value::Int(100), Value::Int(1000)),
            "results before the first training step",
        )
        .optional("max_buffer", Value::Int(100_000), "replay buffer capacity")
        .optional(
            "buffer_mib",
            pick(Value::Int(2048), Value::Int(0)),
            "replay buffer memory at most, MiB, lowering max_buffer for large rows (0: no cap)",
        )
        .optional(
            "updates",
            Value::Float(1.0),
            "training steps per planner result at least",
        )
        .optional(
            "max_updates",
            pick(Value::Float(8.0), Value::Float(1.0)),
            "training steps per planner result at most, the extra ones while calls run",
        )
        .optional("threads", Value::Int(1), "libtorch intra-op threads")
        .optional(
            "device",
            Value::Str("cpu".into()),
            "where the networks train: cpu, cuda or cuda:N",
        )
        .optional(
            "set_width",
            Value::Int(64),
            "embedding width of a set feature",
        )
        .optional(
            "set_items",
            pick(Value::Int(64), Value::Int(0)),
            "items of each set feature a training step encodes (0: all)",
        )
        .optional(
            "draw",
            pick(Value::Str("mean".into()), Value::Str("sample".into())),
            "what generate returns: sample or mean",
        )
        .optional(
            "deploy",
            Value::Str("pick".into()),
            "what generate gives with elites: pick (per problem, the critics' best of the generator's output and the elites), elite (the best-rated elite for every problem), generator, or measured (the best of those three on the exploit calls, which run each in turn)",
        )
        .optional(
            "save_buffer",
            Value::Bool(true),
            "keep the replay buffer in checkpoints",
        )
        .optional(
            "alpha_clamp",
            Value::Bool(false),
            "hard-clamp log_alpha to [-50, 20]",
        )
        .optional(
            "log_alpha",
            pick(Value::Float(-5.0), Value::Float(-1.0)),
            "initial log temperature of every entropy bonus",
        )
        .optional(
            "defaults",
            pick(Value::Bool(true), Value::Bool(false)),
            "start at the domain's default parameters where it declares them, uniform elsewhere",
        )
        .optional(
            "average",
            pick(Value::Float(0.995), Value::Float(0.0)),
            "evaluate a moving average of the generator's weights, keeping this much each step (0: off)",
        )
        .optional(
            "nll_beta",
            Value::Float(0.0),
            "weight each result of the critics' likelihood by its predicted variance to this power (beta-NLL; 0: the plain likelihood)",
        )
        .optional(
            "critics",
            Value::Int(1),
            "critics trained side by side; the generator ascends their lowest prediction",
        )
        .optional(
            "judge",
            pick(Value::Bool(true), Value::Bool(false)),
            "a further critic the generator does not ascend, which rates its output against the elites",
        )
        .optional(
            "elites",
            pick(Value::Int(8), Value::Int(0)),
            "tried parameter sets the critics rate best over problems, offered beside the generator's output (0: none)",
        )
        .optional(
            "pick_trust",
            Value::Float(1.0),
            "how far the pick trusts the raters' prediction for each problem: 1 that alone, 0 their mean over the newest problems",
        )
        .optional(
            "exploit",
            pick(Value::Float(0.5), Value::Float(0.0)),
            "share of training calls that run the critics' pick of the generator's mean and the elites",
        )
        .optional(
            "race",
            pick(Value::Bool(true), Value::Bool(false)),
            "move an elite's rating by its calls' residuals against the critics' predictions",
        )
        .optional(
            "debias",
            Value::Bool(false),
            "with race: start a set's rating from the critics' measured optimism about sets new to the picks, and move the generator's output by its calls' residuals",
        )
        .optional(
            "keep_defaults",
            Value::Bool(false),
            "keep the planner's defaults (where the domain declares them) among the elites, whatever the critics rate higher; with race, the pick runs them on its first 10 calls",
        )
        .optional(
            "explore",
            Value::Float(0.0),
            "share of training calls that race uniform parameter sets (challengers) for the elites",
        )
        .optional(
            "explore_calls",
            Value::Int(10),
            "calls each challenger runs on",
        )
        .optional(
            "explore_near",
            Value::Float(0.0),
            "share of challengers drawn near the elite rated best (a configurator's local search) instead of uniformly",
        )
        .optional(
            "explore_radius",
            Value::Float(0.1),
            "standard deviation, in the unit cube, of a near challenger's step from the best elite",
        )
        .optional(
            "holdout",
            Value::Float(0.0),
            "share of problems held out of training, whose calls race the answers generate can give (with deploy=measured, what it gives is what they measured best)",
        )
        .optional(
            "normalize",
            pick(Value::Bool(true), Value::Bool(false)),
            "train the critic on objectives standardised by the replay buffer's",
        )
}

/// What `generate` gives each problem when GC keeps elites.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Deploy {
    /// The critics' best, for that problem, of the generator's output and the elites.
    Pick,
    /// The elite rated best over problems (the critics' rating moved by the race),
    /// for every problem: one set, as an algorithm configurator's incumbent.
    Elite,
    /// The generator's output alone.
    Generator,
    /// Whichever of the generator's output, the pick and the elites scored best on the
    /// training calls that ran each in turn: the exploit calls, or with `holdout` the
    /// calls on held-out problems (`algorithm/measured.rs`).
    Measured,
}

impl Config {
    /// The buffer's capacity in rows of `row_values` floats: `max_buffer`, lowered to
    /// what `buffer_mib` holds (at least `min_buffer`, so training can start).
    pub fn buffer_rows(&self, row_values: usize) -> usize {
        match self.buffer_mib {
            None => self.max_buffer,
            Some(mib) => {
                let fits = (mib << 20) / (4 * row_values.max(1));
                self.max_buffer.min(fits.max(self.min_buffer))
            }
        }
    }

    /// Reads and checks the arguments.
    pub fn from_args(args: &Args) -> Result<Config> {
        let lr: f64 = args.get("lr")?;
        let positive = |name: &str, v: usize| -> Result<usize> {
            if v == 0 {
                bail!("gc needs {name} >= 1");
            }
            Ok(v)
        };
        let config = Config {
            shape: Shape {
                latent: positive("latent", args.get("latent")?)?,
                blocks: args.get("blocks")?,
                block_size: positive("block_size", args.get("block_size")?)?,
            },
            lr,
            alpha_lr: args.get::<Option<f64>>("alpha_lr")?.unwrap_or(3.0 * lr),
            replay_batch: positive("replay_batch", args.get("replay_batch")?)?,
            min_buffer: positive("min_buffer", args.get("min_buffer")?)?,
            max_buffer: positive("max_buffer", args.get("max_buffer")?)?,
            buffer_mib: match args.get::<usize>("buffer_mib")? {
                0 => None,
                mib => Some(mib),
            },
            updates: args.get("updates")?,
            max_updates: args.get("max_updates")?,
            threads: positive("threads", args.get("threads")?)?,
            set_width: positive("set_width", args.get("set_width")?)?,
            set_items: match args.get::<usize>("set_items")? {
                0 => None,
                k => Some(k),
            },
            draw: match args.get::<String>("draw")?.as_str() {
                "sample" => Draw::Sample,
                "mean" => Draw::Mean,
                other => bail!("gc's draw must be sample or mean, got {other}"),
            },
            deploy: match args.get::<String>("deploy")?.as_str() {
                "pick" => Deploy::Pick,
                "elite" => Deploy::Elite,
                "generator" => Deploy::Generator,
                "measured" => Deploy::Measured,
                other => {
                    bail!("gc's deploy must be pick, elite, generator or measured, got {other}")
                }
            },
            save_buffer: args.get("save_buffer")?,
            alpha_clamp: args.get("alpha_clamp")?,
            log_alpha: args.get("log_alpha")?,
            defaults: args.get("defaults")?,
            normalize: args.get("normalize")?,
            nll_beta: args.get("nll_beta")?,
            critics: positive("critics", args.get("critics")?)?,
            judge: args.get("judge")?,
            average: args.get("average")?,
            elites: args.get("elites")?,
            pick_trust: args.get("pick_trust")?,
            exploit: args.get("exploit")?,
            race: args.get("race")?,
            debias: args.get("debias")?,
            keep_defaults: args.get("keep_defaults")?,
            explore: args.get("explore")?,
            explore_calls: positive("explore_calls", args.get("explore_calls")?)? as u64,
            explore_near: args.get("explore_near")?,
            explore_radius: args.get("explore_radius")?,
            holdout: args.get("holdout")?,
            device: crate::device::parse(&args.get::<String>("device")?)?,
        };
        if !(0.0..1.0).contains(&config.average) {
            bail!("gc's average must lie in [0, 1), got {}", config.average);
        }
        if !(0.0..=1.0).contains(&config.exploit)
            || !(0.0..=1.0).contains(&config.explore)
            || config.exploit + config.explore > 1.0
        {
            bail!(
                "gc's exploit ({}) and explore ({}) are shares of the training calls: each in [0, 1], together at most 1",
                config.exploit,
                config.explore
            );
        }
        let near_share = (0.0..=1.0).contains(&config.explore_near);
        let radius = config.explore_radius > 0.0 && config.explore_radius.is_finite();
        if !(near_share && radius) {
            bail!(
                "gc's explore_near is a share of the challengers, in [0, 1], and explore_radius a positive step in the unit cube; got {} and {}",
                config.explore_near,
                config.explore_radius
            );
        }
        if !(0.0..1.0).contains(&config.holdout) {
            bail!(
                "gc's holdout is the share of problems held out of training: it must lie in [0, 1), got {}",
                config.holdout
            );
        }
        if config.debias && !config.race {
            bail!("gc's debias corrects the race's ratings: give it with race=true");
        }
        if !(0.0..=1.0).contains(&config.pick_trust) {
            bail!(
                "gc's pick_trust must lie in [0, 1] (1: the rating on each problem alone, 0: over the newest problems), got {}",
                config.pick_trust
            );
        }
        if !(0.0..=1.0).contains(&config.nll_beta) {
            bail!(
                "gc's nll_beta must lie in [0, 1] (0: the plain likelihood, 1: the mean fitted as by least squares), got {}",
                config.nll_beta
            );
        }
        if !(lr > 0.0 && config.alpha_lr > 0.0) {
            bail!("gc needs positive learning rates");
        }
        if !(LOG_ALPHA_MIN..=LOG_ALPHA_MAX).contains(&config.log_alpha) {
            bail!(
                "gc's log_alpha must lie in [{LOG_ALPHA_MIN}, {LOG_ALPHA_MAX}], got {}",
                config.log_alpha
            );
        }
        if !(config.updates >= 0.0 && config.updates.is_finite()) {
            bail!("gc needs updates >= 0, got {}", config.updates);
        }
        if !(config.max_updates >= config.updates && config.max_updates.is_finite()) {
            bail!(
                "gc needs max_updates >= updates ({}), got {}",
                config.updates,
                config.max_updates
            );
        }
        // Quirk 11 of the original: a minimum above the capacity never trains.
        if config.min_buffer > config.max_buffer {
            bail!(
                "gc's min_buffer ({}) exceeds max_buffer ({}): it would never train",
                config.min_buffer,
                config.max_buffer
            );
        }
        Ok(config)
    }
}
