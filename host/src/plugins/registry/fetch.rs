//! Reading an index's files where they are served: over HTTP(S), or from a local
//! directory (`file://` or a plain path). Packages are downloaded into a cache, named
//! by their SHA-256, and an interrupted download resumes where it stopped.

use std::{
    io::{Read, Write},
    path::{Path, PathBuf},
    sync::Arc,
    time::Duration,
};

use opof_sdk::{Error, Result};

use super::package::sha256_hex;

/// The environment variable naming the download cache.
pub const CACHE_VAR: &str = "OPOF_CACHE";

/// Where an index is served.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// `http://` or `https://` with no trailing slash.
    Http(String),
    /// A local directory.
    Dir(PathBuf),
}

/// A file the index describes: its size and SHA-256 must match once fetched.
pub struct Expected<'a> {
    /// Its path below the index, `/`-separated.
    pub file: &'a str,
    /// Its size in bytes.
    pub size: u64,
    /// Its SHA-256 in lowercase hex.
    pub sha256: &'a str,
}

/// The download cache: `OPOF_CACHE`, else `opof-rs/packages` in the user's cache
/// directory, else `fallback`.
pub fn cache_dir(fallback: &Path) -> PathBuf {
    match std::env::var_os(CACHE_VAR).filter(|d| !d.is_empty()) {
        Some(dir) => PathBuf::from(dir),
        None => dirs::cache_dir()
            .map(|d| d.join("opof-rs").join("packages"))
            .unwrap_or_else(|| fallback.to_path_buf()),
    }
}

/// The HTTP client: rustls with Mozilla's roots, generous timeouts for large
/// packages, statuses left to the caller.
fn agent() -> ureq::Agent {
    use ureq::tls::{TlsConfig, TlsProvider};
    // ring, as for the NATS client: rustls deprecates it for lacking post-quantum key
    // exchange, but its alternative (aws-lc-rs) needs cmake and a C build on every
    // machine that builds the host.
    #[allow(deprecated)]
    let crypto = Arc::new(rustls::crypto::ring::default_provider());
    ureq::Agent::config_builder()
        .tls_config(
            TlsConfig::builder()
                .provider(TlsProvider::Rustls)
                .unversioned_rustls_crypto_provider(crypto)
                .build(),
        )
        .timeout_connect(Some(Duration::from_secs(15)))
        .timeout_recv_response(Some(Duration::from_secs(60)))
        .timeout_recv_body(Some(Duration::from_secs(3600)))
        .http_status_as_error(false)
        .build()
        .new_agent()
}

impl Location {
    /// The location `text` names: an `http(s)://` URL, a `file://` URL or a path.
    pub fn parse(text: &str) -> Location {
        if text.starts_with("http://") || text.starts_with("https://") {
            return Location::Http(text.trim_end_matches('/').to_string());
        }
        Location::Dir(PathBuf::from(text.strip_prefix("file://").unwrap_or(text)))
    }

    /// Where `file` (below the index) is, for messages.
    pub fn show(&self, file: &str) -> String {
        match self {
            Location::Http(base) => format!("{base}/{file}"),
            Location::Dir(dir) => dir.join(file).display().to_string(),
        }
    }

    /// Reads `file` whole; refuses one larger than `limit` bytes. An absent file is
    /// `Ok(None)`.
    pub fn read(&self, file: &str, limit: u64) -> Result<Option<Vec<u8>>> {
        let shown = self.show(file);
        let too_large = || {
            Error::new(format!(
                "{shown} is larger than {} MiB: is it an opof plugin index?",
                limit >> 20
            ))
        };
        let mut bytes = Vec::new();
        match self {
            Location::Http(_) => {
                let mut response = agent()
                    .get(&shown)
                    .call()
                    .map_err(|e| unreachable(&shown, &e.to_string()))?;
                match response.status().as_u16() {
                    404 | 410 => return Ok(None),
                    200 => {}
                    status => return Err(status_error(&shown, status)),
                }
                let mut reader = response.body_mut().as_reader().take(limit + 1);
                reader
                    .read_to_end(&mut bytes)
                    .map_err(|e| unreachable(&shown, &e.to_string()))?;
            }
            Location::Dir(dir) => {
                let path = dir.join(file);
                let file = match std::fs::File::open(&path) {
                    Ok(file) => file,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                        return match dir.is_dir() {
                            true => Ok(None),
                            false => Err(Error::new(format!(
                            "the index directory {} does not exist: check --index or OPOF_INDEX",
                            dir.display()
                        ))),
                        }
                    }
                    Err(e) => return Err(Error::new(format!("cannot read {shown}: {e}"))),
                };
                file.take(limit + 1)
                    .read_to_end(&mut bytes)
                    .map_err(|e| Error::new(format!("cannot read {shown}: {e}")))?;
            }
        }
        match bytes.len() as u64 > limit {
            true => Err(too_large()),
            false => Ok(Some(bytes)),
        }
    }

    /// Fetches `expected` into `cache` (reusing a complete copy there, resuming a
    /// partial one) and checks its size and SHA-256; returns the cached file. A file
    /// that does not match is deleted, and nothing else is left behind but a partial
    /// download to resume.
    pub fn download(&self, expected: &Expected, cache: &Path, quiet: bool) -> Result<PathBuf> {
        let shown = self.show(expected.file);
        std::fs::create_dir_all(cache)
            .map_err(|e| Error::new(format!("cannot create {}: {e}", cache.display())))?;
        let done = cache.join(format!("{}.tar.gz", expected.sha256));
        if done.is_file() {
            if file_sha256(&done).ok().as_deref() == Some(expected.sha256) {
                return Ok(done);
            }
            let _ = std::fs::remove_file(&done);
        }
        let part = cache.join(format!("{}.part", expected.sha256));
        match self {
            Location::Http(_) => self.fetch_http(&shown, expected, &part, quiet)?,
            Location::Dir(dir) => {
                std::fs::copy(dir.join(expected.file), &part)
                    .map_err(|e| Error::new(format!("cannot copy {shown}: {e}")))?;
            }
        }
        let size = std::fs::metadata(&part).map(|m| m.len()).unwrap_or(0);
        let actual = file_sha256(&part)?;
        if size != expected.size || actual != expected.sha256 {
            let _ = std::fs::remove_file(&part);
            return Err(Error::new(format!(
                "{shown} has {size} bytes with SHA-256 {actual}, the index says {} bytes with {}: the package or the index was changed, so nothing was installed",
                expected.size, expected.sha256
            )));
        }
        std::fs::rename(&part, &done)
            .map_err(|e| Error::new(format!("cannot write {}: {e}", done.display())))?;
        Ok(done)
    }

    /// Downloads `url` into `part`, resuming from its length when the server honours
    /// ranges and starting over when it does not.
    fn fetch_http(&self, url: &str, expected: &Expected, part: &Path, quiet: bool) -> Result<()> {
        let mut have = std::fs::metadata(part).map(|m| m.len()).unwrap_or(0);
        if have >= expected.size {
            let _ = std::fs::remove_file(part);
            have = 0;
        }
        let mut request = agent().get(url);
        if have > 0 {
            request = request.header("Range", format!("bytes={have}-"));
        }
        let mut response = request
            .call()
            .map_err(|e| unreachable(url, &e.to_string()))?;
        let resumed = match response.status().as_u16() {
            206 => {
                let start = response
                    .headers()
                    .get("content-range")
                    .and_then(|v| v.to_str().ok())
                    .and_then(|v| v.strip_prefix("bytes "))
                    .and_then(|v| v.split('-').next())
                    .and_then(|v| v.parse::<u64>().ok());
                if start != Some(have) {
                    let _ = std::fs::remove_file(part);
                    return Err(Error::new(format!(
                        "{url} answered a resumed download with another range: run the command again to download it whole"
                    )));
                }
                true
            }
            200 => false,
            status => return Err(status_error(url, status)),
        };
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(resumed)
            .write(true)
            .truncate(!resumed)
            .open(part)
            .map_err(|e| Error::new(format!("cannot write {}: {e}", part.display())))?;
        let start = if resumed { have } else { 0 };
        let bar = crate::progress::bytes_bar(quiet, expected.file, expected.size, start);
        // One byte more than the index announces is read, to tell a longer file.
        let mut reader = response
            .body_mut()
            .as_reader()
            .take(expected.size - start + 1);
        let mut buffer = vec![0u8; 64 << 10];
        let mut got = start;
        loop {
            match reader.read(&mut buffer) {
                Ok(0) => break,
                Ok(n) => {
                    file.write_all(&buffer[..n])
                        .map_err(|e| Error::new(format!("cannot write {}: {e}", part.display())))?;
                    got += n as u64;
                    bar.set_position(got.min(expected.size));
                }
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => {
                    bar.abandon();
                    let _ = file.flush();
                    return Err(Error::new(format!(
                        "the download of {url} stopped after {got} of {} bytes ({}): run the command again to resume it",
                        expected.size,
                        flat(&e.to_string())
                    )));
                }
            }
        }
        bar.finish_and_clear();
        file.flush()
            .map_err(|e| Error::new(format!("cannot write {}: {e}", part.display())))?;
        if got < expected.size {
            return Err(Error::new(format!(
                "the download of {url} ended after {got} of {} bytes: run the command again to resume it",
                expected.size
            )));
        }
        Ok(())
    }
}

/// The SHA-256 of a file, in lowercase hex.
fn file_sha256(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path)
        .map_err(|e| Error::new(format!("cannot read {}: {e}", path.display())))?;
    Ok(sha256_hex(&bytes))
}

fn flat(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn unreachable(url: &str, why: &str) -> Error {
    Error::new(format!(
        "cannot reach {url} ({}): installed plugins keep working; check the address, or try again when the index is online",
        flat(why)
    ))
}

fn status_error(url: &str, status: u16) -> Error {
    Error::new(format!(
        "{url} answered HTTP {status}: check the index address (--index or OPOF_INDEX)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations() {
        assert_eq!(
            Location::parse("https://example.org/opof/"),
            Location::Http("https://example.org/opof".into())
        );
        assert_eq!(
            Location::parse("file:///srv/index"),
            Location::Dir("/srv/index".into())
        );
        assert_eq!(
            Location::parse("some/dir"),
            Location::Dir("some/dir".into())
        );
        assert_eq!(
            Location::parse("http://h:8080").show("index.json"),
            "http://h:8080/index.json"
        );
    }

    #[test]
    fn local_files_are_checked_and_cached() {
        let dir = tempfile::tempdir().unwrap();
        let index = dir.path().join("index");
        std::fs::create_dir_all(index.join("packages")).unwrap();
        std::fs::write(index.join("packages/a.tar.gz"), b"package bytes").unwrap();
        let location = Location::Dir(index.clone());
        assert_eq!(location.read("absent.json", 10).unwrap(), None);
        let message = location
            .read("packages/a.tar.gz", 4)
            .unwrap_err()
            .to_string();
        assert!(message.contains("larger than"), "{message}");
        let sha = sha256_hex(b"package bytes");
        let good = Expected {
            file: "packages/a.tar.gz",
            size: 13,
            sha256: &sha,
        };
        let cache = dir.path().join("cache");
        let cached = location.download(&good, &cache, true).unwrap();
        assert_eq!(std::fs::read(&cached).unwrap(), b"package bytes");
        let lying = Expected {
            sha256: "00",
            ..good
        };
        let message = location
            .download(&lying, &cache, true)
            .unwrap_err()
            .to_string();
        assert!(message.contains("nothing was installed"), "{message}");
        assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 1);
        let gone = Location::Dir(dir.path().join("nowhere"));
        let message = gone.read("index.json", 10).unwrap_err().to_string();
        assert!(message.contains("does not exist"), "{message}");
    }
}
