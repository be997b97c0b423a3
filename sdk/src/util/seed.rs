//! Deterministic seed derivation, so every worker, problem set and planner call gets
//! its own independent stream from one run seed.

/// Mixes `seed` with a stream label and an index into a new, well-scrambled seed
/// (SplitMix64 finalisation applied twice).
///
/// ```
/// use opof_sdk::util::seed::derive;
/// assert_ne!(derive(1, "worker", 0), derive(1, "worker", 1));
/// assert_eq!(derive(1, "worker", 0), derive(1, "worker", 0));
/// ```
pub fn derive(seed: u64, stream: &str, index: u64) -> u64 {
    let mut h = seed ^ 0x6a09_e667_f3bc_c908;
    for byte in stream.bytes() {
        h = splitmix(h ^ byte as u64);
    }
    splitmix(splitmix(h ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15)))
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ() {
        assert_ne!(derive(7, "train", 0), derive(7, "test", 0));
        assert_ne!(derive(7, "train", 0), derive(8, "train", 0));
    }
}
