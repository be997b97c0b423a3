//! What a host and its isolated worker processes say to each other over pipes: frames
//! of a little-endian `u32` length and a JSON message, the SDK's plain-data types.

use std::io::{Read, Write};

use opof_sdk::{Outcome, Parameters, Problem};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// The largest frame accepted: a corrupt length must not allocate gigabytes.
pub const MAX_FRAME: usize = 1 << 30;

/// From the host to a worker.
#[derive(Debug, Serialize, Deserialize)]
pub enum Request {
    /// Plan one call.
    Plan {
        /// The problem.
        problem: Problem,
        /// Validated parameters.
        parameters: Parameters,
        /// The call's seed.
        seed: u64,
    },
}

/// From a worker to the host.
#[derive(Debug, Serialize, Deserialize)]
pub enum Response {
    /// The worker loaded the plugin and created its planner.
    Ready,
    /// It could not; the message says why.
    Failed(String),
    /// The result of one `Plan`.
    Planned(Result<Outcome, String>),
}

/// Writes one frame.
pub fn write_frame(out: &mut impl Write, message: &impl Serialize) -> std::io::Result<()> {
    let bytes = serde_json::to_vec(message).map_err(std::io::Error::other)?;
    out.write_all(&(bytes.len() as u32).to_le_bytes())?;
    out.write_all(&bytes)?;
    out.flush()
}

/// Reads one frame; `Ok(None)` at a clean end of the stream.
pub fn read_frame<T: DeserializeOwned>(input: &mut impl Read) -> std::io::Result<Option<T>> {
    let mut length = [0u8; 4];
    match input.read_exact(&mut length) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(None),
        Err(e) => return Err(e),
    }
    let length = u32::from_le_bytes(length) as usize;
    if length > MAX_FRAME {
        return Err(std::io::Error::other(format!(
            "a frame of {length} bytes is larger than the {MAX_FRAME} allowed"
        )));
    }
    let mut bytes = vec![0u8; length];
    input.read_exact(&mut bytes)?;
    serde_json::from_slice(&bytes)
        .map(Some)
        .map_err(std::io::Error::other)
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::Tensor;

    #[test]
    fn frames_round_trip_and_end_cleanly() {
        let mut buffer = Vec::new();
        let request = Request::Plan {
            problem: Problem {
                id: 7,
                features: vec![Tensor::vector(vec![1.5, -2.0])],
                payload: vec![1, 2, 3],
            },
            parameters: Parameters(vec![Tensor::vector(vec![0.25])]),
            seed: 42,
        };
        write_frame(&mut buffer, &request).unwrap();
        write_frame(&mut buffer, &Response::Planned(Err("no".into()))).unwrap();
        let mut input = &buffer[..];
        let Some(Request::Plan { problem, seed, .. }) = read_frame(&mut input).unwrap() else {
            panic!("a request")
        };
        assert_eq!((problem.id, problem.payload, seed), (7, vec![1, 2, 3], 42));
        let response: Option<Response> = read_frame(&mut input).unwrap();
        assert!(matches!(response, Some(Response::Planned(Err(m))) if m == "no"));
        assert!(read_frame::<Response>(&mut input).unwrap().is_none());
    }

    #[test]
    fn corrupt_frames_are_errors_not_panics() {
        let mut huge = &(u32::MAX).to_le_bytes()[..];
        assert!(read_frame::<Response>(&mut huge).is_err());
        let mut bytes = 3u32.to_le_bytes().to_vec();
        bytes.extend_from_slice(b"{{{");
        assert!(read_frame::<Response>(&mut &bytes[..]).is_err());
        let mut short = &[5u8, 0, 0, 0, b'{'][..];
        assert!(read_frame::<Response>(&mut short).is_err());
    }
}
