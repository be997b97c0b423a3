//! `run.mcap`: the run record. Every planner call, every evaluation and every training
//! diagnostic is a JSON message on its own channel, each channel with a JSON Schema, so
//! Foxglove (or any MCAP reader) plots the fields as they are; the domain's SVG renders
//! of a few test problems are attachments.
//!
//! Channels (message fields):
//! - `/calls`: `call` (proposal number), `worker`, `problem` (id), `parameters` (the
//!   flattened values), `objective` (null if the call failed), `metrics`, `duration_s`,
//!   `error` (null unless it failed);
//! - `/evaluations`: `calls`, `wall_s`, `objective`, `metrics`;
//! - `/diagnostics`: `calls`, then one number per diagnostic the algorithm reports;
//! - `/scene`: a `foxglove.SceneUpdate` per rendered test problem, one second of log
//!   time apart, for domains with a 3-D scene ([`foxglove`]).
//!
//! A channel is written into the file when its first message is.
//!
//! Messages are written in chunks; the current chunk is closed after every evaluation, so
//! a run that dies keeps a readable record up to its last evaluation. A resumed run writes
//! the next file, `run.1.mcap`, `run.2.mcap`...

use std::{
    collections::BTreeMap,
    fs::File,
    io::BufWriter,
    path::{Path, PathBuf},
    time::{SystemTime, UNIX_EPOCH},
};

use mcap::{records::MessageHeader, Attachment, Compression, WriteOptions, Writer};
use opof_sdk::{Diagnostics, Error, Record, Result};
use serde_json::{json, Value};

use crate::run::state::Evaluation;

pub mod foxglove;

/// The channel of every planner call.
pub const CALLS: &str = "/calls";
/// The channel of every evaluation.
pub const EVALUATIONS: &str = "/evaluations";
/// The channel of the algorithm's diagnostics.
pub const DIAGNOSTICS: &str = "/diagnostics";
/// The channel of the domain's 3-D scenes.
pub const SCENE: &str = "/scene";

/// A finished training call with where and how long it ran.
pub struct Call<'a> {
    /// The call's record.
    pub record: &'a Record,
    /// The worker that planned it.
    pub worker: usize,
    /// Planning time in seconds.
    pub duration_s: f64,
}

/// An open run record.
pub struct Recorder {
    writer: Writer<BufWriter<File>>,
    path: PathBuf,
    /// The channel id of each topic written so far.
    channels: BTreeMap<&'static str, u16>,
    sequence: u32,
}

fn schema(title: &str, properties: Value, extra: Option<Value>) -> Vec<u8> {
    let mut schema = json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        "type": "object",
        "properties": properties,
    });
    if let Some(extra) = extra {
        schema["additionalProperties"] = extra;
    }
    serde_json::to_vec(&schema).expect("a JSON value serializes")
}

/// The schema name and JSON Schema of a topic's messages.
fn topic_schema(topic: &str) -> (&'static str, Vec<u8>) {
    let number = json!({"type": "number"});
    let metrics = json!({"type": "object", "additionalProperties": {"type": "number"}});
    match topic {
        CALLS => (
            "opof.Call",
            schema(
                "opof.Call",
                json!({
                    "call": {"type": "integer"},
                    "worker": {"type": "integer"},
                    "problem": {"type": "integer"},
                    "parameters": {"type": "array", "items": {"type": "number"}},
                    "objective": {"type": ["number", "null"]},
                    "metrics": metrics,
                    "duration_s": number,
                    "error": {"type": ["string", "null"]},
                }),
                None,
            ),
        ),
        EVALUATIONS => (
            "opof.Evaluation",
            schema(
                "opof.Evaluation",
                json!({
                    "calls": {"type": "integer"},
                    "wall_s": number,
                    "objective": number,
                    "metrics": metrics,
                }),
                None,
            ),
        ),
        DIAGNOSTICS => (
            "opof.Diagnostics",
            schema(
                "opof.Diagnostics",
                json!({"calls": {"type": "integer"}}),
                Some(number),
            ),
        ),
        SCENE => (foxglove::SCENE_UPDATE, foxglove::scene_update_schema()),
        other => unreachable!("no schema for topic {other}"),
    }
}

fn now_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

impl Recorder {
    /// The first record file of `dir` that does not exist yet: `run.mcap`, then
    /// `run.1.mcap`, `run.2.mcap`...
    pub fn next_path(dir: &Path) -> PathBuf {
        let first = dir.join("run.mcap");
        if !first.exists() {
            return first;
        }
        (1..)
            .map(|i| dir.join(format!("run.{i}.mcap")))
            .find(|p| !p.exists())
            .expect("an unused name")
    }

    /// Creates the record file at `path`; each channel is added with its first message.
    pub fn create(path: &Path) -> Result<Self> {
        let failed = |e: &dyn std::fmt::Display| {
            Error::new(format!(
                "cannot write the run record {}: {e}",
                path.display()
            ))
        };
        let file = File::create(path).map_err(|e| failed(&e))?;
        let writer = WriteOptions::new()
            .compression(Some(Compression::Lz4))
            .create(BufWriter::new(file))
            .map_err(|e| failed(&e))?;
        Ok(Recorder {
            writer,
            path: path.to_path_buf(),
            channels: BTreeMap::new(),
            sequence: 0,
        })
    }

    /// The channel of `topic`, written into the file on first use.
    fn channel(&mut self, topic: &'static str) -> Result<u16> {
        if let Some(&id) = self.channels.get(topic) {
            return Ok(id);
        }
        let (name, data) = topic_schema(topic);
        let schema = self
            .writer
            .add_schema(name, "jsonschema", &data)
            .map_err(|e| self.failed(&e))?;
        let id = self
            .writer
            .add_channel(schema, topic, "json", &BTreeMap::new())
            .map_err(|e| self.failed(&e))?;
        self.channels.insert(topic, id);
        Ok(id)
    }

    fn write(&mut self, topic: &'static str, message: &Value) -> Result<()> {
        self.write_at(topic, message, now_ns())
    }

    fn write_at(&mut self, topic: &'static str, message: &Value, time: u64) -> Result<()> {
        let channel_id = self.channel(topic)?;
        let data = serde_json::to_vec(message).expect("a JSON value serializes");
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: time,
            publish_time: time,
        };
        self.writer
            .write_to_known_channel(&header, &data)
            .map_err(|e| self.failed(&e))
    }

    fn failed(&self, e: &dyn std::fmt::Display) -> Error {
        Error::new(format!(
            "cannot write the run record {}: {e}",
            self.path.display()
        ))
    }

    /// Records finished training calls.
    pub fn calls(&mut self, calls: &[Call<'_>]) -> Result<()> {
        for call in calls {
            let record = call.record;
            let (objective, metrics, error) = match &record.outcome {
                Ok(o) => (
                    json!(o.objective),
                    json!(o.metrics.iter().cloned().collect::<BTreeMap<String, f64>>()),
                    Value::Null,
                ),
                Err(e) => (Value::Null, json!({}), json!(e)),
            };
            let parameters: Vec<f32> = record
                .parameters
                .0
                .iter()
                .flat_map(|t| t.data.iter().copied())
                .collect();
            let message = json!({
                "call": record.proposal,
                "worker": call.worker,
                "problem": record.problem.id,
                "parameters": parameters,
                "objective": objective,
                "metrics": metrics,
                "duration_s": call.duration_s,
                "error": error,
            });
            self.write(CALLS, &message)?;
        }
        Ok(())
    }

    /// Records an evaluation and closes the current chunk, so that everything so far
    /// survives a crash.
    pub fn evaluation(&mut self, evaluation: &Evaluation) -> Result<()> {
        let message = json!({
            "calls": evaluation.calls,
            "wall_s": evaluation.wall_s,
            "objective": evaluation.objective,
            "metrics": evaluation.metrics,
        });
        self.write(EVALUATIONS, &message)?;
        self.writer.flush().map_err(|e| self.failed(&e))
    }

    /// Records the algorithm's diagnostics after `calls` calls.
    pub fn diagnostics(&mut self, calls: u64, diagnostics: &Diagnostics) -> Result<()> {
        let mut message = serde_json::Map::new();
        message.insert("calls".into(), json!(calls));
        for (name, value) in diagnostics {
            if value.is_finite() {
                message.insert(name.clone(), json!(value));
            }
        }
        self.write(DIAGNOSTICS, &Value::Object(message))
    }

    /// Records a 3-D scene at log time `time_ns` (nanoseconds since the Unix epoch); it
    /// replaces whatever scene came before it in a viewer.
    pub fn scene(&mut self, scene: &opof_sdk::scene::Scene, time_ns: u64) -> Result<()> {
        self.write_at(SCENE, &foxglove::scene_update(scene, time_ns), time_ns)
    }

    /// The current time in nanoseconds since the Unix epoch, as log times are.
    pub fn now_ns() -> u64 {
        now_ns()
    }

    /// Attaches an SVG picture.
    pub fn attach_svg(&mut self, name: &str, svg: &str) -> Result<()> {
        let time = now_ns();
        let attachment = Attachment {
            log_time: time,
            create_time: time,
            name: name.to_string(),
            media_type: "image/svg+xml".into(),
            data: std::borrow::Cow::Borrowed(svg.as_bytes()),
        };
        self.writer
            .attach(&attachment)
            .map_err(|e| self.failed(&e))?;
        self.writer.flush().map_err(|e| self.failed(&e))
    }

    /// Writes the summary and footer and closes the file.
    pub fn finish(mut self) -> Result<()> {
        self.writer.finish().map_err(|e| self.failed(&e))?;
        Ok(())
    }
}
