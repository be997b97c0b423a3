//! The run directory: `config.json`, `summary.json`, `eval.csv` and `checkpoints/`.

use std::{
    io::Write,
    path::{Path, PathBuf},
};

use opof_sdk::{Error, Reference, Result};
use serde::{Deserialize, Serialize};

use crate::{
    limits,
    run::plot::{runs_figure, RunLine},
    run::state::{number, Evaluation, HostState, LearnerTime},
};

/// How many checkpoints a run keeps (the newest).
pub const KEEP_CHECKPOINTS: usize = 3;

/// The lock of a run directory, held until dropped (see [`RunDir::lock`]).
pub struct RunLock {
    _file: std::fs::File,
}

/// `config.json`: what was run, so that `resume` and `eval` can rebuild it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunConfig {
    /// Canonical spec of the domain.
    pub domain: String,
    /// Canonical spec of the algorithm.
    pub algorithm: String,
    /// The library the domain came from.
    pub domain_library: PathBuf,
    /// The library the algorithm came from.
    pub algorithm_library: PathBuf,
    /// The run seed.
    pub seed: u64,
    /// Planner worker threads.
    pub workers: usize,
    /// The threads the algorithm's learner keeps busy ([`AlgorithmInfo::threads`]).
    ///
    /// [`AlgorithmInfo::threads`]: opof_sdk::AlgorithmInfo::threads
    #[serde(default)]
    pub learner_threads: usize,
    /// The budget in training planner calls.
    pub calls: u64,
    /// Training calls between evaluations.
    pub eval_every: u64,
    /// The budget in wall-clock seconds over every session of the run, if any
    /// (`--minutes`): the run also finishes once it has trained that long.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit_s: Option<f64>,
    /// Versions of the host, the SDK and both plugins.
    pub versions: Versions,
    /// The command line that started the run.
    pub command: Vec<String>,
    /// Whether planners run in worker processes (`--isolate`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub isolate: bool,
    /// The longest a planner call may take, in seconds (`--call-timeout`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub call_timeout_s: Option<f64>,
    /// The domain's published figures, drawn in the plots.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub references: Vec<Reference>,
    /// Where the planner calls go when they run on brokered workers (`--broker`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub broker: Option<RunBroker>,
}

/// A brokered run's connection (its password is never written: give it again with
/// `--password` or `OPOF_BROKER_PASSWORD`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunBroker {
    /// The server's URL.
    pub url: String,
    /// The run's id on the broker (its subjects and call ids).
    pub run: String,
    /// The domain's plugin name, which workers must have.
    pub plugin: String,
    /// A credentials file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub creds: Option<PathBuf>,
    /// A user name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub user: Option<String>,
    /// The certificate authority of the server's TLS certificate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tls_ca: Option<PathBuf>,
    /// Seconds the broker may be away before the run stops.
    pub timeout_s: f64,
}

impl RunConfig {
    /// Refuses settings a run cannot have (the flags' bounds in [`crate::limits`]),
    /// before a run directory is made from them and whenever one is read.
    pub fn validate(&self) -> Result<()> {
        if self.calls == 0 {
            return Err(Error::new("--calls must be at least 1"));
        }
        if self.eval_every == 0 {
            return Err(Error::new("--eval-every must be at least 1"));
        }
        limits::workers(self.workers)?;
        if let Some(limit) = self.time_limit_s {
            limits::seconds("--minutes (time_limit_s)", limit)?;
        }
        if let Some(timeout) = self.call_timeout_s {
            limits::seconds("--call-timeout", timeout)?;
        }
        if let Some(broker) = &self.broker {
            limits::seconds("--broker-timeout", broker.timeout_s)?;
            if broker.run.is_empty() || crate::broker::token(&broker.run) != broker.run {
                return Err(Error::new(format!(
                    "the broker run id '{}' is not one subject token (letters, digits, '-' and '_')",
                    broker.run
                )));
            }
        }
        Ok(())
    }
}

/// Versions recorded in `config.json` and in checkpoints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Versions {
    /// opof-host.
    pub host: String,
    /// opof-sdk.
    pub sdk: String,
    /// `plugin version` of the domain's library.
    pub domain_plugin: String,
    /// `plugin version` of the algorithm's library.
    pub algorithm_plugin: String,
}

impl Versions {
    /// This host and SDK, with the given plugin versions.
    pub fn current(domain_plugin: String, algorithm_plugin: String) -> Self {
        Versions {
            host: env!("CARGO_PKG_VERSION").into(),
            sdk: opof_sdk::abi::SDK_VERSION.into(),
            domain_plugin,
            algorithm_plugin,
        }
    }
}

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Canonical spec of the domain.
    pub domain: String,
    /// Canonical spec of the algorithm.
    pub algorithm: String,
    /// The run seed.
    pub seed: u64,
    /// `running`, `finished`, or `failed` (then `error` says why).
    pub status: String,
    /// Why the run failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Training planner calls done.
    pub calls: u64,
    /// Of those, calls whose planner failed.
    pub failed_calls: u64,
    /// The first failed calls: proposal number and the planner's message.
    pub failures: Vec<(u64, String)>,
    /// Wall-clock seconds of the run, over every session.
    #[serde(deserialize_with = "number::f64_or_nan")]
    pub wall_s: f64,
    /// Every evaluation.
    pub evals: Vec<Evaluation>,
    /// The last evaluation.
    #[serde(rename = "final")]
    pub last: Option<Score>,
    /// Uniform random parameters on the same test problems.
    pub baseline: Option<Score>,
    /// The domain's default parameters on the same test problems, if it has them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub defaults: Option<Score>,
    /// The algorithm's last diagnostics.
    #[serde(deserialize_with = "number::pairs_or_nan")]
    pub diagnostics: Vec<(String, f64)>,
    /// Training calls per second of wall time over the whole run.
    #[serde(default, deserialize_with = "number::f64_or_nan")]
    pub calls_per_s: f64,
    /// Where the learner's time went while training calls ran.
    #[serde(default)]
    pub learner: LearnerTime,
    /// The CPUs, planner workers and learner threads of the run, and a note when the
    /// workers and the learner want more CPUs than there are (local runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads: Option<ThreadUse>,
    /// How the broker carried the calls of this session, for brokered runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub broker: Option<crate::broker::dispatch::BrokerStats>,
}

/// `{objective, metrics}` of an evaluation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Score {
    /// Mean objective.
    #[serde(deserialize_with = "number::f64_or_nan")]
    pub objective: f64,
    /// Mean metrics.
    #[serde(deserialize_with = "number::map_or_nan")]
    pub metrics: std::collections::BTreeMap<String, f64>,
}

impl From<&Evaluation> for Score {
    fn from(e: &Evaluation) -> Self {
        Score {
            objective: e.objective,
            metrics: e.metrics.clone(),
        }
    }
}

impl Summary {
    /// The summary of a run in `state`.
    pub fn new(
        config: &RunConfig,
        state: &HostState,
        status: &Status,
        broker: Option<crate::broker::dispatch::BrokerStats>,
    ) -> Self {
        Summary {
            domain: config.domain.clone(),
            algorithm: config.algorithm.clone(),
            seed: config.seed,
            status: status.word().into(),
            error: match status {
                Status::Failed(e) => Some(e.to_string()),
                _ => None,
            },
            calls: state.calls,
            failed_calls: state.failed_calls,
            failures: state.failures.clone(),
            wall_s: state.wall_s,
            evals: state.evals.clone(),
            last: state.evals.last().map(Score::from),
            baseline: state.baseline.as_ref().map(Score::from),
            defaults: state.defaults.as_ref().map(Score::from),
            diagnostics: state.diagnostics.clone(),
            calls_per_s: match state.wall_s {
                w if w > 0.0 => state.calls as f64 / w,
                _ => 0.0,
            },
            learner: state.learner.clone(),
            threads: ThreadUse::of(config),
            broker,
        }
    }
}

/// How a local run used the machine's CPUs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThreadUse {
    /// The CPUs available to the host.
    pub cpus: usize,
    /// Planner workers.
    pub workers: usize,
    /// Threads the learner keeps busy.
    pub learner: usize,
    /// Set when workers and learner together want more CPUs than there are.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl ThreadUse {
    /// The use of `config`'s run on this machine; `None` for a brokered run, whose
    /// planners run elsewhere.
    pub fn of(config: &RunConfig) -> Option<ThreadUse> {
        if config.broker.is_some() {
            return None;
        }
        let cpus = crate::commands::cpus();
        let (workers, learner) = (config.workers, config.learner_threads);
        Some(ThreadUse {
            cpus,
            workers,
            learner,
            note: (workers + learner > cpus).then(|| {
                format!(
                    "{workers} planner workers and {learner} learner thread(s) share {cpus} CPUs: the learner and the planners slow each other down, and the learner does not train while calls run (the default leaves the learner's threads free)"
                )
            }),
        })
    }
}

/// Where a run stands, for `summary.json`.
pub enum Status<'a> {
    /// Still training.
    Running,
    /// Reached its budget.
    Finished,
    /// Stopped by an error.
    Failed(&'a Error),
}

impl Status<'_> {
    fn word(&self) -> &'static str {
        match self {
            Status::Running => "running",
            Status::Finished => "finished",
            Status::Failed(_) => "failed",
        }
    }
}

/// A run directory.
#[derive(Clone, Debug)]
pub struct RunDir {
    path: PathBuf,
}

fn io_error(what: &str, path: &Path, e: std::io::Error) -> Error {
    Error::new(format!("cannot {what} {}: {e}", path.display()))
}

/// `spec` as part of a file name: letters, digits, `-` and `.` kept, the rest `_`
/// (`Maze2D[5]` becomes `Maze2D_5`).
pub fn path_safe(spec: &str) -> String {
    spec.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect::<String>()
        .trim_matches('_')
        .to_string()
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("tmp");
    let mut file = std::fs::File::create(&tmp).map_err(|e| io_error("write", &tmp, e))?;
    file.write_all(bytes)
        .and_then(|_| file.sync_all())
        .map_err(|e| io_error("write", &tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| io_error("write", path, e))
}

fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value).expect("plain data");
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| io_error("read", path, e))?;
    serde_json::from_str(&text).map_err(|e| {
        Error::new(format!(
            "{} is malformed ({e}): was it written by opof-host?",
            path.display()
        ))
    })
}

impl RunDir {
    /// Creates a new run directory; refuses one that already holds a run.
    pub fn create(path: &Path) -> Result<Self> {
        if path.join("config.json").exists() {
            return Err(Error::new(format!(
                "{} already holds a run: continue it with opof-host resume {0}, or choose another --out",
                path.display()
            )));
        }
        std::fs::create_dir_all(path.join("checkpoints"))
            .map_err(|e| io_error("create", path, e))?;
        Ok(RunDir {
            path: path.to_path_buf(),
        })
    }

    /// Takes the run's lock (`DIR/lock`, holding the owner's process id) for as long as
    /// the returned guard lives, so that two processes never train one run at once. The
    /// lock is the operating system's (`flock`): it is released when its process
    /// ends, however it ends.
    pub fn lock(&self) -> Result<RunLock> {
        let path = self.path.join("lock");
        let taken = crate::file_lock::try_lock(&path).map_err(|e| io_error("open", &path, e))?;
        let Some(mut file) = taken else {
            let holder = std::fs::read_to_string(&path).unwrap_or_default();
            let holder = match holder.trim() {
                "" => "another process".to_string(),
                pid => format!("process {pid}"),
            };
            return Err(Error::new(format!(
                "{} is in use by {holder} (an opof-host train or resume of this run): wait for it to end or stop it",
                self.path.display()
            )));
        };
        let written = file
            .set_len(0)
            .and_then(|()| write!(file, "{}", std::process::id()))
            .and_then(|()| file.flush());
        written.map_err(|e| io_error("write", &path, e))?;
        Ok(RunLock { _file: file })
    }

    /// Opens an existing run directory.
    pub fn open(path: &Path) -> Result<Self> {
        if !path.join("config.json").is_file() {
            return Err(Error::new(format!(
                "{} is not a run directory (no config.json): give the --out folder of an opof-host train run",
                path.display()
            )));
        }
        Ok(RunDir {
            path: path.to_path_buf(),
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `config.json`.
    pub fn write_config(&self, config: &RunConfig) -> Result<()> {
        write_json(&self.path.join("config.json"), config)
    }

    /// Reads `summary.json`.
    pub fn read_summary(&self) -> Result<Summary> {
        read_json(&self.path.join("summary.json"))
    }

    /// Reads `config.json`.
    pub fn read_config(&self) -> Result<RunConfig> {
        let file = self.path.join("config.json");
        let config: RunConfig = read_json(&file)?;
        config.validate().map_err(|e| {
            Error::new(format!(
                "{} is unusable: {e}; correct that value in the file",
                file.display()
            ))
        })?;
        Ok(config)
    }

    /// Writes `summary.json` and `eval.csv` from the state.
    pub fn write_results(
        &self,
        config: &RunConfig,
        state: &HostState,
        status: &Status,
        broker: Option<crate::broker::dispatch::BrokerStats>,
    ) -> Result<()> {
        write_json(
            &self.path.join("summary.json"),
            &Summary::new(config, state, status, broker),
        )?;
        write_atomic(
            &self.path.join("eval.csv"),
            eval_csv(&state.evals).as_bytes(),
        )?;
        self.write_plots(config, state)
    }

    /// `plots/training.svg` and `.png`: the test objective against planner calls and
    /// wall time, with the baseline and the published figures.
    pub fn write_plots(&self, config: &RunConfig, state: &HostState) -> Result<()> {
        runs_figure(&[RunLine {
            label: config.algorithm.clone(),
            domain: &config.domain,
            evals: &state.evals,
            baseline: state.baseline.as_ref().map(|b| b.objective),
            defaults: state.defaults.as_ref().map(|b| b.objective),
            references: &config.references,
        }])
        .write(&self.path.join("plots").join("training"))
    }

    /// The path of the checkpoint taken after `calls` training calls.
    pub fn checkpoint_path(&self, calls: u64) -> PathBuf {
        self.path
            .join("checkpoints")
            .join(format!("calls-{calls:012}.ckpt"))
    }

    /// Every checkpoint, oldest first.
    pub fn checkpoints(&self) -> Vec<PathBuf> {
        let mut found: Vec<PathBuf> = std::fs::read_dir(self.path.join("checkpoints"))
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "ckpt"))
            .collect();
        found.sort();
        found
    }

    /// The newest checkpoint, or the error that says the run has none yet.
    pub fn newest_checkpoint(&self) -> Result<PathBuf> {
        self.checkpoints().pop().ok_or_else(|| {
            Error::new(format!(
                "{} has no checkpoint yet (the run stopped before its first evaluation): opof-host resume starts it again",
                self.path.display()
            ))
        })
    }

    /// Deletes all but the newest [`KEEP_CHECKPOINTS`] checkpoints.
    pub fn prune_checkpoints(&self) {
        let all = self.checkpoints();
        for old in &all[..all.len().saturating_sub(KEEP_CHECKPOINTS)] {
            let _ = std::fs::remove_file(old);
        }
    }
}

/// `text` as one CSV field (RFC 4180): quoted, with its quotes doubled, if it holds a
/// comma, a quote or a line break; as it is otherwise.
fn csv_field(text: &str) -> std::borrow::Cow<'_, str> {
    match text.contains([',', '"', '\n', '\r']) {
        true => format!("\"{}\"", text.replace('"', "\"\"")).into(),
        false => text.into(),
    }
}

/// `eval.csv`: `calls,wall_s,objective`, then every metric name in sorted order.
pub fn eval_csv(evals: &[Evaluation]) -> String {
    let mut names: Vec<&String> = evals.iter().flat_map(|e| e.metrics.keys()).collect();
    names.sort();
    names.dedup();
    let mut out = String::from("calls,wall_s,objective");
    for n in &names {
        out.push(',');
        out.push_str(&csv_field(n));
    }
    out.push('\n');
    for e in evals {
        out.push_str(&format!("{},{:.3},{}", e.calls, e.wall_s, e.objective));
        for n in &names {
            out.push(',');
            if let Some(v) = e.metrics.get(*n) {
                out.push_str(&v.to_string());
            }
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metric_names_that_need_quotes_get_them() {
        assert_eq!(csv_field("steps"), "steps");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\"\n"), "\"say \"\"hi\"\"\n\"");
    }

    #[test]
    fn eval_csv_has_a_column_per_metric() {
        let e = |calls, m: &[(&str, f64)]| Evaluation {
            calls,
            wall_s: 1.0,
            objective: -0.5,
            metrics: m.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        };
        let csv = eval_csv(&[
            e(10, &[("steps", 3.0)]),
            e(20, &[("failures", 0.0), ("steps", 2.0)]),
        ]);
        assert_eq!(
            csv,
            "calls,wall_s,objective,failures,steps\n10,1.000,-0.5,,3\n20,1.000,-0.5,0,2\n"
        );
    }

    #[test]
    fn a_directory_holding_a_run_is_not_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        let run = RunDir::create(dir.path()).unwrap();
        std::fs::write(run.path().join("config.json"), "{}").unwrap();
        assert!(RunDir::create(dir.path())
            .unwrap_err()
            .to_string()
            .contains("already holds a run"));
        assert!(RunDir::open(&dir.path().join("nope")).is_err());
    }
}
