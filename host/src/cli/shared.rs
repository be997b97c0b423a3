//! Flag groups that several commands flatten in: the broker and its credentials,
//! process isolation, the plugin index, and the planner workers.

use std::path::PathBuf;

use clap::Args;
use opof_sdk::{Error, Result};

use crate::{broker::BrokerSettings, commands};

/// The help of `--workers` wherever planners run locally or on a broker.
pub const WORKERS_HELP: &str = "Planner workers, the calls at once [default: OPOF_CONCURRENCY or the number of CPUs, less the threads the training algorithm's learner keeps busy; with --broker, the brokered workers' slots]";

/// How to authenticate with the broker.
#[derive(Args, Debug, Default, Clone)]
pub struct AuthArgs {
    /// A NATS credentials file.
    #[arg(long, value_name = "FILE", conflicts_with = "user")]
    pub creds: Option<PathBuf>,
    /// A broker user name (with --password or OPOF_BROKER_PASSWORD).
    #[arg(long)]
    pub user: Option<String>,
    /// The broker user's password [default: OPOF_BROKER_PASSWORD].
    #[arg(long, requires = "user")]
    pub password: Option<String>,
    /// The certificate authority of the broker's TLS certificate.
    #[arg(long, value_name = "FILE")]
    pub tls_ca: Option<PathBuf>,
}

impl AuthArgs {
    /// The settings of a connection to `url`, which may be unreachable for
    /// `timeout_s` seconds.
    pub fn settings(self, url: String, timeout_s: f64) -> Result<BrokerSettings> {
        Ok(BrokerSettings {
            url,
            creds: self.creds,
            user: self.user,
            password: self.password,
            tls_ca: self.tls_ca,
            timeout: crate::limits::seconds("--broker-timeout", timeout_s)?,
        })
    }
}

/// `--broker` and its settings, for a command whose planner calls may run on brokered
/// workers.
#[derive(Args, Debug, Default, Clone)]
pub struct BrokerArgs {
    /// Run the planner calls on brokered workers (opof-host worker) through the NATS
    /// JetStream server at URL instead of local threads.
    #[arg(long, value_name = "URL")]
    pub broker: Option<String>,
    #[command(flatten)]
    pub auth: AuthArgs,
    /// With --broker: how long the broker may be unreachable (or without workers for
    /// the domain) before the run stops, in seconds.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 120.0,
        requires = "broker"
    )]
    pub broker_timeout: f64,
}

impl BrokerArgs {
    /// The broker settings, if `--broker` is given.
    pub fn settings(self) -> Result<Option<BrokerSettings>> {
        match self.broker {
            Some(url) => self.auth.settings(url, self.broker_timeout).map(Some),
            None => Ok(None),
        }
    }
}

/// `--isolate` and `--call-timeout`.
#[derive(Args, Debug, Default, Clone, Copy)]
pub struct IsolateArgs {
    /// Run each worker's planner in a child process: a crash, an abort or a timeout
    /// costs one failed call and a restart, not the run.
    #[arg(long)]
    pub isolate: bool,
    /// With --isolate or --broker: the longest a planner call may take, in seconds.
    #[arg(long, value_name = "SECONDS")]
    pub call_timeout: Option<f64>,
}

impl From<IsolateArgs> for commands::Isolate {
    fn from(args: IsolateArgs) -> Self {
        commands::Isolate {
            isolate: args.isolate,
            call_timeout_s: args.call_timeout,
        }
    }
}

/// Where `plugin install` and `plugin update` take plugins from.
#[derive(Args, Debug)]
pub struct IndexArgs {
    /// The index: an http(s):// URL, a file:// URL or a directory [default: OPOF_INDEX,
    /// or "index" in opof-rs/config.json].
    #[arg(long, value_name = "URL")]
    pub index: Option<String>,
    /// Install packages that no trusted key signed.
    #[arg(long)]
    pub allow_unsigned: bool,
}

impl IndexArgs {
    /// The index these flags name, with the progress bar shown unless `quiet`.
    pub fn source(&self, quiet: bool) -> commands::plugin::FromIndex<'_> {
        commands::plugin::FromIndex {
            index: self.index.as_deref(),
            allow_unsigned: self.allow_unsigned,
            quiet,
        }
    }
}

/// Reads `--minutes` as seconds, refused unless positive and at most a year: the
/// value parser of every `--minutes` flag.
pub fn minutes_as_seconds(text: &str) -> std::result::Result<f64, String> {
    let minutes: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("--minutes takes a number of minutes, got '{text}'"))?;
    minutes_to_seconds(minutes).map_err(|e| e.to_string())
}

/// `--minutes` in seconds, refused unless positive and at most a year.
pub fn minutes_to_seconds(minutes: f64) -> Result<f64> {
    crate::limits::seconds("--minutes", minutes * 60.0)
        .map(|d| d.as_secs_f64())
        .map_err(|_| {
            Error::new(format!(
                "--minutes must be a positive number of minutes up to a year ({}), got {minutes}",
                crate::limits::MAX_SECONDS / 60.0
            ))
        })
}
