//! LBKPIECE1 (`docs/original/sbmp.md` §8.3, §8.4): lazy bi-directional KPIECE on a 2-D grid
//! of a linear projection. Each tree keeps its motions in grid cells scored by importance;
//! new motions are checked only when the two trees meet in a cell.

use std::collections::HashMap;

use opof_sdk::rand::Rng;
use rand_distr::{Distribution, Normal};

use super::{check_ends, Query, Solution, Termination};
use crate::{motion::check_motion_last_valid, space::Space};

/// LBKPIECE1's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Sampling distance around the selected motion (< ε: 0.2 × maximum extent).
    pub range: f64,
    /// The probability floor of expanding from a border cell, in (0, 1].
    pub border_fraction: f64,
    /// The fraction of a failed motion that must be valid to keep its valid prefix.
    pub min_valid_path_fraction: f64,
    /// The projection: 2 rows of d weights.
    pub projection: [Vec<f64>; 2],
}

impl Settings {
    /// OMPL's defaults as the original used them on `d` joints: the automatic range,
    /// border fraction 0.9, minimum valid path fraction 0.5, and the projection onto the
    /// first two joints.
    pub fn defaults(d: usize) -> Settings {
        Settings {
            range: 0.0,
            border_fraction: 0.9,
            min_valid_path_fraction: 0.5,
            projection: first_two_joints(d),
        }
    }
}

/// The default projection of `d` joints: the first two joints' values.
pub fn first_two_joints(d: usize) -> [Vec<f64>; 2] {
    let mut a = vec![0.0; d];
    let mut b = vec![0.0; d];
    a[0] = 1.0;
    b[1] = 1.0;
    [a, b]
}

type Coord = (i64, i64);

struct Motion {
    state: Vec<f64>,
    parent: Option<usize>,
    children: Vec<usize>,
    valid: bool,
    cell: Coord,
}

struct Cell {
    motions: Vec<usize>,
    coverage: u64,
    selections: u64,
    score: f64,
    importance: f64,
    neighbours: u32,
    border: bool,
}

impl Cell {
    fn refresh(&mut self) {
        self.importance = self.score
            / ((self.neighbours as f64 + 1.0) * self.coverage as f64 * self.selections as f64);
    }
}

/// One tree and its discretization.
struct Grid {
    cells: HashMap<Coord, Cell>,
    motions: Vec<Motion>,
    iteration: u64,
    borders: usize,
}

const AROUND: [Coord; 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];

impl Grid {
    fn new() -> Self {
        Grid {
            cells: HashMap::new(),
            motions: Vec::new(),
            iteration: 1,
            borders: 0,
        }
    }

    fn set_neighbours(&mut self, at: Coord, neighbours: u32) {
        let cell = self.cells.get_mut(&at).expect("the cell exists");
        let was_border = cell.border;
        cell.neighbours = neighbours;
        cell.border = neighbours < 4;
        cell.refresh();
        match (was_border, cell.border) {
            (true, false) => self.borders -= 1,
            (false, true) => self.borders += 1,
            _ => {}
        }
    }

    fn add(&mut self, motion: Motion) -> usize {
        let at = motion.cell;
        let id = self.motions.len();
        if let Some(parent) = motion.parent {
            self.motions[parent].children.push(id);
        }
        self.motions.push(motion);
        if let Some(cell) = self.cells.get_mut(&at) {
            cell.motions.push(id);
            cell.coverage += 1;
            cell.refresh();
            return id;
        }
        let around: Vec<Coord> = AROUND
            .iter()
            .map(|(dx, dy)| (at.0 + dx, at.1 + dy))
            .filter(|c| self.cells.contains_key(c))
            .collect();
        self.cells.insert(
            at,
            Cell {
                motions: vec![id],
                coverage: 1,
                selections: 1,
                score: 1.0 + (self.iteration as f64).ln(),
                importance: 0.0,
                neighbours: 0,
                border: true,
            },
        );
        self.borders += 1;
        self.set_neighbours(at, around.len() as u32);
        for c in around {
            let n = self.cells[&c].neighbours + 1;
            self.set_neighbours(c, n);
        }
        id
    }

    /// Removes motion `id` and its descendants.
    fn remove(&mut self, id: usize) {
        if let Some(parent) = self.motions[id].parent {
            self.motions[parent].children.retain(|&c| c != id);
        }
        let mut stack = vec![id];
        while let Some(m) = stack.pop() {
            stack.extend(std::mem::take(&mut self.motions[m].children));
            let at = self.motions[m].cell;
            let cell = self.cells.get_mut(&at).expect("a live motion has a cell");
            cell.motions.retain(|&x| x != m);
            if cell.motions.is_empty() {
                let border = cell.border;
                self.cells.remove(&at);
                if border {
                    self.borders -= 1;
                }
                for (dx, dy) in AROUND {
                    let c = (at.0 + dx, at.1 + dy);
                    if let Some(n) = self.cells.get(&c).map(|n| n.neighbours - 1) {
                        self.set_neighbours(c, n);
                    }
                }
            } else {
                cell.refresh();
            }
        }
    }

    /// Picks a cell to expand (border with probability max(b, border share)) and a
    /// motion in it biased towards the most recent.
    fn select<R: Rng + ?Sized>(&mut self, rng: &mut R, border_fraction: f64) -> usize {
        let share = self.borders as f64 / self.cells.len() as f64;
        let want_border = rng.gen::<f64>() < border_fraction.max(share);
        let pick = |border: bool| {
            self.cells
                .iter()
                .filter(|(_, c)| c.border == border)
                .max_by(|a, b| {
                    a.1.importance
                        .total_cmp(&b.1.importance)
                        .then_with(|| b.0.cmp(a.0))
                })
                .map(|(k, _)| *k)
        };
        let at = pick(want_border)
            .or_else(|| pick(!want_border))
            .expect("a tree has at least its root");
        let cell = self.cells.get_mut(&at).expect("picked");
        cell.selections += 1;
        let n = cell.motions.len() as f64;
        let v: f64 = Normal::new(n, n / 3.0).expect("finite").sample(rng);
        let v = if v > n { 2.0 * n - v } else { v };
        let k = (v.max(0.0).floor() as usize).min(cell.motions.len() - 1);
        cell.motions[k]
    }

    fn chain(&self, mut id: usize) -> Vec<usize> {
        let mut out = vec![id];
        while let Some(p) = self.motions[id].parent {
            out.push(p);
            id = p;
        }
        out.reverse();
        out
    }
}

/// The cell of a state.
struct Projection {
    rows: [Vec<f64>; 2],
    cell: [f64; 2],
}

impl Projection {
    /// Cell sizes from 100 uniform samples (`docs/original/sbmp.md` §8.4): the projected
    /// range widened by 5% each side, over 20.
    fn infer<R: Rng + ?Sized>(space: &Space, rows: [Vec<f64>; 2], rng: &mut R) -> Self {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut s = vec![0.0; space.dim()];
        for _ in 0..100 {
            space.sample_uniform(rng, &mut s);
            for a in 0..2 {
                let p: f64 = rows[a].iter().zip(&s).map(|(w, v)| w * v).sum();
                lo[a] = lo[a].min(p);
                hi[a] = hi[a].max(p);
            }
        }
        let cell = std::array::from_fn(|a| {
            let pad = (hi[a] - lo[a]) * 0.05;
            let size = (hi[a] - lo[a] + 2.0 * pad) / 20.0;
            if size < f64::EPSILON {
                1.0
            } else {
                size
            }
        });
        Projection { rows, cell }
    }

    fn coord(&self, s: &[f64]) -> Coord {
        let p = |a: usize| self.rows[a].iter().zip(s).map(|(w, v)| w * v).sum::<f64>();
        (
            (p(0) / self.cell[0]).floor() as i64,
            (p(1) / self.cell[1]).floor() as i64,
        )
    }
}

/// Checks the motions from the root to `id` lazily; on an invalid one removes it (and
/// its subtree), keeps its valid prefix if long enough, and answers false.
fn path_valid(
    query: &mut Query,
    grid: &mut Grid,
    projection: &Projection,
    id: usize,
    m: f64,
) -> bool {
    for node in grid.chain(id) {
        if grid.motions[node].valid {
            continue;
        }
        let parent = grid.motions[node].parent.expect("roots are valid");
        let from = grid.motions[parent].state.clone();
        let to = grid.motions[node].state.clone();
        match check_motion_last_valid(query.space, query.checker, &from, &to) {
            Ok(()) => grid.motions[node].valid = true,
            Err((fraction, state)) => {
                grid.remove(node);
                if fraction > m {
                    let cell = projection.coord(&state);
                    grid.add(Motion {
                        state,
                        parent: Some(parent),
                        children: Vec::new(),
                        valid: true,
                        cell,
                    });
                }
                return false;
            }
        }
    }
    true
}

/// Runs LBKPIECE1.
pub fn solve<R: Rng + ?Sized>(
    query: &mut Query,
    settings: &Settings,
    stop: &mut Termination,
    rng: &mut R,
) -> Solution {
    let projection = Projection::infer(query.space, settings.projection.clone(), rng);
    if let Some(failed) = check_ends(query, stop) {
        return failed;
    }
    let range = if settings.range < f64::EPSILON {
        0.2 * query.space.max_extent()
    } else {
        settings.range
    };
    let root = |state: &[f64]| Motion {
        state: state.to_vec(),
        parent: None,
        children: Vec::new(),
        valid: true,
        cell: projection.coord(state),
    };
    let mut start = Grid::new();
    start.add(root(&query.start));
    let mut goal = Grid::new();
    goal.add(root(&query.goal));
    let mut start_next = true;
    let d = query.space.dim();
    let mut x = vec![0.0; d];
    while !stop.fired() {
        let (grid, other, from_start) = if start_next {
            (&mut start, &mut goal, true)
        } else {
            (&mut goal, &mut start, false)
        };
        start_next = !start_next;
        grid.iteration += 1;
        let existing = grid.select(rng, settings.border_fraction);
        query
            .space
            .sample_uniform_near(rng, &grid.motions[existing].state, range, &mut x);
        let cell = projection.coord(&x);
        let m = grid.add(Motion {
            state: x.clone(),
            parent: Some(existing),
            children: Vec::new(),
            valid: false,
            cell,
        });
        let Some(others) = other.cells.get(&cell).map(|c| c.motions.clone()) else {
            continue;
        };
        if others.is_empty() {
            continue;
        }
        let meet = others[rng.gen_range(0..others.len())];
        let copy = grid.add(Motion {
            state: other.motions[meet].state.clone(),
            parent: Some(m),
            children: Vec::new(),
            valid: false,
            cell,
        });
        let fraction = settings.min_valid_path_fraction;
        if path_valid(query, grid, &projection, copy, fraction)
            && path_valid(query, other, &projection, meet, fraction)
        {
            let mine: Vec<Vec<f64>> = grid
                .chain(m)
                .into_iter()
                .map(|i| grid.motions[i].state.clone())
                .collect();
            let mut theirs: Vec<Vec<f64>> = other
                .chain(meet)
                .into_iter()
                .map(|i| other.motions[i].state.clone())
                .collect();
            theirs.reverse();
            let mut path = mine;
            path.extend(theirs);
            if !from_start {
                path.reverse();
            }
            return Solution {
                success: true,
                iterations: stop.evaluations(),
                path,
            };
        }
    }
    Solution::failure(stop.evaluations())
}
