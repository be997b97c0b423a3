//! Adam, as PyTorch's (β = (0.9, 0.999), ε = 1e-8, bias-corrected), with its moments
//! held as plain tensors so checkpoints can save them; and global-norm gradient
//! clipping that skips a step whose gradient is not finite (§3.8).

use tch::{Kind, Tensor};

/// One Adam optimizer over a fixed list of tensors.
pub struct Adam {
    lr: f64,
    /// Steps taken.
    pub t: i64,
    /// First moments.
    pub m: Vec<Tensor>,
    /// Second moments.
    pub v: Vec<Tensor>,
}

const BETA1: f64 = 0.9;
const BETA2: f64 = 0.999;
const EPS: f64 = 1e-8;

impl Adam {
    /// An optimizer for tensors shaped like `like`.
    pub fn new<'a>(lr: f64, like: impl Iterator<Item = &'a Tensor>) -> Self {
        let (m, v) = like.map(|p| (p.zeros_like(), p.zeros_like())).unzip();
        Adam { lr, t: 0, m, v }
    }

    /// One step: `params[i] -= lr · m̂ / (√v̂ + ε)` with the given gradients.
    pub fn step(&mut self, params: &mut [&mut Tensor], grads: &[Tensor]) {
        let _guard = tch::no_grad_guard();
        self.t += 1;
        let bc1 = 1.0 - BETA1.powi(self.t as i32);
        let bc2 = 1.0 - BETA2.powi(self.t as i32);
        for ((p, g), (m, v)) in params
            .iter_mut()
            .zip(grads)
            .zip(self.m.iter_mut().zip(self.v.iter_mut()))
        {
            *m *= BETA1;
            *m += g * (1.0 - BETA1);
            *v *= BETA2;
            *v += g * g * (1.0 - BETA2);
            let denom = v.sqrt() / bc2.sqrt() + EPS;
            **p -= &*m / &denom * (self.lr / bc1);
        }
    }
}

/// The global L2 norm of `grads`.
pub fn global_norm(grads: &[Tensor]) -> f64 {
    let squares: Vec<Tensor> = grads.iter().map(|g| g.square().sum(Kind::Float)).collect();
    Tensor::stack(&squares, 0)
        .sum(Kind::Float)
        .sqrt()
        .double_value(&[])
}

/// Clips `grads` to global norm `max_norm` (PyTorch's `clip_grad_norm_`), or returns
/// `None` when the norm is not finite, so that the step is skipped.
pub fn clipped(grads: Vec<Tensor>, max_norm: f64) -> Option<Vec<Tensor>> {
    let norm = global_norm(&grads);
    if !norm.is_finite() {
        return None;
    }
    let coef = max_norm / (norm + 1e-6);
    Some(if coef < 1.0 {
        grads.into_iter().map(|g| g * coef).collect()
    } else {
        grads
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adam_minimises_a_quadratic_and_its_first_step_is_lr() {
        let mut x = Tensor::from_slice(&[3.0f32]);
        let mut adam = Adam::new(0.1, [&x].into_iter());
        let g = &x * 2.0;
        adam.step(&mut [&mut x], &[g]);
        assert!(
            (x.double_value(&[0]) - 2.9).abs() < 1e-6,
            "the first Adam step moves by lr"
        );
        for _ in 0..500 {
            let g = &x * 2.0;
            adam.step(&mut [&mut x], &[g]);
        }
        assert!(x.double_value(&[0]).abs() < 0.05);
    }

    #[test]
    fn clipping_scales_to_the_norm_and_refuses_non_finite_gradients() {
        let g = vec![Tensor::from_slice(&[3.0f32]), Tensor::from_slice(&[4.0f32])];
        let c = clipped(g, 1.0).unwrap();
        assert!((global_norm(&c) - 1.0).abs() < 1e-5);
        assert!(clipped(vec![Tensor::from_slice(&[f32::NAN])], 1.0).is_none());
    }
}
