//! One OPOF planner call on a belief (`docs/original/pomdp.md` §7.1): the macro-actions of
//! the learned parameters, K scenarios drawn from the belief, and DESPOT over the
//! macro-actions. The objective handed to the optimizer is DESPOT's root lower bound.

use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

use crate::{
    belief::Belief,
    despot::{self, Budget, Config, Decision, Model},
    task::{execute_macro, PomdpTask},
    GAMMA,
};

/// The ξ of DESPOT's weighted excess uncertainty.
pub const XI: f64 = 0.95;

/// DESPOT's tree depth and per-level discount for macro-actions of `length`
/// (`docs/original/pomdp.md` §6.1): `ceil(SEARCH_DEPTH / L)` levels, `γ^L` each.
pub fn levels(search_depth: usize, length: usize) -> (usize, f64) {
    (search_depth.div_ceil(length), GAMMA.powi(length as i32))
}

/// A task behind DESPOT's interface: an action is a macro-action, and its randomness
/// comes from the scenario's number alone.
pub struct MacroModel<'a, T: PomdpTask> {
    /// The task.
    pub task: &'a T,
    /// The macro-actions.
    pub macros: &'a [Vec<T::Action>],
}

/// A seed from a scenario's number in `[0, 1]`: `⌊rnd · (2⁶⁴ − 1)⌋`.
fn scenario_seed(random: f64) -> u64 {
    (random * u64::MAX as f64) as u64
}

impl<T: PomdpTask> Model for MacroModel<'_, T> {
    type State = T::State;
    type Key = Vec<T::Cell>;

    fn actions(&self) -> usize {
        self.macros.len()
    }

    fn step(&self, state: &mut Self::State, random: f64, action: usize) -> (f64, Self::Key, bool) {
        let mut rng = SmallRng::seed_from_u64(scenario_seed(random));
        let executed = execute_macro(self.task, state, &self.macros[action], usize::MAX, &mut rng);
        if let Some(last) = executed.states.last() {
            *state = *last;
        }
        let key = executed.observations.iter().map(T::cell).collect();
        (executed.discounted, key, T::is_terminal(state))
    }

    fn upper_bound(&self, state: &Self::State) -> f64 {
        self.task.value_bound(state)
    }
}

/// Plans on a belief with the macro-actions of `parameters` (48 floats). The belief is
/// bootstrapped first (every decoded particle is live; `docs/original/pomdp.md` §2.3), then
/// the scenarios are drawn from it.
pub fn solve<T: PomdpTask>(
    task: &T,
    belief: &Belief<T>,
    parameters: &[f32],
    length: usize,
    budget: Budget,
    seed: u64,
) -> opof_sdk::Result<Decision> {
    let macros = T::macros(parameters, length)?;
    let mut rng = SmallRng::seed_from_u64(seed);
    let belief = belief.non_terminal_resampled(&mut rng);
    let scenarios = (0..T::SCENARIOS)
        .map(|_| *belief.sample(&mut rng))
        .collect();
    let (depth, discount) = levels(T::SEARCH_DEPTH, length);
    let config = Config {
        depth,
        discount,
        xi: XI,
        budget,
    };
    let model = MacroModel {
        task,
        macros: &macros,
    };
    Ok(despot::search(
        &model,
        scenarios,
        &config,
        opof_sdk::util::seed::derive(seed, "despot", 0),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        light_dark::{LightDark, State},
        puck_push::PuckPush,
    };

    fn parameters() -> Vec<f32> {
        // Eight straight curves, one per compass direction.
        (0..8)
            .flat_map(|i| {
                let a = i as f32 * std::f32::consts::TAU / 8.0;
                let (c, s) = (a.cos() / 3f32.sqrt(), a.sin() / 3f32.sqrt());
                [c, s, c, s, c, s]
            })
            .collect()
    }

    fn task() -> LightDark {
        LightDark {
            goal: [3.0, 0.0],
            light_x: -3.5,
            start_mean: [-1.0, 0.0],
        }
    }

    fn belief_at(x: f32, y: f32) -> Belief<LightDark> {
        Belief::from_particles(vec![
            State {
                step: 0,
                position: [x, y],
                terminal: false,
                failure: false,
            };
            50
        ])
    }

    #[test]
    fn depths_discounts_and_action_counts_of_the_spec() {
        let (d, g) = levels(LightDark::SEARCH_DEPTH, 8);
        assert_eq!(d, 8);
        assert!((g - 0.8507630).abs() < 1e-7, "{g}");
        let (d, g) = levels(PuckPush::SEARCH_DEPTH, 5);
        assert_eq!(d, 20);
        assert!((g - 0.9039208).abs() < 1e-7, "{g}");
        assert_eq!(LightDark::macros(&parameters(), 8).unwrap().len(), 9);
        assert_eq!(PuckPush::macros(&parameters(), 5).unwrap().len(), 8);
    }

    #[test]
    fn at_the_goal_it_stops_for_100() {
        let decision = solve(
            &task(),
            &belief_at(3.0, 0.0),
            &parameters(),
            8,
            Budget::Trials(50),
            1,
        )
        .unwrap();
        assert_eq!(decision.action, 8, "{decision:?}");
        assert!((decision.value - 100.0).abs() < 1e-9, "{decision:?}");
    }

    #[test]
    fn a_known_position_walks_toward_the_goal() {
        // Four moves east then stop: 4 steps of −0.1, then +100 after 4 primitive steps.
        let decision = solve(
            &task(),
            &belief_at(1.0, 0.0),
            &parameters(),
            4,
            Budget::Trials(300),
            2,
        )
        .unwrap();
        assert_eq!(decision.action, 0, "{decision:?}");
        let expected =
            -0.1 * (1.0 + 0.98 + 0.98f64.powi(2) + 0.98f64.powi(3)) + 0.98f64.powi(4) * 100.0;
        assert!(
            (decision.value - expected).abs() < 1e-6,
            "{decision:?} vs {expected}"
        );
    }

    #[test]
    fn a_trial_budget_is_deterministic_given_the_seed() {
        let mut rng = SmallRng::seed_from_u64(5);
        let belief = Belief::initial(&task(), 1000, &mut rng);
        let run =
            |seed| solve(&task(), &belief, &parameters(), 8, Budget::Trials(40), seed).unwrap();
        assert_eq!(run(11), run(11));
        let decision = run(11);
        assert!(decision.value <= decision.upper + 1e-9);
        assert!(
            decision.value > -110.0 && decision.upper <= 100.0,
            "{decision:?}"
        );
    }
}
