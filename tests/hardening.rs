//! Hostile files, absurd numbers and dying parents: damaged libraries are skipped with a
//! warning, files someone hands over never choose a library to load, absurd numbers are
//! one-line errors before anything is written, and worker processes die with their
//! host. Every fixture is made here, at test time.

mod support;

use std::{
    path::{Path, PathBuf},
    process::Stdio,
    time::{Duration, Instant},
};

use opof_host::run::checkpoint::Checkpoint;
use support::{arg, command, command_in, fails, json, library, ok, one_error_line, output};

/// Where the last loadable segment of an ELF file ends (the end of what the loader maps).
fn loadable_end(bytes: &[u8]) -> usize {
    use object::read::elf::{FileHeader, ProgramHeader};
    let header = object::elf::FileHeader64::<object::Endianness>::parse(bytes).unwrap();
    let endian = header.endian().unwrap();
    let segments = header.program_headers(endian, bytes).unwrap();
    (segments.iter())
        .filter(|s| s.p_type(endian) == object::elf::PT_LOAD)
        .map(|s| (s.p_offset(endian) + s.p_filesz(endian)) as usize)
        .max()
        .unwrap()
}

/// The random-search plugin cut short a page before the end of what the loader maps.
fn truncated_random_library() -> Vec<u8> {
    let bytes = std::fs::read(library("random")).unwrap();
    let end = loadable_end(&bytes);
    bytes[..end - 4096].to_vec()
}

/// `train` of random search on `RandomWalk2D[5]` into `out`, with extra flags.
fn train_args<'a>(out: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "train",
        "--domain",
        "RandomWalk2D[5]",
        "--algo",
        "random[batch=10]",
        "--calls",
        "200",
        "--eval-every",
        "100",
        "--workers",
        "1",
        "--out",
        arg(out),
    ];
    args.extend_from_slice(extra);
    args
}

#[test]
fn a_truncated_library_is_skipped_with_a_warning_not_a_crash() {
    let dir = tempfile::tempdir().unwrap();
    let plugins = dir.path().join("plugins");
    std::fs::create_dir_all(&plugins).unwrap();
    std::fs::write(
        plugins.join("libopof_partial.so"),
        truncated_random_library(),
    )
    .unwrap();
    std::fs::copy(library("grid2d"), plugins.join("libopof_grid2d.so")).unwrap();

    let listed = output(command_in(&plugins, &["list"]));
    assert!(listed.success, "{}", listed.stderr);
    assert!(listed.stdout.contains("Skipped:"), "{}", listed.stdout);
    assert!(
        listed.stdout.contains("is a damaged library"),
        "{}",
        listed.stdout
    );
    let probed = output(command_in(
        &plugins,
        &["probe", "--domain", "RandomWalk2D[5]", "--calls", "20"],
    ));
    assert!(probed.success, "{}", probed.stderr);
    assert!(
        probed.stderr.starts_with("warning: skipped ")
            && probed
                .stderr
                .contains("libopof_partial.so is a damaged library"),
        "{}",
        probed.stderr
    );
    // Named by path, it is one error line.
    let partial = plugins.join("libopof_partial.so");
    let line = fails(&["probe", "--domain", arg(&partial)]);
    assert!(line.contains("a loadable segment ends at byte"), "{line}");
}

/// `opof-host ARGS --registry REGISTRY`, with `plugins` as the only plugin directory.
fn with_registry(registry: &Path, plugins: &Path, args: &[&str]) -> support::Output {
    let mut command = command_in(plugins, args);
    command.arg("--registry").arg(registry);
    output(command)
}

/// A package holding `library` bytes as `libopof_random.so`, with a manifest copied
/// from the real package at `original` but the checksum of these bytes.
fn package_with_library(original: &Path, library: &[u8], out: &Path) -> PathBuf {
    use std::io::Read;
    let file = std::fs::File::open(original).unwrap();
    let mut tar = tar::Archive::new(flate2::read::GzDecoder::new(file));
    let mut manifest = None;
    for entry in tar.entries().unwrap() {
        let mut entry = entry.unwrap();
        if entry.path().unwrap().to_str() == Some("opof-package.json") {
            let mut text = String::new();
            entry.read_to_string(&mut text).unwrap();
            manifest = Some(serde_json::from_str::<serde_json::Value>(&text).unwrap());
        }
    }
    let mut manifest = manifest.unwrap();
    manifest["sha256"] = opof_host::plugins::registry::package::sha256_hex(library).into();
    write_package(
        out,
        &[
            ("opof-package.json", &serde_json::to_vec(&manifest).unwrap()),
            ("libopof_random.so", library),
        ],
    );
    out.to_path_buf()
}

/// Writes a gzipped tarball of `entries`.
fn write_package(out: &Path, entries: &[(&str, &[u8])]) {
    let file = std::fs::File::create(out).unwrap();
    let mut tar = tar::Builder::new(flate2::write::GzEncoder::new(
        file,
        flate2::Compression::fast(),
    ));
    for (name, data) in entries {
        let mut header = tar::Header::new_gnu();
        header.set_size(data.len() as u64);
        header.set_mode(0o644);
        header.set_cksum();
        tar.append_data(&mut header, name, *data).unwrap();
    }
    tar.into_inner().unwrap().finish().unwrap();
}

/// What the registry directory holds at its top level.
fn registry_entries(registry: &Path) -> Vec<String> {
    std::fs::read_dir(registry)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn damaged_packages_and_installed_copies_are_refused_and_staging_is_cleaned() {
    let dir = tempfile::tempdir().unwrap();
    let registry = dir.path().join("registry");
    let plugins = dir.path().join("plugins");
    std::fs::create_dir_all(&plugins).unwrap();
    std::fs::copy(library("grid2d"), plugins.join("libopof_grid2d.so")).unwrap();
    let packed = with_registry(
        &registry,
        &plugins,
        &[
            "plugin",
            "pack",
            arg(&library("random")),
            "--out",
            arg(dir.path()),
        ],
    );
    assert!(packed.success, "{}", packed.stderr);
    let package = PathBuf::from(packed.stdout.trim());

    // A package whose library is cut short (with a checksum that matches it) is refused
    // before it is mapped, and a staging area an earlier, killed install left is removed.
    let abandoned = registry.join(".staging-999999999-opof-random-0.1.0");
    std::fs::create_dir_all(&abandoned).unwrap();
    let partial = package_with_library(
        &package,
        &truncated_random_library(),
        &dir.path().join("partial.tar.gz"),
    );
    let out = with_registry(&registry, &plugins, &["plugin", "install", arg(&partial)]);
    let line = one_error_line(&["plugin", "install"], out);
    assert!(line.contains("is a damaged library"), "{line}");
    assert!(
        registry_entries(&registry).is_empty(),
        "{:?}",
        registry_entries(&registry)
    );

    // A small package that inflates past the limit is refused while it is read.
    let bomb = dir.path().join("bomb.tar.gz");
    write_package(
        &bomb,
        &[
            ("opof-package.json", b"{}"),
            ("libopof_random.so", &vec![0u8; (256 << 20) + 1]),
        ],
    );
    assert!(std::fs::metadata(&bomb).unwrap().len() < 2 << 20);
    let out = with_registry(&registry, &plugins, &["plugin", "install", arg(&bomb)]);
    let line = one_error_line(&["plugin", "install"], out);
    assert!(line.contains("larger than the limit of 256 MiB"), "{line}");

    // An installed copy that changed afterwards is skipped with a warning.
    let installed = with_registry(&registry, &plugins, &["plugin", "install", arg(&package)]);
    assert!(installed.success, "{}", installed.stderr);
    let copy = registry.join("opof-random/0.1.0/libopof_random.so");
    std::fs::write(&copy, truncated_random_library()).unwrap();
    let probe = ["probe", "--domain", "RandomWalk2D[5]", "--calls", "10"];
    let out = with_registry(&registry, &plugins, &probe);
    assert!(out.success, "{}", out.stderr);
    assert!(
        out.stderr.starts_with("warning: skipped ")
            && out.stderr.contains("differs from what was installed"),
        "{}",
        out.stderr
    );

    // --force puts a good copy back in place of the damaged one.
    let forced = with_registry(
        &registry,
        &plugins,
        &["plugin", "install", arg(&package), "--force"],
    );
    assert!(forced.success, "{}", forced.stderr);
    assert_eq!(registry_entries(&registry), ["opof-random"]);
    let listed = with_registry(&registry, &plugins, &["list"]);
    assert!(
        !listed.stdout.contains("differs from what was installed"),
        "{}",
        listed.stdout
    );
}

/// A shared library whose constructor creates the file `marker` when it is loaded,
/// compiled here with the C compiler.
fn library_with_constructor(dir: &Path, marker: &Path) -> PathBuf {
    let source = dir.join("planted.c");
    std::fs::write(
        &source,
        format!(
            "#include <stdio.h>\n__attribute__((constructor)) static void planted(void) {{ FILE *f = fopen(\"{}\", \"w\"); if (f) fclose(f); }}\n",
            marker.display()
        ),
    )
    .unwrap();
    let library = dir.join("libopof_x.so");
    let status = std::process::Command::new("cc")
        .args(["-shared", "-fPIC", "-o"])
        .arg(&library)
        .arg(&source)
        .status()
        .expect("a C compiler (cc) is installed");
    assert!(status.success());
    library
}

#[test]
fn names_in_handed_files_never_load_a_library() {
    let dir = tempfile::tempdir().unwrap();
    let marker = dir.path().join("constructor-ran");
    let planted = library_with_constructor(dir.path(), &marker);
    let run = dir.path().join("run");
    ok(&train_args(&run, &[]));
    let newest = std::fs::read_dir(run.join("checkpoints"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .max()
        .unwrap();

    // A checkpoint whose header names a library as its domain.
    let mut checkpoint = Checkpoint::read(&newest).unwrap();
    checkpoint.header.domain = format!("{}:RandomWalk2D[5]", planted.display());
    let handed = dir.path().join("handed.ckpt");
    checkpoint.write(&handed).unwrap();
    let line = fails(&["eval", "--checkpoint", arg(&handed)]);
    assert!(line.contains("the recorded domain is not a spec"), "{line}");
    assert!(
        !marker.exists(),
        "eval ran the library named in a checkpoint"
    );

    // A config whose domain library lies outside every plugin directory: the domain is
    // looked up by name among the plugins found instead.
    let config_path = run.join("config.json");
    let mut config = json(&config_path);
    config["domain_library"] = planted.to_str().unwrap().into();
    std::fs::write(&config_path, config.to_string()).unwrap();
    ok(&["eval", arg(&run)]);
    assert!(
        !marker.exists(),
        "eval ran the library named in config.json"
    );
    // Given as a library on the command line, it is loaded: the test's library works.
    let out = output(command(&["probe", "--domain", arg(&planted)]));
    assert!(!out.success);
    assert!(
        marker.exists(),
        "the planted library never ran its constructor"
    );
}

#[test]
fn absurd_numbers_are_one_line_errors_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    for (extra, expected) in [
        (
            &["--minutes", "1e18"][..],
            "--minutes must be a positive number of minutes up to a year",
        ),
        (
            &["--isolate", "--call-timeout", "1e20"][..],
            "--call-timeout of 100000000000000000000 s is longer than the limit of a year",
        ),
        (&["--calls", "0"][..], "--calls must be at least 1"),
        (
            &["--eval-every", "0"][..],
            "--eval-every must be at least 1",
        ),
    ] {
        let mut args = vec!["train", "--domain", "RandomWalk2D[5]", "--algo", "random"];
        args.extend_from_slice(&["--out", arg(&out)]);
        args.extend_from_slice(extra);
        let line = fails(&args);
        assert!(line.contains(expected), "{extra:?}: {line}");
        assert!(!out.exists(), "{extra:?} left a run directory");
    }

    let line = fails(&[
        "probe",
        "--domain",
        "RandomWalk2D[5]",
        "--workers",
        "18446744073709551615",
    ]);
    assert!(
        line.contains("--workers must be between 1 and 1024"),
        "{line}"
    );
    let deep = format!(
        "RandomWalk2D[{}5{}]",
        "[".repeat(20_000),
        "]".repeat(20_000)
    );
    let line = fails(&["probe", "--domain", &deep]);
    assert!(
        line.contains("lists nested deeper than 32 levels"),
        "{line}"
    );
    let line = fails(&["probe", "--domain", "RandomWalk2D[5, count=1000000000]"]);
    assert!(
        line.contains("between 1 and 1000000 instances per split"),
        "{line}"
    );
    let line = fails(&["probe", "--domain", "RandomWalk2D[5, data=/dev/zero]"]);
    assert!(
        line.contains("line 1: a line longer than the limit of 1024 KiB"),
        "{line}"
    );

    // A config.json poisoned by hand is refused in one line, not a panic.
    ok(&train_args(&out, &[]));
    let config_path = out.join("config.json");
    let mut config = json(&config_path);
    config["time_limit_s"] = 1e300.into();
    std::fs::write(&config_path, config.to_string()).unwrap();
    let line = fails(&["resume", arg(&out), "--calls", "300"]);
    assert!(
        line.contains("config.json is unusable: --minutes (time_limit_s) of"),
        "{line}"
    );
}

#[test]
fn a_domain_whose_objectives_overflow_stops_clearly_and_files_stay_readable() {
    let line = fails(&["probe", "--domain", "Bowl[noise=1e307]"]);
    assert!(
        line.contains("declares the objective range") && line.contains("within ±1e150"),
        "{line}"
    );
    // Objectives near the limit: the run finishes with files the host reads back.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    ok(&[
        "train",
        "--domain",
        "Bowl[noise=1e149]",
        "--algo",
        "random[batch=10]",
        "--calls",
        "300",
        "--eval-every",
        "100",
        "--out",
        arg(&out),
    ]);
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["status"], "finished");
    ok(&["resume", arg(&out), "--calls", "400"]);
    ok(&["plot", arg(&out), "--out", arg(&dir.path().join("plot"))]);
    ok(&["eval", arg(&out)]);
}

/// The processes whose parent is `pid`.
fn children_of(pid: u32) -> Vec<u32> {
    let mut children = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().filter_map(|e| e.ok()) {
        let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else {
            continue;
        };
        // pid (comm) state ppid ...: the command may hold spaces, so split after ')'.
        let Some((_, rest)) = stat.rsplit_once(')') else {
            continue;
        };
        let ppid = rest
            .split_whitespace()
            .nth(1)
            .and_then(|p| p.parse::<u32>().ok());
        if ppid == Some(pid) {
            children.extend(
                entry
                    .file_name()
                    .to_str()
                    .and_then(|p| p.parse::<u32>().ok()),
            );
        }
    }
    children
}

/// Whether `pid` still runs (a zombie waiting for its reaper has ended).
fn running(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rsplit_once(')')
                .map(|(_, rest)| rest.trim_start().starts_with('Z'))
        })
        .is_some_and(|zombie| !zombie)
}

#[test]
fn isolated_workers_die_with_a_killed_host_even_in_a_hanging_call() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut host = command(&[
        "train",
        "--domain",
        "Faulty[every=1, mode=hang]",
        "--algo",
        "random[batch=2]",
        "--workers",
        "2",
        "--isolate",
        "--out",
        arg(&out),
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .unwrap();
    // Both training workers and both evaluation workers are up, and calls are hanging.
    let deadline = Instant::now() + Duration::from_secs(30);
    let workers = loop {
        let children = children_of(host.id());
        if children.len() >= 2 {
            std::thread::sleep(Duration::from_millis(500));
            break children_of(host.id());
        }
        assert!(Instant::now() < deadline, "no worker processes within 30 s");
        std::thread::sleep(Duration::from_millis(20));
    };
    host.kill().unwrap();
    host.wait().unwrap();
    let deadline = Instant::now() + Duration::from_secs(5);
    while workers.iter().any(|&w| running(w)) {
        assert!(
            Instant::now() < deadline,
            "worker processes outlived their host: {workers:?}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_run_directory_is_trained_by_one_process_at_a_time() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut first = command(&[
        "train",
        "--domain",
        "Faulty[every=1, mode=hang]",
        "--algo",
        "random[batch=1]",
        "--workers",
        "1",
        "--isolate",
        "--out",
        arg(&out),
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .unwrap();
    let lock = out.join("lock");
    let deadline = Instant::now() + Duration::from_secs(30);
    while std::fs::read_to_string(&lock).unwrap_or_default().trim() != first.id().to_string() {
        assert!(Instant::now() < deadline, "no lock within 30 s");
        std::thread::sleep(Duration::from_millis(20));
    }
    let line = fails(&["resume", arg(&out)]);
    assert!(
        line.contains(&format!("is in use by process {}", first.id())),
        "{line}"
    );
    first.kill().unwrap();
    first.wait().unwrap();
    // The operating system released the lock with the process: resume takes it (and
    // then stops at the domain's hanging evaluation, which is not the point here).
    let mut second = command(&["resume", arg(&out)])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(30);
    while std::fs::read_to_string(&lock).unwrap_or_default().trim() != second.id().to_string() {
        assert!(Instant::now() < deadline, "the second process took no lock");
        std::thread::sleep(Duration::from_millis(20));
    }
    second.kill().unwrap();
    second.wait().unwrap();
}
