//! The run history and SMAC3's racing intensifier (`docs/original/algorithms.md` §4):
//! challengers are run on
//! the incumbent's keys (1, then 2, then all 3 of them) and replace it only when their
//! mean cost over its keys is strictly lower; the incumbent is topped up to 3 keys.

use std::collections::{BTreeSet, HashMap, VecDeque};

use opof_sdk::rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Keys (seeds) a configuration can be run on by default: SMAC3's `max_config_calls`.
pub const KEYS: usize = 3;
/// Consecutive passes that yield no trial before the intensifier gives up.
const RETRIES: usize = 16;

/// Every configuration seen and every trial told.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct History {
    /// Configurations by id, in the order first seen.
    pub configs: Vec<Vec<f64>>,
    /// Per configuration: (key, cost) of each trial told, in order.
    pub runs: Vec<Vec<(u64, f64)>>,
    /// Every trial told: (configuration id, cost), in order.
    pub rows: Vec<(usize, f64)>,
    #[serde(skip)]
    index: HashMap<Vec<u64>, usize>,
}

fn bits(config: &[f64]) -> Vec<u64> {
    config.iter().map(|v| v.to_bits()).collect()
}

impl History {
    /// Rebuilds the lookup after deserializing.
    pub fn reindex(&mut self) {
        self.index = self
            .configs
            .iter()
            .enumerate()
            .map(|(i, c)| (bits(c), i))
            .collect();
    }

    /// The id of `config`, if seen.
    pub fn find(&self, config: &[f64]) -> Option<usize> {
        self.index.get(&bits(config)).copied()
    }

    /// The id of `config`, adding it if new.
    pub fn add(&mut self, config: Vec<f64>) -> usize {
        if let Some(id) = self.find(&config) {
            return id;
        }
        self.index.insert(bits(&config), self.configs.len());
        self.configs.push(config);
        self.runs.push(Vec::new());
        self.configs.len() - 1
    }

    /// Records a trial's cost.
    pub fn tell(&mut self, config: usize, key: u64, cost: f64) {
        self.runs[config].push((key, cost));
        self.rows.push((config, cost));
    }

    /// The keys `config` has been run on.
    pub fn keys(&self, config: usize) -> Vec<u64> {
        self.runs[config].iter().map(|(k, _)| *k).collect()
    }

    /// Mean cost of `config` over its trials.
    pub fn mean_cost(&self, config: usize) -> f64 {
        let runs = &self.runs[config];
        runs.iter().map(|(_, c)| c).sum::<f64>() / runs.len().max(1) as f64
    }
}

/// The racing intensifier's state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Race {
    keys: Vec<u64>,
    queue: VecDeque<(usize, usize)>,
    /// Trials chosen but not yet handed out.
    pending: VecDeque<(usize, u64)>,
    /// After the incumbent's top-up, the next pass pulls a new configuration.
    pull_next: bool,
    /// The current best configuration.
    pub incumbent: Option<usize>,
    rejected: BTreeSet<usize>,
}

impl Race {
    /// A race on `count` distinct keys drawn from `rng`.
    pub fn new(count: usize, rng: &mut ChaCha8Rng) -> Self {
        use opof_sdk::rand::Rng;
        let mut keys = Vec::with_capacity(count);
        while keys.len() < count {
            let k = rng.gen_range(0..(1u64 << 31) - 1);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
        Race {
            keys,
            queue: VecDeque::new(),
            pending: VecDeque::new(),
            pull_next: false,
            incumbent: None,
            rejected: BTreeSet::new(),
        }
    }

    /// The next trial `(configuration, key)`. `pull` gives a new configuration from
    /// the configuration selector; `None` from it, or too many fruitless passes, ends
    /// the race (`None`).
    pub fn next(
        &mut self,
        history: &mut History,
        rng: &mut ChaCha8Rng,
        mut pull: impl FnMut(&History, &mut ChaCha8Rng) -> Option<Vec<f64>>,
    ) -> Option<(usize, u64)> {
        let mut fruitless = 0;
        while fruitless < RETRIES {
            if let Some(trial) = self.pending.pop_front() {
                return Some(trial);
            }
            if self.queue.is_empty() || self.pull_next {
                if !self.pull_next {
                    self.pull_next = true;
                    if let Some(trial) = self.top_up_incumbent(history, rng) {
                        return Some(trial);
                    }
                }
                self.pull_next = false;
                let config = history.add(pull(history, rng)?);
                self.queue.push_back((config, 1));
                fruitless += 1;
                continue;
            }
            let (config, n) = self.queue.pop_front().expect("not empty");
            if self.rejected.contains(&config) || self.incumbent == Some(config) {
                fruitless += 1;
                continue;
            }
            let done = history.keys(config);
            let candidates: Vec<u64> = match self.incumbent {
                Some(inc) => history.keys(inc),
                None => self.keys.clone(),
            };
            let wanted = n.saturating_sub(done.len());
            self.pending.extend(
                candidates
                    .into_iter()
                    .filter(|k| !done.contains(k))
                    .take(wanted)
                    .map(|k| (config, k)),
            );
            if n < self.keys.len() {
                self.queue.push_back((config, 2 * n));
            }
            if self.pending.is_empty() {
                fruitless += 1;
            }
        }
        None
    }

    /// A trial of the incumbent on a key it has not run, if any.
    fn top_up_incumbent(&self, history: &History, rng: &mut ChaCha8Rng) -> Option<(usize, u64)> {
        let inc = self.incumbent?;
        if self.rejected.contains(&inc) {
            return None;
        }
        let done = history.keys(inc);
        let mut keys = self.keys.clone();
        keys.shuffle(rng);
        keys.into_iter()
            .find(|k| !done.contains(k))
            .map(|k| (inc, k))
    }

    /// Updates the incumbent after a trial of `config` was told.
    pub fn update(&mut self, history: &History, config: usize) {
        let Some(inc) = self.incumbent else {
            self.incumbent = Some(config);
            return;
        };
        if inc == config {
            return;
        }
        let theirs = history.keys(inc);
        let mine = history.keys(config);
        if !theirs.iter().all(|k| mine.contains(k)) {
            return;
        }
        if history.mean_cost(config) < history.mean_cost(inc) {
            self.incumbent = Some(config);
            self.rejected.remove(&config);
            self.rejected.insert(inc);
        } else {
            self.rejected.insert(config);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::SeedableRng;

    /// Runs the race on configurations [0.1], [0.2], ... whose cost is their value
    /// plus `noise(trial)`.
    fn race(trials: usize, noise: impl Fn(usize) -> f64) -> (Race, History, Vec<(usize, u64)>) {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut race = Race::new(KEYS, &mut rng);
        let mut history = History::default();
        let mut log = vec![];
        for t in 0..trials {
            let (config, key) = race
                .next(&mut history, &mut rng, |h, _| {
                    Some(vec![0.1 * (h.configs.len() + 1) as f64])
                })
                .unwrap();
            log.push((config, key));
            let cost = history.configs[config][0] + noise(t);
            history.tell(config, key, cost);
            race.update(&history, config);
        }
        (race, history, log)
    }

    #[test]
    fn challengers_race_on_the_incumbents_keys_and_lose_to_a_better_one() {
        // Costs rise with the id: the first configuration stays the incumbent.
        let (race, history, log) = race(30, |_| 0.0);
        assert_eq!(race.incumbent, Some(0));
        assert_eq!(history.keys(0).len(), KEYS, "the incumbent is topped up");
        // Each challenger runs on at most the incumbent's keys, never twice on one.
        for c in 1..history.configs.len() {
            let keys = history.keys(c);
            let mut unique = keys.clone();
            unique.sort();
            unique.dedup();
            assert_eq!(unique.len(), keys.len());
            assert!(keys.iter().all(|k| history.keys(0).contains(k)));
        }
        assert!(log.len() == 30);
    }

    #[test]
    fn a_strictly_better_challenger_becomes_the_incumbent() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut race = Race::new(KEYS, &mut rng);
        let mut history = History::default();
        let a = history.add(vec![0.5]);
        let b = history.add(vec![0.6]);
        history.tell(a, race.keys[0], 1.0);
        race.update(&history, a);
        history.tell(b, race.keys[0], 1.0);
        race.update(&history, b);
        assert_eq!(race.incumbent, Some(a), "a tie keeps the incumbent");
        let c = history.add(vec![0.7]);
        history.tell(c, race.keys[0], 0.5);
        race.update(&history, c);
        assert_eq!(race.incumbent, Some(c));
        assert!(race.rejected.contains(&a) && race.rejected.contains(&b));
    }
}
