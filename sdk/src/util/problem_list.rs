//! `ProblemList`: the stock problem set over a fixed list of instances.

use rand::{rngs::SmallRng, seq::SliceRandom, SeedableRng};

use crate::{Problem, ProblemSet, Record, Result, Split};

/// A fixed list of problems, served as OPOF's `ProblemList` does: a `Train` list is
/// shuffled from its seed, walked through and reshuffled at the end of each pass; a
/// `Test` list is served in order, cycling.
pub struct ProblemList {
    problems: Vec<Problem>,
    order: Vec<usize>,
    cursor: usize,
    rng: Option<SmallRng>,
}

impl ProblemList {
    /// A problem set over `problems`; shuffled from `seed` for `Split::Train`.
    pub fn new(problems: Vec<Problem>, split: Split, seed: u64) -> Self {
        let order = (0..problems.len()).collect();
        let rng = (split == Split::Train).then(|| SmallRng::seed_from_u64(seed));
        let mut list = ProblemList {
            problems,
            order,
            cursor: 0,
            rng,
        };
        list.shuffle();
        list
    }

    fn shuffle(&mut self) {
        if let Some(rng) = &mut self.rng {
            self.order.shuffle(rng);
        }
    }
}

impl ProblemSet for ProblemList {
    fn next(&mut self, _previous: Option<&Record>) -> Result<Problem> {
        if self.problems.is_empty() {
            crate::bail!("the problem list is empty");
        }
        if self.cursor == self.order.len() {
            self.cursor = 0;
            self.shuffle();
        }
        let problem = self.problems[self.order[self.cursor]].clone();
        self.cursor += 1;
        Ok(problem)
    }

    fn len(&self) -> Option<usize> {
        Some(self.problems.len())
    }

    fn get(&self, index: usize) -> Option<Problem> {
        self.problems.get(index).cloned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn list(n: u64) -> Vec<Problem> {
        (0..n)
            .map(|id| Problem {
                id,
                features: vec![],
                payload: vec![],
            })
            .collect()
    }

    #[test]
    fn train_lists_visit_every_problem_once_per_pass() {
        let mut set = ProblemList::new(list(10), Split::Train, 3);
        for _ in 0..3 {
            let mut ids: Vec<u64> = (0..10).map(|_| set.next(None).unwrap().id).collect();
            ids.sort();
            assert_eq!(ids, (0..10).collect::<Vec<_>>());
        }
    }

    #[test]
    fn test_lists_are_in_order() {
        let mut set = ProblemList::new(list(3), Split::Test, 3);
        let ids: Vec<u64> = (0..4).map(|_| set.next(None).unwrap().id).collect();
        assert_eq!(ids, vec![0, 1, 2, 0]);
        assert!(ProblemList::new(vec![], Split::Test, 0).next(None).is_err());
    }
}
