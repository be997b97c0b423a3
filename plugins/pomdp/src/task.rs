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

    /// Draws a state from the initial belief.
    fn sample_prior(&self, rng: &mut SmallRng) -> Self::State;
}
