//! The frames the plugin and its Python worker processes exchange (the other end is
//! `python/opof_rs/_worker.py`).
//!
//! A frame is a little-endian `u32`, the length of a JSON header, the header, then the
//! binary blobs whose lengths the header lists under `"blobs"`. Tensors travel as
//! `{"shape": [...], "blob": i}` with their values as little-endian `f32` in blob `i`;
//! a problem's payload is a blob of its own. A reply has `"ok"`, and `"error"` (the
//! last line of the Python traceback) when the request failed.

use std::io::{Read, Write};

use opof_sdk::{bail, Error, Outcome, Parameters, PlannerCall, Problem, Result, Tensor};
use serde::Serialize;
use serde_json::{json, Value as Json};

/// The protocol version both ends check in their first exchange.
pub const PROTOCOL: u32 = 1;

/// The largest header accepted: far above any real one, so that a corrupt length
/// cannot make the plugin allocate without bound.
const MAX_HEADER: usize = 64 << 20;

/// The most bytes of blobs one frame may announce (a domain's whole problem list
/// comes in one frame).
const MAX_FRAME_BLOBS: u64 = 1 << 30;

/// The most blobs one frame may have.
const MAX_BLOBS: usize = 1 << 20;

/// What a blob's buffer grows by: memory follows the bytes that arrive, not the
/// length announced.
const BLOB_CHUNK: u64 = 1 << 20;

/// A frame: its header and blobs.
#[derive(Debug, Default, PartialEq)]
pub struct Frame {
    /// The JSON header (without `"blobs"` on the way out: [`Frame::write`] adds it).
    pub header: Json,
    /// The blobs, in order.
    pub blobs: Vec<Vec<u8>>,
}

impl Frame {
    /// A request with no blobs yet.
    pub fn request(header: Json) -> Self {
        Frame {
            header,
            blobs: Vec::new(),
        }
    }

    /// Writes the frame.
    pub fn write(&self, out: &mut impl Write) -> std::io::Result<()> {
        let mut header = self.header.clone();
        if let Json::Object(map) = &mut header {
            let lengths = self.blobs.iter().map(|b| json!(b.len())).collect();
            map.insert("blobs".into(), Json::Array(lengths));
        }
        write_framed(out, &header, self.blobs.iter().map(Vec::as_slice))
    }

    /// Reads a frame; `Ok(None)` at the end of the stream before a frame begins.
    pub fn read(input: &mut impl Read) -> Result<Option<Frame>> {
        let mut length = [0u8; 4];
        let mut filled = 0;
        while filled < 4 {
            match input.read(&mut length[filled..]) {
                Ok(0) if filled == 0 => return Ok(None),
                Ok(0) => bail!("the Python worker's reply is cut short"),
                Ok(n) => filled += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => bail!("cannot read from the Python worker: {e}"),
            }
        }
        let length = u32::from_le_bytes(length) as usize;
        if length > MAX_HEADER {
            bail!("the Python worker sent a header of {length} bytes: is something else writing to its standard output?");
        }
        let mut text = vec![0; length];
        read_all(input, &mut text)?;
        let header: Json = serde_json::from_slice(&text).map_err(|e| {
            Error::new(format!("the Python worker sent a header that is not JSON ({e}): is something else writing to its standard output?"))
        })?;
        let lengths = (header["blobs"].as_array().into_iter().flatten())
            .map(|n| n.as_u64())
            .collect::<Option<Vec<u64>>>()
            .ok_or_else(|| Error::new("the Python worker sent a bad blob length"))?;
        let total = lengths.iter().try_fold(0u64, |sum, &n| sum.checked_add(n));
        if lengths.len() > MAX_BLOBS || total.is_none_or(|t| t > MAX_FRAME_BLOBS) {
            bail!(
                "the Python worker announced {} blobs of {} bytes in one frame, more than the {MAX_BLOBS} blobs and {} MiB allowed",
                lengths.len(),
                total.map_or("too many".to_string(), |t| t.to_string()),
                MAX_FRAME_BLOBS >> 20
            );
        }
        let mut blobs = Vec::with_capacity(lengths.len());
        for length in lengths {
            let mut blob = Vec::new();
            let mut left = length;
            while left > 0 {
                let chunk = left.min(BLOB_CHUNK);
                let start = blob.len();
                blob.resize(start + chunk as usize, 0);
                read_all(input, &mut blob[start..])?;
                left -= chunk;
            }
            blobs.push(blob);
        }
        Ok(Some(Frame { header, blobs }))
    }

    /// The header's `"error"` as an `Err` if the request failed.
    pub fn check(self) -> Result<Frame> {
        match self.header["ok"].as_bool() {
            Some(true) => Ok(self),
            _ => Err(Error::new(
                self.header["error"]
                    .as_str()
                    .unwrap_or("the Python worker sent a reply without \"ok\""),
            )),
        }
    }

    /// The tensor a JSON reference of this frame points at.
    pub fn read_tensor(&self, reference: &Json) -> Result<Tensor> {
        let bad = || Error::new(format!("the Python worker sent a bad tensor {reference}"));
        let shape: Vec<usize> =
            serde_json::from_value(reference["shape"].clone()).map_err(|_| bad())?;
        let bytes = self.blob_at(&reference["blob"]).ok_or_else(bad)?;
        if bytes.len() % 4 != 0 {
            return Err(bad());
        }
        let data = (bytes.chunks_exact(4))
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        Tensor::new(shape, data)
    }

    /// The problem a JSON form of this frame describes.
    pub fn read_problem(&self, problem: &Json) -> Result<Problem> {
        let bad = || Error::new("the Python worker sent a bad problem");
        let features = (problem["features"].as_array().ok_or_else(bad)?)
            .iter()
            .map(|t| self.read_tensor(t))
            .collect::<Result<_>>()?;
        Ok(Problem {
            id: problem["id"].as_u64().ok_or_else(bad)?,
            features,
            payload: self.blob_at(&problem["payload"]).ok_or_else(bad)?.to_vec(),
        })
    }

    /// The outcome of a `plan` reply.
    pub fn read_outcome(&self) -> Result<Outcome> {
        outcome_of(&self.header)
    }

    /// The outcomes of a `plan_batch` reply to `calls` calls, one per call: a call
    /// whose planner failed is that call's `Err`.
    pub fn read_outcomes(&self, calls: usize) -> Vec<Result<Outcome>> {
        let results = (self.header["results"].as_array().into_iter().flatten())
            .map(|result| match result["ok"].as_bool() {
                Some(true) => outcome_of(result),
                _ => {
                    Err(Error::new(result["error"].as_str().unwrap_or(
                        "the Python worker sent a result without \"ok\"",
                    )))
                }
            })
            .collect();
        opof_sdk::util::one_per_call(results, calls, "the Python worker")
    }

    fn blob_at(&self, index: &Json) -> Option<&[u8]> {
        self.blobs.get(index.as_u64()? as usize).map(Vec::as_slice)
    }
}

/// What the plugin sends a worker: a [`Frame`], or a [`Plan`] of planner calls.
pub trait Outgoing {
    /// Writes it as one frame.
    fn write_to(&self, out: &mut dyn Write) -> std::io::Result<()>;
}

impl Outgoing for Frame {
    fn write_to(&self, mut out: &mut dyn Write) -> std::io::Result<()> {
        self.write(&mut out)
    }
}

/// Writes a frame: the header's length and text, then the blobs, and flushes.
fn write_framed<'a>(
    out: &mut impl Write,
    header: &impl Serialize,
    blobs: impl Iterator<Item = &'a [u8]>,
) -> std::io::Result<()> {
    let text = serde_json::to_vec(header).map_err(std::io::Error::other)?;
    out.write_all(&(text.len() as u32).to_le_bytes())?;
    out.write_all(&text)?;
    for blob in blobs {
        out.write_all(blob)?;
    }
    out.flush()
}

/// A tensor in a request's header: its shape and the blob of its values.
#[derive(Serialize)]
struct WireTensor<'a> {
    shape: &'a [usize],
    blob: usize,
}

/// A problem in a request's header.
#[derive(Serialize)]
struct WireProblem<'a> {
    id: u64,
    features: Vec<WireTensor<'a>>,
    payload: usize,
}

/// A planner call in a request's header.
#[derive(Serialize)]
struct WireCall<'a> {
    problem: WireProblem<'a>,
    parameters: Vec<WireTensor<'a>>,
    seed: u64,
}

/// A `plan` request (one call, its fields in the header) or a `plan_batch` request
/// (`"calls"`), serialised from the calls as they are: no JSON tree is built and no
/// payload copied, which is most of what a call costs the plugin.
pub struct Plan<'a> {
    calls: Vec<WireCall<'a>>,
    /// The blobs in order: a payload's bytes, or a tensor's values.
    blobs: Vec<Blob<'a>>,
    batch: bool,
}

enum Blob<'a> {
    Bytes(&'a [u8]),
    Values(&'a [f32]),
}

impl Blob<'_> {
    fn len(&self) -> usize {
        match self {
            Blob::Bytes(b) => b.len(),
            Blob::Values(v) => 4 * v.len(),
        }
    }
}

impl<'a> Plan<'a> {
    /// A `plan` request for one call.
    pub fn one(problem: &'a Problem, parameters: &'a Parameters, seed: u64) -> Self {
        let mut plan = Plan {
            calls: Vec::with_capacity(1),
            blobs: Vec::new(),
            batch: false,
        };
        plan.add(problem, parameters, seed);
        plan
    }

    /// A `plan_batch` request for `calls`.
    pub fn batch(calls: &'a [PlannerCall]) -> Self {
        let mut plan = Plan {
            calls: Vec::with_capacity(calls.len()),
            blobs: Vec::new(),
            batch: true,
        };
        for c in calls {
            plan.add(&c.problem, &c.parameters, c.seed);
        }
        plan
    }

    fn add(&mut self, problem: &'a Problem, parameters: &'a Parameters, seed: u64) {
        let features = problem.features.iter().map(|t| self.tensor(t)).collect();
        self.blobs.push(Blob::Bytes(&problem.payload));
        let payload = self.blobs.len() - 1;
        let parameters = parameters.0.iter().map(|t| self.tensor(t)).collect();
        self.calls.push(WireCall {
            problem: WireProblem {
                id: problem.id,
                features,
                payload,
            },
            parameters,
            seed,
        });
    }

    fn tensor(&mut self, tensor: &'a Tensor) -> WireTensor<'a> {
        self.blobs.push(Blob::Values(&tensor.data));
        WireTensor {
            shape: &tensor.shape,
            blob: self.blobs.len() - 1,
        }
    }
}

impl Outgoing for Plan<'_> {
    fn write_to(&self, mut out: &mut dyn Write) -> std::io::Result<()> {
        #[derive(Serialize)]
        struct One<'b> {
            op: &'static str,
            #[serde(flatten)]
            call: &'b WireCall<'b>,
            blobs: Vec<usize>,
        }
        #[derive(Serialize)]
        struct Batch<'b> {
            op: &'static str,
            calls: &'b [WireCall<'b>],
            blobs: Vec<usize>,
        }
        let blobs = self.blobs.iter().map(Blob::len).collect();
        // Values as little-endian bytes, all of them in one buffer.
        let mut values = Vec::new();
        let mut ranges = Vec::with_capacity(self.blobs.len());
        for blob in &self.blobs {
            if let Blob::Values(v) = blob {
                let start = values.len();
                values.extend(v.iter().flat_map(|x| x.to_le_bytes()));
                ranges.push(start..values.len());
            }
        }
        let mut ranges = ranges.into_iter();
        let bytes = self.blobs.iter().map(|blob| match blob {
            Blob::Bytes(b) => *b,
            Blob::Values(_) => &values[ranges.next().expect("one range per tensor")],
        });
        match (self.batch, self.calls.as_slice()) {
            (false, [call]) => write_framed(
                &mut out,
                &One {
                    op: "plan",
                    call,
                    blobs,
                },
                bytes,
            ),
            _ => write_framed(
                &mut out,
                &Batch {
                    op: "plan_batch",
                    calls: &self.calls,
                    blobs,
                },
                bytes,
            ),
        }
    }
}

/// The outcome a reply (or one result of a batch) describes: `"objective"` and
/// `"metrics"`.
fn outcome_of(reply: &Json) -> Result<Outcome> {
    let objective = reply["objective"]
        .as_f64()
        .ok_or_else(|| Error::new("the Python worker's reply has no objective"))?;
    if !objective.is_finite() {
        bail!("the Python planner's objective is {objective}, not a finite number");
    }
    let metrics = serde_json::from_value(reply["metrics"].clone())
        .map_err(|_| Error::new("the Python worker's metrics are not [name, value] pairs"))?;
    Ok(Outcome {
        objective,
        metrics,
        artifact: None,
    })
}

fn read_all(input: &mut impl Read, buffer: &mut [u8]) -> Result<()> {
    input
        .read_exact(buffer)
        .map_err(|e| Error::new(format!("the Python worker's reply is cut short ({e})")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_round_trip_with_their_blobs() {
        let mut frame = Frame::request(json!({"op": "create", "args": {"size": 5}}));
        frame.blobs.push(vec![9, 8, 7]);
        let mut bytes = Vec::new();
        frame.write(&mut bytes).unwrap();
        let back = Frame::read(&mut bytes.as_slice()).unwrap().unwrap();
        assert_eq!(back.header["args"]["size"], 5);
        assert_eq!(back.header["blobs"], json!([3]));
        assert_eq!(back.blobs, vec![vec![9, 8, 7]]);
        assert_eq!(Frame::read(&mut &[][..]).unwrap(), None);
    }

    #[test]
    fn plan_requests_carry_their_calls_problems_parameters_and_seeds() {
        let problem = Problem {
            id: 3,
            features: vec![Tensor::new(vec![2, 2], vec![1.0, -2.5, 0.0, 4.0]).unwrap()],
            payload: vec![9, 8, 7],
        };
        let parameters = Parameters(vec![Tensor::new(vec![1, 2], vec![0.25, 0.75]).unwrap()]);
        let written = |request: &dyn Outgoing| {
            let mut bytes = Vec::new();
            request.write_to(&mut bytes).unwrap();
            Frame::read(&mut bytes.as_slice()).unwrap().unwrap()
        };
        let one = written(&Plan::one(&problem, &parameters, 7));
        assert_eq!(one.header["op"], "plan");
        assert_eq!(one.header["seed"], 7);
        assert_eq!(one.header["blobs"], json!([16, 3, 8]));
        assert_eq!(one.read_problem(&one.header["problem"]).unwrap(), problem);
        let read = one.read_tensor(&one.header["parameters"][0]).unwrap();
        assert_eq!(read, parameters.0[0]);
        let calls: Vec<PlannerCall> = (0..3)
            .map(|seed| PlannerCall {
                problem: problem.clone(),
                parameters: parameters.clone(),
                seed,
            })
            .collect();
        let batch = written(&Plan::batch(&calls));
        assert_eq!(batch.header["op"], "plan_batch");
        let wire = batch.header["calls"].as_array().unwrap();
        assert_eq!(wire.len(), 3);
        for (i, call) in wire.iter().enumerate() {
            assert_eq!(call["seed"], i);
            assert_eq!(batch.read_problem(&call["problem"]).unwrap(), problem);
            let read = batch.read_tensor(&call["parameters"][0]).unwrap();
            assert_eq!(read, parameters.0[0]);
        }
    }

    #[test]
    fn damaged_frames_are_errors() {
        let mut bytes = Vec::new();
        Frame::request(json!({"ok": true}))
            .write(&mut bytes)
            .unwrap();
        for cut in 1..bytes.len() {
            assert!(Frame::read(&mut &bytes[..cut]).is_err(), "cut at {cut}");
        }
        let huge = (u32::MAX).to_le_bytes();
        assert!(Frame::read(&mut &huge[..]).is_err());
        let text = b"hello world";
        let mut framed = (text.len() as u32).to_le_bytes().to_vec();
        framed.extend_from_slice(text);
        let e = Frame::read(&mut framed.as_slice()).unwrap_err().to_string();
        assert!(e.contains("not JSON"), "{e}");
    }

    /// A frame whose header announces `blobs` and that then ends.
    fn announcing(blobs: Json) -> Vec<u8> {
        let text = serde_json::to_vec(&json!({"ok": true, "blobs": blobs})).unwrap();
        let mut bytes = (text.len() as u32).to_le_bytes().to_vec();
        bytes.extend_from_slice(&text);
        bytes
    }

    #[test]
    fn announced_lengths_are_bounded_and_never_reserved_ahead() {
        // One blob of 1 GiB announced, three bytes sent: cut short, without reserving
        // the gigabyte first.
        let mut cut = announcing(json!([1u64 << 30]));
        cut.extend_from_slice(&[1, 2, 3]);
        let e = Frame::read(&mut cut.as_slice()).unwrap_err().to_string();
        assert!(e.contains("cut short"), "{e}");
        for blobs in [
            json!([1u64 << 31]),
            json!([u64::MAX, 2]),
            json!(vec![0; MAX_BLOBS + 1]),
        ] {
            let e = Frame::read(&mut announcing(blobs).as_slice())
                .unwrap_err()
                .to_string();
            assert!(e.contains("allowed"), "{e}");
        }
        let e = Frame::read(&mut announcing(json!([-1])).as_slice())
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad blob length"), "{e}");
    }

    #[test]
    fn replies_carry_errors_and_outcomes() {
        let failed = Frame::request(json!({"ok": false, "error": "ValueError: no"}));
        assert_eq!(failed.check().unwrap_err().to_string(), "ValueError: no");
        let planned =
            Frame::request(json!({"ok": true, "objective": -0.5, "metrics": [["steps", 3.0]]}));
        let outcome = planned.check().unwrap().read_outcome().unwrap();
        assert_eq!(outcome, Outcome::new(-0.5).with_metric("steps", 3.0));
    }

    #[test]
    fn a_batch_reply_carries_one_result_per_call() {
        let reply = Frame::request(json!({"ok": true, "results": [
            {"ok": true, "objective": -0.5, "metrics": [["steps", 3.0]]},
            {"ok": false, "error": "ValueError: no (walk.py:3)"},
            {"ok": true, "objective": 2.0, "metrics": []},
        ]}));
        let outcomes = reply.read_outcomes(3);
        assert_eq!(
            outcomes[0].as_ref().unwrap(),
            &Outcome::new(-0.5).with_metric("steps", 3.0)
        );
        assert_eq!(
            outcomes[1].as_ref().unwrap_err().to_string(),
            "ValueError: no (walk.py:3)"
        );
        assert_eq!(outcomes[2].as_ref().unwrap(), &Outcome::new(2.0));
        // Another number of results than calls fails every call, saying so.
        for outcome in reply.read_outcomes(2) {
            let e = outcome.unwrap_err().to_string();
            assert!(e.contains("answered 2 calls with 3 results"), "{e}");
        }
    }
}
