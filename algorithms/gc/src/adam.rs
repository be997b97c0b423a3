//! Adam, as PyTorch's (β = (0.9, 0.999), ε = 1e-8, bias-corrected), with its moments
//! held as plain tensors so checkpoints can save them; and global-norm gradient
//! clipping that skips a step whose gradient is not finite (`docs/original/algorithms.md` §3.6).
//!
//! A network's step runs as one loop over its parameters, gradients and moments in
//! place ([`Adam::step_params`]): libtorch would run it as a dozen passes over
//! tensors of millions of values, each allocating its result, and at the paper's width
//! those passes and the page faults of their allocations cost more than the network's
//! own matrix products. On a GPU ([`Adam::step_params_on_device`]) the same step is a
//! few of libtorch's fused operations over the flat gradient, with one transfer (the
//! gradient's norm) back to the host.

use tch::{Device, Kind, Tensor};

use crate::network::Params;

/// Adam over one tensor, or over one network's parameters laid out flat.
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

/// The elements of a contiguous `f32` tensor on the CPU.
///
/// # Safety
///
/// Nothing else may read or write the tensor's storage while the slice lives (no
/// libtorch operation on it, no other slice of it).
#[allow(clippy::mut_from_ref)]
unsafe fn elements(t: &Tensor) -> &mut [f32] {
    assert!(
        t.kind() == Kind::Float && t.device() == Device::Cpu && t.is_contiguous(),
        "Adam works on contiguous f32 CPU tensors"
    );
    // SAFETY: the tensor owns `numel` contiguous f32 values at `data_ptr` (checked
    // above), and the caller guarantees exclusive access for the slice's lifetime.
    unsafe { std::slice::from_raw_parts_mut(t.data_ptr() as *mut f32, t.numel()) }
}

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
        self.t += 1;
        let (bc1, bc2) = self.corrections();
        self.m *= BETA1;
        self.m += g * (1.0 - BETA1);
        self.v *= BETA2;
        self.v += g * g * (1.0 - BETA2);
        let denom = self.v.sqrt() / bc2.sqrt() + EPS;
        *param -= &self.m / &denom * (self.lr / bc1);
    }

    /// The bias corrections `1 − βᵗ` of the current step.
    fn corrections(&self) -> (f64, f64) {
        (
            1.0 - BETA1.powi(self.t as i32),
            1.0 - BETA2.powi(self.t as i32),
        )
    }

    /// One step of a network's parameters with their gradients `grads` (one per
    /// parameter tensor, in order; an undefined one is zero), the gradients first
    /// clipped to global L2 norm `max_norm` (PyTorch's `clip_grad_norm_`); the moments
    /// are laid out as [`Params::flat`]. A gradient whose norm is not finite changes
    /// nothing, and `false` is returned.
    pub fn step_params(&mut self, params: &mut Params, grads: &[Tensor], max_norm: f64) -> bool {
        let _guard = tch::no_grad_guard();
        assert_eq!(
            grads.len(),
            params.tensors().len(),
            "one gradient per parameter"
        );
        if self.m.device() != Device::Cpu {
            return self.step_params_on_device(params, grads, max_norm);
        }
        let grads: Vec<(usize, Tensor, Tensor)> = (params.tensors_with_offsets().zip(grads))
            .map(|((offset, t), g)| {
                let g = if g.defined() {
                    g.contiguous()
                } else {
                    Tensor::new()
                };
                (offset, t.shallow_clone(), g)
            })
            .collect();
        let mut squares = 0.0f64;
        for (_, _, g) in grads.iter().filter(|g| g.2.defined()) {
            // SAFETY: backward is over; only this loop touches the gradient.
            let g = unsafe { elements(g) };
            squares += g.iter().map(|&x| f64::from(x) * f64::from(x)).sum::<f64>();
        }
        let norm = squares.sqrt();
        if !norm.is_finite() {
            return false;
        }
        let coef = max_norm / (norm + 1e-6);
        let scale = if coef < 1.0 { coef as f32 } else { 1.0 };
        self.t += 1;
        let (bc1, bc2) = self.corrections();
        let (b1, b2) = (BETA1 as f32, BETA2 as f32);
        let (one_minus_b1, one_minus_b2) = ((1.0 - BETA1) as f32, (1.0 - BETA2) as f32);
        let (sqrt_bc2, eps, lr) = (bc2.sqrt() as f32, EPS as f32, (self.lr / bc1) as f32);
        // SAFETY: the moments are this optimizer's own tensors, distinct from every
        // parameter and gradient, and no libtorch operation runs on them meanwhile.
        let (m, v) = unsafe { (elements(&self.m), elements(&self.v)) };
        for (offset, param, grad) in &grads {
            // SAFETY: each parameter and its gradient are distinct tensors, used by
            // nothing else during the step.
            let p = unsafe { elements(param) };
            let range = *offset..*offset + p.len();
            let moments = m[range.clone()].iter_mut().zip(&mut v[range]);
            let update = |((p, (m, v)), g): ((&mut f32, (&mut f32, &mut f32)), f32)| {
                *m = *m * b1 + g * one_minus_b1;
                *v = *v * b2 + g * g * one_minus_b2;
                *p -= *m / (v.sqrt() / sqrt_bc2 + eps) * lr;
            };
            if grad.defined() {
                // SAFETY: as for the parameter.
                let g = unsafe { elements(grad) };
                let g = g.iter().map(|&g| g * scale);
                p.iter_mut().zip(moments).zip(g).for_each(update);
            } else {
                let zeros = std::iter::repeat(0.0);
                p.iter_mut().zip(moments).zip(zeros).for_each(update);
            }
        }
        true
    }

    /// [`step_params`](Self::step_params) as tensor operations, for parameters and
    /// moments on a device other than the CPU (where the loop above cannot reach
    /// them); on the CPU it gives the same step to float rounding.
    pub fn step_params_on_device(
        &mut self,
        params: &mut Params,
        grads: &[Tensor],
        max_norm: f64,
    ) -> bool {
        let _guard = tch::no_grad_guard();
        let flat: Vec<Tensor> = (params.tensors().iter().zip(grads))
            .map(|(t, g)| match g.defined() {
                true => g.reshape([-1]),
                false => t.zeros_like().reshape([-1]),
            })
            .collect();
        let g = Tensor::cat(&flat, 0);
        let norm = g.norm().double_value(&[]);
        if !norm.is_finite() {
            return false;
        }
        let coef = max_norm / (norm + 1e-6);
        let g = if coef < 1.0 { g * coef } else { g };
        self.t += 1;
        let (bc1, bc2) = self.corrections();
        self.m *= BETA1;
        self.m += &g * (1.0 - BETA1);
        self.v *= BETA2;
        self.v += &g * &g * (1.0 - BETA2);
        let update = &self.m / (self.v.sqrt() / bc2.sqrt() + EPS) * (self.lr / bc1);
        for (offset, t) in params.tensors_with_offsets() {
            let mut t = t.shallow_clone();
            let part = update.narrow(0, offset as i64, t.numel() as i64);
            t -= part.view(t.size().as_slice());
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::{FcResNet, Shape};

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

    /// A small network and its gradients of `scale` times a sum's.
    fn network(scale: f64) -> (Params, Vec<Tensor>) {
        let _rng = crate::rng::seeded(3);
        let mut p = Params::default();
        let shape = Shape {
            latent: 8,
            blocks: 1,
            block_size: 2,
        };
        let net = FcResNet::new(&mut p, 3, 2, shape);
        p.finish();
        let x = Tensor::ones([5, 3], (Kind::Float, Device::Cpu));
        let loss = net.forward(&p, &x).sum(Kind::Float) * scale;
        let grads = Tensor::run_backward(&[loss], p.tensors(), false, false);
        (p, grads)
    }

    #[test]
    fn the_network_step_is_the_tensor_formula_with_clipping() {
        for (scale, max_norm) in [(1.0, 1e6), (1000.0, 1.0)] {
            let (mut fused, grads) = network(scale);
            let mut adam = Adam::new(1e-3, &fused.flat());
            let mut tensor_adam = Adam::new(1e-3, &fused.flat());
            // The formula as tensor operations: clip the flat gradient, then step.
            let mut expected = fused.flat();
            let flat: Vec<Tensor> = grads.iter().map(|g| g.contiguous().view([-1])).collect();
            let grad = Tensor::cat(&flat, 0);
            let norm = grad.norm().double_value(&[]);
            let grad = grad * (max_norm / (norm + 1e-6)).min(1.0);
            for _ in 0..3 {
                assert!(adam.step_params(&mut fused, &grads, max_norm));
                tensor_adam.step(&mut expected, &grad);
            }
            let diff = (fused.flat() - &expected).abs().max().double_value(&[]);
            assert!(diff < 1e-6, "scale {scale}: {diff}");
            let moments = (&adam.v - &tensor_adam.v).abs().max().double_value(&[]);
            assert!(moments < 1e-6, "{moments}");
        }
    }

    #[test]
    fn the_device_form_takes_the_loops_step() {
        for (scale, max_norm) in [(1.0, 1e6), (1000.0, 1.0)] {
            let (mut looped, grads) = network(scale);
            let (mut tensors, _) = network(scale);
            let mut a = Adam::new(1e-3, &looped.flat());
            let mut b = Adam::new(1e-3, &tensors.flat());
            for _ in 0..3 {
                assert!(a.step_params(&mut looped, &grads, max_norm));
                assert!(b.step_params_on_device(&mut tensors, &grads, max_norm));
            }
            let diff = (looped.flat() - tensors.flat())
                .abs()
                .max()
                .double_value(&[]);
            assert!(diff < 1e-6, "scale {scale}: {diff}");
            assert_eq!(a.t, b.t);
        }
        let (mut p, grads) = network(f64::NAN);
        let before = p.flat();
        assert!(!Adam::new(1e-3, &before).step_params_on_device(&mut p, &grads, 1.0));
        assert!(before.equal(&p.flat()));
    }

    #[test]
    fn a_gradient_that_is_not_finite_changes_nothing() {
        let (mut p, grads) = network(f64::NAN);
        let before = p.flat();
        let mut adam = Adam::new(1e-3, &before);
        assert!(!adam.step_params(&mut p, &grads, 1.0));
        assert_eq!(adam.t, 0);
        assert!(before.equal(&p.flat()));
    }
}
