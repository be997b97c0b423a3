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

/// One slot: takes one call at a time. It stays with the consumer that last gave it a
/// call, with a pull request waiting at the server, so that a run's next call reaches
/// it at once; when that consumer has nothing for it, it moves to one that has calls
/// waiting.
async fn slot(
    number: usize,
    shared: Arc<Shared>,
    consumers: Vec<jetstream::consumer::Consumer<pull::Config>>,
    pending: Arc<Pending>,
) {
    let mut planners: Planners = Planners::default();
    let mut current: Option<usize> = None;
    while !shared.stopping.load(Ordering::SeqCst) {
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
        let batch = consumers[index]
            .batch()
            .max_messages(1)
            .expires(PULL_EXPIRY)
            .messages()
            .await;
        let Ok(mut batch) = batch else {
            shared.restore_consumer(index).await;
            current = None;
            tokio::time::sleep(PENDING_CHECK).await;
            continue;
        };
        let mut took = false;
        while let Some(message) = batch.next().await {
            let Ok(message) = message else {
                shared.restore_consumer(index).await;
                break;
            };
            took = true;
            planners = handle(&shared, message, planners).await;
            shared.done.fetch_add(1, Ordering::SeqCst);
        }
        current = (took || consumers.len() == 1).then_some(index);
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

/// Runs one call and publishes its result; returns the slot's planners.
async fn handle(shared: &Shared, message: jetstream::Message, mut planners: Planners) -> Planners {
    let call = decode::<CallMessage>(&message.payload)
        .and_then(|call| call.check(message.subject.as_str()).map(|()| call));
    let call = match call {
        Ok(call) => call,
        Err(why) => {
            // Not a call of this protocol: nothing to answer, and no use delivering it again.
            tracing::warn!("worker {}: dropped {why}", shared.name);
            let _ = message.ack_with(AckKind::Term).await;
            return planners;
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
    let message = Arc::new(message);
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
            // The lease is renewed while the planner runs.
            let renewing = {
                let message = message.clone();
                let period = shared.settings.lease / 3;
                tokio::spawn(async move {
                    loop {
                        tokio::time::sleep(period).await;
                        let _ = message.ack_with(AckKind::Progress).await;
                    }
                })
            };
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
            renewing.abort();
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
    // Stored by the server before the call is acknowledged; the call id makes a
    // result published twice one result. Tried for one lease (a few seconds once the
    // worker is stopping); then the call is left to be delivered again.
    let started = Instant::now();
    let patience = |stopping: bool| match stopping {
        true => shared.settings.lease.min(STOPPING_PATIENCE),
        false => shared.settings.lease,
    };
    loop {
        let published = shared
            .js
            .send_publish(
                result_subject(&call.run),
                jetstream::message::PublishMessage::build()
                    .payload(payload.clone())
                    .message_id(&call.call),
            )
            .await;
        if let Ok(ack) = published {
            if ack.await.is_ok() {
                break;
            }
        }
        if started.elapsed() >= patience(shared.stopping.load(Ordering::SeqCst)) {
            tracing::warn!(
                "worker {}: the broker did not store the result of call {} within {} s: the call goes back to be delivered again",
                shared.name,
                call.call,
                started.elapsed().as_secs()
            );
            let _ = message.ack_with(AckKind::Nak(None)).await;
            return planners;
        }
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    // A lost acknowledgement only makes the server deliver the call again, and the
    // host drops the second result: no need to wait for the server's word here.
    let _ = message.ack().await;
    planners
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
