//! The synopsis of every command that `docs/cli.md` shows, built from the clap
//! definitions the command line parses with.

use clap::CommandFactory;

use super::Cli;

/// The synopsis of every command, one block each, as `docs/cli.md` shows it: built
/// from the same definitions as `--help`, so the page cannot drift from the binary.
pub fn synopsis() -> String {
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
