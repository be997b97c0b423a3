//! SMAC3's configuration selector (`docs/original/algorithms.md` §4): the initial design
//! first, then lists
//! from the acquisition maximizer, refitting the forest every `retrain_after`
//! configurations and interleaving uniform ones.

use std::collections::VecDeque;

use opof_sdk::{rand::Rng, util::seed};
use rand_chacha::{rand_core::SeedableRng, ChaCha8Rng};
use serde::{Deserialize, Serialize};

use crate::{
    acquisition::log_scaled,
    forest::Forest,
    maximizer::{maximize, uniform, Effort, Surrogate},
    race::History,
};

/// Known candidates met in one list before the selector gives up (SMAC's retries).
const RETRIES: usize = 16;

/// The surrogate's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurrogateSettings {
    /// Trees in the forest.
    pub trees: usize,
    /// Configurations taken from one list before refitting.
    pub retrain_after: usize,
    /// Probability of a uniform configuration instead of the list's next.
    pub random_prob: f64,
    /// Trials the forest is fitted on at most; 0 for all.
    pub max_rows: usize,
    /// Uniform candidates scored per maximization.
    pub candidates: usize,
}

/// Where the next configuration comes from.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Selector {
    settings: SurrogateSettings,
    seed: u64,
    dimension: usize,
    /// Initial-design configurations not yet handed out.
    initial: VecDeque<Vec<f64>>,
    /// The maximizer's current list, best first.
    list: VecDeque<Vec<f64>>,
    /// Configurations yielded from the list since the last fit.
    yielded: usize,
    /// Known configurations met in the current list.
    known: usize,
    /// The last fit: the number of trials it saw, the forest and the configurations of
    /// those trials. Refitted identically after a checkpoint is loaded, since the fit's
    /// randomness is seeded by the number of trials.
    #[serde(skip)]
    forest: Option<(usize, Forest, Vec<usize>)>,
}

impl Selector {
    /// A selector that starts with `initial`.
    pub fn new(
        settings: SurrogateSettings,
        seed: u64,
        dimension: usize,
        initial: Vec<Vec<f64>>,
    ) -> Self {
        Selector {
            settings,
            seed,
            dimension,
            initial: initial.into(),
            list: VecDeque::new(),
            yielded: 0,
            known: 0,
            forest: None,
        }
    }

    /// The length of a configuration.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// The next configuration not in `history`, or `None` when the lists keep
    /// offering known ones (SMAC then ends its run).
    pub fn select(&mut self, history: &History, rng: &mut ChaCha8Rng) -> Option<Vec<f64>> {
        while let Some(c) = self.initial.pop_front() {
            if history.find(&c).is_none() {
                return Some(c);
            }
        }
        loop {
            if self.list.is_empty() || self.yielded >= self.settings.retrain_after {
                self.refill(history, rng);
                if self.list.is_empty() {
                    return Some(uniform(self.dimension, rng));
                }
            }
            let candidate = if rng.gen::<f64>() < self.settings.random_prob {
                uniform(self.dimension, rng)
            } else {
                match self.list.pop_front() {
                    Some(c) => c,
                    None => continue,
                }
            };
            if history.find(&candidate).is_some() {
                self.known += 1;
                if self.known >= RETRIES {
                    return None;
                }
                continue;
            }
            self.yielded += 1;
            return Some(candidate);
        }
    }

    /// Refits the forest if trials were told since the last fit, and maximizes
    /// expected improvement into a new list.
    fn refill(&mut self, history: &History, rng: &mut ChaCha8Rng) {
        self.yielded = 0;
        self.known = 0;
        self.list.clear();
        let rows = history.rows.len();
        if rows == 0 {
            return;
        }
        if self.forest.as_ref().is_none_or(|(r, _, _)| *r != rows) {
            let (forest, seen) = self.fit(history);
            self.forest = Some((rows, forest, seen));
        }
        let (_, forest, seen) = self.forest.as_ref().expect("fitted above");
        // The evaluated configurations the forest saw: all of them unless `max_rows`
        // subsampled the trials, so that this scoring stops growing with the run too.
        let evaluated: Vec<Vec<f64>> = seen.iter().map(|&c| history.configs[c].clone()).collect();
        // η: the lowest predicted cost of an evaluated configuration.
        let eta = evaluated
            .iter()
            .map(|c| forest.predict(c).0)
            .fold(f64::INFINITY, f64::min);
        let effort = Effort {
            random: self.settings.candidates,
            starts: 10,
            plateau: 10,
        };
        let surrogate = Surrogate {
            forest,
            eta,
            context: &[],
        };
        self.list = maximize(&surrogate, &evaluated, self.dimension, effort, rng).into();
    }

    /// The forest on the trials so far (a seeded uniform subsample of `max_rows` of
    /// them when there are more), and the configurations of the trials it saw.
    fn fit(&self, history: &History) -> (Forest, Vec<usize>) {
        let rows = history.rows.len();
        let mut rng =
            ChaCha8Rng::seed_from_u64(seed::derive(self.seed, "smac/forest", rows as u64));
        let costs: Vec<f64> = history.rows.iter().map(|(_, c)| *c).collect();
        let y_all = log_scaled(&costs);
        let mut chosen: Vec<usize> = (0..rows).collect();
        let cap = self.settings.max_rows;
        if cap > 0 && rows > cap {
            use opof_sdk::rand::seq::SliceRandom;
            chosen.shuffle(&mut rng);
            chosen.truncate(cap);
            chosen.sort_unstable();
        }
        let x: Vec<Vec<f64>> = chosen
            .iter()
            .map(|&r| history.configs[history.rows[r].0].clone())
            .collect();
        let y: Vec<f64> = chosen.iter().map(|&r| y_all[r]).collect();
        let mut seen: Vec<usize> = chosen.iter().map(|&r| history.rows[r].0).collect();
        seen.sort_unstable();
        seen.dedup();
        (Forest::fit(&x, &y, self.settings.trees, &mut rng), seen)
    }
}
