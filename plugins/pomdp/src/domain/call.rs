//! One planner call: DESPOT on the problem's belief with the macro-actions of the
//! parameters.

use std::marker::PhantomData;

use opof_sdk::{Error, Outcome, Parameters, Planner, Problem, Result};

use super::Settings;
use crate::{despot::Budget, episode::Instance, planner::solve, task::PomdpTask};

/// DESPOT on the problem's belief.
pub(super) struct DespotPlanner<T> {
    length: usize,
    budget: Budget,
    task: PhantomData<T>,
}

impl<T> Clone for DespotPlanner<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for DespotPlanner<T> {}

impl<T: PomdpTask> DespotPlanner<T> {
    pub(super) fn new(settings: Settings) -> Self {
        DespotPlanner {
            length: settings.length,
            budget: settings.budget,
            task: PhantomData,
        }
    }
}

impl<T: PomdpTask> Planner for DespotPlanner<T> {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        let instance = Instance::<T>::from_problem(problem)?;
        let curves = parameters
            .0
            .first()
            .ok_or_else(|| Error::new("POMDPMacro takes one Sphere(8, 6) parameter"))?;
        let decision = solve(
            &instance.task,
            &instance.belief,
            &curves.data,
            self.length,
            self.budget,
            seed,
        )?;
        let mut outcome = Outcome::new(decision.value)
            .with_metric("depth", decision.depth as f64)
            .with_metric("num_nodes", decision.nodes as f64)
            .with_metric("trials", decision.trials as f64);
        outcome.artifact = Some(vec![decision.action as u8]);
        Ok(outcome)
    }
}
