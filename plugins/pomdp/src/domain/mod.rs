//! `POMDPMacro[task, length, trials, particles, episodes, ask]`: the domain the host loads.
//! Each planner call runs DESPOT on the problem's belief with the 8 macro-actions of the
//! learned `Sphere(8, 6)` parameter (plus stop in LightDark); the objective is DESPOT's
//! root lower bound. Training problems follow episodes: each worker's set steps its episode
//! with the macro-action its planner chose (`docs/original/pomdp.md` §8). Evaluation runs
//! closed-loop episodes and reports their mean undiscounted return
//! (`docs/original/pomdp.md` §9), the paper's measure.

use std::time::Duration;

use opof_sdk::{
    bail, util::seed, Args, Domain, DomainFactory, DomainInfo, Evaluated, FeatureKind, FeatureSpec,
    Generator, Outcome, ParameterSpace, Parameters, Planner, Planners, Problem, ProblemSet,
    Reference, Result, Signature, Split, Value,
};

use crate::{
    belief::PARTICLES, despot::Budget, episode::Instance, light_dark::LightDark,
    puck_push::PuckPush, render::Render, task::PomdpTask,
};

mod call;
mod evaluation;
mod training;

use call::DespotPlanner;
use evaluation::evaluate_episodes;
use training::Episodes;

/// The planning time of a call in the original.
pub const PLANNING_TIME: Duration = Duration::from_millis(100);

/// The seed of the evaluation episodes, the same for every run.
const TEST_SEED: u64 = 0x7e57;

/// Episodes of an evaluation (`docs/original/pomdp.md` §9).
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
    ask: Ask,
}

/// When an evaluation episode asks the generator for its macro-actions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ask {
    /// At every macro step, on the belief of that step (the paper's evaluation).
    Every,
    /// At the episode's first step; its macro-actions serve the whole episode.
    Once,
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
        .optional(
            "ask",
            Value::Str("every".into()),
            "when an evaluation episode asks the generator: every macro step (the paper's), or once at its start",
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
        let ask: String = args.get("ask")?;
        let ask = match ask.as_str() {
            "every" => Ask::Every,
            "once" => Ask::Once,
            other => bail!("ask must be every or once, got '{other}'"),
        };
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
                ask,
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

    /// Closed-loop episodes (`docs/original/pomdp.md` §9): the generator is called at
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

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::{
        rand::{rngs::SmallRng, SeedableRng},
        Record,
    };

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

    /// A generator that counts the problems it answered.
    struct Counting(Uniform, usize);

    impl Generator for Counting {
        fn generate(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
            self.1 += problems.len();
            self.0.generate(problems)
        }
    }

    #[test]
    fn ask_once_asks_the_generator_at_each_episodes_start_only() {
        let asked = |spec: &str| {
            let d = domain(spec);
            let mut planners = opof_sdk::testing::ThreadPlanners::new(&d, 2);
            let mut generator = Counting(Uniform(SmallRng::seed_from_u64(1)), 0);
            d.evaluate(&mut generator, &mut planners, 5)
                .unwrap()
                .unwrap();
            generator.1
        };
        let base = "POMDPMacro[LightDark, trials=10, particles=200, episodes=4";
        assert_eq!(asked(&format!("{base}, ask=once]")), 4);
        // Every step asks otherwise: an episode takes more than one macro step.
        assert!(asked(&format!("{base}]")) > 4);
        let parse = |s: &str| PomdpMacro::create(&PomdpMacro::signature().parse(s).unwrap());
        let refused = parse("POMDPMacro[LightDark, ask=twice]").err().unwrap();
        assert!(refused.message().contains("every or once"));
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
