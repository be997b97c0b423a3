//! Held-out problems (`holdout`): a share of the problems whose calls race the answers
//! `generate` can give and whose results never reach training.
//!
//! Which problems: a hash of a problem's features under the run's seed, so that a
//! problem met again is held out again; but the first [`FIRST_TRAINED`] distinct
//! problems always train, and a problem once trained on is never held out after, so
//! that a domain with a handful of problems trains on all of them and a held-out
//! tally never counts a problem the learner has seen. The problems trained on are
//! remembered up to [`REMEMBERED`] of them; past that the hash alone decides, which is
//! the same decision for every problem not remembered (none of them was trained on
//! while its hash said "held out").

use std::collections::BTreeSet;

use opof_sdk::util::seed;
use serde::{Deserialize, Serialize};

/// Distinct problems that train before any is held out.
pub(super) const FIRST_TRAINED: usize = 32;
/// Problems trained on that are remembered, at most.
const REMEMBERED: usize = 4096;

/// The problems trained on so far (their hashes), up to [`REMEMBERED`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Holdout {
    trained: BTreeSet<u64>,
}

/// A problem's hash: FNV-1a over its feature values' bits, scrambled with the seed.
pub(super) fn problem_hash(seed: u64, features: &[f32]) -> u64 {
    let fnv = (features.iter()).fold(0xcbf2_9ce4_8422_2325_u64, |h, v| {
        (h ^ v.to_bits() as u64).wrapping_mul(0x0100_0000_01b3)
    });
    seed::derive(seed, "gc/holdout", fnv)
}

impl Holdout {
    /// Whether the problem of `hash` is held out, with a share `share` of problems
    /// held out.
    pub fn is_held(&self, share: f64, hash: u64) -> bool {
        let u = (hash >> 11) as f64 / (1u64 << 53) as f64;
        share > 0.0
            && u < share
            && self.trained.len() >= FIRST_TRAINED
            && !self.trained.contains(&hash)
    }

    /// Decides for a problem about to be proposed: whether it is held out; a problem
    /// that is not is remembered as trained on.
    pub fn assign(&mut self, share: f64, hash: u64) -> bool {
        let held = self.is_held(share, hash);
        if !held && share > 0.0 && self.trained.len() < REMEMBERED {
            self.trained.insert(hash);
        }
        held
    }

    /// Problems remembered as trained on.
    #[cfg(test)]
    pub fn trained(&self) -> usize {
        self.trained.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_problems_train_and_a_trained_problem_is_never_held_out() {
        let mut h = Holdout::default();
        let hashes: Vec<u64> = (0..2000).map(|i| problem_hash(7, &[i as f32])).collect();
        // The first distinct problems all train, whatever their hash.
        for &x in &hashes[..FIRST_TRAINED] {
            assert!(!h.assign(0.5, x));
        }
        for &x in &hashes[..FIRST_TRAINED] {
            assert!(!h.assign(0.5, x), "a trained problem met again trains");
        }
        // Then about the share asked for is held out, each the same when met again.
        let held: Vec<bool> = hashes[FIRST_TRAINED..]
            .iter()
            .map(|&x| h.assign(0.5, x))
            .collect();
        let share = held.iter().filter(|&&b| b).count() as f64 / held.len() as f64;
        assert!((0.45..0.55).contains(&share), "{share}");
        for (&x, &was) in hashes[FIRST_TRAINED..].iter().zip(&held) {
            assert_eq!(h.assign(0.5, x), was);
        }
        // A domain of a few problems trains on all of them.
        let mut few = Holdout::default();
        for _ in 0..10 {
            for &x in &hashes[..5] {
                assert!(!few.assign(0.9, x));
            }
        }
        // Without a share nothing is held out or remembered.
        let mut none = Holdout::default();
        assert!(hashes.iter().all(|&x| !none.assign(0.0, x)));
        assert_eq!(none.trained(), 0);
    }

    #[test]
    fn past_the_remembered_problems_the_hash_alone_decides() {
        let mut h = Holdout::default();
        let mut held_before = Vec::new();
        for i in 0..20_000 {
            let x = problem_hash(3, &[i as f32, 1.0]);
            held_before.push((x, h.assign(0.2, x)));
        }
        assert_eq!(h.trained(), REMEMBERED);
        for (x, was) in held_before {
            assert_eq!(h.assign(0.2, x), was, "a problem's lot does not change");
        }
    }
}
