//! GC (Generator-Critic) for opof-rs, `gc[latent=512, ...]`: the conditional planner
//! optimizer of the OPOF paper, on tch (libtorch; on the CPU, or a CUDA GPU with
//! `device=cuda`).
//!
//! A stochastic generator maps each problem's features to a distribution over planner
//! parameters (Beta per Interval value, Dirichlet per Simplex row, Power Spherical per
//! Sphere row); a critic maps (features, parameters) to a Normal over the objective.
//! The critic learns from planner results; the generator learns by ascending the
//! critic's predicted objective through reparameterized samples, with SAC-style
//! automatic entropy temperatures. This crate holds only the algorithm: the host runs
//! the planners, batches the requests and checkpoints what `save` returns.

pub mod adam;
pub mod algorithm;
pub mod allocator;
pub mod config;
pub mod device;
pub mod distributions;
pub mod heads;
pub mod network;
pub mod replay;
pub mod rng;

pub use algorithm::{Gc, GcPaper};

opof_sdk::export_plugin! {
    domains: [],
    algorithms: [Gc, GcPaper],
}
