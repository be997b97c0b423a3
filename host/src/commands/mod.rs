//! One module per command: the glue between the command line, the plugins, the engine
//! and the run directory.

pub mod bench;
pub mod eval;
pub mod list;
pub mod plot;
pub mod plugin;
pub mod probe;
pub mod render;
pub mod train;

use opof_sdk::{seed, Algorithm, Domain, Result};

use crate::discovery::{Kind, Plugins, Resolved};

/// The seed an algorithm is created with, derived from the run seed.
pub fn algorithm_seed(run_seed: u64) -> u64 {
    seed::derive(run_seed, "algorithm", 0)
}

/// The number of workers when `--workers` is not given: `OPOF_CONCURRENCY` (as in the
/// original), else the number of CPUs.
pub fn default_workers() -> usize {
    std::env::var("OPOF_CONCURRENCY")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// A domain created from a `--domain` argument, with the library it came from.
pub fn open_domain(
    plugins: &Plugins,
    argument: &str,
) -> Result<(Box<dyn Domain>, std::path::PathBuf, String)> {
    create_domain(plugins.resolve(Kind::Domain, argument)?)
}

/// The domain of a resolved spec, with its library and the library's version.
pub fn create_domain(resolved: Resolved) -> Result<(Box<dyn Domain>, std::path::PathBuf, String)> {
    let domain = resolved.library.create_domain(&resolved.spec)?;
    let version = resolved.library.manifest().version.clone();
    Ok((domain, resolved.library.path().to_path_buf(), version))
}

/// An algorithm created from an `--algo` argument for `domain`, with its library.
pub fn open_algorithm(
    plugins: &Plugins,
    argument: &str,
    domain: &dyn Domain,
    run_seed: u64,
) -> Result<(Box<dyn Algorithm>, std::path::PathBuf, String)> {
    create_algorithm(
        plugins.resolve(Kind::Algorithm, argument)?,
        domain,
        run_seed,
    )
}

/// The algorithm of a resolved spec for `domain`, with its library and version.
pub fn create_algorithm(
    resolved: Resolved,
    domain: &dyn Domain,
    run_seed: u64,
) -> Result<(Box<dyn Algorithm>, std::path::PathBuf, String)> {
    let algorithm = resolved.library.create_algorithm(
        &resolved.spec,
        &domain.info(),
        algorithm_seed(run_seed),
    )?;
    let version = resolved.library.manifest().version.clone();
    Ok((algorithm, resolved.library.path().to_path_buf(), version))
}

/// `--isolate` and `--call-timeout`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Isolate {
    /// Planners in worker processes.
    pub isolate: bool,
    /// The longest a call may take, in seconds.
    pub call_timeout_s: Option<f64>,
}

/// The isolation of planners in worker processes that `--isolate` and
/// `--call-timeout SECONDS` ask for, for the domain `spec` of `library`.
pub fn isolation(
    isolate: bool,
    library: &std::path::Path,
    spec: &str,
    call_timeout_s: Option<f64>,
) -> Result<Option<crate::isolate::Isolation>> {
    let timeout = call_timeout_s
        .map(|s| crate::limits::seconds("--call-timeout", s))
        .transpose()?;
    if !isolate {
        return match timeout {
            Some(_) => Err(opof_sdk::Error::new(
                "--call-timeout needs --isolate: only a planner in a worker process can be stopped",
            )),
            None => Ok(None),
        };
    }
    crate::isolate::Isolation::new(library.to_path_buf(), spec.to_string(), timeout).map(Some)
}
