//! `opof-host probe`: uniform random (or default) parameters on a domain.

use opof_sdk::Result;

use crate::{
    cli::{
        shared::{BrokerArgs, IsolateArgs, WORKERS_HELP},
        Context,
    },
    engine,
    plugins::discovery::Plugins,
    progress,
};

/// Plan with uniform random (or the domain's default) parameters: throughput and
/// objective statistics.
#[derive(clap::Args, Debug)]
pub struct ProbeArgs {
    /// The domain: Name[args], a library path, or path:Name[args].
    #[arg(long)]
    pub domain: String,
    /// Plan with the domain's default parameters instead of uniform random ones.
    #[arg(long)]
    pub defaults: bool,
    /// Planner calls.
    #[arg(long, value_name = "N", default_value_t = 10_000)]
    pub calls: u64,
    #[arg(long, value_name = "N", help = WORKERS_HELP)]
    pub workers: Option<usize>,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub isolate: IsolateArgs,
    #[command(flatten)]
    pub broker: BrokerArgs,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

impl ProbeArgs {
    /// Runs the probe and formats its report.
    pub fn run(self, context: &Context) -> Result<String> {
        run(&context.plugins(), self, context.quiet)
    }
}

/// Runs the probe on `plugins` and formats its report.
pub fn run(plugins: &Plugins, args: ProbeArgs, quiet: bool) -> Result<String> {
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
    let broker = broker.settings()?;
    let (domain, library, version) = super::open_domain(plugins, &domain)?;
    let plugin = super::plugin_name(&library)?;
    let run = super::new_run_id();
    let placement = super::place(
        isolate.into(),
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
        out.push_str(&format!(
            ", {} failed call(s); most often: {}",
            report.failures,
            report.failure_reasons.summary()
        ));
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
