//! Evolution strategies for opof-rs, the unconditional baselines of the OPOF paper,
//! native: `cmaes[...]` (CMA-ES with IPOP restarts) and `mmes[...]` (PyPop7's MMES as
//! OPOF runs it, with the wrapper's bugs fixed).
//!
//! Both search the unit-cube encoding of the parameter space; each candidate is scored
//! as the mean objective of `batch` planner calls (50, the paper's protocol), and the
//! generator returns one point for every problem.

pub mod algorithm;
pub mod cmaes;
pub mod mmes;

/// CMA-ES with IPOP restarts.
pub type CmaEsAlgorithm = algorithm::Es<cmaes::CmaEs>;
/// MMES as in OPOF's PyPop baseline.
pub type MmesAlgorithm = algorithm::Es<mmes::Mmes>;

opof_sdk::export_plugin! {
    domains: [],
    algorithms: [CmaEsAlgorithm, MmesAlgorithm],
}
