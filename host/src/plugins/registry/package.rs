//! Plugin packages: one gzipped tarball holding a built plugin library and
//! `opof-package.json`, its manifest with the target triple and the library's SHA-256.
//!
//! A package is read whole into memory and checked before anything is written: its
//! entries (exactly the manifest and the library it names, no paths), the format, the
//! target, the SDK version and the checksum.

use std::{
    io::Read,
    path::{Path, PathBuf},
};

use flate2::{read::GzDecoder, write::GzEncoder, Compression};
use opof_sdk::{abi::PluginLibrary, abi::SDK_VERSION, Error, Manifest, Result};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The target triple this host was built for, and that the packages it installs must have.
pub const HOST_TARGET: &str = env!("OPOF_TARGET");

/// The name of the manifest inside a package.
pub const MANIFEST_FILE: &str = "opof-package.json";

/// The package format this host writes and reads.
const FORMAT: u32 = 1;

/// The largest library a package may hold. A package is checked in memory, so a small
/// archive that inflates to gigabytes must be refused while it is read; plugin
/// libraries link their large dependencies (libtorch) dynamically and stay far below.
pub const MAX_LIBRARY_BYTES: u64 = 256 << 20;

/// The largest manifest a package may hold.
pub const MAX_MANIFEST_BYTES: u64 = 1 << 20;

/// The most entries a package may hold (it needs two; more are refused anyway).
const MAX_ENTRIES: usize = 8;

/// What a package says about itself; also kept beside each installed library.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PackageManifest {
    /// The package format version.
    pub format: u32,
    /// The target triple the library was built for.
    pub target: String,
    /// The library's file name.
    pub library: String,
    /// The SHA-256 of the library, in lowercase hex.
    pub sha256: String,
    /// The plugin's own manifest: name, version, SDK version, domains, algorithms.
    #[serde(flatten)]
    pub plugin: Manifest,
}

/// A package read from an archive and checked: its manifest and the library's bytes.
pub struct Package {
    /// The manifest.
    pub manifest: PackageManifest,
    /// The library file's contents.
    pub library: Vec<u8>,
}

/// `bytes` in lowercase hex.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The SHA-256 of `bytes`, in lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// Whether a plugin built against SDK `plugin` can load in a host built with SDK `host`:
/// the same major version, and for 0.x the same minor version (Cargo's rule).
pub fn sdk_compatible(plugin: &str, host: &str) -> bool {
    match (semver::Version::parse(plugin), semver::Version::parse(host)) {
        (Ok(p), Ok(h)) if h.major == 0 => p.major == 0 && p.minor == h.minor,
        (Ok(p), Ok(h)) => p.major == h.major,
        _ => false,
    }
}

/// Refuses a plugin name or version that cannot be one component of a path (the
/// registry's directories and the archive's file name are made of them): only letters,
/// digits, `-`, `_`, `.` and `+`, not starting with a dot.
pub fn check_names(plugin: &Manifest, source: &Path) -> Result<()> {
    let valid = |s: &str| {
        !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.+".contains(c))
            && !s.starts_with('.')
    };
    if valid(&plugin.plugin) && valid(&plugin.version) {
        return Ok(());
    }
    Err(Error::new(format!(
        "{} names its plugin '{}' version '{}', which cannot be a registry entry: use letters, digits, '-', '_' and '.'",
        source.display(),
        plugin.plugin,
        plugin.version
    )))
}

/// The archive's file name: `NAME-VERSION-TARGET.tar.gz`.
pub fn archive_name(manifest: &PackageManifest) -> String {
    format!(
        "{}-{}-{}.tar.gz",
        manifest.plugin.plugin, manifest.plugin.version, manifest.target
    )
}

/// Packs the plugin library at `path` into an archive in `out_dir`; returns its path.
/// The library is loaded first, so only a working plugin of this SDK is packed.
pub fn pack(path: &Path, out_dir: &Path) -> Result<PathBuf> {
    let library = PluginLibrary::open(path)?;
    check_names(library.manifest(), path)?;
    let bytes = std::fs::read(path)
        .map_err(|e| Error::new(format!("cannot read {}: {e}", path.display())))?;
    if bytes.len() as u64 > MAX_LIBRARY_BYTES {
        return Err(Error::new(format!(
            "{} is larger than the {} MiB a package may hold: strip it (cargo's strip = true) or link large dependencies dynamically",
            path.display(),
            MAX_LIBRARY_BYTES >> 20
        )));
    }
    let file_name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| Error::new(format!("{} has no file name", path.display())))?
        .to_string();
    let manifest = PackageManifest {
        format: FORMAT,
        target: HOST_TARGET.to_string(),
        library: file_name.clone(),
        sha256: sha256_hex(&bytes),
        plugin: library.manifest().clone(),
    };
    let json = serde_json::to_vec_pretty(&manifest).expect("plain data");
    std::fs::create_dir_all(out_dir)
        .map_err(|e| Error::new(format!("cannot create {}: {e}", out_dir.display())))?;
    let archive = out_dir.join(archive_name(&manifest));
    let write = || -> std::io::Result<()> {
        let temp = archive.with_extension("partial");
        let file = std::fs::File::create(&temp)?;
        let mut tar = tar::Builder::new(GzEncoder::new(file, Compression::default()));
        for (name, data) in [(MANIFEST_FILE, &json[..]), (&file_name, &bytes[..])] {
            let mut header = tar::Header::new_gnu();
            header.set_size(data.len() as u64);
            header.set_mode(0o644);
            header.set_cksum();
            tar.append_data(&mut header, name, data)?;
        }
        tar.into_inner()?.finish()?.sync_all()?;
        std::fs::rename(&temp, &archive)
    };
    write().map_err(|e| Error::new(format!("cannot write {}: {e}", archive.display())))?;
    Ok(archive)
}

/// Reads and checks the package at `path` for this host (entries, format, target, SDK
/// version, checksum). Loading the library itself is left to the registry.
pub fn read(path: &Path) -> Result<Package> {
    let package = open(path)?;
    package.check_host(path)?;
    Ok(package)
}

/// Reads the package at `path` and checks what holds on any host: its entries, format
/// and checksum (a package for another target or SDK is read, for publishing).
pub fn open(path: &Path) -> Result<Package> {
    let shown = path.display();
    let corrupt = |what: String| {
        Error::new(format!(
            "{shown} is not a valid opof plugin package ({what}): make it with opof-host plugin pack"
        ))
    };
    let file =
        std::fs::File::open(path).map_err(|e| Error::new(format!("cannot open {shown}: {e}")))?;
    let mut archive = tar::Archive::new(GzDecoder::new(file));
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let entries = archive.entries().map_err(|e| corrupt(e.to_string()))?;
    for entry in entries {
        let mut entry = entry.map_err(|e| corrupt(e.to_string()))?;
        let name = entry
            .path()
            .map_err(|e| corrupt(e.to_string()))?
            .to_string_lossy()
            .into_owned();
        if name.contains('/') || name.contains('\\') || name.starts_with('.') {
            return Err(corrupt(format!("unexpected entry '{name}'")));
        }
        if files.len() == MAX_ENTRIES {
            return Err(corrupt(format!("more than {MAX_ENTRIES} entries")));
        }
        let limit = if name == MANIFEST_FILE {
            MAX_MANIFEST_BYTES
        } else {
            MAX_LIBRARY_BYTES
        };
        // Read at most one byte past the limit, whatever the entry's header claims.
        let mut data = Vec::new();
        (&mut entry)
            .take(limit + 1)
            .read_to_end(&mut data)
            .map_err(|e| corrupt(e.to_string()))?;
        if data.len() as u64 > limit {
            return Err(corrupt(format!(
                "entry '{name}' is larger than the limit of {} MiB",
                limit >> 20
            )));
        }
        files.push((name, data));
    }
    let mut take = |name: &str| {
        let index = files.iter().position(|(n, _)| n == name)?;
        Some(files.swap_remove(index).1)
    };
    let json = take(MANIFEST_FILE).ok_or_else(|| corrupt(format!("no {MANIFEST_FILE}")))?;
    let manifest: PackageManifest =
        serde_json::from_slice(&json).map_err(|e| corrupt(format!("{MANIFEST_FILE}: {e}")))?;
    if manifest.format != FORMAT {
        return Err(Error::new(format!(
            "{shown} has package format {}, this host reads format {FORMAT}: pack it again with this opof-host",
            manifest.format
        )));
    }
    let library = take(&manifest.library)
        .ok_or_else(|| corrupt(format!("the library {} is missing", manifest.library)))?;
    if let Some((extra, _)) = files.first() {
        return Err(corrupt(format!("unexpected entry '{extra}'")));
    }
    let actual = sha256_hex(&library);
    if actual != manifest.sha256 {
        return Err(Error::new(format!(
            "{shown} is corrupt: its library's SHA-256 is {actual}, the manifest says {}; download or pack it again",
            manifest.sha256
        )));
    }
    Ok(Package { manifest, library })
}

impl Package {
    /// Refuses a package built for another target or an incompatible SDK.
    pub fn check_host(&self, path: &Path) -> Result<()> {
        let (shown, manifest) = (path.display(), &self.manifest);
        let plugin = &manifest.plugin;
        if manifest.target != HOST_TARGET {
            return Err(Error::new(format!(
                "{shown} holds {} {} built for {}, but this host runs on {HOST_TARGET}: install a package built for {HOST_TARGET}",
                plugin.plugin, plugin.version, manifest.target
            )));
        }
        if !sdk_compatible(&plugin.sdk_version, SDK_VERSION) {
            return Err(Error::new(format!(
                "{shown} holds {} {} built against opof-sdk {}, but this host uses opof-sdk {SDK_VERSION}: rebuild and pack it against opof-sdk {SDK_VERSION}",
                plugin.plugin, plugin.version, plugin.sdk_version
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sdk_versions_follow_cargo_compatibility() {
        assert!(sdk_compatible("0.1.0", "0.1.3"));
        assert!(sdk_compatible("0.1.9", "0.1.0"));
        assert!(!sdk_compatible("0.2.0", "0.1.0"));
        assert!(sdk_compatible("1.4.0", "1.0.0"));
        assert!(!sdk_compatible("2.0.0", "1.9.0"));
        assert!(!sdk_compatible("not a version", "0.1.0"));
    }

    #[test]
    fn sha256_of_known_input() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn names_that_are_not_one_path_component_are_refused() {
        let manifest = |plugin: &str, version: &str| Manifest {
            plugin: plugin.into(),
            version: version.into(),
            sdk_version: SDK_VERSION.into(),
            domains: Vec::new(),
            algorithms: Vec::new(),
        };
        let source = Path::new("libopof_x.so");
        assert!(check_names(&manifest("opof-grid2d", "0.1.0+local"), source).is_ok());
        for (plugin, version) in [
            ("../../x", "0.1.0"),
            ("x", "../0.1"),
            (".hidden", "1"),
            ("", "1"),
        ] {
            let message = check_names(&manifest(plugin, version), source)
                .unwrap_err()
                .to_string();
            assert!(message.contains("cannot be a registry entry"), "{message}");
        }
    }

    #[test]
    fn garbage_is_not_a_package() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.tar.gz");
        std::fs::write(&path, b"definitely not gzip").unwrap();
        let message = read(&path).err().unwrap().to_string();
        assert!(
            message.contains("is not a valid opof plugin package"),
            "{message}"
        );
    }
}
