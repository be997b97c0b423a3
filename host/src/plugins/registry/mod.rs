//! The packaged plugin registry: a directory of installed plugin packages,
//! `REGISTRY/PLUGIN/VERSION/{opof-package.json, library}`.
//!
//! It lives in the user's data directory (`~/.local/share/opof-rs/registry` on Linux),
//! or where `--registry DIR` or `OPOF_REGISTRY` say. Discovery loads the newest version
//! of every installed plugin; `NAME@VERSION:Spec` pins another.

pub mod fetch;
pub mod freshness;
pub mod index;
pub mod package;
pub mod signing;

use std::path::{Path, PathBuf};

use opof_sdk::{abi::PluginLibrary, Error, Result};
use semver::Version;

pub use package::{PackageManifest, HOST_TARGET};

/// The environment variable naming the registry directory.
pub const REGISTRY_VAR: &str = "OPOF_REGISTRY";

/// The start of the name of an install's staging directory, followed by the
/// installing process's id.
const STAGING_PREFIX: &str = ".staging-";

/// A registry directory.
#[derive(Clone, Debug)]
pub struct Registry {
    dir: PathBuf,
}

/// One installed plugin version.
#[derive(Clone, Debug)]
pub struct Installed {
    /// Its package manifest.
    pub manifest: PackageManifest,
    /// Its directory in the registry.
    pub dir: PathBuf,
}

impl Installed {
    /// The installed library.
    pub fn library(&self) -> PathBuf {
        self.dir.join(&self.manifest.library)
    }

    /// `name@version`.
    pub fn label(&self) -> String {
        format!(
            "{}@{}",
            self.manifest.plugin.plugin, self.manifest.plugin.version
        )
    }

    /// Checks that the installed library still has the SHA-256 its package recorded.
    pub fn verify(&self) -> Result<()> {
        let path = self.library();
        let bytes = std::fs::read(&path)
            .map_err(|e| Error::new(format!("cannot read {}: {e}", path.display())))?;
        let actual = package::sha256_hex(&bytes);
        if actual != self.manifest.sha256 {
            return Err(Error::new(format!(
                "{} differs from what was installed (SHA-256 {actual}, the package recorded {}): reinstall {} with opof-host plugin install --force",
                path.display(),
                self.manifest.sha256,
                self.label()
            )));
        }
        Ok(())
    }

    fn version(&self) -> Option<Version> {
        Version::parse(&self.manifest.plugin.version).ok()
    }
}

/// Whether `name` names the plugin `plugin`: exactly, or without its `opof-` prefix
/// (`grid2d` for `opof-grid2d`).
pub fn names_plugin(name: &str, plugin: &str) -> bool {
    plugin == name || plugin.strip_prefix("opof-") == Some(name)
}

/// Whether `version` matches the pin `pin`: equal, or `pin` is a prefix of whole
/// components (`0.1` matches `0.1.0` and `0.1.7`, not `0.10.0`).
pub fn version_matches(pin: &str, version: &str) -> bool {
    let pin: Vec<&str> = pin.split('.').collect();
    let version: Vec<&str> = version.split(['.', '-', '+']).collect();
    pin.len() <= version.len() && pin.iter().zip(&version).all(|(a, b)| a == b)
}

/// Splits a `NAME@VERSION` pin (what precedes `:Spec`), if `text` is one.
pub fn parse_pin(text: &str) -> Option<(&str, &str)> {
    let (name, version) = text.split_once('@')?;
    let name_ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    let version_ok = !version.is_empty()
        && version
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || ".-+".contains(c));
    (name_ok && version_ok).then_some((name, version))
}

impl Registry {
    /// The registry at `dir`.
    pub fn at(dir: impl Into<PathBuf>) -> Registry {
        Registry { dir: dir.into() }
    }

    /// The registry named by `--registry`, else `OPOF_REGISTRY`, else the user's data
    /// directory; `None` only when there is no data directory either.
    pub fn locate(flag: Option<&Path>) -> Option<Registry> {
        if let Some(dir) = flag {
            return Some(Registry::at(dir));
        }
        if let Some(dir) = std::env::var_os(REGISTRY_VAR).filter(|d| !d.is_empty()) {
            return Some(Registry::at(PathBuf::from(dir)));
        }
        dirs::data_dir().map(|d| Registry::at(d.join("opof-rs").join("registry")))
    }

    /// The registry directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Every installed plugin version, by name and then newest first, and the entries
    /// whose manifest could not be read.
    pub fn installed(&self) -> (Vec<Installed>, Vec<(PathBuf, Error)>) {
        let mut found = Vec::new();
        let mut broken = Vec::new();
        for plugin_dir in sorted_dirs(&self.dir) {
            for dir in sorted_dirs(&plugin_dir) {
                let file = dir.join(package::MANIFEST_FILE);
                let read = std::fs::read(&file)
                    .map_err(|e| e.to_string())
                    .and_then(|b| serde_json::from_slice(&b).map_err(|e| e.to_string()));
                match read {
                    Ok(manifest) => found.push(Installed { manifest, dir }),
                    Err(e) => broken.push((
                        dir,
                        Error::new(format!(
                            "unreadable {} ({e}): remove it with opof-host plugin remove and install again",
                            file.display()
                        )),
                    )),
                }
            }
        }
        found.sort_by(|a, b| {
            (a.manifest.plugin.plugin.as_str())
                .cmp(&b.manifest.plugin.plugin)
                .then_with(|| b.version().cmp(&a.version()))
        });
        (found, broken)
    }

    /// The newest installed version of every plugin.
    pub fn newest(&self) -> Vec<Installed> {
        let mut newest: Vec<Installed> = Vec::new();
        for installed in self.installed().0 {
            let seen = newest
                .last()
                .is_some_and(|n| n.manifest.plugin.plugin == installed.manifest.plugin.plugin);
            if !seen {
                newest.push(installed);
            }
        }
        newest
    }

    /// The newest installed version of plugin `name` that matches `pin`.
    pub fn find(&self, name: &str, pin: &str) -> Result<Installed> {
        let (installed, _) = self.installed();
        let candidates: Vec<&Installed> = installed
            .iter()
            .filter(|i| names_plugin(name, &i.manifest.plugin.plugin))
            .collect();
        if let Some(found) = candidates
            .iter()
            .find(|i| version_matches(pin, &i.manifest.plugin.version))
        {
            return Ok((*found).clone());
        }
        let have = match candidates.is_empty() {
            true => "none is installed".to_string(),
            false => format!(
                "installed: {}",
                candidates
                    .iter()
                    .map(|i| i.label())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        Err(Error::new(format!(
            "no plugin {name}@{pin} in the registry {} ({have}): install it with opof-host plugin install ARCHIVE",
            self.dir.display()
        )))
    }

    /// Installs the package at `archive`: checks it (see [`package::read`]), loads its
    /// library from a staging directory to check the ABI, then moves it in place.
    /// An installed version is replaced only with `force`.
    pub fn install(&self, archive: &Path, force: bool) -> Result<Installed> {
        let package = package::read(archive)?;
        let manifest = package.manifest;
        package::check_names(&manifest.plugin, archive)?;
        let name = &manifest.plugin.plugin;
        let version = &manifest.plugin.version;
        let target = self.dir.join(name).join(version);
        if target.exists() && !force {
            return Err(Error::new(format!(
                "{name}@{version} is already installed in {}: remove it first or pass --force",
                self.dir.display()
            )));
        }
        let io = |what: &str, path: &Path, e: std::io::Error| {
            Error::new(format!("cannot {what} {}: {e}", path.display()))
        };
        self.remove_abandoned_staging();
        let staging = self.dir.join(format!(
            "{STAGING_PREFIX}{}-{name}-{version}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir_all(&staging).map_err(|e| io("create", &staging, e))?;
        let result = (|| {
            let library = staging.join(&manifest.library);
            std::fs::write(&library, &package.library).map_err(|e| io("write", &library, e))?;
            let manifest_file = staging.join(package::MANIFEST_FILE);
            let json = serde_json::to_vec_pretty(&manifest).expect("plain data");
            std::fs::write(&manifest_file, json).map_err(|e| io("write", &manifest_file, e))?;
            let loaded = PluginLibrary::open(&library)?;
            if loaded.manifest() != &manifest.plugin {
                return Err(Error::new(format!(
                    "{}: the library's own manifest ({} {}) differs from the package's: pack it again",
                    archive.display(),
                    loaded.manifest().plugin,
                    loaded.manifest().version
                )));
            }
            let parent = target.parent().expect("target has a parent");
            std::fs::create_dir_all(parent).map_err(|e| io("create", parent, e))?;
            if !target.exists() {
                return std::fs::rename(&staging, &target)
                    .map_err(|e| io("install into", &target, e));
            }
            // Replacing: the old version moves aside and is deleted only once the new
            // one is in place, so that a failure leaves one of them installed.
            let old = self.dir.join(format!(
                "{STAGING_PREFIX}{}-{name}-{version}-replaced",
                std::process::id()
            ));
            std::fs::rename(&target, &old).map_err(|e| io("replace", &target, e))?;
            if let Err(e) = std::fs::rename(&staging, &target) {
                let _ = std::fs::rename(&old, &target);
                return Err(io("install into", &target, e));
            }
            let _ = std::fs::remove_dir_all(&old);
            Ok(())
        })();
        if result.is_err() {
            let _ = std::fs::remove_dir_all(&staging);
        }
        result?;
        Ok(Installed {
            manifest,
            dir: target,
        })
    }

    /// Deletes the staging directories that installs of processes no longer running
    /// left behind (a process killed while it installed).
    fn remove_abandoned_staging(&self) {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return;
        };
        for entry in entries.filter_map(|e| e.ok()) {
            let name = entry.file_name();
            let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(STAGING_PREFIX)) else {
                continue;
            };
            let owner = rest.split('-').next().and_then(|p| p.parse::<u32>().ok());
            // Where /proc cannot tell, every staging directory is taken to be in use.
            let alive = !cfg!(target_os = "linux")
                || owner.is_some_and(|pid| Path::new(&format!("/proc/{pid}")).exists());
            if !alive {
                let _ = std::fs::remove_dir_all(entry.path());
            }
        }
    }

    /// Removes plugin `name`, every version or the ones matching `pin`; returns what
    /// was removed.
    pub fn remove(&self, name: &str, pin: Option<&str>) -> Result<Vec<Installed>> {
        let (installed, _) = self.installed();
        let chosen: Vec<Installed> = installed
            .into_iter()
            .filter(|i| names_plugin(name, &i.manifest.plugin.plugin))
            .filter(|i| pin.is_none_or(|p| version_matches(p, &i.manifest.plugin.version)))
            .collect();
        if chosen.is_empty() {
            let shown = pin.map_or(name.to_string(), |p| format!("{name}@{p}"));
            return Err(Error::new(format!(
                "no plugin {shown} is installed in {} (see opof-host plugin list)",
                self.dir.display()
            )));
        }
        for installed in &chosen {
            std::fs::remove_dir_all(&installed.dir).map_err(|e| {
                Error::new(format!("cannot remove {}: {e}", installed.dir.display()))
            })?;
            if let Some(parent) = installed.dir.parent() {
                // The plugin's folder goes with its last version; a non-empty one stays.
                let _ = std::fs::remove_dir(parent);
            }
        }
        Ok(chosen)
    }
}

/// The subdirectories of `dir`, sorted, skipping hidden ones (staging areas).
fn sorted_dirs(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut dirs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| !n.starts_with('.'))
        })
        .collect();
    dirs.sort();
    dirs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pins_and_names() {
        assert_eq!(parse_pin("grid2d@0.1"), Some(("grid2d", "0.1")));
        assert_eq!(
            parse_pin("opof-grid2d@1.2.3-rc.1"),
            Some(("opof-grid2d", "1.2.3-rc.1"))
        );
        assert_eq!(parse_pin("/tmp/x@1/lib.so"), None);
        assert_eq!(parse_pin("RandomWalk2D[5]"), None);
        assert!(names_plugin("grid2d", "opof-grid2d"));
        assert!(names_plugin("opof-grid2d", "opof-grid2d"));
        assert!(!names_plugin("grid", "opof-grid2d"));
        assert!(version_matches("0.1", "0.1.0"));
        assert!(version_matches("0.1.0", "0.1.0"));
        assert!(!version_matches("0.1", "0.10.0"));
        assert!(!version_matches("0.1.0.1", "0.1.0"));
    }

    #[test]
    fn an_empty_or_missing_registry_has_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let registry = Registry::at(dir.path().join("absent"));
        assert!(registry.installed().0.is_empty());
        let message = registry.find("grid2d", "0.1").unwrap_err().to_string();
        assert!(message.contains("none is installed"), "{message}");
        let message = registry.remove("grid2d", None).unwrap_err().to_string();
        assert!(
            message.contains("no plugin grid2d is installed"),
            "{message}"
        );
    }

    /// A registry entry with a manifest and no library: enough for ordering and lookup.
    fn fake(dir: &Path, plugin: &str, version: &str) {
        let entry = dir.join(plugin).join(version);
        std::fs::create_dir_all(&entry).unwrap();
        let manifest = PackageManifest {
            format: 1,
            target: HOST_TARGET.into(),
            library: "libopof_x.so".into(),
            sha256: String::new(),
            plugin: opof_sdk::Manifest {
                plugin: plugin.into(),
                version: version.into(),
                sdk_version: opof_sdk::abi::SDK_VERSION.into(),
                domains: Vec::new(),
                algorithms: Vec::new(),
            },
        };
        let json = serde_json::to_vec(&manifest).unwrap();
        std::fs::write(entry.join(package::MANIFEST_FILE), json).unwrap();
    }

    #[test]
    fn the_newest_version_wins_unless_pinned() {
        let dir = tempfile::tempdir().unwrap();
        for version in ["0.1.0", "0.2.0", "0.10.0", "0.1.7"] {
            fake(dir.path(), "opof-grid2d", version);
        }
        fake(dir.path(), "opof-pomdp", "1.0.0");
        let registry = Registry::at(dir.path());
        let newest: Vec<String> = registry.newest().iter().map(Installed::label).collect();
        assert_eq!(newest, ["opof-grid2d@0.10.0", "opof-pomdp@1.0.0"]);
        assert_eq!(
            registry.find("grid2d", "0.1").unwrap().label(),
            "opof-grid2d@0.1.7"
        );
        assert_eq!(
            registry.find("grid2d", "0.1.0").unwrap().label(),
            "opof-grid2d@0.1.0"
        );
        assert_eq!(
            registry.find("opof-grid2d", "0").unwrap().label(),
            "opof-grid2d@0.10.0"
        );
        let removed = registry.remove("grid2d", Some("0.1")).unwrap();
        assert_eq!(removed.len(), 2);
        let left: Vec<String> = registry
            .installed()
            .0
            .iter()
            .map(Installed::label)
            .collect();
        assert_eq!(
            left,
            [
                "opof-grid2d@0.10.0",
                "opof-grid2d@0.2.0",
                "opof-pomdp@1.0.0"
            ]
        );
    }

    #[test]
    fn broken_entries_are_reported_not_listed() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("opof-x/0.1.0")).unwrap();
        let (found, broken) = Registry::at(dir.path()).installed();
        assert!(found.is_empty());
        assert_eq!(broken.len(), 1);
        assert!(broken[0].1.to_string().contains("unreadable"));
    }
}
