//! Instance generators: sparse random obstacles (RandomWalk2D) and Wilson's perfect
//! mazes (Maze2D), as `docs/original/grid2d.md` §1 describes them.

use opof_sdk::rand::Rng;

use crate::grid::{Cell, Grid};

/// A RandomWalk2D instance: start and goal uniform over all cells (distinct), then
/// `obstacles` distinct blocked cells that avoid both. Reachability is not checked,
/// as in the original.
pub fn random_obstacles<R: Rng>(size: usize, obstacles: usize, rng: &mut R) -> Grid {
    let cells = size * size;
    assert!(obstacles + 2 <= cells, "too many obstacles for the board");
    let mut draw = || (rng.gen_range(0..size), rng.gen_range(0..size));
    let start = draw();
    let goal = loop {
        let g = draw();
        if g != start {
            break g;
        }
    };
    let mut blocked = vec![0u8; cells];
    for _ in 0..obstacles {
        loop {
            let cell = draw();
            let i = cell.0 * size + cell.1;
            if cell != start && cell != goal && blocked[i] == 0 {
                blocked[i] = 1;
                break;
            }
        }
    }
    Grid {
        size,
        blocked,
        start,
        goal,
    }
}

/// A Maze2D instance: a fresh perfect maze with start and goal uniform over its free
/// cells and distinct; the maze is regenerated whenever a draw fails, as in the
/// original. `size` must be odd and at least 5.
pub fn maze<R: Rng>(size: usize, rng: &mut R) -> Grid {
    loop {
        let padded = wilson_maze(maze_rooms(size), rng);
        let points = (interior_cell(size, rng), interior_cell(size, rng));
        if let Some(grid) = place_points(size, &padded, points) {
            return grid;
        }
    }
}

/// [`maze`] with the mazes drawn from `mazes` and the start/goal candidates from
/// `points`: the original dataset script's worker process, whose maze library was
/// reseeded at fork while its start/goal generator was not (`docs/original/grid2d.md`
/// §1.1), so every worker
/// replays one candidate stream, passed here as the same `points` seed.
pub fn maze_with_points<R: Rng, P: Rng>(size: usize, mazes: &mut R, points: &mut P) -> Grid {
    loop {
        let padded = wilson_maze(maze_rooms(size), mazes);
        let candidate = (interior_cell(size, points), interior_cell(size, points));
        if let Some(grid) = place_points(size, &padded, candidate) {
            return grid;
        }
    }
}

/// Rooms per side of a maze of `size` cells, which must be odd and at least 5.
fn maze_rooms(size: usize) -> usize {
    assert!(size % 2 == 1 && size >= 5, "maze size must be odd and >= 5");
    size.div_ceil(2)
}

/// A cell of the padded maze's interior, each coordinate uniform in `[1, size]`.
fn interior_cell<R: Rng>(size: usize, rng: &mut R) -> Cell {
    (rng.gen_range(1..=size), rng.gen_range(1..=size))
}

/// The cropped instance, if `start` and `goal` (padded coordinates) are distinct free
/// cells of `padded`.
fn place_points(size: usize, padded: &[u8], (start, goal): (Cell, Cell)) -> Option<Grid> {
    let side = size + 2;
    let wall = |(r, c): Cell| padded[r * side + c] == 1;
    if start == goal || wall(start) || wall(goal) {
        return None;
    }
    let blocked = (1..=size)
        .flat_map(|r| (1..=size).map(move |c| (r, c)))
        .map(|(r, c)| padded[r * side + c])
        .collect();
    Some(Grid {
        size,
        blocked,
        start: (start.0 - 1, start.1 - 1),
        goal: (goal.0 - 1, goal.1 - 1),
    })
}

/// Wilson's algorithm on a `k × k` room lattice, drawn into a padded
/// `(2k+1) × (2k+1)` grid of walls (1) and passages (0): a uniform spanning tree.
pub fn wilson_maze<R: Rng>(k: usize, rng: &mut R) -> Vec<u8> {
    let side = 2 * k + 1;
    let mut grid = vec![1u8; side * side];
    let room = |i: usize, j: usize| (2 * i + 1) * side + (2 * j + 1);
    let mut in_tree = vec![false; k * k];
    let first = rng.gen_range(0..k * k);
    in_tree[first] = true;
    grid[room(first / k, first % k)] = 0;
    let mut added = 1;
    // The last exit direction of each room on the current walk (index into DIRS).
    let mut exit = vec![0u8; k * k];
    const DIRS: [(isize, isize); 4] = [(-1, 0), (1, 0), (0, -1), (0, 1)];
    while added < k * k {
        let r0 = rng.gen_range(0..k * k);
        if in_tree[r0] {
            continue;
        }
        // Random walk until it hits the tree, remembering the last exit of each room.
        let mut current = r0;
        loop {
            let (i, j) = (current / k, current % k);
            let options: Vec<u8> = (0..4u8)
                .filter(|&d| {
                    let (di, dj) = DIRS[d as usize];
                    let (ni, nj) = (i as isize + di, j as isize + dj);
                    ni >= 0 && nj >= 0 && (ni as usize) < k && (nj as usize) < k
                })
                .collect();
            let d = options[rng.gen_range(0..options.len())];
            exit[current] = d;
            let (di, dj) = DIRS[d as usize];
            current = (i as isize + di) as usize * k + (j as isize + dj) as usize;
            if in_tree[current] {
                break;
            }
        }
        // Retrace from r0 along the last exits: the loop-erased walk joins the tree.
        let mut current = r0;
        while !in_tree[current] {
            let (i, j) = (current / k, current % k);
            let (di, dj) = DIRS[exit[current] as usize];
            in_tree[current] = true;
            added += 1;
            grid[room(i, j)] = 0;
            let (wr, wc) = ((2 * i + 1) as isize + di, (2 * j + 1) as isize + dj);
            grid[wr as usize * side + wc as usize] = 0;
            current = (i as isize + di) as usize * k + (j as isize + dj) as usize;
        }
    }
    grid
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::rand::{rngs::SmallRng, SeedableRng};
    use std::collections::HashSet;

    #[test]
    fn random_obstacle_boards_follow_the_spec() {
        let mut rng = SmallRng::seed_from_u64(1);
        for size in [5usize, 11, 21] {
            for _ in 0..50 {
                let g = random_obstacles(size, size / 2, &mut rng);
                assert!(g.check().is_ok());
                assert_eq!(g.blocked.iter().filter(|&&b| b == 1).count(), size / 2);
            }
        }
    }

    #[test]
    fn mazes_are_perfect_with_the_spec_structure() {
        let mut rng = SmallRng::seed_from_u64(2);
        for size in [5usize, 11, 21] {
            let k = size.div_ceil(2);
            for _ in 0..30 {
                let g = maze(size, &mut rng);
                g.check().unwrap();
                // n_free = 2k² − 1, rooms free, odd-odd cells walls.
                assert_eq!(g.free_cells(), 2 * k * k - 1);
                for r in 0..size {
                    for c in 0..size {
                        match (r % 2, c % 2) {
                            (0, 0) => assert!(g.is_free((r, c))),
                            (1, 1) => assert!(!g.is_free((r, c))),
                            _ => {}
                        }
                    }
                }
                // A tree: connected, and free cells − 1 edges between free neighbours.
                let dist = g.distances_from(g.start);
                assert!(dist
                    .iter()
                    .zip(&g.blocked)
                    .all(|(d, &b)| (b == 0) == d.is_some()));
                let edges: usize = (0..size)
                    .flat_map(|r| (0..size).map(move |c| (r, c)))
                    .filter(|&cell| g.is_free(cell))
                    .map(|cell| {
                        [(1, 0), (0, 1)]
                            .into_iter()
                            .filter(|&mv| g.step(cell, mv).is_some_and(|n| g.is_free(n)))
                            .count()
                    })
                    .sum();
                assert_eq!(edges, g.free_cells() - 1);
            }
        }
    }

    #[test]
    fn wilson_reaches_every_spanning_tree_of_the_3x3_lattice() {
        // The 3×3 room lattice has exactly 192 spanning trees; a uniform sampler hits
        // all of them in a few thousand draws (expected misses at 5000: ~192·e^-26).
        let mut rng = SmallRng::seed_from_u64(3);
        let trees: HashSet<Vec<u8>> = (0..5000).map(|_| wilson_maze(3, &mut rng)).collect();
        assert_eq!(trees.len(), 192);
    }
}
