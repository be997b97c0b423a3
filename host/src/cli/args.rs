//! The command line's arguments, as clap reads them: every command and flag, with the
//! help text `opof-host --help` prints.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use opof_sdk::Result;

use crate::{broker::BrokerSettings, commands};

/// opof-rs: learn planner parameters from black-box planner calls.
#[derive(Parser, Debug)]
#[command(
    name = "opof-host",
    version,
    subcommand_negates_reqs = true,
    arg_required_else_help = true
)]
pub struct Cli {
    /// Extra directory to search for plugin libraries (repeatable; searched before
    /// OPOF_PLUGIN_PATH and the executable's directory).
    #[arg(long = "plugin-dir", value_name = "DIR", global = true)]
    pub(super) plugin_dirs: Vec<PathBuf>,

    /// The plugin registry [default: OPOF_REGISTRY, or opof-rs/registry in the user's
    /// data directory].
    #[arg(long, value_name = "DIR", global = true)]
    pub(super) registry: Option<PathBuf>,

    /// No progress bars.
    #[arg(long, short, global = true)]
    pub(super) quiet: bool,

    #[command(subcommand)]
    pub(super) command: Option<Command>,

    /// With no command: train (the flags of `opof-host train`).
    #[command(flatten)]
    pub(super) train: TrainArgs,
}

#[derive(Subcommand, Debug)]
pub(super) enum Command {
    /// List every domain and algorithm found, with signatures and libraries.
    List {
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Plan with uniform random (or the domain's default) parameters: throughput and
    /// objective statistics.
    Probe {
        /// The domain: Name[args], a library path, or path:Name[args].
        #[arg(long)]
        domain: String,
        /// Plan with the domain's default parameters instead of uniform random ones.
        #[arg(long)]
        defaults: bool,
        /// Planner calls.
        #[arg(long, default_value_t = 10_000)]
        calls: u64,
        /// Worker threads [default: OPOF_CONCURRENCY or the number of CPUs].
        #[arg(long)]
        workers: Option<usize>,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[command(flatten)]
        isolate: IsolateArgs,
        #[command(flatten)]
        broker: BrokerArgs,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Train an algorithm on a domain.
    Train(TrainArgs),
    /// Continue a run from its newest checkpoint.
    Resume {
        /// The run directory.
        dir: PathBuf,
        /// Total planner calls to reach [default: the run's budget].
        #[arg(long)]
        calls: Option<u64>,
        /// Total minutes of wall time over every session of the run [default: the
        /// run's limit, if it has one].
        #[arg(long)]
        minutes: Option<f64>,
        /// For a brokered run: the broker's password, if it has one
        /// [default: OPOF_BROKER_PASSWORD].
        #[arg(long)]
        password: Option<String>,
    },
    /// Evaluate a saved generator on the domain's test problems.
    Eval {
        /// A run directory (its newest checkpoint is evaluated).
        dir: Option<PathBuf>,
        /// A checkpoint file, instead of a run directory.
        #[arg(long, conflicts_with = "dir")]
        checkpoint: Option<PathBuf>,
        /// The domain to evaluate on [default: the checkpoint's].
        #[arg(long, requires = "checkpoint")]
        domain: Option<String>,
        /// Worker threads [default: OPOF_CONCURRENCY or the number of CPUs].
        #[arg(long)]
        workers: Option<usize>,
        /// Seed of the generator's sampling and the planner calls.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Draw one problem, planned with random parameters or a run's generator: as SVG, or
    /// as an MCAP file with its 3-D scene for Foxglove.
    Render {
        /// The domain [default: the run's, with --run].
        #[arg(long)]
        domain: Option<String>,
        /// Use this run's trained generator.
        #[arg(long)]
        run: Option<PathBuf>,
        /// The split to take the problem from: test or train.
        #[arg(long, default_value = "test")]
        split: String,
        /// Which problem of the split.
        #[arg(long, default_value_t = 0)]
        index: usize,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// The file to write: an SVG, or an MCAP (`.mcap`) with the domain's 3-D scene
        /// for Foxglove and the SVG attached.
        #[arg(long)]
        out: PathBuf,
    },
    /// Draw several runs on one figure (SVG and PNG): test objective against planner
    /// calls and wall time, with baselines and published figures.
    Plot {
        /// The run directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write: STEM.svg and STEM.png.
        #[arg(long, default_value = "compare")]
        out: PathBuf,
    },
    /// The paper's results table: train (domain, algorithm) pairs at a scale of the
    /// paper's budgets, then write bench.md with the paper's figures beside ours.
    Bench {
        /// A domain (repeatable) [default: the paper's six grid-world rows].
        #[arg(long = "domain")]
        domains: Vec<String>,
        /// An algorithm (repeatable) [default: gc and smac].
        #[arg(long = "algo")]
        algorithms: Vec<String>,
        /// The fraction of the paper's planner-call budgets.
        #[arg(long, default_value_t = 1.0, conflicts_with = "quick")]
        scale: f64,
        /// A small bench: 1% of the paper's budgets.
        #[arg(long)]
        quick: bool,
        /// Workers of every run [default: the paper's, at most OPOF_CONCURRENCY or the CPUs].
        #[arg(long)]
        workers: Option<usize>,
        /// Seed of the first run of each pair.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Runs per pair (seeds SEED, SEED+1, ...): the table gives their mean with its
        /// 95 % interval.
        #[arg(long, default_value_t = 1)]
        seeds: u64,
        /// Bound every run by this much wall time too (evaluations included).
        #[arg(long)]
        minutes: Option<f64>,
        /// The bench directory (runs/, plots/, bench.md, bench.json).
        #[arg(long, default_value = "bench")]
        out: PathBuf,
    },
    /// A brokered worker: takes planner calls from the broker for the domain plugins
    /// it finds, and runs each in a worker process of its own.
    Worker {
        /// The broker: nats://HOST:PORT (tls://HOST:PORT with TLS).
        #[arg(long, value_name = "URL")]
        connect: String,
        #[command(flatten)]
        auth: AuthArgs,
        /// Calls run at once.
        #[arg(long, default_value_t = 1)]
        slots: usize,
        /// The longest a call may take, in seconds, when its run sets no limit.
        #[arg(long, value_name = "SECONDS")]
        call_timeout: Option<f64>,
        /// Seconds a call stays leased to this worker without news (renewed while it
        /// runs); a call whose worker died is delivered again after that.
        #[arg(long, value_name = "SECONDS", default_value_t = 30.0)]
        lease: f64,
        /// Deliveries of a call before it counts as failed.
        #[arg(long, default_value_t = 5)]
        max_deliver: i64,
        /// How long the broker may be unreachable when the worker starts, in seconds.
        #[arg(long, value_name = "SECONDS", default_value_t = 120.0)]
        broker_timeout: f64,
        /// Log every call taken on stderr.
        #[arg(long)]
        verbose: bool,
    },
    /// List the brokered workers that answer: their slots and domain plugins.
    Workers {
        /// The broker: nats://HOST:PORT.
        #[arg(long, value_name = "URL")]
        broker: String,
        #[command(flatten)]
        auth: AuthArgs,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// A planner worker process of `--isolate` (started by opof-host itself).
    #[command(name = "planner-process", hide = true)]
    PlannerProcess {
        /// The domain's plugin library.
        #[arg(long)]
        library: PathBuf,
        /// The domain's spec.
        #[arg(long)]
        domain: String,
    },
    /// Package, publish, find, install, update and remove plugins; trust publishers.
    #[command(subcommand)]
    Plugin(PluginCommand),
}

#[derive(Subcommand, Debug)]
pub(super) enum PluginCommand {
    /// Make a package (library, manifest, SHA-256) from a built plugin library.
    Pack {
        /// The plugin library.
        library: PathBuf,
        /// The directory to write the package to.
        #[arg(long, default_value = ".")]
        out: PathBuf,
    },
    /// Install a package file, or a plugin by name from an index (signature checked).
    Install {
        /// A package made by `plugin pack`, or NAME[@VERSION] to take from the index.
        what: String,
        /// Replace an installed package of the same name and version.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        index: IndexArgs,
    },
    /// Install the newest version in the index of every installed plugin (or of those
    /// named).
    Update {
        /// Plugins to update (all when none is named).
        plugins: Vec<String>,
        #[command(flatten)]
        index: IndexArgs,
    },
    /// List an index's plugins whose names or descriptions contain TEXT.
    Search {
        /// What to look for (all plugins when left out).
        text: Option<String>,
        /// The index: an http(s):// URL, a file:// URL or a directory [default:
        /// OPOF_INDEX, or "index" in opof-rs/config.json].
        #[arg(long, value_name = "URL")]
        index: Option<String>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Add a package to an index directory (created if needed), signed with --key.
    Publish {
        /// The package made by `plugin pack`.
        archive: PathBuf,
        /// The index directory (what a web server or object store then serves).
        #[arg(long, value_name = "DIR")]
        index: PathBuf,
        /// The publisher's secret key (made by `plugin keygen`).
        #[arg(long, value_name = "KEYFILE")]
        key: Option<PathBuf>,
    },
    /// Make a publisher's signing key: NAME.key (secret) and NAME.pub (for users).
    Keygen {
        /// The publisher's name (letters, digits, '-', '_', '.', '@').
        name: String,
        /// The directory to write the two files to.
        #[arg(long, default_value = ".")]
        out: PathBuf,
    },
    /// Trust a publisher's public key for installs into this registry; with no file,
    /// list the trusted keys.
    Trust {
        /// The publisher's NAME.pub.
        key: Option<PathBuf>,
        /// Stop trusting the key with this id.
        #[arg(long, value_name = "ID", conflicts_with = "key")]
        remove: Option<String>,
    },
    /// List the installed plugins.
    List {
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Remove an installed plugin: every version, or NAME@VERSION.
    Remove {
        /// NAME or NAME@VERSION (`grid2d@0.1`).
        plugin: String,
    },
}

/// Where `plugin install` and `plugin update` take plugins from.
#[derive(Args, Debug)]
pub(super) struct IndexArgs {
    /// The index: an http(s):// URL, a file:// URL or a directory [default: OPOF_INDEX,
    /// or "index" in opof-rs/config.json].
    #[arg(long, value_name = "URL")]
    pub(super) index: Option<String>,
    /// Install packages that no trusted key signed.
    #[arg(long)]
    pub(super) allow_unsigned: bool,
}

impl IndexArgs {
    pub(super) fn from(&self, quiet: bool) -> commands::plugin::FromIndex<'_> {
        commands::plugin::FromIndex {
            index: self.index.as_deref(),
            allow_unsigned: self.allow_unsigned,
            quiet,
        }
    }
}

#[derive(Args, Debug, Default)]
pub(super) struct TrainArgs {
    /// The domain: Name[args], a library path, or path:Name[args].
    #[arg(long)]
    pub(super) domain: Option<String>,
    /// The algorithm: name[args], a library path, or path:name[args].
    #[arg(long)]
    pub(super) algo: Option<String>,
    /// Planner-call budget.
    #[arg(long, default_value_t = 10_000)]
    pub(super) calls: u64,
    /// Worker threads [default: OPOF_CONCURRENCY or the number of CPUs].
    #[arg(long)]
    pub(super) workers: Option<usize>,
    /// Seed of the run (problem order, algorithm, planner calls).
    #[arg(long, default_value_t = 0)]
    pub(super) seed: u64,
    /// Training calls between evaluations on the test problems.
    #[arg(long, default_value_t = 1_000)]
    pub(super) eval_every: u64,
    /// Also stop after this many minutes of wall time (evaluations included); the
    /// calls in flight finish and a last evaluation follows.
    #[arg(long)]
    pub(super) minutes: Option<f64>,
    /// The run directory [default: runs/<domain>-<algo>-s<seed>-<time>].
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
    #[command(flatten)]
    pub(super) isolate: IsolateArgs,
    #[command(flatten)]
    pub(super) broker: BrokerArgs,
}

/// How to authenticate with the broker.
#[derive(Args, Debug, Default, Clone)]
pub(super) struct AuthArgs {
    /// A NATS credentials file.
    #[arg(long, value_name = "FILE", conflicts_with = "user")]
    pub(super) creds: Option<PathBuf>,
    /// A broker user name (with --password or OPOF_BROKER_PASSWORD).
    #[arg(long)]
    pub(super) user: Option<String>,
    /// The broker user's password [default: OPOF_BROKER_PASSWORD].
    #[arg(long, requires = "user")]
    pub(super) password: Option<String>,
    /// The certificate authority of the broker's TLS certificate.
    #[arg(long, value_name = "FILE")]
    pub(super) tls_ca: Option<PathBuf>,
}

/// `--broker` and its settings.
#[derive(Args, Debug, Default, Clone)]
pub(super) struct BrokerArgs {
    /// Run the planner calls on brokered workers (opof-host worker) through the NATS
    /// JetStream server at URL instead of local threads.
    #[arg(long, value_name = "URL")]
    pub(super) broker: Option<String>,
    #[command(flatten)]
    pub(super) auth: AuthArgs,
    /// With --broker: how long the broker may be unreachable (or without workers for
    /// the domain) before the run stops, in seconds.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 120.0,
        requires = "broker"
    )]
    pub(super) broker_timeout: f64,
}

impl AuthArgs {
    pub(super) fn settings(self, url: String, timeout_s: f64) -> Result<BrokerSettings> {
        Ok(BrokerSettings {
            url,
            creds: self.creds,
            user: self.user,
            password: self.password,
            tls_ca: self.tls_ca,
            timeout: crate::limits::seconds("--broker-timeout", timeout_s)?,
        })
    }
}

impl BrokerArgs {
    /// The broker settings, if `--broker` is given.
    pub(super) fn settings(self) -> Result<Option<BrokerSettings>> {
        match self.broker {
            Some(url) => self.auth.settings(url, self.broker_timeout).map(Some),
            None => Ok(None),
        }
    }
}

#[derive(Args, Debug, Default, Clone, Copy)]
pub(super) struct IsolateArgs {
    /// Run each worker's planner in a child process: a crash, an abort or a timeout
    /// costs one failed call and a restart, not the run.
    #[arg(long)]
    pub(super) isolate: bool,
    /// With --isolate or --broker: the longest a planner call may take, in seconds.
    #[arg(long, value_name = "SECONDS")]
    pub(super) call_timeout: Option<f64>,
}

impl From<IsolateArgs> for commands::Isolate {
    fn from(args: IsolateArgs) -> Self {
        commands::Isolate {
            isolate: args.isolate,
            call_timeout_s: args.call_timeout,
        }
    }
}
