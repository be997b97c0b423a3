//! An episode as the learner sees it: the problem instance (task parameters, true state,
//! belief) and its encoding, its start (`docs/original/pomdp.md` §7.3), and one environment
//! step with the planner's chosen macro-action (`docs/original/pomdp.md` §7.2).

use opof_sdk::{bail, rand::rngs::SmallRng, Problem, Result, Tensor};

use crate::{
    belief::Belief,
    task::{execute_macro, PomdpTask},
};

/// One decision point of an episode.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance<T: PomdpTask> {
    /// The episode's task parameters.
    pub task: T,
    /// The true state (never shown to the planner or the learner).
    pub state: T::State,
    /// The belief.
    pub belief: Belief<T>,
}

/// What one environment step did (`docs/original/pomdp.md` §7.2).
#[derive(Clone, Debug, PartialEq)]
pub struct Stepped {
    /// The episode is over: the state is terminal or the belief thinks so.
    pub terminal: bool,
    /// It failed (a belief that ends the episode early counts as a failure).
    pub failure: bool,
    /// The undiscounted reward of the whole macro-action.
    pub reward: f64,
    /// Primitive steps executed.
    pub steps: usize,
    /// The least belief error seen during the step.
    pub min_belief_error: f64,
}

impl<T: PomdpTask> Instance<T> {
    /// A new episode: random task parameters, the true state and the belief drawn from
    /// the prior.
    pub fn start(particles: usize, rng: &mut SmallRng) -> Self {
        let task = T::random(rng);
        Instance {
            task,
            state: task.sample_prior(rng),
            belief: Belief::initial(&task, particles, rng),
        }
    }

    /// The learner's context: the first floats of the task parameters.
    pub fn context(&self) -> Vec<f32> {
        let mut floats = self.task.encode_task();
        floats.truncate(T::CONTEXT_FLOATS);
        floats
    }

    /// The belief's particles, row by row.
    pub fn belief_rows(&self) -> Vec<f32> {
        let particles = self.belief.particles();
        let mut rows = Vec::with_capacity(particles.len() * T::PARTICLE_FLOATS);
        for particle in particles {
            T::encode_state(particle, &mut rows);
        }
        rows
    }

    /// The problem of this instance, numbered `id`: the context and the belief as
    /// features, the task parameters and the true state as the payload (little-endian
    /// `f32`). The belief crosses the plugin boundary once, as the feature the learners
    /// read; the planner decodes it from there.
    pub fn to_problem(&self, id: u64) -> Result<Problem> {
        let rows = self.belief.particles().len();
        Ok(Problem {
            id,
            features: vec![
                Tensor::vector(self.context()),
                Tensor::new(vec![rows, T::PARTICLE_FLOATS], self.belief_rows())?,
            ],
            payload: {
                let mut floats = self.task.encode_task();
                T::encode_state(&self.state, &mut floats);
                floats.into_iter().flat_map(f32::to_le_bytes).collect()
            },
        })
    }

    /// An instance from its problem; every state decodes live (`docs/original/pomdp.md`
    /// §2.3).
    pub fn from_problem(problem: &Problem) -> Result<Self> {
        let name = T::NAME;
        let (payload, width) = (&problem.payload, T::PARTICLE_FLOATS);
        if payload.len() != 4 * (T::TASK_FLOATS + width) {
            bail!(
                "a {name} payload holds {} task parameters and a state of {width} floats, got {} bytes",
                T::TASK_FLOATS,
                payload.len()
            );
        }
        let belief = match problem.features.get(1) {
            Some(t) if t.shape.len() == 2 && t.shape[1] == width && t.shape[0] > 0 => t,
            _ => bail!("a {name} problem's second feature is its belief: rows of {width} floats"),
        };
        if belief.data.iter().any(|v| !v.is_finite()) {
            bail!("a {name} belief holds a non-finite number");
        }
        let mut row = Vec::with_capacity(T::TASK_FLOATS + width);
        read_floats(&payload[..4 * T::TASK_FLOATS], &mut row, name)?;
        let task = T::decode_task(&row);
        read_floats(&payload[4 * T::TASK_FLOATS..], &mut row, name)?;
        let state = T::decode_state(&row);
        let particles = belief
            .data
            .chunks_exact(width)
            .map(T::decode_state)
            .collect();
        Ok(Instance {
            task,
            state,
            belief: Belief::from_particles(particles),
        })
    }

    /// Executes `actions` on the true state and updates the belief with each observation,
    /// while the belief has a live particle (`docs/original/pomdp.md` §7.2). The step cap
    /// is the task's own.
    pub fn step(&mut self, actions: &[T::Action], rng: &mut SmallRng) -> Stepped {
        self.belief.resample_non_terminal(rng);
        let executed = execute_macro(&self.task, &self.state, actions, usize::MAX, rng);
        let mut min_belief_error = f64::INFINITY;
        for ((state, observation), &action) in executed
            .states
            .iter()
            .zip(&executed.observations)
            .zip(actions)
        {
            if self.belief.is_terminal() {
                break;
            }
            self.belief.update(&self.task, action, observation, rng);
            self.state = *state;
            let error = self.belief.error(|p| T::particle_error(p, state), rng);
            min_belief_error = min_belief_error.min(error);
        }
        let belief_done = self.belief.is_terminal();
        let (state_done, state_failed) = (T::is_terminal(&self.state), T::failed(&self.state));
        Stepped {
            terminal: belief_done || state_done,
            failure: state_failed || (belief_done && !state_done),
            reward: executed.undiscounted,
            steps: executed.states.len(),
            min_belief_error,
        }
    }
}

/// The little-endian `f32`s of `bytes` into `row` (cleared first), each finite.
fn read_floats(bytes: &[u8], row: &mut Vec<f32>, name: &str) -> Result<()> {
    row.clear();
    for b in bytes.chunks_exact(4) {
        let v = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        if !v.is_finite() {
            bail!("a {name} payload holds a non-finite number");
        }
        row.push(v);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light_dark::{Action, LightDark};
    use opof_sdk::rand::SeedableRng;

    #[test]
    fn instances_round_trip_through_their_payload_live() {
        let mut rng = SmallRng::seed_from_u64(1);
        let mut instance = Instance::<LightDark>::start(200, &mut rng);
        instance.state.terminal = true;
        let problem = instance.to_problem(7).unwrap();
        let back = Instance::<LightDark>::from_problem(&problem).unwrap();
        assert_eq!(back.task, instance.task);
        assert_eq!(back.state.position, instance.state.position);
        assert!(
            !back.state.terminal,
            "flags are not encoded (docs/original/pomdp.md §2.3)"
        );
        assert_eq!(back.belief.particles().len(), 200);
        for (b, p) in back
            .belief
            .particles()
            .iter()
            .zip(instance.belief.particles())
        {
            assert_eq!(b.position, p.position);
            assert!(!b.terminal);
        }
        // The belief is carried once: the payload is the task and the true state.
        assert_eq!(
            problem.payload.len(),
            4 * (LightDark::TASK_FLOATS + LightDark::PARTICLE_FLOATS)
        );
        assert_eq!(
            problem.features[1].shape,
            vec![200, LightDark::PARTICLE_FLOATS]
        );

        let broken = |edit: &dyn Fn(&mut Problem)| {
            let mut p = problem.clone();
            edit(&mut p);
            Instance::<LightDark>::from_problem(&p)
                .unwrap_err()
                .to_string()
        };
        assert!(broken(&|p| p.payload.truncate(7)).contains("payload"));
        assert!(broken(&|p| p.features.truncate(1)).contains("belief"));
        assert!(broken(&|p| p.features[1].shape = vec![100, 6]).contains("belief"));
        assert!(broken(&|p| p.features[1].data[4] = f32::NAN).contains("non-finite"));
        assert!(
            broken(&|p| p.payload[0..4].copy_from_slice(&f32::INFINITY.to_le_bytes()))
                .contains("non-finite")
        );
    }

    #[test]
    fn stopping_at_the_goal_ends_the_episode_with_100() {
        let mut rng = SmallRng::seed_from_u64(2);
        let mut instance = Instance::<LightDark>::start(100, &mut rng);
        instance.state.position = instance.task.goal;
        let stepped = instance.step(&[Action::Stop], &mut rng);
        assert!(stepped.terminal && !stepped.failure, "{stepped:?}");
        assert_eq!((stepped.reward, stepped.steps), (100.0, 1));
    }

    #[test]
    fn moves_advance_the_state_and_the_belief_together() {
        let mut rng = SmallRng::seed_from_u64(3);
        let mut instance = Instance::<LightDark>::start(500, &mut rng);
        let before = instance.state.position;
        let stepped = instance.step(&[Action::Move(0.0); 4], &mut rng);
        assert!(!stepped.terminal);
        assert_eq!(stepped.steps, 4);
        assert!((stepped.reward - -0.4).abs() < 1e-9);
        assert!((instance.state.position[0] - (before[0] + 2.0)).abs() < 1e-5);
        assert_eq!(instance.state.step, 4);
        assert!(instance.belief.particles().iter().all(|p| p.step == 4));
        assert!(stepped.min_belief_error.is_finite());
    }
}
