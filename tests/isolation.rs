//! `--isolate`: planners in worker processes. A planner that aborts, segfaults, exits
//! or hangs past `--call-timeout` costs one failed call and a restart, not the run;
//! isolated runs give the same results as in-process ones.

mod support;

use support::{arg, fails, json, objectives, ok};

fn train_isolated(dir: &std::path::Path, domain: &str, calls: &str, extra: &[&str]) {
    let mut args = vec![
        "train",
        "--domain",
        domain,
        "--algo",
        "random[batch=10]",
        "--calls",
        calls,
        "--eval-every",
        "50",
        "--workers",
        "1",
        "--out",
        arg(dir),
        "--isolate",
    ];
    args.extend_from_slice(extra);
    ok(&args);
}

#[test]
fn crashing_planners_cost_one_call_each_and_the_run_goes_on() {
    for (mode, reason) in [
        ("abort", "killed by signal 6 (SIGABRT, an abort)"),
        (
            "segfault",
            "killed by signal 11 (SIGSEGV, a segmentation fault)",
        ),
        ("exit", "it exited with status 3"),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        train_isolated(&dir, &format!("Faulty[every=5, mode={mode}]"), "100", &[]);
        let summary = json(&dir.join("summary.json"));
        assert_eq!(summary["status"], "finished", "{mode}");
        assert_eq!(summary["calls"], 100);
        // Every fifth call of the worker's planner, counted afresh after each restart.
        assert_eq!(summary["failed_calls"], 20, "{mode}");
        let message = summary["failures"][0][1].as_str().unwrap();
        assert!(
            message.contains("the planner's worker process died during the call")
                && message.contains(reason)
                && message.ends_with("the worker process is restarted"),
            "{message}"
        );
        // Evaluation planners are isolated too: 20 test problems, every fifth fails.
        assert_eq!(summary["final"]["metrics"]["failures"], 4.0, "{mode}");
        assert_eq!(json(&dir.join("config.json"))["isolate"], true);
    }
}

#[test]
fn a_hanging_planner_is_stopped_at_the_call_timeout() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    train_isolated(
        &dir,
        "Faulty[every=10, mode=hang]",
        "30",
        &["--call-timeout", "0.2"],
    );
    let summary = json(&dir.join("summary.json"));
    assert_eq!(summary["status"], "finished");
    assert_eq!(summary["failed_calls"], 3);
    assert_eq!(
        summary["failures"][0][1],
        "the planner took longer than the call timeout of 0.2 s: its worker process was killed and is restarted"
    );
    assert_eq!(json(&dir.join("config.json"))["call_timeout_s"], 0.2);
    // Resuming keeps the isolation and the timeout.
    ok(&["resume", arg(&dir), "--calls", "40"]);
    assert_eq!(json(&dir.join("summary.json"))["failed_calls"], 4);
}

#[test]
fn isolated_runs_match_in_process_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let (inside, isolated) = (tmp.path().join("inside"), tmp.path().join("isolated"));
    let args = |dir: &std::path::Path| {
        vec![
            "train".to_string(),
            "--domain".into(),
            "Maze2D[5]".into(),
            "--algo".into(),
            "random[batch=20]".into(),
            "--calls".into(),
            "600".into(),
            "--eval-every".into(),
            "200".into(),
            "--workers".into(),
            "1".into(),
            "--out".into(),
            arg(dir).into(),
        ]
    };
    let a = args(&inside);
    ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let mut b = args(&isolated);
    b.push("--isolate".into());
    ok(&b.iter().map(String::as_str).collect::<Vec<_>>());
    let (a, b) = (
        json(&inside.join("summary.json")),
        json(&isolated.join("summary.json")),
    );
    assert_eq!(objectives(&a), objectives(&b));
    assert_eq!(a["baseline"], b["baseline"]);
}

#[test]
fn timeouts_need_isolation_and_a_positive_duration() {
    // The grid world's planners run in the host's threads: a timeout needs workers.
    let line = fails(&["probe", "--domain", "Maze2D[5]", "--call-timeout", "1"]);
    assert!(
        line.contains("--call-timeout needs --isolate or --broker for Maze2D[5]: its planners run in the host's threads, where a call cannot be stopped"),
        "{line}"
    );
    let line = fails(&[
        "probe",
        "--domain",
        "Maze2D[5]",
        "--isolate",
        "--call-timeout=0",
    ]);
    assert!(
        line.contains("--call-timeout must be a positive number of seconds"),
        "{line}"
    );
    // A domain spec that is refused fails before any worker starts.
    let line = fails(&["probe", "--domain", "Maze2D[4]", "--isolate"]);
    assert!(line.contains("Maze2D needs an odd size"), "{line}");
}
