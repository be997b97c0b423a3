//! The host's side: a [`Dispatcher`] publishes planner calls and routes their results
//! back to the engine's threads, each of which holds a [`BrokeredPlanner`].

use std::{
    collections::HashMap,
    sync::{
        atomic::{AtomicU64, Ordering},
        mpsc, Arc, Mutex,
    },
    time::{Duration, Instant},
};

use async_nats::jetstream::{self, consumer::pull};
use futures_util::StreamExt;
use opof_sdk::{Error, Outcome, Parameters, Planner, Problem, Result};
use serde::{Deserialize, Serialize};

use super::{
    broker_error, call_subject, ensure_streams, result_subject,
    wire::{decode, encode, CallMessage, Hello, ResultMessage},
    BrokerSettings, CALLS_STREAM, PING_SUBJECT, RESULTS_STREAM,
};
use crate::{engine::PlannerSource, isolate::protocol::Request};

/// What the calls run: a domain spec of a plugin at one version.
#[derive(Clone, Debug)]
pub struct Target {
    /// The plugin's name.
    pub plugin: String,
    /// Its version.
    pub version: String,
    /// The domain's spec.
    pub spec: String,
    /// The longest a call may take, if the run sets a limit.
    pub timeout_s: Option<f64>,
}

/// How the broker carried a run's calls: the figures `probe --json` and `summary.json`
/// report.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BrokerStats {
    /// Calls that came back with a result.
    pub calls: u64,
    /// Results dropped because their call had one already (a call delivered twice).
    pub duplicates: u64,
    /// Results dropped because they did not echo their call's token: not from a
    /// worker that was delivered the call.
    #[serde(default)]
    pub rejected: u64,
    /// Calls that failed because no worker finished them within the deliveries allowed.
    pub undelivered: u64,
    /// Calls published again at the end of a training segment, having waited several
    /// times as long as calls take (their worker may be cut off from the broker).
    #[serde(default)]
    pub resent: u64,
    /// Mean milliseconds a call spent outside the planner: from publishing it to
    /// reading its result, less the planner's own time on the worker.
    pub overhead_ms: f64,
}

/// The calls in flight and what became of the others.
#[derive(Default)]
struct Ledger {
    /// Waiting calls: their token, and where their result goes.
    waiting: HashMap<String, (String, mpsc::Sender<Reply>)>,
    /// The stream sequence of each published call still waiting.
    sequences: HashMap<u64, String>,
    stats: BrokerStats,
    overhead_s: f64,
    /// The planners' own seconds, over the calls that came back with a duration.
    planned_s: f64,
    planned: u64,
    /// When the last result (or the first call) came, for the warning of workers gone.
    heard: Option<Instant>,
}

/// What a waiting call hears.
struct Reply {
    outcome: std::result::Result<Outcome, String>,
    /// The planner's own seconds on the worker (zero for an undelivered call).
    duration_s: f64,
}

/// Whether the connection is up, and since when it is down.
#[derive(Default)]
struct Link {
    down_since: Mutex<Option<Instant>>,
    fatal: Mutex<Option<Error>>,
}

/// Publishes a run's calls and routes their results, for every [`BrokeredPlanner`]
/// of the run.
pub struct Dispatcher {
    runtime: tokio::runtime::Runtime,
    js: jetstream::Context,
    client: async_nats::Client,
    target: Target,
    subject: String,
    /// The run's id on the broker.
    run: String,
    /// The prefix of this session's call ids: `<run>.<session>.`.
    prefix: String,
    next: AtomicU64,
    ledger: Arc<Mutex<Ledger>>,
    link: Arc<Link>,
    settings: BrokerSettings,
    /// The engine grants no more calls until those in flight end ([`PlannerSource::draining`]).
    draining: std::sync::atomic::AtomicBool,
}

/// How often a waiting call checks whether the run must stop.
const POLL: Duration = Duration::from_millis(200);

/// At a segment's end, a call is published again once it has waited this many times
/// as long as calls take on average, and at least [`STRAGGLER_MIN`].
const STRAGGLER_FACTOR: f64 = 4.0;
/// See [`STRAGGLER_FACTOR`].
const STRAGGLER_MIN: Duration = Duration::from_secs(2);
/// Times a call is published again at most.
const MAX_RESENDS: u32 = 2;

impl Dispatcher {
    /// Connects to the broker for the run `run`, clears what an earlier session of the
    /// same run left there (calls not yet taken, results not yet read: a resumed run
    /// issues its calls again), and starts reading results.
    pub fn connect(settings: &BrokerSettings, run: &str, target: Target) -> Result<Arc<Self>> {
        let runtime = super::runtime("opof-broker")?;
        let link = Arc::new(Link::default());
        let url = settings.shown_url();
        let events = {
            let link = link.clone();
            move |event: async_nats::Event| {
                let mut down = link.down_since.lock().expect("not poisoned");
                match event {
                    async_nats::Event::Disconnected if down.is_none() => {
                        eprintln!("warning: lost the broker at {url}: waiting for it to return");
                        *down = Some(Instant::now());
                    }
                    async_nats::Event::Connected if down.take().is_some() => {
                        eprintln!("the broker at {url} is back: continuing");
                    }
                    _ => {}
                }
            }
        };
        let session = format!(
            "{:x}{:x}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos() as u64)
        );
        let ledger = Arc::new(Mutex::new(Ledger::default()));
        let (client, js) = runtime.block_on(async {
            let client = settings
                .connect(&format!("opof-host {run}"), super::Role::Host, events)
                .await?;
            let js = jetstream::new(client.clone());
            ensure_streams(&js).await?;
            clear_run(&js, run).await?;
            Ok::<_, Error>((client, js))
        })?;
        let dispatcher = Arc::new(Dispatcher {
            subject: call_subject(&target.plugin, &target.version, run),
            run: run.to_string(),
            prefix: format!("{run}.{session}."),
            runtime,
            js,
            client,
            target,
            next: AtomicU64::new(0),
            ledger,
            link,
            settings: settings.clone(),
            draining: std::sync::atomic::AtomicBool::new(false),
        });
        dispatcher.start_readers(run)?;
        Ok(dispatcher)
    }

    /// Starts the tasks that read results and undeliverable-call advisories, and the
    /// watchdog of the connection.
    fn start_readers(self: &Arc<Self>, run: &str) -> Result<()> {
        let results = self.runtime.block_on(session_consumer(
            &self.js,
            RESULTS_STREAM,
            pull::Config {
                durable_name: Some(format!("results-{run}")),
                filter_subject: result_subject(run),
                ack_policy: jetstream::consumer::AckPolicy::Explicit,
                ..Default::default()
            },
        ))?;
        let ledger = self.ledger.clone();
        self.runtime.spawn(read_each(results, move |message| {
            let ledger = ledger.clone();
            async move {
                if let Ok(result) = decode::<ResultMessage>(&message.payload) {
                    complete(&ledger, result);
                }
                let _ = message.ack().await;
            }
        }));
        // The advisories come through a consumer of the stream that keeps them, from
        // this session's start on: those that arrive while the connection is down
        // wait there.
        let advisories = self.runtime.block_on(session_consumer(
            &self.js,
            super::ADVISORIES_STREAM,
            pull::Config {
                durable_name: Some(format!("advisories-{run}")),
                deliver_policy: jetstream::consumer::DeliverPolicy::New,
                ack_policy: jetstream::consumer::AckPolicy::Explicit,
                ..Default::default()
            },
        ))?;
        let (ledger, js) = (self.ledger.clone(), self.js.clone());
        self.runtime.spawn(read_each(advisories, move |message| {
            let (ledger, js) = (ledger.clone(), js.clone());
            async move {
                let _ = message.ack().await;
                fail_undelivered(&message.payload, &ledger, &js).await;
            }
        }));
        let (link, ledger, timeout) = (
            self.link.clone(),
            self.ledger.clone(),
            self.settings.timeout,
        );
        let url = self.settings.shown_url();
        let wanted = format!("{}@{}", self.target.plugin, self.target.version);
        self.runtime.spawn(async move {
            loop {
                tokio::time::sleep(POLL).await;
                let down = *link.down_since.lock().expect("not poisoned");
                if down.is_none() {
                    // Calls waiting and no result for a whole timeout while the broker
                    // answers: the workers are silent. Say so (once per silence), and
                    // keep waiting; workers may come back.
                    let mut ledger = ledger.lock().expect("not poisoned");
                    let waiting = ledger.waiting.len();
                    match ledger.heard {
                        Some(heard) if waiting > 0 && heard.elapsed() >= timeout => {
                            eprintln!(
                                "warning: no result from the workers for {} s ({waiting} calls waiting): are workers with {wanted} running?",
                                timeout.as_secs_f64()
                            );
                            ledger.heard = Some(Instant::now());
                        }
                        None if waiting > 0 => ledger.heard = Some(Instant::now()),
                        _ => {}
                    }
                }
                if down.is_some_and(|since| since.elapsed() >= timeout) {
                    let error = Error::new(format!(
                        "the broker at {url} was unreachable for {} s (--broker-timeout): the run stops; resume it once the broker is back",
                        timeout.as_secs_f64()
                    ));
                    link.fatal.lock().expect("not poisoned").get_or_insert(error);
                    ledger.lock().expect("not poisoned").waiting.clear();
                    return;
                }
            }
        });
        Ok(())
    }

    /// Asks the workers who is there, for `wait`; returns every answer.
    pub fn ping(&self, wait: Duration) -> Vec<Hello> {
        self.runtime.block_on(ping(&self.client, wait))
    }

    /// Waits, up to the broker timeout, until workers that have the run's plugin at
    /// its version answer; returns their slots in all. Workers with another version
    /// of it are named in the error if none has this one.
    pub fn wait_for_workers(&self) -> Result<usize> {
        let started = Instant::now();
        let mut told = false;
        loop {
            let hellos = self.ping(Duration::from_millis(300));
            let (plugin, version) = (&self.target.plugin, &self.target.version);
            let slots = super::total_slots(
                (hellos.iter())
                    .filter(|h| h.plugins.iter().any(|(p, v)| p == plugin && v == version)),
            );
            if slots > 0 {
                return Ok(slots);
            }
            let others: Vec<String> = (hellos.iter())
                .flat_map(|h| {
                    (h.plugins.iter())
                        .filter(|(p, _)| p == plugin)
                        .map(move |(p, v)| format!("{} has {p}@{v}", h.worker))
                })
                .collect();
            if started.elapsed() >= self.settings.timeout {
                let seen = match (hellos.is_empty(), others.is_empty()) {
                    (true, _) => "no worker answered".to_string(),
                    (false, true) => {
                        format!("{} worker(s) answered without {plugin}", hellos.len())
                    }
                    (false, false) => format!("workers refuse its calls: {}", others.join(", ")),
                };
                return Err(Error::new(format!(
                    "no worker has {plugin}@{version} after {} s ({seen}): start opof-host worker where {plugin} {version} is installed",
                    self.settings.timeout.as_secs_f64()
                )));
            }
            if !told {
                told = true;
                let why = match others.is_empty() {
                    true => String::new(),
                    false => format!(" ({}; they refuse its calls)", others.join(", ")),
                };
                eprintln!(
                    "waiting up to {} s for workers with {plugin}@{version} on {}{why}",
                    self.settings.timeout.as_secs_f64(),
                    self.settings.shown_url()
                );
            }
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    /// The figures so far.
    pub fn stats(&self) -> BrokerStats {
        let ledger = self.ledger.lock().expect("not poisoned");
        let mut stats = ledger.stats.clone();
        let timed = stats.calls.saturating_sub(stats.undelivered);
        stats.overhead_ms = match timed {
            0 => 0.0,
            n => ledger.overhead_s / n as f64 * 1e3,
        };
        stats
    }

    /// Publishes a call's `payload` with the message id `message_id`, again until the
    /// server stores it (the message id lets the server drop a second copy of a
    /// publish whose acknowledgement was lost), and notes its stream sequence for the
    /// call `id`.
    fn publish(&self, id: &str, payload: &bytes::Bytes, message_id: &str) -> Result<()> {
        loop {
            if let Some(e) = self.fatal() {
                return Err(e);
            }
            let published = self.runtime.block_on(async {
                let ack = self
                    .js
                    .send_publish(
                        self.subject.clone(),
                        jetstream::message::PublishMessage::build()
                            .payload(payload.clone())
                            .message_id(message_id),
                    )
                    .await?;
                ack.await
                    .map_err(|e| Box::new(e) as Box<dyn std::error::Error + Send + Sync>)
            });
            match published {
                Ok(ack) => {
                    let mut ledger = self.ledger.lock().expect("not poisoned");
                    if ledger.waiting.contains_key(id) {
                        ledger.sequences.insert(ack.sequence, id.to_string());
                    }
                    return Ok(());
                }
                Err(_) => std::thread::sleep(POLL),
            }
        }
    }

    /// How long a call waits at a segment's end before it is published again.
    fn straggler_after(&self) -> Duration {
        let ledger = self.ledger.lock().expect("not poisoned");
        let mean = match ledger.planned {
            0 => 0.0,
            n => ledger.planned_s / n as f64,
        };
        Duration::from_secs_f64(STRAGGLER_FACTOR * mean).max(STRAGGLER_MIN)
    }

    /// Publishes one call and waits for its outcome.
    fn call(&self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        let id = format!(
            "{}{}",
            self.prefix,
            self.next.fetch_add(1, Ordering::Relaxed)
        );
        let token = super::wire::call_token();
        let message = CallMessage {
            call: id.clone(),
            token: token.clone(),
            run: self.run.clone(),
            plugin: self.target.plugin.clone(),
            version: self.target.version.clone(),
            domain: self.target.spec.clone(),
            timeout_s: self.target.timeout_s,
            request: Request::Plan {
                problem: problem.clone(),
                parameters: parameters.clone(),
                seed,
            },
        };
        let payload = encode(&message);
        let limit = self.client.server_info().max_payload;
        if limit > 0 && payload.len() > limit {
            // Every call of this domain is about as large: the run cannot go on.
            let error = Error::new(format!(
                "a planner call of {} bytes is larger than the broker's max_payload of {limit}: raise max_payload in the server's configuration",
                payload.len()
            ));
            self.link
                .fatal
                .lock()
                .expect("not poisoned")
                .get_or_insert(error.clone());
            return Err(error);
        }
        let (sender, receiver) = mpsc::channel();
        self.ledger
            .lock()
            .expect("not poisoned")
            .waiting
            .insert(id.clone(), (token, sender));
        let started = Instant::now();
        self.publish(&id, &payload, &id)?;
        let (mut since, mut resends) = (Instant::now(), 0);
        loop {
            match receiver.recv_timeout(POLL) {
                Ok(reply) => {
                    let mut ledger = self.ledger.lock().expect("not poisoned");
                    if reply.duration_s > 0.0 || reply.outcome.is_ok() {
                        ledger.overhead_s +=
                            (started.elapsed().as_secs_f64() - reply.duration_s).max(0.0);
                        ledger.planned_s += reply.duration_s;
                        ledger.planned += 1;
                    }
                    drop(ledger);
                    return reply.outcome.map_err(Error::new);
                }
                Err(mpsc::RecvTimeoutError::Timeout)
                    if resends < MAX_RESENDS
                        && self.draining.load(Ordering::SeqCst)
                        && since.elapsed() >= self.straggler_after() =>
                {
                    // Every other call of the segment may be done and every worker idle
                    // behind this one, whose worker may be cut off and keep its lease
                    // until the lease runs out: another worker runs it too, and the
                    // first result counts.
                    resends += 1;
                    eprintln!(
                        "warning: call {id} has waited {:.0} s at the end of a segment, several times as long as calls take: sent again for another worker (the one that took it may be cut off from the broker)",
                        started.elapsed().as_secs_f64()
                    );
                    self.publish(&id, &payload, &format!("{id}.again{resends}"))?;
                    self.ledger.lock().expect("not poisoned").stats.resent += 1;
                    since = Instant::now();
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Some(e) = self.fatal() {
                        return Err(e);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(self.fatal().unwrap_or_else(|| {
                        Error::new("the broker client stopped while a call was waiting")
                    }))
                }
            }
        }
    }
}

impl Drop for Dispatcher {
    /// Removes the session's results and advisories consumers and what is left of its run in the
    /// streams (calls a restarted server kept after they were acknowledged, results no
    /// one reads: a later session of the run issues its calls again) from the server,
    /// waiting a few seconds at most for a broker that is away.
    fn drop(&mut self) {
        let run = self.run.clone();
        let js = self.js.clone();
        self.runtime.block_on(async move {
            let cleared = async {
                for (stream, consumer) in [
                    (RESULTS_STREAM, format!("results-{run}")),
                    (super::ADVISORIES_STREAM, format!("advisories-{run}")),
                ] {
                    if let Ok(stream) = js.get_stream(stream).await {
                        let _ = stream.delete_consumer(&consumer).await;
                    }
                }
                let _ = clear_run(&js, &run).await;
            };
            let _ = tokio::time::timeout(Duration::from_secs(3), cleared).await;
        });
    }
}

impl PlannerSource for Arc<Dispatcher> {
    fn planner(&self, _: &dyn opof_sdk::Domain) -> Result<Box<dyn Planner>> {
        Ok(Box::new(BrokeredPlanner(self.clone())))
    }

    fn fatal(&self) -> Option<Error> {
        Dispatcher::fatal(self)
    }

    fn draining(&self, draining: bool) {
        self.draining.store(draining, Ordering::SeqCst);
    }
}

impl Dispatcher {
    /// The error that ends the run, once the broker has been away too long.
    fn fatal(&self) -> Option<Error> {
        self.link.fatal.lock().expect("not poisoned").clone()
    }
}

/// A planner whose calls run on brokered workers.
pub struct BrokeredPlanner(Arc<Dispatcher>);

impl Planner for BrokeredPlanner {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        self.0.call(problem, parameters, seed)
    }
}

/// Asks the workers who is there, and collects the answers that come within `wait`.
pub async fn ping(client: &async_nats::Client, wait: Duration) -> Vec<Hello> {
    let inbox = client.new_inbox();
    let Ok(mut replies) = client.subscribe(inbox.clone()).await else {
        return Vec::new();
    };
    if client
        .publish_with_reply(PING_SUBJECT, inbox, bytes::Bytes::new())
        .await
        .is_err()
    {
        return Vec::new();
    }
    let mut hellos = Vec::new();
    let deadline = tokio::time::Instant::now() + wait;
    while let Ok(Some(reply)) = tokio::time::timeout_at(deadline, replies.next()).await {
        if let Ok(hello) = decode::<Hello>(&reply.payload) {
            hellos.push(hello);
        }
    }
    hellos
}

/// The workers that answer on the broker within a second, for `opof-host workers`.
pub fn list_workers(settings: &BrokerSettings) -> Result<Vec<Hello>> {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| Error::new(format!("cannot start the broker client: {e}")))?;
    runtime.block_on(async {
        let client = settings
            .connect("opof-host workers", super::Role::Host, |_| {})
            .await?;
        let mut hellos = ping(&client, Duration::from_secs(1)).await;
        hellos.sort_by(|a, b| a.worker.cmp(&b.worker));
        Ok(hellos)
    })
}

/// Hands a result to its waiting call: the first for a call id wins.
fn complete(ledger: &Mutex<Ledger>, result: ResultMessage) {
    let mut ledger = ledger.lock().expect("not poisoned");
    let echoed = (ledger.waiting.get(&result.call)).map(|(token, _)| *token == result.token);
    if echoed == Some(false) {
        ledger.stats.rejected += 1;
        return;
    }
    match ledger
        .waiting
        .remove(&result.call)
        .map(|(_, sender)| sender)
    {
        Some(sender) => {
            ledger.sequences.retain(|_, id| *id != result.call);
            ledger.stats.calls += 1;
            ledger.heard = Some(Instant::now());
            let _ = sender.send(Reply {
                outcome: result.outcome,
                duration_s: result.duration_s,
            });
        }
        // Another session's call, or a second result of one already answered.
        None => ledger.stats.duplicates += 1,
    }
}

/// The part of a max-deliveries advisory that names the call.
#[derive(Deserialize)]
struct MaxDeliveries {
    stream_seq: u64,
    deliveries: u64,
}

/// This session's durable consumer `config` of `stream`, made afresh (one an earlier
/// session of the run left is removed first).
async fn session_consumer(
    js: &jetstream::Context,
    stream: &str,
    config: pull::Config,
) -> Result<jetstream::consumer::Consumer<pull::Config>> {
    let handle = js
        .get_stream(stream)
        .await
        .map_err(|e| broker_error(&format!("open the stream {stream}"), e))?;
    if let Some(name) = &config.durable_name {
        let _ = handle.delete_consumer(name).await;
    }
    handle
        .create_consumer(config)
        .await
        .map_err(|e| broker_error(&format!("create the run's consumer of {stream}"), e))
}

/// Hands every message of `consumer` to `handle`, for ever, reading again after the
/// server was away.
async fn read_each<F, Fut>(consumer: jetstream::consumer::Consumer<pull::Config>, mut handle: F)
where
    F: FnMut(jetstream::Message) -> Fut,
    Fut: std::future::Future<Output = ()>,
{
    loop {
        let Ok(mut messages) = consumer.messages().await else {
            tokio::time::sleep(POLL).await;
            continue;
        };
        while let Some(message) = messages.next().await {
            let Ok(message) = message else {
                // A missed heartbeat while the server is away: read again.
                break;
            };
            handle(message).await;
        }
        tokio::time::sleep(POLL).await;
    }
}

/// Fails the call a max-deliveries advisory names, if it is one of this session's.
async fn fail_undelivered(payload: &[u8], ledger: &Mutex<Ledger>, js: &jetstream::Context) {
    let Ok(advisory) = serde_json::from_slice::<MaxDeliveries>(payload) else {
        return;
    };
    let failed = {
        let mut ledger = ledger.lock().expect("not poisoned");
        let id = ledger.sequences.remove(&advisory.stream_seq);
        let sender = (id.and_then(|id| ledger.waiting.remove(&id))).map(|(_, sender)| sender);
        if sender.is_some() {
            ledger.stats.calls += 1;
            ledger.stats.undelivered += 1;
        }
        sender
    };
    let Some(sender) = failed else {
        return;
    };
    let _ = sender.send(Reply {
        outcome: Err(format!(
            "no worker finished the call in {} deliveries (the workers that took it died or lost their lease)",
            advisory.deliveries
        )),
        duration_s: 0.0,
    });
    if let Ok(stream) = js.get_stream(CALLS_STREAM).await {
        let _ = stream.delete_message(advisory.stream_seq).await;
    }
}

/// Removes a run's calls not yet taken and results not yet read.
async fn clear_run(js: &jetstream::Context, run: &str) -> Result<()> {
    for (stream, subject) in [
        (CALLS_STREAM, format!("opof.call.*.*.{run}")),
        (RESULTS_STREAM, result_subject(run)),
    ] {
        let stream = js
            .get_stream(stream)
            .await
            .map_err(|e| broker_error("open its streams", e))?;
        stream
            .purge()
            .filter(subject)
            .await
            .map_err(|e| broker_error("clear an earlier session's calls", e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(call: &str, token: &str, objective: f64) -> ResultMessage {
        ResultMessage {
            call: call.to_string(),
            token: token.to_string(),
            worker: "w".to_string(),
            duration_s: 0.1,
            outcome: Ok(Outcome::new(objective)),
        }
    }

    #[test]
    fn a_result_counts_only_if_it_echoes_its_calls_token() {
        let ledger = Mutex::new(Ledger::default());
        let (sender, receiver) = mpsc::channel();
        (ledger.lock().unwrap().waiting).insert("r.s.0".into(), ("secret".into(), sender));
        complete(&ledger, result("r.s.0", "guessed", 99.0));
        complete(&ledger, result("r.s.0", "", 98.0));
        assert!(receiver.try_recv().is_err());
        complete(&ledger, result("r.s.0", "secret", -1.0));
        let reply = receiver.try_recv().unwrap();
        assert_eq!(reply.outcome.unwrap().objective, -1.0);
        complete(&ledger, result("r.s.0", "secret", -2.0));
        let stats = ledger.lock().unwrap().stats.clone();
        assert_eq!((stats.calls, stats.rejected, stats.duplicates), (1, 2, 1));
    }
}
