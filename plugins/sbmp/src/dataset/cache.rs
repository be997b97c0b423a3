//! Generated problems kept once per process and on disk between processes.

use std::{
    collections::HashMap,
    path::Path,
    sync::{Arc, Mutex, OnceLock},
};

use opof_sdk::{util::seed, Error, Result, Split};
use serde::{Deserialize, Serialize};

use super::{Instance, Rejected, Solved, World};

/// Generated problems shared by every planner and problem set of the process: a
/// problem is made once per (world key, split, index).
#[derive(Default)]
pub struct Cache {
    made: Mutex<HashMap<(String, Split, usize), Arc<Slot>>>,
}

/// One problem, made once (or the error of making it).
type Slot = OnceLock<Result<Arc<Solved>, String>>;

impl Cache {
    /// The process-wide cache.
    pub fn global() -> &'static Cache {
        static CACHE: OnceLock<Cache> = OnceLock::new();
        CACHE.get_or_init(Cache::default)
    }

    /// Problem `index` of `list`, made by `world` from `data_seed` if not yet made.
    /// `key` is the world's [fingerprint](World::fingerprint) for `data_seed`: it names
    /// the problems in memory and their folder on disk.
    pub fn get(
        &self,
        key: &str,
        world: &World,
        data_seed: u64,
        list: Split,
        index: usize,
    ) -> Result<Arc<Solved>> {
        let slot = {
            let mut made = self.made.lock().unwrap_or_else(|p| p.into_inner());
            made.entry((key.to_owned(), list, index))
                .or_default()
                .clone()
        };
        let stream = match list {
            Split::Train => "sbmp/train",
            Split::Test => "sbmp/test",
        };
        slot.get_or_init(|| {
            let file = disk_dir().map(|d| {
                d.join(key)
                    .join(format!("{stream}-{index}.json").replace('/', "-"))
            });
            if let Some(solved) = file.as_deref().and_then(read_cached) {
                return Ok(Arc::new(solved));
            }
            let solved = world
                .make(seed::derive(data_seed, stream, index as u64))
                .map_err(|e| e.message().to_owned())?;
            if let Some(file) = &file {
                write_cached(file, &solved);
            }
            Ok(Arc::new(solved))
        })
        .clone()
        .map_err(Error::new)
    }
}

/// Where generated problems are kept between processes: `OPOF_SBMP_CACHE`, else the
/// user's cache folder (`~/.cache/opof-rs/sbmp`); `OPOF_SBMP_CACHE=` (empty) turns it off.
pub fn disk_dir() -> Option<std::path::PathBuf> {
    match std::env::var_os("OPOF_SBMP_CACHE") {
        Some(v) if v.is_empty() => None,
        Some(v) => Some(v.into()),
        None => dirs::cache_dir().map(|d| d.join("opof-rs").join("sbmp")),
    }
}

/// A problem as the disk cache stores it.
#[derive(Serialize, Deserialize)]
struct Stored {
    instance: Instance,
    basis: Vec<Vec<f64>>,
}

/// A cached problem, or `None` when the file is missing or unreadable (it is then made
/// again and rewritten).
fn read_cached(file: &Path) -> Option<Solved> {
    let stored: Stored = serde_json::from_slice(&std::fs::read(file).ok()?).ok()?;
    Some(Solved {
        instance: stored.instance,
        basis: stored.basis,
        rejected: Rejected::default(),
    })
}

/// Writes a problem to the cache (atomically: a temporary file renamed); a cache that
/// cannot be written is skipped.
fn write_cached(file: &Path, solved: &Solved) {
    let stored = Stored {
        instance: solved.instance.clone(),
        basis: solved.basis.clone(),
    };
    let (Some(dir), Ok(bytes)) = (file.parent(), serde_json::to_vec(&stored)) else {
        return;
    };
    let tmp = file.with_extension(format!("tmp{}", std::process::id()));
    if std::fs::create_dir_all(dir).is_ok() && std::fs::write(&tmp, bytes).is_ok() {
        let _ = std::fs::rename(&tmp, file);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{dataset::world::tests::world, env::Env};

    #[test]
    fn the_disk_cache_gives_back_what_was_made() {
        let dir = tempfile::tempdir().unwrap();
        let m = world(Env::Cage);
        let solved = m.make(7).unwrap();
        let file = dir.path().join(m.fingerprint(0)).join("p.json");
        write_cached(&file, &solved);
        let back = read_cached(&file).unwrap();
        assert_eq!(back.instance, solved.instance);
        assert_eq!(back.basis, solved.basis);
        std::fs::write(&file, b"{ not json").unwrap();
        assert!(read_cached(&file).is_none(), "a corrupt file is made again");
        assert_ne!(m.fingerprint(0), m.fingerprint(1));
    }
}
