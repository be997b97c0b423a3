//! The opof-rs plugin host: finds domain and algorithm plugins, and runs planner
//! optimization with them (training, resuming, evaluation, probing, rendering).
//!
//! It is the engine: workers, the learner loop, evaluation, checkpoints and run
//! directories live here, once, for every domain and algorithm. It is not a domain or
//! an optimizer: those are plugins built against `opof-sdk`. `main.rs` is a thin
//! wrapper over [`cli::run`].

pub mod broker;
pub mod checkpoint;
pub mod cli;
pub mod commands;
pub mod discovery;
pub mod engine;
pub mod file_lock;
pub mod isolate;
pub mod limits;
pub mod plot;
pub mod progress;
pub mod record;
pub mod registry;
pub mod run_dir;
pub mod state;
pub mod trained;
