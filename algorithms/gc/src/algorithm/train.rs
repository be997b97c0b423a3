//! One training step of GC: the critic, the generator and the temperatures
//! (`docs/original/algorithms.md` §3.3 to §3.5), on a batch from the replay buffer.

use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    util::seed,
};
use tch::{Kind, Tensor};

use super::{Gc, Net, SPREAD_EVERY};
use crate::{
    adam::Adam,
    config::{LOG_ALPHA_MAX, LOG_ALPHA_MIN},
    heads::Draw,
    rng,
};

/// The global L2 norm gradients are clipped to.
const MAX_GRAD_NORM: f64 = 1.0;

impl Gc {
    /// One step on a batch drawn from the buffer, seeded by the step counter.
    pub(super) fn train_step(&mut self) {
        let step = self.counters.steps;
        self.counters.steps += 1;
        let _rng = rng::seeded(seed::derive(self.seed, "gc/step", step));
        let mut rng = SmallRng::seed_from_u64(seed::derive(self.seed, "gc/batch", step));
        let batch = self.config.replay_batch;
        // Both networks encode the same items of each set this step; only those are
        // read from the buffer.
        let items = self.config.set_items;
        let mut columns = self.generator.encoder.kept_columns(items, &mut rng);
        let features_len: usize = columns.iter().map(|c| c.len()).sum();
        // Then the parameters and the objective.
        columns.push(self.feature_len..self.buffer.all_columns().end);
        let rows = self
            .on_device(&self.buffer.sample(batch, &columns, &mut rng))
            .view([batch as i64, (features_len + self.param_len + 1) as i64]);
        let features = rows.narrow(1, 0, features_len as i64);
        let params = rows.narrow(1, features_len as i64, self.param_len as i64);
        // With `normalize`, the critic models standardised objectives, so that the
        // generator's gradient and the entropy bonus have one scale on every domain.
        let (y_mean, y_scale) = self.standardisation();
        let y = (rows.select(1, (features_len + self.param_len) as i64) - y_mean) / y_scale;

        // Critics: maximum likelihood of the objectives (`docs/original/algorithms.md`
        // §3.3), each on the same batch; with `nll_beta`, each result's term weighted by
        // the predicted variance to that power (β-NLL), so that the mean is fitted where
        // the objective is noisy too.
        let nll_beta = self.config.nll_beta;
        let mut ll_sum = 0.0;
        for critic in &mut self.critics {
            let (loc, scale) = Gc::criticise(&critic.net, &features, items, &params);
            let log_prob = -(&y - &loc).square() / (scale.square() * 2.0)
                - scale.log()
                - 0.5 * (2.0 * std::f64::consts::PI).ln();
            let ll = log_prob.mean(Kind::Float);
            let value = ll.double_value(&[]);
            ll_sum += value;
            if value.is_finite() {
                let objective = if nll_beta > 0.0 {
                    let weight = scale.detach().square().pow_tensor_scalar(nll_beta);
                    (log_prob * weight).mean(Kind::Float)
                } else {
                    ll
                };
                step_net(
                    &mut critic.net,
                    &mut critic.adam,
                    -objective,
                    &mut self.last.skipped_steps,
                );
            }
        }
        self.last.critic_ll = ll_sum / self.critics.len() as f64;

        // Generator: the critics' lowest predicted mean plus the entropy bonus
        // (`docs/original/algorithms.md` §3.4, with one critic the original's). The
        // critics' weights are constants here: no gradient is computed for them.
        let (values, entropy) = self.sample(&features, items, Draw::Sample);
        let proposed = Gc::flatten(&values, batch);
        for critic in &mut self.critics {
            critic.net.params.set_requires_grad(false);
        }
        let predictions: Vec<Tensor> = (self.ascended().iter())
            .map(|c| Gc::criticise(&c.net, &features, items, &proposed).0)
            .collect();
        let perf = match predictions.len() {
            1 => predictions[0].shallow_clone(),
            _ => Tensor::stack(&predictions, 0).amin([0].as_slice(), false),
        };
        let alpha = self.log_alpha.exp().detach();
        let dual = (&entropy * &alpha).sum_dim_intlist(-1, false, Kind::Float);
        let finite = |t: &Tensor| t.isfinite().all().int64_value(&[]) == 1;
        self.last.perf = perf.mean(Kind::Float).double_value(&[]) * y_scale + y_mean;
        // The judge's view of the same samples, a diagnostic: at the spread's cadence,
        // not on every step.
        if let Some(judge) = self.judge().filter(|_| step.is_multiple_of(SPREAD_EVERY)) {
            let judged = Gc::criticise(&judge.net, &features, items, &proposed.detach()).0;
            self.last.judged = judged.mean(Kind::Float).double_value(&[]) * y_scale + y_mean;
        }
        if finite(&perf) && finite(&dual) {
            step_net(
                &mut self.generator,
                &mut self.generator_adam,
                (-(&perf + &dual)).mean(Kind::Float),
                &mut self.last.skipped_steps,
            );
        }
        for critic in &mut self.critics {
            critic.net.params.set_requires_grad(true);
        }
        if let Some(average) = &mut self.average {
            average.average_towards(&self.generator.params, self.config.average);
        }

        // Temperatures (`docs/original/algorithms.md` §3.5), skipped when the entropy is
        // not finite (a quirk of the original, fixed: §3.8 there).
        let entropy = entropy.detach();
        self.last.entropy = entropy.mean(Kind::Float).double_value(&[]);
        temperature_step(
            &mut self.log_alpha,
            &mut self.alpha_adam,
            &entropy,
            &self.target_entropy,
            self.config.alpha_clamp,
        );
    }
}

/// One Adam step of the temperatures `log_alpha` on `L = mean_{b,k} log_alpha_k ·
/// (H_{b,k} − H*_k)`: a temperature falls while its entropy is above target. A
/// gradient whose descent would push a temperature further outside [−50, 20] is
/// dropped (soft bounds, as the original; Adam's momentum can still carry it out),
/// and `clamp` bounds it hard. Nothing happens, and `false` is returned, when the
/// entropy is not finite: the original then turned `log_alpha` NaN for good.
pub(super) fn temperature_step(
    log_alpha: &mut Tensor,
    adam: &mut Adam,
    entropy: &Tensor,
    target: &Tensor,
    clamp: bool,
) -> bool {
    if entropy.isfinite().all().int64_value(&[]) != 1 {
        return false;
    }
    let k = target.size()[0] as f64;
    let g = (entropy - target).mean_dim([0].as_slice(), false, Kind::Float) / k;
    let outward_low = g.gt(0.0).logical_and(&log_alpha.lt(LOG_ALPHA_MIN));
    let outward_high = g.lt(0.0).logical_and(&log_alpha.gt(LOG_ALPHA_MAX));
    let g = g.masked_fill(&outward_low.logical_or(&outward_high), 0.0);
    adam.step(log_alpha, &g);
    if clamp {
        let _guard = tch::no_grad_guard();
        let clamped = log_alpha.clamp(LOG_ALPHA_MIN, LOG_ALPHA_MAX);
        log_alpha.copy_(&clamped);
    }
    true
}

/// Takes an Adam step of `net` on the gradients of `loss`, clipped; skips it (and
/// counts it) when the gradient is not finite (`docs/original/algorithms.md` §3.8,
/// fixed). The gradients are computed for `net`'s parameters alone and handed to the
/// optimizer, never accumulated into the parameters' `.grad`, so no step zeroes them.
fn step_net(net: &mut Net, adam: &mut Adam, loss: Tensor, skipped: &mut u64) {
    let grads = Tensor::run_backward(&[loss], net.params.tensors(), false, false);
    if !adam.step_params(&mut net.params, &grads, MAX_GRAD_NORM) {
        *skipped += 1;
    }
}
