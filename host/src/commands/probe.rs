//! `opof-host probe`: uniform random parameters on a domain.

use opof_sdk::Result;

use crate::{discovery::Plugins, engine, progress};

/// Runs the probe and formats its report.
pub fn run(
    plugins: &Plugins,
    domain: &str,
    calls: u64,
    workers: usize,
    seed: u64,
    json: bool,
    quiet: bool,
) -> Result<String> {
    let (domain, _, _) = super::open_domain(plugins, domain)?;
    let bar = progress::calls_bar(quiet, "probe");
    let report = engine::probe(domain.as_ref(), calls, workers, seed, &bar)?;
    if json {
        return Ok(serde_json::to_string(&report).expect("plain data") + "\n");
    }
    let mut out = format!(
        "{}: {} calls on {} worker(s) in {:.3} s ({:.3} CPU s)\n  {:.0} calls/s, {:.0} calls/CPU-s\n  objective {:.4} ± {:.4}",
        report.domain,
        report.calls,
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
