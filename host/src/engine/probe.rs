//! Probing a domain with uniform random parameters (or its default ones): throughput
//! and objective statistics (OPOF's usage example).

use std::{collections::BTreeMap, time::Instant};

use indicatif::ProgressBar;
use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    util::seed,
    Domain, Parameters, Result, Split,
};
use serde::Serialize;

use super::{batches::plan_each, pool::share, Pool};
use std::sync::Arc;

use super::PlannerSource;
use crate::run::state::FailureKinds;

/// What `opof-host probe --json` prints.
#[derive(Clone, Debug, Serialize)]
pub struct ProbeReport {
    /// Canonical spec of the domain.
    pub domain: String,
    /// What the calls planned with: `uniform` random parameters or the domain's
    /// `defaults`.
    pub parameters: &'static str,
    /// Planner calls made.
    pub calls: u64,
    /// Worker threads.
    pub workers: usize,
    /// Wall-clock seconds of the calls.
    pub wall_s: f64,
    /// CPU seconds of the calls: this process's threads and the processes it started
    /// (isolated workers, a plugin's own planner processes).
    pub cpu_s: f64,
    /// Calls per wall-clock second.
    pub calls_per_s: f64,
    /// Calls per CPU second.
    pub calls_per_cpu_s: f64,
    /// Mean objective of the calls that succeeded.
    pub objective_mean: f64,
    /// Standard error of that mean.
    pub objective_stderr: f64,
    /// Calls whose planner failed.
    pub failures: u64,
    /// The failed calls' reasons, by kind.
    pub failure_reasons: FailureKinds,
    /// Mean of each metric.
    pub metrics: BTreeMap<String, f64>,
}

struct Tally {
    n: u64,
    sum: f64,
    sum_sq: f64,
    failures: u64,
    reasons: FailureKinds,
    metrics: BTreeMap<String, (f64, u64)>,
}

/// Makes `calls` planner calls with uniform random parameters (or, with `defaults`,
/// the domain's default parameters) on `train` problems, spread over `workers`
/// threads, each with its own planner (in a worker process with `isolation`) and
/// problem set.
pub fn probe(
    domain: &dyn Domain,
    defaults: bool,
    calls: u64,
    workers: usize,
    run_seed: u64,
    source: Option<Arc<dyn PlannerSource>>,
    progress: &ProgressBar,
) -> Result<ProbeReport> {
    let info = domain.info();
    let fixed = if defaults {
        let checked = info.checked_defaults()?.cloned();
        Some(checked.ok_or_else(|| {
            opof_sdk::Error::new(format!(
                "domain {} declares no default parameters: probe it without --defaults",
                info.spec
            ))
        })?)
    } else {
        None
    };
    let mut pool = Pool::new(domain, workers, "probe", source)?;
    let mut sets = (0..workers)
        .map(|w| {
            domain.problem_set(
                Split::Train,
                seed::derive(run_seed, "probe/worker", w as u64),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    // Problems are drawn before timing starts, so the figures are the planner's.
    let per_worker: Vec<Vec<_>> = (0..workers)
        .map(|w| {
            let range = share(calls as usize, w, workers);
            range
                .map(|_| sets[w].next(None))
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<_>>()?;
    let params: Vec<Parameters> = (0..calls)
        .map(|i| match &fixed {
            Some(d) => d.clone(),
            None => Parameters::sample(
                &info.parameters,
                &mut SmallRng::seed_from_u64(seed::derive(run_seed, "probe/params", i)),
            ),
        })
        .collect();
    progress.set_length(calls);
    let cpu = super::cpu::tree_seconds();
    let wall = Instant::now();
    let tallies = pool.split(calls as usize, |w, planner, range| {
        let mut t = Tally {
            n: 0,
            sum: 0.0,
            sum_sq: 0.0,
            failures: 0,
            reasons: FailureKinds::default(),
            metrics: BTreeMap::new(),
        };
        let first = range.start;
        let mut unreported = 0u64;
        plan_each(
            planner,
            range,
            |i| {
                (
                    &per_worker[w][i - first],
                    &params[i],
                    seed::derive(run_seed, "probe/call", i as u64),
                )
            },
            |outcome| {
                match outcome {
                    Ok(o) => {
                        t.n += 1;
                        t.sum += o.objective;
                        t.sum_sq += o.objective * o.objective;
                        for (name, v) in o.metrics {
                            let e = t.metrics.entry(name).or_default();
                            e.0 += v;
                            e.1 += 1;
                        }
                    }
                    Err(message) => {
                        t.failures += 1;
                        t.reasons.count(&message);
                    }
                }
                unreported += 1;
                if unreported == 256 {
                    progress.inc(unreported);
                    unreported = 0;
                }
            },
        );
        t
    });
    let wall_s = wall.elapsed().as_secs_f64();
    if let Some(e) = pool.fatal() {
        return Err(e);
    }
    let cpu_s = match (cpu, super::cpu::tree_seconds()) {
        (Some(before), Some(after)) => after - before,
        _ => f64::NAN,
    };
    progress.finish_and_clear();
    let mut total = Tally {
        n: 0,
        sum: 0.0,
        sum_sq: 0.0,
        failures: 0,
        reasons: FailureKinds::default(),
        metrics: BTreeMap::new(),
    };
    for t in tallies {
        total.n += t.n;
        total.sum += t.sum;
        total.sum_sq += t.sum_sq;
        total.failures += t.failures;
        total.reasons.merge(t.reasons);
        for (k, (s, n)) in t.metrics {
            let e = total.metrics.entry(k).or_default();
            e.0 += s;
            e.1 += n;
        }
    }
    let n = total.n.max(1) as f64;
    let mean = total.sum / n;
    let var = if total.n > 1 {
        (total.sum_sq - n * mean * mean).max(0.0) / (n - 1.0)
    } else {
        0.0
    };
    Ok(ProbeReport {
        domain: info.spec,
        parameters: if fixed.is_some() {
            "defaults"
        } else {
            "uniform"
        },
        calls,
        workers,
        wall_s,
        cpu_s,
        calls_per_s: calls as f64 / wall_s,
        calls_per_cpu_s: calls as f64 / cpu_s,
        objective_mean: mean,
        objective_stderr: (var / n).sqrt(),
        failures: total.failures,
        failure_reasons: total.reasons,
        metrics: total
            .metrics
            .into_iter()
            .map(|(k, (s, c))| (k, s / c as f64))
            .collect(),
    })
}
