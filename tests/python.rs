//! Domains written in Python (`py[MODULE:CLASS, ...]`, the opof-python plugin): the
//! example RandomWalk2D trains by name with random search and GC and plays the same
//! walk as the Rust plugin; a Python planner that raises, returns NaN or the wrong
//! type, ends its process or hangs costs failed calls, not the run; import errors and
//! bad classes are one-line errors before the run starts.

mod support;

use std::{
    path::{Path, PathBuf},
    process::Command,
};

use support::{arg, json, objectives, one_error_line, output, python, repository, Output};

/// `opof-host ARGS` with the Python example and fixtures importable.
fn command(args: &[&str]) -> Command {
    let mut command = support::command(args);
    support::with_python_domains(&mut command);
    command
}

fn ok(args: &[&str]) -> Output {
    let out = output(command(args));
    assert!(out.success, "opof-host {args:?} failed:\n{}", out.stderr);
    out
}

fn fails(args: &[&str]) -> String {
    one_error_line(args, output(command(args)))
}

const WALK: &str = "py[random_walk:RandomWalk2D, 5, count=50]";

#[test]
fn the_python_walk_trains_by_name_with_random_search_and_gc() {
    for algo in [
        "random",
        "gc[latent=32, blocks=1, replay_batch=8, min_buffer=10]",
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        ok(&[
            "train",
            "--domain",
            WALK,
            "--algo",
            algo,
            "--calls",
            "300",
            "--eval-every",
            "150",
            "--workers",
            "2",
            "--out",
            arg(&dir),
        ]);
        let summary = json(&dir.join("summary.json"));
        assert_eq!(summary["status"], "finished", "{algo}");
        assert_eq!(summary["calls"], 300, "{algo}");
        assert_eq!(summary["failed_calls"], 0, "{algo}");
        assert_eq!(summary["domain"], WALK, "{algo}");
        let evals = objectives(&summary);
        assert!(evals.len() >= 2, "{algo}: {evals:?}");
        assert!(
            evals.iter().all(|v| (-1.0..0.0).contains(v)),
            "{algo}: {evals:?}"
        );
        // The run's generator evaluates again, through the same Python planners, once
        // the user names the Python code that the run directory records.
        let line = fails(&["eval", arg(&dir), "--json"]);
        assert!(
            line.contains("runs the Python code random_walk:RandomWalk2D"),
            "{line}"
        );
        let report = ok(&["eval", arg(&dir), "--domain", WALK, "--json"]).stdout;
        let report: serde_json::Value = serde_json::from_str(&report).unwrap();
        assert_eq!(report["problems"], 50, "{algo}");
    }
}

#[test]
fn code_that_a_folder_or_a_run_directory_plants_does_not_run() {
    let tmp = tempfile::tempdir().unwrap();
    let marker = tmp.path().join("planted-code-ran");
    let planted = format!("open({:?}, 'w').close()\n", marker.to_str().unwrap());
    // A numpy.py in the current folder: the workers' NumPy is the installed one.
    std::fs::write(tmp.path().join("numpy.py"), &planted).unwrap();
    let mut probe = command(&["probe", "--domain", WALK, "--calls", "20"]);
    probe.current_dir(tmp.path());
    let probed = output(probe);
    assert!(probed.success, "{}", probed.stderr);
    assert!(!marker.exists(), "the current folder's numpy.py ran");
    // A run directory whose config names a module next to it: resume refuses it until
    // the user names the domain.
    let dir = tmp.path().join("run");
    ok(&[
        "train",
        "--domain",
        WALK,
        "--algo",
        "random",
        "--calls",
        "40",
        "--eval-every",
        "20",
        "--workers",
        "1",
        "--out",
        arg(&dir),
    ]);
    let config = dir.join("config.json");
    let text = std::fs::read_to_string(&config).unwrap();
    std::fs::write(
        &config,
        text.replace("random_walk:RandomWalk2D", "evilmod:Evil"),
    )
    .unwrap();
    std::fs::write(dir.join("evilmod.py"), &planted).unwrap();
    // Without checkpoints, resume starts the run again from its config.
    std::fs::remove_dir_all(dir.join("checkpoints")).unwrap();
    let mut resume = command(&["resume", arg(&dir), "--calls", "60"]);
    resume.current_dir(&dir);
    let line = one_error_line(&["resume"], output(resume));
    assert!(line.contains("runs the Python code evilmod:Evil"), "{line}");
    assert!(!marker.exists(), "the run directory's module ran");
}

/// `count` RandomWalk2D instances of size 5 with 2 obstacles, in the Rust plugin's JSON
/// Lines format, drawn by a small generator of the test's own.
fn instances(count: usize) -> String {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut draw = move |n: u64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n) as usize
    };
    let mut lines = String::new();
    for _ in 0..count {
        let mut cells: Vec<usize> = Vec::new();
        while cells.len() < 4 {
            let cell = draw(25);
            if !cells.contains(&cell) {
                cells.push(cell);
            }
        }
        let mut rows = vec![vec![0u8; 5]; 5];
        for &cell in &cells[2..] {
            rows[cell / 5][cell % 5] = 1;
        }
        let at = |cell: usize| [cell / 5, cell % 5];
        lines += &serde_json::json!({
            "size": 5, "obstacles": rows, "start": at(cells[0]), "goal": at(cells[1]),
        })
        .to_string();
        lines.push('\n');
    }
    lines
}

#[test]
fn the_python_walk_scores_as_the_rust_walk_on_the_same_instances() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("instances.jsonl");
    std::fs::write(&data, instances(100)).unwrap();
    let probe = |domain: String| -> serde_json::Value {
        let out = ok(&[
            "probe",
            "--domain",
            &domain,
            "--calls",
            "20000",
            "--workers",
            "2",
            "--json",
        ]);
        serde_json::from_str(&out.stdout).unwrap()
    };
    let data = arg(&data);
    let rust = probe(format!("RandomWalk2D[5, data=\"{data}\"]"));
    let python = probe(format!("py[random_walk:RandomWalk2D, 5, data=\"{data}\"]"));
    // The same problems and parameters call for call; only the walks' random numbers
    // differ, so the means agree within sampling error.
    let mean = |r: &serde_json::Value| r["objective_mean"].as_f64().unwrap();
    let se = |r: &serde_json::Value| r["objective_stderr"].as_f64().unwrap();
    let bound = 4.0 * (se(&rust).powi(2) + se(&python).powi(2)).sqrt();
    assert!(
        (mean(&rust) - mean(&python)).abs() < bound,
        "Rust {} vs Python {} (bound {bound})",
        mean(&rust),
        mean(&python)
    );
    let reached = |r: &serde_json::Value| r["metrics"]["reached"].as_f64().unwrap();
    assert!((reached(&rust) - reached(&python)).abs() < 0.02);
    assert_eq!(python["failures"], 0);
}

fn train_faulty(
    dir: &Path,
    mode: &str,
    every: u32,
    calls: &str,
    extra: &[&str],
) -> serde_json::Value {
    let domain = format!("py[faulty_planners:Faulty, mode={mode}, every={every}]");
    let mut args = vec![
        "train",
        "--domain",
        &domain,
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
    ];
    args.extend_from_slice(extra);
    ok(&args);
    json(&dir.join("summary.json"))
}

#[test]
fn a_python_planner_that_fails_costs_the_call_and_the_run_goes_on() {
    for (mode, reason) in [
        ("raise", "RuntimeError: planner failed on call 5"),
        ("nan", "ValueError: the planner's objective is nan, not a finite number"),
        ("wrong_type", "TypeError: the planner returned str; return a number, a dict with 'objective' or an opof_rs.Outcome"),
        ("exit", "the Python worker process ended (exit status: 7)"),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let summary = train_faulty(&tmp.path().join("run"), mode, 5, "100", &[]);
        assert_eq!(summary["status"], "finished", "{mode}");
        assert_eq!(summary["calls"], 100, "{mode}");
        // Every fifth call of the worker's planner (a new process counts afresh).
        assert_eq!(summary["failed_calls"], 20, "{mode}");
        // A reason from the user's code names its file and line.
        let got = summary["failures"][0][1].as_str().unwrap();
        match mode {
            "raise" => assert!(
                got.starts_with(&format!("{reason} (")) && got.contains("faulty_planners.py:"),
                "{got}"
            ),
            _ => assert_eq!(got, reason, "{mode}"),
        }
        // Evaluation plans the 20 test problems on the same kind of planner.
        assert_eq!(summary["final"]["metrics"]["failures"], 4.0, "{mode}");
    }
}

#[test]
fn a_probe_sends_a_python_planner_batches_whose_calls_fail_one_by_one() {
    // A probe holds its calls at once and sends a Python planner up to 32 in one frame
    // (100 calls: frames of 32, 32, 32 and 4). A call that raises fails alone: every
    // fifth, 20. A call that ends its process fails alone too, and the rest of its
    // batch runs again one by one in new processes, each of which ends at its fifth
    // call: 6 of each 32 (the 5th, ..., the 30th, the last process left with two
    // calls, so the next frame's third ends it), none of the last 4: 18.
    for (mode, reason, failures) in [
        ("raise", "RuntimeError: planner failed on call 5", 20),
        (
            "exit",
            "the Python worker process ended (exit status: 7)",
            18,
        ),
    ] {
        let domain = format!("py[faulty_planners:Faulty, mode={mode}, every=5]");
        let out = ok(&[
            "probe",
            "--domain",
            &domain,
            "--calls",
            "100",
            "--workers",
            "1",
            "--json",
        ]);
        let report: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
        assert_eq!(report["calls"], 100, "{mode}");
        assert_eq!(report["failures"], failures, "{mode}");
        let reasons = report["failure_reasons"].as_object().unwrap();
        assert!(
            reasons
                .values()
                .any(|r| r[1].as_str().unwrap().starts_with(reason)),
            "{mode}: {reasons:?}"
        );
    }
}

/// The processes of this user that run the worker module with `marker` in their
/// environment.
fn workers_with(marker: &str) -> usize {
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return 0;
    };
    entries
        .filter_map(|e| e.ok())
        .filter(|e| {
            let cmdline = std::fs::read(e.path().join("cmdline")).unwrap_or_default();
            let environ = std::fs::read(e.path().join("environ")).unwrap_or_default();
            let has =
                |bytes: &[u8], text: &str| bytes.windows(text.len()).any(|w| w == text.as_bytes());
            has(&cmdline, "opof_rs._worker") && has(&environ, marker)
        })
        .count()
}

#[test]
fn a_hanging_python_planner_is_stopped_at_the_call_timeout_and_leaves_no_process() {
    hanging_planner_is_stopped(
        &["--isolate"],
        "the planner took longer than the call timeout of 2 s: its worker process was killed and is restarted",
    );
}

#[test]
fn a_python_planner_keeps_the_call_timeout_without_isolate() {
    // Its own process is what a late call kills: no worker process of the host's.
    hanging_planner_is_stopped(
        &[],
        "the planner took longer than the call timeout of 2 s: its Python process was stopped and is restarted",
    );
}

/// Trains on a Python planner that hangs on every tenth call, with `extra` arguments
/// and a call timeout of 2 s: three calls fail with `reason`, and no Python process
/// outlives the run.
fn hanging_planner_is_stopped(extra: &[&str], reason: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let marker = format!("OPOF_TEST_MARKER={}", tmp.path().display());
    let domain = "py[faulty_planners:Faulty, mode=hang, every=10]";
    let args = [
        "train",
        "--domain",
        domain,
        "--algo",
        "random[batch=10]",
        "--calls",
        "30",
        "--eval-every",
        "50",
        "--workers",
        "1",
        "--out",
        arg(&dir),
        "--call-timeout",
        "2",
    ];
    let args: Vec<&str> = args.iter().chain(extra).copied().collect();
    let mut command = command(&args);
    command.env("OPOF_TEST_MARKER", tmp.path());
    let out = output(command);
    assert!(out.success, "{}", out.stderr);
    let summary = json(&dir.join("summary.json"));
    assert_eq!(summary["status"], "finished");
    assert_eq!(summary["failed_calls"], 3);
    assert_eq!(summary["failures"][0][1], reason);
    // The killed Python processes are gone.
    let mut left = workers_with(&marker);
    for _ in 0..50 {
        if left == 0 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        left = workers_with(&marker);
    }
    assert_eq!(left, 0, "Python worker processes outlived the run");
}

#[test]
fn bad_python_domains_are_one_line_errors_before_the_run_starts() {
    for (domain, reason) in [
        (
            "py[no_such_module:Walk]",
            "cannot load the Python domain no_such_module:Walk: ModuleNotFoundError: No module named 'no_such_module'",
        ),
        ("py[random_walk:Nope]", "ValueError: module random_walk has no class Nope"),
        (
            "py[random_walk:Grid]",
            "TypeError: random_walk:Grid is not a subclass of opof_rs.Domain",
        ),
        ("py[random_walk]", "'random_walk' is not MODULE:CLASS"),
        // A module that does not compile: the file and line of the error.
        ("py[broken_syntax:Broken]", "broken_syntax.py:4)"),
        // The class's own arguments are bound to its signature as a Rust domain's are.
        ("py[random_walk:RandomWalk2D]", "RandomWalk2D needs its parameter 'size'"),
        (
            "py[random_walk:RandomWalk2D, 5, colour=3]",
            "RandomWalk2D has no parameter 'colour'",
        ),
        (
            "py[random_walk:RandomWalk2D, 1]",
            "ValueError: RandomWalk2D needs 2 <= size <= 255, got 1",
        ),
    ] {
        let line = fails(&["probe", "--domain", domain, "--calls", "10"]);
        assert!(line.contains(reason), "{domain}: {line}");
    }
    // A domain whose creation hangs is stopped after the start timeout.
    let mut hanging = command(&[
        "probe",
        "--domain",
        "py[faulty_planners:Faulty, mode=hang_at_start]",
    ]);
    hanging.env("OPOF_PYTHON_START_TIMEOUT", "1");
    let line = one_error_line(&[], output(hanging));
    assert!(line.contains("did not answer within 1 s"), "{line}");
    // An interpreter that cannot start, or lacks NumPy, is named.
    let mut missing = command(&["probe", "--domain", WALK]);
    missing.env("OPOF_PYTHON", "/no/such/python3");
    let line = one_error_line(&[], output(missing));
    assert!(
        line.contains("cannot start the Python interpreter /no/such/python3"),
        "{line}"
    );
}

/// The `opof_rs` package as a wheel lays it out: the Python sources and the compiled
/// `_native` module cargo built for these tests. Its folder goes on PYTHONPATH.
fn python_package() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("python-package");
        let package = dir.join("opof_rs");
        std::fs::create_dir_all(&package).unwrap();
        for entry in std::fs::read_dir(repository().join("python/opof_rs")).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "py") {
                std::fs::copy(&path, package.join(path.file_name().unwrap())).unwrap();
            }
        }
        let native =
            support::plugin_dir().join(format!("libpyopof{}", std::env::consts::DLL_SUFFIX));
        std::fs::copy(&native, package.join("_native.abi3.so")).unwrap_or_else(|e| {
            panic!(
                "{}: {e}: run the tests with cargo test --workspace",
                native.display()
            )
        });
        dir
    })
}

/// Runs a Python script with the built `opof_rs` importable; returns what it printed.
fn run_python(script: &str, args: &[&str]) -> String {
    let out = Command::new(python())
        .arg("-c")
        .arg(script)
        .args(args)
        .env("PYTHONPATH", python_package())
        .env_remove("OPOF_PLUGIN_PATH")
        .env("OPOF_REGISTRY", support::plugin_dir().join("no-registry"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "python failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

const TRAIN: &str = r#"
import json, sys
import opof_rs
from random_walk import RandomWalk2D

plugins, out = sys.argv[1], sys.argv[2]
assert opof_rs.run.domain_spec(RandomWalk2D, size=5, count=50) == \
    "py[random_walk:RandomWalk2D, size=5, count=50]"
run = opof_rs.train(RandomWalk2D, "random", calls=60, eval_every=30, workers=1,
                    out=out, plugin_dirs=[plugins], quiet=True, size=5, count=50)
try:
    opof_rs.train("RandomWalk2D[5]", "no_such_algorithm", calls=10, plugin_dirs=[plugins])
    failed = None
except RuntimeError as error:
    failed = str(error)
try:
    opof_rs.Generator.load(out, domain=run.summary["domain"])
    missing = None
except RuntimeError as error:
    missing = str(error)
print(json.dumps({
    "status": run.summary["status"], "evaluations": run.evaluations,
    "objective": run.objective, "calls": run.generator(domain=run.summary["domain"]).calls,
    "failed": failed, "missing": missing,
}))
"#;

#[test]
fn python_drives_a_run_and_gets_its_generator() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let plugins = support::plugin_dir();
    let path = std::env::join_paths([
        python_package().to_path_buf(),
        repository().join("examples/python-domain"),
    ])
    .unwrap();
    let done = Command::new(python())
        .args(["-c", TRAIN, arg(&plugins), arg(&out)])
        .env("PYTHONPATH", &path)
        .env("OPOF_HOST", env!("CARGO_BIN_EXE_opof-host"))
        .env("OPOF_PYTHON", python())
        .env_remove("OPOF_PLUGIN_PATH")
        .env("OPOF_REGISTRY", plugins.join("no-registry"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert!(done.status.success(), "{stderr}");
    // The host's own report comes first; the script's is the last line.
    let stdout = String::from_utf8_lossy(&done.stdout);
    let report: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(report["status"], "finished", "{report}");
    assert_eq!(
        report["evaluations"].as_array().unwrap().len(),
        3,
        "{report}"
    );
    assert_eq!(report["calls"], 60, "{report}");
    let failed = report["failed"].as_str().unwrap();
    assert!(failed.contains("no_such_algorithm"), "{failed}");
    // Without plugin_dirs the plugin is not found, and the message says what to pass.
    let missing = report["missing"].as_str().unwrap();
    assert!(
        missing.contains("algorithm 'random'") && missing.contains("plugin_dirs=["),
        "{missing}"
    );
}

const GENERATE: &str = r#"
import json, sys
import numpy as np
import opof_rs

source, plugins, problems = sys.argv[1], sys.argv[2], json.load(open(sys.argv[3]))
g = opof_rs.Generator.load(source, plugin_dirs=[plugins])
batch = [[np.array(f, dtype=np.float32) for f in p] for p in problems]
sets = g.generate_batch(batch, seed=5)
one = g.generate(batch[0], seed=5)
print(json.dumps({
    "domain": g.domain, "algorithm": g.algorithm, "calls": g.calls,
    "parameter_shapes": g.parameter_shapes,
    "batch": [[a.tolist() for a in s] for s in sets],
    "one": [a.tolist() for a in one],
}))
"#;

#[test]
fn a_trained_generator_gives_the_same_parameters_from_python() {
    use opof_sdk::{abi::PluginLibrary, Split};
    for algo in [
        "gc[latent=32, blocks=1, replay_batch=8, min_buffer=10]",
        "cmaes",
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let domain = "RandomWalk2D[5, count=50]";
        support::ok(&[
            "train",
            "--domain",
            domain,
            "--algo",
            algo,
            "--calls",
            "300",
            "--eval-every",
            "150",
            "--out",
            arg(&dir),
        ]);
        // The same generator restored in this process, straight from the plugins.
        let config = json(&dir.join("config.json"));
        let library =
            |key: &str| PluginLibrary::open(Path::new(config[key].as_str().unwrap())).unwrap();
        let domain = library("domain_library").create_domain(domain).unwrap();
        let info = domain.info();
        let run = opof_host::run::dir::RunDir::open(&dir).unwrap();
        let checkpoint_file = run.checkpoints().pop().unwrap();
        let checkpoint = opof_host::run::checkpoint::Checkpoint::read(&checkpoint_file).unwrap();
        let seed = opof_host::commands::algorithm_seed(config["seed"].as_u64().unwrap());
        let mut algorithm = library("algorithm_library")
            .create_algorithm(config["algorithm"].as_str().unwrap(), &info, seed)
            .unwrap();
        algorithm.load(&checkpoint.algorithm_state).unwrap();
        let set = domain.problem_set(Split::Test, 0).unwrap();
        let problems: Vec<_> = (0..8).map(|i| set.get(i).unwrap()).collect();
        let expected = algorithm.generate(&problems, 5).unwrap();
        let features: Vec<Vec<Vec<f32>>> = (problems.iter())
            .map(|p| p.features.iter().map(|t| t.data.clone()).collect())
            .collect();
        let file = tmp.path().join("features.json");
        std::fs::write(&file, serde_json::to_string(&features).unwrap()).unwrap();
        // From a run directory and from the checkpoint file alone.
        for source in [dir.clone(), checkpoint_file.clone()] {
            let plugins = support::plugin_dir();
            let printed = run_python(GENERATE, &[arg(&source), arg(&plugins), arg(&file)]);
            let got: serde_json::Value = serde_json::from_str(&printed).unwrap();
            assert_eq!(got["domain"], info.spec, "{algo}");
            assert_eq!(got["calls"], 300, "{algo}");
            assert_eq!(
                got["parameter_shapes"],
                serde_json::json!([[1, 4]]),
                "{algo}"
            );
            for (i, parameters) in expected.iter().enumerate() {
                let row: Vec<f32> = serde_json::from_value(got["batch"][i][0][0].clone()).unwrap();
                assert_eq!(row, parameters.0[0].data, "{algo}: problem {i}");
            }
            // One problem alone is a batch of one: the first row of the same draw.
            let first = algorithm.generate(&problems[..1], 5).unwrap();
            let one: Vec<f32> = serde_json::from_value(got["one"][0][0].clone()).unwrap();
            assert_eq!(one, first[0].0[0].data, "{algo}");
        }
    }
}

#[test]
fn a_gc_generator_gives_its_means_or_with_draw_sample_its_draws() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    support::ok(&[
        "train",
        "--domain",
        "RandomWalk2D[5, count=50]",
        "--algo",
        "gc[latent=32, blocks=1, replay_batch=8, min_buffer=10]",
        "--calls",
        "200",
        "--eval-every",
        "200",
        "--out",
        arg(&dir),
    ]);
    let script = r#"
import json, sys
import numpy as np
import opof_rs

source, plugins = sys.argv[1], sys.argv[2]
features = np.zeros(29, dtype=np.float32)  # the 5 x 5 board, start and goal
features[[0, 7, 25, 28]] = 1.0
out = {}
# The generator's own draws: not the elites a pick may prefer (deploy=generator).
for name, algo in [("mean", None), ("sample", "gc[draw=sample, deploy=generator]")]:
    g = opof_rs.Generator.load(source, plugin_dirs=[plugins], algo=algo)
    out[name] = [g.generate(features, seed=s)[0].tolist() for s in (0, 1, 0)]
    out[name + "_algorithm"] = g.algorithm
print(json.dumps(out))
"#;
    let printed = run_python(script, &[arg(&dir), arg(&support::plugin_dir())]);
    let got: serde_json::Value = serde_json::from_str(&printed).unwrap();
    let (mean, sample) = (&got["mean"], &got["sample"]);
    // The means do not depend on the seed; the draws do, and repeat with it.
    assert_eq!(mean[0], mean[1]);
    assert_ne!(sample[0], sample[1]);
    assert_eq!(sample[0], sample[2]);
    assert_ne!(sample[0], mean[0]);
    assert!(
        got["sample_algorithm"]
            .as_str()
            .unwrap()
            .contains("draw=sample"),
        "{got}"
    );
}

#[test]
fn a_generator_explains_what_it_cannot_load_or_read() {
    let script = r#"
import sys
import numpy as np
import opof_rs
try:
    opof_rs.Generator.load(sys.argv[1])
except RuntimeError as e:
    print("load:", e)
"#;
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("no-run");
    let printed = run_python(script, &[arg(&missing)]);
    assert!(
        printed.starts_with("load: cannot read checkpoint"),
        "{printed}"
    );
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let printed = run_python(script, &[arg(&empty)]);
    assert!(printed.starts_with("load: "), "{printed}");
}
