//! The learner's side of a segment: answering workers' asks with proposals, screening
//! them, observing records, and the budget and deadline of the segment.

use std::{sync::mpsc::Sender, time::Instant};

use indicatif::ProgressBar;
use opof_sdk::{
    util::seed, Algorithm, DomainInfo, Error, Parameters, Problem, ProblemSet, Record, Result,
};

use crate::{run::record::Call, run::state::HostState};

use super::{
    inbox::Inbox, past, RunSink, Stop, ToLearner, ToWorker, DIAGNOSTICS_PER_SECOND,
    MAX_INVALID_IN_A_ROW,
};

/// A run stops once this many training calls have been made and every one failed:
/// nothing can be learned from them.
pub const ALL_FAILED_STOP: u64 = 100;

/// The learner's side of a segment's channels.
pub(super) struct Learner<'a> {
    pub(super) info: &'a DomainInfo,
    /// When diagnostics last went to the sink.
    pub(super) diagnosed: Option<Instant>,
    pub(super) fixed: Option<&'a dyn ProblemSet>,
    pub(super) indexed: &'a mut bool,
    pub(super) inbox: Inbox<ToLearner>,
    pub(super) replies: Vec<Sender<ToWorker>>,
    pub(super) run_seed: u64,
    pub(super) progress: &'a ProgressBar,
    /// Invalid proposals since the last valid one.
    pub(super) invalid_in_a_row: u64,
    /// Whether the algorithm may work while calls run.
    pub(super) idle_work: bool,
    /// The planners' source, if not the domain, told when the segment stops granting.
    pub(super) source: Option<&'a dyn super::PlannerSource>,
}

impl Learner<'_> {
    /// Answers asks in batches until `stop.calls` calls are granted or its deadline
    /// has passed, observes every record, and returns once every worker has stopped.
    pub(super) fn learn(
        &mut self,
        algorithm: &mut dyn Algorithm,
        state: &mut HostState,
        stop: Stop,
        sink: &mut dyn RunSink,
    ) -> Result<()> {
        let mut issued = state.calls;
        let mut error: Option<Error> = None;
        let mut asks: Vec<(usize, Problem)> = Vec::new();
        let mut records: Vec<Record> = Vec::new();
        let mut timings: Vec<(usize, f64)> = Vec::new();
        // Whether the algorithm has idle work to do, until the next result says again.
        let mut idle_work = self.idle_work;
        // Whether some workers were told to stop, and what the source was told last.
        let (mut stopping, mut draining) = (false, false);
        loop {
            let planning = issued > state.calls;
            let first = match self.inbox.try_recv() {
                Some(message) => message,
                None if idle_work && planning && error.is_none() => {
                    idle_work = self.idle(algorithm, state, &mut error);
                    continue;
                }
                None => {
                    let started = Instant::now();
                    let message = self.inbox.recv();
                    state.learner.waiting_s += started.elapsed().as_secs_f64();
                    match message {
                        Ok(message) => message,
                        Err(_) => break,
                    }
                }
            };
            for message in std::iter::once(first).chain(self.inbox.try_iter()) {
                match message {
                    ToLearner::Ask { worker, problem } => asks.push((worker, problem)),
                    ToLearner::Done {
                        record,
                        worker,
                        duration_s,
                    } => {
                        records.push(*record);
                        timings.push((worker, duration_s));
                    }
                    ToLearner::Fatal(e) => {
                        error.get_or_insert(e);
                    }
                }
            }
            // Records first: with one worker, every proposal follows the observation
            // of the call before it, whatever the timing.
            if !records.is_empty() {
                idle_work = self.idle_work;
                self.observe(algorithm, state, &records, &mut error);
                if error.is_none() {
                    let calls: Vec<Call<'_>> = records
                        .iter()
                        .zip(&timings)
                        .map(|(record, &(worker, duration_s))| Call {
                            record,
                            worker,
                            duration_s,
                        })
                        .collect();
                    if let Err(e) = self.record(sink, state, &calls) {
                        error = Some(e);
                    }
                }
                records.clear();
                timings.clear();
            }
            if asks.is_empty() {
                continue;
            }
            let grant = if error.is_some() || past(stop.deadline) {
                0
            } else {
                (stop.calls - issued).min(asks.len() as u64) as usize
            };
            stopping |= grant < asks.len();
            for (worker, _) in asks.drain(grant..) {
                let _ = self.replies[worker].send(ToWorker::Stop);
            }
            if asks.is_empty() {
                self.tell_source(stopping, &mut draining);
                continue;
            }
            let in_flight = issued - state.calls;
            match self.proposals(algorithm, &asks, in_flight) {
                Ok(proposals) => {
                    // Asks beyond what the algorithm could propose wait for results.
                    let answered: Vec<usize> = asks.drain(..proposals.len()).map(|a| a.0).collect();
                    let name = algorithm.info().spec;
                    for (worker, (problem, parameters)) in answered.into_iter().zip(proposals) {
                        let seed = seed::derive(self.run_seed, "train/call", issued);
                        let rejected = self.screen(&name, &parameters, &mut error);
                        let plan = ToWorker::Plan {
                            proposal: issued,
                            problem,
                            parameters,
                            seed,
                            rejected,
                        };
                        let _ = self.replies[worker].send(plan);
                        issued += 1;
                    }
                }
                Err(e) => {
                    error.get_or_insert(e);
                    for (worker, _) in asks.drain(..) {
                        let _ = self.replies[worker].send(ToWorker::Stop);
                    }
                }
            }
            self.tell_source(stopping || !asks.is_empty(), &mut draining);
        }
        self.tell_source(false, &mut draining);
        error.map_or(Ok(()), Err)
    }

    /// Tells the planners' source whether the workers wait on the calls in flight
    /// alone (`waiting`: at the segment's end, or while the algorithm waits for results
    /// before it proposes again), when that changes from what it was told (`told`).
    fn tell_source(&self, waiting: bool, told: &mut bool) {
        if let (Some(source), true) = (self.source, waiting != *told) {
            source.draining(waiting);
            *told = waiting;
        }
    }

    /// Checks one proposal against the parameter space: `None` if it may be planned,
    /// else why not. Stops the run (through `error`) after [`MAX_INVALID_IN_A_ROW`]
    /// rejections in a row.
    fn screen(
        &mut self,
        name: &str,
        parameters: &Parameters,
        error: &mut Option<Error>,
    ) -> Option<String> {
        let Err(e) = parameters.validate(&self.info.parameters) else {
            self.invalid_in_a_row = 0;
            return None;
        };
        let reason = format!(
            "algorithm {name} proposed parameters that do not fit {}, so no planner saw them: {e}",
            self.info.spec
        );
        self.invalid_in_a_row += 1;
        if self.invalid_in_a_row >= MAX_INVALID_IN_A_ROW {
            error.get_or_insert(Error::new(format!(
                "{reason}; it proposed {MAX_INVALID_IN_A_ROW} invalid parameter sets in a row: fix the algorithm"
            )));
        }
        Some(reason)
    }

    /// Hands finished calls, and now and then the diagnostics, to the sink.
    fn record(
        &mut self,
        sink: &mut dyn RunSink,
        state: &HostState,
        calls: &[Call<'_>],
    ) -> Result<()> {
        sink.called(calls)?;
        let due = self
            .diagnosed
            .is_none_or(|t| t.elapsed().as_secs_f64() >= 1.0 / DIAGNOSTICS_PER_SECOND);
        if due && !state.diagnostics.is_empty() {
            self.diagnosed = Some(Instant::now());
            sink.diagnosed(state.calls, &state.diagnostics)?;
        }
        Ok(())
    }

    /// Parameters for a prefix of `asks`, each with the problem to plan: the worker's
    /// own, or the fixed-list problem the algorithm chose for common random numbers.
    fn proposals(
        &mut self,
        algorithm: &mut dyn Algorithm,
        asks: &[(usize, Problem)],
        in_flight: u64,
    ) -> Result<Vec<(Problem, Parameters)>> {
        if let (Some(list), true) = (self.fixed, *self.indexed) {
            let available = list.len().unwrap_or(0);
            let name = algorithm.info().spec;
            let chosen = algorithm
                .propose_indexed(asks.len(), available)
                .map_err(|e| e.context(format!("algorithm {name} failed to propose parameters")))?;
            match chosen {
                Some(chosen) => {
                    let mut out = Vec::with_capacity(chosen.len());
                    for (index, parameters) in chosen {
                        let Some(problem) = list.get(index).filter(|_| index < available) else {
                            return Err(Error::new(format!(
                                "algorithm {name} chose training problem {index} of \
                                 {available}: fix the algorithm"
                            )));
                        };
                        out.push((problem, parameters));
                    }
                    let (problems, params): (Vec<Problem>, Vec<Parameters>) =
                        out.into_iter().unzip();
                    check(&name, &params, asks.len(), in_flight)?;
                    return Ok(problems.into_iter().zip(params).collect());
                }
                None => *self.indexed = false,
            }
        }
        let problems: Vec<Problem> = asks.iter().map(|(_, p)| p.clone()).collect();
        let params = propose(algorithm, &problems, in_flight)?;
        Ok(problems.into_iter().zip(params).collect())
    }

    /// One piece of the algorithm's idle work ([`Algorithm::idle`]), timed; whether it
    /// wants to be called again before the next result.
    fn idle(
        &self,
        algorithm: &mut dyn Algorithm,
        state: &mut HostState,
        error: &mut Option<Error>,
    ) -> bool {
        let started = Instant::now();
        let outcome = algorithm.idle();
        state.learner.idle_work_s += started.elapsed().as_secs_f64();
        match outcome {
            Ok(more) => more,
            Err(e) => {
                error.get_or_insert(e.context(format!(
                    "algorithm {} failed to learn while waiting",
                    algorithm.info().spec
                )));
                false
            }
        }
    }

    fn observe(
        &self,
        algorithm: &mut dyn Algorithm,
        state: &mut HostState,
        records: &[Record],
        error: &mut Option<Error>,
    ) {
        state.calls += records.len() as u64;
        let failed_before = state.failed_calls;
        for record in records {
            if let Err(message) = &record.outcome {
                state.count_failure(record.proposal, message);
            }
        }
        self.progress.inc(records.len() as u64);
        if state.failed_calls > failed_before {
            self.progress.set_message(super::status(state));
            if state.failed_calls == state.calls && state.calls >= ALL_FAILED_STOP {
                let reason = state.failure_reasons.frequent(1)[0].0;
                error.get_or_insert(Error::new(format!(
                    "the first {} training calls all failed, most often with: {reason}: fix the planner (the run keeps what it recorded)",
                    state.calls
                )));
            }
        }
        if error.is_some() {
            return;
        }
        match algorithm.observe(records) {
            Ok(d) if !d.is_empty() => state.diagnostics = d,
            Ok(_) => {}
            Err(e) => {
                *error = Some(e.context(format!(
                    "algorithm {} failed to learn",
                    algorithm.info().spec
                )))
            }
        }
    }
}

/// One `propose` call, with the number of proposals checked. An algorithm may propose
/// for a prefix of the problems, but not for none of them while no call is in flight.
fn propose(
    algorithm: &mut dyn Algorithm,
    problems: &[Problem],
    in_flight: u64,
) -> Result<Vec<Parameters>> {
    let name = algorithm.info().spec;
    let proposals = algorithm
        .propose(problems)
        .map_err(|e| e.context(format!("algorithm {name} failed to propose parameters")))?;
    check(&name, &proposals, problems.len(), in_flight)?;
    Ok(proposals)
}

/// Checks the number of proposals for `asked` calls: at most that many, at least one
/// while no call is in flight. (Each is checked against the space as it is sent.)
fn check(name: &str, proposals: &[Parameters], asked: usize, in_flight: u64) -> Result<()> {
    if proposals.len() > asked {
        return Err(Error::new(format!(
            "algorithm {name} proposed {} parameter sets for {asked} problems: fix the algorithm",
            proposals.len(),
        )));
    }
    if proposals.is_empty() && in_flight == 0 {
        return Err(Error::new(format!(
            "algorithm {name} proposed no parameters with no call in flight, so it would \
             wait forever: fix the algorithm"
        )));
    }
    Ok(())
}
