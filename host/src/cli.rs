//! The command line: argument definitions and dispatch. Every failure ends here as one
//! `error: ...` line on stderr and a non-zero exit status.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use opof_sdk::{Error, Result, Split};

use crate::{
    broker::BrokerSettings,
    commands::{self, cpus},
    discovery::{search_dirs, Plugins},
    registry::Registry,
};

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
    plugin_dirs: Vec<PathBuf>,

    /// The plugin registry [default: OPOF_REGISTRY, or opof-rs/registry in the user's
    /// data directory].
    #[arg(long, value_name = "DIR", global = true)]
    registry: Option<PathBuf>,

    /// No progress bars.
    #[arg(long, short, global = true)]
    quiet: bool,

    #[command(subcommand)]
    command: Option<Command>,

    /// With no command: train (the flags of `opof-host train`).
    #[command(flatten)]
    train: TrainArgs,
}

#[derive(Subcommand, Debug)]
enum Command {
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
enum PluginCommand {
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
struct IndexArgs {
    /// The index: an http(s):// URL, a file:// URL or a directory [default: OPOF_INDEX,
    /// or "index" in opof-rs/config.json].
    #[arg(long, value_name = "URL")]
    index: Option<String>,
    /// Install packages that no trusted key signed.
    #[arg(long)]
    allow_unsigned: bool,
}

impl IndexArgs {
    fn from(&self, quiet: bool) -> commands::plugin::FromIndex<'_> {
        commands::plugin::FromIndex {
            index: self.index.as_deref(),
            allow_unsigned: self.allow_unsigned,
            quiet,
        }
    }
}

#[derive(Args, Debug, Default)]
struct TrainArgs {
    /// The domain: Name[args], a library path, or path:Name[args].
    #[arg(long)]
    domain: Option<String>,
    /// The algorithm: name[args], a library path, or path:name[args].
    #[arg(long)]
    algo: Option<String>,
    /// Planner-call budget.
    #[arg(long, default_value_t = 10_000)]
    calls: u64,
    /// Worker threads [default: OPOF_CONCURRENCY or the number of CPUs].
    #[arg(long)]
    workers: Option<usize>,
    /// Seed of the run (problem order, algorithm, planner calls).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Training calls between evaluations on the test problems.
    #[arg(long, default_value_t = 1_000)]
    eval_every: u64,
    /// Also stop after this many minutes of wall time (evaluations included); the
    /// calls in flight finish and a last evaluation follows.
    #[arg(long)]
    minutes: Option<f64>,
    /// The run directory [default: runs/<domain>-<algo>-s<seed>-<time>].
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    isolate: IsolateArgs,
    #[command(flatten)]
    broker: BrokerArgs,
}

/// How to authenticate with the broker.
#[derive(Args, Debug, Default, Clone)]
struct AuthArgs {
    /// A NATS credentials file.
    #[arg(long, value_name = "FILE", conflicts_with = "user")]
    creds: Option<PathBuf>,
    /// A broker user name (with --password or OPOF_BROKER_PASSWORD).
    #[arg(long)]
    user: Option<String>,
    /// The broker user's password [default: OPOF_BROKER_PASSWORD].
    #[arg(long, requires = "user")]
    password: Option<String>,
    /// The certificate authority of the broker's TLS certificate.
    #[arg(long, value_name = "FILE")]
    tls_ca: Option<PathBuf>,
}

/// `--broker` and its settings.
#[derive(Args, Debug, Default, Clone)]
struct BrokerArgs {
    /// Run the planner calls on brokered workers (opof-host worker) through the NATS
    /// JetStream server at URL instead of local threads.
    #[arg(long, value_name = "URL")]
    broker: Option<String>,
    #[command(flatten)]
    auth: AuthArgs,
    /// With --broker: how long the broker may be unreachable (or without workers for
    /// the domain) before the run stops, in seconds.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 120.0,
        requires = "broker"
    )]
    broker_timeout: f64,
}

impl AuthArgs {
    fn settings(self, url: String, timeout_s: f64) -> Result<BrokerSettings> {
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
    fn settings(self) -> Result<Option<BrokerSettings>> {
        match self.broker {
            Some(url) => self.auth.settings(url, self.broker_timeout).map(Some),
            None => Ok(None),
        }
    }
}

#[derive(Args, Debug, Default, Clone, Copy)]
struct IsolateArgs {
    /// Run each worker's planner in a child process: a crash, an abort or a timeout
    /// costs one failed call and a restart, not the run.
    #[arg(long)]
    isolate: bool,
    /// With --isolate or --broker: the longest a planner call may take, in seconds.
    #[arg(long, value_name = "SECONDS")]
    call_timeout: Option<f64>,
}

impl From<IsolateArgs> for commands::Isolate {
    fn from(args: IsolateArgs) -> Self {
        commands::Isolate {
            isolate: args.isolate,
            call_timeout_s: args.call_timeout,
        }
    }
}

/// Runs the command line `args`; returns what to print on stdout.
pub fn run(args: Vec<String>) -> Result<String> {
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => return Ok(e.to_string()),
        Err(e) => {
            // clap's message, up to its usage section, as one line.
            let text = e.to_string();
            let line = text
                .lines()
                .take_while(|l| !l.trim().is_empty() && !l.starts_with("Usage:"))
                .map(str::trim)
                .collect::<Vec<_>>()
                .join(" ");
            let line = line.trim_start_matches("error: ");
            let line = if line.is_empty() {
                "invalid arguments"
            } else {
                line
            };
            return Err(Error::new(format!("{line} (see opof-host --help)")));
        }
    };
    if cli.command.is_some() && (cli.train.domain.is_some() || cli.train.algo.is_some()) {
        return Err(Error::new(
            "--domain and --algo before a command belong to it: write them after the command (opof-host train --domain D --algo A)",
        ));
    }
    let registry = Registry::locate(cli.registry.as_deref());
    let discover = || {
        Plugins::discover(
            &search_dirs(&cli.plugin_dirs, registry.as_ref()),
            registry.clone(),
        )
    };
    // Every command but `list` (which lists them) warns of the damaged libraries it
    // skipped.
    let plugins = || {
        let found = discover();
        for why in &found.damaged {
            eprintln!("warning: skipped {why}");
        }
        found
    };
    let workers = |w: Option<usize>| w.unwrap_or_else(cpus);
    match cli.command {
        Some(Command::List { json }) => Ok(commands::list::run(&discover(), json)),
        Some(Command::Probe {
            domain,
            defaults,
            calls,
            workers: w,
            seed,
            isolate,
            broker,
            json,
        }) => commands::probe::run(
            &plugins(),
            commands::probe::ProbeArgs {
                domain: &domain,
                defaults,
                calls,
                workers: w,
                seed,
                isolate: isolate.into(),
                broker: broker.settings()?,
                json,
            },
            cli.quiet,
        ),
        Some(Command::Train(train)) => train_command(&plugins(), train, args, cli.quiet),
        None => train_command(&plugins(), cli.train, args, cli.quiet),
        Some(Command::Resume {
            dir,
            calls,
            minutes,
            password,
        }) => {
            let extension = commands::train::Extension {
                calls,
                time_limit_s: minutes.map(minutes_to_seconds).transpose()?,
                password,
            };
            commands::train::resume(&plugins(), &dir, extension, cli.quiet)
        }
        Some(Command::Eval {
            dir,
            checkpoint,
            domain,
            workers: w,
            seed,
            json,
        }) => {
            let source = match (&dir, &checkpoint) {
                (Some(dir), _) => commands::eval::Source::Run(dir),
                (None, Some(file)) => commands::eval::Source::Checkpoint {
                    file,
                    domain: domain.as_deref(),
                },
                (None, None) => {
                    return Err(Error::new(
                        "eval needs a run directory or --checkpoint FILE",
                    ))
                }
            };
            commands::eval::run(&plugins(), source, workers(w), seed, json)
        }
        Some(Command::Plot { dirs, out }) => commands::plot::run(&dirs, &out),
        Some(Command::Workers { broker, auth, json }) => {
            let settings = auth.settings(broker, 10.0)?;
            let hellos = crate::broker::dispatch::list_workers(&settings)?;
            if json {
                return Ok(serde_json::to_string(&hellos).expect("plain data") + "\n");
            }
            let slots: usize = hellos.iter().map(|h| h.slots).sum();
            let mut out = format!(
                "{} worker(s), {slots} slot(s) on {}\n",
                hellos.len(),
                settings.url
            );
            for hello in &hellos {
                let plugins: Vec<String> = (hello.plugins.iter())
                    .map(|(p, v)| format!("{p}@{v}"))
                    .collect();
                out.push_str(&format!(
                    "  {}: {} slot(s), {}\n",
                    hello.worker,
                    hello.slots,
                    plugins.join(", ")
                ));
            }
            Ok(out)
        }
        Some(Command::PlannerProcess { library, domain }) => {
            crate::isolate::worker::serve(&library, &domain)
        }
        Some(Command::Worker {
            connect,
            auth,
            slots,
            call_timeout,
            lease,
            max_deliver,
            broker_timeout,
            verbose,
        }) => {
            let settings = crate::broker::worker::WorkerSettings {
                broker: auth.settings(connect, broker_timeout)?,
                slots,
                call_timeout: call_timeout
                    .map(|s| crate::limits::seconds("--call-timeout", s))
                    .transpose()?,
                lease: crate::limits::seconds("--lease", lease)?,
                max_deliver,
                verbose,
            };
            settings.validate()?;
            crate::broker::worker::serve(&plugins(), settings)
        }
        Some(Command::Bench {
            domains,
            algorithms,
            scale,
            quick,
            workers,
            seed,
            seeds,
            minutes,
            out,
        }) => commands::bench::run(
            &plugins(),
            commands::bench::BenchArgs {
                domains,
                algorithms,
                scale: if quick {
                    commands::bench::QUICK_SCALE
                } else {
                    scale
                },
                workers,
                seed,
                seeds,
                time_limit_s: minutes.map(minutes_to_seconds).transpose()?,
                out,
            },
            cli.quiet,
        ),
        Some(Command::Plugin(command)) => match command {
            PluginCommand::Pack { library, out } => commands::plugin::pack(&library, &out),
            PluginCommand::Install { what, force, index } => {
                commands::plugin::install(registry.as_ref(), &what, force, &index.from(cli.quiet))
            }
            PluginCommand::Update { plugins, index } => {
                commands::plugin::update(registry.as_ref(), &plugins, &index.from(cli.quiet))
            }
            PluginCommand::Search { text, index, json } => {
                commands::plugin::search(index.as_deref(), text.as_deref().unwrap_or(""), json)
            }
            PluginCommand::Publish {
                archive,
                index,
                key,
            } => commands::plugin::publish(&index, &archive, key.as_deref()),
            PluginCommand::Keygen { name, out } => commands::plugin::keygen(&name, &out),
            PluginCommand::Trust { key, remove } => {
                commands::plugin::trust(registry.as_ref(), key.as_deref(), remove.as_deref())
            }
            PluginCommand::List { json } => commands::plugin::list(registry.as_ref(), json),
            PluginCommand::Remove { plugin } => {
                commands::plugin::remove(registry.as_ref(), &plugin)
            }
        },
        Some(Command::Render {
            domain,
            run,
            split,
            index,
            seed,
            out,
        }) => {
            let split = Split::parse(&split)
                .ok_or_else(|| Error::new(format!("unknown split '{split}': use test or train")))?;
            commands::render::run(
                &plugins(),
                commands::render::RenderArgs {
                    domain: domain.as_deref(),
                    split,
                    index,
                    run: run.as_deref(),
                    seed,
                    out: &out,
                },
            )
        }
    }
}

fn train_command(
    plugins: &Plugins,
    args: TrainArgs,
    command: Vec<String>,
    quiet: bool,
) -> Result<String> {
    let domain = args.domain.ok_or_else(|| {
        Error::new("train needs --domain, e.g. --domain 'RandomWalk2D[5]' (see opof-host list)")
    })?;
    let algorithm = args
        .algo
        .ok_or_else(|| Error::new("train needs --algo, e.g. --algo random (see opof-host list)"))?;
    commands::train::train(
        plugins,
        commands::train::NewRun {
            domain: &domain,
            algorithm: &algorithm,
            calls: args.calls,
            workers: args.workers,
            seed: args.seed,
            eval_every: args.eval_every,
            time_limit_s: args.minutes.map(minutes_to_seconds).transpose()?,
            out: args.out,
            command,
            isolate: args.isolate.into(),
            broker: args.broker.settings()?,
        },
        quiet,
    )
}

/// `--minutes` in seconds, refused unless positive and at most a year.
fn minutes_to_seconds(minutes: f64) -> Result<f64> {
    crate::limits::seconds("--minutes", minutes * 60.0)
        .map(|d| d.as_secs_f64())
        .map_err(|_| {
            Error::new(format!(
                "--minutes must be a positive number of minutes up to a year ({}), got {minutes}",
                crate::limits::MAX_SECONDS / 60.0
            ))
        })
}
