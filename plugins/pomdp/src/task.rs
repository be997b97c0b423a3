//! What a POMDP task provides to the belief and the planner: a primitive step that
//! samples a transition and either samples an observation or scores a given one.

use opof_sdk::rand::rngs::SmallRng;

/// The result of one primitive step.
#[derive(Clone, Debug, PartialEq)]
pub struct Step<S, O> {
    /// The successor state.
    pub next: S,
    /// The reward of the step.
    pub reward: f64,
    /// The observation: sampled, or the one given.
    pub observation: O,
    /// `log p(observation | next)` when the observation was given, else 0.
    pub log_likelihood: f32,
}

/// A POMDP task.
pub trait Task {
    /// A world state (a particle of the belief).
    type State: Clone;
    /// A primitive action.
    type Action: Copy;
    /// An observation.
    type Observation: Clone;

    /// One primitive step from a non-terminal `state`: samples the transition, then
    /// samples an observation of the successor, or, with `given`, scores that one.
    fn step(
        &self,
        state: &Self::State,
        action: Self::Action,
        given: Option<&Self::Observation>,
        rng: &mut SmallRng,
    ) -> Step<Self::State, Self::Observation>;

    /// Whether the episode is over in `state`.
    fn is_terminal(state: &Self::State) -> bool;

    /// Whether the episode failed in `state`.
    fn failed(state: &Self::State) -> bool;

    /// Draws a state from the initial belief.
    fn sample_prior(&self, rng: &mut SmallRng) -> Self::State;
}

/// What executing a macro-action did (`docs/original/pomdp.md` §2.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Executed<S, O> {
    /// The state after each executed primitive step; the last is the final state.
    pub states: Vec<S>,
    /// The observation of each executed step.
    pub observations: Vec<O>,
    /// `Σ γʲ rⱼ` over the executed steps.
    pub discounted: f64,
    /// `Σ rⱼ`.
    pub undiscounted: f64,
}

/// Applies `actions` to a copy of `state` in order, at most `max_steps` of them,
/// stopping early once the state is terminal; observations are sampled.
pub fn execute_macro<T: Task>(
    task: &T,
    state: &T::State,
    actions: &[T::Action],
    max_steps: usize,
    rng: &mut SmallRng,
) -> Executed<T::State, T::Observation> {
    let mut executed = Executed {
        states: Vec::with_capacity(actions.len()),
        observations: Vec::with_capacity(actions.len()),
        discounted: 0.0,
        undiscounted: 0.0,
    };
    let mut current = state.clone();
    let mut discount = 1.0;
    for &action in actions.iter().take(max_steps) {
        if T::is_terminal(&current) {
            break;
        }
        let step = task.step(&current, action, None, rng);
        executed.discounted += discount * step.reward;
        executed.undiscounted += step.reward;
        discount *= crate::GAMMA;
        current = step.next;
        executed.states.push(current.clone());
        executed.observations.push(step.observation);
    }
    executed
}

/// A task as `POMDPMacro` runs it: its DESPOT settings, its macro-actions, the encoding
/// of its parameters and particles, and how a belief's error is measured.
pub trait PomdpTask:
    Task<State: Copy + PartialEq + std::fmt::Debug + Send, Action: Send> + Copy + Send + Sync
{
    /// The name in `POMDPMacro[name]`.
    const NAME: &'static str;
    /// DESPOT's scenarios K.
    const SCENARIOS: usize;
    /// The primitive search horizon (DESPOT's depth is `ceil(horizon / L)`).
    const SEARCH_DEPTH: usize;
    /// The default macro-action length `L`.
    const DEFAULT_LENGTH: usize;
    /// Floats of a particle's encoding.
    const PARTICLE_FLOATS: usize;
    /// Floats of the task parameters in a payload (the context first).
    const TASK_FLOATS: usize;
    /// Floats of the learner's context.
    const CONTEXT_FLOATS: usize;

    /// An observation's DESPOT branch key.
    type Cell: Ord + Clone;

    /// Random task parameters for a new episode.
    fn random(rng: &mut SmallRng) -> Self;
    /// The task parameters as floats (`TASK_FLOATS`, the context first).
    fn encode_task(&self) -> Vec<f32>;
    /// Task parameters from their floats.
    fn decode_task(floats: &[f32]) -> Self;
    /// Appends a particle's encoding (`PARTICLE_FLOATS` floats) to `out`: a belief of
    /// 10,000 particles is encoded into one buffer, with no allocation per particle.
    fn encode_state(state: &Self::State, out: &mut Vec<f32>);
    /// A live particle from its encoding.
    fn decode_state(floats: &[f32]) -> Self::State;
    /// The macro-actions of a `Sphere(8, 6)` parameter.
    fn macros(parameters: &[f32], length: usize) -> opof_sdk::Result<Vec<Vec<Self::Action>>>;
    /// An observation's branch.
    fn cell(observation: &Self::Observation) -> Self::Cell;
    /// The upper bound of a particle's value.
    fn value_bound(&self, state: &Self::State) -> f64;
    /// The error of a particle against the true state.
    fn particle_error(particle: &Self::State, truth: &Self::State) -> f64;
}

/// A particle's step count from its encoded float: the nearest non-negative integer.
/// Computed as `(x + 0.5)` truncated, which on baseline x86-64 is two instructions where
/// `f32::round` is a library call, once per particle of every decoded belief.
pub fn decode_step(encoded: f32) -> u32 {
    (encoded + 0.5) as u32
}

/// The Euclidean distance between two points.
pub fn distance(a: [f32; 2], b: [f32; 2]) -> f32 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// `ln N(v; μ, σ)`.
pub fn log_normal(v: f32, mean: f32, sd: f32) -> f32 {
    const HALF_LN_TAU: f32 = 0.918_938_5;
    -HALF_LN_TAU - sd.ln() - (v - mean).powi(2) / (2.0 * sd * sd)
}

/// The tasks' upper-bound heuristic for a live particle that needs at least `steps` more
/// primitive steps to succeed (`docs/original/pomdp.md` §3.4, §4.5), with the original's
/// `(1 − n)` denominator kept (a looser, still valid bound).
pub fn optimistic_value(steps: f64, step_reward: f64, goal_reward: f64) -> f64 {
    if steps <= 1.0 {
        return goal_reward;
    }
    let discount = crate::GAMMA.powf(steps - 1.0);
    (1.0 - discount) / (1.0 - steps) * step_reward + discount * goal_reward
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_counts_decode_to_the_nearest_non_negative_integer() {
        for (x, step) in [
            (0.0, 0),
            (3.0, 3),
            (2.6, 3),
            (2.4, 2),
            (-0.7, 0),
            (-3.0, 0),
            (f32::NAN, 0),
        ] {
            assert_eq!(decode_step(x), step, "{x}");
        }
        assert_eq!(decode_step(16_777_216.0), 16_777_216);
    }
}
