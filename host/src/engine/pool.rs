//! `Pool`: W planner threads, and the planners that live on them.

use std::sync::Arc;

use opof_sdk::{Domain, Error, Planner, Result};

use super::PlannerSource;

/// A rayon pool of `workers` threads with one planner per thread.
pub struct Pool {
    threads: rayon::ThreadPool,
    /// One planner per worker.
    pub planners: Vec<Box<dyn Planner>>,
    /// Where the planners came from, if not from the domain.
    source: Option<Arc<dyn PlannerSource>>,
}

impl Pool {
    /// A pool of `workers` threads, each with its own planner from `domain`, or from
    /// `source` (worker processes, brokered workers).
    pub fn new(
        domain: &dyn Domain,
        workers: usize,
        name: &'static str,
        source: Option<Arc<dyn PlannerSource>>,
    ) -> Result<Pool> {
        let workers = crate::limits::workers(workers)?;
        let threads = rayon::ThreadPoolBuilder::new()
            .num_threads(workers)
            .thread_name(move |i| format!("opof-{name}-{i}"))
            .build()
            .map_err(|e| Error::new(format!("cannot start {workers} worker threads: {e}")))?;
        let planners = (0..workers)
            .map(|_| match &source {
                Some(source) => source.planner(domain),
                None => domain.planner(),
            })
            .collect::<Result<_>>()?;
        Ok(Pool {
            threads,
            planners,
            source,
        })
    }

    /// The error that ends the run, if the planners' source has failed.
    pub fn fatal(&self) -> Option<Error> {
        self.source.as_ref().and_then(|s| s.fatal())
    }

    /// The planners' source, if not the domain.
    pub fn source(&self) -> Option<Arc<dyn PlannerSource>> {
        self.source.clone()
    }

    /// The number of workers.
    pub fn workers(&self) -> usize {
        self.planners.len()
    }

    /// The rayon pool and the planners, borrowed together.
    pub fn parts(&mut self) -> (&rayon::ThreadPool, &mut [Box<dyn Planner>]) {
        (&self.threads, &mut self.planners)
    }

    /// Runs `job(worker, planner, range)` on every worker in parallel, splitting
    /// `0..n` into contiguous ranges, and returns the results in worker order. Once a
    /// worker is done while others still plan, the source is told that the calls in
    /// flight are the last ([`PlannerSource::draining`]).
    pub fn split<T: Send>(
        &mut self,
        n: usize,
        job: impl Fn(usize, &mut dyn Planner, std::ops::Range<usize>) -> T + Sync,
    ) -> Vec<T> {
        use rayon::prelude::*;
        let workers = self.planners.len();
        let (job, source) = (&job, self.source.as_deref());
        let done = std::sync::atomic::AtomicUsize::new(0);
        let results = self.threads.install(|| {
            self.planners
                .par_iter_mut()
                .enumerate()
                .map(|(w, planner)| {
                    let result = job(w, planner.as_mut(), share(n, w, workers));
                    let before = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    if let (Some(source), 0) = (source, before) {
                        source.draining(workers > 1);
                    }
                    result
                })
                .collect()
        });
        if let Some(source) = source {
            source.draining(false);
        }
        results
    }
}

/// Worker `w`'s contiguous share of `0..n` among `workers`.
pub fn share(n: usize, w: usize, workers: usize) -> std::ops::Range<usize> {
    n * w / workers..n * (w + 1) / workers
}
