//! RRTConnect (`docs/original/sbmp.md` §8.1): two trees grown alternately towards random
//! samples, each new node pulling the other tree towards it until they connect. Exact
//! nearest neighbours by a linear scan; no intermediate states; the path is returned
//! unsmoothed.

use opof_sdk::rand::Rng;

use super::{check_ends, Query, Solution, Termination};
use crate::{motion::check_motion, space::Space};

/// A tree: states in one flat array, a parent per node.
struct Tree {
    d: usize,
    states: Vec<f64>,
    parents: Vec<u32>,
    from_start: bool,
}

const ROOT: u32 = u32::MAX;

impl Tree {
    fn new(root: &[f64], from_start: bool) -> Self {
        Tree {
            d: root.len(),
            states: root.to_vec(),
            parents: vec![ROOT],
            from_start,
        }
    }

    fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.d..(i + 1) * self.d]
    }

    fn len(&self) -> usize {
        self.parents.len()
    }

    fn add(&mut self, state: &[f64], parent: usize) -> usize {
        self.states.extend_from_slice(state);
        self.parents.push(parent as u32);
        self.len() - 1
    }

    fn nearest(&self, space: &Space, target: &[f64]) -> (usize, f64) {
        let mut best = (0, f64::INFINITY);
        for i in 0..self.len() {
            let d = space.distance(self.state(i), target);
            if d < best.1 {
                best = (i, d);
            }
        }
        best
    }

    /// The states from node `i` up to the root.
    fn chain(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.state(i).to_vec()];
        while self.parents[i] != ROOT {
            i = self.parents[i] as usize;
            out.push(self.state(i).to_vec());
        }
        out
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Grow {
    Trapped,
    Advanced,
    Reached,
}

/// Grows `tree` from its nearest node towards `target` by at most `range`.
fn grow(
    query: &mut Query,
    tree: &mut Tree,
    target: &[f64],
    range: f64,
    scratch: &mut [f64],
) -> (Grow, usize) {
    let space = query.space;
    let (near, dist) = tree.nearest(space, target);
    let reached = dist <= range;
    if !reached {
        space.interpolate(tree.state(near), target, range / dist, scratch);
        if space.equal(scratch, tree.state(near)) {
            return (Grow::Trapped, near);
        }
    } else {
        scratch.copy_from_slice(target);
    }
    let from = tree.state(near).to_vec();
    let ok = if tree.from_start {
        check_motion(space, query.checker, &from, scratch)
    } else {
        query.checker.valid(scratch) && check_motion(space, query.checker, scratch, &from)
    };
    if !ok {
        return (Grow::Trapped, near);
    }
    let added = tree.add(scratch, near);
    (
        if reached {
            Grow::Reached
        } else {
            Grow::Advanced
        },
        added,
    )
}

/// Runs RRTConnect with extension `range` (< ε: 0.2 × the space's maximum extent),
/// drawing random states from `sample`.
pub fn solve<R: Rng + ?Sized>(
    query: &mut Query,
    range: f64,
    stop: &mut Termination,
    rng: &mut R,
    mut sample: impl FnMut(&Space, &mut R, &mut [f64]),
) -> Solution {
    if let Some(failed) = check_ends(query, stop) {
        return failed;
    }
    let range = if range < f64::EPSILON {
        0.2 * query.space.max_extent()
    } else {
        range
    };
    let d = query.space.dim();
    let mut start = Tree::new(&query.start, true);
    let mut goal = Tree::new(&query.goal, false);
    let mut start_next = true;
    let mut random = vec![0.0; d];
    let mut scratch = vec![0.0; d];
    while !stop.fired() {
        let (tree, other) = if start_next {
            (&mut start, &mut goal)
        } else {
            (&mut goal, &mut start)
        };
        start_next = !start_next;
        sample(query.space, rng, &mut random);
        let (grown, added) = grow(query, tree, &random, range, &mut scratch);
        if grown == Grow::Trapped {
            continue;
        }
        let target = tree.state(added).to_vec();
        let mut connect = Grow::Advanced;
        let mut last = 0;
        while connect == Grow::Advanced {
            (connect, last) = grow(query, other, &target, range, &mut scratch);
        }
        if connect == Grow::Reached {
            let (start_node, goal_node) = if tree.from_start {
                (added, last)
            } else {
                (last, added)
            };
            return Solution {
                success: true,
                iterations: stop.evaluations(),
                path: join(&start, start_node, &goal, goal_node),
            };
        }
    }
    Solution::failure(stop.evaluations())
}

/// The path root(start) … meeting … root(goal), the duplicated meeting state once.
fn join(start: &Tree, s: usize, goal: &Tree, g: usize) -> Vec<Vec<f64>> {
    let mut path = start.chain(s);
    path.reverse();
    let mut tail = goal.chain(g);
    // Both trees hold the meeting state: drop the start side's copy if it has a parent,
    // else the goal side's.
    if start.parents[s] != ROOT {
        path.pop();
    } else {
        tail.remove(0);
    }
    path.extend(tail);
    path
}
