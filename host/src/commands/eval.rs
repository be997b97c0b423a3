//! `opof-host eval`: a saved generator on its domain's test problems, again.

use std::path::{Path, PathBuf};

use opof_sdk::{Error, Result};
use serde::Serialize;

use crate::{
    cli::{shared::WORKERS_HELP, Context},
    engine::Evaluator,
    plugins::discovery::{Kind, Plugins},
    run::checkpoint::Checkpoint,
    run::dir::{RunDir, Score},
};

#[derive(Serialize)]
struct Report {
    domain: String,
    algorithm: String,
    checkpoint: String,
    calls: u64,
    problems: usize,
    #[serde(flatten)]
    score: Score,
    baseline: Score,
    #[serde(skip_serializing_if = "Option::is_none")]
    defaults: Option<Score>,
}

/// Evaluate a saved generator on the domain's test problems.
#[derive(clap::Args, Debug)]
pub struct EvalArgs {
    /// A run directory (its newest checkpoint is evaluated).
    pub dir: Option<PathBuf>,
    /// A checkpoint file, instead of a run directory.
    #[arg(long, value_name = "FILE", conflicts_with = "dir")]
    pub checkpoint: Option<PathBuf>,
    /// The domain to evaluate on [default: the checkpoint's; a recorded domain that runs
    /// code the file names, a Python domain py[MODULE:CLASS, ...], is opened only when
    /// named here].
    #[arg(long)]
    pub domain: Option<String>,
    /// The algorithm's spec to evaluate with [default: the checkpoint's]: the same
    /// algorithm, with arguments that do not change its saved state; keyword arguments
    /// alone change the checkpoint's spec (gc[draw=sample]).
    #[arg(long)]
    pub algo: Option<String>,
    #[arg(long, value_name = "N", help = WORKERS_HELP)]
    pub workers: Option<usize>,
    /// Seed of the generator's sampling and the planner calls.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

impl EvalArgs {
    /// Evaluates the generator and formats the report.
    pub fn run(self, context: &Context) -> Result<String> {
        let newest;
        let source = match (&self.dir, &self.checkpoint, &self.algo) {
            (Some(dir), _, None) if self.domain.is_none() => SavedGenerator::Run(dir),
            (Some(dir), _, algo) => {
                newest = RunDir::open(dir)?.newest_checkpoint()?;
                SavedGenerator::Checkpoint {
                    file: &newest,
                    domain: self.domain.as_deref(),
                    algorithm: algo.as_deref(),
                }
            }
            (None, Some(file), algo) => SavedGenerator::Checkpoint {
                file,
                domain: self.domain.as_deref(),
                algorithm: algo.as_deref(),
            },
            (None, None, _) => {
                return Err(Error::new(
                    "eval needs a run directory or --checkpoint FILE",
                ))
            }
        };
        let workers = self.workers.unwrap_or_else(super::cpus);
        run(&context.plugins(), source, workers, self.seed, self.json)
    }
}

/// Where the generator comes from.
pub enum SavedGenerator<'a> {
    /// A run directory (its newest checkpoint).
    Run(&'a Path),
    /// A checkpoint file, with the domain to evaluate on and the algorithm's spec
    /// (the checkpoint's where `None`).
    Checkpoint {
        file: &'a Path,
        domain: Option<&'a str>,
        algorithm: Option<&'a str>,
    },
}

/// Evaluates the generator and formats the report.
pub fn run(
    plugins: &Plugins,
    source: SavedGenerator<'_>,
    workers: usize,
    seed: u64,
    json: bool,
) -> Result<String> {
    let (domain, algorithm, checkpoint_path, calls) = match source {
        SavedGenerator::Run(dir) => {
            let run = RunDir::open(dir)?;
            let config = run.read_config()?;
            let r = super::train::restore(plugins, &run, &config)?;
            (
                r.domain,
                r.algorithm,
                r.path,
                r.checkpoint.header.host.calls,
            )
        }
        SavedGenerator::Checkpoint {
            file,
            domain,
            algorithm,
        } => {
            let checkpoint = Checkpoint::read(file)?;
            // The names in the header are specs to look up, never libraries to load.
            let (domain, _, domain_plugin) = match domain {
                Some(argument) => super::open_domain(plugins, argument)?,
                None => super::create_domain(plugins.reopen(
                    Kind::Domain,
                    None,
                    &checkpoint.header.domain,
                )?)?,
            };
            let resolved = match algorithm {
                Some(argument) => plugins.resolve(
                    Kind::Algorithm,
                    &super::on_recorded(&checkpoint.header.algorithm, argument),
                )?,
                None => plugins.reopen(Kind::Algorithm, None, &checkpoint.header.algorithm)?,
            };
            let (mut algorithm, _, algorithm_plugin) =
                super::create_algorithm(resolved, domain.as_ref(), 0)?;
            let now = crate::run::dir::Versions::current(domain_plugin, algorithm_plugin);
            checkpoint.header.check_versions(&now).map_err(|why| {
                Error::new(format!("checkpoint {} is unusable: {why}", file.display()))
            })?;
            algorithm.load(&checkpoint.algorithm_state).map_err(|e| {
                Error::new(format!(
                    "cannot restore {} from {}: {e}",
                    checkpoint.header.algorithm,
                    file.display()
                ))
            })?;
            (
                domain,
                algorithm,
                file.to_path_buf(),
                checkpoint.header.host.calls,
            )
        }
    };
    let mut evaluator = Evaluator::new(domain.as_ref(), workers, None)?;
    let score = evaluator.generator(
        domain.as_ref(),
        algorithm.as_ref(),
        opof_sdk::util::seed::derive(seed, "eval-command", 0),
    )?;
    let baseline = evaluator.baseline(
        domain.as_ref(),
        opof_sdk::util::seed::derive(seed, "baseline", 0),
    )?;
    let defaults = evaluator.defaults(
        domain.as_ref(),
        opof_sdk::util::seed::derive(seed, "defaults", 0),
    )?;
    let report = Report {
        domain: domain.info().spec,
        algorithm: algorithm.info().spec,
        checkpoint: checkpoint_path.display().to_string(),
        calls,
        problems: evaluator.problems().len(),
        score: Score::from(&score),
        baseline: Score::from(&baseline),
        defaults: defaults.as_ref().map(Score::from),
    };
    if json {
        return Ok(serde_json::to_string(&report).expect("plain data") + "\n");
    }
    let defaults = report
        .defaults
        .as_ref()
        .map_or(String::new(), |d| format!(", defaults {:.4}", d.objective));
    Ok(format!(
        "{} with {} (after {} calls): objective {:.4} (uniform random {:.4}{defaults}) on {} test problems\n",
        report.domain,
        report.algorithm,
        report.calls,
        report.score.objective,
        report.baseline.objective,
        report.problems
    ))
}
