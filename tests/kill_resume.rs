//! `kill -9` at arbitrary moments of a run, then `opof-host resume`: the run ends with
//! the budget's calls and, with one worker, the very evaluations of a run that was
//! never interrupted.

mod support;

use std::{
    path::Path,
    process::Stdio,
    time::{Duration, Instant},
};

use support::{arg, command, json, objectives, ok};

const DOMAIN: &str = "Maze2D[5]";
const ALGORITHM: &str = "smac[batch=10]";
const CALLS: &str = "10000";

fn train_args(dir: &Path) -> Vec<String> {
    [
        "train",
        "--domain",
        DOMAIN,
        "--algo",
        ALGORITHM,
        "--calls",
        CALLS,
        "--eval-every",
        "1000",
        "--workers",
        "1",
        "--out",
        arg(dir),
    ]
    .map(String::from)
    .to_vec()
}

/// Starts a run, waits for its first checkpoint plus `delay`, kills it with SIGKILL.
/// Returns whether it was still running when killed.
fn start_and_kill(args: &[String], dir: &Path, delay: Duration) -> bool {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let mut child = command(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("opof-host starts");
    let checkpoints = dir.join("checkpoints");
    let deadline = Instant::now() + Duration::from_secs(60);
    // A finished checkpoint, not the temporary file it is written through.
    let has_checkpoint = || {
        std::fs::read_dir(&checkpoints).is_ok_and(|mut d| {
            d.any(|e| e.is_ok_and(|e| e.path().extension().is_some_and(|x| x == "ckpt")))
        })
    };
    while !has_checkpoint() {
        assert!(Instant::now() < deadline, "no checkpoint within a minute");
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(delay);
    let running = child.try_wait().unwrap().is_none();
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    running
}

#[test]
fn runs_killed_at_any_moment_resume_to_the_same_evaluations() {
    let whole = tempfile::tempdir().unwrap();
    let args = train_args(whole.path());
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    ok(&args);
    let expected = objectives(&json(&whole.path().join("summary.json")));
    // Moments after the first checkpoint, in milliseconds: fixed, so the test is
    // repeatable, and spread over the run (about a second in a debug build).
    let mut killed = 0;
    for delay in [0, 37, 160, 420, 700] {
        let dir = tempfile::tempdir().unwrap();
        if start_and_kill(
            &train_args(dir.path()),
            dir.path(),
            Duration::from_millis(delay),
        ) {
            killed += 1;
        }
        // Resume as often as it takes; each resume may itself be killed once.
        let mut kill_resume_too = delay % 2 == 1;
        loop {
            let resume = ["resume".to_string(), arg(dir.path()).to_string()];
            if kill_resume_too {
                kill_resume_too = false;
                start_and_kill(&resume, dir.path(), Duration::from_millis(delay / 2));
                continue;
            }
            ok(&["resume", arg(dir.path())]);
            break;
        }
        let summary = json(&dir.path().join("summary.json"));
        assert_eq!(summary["status"], "finished", "delay {delay} ms");
        assert_eq!(summary["calls"], 10000, "delay {delay} ms");
        assert_eq!(objectives(&summary), expected, "delay {delay} ms");
        let csv = std::fs::read_to_string(dir.path().join("eval.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + expected.len(), "delay {delay} ms");
    }
    assert!(killed >= 3, "only {killed} runs were killed while running");
}

#[test]
fn a_run_that_died_before_its_first_checkpoint_resumes_from_its_config() {
    let (whole, died) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let args = train_args(whole.path());
    ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    // What a kill during the first evaluation leaves: the config, no checkpoint.
    std::fs::create_dir_all(died.path().join("checkpoints")).unwrap();
    std::fs::copy(
        whole.path().join("config.json"),
        died.path().join("config.json"),
    )
    .unwrap();
    let err = support::fails(&["eval", arg(died.path())]);
    assert!(err.contains("opof-host resume starts it again"), "{err}");
    ok(&["resume", arg(died.path())]);
    assert_eq!(
        objectives(&json(&died.path().join("summary.json"))),
        objectives(&json(&whole.path().join("summary.json")))
    );
}
