//! Measured deployment (`deploy=measured`): what `generate` gives is chosen by what the
//! planner measured, not by the critics alone.
//!
//! The critics' per-problem pick between the generator's output and the elites errs
//! where the critics do, and the generator climbs to where they err upwards: a pick the
//! critics like can score well below a set that an algorithm configurator, racing sets
//! on planner calls, would have kept. With `deploy=measured`, the training calls of the
//! `exploit` share run, in turn, each of the answers `generate` could give: the
//! deployed generator's output, the critics' pick, and each elite (one set for every
//! problem, as a configurator's incumbent). Each answer keeps a tally of its calls'
//! objectives, drawn on the problems as they come, so that the tallies compare the
//! answers on the same problems; the generator's and the pick's tallies forget their
//! older calls (they change as GC trains), an elite's keeps all of them. `generate`
//! gives the answer with the best mean of those measured on at least
//! [`MIN_CALLS`] calls, and the critics' pick before any is. The set measured best
//! (the incumbent, as a configurator calls it) stays an elite, whatever the critics
//! rate higher, until another answer's calls beat it.
//!
//! With `holdout`, the calls on held-out problems run the answers instead, and the
//! tallies count only theirs (`holdout.rs`): what carried over to problems the learner
//! never trained on.

use opof_sdk::Result;
use serde::{Deserialize, Serialize};
use tch::Tensor;

use super::Gc;

/// Calls an answer needs before its mean is trusted.
pub(super) const MIN_CALLS: f64 = 30.0;

/// The weight the generator's and the pick's tallies keep of their older calls, per
/// new call: a window of about 100 calls.
const KEEP: f64 = 0.99;

/// Elite sets whose tallies are kept, so that a set that leaves the elites and comes
/// back keeps its calls; when more have been run, the one with the fewest calls (the
/// oldest of those) goes.
const SETS: usize = 64;

/// Calls handed out whose results are awaited, at most (older ones are forgotten: a
/// result that does not come back must not hold memory).
const PENDING: usize = 4096;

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

/// What an answer's calls scored: a sum and a weight (both discounted for the
/// generator and the pick).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Tally {
    sum: f64,
    weight: f64,
}

impl Tally {
    fn add(&mut self, objective: f64, keep: f64) {
        self.sum = self.sum * keep + objective;
        self.weight = self.weight * keep + 1.0;
    }

    /// The mean, where at least [`MIN_CALLS`] calls weigh in.
    pub fn mean(&self) -> Option<f64> {
        (self.weight >= MIN_CALLS).then(|| self.sum / self.weight)
    }
}

/// The answers' tallies, and the calls whose results are awaited.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Measured {
    generator: Tally,
    pick: Tally,
    /// Elite sets' tallies, the newest last.
    sets: Vec<(Vec<f32>, Tally)>,
    /// Calls handed out and not come back: their parameters and which answer they
    /// measure.
    pending: Vec<(Vec<f32>, Answer)>,
    /// Exploit calls handed out: the turn of the next.
    turns: u64,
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

    /// Notes a call handed out: `params` will measure `answer`.
    pub fn hand_out(&mut self, params: Vec<f32>, answer: Answer) {
        if self.pending.len() == PENDING {
            self.pending.remove(0);
        }
        self.pending.push((params, answer));
    }

    /// The calls handed out whose results are awaited, oldest first: their parameters
    /// and the answers they measure.
    #[cfg(test)]
    pub fn awaited(&self) -> &[(Vec<f32>, Answer)] {
        &self.pending
    }

    /// Counts a result against the answer its call measures, if it measures one.
    pub fn count(&mut self, params: &[f32], objective: f64) {
        let Some(i) = self.pending.iter().position(|(p, _)| p == params) else {
            return;
        };
        match self.pending.remove(i).1 {
            Answer::Generator => self.generator.add(objective, KEEP),
            Answer::Pick => self.pick.add(objective, KEEP),
            Answer::Elite(set) => {
                let at = match self.sets.iter().position(|(s, _)| *s == set) {
                    Some(at) => at,
                    None => {
                        if self.sets.len() == SETS {
                            let fewest = (self.sets.iter().enumerate())
                                .min_by(|a, b| a.1 .1.weight.total_cmp(&b.1 .1.weight))
                                .map_or(0, |(i, _)| i);
                            self.sets.remove(fewest);
                        }
                        self.sets.push((set, Tally::default()));
                        self.sets.len() - 1
                    }
                };
                self.sets[at].1.add(objective, 1.0);
            }
        }
    }

    /// The set measured best of those run as elites on at least [`MIN_CALLS`] calls.
    pub fn incumbent(&self) -> Option<&[f32]> {
        (self.sets.iter())
            .filter_map(|(set, tally)| Some((set, tally.mean()?)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(set, _)| set.as_slice())
    }

    /// The answer with the best measured mean among the generator, the pick and
    /// `elites` (flattened sets of `p` values), with that mean; `None` while no answer
    /// has [`MIN_CALLS`] calls.
    pub fn best(&self, elites: &[f32], p: usize) -> Option<(Answer, f64)> {
        let of_sets = elites.chunks(p.max(1)).filter_map(|set| {
            let tally = self.sets.iter().find(|(s, _)| s == set)?.1;
            Some((Answer::Elite(set.to_vec()), tally.mean()?))
        });
        [
            self.generator.mean().map(|m| (Answer::Generator, m)),
            self.pick.mean().map(|m| (Answer::Pick, m)),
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
            // The generator scores 1, the pick 2 and the elite 3, each on its calls.
            m.hand_out(vec![k as f32, 0.0], Answer::Generator);
            m.hand_out(vec![k as f32, 1.0], Answer::Pick);
            m.count(&[k as f32, 0.0], 1.0);
            m.count(&[k as f32, 1.0], 2.0);
            if k < 29 {
                m.hand_out(elites.to_vec(), Answer::Elite(elites.to_vec()));
                m.count(&elites, 3.0);
            }
        }
        // The elite has 29 calls, one short: the pick is best of those measured.
        let (answer, mean) = m.best(&elites, 2).unwrap();
        assert_eq!(answer, Answer::Pick);
        assert!((mean - 2.0).abs() < 1e-9);
        m.hand_out(elites.to_vec(), Answer::Elite(elites.to_vec()));
        m.count(&elites, 3.0);
        assert_eq!(
            m.best(&elites, 2).unwrap(),
            (Answer::Elite(vec![0.5, 0.5]), 3.0)
        );
        // A set that is no longer an elite is not given.
        assert_eq!(m.best(&[9.0, 9.0], 2).unwrap().0, Answer::Pick);
    }

    #[test]
    fn a_result_that_no_call_awaits_counts_for_nothing() {
        let mut m = Measured::default();
        m.hand_out(vec![1.0], Answer::Generator);
        m.count(&[2.0], 5.0);
        m.count(&[1.0], 5.0);
        m.count(&[1.0], 5.0);
        assert_eq!(m.generator.weight, 1.0);
        assert!(m.pending.is_empty());
    }
}
