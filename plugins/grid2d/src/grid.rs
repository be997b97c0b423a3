//! `Grid`: one grid-world instance (board, start, goal), its payload and features, and
//! its JSON Lines form.

use opof_sdk::{bail, Error, Problem, Result, Tensor};
use serde::{Deserialize, Serialize};

/// A cell as `(row, col)`, both 0-based.
pub type Cell = (usize, usize);

/// The four moves, in the original's direction order: row+1, row−1, col+1, col−1.
pub const MOVES: [(isize, isize); 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];

/// A square board with a start and a goal. `blocked[row * size + col]` is 1 for an
/// obstacle or wall, 0 for a free cell.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Grid {
    /// Side of the board.
    pub size: usize,
    /// Row-major 0/1 cells, `size²` of them.
    pub blocked: Vec<u8>,
    /// The start cell.
    pub start: Cell,
    /// The goal cell.
    pub goal: Cell,
}

/// One line of a JSON Lines instance file:
/// `{"size": 5, "obstacles": [[0,1,0,0,0], ...], "start": [r, c], "goal": [r, c]}`,
/// optionally with `"split": "train"` or `"test"`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridLine {
    /// Side of the board.
    pub size: usize,
    /// `size` rows of `size` 0/1 values.
    pub obstacles: Vec<Vec<u8>>,
    /// `[row, col]` of the start.
    pub start: [usize; 2],
    /// `[row, col]` of the goal.
    pub goal: [usize; 2],
    /// The split the instance belongs to; both if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub split: Option<String>,
}

impl Grid {
    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.size * self.size
    }

    /// Row-major index of a cell.
    pub fn index(&self, (r, c): Cell) -> usize {
        r * self.size + c
    }

    /// Whether a cell is free.
    pub fn is_free(&self, cell: Cell) -> bool {
        self.blocked[self.index(cell)] == 0
    }

    /// Number of free cells.
    pub fn free_cells(&self) -> usize {
        self.blocked.iter().filter(|&&b| b == 0).count()
    }

    /// Checks the invariants: a square 0/1 board, start and goal in bounds, free and
    /// distinct.
    pub fn check(&self) -> Result<()> {
        if self.size < 2 {
            bail!("a board needs size >= 2, got {}", self.size);
        }
        if self.blocked.len() != self.cells() {
            bail!(
                "a board of size {} needs {} cells, got {}",
                self.size,
                self.cells(),
                self.blocked.len()
            );
        }
        if self.blocked.iter().any(|&b| b > 1) {
            bail!("board cells must be 0 (free) or 1 (blocked)");
        }
        for (what, (r, c)) in [("start", self.start), ("goal", self.goal)] {
            if r >= self.size || c >= self.size {
                bail!("{what} ({r}, {c}) is off a board of size {}", self.size);
            }
            if !self.is_free((r, c)) {
                bail!("{what} ({r}, {c}) is on a blocked cell");
            }
        }
        if self.start == self.goal {
            bail!("start and goal are the same cell {:?}", self.start);
        }
        Ok(())
    }

    /// The features learners see: the board row-major as 0.0/1.0, then start row,
    /// start col, goal row, goal col as raw coordinates (length `size² + 4`).
    pub fn features(&self) -> Tensor {
        let mut data: Vec<f32> = self.blocked.iter().map(|&b| b as f32).collect();
        data.extend([self.start.0, self.start.1, self.goal.0, self.goal.1].map(|v| v as f32));
        Tensor::vector(data)
    }

    /// The payload: size, start and goal as little-endian u16, then the cells.
    pub fn to_payload(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(10 + self.cells());
        for v in [
            self.size,
            self.start.0,
            self.start.1,
            self.goal.0,
            self.goal.1,
        ] {
            out.extend_from_slice(&(v as u16).to_le_bytes());
        }
        out.extend_from_slice(&self.blocked);
        out
    }

    /// Decodes a payload written by [`to_payload`](Self::to_payload).
    pub fn from_payload(payload: &[u8]) -> Result<Grid> {
        let word = |i: usize| -> Option<usize> {
            Some(u16::from_le_bytes([*payload.get(2 * i)?, *payload.get(2 * i + 1)?]) as usize)
        };
        let bad =
            || Error::new("not a grid-world problem payload: was the problem made by this domain?");
        let size = word(0).ok_or_else(bad)?;
        let grid = Grid {
            size,
            start: (word(1).ok_or_else(bad)?, word(2).ok_or_else(bad)?),
            goal: (word(3).ok_or_else(bad)?, word(4).ok_or_else(bad)?),
            blocked: payload.get(10..).ok_or_else(bad)?.to_vec(),
        };
        if grid.blocked.len() != size * size
            || grid.start.0 >= size
            || grid.goal.0 >= size
            || grid.start.1 >= size
            || grid.goal.1 >= size
        {
            return Err(bad());
        }
        Ok(grid)
    }

    /// The problem for this instance, numbered `id`.
    pub fn to_problem(&self, id: u64) -> Problem {
        Problem {
            id,
            features: vec![self.features()],
            payload: self.to_payload(),
        }
    }

    /// The JSON Lines form of this instance.
    pub fn to_line(&self, split: Option<&str>) -> GridLine {
        GridLine {
            size: self.size,
            obstacles: self.blocked.chunks(self.size).map(<[u8]>::to_vec).collect(),
            start: [self.start.0, self.start.1],
            goal: [self.goal.0, self.goal.1],
            split: split.map(str::to_string),
        }
    }

    /// An instance from its JSON Lines form, checked.
    pub fn from_line(line: &GridLine) -> Result<Grid> {
        if line.obstacles.len() != line.size || line.obstacles.iter().any(|r| r.len() != line.size)
        {
            bail!("obstacles must be {0} rows of {0} values", line.size);
        }
        let grid = Grid {
            size: line.size,
            blocked: line.obstacles.concat(),
            start: (line.start[0], line.start[1]),
            goal: (line.goal[0], line.goal[1]),
        };
        grid.check()?;
        Ok(grid)
    }

    /// Parses rows such as `".#.#."` (`#` blocked), for tests and examples.
    pub fn from_rows(rows: &[&str], start: Cell, goal: Cell) -> Grid {
        Grid {
            size: rows.len(),
            blocked: rows
                .iter()
                .flat_map(|r| r.bytes().map(|b| (b == b'#') as u8))
                .collect(),
            start,
            goal,
        }
    }

    /// The in-bounds neighbour of `cell` by `mv`, if any.
    pub fn step(&self, (r, c): Cell, (dr, dc): (isize, isize)) -> Option<Cell> {
        let r = r.checked_add_signed(dr)?;
        let c = c.checked_add_signed(dc)?;
        (r < self.size && c < self.size).then_some((r, c))
    }

    /// Breadth-first distances (in moves) from `from` over free cells; `None` where
    /// unreachable or blocked.
    pub fn distances_from(&self, from: Cell) -> Vec<Option<u32>> {
        let mut dist = vec![None; self.cells()];
        let mut queue = std::collections::VecDeque::from([from]);
        dist[self.index(from)] = Some(0);
        while let Some(cell) = queue.pop_front() {
            let d = dist[self.index(cell)].unwrap_or(0);
            for mv in MOVES {
                if let Some(next) = self.step(cell, mv) {
                    let i = self.index(next);
                    if self.blocked[i] == 0 && dist[i].is_none() {
                        dist[i] = Some(d + 1);
                        queue.push_back(next);
                    }
                }
            }
        }
        dist
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn payload_and_lines_round_trip() {
        let g = Grid::from_rows(
            &["...#.", ".....", ".....", ".....", ".#..."],
            (3, 4),
            (4, 3),
        );
        assert_eq!(Grid::from_payload(&g.to_payload()).unwrap(), g);
        assert_eq!(Grid::from_line(&g.to_line(None)).unwrap(), g);
        assert!(Grid::from_payload(&[1, 2, 3]).is_err());
    }

    #[test]
    fn features_are_the_board_then_start_and_goal() {
        let g = Grid::from_rows(
            &["...#.", ".....", ".....", ".....", ".#..."],
            (3, 4),
            (4, 3),
        );
        let f = g.features();
        assert_eq!(f.shape, vec![29]);
        assert_eq!(f.data[3], 1.0);
        assert_eq!(&f.data[25..], &[3.0, 4.0, 4.0, 3.0]);
    }

    #[test]
    fn check_rejects_broken_instances() {
        let mut g = Grid::from_rows(&["..", ".#"], (0, 0), (1, 1));
        assert!(g
            .check()
            .unwrap_err()
            .message()
            .contains("goal (1, 1) is on a blocked cell"));
        g.goal = (0, 0);
        assert!(g.check().unwrap_err().message().contains("same cell"));
    }
}
