//! The two planners with OMPL 1.5.2 semantics (`docs/original/sbmp.md` §7, §8), and what
//! they share: the termination condition, the query and the result.

pub mod experience;
pub mod lbkpiece;
pub mod rrt_connect;

use std::time::{Duration, Instant};

use crate::{collision::Validity, space::Space};

/// When a planner call stops (`docs/original/sbmp.md` §7.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Budget {
    /// Wall-clock time, counted from before planner setup (the paper profile).
    Time(Duration),
    /// Main-loop iterations: at most this many minus one run (the package profile).
    Iterations(u64),
}

/// The termination callback: counts its evaluations and fires at the budget.
pub struct Termination {
    budget: Budget,
    started: Instant,
    evaluations: u64,
}

impl Termination {
    /// Starts the clock.
    pub fn new(budget: Budget) -> Self {
        Termination {
            budget,
            started: Instant::now(),
            evaluations: 0,
        }
    }

    /// Evaluates the condition (counted): whether the planner must stop.
    pub fn fired(&mut self) -> bool {
        self.evaluations += 1;
        match self.budget {
            Budget::Iterations(b) => self.evaluations >= b,
            Budget::Time(t) => self.started.elapsed() > t,
        }
    }

    /// How often the condition was evaluated.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Seconds since the clock started.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Records the wait for an invalid goal: OMPL polls until the budget fires, so an
    /// iteration budget counts as spent; under a time budget the call returns at once
    /// (its objective is the whole budget either way).
    pub fn exhaust(&mut self) {
        if let Budget::Iterations(b) = self.budget {
            self.evaluations = self.evaluations.max(b);
        }
    }
}

/// One motion-planning query.
pub struct Query<'a> {
    /// The configuration space.
    pub space: &'a Space,
    /// State validity in the current scene.
    pub checker: &'a mut dyn Validity,
    /// Start configuration (wrapped into bounds).
    pub start: Vec<f64>,
    /// Goal configuration (wrapped into bounds).
    pub goal: Vec<f64>,
}

/// What a planner call produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Whether an exact solution was found.
    pub success: bool,
    /// Termination-condition evaluations.
    pub iterations: u64,
    /// The raw path, start to goal (empty on failure).
    pub path: Vec<Vec<f64>>,
}

impl Solution {
    /// A failure after `iterations`.
    pub fn failure(iterations: u64) -> Self {
        Solution {
            success: false,
            iterations,
            path: Vec::new(),
        }
    }

    /// The sum of consecutive waypoint distances.
    pub fn length(&self, space: &Space) -> f64 {
        self.path
            .windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .sum()
    }
}

/// Checks start and goal as OMPL does before planning: an invalid start fails at once,
/// an invalid goal fails as if the whole budget were spent. `None` when both are valid.
pub fn check_ends(query: &mut Query, stop: &mut Termination) -> Option<Solution> {
    if !query.space.within_bounds(&query.start) || !query.checker.valid(&query.start) {
        return Some(Solution::failure(stop.evaluations()));
    }
    if !query.checker.valid(&query.goal) {
        stop.exhaust();
        return Some(Solution::failure(stop.evaluations()));
    }
    None
}

/// The interpolated path: between consecutive waypoints the interior points at the
/// validity resolution (`docs/original/sbmp.md` §7.1).
pub fn interpolate_path(space: &Space, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for w in path.windows(2) {
        out.push(w[0].clone());
        let n = space.segments(&w[0], &w[1]);
        for j in 1..n {
            let mut s = vec![0.0; w[0].len()];
            space.interpolate(&w[0], &w[1], j as f64 / n as f64, &mut s);
            out.push(s);
        }
    }
    if let Some(last) = path.last() {
        out.push(last.clone());
    }
    out
}
