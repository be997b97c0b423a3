//! `train`, `resume`, `eval` and `render` on the grid world with random search, through
//! the real binary and plugins, and the contract files they write.

mod support;

use std::path::Path;

use opof_host::run::checkpoint::Checkpoint;
use support::{arg, fails, json, objectives, ok};

fn train(dir: &Path, domain: &str, calls: &str, workers: &str, seed: &str) -> String {
    ok(&[
        "train",
        "--domain",
        domain,
        "--algo",
        "random[batch=20]",
        "--calls",
        calls,
        "--eval-every",
        "1000",
        "--workers",
        workers,
        "--seed",
        seed,
        "--out",
        arg(dir),
    ])
}

fn check_contract_files(dir: &Path, domain: &str, calls: u64) -> serde_json::Value {
    let config = json(&dir.join("config.json"));
    assert_eq!(config["domain"], domain);
    assert_eq!(config["algorithm"], "random[batch=20]");
    let summary = json(&dir.join("summary.json"));
    assert_eq!(summary["domain"], domain);
    assert_eq!(summary["algorithm"], "random[batch=20]");
    assert_eq!(summary["status"], "finished");
    assert_eq!(summary["calls"], calls);
    assert!(summary["wall_s"].as_f64().unwrap() > 0.0);
    let evals = summary["evals"].as_array().unwrap();
    assert_eq!(evals.len() as u64, calls / 1000 + 1);
    assert_eq!(evals.last().unwrap()["calls"], calls);
    assert_eq!(
        summary["final"]["objective"],
        evals.last().unwrap()["objective"]
    );
    assert!(summary["baseline"]["objective"].as_f64().unwrap() < 0.0);
    let csv = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("calls,wall_s,objective,"));
    assert_eq!(lines.count(), evals.len());
    assert!(std::fs::read_dir(dir.join("checkpoints"))
        .unwrap()
        .next()
        .is_some());
    let svg = std::fs::read_to_string(dir.join("plots/training.svg")).unwrap();
    assert!(
        svg.contains(domain) && svg.contains("uniform random"),
        "{domain}"
    );
    // The paper's figures of the size-5 grid domains are reference lines.
    assert!(
        svg.contains("paper gc") && svg.contains("paper smac"),
        "{domain}"
    );
    let png = std::fs::read(dir.join("plots/training.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    summary
}

#[test]
fn train_resume_and_eval_on_both_domains() {
    for domain in ["RandomWalk2D[5]", "Maze2D[5]"] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let text = train(&dir, domain, "2000", "2", "1");
        assert!(
            text.contains(&format!("{domain} with random[batch=20]")),
            "{text}"
        );
        check_contract_files(&dir, domain, 2000);
        ok(&["resume", arg(&dir), "--calls", "3000"]);
        let summary = check_contract_files(&dir, domain, 3000);
        let report: serde_json::Value =
            serde_json::from_str(&ok(&["eval", arg(&dir), "--json"])).unwrap();
        assert_eq!(report["domain"], domain);
        assert_eq!(report["calls"], 3000);
        if domain.starts_with("Maze2D") {
            // A* is deterministic and random search's generator is fixed: the same score.
            assert_eq!(report["objective"], summary["final"]["objective"]);
        }
        // Two runs on one figure, told apart by their seeds.
        let other = tmp.path().join("other");
        train(&other, domain, "1000", "1", "2");
        let stem = tmp.path().join("compare");
        let written = ok(&["plot", arg(&dir), arg(&other), "--out", arg(&stem)]);
        assert_eq!(written.lines().count(), 2, "{written}");
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        assert!(svg.contains("random[batch=20] s1") && svg.contains("random[batch=20] s2"));
        assert!(stem.with_extension("png").is_file());
    }
}

#[test]
fn bare_form_trains_and_eval_takes_a_checkpoint_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    ok(&[
        "--domain",
        "Maze2D[5]",
        "--algo",
        "random",
        "--calls",
        "1000",
        "--workers",
        "1",
        "--out",
        arg(&dir),
    ]);
    let summary = json(&dir.join("summary.json"));
    assert_eq!(summary["algorithm"], "random");
    let checkpoint = dir.join("checkpoints").join("calls-000000001000.ckpt");
    let report: serde_json::Value =
        serde_json::from_str(&ok(&["eval", "--checkpoint", arg(&checkpoint), "--json"])).unwrap();
    assert_eq!(report["objective"], summary["final"]["objective"]);
}

#[test]
fn one_worker_runs_are_reproducible_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    train(&a, "RandomWalk2D[5]", "3000", "1", "7");
    train(&b, "RandomWalk2D[5]", "3000", "1", "7");
    assert_eq!(
        objectives(&json(&a.join("summary.json"))),
        objectives(&json(&b.join("summary.json")))
    );
    // The checkpoints differ only in wall-clock times.
    let checkpoint = |d: &Path| {
        let mut c =
            Checkpoint::read(&d.join("checkpoints").join("calls-000000003000.ckpt")).unwrap();
        c.header.host.wall_s = 0.0;
        c.header.host.learner = Default::default();
        for e in &mut c.header.host.evals {
            e.wall_s = 0.0;
        }
        c
    };
    assert_eq!(checkpoint(&a), checkpoint(&b));
    let c = tmp.path().join("c");
    train(&c, "RandomWalk2D[5]", "3000", "1", "8");
    assert_ne!(
        objectives(&json(&a.join("summary.json"))),
        objectives(&json(&c.join("summary.json")))
    );
}

#[test]
fn a_resumed_run_continues_exactly_as_an_uninterrupted_one() {
    let tmp = tempfile::tempdir().unwrap();
    let (whole, split) = (tmp.path().join("whole"), tmp.path().join("split"));
    train(&whole, "RandomWalk2D[5]", "4000", "1", "5");
    train(&split, "RandomWalk2D[5]", "2000", "1", "5");
    ok(&["resume", arg(&split), "--calls", "4000"]);
    let (w, s) = (
        json(&whole.join("summary.json")),
        json(&split.join("summary.json")),
    );
    assert_eq!(objectives(&w), objectives(&s));
    assert_eq!(w["diagnostics"], s["diagnostics"]);
}

#[test]
fn a_time_budget_stops_the_run_and_resume_extends_it() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let budget = "1000000000";
    ok(&[
        "train",
        "--domain",
        "RandomWalk2D[5]",
        "--algo",
        "random[batch=20]",
        "--calls",
        budget,
        "--minutes",
        "0.01",
        "--eval-every",
        "1000",
        "--workers",
        "2",
        "--out",
        arg(&dir),
    ]);
    let config = json(&dir.join("config.json"));
    assert_eq!(config["time_limit_s"].as_f64(), Some(0.6));
    let first = json(&dir.join("summary.json"));
    assert_eq!(first["status"], "finished");
    let calls = first["calls"].as_u64().unwrap();
    assert!(calls > 0 && calls < 1_000_000_000, "{calls}");
    assert!(first["wall_s"].as_f64().unwrap() >= 0.6, "{first}");
    // The last evaluation is of the generator the run stopped with.
    assert_eq!(
        first["evals"].as_array().unwrap().last().unwrap()["calls"],
        calls
    );

    // A finished run resumed with a longer budget of time goes on to it.
    ok(&["resume", arg(&dir), "--minutes", "0.02"]);
    let second = json(&dir.join("summary.json"));
    assert_eq!(second["status"], "finished");
    assert!(second["calls"].as_u64().unwrap() > calls, "{second}");
    assert!(second["wall_s"].as_f64().unwrap() >= 1.2, "{second}");
    assert_eq!(
        json(&dir.join("config.json"))["time_limit_s"].as_f64(),
        Some(1.2)
    );
}

#[test]
fn a_time_budget_must_be_positive() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    for minutes in ["--minutes=0", "--minutes=-1", "--minutes=inf"] {
        let message = fails(&[
            "train",
            "--domain",
            "RandomWalk2D[5]",
            "--algo",
            "random",
            minutes,
            "--out",
            arg(&out),
        ]);
        assert!(
            message.contains("--minutes must be a positive number"),
            "{message}"
        );
        assert!(!out.exists(), "{minutes} left a run directory");
    }
}

#[test]
fn planner_panics_are_recorded_as_failed_calls_and_the_run_goes_on() {
    for mode in ["panic", "error", "nan"] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let printed = ok(&[
            "train",
            "--domain",
            &format!("Faulty[every=4, mode={mode}]"),
            "--algo",
            "random[batch=5]",
            "--calls",
            "400",
            "--eval-every",
            "200",
            "--workers",
            "1",
            "--out",
            arg(&dir),
        ]);
        let summary = json(&dir.join("summary.json"));
        assert_eq!(summary["status"], "finished");
        assert_eq!(summary["calls"], 400);
        assert_eq!(summary["failed_calls"], 100, "{mode}");
        let (proposal, message) = (
            &summary["failures"][0][0],
            summary["failures"][0][1].as_str().unwrap(),
        );
        assert_eq!(proposal, 3, "the 4th call fails");
        let expected = match mode {
            "panic" => "panicked while planning: the fixture planner panics on call 4 at",
            "error" => "the fixture planner fails on call 4",
            _ => "the planner returned a non-finite objective (NaN)",
        };
        assert!(message.starts_with(expected), "{message}");
        // Evaluation planners fail too (every 4th of 20 test calls) and score the worst.
        assert_eq!(summary["final"]["metrics"]["failures"], 5.0);
        // The end of the run says so, with the most frequent kind of reason (the
        // messages differ only in the call's number).
        assert!(
            printed.contains(&format!(
                "100 of 400 training calls failed; most often: 100 × {expected}"
            )),
            "{printed}"
        );
    }
}

#[test]
fn a_probe_names_the_most_frequent_failure() {
    let printed = ok(&[
        "probe",
        "--domain",
        "Faulty[every=2, mode=error]",
        "--calls",
        "20",
        "--workers",
        "1",
    ]);
    assert!(
        printed.contains("10 failed call(s); most often: 10 × the fixture planner fails on call 2"),
        "{printed}"
    );
}

#[test]
fn a_run_whose_first_hundred_calls_all_fail_stops_with_the_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let line = fails(&[
        "train",
        "--domain",
        "Faulty[every=1, mode=error]",
        "--algo",
        "random[batch=5]",
        "--calls",
        "1000",
        "--workers",
        "1",
        "--out",
        arg(&dir),
    ]);
    assert!(
        line.contains("the first 100 training calls all failed, most often with: the fixture planner fails on call"),
        "{line}"
    );
    // What it recorded stays.
    let summary = json(&dir.join("summary.json"));
    assert_eq!(summary["status"], "failed");
    assert_eq!(summary["failed_calls"], 100);
}

#[test]
fn render_writes_an_svg_from_random_parameters_or_a_run() {
    let tmp = tempfile::tempdir().unwrap();
    let svg = tmp.path().join("maze.svg");
    let text = ok(&[
        "render",
        "--domain",
        "Maze2D[11]",
        "--index",
        "3",
        "--out",
        arg(&svg),
    ]);
    assert!(
        text.starts_with("Maze2D[11] problem 3 (test): objective"),
        "{text}"
    );
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let dir = tmp.path().join("run");
    train(&dir, "RandomWalk2D[5]", "1000", "1", "2");
    let walk = tmp.path().join("walk.svg");
    ok(&["render", "--run", arg(&dir), "--out", arg(&walk)]);
    assert!(std::fs::read_to_string(&walk).unwrap().contains("</svg>"));
}
