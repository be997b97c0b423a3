//! `opof-host probe`: uniform random (or default) parameters on a domain.

use opof_sdk::Result;

use super::Isolate;
use crate::{broker::BrokerSettings, engine, plugins::discovery::Plugins, progress};

/// What `probe` was asked for.
pub struct ProbeArgs<'a> {
    /// `--domain`.
    pub domain: &'a str,
    /// `--defaults`: the domain's default parameters instead of uniform random ones.
    pub defaults: bool,
    /// `--calls`.
    pub calls: u64,
    /// `--workers` [default: the CPUs, or with `--broker` the workers' slots].
    pub workers: Option<usize>,
    /// `--seed`.
    pub seed: u64,
    /// `--isolate` and `--call-timeout`.
    pub isolate: Isolate,
    /// `--broker`.
    pub broker: Option<BrokerSettings>,
    /// `--json`.
    pub json: bool,
}

/// Runs the probe and formats its report.
pub fn run(plugins: &Plugins, args: ProbeArgs<'_>, quiet: bool) -> Result<String> {
    let ProbeArgs {
        domain,
        defaults,
        calls,
        workers,
        seed,
        isolate,
        broker,
        json,
    } = args;
    let (domain, library, version) = super::open_domain(plugins, domain)?;
    let plugin = super::plugin_name(&library)?;
    let run = super::new_run_id();
    let placement = super::place(
        isolate,
        &library,
        &domain.info().spec,
        broker.as_ref().map(|settings| super::BrokeredRun {
            settings,
            run: &run,
            plugin: &plugin,
            version: &version,
        }),
    )?;
    let workers = super::window(workers, placement.dispatcher.as_deref(), 0)?;
    let bar = progress::calls_bar(quiet, "probe");
    let report = engine::probe(
        domain.as_ref(),
        defaults,
        calls,
        workers,
        seed,
        placement.source,
        &bar,
    )?;
    let stats = placement.dispatcher.as_ref().map(|d| d.stats());
    if json {
        let mut value = serde_json::to_value(&report).expect("plain data");
        if let Some(stats) = &stats {
            value["broker"] = serde_json::to_value(stats).expect("plain data");
        }
        return Ok(value.to_string() + "\n");
    }
    let mut out = format!(
        "{}: {} calls with {} parameters on {} worker(s) in {:.3} s ({:.3} CPU s)\n  {:.0} calls/s, {:.0} calls/CPU-s\n  objective {:.4} ± {:.4}",
        report.domain,
        report.calls,
        report.parameters,
        report.workers,
        report.wall_s,
        report.cpu_s,
        report.calls_per_s,
        report.calls_per_cpu_s,
        report.objective_mean,
        report.objective_stderr
    );
    if report.failures > 0 {
        out.push_str(&format!(", {} failed call(s)", report.failures));
    }
    out.push('\n');
    if let Some(stats) = &stats {
        out.push_str(&format!(
            "  broker: {} calls, {:.3} ms per call outside the planner\n",
            stats.calls, stats.overhead_ms
        ));
    }
    for (k, v) in &report.metrics {
        out.push_str(&format!("  {k} {v:.4}\n"));
    }
    Ok(out)
}
