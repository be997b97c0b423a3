//! `POMDPMacro[task, length]`, the OPOF paper's POMDP domain (facts in the project's
//! POMDP spec): DESPOT plans over 8 macro-actions built from learned Bezier curves, on a
//! particle belief, and the optimizer learns the curves per belief.
//!
//! Implemented: the LightDark and PuckPush tasks, the belief, the macro-actions, DESPOT,
//! the planner call, the progressive problem set and the closed-loop episode
//! evaluation, and SVG pictures of a decision point.

pub mod belief;
pub mod despot;
pub mod domain;
pub mod episode;
pub mod light_dark;
pub mod macro_action;
pub mod planner;
pub mod puck_push;
pub mod render;
pub mod task;

/// The discount per primitive step of both tasks.
pub const GAMMA: f64 = 0.98;

pub use domain::PomdpMacro;

opof_sdk::export_plugin! {
    domains: [PomdpMacro],
    algorithms: [],
}
