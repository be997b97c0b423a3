//! The Python half of the plugin: the `opof_rs` package's sources, built into the
//! library and written once to a folder of the user's cache, which the worker
//! processes put first on their path. The workers therefore always speak this
//! plugin's protocol, whatever `opof_rs` the user has installed.

use std::{
    path::{Path, PathBuf},
    sync::OnceLock,
};

use opof_sdk::{Error, Result};
use sha2::{Digest, Sha256};

/// The package's files: name and source.
const SOURCES: &[(&str, &str)] = &[
    (
        "__init__.py",
        include_str!("../../../python/opof_rs/__init__.py"),
    ),
    (
        "spaces.py",
        include_str!("../../../python/opof_rs/spaces.py"),
    ),
    (
        "domain.py",
        include_str!("../../../python/opof_rs/domain.py"),
    ),
    (
        "_worker.py",
        include_str!("../../../python/opof_rs/_worker.py"),
    ),
    (
        "generator.py",
        include_str!("../../../python/opof_rs/generator.py"),
    ),
];

/// The folder that holds `opof_rs/` with these sources, written on first use:
/// `opof-rs/python/HASH` in the user's cache folder (else the temporary folder).
pub fn bundled() -> Result<PathBuf> {
    static DIR: OnceLock<std::result::Result<PathBuf, String>> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = dirs::cache_dir().unwrap_or_else(std::env::temp_dir);
        write_package(&base.join("opof-rs").join("python")).map_err(|e| e.to_string())
    })
    .clone()
    .map_err(Error::new)
}

/// Writes the package under `root/HASH/opof_rs` unless it is there already.
fn write_package(root: &Path) -> Result<PathBuf> {
    let mut hash = Sha256::new();
    for (name, source) in SOURCES {
        hash.update(name.as_bytes());
        hash.update([0]);
        hash.update(source.as_bytes());
        hash.update([0]);
    }
    let hex: String = hash.finalize()[..8]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let dir = root.join(&hex);
    if dir.join("opof_rs").join(SOURCES[0].0).is_file() {
        return Ok(dir);
    }
    let failed = |e: std::io::Error| {
        Error::new(format!(
            "cannot write the opof_rs Python package under {} ({e}): make the cache folder writable or set XDG_CACHE_HOME",
            root.display()
        ))
    };
    // Written beside the final name and renamed, so that concurrent hosts never see a
    // half-written package.
    let staging = root.join(format!("{hex}.{}.partial", std::process::id()));
    std::fs::create_dir_all(staging.join("opof_rs")).map_err(failed)?;
    for (name, source) in SOURCES {
        std::fs::write(staging.join("opof_rs").join(name), source).map_err(failed)?;
    }
    match std::fs::rename(&staging, &dir) {
        Ok(()) => Ok(dir),
        // Another process won the race: its copy is the same.
        Err(_) if dir.join("opof_rs").join(SOURCES[0].0).is_file() => {
            let _ = std::fs::remove_dir_all(&staging);
            Ok(dir)
        }
        Err(e) => Err(failed(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_package_is_written_once_and_whole() {
        let root = std::env::temp_dir().join(format!("opof-python-package-{}", std::process::id()));
        let first = write_package(&root).unwrap();
        let second = write_package(&root).unwrap();
        assert_eq!(first, second);
        for (name, source) in SOURCES {
            assert_eq!(
                std::fs::read_to_string(first.join("opof_rs").join(name)).unwrap(),
                *source
            );
        }
        let leftovers = std::fs::read_dir(&root).unwrap().count();
        assert_eq!(leftovers, 1, "no staging folder is left behind");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
