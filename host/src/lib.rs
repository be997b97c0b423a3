//! The opof-rs plugin host: finds domain and algorithm plugins, and runs planner
//! optimization with them (training, resuming, evaluation, probing, rendering).
//!
//! It is the engine: workers, the learner loop, evaluation, checkpoints and run
//! directories live here, once, for every domain and algorithm. It is not a domain or
//! an optimizer: those are plugins built against `opof-sdk`. `main.rs` is a thin
//! wrapper over [`cli::run`].

pub mod broker;
pub mod cli;
pub mod commands;
pub mod engine;
pub mod file_lock;
pub mod isolate;
pub mod limits;
pub mod plugins;
pub mod progress;
pub mod run;
pub mod secrets;
pub mod terminal;
