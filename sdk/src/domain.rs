//! The traits a domain implements: [`Domain`], its [`ProblemSet`]s and its [`Planner`].

use serde::{Deserialize, Serialize};

use crate::{Args, DomainInfo, Outcome, Parameters, Problem, Record, Result, Signature, Split};

/// A planner optimization domain: a distribution of problems, a parameter space and a
/// black-box planner.
///
/// A domain is shared by every worker thread; each worker asks it for its own
/// [`Planner`] and its own [`ProblemSet`].
pub trait Domain: Send + Sync {
    /// The domain's description, parameter space and feature layout.
    fn info(&self) -> DomainInfo;

    /// A problem set of the given split. `Split::Train` sets are shuffled and cycled
    /// from `seed`; a `Split::Test` set yields the fixed evaluation problems in order,
    /// the same for every seed, and reports their number through [`ProblemSet::len`].
    fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>>;

    /// A new planner. Each worker thread owns one and may keep scratch memory in it.
    fn planner(&self) -> Result<Box<dyn Planner>>;

    /// An SVG picture of a problem, optionally with parameters and the outcome of
    /// planning with them. `Ok(None)` if the domain does not render.
    fn render(
        &self,
        problem: &Problem,
        parameters: Option<&Parameters>,
        outcome: Option<&Outcome>,
    ) -> Result<Option<String>> {
        let _ = (problem, parameters, outcome);
        Ok(None)
    }

    /// A 3-D picture of a problem, optionally with parameters and the outcome of
    /// planning with them; the host writes it to the run record (and `render --out
    /// FILE.mcap`) as a Foxglove scene. `Ok(None)`, the default, if the domain has none.
    fn scene(
        &self,
        problem: &Problem,
        parameters: Option<&Parameters>,
        outcome: Option<&Outcome>,
    ) -> Result<Option<crate::scene::Scene>> {
        let _ = (problem, parameters, outcome);
        Ok(None)
    }

    /// The domain's own evaluation of a generator, for domains where it is not "one
    /// planner call per test problem" (POMDP episodes call the generator at every
    /// step): the mean objective and metrics of whatever the domain measures, seeded by
    /// `seed`. Its planner calls go through `planners`, the host's (its threads,
    /// worker processes or brokered workers), in batches planned in parallel.
    /// `Ok(None)`, the default, lets the host plan each test problem once.
    fn evaluate(
        &self,
        generator: &mut dyn Generator,
        planners: &mut dyn Planners,
        seed: u64,
    ) -> Result<Option<Evaluated>> {
        let _ = (generator, planners, seed);
        Ok(None)
    }
}

/// The run's planners, lent to [`Domain::evaluate`]: the host makes the calls on its
/// workers, as many at once as it has.
pub trait Planners {
    /// Plans every call with the domain's planner; one result per call, in order. A
    /// call that fails (its planner failed, crashed or ran out of time) is an `Err`
    /// with the reason.
    fn plan(&mut self, calls: &[PlannerCall]) -> Vec<Result<Outcome>>;
}

/// One planner call of [`Planners::plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerCall {
    /// The problem.
    pub problem: Problem,
    /// The parameters to plan with.
    pub parameters: Parameters,
    /// The call's seed.
    pub seed: u64,
}

/// The generator under evaluation, as [`Domain::evaluate`] calls it: parameters for a
/// batch of problems (stochastic or not, as the algorithm's `generate` is).
pub trait Generator {
    /// One parameter set per problem.
    fn generate(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>>;
}

/// What [`Domain::evaluate`] measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluated {
    /// The mean objective (the value plots and `summary.json` report).
    pub objective: f64,
    /// Mean metrics.
    pub metrics: Vec<(String, f64)>,
}

/// A source of problems.
pub trait ProblemSet: Send {
    /// The next problem. `previous` is the record of the last planner call made on a
    /// problem from this set, so that a dynamic set can advance an episode with it;
    /// a fixed list ignores it.
    fn next(&mut self, previous: Option<&Record>) -> Result<Problem>;

    /// The number of distinct problems, if the set is a finite list.
    fn len(&self) -> Option<usize>;

    /// The problem at `index` of a finite list (in its stored order, not the order
    /// served), so that an algorithm can plan several candidates on the same problems
    /// (common random numbers). `None`, the default, for sets without random access.
    fn get(&self, index: usize) -> Option<Problem> {
        let _ = index;
        None
    }

    /// Whether the set is a finite list with no problem in it.
    fn is_empty(&self) -> bool {
        self.len() == Some(0)
    }
}

/// A black-box planner: plans one problem with given parameters.
pub trait Planner: Send {
    /// Plans `problem` with `parameters`, which the host has validated against the
    /// domain's parameter space. `seed` seeds any randomness of this one call, so a
    /// call can be replayed. A failure is an `Err` with a message, never a panic and
    /// never a non-finite objective.
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome>;

    /// Whether this planner keeps a time limit itself, in
    /// [`plan_within`](Self::plan_within): a planner that runs each call where it can
    /// be stopped (a process of its own, as a Python domain's) answers `true`, and the
    /// host's `--call-timeout` then needs no worker process of the host's
    /// (`--isolate`). `false` by default.
    fn keeps_time_limits(&self) -> bool {
        false
    }

    /// Plans as [`plan`](Self::plan) does, but fails the call, with a message that
    /// names `limit`, when it has not ended within `limit`, and is ready for the next
    /// call afterwards. The host calls it only on a planner whose
    /// [`keeps_time_limits`](Self::keeps_time_limits) is `true`; the default plans
    /// without a limit.
    fn plan_within(
        &mut self,
        problem: &Problem,
        parameters: &Parameters,
        seed: u64,
        limit: std::time::Duration,
    ) -> Result<Outcome> {
        let _ = limit;
        self.plan(problem, parameters, seed)
    }

    /// How many calls this planner would take at once in
    /// [`plan_batch`](Self::plan_batch): more than one for a planner whose every call
    /// pays a fixed cost to reach it (a process of its own, as a Python domain's),
    /// which a batch pays once. 1, the default, for a planner that gains nothing.
    fn batch_size(&self) -> usize {
        1
    }

    /// Plans every call, one result per call in order, as [`plan`](Self::plan) would
    /// one by one (the default). The host sends at most
    /// [`batch_size`](Self::batch_size) calls, of those it holds at once (a probe's or
    /// an evaluation's), and never with a call timeout. A call that fails is an `Err`
    /// with the reason and fails no other call.
    fn plan_batch(&mut self, calls: &[PlannerCall]) -> Vec<Result<Outcome>> {
        (calls.iter())
            .map(|c| self.plan(&c.problem, &c.parameters, c.seed))
            .collect()
    }
}

/// A domain type that can be created from a spec string: what [`crate::export_plugin!`]
/// exports.
pub trait DomainFactory: Domain + Sized + 'static {
    /// The name and parameters, with their defaults (`RandomWalk2D[size, ...]`).
    fn signature() -> Signature;

    /// Creates the domain from arguments bound to [`signature`](Self::signature).
    fn create(args: &Args) -> Result<Self>;

    /// The spec used when a user names only the library (`RandomWalk2D[11]`); the bare
    /// name by default, which suits signatures whose parameters all have defaults.
    fn default_spec() -> String {
        Self::signature().name
    }
}
