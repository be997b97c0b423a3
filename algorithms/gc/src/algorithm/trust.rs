//! How far the pick trusts the raters' prediction for each problem (`pick_trust=auto`),
//! measured on problems new to the learner.
//!
//! The pick rates each candidate (the generator's output, each elite) on the problem
//! at hand, and over the newest problems of the buffer; it weighs the first by the
//! trust `λ` and the second by `1 − λ`. What the first adds is the candidate's
//! *interaction* with the problem: how much better or worse than usual the raters
//! expect it to do there, beside the other candidates. On a domain whose best
//! parameters depend on the problem (a heuristic for each maze) that prediction
//! carries over to new problems; on one where problems differ in difficulty more than
//! in what suits them (most motion-planning queries), it is noise that the pick's
//! maximum seeks out. So each call on a problem the learner has not met yet, before
//! training on it, compares the interaction the raters predicted for its parameters,
//! `u`, with the one its objective shows, `v` (both relative to the candidates the pick
//! would weigh there), and `λ` is the least-squares slope of `v` on `u`, clamped to
//! [0, 1], with older calls forgotten as the raters train and a prior of `λ = 1`
//! weighing [`PRIOR`].

use serde::{Deserialize, Serialize};

/// The weight of the prior `λ = 1`, in the squared standardised units of `u`.
const PRIOR: f64 = 1.0;
/// The weight each older call keeps per new one: a window of about 500 calls.
const KEEP: f64 = 0.998;
/// Bits of the table of problems met (a problem's hash sets one; a problem whose bit
/// is set counts as met, which a new one sharing the bit loses nothing by).
const SEEN_BITS: usize = 1 << 16;

/// The fit of `λ` and the problems met.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct TrustFit {
    /// Σ u·v and Σ u², discounted.
    suv: f64,
    suu: f64,
    /// Calls on new problems that the fit counted.
    pub samples: u64,
    /// The problems met, as bits of their hashes.
    seen: Vec<u64>,
}

impl Default for TrustFit {
    fn default() -> Self {
        TrustFit {
            suv: 0.0,
            suu: 0.0,
            samples: 0,
            seen: vec![0; SEEN_BITS / 64],
        }
    }
}

impl TrustFit {
    /// Notes the problem of `hash` as met; whether it was new.
    pub fn meet(&mut self, hash: u64) -> bool {
        if self.seen.len() != SEEN_BITS / 64 {
            self.seen = vec![0; SEEN_BITS / 64];
        }
        let bit = (hash as usize) % SEEN_BITS;
        let (word, mask) = (bit / 64, 1u64 << (bit % 64));
        let new = self.seen[word] & mask == 0;
        self.seen[word] |= mask;
        new
    }

    /// Counts a call whose predicted interaction was `u` and whose objective showed `v`.
    pub fn add(&mut self, u: f64, v: f64) {
        if !(u.is_finite() && v.is_finite()) {
            return;
        }
        self.suv = KEEP * self.suv + u * v;
        self.suu = KEEP * self.suu + u * u;
        self.samples += 1;
    }

    /// The trust: the slope of `v` on `u` with the prior, in [0, 1].
    pub fn value(&self) -> f64 {
        ((self.suv + PRIOR) / (self.suu + PRIOR)).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trust_is_the_slope_of_what_calls_showed_on_what_was_predicted() {
        let mut fit = TrustFit::default();
        assert_eq!(fit.value(), 1.0);
        // Predictions that carry over: v follows u.
        for k in 0..400 {
            let u = ((k % 7) as f64 - 3.0) * 0.2;
            fit.add(u, u);
        }
        assert!((fit.value() - 1.0).abs() < 1e-9);
        // Predictions that are noise: v does not follow u, and the trust falls.
        let mut noise = TrustFit::default();
        for k in 0..2000 {
            let u = ((k % 7) as f64 - 3.0) * 0.2;
            let v = if k % 2 == 0 { 1.0 } else { -1.0 };
            noise.add(u, v);
        }
        assert!(noise.value() < 0.1, "{}", noise.value());
        assert_eq!(noise.samples, 2000);
        // Non-finite calls count for nothing.
        noise.add(f64::NAN, 1.0);
        assert_eq!(noise.samples, 2000);
    }

    #[test]
    fn a_problem_is_new_once() {
        let mut fit = TrustFit::default();
        assert!(fit.meet(12345));
        assert!(!fit.meet(12345));
        assert!(fit.meet(54321));
    }
}
