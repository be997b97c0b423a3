//! Exclusive advisory locks on files (`flock`): held while the returned file is open,
//! released by the operating system when its process ends, however it ends.

use std::{fs::File, os::fd::AsRawFd, path::Path};

fn open(path: &Path) -> std::io::Result<File> {
    std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)
}

fn flock(file: &File, operation: libc::c_int) -> bool {
    // SAFETY: flock on a descriptor that `file` owns and keeps open during the call.
    unsafe { libc::flock(file.as_raw_fd(), operation) == 0 }
}

/// Takes the lock on `path` (created if needed), or `None` when another holds it.
pub fn try_lock(path: &Path) -> std::io::Result<Option<File>> {
    let file = open(path)?;
    Ok(flock(&file, libc::LOCK_EX | libc::LOCK_NB).then_some(file))
}

/// Takes the lock on `path` (created if needed), waiting while another holds it.
pub fn lock(path: &Path) -> std::io::Result<File> {
    let file = open(path)?;
    match flock(&file, libc::LOCK_EX) {
        true => Ok(file),
        false => Err(std::io::Error::last_os_error()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_holder_at_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("lock");
        let held = try_lock(&path).unwrap().expect("free");
        assert!(try_lock(&path).unwrap().is_none());
        drop(held);
        let _again = lock(&path).unwrap();
    }
}
