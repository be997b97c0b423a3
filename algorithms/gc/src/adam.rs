//! Adam, as PyTorch's (β = (0.9, 0.999), ε = 1e-8, bias-corrected), with its moments
//! held as plain tensors so checkpoints can save them; and global-norm gradient
//! clipping that skips a step whose gradient is not finite (`docs/original/algorithms.md` §3.8).

use tch::Tensor;

/// Adam over one tensor.
pub struct Adam {
    lr: f64,
    /// Steps taken.
    pub t: i64,
    /// First moment.
    pub m: Tensor,
    /// Second moment.
    pub v: Tensor,
}

const BETA1: f64 = 0.9;
const BETA2: f64 = 0.999;
const EPS: f64 = 1e-8;

impl Adam {
    /// An optimizer for a tensor shaped like `like`.
    pub fn new(lr: f64, like: &Tensor) -> Self {
        Adam {
            lr,
            t: 0,
            m: like.zeros_like(),
            v: like.zeros_like(),
        }
    }

    /// One step: `param -= lr · m̂ / (√v̂ + ε)` with gradient `g`.
    pub fn step(&mut self, param: &mut Tensor, g: &Tensor) {
        let _guard = tch::no_grad_guard();
        *param -= self.update(g);
    }

    /// Advances the moments with gradient `g` and returns the step to subtract.
    pub fn update(&mut self, g: &Tensor) -> Tensor {
        let _guard = tch::no_grad_guard();
        self.t += 1;
        let bc1 = 1.0 - BETA1.powi(self.t as i32);
        let bc2 = 1.0 - BETA2.powi(self.t as i32);
        self.m *= BETA1;
        self.m += g * (1.0 - BETA1);
        self.v *= BETA2;
        self.v += g * g * (1.0 - BETA2);
        let denom = self.v.sqrt() / bc2.sqrt() + EPS;
        &self.m / &denom * (self.lr / bc1)
    }
}

/// Clips `grad` to L2 norm `max_norm` (PyTorch's `clip_grad_norm_` over all of a
/// network's parameters, which here are one tensor), or `None` when the norm is not
/// finite, so that the step is skipped.
pub fn clipped(grad: Tensor, max_norm: f64) -> Option<Tensor> {
    let norm = grad.norm().double_value(&[]);
    if !norm.is_finite() {
        return None;
    }
    let coef = max_norm / (norm + 1e-6);
    Some(if coef < 1.0 { grad * coef } else { grad })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adam_minimises_a_quadratic_and_its_first_step_is_lr() {
        let mut x = Tensor::from_slice(&[3.0f32]);
        let mut adam = Adam::new(0.1, &x);
        let g = &x * 2.0;
        adam.step(&mut x, &g);
        assert!(
            (x.double_value(&[0]) - 2.9).abs() < 1e-6,
            "the first Adam step moves by lr"
        );
        for _ in 0..500 {
            let g = &x * 2.0;
            adam.step(&mut x, &g);
        }
        assert!(x.double_value(&[0]).abs() < 0.05);
    }

    #[test]
    fn clipping_scales_to_the_norm_and_refuses_non_finite_gradients() {
        let c = clipped(Tensor::from_slice(&[3.0f32, 4.0]), 1.0).unwrap();
        assert!((c.norm().double_value(&[]) - 1.0).abs() < 1e-5);
        assert!(clipped(Tensor::from_slice(&[f32::NAN]), 1.0).is_none());
    }
}
