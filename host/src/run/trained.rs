//! A trained generator outside the engine: the algorithm of a run's newest checkpoint
//! (or of one checkpoint file), restored through its plugin, answering `generate` for
//! problems the caller brings. What the Python package's `Generator` and a user's own
//! program deploy; no domain plugin is needed when the checkpoint records its domain's
//! info.

use std::path::{Path, PathBuf};

use opof_sdk::{Algorithm, DomainInfo, Error, Parameters, Problem, Result};

use crate::{
    plugins::discovery::{Kind, Plugins},
    run::checkpoint::Checkpoint,
    run::dir::{RunDir, Versions},
};

/// A restored generator.
pub struct TrainedGenerator {
    algorithm: Box<dyn Algorithm>,
    info: DomainInfo,
    checkpoint: PathBuf,
    calls: u64,
}

impl TrainedGenerator {
    /// Restores the generator of `path`: a run directory (its newest checkpoint, with
    /// the algorithm library its config names if that is among `plugins`) or a
    /// checkpoint file (its algorithm looked up by name among `plugins`). `algorithm`,
    /// if given, restores the state with another spec of the same algorithm, or with
    /// the recorded spec and the arguments it names (GC's `gc[draw=sample]`, which
    /// samples where the defaults give the mean), as `opof-host eval --algo` does.
    pub fn load(plugins: &Plugins, path: &Path, algorithm: Option<&str>) -> Result<Self> {
        let (checkpoint_path, library, seed) = if path.is_dir() {
            let run = RunDir::open(path)?;
            let config = run.read_config()?;
            let newest = run.newest_checkpoint()?;
            (newest, Some(config.algorithm_library), config.seed)
        } else {
            (path.to_path_buf(), None, 0)
        };
        let checkpoint = Checkpoint::read(&checkpoint_path)?;
        let header = &checkpoint.header;
        let info = match &header.domain_info {
            Some(info) => info.clone(),
            // Checkpoints without the domain's info: ask the domain's plugin.
            None => {
                let (domain, _, _) = crate::commands::create_domain(plugins.reopen(
                    Kind::Domain,
                    None,
                    &header.domain,
                )?)?;
                domain.info()
            }
        };
        let resolved = match algorithm {
            Some(spec) => plugins.resolve(
                Kind::Algorithm,
                &crate::commands::on_recorded(&header.algorithm, spec),
            )?,
            None => plugins.reopen(Kind::Algorithm, library.as_deref(), &header.algorithm)?,
        };
        let version = resolved.library.manifest().version.clone();
        let domain_version = header
            .versions
            .as_ref()
            .map(|v| v.domain_plugin.clone())
            .unwrap_or_default();
        header
            .check_versions(&Versions::current(domain_version, version))
            .map_err(|why| {
                Error::new(format!(
                    "checkpoint {} is unusable: {why}",
                    checkpoint_path.display()
                ))
            })?;
        let mut algorithm = resolved.library.create_algorithm(
            &resolved.spec,
            &info,
            crate::commands::algorithm_seed(seed),
        )?;
        algorithm.load(&checkpoint.algorithm_state).map_err(|e| {
            e.context(format!(
                "cannot restore {} from {}",
                header.algorithm,
                checkpoint_path.display()
            ))
        })?;
        Ok(TrainedGenerator {
            algorithm,
            info,
            calls: header.host.calls,
            checkpoint: checkpoint_path,
        })
    }

    /// The domain the generator was trained on: its spec, parameter spaces and feature
    /// layout.
    pub fn domain(&self) -> &DomainInfo {
        &self.info
    }

    /// The algorithm's canonical spec.
    pub fn algorithm(&self) -> String {
        self.algorithm.info().spec
    }

    /// The checkpoint restored.
    pub fn checkpoint(&self) -> &Path {
        &self.checkpoint
    }

    /// Training planner calls before the checkpoint.
    pub fn calls(&self) -> u64 {
        self.calls
    }

    /// One parameter set per problem, checked against the domain's parameter space.
    /// Problems need only their features (of the domain's layout, also checked); the
    /// payload is the domain's and generators do not read it.
    pub fn generate(&self, problems: &[Problem], seed: u64) -> Result<Vec<Parameters>> {
        let declared: Vec<Vec<usize>> = self.info.features.iter().map(|f| f.kind.shape()).collect();
        for problem in problems {
            let shapes: Vec<Vec<usize>> =
                problem.features.iter().map(|t| t.shape.clone()).collect();
            if shapes != declared {
                return Err(Error::new(format!(
                    "features of shapes {shapes:?} for a generator of {}, whose features are {declared:?}",
                    self.info.spec
                )));
            }
        }
        crate::engine::checked_generate(self.algorithm.as_ref(), &self.info, problems, seed)
    }
}
