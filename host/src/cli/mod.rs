//! The command line: dispatch of the parsed arguments (`args` defines every command
//! and flag). Every failure ends here as one `error: ...` line on stderr and a non-zero
//! exit status.

use opof_sdk::{Error, Result, Split};

use crate::{
    commands::{self, cpus},
    plugins::discovery::{search_dirs, Plugins},
    plugins::registry::Registry,
};

mod args;

pub use args::Cli;
use args::{Command, PluginCommand, TrainArgs};
use clap::Parser;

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
