//! Elites: the few parameter sets, of those the planner ran, that the critics rate best
//! over the buffer's problems, offered beside the generator's output for every problem.
//!
//! The generator learns a map from problems to parameters by ascending the critics,
//! a local search that can take thousands of calls to reach a region that a global,
//! unconditional search finds in hundreds. With `elites=M`, GC keeps the `M` tried
//! parameter sets the critics predict best on average over problems (refreshed every
//! [`REFRESH_EVERY`] steps from the newest [`POOL`] results and the previous elites), and
//! for each problem picks, by the critics' prediction for that problem, between the
//! generator's output and the elites: an unconditional answer, as an algorithm
//! configurator would give, where it is the better one, and the conditional one where
//! the generator knows better. `exploit` of the training calls run that pick (the others
//! sample the generator, as without elites), so the critics learn the elites' outcomes
//! on many problems and the generator learns from them; `generate` always picks.

use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    util::seed,
};
use tch::{Kind, Tensor};

use super::Gc;

/// Training steps between two refreshes of the elites.
pub(super) const REFRESH_EVERY: u64 = 50;
/// The newest results whose parameters a refresh considers (with the elites).
const POOL: usize = 256;
/// Problems from the buffer a refresh rates the pool on.
const PROBLEMS: usize = 16;

impl Gc {
    /// The critics' prediction (standardised), the lowest over critics, of each of
    /// `candidates` `(B, C, P)` for each of the problems `features` `(B, F)`; `items`
    /// as in [`crate::network::Encoder::forward`]. `(B, C)`.
    pub(super) fn rate(
        &self,
        features: &Tensor,
        items: Option<usize>,
        candidates: &Tensor,
    ) -> Tensor {
        let [b, c, p] = candidates.size()[..] else {
            unreachable!("candidates are (B, C, P)")
        };
        let predictions: Vec<Tensor> = (self.critics.iter())
            .map(|critic| {
                let net = &critic.net;
                let encoded = net.encoder.forward(&net.params, features, items);
                let e = encoded.size()[1];
                let input = Tensor::cat(
                    &[
                        encoded.unsqueeze(1).expand([b, c, e], false),
                        candidates.shallow_clone(),
                    ],
                    2,
                )
                .view([b * c, e + p]);
                net.trunk
                    .forward(&net.params, &input)
                    .select(1, 0)
                    .view([b, c])
            })
            .collect();
        match predictions.len() {
            1 => predictions.into_iter().next().expect("one critic"),
            _ => Tensor::stack(&predictions, 0).amin([0].as_slice(), false),
        }
    }

    /// The elites as a `(M, P)` tensor on the run's device (`None` before the first
    /// refresh).
    fn elite_tensor(&self) -> Option<Tensor> {
        (!self.elites.is_empty()).then(|| {
            self.on_device(&self.elites)
                .view([-1, self.param_len as i64])
        })
    }

    /// For each problem of `features` `(B, F)`, of `generated` `(B, P)` and the elites,
    /// the one the critics rate best, and whether it is an elite: `((B, P), (B,))`.
    /// Without elites, `generated` itself.
    pub(super) fn pick(&self, features: &Tensor, generated: &Tensor) -> (Tensor, Tensor) {
        let b = generated.size()[0];
        let Some(elites) = self.elite_tensor() else {
            return (
                generated.shallow_clone(),
                Tensor::zeros([b], (Kind::Bool, generated.device())),
            );
        };
        let [m, p] = elites.size()[..] else {
            unreachable!("elites are (M, P)")
        };
        let candidates = Tensor::cat(
            &[
                generated.unsqueeze(1),
                elites.unsqueeze(0).expand([b, m, p], false),
            ],
            1,
        );
        let best = self.rate(features, None, &candidates).argmax(1, false);
        let chosen = candidates
            .gather(1, &best.view([b, 1, 1]).expand([b, 1, p], false), false)
            .view([b, p]);
        (chosen, best.gt(0))
    }

    /// Rates the newest results' parameters and the elites on problems of the buffer
    /// and keeps the best `elites` of them, every [`REFRESH_EVERY`] steps.
    pub(super) fn refresh_elites(&mut self) {
        let m = self.config.elites;
        if m == 0 || !self.counters.steps.is_multiple_of(REFRESH_EVERY) || self.buffer.is_empty() {
            return;
        }
        let _guard = tch::no_grad_guard();
        let p = self.param_len;
        let mut pool = self
            .buffer
            .recent_columns(POOL, self.feature_len..self.feature_len + p);
        pool.extend_from_slice(&self.elites);
        let c = (pool.len() / p) as i64;
        let mut rng =
            SmallRng::seed_from_u64(seed::derive(self.seed, "gc/elites", self.counters.steps));
        let items = self.config.set_items;
        let columns = self.critics[0].net.encoder.kept_columns(items, &mut rng);
        let width: usize = columns.iter().map(|c| c.len()).sum();
        let features = self
            .on_device(&self.buffer.sample(PROBLEMS, &columns, &mut rng))
            .view([PROBLEMS as i64, width as i64]);
        let pool_tensor = self.on_device(&pool).view([c, p as i64]);
        let candidates = pool_tensor
            .unsqueeze(0)
            .expand([PROBLEMS as i64, c, p as i64], false);
        let score = self
            .rate(&features, items, &candidates)
            .mean_dim([0].as_slice(), false, Kind::Float)
            .to_device(tch::Device::Cpu);
        let score = Vec::<f32>::try_from(score).expect("a float vector");
        let mut order: Vec<usize> = (0..score.len()).collect();
        order.sort_by(|&a, &b| score[b].total_cmp(&score[a]));
        // The pool holds the elites' own training calls too: each set once.
        let mut kept: Vec<&[f32]> = Vec::with_capacity(m);
        for i in order {
            let row = &pool[i * p..(i + 1) * p];
            if kept.len() == m {
                break;
            }
            if !kept.contains(&row) {
                kept.push(row);
            }
        }
        self.elites = kept.concat();
    }
}
