//! The Maze2D planner: A* with one heuristic value per cell (`docs/original/grid2d.md` §3).

use std::{cmp::Reverse, collections::BinaryHeap};

use opof_sdk::{bail, Outcome, Parameters, Planner, Problem, Result};

use crate::grid::{Cell, Grid};

/// The neighbour order of the original's expansion: up, down, left, right.
const NEIGHBOURS: [(isize, isize); 4] = [(-1, 0), (1, 0), (0, -1), (0, 1)];

/// What a search found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Search {
    /// Pops from the open list, the start's and the goal's included.
    pub expansions: usize,
    /// Moves on the path found, or `None` if the goal is unreachable.
    pub length: Option<u32>,
}

impl Search {
    /// The objective `−expansions / n_free`; −1 if the goal is unreachable.
    pub fn objective(&self, free_cells: usize) -> f64 {
        match self.length {
            Some(_) => -(self.expansions as f64) / free_cells as f64,
            None => -1.0,
        }
    }
}

/// A* over free cells with no closed set: a cell is (re)queued whenever its cost
/// improves; ties on the f32 priority pop first-in first-out. Scratch memory is kept
/// between searches.
#[derive(Default)]
pub struct AStar {
    g: Vec<i32>,
    /// `(priority bits << 32 | insertion counter, cell, g at insertion)`: priorities are
    /// non-negative, so their bit patterns sort as the values do.
    open: BinaryHeap<Reverse<(u64, u32, i32)>>,
    /// The cells popped and expanded in the last search, if asked for.
    pub expanded: Vec<bool>,
}

/// What a search keeps of the cells it expands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Trace {
    /// Their number only (a planner call).
    Count,
    /// Which cells, in [`AStar::expanded`] (a picture).
    Mark,
}

impl AStar {
    /// Searches `grid` with heuristic `h(k) = N · x[k]` (`x` row-major, one value per
    /// cell). With [`Trace::Mark`], [`expanded`](Self::expanded) marks the cells popped.
    pub fn search(&mut self, grid: &Grid, x: &[f32], trace: Trace) -> Search {
        let n = grid.cells();
        let scale = n as f64;
        let priority = |g: i32, k: usize| (g as f64 + scale * x[k] as f64) as f32;
        self.g.clear();
        self.g.resize(n, i32::MAX);
        self.open.clear();
        let record = trace == Trace::Mark;
        if record {
            self.expanded.clear();
            self.expanded.resize(n, false);
        }
        let size = grid.size;
        let start = grid.index(grid.start);
        let goal = grid.index(grid.goal);
        let mut counter: u64 = 0;
        let mut push = |open: &mut BinaryHeap<_>, g: i32, k: usize| {
            let key = (priority(g, k).max(0.0).to_bits() as u64) << 32 | counter;
            counter += 1;
            open.push(Reverse((key, k as u32, g)));
        };
        self.g[start] = 0;
        push(&mut self.open, 0, start);
        let mut expansions = 0;
        while let Some(Reverse((_, k, g_then))) = self.open.pop() {
            let k = k as usize;
            if g_then != self.g[k] {
                continue; // superseded by a cheaper entry (only on boards with cycles)
            }
            expansions += 1;
            if record {
                self.expanded[k] = true;
            }
            if k == goal {
                return Search {
                    expansions,
                    length: Some(self.g[goal] as u32),
                };
            }
            let (r, c) = (k / size, k % size);
            let g_next = self.g[k] + 1;
            for (dr, dc) in NEIGHBOURS {
                let (Some(nr), Some(nc)) = (r.checked_add_signed(dr), c.checked_add_signed(dc))
                else {
                    continue;
                };
                if nr >= size || nc >= size {
                    continue;
                }
                let m = nr * size + nc;
                if grid.blocked[m] == 0 && g_next < self.g[m] {
                    self.g[m] = g_next;
                    push(&mut self.open, g_next, m);
                }
            }
        }
        Search {
            expansions,
            length: None,
        }
    }
}

/// The Maze2D planner.
#[derive(Default)]
pub struct MazePlanner {
    search: AStar,
}

/// The heuristic parameter of a grid: one value per cell, checked for shape.
pub fn heuristic<'a>(grid: &Grid, parameters: &'a Parameters) -> Result<&'a [f32]> {
    let x = match parameters.0.first() {
        Some(t) => &t.data,
        None => bail!("Maze2D needs one Interval({}) parameter", grid.cells()),
    };
    if x.len() != grid.cells() {
        bail!(
            "Maze2D[{}] needs {} heuristic values, got {}",
            grid.size,
            grid.cells(),
            x.len()
        );
    }
    Ok(x)
}

impl Planner for MazePlanner {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, _seed: u64) -> Result<Outcome> {
        let grid = Grid::from_payload(&problem.payload)?;
        let x = heuristic(&grid, parameters)?;
        let search = self.search.search(&grid, x, Trace::Count);
        let mut outcome = Outcome::new(search.objective(grid.free_cells()))
            .with_metric("expansions", search.expansions as f64);
        if let Some(length) = search.length {
            outcome = outcome.with_metric("length", length as f64);
        }
        Ok(outcome.with_metric("reached", search.length.is_some() as u8 as f64))
    }
}

/// Manhattan distance between two cells.
pub fn manhattan(a: Cell, b: Cell) -> usize {
    a.0.abs_diff(b.0) + a.1.abs_diff(b.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parameters `value(cell) / N` for a heuristic given in moves.
    fn params(grid: &Grid, value: impl Fn(Cell) -> f64) -> Vec<f32> {
        let n = grid.cells() as f64;
        (0..grid.cells())
            .map(|k| (value((k / grid.size, k % grid.size)) / n) as f32)
            .collect()
    }

    fn expansions(grid: &Grid) -> [usize; 3] {
        let dist = grid.distances_from(grid.goal);
        let mut a = AStar::default();
        let zero = params(grid, |_| 0.0);
        let man = params(grid, |c| manhattan(c, grid.goal) as f64);
        let exact = params(grid, |c| dist[grid.index(c)].unwrap_or(0) as f64);
        [&zero, &man, &exact].map(|x| a.search(grid, x, Trace::Count).expansions)
    }

    #[test]
    fn worked_maze_instances_expand_as_the_original() {
        let g0 = Grid::from_rows(
            &[".#.#.", ".#.#.", ".....", ".#.#.", ".#.#."],
            (2, 3),
            (0, 2),
        );
        assert_eq!(expansions(&g0), [9, 4, 4]);
        assert_eq!(
            AStar::default()
                .search(&g0, &params(&g0, |_| 0.0), Trace::Count)
                .length,
            Some(3)
        );
        assert_eq!(g0.free_cells(), 17);
        let g1 = Grid::from_rows(
            &[".....", ".###.", "...#.", "##.##", "....."],
            (4, 4),
            (0, 3),
        );
        assert_eq!(expansions(&g1), [14, 14, 12]);
        assert_eq!(
            AStar::default()
                .search(&g1, &params(&g1, |_| 0.0), Trace::Count)
                .length,
            Some(11)
        );
    }

    #[test]
    fn exact_distance_expands_only_the_path() {
        let g = Grid::from_rows(
            &[".....", ".###.", "...#.", "##.##", "....."],
            (4, 4),
            (0, 3),
        );
        let dist = g.distances_from(g.goal);
        let x = params(&g, |c| dist[g.index(c)].unwrap_or(0) as f64);
        let mut a = AStar::default();
        let s = a.search(&g, &x, Trace::Mark);
        assert_eq!(s.expansions, 12);
        assert_eq!(a.expanded.iter().filter(|&&e| e).count(), 12);
    }

    #[test]
    fn boards_with_cycles_and_unreachable_goals_are_handled() {
        let open = Grid::from_rows(&["....", "....", "....", "...."], (0, 0), (3, 3));
        let s = AStar::default().search(&open, &[0.0; 16], Trace::Count);
        assert_eq!(s.length, Some(6));
        let walled = Grid::from_rows(&["..#.", "..#.", "..#.", "..#."], (0, 0), (0, 3));
        let s = AStar::default().search(&walled, &[0.0; 16], Trace::Count);
        assert_eq!(
            (s.length, s.expansions, s.objective(walled.free_cells())),
            (None, 8, -1.0)
        );
    }
}
