//! The packaged plugin registry, end to end: the third-party example crate
//! (`examples/third-party-domain`, built against opof-sdk alone) is packed, installed
//! into a temporary registry and trained on by name; tampered, foreign and mismatched
//! packages are refused with one line each, and nothing half-installed is left.

mod support;

use std::{
    io::Read,
    path::{Path, PathBuf},
};

use support::{arg, command_in, json, library, one_error_line, output, Output};

/// `opof-host ARGS --registry REGISTRY`, with `plugins` as the only plugin directory.
fn host(registry: &Path, plugins: &Path, args: &[&str]) -> Output {
    let mut command = command_in(plugins, args);
    command.arg("--registry").arg(registry);
    output(command)
}

fn ok(registry: &Path, plugins: &Path, args: &[&str]) -> String {
    let out = host(registry, plugins, args);
    assert!(out.success, "opof-host {args:?} failed:\n{}", out.stderr);
    out.stdout
}

fn fails(registry: &Path, plugins: &Path, args: &[&str]) -> String {
    one_error_line(args, host(registry, plugins, args))
}

/// Packs the example domain into `out`; returns the package's path.
fn pack_example(registry: &Path, plugins: &Path, out: &Path) -> PathBuf {
    let library = library("example_domain");
    let packed = ok(
        registry,
        plugins,
        &["plugin", "pack", arg(&library), "--out", arg(out)],
    );
    PathBuf::from(packed.trim())
}

/// The entries of a package: (name, bytes).
fn unpack(archive: &Path) -> Vec<(String, Vec<u8>)> {
    let file = std::fs::File::open(archive).unwrap();
    let mut tar = tar::Archive::new(flate2::read::GzDecoder::new(file));
    tar.entries()
        .unwrap()
        .map(|entry| {
            let mut entry = entry.unwrap();
            let name = entry.path().unwrap().to_string_lossy().into_owned();
            let mut data = Vec::new();
            entry.read_to_end(&mut data).unwrap();
            (name, data)
        })
        .collect()
}

/// Writes a copy of the package at `original` to `out`, edited by `edit(manifest, library)`.
fn repack(
    original: &Path,
    out: &Path,
    edit: impl Fn(&mut serde_json::Value, &mut Vec<u8>),
) -> PathBuf {
    let entries = unpack(original);
    let mut manifest: serde_json::Value = serde_json::from_slice(&entries[0].1).unwrap();
    let mut lib = entries[1].1.clone();
    edit(&mut manifest, &mut lib);
    let file = std::fs::File::create(out).unwrap();
    let mut tar = tar::Builder::new(flate2::write::GzEncoder::new(
        file,
        flate2::Compression::fast(),
    ));
    let json = serde_json::to_vec(&manifest).unwrap();
    for (name, data) in [
        (entries[0].0.as_str(), &json),
        (entries[1].0.as_str(), &lib),
    ] {
        let mut header = tar::Header::new_gnu();
        header.set_size(data.len() as u64);
        header.set_mode(0o644);
        header.set_cksum();
        tar.append_data(&mut header, name, &data[..]).unwrap();
    }
    tar.into_inner().unwrap().finish().unwrap();
    out.to_path_buf()
}

#[test]
fn a_third_party_plugin_is_packed_installed_trained_on_by_name_and_removed() {
    let dir = tempfile::tempdir().unwrap();
    let registry = dir.path().join("registry");
    // Only random search is beside the host: the domain can come from the registry alone.
    let plugins = dir.path().join("plugins");
    std::fs::create_dir_all(&plugins).unwrap();
    let random = library("random");
    std::fs::copy(&random, plugins.join(random.file_name().unwrap())).unwrap();

    let archive = pack_example(&registry, &plugins, &dir.path().join("packages"));
    let names: Vec<String> = unpack(&archive).into_iter().map(|(n, _)| n).collect();
    assert_eq!(
        names,
        ["opof-package.json", "libopof_example_domain.so"],
        "{}",
        archive.display()
    );

    let installed = ok(&registry, &plugins, &["plugin", "install", arg(&archive)]);
    assert!(
        installed.starts_with("installed opof-example-domain@0.1.0 (Knapsack)"),
        "{installed}"
    );
    let listed: serde_json::Value =
        serde_json::from_str(&ok(&registry, &plugins, &["plugin", "list", "--json"])).unwrap();
    assert_eq!(listed.as_array().unwrap().len(), 1, "{listed}");
    assert_eq!(listed[0]["plugin"], "opof-example-domain");
    assert_eq!(listed[0]["domains"][0], "Knapsack[items=10]");
    assert_eq!(listed[0]["sha256"].as_str().unwrap().len(), 64);

    // Trained on by name: found through the registry, not beside the host.
    let run = dir.path().join("run");
    ok(
        &registry,
        &plugins,
        &[
            "train",
            "--domain",
            "Knapsack[items=6]",
            "--algo",
            "random[batch=10]",
            "--calls",
            "400",
            "--eval-every",
            "200",
            "--workers",
            "1",
            "--out",
            arg(&run),
        ],
    );
    let config = json(&run.join("config.json"));
    let domain_library = config["domain_library"].as_str().unwrap();
    assert!(
        Path::new(domain_library).starts_with(&registry),
        "{domain_library}"
    );
    let summary = json(&run.join("summary.json"));
    assert_eq!(summary["calls"], 400);
    let objective = summary["final"]["objective"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&objective), "{objective}");

    // Pinned versions.
    ok(
        &registry,
        &plugins,
        &[
            "probe",
            "--domain",
            "example-domain@0.1:Knapsack[items=6]",
            "--calls",
            "50",
        ],
    );
    let missing = fails(
        &registry,
        &plugins,
        &[
            "probe",
            "--domain",
            "example-domain@9:Knapsack",
            "--calls",
            "5",
        ],
    );
    assert!(
        missing.contains("no plugin example-domain@9")
            && missing.contains("installed: opof-example-domain@0.1.0"),
        "{missing}"
    );

    // Installing twice needs --force.
    let again = fails(&registry, &plugins, &["plugin", "install", arg(&archive)]);
    assert!(again.contains("already installed"), "{again}");
    ok(
        &registry,
        &plugins,
        &["plugin", "install", arg(&archive), "--force"],
    );

    let removed = ok(
        &registry,
        &plugins,
        &["plugin", "remove", "example-domain@0.1"],
    );
    assert_eq!(removed, "removed opof-example-domain@0.1.0\n");
    let listed = ok(&registry, &plugins, &["plugin", "list"]);
    assert!(listed.contains("(nothing installed)"), "{listed}");
    let gone = fails(&registry, &plugins, &["plugin", "remove", "example-domain"]);
    assert!(
        gone.contains("no plugin example-domain is installed"),
        "{gone}"
    );
}

#[test]
fn bad_packages_are_refused_with_one_line_and_leave_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let registry = dir.path().join("registry");
    let plugins = dir.path().join("plugins");
    std::fs::create_dir_all(&plugins).unwrap();
    let archive = pack_example(&registry, &plugins, dir.path());
    let edited = |name: &str, edit: &dyn Fn(&mut serde_json::Value, &mut Vec<u8>)| {
        repack(&archive, &dir.path().join(name), edit)
    };
    let cases: Vec<(PathBuf, &str)> = vec![
        (
            edited("flipped.tar.gz", &|_, lib| lib[1000] ^= 0xff),
            "is corrupt: its library's SHA-256 is",
        ),
        (
            edited("foreign.tar.gz", &|m, _| {
                m["target"] = "aarch64-apple-darwin".into()
            }),
            "built for aarch64-apple-darwin",
        ),
        (
            edited("old-sdk.tar.gz", &|m, _| m["sdk_version"] = "0.9.0".into()),
            "built against opof-sdk 0.9.0",
        ),
        (
            edited("relabelled.tar.gz", &|m, _| m["version"] = "0.2.0".into()),
            "differs from the package's",
        ),
        (
            edited("future.tar.gz", &|m, _| m["format"] = 7.into()),
            "has package format 7",
        ),
    ];
    let garbage = dir.path().join("garbage.tar.gz");
    std::fs::write(&garbage, b"not a package").unwrap();
    for (package, expected) in cases
        .iter()
        .map(|(p, e)| (p.as_path(), *e))
        .chain([(garbage.as_path(), "is not a valid opof plugin package")])
    {
        let line = fails(&registry, &plugins, &["plugin", "install", arg(package)]);
        assert!(line.contains(expected), "{}: {line}", package.display());
    }
    // Nothing was installed, and no staging area is left.
    let left: Vec<_> = std::fs::read_dir(&registry)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.file_name()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "{left:?}");

    // Only loadable plugins of this SDK are packed.
    let text = dir.path().join("libopof_text.so");
    std::fs::write(&text, b"not a library").unwrap();
    let line = fails(&registry, &plugins, &["plugin", "pack", arg(&text)]);
    assert!(line.contains("cannot load"), "{line}");
    let line = fails(
        &registry,
        &plugins,
        &["plugin", "pack", arg(&library("fixture_old_sdk"))],
    );
    assert!(line.contains("built against opof-sdk"), "{line}");
}
