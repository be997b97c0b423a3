//! Reparameterized samplers and entropies of the Beta, Dirichlet and Power Spherical
//! distributions (`docs/original/algorithms.md` §2.4): samples carry gradients to their
//! parameters, so the generator learns through the critic.
//!
//! libtorch's `_sample_dirichlet` has no autograd derivative. As PyTorch's `Dirichlet`
//! does, the sample is drawn without gradient and the gradient is attached through
//! `_dirichlet_grad`: `∂L/∂α_i = D_i · (g_i − Σ_j x_j g_j)` with `D = _dirichlet_grad(x,
//! α, Σα)`. Here that backward is carried by a surrogate whose value is zero and
//! whose gradient is exactly that.

use tch::{Kind, Tensor};

/// `ε₁` of the Power Spherical sampler.
const EPS: f64 = 1e-7;

/// A Dirichlet sample over the last axis of `alpha` (concentrations > 0), with
/// PyTorch's reparameterized gradient.
pub fn dirichlet_rsample(alpha: &Tensor) -> Tensor {
    let fixed = alpha.detach();
    let x = fixed.internal_sample_dirichlet();
    if !alpha.requires_grad() {
        return x;
    }
    let total = fixed
        .sum_dim_intlist(-1, true, Kind::Float)
        .expand_as(&fixed);
    let d = Tensor::internal_dirichlet_grad(&x, &fixed, &total);
    // Zero in value; its gradient w.r.t. α_k is D_k δ_ik − x_i D_k.
    let s = d * (alpha - &fixed);
    &x + &s - &x * s.sum_dim_intlist(-1, true, Kind::Float)
}

/// Entropy of Dirichlet(α) over the last axis.
pub fn dirichlet_entropy(alpha: &Tensor) -> Tensor {
    let k = *alpha.size().last().expect("a concentration axis") as f64;
    let a0 = alpha.sum_dim_intlist(-1, false, Kind::Float);
    alpha.lgamma().sum_dim_intlist(-1, false, Kind::Float) - a0.lgamma() + (&a0 - k) * a0.digamma()
        - ((alpha - 1.0) * alpha.digamma()).sum_dim_intlist(-1, false, Kind::Float)
}

/// A Beta(a, b) sample (the first component of a Dirichlet([a, b]) sample).
pub fn beta_rsample(a: &Tensor, b: &Tensor) -> Tensor {
    dirichlet_rsample(&Tensor::stack(&[a, b], -1)).select(-1, 0)
}

/// Entropy of Beta(a, b).
pub fn beta_entropy(a: &Tensor, b: &Tensor) -> Tensor {
    let ab = a + b;
    a.lgamma() + b.lgamma() - ab.lgamma() - (a - 1.0) * a.digamma() - (b - 1.0) * b.digamma()
        + (&ab - 2.0) * ab.digamma()
}

/// A Power Spherical(μ, κ) sample on the unit sphere of the last axis of `mu` (unit
/// vectors, shape `(.., d)`; `kappa` of shape `(..)`), reparameterized in both.
pub fn power_spherical_rsample(mu: &Tensor, kappa: &Tensor) -> Tensor {
    let d = *mu.size().last().expect("a direction axis");
    let half = (d - 1) as f64 / 2.0;
    let alpha = kappa + half;
    let beta = alpha.zeros_like() + half;
    let t = beta_rsample(&alpha, &beta) * 2.0 - 1.0;
    let t = t.unsqueeze(-1);
    let mut shape = mu.size();
    *shape.last_mut().expect("a direction axis") = d - 1;
    let e = Tensor::randn(shape.as_slice(), (Kind::Float, mu.device()));
    let v = &e / (e.norm_scalaropt_dim(2.0, [-1].as_slice(), true) + EPS);
    let radial = (-(&t * &t) + 1.0).clamp_min(EPS).sqrt();
    let y = Tensor::cat(&[&t, &(v * radial)], -1);
    let e1 = mu.zeros_like();
    let _ = e1.narrow(-1, 0, 1).fill_(1.0);
    let u = &e1 - mu;
    let u = &u / (u.norm_scalaropt_dim(2.0, [-1].as_slice(), true) + EPS);
    &y - (&y * &u).sum_dim_intlist(-1, true, Kind::Float) * 2.0 * &u
}

/// Entropy of Power Spherical(·, κ) on the sphere in `R^d`.
pub fn power_spherical_entropy(kappa: &Tensor, d: i64) -> Tensor {
    let beta = (d - 1) as f64 / 2.0;
    let alpha = kappa + beta;
    let ln2 = std::f64::consts::LN_2;
    (&alpha + beta) * ln2 + beta * std::f64::consts::PI.ln() + alpha.lgamma()
        - (&alpha + beta).lgamma()
        - kappa * (alpha.digamma() - (&alpha + beta).digamma() + ln2)
}

/// `H_PS(d, κ = 100)`, the target entropy of a `Sphere` of dimension `d`.
pub fn sphere_target_entropy(d: i64) -> f64 {
    power_spherical_entropy(&Tensor::from_slice(&[100.0f32]), d).double_value(&[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scalar(v: f32) -> Tensor {
        Tensor::from_slice(&[v])
    }

    #[test]
    fn entropies_match_known_values() {
        let h = beta_entropy(&scalar(2.0), &scalar(3.0)).double_value(&[0]);
        assert!((h + 0.234907).abs() < 1e-5, "{h}");
        // Dirichlet([1, 1, 1]) is uniform on the 2-simplex of area 1/2: entropy ln(1/2).
        let h = dirichlet_entropy(&Tensor::from_slice(&[1.0f32, 1.0, 1.0])).double_value(&[]);
        assert!((h - 0.5f64.ln()).abs() < 1e-5, "{h}");
        for (d, expected) in [
            (2, -0.5396),
            (3, -1.0940),
            (4, -1.6630),
            (8, -4.0802),
            (32, -22.6721),
        ] {
            let h = sphere_target_entropy(d);
            assert!((h - expected).abs() < 2e-4, "d={d}: {h} vs {expected}");
        }
    }

    #[test]
    fn samples_lie_in_their_spaces() {
        let _rng = crate::rng::seeded(1);
        let alpha = Tensor::from_slice(&[1e-6f32, 0.3, 5.0, 100.0])
            .view([1, 4])
            .repeat([500, 1]);
        let x = dirichlet_rsample(&alpha);
        let sums = x.sum_dim_intlist(-1, false, Kind::Float);
        assert!((sums - 1.0).abs().max().double_value(&[]) < 1e-5);
        assert!(x.min().double_value(&[]) >= 0.0);
        let b = beta_rsample(
            &(Tensor::ones([500], (Kind::Float, tch::Device::Cpu)) * 1e-6),
            &scalar(1e-6).repeat([500]),
        );
        assert!(
            b.min().double_value(&[]) > 0.0 && b.max().double_value(&[]) < 1.0,
            "clamped away from 0 and 1"
        );
        let mu = Tensor::from_slice(&[0.0f32, 0.6, 0.8])
            .view([1, 3])
            .repeat([500, 1]);
        let s = power_spherical_rsample(
            &mu,
            &(Tensor::ones([500], (Kind::Float, tch::Device::Cpu)) * 50.0),
        );
        let norms = s.norm_scalaropt_dim(2.0, [-1].as_slice(), false);
        assert!((norms - 1.0).abs().max().double_value(&[]) < 1e-5);
        // Concentrated around μ.
        assert!(
            (s * &mu)
                .sum_dim_intlist(-1, false, Kind::Float)
                .mean(Kind::Float)
                .double_value(&[])
                > 0.9
        );
    }

    /// The gradient of E[f(x)] for x ~ Beta(a, b), f(x) = x, is ∂(a/(a+b)); Monte-Carlo
    /// means of sample gradients must match the exact gradients.
    #[test]
    fn sample_gradients_match_exact_gradients() {
        let _rng = crate::rng::seeded(2);
        let n = 200_000;
        let a = Tensor::from_slice(&[2.0f32]).set_requires_grad(true);
        let b = Tensor::from_slice(&[3.0f32]).set_requires_grad(true);
        let x = beta_rsample(&a.expand([n], false), &b.expand([n], false));
        x.mean(Kind::Float).backward();
        let (ga, gb) = (a.grad().double_value(&[0]), b.grad().double_value(&[0]));
        // d/da a/(a+b) = b/(a+b)² = 0.12; d/db = −a/(a+b)² = −0.08.
        assert!((ga - 0.12).abs() < 0.004, "{ga}");
        assert!((gb + 0.08).abs() < 0.004, "{gb}");

        // E[x₀²] under Dirichlet(α): α₀(α₀+1)/(s(s+1)), s = Σα.
        let alpha = Tensor::from_slice(&[1.0f32, 2.0, 3.0]).set_requires_grad(true);
        let x = dirichlet_rsample(&alpha.view([1, 3]).expand([n, 3], false));
        x.select(-1, 0).square().mean(Kind::Float).backward();
        let g: Vec<f64> = (0..3).map(|i| alpha.grad().double_value(&[i])).collect();
        // s = 6: f = a0(a0+1)/42; df/da0 = (2a0+1)/42 − f·13/42; df/da_k = −f·13/42.
        let f = 2.0 / 42.0;
        let expected = [
            3.0 / 42.0 - f * 13.0 / 42.0,
            -f * 13.0 / 42.0,
            -f * 13.0 / 42.0,
        ];
        for (got, want) in g.iter().zip(expected) {
            assert!((got - want).abs() < 0.002, "{g:?} vs {expected:?}");
        }
    }

    #[test]
    fn power_spherical_gradients_reach_kappa() {
        let _rng = crate::rng::seeded(3);
        let n = 50_000;
        let kappa = Tensor::from_slice(&[5.0f32]).set_requires_grad(true);
        let mu = Tensor::from_slice(&[1.0f32, 0.0])
            .view([1, 2])
            .expand([n, 2], false);
        let x = power_spherical_rsample(&mu, &kappa.expand([n], false));
        // E[μᵀx] = E[t] = 2·α/(α+β) − 1 with α = κ + 1/2, β = 1/2: d/dκ = 2β/(α+β)².
        x.select(-1, 0).mean(Kind::Float).backward();
        let g = kappa.grad().double_value(&[0]);
        let expected = 2.0 * 0.5 / (6.0f64 * 6.0);
        assert!((g - expected).abs() < 0.003, "{g} vs {expected}");
    }
}
