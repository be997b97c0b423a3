//! The generator's output heads, one per parameter space (§2.1–2.3): how many raw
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

fn softplus_pos(x: &Tensor) -> Tensor {
    x.softplus() + 1e-6
}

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
                let kappa = softplus_pos(&r.select(2, dim as i64)) + 1.0;
                let x = match draw {
                    Draw::Sample => power_spherical_rsample(&mu, &kappa),
                    Draw::Mean => mu,
                };
                (x, power_spherical_entropy(&kappa, dim as i64))
            }
        }
    }
}
