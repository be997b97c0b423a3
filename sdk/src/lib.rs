//! The SDK of opof-rs: the only crate a domain or algorithm plugin depends on.
//!
//! It holds the plain data that crosses between a plugin and the host ([`Tensor`],
//! [`ParameterSpace`], [`Parameters`], [`Problem`], [`Outcome`], [`Record`], the
//! infos), the spec strings that name things (`RandomWalk2D[11]`), the safe traits a
//! plugin implements ([`Domain`], [`ProblemSet`], [`Planner`], [`Algorithm`]) and
//! [`export_plugin!`], which turns them into a stable-ABI library. It is not the
//! engine: workers, training loops, evaluation and records live in the host.
//!
//! # A minimal domain
//!
//! A planner whose objective is how close its one parameter is to a problem's target:
//!
//! ```
//! use opof_sdk::rand::{rngs::SmallRng, Rng, SeedableRng};
//! use opof_sdk::util::{seed, ProblemList};
//! use opof_sdk::*;
//!
//! /// `Target[n]`: `n` problems, each a target in (0, 1); the objective is `-|x - target|`.
//! pub struct Target {
//!     n: usize,
//! }
//!
//! impl DomainFactory for Target {
//!     fn signature() -> Signature {
//!         Signature::new("Target", "match one number to a target")
//!             .optional("n", Value::Int(100), "number of problems per split")
//!     }
//!     fn create(args: &Args) -> Result<Self> {
//!         Ok(Target { n: args.get("n")? })
//!     }
//! }
//!
//! impl Domain for Target {
//!     fn info(&self) -> DomainInfo {
//!         DomainInfo {
//!             spec: format!("Target[n={}]", self.n),
//!             description: "match one number to a target".into(),
//!             parameters: vec![ParameterSpace::Interval { count: 1 }],
//!             features: vec![FeatureSpec { name: "target".into(), kind: FeatureKind::Flat { len: 1 } }],
//!             objective_range: [-1.0, 0.0],
//!             defaults: None,
//!             references: Vec::new(),
//!         }
//!     }
//!     fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>> {
//!         let list_seed = seed::derive(0, split.as_str(), 0);
//!         let mut rng = SmallRng::seed_from_u64(list_seed);
//!         let problems = (0..self.n as u64)
//!             .map(|id| {
//!                 let t: f32 = rng.gen();
//!                 Problem { id, features: vec![Tensor::vector(vec![t])], payload: t.to_le_bytes().to_vec() }
//!             })
//!             .collect();
//!         Ok(Box::new(ProblemList::new(problems, split, seed)))
//!     }
//!     fn planner(&self) -> Result<Box<dyn Planner>> {
//!         Ok(Box::new(TargetPlanner))
//!     }
//! }
//!
//! struct TargetPlanner;
//!
//! impl Planner for TargetPlanner {
//!     fn plan(&mut self, problem: &Problem, parameters: &Parameters, _seed: u64) -> Result<Outcome> {
//!         let bytes: [u8; 4] = problem.payload[..].try_into().map_err(|_| Error::new("bad payload"))?;
//!         let target = f32::from_le_bytes(bytes);
//!         Ok(Outcome::new(-(parameters.0[0].data[0] - target).abs() as f64))
//!     }
//! }
//!
//! // In a plugin crate (crate-type = ["cdylib", "rlib"]) this one line exports it:
//! // opof_sdk::export_plugin! { domains: [Target], algorithms: [] }
//!
//! let domain = Target::create(&Target::signature().parse("Target[n=10]")?)?;
//! let problem = domain.problem_set(Split::Test, 0)?.next(None)?;
//! let outcome = domain.planner()?.plan(&problem, &Parameters(vec![Tensor::new(vec![1, 1], vec![0.5])?]), 0)?;
//! assert!(outcome.objective <= 0.0);
//! # Ok::<(), Error>(())
//! ```

#![warn(missing_docs)]

pub mod abi;
mod algorithm;
mod domain;
mod error;
mod info;
mod problem;
pub mod scene;
pub mod space;
pub mod spec;
mod tensor;
pub mod testing;
pub mod util;

pub use algorithm::{Algorithm, AlgorithmFactory, Diagnostics};
pub use domain::{
    Domain, DomainFactory, Evaluated, Generator, Planner, PlannerCall, Planners, ProblemSet,
};
pub use error::{Error, Result};
pub use info::{AlgorithmInfo, DomainInfo, Manifest, ManifestEntry, Reference};
pub use problem::{FeatureKind, FeatureSpec, Outcome, Problem, Record, Split};
pub use space::{ParameterSpace, Parameters};
pub use spec::{Args, Signature, Spec, SpecError, Value};
pub use tensor::Tensor;

/// The `rand` crate this SDK is built with, so plugins share its generators.
pub use rand;
