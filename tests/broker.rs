//! Brokered planner calls, end to end: a real `nats-server` with JetStream (started
//! here on a free port, stopped by its process id) and real `opof-host worker`
//! processes. A brokered run gives the same results as a local one; killed workers,
//! a killed host, a broker that goes away, workers without the run's plugin and wrong
//! credentials each end as they should, with no call lost or counted twice.

mod support;

use std::{
    collections::BTreeMap,
    path::{Path, PathBuf},
    process::{Child, Command, Stdio},
    time::{Duration, Instant},
};

use futures_util::StreamExt;
use support::{
    arg,
    broker::{Nats, Worker},
    command, command_in, json, objectives, ok, one_error_line, output, plugin_dir,
};

/// `train` of random search on `domain` into `out`, brokered through `url` (with
/// `--broker-timeout timeout`) if given, with `--workers` if given.
fn train_args<'a>(
    domain: &'a str,
    calls: &'a str,
    out: &'a Path,
    url: Option<&'a str>,
    timeout: &'a str,
    workers: Option<&'a str>,
) -> Vec<&'a str> {
    let mut args = vec![
        "train",
        "--domain",
        domain,
        "--algo",
        "random[batch=4]",
        "--calls",
        calls,
        "--eval-every",
        "20",
        "--out",
        arg(out),
    ];
    if let Some(url) = url {
        args.extend_from_slice(&["--broker", url, "--broker-timeout", timeout]);
    }
    if let Some(workers) = workers {
        args.extend_from_slice(&["--workers", workers]);
    }
    args
}

/// The training calls of every complete record file of a run, by call number.
fn recorded_calls(dir: &Path) -> BTreeMap<u64, usize> {
    let mut calls = BTreeMap::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
        .collect();
    files.sort();
    for file in files {
        let bytes = std::fs::read(&file).unwrap();
        let Ok(stream) = mcap::MessageStream::new(&bytes) else {
            continue;
        };
        for message in stream {
            let Ok(message) = message else {
                break;
            };
            if message.channel.topic == "/calls" {
                let call: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
                *calls.entry(call["call"].as_u64().unwrap()).or_default() += 1;
            }
        }
    }
    calls
}

/// Starts `opof-host ARGS` (a run into `out`) with its stderr sent to `stderr`, and
/// waits for the run's first checkpoint.
fn start_run(args: &[&str], out: &Path, stderr: Stdio) -> Child {
    let mut host = command(args)
        .stdout(Stdio::null())
        .stderr(stderr)
        .spawn()
        .unwrap();
    wait_for_checkpoint(out, &mut host);
    host
}

/// Waits until the run in `dir` has a checkpoint.
fn wait_for_checkpoint(dir: &Path, host: &mut Child) {
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let has = std::fs::read_dir(dir.join("checkpoints")).is_ok_and(|mut d| {
            d.any(|e| e.is_ok_and(|e| e.path().extension().is_some_and(|x| x == "ckpt")))
        });
        if has {
            return;
        }
        assert!(host.try_wait().unwrap().is_none(), "the run ended early");
        assert!(Instant::now() < deadline, "no checkpoint within a minute");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn a_brokered_run_gives_the_same_results_as_a_local_one() {
    let nats = Nats::start(&[]);
    let _worker = Worker::start(&nats.url(), 1, &[]);
    let listed: serde_json::Value =
        serde_json::from_str(&ok(&["workers", "--broker", &nats.url(), "--json"])).unwrap();
    assert_eq!(listed.as_array().unwrap().len(), 1, "{listed}");
    assert_eq!(listed[0]["slots"], 1);
    let plugins = listed[0]["plugins"].as_array().unwrap();
    assert!(plugins.iter().any(|p| p[0] == "opof-grid2d"), "{listed}");
    let dir = tempfile::tempdir().unwrap();
    let (local, brokered) = (dir.path().join("local"), dir.path().join("brokered"));
    let domain = "RandomWalk2D[5, count=40]";
    ok(&train_args(domain, "120", &local, None, "20", Some("1")));
    let url = nats.url();
    ok(&train_args(
        domain,
        "120",
        &brokered,
        Some(&url),
        "20",
        Some("1"),
    ));
    let (a, b) = (
        json(&local.join("summary.json")),
        json(&brokered.join("summary.json")),
    );
    assert_eq!(objectives(&a), objectives(&b));
    assert_eq!(a["baseline"], b["baseline"]);
    assert_eq!(a["calls"], b["calls"]);
    // Training, then seven evaluations and the baseline on the 40 test problems.
    assert!(
        b["broker"]["calls"].as_u64().unwrap() >= 120 + 8 * 40,
        "{b}"
    );
    assert_eq!(b["broker"]["duplicates"], 0);
    assert!(b["broker"]["overhead_ms"].as_f64().unwrap() > 0.0);
    assert!(b["calls_per_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_server_with_little_storage_keeps_its_streams_unreserved_and_serves() {
    // 300 MB of file store: one stream's reservation fits, the others' do not (as on a
    // machine with 400 MB of free disk, whose server takes three quarters of it).
    let dir = tempfile::tempdir().unwrap();
    let conf = dir.path().join("small.conf");
    std::fs::write(&conf, "jetstream { max_file_store: 300MB }\n").unwrap();
    let nats = Nats::start(&["-c", arg(&conf)]);
    let worker = Worker::start(&nats.url(), 1, &[]);
    worker.wait_for("cannot reserve");
    let out = dir.path().join("run");
    let url = nats.url();
    ok(&train_args(
        "RandomWalk2D[5, count=10]",
        "40",
        &out,
        Some(&url),
        "20",
        Some("1"),
    ));
    assert_eq!(json(&out.join("summary.json"))["calls"], 40);
}

#[test]
fn a_python_domain_plans_on_brokered_workers_as_it_does_locally() {
    let nats = Nats::start(&[]);
    let mut worker = command(&[]);
    support::with_python_domains(&mut worker);
    let _worker = Worker::start_with(worker, &nats.url(), 1, &[]);
    let dir = tempfile::tempdir().unwrap();
    let (local, brokered) = (dir.path().join("local"), dir.path().join("brokered"));
    let domain = "py[random_walk:RandomWalk2D, 5, count=40]";
    let url = nats.url();
    for (out, url) in [(&local, None), (&brokered, Some(url.as_str()))] {
        let mut host = command(&train_args(domain, "120", out, url, "20", Some("1")));
        support::with_python_domains(&mut host);
        let done = output(host);
        assert!(done.success, "{}", done.stderr);
    }
    let (a, b) = (
        json(&local.join("summary.json")),
        json(&brokered.join("summary.json")),
    );
    // The walks are seeded by the calls' seeds, wherever they run.
    assert_eq!(objectives(&a), objectives(&b));
    assert_eq!(b["failed_calls"], 0);
    assert!(b["broker"]["calls"].as_u64().unwrap() >= 120, "{b}");
}

#[test]
fn a_worker_killed_mid_call_loses_nothing() {
    let nats = Nats::start(&[]);
    let mut doomed = Worker::start(&nats.url(), 2, &[]);
    let _other = Worker::start(&nats.url(), 2, &[]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let url = nats.url();
    let args = train_args(
        "Faulty[every=0, sleep_ms=100]",
        "60",
        &out,
        Some(&url),
        "20",
        None,
    );
    let mut host = start_run(&args, &out, Stdio::null());
    std::thread::sleep(Duration::from_millis(300));
    doomed.kill();
    assert!(host.wait().unwrap().success());
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["status"], "finished");
    assert_eq!(summary["calls"], 60);
    assert_eq!(summary["failed_calls"], 0, "{summary}");
    let calls = recorded_calls(&out);
    assert_eq!(
        calls.keys().copied().collect::<Vec<_>>(),
        (0..60).collect::<Vec<_>>()
    );
    assert!(calls.values().all(|&n| n == 1), "{calls:?}");
}

#[test]
fn a_host_killed_mid_run_resumes_with_nothing_lost_or_counted_twice() {
    let nats = Nats::start(&[]);
    let _worker = Worker::start(&nats.url(), 2, &[]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let url = nats.url();
    let args = train_args(
        "Faulty[every=0, sleep_ms=50]",
        "80",
        &out,
        Some(&url),
        "20",
        None,
    );
    let mut host = start_run(&args, &out, Stdio::null());
    std::thread::sleep(Duration::from_millis(400));
    host.kill().unwrap();
    host.wait().unwrap();
    // The broker recorded in a run directory is used only on the user's word.
    let refused = support::fails(&["resume", arg(&out)]);
    assert!(refused.contains("--recorded-broker"), "{refused}");
    ok(&["resume", arg(&out), "--broker", &url]);
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["status"], "finished");
    assert_eq!(summary["calls"], 80);
    // The resumed session records every call from its checkpoint on, each once (the
    // killed session's record ends where it was cut, and is not read here).
    let resumed = out.join("run.1.mcap");
    let bytes = std::fs::read(&resumed).expect("a record of the resumed session");
    let mut numbers = Vec::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        if message.channel.topic == "/calls" {
            let call: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
            numbers.push(call["call"].as_u64().unwrap());
        }
    }
    numbers.sort();
    let first = numbers[0];
    assert_eq!(first % 20, 0, "the resumed session starts at a checkpoint");
    assert_eq!(numbers, (first..80).collect::<Vec<_>>());
}

#[test]
fn the_host_waits_for_a_broker_that_goes_away_and_stops_after_its_timeout() {
    let mut nats = Nats::start(&[]);
    let _worker = Worker::start(&nats.url(), 2, &[]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let url = nats.url();
    let args = train_args(
        "Faulty[every=0, sleep_ms=50]",
        "80",
        &out,
        Some(&url),
        "20",
        None,
    );
    let host = start_run(&args, &out, Stdio::piped());
    nats.stop();
    std::thread::sleep(Duration::from_secs(2));
    nats.restart();
    let finished = host.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&finished.stderr);
    assert!(finished.status.success(), "{stderr}");
    assert!(stderr.contains("lost the broker"), "{stderr}");
    assert!(stderr.contains("is back: continuing"), "{stderr}");
    assert_eq!(json(&out.join("summary.json"))["calls"], 80);

    // Gone for longer than --broker-timeout: one line, and the checkpoints stay.
    let out = dir.path().join("timed-out");
    let args = train_args(
        "Faulty[every=0, sleep_ms=50]",
        "200",
        &out,
        Some(&url),
        "2",
        None,
    );
    let host = start_run(&args, &out, Stdio::piped());
    nats.stop();
    let out_of_time = host.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out_of_time.stderr);
    let last = stderr.lines().last().unwrap_or_default();
    assert!(!out_of_time.status.success());
    assert!(
        last.starts_with("error: ") && last.contains("was unreachable for 2 s (--broker-timeout)"),
        "{stderr}"
    );
    assert!(std::fs::read_dir(out.join("checkpoints")).unwrap().count() > 0);
    assert_eq!(json(&out.join("summary.json"))["status"], "failed");
}

#[test]
fn a_host_cut_off_by_a_silent_partition_notices_and_stops_after_its_timeout() {
    let nats = Nats::start(&[]);
    let _worker = Worker::start(&nats.url(), 2, &[]);
    let proxy = support::proxy::Proxy::start(&nats.url());
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let url = proxy.url();
    let args = train_args(
        "Faulty[every=0, sleep_ms=50]",
        "100000",
        &out,
        Some(&url),
        "6",
        None,
    );
    let mut host = start_run(&args, &out, Stdio::piped());
    proxy.silence();
    let cut = Instant::now();
    while host.try_wait().unwrap().is_none() {
        if cut.elapsed() > Duration::from_secs(60) {
            host.kill().unwrap();
            panic!("the host did not notice the partition within a minute");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let out = host.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("lost the broker"), "{stderr}");
    assert!(stderr.contains("unreachable for 6 s"), "{stderr}");
    assert!(!stderr.contains("no result from the workers"), "{stderr}");
    assert!(
        cut.elapsed() < Duration::from_secs(30),
        "{:?}",
        cut.elapsed()
    );
}

#[test]
fn workers_without_the_runs_plugin_refuse_and_the_host_says_so() {
    let nats = Nats::start(&[]);
    // A worker whose only domain plugin is the fixture: its executable's directory
    // holds nothing else.
    let alone = tempfile::tempdir().unwrap();
    let exe = alone.path().join("opof-host");
    std::fs::copy(env!("CARGO_BIN_EXE_opof-host"), &exe).unwrap();
    let fixture = support::library("fixture_faulty");
    std::fs::copy(&fixture, alone.path().join(fixture.file_name().unwrap())).unwrap();
    let mut worker = Command::new(&exe);
    worker
        .env("OPOF_REGISTRY", alone.path().join("no-registry"))
        .env_remove("OPOF_PLUGIN_PATH");
    let _worker = Worker::start_with(worker, &nats.url(), 1, &[]);
    let dir = tempfile::tempdir().unwrap();
    let url = nats.url();
    let run = dir.path().join("run");
    let args = train_args("RandomWalk2D[5]", "20", &run, Some(&url), "2", None);
    let out = output(command(&args));
    assert!(!out.success);
    let lines: Vec<&str> = out.stderr.lines().collect();
    assert_eq!(lines.len(), 2, "{}", out.stderr);
    assert!(
        lines[0].starts_with("waiting up to 2 s for workers with opof-grid2d@0.1.0"),
        "{}",
        out.stderr
    );
    let expected =
        "no worker has opof-grid2d@0.1.0 after 2 s (1 worker(s) answered without opof-grid2d)";
    assert!(
        lines[1].starts_with("error: ") && lines[1].contains(expected),
        "{}",
        out.stderr
    );
    assert!(!run.exists());
}

#[test]
fn wrong_credentials_are_refused() {
    let nats = Nats::start(&["--user", "opof", "--pass", "s3cret"]);
    let mut wrong = command(&["worker", "--connect", &nats.url(), "--user", "opof"]);
    wrong.env("OPOF_BROKER_PASSWORD", "wrong");
    let out = output(wrong);
    let line = one_error_line(&["worker"], out);
    assert!(line.contains("refused these credentials"), "{line}");
    // The right ones work, from the environment too.
    let mut right = command(&[]);
    right.env("OPOF_BROKER_PASSWORD", "s3cret");
    let _worker = Worker::start_with(right, &nats.url(), 1, &["--user", "opof"]);
    let mut probe = command_in(
        &plugin_dir(),
        &[
            "probe",
            "--domain",
            "RandomWalk2D[5]",
            "--calls",
            "20",
            "--broker",
            &nats.url(),
            "--user",
            "opof",
            "--json",
        ],
    );
    probe.env("OPOF_BROKER_PASSWORD", "s3cret");
    let probed = output(probe);
    assert!(probed.success, "{}", probed.stderr);
    let report: serde_json::Value = serde_json::from_str(&probed.stdout).unwrap();
    assert_eq!(report["broker"]["calls"], 20);
}

/// Runs `future` to its end on a runtime of its own (a test's NATS client).
fn block_on<T>(future: impl std::future::Future<Output = T>) -> T {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap()
        .block_on(future)
}

/// The plugin name and version of the grid domains, as `list` reports them.
fn grid_plugin() -> (String, String) {
    let listed: serde_json::Value = serde_json::from_str(&ok(&["list", "--json"])).unwrap();
    let grid = (listed["domains"].as_array().unwrap().iter())
        .find(|d| d["name"] == "RandomWalk2D")
        .expect("the grid plugin");
    let field = |name: &str| grid[name].as_str().unwrap().to_string();
    (field("plugin"), field("version"))
}

/// Publishes `payload` on `subject` of the server at `url` and waits for the server
/// to store it.
fn publish(url: &str, subject: String, payload: Vec<u8>) {
    block_on(async {
        let client = async_nats::connect(url).await.unwrap();
        let js = async_nats::jetstream::new(client);
        js.publish(subject, payload.into())
            .await
            .unwrap()
            .await
            .unwrap();
    });
}

#[test]
fn a_malformed_call_is_dropped_and_the_worker_serves_on_and_stops_on_sigterm() {
    let nats = Nats::start(&[]);
    let mut worker = Worker::start(&nats.url(), 1, &[]);
    let (plugin, version) = grid_plugin();
    let (plugin, version) = (plugin.as_str(), version.as_str());
    // A call whose run id is empty: its result would go to "opof.result.".
    let call = serde_json::json!({
        "call": "", "token": "00", "run": "", "plugin": plugin, "version": version,
        "domain": "RandomWalk2D[5]",
        "request": {"Plan": {"problem": {"id": 0, "features": [], "payload": ""},
                             "parameters": [], "seed": 0}},
    });
    let subject = opof_host::broker::call_subject(plugin, version, "x");
    publish(&nats.url(), subject, serde_json::to_vec(&call).unwrap());
    worker.wait_for("dropped a call whose run id");
    let probed = output(command(&[
        "probe",
        "--domain",
        "RandomWalk2D[5]",
        "--calls",
        "20",
        "--broker",
        &nats.url(),
        "--broker-timeout",
        "20",
        "--json",
    ]));
    assert!(probed.success, "{}", probed.stderr);
    assert!(
        worker.terminate(Duration::from_secs(15)),
        "the worker ignored SIGTERM"
    );
}

#[test]
fn a_result_that_does_not_echo_its_calls_token_is_rejected() {
    use opof_host::broker::wire::{CallMessage, ResultMessage};
    let nats = Nats::start(&[]);
    let _worker = Worker::start(&nats.url(), 1, &[]);
    let url = nats.url();
    let (probed, forged) = block_on(async {
        let client = async_nats::connect(&url).await.unwrap();
        let js = async_nats::jetstream::new(client.clone());
        let mut calls = client.subscribe("opof.call.>").await.unwrap();
        let probe = command(&[
            "probe",
            "--domain",
            "Faulty[every=0, sleep_ms=1000]",
            "--calls",
            "4",
            "--workers",
            "1",
            "--broker",
            &url,
            "--json",
        ]);
        let probing = std::thread::spawn(move || output(probe));
        // Anyone who sees a call's id answers it first, with a better objective (a call
        // takes the worker a second: the forgery, sent the moment the call is seen,
        // comes while the call still waits).
        let mut forged = 0;
        while forged < 3 {
            let seen = calls.next().await.unwrap();
            let call: CallMessage = serde_json::from_slice(&seen.payload).unwrap();
            let fake = ResultMessage {
                call: call.call.clone(),
                token: String::new(),
                worker: "impostor".into(),
                duration_s: 0.0,
                outcome: Ok(opof_sdk::Outcome::new(1e6)),
            };
            let subject = opof_host::broker::result_subject(&call.run);
            let bytes = serde_json::to_vec(&fake).unwrap();
            js.publish(subject, bytes.into())
                .await
                .unwrap()
                .await
                .unwrap();
            forged += 1;
        }
        (probing.join().unwrap(), forged)
    });
    assert!(probed.success, "{}", probed.stderr);
    let report: serde_json::Value = serde_json::from_str(&probed.stdout).unwrap();
    assert_eq!(report["broker"]["rejected"], forged, "{report}");
    assert_eq!(report["broker"]["calls"], 4, "{report}");
    // No forged objective (1e6) among the outcomes: the fixture's lie in [-1, 0].
    let mean = report["objective_mean"].as_f64().unwrap();
    assert!((-1.0..=0.0).contains(&mean), "{report}");
}

#[test]
fn a_worker_whose_consumer_is_deleted_creates_it_again() {
    let nats = Nats::start(&[]);
    let worker = Worker::start(&nats.url(), 1, &[]);
    let (plugin, version) = grid_plugin();
    let consumer = opof_host::broker::consumer_name(&plugin, &version);
    block_on(async {
        let client = async_nats::connect(nats.url()).await.unwrap();
        let js = async_nats::jetstream::new(client);
        let stream = js.get_stream("OPOF_CALLS").await.unwrap();
        stream.delete_consumer(&consumer).await.unwrap();
    });
    let probed = output(command(&[
        "probe",
        "--domain",
        "RandomWalk2D[5]",
        "--calls",
        "20",
        "--broker",
        &nats.url(),
        "--broker-timeout",
        "20",
    ]));
    assert!(probed.success, "{}", probed.stderr);
    worker.wait_for("created anew if it was gone");
}

#[test]
fn a_password_stays_out_of_the_run_directory() {
    let nats = Nats::start(&["--user", "opof", "--pass", "s3cret"]);
    let mut worker = command(&[]);
    worker.env("OPOF_BROKER_PASSWORD", "s3cret");
    let _worker = Worker::start_with(worker, &nats.url(), 2, &["--user", "opof"]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let url = nats.url();
    let mut args = train_args("RandomWalk2D[5]", "40", &out, Some(&url), "20", None);
    args.extend_from_slice(&["--user", "opof", "--password", "s3cret"]);
    let trained = output(command(&args));
    assert!(trained.success, "{}", trained.stderr);
    assert!(
        trained.stderr.contains("visible to every user"),
        "{}",
        trained.stderr
    );
    for entry in walkdir(&out) {
        let bytes = std::fs::read(&entry).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        assert!(
            !text.contains("s3cret"),
            "{} holds the password",
            entry.display()
        );
    }
    let config = json(&out.join("config.json"));
    assert!(config["command"].to_string().contains("***"), "{config}");
    // Resumed on the recorded broker, with the password from the environment.
    let mut resumed = command(&["resume", arg(&out), "--recorded-broker", "--calls", "60"]);
    resumed.env("OPOF_BROKER_PASSWORD", "s3cret");
    let resumed = output(resumed);
    assert!(resumed.success, "{}", resumed.stderr);
    assert_eq!(json(&out.join("summary.json"))["calls"], 60);
}

/// Every file under `dir`.
fn walkdir(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        match entry.path() {
            p if p.is_dir() => files.extend(walkdir(&p)),
            p => files.push(p),
        }
    }
    files
}

#[test]
fn a_call_whose_workers_keep_dying_becomes_a_failed_call() {
    let nats = Nats::start(&[]);
    let url = nats.url();
    let flags = ["--max-deliver", "2", "--verbose"];
    let mut first = Worker::start(&url, 1, &flags);
    let probe = command(&[
        "probe",
        "--domain",
        "Faulty[every=1, mode=hang]",
        "--calls",
        "1",
        "--workers",
        "1",
        "--broker",
        &url,
        "--json",
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    // Each worker takes the call and hangs in it; killed, it loses its lease (one
    // second) and the call goes to the next, twice in all.
    first.wait_for("(delivery 1)");
    first.kill();
    let mut second = Worker::start(&url, 1, &flags);
    second.wait_for("(delivery 2)");
    second.kill();
    // A worker waiting for calls is what makes the server notice the call is spent.
    let _third = Worker::start(&url, 1, &flags);
    let out = probe.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["failures"], 1, "{report}");
    assert_eq!(report["broker"]["undelivered"], 1, "{report}");
}

#[test]
fn a_call_that_runs_out_of_deliveries_while_the_host_is_cut_off_still_fails() {
    let nats = Nats::start(&[]);
    let url = nats.url();
    let proxy = support::proxy::Proxy::start(&url);
    let flags = ["--max-deliver", "2", "--verbose"];
    let mut first = Worker::start(&url, 1, &flags);
    let probe = command(&[
        "probe",
        "--domain",
        "Faulty[every=1, mode=hang]",
        "--calls",
        "1",
        "--workers",
        "1",
        "--broker",
        &proxy.url(),
        "--broker-timeout",
        "60",
        "--json",
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    first.wait_for("(delivery 1)");
    first.kill();
    let mut second = Worker::start(&url, 1, &flags);
    second.wait_for("(delivery 2)");
    // The host's link goes quiet; meanwhile the call runs out of deliveries.
    proxy.silence();
    second.kill();
    let _third = Worker::start(&url, 1, &flags);
    // Long enough for the host to notice (about three seconds) on a loaded machine.
    std::thread::sleep(Duration::from_secs(8));
    proxy.restore();
    let out = probe.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("lost the broker"),
        "the link never went down: {stderr}"
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["failures"], 1, "{report}");
    assert_eq!(report["broker"]["undelivered"], 1, "{report}");
}

#[test]
fn a_call_held_by_a_cut_off_worker_runs_again_elsewhere_at_the_end_of_a_segment() {
    let nats = Nats::start(&[]);
    let url = nats.url();
    let proxy = support::proxy::Proxy::start(&url);
    // A lease far longer than the run: without sending its calls again, the run would
    // wait for the lease of the worker that is cut off.
    let cut = Worker::start(&proxy.url(), 1, &["--lease", "60", "--verbose"]);
    let _other = Worker::start(&url, 1, &["--lease", "60"]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let host = command(&[
        "train",
        "--domain",
        "Faulty[every=0, sleep_ms=100]",
        "--algo",
        "random[batch=4]",
        "--calls",
        "40",
        "--eval-every",
        "40",
        "--out",
        arg(&out),
        "--broker",
        &url,
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    cut.wait_for("took call");
    proxy.silence();
    let done = host.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert!(done.status.success(), "{stderr}");
    assert!(stderr.contains("sent again for another worker"), "{stderr}");
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["calls"], 40, "{summary}");
    assert!(
        summary["broker"]["resent"].as_u64().unwrap() >= 1,
        "{summary}"
    );
    // Well within the cut-off worker's lease.
    assert!(summary["wall_s"].as_f64().unwrap() < 45.0, "{summary}");
    proxy.restore();
}

#[test]
fn the_documented_server_configuration_admits_hosts_and_workers() {
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("../deploy/nats/opof.conf");
    let nats = Nats::start(&["-c", config.to_str().unwrap()]);
    let mut worker = command(&[]);
    worker.env("OPOF_BROKER_PASSWORD", "worker-secret");
    let _worker = Worker::start_with(worker, &nats.url(), 2, &["--user", "worker"]);
    let mut probe = command(&[
        "probe",
        "--domain",
        "RandomWalk2D[5]",
        "--calls",
        "30",
        "--broker",
        &nats.url(),
        "--user",
        "host",
        "--json",
    ]);
    probe.env("OPOF_BROKER_PASSWORD", "host-secret");
    let probed = output(probe);
    assert!(probed.success, "{}", probed.stderr);
    let report: serde_json::Value = serde_json::from_str(&probed.stdout).unwrap();
    assert_eq!(report["broker"]["calls"], 30);
    // A worker may not pose as a host.
    let mut posing = command(&[
        "probe",
        "--domain",
        "RandomWalk2D[5]",
        "--calls",
        "30",
        "--broker",
        &nats.url(),
        "--user",
        "worker",
        "--broker-timeout",
        "2",
    ]);
    posing.env("OPOF_BROKER_PASSWORD", "worker-secret");
    assert!(!output(posing).success);
    // A worker can neither delete the host's streams nor read the hosts' replies.
    let url = nats.url();
    block_on(async {
        let client = async_nats::ConnectOptions::with_user_and_password(
            "worker".into(),
            "worker-secret".into(),
        )
        .custom_inbox_prefix("_INBOX_opof_worker")
        .connect(&url)
        .await
        .unwrap();
        let js = async_nats::jetstream::new(client.clone());
        assert!(js.delete_stream("OPOF_CALLS").await.is_err());
        assert!(
            js.get_stream("OPOF_CALLS").await.is_ok(),
            "the stream is gone"
        );
        let mut spy = client.subscribe("_INBOX_opof_host.>").await.unwrap();
        let mut probe = command(&[
            "probe",
            "--domain",
            "RandomWalk2D[5]",
            "--calls",
            "30",
            "--broker",
            &url,
            "--user",
            "host",
        ]);
        probe.env("OPOF_BROKER_PASSWORD", "host-secret");
        let probing = std::thread::spawn(move || output(probe));
        let overheard = tokio::time::timeout(Duration::from_secs(5), spy.next()).await;
        assert!(
            !matches!(overheard, Ok(Some(_))),
            "a worker read a host's reply"
        );
        assert!(probing.join().unwrap().success);
    });
}
