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
//!
//! With `race`, an elite that the picks ran is rated, as an algorithm configurator
//! races its incumbent, by what its calls scored as well as by the critics: each of its
//! calls leaves a residual, its objective less what the critics predicted for that
//! problem and set before training on it, and the set's rating (over problems, and for
//! each problem) moves by the mean residual, weighted `calls` to [`PRIOR_CALLS`]. The
//! critics' optimism about a set then gives way to what the planner measured, on
//! whichever problems the set was run. Without it, the critics alone rate the sets.
//! With `debias` as well, a set's rating starts from the critics' measured optimism
//! instead of none: the mean residual of the first [`PRIOR_CALLS`] calls of every set
//! the picks ran, so that a set not yet run must be rated above a measured one by more
//! than the critics typically err on the sets they promote; and the generator's output
//! is moved by the moving mean of its own calls' residuals, so that it and the elites
//! are compared after both corrections.
//!
//! The generator explores near what it has learned; `explore` of the training calls
//! search the whole space instead, as a configurator's random configurations do: each
//! *challenger*, a uniform parameter set, runs on `explore_calls` calls (different
//! problems), and the raced challengers join the pool of the next refreshes with what
//! their calls scored, so a good region the generator would take thousands of calls to
//! reach becomes an elite after a few of them. With `explore_near`, that share of the
//! challengers is drawn near the elite rated best instead (a normal step of
//! `explore_radius` in the unit cube), as a configurator's local search draws
//! neighbours of its incumbent: the search goes on around what was found.

use std::collections::HashSet;

use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    util::seed,
};
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor};

use super::Gc;

/// The weight, in calls, of the critics' rating of an elite against the mean of its
/// calls' objectives.
const PRIOR_CALLS: f64 = 10.0;

/// Raced challengers kept for the refreshes' pool, the newest.
const RACED: usize = 64;

/// The generator's calls whose residuals its moving mean weighs, about (with `debias`).
const GENERATOR_WINDOW: u64 = 256;

/// The elites and what their calls scored.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Elites {
    /// The sets' flattened parameters, one after the other.
    pub sets: Vec<f32>,
    /// Per set, the calls that ran it and the sum of their residuals (standardised).
    pub runs: Vec<(u64, f64)>,
    /// Per set, what its measured calls move the critics' rating by (standardised).
    pub correction: Vec<f32>,
    /// The challenger whose calls are being handed out: its set, how many calls were
    /// handed out, and the residuals of those that came back.
    #[serde(default)]
    pub challenger: Option<(Vec<f32>, u64, (u64, f64))>,
    /// Challengers made so far (each one's draw is seeded by its number).
    #[serde(default)]
    pub challengers: u64,
    /// The newest [`RACED`] challengers whose calls were all handed out, with their
    /// calls' residuals.
    #[serde(default)]
    pub raced: Vec<(Vec<f32>, (u64, f64))>,
    /// The calls, and the sum of their residuals, that each elite ran while it had run
    /// fewer than [`PRIOR_CALLS`]: how far the raters misjudge a set new to the picks.
    #[serde(default)]
    pub fresh: (u64, f64),
    /// The generator's calls counted (with `debias`), and the moving mean of their
    /// residuals over about the newest [`GENERATOR_WINDOW`].
    #[serde(default)]
    pub generator: (u64, f64),
    /// Which of the sets the last refresh rated best (critics and race together).
    #[serde(default)]
    pub best: usize,
}

impl Elites {
    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.sets.is_empty()
    }

    /// How many there are.
    pub fn len(&self) -> usize {
        self.runs.len()
    }

    /// The set the last refresh rated best (`None` before the first refresh).
    pub fn best(&self) -> Option<&[f32]> {
        let p = self.sets.len().checked_div(self.len())?;
        self.sets.chunks(p).nth(self.best)
    }

    /// Whether `params` are an elite's, the challenger's or a raced one's: a call
    /// whose residual [`count`](Self::count) takes.
    pub fn tracks(&self, params: &[f32]) -> bool {
        let p = params.len();
        p > 0
            && (self.sets.chunks(p).any(|set| set == params)
                || self.challenger.iter().any(|(set, _, _)| set[..] == *params)
                || self.raced.iter().any(|(set, _)| set[..] == *params))
    }

    /// Counts a call's `residual` to the elite and the challenger (current or raced)
    /// whose parameters `params` are, if any.
    pub fn count(&mut self, params: &[f32], residual: f64) {
        let p = params.len();
        if p == 0 {
            return;
        }
        if let Some(i) = self.sets.chunks(p).position(|set| set == params) {
            if self.runs[i].0 < PRIOR_CALLS as u64 {
                self.fresh.0 += 1;
                self.fresh.1 += residual;
            }
            self.runs[i].0 += 1;
            self.runs[i].1 += residual;
        }
        let current = self.challenger.iter_mut().map(|(set, _, runs)| (set, runs));
        let raced = self.raced.iter_mut().map(|(set, runs)| (set, runs));
        for (_, runs) in current.chain(raced).filter(|(set, _)| set[..] == *params) {
            runs.0 += 1;
            runs.1 += residual;
        }
    }

    /// Counts the `residual` of a call of the generator's (neither an elite's nor a
    /// challenger's) to its moving mean.
    pub fn count_generator(&mut self, residual: f64) {
        let (calls, mean) = &mut self.generator;
        *calls += 1;
        *mean += (residual - *mean) / (*calls).min(GENERATOR_WINDOW) as f64;
    }

    /// What the race assumes of a set it has not measured, with `debias`: the mean
    /// residual of the elites' first calls, once [`PRIOR_CALLS`] are counted (0 before).
    pub fn prior(&self) -> f64 {
        let (calls, sum) = self.fresh;
        once_counted(calls, || sum / calls as f64)
    }

    /// What the generator's output is moved by, with `debias`: the moving mean of its
    /// calls' residuals, once [`PRIOR_CALLS`] are counted (0 before).
    pub fn generator_correction(&self) -> f64 {
        let (calls, mean) = self.generator;
        once_counted(calls, || mean)
    }

    /// The parameters of the next call that explores: the current challenger's,
    /// drawn by `draw` (given the challenger's number) when there is none or it has
    /// had `calls` calls handed out, which then joins the raced ones (its results still
    /// to come are counted there).
    pub fn challenge(
        &mut self,
        calls: u64,
        draw: impl FnOnce(u64) -> opof_sdk::Result<Vec<f32>>,
    ) -> opof_sdk::Result<Vec<f32>> {
        if self
            .challenger
            .as_ref()
            .is_none_or(|(_, handed, _)| *handed >= calls)
        {
            if let Some((set, _, runs)) = self.challenger.take() {
                self.raced.push((set, runs));
                if self.raced.len() > RACED {
                    self.raced.remove(0);
                }
            }
            self.challenger = Some((draw(self.challengers)?, 0, (0, 0.0)));
            self.challengers += 1;
        }
        let (set, handed, _) = self.challenger.as_mut().expect("made above");
        *handed += 1;
        Ok(set.clone())
    }
}

/// Training steps between two refreshes of the elites.
pub(super) const REFRESH_EVERY: u64 = 50;
/// The newest results whose parameters a refresh considers (with the elites).
const POOL: usize = 256;
/// Problems from the buffer a refresh rates the pool on.
const PROBLEMS: usize = 16;
/// The newest problems of the buffer a candidate of the pick is rated over, with
/// `pick_trust` below 1.
pub(super) const REFERENCE: usize = 16;

/// `value` once `calls` reach [`PRIOR_CALLS`], 0 before (too few to say anything).
fn once_counted(calls: u64, value: impl FnOnce() -> f64) -> f64 {
    if calls >= PRIOR_CALLS as u64 {
        value()
    } else {
        0.0
    }
}

/// What a set's `runs` (its calls and the sum of their residuals) move the critics'
/// rating of it by: the mean residual, weighted `calls` to [`PRIOR_CALLS`] of `prior`.
fn correction((calls, sum): (u64, f64), prior: f64) -> f64 {
    (sum + PRIOR_CALLS * prior) / (calls as f64 + PRIOR_CALLS)
}

impl Gc {
    /// The race's rating of a set it has not measured: [`Elites::prior`] with
    /// `debias`, 0 without.
    pub(super) fn race_prior(&self) -> f64 {
        if self.config.debias {
            self.elites.prior()
        } else {
            0.0
        }
    }

    /// What the pick moves the generator's output by:
    /// [`Elites::generator_correction`] with `debias`, 0 without.
    pub(super) fn generator_correction(&self) -> f64 {
        if self.config.debias {
            self.elites.generator_correction()
        } else {
            0.0
        }
    }

    /// With `keep_defaults` and the race, the planner's defaults while they are an
    /// elite whose calls the race has counted fewer than [`PRIOR_CALLS`] of: the pick
    /// runs them before the raters weigh them, so that their rating rests on what they
    /// measured, as a configurator races its first incumbent.
    pub(super) fn defaults_to_race(&self) -> Option<Vec<f32>> {
        if !(self.config.keep_defaults && self.config.race) {
            return None;
        }
        let defaults = self.default_set()?;
        let i = (self.elites.sets.chunks(self.param_len)).position(|s| s == defaults)?;
        ((self.elites.runs[i].0 as f64) < PRIOR_CALLS).then_some(defaults)
    }

    /// The planner's defaults, flattened as the elites hold sets, where the domain
    /// declares defaults of the parameters' size.
    fn default_set(&self) -> Option<Vec<f32>> {
        let set = super::flat_values(&self.domain.defaults.as_ref()?.0);
        (set.len() == self.param_len).then_some(set)
    }

    /// The raters' prediction (standardised; the judge's, or the lowest over the
    /// critics) of each of `candidates` `(B, C, P)` for each of the problems `features`
    /// `(B, F)`; `items` as in [`crate::network::Encoder::forward`]. `(B, C)`.
    pub(super) fn rate(
        &self,
        features: &Tensor,
        items: Option<usize>,
        candidates: &Tensor,
    ) -> Tensor {
        let [b, c, p] = candidates.size()[..] else {
            unreachable!("candidates are (B, C, P)")
        };
        let predictions: Vec<Tensor> = (self.raters().iter())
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
            self.on_device(&self.elites.sets)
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
        // The generator's output as the critics rate it (with `debias`, moved by its
        // calls' residuals); each elite moved by what its calls measured.
        let correction = Tensor::cat(
            &[
                self.on_device(&[self.generator_correction() as f32]),
                self.on_device(&self.elites.correction),
            ],
            0,
        );
        let rating = self.rate(features, None, &candidates);
        // Rated over problems only where the pick weighs that rating (not at the
        // default trust of 1).
        let trust = self.config.pick_trust;
        let across = (trust < 1.0)
            .then(|| self.across_problems(&candidates))
            .flatten();
        let rating = match across {
            Some(across) => rating * trust + across * (1.0 - trust),
            None => rating,
        };
        let best = (rating + correction.unsqueeze(0)).argmax(1, false);
        let chosen = candidates
            .gather(1, &best.view([b, 1, 1]).expand([b, 1, p], false), false)
            .view([b, p]);
        (chosen, best.gt(0))
    }

    /// Each of `candidates` `(B, C, P)` rated over the newest [`REFERENCE`] problems of
    /// the buffer (the mean of the raters' predictions there), `(B, C)`: what the pick
    /// weighs against the rating on each problem alone by `pick_trust`. `None` while
    /// the buffer is empty.
    fn across_problems(&self, candidates: &Tensor) -> Option<Tensor> {
        if self.buffer.is_empty() {
            return None;
        }
        let [b, c, p] = candidates.size()[..] else {
            unreachable!("candidates are (B, C, P)")
        };
        let reference = self.buffer.recent_columns(REFERENCE, 0..self.feature_len);
        let r = (reference.len() / self.feature_len) as i64;
        let reference = self
            .on_device(&reference)
            .view([r, self.feature_len as i64]);
        // Every candidate of every problem on each reference problem: (R, B·C, P).
        let all = candidates
            .reshape([1, b * c, p])
            .expand([r, b * c, p], false);
        let rated = self.rate(&reference, None, &all);
        Some(
            rated
                .mean_dim([0].as_slice(), false, Kind::Float)
                .view([b, c]),
        )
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
        // Each set once: the elites first, then the raced challengers, then the newest
        // results' sets, so that a set the race measured keeps what its calls scored
        // (its own training calls in the buffer repeat it with none).
        let mut pool = Vec::new();
        let mut runs = Vec::new();
        let mut pooled = HashSet::new();
        let newest = (self.buffer).recent_columns(POOL, self.feature_len..self.feature_len + p);
        let elites = (self.elites.sets.chunks(p)).zip(self.elites.runs.iter().copied());
        let raced = (self.elites.raced.iter()).map(|(set, raced)| (&set[..], *raced));
        for (set, measured) in elites
            .chain(raced)
            .chain(newest.chunks(p).map(|set| (set, (0, 0.0))))
        {
            if pooled.insert(set.iter().map(|x| x.to_bits()).collect::<Vec<u32>>()) {
                pool.extend_from_slice(set);
                runs.push(measured);
            }
        }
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
        let critics = Vec::<f32>::try_from(score).expect("a float vector");
        // The critics' rating, moved by what each set's calls measured (from the
        // critics' measured optimism, with `debias`).
        let prior = self.race_prior();
        let rating: Vec<f64> = (critics.iter().zip(&runs))
            .map(|(&critic, &runs)| f64::from(critic) + correction(runs, prior))
            .collect();
        let mut order: Vec<usize> = (0..rating.len()).collect();
        order.sort_by(|&a, &b| rating[b].total_cmp(&rating[a]));
        let mut kept = Elites {
            challenger: self.elites.challenger.take(),
            challengers: self.elites.challengers,
            raced: std::mem::take(&mut self.elites.raced),
            fresh: self.elites.fresh,
            generator: self.elites.generator,
            ..Elites::default()
        };
        // With measured deployment, the planner's defaults (where the domain declares
        // them) and the set measured best stay, in the last places, whatever the
        // critics rate higher: the race then deploys nothing its calls measured below
        // either. With `keep_defaults`, the defaults stay as well.
        let mut standing: Vec<Vec<f32>> = Vec::new();
        let races = self.races();
        let defaults = (races || self.config.keep_defaults)
            .then(|| self.default_set())
            .flatten();
        let incumbent = races
            .then(|| self.measured.incumbent().map(<[f32]>::to_vec))
            .flatten();
        for set in [defaults, incumbent].into_iter().flatten() {
            if set.len() == p && !standing.contains(&set) {
                standing.push(set);
            }
        }
        standing.drain(..standing.len().saturating_sub(m));
        let mut chosen = 0;
        // Each kept set's rating (a standing set outside the pool has none).
        let mut rated = Vec::new();
        let mut keep = |kept: &mut Elites, row: &[f32], i: Option<usize>| {
            kept.sets.extend_from_slice(row);
            kept.runs.push(i.map_or((0, 0.0), |i| runs[i]));
            kept.correction
                .push(i.map_or(prior, |i| rating[i] - f64::from(critics[i])) as f32);
            rated.push(i.map_or(f64::NEG_INFINITY, |i| rating[i]));
        };
        for &i in &order {
            if chosen + standing.len() == m {
                break;
            }
            let row = &pool[i * p..(i + 1) * p];
            if standing.iter().any(|s| s == row) {
                continue;
            }
            chosen += 1;
            keep(&mut kept, row, Some(i));
        }
        for set in &standing {
            // A standing set in the pool keeps what its calls scored.
            let i = order
                .iter()
                .copied()
                .find(|&i| &pool[i * p..(i + 1) * p] == set);
            keep(&mut kept, set, i);
        }
        kept.best = (0..rated.len())
            .max_by(|&a, &b| rated[a].total_cmp(&rated[b]))
            .unwrap_or(0);
        self.elites = kept;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sets_correction_moves_from_the_prior_to_its_mean_residual_with_its_calls() {
        assert_eq!(correction((0, 0.0), 0.0), 0.0);
        // Calls that scored 1.5 above the critics' predictions, on average.
        let even = correction((PRIOR_CALLS as u64, 1.5 * PRIOR_CALLS), 0.0);
        assert!((even - 0.75).abs() < 1e-12, "{even}");
        let many = correction((100_000, 1.5 * 100_000.0), 0.0);
        assert!((many - 1.5).abs() < 1e-3, "{many}");
        // From a prior of -0.5: that alone without calls, halfway at PRIOR_CALLS.
        assert_eq!(correction((0, 0.0), -0.5), -0.5);
        let even = correction((PRIOR_CALLS as u64, 1.5 * PRIOR_CALLS), -0.5);
        assert!((even - 0.5).abs() < 1e-12, "{even}");
    }

    #[test]
    fn the_prior_is_the_mean_residual_of_each_elites_first_calls() {
        let mut e = Elites {
            sets: vec![0.0, 1.0, 1.0, 0.0],
            runs: vec![(0, 0.0); 2],
            correction: vec![0.0; 2],
            ..Elites::default()
        };
        // The first set's first PRIOR_CALLS calls at -1 count, its later ones at +5 do
        // not; nothing counts before PRIOR_CALLS such calls.
        for k in 0..PRIOR_CALLS as usize - 1 {
            e.count(&[0.0, 1.0], -1.0);
            assert_eq!(e.fresh, (k as u64 + 1, -(k as f64 + 1.0)));
            assert_eq!(e.prior(), 0.0);
        }
        e.count(&[0.0, 1.0], -1.0);
        assert_eq!(e.prior(), -1.0);
        e.count(&[0.0, 1.0], 5.0);
        assert_eq!(e.prior(), -1.0);
        assert_eq!(e.runs[0], (PRIOR_CALLS as u64 + 1, 5.0 - PRIOR_CALLS));
        // The second set's first call counts.
        e.count(&[1.0, 0.0], 1.0);
        let n = PRIOR_CALLS + 1.0;
        assert!((e.prior() - (1.0 - PRIOR_CALLS) / n).abs() < 1e-12);
    }

    #[test]
    fn the_generators_correction_is_the_moving_mean_of_its_residuals() {
        let mut e = Elites::default();
        for _ in 0..PRIOR_CALLS as usize - 1 {
            e.count_generator(-2.0);
        }
        assert_eq!(e.generator_correction(), 0.0, "too few calls");
        e.count_generator(-2.0);
        assert!((e.generator_correction() + 2.0).abs() < 1e-12);
        // Past the window, the newest calls weigh: after many at +1, about +1.
        for _ in 0..20 * GENERATOR_WINDOW {
            e.count_generator(1.0);
        }
        assert!((e.generator_correction() - 1.0).abs() < 1e-6);
    }
}
