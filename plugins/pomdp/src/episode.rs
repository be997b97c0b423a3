//! A LightDark episode as the learner sees it: the problem instance (task parameters,
//! true state, belief) and its encoding, its start (spec §7.3), and one environment step
//! with the planner's chosen macro-action (spec §7.2).

use opof_sdk::{bail, rand::rngs::SmallRng, Result};

use crate::{
    belief::Belief,
    light_dark::{Action, LightDark, State, MAX_STEPS},
    task::{execute_macro, Task},
};

/// Floats of the task parameters in a payload: goal, light, start mean.
const TASK_FLOATS: usize = 5;
/// Floats of a particle: `[step, x, y]`.
pub const PARTICLE_FLOATS: usize = 3;

/// One decision point of an episode.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    /// The episode's task parameters.
    pub task: LightDark,
    /// The true state (never shown to the planner or the learner).
    pub state: State,
    /// The belief.
    pub belief: Belief<LightDark>,
}

/// What one environment step did (spec §7.2).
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

impl Instance {
    /// A new episode: random task parameters, the true state and the belief drawn from
    /// the prior.
    pub fn start(particles: usize, rng: &mut SmallRng) -> Instance {
        let (task, _) = LightDark::random(rng);
        Instance {
            task,
            state: task.sample_prior(rng),
            belief: Belief::initial(&task, particles, rng),
        }
    }

    /// The learner's features: the belief's particles, row by row, and the context.
    pub fn belief_rows(&self) -> Vec<f32> {
        self.belief
            .particles()
            .iter()
            .flat_map(State::encode)
            .collect()
    }

    /// The payload: task parameters, true state, belief, as little-endian `f32`.
    pub fn encode(&self) -> Vec<u8> {
        let t = &self.task;
        let head = [
            t.goal[0],
            t.goal[1],
            t.light_x,
            t.start_mean[0],
            t.start_mean[1],
        ];
        head.into_iter()
            .chain(self.state.encode())
            .chain(self.belief_rows())
            .flat_map(f32::to_le_bytes)
            .collect()
    }

    /// An instance from its payload; every state decodes live (spec §2.4).
    pub fn decode(payload: &[u8]) -> Result<Instance> {
        if !payload.len().is_multiple_of(4) {
            bail!(
                "a LightDark payload is a list of f32, got {} bytes",
                payload.len()
            );
        }
        let floats: Vec<f32> = payload
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        let head = TASK_FLOATS + PARTICLE_FLOATS;
        let rows = floats.len().saturating_sub(head);
        if floats.len() < head + PARTICLE_FLOATS || !rows.is_multiple_of(PARTICLE_FLOATS) {
            bail!(
                "a LightDark payload needs task parameters, a state and a belief; got {} floats",
                floats.len()
            );
        }
        if floats.iter().any(|v| !v.is_finite()) {
            bail!("a LightDark payload holds a non-finite number");
        }
        let particle = |r: &[f32]| State::decode([r[0], r[1], r[2]]);
        Ok(Instance {
            task: LightDark {
                goal: [floats[0], floats[1]],
                light_x: floats[2],
                start_mean: [floats[3], floats[4]],
            },
            state: particle(&floats[TASK_FLOATS..head]),
            belief: Belief::from_particles(
                floats[head..]
                    .chunks(PARTICLE_FLOATS)
                    .map(particle)
                    .collect(),
            ),
        })
    }

    /// Executes `actions` on the true state and updates the belief with each
    /// observation, while the belief has a live particle (spec §7.2).
    pub fn step(&mut self, actions: &[Action], rng: &mut SmallRng) -> Stepped {
        self.belief.resample_non_terminal(rng);
        let left = MAX_STEPS.saturating_sub(self.state.step) as usize;
        let executed = execute_macro(&self.task, &self.state, actions, left, rng);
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
            let truth = state.position;
            let error = self.belief.error(
                |p| {
                    (((p.position[0] - truth[0]).powi(2) + (p.position[1] - truth[1]).powi(2))
                        .sqrt()) as f64
                },
                rng,
            );
            min_belief_error = min_belief_error.min(error);
        }
        let belief_done = self.belief.is_terminal();
        Stepped {
            terminal: belief_done || self.state.terminal,
            failure: self.state.failure || (belief_done && !self.state.terminal),
            reward: executed.undiscounted,
            steps: executed.states.len(),
            min_belief_error,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::rand::SeedableRng;

    #[test]
    fn instances_round_trip_through_their_payload_live() {
        let mut rng = SmallRng::seed_from_u64(1);
        let mut instance = Instance::start(200, &mut rng);
        instance.state.terminal = true;
        let back = Instance::decode(&instance.encode()).unwrap();
        assert_eq!(back.task, instance.task);
        assert_eq!(back.state.position, instance.state.position);
        assert!(!back.state.terminal, "flags are not encoded (spec §2.4)");
        assert_eq!(back.belief.particles().len(), 200);
        assert!(Instance::decode(&[0u8; 7]).is_err());
        assert!(Instance::decode(&[0u8; 16]).is_err());
    }

    #[test]
    fn stopping_at_the_goal_ends_the_episode_with_100() {
        let mut rng = SmallRng::seed_from_u64(2);
        let mut instance = Instance::start(100, &mut rng);
        instance.state.position = instance.task.goal;
        let stepped = instance.step(&[Action::Stop], &mut rng);
        assert!(stepped.terminal && !stepped.failure, "{stepped:?}");
        assert_eq!((stepped.reward, stepped.steps), (100.0, 1));
    }

    #[test]
    fn moves_advance_the_state_and_the_belief_together() {
        let mut rng = SmallRng::seed_from_u64(3);
        let mut instance = Instance::start(500, &mut rng);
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
