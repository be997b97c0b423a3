//! Package signatures: ed25519 keys of publishers, the statement they sign, and the
//! keys a user trusts.
//!
//! A publisher signs, for one package, the line-by-line statement
//! `opof-package-signature-v1`, plugin, version, target and the archive's SHA-256, so a
//! signature cannot be moved to another package or version. Key files are one line of
//! text: `opof-ed25519 HEX NAME` (public, shared with users) and
//! `opof-ed25519-secret HEX NAME` (the 32-byte seed, kept by the publisher, mode 0600).
//! A key's id is the first 16 hex digits of the SHA-256 of its public key.
//! Trusted keys live in the registry, `REGISTRY/.trusted-keys/ID.pub`: trust belongs
//! to what may be installed there.

use std::path::{Path, PathBuf};

use ed25519_dalek::{Signature, Signer, SigningKey, Verifier, VerifyingKey};
use opof_sdk::{Error, Result};
use serde::{Deserialize, Serialize};

use super::package::{hex, sha256_hex};

/// The first word of a public key file.
const PUBLIC_TAG: &str = "opof-ed25519";
/// The first word of a secret key file.
const SECRET_TAG: &str = "opof-ed25519-secret";
/// The first line of every signed statement: the statement's format.
const STATEMENT_TAG: &str = "opof-package-signature-v1";
/// The registry's folder of trusted public keys.
const TRUSTED_DIR: &str = ".trusted-keys";

/// A publisher's public key, with the name it was made with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PublicKey {
    key: VerifyingKey,
    /// The publisher's name, as written when the key was made.
    pub name: String,
}

/// A publisher's secret key.
pub struct SecretKey {
    key: SigningKey,
    name: String,
}

/// One signature of a package, as the index carries it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PackageSignature {
    /// The id of the key that signed ([`PublicKey::id`]).
    pub key_id: String,
    /// The name of the key's publisher.
    pub signer: String,
    /// The ed25519 signature of the package's statement, in hex.
    pub signature: String,
}

/// What a package's signatures are worth to this user.
#[derive(Debug, PartialEq, Eq)]
pub enum Verdict {
    /// A trusted key signed it: its name.
    Trusted(String),
    /// Signed only by keys the user does not trust: their `id (name)`s.
    Untrusted(Vec<String>),
    /// No signature at all.
    Unsigned,
}

/// The first line of an index's signed statement.
const INDEX_TAG: &str = "opof-index-signature-v1";

/// The statement a publisher signs for an index: its sequence and the SHA-256 of its
/// releases.
pub fn index_statement(sequence: u64, releases_sha256: &str) -> String {
    format!("{INDEX_TAG}\n{sequence}\n{releases_sha256}\n")
}

/// The statement a publisher signs for one package.
pub fn statement(plugin: &str, version: &str, target: &str, archive_sha256: &str) -> String {
    format!("{STATEMENT_TAG}\n{plugin}\n{version}\n{target}\n{archive_sha256}\n")
}

fn unhex<const N: usize>(text: &str) -> Option<[u8; N]> {
    if text.len() != 2 * N || !text.is_ascii() {
        return None;
    }
    let mut out = [0u8; N];
    for (i, byte) in out.iter_mut().enumerate() {
        *byte = u8::from_str_radix(&text[2 * i..2 * i + 2], 16).ok()?;
    }
    Some(out)
}

/// Splits a key file's one line into its tag, hex and name.
fn key_line<'a>(text: &'a str, path: &Path) -> Result<(&'a str, &'a str, &'a str)> {
    let line = text.lines().next().unwrap_or("").trim();
    let mut words = line.splitn(3, ' ');
    match (words.next(), words.next()) {
        (Some(tag), Some(hex)) => Ok((tag, hex, words.next().unwrap_or("").trim())),
        _ => Err(Error::new(format!(
            "{} is not an opof key file (expected '{PUBLIC_TAG} HEX NAME'): make keys with opof-host plugin keygen",
            path.display()
        ))),
    }
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| Error::new(format!("cannot read {}: {e}", path.display())))
}

/// Refuses a publisher name that would not stay one word of a key file's line.
fn check_name(name: &str) -> Result<()> {
    let fine = !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.@".contains(c));
    match fine {
        true => Ok(()),
        false => Err(Error::new(format!(
            "'{name}' cannot name a key: use up to 64 letters, digits, '-', '_', '.' and '@'"
        ))),
    }
}

impl PublicKey {
    /// Reads a public key file.
    pub fn read(path: &Path) -> Result<PublicKey> {
        let text = read_text(path)?;
        let (tag, hex, name) = key_line(&text, path)?;
        if tag == SECRET_TAG {
            return Err(Error::new(format!(
                "{} is a secret key: trust the publisher's .pub file, and keep the secret one private",
                path.display()
            )));
        }
        let key = (tag == PUBLIC_TAG)
            .then(|| unhex::<32>(hex))
            .flatten()
            .and_then(|bytes| VerifyingKey::from_bytes(&bytes).ok())
            .ok_or_else(|| {
                Error::new(format!(
                    "{} holds no valid ed25519 public key: ask its publisher for the file opof-host plugin keygen wrote",
                    path.display()
                ))
            })?;
        Ok(PublicKey {
            key,
            name: name.to_string(),
        })
    }

    /// The key's id: the first 16 hex digits of the SHA-256 of its bytes.
    pub fn id(&self) -> String {
        sha256_hex(self.key.as_bytes())[..16].to_string()
    }

    /// The key file's line.
    pub fn to_line(&self) -> String {
        format!("{PUBLIC_TAG} {} {}\n", hex(self.key.as_bytes()), self.name)
    }

    /// Whether `signature` (hex) signs `statement` with this key.
    pub fn verifies(&self, statement: &str, signature: &str) -> bool {
        unhex::<64>(signature)
            .map(|bytes| Signature::from_bytes(&bytes))
            .is_some_and(|s| self.key.verify(statement.as_bytes(), &s).is_ok())
    }
}

/// Shows the key's name and id, never its secret.
impl std::fmt::Debug for SecretKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SecretKey({} {})", self.public().id(), self.name)
    }
}

impl SecretKey {
    /// A new random key for publisher `name`.
    pub fn generate(name: &str) -> Result<SecretKey> {
        check_name(name)?;
        let mut seed = [0u8; 32];
        getrandom::getrandom(&mut seed).map_err(|e| {
            Error::new(format!(
                "the operating system gave no random bytes for a key ({e})"
            ))
        })?;
        Ok(SecretKey {
            key: SigningKey::from_bytes(&seed),
            name: name.to_string(),
        })
    }

    /// Reads a secret key file.
    pub fn read(path: &Path) -> Result<SecretKey> {
        let text = read_text(path)?;
        let (tag, hex, name) = key_line(&text, path)?;
        let seed = (tag == SECRET_TAG)
            .then(|| unhex::<32>(hex))
            .flatten()
            .ok_or_else(|| {
                Error::new(format!(
                    "{} is not a secret key file ('{SECRET_TAG} HEX NAME'): sign with the .key file opof-host plugin keygen wrote",
                    path.display()
                ))
            })?;
        Ok(SecretKey {
            key: SigningKey::from_bytes(&seed),
            name: name.to_string(),
        })
    }

    /// Its public half.
    pub fn public(&self) -> PublicKey {
        PublicKey {
            key: self.key.verifying_key(),
            name: self.name.clone(),
        }
    }

    /// Signs `statement`.
    pub fn sign(&self, statement: &str) -> PackageSignature {
        let public = self.public();
        PackageSignature {
            key_id: public.id(),
            signer: public.name,
            signature: hex(&self.key.sign(statement.as_bytes()).to_bytes()),
        }
    }

    /// Writes `DIR/NAME.key` (readable by the owner only) and `DIR/NAME.pub`; refuses
    /// to overwrite either.
    pub fn write(&self, dir: &Path) -> Result<(PathBuf, PathBuf)> {
        let secret = dir.join(format!("{}.key", self.name));
        let public = dir.join(format!("{}.pub", self.name));
        for path in [&secret, &public] {
            if path.exists() {
                return Err(Error::new(format!(
                    "{} exists: keys are never overwritten; choose another name or directory",
                    path.display()
                )));
            }
        }
        let io = |path: &Path, e: std::io::Error| {
            Error::new(format!("cannot write {}: {e}", path.display()))
        };
        {
            use std::{io::Write, os::unix::fs::OpenOptionsExt};
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .mode(0o600)
                .open(&secret)
                .map_err(|e| io(&secret, e))?;
            let line = format!("{SECRET_TAG} {} {}\n", hex(&self.key.to_bytes()), self.name);
            file.write_all(line.as_bytes())
                .map_err(|e| io(&secret, e))?;
        }
        std::fs::write(&public, self.public().to_line()).map_err(|e| io(&public, e))?;
        Ok((secret, public))
    }
}

/// The keys trusted in a registry directory.
pub struct TrustedKeys {
    dir: PathBuf,
}

impl TrustedKeys {
    /// The trusted keys of the registry at `registry`.
    pub fn of(registry: &Path) -> TrustedKeys {
        TrustedKeys {
            dir: registry.join(TRUSTED_DIR),
        }
    }

    /// Trusts the public key in `file` for the plugins named in `only` (every plugin
    /// when it is empty); returns it.
    pub fn add(&self, file: &Path, only: &[String]) -> Result<PublicKey> {
        let key = PublicKey::read(file)?;
        for name in only {
            check_name(name)?;
        }
        std::fs::create_dir_all(&self.dir)
            .map_err(|e| Error::new(format!("cannot create {}: {e}", self.dir.display())))?;
        let write = |path: PathBuf, text: String| {
            std::fs::write(&path, text)
                .map_err(|e| Error::new(format!("cannot write {}: {e}", path.display())))
        };
        let scope = self.scope_file(&key.id());
        match only.is_empty() {
            true => match std::fs::remove_file(&scope) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(Error::new(format!(
                        "cannot remove {}: {e}",
                        scope.display()
                    )))
                }
                _ => {}
            },
            false => write(scope, only.iter().map(|n| format!("{n}\n")).collect())?,
        }
        write(self.dir.join(format!("{}.pub", key.id())), key.to_line())?;
        Ok(key)
    }

    /// The file that limits a key to some plugins: one name a line.
    fn scope_file(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.plugins"))
    }

    /// The plugins the key `id` is trusted for: `None` for every plugin. A scope file
    /// that cannot be read trusts the key for none.
    pub fn scope(&self, id: &str) -> Option<Vec<String>> {
        let path = self.scope_file(id);
        if !path.exists() {
            return None;
        }
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        Some(
            text.lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .map(String::from)
                .collect(),
        )
    }

    /// Stops trusting the key with id `id`.
    pub fn remove(&self, id: &str) -> Result<()> {
        let path = self.dir.join(format!("{id}.pub"));
        match id.chars().all(|c| c.is_ascii_hexdigit()) && path.is_file() {
            true => {
                let _ = std::fs::remove_file(self.scope_file(id));
                std::fs::remove_file(&path)
                    .map_err(|e| Error::new(format!("cannot remove {}: {e}", path.display())))
            }
            false => Err(Error::new(format!(
                "no trusted key has id '{id}' (opof-host plugin trust lists them)"
            ))),
        }
    }

    /// Every trusted key; unreadable files are skipped.
    pub fn list(&self) -> Vec<PublicKey> {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        let mut keys: Vec<PublicKey> = entries
            .filter_map(|e| e.ok())
            .filter_map(|e| PublicKey::read(&e.path()).ok())
            .collect();
        keys.sort_by_key(PublicKey::id);
        keys
    }

    /// Judges the signatures of `statement` on a package of the plugin `plugin`. A key
    /// trusted for other plugins only counts as untrusted here. A signature by a
    /// trusted key that does not verify is an error whatever else signed: the package
    /// or the index was changed after signing.
    pub fn judge(
        &self,
        plugin: &str,
        statement: &str,
        signatures: &[PackageSignature],
    ) -> Result<Verdict> {
        let trusted = self.list();
        let mut untrusted = Vec::new();
        let mut good = None;
        for signature in signatures {
            let key = trusted.iter().find(|k| k.id() == signature.key_id);
            let scope = key.and_then(|k| self.scope(&k.id()));
            if let (Some(key), Some(scope)) = (key, &scope) {
                if !scope.iter().any(|name| name == plugin) {
                    untrusted.push(format!(
                        "{} ({}, trusted only for {})",
                        key.id(),
                        key.name,
                        match scope.is_empty() {
                            true => "no plugin".to_string(),
                            false => scope.join(", "),
                        }
                    ));
                    continue;
                }
            }
            match key {
                Some(key) if key.verifies(statement, &signature.signature) => {
                    good.get_or_insert_with(|| key.name.clone());
                }
                Some(key) => {
                    return Err(Error::new(format!(
                        "the signature by {} ({}) does not match this package: it was changed after signing, so it is refused",
                        key.id(),
                        key.name
                    )))
                }
                None => untrusted.push(format!("{} ({})", signature.key_id, signature.signer)),
            }
        }
        Ok(match (good, untrusted.is_empty()) {
            (Some(name), _) => Verdict::Trusted(name),
            (None, false) => Verdict::Untrusted(untrusted),
            (None, true) => Verdict::Unsigned,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signature_verifies_only_its_own_statement() {
        let key = SecretKey::generate("lab").unwrap();
        let said = statement("opof-x", "1.0.0", "x86_64-unknown-linux-gnu", "ab");
        let signature = key.sign(&said);
        let public = key.public();
        assert_eq!(signature.key_id, public.id());
        assert!(public.verifies(&said, &signature.signature));
        let other = statement("opof-x", "1.0.1", "x86_64-unknown-linux-gnu", "ab");
        assert!(!public.verifies(&other, &signature.signature));
        assert!(!public.verifies(&said, "00"));
        let stranger = SecretKey::generate("other").unwrap().public();
        assert!(!stranger.verifies(&said, &signature.signature));
    }

    #[test]
    fn key_files_round_trip_and_bad_ones_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let key = SecretKey::generate("lab").unwrap();
        let (secret, public) = key.write(dir.path()).unwrap();
        assert_eq!(PublicKey::read(&public).unwrap(), key.public());
        assert_eq!(SecretKey::read(&secret).unwrap().public(), key.public());
        let again = key.write(dir.path()).unwrap_err().to_string();
        assert!(again.contains("never overwritten"), "{again}");
        let message = PublicKey::read(&secret).unwrap_err().to_string();
        assert!(message.contains("is a secret key"), "{message}");
        let message = SecretKey::read(&public).unwrap_err().to_string();
        assert!(message.contains("not a secret key file"), "{message}");
        let junk = dir.path().join("junk.pub");
        std::fs::write(&junk, "opof-ed25519 zz lab\n").unwrap();
        let message = PublicKey::read(&junk).unwrap_err().to_string();
        assert!(message.contains("no valid ed25519 public key"), "{message}");
        assert!(SecretKey::generate("two words").is_err());
    }

    #[test]
    fn verdicts() {
        let dir = tempfile::tempdir().unwrap();
        let trusted = TrustedKeys::of(dir.path());
        let lab = SecretKey::generate("lab").unwrap();
        let other = SecretKey::generate("other").unwrap();
        let (_, lab_pub) = lab.write(dir.path()).unwrap();
        let said = statement("opof-x", "1.0.0", "t", "ab");
        assert_eq!(
            trusted.judge("opof-x", &said, &[]).unwrap(),
            Verdict::Unsigned
        );
        let by_lab = lab.sign(&said);
        assert!(matches!(
            trusted
                .judge("opof-x", &said, std::slice::from_ref(&by_lab))
                .unwrap(),
            Verdict::Untrusted(_)
        ));
        trusted.add(&lab_pub, &[]).unwrap();
        assert_eq!(trusted.list().len(), 1);
        assert_eq!(
            trusted
                .judge("opof-x", &said, &[other.sign(&said), by_lab.clone()])
                .unwrap(),
            Verdict::Trusted("lab".into())
        );
        let forged = PackageSignature {
            signature: other.sign(&said).signature,
            ..by_lab
        };
        let message = trusted
            .judge("opof-x", &said, &[forged])
            .unwrap_err()
            .to_string();
        assert!(message.contains("does not match"), "{message}");
        trusted.remove(&lab.public().id()).unwrap();
        assert!(trusted.list().is_empty());
        assert!(trusted.remove("../x").is_err());
    }

    #[test]
    fn a_key_trusted_for_some_plugins_signs_only_those() {
        let dir = tempfile::tempdir().unwrap();
        let trusted = TrustedKeys::of(dir.path());
        let lab = SecretKey::generate("lab").unwrap();
        let (_, lab_pub) = lab.write(dir.path()).unwrap();
        trusted.add(&lab_pub, &["opof-sbmp".into()]).unwrap();
        let ours = statement("opof-sbmp", "1.0.0", "t", "ab");
        let theirs = statement("opof-gc", "1.0.0", "t", "ab");
        assert_eq!(
            trusted
                .judge("opof-sbmp", &ours, &[lab.sign(&ours)])
                .unwrap(),
            Verdict::Trusted("lab".into())
        );
        let Verdict::Untrusted(why) = trusted
            .judge("opof-gc", &theirs, &[lab.sign(&theirs)])
            .unwrap()
        else {
            panic!("a key trusted for opof-sbmp signed opof-gc")
        };
        assert!(why[0].contains("trusted only for opof-sbmp"), "{why:?}");
        // Trusted again without names, it signs every plugin.
        trusted.add(&lab_pub, &[]).unwrap();
        assert!(matches!(
            trusted
                .judge("opof-gc", &theirs, &[lab.sign(&theirs)])
                .unwrap(),
            Verdict::Trusted(_)
        ));
        assert!(trusted.add(&lab_pub, &["bad name".into()]).is_err());
    }
}
