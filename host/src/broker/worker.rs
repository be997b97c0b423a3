//! The worker's side: `opof-host worker --connect URL --slots N`, a long-lived process
//! that takes planner calls for the domain plugins it has and runs each in an isolated
//! child process.

use std::{
    path::PathBuf,
    sync::{
        atomic::{AtomicBool, AtomicU64, Ordering},
        Arc,
    },
    time::{Duration, Instant},
};

use async_nats::jetstream::{self, consumer::pull, AckKind};
use futures_util::StreamExt;
use opof_sdk::{Error, Planner, Result};

use super::{
    broker_error, consumer_name, ensure_streams, result_subject, token,
    wire::{decode, encode, CallMessage, Hello, ResultMessage},
    BrokerSettings, CALLS_STREAM, PING_SUBJECT,
};
use crate::{
    isolate::{protocol::Request, Isolation},
    plugins::discovery::Plugins,
};

/// How a worker serves.
#[derive(Clone, Debug)]
pub struct WorkerSettings {
    /// The broker.
    pub broker: BrokerSettings,
    /// Calls it runs at once.
    pub slots: usize,
    /// The longest a call may take when the run sets no limit.
    pub call_timeout: Option<Duration>,
    /// How long a call stays leased to a worker without news (`AckWait`); while a
    /// call runs, the worker renews the lease three times per period.
    pub lease: Duration,
    /// How often a call is delivered before it fails (`MaxDeliver`).
    pub max_deliver: i64,
    /// Log every call taken (its id and delivery) on stderr.
    pub verbose: bool,
}

/// The defaults of `--lease` and `--max-deliver`.
pub const DEFAULT_LEASE: Duration = Duration::from_secs(30);
/// See [`DEFAULT_LEASE`].
pub const DEFAULT_MAX_DELIVER: i64 = 5;

/// Isolated planners a slot keeps, one per domain spec: a worker may serve several
/// runs, and each needs a process of its own.
const PLANNERS_PER_SLOT: usize = 4;

/// A domain plugin the worker serves.
#[derive(Clone, Debug)]
struct Served {
    plugin: String,
    version: String,
    library: PathBuf,
}

/// Serves calls until the process is stopped (SIGINT or SIGTERM: it takes no new call,
/// finishes the ones running, and exits).
pub fn serve(plugins: &Plugins, settings: WorkerSettings) -> Result<String> {
    if settings.slots == 0 || settings.slots > crate::limits::MAX_WORKERS {
        return Err(Error::new(format!(
            "--slots must be between 1 and {}, got {}",
            crate::limits::MAX_WORKERS,
            settings.slots
        )));
    }
    let mut served: Vec<Served> = Vec::new();
    for library in &plugins.libraries {
        let manifest = library.manifest();
        let known = served
            .iter()
            .any(|s| s.plugin == manifest.plugin && s.version == manifest.version);
        if !manifest.domains.is_empty() && !known {
            served.push(Served {
                plugin: manifest.plugin.clone(),
                version: manifest.version.clone(),
                library: library.path().to_path_buf(),
            });
        }
    }
    if served.is_empty() {
        return Err(Error::new(
            "this worker found no domain plugin to serve: install one, or add its directory with --plugin-dir",
        ));
    }
    let name = format!("{}-{}", super::host_name("worker"), std::process::id());
    let runtime = super::runtime("opof-worker")?;
    runtime.block_on(run(name, served, settings))
}

async fn run(name: String, served: Vec<Served>, settings: WorkerSettings) -> Result<String> {
    let url = settings.broker.shown_url();
    let client = settings
        .broker
        .connect(
            &format!("opof-host worker {name}"),
            super::Role::Worker,
            move |event| match event {
                async_nats::Event::Disconnected => {
                    tracing::warn!("lost the broker at {url}: reconnecting")
                }
                async_nats::Event::Connected => tracing::info!("connected to the broker at {url}"),
                _ => {}
            },
        )
        .await?;
    let js = jetstream::new(client.clone());
    ensure_streams(&js).await?;
    let stream = js
        .get_stream(CALLS_STREAM)
        .await
        .map_err(|e| broker_error("open the calls stream", e))?;
    let mut consumers = Vec::new();
    let mut configs = Vec::new();
    for s in &served {
        let config = pull::Config {
            durable_name: Some(consumer_name(&s.plugin, &s.version)),
            filter_subject: format!("opof.call.{}.{}.*", token(&s.plugin), token(&s.version)),
            ack_policy: jetstream::consumer::AckPolicy::Explicit,
            ack_wait: settings.lease,
            max_deliver: settings.max_deliver,
            max_ack_pending: 65_536,
            ..Default::default()
        };
        let consumer = stream
            .get_or_create_consumer(&consumer_name(&s.plugin, &s.version), config.clone())
            .await
            .map_err(|e| broker_error("create the calls consumer", e))?;
        consumers.push(consumer);
        configs.push(config);
    }
    let hello = Hello {
        worker: name.clone(),
        slots: settings.slots,
        plugins: served
            .iter()
            .map(|s| (s.plugin.clone(), s.version.clone()))
            .collect(),
    };
    let mut pings = client
        .subscribe(PING_SUBJECT)
        .await
        .map_err(|e| broker_error("listen for hosts", e))?;
    let answering = client.clone();
    tokio::spawn(async move {
        while let Some(ping) = pings.next().await {
            if let Some(reply) = ping.reply {
                let _ = answering.publish(reply, encode(&hello)).await;
            }
        }
    });
    let stopping = Arc::new(AtomicBool::new(false));
    let done = Arc::new(AtomicU64::new(0));
    let shared = Arc::new(Shared {
        name: name.clone(),
        max_payload: client.server_info().max_payload,
        js,
        calls: stream,
        configs,
        served: served.clone(),
        settings: settings.clone(),
        stopping: stopping.clone(),
        done: done.clone(),
    });
    let pending = Arc::new(Pending::default());
    tokio::spawn(watch_pending(
        pending.clone(),
        shared.clone(),
        consumers.clone(),
    ));
    let slots: Vec<_> = (0..settings.slots)
        .map(|n| tokio::spawn(slot(n, shared.clone(), consumers.clone(), pending.clone())))
        .collect();
    let list: Vec<String> = served
        .iter()
        .map(|s| format!("{}@{}", s.plugin, s.version))
        .collect();
    tracing::info!(
        "worker {name}: {} slot(s) for {} on {}",
        settings.slots,
        list.join(", "),
        settings.broker.shown_url()
    );
    stop_signal().await;
    tracing::info!(
        "worker {name}: stopping after the calls it runs (a second SIGINT or SIGTERM stops at once)"
    );
    stopping.store(true, Ordering::SeqCst);
    tokio::spawn(async {
        stop_signal().await;
        // The calls in flight are not acknowledged: the server delivers them again.
        std::process::exit(130);
    });
    for slot in slots {
        let _ = slot.await;
    }
    Ok(format!(
        "worker {name} stopped after {} calls\n",
        done.load(Ordering::SeqCst)
    ))
}

/// Waits for SIGINT or SIGTERM.
async fn stop_signal() {
    use tokio::signal::unix::{signal, SignalKind};
    match (
        signal(SignalKind::terminate()),
        signal(SignalKind::interrupt()),
    ) {
        (Ok(mut term), Ok(mut int)) => {
            tokio::select! {
                _ = term.recv() => {}
                _ = int.recv() => {}
            }
        }
        _ => std::future::pending().await,
    }
}

/// What every slot of a worker shares.
struct Shared {
    name: String,
    /// The largest message the server takes.
    max_payload: usize,
    js: jetstream::Context,
    /// The calls stream, and the configuration of each served plugin's consumer.
    calls: jetstream::stream::Stream,
    configs: Vec<pull::Config>,
    served: Vec<Served>,
    settings: WorkerSettings,
    stopping: Arc<AtomicBool>,
    done: Arc<AtomicU64>,
}

impl Shared {
    /// After a failed pull or look: creates the consumer `index` anew if it is gone (a
    /// server that lost it, or an operator who deleted it), so that the worker does not
    /// sit idle with a consumer that no longer exists. Handles to it keep working: they
    /// name it.
    async fn restore_consumer(&self, index: usize) {
        let config = &self.configs[index];
        let name = config.durable_name.clone().unwrap_or_default();
        if self.calls.consumer_info(&name).await.is_ok() {
            return;
        }
        // Failing too (a broker that is away, which the worker reports already), it is
        // tried again after the next failed pull.
        if (self
            .calls
            .get_or_create_consumer(&name, config.clone())
            .await)
            .is_ok()
        {
            tracing::warn!(
                "worker {}: the consumer {name} did not answer; it exists again (created anew if it was gone)",
                self.name
            );
        }
    }
}

/// How long a stopping worker keeps trying to store a result.
const STOPPING_PATIENCE: Duration = Duration::from_secs(5);

/// How long one pull request for a call waits at the server.
const PULL_EXPIRY: Duration = Duration::from_secs(1);

/// How often a worker with several plugins looks at which of them have calls waiting.
const PENDING_CHECK: Duration = Duration::from_millis(250);

/// Which of a worker's consumers have calls waiting, refreshed by [`watch_pending`].
#[derive(Default)]
struct Pending(std::sync::Mutex<Vec<usize>>);

/// Keeps `pending` up to date with the consumers that have calls waiting or leased
/// (with one consumer, it is always that one).
async fn watch_pending(
    pending: Arc<Pending>,
    shared: Arc<Shared>,
    consumers: Vec<jetstream::consumer::Consumer<pull::Config>>,
) {
    if consumers.len() == 1 {
        *pending.0.lock().expect("not poisoned") = vec![0];
        return;
    }
    while !shared.stopping.load(Ordering::SeqCst) {
        let mut waiting = Vec::new();
        for (i, consumer) in consumers.iter().enumerate() {
            // Leased calls count too: one whose worker died is delivered again only
            // to a slot that asks this consumer.
            let busy = match consumer.get_info().await {
                Ok(info) => info.num_pending + info.num_ack_pending as u64 > 0,
                Err(_) => {
                    shared.restore_consumer(i).await;
                    false
                }
            };
            if busy {
                waiting.push(i);
            }
        }
        *pending.0.lock().expect("not poisoned") = waiting;
        tokio::time::sleep(PENDING_CHECK).await;
    }
}

/// A call taken from the server, with its lease renewed until it is dropped.
struct Taken {
    message: Arc<jetstream::Message>,
    renewal: tokio::task::JoinHandle<()>,
}

impl Drop for Taken {
    fn drop(&mut self) {
        self.renewal.abort();
    }
}

/// What one pull for a call gave.
enum Fetch {
    /// A call, its lease renewed from now on.
    Call(Taken),
    /// None within the pull's time.
    Empty,
    /// The pull failed (the consumer or the broker is away).
    Failed,
}

/// Asks `consumer` for one call, waiting up to [`PULL_EXPIRY`] or half a `lease`,
/// whichever is shorter (so that the pull of a worker that died cannot take the call
/// the server delivers again once its lease runs out); a call that comes has its
/// lease renewed three times a `lease` until the slot is done with it.
async fn fetch(consumer: jetstream::consumer::Consumer<pull::Config>, lease: Duration) -> Fetch {
    let batch = consumer
        .batch()
        .max_messages(1)
        .expires(PULL_EXPIRY.min(lease / 2))
        .messages()
        .await;
    let Ok(mut batch) = batch else {
        return Fetch::Failed;
    };
    let Some(message) = batch.next().await else {
        return Fetch::Empty;
    };
    let Ok(message) = message else {
        return Fetch::Failed;
    };
    let message = Arc::new(message);
    let renewal = {
        let message = message.clone();
        tokio::spawn(async move {
            loop {
                tokio::time::sleep(lease / 3).await;
                let _ = message.ack_with(AckKind::Progress).await;
            }
        })
    };
    Fetch::Call(Taken { message, renewal })
}

/// One slot: runs one call at a time, and hides the broker's round trips behind the
/// planner: while a call runs, the slot's next call is fetched, and a call's result is
/// stored (then the call acknowledged) while the next one runs. It stays with the
/// consumer that last gave it a call, so that a run's next call reaches it at once;
/// when that consumer has nothing for it, it moves to one that has calls waiting.
async fn slot(
    number: usize,
    shared: Arc<Shared>,
    consumers: Vec<jetstream::consumer::Consumer<pull::Config>>,
    pending: Arc<Pending>,
) {
    let lease = shared.settings.lease;
    let mut planners: Planners = Planners::default();
    let mut current: Option<usize> = None;
    // The next call's fetch, started while a call ran, and its consumer.
    let mut ahead: Option<(usize, tokio::task::JoinHandle<Fetch>)> = None;
    // The last call's result being stored.
    let mut storing: Option<tokio::task::JoinHandle<()>> = None;
    while !shared.stopping.load(Ordering::SeqCst) {
        let (index, fetched) = match ahead.take() {
            Some((index, next)) => (index, next.await.unwrap_or(Fetch::Failed)),
            None => {
                let index = match current {
                    Some(index) => index,
                    None => {
                        let waiting = pending.0.lock().expect("not poisoned").clone();
                        match waiting.get(number % waiting.len().max(1)) {
                            Some(&index) => index,
                            None => {
                                tokio::time::sleep(PENDING_CHECK).await;
                                continue;
                            }
                        }
                    }
                };
                (index, fetch(consumers[index].clone(), lease).await)
            }
        };
        let taken = match fetched {
            Fetch::Call(taken) => taken,
            Fetch::Empty => {
                current = (consumers.len() == 1).then_some(index);
                continue;
            }
            Fetch::Failed => {
                shared.restore_consumer(index).await;
                current = None;
                tokio::time::sleep(PENDING_CHECK).await;
                continue;
            }
        };
        if shared.stopping.load(Ordering::SeqCst) {
            // Fetched ahead as the worker was told to stop: back to the server at once.
            let _ = taken.message.ack_with(AckKind::Nak(None)).await;
            break;
        }
        current = Some(index);
        ahead = Some((index, tokio::spawn(fetch(consumers[index].clone(), lease))));
        let (kept, result) = plan(&shared, taken, planners).await;
        planners = kept;
        if let Some(previous) = storing.take() {
            let _ = previous.await;
        }
        if let Some(result) = result {
            storing = Some(tokio::spawn(store(shared.clone(), result)));
        }
        shared.done.fetch_add(1, Ordering::SeqCst);
    }
    if let Some(previous) = storing.take() {
        let _ = previous.await;
    }
    if let Some((_, next)) = ahead.take() {
        if let Ok(Fetch::Call(taken)) = next.await {
            let _ = taken.message.ack_with(AckKind::Nak(None)).await;
        }
    }
}

/// What a slot's isolated planner is for: the library, the domain spec, the timeout.
type PlannerKey = (PathBuf, String, Option<Duration>);

/// A slot's isolated planners, by key, least recently used first.
#[derive(Default)]
struct Planners(Vec<(PlannerKey, Box<dyn Planner>)>);

impl Planners {
    /// The planner for a key, started if the slot has none.
    fn take(&mut self, key: &PlannerKey) -> Result<Box<dyn Planner>> {
        if let Some(i) = self.0.iter().position(|(k, _)| k == key) {
            return Ok(self.0.remove(i).1);
        }
        let isolation = Isolation::new(key.0.clone(), key.1.clone(), key.2)?;
        isolation.planner()
    }

    /// Keeps a planner for its key's next call.
    fn keep(&mut self, key: PlannerKey, planner: Box<dyn Planner>) {
        if self.0.len() == PLANNERS_PER_SLOT {
            self.0.remove(0);
        }
        self.0.push((key, planner));
    }
}

/// A call's result to store, and the call to acknowledge once it is stored.
struct Outcome {
    message: Arc<jetstream::Message>,
    run: String,
    call: String,
    payload: bytes::Bytes,
}

/// Runs one call; returns the slot's planners and the result to store (none for a
/// message that is not a call, which is dropped).
async fn plan(
    shared: &Shared,
    taken: Taken,
    mut planners: Planners,
) -> (Planners, Option<Outcome>) {
    let message = taken.message.clone();
    let call = decode::<CallMessage>(&message.payload)
        .and_then(|call| call.check(message.subject.as_str()).map(|()| call));
    let call = match call {
        Ok(call) => call,
        Err(why) => {
            // Not a call of this protocol: nothing to answer, and no use delivering it again.
            tracing::warn!("worker {}: dropped {why}", shared.name);
            let _ = message.ack_with(AckKind::Term).await;
            return (planners, None);
        }
    };
    if shared.settings.verbose {
        let delivery = message.info().map_or(0, |i| i.delivered);
        tracing::info!(
            "worker {}: took call {} (delivery {delivery})",
            shared.name,
            call.call
        );
    }
    let served = shared
        .served
        .iter()
        .find(|s| s.plugin == call.plugin && s.version == call.version);
    let started = Instant::now();
    let outcome = match served {
        None => Err(format!(
            "worker {} refuses the call: it has no {}@{} (it serves {})",
            shared.name,
            call.plugin,
            call.version,
            shared
                .served
                .iter()
                .map(|s| format!("{}@{}", s.plugin, s.version))
                .collect::<Vec<_>>()
                .join(", ")
        )),
        Some(served) => {
            let timeout = match call.timeout_s {
                Some(s) => crate::limits::seconds("the run's call timeout", s).ok(),
                None => shared.settings.call_timeout,
            };
            let key = (served.library.clone(), call.domain.clone(), timeout);
            let Request::Plan {
                problem,
                parameters,
                seed,
            } = call.request;
            let planned = tokio::task::spawn_blocking(move || {
                let outcome = planners.take(&key).and_then(|mut planner| {
                    let outcome = planner.plan(&problem, &parameters, seed);
                    planners.keep(key, planner);
                    outcome
                });
                (planners, crate::engine::checked(outcome))
            })
            .await;
            match planned {
                Ok((kept, outcome)) => {
                    planners = kept;
                    outcome
                }
                Err(e) => {
                    planners = Planners::default();
                    Err(format!("the worker's call thread failed: {e}"))
                }
            }
        }
    };
    // The lease is renewed while the planner runs, and no longer.
    drop(taken);
    let mut result = ResultMessage {
        call: call.call.clone(),
        token: call.token.clone(),
        worker: shared.name.clone(),
        duration_s: started.elapsed().as_secs_f64(),
        outcome,
    };
    let mut payload = encode(&result);
    let limit = shared.max_payload;
    if limit > 0 && payload.len() > limit {
        result.outcome = Err(format!(
            "the outcome of {} bytes is larger than the broker's max_payload of {limit}: raise max_payload in the server's configuration",
            payload.len()
        ));
        payload = encode(&result);
    }
    let outcome = Outcome {
        message,
        run: call.run,
        call: call.call,
        payload,
    };
    (planners, Some(outcome))
}

/// Stores a call's result, then acknowledges the call. The server stores the result
/// before the call is acknowledged; the call id makes a result published twice one
/// result. Tried for one lease (a few seconds once the worker is stopping); then the
/// call is left to be delivered again.
async fn store(shared: Arc<Shared>, outcome: Outcome) {
    let Outcome {
        message,
        run,
        call,
        payload,
    } = outcome;
    let started = Instant::now();
    let patience = |stopping: bool| match stopping {
        true => shared.settings.lease.min(STOPPING_PATIENCE),
        false => shared.settings.lease,
    };
    loop {
        let published = shared
            .js
            .send_publish(
                result_subject(&run),
                jetstream::message::PublishMessage::build()
                    .payload(payload.clone())
                    .message_id(&call),
            )
            .await;
        if let Ok(ack) = published {
            if ack.await.is_ok() {
                break;
            }
        }
        if started.elapsed() >= patience(shared.stopping.load(Ordering::SeqCst)) {
            tracing::warn!(
                "worker {}: the broker did not store the result of call {call} within {} s: the call goes back to be delivered again",
                shared.name,
                started.elapsed().as_secs()
            );
            let _ = message.ack_with(AckKind::Nak(None)).await;
            return;
        }
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    // A lost acknowledgement only makes the server deliver the call again, and the
    // host drops the second result: no need to wait for the server's word here.
    let _ = message.ack().await;
}

impl WorkerSettings {
    /// Checks the settings a worker is started with.
    pub fn validate(&self) -> Result<()> {
        if self.max_deliver < 1 {
            return Err(Error::new("--max-deliver must be at least 1"));
        }
        Ok(())
    }
}
