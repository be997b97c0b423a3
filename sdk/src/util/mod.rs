//! Helpers that plugins share, apart from the contract: a fixed problem list dealt in
//! a seeded order ([`ProblemList`]), candidates' batches of calls for unconditional
//! optimizers ([`Trials`]), derived seeds ([`seed`]) and versioned algorithm states
//! ([`saved`]). A plugin may use them or not; the host relies on none of them.

mod problem_list;
pub mod saved;
pub mod seed;
pub mod trials;

pub use problem_list::ProblemList;
pub use trials::{Scored, Trials};
