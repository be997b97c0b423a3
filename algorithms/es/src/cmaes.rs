//! `cmaes[sigma=0.3, ...]`: (μ/μ_w, λ)-CMA-ES (Hansen) with IPOP restarts, per the
//! `docs/original/algorithms.md` §5.3, on the unit-cube encoding.
//!
//! The first run starts at the cube's centre; each restart doubles λ and starts at a
//! uniform point. A point outside the cube is evaluated clipped, and its cost is
//! raised by `penalty · ‖x − clip(x)‖²`, which pulls the distribution back inside.
//! Restart on Hansen's criteria: the step size (times the largest axis) below `1e-12`,
//! the covariance's condition number above `1e14`, or the costs flat (TolFun: the
//! range of the recent generations' best costs and of the last generation below
//! `1e-12`; noisy objectives never trigger it). The reported mean is that of the
//! restart whose last generation had the lowest average cost, so a fresh restart
//! does not replace a converged one.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use opof_sdk::{bail, Args, Diagnostics, Result, Signature, Value};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::algorithm::{
    default_lambda, initial_sigma, ranking, uniform, weights, Report, Strategy,
};

/// CMA-ES state: the distribution, its paths and the restart bookkeeping.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CmaEs {
    n: usize,
    sigma0: f64,
    penalty: f64,
    max_restarts: u32,
    restarts: u32,
    lambda: usize,
    constants: Constants,
    mean: DVector<f64>,
    sigma: f64,
    ps: DVector<f64>,
    pc: DVector<f64>,
    c: DMatrix<f64>,
    /// Eigenvectors of `c`.
    b: DMatrix<f64>,
    /// Square roots of the eigenvalues of `c`.
    d: DVector<f64>,
    generation: u64,
    eigen_generation: u64,
    /// Best cost of each recent generation, oldest first (TolFun's window).
    recent_best: std::collections::VecDeque<f64>,
    /// The last generation's average cost in this restart.
    last_average: Option<f64>,
    /// The final mean of the best finished restart and its last average cost.
    best_restart: Option<(Vec<f64>, f64)>,
}

/// The strategy parameters that follow from `n` and λ.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Constants {
    weights: Vec<f64>,
    mueff: f64,
    cs: f64,
    ds: f64,
    cc: f64,
    c1: f64,
    cmu: f64,
    chi_n: f64,
    eigen_every: u64,
}

impl Constants {
    fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let (weights, mueff) = weights(lambda);
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let ds = 1.0 + 2.0 * (((mueff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let c1 = 2.0 / ((nf + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0).powi(2) + mueff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let eigen_every = ((1.0 / (10.0 * nf * (c1 + cmu))).floor() as u64).max(1);
        Constants {
            weights,
            mueff,
            cs,
            ds,
            cc,
            c1,
            cmu,
            chi_n,
            eigen_every,
        }
    }
}

impl CmaEs {
    /// A fresh run of population `lambda` from `mean`.
    fn start(&mut self, lambda: usize, mean: DVector<f64>) {
        let n = self.n;
        self.lambda = lambda;
        self.constants = Constants::new(n, lambda);
        self.mean = mean;
        self.sigma = self.sigma0;
        self.ps = DVector::zeros(n);
        self.pc = DVector::zeros(n);
        self.c = DMatrix::identity(n, n);
        self.b = DMatrix::identity(n, n);
        self.d = DVector::from_element(n, 1.0);
        self.generation = 0;
        self.eigen_generation = 0;
        self.recent_best.clear();
        self.last_average = None;
    }

    /// TolFun over `10 + ⌈30n/λ⌉` generations, after recording `costs`.
    fn flat(&mut self, costs: &[f64]) -> bool {
        let window = 10 + (30 * self.n).div_ceil(self.lambda);
        let best = costs.iter().copied().fold(f64::INFINITY, f64::min);
        self.recent_best.push_back(best);
        if self.recent_best.len() > window {
            self.recent_best.pop_front();
        }
        let values = self.recent_best.iter().chain(costs);
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        self.recent_best.len() == window && hi - lo < 1e-12
    }

    fn decompose(&mut self) {
        // Keep C exactly symmetric against rounding before decomposing it.
        self.c = (&self.c + self.c.transpose()) * 0.5;
        let eigen = SymmetricEigen::new(self.c.clone());
        self.b = eigen.eigenvectors;
        self.d = eigen.eigenvalues.map(|v| v.max(1e-300).sqrt());
        self.eigen_generation = self.generation;
    }

    fn should_restart(&self, flat: bool) -> bool {
        let max_axis = self.c.diagonal().max().sqrt();
        let condition = (self.d.max() / self.d.min()).powi(2);
        flat || self.sigma * max_axis < 1e-12
            || !condition.is_finite()
            || condition > 1e14
            || !self.sigma.is_finite()
    }
}

impl Strategy for CmaEs {
    fn signature() -> Signature {
        Signature::new(
            "cmaes",
            "CMA-ES with IPOP restarts on the unit-cube encoding (unconditional)",
        )
        .optional("sigma", Value::Float(0.3), "initial step size on [0, 1]^n")
        .optional(
            "lambda",
            Value::Int(0),
            "initial population; 0 is the default 4 + ⌊3 ln n⌋",
        )
        .optional(
            "penalty",
            Value::Float(1.0),
            "cost added per squared distance outside the cube",
        )
        .optional(
            "restarts",
            Value::Int(9),
            "IPOP restarts at most, each doubling the population",
        )
    }

    const DEFAULT_REPORT: Report = Report::Mean;
    const DEFAULT_CRN: bool = true;

    fn create(args: &Args, n: usize, _rng: &mut ChaCha8Rng) -> Result<Self> {
        let sigma0 = initial_sigma(args)?;
        let lambda: usize = args.get("lambda")?;
        let penalty: f64 = args.get("penalty")?;
        let max_restarts: u32 = args.get("restarts")?;
        if penalty < 0.0 {
            bail!("penalty must be at least 0, got {penalty}");
        }
        if lambda == 1 {
            bail!("lambda must be at least 2 (or 0 for the default)");
        }
        let lambda = if lambda == 0 {
            default_lambda(n)
        } else {
            lambda
        };
        let mut es = CmaEs {
            n,
            sigma0,
            penalty,
            max_restarts,
            restarts: 0,
            lambda,
            constants: Constants::new(n, lambda),
            mean: DVector::zeros(n),
            sigma: sigma0,
            ps: DVector::zeros(n),
            pc: DVector::zeros(n),
            c: DMatrix::identity(n, n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            generation: 0,
            eigen_generation: 0,
            recent_best: Default::default(),
            last_average: None,
            best_restart: None,
        };
        es.start(lambda, DVector::from_element(n, 0.5));
        Ok(es)
    }

    fn start_at(&mut self, mean: Vec<f64>) {
        self.mean = DVector::from_vec(mean);
    }

    fn ask(&mut self, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        let bd = &self.b * DMatrix::from_diagonal(&self.d);
        (0..self.lambda)
            .map(|_| {
                let z = DVector::from_fn(self.n, |_, _| StandardNormal.sample(rng));
                let x = &self.mean + (&bd * z) * self.sigma;
                x.iter().copied().collect()
            })
            .collect()
    }

    fn tell(&mut self, points: &[Vec<f64>], costs: &[f64], rng: &mut ChaCha8Rng) {
        let k = self.constants.clone();
        let n = self.n as f64;
        let order = ranking(costs);
        let ys: Vec<DVector<f64>> = order[..k.weights.len()]
            .iter()
            .map(|&i| (DVector::from_column_slice(&points[i]) - &self.mean) / self.sigma)
            .collect();
        let y_w = ys
            .iter()
            .zip(&k.weights)
            .fold(DVector::zeros(self.n), |acc, (y, w)| acc + y * *w);
        self.mean += &y_w * self.sigma;
        // C^{-1/2} ⟨y⟩ = B D⁻¹ Bᵀ ⟨y⟩.
        let inv_sqrt_y = &self.b * (self.b.transpose() * &y_w).component_div(&self.d);
        self.ps = &self.ps * (1.0 - k.cs) + inv_sqrt_y * (k.cs * (2.0 - k.cs) * k.mueff).sqrt();
        self.sigma *= ((k.cs / k.ds) * (self.ps.norm() / k.chi_n - 1.0)).exp();
        let decay = 1.0 - (1.0 - k.cs).powi(2 * (self.generation as i32 + 1));
        let h_sigma = if self.ps.norm() / decay.sqrt() < (1.4 + 2.0 / (n + 1.0)) * k.chi_n {
            1.0
        } else {
            0.0
        };
        self.pc =
            &self.pc * (1.0 - k.cc) + &y_w * (h_sigma * (k.cc * (2.0 - k.cc) * k.mueff).sqrt());
        let rank_mu = ys
            .iter()
            .zip(&k.weights)
            .fold(DMatrix::zeros(self.n, self.n), |acc, (y, w)| {
                acc + y * y.transpose() * *w
            });
        let keep = 1.0 - k.c1 - k.cmu + (1.0 - h_sigma) * k.c1 * k.cc * (2.0 - k.cc);
        self.c = &self.c * keep + &self.pc * self.pc.transpose() * k.c1 + rank_mu * k.cmu;
        self.generation += 1;
        if self.generation - self.eigen_generation >= k.eigen_every {
            self.decompose();
        }
        let average = costs.iter().sum::<f64>() / costs.len() as f64;
        self.last_average = Some(average);
        let flat = self.flat(costs);
        if self.should_restart(flat) && self.restarts < self.max_restarts {
            if self.best_restart.as_ref().is_none_or(|(_, a)| average < *a) {
                self.best_restart = Some((self.mean.iter().copied().collect(), average));
            }
            self.restarts += 1;
            let mean = DVector::from_vec(uniform(self.n, rng));
            self.start(self.lambda * 2, mean);
        }
    }

    fn mean(&self) -> Vec<f64> {
        match (&self.best_restart, self.last_average) {
            (Some((mean, best)), current) if current.is_none_or(|c| *best < c) => mean.clone(),
            _ => self.mean.iter().copied().collect(),
        }
    }

    fn penalty(&self, point: &[f64]) -> f64 {
        let outside: f64 = point.iter().map(|x| (x - x.clamp(0.0, 1.0)).powi(2)).sum();
        self.penalty * outside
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
    use rand_chacha::rand_core::SeedableRng;

    fn es(spec: &str, n: usize) -> CmaEs {
        let sig = <CmaEs as Strategy>::signature();
        let args = sig.parse(spec).unwrap();
        CmaEs::create(&args, n, &mut ChaCha8Rng::seed_from_u64(0)).unwrap()
    }

    #[test]
    fn constants_follow_hansen_for_n_10() {
        let k = Constants::new(10, default_lambda(10));
        assert_eq!(default_lambda(10), 10);
        assert!((k.cs - (k.mueff + 2.0) / (15.0 + k.mueff)).abs() < 1e-15);
        assert!((k.chi_n - 3.0847).abs() < 1e-3, "{}", k.chi_n);
        assert!(k.c1 + k.cmu < 1.0);
    }

    #[test]
    fn it_minimises_a_rotated_ellipsoid_without_noise() {
        let mut s = es("cmaes", 6);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let target = [0.2, 0.7, 0.4, 0.9, 0.1, 0.5];
        let cost = |x: &[f64]| -> f64 {
            x.iter()
                .zip(&target)
                .enumerate()
                .map(|(i, (a, t))| 10f64.powi(i as i32 % 3) * (a - t).powi(2))
                .sum::<f64>()
                + (x[0] - target[0]) * (x[1] - target[1])
        };
        for _ in 0..300 {
            let points = s.ask(&mut rng);
            let costs: Vec<f64> = points.iter().map(|p| cost(p)).collect();
            s.tell(&points, &costs, &mut rng);
        }
        let m = s.mean();
        assert!(cost(&m) < 1e-8, "mean {m:?}, cost {}", cost(&m));
    }

    #[test]
    fn a_collapsed_step_size_restarts_with_twice_the_population() {
        let mut s = es("cmaes[lambda=6]", 3);
        s.sigma = 1e-14;
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let points = s.ask(&mut rng);
        s.tell(&points, &[1.0; 6], &mut rng);
        assert_eq!((s.lambda, s.restarts), (12, 1));
        assert_eq!(s.sigma, 0.3);
        assert_eq!(s.ask(&mut rng).len(), 12);
        // Until the new restart has a generation, the old restart's mean is reported.
        assert_eq!(s.mean(), s.best_restart.clone().unwrap().0);
    }

    #[test]
    fn flat_costs_restart_but_noisy_ones_do_not() {
        let mut s = es("cmaes[lambda=10]", 3);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for g in 0..40 {
            let points = s.ask(&mut rng);
            let costs: Vec<f64> = (0..10).map(|i| ((g * 10 + i) % 7) as f64).collect();
            s.tell(&points, &costs, &mut rng);
        }
        assert_eq!(s.restarts, 0);
        for _ in 0..19 {
            let points = s.ask(&mut rng);
            s.tell(&points, &[1.0; 10], &mut rng);
        }
        assert_eq!(s.restarts, 1, "19 flat generations fill the window of 19");
    }

    #[test]
    fn points_outside_the_cube_pay_a_penalty() {
        let s = es("cmaes[penalty=2]", 2);
        assert_eq!(s.penalty(&[0.5, 0.5]), 0.0);
        assert!((s.penalty(&[1.5, -0.5]) - 2.0 * 0.5).abs() < 1e-12);
    }
}
