//! `opof-host probe`: uniform random (or default) parameters on a domain.

use opof_sdk::Result;

use super::Isolate;
use crate::{discovery::Plugins, engine, progress};

/// What `probe` was asked for.
pub struct ProbeArgs<'a> {
    /// `--domain`.
    pub domain: &'a str,
    /// `--defaults`: the domain's default parameters instead of uniform random ones.
    pub defaults: bool,
    /// `--calls`.
    pub calls: u64,
    /// `--workers`.
    pub workers: usize,
    /// `--seed`.
    pub seed: u64,
    /// `--isolate` and `--call-timeout`.
    pub isolate: Isolate,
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
        json,
    } = args;
    let (domain, library, _) = super::open_domain(plugins, domain)?;
    let isolation = super::isolation(
        isolate.isolate,
        &library,
        &domain.info().spec,
        isolate.call_timeout_s,
    )?;
    let bar = progress::calls_bar(quiet, "probe");
    let report = engine::probe(
        domain.as_ref(),
        defaults,
        calls,
        workers,
        seed,
        isolation.as_ref(),
        &bar,
    )?;
    if json {
        return Ok(serde_json::to_string(&report).expect("plain data") + "\n");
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
    for (k, v) in &report.metrics {
        out.push_str(&format!("  {k} {v:.4}\n"));
    }
    Ok(out)
}
