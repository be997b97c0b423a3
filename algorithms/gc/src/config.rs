//! The spec of `gc[...]`: every hyperparameter of `docs/original/algorithms.md` §3.1,
//! with the original's defaults.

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
    /// Buffer capacity.
    pub max_buffer: usize,
    /// Training steps per planner result once the buffer is warm (update-to-data ratio).
    pub updates: f64,
    /// libtorch intra-op threads.
    pub threads: usize,
    /// Width of the embedding of a `Set` feature.
    pub set_width: usize,
    /// Items of each `Set` feature a training step encodes, drawn afresh per step
    /// (`None`: all of them, the original's).
    pub set_items: Option<usize>,
    /// How `generate` draws parameters.
    pub draw: Draw,
    /// Whether checkpoints hold the replay buffer (needed for an exact resume).
    pub save_buffer: bool,
    /// Clamp `log_alpha` to [−50, 20] after each step (the original's bounds are soft).
    pub alpha_clamp: bool,
    /// The initial `log_alpha` of every distribution (the original's −1).
    pub log_alpha: f64,
    /// Start the generator's distributions centred on the domain's default parameters,
    /// for every problem (OPOF starts them anywhere).
    pub defaults: bool,
}

/// `gc[...]`'s signature.
pub fn signature() -> Signature {
    Signature::new(
        "gc",
        "Generator-Critic: a conditional generator trained through a learned critic",
    )
    .optional(
        "latent",
        Value::Int(512),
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
        Value::Float(1e-4),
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
        Value::Int(1000),
        "results before the first training step",
    )
    .optional("max_buffer", Value::Int(100_000), "replay buffer capacity")
    .optional(
        "updates",
        Value::Float(1.0),
        "training steps per planner result",
    )
    .optional("threads", Value::Int(1), "libtorch intra-op threads")
    .optional(
        "set_width",
        Value::Int(64),
        "embedding width of a set feature",
    )
    .optional(
        "set_items",
        Value::Int(0),
        "items of each set feature a training step encodes (0: all)",
    )
    .optional(
        "draw",
        Value::Str("sample".into()),
        "what generate returns: sample or mean",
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
        Value::Float(-1.0),
        "initial log temperature of every entropy bonus",
    )
    .optional(
        "defaults",
        Value::Bool(false),
        "start the generator centred on the domain's default parameters",
    )
}

impl Config {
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
            updates: args.get("updates")?,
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
            save_buffer: args.get("save_buffer")?,
            alpha_clamp: args.get("alpha_clamp")?,
            log_alpha: args.get("log_alpha")?,
            defaults: args.get("defaults")?,
        };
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
