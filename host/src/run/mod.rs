//! A run on disk and what reads it back: the run directory, its checkpoints, the host's
//! state they restore, the `run.mcap` record, the training plots, and a trained
//! generator restored outside the engine.

pub mod checkpoint;
pub mod dir;
pub mod plot;
pub mod record;
pub mod state;
pub mod trained;
