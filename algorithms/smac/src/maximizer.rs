//! SMAC3's acquisition maximizer (`docs/original/algorithms.md` §4): a sorted random
//! search plus a local
//! search (one-exchange neighbourhoods with plateau walks) from the most promising
//! evaluated configurations, merged into one list, best expected improvement first.

use opof_sdk::rand::{seq::SliceRandom, Rng};
use rand_chacha::{rand_core::SeedableRng, ChaCha8Rng};
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;

use crate::{acquisition::log_ei, forest::Forest};

/// How hard the maximizer searches.
#[derive(Clone, Copy, Debug)]
pub struct Effort {
    /// Uniform configurations scored by the random search (SMAC3 2.0 uses 8).
    pub random: usize,
    /// Local-search starts taken from each ranking of the evaluated configurations.
    pub starts: usize,
    /// Neighbourhoods exhausted without improvement before a start stops.
    pub plateau: usize,
}

/// Neighbours drawn per hyperparameter in one neighbourhood.
const QUOTA: usize = 4;
/// Standard deviation of a neighbour's coordinate around the current one.
const NEIGHBOUR_SD: f64 = 0.2;
/// Neighbours per round: from 2, doubled after each round without improvement.
const MAX_ROUND: usize = 64;

/// The forest and the incumbent level `η` that expected improvement is measured from.
pub struct Surrogate<'a> {
    /// The fitted forest.
    pub forest: &'a Forest,
    /// The minimum predicted (log-scaled) cost over the evaluated configurations.
    pub eta: f64,
    /// A problem's features, before a configuration in each row of the forest (empty
    /// for a forest of configurations alone).
    pub context: &'a [f64],
}

impl Surrogate<'_> {
    /// The forest's predictive mean and variance at `point`, after the context.
    pub fn predict(&self, point: &[f64]) -> (f64, f64) {
        if self.context.is_empty() {
            return self.forest.predict(point);
        }
        let row: Vec<f64> = self.context.iter().chain(point).copied().collect();
        self.forest.predict(&row)
    }

    /// Log expected improvement at `point`.
    pub fn ei(&self, point: &[f64]) -> f64 {
        let (mean, var) = self.predict(point);
        log_ei(mean, var, self.eta)
    }
}

/// A uniform point of the cube.
pub fn uniform(dimension: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..dimension).map(|_| rng.gen::<f64>()).collect()
}

/// Candidate configurations, highest expected improvement first.
pub fn maximize(
    surrogate: &Surrogate<'_>,
    evaluated: &[Vec<f64>],
    dimension: usize,
    effort: Effort,
    rng: &mut ChaCha8Rng,
) -> Vec<Vec<f64>> {
    let random: Vec<(f64, Vec<f64>)> = sorted_by_ei(
        (0..effort.random)
            .map(|_| {
                let p = uniform(dimension, rng);
                (surrogate.ei(&p), p)
            })
            .collect(),
        rng,
    );
    let mut starts: Vec<Vec<f64>> = Vec::new();
    if evaluated.is_empty() {
        starts.extend((0..effort.starts).map(|_| uniform(dimension, rng)));
    } else {
        let scored: Vec<(f64, Vec<f64>)> = evaluated
            .iter()
            .map(|c| (surrogate.ei(c), c.clone()))
            .collect();
        let by_ei = sorted_by_ei(scored, rng);
        let mut by_mean: Vec<(f64, Vec<f64>)> = evaluated
            .iter()
            .map(|c| (surrogate.predict(c).0, c.clone()))
            .collect();
        by_mean.shuffle(rng);
        by_mean.sort_by(|a, b| a.0.total_cmp(&b.0));
        let from_random = random.iter().map(|(_, p)| p.clone());
        for c in by_ei
            .into_iter()
            .take(effort.starts)
            .map(|(_, c)| c)
            .chain(by_mean.into_iter().take(effort.starts).map(|(_, c)| c))
            .chain(from_random.take(effort.starts))
        {
            if !starts.contains(&c) {
                starts.push(c);
            }
        }
    }
    // Each start climbs with its own seeded generator, in parallel.
    let seeded: Vec<(Vec<f64>, u64)> = starts.into_iter().map(|s| (s, rng.gen())).collect();
    let mut local: Vec<(f64, Vec<f64>)> = seeded
        .into_par_iter()
        .map(|(s, seed)| {
            local_search(
                surrogate,
                s,
                effort.plateau,
                &mut ChaCha8Rng::seed_from_u64(seed),
            )
        })
        .collect();
    local.shuffle(rng);
    let mut all = random;
    all.extend(local);
    all.sort_by(|a, b| b.0.total_cmp(&a.0));
    all.into_iter().map(|(_, c)| c).collect()
}

/// Sorted by EI, descending, ties in random order.
fn sorted_by_ei(mut scored: Vec<(f64, Vec<f64>)>, rng: &mut ChaCha8Rng) -> Vec<(f64, Vec<f64>)> {
    scored.shuffle(rng);
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    scored
}

/// One-exchange neighbours of `centre`, drawn lazily in random order: each
/// hyperparameter can be changed `QUOTA` times.
struct Neighbourhood {
    quota: Vec<usize>,
}

impl Neighbourhood {
    fn new(dimension: usize) -> Self {
        Neighbourhood {
            quota: vec![QUOTA; dimension],
        }
    }

    fn next(&mut self, centre: &[f64], rng: &mut ChaCha8Rng) -> Option<Vec<f64>> {
        let open: Vec<usize> = (0..self.quota.len())
            .filter(|&h| self.quota[h] > 0)
            .collect();
        let &h = open.choose(rng)?;
        self.quota[h] -= 1;
        let normal = Normal::new(centre[h], NEIGHBOUR_SD).expect("positive sd");
        // Redrawn until inside [0, 1]; the clamp only guards a pathological centre.
        let value = (0..1000)
            .map(|_| normal.sample(rng))
            .find(|v| (0.0..=1.0).contains(v))
            .unwrap_or(centre[h].clamp(0.0, 1.0));
        let mut neighbour = centre.to_vec();
        neighbour[h] = value;
        Some(neighbour)
    }
}

/// Hill-climbs EI from `start`: rounds of neighbours (2, doubling to 64 while nothing
/// improves); move to the first strictly better one; an exhausted neighbourhood is a
/// plateau step that moves to an equally good neighbour if one was seen; stop after
/// `plateau` such steps.
fn local_search(
    surrogate: &Surrogate<'_>,
    start: Vec<f64>,
    plateau: usize,
    rng: &mut ChaCha8Rng,
) -> (f64, Vec<f64>) {
    let mut current = start;
    let mut current_ei = surrogate.ei(&current);
    let mut steps = 0;
    let mut round = 2;
    while steps < plateau {
        let mut neighbourhood = Neighbourhood::new(current.len());
        let mut equal: Option<Vec<f64>> = None;
        let mut improved = false;
        'rounds: loop {
            let mut drawn = 0;
            while drawn < round {
                let Some(n) = neighbourhood.next(&current, rng) else {
                    break 'rounds;
                };
                drawn += 1;
                let ei = surrogate.ei(&n);
                if ei > current_ei {
                    (current, current_ei) = (n, ei);
                    improved = true;
                    round = 2;
                    break 'rounds;
                }
                if ei == current_ei && equal.is_none() {
                    equal = Some(n);
                }
            }
            round = (round * 2).min(MAX_ROUND);
        }
        if !improved {
            steps += 1;
            if let Some(e) = equal {
                current = e;
            }
        }
    }
    (current_ei, current)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acquisition::log_scaled;
    use rand_chacha::rand_core::SeedableRng;

    /// A forest of a bowl whose minimum is at (0.7, 0.3).
    fn bowl(rng: &mut ChaCha8Rng) -> (Forest, Vec<Vec<f64>>) {
        let x: Vec<Vec<f64>> = (0..300).map(|_| uniform(2, rng)).collect();
        let cost: Vec<f64> = x
            .iter()
            .map(|p| (p[0] - 0.7).powi(2) + (p[1] - 0.3).powi(2))
            .collect();
        (Forest::fit(&x, &log_scaled(&cost), 10, rng), x)
    }

    #[test]
    fn the_best_candidates_are_near_the_minimum() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let (forest, x) = bowl(&mut rng);
        let eta = x
            .iter()
            .map(|p| forest.predict(p).0)
            .fold(f64::INFINITY, f64::min);
        let s = Surrogate {
            forest: &forest,
            eta,
            context: &[],
        };
        let effort = Effort {
            random: 8,
            starts: 10,
            plateau: 10,
        };
        let list = maximize(&s, &x, 2, effort, &mut rng);
        // 8 random candidates, then at most 10 + 10 + 8 local-search starts.
        assert!(list.len() >= 18 && list.len() <= 36, "{}", list.len());
        let eis: Vec<f64> = list.iter().map(|c| s.ei(c)).collect();
        assert!(eis.windows(2).all(|w| w[0] >= w[1]), "sorted by EI");
        let top = &list[0];
        let d = ((top[0] - 0.7).powi(2) + (top[1] - 0.3).powi(2)).sqrt();
        assert!(d < 0.25, "top candidate {top:?}");
    }

    #[test]
    fn neighbourhoods_change_one_coordinate_within_the_cube_and_run_out() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let centre = vec![0.95, 0.05, 0.5];
        let mut n = Neighbourhood::new(3);
        let mut count = 0;
        while let Some(p) = n.next(&centre, &mut rng) {
            let changed = p.iter().zip(&centre).filter(|(a, b)| a != b).count();
            assert_eq!(changed, 1);
            assert!(p.iter().all(|v| (0.0..=1.0).contains(v)));
            count += 1;
        }
        assert_eq!(count, 3 * QUOTA);
    }
}
