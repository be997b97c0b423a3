//! The command line: the global flags, the commands (each defined with its flags and
//! its `run` in its own module of [`crate::commands`]), and the dispatch. Every
//! failure ends here as one `error: ...` line on stderr and a non-zero exit status.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use opof_sdk::{Error, Result};

use crate::{commands, plugins::registry::Registry};

mod context;
pub mod shared;

pub use context::Context;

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

/// The synopsis of every command, one block each, as `docs/cli.md` shows it: built
/// from the same definitions as `--help`, so the page cannot drift from the binary.
pub fn synopsis() -> String {
    use clap::CommandFactory;
    let mut cli = Cli::command();
    cli.build();
    let mut out = String::new();
    let shown = |c: &&clap::Command| !c.is_hide_set() && c.get_name() != "help";
    for command in cli.get_subcommands().filter(shown) {
        let subcommands: Vec<&clap::Command> = command.get_subcommands().filter(shown).collect();
        if subcommands.is_empty() {
            out.push_str(&usage(
                &format!("opof-host {}", command.get_name()),
                command,
            ));
        }
        for sub in subcommands {
            let name = format!("opof-host {} {}", command.get_name(), sub.get_name());
            out.push_str(&usage(&name, sub));
        }
    }
    out
}

/// Width of a synopsis line before it wraps.
const SYNOPSIS_WIDTH: usize = 92;

/// One command's synopsis: `name` and its arguments, required ones bare, optional ones
/// in brackets, the broker's flags and the credentials as one word each (the page
/// lists them once), wrapped under the first argument.
fn usage(name: &str, command: &clap::Command) -> String {
    let members = |group: &str| -> Vec<String> {
        (command.get_groups())
            .filter(|g| g.get_id().as_str() == group)
            .flat_map(|g| g.get_args().map(|a| a.as_str().to_string()))
            .collect()
    };
    let auth = members("AuthArgs");
    // `BrokerArgs` flattens `AuthArgs` in, and clap then lists no members of its own.
    let broker: Vec<String> = match command.get_groups().any(|g| g.get_id() == "BrokerArgs") {
        true => vec!["broker".into(), "broker_timeout".into()],
        false => Vec::new(),
    };
    let mut words: Vec<String> = Vec::new();
    for arg in command.get_arguments() {
        let id = arg.get_id().as_str();
        if arg.is_hide_set() || arg.is_global_set() || matches!(id, "help" | "version") {
            continue;
        }
        let in_auth = auth.iter().any(|a| a == id);
        let word = if broker.iter().any(|b| b == id) || (in_auth && !broker.is_empty()) {
            "[--broker URL [BROKER FLAGS]]".to_string()
        } else if in_auth {
            "[AUTH FLAGS]".to_string()
        } else {
            argument(arg)
        };
        if !words.contains(&word) {
            words.push(word);
        }
    }
    let indent = " ".repeat(name.len() + 1);
    let mut lines = vec![name.to_string()];
    for word in words {
        let line = lines.last_mut().expect("a first line");
        if line.len() + 1 + word.len() > SYNOPSIS_WIDTH && line.as_str() != name {
            lines.push(format!("{indent}{word}"));
        } else {
            line.push(' ');
            line.push_str(&word);
        }
    }
    lines.iter().map(|l| format!("    {l}\n")).collect()
}

/// One argument as a synopsis writes it: `--flag`, `--key VALUE` or `VALUE`, with
/// `...` when it repeats and in brackets when it is optional.
fn argument(arg: &clap::Arg) -> String {
    let value = (arg.get_value_names().and_then(|names| names.first()))
        .map_or_else(|| arg.get_id().as_str().to_uppercase(), |n| n.to_string());
    let takes_value = arg.get_num_args().is_some_and(|n| n.takes_values());
    let mut word = match arg.get_long() {
        Some(long) if takes_value => format!("--{long} {value}"),
        Some(long) => format!("--{long}"),
        None => value,
    };
    if matches!(arg.get_action(), clap::ArgAction::Append) {
        word.push_str("...");
    }
    match arg.is_required_set() {
        true => word,
        false => format!("[{word}]"),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_cli_page_shows_the_synopsis_of_every_command() {
        let page = include_str!("../../../docs/cli.md");
        let synopsis = super::synopsis();
        assert!(
            page.contains(&synopsis),
            "docs/cli.md's synopsis differs from the commands' definitions; it should read:\n{synopsis}"
        );
    }
}
