//! GC through the real binary: the cdylib loads with no LD_LIBRARY_PATH, trains,
//! resumes exactly and evaluates (the original's smoke tests, on both grid domains).

mod support;

use support::{arg, json, objectives, ok};

/// A small GC that takes exactly one step per result (`max_updates=1`: no steps while
/// calls run, whose number depends on timing), so runs repeat exactly.
const SMALL: &str = "gc[latent=32, blocks=1, replay_batch=8, min_buffer=10, max_updates=1.0]";

fn diagnostic(summary: &serde_json::Value, name: &str) -> f64 {
    optional_diagnostic(summary, name).unwrap_or_else(|| panic!("no diagnostic {name}"))
}

/// A diagnostic, if the run reports it.
fn optional_diagnostic(summary: &serde_json::Value, name: &str) -> Option<f64> {
    (summary["diagnostics"].as_array().unwrap().iter())
        .find(|d| d[0] == name)
        .map(|d| d[1].as_f64().unwrap())
}

/// The results of held-out problems (`holdout`), 0 where none are held out.
fn held_out(summary: &serde_json::Value) -> f64 {
    optional_diagnostic(summary, "held_out").unwrap_or(0.0)
}

fn train(dir: &std::path::Path, domain: &str, calls: &str) {
    ok(&[
        "train",
        "--domain",
        domain,
        "--algo",
        SMALL,
        "--calls",
        calls,
        "--eval-every",
        "30",
        "--workers",
        "1",
        "--seed",
        "4",
        "--out",
        arg(dir),
    ]);
}

#[test]
fn gc_is_listed_and_loads_without_ld_library_path() {
    // support::run removes LD_LIBRARY_PATH: the library's RUNPATH must find libtorch.
    let listing: serde_json::Value = serde_json::from_str(&ok(&["list", "--json"])).unwrap();
    let gc = listing["algorithms"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["name"] == "gc")
        .expect("gc is listed");
    let signature = |name: &str| {
        listing["algorithms"]
            .as_array()
            .unwrap()
            .iter()
            .find(|a| a["name"] == name)
            .unwrap_or_else(|| panic!("{name} is listed"))["signature"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert!(gc["signature"]
        .as_str()
        .unwrap()
        .starts_with("gc[latent=128, blocks=4, block_size=2, lr=0.0003"));
    // The paper's configuration, by name.
    assert!(
        signature("gc_paper").starts_with("gc_paper[latent=512, blocks=4, block_size=2, lr=0.0001")
    );
    assert!(!listing["skipped"].to_string().contains("libopof_gc"));
}

#[test]
fn gc_trains_resumes_and_evaluates_on_both_grid_domains() {
    for domain in ["RandomWalk2D[5]", "Maze2D[5]"] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        train(&dir, domain, "60");
        let summary = json(&dir.join("summary.json"));
        assert_eq!(summary["status"], "finished");
        // One training step per result trained on (those of held-out problems are
        // not) once the buffer holds min_buffer results.
        let trained = |summary: &serde_json::Value| diagnostic(summary, "buffer") - 10.0 + 1.0;
        assert_eq!(diagnostic(&summary, "buffer"), 60.0 - held_out(&summary));
        assert_eq!(diagnostic(&summary, "steps"), trained(&summary), "{domain}");
        assert_eq!(summary["evals"].as_array().unwrap().len(), 3);
        ok(&["resume", arg(&dir), "--calls", "90"]);
        let summary = json(&dir.join("summary.json"));
        assert_eq!(diagnostic(&summary, "buffer"), 90.0 - held_out(&summary));
        assert_eq!(diagnostic(&summary, "steps"), trained(&summary));
        let report: serde_json::Value =
            serde_json::from_str(&ok(&["eval", arg(&dir), "--json"])).unwrap();
        assert_eq!(report["algorithm"], SMALL);
        assert!(report["objective"].as_f64().unwrap() < 0.0);
        // The same state, evaluated with samples instead of the distributions' means.
        let sampling = SMALL.replace(']', ", draw=sample]");
        let report: serde_json::Value =
            serde_json::from_str(&ok(&["eval", arg(&dir), "--algo", &sampling, "--json"])).unwrap();
        let algorithm = report["algorithm"].as_str().unwrap();
        assert!(algorithm.ends_with("draw=sample]"), "{report}");
        let other = SMALL.replace("latent=32", "latent=16");
        let refused = support::fails(&["eval", arg(&dir), "--algo", &other]);
        assert!(refused.contains("the checkpoint is of"), "{refused}");
    }
}

#[test]
fn a_gpu_this_machine_cannot_use_is_refused_before_the_run_starts() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let args = [
        "train",
        "--domain",
        "RandomWalk2D[5]",
        "--algo",
        "gc[device=cuda]",
        // Where a GPU and the CUDA libtorch are there, this is a short run on the GPU.
        "--calls",
        "20",
    ];
    let out = support::output(support::command(
        &[&args[..], &["--out", arg(&dir)]].concat(),
    ));
    if !out.success {
        let line = support::one_error_line(&args, out);
        let says_which = line.contains("CPU build") || line.contains("has none");
        assert!(says_which, "{line}");
        assert!(!dir.join("checkpoints").exists(), "the run started");
    }
}

#[test]
fn gc_runs_resume_exactly() {
    let tmp = tempfile::tempdir().unwrap();
    let (whole, split) = (tmp.path().join("whole"), tmp.path().join("split"));
    train(&whole, "RandomWalk2D[5]", "90");
    train(&split, "RandomWalk2D[5]", "60");
    // Continued with the device named (where a GPU run resumes on a CPU), the rest of
    // the spec as recorded: the same run.
    ok(&[
        "resume",
        arg(&split),
        "--calls",
        "90",
        "--algo",
        "gc[device=cpu]",
    ]);
    let (w, s) = (
        json(&whole.join("summary.json")),
        json(&split.join("summary.json")),
    );
    assert_eq!(objectives(&w), objectives(&s));
    assert_eq!(w["diagnostics"], s["diagnostics"]);
}

#[test]
fn the_default_workers_leave_the_learner_its_thread() {
    let dir = tempfile::tempdir().unwrap();
    let run = |out: &std::path::Path, workers: Option<&str>| {
        let mut args = vec![
            "train",
            "--domain",
            "RandomWalk2D[5]",
            "--algo",
            SMALL,
            "--calls",
            "40",
            "--eval-every",
            "40",
            "--out",
            arg(out),
        ];
        if let Some(w) = workers {
            args.extend(["--workers", w]);
        }
        let mut command = support::command(&args);
        command.env("OPOF_CONCURRENCY", "3");
        let done = support::output(command);
        assert!(done.success, "{}", done.stderr);
        json(&out.join("summary.json"))
    };
    // GC's learner keeps one thread busy: of 3 CPUs, 2 go to planners.
    let summary = run(&dir.path().join("default"), None);
    assert_eq!(summary["threads"]["cpus"], 3);
    assert_eq!(summary["threads"]["workers"], 2);
    assert_eq!(summary["threads"]["learner"], 1);
    assert!(summary["threads"].get("note").is_none(), "{summary}");
    assert_eq!(diagnostic(&summary, "steps_per_result"), 1.0);
    // Asked for more, the run says that they share the CPUs.
    let summary = run(&dir.path().join("crowded"), Some("3"));
    let note = summary["threads"]["note"].as_str().unwrap();
    assert!(
        note.contains("3 planner workers and 1 learner thread(s) share 3 CPUs"),
        "{note}"
    );
}

/// GC with its defaults (steps while calls run included) learns a conditional map: on
/// a bowl whose optimum moves with the problem it ends well above uniform random
/// parameters, within a minute.
#[test]
fn gc_defaults_beat_uniform_random_on_a_conditional_domain_within_a_minute() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    ok(&[
        "train",
        "--domain",
        "Bowl[conditional=true, noise=0.05]",
        "--algo",
        "gc",
        "--calls",
        "2000",
        "--minutes",
        "1",
        "--eval-every",
        "500",
        "--workers",
        "1",
        "--seed",
        "2",
        "--out",
        arg(&dir),
    ]);
    let summary = json(&dir.join("summary.json"));
    let (last, uniform) = (
        summary["final"]["objective"].as_f64().unwrap(),
        summary["baseline"]["objective"].as_f64().unwrap(),
    );
    // Uniform parameters lose about 4/12 of a unit to the optimum (-0.25 here).
    assert!(last > uniform + 0.15, "gc {last} against uniform {uniform}");
    assert!(diagnostic(&summary, "steps_per_result") >= 1.0);
}
