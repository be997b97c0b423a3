//! Training problems that follow episodes: each worker's set steps its episode with the
//! macro-action its planner chose (`docs/original/pomdp.md` §8).

use std::marker::PhantomData;

use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    Problem, ProblemSet, Record, Result,
};

use super::{evaluation::chosen_macro, Settings};
use crate::{episode::Instance, task::PomdpTask};

/// The progressive problem set (`docs/original/pomdp.md` §8): a fresh episode, then the
/// same episode stepped with each planner call's chosen macro-action until it ends.
pub(super) struct Episodes<T: PomdpTask> {
    rng: SmallRng,
    settings: Settings,
    episode: u64,
    step: u64,
    task: PhantomData<T>,
}

impl<T: PomdpTask> Episodes<T> {
    pub(super) fn new(settings: Settings, seed: u64) -> Self {
        Episodes {
            rng: SmallRng::seed_from_u64(seed),
            settings,
            episode: 0,
            step: 0,
            task: PhantomData,
        }
    }

    fn fresh(&mut self) -> Result<Problem> {
        self.episode += 1;
        self.step = 0;
        let instance = Instance::<T>::start(self.settings.particles, &mut self.rng);
        instance.to_problem(self.episode << 16)
    }

    /// The next instance of the episode `record` planned, or `None` when it ended.
    fn advance(&mut self, record: &Record) -> Result<Option<Problem>> {
        let Ok(outcome) = &record.outcome else {
            return Ok(None);
        };
        let chosen = chosen_macro::<T>(&record.parameters, outcome, self.settings.length)?;
        let mut instance = Instance::<T>::from_problem(&record.problem)?;
        let stepped = instance.step(&chosen, &mut self.rng);
        if stepped.terminal {
            return Ok(None);
        }
        self.step += 1;
        Ok(Some(instance.to_problem((self.episode << 16) | self.step)?))
    }
}

impl<T: PomdpTask> ProblemSet for Episodes<T> {
    fn next(&mut self, previous: Option<&Record>) -> Result<Problem> {
        match previous {
            Some(record) => match self.advance(record)? {
                Some(next) => Ok(next),
                None => self.fresh(),
            },
            None => self.fresh(),
        }
    }

    fn len(&self) -> Option<usize> {
        None
    }
}
