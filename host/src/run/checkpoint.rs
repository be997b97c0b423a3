//! Checkpoints: the algorithm's bytes and the host's state, in one checksummed file.
//!
//! Layout: the magic `OPOFCKPT`, a format version (u32), a JSON header (u64 length +
//! bytes), the algorithm's state (u64 length + bytes), and a CRC-32 of everything
//! before it (u32). All integers are little-endian. Files are written to a temporary
//! name and renamed, so a crash never leaves a half-written checkpoint behind.

use std::path::Path;

use opof_sdk::{Error, Result};
use serde::{Deserialize, Serialize};

use crate::{
    plugins::registry::package::sdk_compatible, run::dir::Versions, run::state::HostState,
};

const MAGIC: &[u8; 8] = b"OPOFCKPT";
const FORMAT: u32 = 1;

/// What a checkpoint holds besides the algorithm's bytes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Canonical spec of the domain.
    pub domain: String,
    /// Canonical spec of the algorithm.
    pub algorithm: String,
    /// The versions of the host, the SDK and the plugins that wrote it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub versions: Option<Versions>,
    /// The host's state when the checkpoint was taken.
    pub host: HostState,
    /// The domain's info (parameter spaces, feature layout), so that the generator
    /// can be restored and used without the domain's plugin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain_info: Option<opof_sdk::DomainInfo>,
}

impl Header {
    /// Refuses a checkpoint written by an algorithm plugin or an SDK incompatible with
    /// the ones loaded now (another major version, or another minor one before 1.0),
    /// whose state this algorithm may misread.
    pub fn check_versions(&self, now: &Versions) -> std::result::Result<(), String> {
        let Some(then) = &self.versions else {
            return Ok(());
        };
        let pairs = [
            (
                "the algorithm plugin",
                &then.algorithm_plugin,
                &now.algorithm_plugin,
            ),
            ("opof-sdk", &then.sdk, &now.sdk),
        ];
        for (what, was, is) in pairs {
            if !sdk_compatible(was, is) {
                return Err(format!(
                    "it was written with {what} {was}, which this {is} may misread: resume with the version that wrote it"
                ));
            }
        }
        Ok(())
    }
}

/// A checkpoint in memory.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// The header.
    pub header: Header,
    /// The algorithm's saved state.
    pub algorithm_state: Vec<u8>,
}

impl Checkpoint {
    /// Encodes the checkpoint.
    pub fn to_bytes(&self) -> Vec<u8> {
        let header = serde_json::to_vec(&self.header).expect("the header is plain data");
        let mut out = Vec::with_capacity(32 + header.len() + self.algorithm_state.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT.to_le_bytes());
        for part in [&header, &self.algorithm_state] {
            out.extend_from_slice(&(part.len() as u64).to_le_bytes());
            out.extend_from_slice(part);
        }
        let crc = crc32fast::hash(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        out
    }

    /// Decodes a checkpoint, checking its magic, version and checksum.
    pub fn from_bytes(bytes: &[u8]) -> std::result::Result<Self, String> {
        if bytes.len() < MAGIC.len() + 4 + 8 + 8 + 4 || &bytes[..8] != MAGIC {
            return Err("it is not an opof-rs checkpoint".into());
        }
        let (body, crc) = bytes.split_at(bytes.len() - 4);
        if crc32fast::hash(body) != u32::from_le_bytes(crc.try_into().expect("4 bytes")) {
            return Err("its checksum does not match (the file is truncated or corrupt)".into());
        }
        let format = u32::from_le_bytes(body[8..12].try_into().expect("4 bytes"));
        if format != FORMAT {
            return Err(format!(
                "it has format version {format}, this host reads {FORMAT}"
            ));
        }
        let mut rest = &body[12..];
        let mut part = || -> std::result::Result<Vec<u8>, String> {
            let bad = || "its sections are malformed".to_string();
            let len =
                u64::from_le_bytes(rest.get(..8).ok_or_else(bad)?.try_into().expect("8 bytes"));
            let end = usize::try_from(len)
                .ok()
                .and_then(|len| len.checked_add(8))
                .filter(|&end| end <= rest.len())
                .ok_or_else(bad)?;
            let data = rest[8..end].to_vec();
            rest = &rest[end..];
            Ok(data)
        };
        let header = part()?;
        let algorithm_state = part()?;
        let header = serde_json::from_slice(&header)
            .map_err(|e| format!("its header is unreadable ({e})"))?;
        Ok(Checkpoint {
            header,
            algorithm_state,
        })
    }

    /// Writes the checkpoint atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        crate::run::dir::write_atomic(path, &self.to_bytes())
    }

    /// Reads and checks a checkpoint file.
    pub fn read(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path)
            .map_err(|e| Error::new(format!("cannot read checkpoint {}: {e}", path.display())))?;
        Checkpoint::from_bytes(&bytes).map_err(|why| {
            Error::new(format!(
                "checkpoint {} is unusable: {why}; resume from an earlier checkpoint in the same folder (delete this one) or start a new run",
                path.display()
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn versions(algorithm_plugin: &str) -> Versions {
        Versions {
            host: "0.1.0".into(),
            sdk: "0.1.0".into(),
            domain_plugin: "0.1.0".into(),
            algorithm_plugin: algorithm_plugin.into(),
        }
    }

    #[test]
    fn versions_that_may_misread_the_state_are_refused() {
        let header = sample().header;
        assert!(header.check_versions(&versions("0.1.9")).is_ok());
        let why = header.check_versions(&versions("0.2.0")).unwrap_err();
        assert!(
            why.contains("the algorithm plugin 0.1.0, which this 0.2.0 may misread"),
            "{why}"
        );
        let old = Header {
            versions: None,
            ..header
        };
        assert!(old.check_versions(&versions("9.0.0")).is_ok());
    }

    fn sample() -> Checkpoint {
        Checkpoint {
            header: Header {
                domain: "RandomWalk2D[5]".into(),
                algorithm: "random".into(),
                versions: Some(versions("0.1.0")),
                host: HostState::default(),
                domain_info: None,
            },
            algorithm_state: vec![1, 2, 3],
        }
    }

    #[test]
    fn round_trips() {
        let c = sample();
        assert_eq!(Checkpoint::from_bytes(&c.to_bytes()).unwrap(), c);
    }

    #[test]
    fn corruption_is_detected() {
        let bytes = sample().to_bytes();
        let mut flipped = bytes.clone();
        flipped[20] ^= 1;
        assert!(Checkpoint::from_bytes(&flipped)
            .unwrap_err()
            .contains("checksum"));
        assert!(Checkpoint::from_bytes(&bytes[..bytes.len() - 3])
            .unwrap_err()
            .contains("checksum"));
        assert!(Checkpoint::from_bytes(b"hello")
            .unwrap_err()
            .contains("not an opof-rs checkpoint"));
    }

    /// A checkpoint whose first section claims `len` bytes, with a valid checksum.
    fn claiming(len: u64) -> Vec<u8> {
        let mut bytes = MAGIC.to_vec();
        bytes.extend_from_slice(&FORMAT.to_le_bytes());
        bytes.extend_from_slice(&len.to_le_bytes());
        bytes.extend_from_slice(&[0; 16]);
        let crc = crc32fast::hash(&bytes);
        bytes.extend_from_slice(&crc.to_le_bytes());
        bytes
    }

    #[test]
    fn section_lengths_past_the_end_are_malformed_not_overflows() {
        for len in [u64::MAX, u64::MAX - 7, 1 << 40, 17] {
            let why = Checkpoint::from_bytes(&claiming(len)).unwrap_err();
            assert!(why.contains("sections are malformed"), "{len}: {why}");
        }
    }
}
