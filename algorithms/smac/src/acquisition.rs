//! SMAC3's log-scaled cost encoding and its expected improvement on it
//! (`docs/original/algorithms.md` §4).

/// Log-scales raw costs: shift below the minimum by its distance to the 5th
/// percentile, then `ln((y − y_min′)/(y_max − y_min′))`, so every value is `≤ 0`.
pub fn log_scaled(costs: &[f64]) -> Vec<f64> {
    if costs.is_empty() {
        return vec![];
    }
    let mut sorted = costs.to_vec();
    sorted.sort_by(f64::total_cmp);
    let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
    let p5 = percentile(&sorted, 5.0);
    let mut shifted_min = min - (p5 - min) - 1e-10;
    if shifted_min == max {
        shifted_min *= 1.0 - 1e-10;
    }
    costs
        .iter()
        .map(|y| ((y - shifted_min) / (max - shifted_min)).ln())
        .collect()
}

/// NumPy's default (linear) percentile of sorted values.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    let rank = q / 100.0 * (sorted.len() - 1) as f64;
    let (lo, hi) = (rank.floor() as usize, rank.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (rank - lo as f64)
}

/// The standard normal CDF.
pub fn phi(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// Expected improvement of `exp(Y)`, `Y ~ N(mean, var)`, below `exp(eta)`:
/// `e^η Φ(v) − e^{μ+σ²/2} Φ(v − σ)` with `v = (η − μ)/σ`; 0 where `σ = 0`.
pub fn log_ei(mean: f64, var: f64, eta: f64) -> f64 {
    let sigma = var.sqrt();
    if sigma == 0.0 || !sigma.is_finite() {
        return 0.0;
    }
    let v = (eta - mean) / sigma;
    let ei = eta.exp() * phi(v) - (mean + var / 2.0).exp() * phi(v - sigma);
    ei.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_scaling_matches_a_worked_example() {
        // min 1, max 5, p5 = 1 + 0.05·4·(2 − 1)... with five values p5 is at rank 0.2.
        let costs = [3.0, 1.0, 2.0, 5.0, 4.0];
        let p5 = 1.0 + 0.2 * (2.0 - 1.0);
        let shifted = 1.0 - (p5 - 1.0) - 1e-10;
        let got = log_scaled(&costs);
        for (g, c) in got.iter().zip(costs) {
            assert!((g - ((c - shifted) / (5.0 - shifted)).ln()).abs() < 1e-12);
        }
        assert!(got.iter().all(|v| *v <= 0.0));
        assert_eq!(log_scaled(&[2.0, 2.0]), vec![0.0, 0.0]);
        // Negative costs (OPOF's are −objective) are fine.
        assert!(log_scaled(&[-0.9, -0.5]).iter().all(|v| v.is_finite()));
    }

    #[test]
    fn expected_improvement_by_quadrature() {
        let (mean, var, eta) = (-1.0f64, 0.25f64, -1.2f64);
        // ∫ max(e^η − e^y, 0) N(y; μ, σ²) dy by the midpoint rule.
        let sigma = var.sqrt();
        let (lo, hi, steps) = (mean - 10.0 * sigma, eta, 200_000);
        let h = (hi - lo) / steps as f64;
        let integral: f64 = (0..steps)
            .map(|i| {
                let y = lo + (i as f64 + 0.5) * h;
                let density = (-(y - mean).powi(2) / (2.0 * var)).exp()
                    / (sigma * (2.0 * std::f64::consts::PI).sqrt());
                (eta.exp() - y.exp()) * density * h
            })
            .sum();
        assert!((log_ei(mean, var, eta) - integral).abs() < 1e-7);
        assert_eq!(log_ei(mean, 0.0, eta), 0.0);
        assert!((phi(0.0) - 0.5).abs() < 1e-15);
        assert!((phi(1.959963984540054) - 0.975).abs() < 1e-12);
    }
}
