//! The networks: linear layers with PyTorch's default initialisation, the FCResNet
//! trunk (§3.10) and the feature encoder built from a domain's `FeatureSpec`s.

use opof_sdk::{bail, FeatureKind, FeatureSpec, Result};
use tch::{Kind, Tensor};

/// The trainable tensors of one network, in a fixed order, with their names.
#[derive(Default)]
pub struct Params {
    /// `(name, tensor)`, every tensor requiring grad.
    pub tensors: Vec<(String, Tensor)>,
}

impl Params {
    fn add(&mut self, name: String, tensor: Tensor) -> Tensor {
        let t = tensor.set_requires_grad(true);
        self.tensors.push((name, t.shallow_clone()));
        t
    }

    /// Turns gradient tracking of every tensor on or off.
    pub fn set_requires_grad(&mut self, on: bool) {
        for (_, t) in &mut self.tensors {
            let _ = t.set_requires_grad(on);
        }
    }

    /// Clears every gradient.
    pub fn zero_grad(&mut self) {
        for (_, t) in &mut self.tensors {
            t.zero_grad();
        }
    }
}

/// `y = x Wᵀ + b`, initialised as PyTorch's `nn.Linear`: weights and biases uniform
/// in ±1/√fan_in.
pub struct Linear {
    w: Tensor,
    b: Tensor,
}

impl Linear {
    /// A new layer registered in `params` under `name`.
    pub fn new(params: &mut Params, name: &str, fan_in: usize, fan_out: usize) -> Linear {
        let bound = 1.0 / (fan_in as f64).sqrt();
        let opts = (Kind::Float, tch::Device::Cpu);
        let w = Tensor::empty([fan_out as i64, fan_in as i64], opts).uniform_(-bound, bound);
        let b = Tensor::empty([fan_out as i64], opts).uniform_(-bound, bound);
        Linear {
            w: params.add(format!("{name}.weight"), w),
            b: params.add(format!("{name}.bias"), b),
        }
    }

    /// Applies the layer.
    pub fn forward(&self, x: &Tensor) -> Tensor {
        x.linear(&self.w, Some(&self.b))
    }
}

/// The exact GELU, `x·Φ(x)`, from elementary operations: libtorch's own `gelu` goes
/// through oneDNN, whose per-call set-up costs more than the arithmetic at these sizes.
fn gelu(x: &Tensor) -> Tensor {
    x * ((x * std::f64::consts::FRAC_1_SQRT_2).erf() + 1.0) * 0.5
}

/// The sizes of an FCResNet.
#[derive(Clone, Copy, Debug)]
pub struct Shape {
    /// Width of every hidden layer.
    pub latent: usize,
    /// Residual blocks.
    pub blocks: usize,
    /// Linear layers per block.
    pub block_size: usize,
}

/// The FCResNet of §3.10: a GELU input layer, `blocks` residual blocks of
/// `block_size` GELU linear layers, and a linear head.
pub struct FcResNet {
    pre: Linear,
    hidden: Vec<Linear>,
    block_size: usize,
    head: Linear,
}

impl FcResNet {
    /// A new network from `inputs` to `outputs`.
    pub fn new(
        params: &mut Params,
        name: &str,
        inputs: usize,
        outputs: usize,
        shape: Shape,
    ) -> Self {
        let pre = Linear::new(params, &format!("{name}.pre"), inputs, shape.latent);
        let hidden = (0..shape.blocks * shape.block_size)
            .map(|i| {
                Linear::new(
                    params,
                    &format!("{name}.hidden{i}"),
                    shape.latent,
                    shape.latent,
                )
            })
            .collect();
        let head = Linear::new(params, &format!("{name}.head"), shape.latent, outputs);
        FcResNet {
            pre,
            hidden,
            block_size: shape.block_size,
            head,
        }
    }

    /// Applies the network.
    pub fn forward(&self, e: &Tensor) -> Tensor {
        let mut h = gelu(&self.pre.forward(e));
        let mut skip = h.shallow_clone();
        for (i, layer) in self.hidden.iter().enumerate() {
            if i % self.block_size < self.block_size - 1 {
                h = gelu(&layer.forward(&h));
            } else {
                h = gelu(&(layer.forward(&h) + &skip));
                skip = h.shallow_clone();
            }
        }
        self.head.forward(&h)
    }
}

/// Encodes a batch of problems' features (flattened and concatenated, shape
/// `(B, Σ feature sizes)`) into one vector per problem: `Flat` features as they are,
/// each `Set { n, d }` through a shared per-item two-layer GELU MLP and a mean over
/// its items, so the encoding does not depend on the items' order.
pub struct Encoder {
    parts: Vec<Part>,
    width: usize,
}

enum Part {
    Flat {
        len: usize,
    },
    Set {
        n: usize,
        d: usize,
        first: Linear,
        second: Linear,
    },
}

impl Encoder {
    /// An encoder for `features`; sets are embedded in `set_width` values.
    pub fn new(
        params: &mut Params,
        name: &str,
        features: &[FeatureSpec],
        set_width: usize,
    ) -> Result<Self> {
        let mut width = 0;
        let mut parts = Vec::with_capacity(features.len());
        for (i, f) in features.iter().enumerate() {
            parts.push(match f.kind {
                FeatureKind::Flat { len } => {
                    width += len;
                    Part::Flat { len }
                }
                FeatureKind::Set { n, d } => {
                    width += set_width;
                    Part::Set {
                        n,
                        d,
                        first: Linear::new(params, &format!("{name}.set{i}.0"), d, set_width),
                        second: Linear::new(
                            params,
                            &format!("{name}.set{i}.1"),
                            set_width,
                            set_width,
                        ),
                    }
                }
                other => bail!(
                    "gc cannot encode the feature '{}' of kind {other:?}",
                    f.name
                ),
            });
        }
        Ok(Encoder { parts, width })
    }

    /// The length of an encoding.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Encodes `(B, Σ feature sizes)` into `(B, width)`.
    pub fn forward(&self, features: &Tensor) -> Tensor {
        let batch = features.size()[0];
        let mut offset = 0;
        let mut encoded = Vec::with_capacity(self.parts.len());
        for part in &self.parts {
            match part {
                Part::Flat { len } => {
                    encoded.push(features.narrow(1, offset, *len as i64));
                    offset += *len as i64;
                }
                Part::Set {
                    n,
                    d,
                    first,
                    second,
                } => {
                    let items = features
                        .narrow(1, offset, (n * d) as i64)
                        .view([batch, *n as i64, *d as i64]);
                    let h = gelu(&second.forward(&gelu(&first.forward(&items))));
                    encoded.push(h.mean_dim([1].as_slice(), false, Kind::Float));
                    offset += (n * d) as i64;
                }
            }
        }
        if encoded.len() == 1 {
            encoded.pop().expect("one part")
        } else {
            Tensor::cat(&encoded, 1)
        }
    }
}

/// The number of feature values of a problem, as [`Encoder::forward`] takes them.
pub fn feature_len(features: &[FeatureSpec]) -> usize {
    features
        .iter()
        .map(|f| f.kind.shape().iter().product::<usize>())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_init_follows_pytorch() {
        tch::manual_seed(0);
        let mut p = Params::default();
        let l = Linear::new(&mut p, "l", 100, 300);
        let bound = 0.1;
        assert!(l.w.abs().max().double_value(&[]) <= bound);
        assert!(l.w.abs().max().double_value(&[]) > 0.95 * bound);
        assert_eq!(p.tensors.len(), 2);
    }

    #[test]
    fn gelu_is_libtorchs_exact_gelu() {
        let x = Tensor::linspace(-6.0, 6.0, 101, (Kind::Float, tch::Device::Cpu));
        let diff = (gelu(&x) - x.gelu("none")).abs().max().double_value(&[]);
        assert!(diff < 1e-6, "{diff}");
    }

    #[test]
    fn set_encodings_ignore_item_order() {
        tch::manual_seed(0);
        let mut p = Params::default();
        let spec = [
            FeatureSpec {
                name: "x".into(),
                kind: FeatureKind::Flat { len: 2 },
            },
            FeatureSpec {
                name: "s".into(),
                kind: FeatureKind::Set { n: 3, d: 2 },
            },
        ];
        let enc = Encoder::new(&mut p, "e", &spec, 8).unwrap();
        assert_eq!((enc.width(), feature_len(&spec)), (10, 8));
        let a = Tensor::from_slice(&[9.0f32, 9.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).view([1, 8]);
        let b = Tensor::from_slice(&[9.0f32, 9.0, 5.0, 6.0, 1.0, 2.0, 3.0, 4.0]).view([1, 8]);
        let diff = (enc.forward(&a) - enc.forward(&b))
            .abs()
            .max()
            .double_value(&[]);
        assert!(diff < 1e-6);
        let out = FcResNet::new(
            &mut p,
            "n",
            10,
            3,
            Shape {
                latent: 16,
                blocks: 2,
                block_size: 2,
            },
        )
        .forward(&enc.forward(&a));
        assert_eq!(out.size(), vec![1, 3]);
    }
}

#[cfg(test)]
mod grad_toggle {
    use super::*;

    #[test]
    fn toggling_requires_grad_restores_it() {
        let mut p = Params::default();
        let l = Linear::new(&mut p, "l", 3, 2);
        p.set_requires_grad(false);
        assert!(!l.w.requires_grad());
        p.set_requires_grad(true);
        assert!(l.w.requires_grad(), "restored");
    }
}
