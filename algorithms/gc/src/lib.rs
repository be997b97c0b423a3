//! GC (Generator-Critic) for opof-rs.
pub mod distributions;
