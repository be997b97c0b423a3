//! What crosses the wire: JSON messages of the SDK's plain-data types, checked when
//! they are read like every frame of `--isolate`.

use opof_sdk::Outcome;
use serde::{Deserialize, Serialize};

use crate::isolate::protocol::Request;

/// The largest message read: the server's own limit (`max_payload`, 1 MiB by
/// default) normally refuses larger ones first.
pub const MAX_MESSAGE: usize = 64 << 20;

/// A planner call, from a host to the workers.
#[derive(Debug, Serialize, Deserialize)]
pub struct CallMessage {
    /// The call's id, unique over every run and session: `<run>.<session>.<n>`.
    pub call: String,
    /// A secret of this call (128 random bits in hex) that its result must echo: call
    /// ids can be guessed, but only a worker that was delivered the call knows it.
    pub token: String,
    /// The run, whose result subject the outcome goes to.
    pub run: String,
    /// The domain's plugin name.
    pub plugin: String,
    /// The plugin's version; a worker runs the call only with exactly this one.
    pub version: String,
    /// The domain's spec.
    pub domain: String,
    /// The longest the call may take, in seconds, if the run sets a limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timeout_s: Option<f64>,
    /// The call itself, as an isolated worker process receives it.
    pub request: Request,
}

/// The longest call id read (a run id, a session and a number take about 40 bytes).
pub const MAX_CALL_ID: usize = 128;

impl CallMessage {
    /// Refuses a call whose ids could not be used as they are: the run becomes a
    /// subject token (`opof.result.<run>`) and the call id a message-id header, so the
    /// run must be one non-empty token of letters, digits, `-` and `_`, and the call id
    /// `<run>.` followed by such tokens, at most [`MAX_CALL_ID`] bytes; the call must
    /// have come on its run's subject (`subject` ends with `.<run>`).
    pub fn check(&self, subject: &str) -> Result<(), String> {
        let is_token = |t: &str| {
            !t.is_empty()
                && t.bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
        };
        if !is_token(&self.run) {
            return Err(format!(
                "a call whose run id {:?} is not one subject token",
                self.run
            ));
        }
        let rest = self
            .call
            .strip_prefix(&self.run)
            .and_then(|r| r.strip_prefix('.'));
        let well_formed =
            self.call.len() <= MAX_CALL_ID && rest.is_some_and(|r| r.split('.').all(is_token));
        if !well_formed {
            return Err(format!(
                "a call whose id {:?} is not <run>.<session>.<n> of its run",
                self.call.chars().take(MAX_CALL_ID).collect::<String>()
            ));
        }
        if !subject
            .strip_suffix(&self.run)
            .is_some_and(|s| s.ends_with('.'))
        {
            return Err(format!("a call of run {} published on {subject}", self.run));
        }
        Ok(())
    }
}

/// A call's outcome, from a worker to the host.
#[derive(Debug, Serialize, Deserialize)]
pub struct ResultMessage {
    /// The call's id.
    pub call: String,
    /// The call's [`CallMessage::token`].
    #[serde(default)]
    pub token: String,
    /// The worker that ran it.
    pub worker: String,
    /// Seconds the planner ran, as the worker measured them.
    pub duration_s: f64,
    /// The outcome, or why the call failed.
    pub outcome: Result<Outcome, String>,
}

/// A worker's answer to a host's ping.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Hello {
    /// The worker's name (host name and process id).
    pub worker: String,
    /// How many calls it runs at once.
    pub slots: usize,
    /// The domain plugins it has: name and version.
    pub plugins: Vec<(String, String)>,
}

/// A fresh [`CallMessage::token`].
pub fn call_token() -> String {
    use std::hash::{BuildHasher, Hasher};
    let mut bytes = [0u8; 16];
    // The system's random source; should it fail, SipHash under std's randomly keyed
    // RandomState (itself seeded from the system once per thread).
    if getrandom::getrandom(&mut bytes).is_err() {
        for half in bytes.chunks_exact_mut(8) {
            let mut hasher = std::collections::hash_map::RandomState::new().build_hasher();
            hasher.write_u64(0);
            half.copy_from_slice(&hasher.finish().to_le_bytes());
        }
    }
    crate::plugins::registry::package::hex(&bytes)
}

/// Encodes a message.
pub fn encode(message: &impl Serialize) -> bytes::Bytes {
    serde_json::to_vec(message)
        .expect("wire messages are plain data")
        .into()
}

/// Decodes a message, refusing one larger than [`MAX_MESSAGE`].
pub fn decode<T: serde::de::DeserializeOwned>(payload: &[u8]) -> Result<T, String> {
    if payload.len() > MAX_MESSAGE {
        return Err(format!(
            "a message of {} bytes is larger than the {MAX_MESSAGE} allowed",
            payload.len()
        ));
    }
    serde_json::from_slice(payload).map_err(|e| format!("an unreadable message ({e})"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::{Parameters, Problem};

    fn call(run: &str, id: &str) -> CallMessage {
        CallMessage {
            call: id.to_string(),
            token: "00".repeat(16),
            run: run.to_string(),
            plugin: "opof-fixture".to_string(),
            version: "0.1.0".to_string(),
            domain: "Bowl".to_string(),
            timeout_s: None,
            request: Request::Plan {
                problem: Problem {
                    id: 0,
                    features: Vec::new(),
                    payload: Vec::new(),
                },
                parameters: Parameters(Vec::new()),
                seed: 0,
            },
        }
    }

    #[test]
    fn ids_that_would_break_a_subject_or_a_header_are_refused() {
        let subject = "opof.call.opof-fixture.0_1_0.r1";
        assert!(call("r1", "r1.s0.17").check(subject).is_ok());
        for (run, id) in [
            ("", "r1.s0.17"),
            ("r.1", "r.1.s0.17"),
            ("r*", "r*.s0.1"),
            ("r1", "r1.s0.1\r\nX-Evil: 1"),
            ("r1", "r1"),
            ("r1", "r1..1"),
            ("r1", "r2.s0.1"),
            ("r1", &format!("r1.{}", "9".repeat(200))),
            ("r 1", "r 1.s.1"),
        ] {
            assert!(call(run, id).check(subject).is_err(), "{run:?} {id:?}");
        }
        let message = call("r2", "r2.s0.1").check(subject).unwrap_err();
        assert!(message.contains("published on"), "{message}");
    }
}
