//! The run record, `run.mcap`, read back with the mcap crate: its channels, schemas and
//! message counts, the renders attached at the end, and the next file after a resume.

mod support;

use std::{collections::BTreeMap, path::Path};

use support::{arg, json, ok};

fn train(dir: &Path, calls: &str) {
    ok(&[
        "train",
        "--domain",
        "Maze2D[5]",
        "--algo",
        "random[batch=20]",
        "--calls",
        calls,
        "--eval-every",
        "1000",
        "--workers",
        "2",
        "--out",
        arg(dir),
    ]);
}

/// Messages per topic, and each topic's schema name and encoding.
fn read(
    path: &Path,
) -> (
    BTreeMap<String, Vec<serde_json::Value>>,
    BTreeMap<String, String>,
) {
    let bytes = std::fs::read(path).unwrap();
    let mut messages: BTreeMap<String, Vec<serde_json::Value>> = BTreeMap::new();
    let mut schemas = BTreeMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        let channel = &message.channel;
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        let parsed: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(parsed["type"], "object");
        assert_eq!(channel.message_encoding, "json");
        schemas.insert(channel.topic.clone(), schema.name.clone());
        messages
            .entry(channel.topic.clone())
            .or_default()
            .push(serde_json::from_slice(&message.data).unwrap());
    }
    (messages, schemas)
}

#[test]
fn the_record_holds_every_call_every_evaluation_and_renders() {
    let dir = tempfile::tempdir().unwrap();
    train(dir.path(), "3000");
    let path = dir.path().join("run.mcap");
    let (messages, schemas) = read(&path);
    assert_eq!(schemas["/calls"], "opof.Call");
    assert_eq!(schemas["/evaluations"], "opof.Evaluation");
    assert_eq!(schemas["/diagnostics"], "opof.Diagnostics");
    let calls = &messages["/calls"];
    assert_eq!(calls.len(), 3000);
    let mut numbers: Vec<u64> = calls.iter().map(|c| c["call"].as_u64().unwrap()).collect();
    numbers.sort();
    assert_eq!(numbers, (0..3000).collect::<Vec<_>>());
    let first = &calls[0];
    assert_eq!(first["parameters"].as_array().unwrap().len(), 25);
    assert!(first["objective"].as_f64().unwrap() < 0.0);
    assert!(first["metrics"]["expansions"].as_f64().is_some());
    assert!(first["worker"].as_u64().unwrap() < 2);
    assert!(first["duration_s"].as_f64().unwrap() >= 0.0);
    // The evaluations are those of summary.json, in order.
    let summary = json(&dir.path().join("summary.json"));
    let evals: Vec<f64> = messages["/evaluations"]
        .iter()
        .map(|e| e["objective"].as_f64().unwrap())
        .collect();
    let expected: Vec<f64> = summary["evals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["objective"].as_f64().unwrap())
        .collect();
    assert_eq!(evals, expected);
    assert!(messages["/diagnostics"][0]["candidates_scored"].is_number());
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a finished file");
    let names: Vec<&str> = summary
        .attachment_indexes
        .iter()
        .map(|a| a.name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "render/test-0.svg",
            "render/test-1.svg",
            "render/test-2.svg"
        ]
    );
    assert!(summary
        .attachment_indexes
        .iter()
        .all(|a| a.media_type == "image/svg+xml"));
}

#[test]
fn a_resumed_run_records_into_the_next_file() {
    let dir = tempfile::tempdir().unwrap();
    train(dir.path(), "2000");
    ok(&["resume", arg(dir.path()), "--calls", "3000"]);
    let (first, _) = read(&dir.path().join("run.mcap"));
    let (second, _) = read(&dir.path().join("run.1.mcap"));
    assert_eq!(first["/calls"].len(), 2000);
    assert_eq!(second["/calls"].len(), 1000);
    assert_eq!(first["/evaluations"].len(), 3);
    assert_eq!(second["/evaluations"].len(), 1);
}

#[test]
fn a_record_cut_short_is_readable_up_to_its_last_evaluation() {
    let dir = tempfile::tempdir().unwrap();
    train(dir.path(), "3000");
    let path = dir.path().join("run.mcap");
    let bytes = std::fs::read(&path).unwrap();
    // A crash leaves no summary and no footer: cut the file in the middle of its end.
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let last_chunk = summary
        .chunk_indexes
        .iter()
        .map(|c| c.chunk_start_offset)
        .max()
        .unwrap();
    let cut = &bytes[..last_chunk as usize];
    let evaluations = mcap::MessageStream::new(cut)
        .unwrap()
        .map_while(|m| m.ok())
        .filter(|m| m.channel.topic == "/evaluations")
        .count();
    assert!(evaluations >= 3, "{evaluations} evaluations survive");
}
