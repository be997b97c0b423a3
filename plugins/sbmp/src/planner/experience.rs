//! The experience ("path basis") sampler of SBMPHyp's RRTConnect (`docs/original/sbmp.md`
//! §8.2): pick a stored path by the learned weights, a waypoint uniformly, and a Gaussian
//! sample around it (σ passed to the compound sampler, i.e. σ/d per joint by default).

use std::sync::Arc;

use opof_sdk::{bail, rand::Rng, Result};
use rand_distr::{weighted_alias::WeightedAliasIndex, Distribution};

use crate::space::Space;

/// A library of experience paths (each at least one waypoint).
pub type Library = Arc<Vec<Vec<Vec<f64>>>>;

/// Samples states near the waypoints of weighted experiences.
pub struct ExperienceSampler {
    library: Library,
    pick: WeightedAliasIndex<f64>,
    sigma: f64,
}

impl ExperienceSampler {
    /// A sampler over `library` with one weight per path (renormalized). `sigma` is
    /// passed to the compound sampler, which divides it by d per joint as the
    /// original's did.
    pub fn new(library: Library, weights: &[f64], sigma: f64) -> Result<Self> {
        if weights.len() != library.len() {
            bail!(
                "{} experience weights for {} experiences",
                weights.len(),
                library.len()
            );
        }
        let sum: f64 = weights.iter().sum();
        if sum.is_nan() || sum <= 0.0 || weights.iter().any(|w| w.is_nan() || *w < 0.0) {
            bail!("experience weights must be non-negative with a positive sum");
        }
        let pick = WeightedAliasIndex::new(weights.iter().map(|w| w / sum).collect())
            .map_err(|e| opof_sdk::Error::new(format!("experience weights: {e}")))?;
        Ok(ExperienceSampler {
            library,
            pick,
            sigma,
        })
    }

    /// Writes a sample into `out`.
    pub fn sample<R: Rng + ?Sized>(&self, space: &Space, rng: &mut R, out: &mut [f64]) {
        let path = &self.library[self.pick.sample(rng)];
        let waypoint = &path[rng.gen_range(0..path.len())];
        space.sample_gaussian(rng, waypoint, self.sigma, out);
    }
}
