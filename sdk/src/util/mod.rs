//! Helpers that plugins share, apart from the contract: a fixed problem list dealt in
//! a seeded order ([`ProblemList`]), candidates' batches of calls for unconditional
//! optimizers ([`Trials`]), derived seeds ([`seed`]), versioned algorithm states
//! ([`saved`]) and planner processes that end with their parent ([`child`], which the
//! host uses too). A plugin may use them or not.

pub mod child;
mod problem_list;
pub mod saved;
pub mod seed;
pub mod trials;

pub use problem_list::ProblemList;
pub use trials::{Scored, Trials};
