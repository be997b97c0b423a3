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

use sha2::{Digest, Sha256};

use super::package::hex;

/// The largest package downloaded: an index that announces more is refused before
/// anything is fetched.
pub const MAX_PACKAGE_BYTES: u64 = 1 << 30;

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

impl Expected<'_> {
    /// Refuses what an index could use against the cache or the disk: a SHA-256 that
    /// is not 64 lowercase hex digits (it names the cached file), a size beyond
    /// [`MAX_PACKAGE_BYTES`], a file that is not a plain relative path below the index.
    pub fn check(&self) -> Result<()> {
        let shown = |text: &str| format!("{:?}", text.chars().take(80).collect::<String>());
        let is_hex = self.sha256.len() == 64
            && (self.sha256.bytes()).all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b));
        if !is_hex {
            return Err(Error::new(format!(
                "the index gives {} the SHA-256 {}, not 64 lowercase hex digits: the index is damaged, so nothing was installed",
                shown(self.file),
                shown(self.sha256)
            )));
        }
        if self.size > MAX_PACKAGE_BYTES {
            return Err(Error::new(format!(
                "the index says {} has {} bytes, more than the {} MiB a package may have: nothing was installed",
                shown(self.file),
                self.size,
                MAX_PACKAGE_BYTES >> 20
            )));
        }
        let plain = !self.file.is_empty()
            && !self.file.starts_with('/')
            && !self.file.contains(['\\', '?', '#'])
            && self.file.chars().all(|c| !c.is_control())
            && (self.file.split('/')).all(|part| !matches!(part, "" | "." | ".."));
        if !plain {
            return Err(Error::new(format!(
                "the index names the package file {}, not a path below the index: nothing was installed",
                shown(self.file)
            )));
        }
        Ok(())
    }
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

/// The HTTP client for `url`: rustls with Mozilla's roots, generous timeouts for
/// large packages, statuses left to the caller; for an `https://` URL, no redirect to
/// plain HTTP.
fn agent(url: &str) -> ureq::Agent {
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
        .https_only(url.starts_with("https://"))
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
                let mut response = agent(&shown)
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
        expected.check()?;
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
            Location::Dir(dir) => copy_at_most(&dir.join(expected.file), &part, expected.size)
                .map_err(|e| Error::new(format!("cannot copy {shown}: {e}")))?,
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
        let mut request = agent(url).get(url);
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

/// Copies the first `size + 1` bytes of `from` to `to`: one more than a package
/// announces tells a longer file, and nothing beyond it is read.
fn copy_at_most(from: &Path, to: &Path, size: u64) -> std::io::Result<()> {
    let mut source = std::fs::File::open(from)?.take(size + 1);
    let mut target = std::fs::File::create(to)?;
    std::io::copy(&mut source, &mut target)?;
    target.flush()
}

/// The SHA-256 of a file, in lowercase hex, read in blocks.
fn file_sha256(path: &Path) -> Result<String> {
    let cannot = |e: std::io::Error| Error::new(format!("cannot read {}: {e}", path.display()));
    let mut file = std::fs::File::open(path).map_err(cannot)?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 64 << 10];
    loop {
        match file.read(&mut buffer) {
            Ok(0) => break,
            Ok(n) => hasher.update(&buffer[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(cannot(e)),
        }
    }
    Ok(hex(&hasher.finalize()))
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
    use super::super::package::sha256_hex;
    use super::*;

    #[test]
    fn an_https_index_is_never_followed_to_plain_http() {
        assert!(agent("https://example.org/index.json")
            .config()
            .https_only());
        assert!(!agent("http://localhost:8080/index.json")
            .config()
            .https_only());
    }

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
    fn an_index_entry_that_names_a_path_or_a_huge_size_is_refused_before_any_download() {
        let sha = sha256_hex(b"x");
        let entry = |file, size, sha256| Expected { file, size, sha256 };
        assert!(entry("packages/a.tar.gz", 1, &sha).check().is_ok());
        for (bad, why) in [
            (
                entry("packages/a.tar.gz", 1, "../victim/important"),
                "64 lowercase hex",
            ),
            (
                entry("packages/a.tar.gz", 1, &sha.to_uppercase()),
                "64 lowercase hex",
            ),
            (
                entry("packages/a.tar.gz", MAX_PACKAGE_BYTES + 1, &sha),
                "MiB a package",
            ),
            (entry("../outside.tar.gz", 1, &sha), "not a path below"),
            (entry("/etc/passwd", 1, &sha), "not a path below"),
            (entry("packages//a", 1, &sha), "not a path below"),
            (entry("a\u{1b}[2J", 1, &sha), "not a path below"),
        ] {
            let message = bad.check().unwrap_err().to_string();
            assert!(message.contains(why), "{message}");
            assert!(!message.contains('\u{1b}'), "{message}");
        }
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
            sha256: &sha256_hex(b"other bytes"),
            ..good
        };
        let message = location
            .download(&lying, &cache, true)
            .unwrap_err()
            .to_string();
        assert!(message.contains("nothing was installed"), "{message}");
        assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 1);
        // A file longer than announced is read one byte past its size, no further.
        std::fs::write(index.join("packages/b.tar.gz"), vec![7u8; 1 << 20]).unwrap();
        let first_ten = sha256_hex(&[7u8; 10]);
        let short = Expected {
            file: "packages/b.tar.gz",
            size: 10,
            sha256: &first_ten,
        };
        let message = location
            .download(&short, &cache, true)
            .unwrap_err()
            .to_string();
        assert!(message.contains("has 11 bytes"), "{message}");
        let gone = Location::Dir(dir.path().join("nowhere"));
        let message = gone.read("index.json", 10).unwrap_err().to_string();
        assert!(message.contains("does not exist"), "{message}");
    }
}
