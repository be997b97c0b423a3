//! An index that goes back in time: every publish that changes an index raises its
//! `sequence` and signs it with the index's releases, and a registry refuses an index
//! whose sequence is below the highest it has read from the same address. A mirror or
//! a man in the middle that serves an older copy (to hide a newer release, say) is
//! refused in one line, and with a signature by a trusted key the sequence cannot be
//! forged. What this does not catch: an old copy served to a registry that never read
//! a newer one (the index carries no expiry).

use std::{collections::BTreeMap, path::Path};

use opof_sdk::{Error, Result};

use super::{index::Index, signing::TrustedKeys};

/// The registry's record of the highest sequence read from each index address.
const SEEN_FILE: &str = ".index-sequences.json";

/// Checks `index`, read from the address `shown`, against what the registry at
/// `registry` has seen, and records its sequence. A signature by a key trusted for
/// every plugin must verify; the sequence must not be below the highest read from
/// `shown` before.
pub fn check(registry: &Path, shown: &str, index: &Index) -> Result<()> {
    let trusted = TrustedKeys::of(registry);
    let statement = index.statement();
    for signature in &index.signatures {
        let key = (trusted.list().into_iter())
            .find(|k| k.id() == signature.key_id && trusted.scope(&k.id()).is_none());
        if let Some(key) = key {
            if !key.verifies(&statement, &signature.signature) {
                return Err(Error::new(format!(
                    "the index signature by {} ({}) does not match {shown}: the index was changed after signing, so it is refused",
                    key.id(),
                    key.name
                )));
            }
        }
    }
    let path = registry.join(SEEN_FILE);
    let mut seen: BTreeMap<String, u64> = std::fs::read(&path)
        .ok()
        .and_then(|bytes| serde_json::from_slice(&bytes).ok())
        .unwrap_or_default();
    let highest = seen.get(shown).copied().unwrap_or(0);
    if index.sequence < highest {
        return Err(Error::new(format!(
            "{shown} is at sequence {}, older than the sequence {highest} this registry read from it before: a rolled-back or stale copy of the index, so it is refused (if the index was rebuilt from scratch, remove its line from {})",
            index.sequence,
            path.display()
        )));
    }
    if index.sequence > highest {
        seen.insert(shown.to_string(), index.sequence);
        let mut json = serde_json::to_vec_pretty(&seen).expect("plain data");
        json.push(b'\n');
        std::fs::create_dir_all(registry)
            .map_err(|e| Error::new(format!("cannot create {}: {e}", registry.display())))?;
        crate::run::dir::write_atomic(&path, &json)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plugins::registry::{index::publish_for_tests, signing::SecretKey};

    #[test]
    fn an_older_index_is_refused_and_a_newer_one_recorded() {
        let registry = tempfile::tempdir().unwrap();
        let at = |sequence: u64| Index {
            sequence,
            ..publish_for_tests()
        };
        check(registry.path(), "https://example.org/index.json", &at(3)).unwrap();
        check(registry.path(), "https://example.org/index.json", &at(3)).unwrap();
        let err = check(registry.path(), "https://example.org/index.json", &at(2))
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("https://example.org/index.json is at sequence 2, older than the sequence 3 this registry read from it before"),
            "{err}"
        );
        // Another address has its own record.
        check(registry.path(), "/srv/index", &at(1)).unwrap();
        check(registry.path(), "https://example.org/index.json", &at(5)).unwrap();
        let err = check(registry.path(), "https://example.org/index.json", &at(4)).unwrap_err();
        assert!(err.to_string().contains("sequence 5"), "{err}");
    }

    #[test]
    fn a_signed_index_changed_after_signing_is_refused_when_its_key_is_trusted() {
        let registry = tempfile::tempdir().unwrap();
        let key = SecretKey::generate("lab").unwrap();
        let mut index = Index {
            sequence: 7,
            ..publish_for_tests()
        };
        index.signatures = vec![key.sign(&index.statement())];
        // A raised sequence breaks the signature, but only a trusted key's counts.
        let mut forged = index.clone();
        forged.sequence = 9;
        check(registry.path(), "a", &forged).unwrap();
        let keys = tempfile::tempdir().unwrap();
        let (_, public) = key.write(keys.path()).unwrap();
        TrustedKeys::of(registry.path()).add(&public, &[]).unwrap();
        check(registry.path(), "b", &index).unwrap();
        let err = check(registry.path(), "c", &forged)
            .unwrap_err()
            .to_string();
        assert!(err.contains("the index was changed after signing"), "{err}");
    }
}
