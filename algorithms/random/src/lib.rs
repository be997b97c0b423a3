//! Uniform random search for opof-rs, `random[batch=50]`: the floor every planner
//! optimizer must beat.
//!
//! It is unconditional: it draws candidate parameters uniformly from the domain's
//! space (through the flat unit-cube encoding), scores each as the mean objective of
//! `batch` planner calls on training problems (the paper's SMAC protocol), and its
//! generator returns the candidate with the best mean so far for every problem.

mod algorithm;

pub use algorithm::RandomSearch;

opof_sdk::export_plugin! {
    domains: [],
    algorithms: [RandomSearch],
}
