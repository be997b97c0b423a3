//! The command line: the global flags, the commands (each defined with its flags and
//! its `run` in its own module of [`crate::commands`]), and the dispatch. Every
//! failure ends here as one `error: ...` line on stderr and a non-zero exit status.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use opof_sdk::{Error, Result};

use crate::{commands, plugins::registry::Registry};

mod context;
pub mod shared;
mod synopsis;

pub use context::Context;
pub use synopsis::synopsis;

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
    train: commands::train::TrainArgs,
}

#[derive(Subcommand, Debug)]
enum Command {
    List(commands::list::ListArgs),
    Probe(commands::probe::ProbeArgs),
    Train(commands::train::TrainArgs),
    Resume(commands::train::ResumeArgs),
    Eval(commands::eval::EvalArgs),
    Render(commands::render::RenderArgs),
    Plot(commands::plot::PlotArgs),
    Bench(commands::bench::BenchArgs),
    Worker(commands::worker::WorkerArgs),
    #[command(alias = "workers")]
    Ping(commands::ping::PingArgs),
    #[command(name = "planner-process", hide = true)]
    PlannerProcess(commands::planner_process::PlannerProcessArgs),
    #[command(subcommand)]
    Plugin(commands::plugin::PluginCommand),
}

/// Runs the command line `args`; returns what to print on stdout.
pub fn run(args: Vec<String>) -> Result<String> {
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => return Ok(e.to_string()),
        Err(e) => return Err(one_line(&e)),
    };
    if cli.command.is_some() && (cli.train.domain.is_some() || cli.train.algo.is_some()) {
        return Err(Error::new(
            "--domain and --algo before a command belong to it: write them after the command (opof-host train --domain D --algo A)",
        ));
    }
    if crate::secrets::on_command_line(&args) {
        eprintln!(
            "warning: a password on the command line is visible to every user of this machine (ps): set {} instead",
            crate::broker::PASSWORD_VAR
        );
    }
    let context = Context {
        registry: Registry::locate(cli.registry.as_deref()),
        plugin_dirs: cli.plugin_dirs,
        quiet: cli.quiet,
        argv: args,
    };
    match cli.command {
        None => cli.train.run(&context),
        Some(Command::List(args)) => Ok(args.run(&context)),
        Some(Command::Probe(args)) => args.run(&context),
        Some(Command::Train(args)) => args.run(&context),
        Some(Command::Resume(args)) => args.run(&context),
        Some(Command::Eval(args)) => args.run(&context),
        Some(Command::Render(args)) => args.run(&context),
        Some(Command::Plot(args)) => args.run(),
        Some(Command::Bench(args)) => args.run(&context),
        Some(Command::Worker(args)) => args.run(&context),
        Some(Command::Ping(args)) => args.run(),
        Some(Command::PlannerProcess(args)) => args.run(),
        Some(Command::Plugin(command)) => command.run(&context),
    }
}

/// clap's message, up to its usage section, as one line.
fn one_line(e: &clap::Error) -> Error {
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
    Error::new(format!("{line} (see opof-host --help)"))
}
