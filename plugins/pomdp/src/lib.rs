//! The building blocks of `POMDPMacro[task, length]` (the OPOF paper's POMDP domain;
//! facts in the project's POMDP spec): the tasks' models, the particle belief and the
//! macro-actions built from the learned Bezier curves.
//!
//! Not yet a plugin: DESPOT, the planner call, the dynamic problem set and the
//! episode evaluation are still to come, and the domain is exported only when they are.

pub mod belief;
pub mod despot;
pub mod light_dark;
pub mod macro_action;
pub mod planner;
pub mod task;

/// The discount per primitive step of both tasks.
pub const GAMMA: f64 = 0.98;
