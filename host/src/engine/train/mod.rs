//! Training: planner workers and the learner loop, in segments between evaluations.
//!
//! Each segment starts every worker with a fresh `train` problem set seeded by
//! `(run seed, segment, worker)`. Workers draw a problem, ask the learner for
//! parameters, plan and send the record back. The learner (the calling thread) owns
//! the algorithm: it answers all waiting workers with one `propose` call, feeds
//! records to `observe` as they arrive, and stops granting calls at the segment's end.
//! At the end of a segment no call is in flight, so the evaluation and the checkpoint
//! see a quiescent state, and a resumed run continues exactly as an uninterrupted one
//! (bit for bit with one worker).

use std::{
    sync::{
        mpsc::{channel, Receiver, Sender},
        Arc,
    },
    time::{Duration, Instant},
};

use indicatif::ProgressBar;
use opof_sdk::{
    util::seed, Algorithm, Diagnostics, Domain, DomainInfo, Error, Parameters, Planner, Problem,
    ProblemSet, Record, Result, Split,
};

mod inbox;
mod learner;

use inbox::Inbox;
use learner::Learner;

use super::{checked, Evaluator, PlannerSource, Pool};
use crate::{
    run::record::Call,
    run::state::{Evaluation, HostState},
};

/// The settings of a training run.
#[derive(Clone, Debug)]
pub struct TrainSettings {
    /// Total training planner calls to reach.
    pub calls: u64,
    /// Training calls between evaluations.
    pub eval_every: u64,
    /// Wall-clock seconds of the whole run (every session) after which no call is
    /// granted; the calls in flight finish and the last evaluation follows.
    pub time_limit_s: Option<f64>,
    /// The run seed.
    pub seed: u64,
    /// Whether the algorithm may work while calls run ([`Algorithm::idle`]): only on
    /// CPUs the planners leave free, since a planner that shares its CPU with the
    /// learner runs slower (and scores worse when its objective is its time).
    pub idle_work: bool,
}

/// Where a segment of training stops granting calls.
#[derive(Clone, Copy, Debug)]
struct Stop {
    /// The training calls to reach.
    calls: u64,
    /// The moment after which no call is granted, if the run has a time limit.
    deadline: Option<Instant>,
}

/// What the progress line says while training: the newest evaluation's objective and
/// the failed calls so far.
pub(super) fn status(state: &HostState) -> String {
    let objective = state
        .evals
        .last()
        .map(|e| format!("objective {:.4}", e.objective));
    let failed = (state.failed_calls > 0).then(|| format!("{} failed", state.failed_calls));
    let parts: Vec<String> = objective.into_iter().chain(failed).collect();
    parts.join(", ")
}

/// Whether `deadline`, if there is one, has passed.
fn past(deadline: Option<Instant>) -> bool {
    deadline.is_some_and(|d| Instant::now() >= d)
}

/// Where the engine hands what happens, so the caller can record and checkpoint it.
pub trait RunSink {
    /// Called after every evaluation, with no call in flight; `last` when the run's
    /// budget of calls or of time is spent and no training follows.
    fn evaluated(&mut self, state: &HostState, algorithm: &dyn Algorithm, last: bool)
        -> Result<()>;

    /// Called with training calls as the algorithm learns from them.
    fn called(&mut self, calls: &[Call<'_>]) -> Result<()> {
        let _ = calls;
        Ok(())
    }

    /// Called with the algorithm's diagnostics after `calls` calls, at most
    /// [`DIAGNOSTICS_PER_SECOND`] times a second.
    fn diagnosed(&mut self, calls: u64, diagnostics: &Diagnostics) -> Result<()> {
        let _ = (calls, diagnostics);
        Ok(())
    }
}

/// How often a run's diagnostics reach [`RunSink::diagnosed`] at most: an algorithm
/// reports after every batch of results, which for fast planners is a million times
/// a second.
pub const DIAGNOSTICS_PER_SECOND: f64 = 20.0;

pub(super) enum ToLearner {
    Ask {
        worker: usize,
        problem: Problem,
    },
    Done {
        record: Box<Record>,
        worker: usize,
        duration_s: f64,
    },
    Fatal(Error),
}

pub(super) enum ToWorker {
    Plan {
        proposal: u64,
        problem: Problem,
        parameters: Parameters,
        seed: u64,
        /// Why the parameters were rejected, if they were: the call is recorded as
        /// failed and no planner sees them.
        rejected: Option<String>,
    },
    Stop,
}

/// How many invalid parameter sets in a row an algorithm may propose before the run
/// stops: each is recorded as a failed call, but an algorithm that proposes nothing
/// else would spend the whole budget on them.
pub const MAX_INVALID_IN_A_ROW: u64 = 100;

/// A training engine: a domain with its training pool and its evaluator.
pub struct Engine<'a> {
    domain: &'a dyn Domain,
    info: DomainInfo,
    pool: Pool,
    evaluator: Evaluator,
    /// The training problems as a fixed list with random access, if the domain's
    /// training set is one: what `propose_indexed` chooses from.
    fixed: Option<Box<dyn ProblemSet>>,
    /// Whether to offer the algorithm `propose_indexed` (until it declines).
    indexed: bool,
}

impl<'a> Engine<'a> {
    /// Starts `workers` training planners and `workers` evaluation planners, in worker
    /// processes of their own with `isolation`.
    pub fn new(
        domain: &'a dyn Domain,
        workers: usize,
        source: Option<Arc<dyn PlannerSource>>,
    ) -> Result<Self> {
        let fixed = random_access(domain.problem_set(Split::Train, 0)?);
        Ok(Engine {
            domain,
            info: domain.info(),
            pool: Pool::new(domain, workers, "train", source.clone())?,
            evaluator: Evaluator::new(domain, workers, source)?,
            indexed: fixed.is_some(),
            fixed,
        })
    }

    /// Trains `algorithm` until `settings.calls` calls are done or its time is up,
    /// evaluating every `eval_every` calls (and once before the first call and once at
    /// the end), updating `state`.
    pub fn train(
        &mut self,
        algorithm: &mut dyn Algorithm,
        state: &mut HostState,
        settings: &TrainSettings,
        sink: &mut dyn RunSink,
        progress: &ProgressBar,
    ) -> Result<()> {
        if settings.eval_every == 0 {
            return Err(Error::new("--eval-every must be at least 1"));
        }
        let started = Instant::now();
        let wall_before = state.wall_s;
        let clock =
            |state: &mut HostState| state.wall_s = wall_before + started.elapsed().as_secs_f64();
        // The moment the run's time is up, from what earlier sessions spent.
        let deadline = settings
            .time_limit_s
            .map(|limit| started + Duration::from_secs_f64((limit - wall_before).max(0.0)));
        progress.set_length(settings.calls);
        progress.set_position(state.calls);
        if state.baseline.is_none() {
            progress.set_message("evaluating uniform random parameters on the test problems");
            let seed = seed::derive(settings.seed, "baseline", 0);
            state.baseline = Some(self.evaluator.baseline(self.domain, seed)?);
            if self.info.defaults.is_some() {
                progress.set_message("evaluating the domain's default parameters");
            }
            let seed = seed::derive(settings.seed, "defaults", 0);
            state.defaults = self.evaluator.defaults(self.domain, seed)?;
        }
        let spent = |state: &HostState| state.calls >= settings.calls || past(deadline);
        let mut last = spent(state);
        if state.evals.is_empty() {
            progress.set_message("evaluating the untrained generator");
            self.evaluate(algorithm, state, settings.seed)?;
            clock(state);
            progress.set_message(status(state));
            last = spent(state);
            sink.evaluated(state, algorithm, last)?;
            clock(state);
        }
        while !last {
            let next = (state.calls / settings.eval_every + 1) * settings.eval_every;
            let outcome = self.segment(
                algorithm,
                state,
                Stop {
                    calls: next.min(settings.calls),
                    deadline,
                },
                settings,
                progress,
                sink,
            );
            clock(state);
            outcome?;
            state.segment += 1;
            progress.set_message(format!("evaluating after {} calls", state.calls));
            self.evaluate(algorithm, state, settings.seed)?;
            clock(state);
            progress.set_message(status(state));
            // Decided once, before the sink writes, so that its last call is the run's.
            last = spent(state);
            sink.evaluated(state, algorithm, last)?;
            clock(state);
        }
        Ok(())
    }

    fn evaluate(
        &mut self,
        algorithm: &dyn Algorithm,
        state: &mut HostState,
        run_seed: u64,
    ) -> Result<()> {
        let index = state.evals.len() as u64;
        let eval = self.evaluator.generator(
            self.domain,
            algorithm,
            seed::derive(run_seed, "eval", index),
        )?;
        state.evals.push(Evaluation {
            calls: state.calls,
            wall_s: state.wall_s,
            ..eval
        });
        Ok(())
    }

    /// Runs training calls until `stop`, then stops every worker.
    fn segment(
        &mut self,
        algorithm: &mut dyn Algorithm,
        state: &mut HostState,
        stop: Stop,
        settings: &TrainSettings,
        progress: &ProgressBar,
        sink: &mut dyn RunSink,
    ) -> Result<()> {
        let (run_seed, settings_idle_work) = (settings.seed, settings.idle_work);
        let workers = self.pool.workers();
        let label = format!("train/segment-{}", state.segment);
        let sets = (0..workers)
            .map(|w| {
                self.domain
                    .problem_set(Split::Train, seed::derive(run_seed, &label, w as u64))
            })
            .collect::<Result<Vec<_>>>()?;
        let (to_learner, inbox) = channel();
        let (replies, inboxes): (Vec<_>, Vec<_>) = (0..workers).map(|_| channel()).unzip();
        let source = self.pool.source();
        let mut learner = Learner {
            info: &self.info,
            diagnosed: None,
            fixed: self.fixed.as_deref(),
            indexed: &mut self.indexed,
            inbox: Inbox::new(inbox),
            replies,
            run_seed,
            progress,
            invalid_in_a_row: 0,
            idle_work: settings_idle_work,
            source: source.as_deref(),
        };
        let (threads, planners) = self.pool.parts();
        threads.in_place_scope(|scope| {
            for (w, ((planner, set), inbox)) in
                planners.iter_mut().zip(sets).zip(inboxes).enumerate()
            {
                let to_learner = to_learner.clone();
                let source = source.clone();
                scope.spawn(move |_| {
                    work(
                        w,
                        planner.as_mut(),
                        source.as_deref(),
                        set,
                        inbox,
                        to_learner,
                    )
                });
            }
            drop(to_learner);
            learner.learn(algorithm, state, stop, sink)
        })
    }
}

/// `set` if it is a non-empty fixed list with random access ([`ProblemSet::get`]).
fn random_access(set: Box<dyn ProblemSet>) -> Option<Box<dyn ProblemSet>> {
    let usable = set.len().is_some_and(|n| n > 0) && set.get(0).is_some();
    usable.then_some(set)
}

/// A worker: draw, ask, plan, report, until told to stop.
fn work(
    worker: usize,
    planner: &mut dyn Planner,
    source: Option<&dyn PlannerSource>,
    mut set: Box<dyn ProblemSet>,
    inbox: Receiver<ToWorker>,
    to_learner: Sender<ToLearner>,
) {
    let mut inbox = Inbox::new(inbox);
    let mut previous: Option<Record> = None;
    loop {
        let problem = match set.next(previous.as_ref()) {
            Ok(p) => p,
            Err(e) => {
                let e = e.context("the training problem set failed");
                let _ = to_learner.send(ToLearner::Fatal(e));
                return;
            }
        };
        if to_learner.send(ToLearner::Ask { worker, problem }).is_err() {
            return;
        }
        let Ok(ToWorker::Plan {
            proposal,
            problem,
            parameters,
            seed,
            rejected,
        }) = inbox.recv()
        else {
            return;
        };
        let started = Instant::now();
        let outcome = match rejected {
            Some(reason) => Err(reason),
            None => checked(planner.plan(&problem, &parameters, seed)),
        };
        let duration_s = started.elapsed().as_secs_f64();
        if let Some(e) = source.and_then(PlannerSource::fatal) {
            let _ = to_learner.send(ToLearner::Fatal(e));
            return;
        }
        let record = Record {
            proposal,
            problem,
            parameters,
            outcome,
        };
        let done = ToLearner::Done {
            record: Box::new(record.clone()),
            worker,
            duration_s,
        };
        if to_learner.send(done).is_err() {
            return;
        }
        previous = Some(record);
    }
}
