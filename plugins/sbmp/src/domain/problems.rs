//! Generated training problems, made on first use in a seeded order.

use std::sync::Arc;

use opof_sdk::{
    rand::{rngs::SmallRng, seq::SliceRandom},
    Problem, ProblemSet, Record, Result, Split,
};

use super::Shared;

/// Training problems made when first visited, in an order reshuffled every pass.
pub(super) struct Generated {
    pub(super) shared: Arc<Shared>,
    pub(super) order: Vec<usize>,
    pub(super) cursor: usize,
    pub(super) rng: SmallRng,
}

impl ProblemSet for Generated {
    fn next(&mut self, _previous: Option<&Record>) -> Result<Problem> {
        if self.cursor == self.order.len() {
            self.cursor = 0;
            self.order.shuffle(&mut self.rng);
        }
        let index = self.order[self.cursor];
        self.cursor += 1;
        let solved = self.shared.problem(Split::Train, index)?;
        self.shared.to_problem(index, &solved)
    }

    fn len(&self) -> Option<usize> {
        Some(self.order.len())
    }

    fn get(&self, index: usize) -> Option<Problem> {
        let solved = self.shared.problem(Split::Train, index).ok()?;
        self.shared.to_problem(index, &solved).ok()
    }
}
