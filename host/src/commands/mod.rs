//! One module per command, each with its flags (a clap `Args` struct) and its `run`:
//! the glue between the command line, the plugins, the engine and the run directory.

pub mod bench;
pub mod eval;
pub mod list;
pub mod ping;
pub mod planner_process;
pub mod plot;
pub mod plugin;
pub mod probe;
pub mod render;
pub mod train;
pub mod worker;

use std::sync::Arc;

use opof_sdk::{util::seed, Algorithm, Domain, Result};

use crate::{
    broker::{
        dispatch::{Dispatcher, Target},
        BrokerSettings,
    },
    engine::PlannerSource,
    plugins::discovery::{Kind, Plugins, Resolved},
};

/// The seed an algorithm is created with, derived from the run seed.
pub fn algorithm_seed(run_seed: u64) -> u64 {
    seed::derive(run_seed, "algorithm", 0)
}

/// The CPUs the host may use: `OPOF_CONCURRENCY` (as in the original), else the
/// number of CPUs.
pub fn cpus() -> usize {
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
    crate::limits::check_objective_range(&domain.info())?;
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

/// The spec a saved state is restored with when the user names `given` for it
/// (`eval --algo`, `resume --algo`, `Generator.load(algo=)`): where `given` names the
/// recorded spec's algorithm with keyword arguments only (`gc[draw=sample]`), the
/// recorded spec with those arguments set; otherwise `given` as written.
pub fn on_recorded(recorded: &str, given: &str) -> String {
    use opof_sdk::spec::Spec;
    let (Ok(mut spec), Ok(changes)) = (Spec::parse(recorded), Spec::parse(given)) else {
        return given.to_string();
    };
    if spec.name != changes.name || changes.args.iter().any(|a| a.key.is_none()) {
        return given.to_string();
    }
    for change in changes.args {
        match spec.args.iter_mut().find(|a| a.key == change.key) {
            Some(arg) => arg.value = change.value,
            None => spec.args.push(change),
        }
    }
    let args: Vec<String> = spec.args.iter().map(ToString::to_string).collect();
    format!("{}[{}]", spec.name, args.join(", "))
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

/// Where a run's or a probe's planners come from: the domain's own in-process
/// planners (no source), worker processes of this host (`--isolate`), or brokered
/// workers (`--broker`).
pub struct Placement {
    /// The planners' source, if not the domain itself.
    pub source: Option<Arc<dyn PlannerSource>>,
    /// The broker client, for brokered calls.
    pub dispatcher: Option<Arc<Dispatcher>>,
}

/// A brokered placement's run: its id on the broker and the domain's plugin.
pub struct BrokeredRun<'a> {
    /// The broker.
    pub settings: &'a BrokerSettings,
    /// The run's id on the broker.
    pub run: &'a str,
    /// The domain's plugin name.
    pub plugin: &'a str,
    /// The plugin's version.
    pub version: &'a str,
}

/// The placement that `--isolate`, `--call-timeout SECONDS` and `--broker` ask for,
/// for the domain `spec` of `library`.
pub fn place(
    isolate: Isolate,
    library: &std::path::Path,
    spec: &str,
    broker: Option<BrokeredRun<'_>>,
) -> Result<Placement> {
    let timeout = isolate
        .call_timeout_s
        .map(|s| crate::limits::seconds("--call-timeout", s))
        .transpose()?;
    if let Some(brokered) = broker {
        if isolate.isolate {
            return Err(opof_sdk::Error::new(
                "--isolate is for local workers: brokered workers run every call in a worker process already (drop --isolate)",
            ));
        }
        let target = Target {
            plugin: brokered.plugin.to_string(),
            version: brokered.version.to_string(),
            spec: spec.to_string(),
            timeout_s: isolate.call_timeout_s,
        };
        let dispatcher = Dispatcher::connect(brokered.settings, brokered.run, target)?;
        return Ok(Placement {
            source: Some(Arc::new(dispatcher.clone())),
            dispatcher: Some(dispatcher),
        });
    }
    if !isolate.isolate {
        // The domain's own planners, given the limit if they keep one (else refused
        // when the first is made, before any call).
        return Ok(Placement {
            source: timeout.map(|limit| {
                Arc::new(crate::engine::TimeLimit::new(limit, spec)) as Arc<dyn PlannerSource>
            }),
            dispatcher: None,
        });
    }
    let isolation =
        crate::isolate::Isolation::new(library.to_path_buf(), spec.to_string(), timeout)?;
    Ok(Placement {
        source: Some(Arc::new(isolation)),
        dispatcher: None,
    })
}

/// How many calls to keep in flight: `--workers` if given, else the CPUs the
/// learner's `learner_threads` leave (at least one), or for a brokered run the slots of
/// the workers that answer (which must include one with the run's plugin, or the run
/// does not start).
pub fn window(
    workers: Option<usize>,
    dispatcher: Option<&Dispatcher>,
    learner_threads: usize,
) -> Result<usize> {
    match (workers, dispatcher) {
        (workers, Some(dispatcher)) => {
            let slots = dispatcher.wait_for_workers()?;
            Ok(workers.unwrap_or_else(|| crate::broker::in_flight(slots)))
        }
        (Some(workers), None) => Ok(workers),
        (None, None) => Ok(cpus().saturating_sub(learner_threads).max(1)),
    }
}

/// The name of the plugin the library at `path` holds.
pub fn plugin_name(path: &std::path::Path) -> Result<String> {
    Ok(opof_sdk::abi::PluginLibrary::open(path)?
        .manifest()
        .plugin
        .clone())
}

/// A new run's id on the broker: unique to this machine, process and moment.
pub fn new_run_id() -> String {
    use sha2::Digest;
    let host = crate::broker::host_name("");
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let digest = sha2::Sha256::digest(format!("{host}/{}/{now}", std::process::id()));
    let hex: String = digest[..8].iter().map(|b| format!("{b:02x}")).collect();
    format!("r{hex}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_given_spec_of_keywords_changes_the_recorded_one() {
        let recorded = "gc[latent=32, blocks=1, draw=mean]";
        assert_eq!(
            on_recorded(recorded, "gc[draw=sample, device=cpu]"),
            "gc[latent=32, blocks=1, draw=sample, device=cpu]"
        );
        // Another algorithm, positional arguments or a library path: as written.
        for given in [
            "smac[seed=1]",
            "gc[32]",
            "lib/libopof_gc.so:gc[draw=sample]",
        ] {
            assert_eq!(on_recorded(recorded, given), given);
        }
    }
}
