//! The `#[repr(C)]` mirrors of the SDK's plain-data types, and the conversions.
//!
//! Hot-path data (problems, parameters, outcomes, records) crosses as these stable
//! structs; descriptive data (manifests, infos) crosses as JSON text, so it can grow
//! fields without changing the ABI.

use abi_stable::{
    std_types::{ROption, RResult, RString, RVec, Tuple2},
    StableAbi,
};

use crate::{Outcome, Parameters, Problem, Record, Tensor};

/// A [`Tensor`] at the boundary.
#[repr(C)]
#[derive(StableAbi, Clone, Debug)]
pub struct RTensor {
    /// The extent of each dimension.
    pub shape: RVec<u64>,
    /// The values, row-major.
    pub data: RVec<f32>,
}

/// A [`Problem`] at the boundary.
#[repr(C)]
#[derive(StableAbi, Clone, Debug)]
pub struct RProblem {
    /// See [`Problem::id`].
    pub id: u64,
    /// See [`Problem::features`].
    pub features: RVec<RTensor>,
    /// See [`Problem::payload`].
    pub payload: RVec<u8>,
}

/// An [`Outcome`] at the boundary.
#[repr(C)]
#[derive(StableAbi, Clone, Debug)]
pub struct ROutcome {
    /// See [`Outcome::objective`].
    pub objective: f64,
    /// See [`Outcome::metrics`].
    pub metrics: RVec<Tuple2<RString, f64>>,
    /// See [`Outcome::artifact`].
    pub artifact: ROption<RVec<u8>>,
}

/// A [`Record`] at the boundary.
#[repr(C)]
#[derive(StableAbi, Clone, Debug)]
pub struct RRecord {
    /// See [`Record::proposal`].
    pub proposal: u64,
    /// See [`Record::problem`].
    pub problem: RProblem,
    /// See [`Record::parameters`].
    pub parameters: RVec<RTensor>,
    /// See [`Record::outcome`].
    pub outcome: RResult<ROutcome, RString>,
}

impl From<&Tensor> for RTensor {
    fn from(t: &Tensor) -> Self {
        RTensor {
            shape: t.shape.iter().map(|&d| d as u64).collect(),
            data: RVec::from_slice(&t.data),
        }
    }
}

impl From<&RTensor> for Tensor {
    fn from(t: &RTensor) -> Self {
        Tensor {
            shape: t.shape.iter().map(|&d| d as usize).collect(),
            data: t.data.to_vec(),
        }
    }
}

impl From<&Problem> for RProblem {
    fn from(p: &Problem) -> Self {
        RProblem {
            id: p.id,
            features: p.features.iter().map(RTensor::from).collect(),
            payload: RVec::from_slice(&p.payload),
        }
    }
}

impl From<&RProblem> for Problem {
    fn from(p: &RProblem) -> Self {
        Problem {
            id: p.id,
            features: p.features.iter().map(Tensor::from).collect(),
            payload: p.payload.to_vec(),
        }
    }
}

/// Parameters at the boundary: one tensor per space.
pub fn parameters_to_ffi(p: &Parameters) -> RVec<RTensor> {
    p.0.iter().map(RTensor::from).collect()
}

/// Parameters from the boundary.
pub fn parameters_from_ffi(p: &RVec<RTensor>) -> Parameters {
    Parameters(p.iter().map(Tensor::from).collect())
}

impl From<&Outcome> for ROutcome {
    fn from(o: &Outcome) -> Self {
        ROutcome {
            objective: o.objective,
            metrics: o
                .metrics
                .iter()
                .map(|(k, v)| Tuple2(RString::from(k.as_str()), *v))
                .collect(),
            artifact: o.artifact.as_ref().map(|a| RVec::from_slice(a)).into(),
        }
    }
}

impl From<&ROutcome> for Outcome {
    fn from(o: &ROutcome) -> Self {
        Outcome {
            objective: o.objective,
            metrics: o
                .metrics
                .iter()
                .map(|Tuple2(k, v)| (k.to_string(), *v))
                .collect(),
            artifact: o.artifact.as_ref().map(|a| a.to_vec()).into_option(),
        }
    }
}

impl From<&Record> for RRecord {
    fn from(r: &Record) -> Self {
        RRecord {
            proposal: r.proposal,
            problem: RProblem::from(&r.problem),
            parameters: parameters_to_ffi(&r.parameters),
            outcome: match &r.outcome {
                Ok(o) => RResult::ROk(ROutcome::from(o)),
                Err(e) => RResult::RErr(RString::from(e.as_str())),
            },
        }
    }
}

impl From<&RRecord> for Record {
    fn from(r: &RRecord) -> Self {
        Record {
            proposal: r.proposal,
            problem: Problem::from(&r.problem),
            parameters: parameters_from_ffi(&r.parameters),
            outcome: match &r.outcome {
                RResult::ROk(o) => Ok(Outcome::from(o)),
                RResult::RErr(e) => Err(e.to_string()),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_survive_the_round_trip() {
        let record = Record {
            proposal: 9,
            problem: Problem {
                id: 4,
                features: vec![Tensor::new(vec![2, 2], vec![1.0, 2.0, 3.0, 4.0]).unwrap()],
                payload: vec![1, 2, 3],
            },
            parameters: Parameters(vec![Tensor::vector(vec![0.5])]),
            outcome: Ok(Outcome::new(-0.5).with_metric("length", 3.0)),
        };
        assert_eq!(Record::from(&RRecord::from(&record)), record);
        let failed = Record {
            outcome: Err("boom".into()),
            ..record
        };
        assert_eq!(Record::from(&RRecord::from(&failed)), failed);
    }
}
