//! Plugin indexes, end to end over real HTTP: two versions of one plugin (the
//! `versioned` fixture) are packed, signed and published into an index directory that a
//! server on 127.0.0.1 serves; users search, install by name and by pin, and upgrade.
//! A tampered package, a forged signature, an untrusted key, an unsigned package, a
//! truncated download, an index that lies about a checksum, an index rolled back to an
//! older copy and a server that goes away mid-download are each refused in one line,
//! with nothing installed half-way; the interrupted download resumes once the server is
//! back.

mod support;

use std::{
    io::Write,
    path::{Path, PathBuf},
};

use support::{arg, command_in, http::Server, library, one_error_line, output, Output};

/// One user's world: a registry, a download cache, an empty plugin directory, and a
/// configuration file that sets nothing.
struct User {
    root: tempfile::TempDir,
}

impl User {
    fn new() -> User {
        User {
            root: tempfile::tempdir().unwrap(),
        }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.root.path().join(name)
    }

    fn run_with(&self, args: &[&str], env: &[(&str, &Path)]) -> Output {
        let plugins = self.path("plugins");
        std::fs::create_dir_all(&plugins).unwrap();
        let mut command = command_in(&plugins, args);
        command
            .arg("--registry")
            .arg(self.path("registry"))
            .env("OPOF_CACHE", self.path("cache"))
            .env("OPOF_CONFIG", self.path("config.json"))
            .env_remove("OPOF_INDEX");
        for (key, value) in env {
            command.env(key, value);
        }
        output(command)
    }

    fn ok(&self, args: &[&str]) -> String {
        let out = self.run_with(args, &[]);
        assert!(out.success, "opof-host {args:?} failed:\n{}", out.stderr);
        out.stdout
    }

    fn fails(&self, args: &[&str]) -> String {
        one_error_line(args, self.run_with(args, &[]))
    }

    /// The `name@version`s installed.
    fn installed(&self) -> Vec<String> {
        let listed = self.ok(&["plugin", "list", "--json"]);
        let listed: serde_json::Value = serde_json::from_str(&listed).unwrap();
        (listed.as_array().unwrap().iter())
            .map(|p| {
                format!(
                    "{}@{}",
                    p["plugin"].as_str().unwrap(),
                    p["version"].as_str().unwrap()
                )
            })
            .collect()
    }

    /// Asserts that nothing is installed and no staging area is left.
    fn assert_nothing_installed(&self) {
        assert!(self.installed().is_empty());
        let registry = self.path("registry");
        let left: Vec<String> = std::fs::read_dir(&registry)
            .map(|entries| {
                entries
                    .filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n != ".trusted-keys" && n != ".index-sequences.json")
                    .collect()
            })
            .unwrap_or_default();
        assert!(left.is_empty(), "left in the registry: {left:?}");
    }
}

/// A publisher: keys and packages of both versions of the fixture.
struct Publisher {
    dir: tempfile::TempDir,
}

impl Publisher {
    fn new() -> Publisher {
        Publisher {
            dir: tempfile::tempdir().unwrap(),
        }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn host(&self, args: &[&str]) -> String {
        let out = output(command_in(&self.path("no-plugins"), args));
        assert!(out.success, "opof-host {args:?} failed:\n{}", out.stderr);
        out.stdout
    }

    /// Makes the key NAME.key / NAME.pub.
    fn keygen(&self, name: &str) -> (PathBuf, PathBuf) {
        self.host(&["plugin", "keygen", name, "--out", arg(self.dir.path())]);
        (
            self.path(&format!("{name}.key")),
            self.path(&format!("{name}.pub")),
        )
    }

    /// Packs version `v` (1 or 2) of the fixture.
    fn pack(&self, v: u32) -> PathBuf {
        let out = self.path(&format!("packages-v{v}"));
        let library = library(&format!("fixture_versioned_v{v}"));
        let packed = self.host(&["plugin", "pack", arg(&library), "--out", arg(&out)]);
        PathBuf::from(packed.trim())
    }

    fn publish(&self, index: &Path, package: &Path, key: Option<&Path>) -> String {
        let mut args = vec!["plugin", "publish", arg(package), "--index", arg(index)];
        if let Some(key) = key {
            args.extend(["--key", arg(key)]);
        }
        self.host(&args)
    }
}

/// The index document of `dir`.
fn index_json(dir: &Path) -> serde_json::Value {
    support::json(&dir.join("index.json"))
}

fn write_index(dir: &Path, index: &serde_json::Value) {
    std::fs::write(
        dir.join("index.json"),
        serde_json::to_vec_pretty(index).unwrap(),
    )
    .unwrap();
}

/// The same package's entries gzipped again at another level: other bytes, same
/// contents.
fn recompressed(package: &Path, out: &Path) {
    let mut input = tar::Archive::new(flate2::read::GzDecoder::new(
        std::fs::File::open(package).unwrap(),
    ));
    let file = std::fs::File::create(out).unwrap();
    let mut tar = tar::Builder::new(flate2::write::GzEncoder::new(
        file,
        flate2::Compression::fast(),
    ));
    for entry in input.entries().unwrap() {
        let mut entry = entry.unwrap();
        let mut header = entry.header().clone();
        let path = entry.path().unwrap().into_owned();
        tar.append_data(&mut header, path, &mut entry).unwrap();
    }
    tar.into_inner().unwrap().finish().unwrap().flush().unwrap();
}

#[test]
fn publish_search_install_by_name_and_pin_then_upgrade() {
    let publisher = Publisher::new();
    let index = publisher.path("index");
    let (key, public) = publisher.keygen("lab");
    let (v1, v2) = (publisher.pack(1), publisher.pack(2));
    let said = publisher.publish(&index, &v1, Some(&key));
    assert!(
        said.starts_with("published opof-fixture-versioned@1.0.0"),
        "{said}"
    );
    assert!(said.contains("signed by"), "{said}");
    publisher.publish(&index, &v2, Some(&key));
    // Publishing the same package again changes nothing; the same version with other
    // bytes is refused.
    let again = publisher.publish(&index, &v1, Some(&key));
    assert!(again.starts_with("already published:"), "{again}");
    let other = publisher.path("other.tar.gz");
    recompressed(&v1, &other);
    let out = output(command_in(
        &publisher.path("no-plugins"),
        &["plugin", "publish", arg(&other), "--index", arg(&index)],
    ));
    let line = one_error_line(&[], out);
    assert!(
        line.contains("is published already with other contents"),
        "{line}"
    );
    assert_eq!(index_json(&index)["releases"].as_array().unwrap().len(), 2);

    let server = Server::start(&index);
    let url = server.url();
    let user = User::new();
    let found = user.ok(&["plugin", "search", "versioned", "--index", &url]);
    assert!(found.contains("opof-fixture-versioned@1.1.0"), "{found}");
    assert!(found.contains("opof-fixture-versioned@1.0.0"), "{found}");
    let found = user.ok(&["plugin", "search", "no-such-thing", "--index", &url]);
    assert!(found.contains("no plugin matches"), "{found}");

    // Signed by a key this user does not trust yet.
    let line = user.fails(&[
        "plugin",
        "install",
        "fixture-versioned@1.0",
        "--index",
        &url,
    ]);
    assert!(line.contains("keys you do not trust"), "{line}");
    user.assert_nothing_installed();
    let trusted = user.ok(&["plugin", "trust", arg(&public)]);
    assert!(trusted.starts_with("trusted "), "{trusted}");

    // By pin, then an upgrade to the newest, then by name when it is installed already.
    let said = user.ok(&[
        "plugin",
        "install",
        "fixture-versioned@1.0",
        "--index",
        &url,
    ]);
    assert!(
        said.starts_with("installed opof-fixture-versioned@1.0.0"),
        "{said}"
    );
    assert_eq!(user.installed(), ["opof-fixture-versioned@1.0.0"]);
    // A test fixture is listed with --all only.
    let listed = user.ok(&["list", "--all"]);
    assert!(listed.contains("version 1.0.0"), "{listed}");
    let updated = user.ok(&["plugin", "update", "--index", &url]);
    assert!(
        updated.contains("opof-fixture-versioned@1.0.0: updated to opof-fixture-versioned@1.1.0"),
        "{updated}"
    );
    let listed = user.ok(&["list", "--all"]);
    assert!(listed.contains("version 1.1.0"), "{listed}");
    let updated = user.ok(&["plugin", "update", "--index", &url]);
    assert!(updated.contains("up to date"), "{updated}");
    let said = user.ok(&[
        "plugin",
        "install",
        "opof-fixture-versioned",
        "--index",
        &url,
    ]);
    assert!(said.contains("installed already"), "{said}");

    // Both versions run, the newest by default and the other by pin, with the
    // index gone: installed plugins need no index.
    server.stop();
    let line = user.fails(&["plugin", "search", "--index", &url]);
    assert!(
        line.contains("cannot reach") && line.contains("installed plugins keep working"),
        "{line}"
    );
    let probe = user.ok(&["probe", "--domain", "Versioned[]", "--calls", "20"]);
    assert!(probe.contains("Versioned[]"), "{probe}");
    user.ok(&[
        "probe",
        "--domain",
        "fixture-versioned@1.0:Versioned[]",
        "--calls",
        "20",
    ]);
}

#[test]
fn the_index_comes_from_the_environment_or_the_configuration_file() {
    let publisher = Publisher::new();
    let index = publisher.path("index");
    publisher.publish(&index, &publisher.pack(1), None);
    let user = User::new();
    let line = user.fails(&["plugin", "search"]);
    assert!(line.contains("no plugin index is set"), "{line}");
    let by_env = user.run_with(&["plugin", "search"], &[("OPOF_INDEX", &index)]);
    assert!(
        by_env.success && by_env.stdout.contains("@1.0.0"),
        "{}",
        by_env.stderr
    );
    let config = serde_json::json!({ "index": format!("file://{}", index.display()) });
    std::fs::write(user.path("config.json"), config.to_string()).unwrap();
    let found = user.ok(&["plugin", "search"]);
    assert!(found.contains("@1.0.0"), "{found}");
    // Unsigned: refused, unless the user says so.
    let line = user.fails(&["plugin", "install", "fixture-versioned"]);
    assert!(line.contains("is not signed"), "{line}");
    user.assert_nothing_installed();
    user.ok(&["plugin", "install", "fixture-versioned", "--allow-unsigned"]);
    assert_eq!(user.installed(), ["opof-fixture-versioned@1.0.0"]);
}

/// An index with v1 signed by a trusted key, served over HTTP, and a user who trusts
/// it; `edit` changes the index directory before the server starts.
fn served(edit: impl FnOnce(&Path)) -> (Publisher, Server, User) {
    let publisher = Publisher::new();
    let index = publisher.path("index");
    let (key, public) = publisher.keygen("lab");
    publisher.publish(&index, &publisher.pack(1), Some(&key));
    edit(&index);
    let server = Server::start(&index);
    let user = User::new();
    user.ok(&["plugin", "trust", arg(&public)]);
    (publisher, server, user)
}

fn package_file(index: &Path) -> PathBuf {
    let file = index_json(index)["releases"][0]["file"]
        .as_str()
        .unwrap()
        .to_string();
    index.join(file)
}

#[test]
fn an_index_rolled_back_to_an_older_copy_is_refused() {
    let (publisher, server, user) = served(|_| {});
    let index = publisher.path("index");
    let first = std::fs::read(index.join("index.json")).unwrap();
    assert_eq!(index_json(&index)["sequence"], 1);
    user.ok(&[
        "plugin",
        "install",
        "fixture-versioned",
        "--index",
        &server.url(),
    ]);
    publisher.publish(&index, &publisher.pack(2), Some(&publisher.path("lab.key")));
    assert_eq!(index_json(&index)["sequence"], 2);
    user.ok(&["plugin", "update", "--index", &server.url()]);
    let mut installed = user.installed();
    installed.sort();
    assert_eq!(
        installed,
        [
            "opof-fixture-versioned@1.0.0",
            "opof-fixture-versioned@1.1.0"
        ]
    );
    // A mirror serves the first copy again: it hides nothing from this registry.
    std::fs::write(index.join("index.json"), first).unwrap();
    let line = user.fails(&["plugin", "update", "--index", &server.url()]);
    assert!(
        line.contains(
            "is at sequence 1, older than the sequence 2 this registry read from it before"
        ),
        "{line}"
    );
}

#[test]
fn a_tampered_package_is_refused() {
    let (_publisher, server, user) = served(|index| {
        // Other contents at the same path: the bytes no longer match the index.
        let file = package_file(index);
        let mut bytes = std::fs::read(&file).unwrap();
        let middle = bytes.len() / 2;
        bytes[middle] ^= 0xff;
        std::fs::write(&file, bytes).unwrap();
    });
    let line = user.fails(&[
        "plugin",
        "install",
        "fixture-versioned",
        "--index",
        &server.url(),
    ]);
    assert!(
        line.contains("the package or the index was changed"),
        "{line}"
    );
    user.assert_nothing_installed();
}

#[test]
fn a_forged_signature_and_a_lying_checksum_are_refused() {
    let (publisher, server, user) = served(|_| {});
    let index = publisher.path("index");
    // The checksum changed in the index: the signature covers it, so it no longer verifies.
    let mut document = index_json(&index);
    let sha = document["releases"][0]["sha256"]
        .as_str()
        .unwrap()
        .to_string();
    let lie = format!(
        "{}{}",
        &sha[..63],
        if sha.ends_with('0') { '1' } else { '0' }
    );
    document["releases"][0]["sha256"] = lie.clone().into();
    write_index(&index, &document);
    let url = server.url();
    // The index's own signature, by the trusted key, covers its releases.
    let line = user.fails(&["plugin", "install", "fixture-versioned", "--index", &url]);
    assert!(
        line.contains("the index was changed after signing"),
        "{line}"
    );
    // Without it, the release's signature is what refuses the lie.
    document["signatures"] = serde_json::json!([]);
    write_index(&index, &document);
    let line = user.fails(&["plugin", "install", "fixture-versioned", "--index", &url]);
    assert!(line.contains("does not match this package"), "{line}");
    // With no signature and --allow-unsigned, the download itself is checked.
    document["releases"][0]["signatures"] = serde_json::json!([]);
    write_index(&index, &document);
    let line = user.fails(&[
        "plugin",
        "install",
        "fixture-versioned",
        "--index",
        &url,
        "--allow-unsigned",
    ]);
    assert!(line.contains("the index says"), "{line}");
    // A signature by the trusted key over another statement.
    let (other_key, _) = publisher.keygen("other");
    let other_index = publisher.path("other-index");
    publisher.publish(&other_index, &publisher.pack(2), Some(&other_key));
    let trusted = user.ok(&["plugin", "trust"]);
    let trusted_id = trusted.split_whitespace().next().unwrap().to_string();
    document["releases"][0]["sha256"] = sha.into();
    document["releases"][0]["signatures"] = serde_json::json!([{
        "key_id": trusted_id,
        "signer": "lab",
        "signature": index_json(&other_index)["releases"][0]["signatures"][0]["signature"],
    }]);
    write_index(&index, &document);
    let line = user.fails(&[
        "plugin",
        "install",
        "fixture-versioned",
        "--index",
        &url,
        "--allow-unsigned",
    ]);
    assert!(line.contains("does not match this package"), "{line}");
    user.assert_nothing_installed();
}

#[test]
fn a_truncated_download_and_a_server_that_goes_away_resume_later() {
    let (publisher, server, user) = served(|_| {});
    let url = server.url();
    let size = std::fs::metadata(package_file(&publisher.path("index")))
        .unwrap()
        .len();
    server.cut_after(size / 3);
    let line = user.fails(&["plugin", "install", "fixture-versioned", "--index", &url]);
    assert!(line.contains("run the command again to resume"), "{line}");
    user.assert_nothing_installed();
    // The server goes away with the download a third of the way: unreachable now,
    // resumed from where it stopped when it is back.
    let address = server.address();
    server.stop();
    let line = user.fails(&["plugin", "install", "fixture-versioned", "--index", &url]);
    assert!(line.contains("cannot reach"), "{line}");
    user.assert_nothing_installed();
    let partial: Vec<u64> = std::fs::read_dir(user.path("cache"))
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .collect();
    assert_eq!(partial, [size / 3], "one partial download, of a third");
    let server = Server::start_at(&publisher.path("index"), address);
    let said = user.ok(&[
        "plugin",
        "install",
        "fixture-versioned",
        "--index",
        &server.url(),
    ]);
    assert!(
        said.starts_with("installed opof-fixture-versioned@1.0.0"),
        "{said}"
    );
    user.ok(&["probe", "--domain", "Versioned[]", "--calls", "10"]);
}
