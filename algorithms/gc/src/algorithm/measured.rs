//! Measured deployment (`deploy=measured`): what `generate` gives is chosen by what the
//! planner measured, not by the critics alone.
//!
//! The critics' per-problem pick between the generator's output and the elites errs
//! where the critics do, and the generator climbs to where they err upwards: a pick the
//! critics like can score well below a set that an algorithm configurator, racing sets
//! on planner calls, would have kept. With `deploy=measured`, the training calls of the
//! `exploit` share run, in turn, each of the answers `generate` could give: the
//! deployed generator's output, the critics' pick, and each elite (one set for every
//! problem, as a configurator's incumbent). `generate` gives the answer measured best
//! of those with at least [`MIN_CALLS`] calls, and the critics' pick before any is. The
//! set measured best (the incumbent, as a configurator calls it) stays an elite,
//! whatever the critics rate higher, until another answer's calls beat it.
//!
//! How the answers are compared: the calls come on the problems as the domain draws
//! them, and where a problem comes back it runs the answer whose turn it is then, so
//! the same problem is planned with several answers. Planning a hard problem costs
//! every answer alike, so each answer's level is estimated with each problem's own
//! level taken out: an additive model, objective = problem level + answer level +
//! noise, the problem levels shrunk towards zero as a random effect whose spread is
//! estimated from the calls themselves (the within-problem and between-problem variance
//! components). Where no problem comes back, the model is each answer's plain mean;
//! where the problems explain most of the spread of the objectives (motion planning
//! times), answers are compared on the problems they share, with that spread removed.
//! The generator's and the pick's calls weigh less as they age (they change as GC
//! trains), an elite's weigh alike.
//!
//! With `holdout`, the calls on held-out problems run the answers instead, and the race
//! counts only theirs (`holdout.rs`): what carried over to problems the learner never
//! trained on.

use std::collections::{HashMap, VecDeque};

use opof_sdk::Result;
use serde::{Deserialize, Serialize};
use tch::Tensor;

use super::Gc;

/// Calls an answer needs before its level is trusted.
pub(super) const MIN_CALLS: f64 = 30.0;

/// The weight the generator's and the pick's calls keep per newer call of the same
/// answer: a window of about 100 calls.
const KEEP: f64 = 0.99;

/// Elite sets whose calls are kept, so that a set that leaves the elites and comes
/// back keeps its calls; when more have been run, the one with the fewest calls (the
/// oldest of those) goes, with its calls.
const SETS: usize = 64;

/// Raced calls kept, the newest.
const RUNS: usize = 4096;

/// Calls handed out whose results are awaited, at most (older ones are forgotten: a
/// result that does not come back must not hold memory).
const PENDING: usize = 4096;

/// Rounds of the additive model's fit.
const FIT_ROUNDS: usize = 25;

/// One of the answers `generate` can give.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) enum Answer {
    /// The deployed generator's output.
    Generator,
    /// The critics' pick of the generator's output and the elites, per problem.
    Pick,
    /// One elite set, for every problem.
    Elite(Vec<f32>),
}

/// Which answer a raced call ran: an elite by its set's number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
enum Key {
    Generator,
    Pick,
    Set(u64),
}

/// A raced call's result: its problem (the hash of its features), the answer it ran
/// and its objective.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Run {
    problem: u64,
    key: Key,
    objective: f64,
}

/// An answer's estimated level and the weight of its calls.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Level {
    mean: f64,
    weight: f64,
}

impl Level {
    /// The level, where at least [`MIN_CALLS`] calls weigh in.
    fn trusted(&self) -> Option<f64> {
        (self.weight >= MIN_CALLS).then_some(self.mean)
    }
}

/// The raced calls' results, and the calls whose results are awaited.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Measured {
    /// Elite sets that have run, with their numbers, the newest last.
    #[serde(default)]
    raced_sets: Vec<(Vec<f32>, u64)>,
    /// The number the next new set gets.
    #[serde(default)]
    next_set: u64,
    /// The results of raced calls, oldest first.
    #[serde(default)]
    runs: VecDeque<Run>,
    /// Calls handed out and not come back: their parameters, their problem and which
    /// answer they measure.
    #[serde(default)]
    awaiting: Vec<(Vec<f32>, u64, Answer)>,
    /// Exploit calls handed out: the turn of the next.
    #[serde(default)]
    turns: u64,
}

/// Each key's level under the additive model fitted to `runs`.
fn fit(runs: &VecDeque<Run>) -> HashMap<Key, Level> {
    // Indices of problems and keys in order of first appearance, so that every sum
    // runs in the runs' order and the fit is the same on every machine.
    let (mut problems, mut keys) = (HashMap::new(), HashMap::new());
    let mut key_list = Vec::new();
    let (mut pi, mut ki) = (
        Vec::with_capacity(runs.len()),
        Vec::with_capacity(runs.len()),
    );
    for run in runs {
        let np = problems.len();
        pi.push(*problems.entry(run.problem).or_insert(np));
        let nk = keys.len();
        ki.push(*keys.entry(run.key).or_insert_with(|| {
            key_list.push(run.key);
            nk
        }));
    }
    // The generator's and the pick's calls weigh KEEP per newer call of theirs.
    let mut weights = vec![1.0; runs.len()];
    let mut newer = vec![0i32; key_list.len()];
    for (i, run) in runs.iter().enumerate().rev() {
        if matches!(run.key, Key::Generator | Key::Pick) {
            weights[i] = KEEP.powi(newer[ki[i]]);
            newer[ki[i]] += 1;
        }
    }
    let y: Vec<f64> = runs.iter().map(|r| r.objective).collect();
    let (n_p, n_k) = (problems.len(), key_list.len());
    let mut level = vec![0.0; n_k];
    let mut problem_level = vec![0.0; n_p];
    let mut key_weight = vec![0.0; n_k];
    let mut problem_calls = vec![0usize; n_p];
    for i in 0..runs.len() {
        key_weight[ki[i]] += weights[i];
        problem_calls[pi[i]] += 1;
    }
    for _ in 0..FIT_ROUNDS {
        // Each answer's level, with the problems' levels taken out.
        let mut sum = vec![0.0; n_k];
        for i in 0..runs.len() {
            sum[ki[i]] += weights[i] * (y[i] - problem_level[pi[i]]);
        }
        for k in 0..n_k {
            level[k] = sum[k] / key_weight[k];
        }
        // The variance components of what the answers leave: within the problems
        // met more than once, and in all.
        let r: Vec<f64> = (0..runs.len()).map(|i| y[i] - level[ki[i]]).collect();
        let (mut p_sum, mut p_sq) = (vec![0.0; n_p], vec![0.0; n_p]);
        for i in 0..runs.len() {
            p_sum[pi[i]] += r[i];
            p_sq[pi[i]] += r[i] * r[i];
        }
        let (mut within, mut dof) = (0.0, 0usize);
        for p in 0..n_p {
            if problem_calls[p] > 1 {
                let n = problem_calls[p] as f64;
                within += p_sq[p] - p_sum[p] * p_sum[p] / n;
                dof += problem_calls[p] - 1;
            }
        }
        let n = runs.len() as f64;
        let total = if n > 1.0 {
            let mean = r.iter().sum::<f64>() / n;
            r.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        let within = if dof > 0 {
            within / dof as f64
        } else {
            f64::NAN
        };
        let between = total - within;
        // No problem met twice, or problems that explain nothing: plain means.
        if between.is_nan() || between <= 0.0 {
            problem_level.iter_mut().for_each(|v| *v = 0.0);
            continue;
        }
        // Each problem's level: its calls' mean of what the answers leave, shrunk
        // towards zero by the share of noise.
        let shrink = within / between;
        let (mut w_sum, mut w_r) = (vec![0.0; n_p], vec![0.0; n_p]);
        for i in 0..runs.len() {
            w_sum[pi[i]] += weights[i];
            w_r[pi[i]] += weights[i] * r[i];
        }
        for p in 0..n_p {
            problem_level[p] = w_r[p] / (w_sum[p] + shrink);
        }
    }
    (key_list.into_iter().enumerate())
        .map(|(k, key)| {
            let l = Level {
                mean: level[k],
                weight: key_weight[k],
            };
            (key, l)
        })
        .collect()
}

impl Measured {
    /// The answer the next exploit call measures, in turn over the generator, the pick
    /// and `elites` (flattened sets of `p` values).
    pub fn next_turn(&mut self, elites: &[f32], p: usize) -> Answer {
        let m = elites.len() / p.max(1);
        let turn = (self.turns % (2 + m as u64)) as usize;
        self.turns += 1;
        match turn {
            0 => Answer::Generator,
            1 => Answer::Pick,
            k => Answer::Elite(elites[(k - 2) * p..(k - 1) * p].to_vec()),
        }
    }

    /// Notes a call handed out: `params` on the problem of hash `problem` will measure
    /// `answer`.
    pub fn hand_out(&mut self, params: Vec<f32>, problem: u64, answer: Answer) {
        if self.awaiting.len() == PENDING {
            self.awaiting.remove(0);
        }
        self.awaiting.push((params, problem, answer));
    }

    /// The calls handed out whose results are awaited, oldest first: their parameters
    /// and the answers they measure.
    #[cfg(test)]
    pub fn awaited(&self) -> Vec<(Vec<f32>, Answer)> {
        (self.awaiting.iter())
            .map(|(params, _, answer)| (params.clone(), answer.clone()))
            .collect()
    }

    /// The number of an elite set, given it if it has none; a set dropped for it takes
    /// its calls along.
    fn set_key(&mut self, set: Vec<f32>) -> Key {
        if let Some((_, n)) = self.raced_sets.iter().find(|(s, _)| *s == set) {
            return Key::Set(*n);
        }
        if self.raced_sets.len() == SETS {
            let calls = |n: u64| self.runs.iter().filter(|r| r.key == Key::Set(n)).count();
            let fewest = (self.raced_sets.iter().enumerate())
                .min_by_key(|(_, (_, n))| calls(*n))
                .map_or(0, |(i, _)| i);
            let (_, gone) = self.raced_sets.remove(fewest);
            self.runs.retain(|r| r.key != Key::Set(gone));
        }
        let n = self.next_set;
        self.next_set += 1;
        self.raced_sets.push((set, n));
        Key::Set(n)
    }

    /// Counts a result against the answer its call measures, if it measures one.
    pub fn count(&mut self, params: &[f32], objective: f64) {
        let Some(i) = self.awaiting.iter().position(|(p, _, _)| p == params) else {
            return;
        };
        let (_, problem, answer) = self.awaiting.remove(i);
        let key = match answer {
            Answer::Generator => Key::Generator,
            Answer::Pick => Key::Pick,
            Answer::Elite(set) => self.set_key(set),
        };
        if self.runs.len() == RUNS {
            self.runs.pop_front();
        }
        self.runs.push_back(Run {
            problem,
            key,
            objective,
        });
    }

    /// The set's number, if it has run.
    fn number_of(&self, set: &[f32]) -> Option<u64> {
        (self.raced_sets.iter())
            .find(|(s, _)| s == set)
            .map(|(_, n)| *n)
    }

    /// The set measured best of those run as elites on at least [`MIN_CALLS`] calls.
    pub fn incumbent(&self) -> Option<&[f32]> {
        let levels = fit(&self.runs);
        (self.raced_sets.iter())
            .filter_map(|(set, n)| Some((set, levels.get(&Key::Set(*n))?.trusted()?)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(set, _)| set.as_slice())
    }

    /// The answer with the best measured level among the generator, the pick and
    /// `elites` (flattened sets of `p` values), with that level; `None` while no answer
    /// has [`MIN_CALLS`] calls.
    pub fn best(&self, elites: &[f32], p: usize) -> Option<(Answer, f64)> {
        let levels = fit(&self.runs);
        let level = |key: Key| levels.get(&key).and_then(Level::trusted);
        let of_sets = elites.chunks(p.max(1)).filter_map(|set| {
            let n = self.number_of(set)?;
            Some((Answer::Elite(set.to_vec()), level(Key::Set(n))?))
        });
        [
            level(Key::Generator).map(|m| (Answer::Generator, m)),
            level(Key::Pick).map(|m| (Answer::Pick, m)),
        ]
        .into_iter()
        .flatten()
        .chain(of_sets)
        .max_by(|a, b| a.1.total_cmp(&b.1))
    }
}

impl Gc {
    /// `proposed` `(B, P)` for the problems `features` `(B, F)`, with each row where
    /// `race` holds replaced by the answer whose turn it is; and those rows with their
    /// answers.
    pub(super) fn measure_answers(
        &mut self,
        features: &Tensor,
        proposed: &Tensor,
        race: &[bool],
    ) -> Result<(Tensor, Vec<(usize, Answer)>)> {
        let (n, p) = (race.len(), self.param_len);
        let (values, _) = self.sample_with(self.deployed(), features, None, self.config.draw);
        let generated = Gc::flatten(&values, n);
        let (picked, _) = self.pick(features, &generated);
        let (mut rows, generated, picked) = (
            Gc::values_of(proposed)?,
            Gc::values_of(&generated)?,
            Gc::values_of(&picked)?,
        );
        let mut answers = Vec::new();
        for i in (0..n).filter(|&i| race[i]) {
            let answer = self.measured.next_turn(&self.elites.sets, p);
            let row = match &answer {
                Answer::Generator => &generated[i * p..(i + 1) * p],
                Answer::Pick => &picked[i * p..(i + 1) * p],
                Answer::Elite(set) => set.as_slice(),
            };
            rows[i * p..(i + 1) * p].copy_from_slice(row);
            answers.push((i, answer));
        }
        Ok((self.on_device(&rows).view([n as i64, p as i64]), answers))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_go_round_the_generator_the_pick_and_each_elite() {
        let mut m = Measured::default();
        let elites = [1.0, 2.0, 3.0, 4.0];
        let turns: Vec<Answer> = (0..5).map(|_| m.next_turn(&elites, 2)).collect();
        assert_eq!(
            turns,
            [
                Answer::Generator,
                Answer::Pick,
                Answer::Elite(vec![1.0, 2.0]),
                Answer::Elite(vec![3.0, 4.0]),
                Answer::Generator,
            ]
        );
    }

    #[test]
    fn the_best_measured_answer_wins_once_it_has_enough_calls() {
        let mut m = Measured::default();
        let elites = [0.5_f32, 0.5];
        assert_eq!(m.best(&elites, 2), None);
        for k in 0..40 {
            // The generator scores 1, the pick 2 and the elite 3, each on its calls
            // (of problem k: they share the problems).
            m.hand_out(vec![k as f32, 0.0], k, Answer::Generator);
            m.hand_out(vec![k as f32, 1.0], k, Answer::Pick);
            m.count(&[k as f32, 0.0], 1.0);
            m.count(&[k as f32, 1.0], 2.0);
            if k < 29 {
                m.hand_out(elites.to_vec(), k, Answer::Elite(elites.to_vec()));
                m.count(&elites, 3.0);
            }
        }
        // The elite has 29 calls, one short: the pick is best of those measured.
        let (answer, mean) = m.best(&elites, 2).unwrap();
        assert_eq!(answer, Answer::Pick);
        assert!((mean - 2.0).abs() < 1e-9);
        m.hand_out(elites.to_vec(), 29, Answer::Elite(elites.to_vec()));
        m.count(&elites, 3.0);
        let (answer, mean) = m.best(&elites, 2).unwrap();
        assert_eq!(answer, Answer::Elite(vec![0.5, 0.5]));
        assert!((mean - 3.0).abs() < 1e-9);
        // A set that is no longer an elite is not given.
        assert_eq!(m.best(&[9.0, 9.0], 2).unwrap().0, Answer::Pick);
    }

    /// A race of two sets on problems of levels 0 to 9.9 (planning times, negated), the
    /// better set by 0.1 drawn on the harder problems, each problem planned twice.
    fn race_on_unequal_problems(noise: f64) -> Measured {
        let (good, bad) = (vec![1.0_f32], vec![2.0_f32]);
        let mut m = Measured::default();
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut normal = || {
            // A sum of uniforms, about normal, from an xorshift.
            (0..12)
                .map(|_| {
                    rng ^= rng << 13;
                    rng ^= rng >> 7;
                    rng ^= rng << 17;
                    (rng >> 11) as f64 / (1u64 << 53) as f64
                })
                .sum::<f64>()
                - 6.0
        };
        for problem in 0..100u64 {
            let level = -(problem as f64) * 0.1;
            // The good set runs twice on the hard half, once on the easy half; the bad
            // set the other way round.
            let hard = problem >= 50;
            let (n_good, n_bad) = if hard { (2, 1) } else { (1, 2) };
            for (set, calls, own) in [(&good, n_good, 0.1), (&bad, n_bad, 0.0)] {
                for _ in 0..calls {
                    m.hand_out(set.clone(), problem, Answer::Elite(set.clone()));
                    m.count(set, level + own + noise * normal());
                }
            }
        }
        m
    }

    #[test]
    fn answers_are_compared_on_the_problems_they_share() {
        let m = race_on_unequal_problems(0.05);
        let levels = fit(&m.runs);
        let good = levels[&Key::Set(0)].mean;
        let bad = levels[&Key::Set(1)].mean;
        // Plain means would rank the bad set first by about 1.6 (its calls are on the
        // easy problems); with the problems' levels taken out, the good set leads by
        // about its 0.1.
        assert!((good - bad - 0.1).abs() < 0.03, "{good} {bad}");
        assert_eq!(m.incumbent(), Some([1.0_f32].as_slice()));
        assert_eq!(m.best(&[1.0, 2.0], 1).unwrap().0, Answer::Elite(vec![1.0]));
    }

    #[test]
    fn where_no_problem_comes_back_the_levels_are_plain_means() {
        let mut m = Measured::default();
        for k in 0..60u64 {
            let set = vec![(k % 2) as f32];
            m.hand_out(set.clone(), k, Answer::Elite(set.clone()));
            m.count(&set, k as f64 + (k % 2) as f64);
        }
        let levels = fit(&m.runs);
        // Even k: 0, 2, ..., 58, mean 29; odd k: 2, 4, ..., 60, mean 31.
        assert!((levels[&Key::Set(0)].mean - 29.0).abs() < 1e-9);
        assert!((levels[&Key::Set(1)].mean - 31.0).abs() < 1e-9);
        assert_eq!(levels[&Key::Set(1)].weight, 30.0);
    }

    #[test]
    fn the_generators_calls_weigh_less_as_they_age() {
        let mut m = Measured::default();
        for k in 0..300u64 {
            m.hand_out(vec![k as f32], k, Answer::Generator);
            // The generator scored 0 for its first 200 calls, then 1.
            m.count(&[k as f32], if k < 200 { 0.0 } else { 1.0 });
        }
        let level = fit(&m.runs)[&Key::Generator];
        assert!(level.mean > 0.6, "{level:?}");
        assert!((level.weight - (1.0 - KEEP.powi(300)) / (1.0 - KEEP)).abs() < 1e-6);
    }

    #[test]
    fn a_dropped_set_takes_its_calls_along() {
        let mut m = Measured::default();
        for n in 0..=SETS as u64 {
            let set = vec![n as f32];
            // Set 0 runs once, every other twice.
            for k in 0..if n == 0 { 1 } else { 2 } {
                m.hand_out(set.clone(), k, Answer::Elite(set.clone()));
                m.count(&set, 1.0);
            }
        }
        assert_eq!(m.raced_sets.len(), SETS);
        assert_eq!(m.number_of(&[0.0]), None);
        assert!(m.runs.iter().all(|r| r.key != Key::Set(0)));
        assert_eq!(m.runs.len(), 2 * SETS);
    }

    #[test]
    fn a_result_that_no_call_awaits_counts_for_nothing() {
        let mut m = Measured::default();
        m.hand_out(vec![1.0], 0, Answer::Generator);
        m.count(&[2.0], 5.0);
        m.count(&[1.0], 5.0);
        m.count(&[1.0], 5.0);
        assert_eq!(m.runs.len(), 1);
        assert!(m.awaiting.is_empty());
    }
}
