//! `opof-host worker`: a brokered worker that plans calls from the broker.

use opof_sdk::Result;

use crate::cli::{shared::AuthArgs, Context};

/// A brokered worker: takes planner calls from the broker for the domain plugins it
/// finds, and runs each in a worker process of its own.
#[derive(clap::Args, Debug)]
pub struct WorkerArgs {
    /// The broker: nats://HOST:PORT (tls://HOST:PORT with TLS).
    #[arg(long, value_name = "URL", alias = "connect")]
    pub broker: String,
    #[command(flatten)]
    pub auth: AuthArgs,
    /// Calls run at once.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub slots: usize,
    /// The longest a call may take, in seconds, when its run sets no limit.
    #[arg(long, value_name = "SECONDS")]
    pub call_timeout: Option<f64>,
    /// Seconds a call stays leased to this worker without news (renewed while it
    /// runs); a call whose worker died is delivered again after that.
    #[arg(long, value_name = "SECONDS", default_value_t = 30.0)]
    pub lease: f64,
    /// Deliveries of a call before it counts as failed.
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub max_deliver: i64,
    /// How long the broker may be unreachable when the worker starts, in seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 120.0)]
    pub broker_timeout: f64,
    /// Log every call taken on stderr.
    #[arg(long)]
    pub verbose: bool,
}

impl WorkerArgs {
    /// Serves calls until the worker is stopped.
    pub fn run(self, context: &Context) -> Result<String> {
        let settings = crate::broker::worker::WorkerSettings {
            broker: self.auth.settings(self.broker, self.broker_timeout)?,
            slots: self.slots,
            call_timeout: self
                .call_timeout
                .map(|s| crate::limits::seconds("--call-timeout", s))
                .transpose()?,
            lease: crate::limits::seconds("--lease", self.lease)?,
            max_deliver: self.max_deliver,
            verbose: self.verbose,
        };
        settings.validate()?;
        // A worker runs for days: its log lines carry a time and a level. Colour only
        // on a terminal.
        // Not the NATS client's own lines: the worker says what they would, once.
        use std::io::IsTerminal;
        use tracing_subscriber::{filter::Targets, layer::SubscriberExt, util::SubscriberInitExt};
        let levels = Targets::new()
            .with_target("async_nats", tracing_subscriber::filter::LevelFilter::OFF)
            .with_default(tracing::Level::INFO);
        let lines = tracing_subscriber::fmt::layer()
            .with_writer(std::io::stderr)
            .with_ansi(std::io::stderr().is_terminal())
            .with_target(false);
        let _ = tracing_subscriber::registry()
            .with(lines)
            .with(levels)
            .try_init();
        crate::broker::worker::serve(&context.plugins(), settings)
    }
}
