//! [`Trials`]: candidates scored over batches of planner calls, the plumbing shared by
//! unconditional algorithms (random search, SMAC, CMA-ES, MMES).
//!
//! An unconditional algorithm picks points of the unit cube (the flat encoding of the
//! parameter space); each such candidate is one *trial*: `batch` consecutive training
//! calls with the same parameters, scored by the mean objective (the paper's protocol,
//! 50 calls per trial). Trial `t` owns proposals `t·batch .. (t+1)·batch`, so a record
//! finds its trial from its proposal number alone and the whole bookkeeping is a few
//! numbers that serialize with the algorithm's state.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::{bail, space, Args, DomainInfo, ParameterSpace, Parameters, Record, Result};

/// A trial whose batch of calls has finished.
#[derive(Clone, Debug, PartialEq)]
pub struct Scored {
    /// The trial's number, from 0 in the order the candidates were proposed.
    pub trial: u64,
    /// The candidate: a point of the unit cube.
    pub unit: Vec<f64>,
    /// The mean objective over the batch, a failed call counting as the domain's
    /// worst objective.
    pub mean: f64,
    /// How many calls of the batch failed.
    pub failures: u64,
}

/// Hands out the calls of each candidate's trial and averages their results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trials {
    spaces: Vec<ParameterSpace>,
    batch: u64,
    worst: f64,
    proposed: u64,
    open: BTreeMap<u64, OpenTrial>,
}

/// A trial with calls still to hand out or results still to come.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct OpenTrial {
    unit: Vec<f64>,
    /// Which common problems the trial runs on (see [`Trials::propose_indexed`]).
    #[serde(default)]
    key: u64,
    sum: f64,
    done: u64,
    failures: u64,
}

impl Trials {
    /// Trials of `batch` calls over `spaces`; a failed call scores `worst`.
    pub fn new(spaces: &[ParameterSpace], batch: u64, worst: f64) -> Result<Self> {
        if batch == 0 {
            bail!("a trial needs at least one call (batch >= 1)");
        }
        for s in spaces {
            s.check()?;
        }
        Ok(Trials {
            spaces: spaces.to_vec(),
            batch,
            worst,
            proposed: 0,
            open: BTreeMap::new(),
        })
    }

    /// Trials over `domain`'s parameters of the calls per trial that the algorithm's
    /// spec gives as `batch`, a failed call scoring the domain's worst objective; an
    /// error names the algorithm.
    pub fn for_domain(args: &Args, domain: &DomainInfo) -> Result<Self> {
        let batch: u64 = args.get("batch")?;
        Self::new(&domain.parameters, batch, domain.objective_range[0])
            .map_err(|e| e.context(args.name()))
    }

    /// The length of a candidate: the number of unit inputs of the space.
    pub fn dimension(&self) -> usize {
        space::unit_inputs(&self.spaces)
    }

    /// Calls per trial.
    pub fn batch(&self) -> u64 {
        self.batch
    }

    /// Proposals handed out so far.
    pub fn proposed(&self) -> u64 {
        self.proposed
    }

    /// The number of the trial the next proposal starts, or `None` if the next
    /// proposal continues a trial whose calls are not all handed out.
    pub fn next_trial(&self) -> Option<u64> {
        (self.proposed.is_multiple_of(self.batch)).then_some(self.proposed / self.batch)
    }

    /// Checks that a saved state, of an algorithm spec `saved_spec` with trials
    /// `saved`, belongs to this run of `spec`: the same spec and candidate length.
    pub fn check_resumes(&self, spec: &str, saved_spec: &str, saved: &Trials) -> Result<()> {
        if saved_spec != spec || saved.dimension() != self.dimension() {
            bail!(
                "the checkpoint is of {saved_spec} on {} unit inputs, this run is {spec} on {}",
                saved.dimension(),
                self.dimension()
            );
        }
        Ok(())
    }

    /// Trials whose results are not all in.
    pub fn open(&self) -> usize {
        self.open.len()
    }

    /// The parameters a candidate stands for. Coordinates are clipped to `[0, 1]`
    /// first, so a search distribution may wander outside the cube.
    pub fn parameters(&self, unit: &[f64]) -> Result<Parameters> {
        if let Some(bad) = unit.iter().find(|u| !u.is_finite()) {
            bail!("a candidate coordinate is {bad}: the algorithm diverged");
        }
        let clipped: Vec<f64> = unit.iter().map(|u| u.clamp(0.0, 1.0)).collect();
        Parameters::from_unit(&self.spaces, &clipped)
    }

    /// Parameters for up to `count` calls. When a call starts a new trial, `next(trial)`
    /// gives its candidate; `Ok(None)` means the algorithm has none to give before more
    /// results come in, and the proposals made so far are returned (possibly none: the
    /// host then waits for results and asks again).
    pub fn propose(
        &mut self,
        count: usize,
        mut next: impl FnMut(u64) -> Result<Option<Vec<f64>>>,
    ) -> Result<Vec<Parameters>> {
        let calls = self.calls(count, |trial| Ok(next(trial)?.map(|unit| (unit, 0))))?;
        Ok(calls.into_iter().map(|(_, _, p)| p).collect())
    }

    /// As [`propose`](Self::propose), for common random numbers
    /// ([`crate::Algorithm::propose_indexed`]): `next(trial)` also gives the trial a
    /// key, and the `j`-th call of a trial keyed `k` runs on the `j`-th problem of a
    /// permutation of the `available` training problems seeded by `k`. Trials with the
    /// same key therefore run on the same problems, in the same order.
    pub fn propose_indexed(
        &mut self,
        count: usize,
        available: usize,
        next: impl FnMut(u64) -> Result<Option<(Vec<f64>, u64)>>,
    ) -> Result<Vec<(usize, Parameters)>> {
        if available == 0 {
            bail!("no training problems to choose from");
        }
        let calls = self.calls(count, next)?;
        let mut permutation: Option<(u64, Vec<usize>)> = None;
        Ok(calls
            .into_iter()
            .map(|(key, j, parameters)| {
                if permutation.as_ref().is_none_or(|(k, _)| *k != key) {
                    permutation = Some((key, common_problems(key, available)));
                }
                let (_, order) = permutation.as_ref().expect("set above");
                (order[(j % available as u64) as usize], parameters)
            })
            .collect())
    }

    /// Hands out up to `count` calls as (trial key, call within the trial, parameters).
    fn calls(
        &mut self,
        count: usize,
        mut next: impl FnMut(u64) -> Result<Option<(Vec<f64>, u64)>>,
    ) -> Result<Vec<(u64, u64, Parameters)>> {
        let mut out = Vec::with_capacity(count);
        let mut current: Option<(u64, u64, Parameters)> = None;
        while out.len() < count {
            let trial = self.proposed / self.batch;
            if self.proposed.is_multiple_of(self.batch) {
                let Some((unit, key)) = next(trial)? else {
                    break;
                };
                if unit.len() != self.dimension() {
                    bail!(
                        "a candidate has {} coordinates, the space takes {}",
                        unit.len(),
                        self.dimension()
                    );
                }
                let parameters = self.parameters(&unit)?;
                self.open.insert(
                    trial,
                    OpenTrial {
                        unit,
                        key,
                        sum: 0.0,
                        done: 0,
                        failures: 0,
                    },
                );
                current = Some((trial, key, parameters));
            }
            if current.as_ref().is_none_or(|(t, _, _)| *t != trial) {
                let Some(open) = self.open.get(&trial) else {
                    bail!("trial {trial} has calls left but is not open: corrupt state");
                };
                current = Some((trial, open.key, self.parameters(&open.unit)?));
            }
            let (_, key, parameters) = current.as_ref().expect("set above");
            out.push((*key, self.proposed % self.batch, parameters.clone()));
            self.proposed += 1;
        }
        Ok(out)
    }

    /// Adds finished calls; returns the trials they completed, in completion order.
    pub fn observe(&mut self, records: &[Record]) -> Result<Vec<Scored>> {
        let mut scored = Vec::new();
        for record in records {
            let trial = record.proposal / self.batch;
            let Some(open) = self.open.get_mut(&trial) else {
                bail!(
                    "a record of proposal {} belongs to no open trial",
                    record.proposal
                );
            };
            match &record.outcome {
                Ok(outcome) => open.sum += outcome.objective,
                Err(_) => {
                    open.sum += self.worst;
                    open.failures += 1;
                }
            }
            open.done += 1;
            if open.done == self.batch {
                let open = self.open.remove(&trial).expect("present");
                scored.push(Scored {
                    trial,
                    mean: open.sum / self.batch as f64,
                    unit: open.unit,
                    failures: open.failures,
                });
            }
        }
        Ok(scored)
    }
}

/// The order in which trials keyed `key` visit `available` problems.
fn common_problems(key: u64, available: usize) -> Vec<usize> {
    use rand::{rngs::SmallRng, seq::SliceRandom, SeedableRng};
    let mut order: Vec<usize> = (0..available).collect();
    order.shuffle(&mut SmallRng::seed_from_u64(crate::util::seed::derive(
        key,
        "trials/common-problems",
        0,
    )));
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Outcome, Problem};

    fn record(proposal: u64, parameters: &Parameters, objective: Option<f64>) -> Record {
        Record {
            proposal,
            problem: Problem {
                id: proposal,
                features: vec![],
                payload: vec![],
            },
            parameters: parameters.clone(),
            outcome: objective
                .map(Outcome::new)
                .ok_or_else(|| "boom".to_string()),
        }
    }

    #[test]
    fn trials_own_consecutive_proposals_and_average_with_failures_as_worst() {
        let spaces = [ParameterSpace::Interval { count: 2 }];
        let mut trials = Trials::new(&spaces, 3, -10.0).unwrap();
        let mut asked = vec![];
        let first = trials
            .propose(4, |t| {
                asked.push(t);
                Ok(Some(vec![0.25 * (t + 1) as f64, 2.0]))
            })
            .unwrap();
        assert_eq!(asked, vec![0, 1]);
        assert_eq!(first[0].0[0].data, vec![0.25, 1.0], "clipped into the cube");
        assert_eq!(first[3].0[0].data, vec![0.5, 1.0]);
        assert_eq!(trials.next_trial(), None);
        // The algorithm has nothing more: the rest of trial 1 is still handed out.
        let second = trials.propose(5, |_| Ok(None)).unwrap();
        assert_eq!(second.len(), 2);
        assert_eq!(trials.next_trial(), Some(2));
        let all: Vec<Parameters> = first.into_iter().chain(second).collect();
        let done = trials
            .observe(&[
                record(0, &all[0], Some(-1.0)),
                record(3, &all[3], Some(-2.0)),
                record(1, &all[1], None),
                record(2, &all[2], Some(-4.0)),
            ])
            .unwrap();
        assert_eq!(
            done,
            vec![Scored {
                trial: 0,
                unit: vec![0.25, 2.0],
                mean: -5.0,
                failures: 1
            }]
        );
        assert_eq!(trials.open(), 1);
        assert!(trials.observe(&[record(9, &all[0], Some(0.0))]).is_err());
    }

    #[test]
    fn bad_candidates_are_refused() {
        let spaces = [ParameterSpace::Simplex { count: 1, dim: 3 }];
        let mut trials = Trials::new(&spaces, 1, -1.0).unwrap();
        assert!(trials.propose(1, |_| Ok(Some(vec![0.5; 2]))).is_err());
        let e = trials
            .propose(1, |_| Ok(Some(vec![f64::NAN, 0.5, 0.5])))
            .unwrap_err();
        assert!(e.message().contains("diverged"), "{e}");
        // An exact zero maps to a finite simplex row.
        let p = trials
            .propose(1, |_| Ok(Some(vec![0.0, -3.0, 1.0])))
            .unwrap();
        assert!(p[0].0[0].data.iter().all(|v| v.is_finite()));
        assert!(Trials::new(&spaces, 0, -1.0).is_err());
    }

    #[test]
    fn trials_with_one_key_run_on_the_same_distinct_problems() {
        let spaces = [ParameterSpace::Interval { count: 1 }];
        let mut trials = Trials::new(&spaces, 5, -1.0).unwrap();
        let keys = [7, 9, 7];
        let calls = trials
            .propose_indexed(15, 100, |t| Ok(Some((vec![0.5], keys[t as usize]))))
            .unwrap();
        let problems: Vec<usize> = calls.iter().map(|(i, _)| *i).collect();
        assert_eq!(problems[0..5], problems[10..15], "same key, same problems");
        assert_ne!(problems[0..5], problems[5..10]);
        let mut distinct = problems[0..5].to_vec();
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), 5);
        assert!(problems.iter().all(|&i| i < 100));
        // Fewer problems than calls: the trial cycles through all of them.
        let mut small = Trials::new(&spaces, 4, -1.0).unwrap();
        let calls = small
            .propose_indexed(4, 2, |_| Ok(Some((vec![0.5], 1))))
            .unwrap();
        assert_eq!(calls[0].0, calls[2].0);
        assert_ne!(calls[0].0, calls[1].0);
    }

    #[test]
    fn a_saved_state_continues_a_half_handed_out_trial() {
        let spaces = [ParameterSpace::Interval { count: 1 }];
        let mut trials = Trials::new(&spaces, 4, -1.0).unwrap();
        trials.propose(2, |_| Ok(Some(vec![0.75]))).unwrap();
        let json = serde_json::to_string(&trials).unwrap();
        let mut again: Trials = serde_json::from_str(&json).unwrap();
        let rest = again.propose(2, |_| panic!("no new trial")).unwrap();
        assert_eq!(rest[1].0[0].data, vec![0.75]);
    }
}
