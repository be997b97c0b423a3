//! SMAC-style Bayesian optimization for opof-rs, `smac[batch=50, ...]`: the
//! unconditional baseline of the OPOF paper, a native port of SMAC3 2.0's
//! hyperparameter-optimization facade (random forest on log-scaled costs, log expected
//! improvement, local plus random search, Sobol initial design, racing).

pub mod acquisition;
pub mod algorithm;
pub mod conditional;
pub mod forest;
pub mod maximizer;
pub mod race;
pub mod selector;

pub use algorithm::Smac;
pub use conditional::SmacConditional;

opof_sdk::export_plugin! {
    domains: [],
    algorithms: [Smac, SmacConditional],
}
