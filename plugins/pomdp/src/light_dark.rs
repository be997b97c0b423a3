//! The `LightDark` task (`docs/original/pomdp.md` §3): a point robot moves in steps of 0.5
//! on an open plane toward a goal it must declare with `stop`; it sees its position,
//! noisily, only inside a vertical strip of light.

use opof_sdk::rand::{rngs::SmallRng, Rng};
use rand_distr::{Distribution, Normal};

use crate::{
    macro_action::curve_headings,
    task::{decode_step, distance, log_normal, optimistic_value, PomdpTask, Step, Task},
};

/// Half the width of the light strip.
pub const LIGHT_WIDTH: f32 = 0.3;
/// The goal tolerance (the robot's radius).
pub const EGO_RADIUS: f32 = 0.5;
/// The length of one move (`DELTA · EGO_SPEED`), also the observation grid.
pub const MOVE: f32 = 0.5;
/// The standard deviation of each observed coordinate in the light.
pub const OBSERVATION_NOISE: f32 = 0.1;
/// The standard deviation of the initial belief around the start mean.
pub const START_STD: f32 = 1.0;
/// The episode's step cap.
pub const MAX_STEPS: u32 = 60;
/// Rewards: each move, a stop at the goal, a failure.
pub const STEP_REWARD: f64 = -0.1;
pub const GOAL_REWARD: f64 = 100.0;
pub const FAILURE_REWARD: f64 = -100.0;
/// The half-width of the square the task parameters are drawn from, and the least
/// separation the rejection sampler demands.
const BOX: f32 = 4.0;
const SEPARATION: f32 = 4.0;

/// One episode's task parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightDark {
    /// The goal.
    pub goal: [f32; 2],
    /// The centre of the light strip.
    pub light_x: f32,
    /// The mean of the initial belief (not part of the learner's context).
    pub start_mean: [f32; 2],
}

/// A world state: the particle encoding `[step, x, y]` plus the two flags it loses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Primitive steps taken.
    pub step: u32,
    /// The robot's position.
    pub position: [f32; 2],
    /// The episode is over.
    pub terminal: bool,
    /// It ended in failure.
    pub failure: bool,
}

impl State {
    /// `[step, x, y]`.
    pub fn encode(&self) -> [f32; 3] {
        [self.step as f32, self.position[0], self.position[1]]
    }

    /// A state from `[step, x, y]`: always live (`docs/original/pomdp.md` §2.3, the
    /// lost-flags quirk).
    pub fn decode(encoded: [f32; 3]) -> State {
        State {
            step: decode_step(encoded[0]),
            position: [encoded[1], encoded[2]],
            terminal: false,
            failure: false,
        }
    }
}

/// A primitive action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// A move of 0.5 with this heading (radians).
    Move(f32),
    /// Declare arrival.
    Stop,
}

/// An observation: the noisy position in the light, `None` in the dark.
pub type Observation = Option<[f32; 2]>;

/// The cell an observation branches to in DESPOT (`docs/original/pomdp.md` §3.3); the dark
/// has its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ObservationCell {
    /// No observation.
    Dark,
    /// `(floor(x / 0.5), floor(y / 0.5))`.
    Cell(i32, i32),
}

impl LightDark {
    /// Draws task parameters (`docs/original/pomdp.md` §3.1): start mean, goal and light
    /// uniform in `[−4, 4]`, redrawn until the start is 4 from the goal and both are 4 from
    /// the light horizontally. Returns them with the number of draws it took.
    pub fn random(rng: &mut SmallRng) -> (LightDark, u32) {
        let mut draws = 0;
        loop {
            draws += 1;
            let mut u = || rng.gen_range(-BOX..=BOX);
            let (sx, sy, gx, gy, lx) = (u(), u(), u(), u(), u());
            let apart = ((sx - gx).powi(2) + (sy - gy).powi(2)).sqrt() >= SEPARATION;
            if apart && (sx - lx).abs() >= SEPARATION && (gx - lx).abs() >= SEPARATION {
                let task = LightDark {
                    goal: [gx, gy],
                    light_x: lx,
                    start_mean: [sx, sy],
                };
                return (task, draws);
            }
        }
    }

    /// The learner's context `[goal_x, goal_y, light_x]`.
    pub fn context(&self) -> [f32; 3] {
        [self.goal[0], self.goal[1], self.light_x]
    }

    /// Whether `position` is in the light strip.
    pub fn in_light(&self, position: [f32; 2]) -> bool {
        (position[0] - self.light_x).abs() <= LIGHT_WIDTH
    }

    fn distance_to_goal(&self, position: [f32; 2]) -> f32 {
        distance(position, self.goal)
    }

    /// `log p(observation | state)` (`docs/original/pomdp.md` §3.2).
    pub fn log_likelihood(&self, observation: &Observation, state: &State) -> f32 {
        match (self.in_light(state.position), observation) {
            (true, Some([x, y])) => {
                log_normal(*x, state.position[0], OBSERVATION_NOISE)
                    + log_normal(*y, state.position[1], OBSERVATION_NOISE)
            }
            (false, None) => 0.0,
            _ => f32::NEG_INFINITY,
        }
    }

    fn observe(&self, state: &State, rng: &mut SmallRng) -> Observation {
        if !self.in_light(state.position) {
            return None;
        }
        let noise = Normal::new(0.0f32, OBSERVATION_NOISE).expect("a valid deviation");
        Some([
            state.position[0] + noise.sample(rng),
            state.position[1] + noise.sample(rng),
        ])
    }

    /// DESPOT's branch of an observation (`docs/original/pomdp.md` §3.3).
    pub fn cell(observation: &Observation) -> ObservationCell {
        match observation {
            None => ObservationCell::Dark,
            Some([x, y]) => {
                ObservationCell::Cell((x / MOVE).floor() as i32, (y / MOVE).floor() as i32)
            }
        }
    }

    /// The upper bound of a particle's value (`docs/original/pomdp.md` §3.4), with the
    /// original's `(1 − n)` denominator kept (a looser, still valid bound).
    pub fn upper_bound(&self, state: &State) -> f64 {
        if state.terminal {
            return 0.0;
        }
        let d = (self.distance_to_goal(state.position) - EGO_RADIUS).max(0.0) as f64;
        optimistic_value((d / MOVE as f64).ceil(), STEP_REWARD, GOAL_REWARD)
    }
}

impl Task for LightDark {
    type State = State;
    type Action = Action;
    type Observation = Observation;

    fn step(
        &self,
        state: &State,
        action: Action,
        given: Option<&Observation>,
        rng: &mut SmallRng,
    ) -> Step<State, Observation> {
        debug_assert!(!state.terminal, "stepping a terminal state");
        let mut next = *state;
        next.step += 1;
        let reward = match action {
            Action::Stop => {
                next.terminal = true;
                if self.distance_to_goal(state.position) <= EGO_RADIUS {
                    GOAL_REWARD
                } else {
                    next.failure = true;
                    FAILURE_REWARD
                }
            }
            Action::Move(heading) => {
                next.position[0] += MOVE * heading.cos();
                next.position[1] += MOVE * heading.sin();
                if next.step == MAX_STEPS {
                    next.terminal = true;
                    next.failure = true;
                    FAILURE_REWARD
                } else {
                    STEP_REWARD
                }
            }
        };
        let (observation, log_likelihood) = match given {
            Some(observation) => (*observation, self.log_likelihood(observation, &next)),
            None => (self.observe(&next, rng), 0.0),
        };
        Step {
            next,
            reward,
            observation,
            log_likelihood,
        }
    }

    fn is_terminal(state: &State) -> bool {
        state.terminal
    }

    fn failed(state: &State) -> bool {
        state.failure
    }

    fn sample_prior(&self, rng: &mut SmallRng) -> State {
        let spread = Normal::new(0.0f32, START_STD).expect("a valid deviation");
        State {
            step: 0,
            position: [
                self.start_mean[0] + spread.sample(rng),
                self.start_mean[1] + spread.sample(rng),
            ],
            terminal: false,
            failure: false,
        }
    }
}

impl PomdpTask for LightDark {
    const NAME: &'static str = "LightDark";
    const SCENARIOS: usize = 20;
    const SEARCH_DEPTH: usize = 60;
    const DEFAULT_LENGTH: usize = 8;
    const PARTICLE_FLOATS: usize = 3;
    const TASK_FLOATS: usize = 5;
    const CONTEXT_FLOATS: usize = 3;
    type Cell = ObservationCell;

    fn random(rng: &mut SmallRng) -> Self {
        LightDark::random(rng).0
    }

    fn encode_task(&self) -> Vec<f32> {
        vec![
            self.goal[0],
            self.goal[1],
            self.light_x,
            self.start_mean[0],
            self.start_mean[1],
        ]
    }

    fn decode_task(f: &[f32]) -> Self {
        LightDark {
            goal: [f[0], f[1]],
            light_x: f[2],
            start_mean: [f[3], f[4]],
        }
    }

    fn encode_state(state: &State, out: &mut Vec<f32>) {
        out.extend(state.encode());
    }

    fn decode_state(f: &[f32]) -> State {
        State::decode([f[0], f[1], f[2]])
    }

    /// The 8 curves' moves, then the single stop (index 8).
    fn macros(parameters: &[f32], length: usize) -> opof_sdk::Result<Vec<Vec<Action>>> {
        let mut macros: Vec<Vec<Action>> = curve_headings(parameters, length)?
            .into_iter()
            .map(|headings| headings.into_iter().map(Action::Move).collect())
            .collect();
        macros.push(vec![Action::Stop]);
        Ok(macros)
    }

    fn cell(observation: &Observation) -> ObservationCell {
        LightDark::cell(observation)
    }

    fn value_bound(&self, state: &State) -> f64 {
        self.upper_bound(state)
    }

    fn particle_error(particle: &State, truth: &State) -> f64 {
        distance(particle.position, truth.position) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::rand::SeedableRng;

    fn task() -> LightDark {
        LightDark {
            goal: [3.0, 0.0],
            light_x: -3.5,
            start_mean: [-1.0, 0.0],
        }
    }

    fn at(x: f32, y: f32) -> State {
        State {
            step: 0,
            position: [x, y],
            terminal: false,
            failure: false,
        }
    }

    #[test]
    fn the_upper_bound_keeps_the_original_formula() {
        // `docs/original/pomdp.md` §3.4: at distance 3.0 from the goal, n = 5.
        let bound = task().upper_bound(&at(0.0, 0.0));
        assert!((bound - 92.238757).abs() < 1e-5, "{bound}");
        assert_eq!(task().upper_bound(&at(3.4, 0.0)), 100.0);
        let mut done = at(0.0, 0.0);
        done.terminal = true;
        assert_eq!(task().upper_bound(&done), 0.0);
    }

    #[test]
    fn stopping_at_the_goal_succeeds_and_elsewhere_fails() {
        let mut rng = SmallRng::seed_from_u64(0);
        let win = task().step(&at(2.6, 0.0), Action::Stop, None, &mut rng);
        assert_eq!(win.reward, 100.0);
        assert!(win.next.terminal && !win.next.failure);
        let lose = task().step(&at(0.0, 0.0), Action::Stop, None, &mut rng);
        assert_eq!(lose.reward, -100.0);
        assert!(lose.next.terminal && lose.next.failure);
    }

    #[test]
    fn sixty_moves_end_the_episode_at_minus_105_9() {
        let mut rng = SmallRng::seed_from_u64(0);
        let mut state = at(0.0, 0.0);
        let mut total = 0.0;
        for k in 1..=MAX_STEPS {
            assert!(!state.terminal);
            let step = task().step(&state, Action::Move(1.0), None, &mut rng);
            total += step.reward;
            state = step.next;
            assert_eq!(state.terminal, k == MAX_STEPS);
        }
        assert!(state.failure);
        assert!((total - -105.9).abs() < 1e-9, "{total}");
        // Moves are exact: 0.5 along the heading, no noise.
        let moved = task().step(&at(0.0, 0.0), Action::Move(0.0), None, &mut rng);
        assert_eq!(moved.next.position, [0.5, 0.0]);
    }

    #[test]
    fn the_observation_likelihood_table() {
        let t = task();
        let lit = at(-3.5, 1.0);
        let dark = at(0.0, 1.0);
        let exact = t.log_likelihood(&Some([-3.5, 1.0]), &lit);
        let expected = 2.0 * (-(0.5 * std::f32::consts::TAU.ln()) - 0.1f32.ln());
        assert!((exact - expected).abs() < 1e-5, "{exact} vs {expected}");
        assert_eq!(t.log_likelihood(&None, &lit), f32::NEG_INFINITY);
        assert_eq!(t.log_likelihood(&None, &dark), 0.0);
        assert_eq!(
            t.log_likelihood(&Some([0.0, 1.0]), &dark),
            f32::NEG_INFINITY
        );
        assert_eq!(LightDark::cell(&None), ObservationCell::Dark);
        assert_eq!(
            LightDark::cell(&Some([-0.2, 1.3])),
            ObservationCell::Cell(-1, 2)
        );
        let mut rng = SmallRng::seed_from_u64(3);
        assert!(t
            .step(&dark, Action::Move(0.0), None, &mut rng)
            .observation
            .is_none());
        let seen = t.step(
            &at(-3.25, 1.0),
            Action::Move(std::f32::consts::PI),
            None,
            &mut rng,
        );
        let [x, y] = seen.observation.expect("in the light");
        assert!((x - -3.75).abs() < 0.5 && (y - 1.0).abs() < 0.5, "{x} {y}");
    }

    #[test]
    fn task_parameters_are_well_separated_at_about_2_3_percent_acceptance() {
        let mut rng = SmallRng::seed_from_u64(7);
        let (mut draws, episodes) = (0u32, 2000);
        for _ in 0..episodes {
            let (t, n) = LightDark::random(&mut rng);
            draws += n;
            let [sx, sy] = t.start_mean;
            let [gx, gy] = t.goal;
            assert!(((sx - gx).powi(2) + (sy - gy).powi(2)).sqrt() >= 4.0);
            assert!((sx - t.light_x).abs() >= 4.0 && (gx - t.light_x).abs() >= 4.0);
            assert!([sx, sy, gx, gy, t.light_x].iter().all(|v| v.abs() <= 4.0));
        }
        let acceptance = episodes as f64 / draws as f64;
        assert!((0.019..0.027).contains(&acceptance), "{acceptance}");
    }

    #[test]
    fn encoding_loses_the_flags_as_the_original_does() {
        let mut s = at(1.0, 2.0);
        s.step = 7;
        s.terminal = true;
        let back = State::decode(s.encode());
        assert_eq!((back.step, back.position), (7, [1.0, 2.0]));
        assert!(!back.terminal);
    }
}
