//! The `#[repr(C)]` mirrors of the SDK's plain-data types, and the conversions.
//!
//! Hot-path data (problems, parameters, outcomes, records) crosses as these stable
//! structs; descriptive data (manifests, infos) crosses as JSON text, so it can grow
//! fields without changing the ABI.

use abi_stable::{
    std_types::{ROption, RResult, RString, RVec, Tuple2, Tuple3},
    StableAbi,
};

use crate::{Error, Outcome, Parameters, PlannerCall, Problem, Record, Result, Tensor};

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

impl TryFrom<&RTensor> for Tensor {
    type Error = Error;

    /// Checks that the shape and the data agree: whatever crosses the boundary is
    /// checked, not trusted.
    fn try_from(t: &RTensor) -> Result<Self> {
        let shape = (t.shape.iter())
            .map(|&d| {
                usize::try_from(d)
                    .map_err(|_| Error::new(format!("a tensor dimension of {d} is too large")))
            })
            .collect::<Result<Vec<usize>>>()?;
        Tensor::new(shape, t.data.to_vec())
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

impl TryFrom<&RProblem> for Problem {
    type Error = Error;

    fn try_from(p: &RProblem) -> Result<Self> {
        let features = (p.features.iter().enumerate())
            .map(|(i, t)| {
                Tensor::try_from(t).map_err(|e| e.context(format!("problem {}, feature {i}", p.id)))
            })
            .collect::<Result<_>>()?;
        Ok(Problem {
            id: p.id,
            features,
            payload: p.payload.to_vec(),
        })
    }
}

/// Parameters at the boundary: one tensor per space.
pub fn parameters_to_ffi(p: &Parameters) -> RVec<RTensor> {
    p.0.iter().map(RTensor::from).collect()
}

/// Parameters from the boundary, each tensor checked for agreeing shape and data.
pub fn parameters_from_ffi(p: &RVec<RTensor>) -> Result<Parameters> {
    (p.iter().enumerate())
        .map(|(i, t)| Tensor::try_from(t).map_err(|e| e.context(format!("parameters, space {i}"))))
        .collect::<Result<_>>()
        .map(Parameters)
}

/// A [`crate::PlannerCall`] at the boundary: problem, parameters, seed.
pub type RPlannerCall = Tuple3<RProblem, RVec<RTensor>, u64>;

/// Planner calls at the boundary.
pub fn calls_to_ffi(calls: &[PlannerCall]) -> RVec<RPlannerCall> {
    (calls.iter())
        .map(|c| {
            Tuple3(
                RProblem::from(&c.problem),
                parameters_to_ffi(&c.parameters),
                c.seed,
            )
        })
        .collect()
}

/// Planner calls from the boundary, each checked as [`Problem`] and [`Parameters`] are.
pub fn calls_from_ffi(calls: &RVec<RPlannerCall>) -> Result<Vec<PlannerCall>> {
    (calls.iter())
        .map(|Tuple3(problem, parameters, seed)| {
            Ok(PlannerCall {
                problem: Problem::try_from(problem)?,
                parameters: parameters_from_ffi(parameters)?,
                seed: *seed,
            })
        })
        .collect()
}

/// Planner results at the boundary, one per call.
pub fn results_to_ffi(results: Vec<Result<Outcome>>) -> RVec<RResult<ROutcome, RString>> {
    (results.into_iter())
        .map(|r| match r {
            Ok(o) => RResult::ROk(ROutcome::from(&o)),
            Err(e) => RResult::RErr(RString::from(e.message())),
        })
        .collect()
}

/// Planner results from the boundary for `calls` calls
/// ([`crate::util::one_per_call`]).
pub fn results_from_ffi(
    results: RVec<RResult<ROutcome, RString>>,
    calls: usize,
    answerer: &str,
) -> Vec<Result<Outcome>> {
    let results = (results.into_iter())
        .map(|r| {
            r.into_result()
                .map(|o| Outcome::from(&o))
                .map_err(|e| Error::new(e.into_string()))
        })
        .collect();
    crate::util::one_per_call(results, calls, answerer)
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

impl TryFrom<&RRecord> for Record {
    type Error = Error;

    fn try_from(r: &RRecord) -> Result<Self> {
        Ok(Record {
            proposal: r.proposal,
            problem: Problem::try_from(&r.problem)?,
            parameters: parameters_from_ffi(&r.parameters)?,
            outcome: match &r.outcome {
                RResult::ROk(o) => Ok(Outcome::from(o)),
                RResult::RErr(e) => Err(e.to_string()),
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn malformed_tensors_from_the_other_side_are_refused() {
        let short = RTensor {
            shape: RVec::from(vec![2, 3]),
            data: RVec::from(vec![0.0; 5]),
        };
        let message = Tensor::try_from(&short).unwrap_err().to_string();
        assert!(
            message.contains("shape [2, 3] needs 6 values, got 5"),
            "{message}"
        );
        let huge = RTensor {
            shape: RVec::from(vec![u64::MAX, u64::MAX]),
            data: RVec::new(),
        };
        assert!(Tensor::try_from(&huge)
            .unwrap_err()
            .to_string()
            .contains("too large"));
        let problem = RProblem {
            id: 3,
            features: RVec::from(vec![short.clone()]),
            payload: RVec::new(),
        };
        let message = Problem::try_from(&problem).unwrap_err().to_string();
        assert!(message.contains("problem 3, feature 0"), "{message}");
        let message = parameters_from_ffi(&RVec::from(vec![short]))
            .unwrap_err()
            .to_string();
        assert!(message.contains("parameters, space 0"), "{message}");
    }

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
        assert_eq!(Record::try_from(&RRecord::from(&record)).unwrap(), record);
        let failed = Record {
            outcome: Err("boom".into()),
            ..record
        };
        assert_eq!(Record::try_from(&RRecord::from(&failed)).unwrap(), failed);
    }
}
