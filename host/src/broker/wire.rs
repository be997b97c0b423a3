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

/// A call's outcome, from a worker to the host.
#[derive(Debug, Serialize, Deserialize)]
pub struct ResultMessage {
    /// The call's id.
    pub call: String,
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
