//! `POMDPMacro[LightDark]` through the host: DESPOT planner calls with a trial budget,
//! training on the progressive problem set, evaluation by the domain's own closed-loop
//! episodes (across the plugin boundary, with the host's generator), and determinism
//! with one worker.

mod support;

use support::{arg, fails, json, objectives, ok};

const DOMAIN: &str = "POMDPMacro[LightDark, trials=10, particles=300, episodes=8]";

#[test]
fn probe_plans_fresh_beliefs_within_the_objective_range() {
    let report: serde_json::Value = serde_json::from_str(&ok(&[
        "probe",
        "--domain",
        DOMAIN,
        "--calls",
        "40",
        "--workers",
        "2",
        "--json",
    ]))
    .unwrap();
    assert_eq!(report["calls"], 40);
    assert_eq!(report["failures"], 0);
    let mean = report["objective_mean"].as_f64().unwrap();
    assert!((-106.0..100.0).contains(&mean), "{mean}");
    assert_eq!(report["metrics"]["trials"], 10.0);
}

#[test]
fn training_follows_episodes_and_is_reproducible_with_one_worker() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        let dir = tmp.path().join(name);
        ok(&[
            "train",
            "--domain",
            DOMAIN,
            "--algo",
            "random[batch=5]",
            "--calls",
            "60",
            "--eval-every",
            "30",
            "--workers",
            "1",
            "--out",
            arg(&dir),
        ]);
        json(&dir.join("summary.json"))
    };
    let (a, b) = (run("a"), run("b"));
    assert_eq!(a["status"], "finished");
    assert_eq!(a["calls"], 60);
    assert_eq!(a["failed_calls"], 0);
    assert_eq!(objectives(&a), objectives(&b));
    // Evaluations are the domain's own: closed-loop episode returns.
    let last = &a["final"];
    assert_eq!(last["objective"], last["metrics"]["reward"]);
    let success = last["metrics"]["success"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&success), "{last}");
    assert!(a["baseline"]["metrics"]["reward"].is_number());
    let paper: Vec<f64> = json(&tmp.path().join("a/config.json"))["references"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["objective"].as_f64().unwrap())
        .collect();
    assert_eq!(paper, [39.4, 11.0]);
}

#[test]
fn puck_push_plans_and_evaluates_its_episodes() {
    let report: serde_json::Value = serde_json::from_str(&ok(&[
        "probe",
        "--domain",
        "POMDPMacro[PuckPush, trials=10, particles=200]",
        "--calls",
        "20",
        "--json",
    ]))
    .unwrap();
    assert_eq!(report["failures"], 0);
    let mean = report["objective_mean"].as_f64().unwrap();
    assert!((-110.0..100.0).contains(&mean), "{mean}");
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    ok(&[
        "train",
        "--domain",
        "POMDPMacro[PuckPush, trials=5, particles=100, episodes=3]",
        "--algo",
        "random[batch=5]",
        "--calls",
        "10",
        "--eval-every",
        "10",
        "--workers",
        "2",
        "--out",
        arg(&dir),
    ]);
    let summary = json(&dir.join("summary.json"));
    assert_eq!(summary["status"], "finished");
    let reward = summary["final"]["metrics"]["reward"].as_f64().unwrap();
    assert!((-110.0..=100.0).contains(&reward), "{reward}");
    let line = fails(&["probe", "--domain", "POMDPMacro[Tag]", "--calls", "1"]);
    assert!(line.contains("no task 'Tag'"), "{line}");
}
