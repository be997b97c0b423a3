//! What the fuzz targets share: a small domain to create algorithms for, and the
//! check that a state an algorithm refuses leaves it as it was.
//!
//! Each target links at most one plugin crate: every plugin defines the same exported
//! root-module symbol, so two plugin rlibs cannot be linked into one binary.

use opof_sdk::{AlgorithmFactory, DomainInfo, ParameterSpace};

/// A domain with an interval and a simplex space.
pub fn domain() -> DomainInfo {
    opof_sdk::testing::toy_domain(
        vec![
            ParameterSpace::Interval { count: 2 },
            ParameterSpace::Simplex { count: 1, dim: 3 },
        ],
        [-1.0, 0.0],
    )
}

/// Loads `state` into a fresh `A` made from `spec`: it must load, or be refused with
/// the algorithm unchanged (never half-loaded), and never panic.
pub fn load<A: AlgorithmFactory>(spec: &str, state: &[u8]) {
    let args = A::signature().parse(spec).expect("a valid spec");
    let mut algorithm = A::create(&args, &domain(), 0).expect("created");
    let before = algorithm.save().expect("saved");
    if algorithm.load(state).is_err() {
        assert_eq!(
            algorithm.save().expect("saved"),
            before,
            "{spec} was half-loaded"
        );
    }
}
