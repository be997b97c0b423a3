//! What every command gets besides its own flags: the global flags and the plugins
//! they locate.

use std::path::PathBuf;

use crate::{
    plugins::discovery::{search_dirs, Plugins},
    plugins::registry::Registry,
};

/// The global flags (`--plugin-dir`, `--registry`, `--quiet`) and the command line.
pub struct Context {
    /// `--plugin-dir`, in order.
    pub plugin_dirs: Vec<PathBuf>,
    /// The plugin registry, from `--registry` or its default place.
    pub registry: Option<Registry>,
    /// `--quiet`: no progress bars.
    pub quiet: bool,
    /// The whole command line, as given (for a run's `config.json`).
    pub argv: Vec<String>,
}

impl Context {
    /// Every plugin library found, the damaged ones listed rather than reported.
    pub fn discover(&self) -> Plugins {
        Plugins::discover(
            &search_dirs(&self.plugin_dirs, self.registry.as_ref()),
            self.registry.clone(),
        )
    }

    /// Every plugin library found, with a warning on stderr for each damaged library
    /// skipped: what every command but `list` (which lists them) works with.
    pub fn plugins(&self) -> Plugins {
        let found = self.discover();
        for why in &found.damaged {
            eprintln!("warning: skipped {why}");
        }
        found
    }
}
