//! The paper's evaluation: closed-loop episodes, the generator asked at every step
//! (or, with `ask=once`, at each episode's first), their mean undiscounted return
//! (`docs/original/pomdp.md` §9).

use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, SeedableRng},
    util::seed,
    Error, Evaluated, Generator, Outcome, Parameters, PlannerCall, Planners, Problem, Result,
};

use super::{Ask, Settings, TEST_SEED};
use crate::{episode::Instance, task::PomdpTask};

pub(super) fn evaluate_episodes<T: PomdpTask>(
    settings: Settings,
    generator: &mut dyn Generator,
    planners: &mut dyn Planners,
    seed: u64,
) -> Result<Evaluated> {
    let mut episodes: Vec<Episode<T>> = (0..settings.episodes as u64)
        .map(|i| {
            let mut rng = SmallRng::seed_from_u64(seed::derive(TEST_SEED, "episode", i));
            let instance = Instance::start(settings.particles, &mut rng);
            Episode::new(instance, rng)
        })
        .collect();
    let mut round = 0u64;
    loop {
        let running: Vec<usize> = (0..episodes.len()).filter(|&i| !episodes[i].done).collect();
        if running.is_empty() {
            break;
        }
        let problems = running
            .iter()
            .map(|&i| episodes[i].instance.to_problem(i as u64))
            .collect::<Result<Vec<_>>>()?;
        // With `ask=once`, only the episodes without macro-actions yet ask.
        let asking: Vec<usize> = (0..running.len())
            .filter(|&k| settings.ask == Ask::Every || episodes[running[k]].kept.is_none())
            .collect();
        let answers = if asking.len() == problems.len() {
            generator.generate(&problems)?
        } else if asking.is_empty() {
            Vec::new()
        } else {
            let asked: Vec<Problem> = asking.iter().map(|&k| problems[k].clone()).collect();
            generator.generate(&asked)?
        };
        if answers.len() != asking.len() {
            bail!(
                "the generator answered {} problems with {} parameter sets",
                asking.len(),
                answers.len()
            );
        }
        for (&k, answer) in asking.iter().zip(answers) {
            episodes[running[k]].kept = Some(answer);
        }
        let parameters = (running.iter())
            .map(|&i| episodes[i].kept.clone())
            .collect::<Option<Vec<Parameters>>>()
            .ok_or_else(|| Error::new("an evaluation episode has no macro-actions"))?;
        let round_seed = seed::derive(seed, "eval/round", round);
        // The domain's planner, on the host's workers: each call seeded as the
        // round's j-th.
        let calls: Vec<PlannerCall> = (problems.iter().zip(&parameters).enumerate())
            .map(|(j, (problem, parameters))| PlannerCall {
                problem: problem.clone(),
                parameters: parameters.clone(),
                seed: seed::derive(round_seed, "call", j as u64),
            })
            .collect();
        let plans = planners.plan(&calls);
        if plans.len() != calls.len() {
            bail!(
                "the host answered {} planner calls with {} results",
                calls.len(),
                plans.len()
            );
        }
        for ((&i, parameters), plan) in running.iter().zip(&parameters).zip(plans) {
            episodes[i].advance(parameters, plan?, settings.length)?;
        }
        round += 1;
    }
    Ok(summarize(&episodes))
}

/// The macro-action a planner result chose, among those of its parameters.
pub(super) fn chosen_macro<T: PomdpTask>(
    parameters: &Parameters,
    outcome: &Outcome,
    length: usize,
) -> Result<Vec<T::Action>> {
    let action = outcome
        .artifact
        .as_deref()
        .and_then(|a| a.first().copied())
        .ok_or_else(|| Error::new("a POMDPMacro result lacks its chosen action"))?;
    let curves = parameters
        .0
        .first()
        .ok_or_else(|| Error::new("POMDPMacro takes one Sphere(8, 6) parameter"))?;
    let mut macros = T::macros(&curves.data, length)?;
    let count = macros.len();
    if action as usize >= count {
        bail!("action {action} is not one of the {count} macro-actions");
    }
    Ok(macros.swap_remove(action as usize))
}

/// One evaluation episode and what it has gathered.
struct Episode<T: PomdpTask> {
    instance: Instance<T>,
    rng: SmallRng,
    done: bool,
    reward: f64,
    steps: usize,
    max_nodes: f64,
    min_belief_error: f64,
    failure: bool,
    /// The generator's latest answer for this episode's belief.
    kept: Option<Parameters>,
}

impl<T: PomdpTask> Episode<T> {
    fn new(instance: Instance<T>, rng: SmallRng) -> Self {
        Episode {
            instance,
            rng,
            done: false,
            reward: 0.0,
            steps: 0,
            max_nodes: 0.0,
            min_belief_error: f64::INFINITY,
            failure: false,
            kept: None,
        }
    }

    /// Executes the macro-action the planner chose.
    fn advance(&mut self, parameters: &Parameters, plan: Outcome, length: usize) -> Result<()> {
        let chosen = chosen_macro::<T>(parameters, &plan, length)?;
        let stepped = self.instance.step(&chosen, &mut self.rng);
        self.reward += stepped.reward;
        self.steps += stepped.steps;
        self.max_nodes = self.max_nodes.max(plan.metric("num_nodes").unwrap_or(0.0));
        self.min_belief_error = self.min_belief_error.min(stepped.min_belief_error);
        if stepped.terminal {
            self.done = true;
            self.failure = stepped.failure;
        }
        Ok(())
    }
}

/// The metrics of `docs/original/pomdp.md` §9 over finished episodes; `objective` = mean
/// `reward`.
fn summarize<T: PomdpTask>(episodes: &[Episode<T>]) -> Evaluated {
    let n = episodes.len().max(1) as f64;
    let mean = |f: &dyn Fn(&Episode<T>) -> f64| episodes.iter().map(f).sum::<f64>() / n;
    let reward = mean(&|e| e.reward);
    let mut metrics = vec![
        ("reward".to_string(), reward),
        (
            "success".to_string(),
            mean(&|e| if e.failure { 0.0 } else { 1.0 }),
        ),
        ("num_nodes".to_string(), mean(&|e| e.max_nodes)),
    ];
    let errors: Vec<f64> = (episodes.iter())
        .map(|e| e.min_belief_error)
        .filter(|v| v.is_finite())
        .collect();
    if !errors.is_empty() {
        let error = errors.iter().sum::<f64>() / errors.len() as f64;
        metrics.push(("min_belief_error".into(), error));
    }
    let successes: Vec<f64> = (episodes.iter())
        .filter(|e| !e.failure)
        .map(|e| e.steps as f64)
        .collect();
    if !successes.is_empty() {
        let steps = successes.iter().sum::<f64>() / successes.len() as f64;
        metrics.push(("steps".into(), steps));
    }
    Evaluated {
        objective: reward,
        metrics,
    }
}
