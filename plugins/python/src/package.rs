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
    ("run.py", include_str!("../../../python/opof_rs/run.py")),
];

/// The folder that holds `opof_rs/` with these sources, written on first use:
/// `opof-rs/python/HASH` in the user's cache folder, else in a private folder of the
/// user's in the temporary folder ([`private_temp_folder`]).
pub fn bundled() -> Result<PathBuf> {
    static DIR: OnceLock<std::result::Result<PathBuf, String>> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = match dirs::cache_dir() {
            Some(cache) => cache,
            None => private_temp_folder(&std::env::temp_dir()).map_err(|e| e.to_string())?,
        };
        write_package(&base.join("opof-rs").join("python")).map_err(|e| e.to_string())
    })
    .clone()
    .map_err(Error::new)
}

/// `opof-rs-UID` in `temp`, created readable by its owner only: the temporary folder
/// is shared, and a package another user planted there would run as this one. One
/// that exists must be a folder (not a link) of this user's, closed to everyone else.
fn private_temp_folder(temp: &Path) -> Result<PathBuf> {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt};
    // SAFETY: geteuid has no preconditions and touches no memory.
    let uid = unsafe { libc::geteuid() };
    let dir = temp.join(format!("opof-rs-{uid}"));
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    let private = std::fs::symlink_metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.uid() == uid && m.mode() & 0o077 == 0);
    if !private {
        return Err(Error::new(format!(
            "{} is not a private folder of this user's (owner only, mode 700): remove it, or set XDG_CACHE_HOME to a folder of your own",
            dir.display()
        )));
    }
    Ok(dir)
}

/// Whether `dir/opof_rs` holds exactly these sources.
fn holds_sources(dir: &Path) -> bool {
    SOURCES.iter().all(|(name, source)| {
        std::fs::read(dir.join("opof_rs").join(name)).is_ok_and(|bytes| bytes == source.as_bytes())
    })
}

/// Writes the package under `root/HASH/opof_rs` unless it is there already, file for
/// file as built in; a copy that differs is replaced.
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
    if holds_sources(&dir) {
        return Ok(dir);
    }
    let _ = std::fs::remove_dir_all(&dir);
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
        Err(_) if holds_sources(&dir) => {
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
        // A planted or damaged copy is written again.
        std::fs::write(first.join("opof_rs").join("_worker.py"), "import os").unwrap();
        assert_eq!(write_package(&root).unwrap(), first);
        assert!(holds_sources(&first));
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn the_temporary_fallback_is_a_private_folder() {
        use std::os::unix::fs::PermissionsExt;
        let temp = tempfile::tempdir().unwrap();
        let dir = private_temp_folder(temp.path()).unwrap();
        let mode = std::fs::metadata(&dir).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o700);
        assert_eq!(private_temp_folder(temp.path()).unwrap(), dir);
        // Opened to others (as another user's planted folder would be), it is refused.
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o777)).unwrap();
        let message = private_temp_folder(temp.path()).unwrap_err().to_string();
        assert!(message.contains("not a private folder"), "{message}");
    }
}
