//! `opof-host plot DIR... [--out STEM]`: several runs on one figure, to compare
//! algorithms or settings on a domain.

use std::path::{Path, PathBuf};

use opof_sdk::{Error, Result};

use crate::{
    run::dir::{RunConfig, RunDir, Summary},
    run::plot::{bands_figure, runs_figure, RunLine},
};

/// The legend label of each run: its algorithm, with the seed or the directory added
/// where that alone would not tell runs apart.
fn labels(runs: &[(PathBuf, RunConfig, Summary)]) -> Vec<String> {
    let count = |f: &dyn Fn(&(PathBuf, RunConfig, Summary)) -> String, label: &str| {
        runs.iter().filter(|r| f(r) == label).count()
    };
    let by_algorithm = |r: &(PathBuf, RunConfig, Summary)| r.1.algorithm.clone();
    let with_seed = |r: &(PathBuf, RunConfig, Summary)| format!("{} s{}", r.1.algorithm, r.1.seed);
    runs.iter()
        .map(|run| {
            let plain = by_algorithm(run);
            if count(&by_algorithm, &plain) == 1 {
                return plain;
            }
            let seeded = with_seed(run);
            if count(&with_seed, &seeded) == 1 {
                return seeded;
            }
            let name = run.0.file_name().map_or_else(
                || run.0.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            format!("{plain} ({name})")
        })
        .collect()
}

type Run = (PathBuf, RunConfig, Summary);

fn read(dirs: &[PathBuf]) -> Result<Vec<Run>> {
    dirs.iter()
        .map(|dir| {
            let run = RunDir::open(dir)?;
            Ok((dir.clone(), run.read_config()?, run.read_summary()?))
        })
        .collect()
}

fn line((_, config, summary): &Run, label: String) -> RunLine<'_> {
    RunLine {
        label,
        domain: &config.domain,
        evals: &summary.evals,
        baseline: summary.baseline.as_ref().map(|b| b.objective),
        defaults: summary.defaults.as_ref().map(|b| b.objective),
        references: &config.references,
    }
}

fn written(stem: &Path) -> String {
    format!(
        "{}\n{}\n",
        stem.with_extension("svg").display(),
        stem.with_extension("png").display()
    )
}

/// Draw several runs on one figure (SVG and PNG): test objective against planner
/// calls and wall time, with baselines and published figures.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// The run directories.
    #[arg(value_name = "DIR", required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where to write: STEM.svg and STEM.png.
    #[arg(long, value_name = "STEM", default_value = "compare")]
    pub out: PathBuf,
}

impl PlotArgs {
    /// Draws the figure; returns what it wrote.
    pub fn run(self) -> Result<String> {
        run(&self.dirs, &self.out)
    }
}

/// Draws the runs in `dirs` to `STEM.svg` and `STEM.png`; returns what it wrote.
pub fn run(dirs: &[PathBuf], stem: &Path) -> Result<String> {
    if dirs.is_empty() {
        return Err(Error::new("plot needs at least one run directory"));
    }
    let runs = read(dirs)?;
    let lines: Vec<RunLine> = (runs.iter().zip(labels(&runs)))
        .map(|(run, label)| line(run, label))
        .collect();
    runs_figure(&lines).write(stem)?;
    Ok(written(stem))
}

/// Draws groups of runs (the seeds of each algorithm) as one band each, to
/// `STEM.svg` and `STEM.png`; returns what it wrote.
pub fn bands(groups: &[Vec<PathBuf>], stem: &Path) -> Result<String> {
    let runs: Vec<Vec<Run>> = groups.iter().map(|g| read(g)).collect::<Result<_>>()?;
    let lines: Vec<Vec<RunLine>> = (runs.iter())
        .map(|g| g.iter().map(|r| line(r, r.1.algorithm.clone())).collect())
        .collect();
    bands_figure(&lines).write(stem)?;
    Ok(written(stem))
}
