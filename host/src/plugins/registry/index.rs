//! A plugin index: the static files any web server, object store or shared directory
//! can serve, from which users install plugins by name and version.
//!
//! ```text
//! INDEX/index.json                        the index document
//! INDEX/packages/NAME-VERSION-TARGET.tar.gz   the packages, as opof-host plugin pack makes them
//! ```
//!
//! `index.json` lists every release: the package's file, size and SHA-256, its whole
//! package manifest (plugin, version, SDK version, target, domains and algorithms) and
//! the publishers' signatures. `opof-host plugin publish` writes an index directory;
//! `plugin search | install | update` read one over HTTP(S) or from a path.

use std::path::{Path, PathBuf};

use opof_sdk::{abi::SDK_VERSION, Error, Result};
use semver::Version;
use serde::{Deserialize, Serialize};

use super::{
    fetch::{Expected, Location},
    names_plugin, package,
    package::{sdk_compatible, PackageManifest, HOST_TARGET},
    signing::{statement, PackageSignature, SecretKey},
    version_matches,
};

/// The index document's file name.
pub const INDEX_FILE: &str = "index.json";

/// The folder of an index that holds its packages.
const PACKAGES_DIR: &str = "packages";

/// The index format this host reads and writes.
const FORMAT: u32 = 1;

/// The largest index document read (about 20,000 releases).
const MAX_INDEX_BYTES: u64 = 64 << 20;

/// The environment variable naming the index.
pub const INDEX_VAR: &str = "OPOF_INDEX";

/// The environment variable naming the configuration file.
pub const CONFIG_VAR: &str = "OPOF_CONFIG";

/// The index document.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Index {
    /// The index format.
    pub format: u32,
    /// Raised by every publish that changes the index (see [`super::freshness`]).
    #[serde(default)]
    pub sequence: u64,
    /// Every release, in the order published.
    pub releases: Vec<Release>,
    /// The last publisher's signature of [`Index::statement`], if it signed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub signatures: Vec<PackageSignature>,
}

/// One published package.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Release {
    /// The package's path below the index, `/`-separated.
    pub file: String,
    /// The package's size in bytes.
    pub size: u64,
    /// The package's SHA-256, in lowercase hex.
    pub sha256: String,
    /// The manifest inside the package.
    pub manifest: PackageManifest,
    /// The publishers' signatures of [`Release::statement`].
    #[serde(default)]
    pub signatures: Vec<PackageSignature>,
}

impl Release {
    /// `name@version`.
    pub fn label(&self) -> String {
        let plugin = &self.manifest.plugin;
        format!("{}@{}", plugin.plugin, plugin.version)
    }

    /// What its publishers sign.
    pub fn statement(&self) -> String {
        let m = &self.manifest;
        statement(&m.plugin.plugin, &m.plugin.version, &m.target, &self.sha256)
    }

    /// Whether this host can install it: its target, and an SDK of the same
    /// compatibility range.
    pub fn fits_host(&self) -> bool {
        self.manifest.target == HOST_TARGET
            && sdk_compatible(&self.manifest.plugin.sdk_version, SDK_VERSION)
    }

    /// What the downloaded file must be.
    pub fn expected(&self) -> Expected<'_> {
        Expected {
            file: &self.file,
            size: self.size,
            sha256: &self.sha256,
        }
    }

    /// Its version, if it is a semantic version.
    pub fn version(&self) -> Option<Version> {
        Version::parse(&self.manifest.plugin.version).ok()
    }

    /// Whether `text` (lowercase) occurs in its name, or in the name or description of
    /// a domain or algorithm it provides.
    fn mentions(&self, text: &str) -> bool {
        let plugin = &self.manifest.plugin;
        let found = |s: &str| s.to_lowercase().contains(text);
        found(&plugin.plugin)
            || (plugin.domains.iter().chain(&plugin.algorithms))
                .any(|e| found(&e.signature.name) || found(&e.signature.doc))
    }
}

/// Where the index is: `--index`, else `OPOF_INDEX`, else `"index"` in the
/// configuration file (`OPOF_CONFIG`, or `opof-rs/config.json` in the user's
/// configuration directory).
pub fn locate(flag: Option<&str>) -> Result<Location> {
    if let Some(text) = flag {
        return Ok(Location::parse(text));
    }
    if let Some(text) = std::env::var(INDEX_VAR).ok().filter(|t| !t.is_empty()) {
        return Ok(Location::parse(&text));
    }
    let config = std::env::var_os(CONFIG_VAR)
        .filter(|c| !c.is_empty())
        .map(PathBuf::from)
        .or_else(|| dirs::config_dir().map(|d| d.join("opof-rs").join("config.json")));
    let shown = config
        .as_ref()
        .map_or("the configuration file".into(), |c| c.display().to_string());
    if let Some(text) = config
        .as_deref()
        .and_then(|c| std::fs::read_to_string(c).ok())
    {
        #[derive(Deserialize)]
        struct Config {
            index: Option<String>,
        }
        let parsed: Config = serde_json::from_str(&text).map_err(|e| {
            Error::new(format!(
                "{shown} is not valid JSON ({e}): write it as {{\"index\": \"URL\"}}"
            ))
        })?;
        if let Some(index) = parsed.index {
            return Ok(Location::parse(&index));
        }
    }
    Err(Error::new(format!(
        "no plugin index is set: pass --index URL, set {INDEX_VAR}, or write {{\"index\": \"URL\"}} to {shown}"
    )))
}

/// Refuses a path in an index that is not a plain relative path below it.
fn check_file(file: &str) -> Result<()> {
    let fine = !file.is_empty()
        && file.split('/').all(|part| {
            !part.is_empty()
                && part != "."
                && part != ".."
                && part
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_.+".contains(c))
        });
    match fine {
        true => Ok(()),
        false => Err(Error::new(format!(
            "the index names a package file '{file}' outside it: the index is not valid, ask its maintainer to publish again"
        ))),
    }
}

impl Index {
    /// Reads the index at `location`; an index directory with no document yet is empty.
    pub fn fetch(location: &Location) -> Result<Index> {
        let shown = location.show(INDEX_FILE);
        let Some(bytes) = location.read(INDEX_FILE, MAX_INDEX_BYTES)? else {
            return match location {
                Location::Dir(_) => Ok(Index::empty()),
                Location::Http(_) => Err(Error::new(format!(
                    "{shown} does not exist: check the index address (--index or {INDEX_VAR})"
                ))),
            };
        };
        Index::parse(&bytes, &shown)
    }

    /// Reads an index document's bytes; `shown` names where they came from.
    pub fn parse(bytes: &[u8], shown: &str) -> Result<Index> {
        let index: Index = serde_json::from_slice(bytes).map_err(|e| {
            Error::new(format!(
                "{shown} is not an opof plugin index ({e}): check the index address"
            ))
        })?;
        if index.format != FORMAT {
            return Err(Error::new(format!(
                "{shown} has index format {}, this host reads format {FORMAT}: use an opof-host of the index's version",
                index.format
            )));
        }
        for release in &index.releases {
            check_file(&release.file)?;
        }
        Ok(index)
    }

    fn empty() -> Index {
        Index {
            format: FORMAT,
            ..Index::default()
        }
    }

    /// What a publisher signs for the whole index: its sequence and its releases.
    pub fn statement(&self) -> String {
        let releases = serde_json::to_vec(&self.releases).expect("plain data");
        super::signing::index_statement(self.sequence, &package::sha256_hex(&releases))
    }

    /// The releases of plugin `name` (with or without its `opof-` prefix).
    fn of<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Release> + 'a {
        (self.releases.iter()).filter(move |r| names_plugin(name, &r.manifest.plugin.plugin))
    }

    /// The newest release of plugin `name` this host can install, matching `pin` if
    /// given.
    pub fn choose<'a>(&'a self, name: &'a str, pin: Option<&str>) -> Result<&'a Release> {
        let matching: Vec<&Release> = self
            .of(name)
            .filter(|r| pin.is_none_or(|p| version_matches(p, &r.manifest.plugin.version)))
            .collect();
        if let Some(best) = (matching.iter().filter(|r| r.fits_host())).max_by_key(|r| r.version())
        {
            return Ok(best);
        }
        let shown = pin.map_or(name.to_string(), |p| format!("{name}@{p}"));
        let all: Vec<&Release> = self.of(name).collect();
        Err(Error::new(match (all.is_empty(), matching.is_empty()) {
            (true, _) => format!(
                "the index has no plugin {name}: see opof-host plugin search for what it has"
            ),
            (false, true) => format!(
                "the index has no version of {shown}; it has {}",
                labels(&all)
            ),
            (false, false) => format!(
                "the index has {shown} only for other hosts ({}); this host is {HOST_TARGET} with opof-sdk {SDK_VERSION}",
                matching
                    .iter()
                    .map(|r| format!(
                        "{} for {} with sdk {}",
                        r.label(),
                        r.manifest.target,
                        r.manifest.plugin.sdk_version
                    ))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }))
    }

    /// The releases that mention `text` (every release when it is empty).
    pub fn search(&self, text: &str) -> Vec<&Release> {
        let text = text.to_lowercase();
        self.releases.iter().filter(|r| r.mentions(&text)).collect()
    }
}

fn labels(releases: &[&Release]) -> String {
    releases
        .iter()
        .map(|r| format!("{} ({})", r.label(), r.manifest.target))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What [`publish`] did.
#[derive(Debug, PartialEq, Eq)]
pub enum Published {
    /// A new release.
    Added,
    /// The same package was published already; signatures new to it were added.
    Signed,
    /// The same package, with the same signatures, was published already.
    Unchanged,
}

/// Publishes the package at `archive` into the index directory `dir` (created if
/// needed), signed with `key` if given. The package is checked as `install` reads it
/// (entries, format, checksum; any target or SDK). A version already published for the
/// same target with other contents is refused. The package file is copied first and
/// the index document replaced atomically, under a lock, so readers never see a
/// release whose file is missing, and concurrent publishers do not lose releases.
pub fn publish(
    dir: &Path,
    archive: &Path,
    key: Option<&SecretKey>,
) -> Result<(Release, Published)> {
    let package = package::open(archive)?;
    package::check_names(&package.manifest.plugin, archive)?;
    let bytes = std::fs::read(archive)
        .map_err(|e| Error::new(format!("cannot read {}: {e}", archive.display())))?;
    let file = format!(
        "{PACKAGES_DIR}/{}",
        package::archive_name(&package.manifest)
    );
    let mut release = Release {
        file,
        size: bytes.len() as u64,
        sha256: package::sha256_hex(&bytes),
        manifest: package.manifest,
        signatures: Vec::new(),
    };
    if let Some(key) = key {
        release.signatures.push(key.sign(&release.statement()));
    }
    let io = |what: &str, path: &Path, e: std::io::Error| {
        Error::new(format!("cannot {what} {}: {e}", path.display()))
    };
    let packages = dir.join(PACKAGES_DIR);
    std::fs::create_dir_all(&packages).map_err(|e| io("create", &packages, e))?;
    let _lock = crate::file_lock::lock(&dir.join(".lock")).map_err(|e| io("lock", dir, e))?;
    let location = Location::Dir(dir.to_path_buf());
    let mut index = Index::fetch(&location)?;
    let same = |r: &Release| {
        r.manifest.plugin.plugin == release.manifest.plugin.plugin
            && r.manifest.plugin.version == release.manifest.plugin.version
            && r.manifest.target == release.manifest.target
    };
    let outcome = match index.releases.iter_mut().find(|r| same(r)) {
        Some(old) if old.sha256 != release.sha256 => {
            return Err(Error::new(format!(
                "{} for {} is published already with other contents (SHA-256 {}): publish a new version instead",
                release.label(),
                release.manifest.target,
                old.sha256
            )))
        }
        Some(old) => {
            let new: Vec<PackageSignature> = (release.signatures.iter())
                .filter(|s| !old.signatures.iter().any(|o| o.key_id == s.key_id))
                .cloned()
                .collect();
            let outcome = match new.is_empty() {
                true => Published::Unchanged,
                false => Published::Signed,
            };
            old.signatures.extend(new);
            release = old.clone();
            outcome
        }
        None => {
            index.releases.push(release.clone());
            Published::Added
        }
    };
    let target = dir.join(&release.file);
    if !target.is_file() || outcome == Published::Added {
        crate::run::dir::write_atomic(&target, &bytes)?;
    }
    if outcome != Published::Unchanged {
        index.sequence += 1;
        index.signatures = key
            .map(|k| k.sign(&index.statement()))
            .into_iter()
            .collect();
        let mut json = serde_json::to_vec_pretty(&index).expect("plain data");
        json.push(b'\n');
        let path = dir.join(INDEX_FILE);
        crate::run::dir::write_atomic(&path, &json)?;
    }
    Ok((release, outcome))
}

/// An index of one release, for tests.
#[cfg(test)]
pub fn publish_for_tests() -> Index {
    Index {
        format: FORMAT,
        releases: vec![tests::release("opof-x", "1.0.0", HOST_TARGET, SDK_VERSION)],
        ..Index::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn release(plugin: &str, version: &str, target: &str, sdk: &str) -> Release {
        Release {
            file: format!("packages/{plugin}-{version}.tar.gz"),
            size: 1,
            sha256: "00".into(),
            manifest: PackageManifest {
                format: 1,
                target: target.into(),
                library: "libopof_x.so".into(),
                sha256: String::new(),
                plugin: opof_sdk::Manifest {
                    plugin: plugin.into(),
                    version: version.into(),
                    sdk_version: sdk.into(),
                    domains: Vec::new(),
                    algorithms: Vec::new(),
                },
            },
            signatures: Vec::new(),
        }
    }

    #[test]
    fn the_newest_release_for_this_host_is_chosen() {
        let index = Index {
            format: FORMAT,
            releases: vec![
                release("opof-x", "0.9.0", HOST_TARGET, SDK_VERSION),
                release("opof-x", "0.10.0", HOST_TARGET, SDK_VERSION),
                release(
                    "opof-x",
                    "0.11.0",
                    "riscv64gc-unknown-linux-gnu",
                    SDK_VERSION,
                ),
                release("opof-x", "0.12.0", HOST_TARGET, "99.0.0"),
                release("opof-y", "1.0.0", HOST_TARGET, SDK_VERSION),
            ],
            ..Index::default()
        };
        assert_eq!(index.choose("x", None).unwrap().label(), "opof-x@0.10.0");
        assert_eq!(
            index.choose("opof-x", Some("0.9")).unwrap().label(),
            "opof-x@0.9.0"
        );
        let message = index.choose("x", Some("0.11")).unwrap_err().to_string();
        assert!(message.contains("only for other hosts"), "{message}");
        let message = index.choose("x", Some("2")).unwrap_err().to_string();
        assert!(message.contains("no version of x@2"), "{message}");
        let message = index.choose("z", None).unwrap_err().to_string();
        assert!(message.contains("no plugin z"), "{message}");
        assert_eq!(index.search("Y").len(), 1);
        assert_eq!(index.search("").len(), 5);
    }

    #[test]
    fn files_outside_the_index_are_refused() {
        for bad in [
            "../x.tar.gz",
            "/etc/passwd",
            "a//b",
            "packages/./x",
            "",
            "a\\b",
        ] {
            assert!(check_file(bad).is_err(), "{bad}");
        }
        assert!(check_file("packages/opof-x-0.1.0-x86_64-unknown-linux-gnu.tar.gz").is_ok());
    }
}
