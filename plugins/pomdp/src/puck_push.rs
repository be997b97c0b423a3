//! The `PuckPush` task (`docs/original/pomdp.md` §4): a disc robot pushes a puck across a
//! walled board to a goal; the robot is always seen, the puck is hidden behind two vertical
//! strips and flickers out of sight elsewhere.

use opof_sdk::rand::{rngs::SmallRng, Rng};
use rand_distr::{Distribution, Normal};

use crate::{
    macro_action::curve_headings,
    task::{decode_step, distance, log_normal, optimistic_value, PomdpTask, Step, Task},
};

/// The robot's and the puck's radii, and the distance at which they touch.
pub const BOT_RADIUS: f32 = 38.0;
pub const PUCK_RADIUS: f32 = 16.0;
pub const CONTACT: f32 = BOT_RADIUS + PUCK_RADIUS;
/// The goal disc's radius; the puck is in when its centre is within `80 − 16`.
pub const GOAL_RADIUS: f32 = 80.0;
/// Where the robot's centre may be (strictly): the board shrunk by its radius.
pub const BOT_REGION: [[f32; 2]; 2] = [[75.0, 1212.0], [78.0, 520.0]];
/// Where the puck's centre may be (strictly).
pub const PUCK_REGION: [[f32; 2]; 2] = [[53.0, 1234.0], [56.0, 542.0]];
/// The two strips hiding the puck, expanded by its radius (inclusive).
pub const OCCLUDERS: [[[f32; 2]; 2]; 2] = [
    [[574.0, 716.0], [24.0, 574.0]],
    [[774.0, 916.0], [24.0, 574.0]],
];
/// Nominal starts.
pub const BOT_START: [f32; 2] = [300.0, 299.0];
pub const PUCK_START: [f32; 2] = [450.0, 299.0];
/// The standard deviation of the start around the nominal one, per coordinate.
pub const START_NOISE: f32 = 4.0;
/// Dynamics (`docs/original/pomdp.md` §4.2).
pub const DELTA: f32 = 2.0;
pub const BOT_SPEED: f32 = 50.0;
pub const BOT_SPEED_NOISE: f32 = 2.5;
pub const HEADING_NOISE: f32 = 0.05;
pub const ROLL_CONSTANT: f32 = 0.01;
pub const ROLL_CONSTANT_NOISE: f32 = 0.003;
pub const ROLL_DISPLACEMENT_NOISE: f32 = 0.03;
/// Observations (`docs/original/pomdp.md` §4.3).
pub const BOT_OBSERVATION_NOISE: f32 = 3.0;
pub const PUCK_OBSERVATION_NOISE: f32 = 5.0;
pub const PUCK_FLICKER: f32 = 0.1;
/// The episode's step cap and rewards.
pub const MAX_STEPS: u32 = 100;
pub const STEP_REWARD: f64 = -0.1;
pub const GOAL_REWARD: f64 = 100.0;
pub const FAILURE_REWARD: f64 = -100.0;

/// One episode's task parameters: the goal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PuckPush {
    /// The goal's centre.
    pub goal: [f32; 2],
}

/// A world state: the particle encoding `[step, bot_x, bot_y, puck_x, puck_y]` plus the
/// two flags it loses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Primitive steps taken.
    pub step: u32,
    /// The robot's centre.
    pub bot: [f32; 2],
    /// The puck's centre.
    pub puck: [f32; 2],
    /// The episode is over.
    pub terminal: bool,
    /// It ended in failure.
    pub failure: bool,
}

impl State {
    /// `[step, bot_x, bot_y, puck_x, puck_y]`.
    pub fn encode(&self) -> [f32; 5] {
        [
            self.step as f32,
            self.bot[0],
            self.bot[1],
            self.puck[0],
            self.puck[1],
        ]
    }

    /// A state from its encoding: always live (`docs/original/pomdp.md` §2.3).
    pub fn decode(e: [f32; 5]) -> State {
        State {
            step: decode_step(e[0]),
            bot: [e[1], e[2]],
            puck: [e[3], e[4]],
            terminal: false,
            failure: false,
        }
    }
}

/// An observation: the robot's position, and the puck's unless it is hidden.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// The observed robot centre.
    pub bot: [f32; 2],
    /// The observed puck centre, `None` when hidden or flickering.
    pub puck: Option<[f32; 2]>,
}

/// DESPOT's branch of an observation (`docs/original/pomdp.md` §4.4): unit cells, a hidden
/// puck its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObservationCell {
    /// The robot's cell.
    pub bot: (i32, i32),
    /// The puck's cell, `None` when not seen.
    pub puck: Option<(i32, i32)>,
}

fn inside(p: [f32; 2], region: [[f32; 2]; 2]) -> bool {
    p[0] > region[0][0] && p[0] < region[0][1] && p[1] > region[1][0] && p[1] < region[1][1]
}

/// A normal draw, redrawn while `keep` refuses it.
fn truncated(rng: &mut SmallRng, mean: f32, sd: f32, keep: impl Fn(f32) -> bool) -> f32 {
    let normal = Normal::new(mean, sd).expect("a valid deviation");
    loop {
        let v = normal.sample(rng);
        if keep(v) {
            return v;
        }
    }
}

/// The first ratio `r ∈ [0, 1]` at which the segment `a + rΔ` comes within `CONTACT` of
/// `puck` (`docs/original/pomdp.md` §4.2's root rule), if any.
pub fn contact(a: [f32; 2], delta: [f32; 2], puck: [f32; 2]) -> Option<f32> {
    let rel = [a[0] - puck[0], a[1] - puck[1]];
    let qa = delta[0] * delta[0] + delta[1] * delta[1];
    let qb = 2.0 * (rel[0] * delta[0] + rel[1] * delta[1]);
    let qc = rel[0] * rel[0] + rel[1] * rel[1] - CONTACT * CONTACT;
    let discriminant = qb * qb - 4.0 * qa * qc;
    let unit = |r: f32| (0.0..=1.0).contains(&r).then_some(r);
    if discriminant < 0.0 || qa == 0.0 {
        return None;
    }
    if discriminant == 0.0 {
        return unit(-qb / (2.0 * qa));
    }
    let root = discriminant.sqrt();
    let (small, large) = ((-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa));
    unit(small).or_else(|| unit(large))
}

fn rotate(v: [f32; 2], angle: f32) -> [f32; 2] {
    let (s, c) = angle.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// Wraps an angle into (−π, π].
fn wrap(angle: f32) -> f32 {
    use std::f32::consts::{PI, TAU};
    let mut a = angle % TAU;
    if a <= -PI {
        a += TAU;
    } else if a > PI {
        a -= TAU;
    }
    a
}

impl PuckPush {
    /// Draws the goal in the white area on the right (`docs/original/pomdp.md` §4.1).
    pub fn random(rng: &mut SmallRng) -> PuckPush {
        PuckPush {
            goal: [rng.gen_range(980.0..=1167.0), rng.gen_range(125.0..=475.0)],
        }
    }

    /// The learner's context `[goal_x, goal_y]`.
    pub fn context(&self) -> [f32; 2] {
        self.goal
    }

    /// Whether the puck at `puck` is hidden behind a strip.
    pub fn occluded(puck: [f32; 2]) -> bool {
        OCCLUDERS.iter().any(|[xs, ys]| {
            (xs[0]..=xs[1]).contains(&puck[0]) && (ys[0]..=ys[1]).contains(&puck[1])
        })
    }

    /// `log p(observation | state)` (`docs/original/pomdp.md` §4.3), without the original's
    /// missing `ln 0.9` for a visible puck that did not flicker (kept, as the original has
    /// it).
    pub fn log_likelihood(&self, observation: &Observation, state: &State) -> f32 {
        let bot = log_normal(observation.bot[0], state.bot[0], BOT_OBSERVATION_NOISE)
            + log_normal(observation.bot[1], state.bot[1], BOT_OBSERVATION_NOISE);
        let puck = match (Self::occluded(state.puck), observation.puck) {
            (false, None) => PUCK_FLICKER.ln(),
            (false, Some([x, y])) => {
                log_normal(x, state.puck[0], PUCK_OBSERVATION_NOISE)
                    + log_normal(y, state.puck[1], PUCK_OBSERVATION_NOISE)
            }
            (true, None) => 0.0,
            (true, Some(_)) => f32::NEG_INFINITY,
        };
        bot + puck
    }

    fn observe(&self, state: &State, rng: &mut SmallRng) -> Observation {
        let bot_noise = Normal::new(0.0f32, BOT_OBSERVATION_NOISE).expect("a valid deviation");
        let bot = [
            state.bot[0] + bot_noise.sample(rng),
            state.bot[1] + bot_noise.sample(rng),
        ];
        let puck = if Self::occluded(state.puck) || rng.gen::<f32>() < PUCK_FLICKER {
            None
        } else {
            let noise = Normal::new(0.0f32, PUCK_OBSERVATION_NOISE).expect("a valid deviation");
            Some([
                state.puck[0] + noise.sample(rng),
                state.puck[1] + noise.sample(rng),
            ])
        };
        Observation { bot, puck }
    }

    /// DESPOT's branch of an observation.
    pub fn cell(observation: &Observation) -> ObservationCell {
        let floor = |p: [f32; 2]| (p[0].floor() as i32, p[1].floor() as i32);
        ObservationCell {
            bot: floor(observation.bot),
            puck: observation.puck.map(floor),
        }
    }

    /// The upper bound of a particle's value (`docs/original/pomdp.md` §4.5), the `(1 − n)`
    /// quirk kept.
    pub fn upper_bound(&self, state: &State) -> f64 {
        if state.terminal {
            return 0.0;
        }
        let d = (distance(self.goal, state.puck) - (GOAL_RADIUS - PUCK_RADIUS)) as f64;
        let n = (d / (BOT_SPEED * DELTA) as f64).ceil();
        optimistic_value(n, STEP_REWARD, GOAL_REWARD)
    }

    /// The move of `docs/original/pomdp.md` §4.2 with given noise: heading `θ + η`, speed
    /// `v`, roll constant `k` and roll displacement `δ`. Returns the new robot and puck
    /// centres.
    pub fn push(
        state: &State,
        heading: f32,
        speed: f32,
        k: f32,
        delta: f32,
    ) -> ([f32; 2], [f32; 2]) {
        let u = [heading.cos(), heading.sin()];
        let a = state.bot;
        let step = [u[0] * speed * DELTA, u[1] * speed * DELTA];
        let b = [a[0] + step[0], a[1] + step[1]];
        let length = (step[0] * step[0] + step[1] * step[1]).sqrt();
        let Some(r) = contact(a, step, state.puck) else {
            return (b, state.puck);
        };
        let q = [a[0] + r * step[0], a[1] + r * step[1]];
        let w = [state.puck[0] - q[0], state.puck[1] - q[1]];
        let theta0 = wrap((u[0] * w[1] - u[1] * w[0]).atan2(u[0] * w[0] + u[1] * w[1]));
        let rest = (1.0 - r) * length;
        let rolled = if theta0 == 0.0 {
            rest
        } else {
            rest.min((std::f32::consts::PI / (2.0 * theta0.abs())).ln() / k)
        };
        let theta = theta0 * (k * rolled).exp();
        let along = (r + rolled / length).min(1.0);
        let offset = rotate(u, theta);
        let reach = (1.0 + 0.001 + delta) * CONTACT;
        let puck = [
            a[0] + along * step[0] + reach * offset[0],
            a[1] + along * step[1] + reach * offset[1],
        ];
        (b, puck)
    }
}

impl Task for PuckPush {
    type State = State;
    type Action = f32;
    type Observation = Observation;

    fn step(
        &self,
        state: &State,
        heading: f32,
        given: Option<&Observation>,
        rng: &mut SmallRng,
    ) -> Step<State, Observation> {
        debug_assert!(!state.terminal, "stepping a terminal state");
        let eta = Normal::new(0.0f32, HEADING_NOISE)
            .expect("a valid deviation")
            .sample(rng);
        let speed = truncated(rng, BOT_SPEED, BOT_SPEED_NOISE, |v| v > 0.0);
        let k = truncated(rng, ROLL_CONSTANT, ROLL_CONSTANT_NOISE, |v| v > 0.0);
        let delta = truncated(rng, 0.0, ROLL_DISPLACEMENT_NOISE, |v| v >= 0.0);
        let (bot, puck) = Self::push(state, heading + eta, speed, k, delta);
        let mut next = State {
            step: state.step + 1,
            bot,
            puck,
            terminal: false,
            failure: false,
        };
        let reward = if !inside(bot, BOT_REGION) || !inside(puck, PUCK_REGION) {
            next.terminal = true;
            next.failure = true;
            FAILURE_REWARD
        } else if distance(puck, self.goal) <= GOAL_RADIUS - PUCK_RADIUS {
            next.terminal = true;
            GOAL_REWARD
        } else if next.step == MAX_STEPS {
            next.terminal = true;
            next.failure = true;
            FAILURE_REWARD
        } else {
            STEP_REWARD
        };
        let (observation, log_likelihood) = match given {
            Some(o) => (*o, self.log_likelihood(o, &next)),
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
        let noise = Normal::new(0.0f32, START_NOISE).expect("a valid deviation");
        State {
            step: 0,
            bot: [
                BOT_START[0] + noise.sample(rng),
                BOT_START[1] + noise.sample(rng),
            ],
            puck: [
                PUCK_START[0] + noise.sample(rng),
                PUCK_START[1] + noise.sample(rng),
            ],
            terminal: false,
            failure: false,
        }
    }
}

impl PomdpTask for PuckPush {
    const NAME: &'static str = "PuckPush";
    const SCENARIOS: usize = 30;
    const SEARCH_DEPTH: usize = 100;
    const DEFAULT_LENGTH: usize = 5;
    const PARTICLE_FLOATS: usize = 5;
    const TASK_FLOATS: usize = 2;
    const CONTEXT_FLOATS: usize = 2;
    type Cell = ObservationCell;

    fn random(rng: &mut SmallRng) -> Self {
        PuckPush::random(rng)
    }

    fn encode_task(&self) -> Vec<f32> {
        self.goal.to_vec()
    }

    fn decode_task(f: &[f32]) -> Self {
        PuckPush { goal: [f[0], f[1]] }
    }

    fn encode_state(state: &State, out: &mut Vec<f32>) {
        out.extend(state.encode());
    }

    fn decode_state(f: &[f32]) -> State {
        State::decode([f[0], f[1], f[2], f[3], f[4]])
    }

    /// The 8 curves' headings; there is no stop action.
    fn macros(parameters: &[f32], length: usize) -> opof_sdk::Result<Vec<Vec<f32>>> {
        curve_headings(parameters, length)
    }

    fn cell(observation: &Observation) -> ObservationCell {
        PuckPush::cell(observation)
    }

    fn value_bound(&self, state: &State) -> f64 {
        self.upper_bound(state)
    }

    /// The mean of the robot's and the puck's distances.
    fn particle_error(particle: &State, truth: &State) -> f64 {
        ((distance(particle.bot, truth.bot) + distance(particle.puck, truth.puck)) / 2.0) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::rand::SeedableRng;

    fn nominal() -> State {
        State {
            step: 0,
            bot: BOT_START,
            puck: PUCK_START,
            terminal: false,
            failure: false,
        }
    }

    #[test]
    fn the_upper_bound_example_of_the_spec() {
        let task = PuckPush {
            goal: [1058.0, 428.0],
        };
        let bound = task.upper_bound(&nominal());
        assert!((bound - 90.394001).abs() < 1e-5, "{bound}");
    }

    #[test]
    fn a_push_along_x_touches_after_96_units_and_carries_the_puck() {
        // No noise: the first 100-unit move touches the puck at 150 − 54 = 96.
        let a = nominal();
        let r = contact(a.bot, [100.0, 0.0], a.puck).expect("contact");
        assert!((r * 100.0 - 96.0).abs() < 1e-3, "{r}");
        let (bot, puck) = PuckPush::push(&a, 0.0, BOT_SPEED, ROLL_CONSTANT, 0.0);
        assert_eq!(bot, [400.0, 299.0]);
        // Head-on (θ0 = 0): the puck stays ahead, 1.001·54 beyond the bot's end.
        assert!((puck[0] - (400.0 + 1.001 * 54.0)).abs() < 1e-2, "{puck:?}");
        assert!((puck[1] - 299.0).abs() < 1e-3);
        // A glancing push rolls the puck around the bot and off to the side.
        let glancing = State {
            puck: [430.0, 330.0],
            ..a
        };
        let (_, side) = PuckPush::push(&glancing, 0.0, BOT_SPEED, ROLL_CONSTANT, 0.0);
        assert!(side[1] > 330.0 && side[0] > 430.0, "{side:?}");
        // It ends just outside the bot, never inside it.
        assert!(distance(side, [400.0, 299.0]) >= CONTACT, "{side:?}");
        // No contact: the puck stays.
        let away = State {
            puck: [450.0, 450.0],
            ..a
        };
        assert_eq!(
            PuckPush::push(&away, 0.0, BOT_SPEED, ROLL_CONSTANT, 0.0).1,
            [450.0, 450.0]
        );
    }

    #[test]
    fn a_puck_within_64_of_the_goal_ends_the_episode_with_100() {
        let task = PuckPush {
            goal: [700.0, 299.0],
        };
        let mut rng = SmallRng::seed_from_u64(1);
        // The bot touches the puck 16 units into its move and pushes it within 64.
        let near = State {
            bot: [540.0, 299.0],
            puck: [610.0, 299.0],
            ..nominal()
        };
        let step = task.step(&near, 0.0, None, &mut rng);
        assert!(step.next.terminal && !step.next.failure, "{step:?}");
        assert_eq!(step.reward, 100.0);
    }

    #[test]
    fn leaving_the_board_fails_and_the_cap_ends_the_episode() {
        let task = PuckPush {
            goal: [1100.0, 300.0],
        };
        let mut rng = SmallRng::seed_from_u64(2);
        let edge = State {
            bot: [100.0, 299.0],
            ..nominal()
        };
        let step = task.step(&edge, std::f32::consts::PI, None, &mut rng);
        assert!(step.next.failure && step.reward == -100.0);
        let late = State {
            step: MAX_STEPS - 1,
            bot: [300.0, 150.0],
            puck: [450.0, 450.0],
            ..nominal()
        };
        let step = task.step(&late, 0.0, None, &mut rng);
        assert!(
            step.next.terminal && step.next.failure && step.reward == -100.0,
            "{step:?}"
        );
    }

    #[test]
    fn the_observation_likelihood_table() {
        let task = PuckPush {
            goal: [1100.0, 300.0],
        };
        let visible = nominal();
        let hidden = State {
            puck: [650.0, 300.0],
            ..nominal()
        };
        assert!(PuckPush::occluded(hidden.puck) && !PuckPush::occluded(visible.puck));
        let bot_only = 2.0 * log_normal(0.0, 0.0, BOT_OBSERVATION_NOISE);
        let seen = |puck| Observation {
            bot: BOT_START,
            puck,
        };
        let flicker = task.log_likelihood(&seen(None), &visible);
        assert!((flicker - (bot_only + 0.1f32.ln())).abs() < 1e-5);
        let exact = task.log_likelihood(&seen(Some(PUCK_START)), &visible);
        assert!((exact - (bot_only + 2.0 * log_normal(0.0, 0.0, 5.0))).abs() < 1e-5);
        assert!((task.log_likelihood(&seen(None), &hidden) - bot_only).abs() < 1e-5);
        assert_eq!(
            task.log_likelihood(&seen(Some([650.0, 300.0])), &hidden),
            f32::NEG_INFINITY
        );
        let cell = PuckPush::cell(&seen(Some([450.7, -0.2])));
        assert_eq!(
            cell,
            ObservationCell {
                bot: (300, 299),
                puck: Some((450, -1))
            }
        );
        assert_eq!(PuckPush::cell(&seen(None)).puck, None);
    }

    #[test]
    fn goals_and_starts_come_from_their_ranges() {
        let mut rng = SmallRng::seed_from_u64(3);
        for _ in 0..200 {
            let task = PuckPush::random(&mut rng);
            assert!(
                (980.0..=1167.0).contains(&task.goal[0]) && (125.0..=475.0).contains(&task.goal[1])
            );
            let s = task.sample_prior(&mut rng);
            assert!(distance(s.bot, BOT_START) < 30.0 && distance(s.puck, PUCK_START) < 30.0);
        }
        let back = State::decode(nominal().encode());
        assert_eq!(back, nominal());
    }
}
