//! `opof-host bench`: the paper's results table as one command. Each (domain,
//! algorithm) pair trains at a scale of the paper's budget, one after the other, each
//! with the workers the paper gave it (at most the machine's CPUs); then `bench.md`
//! sets the paper's figure beside ours (the mean of the last 5 evaluations, as the
//! paper reports), with the calls, the wall time and one plot per domain.
//!
//! With `--seeds N` every pair runs N times (seeds S, S+1, ...), and the table gives
//! the mean across seeds with its 95 % interval; the plots draw one band per
//! algorithm. A bench directory can be run again: finished runs are reused and
//! unfinished or shorter ones resumed, so an interrupted bench continues where it
//! stopped.

mod stats;

use std::{
    fmt::Write as _,
    path::{Path, PathBuf},
};

use opof_sdk::{Error, Reference, Result, Spec};
use serde::Serialize;

use crate::{
    cli::{shared::minutes_as_seconds, Context},
    plugins::discovery::Plugins,
    run::dir::{path_safe, RunDir},
};

/// The paper's grid-world rows, the default domains.
pub const DEFAULT_DOMAINS: [&str; 6] = [
    "RandomWalk2D[5]",
    "RandomWalk2D[11]",
    "RandomWalk2D[21]",
    "Maze2D[5]",
    "Maze2D[11]",
    "Maze2D[21]",
];

/// The paper's two columns, the default algorithms.
pub const DEFAULT_ALGORITHMS: [&str; 2] = ["gc", "smac"];

/// The budget scale of `--quick`: small enough for a test.
pub const QUICK_SCALE: f64 = 0.01;

/// The budget of a domain with no published figure, before scaling.
const DEFAULT_CALLS: u64 = 100_000;

/// The fewest calls a scaled run gets.
const MIN_CALLS: u64 = 100;

/// The paper evaluates every 1000 calls (200 evaluations of a 200K-call run); a
/// scaled run evaluates as often, but at most [`MAX_EVALUATIONS`] times in all (every
/// evaluation writes a checkpoint, and GC's is tens of megabytes), and at least
/// [`LAST`] times after training starts, so that a short run has the paper's statistic.
const PAPER_EVAL_EVERY: u64 = 1000;
const MAX_EVALUATIONS: u64 = 200;

/// How many of the last evaluations (after training started) "ours" averages.
const LAST: usize = 5;

/// The evaluation cadence of a run of `calls` planner calls.
fn eval_every(calls: u64) -> u64 {
    (calls / MAX_EVALUATIONS)
        .max(PAPER_EVAL_EVERY.min(calls / LAST as u64))
        .max(1)
}

/// The paper's results table: train (domain, algorithm) pairs at a scale of the
/// paper's budgets, then write bench.md with the paper's figures beside ours.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// A domain (repeatable) [default: the paper's six grid-world rows].
    #[arg(long = "domain", value_name = "DOMAIN")]
    pub domains: Vec<String>,
    /// An algorithm (repeatable) [default: gc and smac].
    #[arg(long = "algo", value_name = "ALGO")]
    pub algorithms: Vec<String>,
    /// The fraction of the paper's planner-call budgets.
    #[arg(
        long,
        value_name = "X",
        default_value_t = 1.0,
        conflicts_with = "quick"
    )]
    pub scale: f64,
    /// A small bench: 1% of the paper's budgets.
    #[arg(long)]
    pub quick: bool,
    /// Workers of every run [default: the paper's, at most OPOF_CONCURRENCY or the CPUs].
    #[arg(long, value_name = "N")]
    pub workers: Option<usize>,
    /// Seed of the first run of each pair.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Runs per pair (seeds SEED, SEED+1, ...): the table gives their mean with its
    /// 95 % interval.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seeds: u64,
    /// Bound every run by this much wall time too (evaluations included).
    #[arg(long = "minutes", value_name = "MINUTES", value_parser = minutes_as_seconds)]
    pub time_limit_s: Option<f64>,
    /// The bench directory (runs/, plots/, bench.md, bench.json).
    #[arg(long, value_name = "DIR", default_value = "bench")]
    pub out: PathBuf,
}

impl BenchArgs {
    /// Runs the bench.
    pub fn run(mut self, context: &Context) -> Result<String> {
        if self.quick {
            self.scale = QUICK_SCALE;
        }
        let mut plugins = context.plugins();
        // The bench resumes its own runs: their domains are the ones typed here.
        plugins.trust(self.domains.iter().map(String::as_str));
        run(&plugins, self, context.quiet)
    }
}

/// One row of the table: a pair, over its seeds.
#[derive(Serialize)]
struct Row {
    domain: String,
    algorithm: String,
    paper: Option<Reference>,
    /// The mean across seeds of each run's mean of its last evaluations.
    ours: Option<f64>,
    /// The half-width of the 95 % interval of `ours`, with two seeds or more.
    interval: Option<f64>,
    /// Uniform random parameters, the mean across seeds.
    baseline: Option<f64>,
    /// The domain's default parameters, where it declares them.
    defaults: Option<f64>,
    /// Training calls of a run (the most among the seeds).
    calls: u64,
    workers: usize,
    /// Wall time of a run, the mean across seeds.
    wall_s: f64,
    /// The first seed's run directory.
    run: String,
    error: Option<String>,
    seeds: Vec<SeedRun>,
}

/// One run of a pair.
#[derive(Serialize)]
struct SeedRun {
    seed: u64,
    ours: Option<f64>,
    baseline: Option<f64>,
    defaults: Option<f64>,
    calls: u64,
    wall_s: f64,
    run: String,
    error: Option<String>,
}

impl Row {
    /// The row of a pair whose domain could not be opened.
    fn failed(domain: &str, algorithm: &str, error: String) -> Row {
        Row {
            domain: domain.to_string(),
            algorithm: algorithm.to_string(),
            paper: None,
            ours: None,
            interval: None,
            baseline: None,
            defaults: None,
            calls: 0,
            workers: 0,
            wall_s: 0.0,
            run: String::new(),
            error: Some(error),
            seeds: Vec::new(),
        }
    }

    /// The row of a pair from its runs.
    fn from_runs(
        domain: &str,
        algorithm: String,
        paper: Option<Reference>,
        workers: usize,
        runs: Vec<SeedRun>,
    ) -> Row {
        let values =
            |f: fn(&SeedRun) -> Option<f64>| -> Vec<f64> { runs.iter().filter_map(f).collect() };
        let ours = values(|r| r.ours);
        let error = runs
            .iter()
            .find_map(|r| r.error.as_ref().map(|e| format!("seed {}: {e}", r.seed)));
        let walls: Vec<f64> = runs.iter().map(|r| r.wall_s).collect();
        Row {
            domain: domain.to_string(),
            algorithm,
            paper,
            ours: stats::mean(&ours),
            interval: stats::interval_95(&ours),
            baseline: stats::mean(&values(|r| r.baseline)),
            defaults: stats::mean(&values(|r| r.defaults)),
            calls: runs.iter().map(|r| r.calls).max().unwrap_or(0),
            workers,
            wall_s: stats::mean(&walls).unwrap_or(0.0),
            run: runs.first().map_or_else(String::new, |r| r.run.clone()),
            error: match runs.len() {
                1 => runs[0].error.clone(),
                _ => error,
            },
            seeds: runs,
        }
    }
}

/// The budget and workers of `algorithm` on a domain with `references`, at `scale`.
fn budget(
    references: &[Reference],
    algorithm: &str,
    scale: f64,
    workers: Option<usize>,
) -> (Option<Reference>, u64, usize) {
    let paper = references
        .iter()
        .find(|r| r.algorithm == algorithm)
        .cloned();
    let like = paper.as_ref().or(references.first());
    let full = like.map_or(DEFAULT_CALLS, |r| r.calls);
    let calls = ((full as f64 * scale).round() as u64).max(MIN_CALLS);
    let cpus = super::cpus();
    let workers = workers.unwrap_or_else(|| like.map_or(cpus, |r| r.workers.min(cpus)));
    (paper, calls, workers.max(1))
}

/// The mean objective of the last [`LAST`] evaluations of `(calls, objective)`, leaving
/// out the one before training whenever there are others.
fn last_mean(evals: &[(u64, f64)]) -> Option<f64> {
    let trained: Vec<f64> = evals.iter().filter(|e| e.0 > 0).map(|e| e.1).collect();
    let objectives = match trained.is_empty() {
        true => evals.iter().map(|e| e.1).collect(),
        false => trained,
    };
    let tail = &objectives[objectives.len().saturating_sub(LAST)..];
    (!tail.is_empty()).then(|| tail.iter().sum::<f64>() / tail.len() as f64)
}

/// The run directory of a pair and seed: `runs/DOMAIN-ALGORITHM`, with `-seedS` for
/// every seed but 0.
fn run_dir(out: &Path, domain: &str, algorithm: &str, seed: u64) -> PathBuf {
    let seed = match seed {
        0 => String::new(),
        s => format!("-seed{s}"),
    };
    out.join("runs").join(format!(
        "{}-{}{seed}",
        path_safe(domain),
        path_safe(algorithm)
    ))
}

/// Whether a run is done: finished with its calls, or with its time used up.
fn is_done(summary: &crate::run::dir::Summary, calls: u64, time_limit_s: Option<f64>) -> bool {
    let out_of_time = time_limit_s.is_some_and(|limit| summary.wall_s >= limit);
    summary.status == "finished" && (summary.calls >= calls || out_of_time)
}

/// Trains (or reuses, or resumes) every seed of one pair; the row says how it went.
fn bench_pair(
    plugins: &Plugins,
    args: &BenchArgs,
    domain: &str,
    references: &[Reference],
    algorithm: &str,
    quiet: bool,
) -> Row {
    let name = Spec::parse(algorithm).map_or_else(|_| algorithm.to_string(), |s| s.name);
    let (paper, calls, workers) = budget(references, &name, args.scale, args.workers);
    let mut canonical = algorithm.to_string();
    let runs: Vec<SeedRun> = (0..args.seeds.max(1))
        .map(|k| {
            let seed = args.seed + k;
            let run = bench_seed(
                plugins, args, domain, algorithm, seed, calls, workers, quiet,
            );
            if let Some(name) = run.1 {
                canonical = name;
            }
            run.0
        })
        .collect();
    Row::from_runs(domain, canonical, paper, workers, runs)
}

/// Trains (or reuses, or resumes) one run; returns it and the algorithm's canonical
/// spec once a summary exists.
#[allow(clippy::too_many_arguments)]
fn bench_seed(
    plugins: &Plugins,
    args: &BenchArgs,
    domain: &str,
    algorithm: &str,
    seed: u64,
    calls: u64,
    workers: usize,
    quiet: bool,
) -> (SeedRun, Option<String>) {
    let dir = run_dir(&args.out, domain, algorithm, seed);
    let mut run = SeedRun {
        seed,
        ours: None,
        baseline: None,
        defaults: None,
        calls,
        wall_s: 0.0,
        run: dir.display().to_string(),
        error: None,
    };
    let done = RunDir::open(&dir).and_then(|run| run.read_summary());
    let extension = || super::train::Extension {
        calls: Some(calls),
        time_limit_s: args.time_limit_s,
        ..Default::default()
    };
    let result = match done {
        Ok(summary) if is_done(&summary, calls, args.time_limit_s) => Ok(()),
        Ok(_) => super::train::resume(plugins, &dir, extension(), quiet).map(drop),
        Err(_) if dir.join("config.json").is_file() => {
            super::train::resume(plugins, &dir, extension(), quiet).map(drop)
        }
        Err(_) => super::train::train(
            plugins,
            super::train::NewRun {
                domain,
                algorithm,
                calls,
                workers: Some(workers),
                seed,
                eval_every: eval_every(calls),
                time_limit_s: args.time_limit_s,
                out: Some(dir.clone()),
                command: vec![
                    "opof-host".into(),
                    "bench".into(),
                    format!("--scale={}", args.scale),
                ],
                isolate: super::Isolate::default(),
                broker: None,
            },
            quiet,
        )
        .map(drop),
    };
    if let Err(e) = result {
        run.error = Some(e.to_string());
    }
    let Ok(summary) = RunDir::open(&dir).and_then(|run| run.read_summary()) else {
        return (run, None);
    };
    let objectives: Vec<(u64, f64)> = (summary.evals.iter())
        .map(|e| (e.calls, e.objective))
        .collect();
    run.ours = last_mean(&objectives);
    run.baseline = summary.baseline.map(|b| b.objective);
    run.defaults = summary.defaults.map(|b| b.objective);
    run.calls = summary.calls;
    run.wall_s = summary.wall_s;
    (run, Some(summary.algorithm))
}

/// Runs the bench; writes `bench.md`, `bench.json` and the plots into `args.out`.
pub fn run(plugins: &Plugins, args: BenchArgs, quiet: bool) -> Result<String> {
    if !(args.scale.is_finite() && args.scale > 0.0) {
        return Err(Error::new(format!(
            "--scale must be a positive fraction of the paper's budgets, got {}",
            args.scale
        )));
    }
    if !(1..=crate::limits::MAX_BENCH_SEEDS).contains(&args.seeds) {
        return Err(Error::new(format!(
            "--seeds must be between 1 and {}, got {}",
            crate::limits::MAX_BENCH_SEEDS,
            args.seeds
        )));
    }
    let or_default = |given: &[String], default: &[&str]| match given.is_empty() {
        true => default.iter().map(|s| s.to_string()).collect(),
        false => given.to_vec(),
    };
    let domains = or_default(&args.domains, &DEFAULT_DOMAINS);
    let algorithms = or_default(&args.algorithms, &DEFAULT_ALGORITHMS);
    std::fs::create_dir_all(&args.out)
        .map_err(|e| Error::new(format!("cannot create {}: {e}", args.out.display())))?;
    let mut rows = Vec::new();
    let mut plots = Vec::new();
    for domain_argument in &domains {
        let opened = super::open_domain(plugins, domain_argument).map(|(d, _, _)| d.info());
        let info = match opened {
            Ok(info) => info,
            Err(e) => {
                for algorithm in &algorithms {
                    rows.push(Row::failed(domain_argument, algorithm, e.to_string()));
                }
                continue;
            }
        };
        let first = rows.len();
        for algorithm in &algorithms {
            rows.push(bench_pair(
                plugins,
                &args,
                domain_argument,
                &info.references,
                algorithm,
                quiet,
            ));
        }
        let drawn: Vec<Vec<PathBuf>> = rows[first..]
            .iter()
            .map(|r| {
                (r.seeds.iter())
                    .filter(|s| s.ours.is_some())
                    .map(|s| PathBuf::from(&s.run))
                    .collect::<Vec<_>>()
            })
            .filter(|dirs| !dirs.is_empty())
            .collect();
        if !drawn.is_empty() {
            // Dots would be taken for the start of an extension.
            let stem = (args.out.join("plots")).join(path_safe(&info.spec).replace('.', "_"));
            match args.seeds > 1 {
                true => super::plot::bands(&drawn, &stem)?,
                false => super::plot::run(&drawn.concat(), &stem)?,
            };
            plots.push((info.spec.clone(), stem));
        }
    }
    let markdown = table(&args, &rows, &plots);
    crate::run::dir::write_atomic(&args.out.join("bench.md"), markdown.as_bytes())?;
    let json = serde_json::to_vec_pretty(&rows).expect("plain data");
    crate::run::dir::write_atomic(&args.out.join("bench.json"), &json)?;
    let failed = rows.iter().filter(|r| r.error.is_some()).count();
    let written = args.out.join("bench.md");
    if failed > 0 {
        return Err(Error::new(format!(
            "{failed} of {} bench runs failed (see {}); run the same bench again to resume them",
            rows.len(),
            written.display()
        )));
    }
    Ok(markdown + &failures(&rows) + &format!("\nwritten to {}\n", written.display()))
}

/// A line for each run whose planner calls failed: how many, and the most frequent
/// kinds of reason among the first failures its summary recorded.
fn failures(rows: &[Row]) -> String {
    let mut out = String::new();
    for run in rows.iter().flat_map(|r| &r.seeds) {
        let Ok(summary) = RunDir::open(Path::new(&run.run)).and_then(|d| d.read_summary()) else {
            continue;
        };
        if summary.failed_calls == 0 {
            continue;
        }
        let mut kinds = crate::run::state::FailureKinds::default();
        for (_, message) in &summary.failures {
            kinds.count(message);
        }
        out.push_str(&format!(
            "\n{}: {} of {} training calls failed; of the first {}: {}\n",
            run.run,
            summary.failed_calls,
            summary.calls,
            summary.failures.len(),
            kinds.summary()
        ));
    }
    out
}

/// `1.2 s`, `3.4 min`, `1.5 h`.
fn duration(seconds: f64) -> String {
    match seconds {
        s if s >= 5400.0 => format!("{:.1} h", s / 3600.0),
        s if s >= 90.0 => format!("{:.1} min", s / 60.0),
        s => format!("{s:.1} s"),
    }
}

/// `bench.md`.
fn table(args: &BenchArgs, rows: &[Row], plots: &[(String, PathBuf)]) -> String {
    let number = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{v:.3}"));
    let mut out = String::from("# opof-rs bench\n\n");
    let seeds = match args.seeds {
        1 => format!("seed {}", args.seed),
        n => format!("seeds {} to {}", args.seed, args.seed + n - 1),
    };
    let time = args.time_limit_s.map_or(String::new(), |s| {
        format!(", at most {} per run", duration(s))
    });
    let _ = writeln!(
        out,
        "Budgets at {} of the paper's{time} ({seeds}, {} CPUs, {}). A run evaluates every \
         {PAPER_EVAL_EVERY} calls, as the paper did, or at most {MAX_EVALUATIONS} times, and \
         at least {LAST} times after training starts. \
         \"ours\" is the mean test objective of a run's last {LAST} evaluations, as the \
         paper reports, averaged over the seeds, with the half-width of its 95 % interval \
         across seeds (Student's t); \"uniform random\" and \"defaults\" are uniform random \
         and the planner's default parameters on the same test problems. Calls and wall \
         time are those of one run. Paper times are training hours on a 24-thread CPU and \
         an RTX 3060.\n",
        args.scale,
        super::cpus(),
        crate::plugins::registry::HOST_TARGET,
    );
    out.push_str("| domain | algorithm | paper | ours | ± 95 % | seeds | uniform random | defaults | calls | workers | wall | paper time |\n");
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for row in rows {
        let paper = row.paper.as_ref();
        let ours = match &row.error {
            Some(e) => format!("failed: {}", e.replace('|', "\\|")),
            None => number(row.ours),
        };
        let finished = row.seeds.iter().filter(|s| s.ours.is_some()).count();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            row.domain,
            row.algorithm,
            number(paper.map(|p| p.objective)),
            ours,
            number(row.interval),
            finished,
            number(row.baseline),
            number(row.defaults),
            row.calls,
            row.workers,
            duration(row.wall_s),
            paper
                .and_then(|p| p.hours)
                .map_or("—".into(), |h| format!("{h} h")),
        );
    }
    for (domain, stem) in plots {
        let relative = |ext: &str| {
            let file = stem.with_extension(ext);
            file.strip_prefix(&args.out)
                .map_or(file.clone(), Path::to_path_buf)
                .display()
                .to_string()
        };
        let _ = write!(
            out,
            "\n## {domain}\n\n![{domain}]({}) ([SVG]({}))\n",
            relative("png"),
            relative("svg")
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(algorithm: &str, calls: u64) -> Reference {
        Reference {
            source: "OPOF paper, Table 2".into(),
            algorithm: algorithm.into(),
            objective: -0.5,
            calls,
            workers: 8,
            hours: Some(1.0),
        }
    }

    #[test]
    fn budgets_scale_the_paper_s() {
        let refs = [reference("gc", 200_000), reference("smac", 150_000)];
        let (paper, calls, workers) = budget(&refs, "smac", 0.01, Some(3));
        assert_eq!(paper.unwrap().algorithm, "smac");
        assert_eq!((calls, workers), (1500, 3));
        // An algorithm the paper did not run gets the domain's budget.
        let (paper, calls, _) = budget(&refs, "cmaes", 0.5, None);
        assert!(paper.is_none());
        assert_eq!(calls, 100_000);
        // No references at all: the default budget, never fewer than MIN_CALLS.
        assert_eq!(budget(&[], "random", 0.0001, None).1, MIN_CALLS);
        assert_eq!(budget(&[], "random", 1.0, None).1, DEFAULT_CALLS);
        assert!(budget(&refs, "gc", 1.0, None).2 <= 8);
    }

    #[test]
    fn ours_is_the_mean_of_the_last_five() {
        assert_eq!(last_mean(&[]), None);
        assert_eq!(last_mean(&[(0, -2.0)]), Some(-2.0));
        assert_eq!(last_mean(&[(0, -2.0), (10, -1.0), (20, -0.5)]), Some(-0.75));
        let long: Vec<(u64, f64)> = [-9.0, -1.0, -1.0, -1.0, -1.0, -0.5]
            .iter()
            .enumerate()
            .map(|(i, &o)| (i as u64 + 1, o))
            .collect();
        assert_eq!(last_mean(&long), Some(-0.9));
        assert_eq!(eval_every(200_000), 1000);
        assert_eq!(eval_every(5_000), 1000);
        assert_eq!(eval_every(2_000), 400);
        assert_eq!(eval_every(1_000_000), 5000);
        assert_eq!(eval_every(300), 60);
        assert_eq!(eval_every(3), 1);
        assert_eq!(duration(12.34), "12.3 s");
        assert_eq!(duration(600.0), "10.0 min");
        assert_eq!(duration(7200.0), "2.0 h");
    }
}
