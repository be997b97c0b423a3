//! The generator's output heads, one per parameter space (`docs/original/algorithms.md`
//! §2.1–2.3): how many raw
//! outputs each consumes, how they become a sample and its entropy, and the entropy
//! each aims at.

use opof_sdk::{bail, ParameterSpace, Result};
use tch::{Kind, Tensor};

use crate::distributions::{
    beta_entropy, beta_rsample, dirichlet_entropy, dirichlet_rsample, power_spherical_entropy,
    power_spherical_rsample, sphere_target_entropy,
};

/// How the generator turns its distributions into parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Draw {
    /// A random sample (the original's training and evaluation).
    Sample,
    /// The distribution's mean direction or mean, a deterministic generator.
    Mean,
}

/// One space's head.
pub enum Head {
    /// Beta distributions, one per value.
    Interval {
        /// Values.
        count: usize,
    },
    /// Dirichlet distributions, one per row.
    Simplex {
        /// Rows.
        count: usize,
        /// Row length.
        dim: usize,
    },
    /// Power Spherical distributions, one per row.
    Sphere {
        /// Rows.
        count: usize,
        /// Row length.
        dim: usize,
    },
}

/// What `softplus_pos` adds, so that no concentration is zero.
const POSITIVE_FLOOR: f64 = 1e-6;

/// `softplus(x)` lifted off zero: a positive concentration or scale from a raw output.
pub(crate) fn softplus_pos(x: &Tensor) -> Tensor {
    x.softplus() + POSITIVE_FLOOR
}

/// The raw output that `softplus_pos` maps onto `y` (> `POSITIVE_FLOOR`).
fn softplus_pos_inverse(y: f64) -> f32 {
    let y = y - POSITIVE_FLOOR;
    // ln(eʸ − 1), written to keep its precision for large and small y.
    (y + (-(-y).exp_m1()).ln()) as f32
}

/// Total concentration `a + b` of a Beta centred on a default value: a standard
/// deviation of about 0.11 around 0.5.
pub const START_BETA_CONCENTRATION: f64 = 20.0;
/// Concentration per component (`Σα / dim`) of a Dirichlet centred on a default row:
/// equal weights get `α = 10` each, samples within about a third of each weight.
pub const START_DIRICHLET_CONCENTRATION: f64 = 10.0;
/// Least concentration of a component, so that a default weight of 0 still leaves
/// the generator room to learn it up.
pub const START_DIRICHLET_FLOOR: f64 = 0.1;
/// κ of a Power Spherical centred on a default direction (in 6 dimensions, a mean
/// cosine of 0.8 to it).
pub const START_SPHERE_KAPPA: f64 = 20.0;
/// The least κ of a Power Spherical head (`1 + softplus_pos(raw)`).
const KAPPA_MIN: f64 = 1.0;
/// How far from 0 and 1 a Beta's mean is kept (Beta(0, b) is not a distribution).
const START_BETA_MARGIN: f64 = 0.01;

impl Head {
    /// The head of `space`.
    pub fn new(space: ParameterSpace) -> Result<Head> {
        Ok(match space {
            ParameterSpace::Interval { count } => Head::Interval { count },
            ParameterSpace::Simplex { count, dim } => Head::Simplex { count, dim },
            ParameterSpace::Sphere { count, dim } => Head::Sphere { count, dim },
            other => bail!("gc cannot generate parameters of {other}"),
        })
    }

    fn count(&self) -> usize {
        match *self {
            Head::Interval { count } | Head::Simplex { count, .. } | Head::Sphere { count, .. } => {
                count
            }
        }
    }

    /// Raw network outputs consumed (OPOF's `dist_num_inputs`).
    pub fn raw_inputs(&self) -> usize {
        match *self {
            Head::Interval { count } => 2 * count,
            Head::Simplex { count, dim } => count * dim,
            Head::Sphere { count, dim } => count * (dim + 1),
        }
    }

    /// The target entropy of each of the space's `count` distributions.
    pub fn target_entropy(&self) -> Vec<f64> {
        let per = match *self {
            Head::Interval { .. } => -3.0,
            Head::Simplex { dim, .. } => -5.0 * dim as f64,
            Head::Sphere { dim, .. } => sphere_target_entropy(dim as i64),
        };
        vec![per; self.count()]
    }

    /// The raw outputs (in [`draw`](Self::draw)'s layout) of distributions whose
    /// means are `values` (this space's values, row-major, a valid point of it), with
    /// the `START_*` spreads: where `gc[defaults=true]` starts the generator. A Beta's
    /// mean is kept within [0.01, 0.99] and a Dirichlet's concentrations at least
    /// [`START_DIRICHLET_FLOOR`], so a default on the space's edge starts next to it.
    pub fn centred_on(&self, values: &[f32]) -> Vec<f32> {
        let mut raw = Vec::with_capacity(self.raw_inputs());
        match *self {
            Head::Interval { .. } => {
                for &v in values {
                    let m = f64::from(v).clamp(START_BETA_MARGIN, 1.0 - START_BETA_MARGIN);
                    raw.push(softplus_pos_inverse(m * START_BETA_CONCENTRATION));
                    raw.push(softplus_pos_inverse((1.0 - m) * START_BETA_CONCENTRATION));
                }
            }
            Head::Simplex { dim, .. } => {
                let total = START_DIRICHLET_CONCENTRATION * dim as f64;
                for &w in values {
                    let alpha = (f64::from(w) * total).max(START_DIRICHLET_FLOOR);
                    raw.push(softplus_pos_inverse(alpha));
                }
            }
            Head::Sphere { dim, .. } => {
                for row in values.chunks(dim) {
                    raw.extend_from_slice(row);
                    raw.push(softplus_pos_inverse(START_SPHERE_KAPPA - KAPPA_MIN));
                }
            }
        }
        raw
    }

    /// The raw outputs of the space's uniform distribution, the centre of the space
    /// with its whole spread: Beta(1, 1) per value, Dirichlet(1, ..., 1) per row, and
    /// per sphere row the least concentrated Power Spherical (κ = 1) about the
    /// diagonal (not an axis: about the first one, the sampler's reflection is the
    /// identity and passes no gradient to the direction). Where `gc[defaults=true]`
    /// starts a space the domain declares no defaults for.
    pub fn uniform(&self) -> Vec<f32> {
        let one = softplus_pos_inverse(1.0);
        match *self {
            Head::Interval { count } => vec![one; 2 * count],
            Head::Simplex { count, dim } => vec![one; count * dim],
            Head::Sphere { count, dim } => {
                let mut row = vec![(dim as f32).sqrt().recip(); dim + 1];
                // The floor of softplus_pos, as near to κ = KAPPA_MIN as it goes.
                row[dim] = softplus_pos_inverse(2.0 * POSITIVE_FLOOR);
                row.repeat(count)
            }
        }
    }

    /// Parameters `(B, count, width)` and entropies `(B, count)` from raw outputs
    /// `(B, raw_inputs)`.
    pub fn draw(&self, raw: &Tensor, draw: Draw) -> (Tensor, Tensor) {
        let b = raw.size()[0];
        let count = self.count() as i64;
        match *self {
            Head::Interval { .. } => {
                let ab = raw.view([b, count, 2]);
                let (a, bb) = (
                    softplus_pos(&ab.select(2, 0)),
                    softplus_pos(&ab.select(2, 1)),
                );
                let x = match draw {
                    Draw::Sample => beta_rsample(&a, &bb),
                    Draw::Mean => &a / (&a + &bb),
                };
                (x.unsqueeze(-1), beta_entropy(&a, &bb))
            }
            Head::Simplex { dim, .. } => {
                let alpha = softplus_pos(&raw.view([b, count, dim as i64]));
                let x = match draw {
                    Draw::Sample => dirichlet_rsample(&alpha),
                    Draw::Mean => &alpha / alpha.sum_dim_intlist(-1, true, Kind::Float),
                };
                (x, dirichlet_entropy(&alpha))
            }
            Head::Sphere { dim, .. } => {
                let r = raw.view([b, count, dim as i64 + 1]);
                let dir = r.narrow(2, 0, dim as i64);
                let mu = &dir / dir.norm_scalaropt_dim(2.0, [-1].as_slice(), true);
                let kappa = softplus_pos(&r.select(2, dim as i64)) + KAPPA_MIN;
                let x = match draw {
                    Draw::Sample => power_spherical_rsample(&mu, &kappa),
                    Draw::Mean => mu,
                };
                (x, power_spherical_entropy(&kappa, dim as i64))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn means(head: &Head, values: &[f32]) -> Vec<f32> {
        let raw = head.centred_on(values);
        assert_eq!(raw.len(), head.raw_inputs());
        let raw = Tensor::from_slice(&raw).view([1, -1]);
        Vec::<f32>::try_from(head.draw(&raw, Draw::Mean).0.view([-1])).unwrap()
    }

    fn close(got: &[f32], want: &[f32], tolerance: f32) {
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < tolerance, "{got:?} vs {want:?}");
        }
    }

    #[test]
    fn softplus_pos_inverse_inverts_softplus_pos() {
        for y in [0.05, 0.4, 1.0, 19.0, 200.0] {
            let x = Tensor::from_slice(&[softplus_pos_inverse(y)]);
            let back = softplus_pos(&x).double_value(&[0]);
            assert!((back - y).abs() < 1e-5 * y.max(1.0), "{y}: {back}");
        }
    }

    #[test]
    fn centred_distributions_have_the_given_means() {
        let interval = Head::Interval { count: 3 };
        close(
            &means(&interval, &[0.2, 0.5, 0.93]),
            &[0.2, 0.5, 0.93],
            1e-5,
        );
        // On the edges the mean stays 0.01 inside.
        close(
            &means(&interval, &[0.0, 1.0, 0.5]),
            &[0.01, 0.99, 0.5],
            1e-5,
        );

        let simplex = Head::Simplex { count: 2, dim: 4 };
        let rows = [0.25, 0.25, 0.25, 0.25, 0.1, 0.2, 0.3, 0.4];
        close(&means(&simplex, &rows), &rows, 1e-5);
        // A zero weight gets the floor's concentration, 0.1 of the row's 40.1.
        let one_hot = means(&Head::Simplex { count: 1, dim: 2 }, &[1.0, 0.0]);
        close(&one_hot, &[20.0 / 20.1, 0.1 / 20.1], 1e-5);

        let sphere = Head::Sphere { count: 2, dim: 3 };
        let rows = [0.0, 0.6, -0.8, 1.0, 0.0, 0.0];
        close(&means(&sphere, &rows), &rows, 1e-6);
    }

    #[test]
    fn uniform_starts_are_uniform_distributions() {
        let interval = Head::Interval { count: 2 };
        let raw = softplus_pos(&Tensor::from_slice(&interval.uniform()));
        close(&Vec::<f32>::try_from(raw).unwrap(), &[1.0; 4], 1e-5);
        close(
            &means(&Head::Simplex { count: 1, dim: 3 }, &[1.0 / 3.0; 3]),
            &[1.0 / 3.0; 3],
            1e-5,
        );
        let simplex = Head::Simplex { count: 1, dim: 3 };
        let alpha = softplus_pos(&Tensor::from_slice(&simplex.uniform()));
        close(&Vec::<f32>::try_from(alpha).unwrap(), &[1.0; 3], 1e-5);
        let sphere = Head::Sphere { count: 2, dim: 3 };
        let raw = Tensor::from_slice(&sphere.uniform()).view([1, -1]);
        let (_, entropy) = sphere.draw(&raw, Draw::Mean);
        let least = power_spherical_entropy(&Tensor::from_slice(&[KAPPA_MIN as f32]), 3);
        let diff = (entropy - least).abs().max().double_value(&[]);
        assert!(diff < 1e-4, "{diff}");
    }

    #[test]
    fn centred_spreads_are_the_documented_ones() {
        let raw = Head::Interval { count: 1 }.centred_on(&[0.5]);
        let ab = softplus_pos(&Tensor::from_slice(&raw)).sum(Kind::Float);
        assert!((ab.double_value(&[]) - START_BETA_CONCENTRATION).abs() < 1e-4);
        let raw = Head::Sphere { count: 1, dim: 6 }.centred_on(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let kappa = softplus_pos(&Tensor::from_slice(&raw[6..])).double_value(&[0]) + KAPPA_MIN;
        assert!((kappa - START_SPHERE_KAPPA).abs() < 1e-4);
    }
}
