//! Planner calls on many machines, carried by NATS JetStream (`--broker`, `opof-host
//! worker`).
//!
//! One learner, many workers: the host publishes each planner call to a work-queue
//! stream and waits for its result; long-lived worker processes, on any machine that
//! reaches the server, take calls for the plugins they have installed, run each in an
//! isolated child process (the `--isolate` machinery) and publish the outcome. Only
//! data crosses the wire (a problem, parameters and a seed; an outcome): workers load
//! their own copies of the plugins, at the exact version the run uses.
//!
//! - Streams: `OPOF_CALLS` (subjects `opof.call.<plugin>.<version>.<run>`, work-queue
//!   retention), `OPOF_RESULTS` (`opof.result.<run>`, work-queue retention) and
//!   `OPOF_ADVISORIES` (the server's advisories of calls out of deliveries, kept a
//!   day, so that a host reads those that came while its connection was down).
//! - Workers share one durable pull consumer per plugin version
//!   (`calls-<plugin>-<version>`): each fetches at most its free slots, extends its
//!   lease with in-progress acknowledgements while a call runs, publishes the result,
//!   waits for the server to store it, then acknowledges the call. A worker killed
//!   mid-call loses nothing: the server delivers the call again once its lease
//!   (`AckWait`) expires, at most `MaxDeliver` times, after which the host records it
//!   as a failed call.
//! - The host keeps a ledger of its calls in flight, keyed by call id
//!   (`<run>.<session>.<n>`): the first result of an id wins, later ones are dropped.
//!   Its in-flight calls are bounded by its `--workers` (by default the slots of the
//!   workers that answer when it starts, plus a small prefetch).
//!
//! The async runtime (tokio) lives in this module only: the engine and the plugins
//! stay synchronous, and see a brokered call as an ordinary [`opof_sdk::Planner`].

pub mod dispatch;
pub mod wire;
pub mod worker;

use std::{path::PathBuf, time::Duration};

use async_nats::jetstream::{self, stream};
use opof_sdk::{Error, Result};

/// The stream of planner calls.
pub const CALLS_STREAM: &str = "OPOF_CALLS";

/// The stream of results.
pub const RESULTS_STREAM: &str = "OPOF_RESULTS";

/// The stream that keeps the server's advisories of calls that ran out of
/// deliveries, so that a host whose connection was down when one came still reads it.
pub const ADVISORIES_STREAM: &str = "OPOF_ADVISORIES";

/// The advisories of calls the server gave up delivering.
pub const MAX_DELIVERIES_SUBJECT: &str = "$JS.EVENT.ADVISORY.CONSUMER.MAX_DELIVERIES.OPOF_CALLS.>";

/// How long advisories are kept: longer than a host's connection is ever down
/// within `--broker-timeout`.
const ADVISORY_MAX_AGE: Duration = Duration::from_secs(24 * 3600);

/// Where hosts ask which workers are there (core NATS request, many replies).
pub const PING_SUBJECT: &str = "opof.workers.ping";

/// How long a call or a result waits in its stream before the server drops it: far
/// longer than any run waits for one, so that what a crashed host left is not kept
/// for ever.
const STREAM_MAX_AGE: Duration = Duration::from_secs(7 * 24 * 3600);

/// The most bytes each stream holds; when full, a publish is refused (and retried by
/// its sender) rather than an older message dropped.
const STREAM_MAX_BYTES: i64 = 256 << 20;

/// How long the server keeps message ids to drop a message published twice.
const DUPLICATE_WINDOW: Duration = Duration::from_secs(120);

/// How to reach the server and who to be there.
#[derive(Clone, Debug, Default)]
pub struct BrokerSettings {
    /// `nats://HOST:PORT` (or `tls://`).
    pub url: String,
    /// A NATS credentials file (`--creds`).
    pub creds: Option<PathBuf>,
    /// A user name (`--user`).
    pub user: Option<String>,
    /// Its password (`--password`, or `OPOF_BROKER_PASSWORD`).
    pub password: Option<String>,
    /// The certificate authority that signed the server's TLS certificate.
    pub tls_ca: Option<PathBuf>,
    /// How long the server may be unreachable before the host stops (and a worker
    /// gives up connecting at start).
    pub timeout: Duration,
}

/// Which side of the broker a connection is: each has its own inbox prefix, so that
/// a server can let each user subscribe to its own side's replies only
/// (`deploy/nats/opof.conf`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A training run or a ping: publishes calls, reads results.
    Host,
    /// `opof-host worker`: takes calls, publishes results.
    Worker,
}

impl Role {
    /// The prefix of this side's reply subjects.
    pub fn inbox_prefix(self) -> &'static str {
        match self {
            Role::Host => "_INBOX_opof_host",
            Role::Worker => "_INBOX_opof_worker",
        }
    }
}

/// The environment variable a password may come from instead of `--password`.
pub const PASSWORD_VAR: &str = "OPOF_BROKER_PASSWORD";

/// How often a client asks the server for a sign of life. NATS drops a connection
/// after two unanswered pings, so a silent link (a partition that loses packets
/// instead of refusing them) is noticed within three of these, not after TCP's
/// minutes of retransmissions.
const PING_INTERVAL: Duration = Duration::from_secs(1);

/// The default of `--broker-timeout`.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(120);

impl BrokerSettings {
    /// The URL as messages and `config.json` show it: without a password it may carry.
    pub fn shown_url(&self) -> String {
        crate::secrets::redact_url(&self.url)
    }

    /// The connection options these settings ask for.
    async fn options(&self, name: &str, role: Role) -> Result<async_nats::ConnectOptions> {
        let mut options = match &self.creds {
            Some(file) => async_nats::ConnectOptions::with_credentials_file(file)
                .await
                .map_err(|e| {
                    Error::new(format!(
                        "cannot read the credentials file {} ({e}): give a NATS .creds file",
                        file.display()
                    ))
                })?,
            None => async_nats::ConnectOptions::new(),
        };
        let password = self
            .password
            .clone()
            .or_else(|| std::env::var(PASSWORD_VAR).ok());
        match (&self.user, password) {
            (Some(user), Some(password)) => {
                options = options.user_and_password(user.clone(), password)
            }
            (Some(_), None) => {
                return Err(Error::new(format!(
                    "--user needs a password: give --password or set {PASSWORD_VAR}"
                )))
            }
            (None, _) => {}
        }
        if let Some(ca) = &self.tls_ca {
            options = options.add_root_certificates(ca.clone()).require_tls(true);
        }
        Ok(options
            .name(name)
            .custom_inbox_prefix(role.inbox_prefix())
            .ping_interval(PING_INTERVAL)
            .connection_timeout(Duration::from_secs(5))
            // Reconnect for ever: how long an outage may last is the host's decision.
            .max_reconnects(None))
    }

    /// Connects as `role`, retrying while the server cannot be reached for up to the timeout;
    /// refused credentials and bad TLS fail at once. `events` hears of every
    /// disconnection and reconnection.
    pub async fn connect(
        &self,
        name: &str,
        role: Role,
        events: impl Fn(async_nats::Event) + Send + Sync + 'static,
    ) -> Result<async_nats::Client> {
        use async_nats::ConnectErrorKind as Kind;
        let events = std::sync::Arc::new(events);
        let started = std::time::Instant::now();
        loop {
            let events = events.clone();
            let options = self
                .options(name, role)
                .await?
                .event_callback(move |event| {
                    let events = events.clone();
                    async move { events(event) }
                });
            match options.connect(self.url.as_str()).await {
                Ok(client) => return Ok(client),
                Err(e) => match e.kind() {
                    Kind::Authentication | Kind::AuthorizationViolation => {
                        return Err(Error::new(format!(
                            "the broker at {} refused these credentials ({e}): check --creds, or --user and --password",
                            self.shown_url()
                        )))
                    }
                    Kind::Tls | Kind::ServerParse => {
                        return Err(Error::new(format!(
                            "cannot connect to the broker at {} ({e}): check the URL and --tls-ca",
                            self.shown_url()
                        )))
                    }
                    _ if started.elapsed() >= self.timeout => {
                        return Err(Error::new(format!(
                            "cannot reach the broker at {} within {} s ({e}): start nats-server with JetStream (-js) or check --broker",
                            self.shown_url(),
                            self.timeout.as_secs_f64()
                        )))
                    }
                    _ => tokio::time::sleep(Duration::from_millis(250)).await,
                },
            }
        }
    }
}

/// The calls a host keeps in flight for workers with `slots` slots in all: one running
/// in every slot and one that the slot fetched ahead, so that the broker's round trips
/// hide behind the planner.
pub fn in_flight(slots: usize) -> usize {
    slots.saturating_mul(2).min(crate::limits::MAX_WORKERS)
}

/// The slots of several workers in all, as they announce them: a sum that cannot
/// overflow, whatever a worker claims.
pub fn total_slots<'a>(hellos: impl IntoIterator<Item = &'a wire::Hello>) -> usize {
    hellos
        .into_iter()
        .fold(0usize, |sum, hello| sum.saturating_add(hello.slots))
}

/// The tokio runtime of a broker client: two threads, named `name`.
pub fn runtime(name: &str) -> Result<tokio::runtime::Runtime> {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .thread_name(name)
        .enable_all()
        .build()
        .map_err(|e| Error::new(format!("cannot start the broker client's threads: {e}")))
}

/// This machine's name, or `fallback` where it has none to read.
pub fn host_name(fallback: &str) -> String {
    std::fs::read_to_string("/etc/hostname")
        .map(|h| h.trim().to_string())
        .ok()
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| fallback.to_string())
}

/// `text` as one subject token: letters, digits, `-` and `_`, every other character
/// written as `_` (a version's dots would split the subject).
pub fn token(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '-' | '_' => c,
            _ => '_',
        })
        .collect()
}

/// The subject of a run's calls for a plugin version.
pub fn call_subject(plugin: &str, version: &str, run: &str) -> String {
    format!("opof.call.{}.{}.{run}", token(plugin), token(version))
}

/// The subject of a run's results.
pub fn result_subject(run: &str) -> String {
    format!("opof.result.{run}")
}

/// The durable consumer the workers of a plugin version share.
pub fn consumer_name(plugin: &str, version: &str) -> String {
    format!("calls-{}-{}", token(plugin), token(version))
}

/// Creates the streams if the server does not have them yet.
pub async fn ensure_streams(js: &jetstream::Context) -> Result<()> {
    for (name, subjects) in [
        (CALLS_STREAM, "opof.call.>"),
        (RESULTS_STREAM, "opof.result.>"),
    ] {
        let config = stream::Config {
            name: name.to_string(),
            subjects: vec![subjects.to_string()],
            retention: stream::RetentionPolicy::WorkQueue,
            storage: stream::StorageType::File,
            duplicate_window: DUPLICATE_WINDOW,
            max_age: STREAM_MAX_AGE,
            max_bytes: STREAM_MAX_BYTES,
            discard: stream::DiscardPolicy::New,
            ..Default::default()
        };
        ensure_stream(js, config).await?;
    }
    // Every host reads every advisory (each keeps those of its own calls): kept for a
    // day, not consumed away.
    let advisories = stream::Config {
        name: ADVISORIES_STREAM.to_string(),
        subjects: vec![MAX_DELIVERIES_SUBJECT.to_string()],
        retention: stream::RetentionPolicy::Limits,
        storage: stream::StorageType::File,
        max_age: ADVISORY_MAX_AGE,
        max_bytes: STREAM_MAX_BYTES,
        ..Default::default()
    };
    ensure_stream(js, advisories).await
}

/// Creates one stream if the server does not have it yet. A server reserves a stream's
/// `max_bytes` in its file store up front (by default three quarters of its free disk):
/// where it cannot, the stream is made without a reservation of its own, bounded by
/// the server's store alone (a full store refuses a publish as a full stream would).
async fn ensure_stream(js: &jetstream::Context, config: stream::Config) -> Result<()> {
    let name = config.name.clone();
    let refused = |e: &dyn std::fmt::Display| {
        Error::new(format!(
            "the broker cannot keep the stream {name} ({e}): start nats-server with JetStream enabled (-js)"
        ))
    };
    let unreserved = stream::Config {
        max_bytes: -1,
        ..config.clone()
    };
    match js.get_or_create_stream(config).await {
        Ok(_) => Ok(()),
        Err(e) if cannot_reserve(&e) => {
            let why = format!(
                "the broker cannot reserve {} MiB for the stream {name}: it keeps it within its whole file store (free disk on the server, or raise its jetstream max_file_store)",
                STREAM_MAX_BYTES >> 20
            );
            // A worker logs through tracing; a host prints its warnings.
            if tracing::dispatcher::has_been_set() {
                tracing::warn!("{why}");
            } else {
                eprintln!("warning: {why}");
            }
            js.get_or_create_stream(unreserved)
                .await
                .map(|_| ())
                .map_err(|e| refused(&e))
        }
        Err(e) => Err(refused(&e)),
    }
}

/// Whether a stream was refused because the server's store cannot reserve its bytes.
fn cannot_reserve(e: &jetstream::context::CreateStreamError) -> bool {
    matches!(
        e.kind(),
        jetstream::context::CreateStreamErrorKind::JetStream(error)
            if error.error_code() == jetstream::ErrorCode::STORAGE_RESOURCES_EXCEEDED
    )
}

/// Why a JetStream operation failed, as one line.
fn broker_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::new(format!("the broker failed to {what}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subjects_are_single_tokens_per_part() {
        assert_eq!(token("0.1.0+local"), "0_1_0_local");
        assert_eq!(
            call_subject("opof-grid2d", "0.1.0", "r1f2"),
            "opof.call.opof-grid2d.0_1_0.r1f2"
        );
        assert_eq!(
            consumer_name("opof-grid2d", "0.1.0"),
            "calls-opof-grid2d-0_1_0"
        );
        assert_eq!(result_subject("r1f2"), "opof.result.r1f2");
    }

    #[test]
    fn announced_slots_add_up_without_overflowing() {
        let hello = |slots| wire::Hello {
            worker: "w".into(),
            slots,
            plugins: Vec::new(),
        };
        assert_eq!(total_slots(&[hello(3), hello(5)]), 8);
        assert_eq!(total_slots(&[hello(usize::MAX), hello(5)]), usize::MAX);
        assert_eq!(in_flight(usize::MAX), crate::limits::MAX_WORKERS);
    }
}
