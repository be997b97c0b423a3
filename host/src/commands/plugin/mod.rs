//! `opof-host plugin ...`: its subcommands and their flags; the work is in `actions`.

use std::path::PathBuf;

use clap::Subcommand;
use opof_sdk::Result;

use crate::cli::{shared::IndexArgs, Context};

mod actions;

pub use actions::FromIndex;

/// Package, publish, find, install, update and remove plugins; trust publishers.
#[derive(Subcommand, Debug)]
pub enum PluginCommand {
    /// Make a package (library, manifest, SHA-256) from a built plugin library.
    Pack {
        /// The plugin library.
        library: PathBuf,
        /// The directory to write the package to.
        #[arg(long, value_name = "DIR", default_value = ".")]
        out: PathBuf,
    },
    /// Install a package file, or a plugin by name from an index (signature checked).
    Install {
        /// A package made by `plugin pack`, or NAME[@VERSION] to take from the index.
        #[arg(value_name = "PACKAGE|NAME[@VERSION]")]
        package: String,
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
        #[arg(value_name = "NAME")]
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
        #[arg(value_name = "PACKAGE")]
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
        #[arg(long, value_name = "DIR", default_value = ".")]
        out: PathBuf,
    },
    /// Trust a publisher's public key for installs into this registry; with no file,
    /// list the trusted keys.
    Trust {
        /// The publisher's NAME.pub.
        #[arg(value_name = "KEYFILE")]
        key: Option<PathBuf>,
        /// Trust the key for this plugin only (repeatable) [default: every plugin].
        #[arg(long = "for", value_name = "PLUGIN", requires = "key")]
        only: Vec<String>,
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
        #[arg(value_name = "NAME[@VERSION]")]
        plugin: String,
    },
}

impl PluginCommand {
    /// Runs the subcommand on the registry of `context`.
    pub fn run(self, context: &Context) -> Result<String> {
        let registry = context.registry.as_ref();
        match self {
            PluginCommand::Pack { library, out } => actions::pack(&library, &out),
            PluginCommand::Install {
                package,
                force,
                index,
            } => actions::install(registry, &package, force, &index.source(context.quiet)),
            PluginCommand::Update { plugins, index } => {
                actions::update(registry, &plugins, &index.source(context.quiet))
            }
            PluginCommand::Search { text, index, json } => {
                actions::search(index.as_deref(), text.as_deref().unwrap_or(""), json)
            }
            PluginCommand::Publish {
                archive,
                index,
                key,
            } => actions::publish(&index, &archive, key.as_deref()),
            PluginCommand::Keygen { name, out } => actions::keygen(&name, &out),
            PluginCommand::Trust { key, only, remove } => {
                actions::trust(registry, key.as_deref(), &only, remove.as_deref())
            }
            PluginCommand::List { json } => actions::list(registry, json),
            PluginCommand::Remove { plugin } => actions::remove(registry, &plugin),
        }
    }
}
