//! An example of a third-party domain: `Knapsack[items]`, a greedy knapsack "planner"
//! whose parameters are one priority per item (`Interval(items)`), learned per
//! instance. It depends on `opof-sdk` alone; build it with `cargo build -p
//! opof-example-domain` and run it with
//! `opof-host probe --domain target/debug/libopof_example_domain.so`.

use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, Rng, SeedableRng},
    util::{seed, ProblemList},
    Args, Domain, DomainFactory, DomainInfo, Error, FeatureKind, FeatureSpec, Outcome,
    ParameterSpace, Parameters, Planner, Problem, ProblemSet, Result, Signature, Split, Tensor,
    Value,
};

/// `Knapsack[items=10]`: fill a knapsack of capacity 1 greedily in the order of the
/// learned priorities; the objective is the value packed, as a fraction of the total.
pub struct Knapsack {
    items: usize,
}

impl DomainFactory for Knapsack {
    fn signature() -> Signature {
        Signature::new(
            "Knapsack",
            "greedy knapsack packing in a learned priority order",
        )
        .optional("items", Value::Int(10), "items per instance")
    }

    fn create(args: &Args) -> Result<Self> {
        let items: usize = args.get("items")?;
        if items < 2 {
            bail!("Knapsack needs at least 2 items, got {items}");
        }
        Ok(Knapsack { items })
    }
}

/// Random item weights and values; the payload holds them as little-endian f32 pairs.
fn instance(items: usize, rng: &mut SmallRng) -> (Vec<f32>, Vec<f32>) {
    let weights = (0..items).map(|_| rng.gen_range(0.05..0.5)).collect();
    let values = (0..items).map(|_| rng.gen_range(0.0..1.0)).collect();
    (weights, values)
}

impl Domain for Knapsack {
    fn info(&self) -> DomainInfo {
        DomainInfo {
            spec: format!("Knapsack[items={}]", self.items),
            description: Self::signature().doc,
            parameters: vec![ParameterSpace::Interval { count: self.items }],
            features: vec![FeatureSpec {
                name: "weights and values".into(),
                kind: FeatureKind::Set {
                    n: self.items,
                    d: 2,
                },
            }],
            objective_range: [0.0, 1.0],
            defaults: None,
            references: Vec::new(),
        }
    }

    fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>> {
        let problems = (0..500u64)
            .map(|id| {
                let mut rng = SmallRng::seed_from_u64(seed::derive(0, split.as_str(), id));
                let (w, v) = instance(self.items, &mut rng);
                let pairs: Vec<f32> = w.iter().zip(&v).flat_map(|(a, b)| [*a, *b]).collect();
                Ok(Problem {
                    id,
                    features: vec![Tensor::new(vec![self.items, 2], pairs.clone())?],
                    payload: pairs.iter().flat_map(|x| x.to_le_bytes()).collect(),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Box::new(ProblemList::new(problems, split, seed)))
    }

    fn planner(&self) -> Result<Box<dyn Planner>> {
        Ok(Box::new(Greedy))
    }
}

struct Greedy;

impl Planner for Greedy {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, _seed: u64) -> Result<Outcome> {
        let pairs: Vec<f32> = problem
            .payload
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        let priority = &parameters
            .0
            .first()
            .ok_or_else(|| Error::new("no parameters"))?
            .data;
        if priority.len() * 2 != pairs.len() {
            bail!(
                "{} priorities for {} items",
                priority.len(),
                pairs.len() / 2
            );
        }
        let mut order: Vec<usize> = (0..priority.len()).collect();
        order.sort_by(|&a, &b| priority[b].total_cmp(&priority[a]));
        let (mut room, mut packed, total) =
            (1.0f32, 0.0f32, pairs.chunks(2).map(|p| p[1]).sum::<f32>());
        for i in order {
            let (w, v) = (pairs[2 * i], pairs[2 * i + 1]);
            if w <= room {
                room -= w;
                packed += v;
            }
        }
        Ok(Outcome::new((packed / total) as f64).with_metric("room_left", room as f64))
    }
}

opof_sdk::export_plugin! {
    domains: [Knapsack],
    algorithms: [],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_density_order_beats_the_reverse_order() {
        let d = Knapsack::create(&Knapsack::signature().parse("Knapsack").unwrap()).unwrap();
        let mut set = d.problem_set(Split::Test, 0).unwrap();
        let mut planner = d.planner().unwrap();
        let (mut good, mut bad) = (0.0, 0.0);
        for _ in 0..100 {
            let p = set.next(None).unwrap();
            let density: Vec<f32> = p.features[0].rows().map(|r| r[1] / r[0] / 20.0).collect();
            let max = density.iter().cloned().fold(0.0, f32::max);
            let dense =
                Tensor::new(vec![10, 1], density.iter().map(|d| d / max).collect()).unwrap();
            let sparse =
                Tensor::new(vec![10, 1], density.iter().map(|d| 1.0 - d / max).collect()).unwrap();
            good += planner
                .plan(&p, &Parameters(vec![dense]), 0)
                .unwrap()
                .objective;
            bad += planner
                .plan(&p, &Parameters(vec![sparse]), 0)
                .unwrap()
                .objective;
        }
        assert!(good > bad);
    }
}
