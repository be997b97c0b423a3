//! Bad input: each is one `error:` line, a non-zero exit, and nothing recorded is lost.

mod support;

use support::{arg, fails, json, library, ok, plugin_dir};

#[test]
fn a_malformed_spec_points_at_the_fault() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let err = fails(&[
        "train",
        "--domain",
        "RandomWalk2D[11",
        "--algo",
        "random",
        "--out",
        arg(&out),
    ]);
    assert_eq!(err, "error: malformed spec 'RandomWalk2D[11': missing ']' at the end (write it as Name[arg, key=value])");
    assert!(
        !out.exists(),
        "no run directory for a run that never started"
    );
    let err = fails(&["probe", "--domain", "Maze2D[5 7]"]);
    assert!(
        err.contains("expected ',' or ']', found '7' at character 10"),
        "{err}"
    );
}

#[test]
fn unknown_names_and_bad_arguments_say_what_exists() {
    let err = fails(&["probe", "--domain", "Foo[3]"]);
    assert!(
        err.starts_with("error: unknown domain 'Foo': the plugins found provide"),
        "{err}"
    );
    assert!(
        err.contains("RandomWalk2D") && err.contains("Maze2D"),
        "{err}"
    );
    let err = fails(&["train", "--domain", "Maze2D[5]", "--algo", "tpe"]);
    assert!(err.contains("unknown algorithm 'tpe'"), "{err}");
    assert!(err.contains("smac") && err.contains("cmaes"), "{err}");
    let err = fails(&["probe", "--domain", "Maze2D[6]"]);
    assert!(err.contains("Maze2D needs an odd size"), "{err}");
    let err = fails(&["probe", "--domain", "Maze2D[5, speed=2]"]);
    assert!(err.contains("Maze2D has no parameter 'speed'"), "{err}");
    let err = fails(&["probe", "--domain", "Maze2D[5]", "--workers", "0"]);
    assert!(
        err.contains("--workers must be between 1 and 1024"),
        "{err}"
    );
    let err = fails(&["probe", "--domain", "Maze2D[5]", "--calls", "many"]);
    assert!(err.contains("invalid value 'many'"), "{err}");
    let err = fails(&["train", "--algo", "random"]);
    assert!(err.contains("train needs --domain"), "{err}");
}

#[test]
fn files_that_are_not_plugins_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let text = tmp.path().join("libnotes.so");
    std::fs::write(&text, "not a library").unwrap();
    let err = fails(&["probe", "--domain", arg(&text)]);
    assert!(
        err.contains("cannot load") && err.contains("as a shared library"),
        "{err}"
    );
    // A real shared library without an opof root module: a proc-macro library cargo built.
    let dylib = std::fs::read_dir(plugin_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_str()
                .unwrap()
                .starts_with("libserde_derive-")
                && p.extension().is_some_and(|x| x == "so")
        })
        .expect("serde_derive is built as a shared library");
    let err = fails(&["probe", "--domain", arg(&dylib)]);
    assert!(err.contains("is not an opof plugin"), "{err}");
    let err = fails(&["probe", "--domain", "missing/libopof_nothing.so"]);
    assert!(
        err.contains("cannot load missing/libopof_nothing.so"),
        "{err}"
    );
}

#[test]
fn a_plugin_built_against_another_sdk_is_refused_before_it_is_called() {
    let err = fails(&["probe", "--domain", arg(&library("fixture_old_sdk"))]);
    assert!(
        err.ends_with(&format!(
            "was built against opof-sdk 0.0.1, but this host uses opof-sdk {0}: rebuild the plugin against opof-sdk {0}",
            env!("CARGO_PKG_VERSION")
        )),
        "{err}"
    );
}

#[test]
fn invalid_proposals_are_recorded_as_failed_calls_no_planner_sees() {
    for (kind, reason) in [
        ("nan", "must be finite, got NaN"),
        ("range", "must lie in [0, 1], got 2"),
        ("shape", "must have shape [1, 1], got [2, 1]"),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let algo = format!("invalid[every=4, kind={kind}]");
        ok(&[
            "train",
            "--domain",
            "Faulty[every=0]",
            "--algo",
            &algo,
            "--calls",
            "200",
            "--eval-every",
            "100",
            "--workers",
            "1",
            "--out",
            arg(&dir),
        ]);
        let summary = json(&dir.join("summary.json"));
        assert_eq!(summary["status"], "finished", "{kind}");
        assert_eq!(summary["calls"], 200);
        // Every fourth proposal, rejected before the planner (which never fails here).
        assert_eq!(summary["failed_calls"], 50, "{kind}");
        let (proposal, message) = (&summary["failures"][0][0], &summary["failures"][0][1]);
        assert_eq!(proposal, 3, "the fourth proposal is the first rejected");
        let message = message.as_str().unwrap();
        assert!(
            message.contains("algorithm invalid[every=4, kind=")
                && message.contains("do not fit Faulty[every=0], so no planner saw them")
                && message.contains(reason),
            "{message}"
        );
        // The algorithm learned of every rejection.
        let seen = summary["diagnostics"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d[0] == "failures_seen")
            .map(|d| d[1].as_f64().unwrap());
        assert_eq!(seen, Some(50.0), "{kind}");
    }
}

#[test]
fn an_algorithm_proposing_only_invalid_parameters_stops_the_run_and_keeps_the_record() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let err = fails(&[
        "train",
        "--domain",
        "Faulty[every=0]",
        "--algo",
        "invalid",
        "--calls",
        "1000",
        "--workers",
        "1",
        "--out",
        arg(&dir),
    ]);
    assert!(
        err.contains("algorithm invalid[every=1, kind=shape] proposed parameters that do not fit Faulty[every=0]"),
        "{err}"
    );
    assert!(err.contains("must have shape [1, 1], got [2, 1]"), "{err}");
    assert!(
        err.contains("it proposed 100 invalid parameter sets in a row: fix the algorithm"),
        "{err}"
    );
    let summary = json(&dir.join("summary.json"));
    assert_eq!(summary["status"], "failed");
    assert!(summary["error"].as_str().unwrap().contains("in a row"));
    assert_eq!(summary["failed_calls"], 100);
    assert_eq!(
        summary["evals"].as_array().unwrap().len(),
        1,
        "the evaluation before training is kept"
    );
    assert!(dir
        .join("checkpoints")
        .join("calls-000000000000.ckpt")
        .is_file());
}

/// A finished 1000-call random-search run on Maze2D[5] in `dir`.
fn train_maze(dir: &std::path::Path) {
    ok(&[
        "train",
        "--domain",
        "Maze2D[5]",
        "--algo",
        "random",
        "--calls",
        "1000",
        "--workers",
        "1",
        "--out",
        arg(dir),
    ]);
}

#[test]
fn a_corrupt_checkpoint_is_named_and_not_loaded() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    train_maze(&dir);
    let newest = dir.join("checkpoints").join("calls-000000001000.ckpt");
    let bytes = std::fs::read(&newest).unwrap();
    std::fs::write(&newest, &bytes[..bytes.len() / 2]).unwrap();
    let err = fails(&["resume", arg(&dir), "--calls", "2000"]);
    assert!(
        err.contains("calls-000000001000.ckpt is unusable: its checksum does not match"),
        "{err}"
    );
    assert!(
        json(&dir.join("summary.json"))["calls"] == 1000,
        "the summary is untouched"
    );
    let err = fails(&["resume", arg(tmp.path())]);
    assert!(err.contains("is not a run directory"), "{err}");
    let err = fails(&[
        "train",
        "--domain",
        "Maze2D[5]",
        "--algo",
        "random",
        "--out",
        arg(&dir),
    ]);
    assert!(err.contains("already holds a run"), "{err}");
}

#[test]
fn a_checkpoint_of_an_incompatible_plugin_version_is_refused() {
    use opof_host::run::checkpoint::Checkpoint;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    train_maze(&dir);
    let newest = dir.join("checkpoints").join("calls-000000001000.ckpt");
    let mut checkpoint = Checkpoint::read(&newest).unwrap();
    let versions = checkpoint
        .header
        .versions
        .as_mut()
        .expect("checkpoints carry versions");
    assert_eq!(versions.algorithm_plugin, env!("CARGO_PKG_VERSION"));
    versions.algorithm_plugin = "0.9.0".into();
    checkpoint.write(&newest).unwrap();
    let err = fails(&["resume", arg(&dir), "--calls", "2000"]);
    assert!(
        err.contains(
            "calls-000000001000.ckpt is unusable: it was written with the algorithm plugin 0.9.0"
        ),
        "{err}"
    );
    let err = fails(&["eval", "--checkpoint", arg(&newest)]);
    assert!(err.contains("may misread"), "{err}");
    assert_eq!(json(&dir.join("summary.json"))["calls"], 1000);
}

#[test]
fn bad_instance_files_are_reported_with_their_line_number() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("mine.jsonl");
    let good =
        r#"{"size": 3, "obstacles": [[0,0,0],[0,1,0],[0,0,0]], "start": [0, 0], "goal": [2, 2]}"#;
    std::fs::write(
        &data,
        format!("{good}\n{{\"size\": 3, \"obstacles\": 7}}\n"),
    )
    .unwrap();
    let spec = format!("RandomWalk2D[3, data={}]", arg(&data));
    let err = fails(&["probe", "--domain", &spec]);
    assert!(
        err.contains("mine.jsonl: line 2: not a grid instance"),
        "{err}"
    );
    std::fs::write(&data, format!("{good}\n")).unwrap();
    let report: serde_json::Value = serde_json::from_str(&ok(&[
        "probe", "--domain", &spec, "--calls", "10", "--json",
    ]))
    .unwrap();
    assert_eq!(
        report["domain"],
        format!("RandomWalk2D[3, data={}]", arg(&data))
    );
}
