//! Problems, the features learners see, planner outcomes and call records.

use serde::{Deserialize, Serialize};

use crate::{Parameters, Tensor};

/// How one feature tensor of a problem is laid out, declared once by the domain.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FeatureSpec {
    /// What the feature is (`"board"`, `"particles"`...).
    pub name: String,
    /// Its layout.
    pub kind: FeatureKind,
}

/// The layout of a feature tensor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum FeatureKind {
    /// A flat vector of `len` values.
    Flat {
        /// Number of values.
        len: usize,
    },
    /// A permutation-invariant set of `n` items of `d` values each (shape `n × d`),
    /// such as belief particles.
    Set {
        /// Number of items.
        n: usize,
        /// Values per item.
        d: usize,
    },
}

impl FeatureKind {
    /// The shape of a tensor of this kind.
    pub fn shape(&self) -> Vec<usize> {
        match *self {
            FeatureKind::Flat { len } => vec![len],
            FeatureKind::Set { n, d } => vec![n, d],
        }
    }
}

/// One problem instance.
///
/// `features` are what learners see (described by the domain's [`FeatureSpec`]s);
/// `payload` is the domain's own encoding of the instance, opaque to the host and the
/// algorithms, from which the domain's planner rebuilds it. A problem is therefore
/// plain, serializable data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// An identifier, unique within its problem set (the index of a listed instance).
    pub id: u64,
    /// One tensor per [`FeatureSpec`] of the domain.
    pub features: Vec<Tensor>,
    /// The domain's encoding of the instance.
    #[serde(with = "bytes_as_base64")]
    pub payload: Vec<u8>,
}

/// What a planner call produced.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The value to maximise. Always finite.
    pub objective: f64,
    /// Further named measurements (path length, expansions...).
    pub metrics: Vec<(String, f64)>,
    /// Optional domain-specific bytes (a path, a trace) for rendering or records.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artifact: Option<Vec<u8>>,
}

impl Outcome {
    /// An outcome with an objective and no metrics.
    pub fn new(objective: f64) -> Self {
        Outcome {
            objective,
            metrics: Vec::new(),
            artifact: None,
        }
    }

    /// Adds a named metric.
    pub fn with_metric(mut self, name: impl Into<String>, value: f64) -> Self {
        self.metrics.push((name.into(), value));
        self
    }

    /// The value of a metric, if present.
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }
}

/// One planner call: which proposal was used, on what problem, and what came of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The number of the proposal used: proposals are numbered 0, 1, 2... in the order
    /// an algorithm's `propose` returned them over the whole run.
    pub proposal: u64,
    /// The problem planned on.
    pub problem: Problem,
    /// The parameters used.
    pub parameters: Parameters,
    /// The outcome, or the planner's error message if the call failed.
    pub outcome: Result<Outcome, String>,
}

/// Which problem distribution a problem set draws from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    /// Problems for training (shuffled, cycled).
    Train,
    /// The fixed problems evaluation runs on, in order.
    Test,
}

impl Split {
    /// `"train"` or `"test"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Split::Train => "train",
            Split::Test => "test",
        }
    }

    /// Parses `"train"` or `"test"`.
    pub fn parse(s: &str) -> Option<Split> {
        match s {
            "train" => Some(Split::Train),
            "test" => Some(Split::Test),
            _ => None,
        }
    }
}

/// Payload bytes are stored as base64 text in JSON, so records stay compact and readable.
mod bytes_as_base64 {
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

    pub fn serialize<S: Serializer>(bytes: &[u8], s: S) -> Result<S::Ok, S::Error> {
        let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
        for chunk in bytes.chunks(3) {
            let b = [
                chunk[0],
                *chunk.get(1).unwrap_or(&0),
                *chunk.get(2).unwrap_or(&0),
            ];
            let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
            for i in 0..4 {
                if i <= chunk.len() {
                    out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
                } else {
                    out.push('=');
                }
            }
        }
        s.serialize_str(&out)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<u8>, D::Error> {
        let text = String::deserialize(d)?;
        let mut out = Vec::with_capacity(text.len() / 4 * 3);
        let (mut acc, mut bits) = (0u32, 0);
        for c in text.bytes().filter(|&c| c != b'=') {
            let v = ALPHABET.iter().position(|&a| a == c).ok_or_else(|| {
                D::Error::custom(format!("invalid base64 character {:?}", c as char))
            })?;
            acc = acc << 6 | v as u32;
            bits += 6;
            if bits >= 8 {
                bits -= 8;
                out.push((acc >> bits & 0xff) as u8);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn problems_round_trip_through_json() {
        for payload in [vec![], vec![1], vec![1, 2], vec![0, 255, 7, 9, 200]] {
            let p = Problem {
                id: 3,
                features: vec![Tensor::vector(vec![1.0, 2.0])],
                payload,
            };
            let json = serde_json::to_string(&p).unwrap();
            assert_eq!(serde_json::from_str::<Problem>(&json).unwrap(), p);
        }
    }

    #[test]
    fn base64_matches_the_standard_alphabet() {
        let p = Problem {
            id: 0,
            features: vec![],
            payload: b"opof".to_vec(),
        };
        assert!(serde_json::to_string(&p).unwrap().contains("\"b3BvZg==\""));
    }
}
