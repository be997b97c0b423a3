//! The networks: linear layers with PyTorch's default initialisation, the FCResNet
//! trunk (`docs/original/algorithms.md` §3.7) and the feature encoder built from a
//! domain's `FeatureSpec`s.

use opof_sdk::{bail, FeatureKind, FeatureSpec, Result};
use std::ops::Range;
use tch::{Kind, Tensor};

/// The trainable parameters of one network: one leaf tensor per weight and bias, and
/// a flat view of them all for the optimizer. Gradients, norms and Adam updates are
/// computed on the concatenated gradient (one operation each instead of one per
/// layer, which matters at small widths where libtorch's per-operation cost dominates)
/// and the update is scattered back to the layers.
#[derive(Default)]
pub struct Params {
    tensors: Vec<Tensor>,
    layout: Vec<Segment>,
    len: i64,
}

#[derive(Clone)]
struct Segment {
    offset: i64,
    shape: Vec<i64>,
    bound: f64,
}

/// The index of one parameter tensor in a [`Params`].
#[derive(Clone, Copy, Debug)]
pub struct ParamId(usize);

impl Params {
    /// Declares a tensor of `shape`, to be initialised uniform in ±`bound`.
    fn declare(&mut self, shape: Vec<i64>, bound: f64) -> ParamId {
        let numel: i64 = shape.iter().product();
        self.layout.push(Segment {
            offset: self.len,
            shape,
            bound,
        });
        self.len += numel;
        ParamId(self.layout.len() - 1)
    }

    /// Allocates and initialises the declared tensors, in declaration order.
    pub fn finish(&mut self) {
        self.tensors = self
            .layout
            .iter()
            .map(|s| {
                Tensor::empty(s.shape.as_slice(), (Kind::Float, tch::Device::Cpu))
                    .uniform_(-s.bound, s.bound)
                    .set_requires_grad(true)
            })
            .collect();
    }

    /// Moves the parameters to `device` (as new leaves that track gradients). They are
    /// initialised on the CPU, so a seed gives the same start on every device.
    pub fn to_device(&mut self, device: tch::Device) {
        if self.tensors.first().is_none_or(|t| t.device() == device) {
            return;
        }
        self.tensors = (self.tensors.iter())
            .map(|t| t.detach().to_device(device).set_requires_grad(true))
            .collect();
    }

    /// The number of scalars.
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// Whether there is no parameter.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn get(&self, id: ParamId) -> &Tensor {
        &self.tensors[id.0]
    }

    /// All parameters concatenated, detached (a copy).
    pub fn flat(&self) -> Tensor {
        let parts: Vec<Tensor> = self.tensors.iter().map(|t| t.detach().view([-1])).collect();
        Tensor::cat(&parts, 0)
    }

    /// The parameter tensors, in declaration order.
    pub fn tensors(&self) -> &[Tensor] {
        &self.tensors
    }

    /// Each parameter tensor with its offset in [`flat`](Self::flat)'s layout.
    pub fn tensors_with_offsets(&self) -> impl Iterator<Item = (usize, &Tensor)> {
        (self.layout.iter().zip(&self.tensors)).map(|(s, t)| (s.offset as usize, t))
    }

    /// Overwrites the parameters with a flat tensor of [`len`](Self::len) values.
    pub fn assign(&mut self, flat: &Tensor) {
        let _guard = tch::no_grad_guard();
        for (t, s) in self.tensors.iter_mut().zip(&self.layout) {
            let numel: i64 = s.shape.iter().product();
            t.copy_(&flat.narrow(0, s.offset, numel).view(s.shape.as_slice()));
        }
    }

    /// Overwrites one tensor with `values` (its length), keeping gradient tracking.
    fn set(&mut self, id: ParamId, values: &[f32]) {
        let _guard = tch::no_grad_guard();
        let t = &mut self.tensors[id.0];
        let shape = t.size();
        t.copy_(&Tensor::from_slice(values).view(shape.as_slice()));
    }

    /// A copy of the parameters, of the same layout, without gradient tracking: what
    /// an average of them starts from.
    pub fn detached_copy(&self) -> Params {
        Params {
            tensors: self.tensors.iter().map(|t| t.detach().copy()).collect(),
            layout: self.layout.clone(),
            len: self.len,
        }
    }

    /// Moves these parameters towards `current` (of the same layout): each becomes
    /// `keep · itself + (1 − keep) · current`, an exponential moving average.
    pub fn average_towards(&mut self, current: &Params, keep: f64) {
        let _guard = tch::no_grad_guard();
        for (avg, now) in self.tensors.iter_mut().zip(&current.tensors) {
            let moved = &*avg * keep + now.detach() * (1.0 - keep);
            avg.copy_(&moved);
        }
    }

    /// Turns gradient tracking on or off.
    pub fn set_requires_grad(&mut self, on: bool) {
        for t in &self.tensors {
            let _ = t.set_requires_grad(on);
        }
    }
}

/// `y = x Wᵀ + b`, initialised as PyTorch's `nn.Linear`: weights and biases uniform
/// in ±1/√fan_in.
pub struct Linear {
    w: ParamId,
    b: ParamId,
}

impl Linear {
    /// Declares a new layer in `params`.
    pub fn new(params: &mut Params, fan_in: usize, fan_out: usize) -> Linear {
        let bound = 1.0 / (fan_in as f64).sqrt();
        Linear {
            w: params.declare(vec![fan_out as i64, fan_in as i64], bound),
            b: params.declare(vec![fan_out as i64], bound),
        }
    }

    /// Applies the layer.
    pub fn forward(&self, params: &Params, x: &Tensor) -> Tensor {
        x.linear(params.get(self.w), Some(params.get(self.b)))
    }
}

/// The exact GELU, `x·Φ(x)`, libtorch's fused kernel (one pass forward and one
/// backward; measured faster than the five elementary operations at every width of
/// the benches, most of all on a set encoder's many items).
fn gelu(x: &Tensor) -> Tensor {
    x.gelu("none")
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

/// The FCResNet of `docs/original/algorithms.md` §3.7: a GELU input layer, `blocks`
/// residual blocks of
/// `block_size` GELU linear layers, and a linear head.
pub struct FcResNet {
    pre: Linear,
    hidden: Vec<Linear>,
    block_size: usize,
    head: Linear,
}

impl FcResNet {
    /// Declares a network from `inputs` to `outputs` in `params`.
    pub fn new(params: &mut Params, inputs: usize, outputs: usize, shape: Shape) -> Self {
        let pre = Linear::new(params, inputs, shape.latent);
        let hidden = (0..shape.blocks * shape.block_size)
            .map(|_| Linear::new(params, shape.latent, shape.latent))
            .collect();
        let head = Linear::new(params, shape.latent, outputs);
        FcResNet {
            pre,
            hidden,
            block_size: shape.block_size,
            head,
        }
    }

    /// Makes the network output `outputs` for every input: the head's weights become
    /// zero and its bias `outputs`. The hidden layers keep their random initialisation,
    /// so the first gradient steps on the head's weights break the symmetry at once.
    pub fn start_at(&self, params: &mut Params, outputs: &[f32]) -> Result<()> {
        let [rows, cols] = params.get(self.head.w).size()[..] else {
            bail!("the network's head is not a matrix");
        };
        if outputs.len() != rows as usize {
            bail!(
                "the network has {rows} outputs, but {} start values were given",
                outputs.len()
            );
        }
        params.set(self.head.w, &vec![0.0; (rows * cols) as usize]);
        params.set(self.head.b, outputs);
        Ok(())
    }

    /// Applies the network.
    pub fn forward(&self, params: &Params, e: &Tensor) -> Tensor {
        let mut h = gelu(&self.pre.forward(params, e));
        let mut skip = h.shallow_clone();
        for (i, layer) in self.hidden.iter().enumerate() {
            if i % self.block_size < self.block_size - 1 {
                h = gelu(&layer.forward(params, &h));
            } else {
                h = gelu(&(layer.forward(params, &h) + &skip));
                skip = h.shallow_clone();
            }
        }
        self.head.forward(params, &h)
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

impl Part {
    /// The number of feature values of the part, as declared.
    fn len(&self) -> usize {
        match self {
            Part::Flat { len } => *len,
            Part::Set { n, d, .. } => n * d,
        }
    }
}

impl Encoder {
    /// Declares an encoder for `features` in `params`; sets are embedded in
    /// `set_width` values.
    pub fn new(params: &mut Params, features: &[FeatureSpec], set_width: usize) -> Result<Self> {
        let mut width = 0;
        let mut parts = Vec::with_capacity(features.len());
        for f in features {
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
                        first: Linear::new(params, d, set_width),
                        second: Linear::new(params, set_width, set_width),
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

    /// Each part's slice of `(B, Σ feature sizes)`, in order; `items` as in
    /// [`Encoder::forward`].
    fn split(&self, features: &Tensor, items: Option<usize>) -> Vec<(&Part, Tensor)> {
        let mut offset = 0;
        self.parts
            .iter()
            .map(|part| {
                let len = match (part, items) {
                    (Part::Set { n, d, .. }, Some(k)) => k.min(*n) * d,
                    _ => part.len(),
                } as i64;
                let slice = features.narrow(1, offset, len);
                offset += len;
                (part, slice)
            })
            .collect()
    }

    /// The feature columns to keep when every set is cut to `items` of its items (the
    /// same items for the whole batch, drawn by `rng`, in their order): column ranges
    /// of a problem's features, in order, covering each `Flat` part whole and each
    /// kept item whole. Sets of at most `items` items, and all sets when `items` is
    /// `None`, stay whole. Gathering these columns gives the features
    /// [`Encoder::forward`] takes with the same `items`; the mean over items makes the
    /// encoding of the subset an estimate of the whole's.
    pub fn kept_columns<R: opof_sdk::rand::Rng + ?Sized>(
        &self,
        items: Option<usize>,
        rng: &mut R,
    ) -> Vec<Range<usize>> {
        let mut columns: Vec<Range<usize>> = Vec::new();
        let mut push = |range: Range<usize>| match columns.last_mut() {
            Some(last) if last.end == range.start => last.end = range.end,
            _ => columns.push(range),
        };
        let mut offset = 0;
        for part in &self.parts {
            match (part, items) {
                (Part::Set { n, d, .. }, Some(keep)) if keep < *n => {
                    let mut chosen = opof_sdk::rand::seq::index::sample(rng, *n, keep).into_vec();
                    chosen.sort_unstable();
                    for i in chosen {
                        push(offset + i * d..offset + (i + 1) * d);
                    }
                }
                _ => push(offset..offset + part.len()),
            }
            offset += part.len();
        }
        columns
    }

    /// Encodes `(B, Σ feature sizes)` into `(B, width)`; `items` is the number of
    /// items per set when the features were [thinned](Encoder::thin) (`None`: as
    /// declared).
    pub fn forward(&self, params: &Params, features: &Tensor, items: Option<usize>) -> Tensor {
        let batch = features.size()[0];
        let mut encoded: Vec<Tensor> = self
            .split(features, items)
            .into_iter()
            .map(|(part, slice)| match part {
                Part::Flat { .. } => slice,
                Part::Set {
                    d, first, second, ..
                } => {
                    let items = slice.view([batch, -1, *d as i64]);
                    let h = gelu(&second.forward(params, &gelu(&first.forward(params, &items))));
                    h.mean_dim([1].as_slice(), false, Kind::Float)
                }
            })
            .collect();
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
        let _rng = crate::rng::seeded(0);
        let mut p = Params::default();
        let l = Linear::new(&mut p, 100, 300);
        p.finish();
        assert_eq!(p.len(), 100 * 300 + 300);
        let w = p.get(l.w);
        assert_eq!(w.size(), vec![300, 100]);
        let max = w.abs().max().double_value(&[]);
        assert!(max <= 0.1 && max > 0.095, "{max}");
    }

    #[test]
    fn gelu_is_the_exact_gelu() {
        let x = Tensor::linspace(-6.0, 6.0, 101, (Kind::Float, tch::Device::Cpu));
        let exact = &x * ((&x * std::f64::consts::FRAC_1_SQRT_2).erf() + 1.0) * 0.5;
        let diff = (gelu(&x) - exact).abs().max().double_value(&[]);
        assert!(diff < 1e-6, "{diff}");
    }

    #[test]
    fn every_layer_has_a_gradient_and_a_place_in_the_flat_layout() {
        let mut p = Params::default();
        let net = FcResNet::new(
            &mut p,
            3,
            2,
            Shape {
                latent: 4,
                blocks: 1,
                block_size: 2,
            },
        );
        p.finish();
        let loss = net
            .forward(&p, &Tensor::ones([5, 3], (Kind::Float, tch::Device::Cpu)))
            .sum(Kind::Float);
        let grads = Tensor::run_backward(&[loss], p.tensors(), false, false);
        assert!(grads
            .iter()
            .zip(p.tensors())
            .all(|(g, t)| g.size() == t.size()));
        let offsets: Vec<usize> = p.tensors_with_offsets().map(|(o, _)| o).collect();
        assert_eq!(offsets[0], 0);
        assert_eq!(
            offsets[1],
            4 * 3,
            "the first bias follows its 4 × 3 weights"
        );
        p.set_requires_grad(false);
        assert!(!p.tensors[0].requires_grad());
        p.set_requires_grad(true);
        assert!(p.tensors[0].requires_grad());
    }

    #[test]
    fn set_encodings_ignore_item_order() {
        let _rng = crate::rng::seeded(0);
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
        let enc = Encoder::new(&mut p, &spec, 8).unwrap();
        let net = FcResNet::new(
            &mut p,
            10,
            3,
            Shape {
                latent: 16,
                blocks: 2,
                block_size: 2,
            },
        );
        p.finish();
        assert_eq!((enc.width(), feature_len(&spec)), (10, 8));
        let a = Tensor::from_slice(&[9.0f32, 9.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).view([1, 8]);
        let b = Tensor::from_slice(&[9.0f32, 9.0, 5.0, 6.0, 1.0, 2.0, 3.0, 4.0]).view([1, 8]);
        let diff = (enc.forward(&p, &a, None) - enc.forward(&p, &b, None))
            .abs()
            .max()
            .double_value(&[]);
        assert!(diff < 1e-6);
        assert_eq!(
            net.forward(&p, &enc.forward(&p, &a, None)).size(),
            vec![1, 3]
        );
    }

    #[test]
    fn kept_columns_keep_whole_items_and_the_flat_part() {
        use opof_sdk::rand::{rngs::SmallRng, SeedableRng};
        let _rng = crate::rng::seeded(0);
        let mut p = Params::default();
        let spec = [
            FeatureSpec {
                name: "s".into(),
                kind: FeatureKind::Set { n: 4, d: 2 },
            },
            FeatureSpec {
                name: "x".into(),
                kind: FeatureKind::Flat { len: 1 },
            },
        ];
        let enc = Encoder::new(&mut p, &spec, 8).unwrap();
        p.finish();
        let gather = |row: &[f32], columns: &[Range<usize>]| -> Vec<f32> {
            columns
                .iter()
                .flat_map(|c| row[c.clone()].to_vec())
                .collect()
        };
        // Items (10k, 10k + 1) for k = 1..4, then the flat value 7.
        let row: Vec<f32> = (1..=4)
            .flat_map(|k| [(10 * k) as f32, (10 * k + 1) as f32])
            .chain([7.0])
            .collect();
        let mut rng = SmallRng::seed_from_u64(3);
        for _ in 0..20 {
            let columns = enc.kept_columns(Some(2), &mut rng);
            let kept = gather(&row, &columns);
            assert_eq!(kept.len(), 5);
            assert_eq!(kept[4], 7.0, "the flat part follows the set");
            assert!(
                kept[0] < kept[2],
                "two distinct items in their order: {kept:?}"
            );
            assert_eq!(
                (kept[1], kept[3]),
                (kept[0] + 1.0, kept[2] + 1.0),
                "whole items"
            );
            assert!(
                columns.windows(2).all(|w| w[0].end < w[1].start),
                "{columns:?}"
            );
        }
        // A set no larger than the cut, or not cut, stays whole, in one range.
        for items in [Some(4), Some(5), None] {
            let columns = enc.kept_columns(items, &mut rng);
            assert_eq!((columns.len(), columns[0].clone()), (1, 0..9));
        }
        // Encoded with its item count, a thinned batch has the declared width, and
        // identical items encode alike whether thinned or not.
        let same = [1.0f32, 2.0, 1.0, 2.0, 1.0, 2.0, 1.0, 2.0, 7.0];
        let thin = gather(&same, &enc.kept_columns(Some(1), &mut rng));
        let whole = enc.forward(&p, &Tensor::from_slice(&same).view([1, 9]), None);
        let thinned = enc.forward(&p, &Tensor::from_slice(&thin).view([1, 3]), Some(1));
        assert_eq!(thinned.size(), vec![1, 9]);
        let diff = (whole - thinned).abs().max().double_value(&[]);
        assert!(diff < 1e-6, "{diff}");
    }
}
