//! `POMDPMacro[task, length, trials, particles, episodes]`: the domain the host loads.
//! Each planner call runs DESPOT on the problem's belief with the 8 macro-actions of the
//! learned `Sphere(8, 6)` parameter (plus stop in LightDark); the objective is DESPOT's
//! root lower bound. Training problems follow episodes: each worker's set steps its episode
//! with the macro-action its planner chose (`docs/original/pomdp.md` §9). Evaluation runs
//! closed-loop episodes and reports their mean undiscounted return
//! (`docs/original/pomdp.md` §10), the paper's measure.

use std::{marker::PhantomData, time::Duration};

use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, SeedableRng},
    seed, Args, Domain, DomainFactory, DomainInfo, Error, Evaluated, FeatureKind, FeatureSpec,
    Generator, Outcome, ParameterSpace, Parameters, Planner, PlannerCall, Planners, Problem,
    ProblemSet, Record, Reference, Result, Signature, Split, Value,
};

use crate::{
    belief::PARTICLES, despot::Budget, episode::Instance, light_dark::LightDark, planner::solve,
    puck_push::PuckPush, render::Render, task::PomdpTask,
};

/// The planning time of a call in the original.
pub const PLANNING_TIME: Duration = Duration::from_millis(100);

/// The seed of the evaluation episodes, the same for every run.
const TEST_SEED: u64 = 0x7e57;

/// Episodes of an evaluation (`docs/original/pomdp.md` §10).
pub const EPISODES: usize = 50;

/// The two tasks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum TaskKind {
    LightDark,
    PuckPush,
}

/// `POMDPMacro[...]`.
pub struct PomdpMacro {
    spec: String,
    task: TaskKind,
    settings: Settings,
}

/// What every part of the domain shares.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Settings {
    length: usize,
    budget: Budget,
    particles: usize,
    episodes: usize,
}

impl DomainFactory for PomdpMacro {
    fn signature() -> Signature {
        Signature::new(
            "POMDPMacro",
            "DESPOT with learned Bezier macro-actions on a POMDP task",
        )
        .required("task", "LightDark or PuckPush")
        .optional(
            "length",
            Value::Int(0),
            "primitive steps per macro-action; 0 is the task's default (8, 5)",
        )
        .optional(
            "trials",
            Value::Int(0),
            "DESPOT trials per call, deterministic given the seed; 0 plans for 100 ms as the original",
        )
        .optional("particles", Value::Int(PARTICLES as i64), "belief particles")
        .optional(
            "episodes",
            Value::Int(EPISODES as i64),
            "closed-loop episodes of an evaluation",
        )
    }

    fn create(args: &Args) -> Result<Self> {
        let name: String = args.get("task")?;
        let (task, default_length, horizon) = match name.as_str() {
            "LightDark" => (
                TaskKind::LightDark,
                LightDark::DEFAULT_LENGTH,
                LightDark::SEARCH_DEPTH,
            ),
            "PuckPush" => (
                TaskKind::PuckPush,
                PuckPush::DEFAULT_LENGTH,
                PuckPush::SEARCH_DEPTH,
            ),
            other => bail!("POMDPMacro has no task '{other}': use LightDark or PuckPush"),
        };
        let length: i64 = args.get("length")?;
        let trials: i64 = args.get("trials")?;
        let particles: i64 = args.get("particles")?;
        let episodes: i64 = args.get("episodes")?;
        if length < 0 || length as usize > horizon {
            bail!(
                "length must be between 1 and the search horizon {horizon} (or 0 for the default), got {length}"
            );
        }
        if trials < 0 {
            bail!("trials must be at least 0, got {trials}");
        }
        if particles < 1 {
            bail!("particles must be at least 1, got {particles}");
        }
        if episodes < 1 {
            bail!("episodes must be at least 1, got {episodes}");
        }
        Ok(PomdpMacro {
            spec: args.canonical(),
            task,
            settings: Settings {
                length: if length == 0 {
                    default_length
                } else {
                    length as usize
                },
                budget: match trials {
                    0 => Budget::Time(PLANNING_TIME),
                    n => Budget::Trials(n as u64),
                },
                particles: particles as usize,
                episodes: episodes as usize,
            },
        })
    }

    fn default_spec() -> String {
        "POMDPMacro[LightDark, trials=100]".into()
    }
}

impl PomdpMacro {
    fn info_of<T: PomdpTask>(&self) -> DomainInfo {
        DomainInfo {
            spec: self.spec.clone(),
            description: Self::signature().doc,
            parameters: vec![ParameterSpace::Sphere { count: 8, dim: 6 }],
            features: vec![
                FeatureSpec {
                    name: "context: the task parameters".into(),
                    kind: FeatureKind::Flat {
                        len: T::CONTEXT_FLOATS,
                    },
                },
                FeatureSpec {
                    name: "belief: the particles".into(),
                    kind: FeatureKind::Set {
                        n: self.settings.particles,
                        d: T::PARTICLE_FLOATS,
                    },
                },
            ],
            objective_range: match self.task {
                TaskKind::LightDark => [-106.0, 100.0],
                TaskKind::PuckPush => [-110.0, 100.0],
            },
            defaults: None,
            references: paper_references(self.task, self.settings.length),
        }
    }
}

impl Domain for PomdpMacro {
    fn info(&self) -> DomainInfo {
        match self.task {
            TaskKind::LightDark => self.info_of::<LightDark>(),
            TaskKind::PuckPush => self.info_of::<PuckPush>(),
        }
    }

    fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>> {
        let seed = match split {
            Split::Train => seed::derive(seed, "pomdp/train", 0),
            Split::Test => TEST_SEED,
        };
        Ok(match self.task {
            TaskKind::LightDark => Box::new(Episodes::<LightDark>::new(self.settings, seed)),
            TaskKind::PuckPush => Box::new(Episodes::<PuckPush>::new(self.settings, seed)),
        })
    }

    fn planner(&self) -> Result<Box<dyn Planner>> {
        Ok(match self.task {
            TaskKind::LightDark => Box::new(DespotPlanner::<LightDark>::new(self.settings)),
            TaskKind::PuckPush => Box::new(DespotPlanner::<PuckPush>::new(self.settings)),
        })
    }

    /// The world, 1000 of the belief's particles, the true state, and the 8 curve
    /// macro-actions of `parameters` drawn from the robot.
    fn render(
        &self,
        problem: &Problem,
        parameters: Option<&Parameters>,
        _outcome: Option<&Outcome>,
    ) -> Result<Option<String>> {
        let length = self.settings.length;
        Ok(Some(match self.task {
            TaskKind::LightDark => render_of::<LightDark>(problem, parameters, length)?,
            TaskKind::PuckPush => render_of::<PuckPush>(problem, parameters, length)?,
        }))
    }

    /// Closed-loop episodes (`docs/original/pomdp.md` §10): the generator is called at
    /// every macro step of every running episode (batched), DESPOT plans with its
    /// macro-actions and the chosen one is executed. All the episodes run to their end, so
    /// unlike the original (the first 50 of more to finish) short episodes are not
    /// favoured.
    fn evaluate(
        &self,
        generator: &mut dyn Generator,
        planners: &mut dyn Planners,
        seed: u64,
    ) -> Result<Option<Evaluated>> {
        let evaluated = match self.task {
            TaskKind::LightDark => {
                evaluate_episodes::<LightDark>(self.settings, generator, planners, seed)
            }
            TaskKind::PuckPush => {
                evaluate_episodes::<PuckPush>(self.settings, generator, planners, seed)
            }
        };
        evaluated.map(Some)
    }
}

fn render_of<T: Render>(
    problem: &Problem,
    parameters: Option<&Parameters>,
    length: usize,
) -> Result<String> {
    let instance = Instance::<T>::from_problem(problem)?;
    let macros = match parameters.and_then(|p| p.0.first()) {
        Some(curves) => Some(T::macros(&curves.data, length)?),
        None => None,
    };
    Ok(T::render(&instance, macros.as_deref()))
}

/// The paper's figures (Table 2, closed-loop returns) at the task's default length.
fn paper_references(task: TaskKind, length: usize) -> Vec<Reference> {
    let rows: &[(&str, f64, f64, u64)] = match task {
        TaskKind::LightDark if length == LightDark::DEFAULT_LENGTH => {
            &[("gc", 39.4, 4.4, 500_000), ("smac", 11.0, 9.3, 500_000)]
        }
        TaskKind::PuckPush if length == PuckPush::DEFAULT_LENGTH => {
            &[("gc", 78.6, 17.0, 1_000_000), ("smac", 66.8, 25.8, 500_000)]
        }
        _ => &[],
    };
    rows.iter()
        .map(|&(algorithm, objective, hours, calls)| Reference {
            source: "OPOF paper, Table 2".into(),
            algorithm: algorithm.into(),
            objective,
            calls,
            workers: 16,
            hours: Some(hours),
        })
        .collect()
}

fn evaluate_episodes<T: PomdpTask>(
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
        let parameters = generator.generate(&problems)?;
        if parameters.len() != problems.len() {
            bail!(
                "the generator answered {} problems with {} parameter sets",
                problems.len(),
                parameters.len()
            );
        }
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
fn chosen_macro<T: PomdpTask>(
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

/// The metrics of `docs/original/pomdp.md` §10 over finished episodes; `objective` = mean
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

/// The progressive problem set (`docs/original/pomdp.md` §9): a fresh episode, then the
/// same episode stepped with each planner call's chosen macro-action until it ends.
struct Episodes<T: PomdpTask> {
    rng: SmallRng,
    settings: Settings,
    episode: u64,
    step: u64,
    task: PhantomData<T>,
}

impl<T: PomdpTask> Episodes<T> {
    fn new(settings: Settings, seed: u64) -> Self {
        Episodes {
            rng: SmallRng::seed_from_u64(seed),
            settings,
            episode: 0,
            step: 0,
            task: PhantomData,
        }
    }

    fn fresh(&mut self) -> Result<Problem> {
        self.episode += 1;
        self.step = 0;
        let instance = Instance::<T>::start(self.settings.particles, &mut self.rng);
        instance.to_problem(self.episode << 16)
    }

    /// The next instance of the episode `record` planned, or `None` when it ended.
    fn advance(&mut self, record: &Record) -> Result<Option<Problem>> {
        let Ok(outcome) = &record.outcome else {
            return Ok(None);
        };
        let chosen = chosen_macro::<T>(&record.parameters, outcome, self.settings.length)?;
        let mut instance = Instance::<T>::from_problem(&record.problem)?;
        let stepped = instance.step(&chosen, &mut self.rng);
        if stepped.terminal {
            return Ok(None);
        }
        self.step += 1;
        Ok(Some(instance.to_problem((self.episode << 16) | self.step)?))
    }
}

impl<T: PomdpTask> ProblemSet for Episodes<T> {
    fn next(&mut self, previous: Option<&Record>) -> Result<Problem> {
        match previous {
            Some(record) => match self.advance(record)? {
                Some(next) => Ok(next),
                None => self.fresh(),
            },
            None => self.fresh(),
        }
    }

    fn len(&self) -> Option<usize> {
        None
    }
}

/// DESPOT on the problem's belief.
struct DespotPlanner<T> {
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
    fn new(settings: Settings) -> Self {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn domain(spec: &str) -> PomdpMacro {
        PomdpMacro::create(&PomdpMacro::signature().parse(spec).unwrap()).unwrap()
    }

    #[test]
    fn specs_and_refusals() {
        let d = domain("POMDPMacro[LightDark, trials=10, particles=100]");
        assert_eq!(d.settings.length, 8);
        assert_eq!(d.settings.budget, Budget::Trials(10));
        let puck = domain("POMDPMacro[PuckPush, trials=10]");
        assert_eq!(puck.settings.length, 5);
        let info = puck.info();
        assert_eq!(info.features[0].kind, FeatureKind::Flat { len: 2 });
        assert_eq!(info.features[1].kind, FeatureKind::Set { n: 10_000, d: 5 });
        assert_eq!(info.references[0].objective, 78.6);
        let info = d.info();
        assert_eq!(
            info.parameters,
            vec![ParameterSpace::Sphere { count: 8, dim: 6 }]
        );
        let parse = |s: &str| PomdpMacro::create(&PomdpMacro::signature().parse(s).unwrap());
        assert!(parse("POMDPMacro[Tag]").is_err());
        assert!(parse("POMDPMacro[LightDark, length=61]").is_err());
        assert_eq!(
            domain("POMDPMacro[LightDark]").settings.budget,
            Budget::Time(PLANNING_TIME)
        );
    }

    struct Uniform(SmallRng);

    impl Generator for Uniform {
        fn generate(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
            let space = ParameterSpace::Sphere { count: 8, dim: 6 };
            Ok(problems
                .iter()
                .map(|_| Parameters(vec![space.sample(&mut self.0)]))
                .collect())
        }
    }

    #[test]
    fn both_tasks_render_the_belief_and_eight_macro_actions() {
        let mut rng = SmallRng::seed_from_u64(9);
        let space = ParameterSpace::Sphere { count: 8, dim: 6 };
        for spec in [
            "POMDPMacro[LightDark, particles=300]",
            "POMDPMacro[PuckPush, particles=300]",
        ] {
            let d = domain(spec);
            let problem = d.problem_set(Split::Test, 0).unwrap().next(None).unwrap();
            let plain = d.render(&problem, None, None).unwrap().unwrap();
            assert!(plain.starts_with("<svg") && plain.ends_with("</svg>"));
            assert!(!plain.contains("<polyline"));
            let parameters = Parameters(vec![space.sample(&mut rng)]);
            let svg = d
                .render(&problem, Some(&parameters), None)
                .unwrap()
                .unwrap();
            assert_eq!(svg.matches("<polyline").count(), 8, "{spec}");
            // The 300 particles are all drawn (fewer than 1000).
            assert!(svg.matches("<path").count() >= 300, "{spec}");
        }
    }

    #[test]
    fn evaluation_runs_closed_loop_episodes_to_their_end() {
        let d = domain("POMDPMacro[LightDark, trials=10, particles=200, episodes=6]");
        let run = |seed| {
            let mut planners = opof_sdk::testing::ThreadPlanners::new(&d, 2);
            d.evaluate(
                &mut Uniform(SmallRng::seed_from_u64(1)),
                &mut planners,
                seed,
            )
            .unwrap()
            .expect("the domain evaluates itself")
        };
        let evaluated = run(5);
        let metric = |k: &str| evaluated.metrics.iter().find(|m| m.0 == k).map(|m| m.1);
        assert_eq!(Some(evaluated.objective), metric("reward"));
        // Episode returns lie in [−105.9, 100].
        assert!(
            (-105.9..=100.0).contains(&evaluated.objective),
            "{evaluated:?}"
        );
        let success = metric("success").unwrap();
        assert!((0.0..=1.0).contains(&success));
        assert!(metric("num_nodes").unwrap() >= 1.0);
        // Deterministic given the seed and the generator.
        assert_eq!(run(5), evaluated);
        assert_eq!(info_references(&d), 2);
    }

    fn info_references(d: &PomdpMacro) -> usize {
        d.info().references.len()
    }

    #[test]
    fn episodes_advance_with_the_chosen_macro_action_and_restart_when_done() {
        let d = domain("POMDPMacro[LightDark, trials=20, particles=200]");
        let mut set = d.problem_set(Split::Train, 3).unwrap();
        let mut planner = d.planner().unwrap();
        let mut rng = SmallRng::seed_from_u64(4);
        let space = ParameterSpace::Sphere { count: 8, dim: 6 };
        let mut problem = set.next(None).unwrap();
        assert_eq!(problem.features[1].shape, vec![200, 3]);
        let (mut advanced, mut restarted) = (0, 0);
        for call in 0..30u64 {
            let parameters = Parameters(vec![space.sample(&mut rng)]);
            let outcome = planner.plan(&problem, &parameters, call).unwrap();
            assert!(
                (-106.0..=100.0).contains(&outcome.objective),
                "{}",
                outcome.objective
            );
            let record = Record {
                proposal: call,
                problem: problem.clone(),
                parameters,
                outcome: Ok(outcome),
            };
            let next = set.next(Some(&record)).unwrap();
            if next.id >> 16 == problem.id >> 16 {
                assert_eq!(next.id, problem.id + 1);
                advanced += 1;
            } else {
                restarted += 1;
            }
            problem = next;
        }
        assert!(advanced > 0 && restarted > 0, "{advanced} {restarted}");
        // The evaluation set is the same whatever the seed.
        let a = d.problem_set(Split::Test, 1).unwrap().next(None).unwrap();
        let b = d.problem_set(Split::Test, 2).unwrap().next(None).unwrap();
        assert_eq!(a, b);
    }
}
