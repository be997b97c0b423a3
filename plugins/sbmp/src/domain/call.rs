//! One planner call: the learned settings decoded (`docs/original/sbmp.md` §9), the
//! planner run from the problem's start to its goal in its scene, and the result scored
//! (`docs/original/sbmp.md` §10).

use std::sync::Arc;

use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, SeedableRng},
    Error, Outcome, Parameters, Planner, Problem, Result,
};

use super::{PlannerKind, Profile, Shared};
use crate::{
    dataset::Instance,
    parameters,
    planner::{experience::ExperienceSampler, lbkpiece, rrt_connect, Budget, Query, Termination},
    profile::package_range,
};

/// One planner call per problem.
pub(super) struct SbmpPlanner {
    pub(super) shared: Arc<Shared>,
}

impl Planner for SbmpPlanner {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        let s = &self.shared;
        let spaces = s.spaces();
        parameters.validate(&spaces)?;
        let instance: Instance = serde_json::from_slice(&problem.payload)
            .map_err(|e| Error::new(format!("not an SBMPHyp problem: {e}")))?;
        let d = s.world.space.dim();
        if instance.start.len() != d || instance.goal.len() != d {
            bail!("the problem's start and goal need {d} joints");
        }
        let mut rng = SmallRng::seed_from_u64(seed);
        let mut checker = s.world.checker(&instance.scene)?;
        let mut start = instance.start.clone();
        let mut goal = instance.goal.clone();
        s.world.space.wrap(&mut start);
        s.world.space.wrap(&mut goal);
        let mut stop = Termination::new(s.budget);
        let mut query = Query {
            space: &s.world.space,
            checker: &mut checker,
            start,
            goal,
        };
        let p = &parameters.0;
        let solution = match s.planner {
            PlannerKind::RrtConnect => {
                let (range, weights) = match s.profile {
                    Profile::Paper => (parameters::RANGE.decode(p[0].data[0]), &p[1]),
                    Profile::Package => (package_range(s.env), &p[0]),
                };
                let weights: Vec<f64> = weights.row(0).iter().map(|&w| w as f64).collect();
                let sampler = ExperienceSampler::new(s.library()?, &weights, s.sigma)?;
                rrt_connect::solve(&mut query, range, &mut stop, &mut rng, |space, r, out| {
                    sampler.sample(space, r, out)
                })
            }
            PlannerKind::Lbkpiece1 => {
                let h = &p[0].data;
                let w: Vec<f64> = p[1].data.iter().map(|&v| v as f64).collect();
                let [range, border_fraction, min_valid_path_fraction] = parameters::LBKPIECE1
                    .iter()
                    .zip(h)
                    .map(|(setting, &p)| setting.decode(p))
                    .collect::<Vec<_>>()
                    .try_into()
                    .map_err(|_| Error::new("LBKPIECE1 needs three settings"))?;
                let settings = lbkpiece::Settings {
                    range,
                    border_fraction,
                    min_valid_path_fraction,
                    projection: [w[..d].to_vec(), w[d..].to_vec()],
                };
                lbkpiece::solve(&mut query, &settings, &mut stop, &mut rng)
            }
        };
        let seconds = (stop.elapsed() * 1000.0).round() / 1000.0;
        let objective = match (s.budget, solution.success) {
            (Budget::Time(_), true) => -seconds,
            (Budget::Time(t), false) => -t.as_secs_f64(),
            (Budget::Iterations(b), true) => -(solution.iterations as f64) / b as f64,
            (Budget::Iterations(_), false) => -1.0,
        };
        let length = solution.length(&s.world.space);
        let mut outcome = Outcome::new(objective)
            .with_metric("success", if solution.success { 1.0 } else { 0.0 })
            .with_metric("iterations", solution.iterations as f64)
            .with_metric("checks", checker.checks() as f64);
        if solution.success {
            outcome = outcome
                .with_metric("time", seconds)
                .with_metric("length", length);
        }
        outcome.artifact =
            Some(serde_json::to_vec(&solution.path).map_err(|e| Error::new(e.to_string()))?);
        Ok(outcome)
    }
}
