//! Helpers for a plugin's own tests, standing in for what the host provides.

use crate::{Domain, Error, Outcome, PlannerCall, Planners, Result};

/// [`Planners`] made from a domain's own planners on `threads` threads of this process:
/// what the host lends [`Domain::evaluate`], for testing a domain without the host.
pub struct ThreadPlanners<'a> {
    domain: &'a dyn Domain,
    threads: usize,
}

impl<'a> ThreadPlanners<'a> {
    /// The planners of `domain`, `threads` of them (at least one).
    pub fn new(domain: &'a dyn Domain, threads: usize) -> Self {
        ThreadPlanners {
            domain,
            threads: threads.max(1),
        }
    }
}

impl Planners for ThreadPlanners<'_> {
    fn plan(&mut self, calls: &[PlannerCall]) -> Vec<Result<Outcome>> {
        let chunk = calls.len().div_ceil(self.threads).max(1);
        let domain = self.domain;
        std::thread::scope(|scope| {
            let handles: Vec<_> = (calls.chunks(chunk))
                .map(|calls| {
                    let handle = scope.spawn(move || match domain.planner() {
                        Ok(mut planner) => (calls.iter())
                            .map(|c| planner.plan(&c.problem, &c.parameters, c.seed))
                            .collect(),
                        Err(e) => calls.iter().map(|_| Err(e.clone())).collect::<Vec<_>>(),
                    });
                    (calls.len(), handle)
                })
                .collect();
            (handles.into_iter())
                .flat_map(|(n, h)| {
                    h.join().unwrap_or_else(|_| {
                        (0..n)
                            .map(|_| Err(Error::new("a planner thread panicked")))
                            .collect()
                    })
                })
                .collect()
        })
    }
}

/// A domain's info for an algorithm's own tests: the spec `Toy`, the given parameter
/// spaces and objective range, and one flat feature `x` of length 1.
pub fn toy_domain(
    parameters: Vec<crate::ParameterSpace>,
    objective_range: [f64; 2],
) -> crate::DomainInfo {
    crate::DomainInfo {
        spec: "Toy".into(),
        description: String::new(),
        parameters,
        features: vec![crate::FeatureSpec {
            name: "x".into(),
            kind: crate::FeatureKind::Flat { len: 1 },
        }],
        objective_range,
        defaults: None,
        references: Vec::new(),
    }
}
