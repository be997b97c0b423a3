//! Parameter spaces and parameter values.
//!
//! A domain's parameter space is an ordered list of [`ParameterSpace`]s; a value of it
//! is a [`Parameters`], one [`Tensor`] per space. Each space maps the unit cube onto
//! itself uniformly ([`ParameterSpace::from_unit`], OPOF's `trans_forward`), which is
//! how unconditional optimizers (random search, SMAC, evolution strategies) search it.

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::{bail, Result, Tensor};

/// Tolerance on the sum of a simplex row and the norm of a sphere row.
pub const NORM_TOLERANCE: f32 = 1e-3;

/// Inputs to the simplex map are clamped to `[SIMPLEX_EPS, 1 - SIMPLEX_EPS]`, so an
/// input of exactly 0 or 1 cannot produce an infinite or undefined row (a quirk of
/// the original that is fixed here).
pub const SIMPLEX_EPS: f64 = 1e-12;

/// The sphere map squashes its inputs into `[SPHERE_EPS, 1 - SPHERE_EPS]` before
/// `Φ⁻¹`, so that no input maps to an infinite coordinate.
pub const SPHERE_EPS: f64 = 1e-6;

/// One block of a domain's parameter space.
///
/// Every kind has a value shape `count × width` (`width` is 1 for `Interval`, `dim`
/// otherwise). More kinds (integer, categorical) may be added; match non-exhaustively.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum ParameterSpace {
    /// `count` independent values in (0, 1), shape `count × 1`.
    Interval {
        /// Number of values.
        count: usize,
    },
    /// `count` probability vectors of length `dim` (non-negative, summing to 1).
    Simplex {
        /// Number of vectors.
        count: usize,
        /// Length of each vector (at least 2).
        dim: usize,
    },
    /// `count` unit vectors in `R^dim`.
    Sphere {
        /// Number of vectors.
        count: usize,
        /// Dimension of each vector (at least 2).
        dim: usize,
    },
}

impl ParameterSpace {
    /// Checks the constructor constraints (`count ≥ 1`, `dim ≥ 2`).
    pub fn check(&self) -> Result<()> {
        let (count, dim, min_dim) = match *self {
            ParameterSpace::Interval { count } => (count, 1, 1),
            ParameterSpace::Simplex { count, dim } | ParameterSpace::Sphere { count, dim } => {
                (count, dim, 2)
            }
        };
        if count == 0 || dim < min_dim {
            bail!("invalid parameter space {self}: needs count >= 1 and dim >= {min_dim}");
        }
        Ok(())
    }

    /// The number of rows of a value.
    pub fn count(&self) -> usize {
        match *self {
            ParameterSpace::Interval { count }
            | ParameterSpace::Simplex { count, .. }
            | ParameterSpace::Sphere { count, .. } => count,
        }
    }

    /// The length of each row of a value.
    pub fn width(&self) -> usize {
        match *self {
            ParameterSpace::Interval { .. } => 1,
            ParameterSpace::Simplex { dim, .. } | ParameterSpace::Sphere { dim, .. } => dim,
        }
    }

    /// The shape of a value: `[count, width]`.
    pub fn shape(&self) -> [usize; 2] {
        [self.count(), self.width()]
    }

    /// The number of scalars in a value.
    pub fn size(&self) -> usize {
        self.count() * self.width()
    }

    /// The number of unit-cube inputs [`from_unit`](Self::from_unit) consumes
    /// (OPOF's `trans_num_inputs`).
    pub fn unit_inputs(&self) -> usize {
        self.size()
    }

    /// Maps `unit_inputs()` values of `[0, 1]` to a value of this space, so that
    /// uniform inputs give a uniform value (OPOF's `trans_forward`).
    ///
    /// Interval: identity. Simplex: `-ln u` per entry, each row normalised by its sum.
    /// Sphere: `Φ⁻¹` of the squashed input, each row normalised to unit length.
    pub fn from_unit(&self, unit: &[f64]) -> Result<Tensor> {
        if unit.len() != self.unit_inputs() {
            bail!(
                "{self} takes {} unit inputs, got {}",
                self.unit_inputs(),
                unit.len()
            );
        }
        if let Some(bad) = unit.iter().find(|u| !(0.0..=1.0).contains(*u)) {
            bail!("unit inputs must lie in [0, 1], got {bad}");
        }
        let width = self.width();
        let mut data = Vec::with_capacity(self.size());
        match self {
            ParameterSpace::Interval { .. } => data.extend(unit.iter().map(|&u| u as f32)),
            ParameterSpace::Simplex { .. } => {
                for row in unit.chunks_exact(width) {
                    let y: Vec<f64> = row
                        .iter()
                        .map(|&u| -u.clamp(SIMPLEX_EPS, 1.0 - SIMPLEX_EPS).ln())
                        .collect();
                    let sum: f64 = y.iter().sum();
                    data.extend(y.iter().map(|v| (v / sum) as f32));
                }
            }
            ParameterSpace::Sphere { .. } => {
                for row in unit.chunks_exact(width) {
                    let z: Vec<f64> = row
                        .iter()
                        .map(|&u| inverse_normal_cdf(SPHERE_EPS + (1.0 - 2.0 * SPHERE_EPS) * u))
                        .collect();
                    let norm = z.iter().map(|v| v * v).sum::<f64>().sqrt();
                    if norm < 1e-8 {
                        // Only when every input is exactly 1/2: a measure-zero event the
                        // original resolves with noise; we pick the first axis instead,
                        // so the map stays deterministic.
                        data.push(1.0);
                        data.extend(std::iter::repeat_n(0.0, width - 1));
                    } else {
                        data.extend(z.iter().map(|v| (v / norm) as f32));
                    }
                }
            }
        }
        Tensor::new(self.shape().to_vec(), data)
    }

    /// A preimage of `value` under [`from_unit`](Self::from_unit): unit inputs that map
    /// back onto it (to float precision). The map is many-to-one for Simplex and
    /// Sphere rows (any positive scaling of a row's inputs' images gives the same row);
    /// the preimage chosen is the one whose scale is typical of uniform inputs, so an
    /// optimizer searching the unit cube can start from a given value (a domain's
    /// declared defaults) as from any other point.
    pub fn to_unit(&self, value: &Tensor) -> Result<Vec<f64>> {
        self.validate(value)?;
        let width = self.width();
        let mut unit = Vec::with_capacity(self.unit_inputs());
        match self {
            ParameterSpace::Interval { .. } => unit.extend(value.data.iter().map(|&v| v as f64)),
            ParameterSpace::Simplex { .. } => {
                for row in value.rows() {
                    // −ln u = c·p; c = width makes the mean image 1, as for uniform u,
                    // capped so that no input reaches the clamp at SIMPLEX_EPS.
                    let largest = row.iter().fold(0.0f64, |m, &p| m.max(p as f64));
                    let c = (width as f64).min(25.0 / largest);
                    unit.extend(row.iter().map(|&p| (-(c * p as f64)).exp()));
                }
            }
            ParameterSpace::Sphere { .. } => {
                for row in value.rows() {
                    // z = s·v with |z| ≈ √width, as for uniform inputs, capped inside the
                    // squashed range of Φ⁻¹'s argument.
                    let largest = row.iter().fold(0.0f64, |m, &v| m.max((v as f64).abs()));
                    let s = (width as f64).sqrt().min(4.5 / largest);
                    unit.extend(row.iter().map(|&v| {
                        let p = normal_cdf_by_bisection(s * v as f64);
                        ((p - SPHERE_EPS) / (1.0 - 2.0 * SPHERE_EPS)).clamp(0.0, 1.0)
                    }));
                }
            }
        }
        Ok(unit)
    }

    /// Draws a uniformly distributed value.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> Tensor {
        let unit: Vec<f64> = (0..self.unit_inputs()).map(|_| rng.gen::<f64>()).collect();
        self.from_unit(&unit)
            .expect("uniform draws in [0, 1) always map into the space")
    }

    /// Checks that `value` is a value of this space: its shape, finiteness, and the
    /// range (Interval), sum (Simplex) or norm (Sphere) of each row.
    pub fn validate(&self, value: &Tensor) -> Result<()> {
        if value.shape != self.shape() {
            bail!(
                "parameters for {self} must have shape {:?}, got {:?}",
                self.shape(),
                value.shape
            );
        }
        if let Some(bad) = value.data.iter().find(|v| !v.is_finite()) {
            bail!("parameters for {self} must be finite, got {bad}");
        }
        match self {
            ParameterSpace::Interval { .. } => {
                if let Some(bad) = value.data.iter().find(|v| !(0.0..=1.0).contains(*v)) {
                    bail!("parameters for {self} must lie in [0, 1], got {bad}");
                }
            }
            ParameterSpace::Simplex { .. } => {
                for row in value.rows() {
                    if let Some(bad) = row.iter().find(|v| **v < 0.0) {
                        bail!("parameters for {self} must be non-negative, got {bad}");
                    }
                    let sum: f32 = row.iter().sum();
                    if (sum - 1.0).abs() > NORM_TOLERANCE {
                        bail!("each row of {self} must sum to 1, got a row summing to {sum}");
                    }
                }
            }
            ParameterSpace::Sphere { .. } => {
                for row in value.rows() {
                    let norm = row.iter().map(|v| v * v).sum::<f32>().sqrt();
                    if (norm - 1.0).abs() > NORM_TOLERANCE {
                        bail!("each row of {self} must have unit norm, got a row of norm {norm}");
                    }
                }
            }
        }
        Ok(())
    }
}

impl std::fmt::Display for ParameterSpace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParameterSpace::Interval { count } => write!(f, "Interval(count={count})"),
            ParameterSpace::Simplex { count, dim } => {
                write!(f, "Simplex(count={count}, dim={dim})")
            }
            ParameterSpace::Sphere { count, dim } => write!(f, "Sphere(count={count}, dim={dim})"),
        }
    }
}

/// The number of unit-cube inputs of a composite space: the flat `[0,1]^n` encoding.
pub fn unit_inputs(spaces: &[ParameterSpace]) -> usize {
    spaces.iter().map(ParameterSpace::unit_inputs).sum()
}

/// A value of a composite parameter space: one tensor per space, in the same order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Parameters(pub Vec<Tensor>);

impl Parameters {
    /// Maps a flat unit-cube vector (length [`unit_inputs`]) to parameters, cutting it
    /// into consecutive chunks, one per space.
    pub fn from_unit(spaces: &[ParameterSpace], unit: &[f64]) -> Result<Self> {
        let expected = unit_inputs(spaces);
        if unit.len() != expected {
            bail!(
                "the parameter space takes {expected} unit inputs, got {}",
                unit.len()
            );
        }
        let mut offset = 0;
        let mut tensors = Vec::with_capacity(spaces.len());
        for space in spaces {
            let n = space.unit_inputs();
            tensors.push(space.from_unit(&unit[offset..offset + n])?);
            offset += n;
        }
        Ok(Parameters(tensors))
    }

    /// A flat unit-cube vector that [`from_unit`](Self::from_unit) maps back onto these
    /// parameters (each space's [`ParameterSpace::to_unit`], concatenated).
    pub fn to_unit(&self, spaces: &[ParameterSpace]) -> Result<Vec<f64>> {
        self.validate(spaces)?;
        let mut unit = Vec::with_capacity(unit_inputs(spaces));
        for (space, value) in spaces.iter().zip(&self.0) {
            unit.extend(space.to_unit(value)?);
        }
        Ok(unit)
    }

    /// Draws uniformly distributed parameters.
    pub fn sample<R: Rng + ?Sized>(spaces: &[ParameterSpace], rng: &mut R) -> Self {
        Parameters(spaces.iter().map(|s| s.sample(rng)).collect())
    }

    /// Checks that these parameters belong to `spaces` (one valid tensor per space).
    pub fn validate(&self, spaces: &[ParameterSpace]) -> Result<()> {
        if self.0.len() != spaces.len() {
            bail!(
                "parameters must hold {} tensor(s), one per space, got {}",
                spaces.len(),
                self.0.len()
            );
        }
        for (i, (space, value)) in spaces.iter().zip(&self.0).enumerate() {
            space
                .validate(value)
                .map_err(|e| e.context(format!("space {i}")))?;
        }
        Ok(())
    }
}

/// `Φ(z)` within the squashed range of [`ParameterSpace::from_unit`]'s sphere map,
/// found by bisection on [`inverse_normal_cdf`] so that the two maps invert each other
/// to the last bits.
fn normal_cdf_by_bisection(z: f64) -> f64 {
    let (mut lo, mut hi) = (SPHERE_EPS, 1.0 - SPHERE_EPS);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if inverse_normal_cdf(mid) < z {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The standard normal quantile function `Φ⁻¹(p)` for `p` in (0, 1).
///
/// Peter Acklam's rational approximation: relative error below 1.2e-9, ample for
/// mapping the unit cube onto a sphere.
pub fn inverse_normal_cdf(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    const P_LOW: f64 = 0.02425;
    if p < P_LOW {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::SeedableRng;

    #[test]
    fn sizes_follow_the_spec_table() {
        let i = ParameterSpace::Interval { count: 25 };
        let s = ParameterSpace::Simplex { count: 1, dim: 4 };
        let p = ParameterSpace::Sphere { count: 3, dim: 2 };
        assert_eq!((i.shape(), i.unit_inputs()), ([25, 1], 25));
        assert_eq!((s.shape(), s.unit_inputs()), ([1, 4], 4));
        assert_eq!((p.shape(), p.unit_inputs()), ([3, 2], 6));
        assert_eq!(unit_inputs(&[i, s, p]), 35);
        assert!(ParameterSpace::Simplex { count: 1, dim: 1 }
            .check()
            .is_err());
        assert!(ParameterSpace::Interval { count: 0 }.check().is_err());
    }

    #[test]
    fn to_unit_finds_a_preimage_of_every_kind() {
        let spaces = [
            ParameterSpace::Interval { count: 3 },
            ParameterSpace::Simplex { count: 2, dim: 50 },
            ParameterSpace::Sphere { count: 2, dim: 3 },
        ];
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let mut values = vec![Parameters::sample(&spaces, &mut rng)];
        // Rows at the edges: a one-hot simplex row, a sphere row on an axis.
        let mut edge = Parameters::sample(&spaces, &mut rng);
        edge.0[1].data[..50]
            .iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = (i == 7) as u8 as f32);
        edge.0[2].data[..3].copy_from_slice(&[0.0, -1.0, 0.0]);
        edge.0[0].data[0] = 1.0;
        values.push(edge);
        for value in values {
            let unit = value.to_unit(&spaces).unwrap();
            assert_eq!(unit.len(), unit_inputs(&spaces));
            assert!(unit.iter().all(|u| (0.0..=1.0).contains(u)));
            let back = Parameters::from_unit(&spaces, &unit).unwrap();
            for (a, b) in value.0.iter().zip(&back.0) {
                for (x, y) in a.data.iter().zip(&b.data) {
                    assert!((x - y).abs() < 1e-5, "{x} came back as {y}");
                }
            }
        }
        let wrong = Parameters(vec![Tensor::new(vec![1, 1], vec![0.5]).unwrap()]);
        assert!(wrong.to_unit(&spaces).is_err(), "values of another space");
    }

    #[test]
    fn simplex_map_is_normalised_exponentials() {
        let s = ParameterSpace::Simplex { count: 1, dim: 2 };
        let t = s.from_unit(&[(-1.0f64).exp(), (-3.0f64).exp()]).unwrap();
        assert!((t.data[0] - 0.25).abs() < 1e-6 && (t.data[1] - 0.75).abs() < 1e-6);
        // The original's 0/0 and infinities are clamped away.
        let edge = s.from_unit(&[0.0, 1.0]).unwrap();
        assert!(s.validate(&edge).is_ok());
        assert!(s.validate(&s.from_unit(&[1.0, 1.0]).unwrap()).is_ok());
    }

    #[test]
    fn inverse_normal_cdf_matches_known_quantiles() {
        assert!(inverse_normal_cdf(0.5).abs() < 1e-12);
        assert!((inverse_normal_cdf(0.975) - 1.959963984540054).abs() < 1e-8);
        assert!((inverse_normal_cdf(1e-6) + 4.753424308822899).abs() < 1e-7);
    }

    #[test]
    fn validation_names_the_problem() {
        let s = ParameterSpace::Simplex { count: 1, dim: 4 };
        let wrong = Tensor::new(vec![4, 1], vec![0.25; 4]).unwrap();
        assert!(s
            .validate(&wrong)
            .unwrap_err()
            .message()
            .contains("shape [1, 4]"));
        let neg = Tensor::new(vec![1, 4], vec![-0.5, 0.5, 0.5, 0.5]).unwrap();
        assert!(s
            .validate(&neg)
            .unwrap_err()
            .message()
            .contains("non-negative"));
        let params = Parameters(vec![]);
        assert!(params
            .validate(&[s])
            .unwrap_err()
            .message()
            .contains("1 tensor(s)"));
    }

    #[test]
    fn sampling_is_seeded() {
        let spaces = [
            ParameterSpace::Interval { count: 3 },
            ParameterSpace::Sphere { count: 2, dim: 3 },
        ];
        let a = Parameters::sample(&spaces, &mut rand::rngs::StdRng::seed_from_u64(7));
        let b = Parameters::sample(&spaces, &mut rand::rngs::StdRng::seed_from_u64(7));
        assert_eq!(a, b);
        assert!(a.validate(&spaces).is_ok());
    }

    proptest! {
        #[test]
        fn every_unit_input_maps_into_the_space(
            unit in proptest::collection::vec(0.0f64..=1.0, 12),
        ) {
            for space in [
                ParameterSpace::Interval { count: 12 },
                ParameterSpace::Simplex { count: 3, dim: 4 },
                ParameterSpace::Sphere { count: 4, dim: 3 },
            ] {
                let value = space.from_unit(&unit).unwrap();
                prop_assert!(space.validate(&value).is_ok(), "{space}: {value:?}");
            }
        }
    }
}
