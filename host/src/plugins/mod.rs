//! Plugins as files: finding the libraries a `--domain` / `--algo` names
//! ([`discovery`]), and the packaged registry that installs, publishes and verifies them
//! ([`registry`]).

pub mod discovery;
pub mod registry;
pub mod trust;
