//! The configuration space of a planning group with OMPL 1.5.2 semantics
//! (`docs/original/sbmp.md` §3.2, §7, §7.1): one SO(2) component per revolute joint
//! (limits are left to the validity checker), one bounded interval per prismatic joint, an
//! L1 metric with wrap-around, per-component samplers driven with importance 1/d, and the
//! per-joint motion resolution of 1% of each component's extent.

use std::f64::consts::PI;

use opof_sdk::rand::Rng;
use rand_distr::{Distribution, StandardNormal};

const TWO_PI: f64 = 2.0 * PI;

/// One joint's component of the space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Component {
    /// An angle in [−π, π), distances and interpolation the short way round.
    So2,
    /// A bounded real interval (a prismatic joint).
    Interval {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
}

impl Component {
    /// The component's extent: π for SO(2), `hi − lo` for an interval.
    pub fn extent(&self) -> f64 {
        match *self {
            Component::So2 => PI,
            Component::Interval { lo, hi } => hi - lo,
        }
    }

    /// The distance between two values.
    #[inline]
    pub fn distance(&self, a: f64, b: f64) -> f64 {
        let d = (a - b).abs();
        match self {
            Component::So2 if d > PI => TWO_PI - d,
            _ => d,
        }
    }

    /// The value at fraction `t` from `a` to `b` (SO(2): the shorter arc, re-wrapped).
    #[inline]
    pub fn interpolate(&self, a: f64, b: f64, t: f64) -> f64 {
        match self {
            Component::Interval { .. } => a + (b - a) * t,
            Component::So2 => {
                let diff = b - a;
                if diff.abs() <= PI {
                    a + diff * t
                } else {
                    let diff = if diff > 0.0 {
                        TWO_PI - diff
                    } else {
                        -TWO_PI - diff
                    };
                    let v = a - diff * t;
                    if v > PI {
                        v - TWO_PI
                    } else if v < -PI {
                        v + TWO_PI
                    } else {
                        v
                    }
                }
            }
        }
    }

    /// The value brought into the component's bounds (SO(2): wrapped into [−π, π);
    /// interval: clamped).
    #[inline]
    pub fn wrap(&self, v: f64) -> f64 {
        match *self {
            Component::So2 => {
                let v = v % TWO_PI;
                if v < -PI {
                    v + TWO_PI
                } else if v >= PI {
                    v - TWO_PI
                } else {
                    v
                }
            }
            Component::Interval { lo, hi } => v.clamp(lo, hi),
        }
    }

    fn uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        match *self {
            Component::So2 => rng.gen_range(-PI..PI),
            Component::Interval { lo, hi } => rng.gen_range(lo..=hi),
        }
    }

    fn uniform_near<R: Rng + ?Sized>(&self, rng: &mut R, near: f64, distance: f64) -> f64 {
        match *self {
            Component::So2 => self.wrap(uniform_real(rng, near - distance, near + distance)),
            Component::Interval { lo, hi } => {
                uniform_real(rng, (near - distance).max(lo), (near + distance).min(hi))
            }
        }
    }

    fn gaussian<R: Rng + ?Sized>(&self, rng: &mut R, mean: f64, sigma: f64) -> f64 {
        let z: f64 = StandardNormal.sample(rng);
        self.wrap(mean + sigma * z)
    }
}

/// U[a, b) that tolerates an empty range (returns `a`).
fn uniform_real<R: Rng + ?Sized>(rng: &mut R, a: f64, b: f64) -> f64 {
    if b > a {
        a + (b - a) * rng.gen::<f64>()
    } else {
        a
    }
}

/// The compound space of a planning group: one [`Component`] per joint, weight 1 each.
#[derive(Clone, Debug, PartialEq)]
pub struct Space {
    components: Vec<Component>,
    longest_segment: Vec<f64>,
}

/// The fraction of a component's extent that one motion-check step may span.
pub const RESOLUTION: f64 = 0.01;

impl Space {
    /// A space of these components.
    pub fn new(components: Vec<Component>) -> Self {
        let longest_segment = components.iter().map(|c| RESOLUTION * c.extent()).collect();
        Space {
            components,
            longest_segment,
        }
    }

    /// The number of components (the planning group's joints).
    pub fn dim(&self) -> usize {
        self.components.len()
    }

    /// The components.
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// The sum of the component extents (the space's "maximum extent").
    pub fn max_extent(&self) -> f64 {
        self.components.iter().map(Component::extent).sum()
    }

    /// The L1 distance with wrap-around.
    #[inline]
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.components
            .iter()
            .zip(a.iter().zip(b))
            .map(|(c, (&x, &y))| c.distance(x, y))
            .sum()
    }

    /// The state at fraction `t` from `a` to `b`, written to `out`.
    #[inline]
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for (i, c) in self.components.iter().enumerate() {
            out[i] = c.interpolate(a[i], b[i], t);
        }
    }

    /// Brings every component of `state` into its bounds.
    pub fn wrap(&self, state: &mut [f64]) {
        for (c, v) in self.components.iter().zip(state.iter_mut()) {
            *v = c.wrap(*v);
        }
    }

    /// Whether every component of `state` is within the space's bounds.
    pub fn within_bounds(&self, state: &[f64]) -> bool {
        self.components.iter().zip(state).all(|(c, &v)| match *c {
            Component::So2 => (-PI..PI).contains(&v) || v == PI,
            Component::Interval { lo, hi } => (lo..=hi).contains(&v),
        })
    }

    /// OMPL's state equality: every component within 2ε (raw values, no folding).
    pub fn equal(&self, a: &[f64], b: &[f64]) -> bool {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 2.0 * f64::EPSILON)
    }

    /// The number of motion-check segments between `a` and `b`: the largest, over
    /// components, of ⌈component distance / (1% of its extent)⌉.
    #[inline]
    pub fn segments(&self, a: &[f64], b: &[f64]) -> usize {
        let mut n = 0.0f64;
        for (i, c) in self.components.iter().enumerate() {
            n = n.max((c.distance(a[i], b[i]) / self.longest_segment[i]).ceil());
        }
        n as usize
    }

    /// A uniform state.
    pub fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]) {
        for (c, v) in self.components.iter().zip(out.iter_mut()) {
            *v = c.uniform(rng);
        }
    }

    /// A state uniform within `distance · (1/d)` of `near` in every component.
    pub fn sample_uniform_near<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        near: &[f64],
        distance: f64,
        out: &mut [f64],
    ) {
        let share = distance / self.dim() as f64;
        for (i, c) in self.components.iter().enumerate() {
            out[i] = c.uniform_near(rng, near[i], share);
        }
    }

    /// A Gaussian state around `mean` with per-component σ = `sigma · (1/d)`.
    pub fn sample_gaussian<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        mean: &[f64],
        sigma: f64,
        out: &mut [f64],
    ) {
        let share = sigma / self.dim() as f64;
        for (i, c) in self.components.iter().enumerate() {
            out[i] = c.gaussian(rng, mean[i], share);
        }
    }
}

#[cfg(test)]
mod tests {
    use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

    use super::*;

    fn fetch_like() -> Space {
        let mut c = vec![Component::Interval {
            lo: 0.0,
            hi: 0.38615,
        }];
        c.extend([Component::So2; 7]);
        Space::new(c)
    }

    #[test]
    fn so2_distance_and_interpolation_take_the_short_way() {
        let c = Component::So2;
        assert!((c.distance(3.0, -3.0) - (TWO_PI - 6.0)).abs() < 1e-12);
        let mid = c.interpolate(3.0, -3.0, 0.5);
        assert!((mid.abs() - PI).abs() < 1e-12, "{mid}");
        let quarter = c.interpolate(3.0, -3.0, 0.25);
        assert!((quarter - (3.0 + (TWO_PI - 6.0) * 0.25)).abs() < 1e-12);
        assert_eq!(c.interpolate(-1.0, 1.0, 0.25), -0.5);
    }

    #[test]
    fn wrap_follows_ompl() {
        let c = Component::So2;
        assert_eq!(c.wrap(PI), -PI);
        assert!((c.wrap(3.0 * PI + 0.5) - (-PI + 0.5)).abs() < 1e-12);
        assert!((c.wrap(-PI - 0.5) - (PI - 0.5)).abs() < 1e-12);
        let i = Component::Interval { lo: 0.0, hi: 0.4 };
        assert_eq!(i.wrap(0.5), 0.4);
        assert_eq!(i.wrap(-1.0), 0.0);
    }

    #[test]
    fn the_metric_is_l1_with_wrap_around() {
        let s = fetch_like();
        let a = [0.1, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let b = [0.2, -3.0, 0.5, 0.0, 0.0, 0.0, 0.0, -1.0];
        let d = 0.1 + (TWO_PI - 6.0) + 0.5 + 2.0;
        assert!((s.distance(&a, &b) - d).abs() < 1e-12);
        assert!((s.max_extent() - (7.0 * PI + 0.38615)).abs() < 1e-12);
    }

    #[test]
    fn segment_counts_are_per_joint() {
        let s = fetch_like();
        let a = [0.0; 8];
        let mut b = [0.0; 8];
        b[3] = 0.1;
        assert_eq!(s.segments(&a, &b), 4, "Δ = 0.1 rad on one joint");
        let mut c = [0.0; 8];
        c[0] = 0.1;
        assert_eq!(s.segments(&a, &c), 26, "Fetch torso Δ = 0.1 m");
    }

    #[test]
    fn samplers_split_distance_and_sigma_by_the_dimension() {
        let s = Space::new(vec![Component::So2; 6]);
        let mut rng = SmallRng::seed_from_u64(1);
        let mean = [0.5, -0.5, 1.0, 0.0, 2.0, -2.0];
        let mut out = [0.0; 6];
        let n = 20_000;
        let mut sq = 0.0;
        let mut widest = 0.0f64;
        for _ in 0..n {
            s.sample_gaussian(&mut rng, &mean, 0.2, &mut out);
            sq += (out[0] - mean[0]).powi(2);
            s.sample_uniform_near(&mut rng, &mean, 1.2, &mut out);
            widest = widest.max((out[2] - mean[2]).abs());
        }
        let sigma = (sq / n as f64).sqrt();
        assert!((sigma - 0.2 / 6.0).abs() < 0.001, "σ {sigma}");
        assert!(
            widest <= 0.2 + 1e-12 && widest > 0.199,
            "half-width {widest}"
        );
    }

    #[test]
    fn equality_is_raw_and_tight() {
        let s = Space::new(vec![Component::So2; 2]);
        assert!(s.equal(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!s.equal(&[1.0, 2.0], &[1.0, 2.0 + 1e-12]));
        assert!(!s.equal(&[-PI, 0.0], &[PI, 0.0]));
    }
}
