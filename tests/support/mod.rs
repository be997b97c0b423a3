//! Helpers of the end-to-end tests: run the real `opof-host` binary with the plugin
//! libraries cargo built for this test run.

#![allow(dead_code)]

pub mod broker;
pub mod http;
pub mod proxy;

use std::{
    path::{Path, PathBuf},
    process::Command,
};

/// The directory where cargo put the plugin cdylibs built as dev-dependencies.
pub fn plugin_dir() -> PathBuf {
    Path::new(env!("CARGO_BIN_EXE_opof-host"))
        .parent()
        .expect("target dir")
        .join("deps")
}

/// The path of a plugin library built for the tests (`grid2d`, `random`, `fixture_faulty`...).
pub fn library(name: &str) -> PathBuf {
    let path = plugin_dir().join(format!(
        "{}opof_{name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    assert!(
        path.is_file(),
        "{} is missing: run the tests with cargo test --workspace",
        path.display()
    );
    path
}

/// What a command printed.
pub struct Output {
    /// Whether it exited with status 0.
    pub success: bool,
    /// Its exit code.
    pub code: Option<i32>,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// The command `opof-host ARGS --plugin-dir <test plugins> --quiet`, in a clean
/// environment.
pub fn command(args: &[&str]) -> Command {
    command_in(&plugin_dir(), args)
}

/// The command `opof-host ARGS --plugin-dir DIR --quiet`, in a clean environment whose
/// registry (`OPOF_REGISTRY`) is empty, so that what the user installed is not seen,
/// and whose SBMP problem cache (`OPOF_SBMP_CACHE`) is under the build directory.
pub fn command_in(dir: &Path, args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_opof-host"));
    command
        .args(args)
        .arg("--plugin-dir")
        .arg(dir)
        .arg("--quiet")
        .env_remove("OPOF_PLUGIN_PATH")
        .env_remove("OPOF_CONCURRENCY")
        .env("OPOF_REGISTRY", plugin_dir().join("no-registry"))
        // Generated motion-planning problems are cached beside the build, not in $HOME.
        .env("OPOF_SBMP_CACHE", env!("CARGO_TARGET_TMPDIR"))
        // cargo test puts libtorch's directory there; the plugins must not need it.
        .env_remove("LD_LIBRARY_PATH");
    command
}

/// Runs `opof-host ARGS --plugin-dir <test plugins> --quiet`.
pub fn run(args: &[&str]) -> Output {
    output(command(args))
}

/// Runs a command and collects what it printed.
pub fn output(mut command: Command) -> Output {
    let out = command.output().expect("opof-host runs");
    Output {
        success: out.status.success(),
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Runs and asserts success; returns stdout.
pub fn ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(out.success, "opof-host {args:?} failed:\n{}", out.stderr);
    out.stdout
}

/// Runs and asserts the contract for failures: a non-zero exit and exactly one
/// `error: ...` line on stderr. Returns that line.
pub fn fails(args: &[&str]) -> String {
    one_error_line(args, run(args))
}

/// Asserts that `out` is a failure with exactly one `error: ...` line; returns it.
pub fn one_error_line(args: &[&str], out: Output) -> String {
    assert!(
        !out.success,
        "opof-host {args:?} succeeded:\n{}",
        out.stdout
    );
    assert_eq!(out.code, Some(1));
    let lines: Vec<&str> = out.stderr.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "expected one line on stderr, got:\n{}",
        out.stderr
    );
    assert!(lines[0].starts_with("error: "), "{}", lines[0]);
    lines[0].to_string()
}

/// Parses a JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// A path as a string argument.
pub fn arg(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// The objectives of a summary's evaluations.
pub fn objectives(summary: &serde_json::Value) -> Vec<f64> {
    summary["evals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["objective"].as_f64().unwrap())
        .collect()
}

/// The interpreter of these tests: `OPOF_PYTHON`, else Debian's python3, else the
/// `python3` on the PATH; it must have NumPy (`.ci/run` installs python3-numpy).
pub fn python() -> PathBuf {
    let candidates = (std::env::var_os("OPOF_PYTHON")
        .map(PathBuf::from)
        .into_iter())
    .chain(["/usr/bin/python3", "python3"].map(PathBuf::from));
    for candidate in candidates {
        let imports = Command::new(&candidate)
            .args(["-c", "import numpy"])
            .output()
            .is_ok_and(|o| o.status.success());
        if imports {
            return candidate;
        }
    }
    panic!("no python3 with NumPy: install Debian's python3-numpy, or set OPOF_PYTHON")
}

/// The repository's root.
pub fn repository() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap()
}

/// Lets `command` run the Python domains of the tests: the interpreter of [`python`],
/// and the example and fixture modules on its path.
pub fn with_python_domains(command: &mut Command) {
    let path = std::env::join_paths([
        repository().join("examples/python-domain"),
        repository().join("tests/fixtures/python"),
    ])
    .unwrap();
    command.env("OPOF_PYTHON", python()).env("PYTHONPATH", path);
}
