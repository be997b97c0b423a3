//! `mmes[sigma=3.0]`: the mixture-model evolution strategy (He, Zheng & Zhou 2021) as
//! PyPop7 implements it and OPOF's PyPop baseline runs it (`docs/original/algorithms.md`
//! §5.1, §5.2), restarts
//! included.
//!
//! Kept from PyPop: the uniform initial mean, `σ₀ = 3`, the one evaluation of each new
//! mean, the geometric slot index counted in trials, the zero-started archive, and the
//! doubling of λ on restart. Fixed from OPOF's wrapper: the generator reports the best
//! point so far (the wrapper evaluated the current candidate instead), points are
//! clipped to the cube before the space's map (the driver's [`crate::algorithm::Es`]), and
//! `n ≤ 3` runs: there PyPop's `c_a = 3.8/n` exceeds 1 and the geometric draw fails,
//! so `c_a` is capped at `0.95`, its value at `n = 4`.

use libm::erfc;
use opof_sdk::{Args, Diagnostics, Result, Signature, Value};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Geometric, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::algorithm::{
    default_lambda, initial_sigma, ranking, uniform, weights, Report, Strategy,
};

/// The largest `c_a`: PyPop's `3.8/n` at `n = 4`.
pub const MAX_CA: f64 = 0.95;

/// Mixing strength: archive directions combined per sample.
const MS: usize = 4;
/// Step-size learning rate of the paired test.
const CS: f64 = 0.3;
/// Target significance of the paired test.
const Q_STAR: f64 = 0.05;

/// MMES state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Mmes {
    n: usize,
    sigma0: f64,
    lambda: usize,
    weights: Vec<f64>,
    mueff: f64,
    /// Archive size `2⌈√n⌉`.
    m: usize,
    cc: f64,
    ca: f64,
    gamma: f64,
    /// Minimum update distance `⌈1/c_c⌉`.
    t_min: u64,
    mean: Vec<f64>,
    sigma: f64,
    path: Vec<f64>,
    success: f64,
    archive: Vec<Vec<f64>>,
    stamps: Vec<u64>,
    /// Archive slots from oldest to newest.
    order: Vec<usize>,
    /// The previous generation's sorted costs; `None` until the start point is told.
    previous: Option<Vec<f64>>,
    generation: u64,
    restarts: u32,
    stagnation: Stagnation,
}

/// The standard normal CDF.
fn phi(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// Restart on stagnation: the best cost of a restart has improved by less than
/// `1e-12` over the last `window` generations.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Stagnation {
    window: usize,
    /// Best cost so far after each recent generation, oldest first.
    history: std::collections::VecDeque<f64>,
}

impl Stagnation {
    /// PyPop's window for `n` dimensions and population `lambda`: `10 + ⌈30n/λ⌉`.
    pub fn new(n: usize, lambda: usize) -> Self {
        Stagnation {
            window: 10 + (30 * n).div_ceil(lambda),
            history: Default::default(),
        }
    }

    /// Records a generation's costs; true if the restart has stagnated.
    pub fn stalled(&mut self, costs: &[f64]) -> bool {
        let generation_best = costs.iter().copied().fold(f64::INFINITY, f64::min);
        let best = self
            .history
            .back()
            .map_or(generation_best, |b| b.min(generation_best));
        self.history.push_back(best);
        if self.history.len() > self.window + 1 {
            self.history.pop_front();
        }
        self.history.len() > self.window && self.history[0] - best < 1e-12
    }

    /// Forgets the history (after a restart).
    pub fn reset(&mut self) {
        self.history.clear();
    }
}

impl Mmes {
    /// A fresh run of population `lambda` from a uniform mean.
    fn start(&mut self, lambda: usize, rng: &mut ChaCha8Rng) {
        let n = self.n;
        let (weights, mueff) = weights(lambda);
        self.lambda = lambda;
        self.weights = weights;
        self.mueff = mueff;
        self.mean = uniform(n, rng);
        self.sigma = self.sigma0;
        self.path = vec![0.0; n];
        self.success = 0.0;
        self.archive = vec![vec![0.0; n]; self.m];
        self.stamps = vec![0; self.m];
        self.order = (0..self.m).collect();
        self.previous = None;
        self.generation = 0;
    }

    /// The archive update of step 5: fill, then replace the slot that is closest in
    /// time to its predecessor (or the oldest if every gap exceeds `T`).
    fn archive_path(&mut self) {
        let g = self.generation;
        if (g as usize) < self.m {
            self.archive[g as usize] = self.path.clone();
            return;
        }
        let gap = |k: usize| self.stamps[self.order[k + 1]] - self.stamps[self.order[k]];
        let mut k = 1 + (0..self.m - 1).min_by_key(|&k| gap(k)).expect("m >= 2");
        if self.stamps[self.order[k]] - self.stamps[self.order[k - 1]] > self.t_min {
            k = 0;
        }
        let slot = self.order.remove(k);
        self.order.push(slot);
        self.stamps[slot] = g;
        self.archive[slot] = self.path.clone();
    }
}

impl Strategy for Mmes {
    fn signature() -> Signature {
        Signature::new(
            "mmes",
            "MMES, the mixture-model evolution strategy of OPOF's PyPop baseline (unconditional)",
        )
        .optional(
            "sigma",
            Value::Float(3.0),
            "initial step size (PyPop's 3.0 in OPOF)",
        )
    }

    const DEFAULT_REPORT: Report = Report::Best;
    // The paired test compares each generation's ranked costs with the previous
    // generation's: with common problems per generation, a change of problems would
    // pass or fail every rank at once and make σ jump.
    const DEFAULT_CRN: bool = false;

    fn create(args: &Args, n: usize, rng: &mut ChaCha8Rng) -> Result<Self> {
        let sigma0 = initial_sigma(args)?;
        let nf = n as f64;
        let lambda = default_lambda(n);
        let m = 2 * (nf.sqrt().ceil() as usize).max(1);
        let cc = 0.4 / nf.sqrt();
        let ca = (3.8 / nf).min(MAX_CA);
        let mut es = Mmes {
            n,
            sigma0,
            lambda,
            weights: vec![],
            mueff: 0.0,
            m,
            cc,
            ca,
            gamma: 1.0 - (1.0 - ca).powi(m as i32),
            t_min: (1.0 / cc).ceil() as u64,
            mean: vec![],
            sigma: sigma0,
            path: vec![],
            success: 0.0,
            archive: vec![],
            stamps: vec![],
            order: vec![],
            previous: None,
            generation: 0,
            restarts: 0,
            stagnation: Stagnation::new(n, lambda),
        };
        es.start(lambda, rng);
        Ok(es)
    }

    fn start_at(&mut self, mean: Vec<f64>) {
        self.mean = mean;
    }

    fn ask(&mut self, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        if self.previous.is_none() {
            return vec![self.mean.clone()];
        }
        let n = self.n;
        let h = self.lambda.div_ceil(2);
        let geometric = Geometric::new(self.ca).expect("0 < c_a <= 0.95");
        let isotropic = (1.0 - self.gamma).sqrt();
        let mixed = (self.gamma / MS as f64).sqrt();
        let mut points = vec![Vec::new(); self.lambda];
        for k in 0..h {
            let mut zq = vec![0.0; n];
            for _ in 0..MS {
                // numpy's geometric counts trials (>= 1); rand_distr's counts failures.
                let g = geometric.sample(rng) + 1;
                let slot = self.order[self.m - 1 - (g as usize % self.m)];
                let xi: f64 = StandardNormal.sample(rng);
                for (z, q) in zq.iter_mut().zip(&self.archive[slot]) {
                    *z += xi * q;
                }
            }
            let z: Vec<f64> = zq
                .iter()
                .map(|q| {
                    let e: f64 = StandardNormal.sample(rng);
                    isotropic * e + mixed * q
                })
                .collect();
            points[k] = self
                .mean
                .iter()
                .zip(&z)
                .map(|(m, z)| m + self.sigma * z)
                .collect();
            if h + k < self.lambda {
                points[h + k] = self
                    .mean
                    .iter()
                    .zip(&z)
                    .map(|(m, z)| m - self.sigma * z)
                    .collect();
            }
        }
        points
    }

    fn tell(&mut self, points: &[Vec<f64>], costs: &[f64], rng: &mut ChaCha8Rng) {
        let Some(previous) = self.previous.take() else {
            // The start point: every rank of the "previous generation" is its cost.
            self.previous = Some(vec![costs[0]; self.lambda]);
            return;
        };
        let order = ranking(costs);
        let sorted: Vec<f64> = order.iter().map(|&i| costs[i]).collect();
        let mut recombined = vec![0.0; self.n];
        for (&i, w) in order.iter().zip(&self.weights) {
            for (r, x) in recombined.iter_mut().zip(&points[i]) {
                *r += w * x;
            }
        }
        let rate = (self.cc * (2.0 - self.cc)).sqrt() * self.mueff.sqrt();
        for ((p, new), old) in self.path.iter_mut().zip(&recombined).zip(&self.mean) {
            *p = (1.0 - self.cc) * *p + rate * (new - old) / self.sigma;
        }
        self.mean = recombined;
        self.archive_path();
        let wins: f64 = self
            .weights
            .iter()
            .zip(previous.iter().zip(&sorted))
            .map(|(w, (before, now))| if before > now { *w } else { 0.0 })
            .sum();
        self.success = (1.0 - CS) * self.success
            + (CS * (2.0 - CS)).sqrt() * self.mueff.sqrt() * (2.0 * wins - 1.0);
        self.sigma *= (phi(self.success) - 1.0 + Q_STAR).exp();
        self.previous = Some(sorted);
        self.generation += 1;
        let stalled = self.stagnation.stalled(costs);
        if self.sigma < 1e-12 || stalled {
            self.restarts += 1;
            self.stagnation.reset();
            self.start(self.lambda * 2, rng);
        }
    }

    fn mean(&self) -> Vec<f64> {
        self.mean.clone()
    }

    fn diagnostics(&self) -> Diagnostics {
        vec![
            ("sigma".into(), self.sigma),
            ("lambda".into(), self.lambda as f64),
            ("restarts".into(), self.restarts as f64),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::{RngCore, SeedableRng};

    fn mmes(n: usize) -> (Mmes, ChaCha8Rng) {
        let args = <Mmes as Strategy>::signature().parse("mmes").unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        (Mmes::create(&args, n, &mut rng).unwrap(), rng)
    }

    #[test]
    fn stagnation_needs_a_whole_window_without_improvement() {
        let mut s = Stagnation::new(3, 90);
        assert_eq!(s.window, 11);
        for g in 0..11 {
            assert!(!s.stalled(&[1.0 - g as f64 * 0.1]), "improving at {g}");
        }
        for g in 0..10 {
            assert!(!s.stalled(&[5.0]), "{g}");
        }
        assert!(s.stalled(&[5.0]));
        s.reset();
        assert!(!s.stalled(&[5.0]));
    }

    #[test]
    fn constants_match_the_spec_table() {
        for (n, lambda, m, t, gamma, iso) in [
            (4, 8, 4, 5, 0.99999, 0.0025),
            (8, 10, 6, 8, 0.979, 0.145),
            (12, 11, 8, 9, 0.952, 0.218),
            (20, 12, 10, 12, 0.878, 0.349),
        ] {
            let (s, _) = mmes(n);
            assert_eq!((s.lambda, s.m, s.t_min), (lambda, m, t), "n={n}");
            assert!((s.gamma - gamma).abs() < 1e-3, "n={n}: {}", s.gamma);
            assert!(((1.0 - s.gamma).sqrt() - iso).abs() < 1e-3, "n={n}");
        }
    }

    #[test]
    fn the_start_point_is_evaluated_first_then_mirrored_generations() {
        let (mut s, mut rng) = mmes(8);
        let start = s.ask(&mut rng);
        assert_eq!(start, vec![s.mean.clone()]);
        s.tell(&start, &[1.0], &mut rng);
        assert_eq!(s.previous, Some(vec![1.0; 10]));
        let points = s.ask(&mut rng);
        assert_eq!(points.len(), 10);
        for k in 0..5 {
            for ((a, b), m) in points[k].iter().zip(&points[5 + k]).zip(&s.mean) {
                assert!(((a + b) / 2.0 - m).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn the_archive_fills_then_replaces_the_closest_slot() {
        let (mut s, _) = mmes(4);
        for g in 0..4u64 {
            s.generation = g;
            s.path = vec![g as f64; 4];
            s.archive_path();
        }
        assert_eq!(s.archive[3], vec![3.0; 4]);
        // Stamps stay 0 during the fill, so every gap is 0: slot order[1] is replaced.
        s.generation = 4;
        s.path = vec![9.0; 4];
        s.archive_path();
        assert_eq!(s.order, vec![0, 2, 3, 1]);
        assert_eq!((s.stamps[1], s.archive[1][0]), (4, 9.0));
        // A gap above T replaces the oldest instead.
        s.generation = 20;
        s.stamps = vec![0, 18, 6, 12];
        s.order = vec![0, 2, 3, 1];
        s.archive_path();
        assert_eq!(s.order, vec![2, 3, 1, 0]);
    }

    #[test]
    fn noise_shrinks_sigma_until_a_restart_doubles_the_population() {
        let (mut s, mut rng) = mmes(8);
        let mut noise = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..400 {
            let points = s.ask(&mut rng);
            let costs: Vec<f64> = points
                .iter()
                .map(|_| (noise.next_u64() % 1000) as f64)
                .collect();
            s.tell(&points, &costs, &mut rng);
            if s.restarts > 0 {
                break;
            }
        }
        assert_eq!(s.restarts, 1);
        assert_eq!(s.lambda, 20);
        assert_eq!(s.sigma, 3.0);
    }

    #[test]
    fn small_dimensions_run_with_capped_ca() {
        for n in 1..=3 {
            let (mut s, mut rng) = mmes(n);
            assert_eq!(s.ca, MAX_CA);
            for _ in 0..5 {
                let points = s.ask(&mut rng);
                let costs: Vec<f64> = points.iter().map(|p| p.iter().sum()).collect();
                s.tell(&points, &costs, &mut rng);
            }
            assert!(s.mean.iter().all(|m| m.is_finite()));
        }
    }
}
