//! Grid-world domains for opof-rs, as in the original opof-grid2d:
//!
//! - `RandomWalk2D[size]`: a random walk from start to goal among ⌊size/2⌋ random
//!   obstacles, parameterised by one probability per direction (`Simplex(1, 4)`);
//!   objective `−steps / (4·size²)`. By default a move off the board or into an
//!   obstacle fails the walk (−1), as the original's code does; `bounce=true` gives
//!   the README's stay-in-place rule instead.
//! - `Maze2D[size]`: A* through a perfect (Wilson) maze with one learned heuristic
//!   value per cell (`Interval(size²)`); objective `−expansions / n_free`.
//!
//! Both use `size² + 4` features (the board, then start and goal) and 1000 `train` and
//! 1000 `test` instances generated from a seed, instances read from a JSON Lines file
//! (`data=path`), or the original package's own instances (`original=DIR`, fetched by
//! `scripts/fetch-original.sh`). This crate is a plugin library; it holds no engine code.

pub mod astar;
pub mod dataset;
pub mod domain;
pub mod generate;
pub mod grid;
pub mod paper;
pub mod pickle;
pub mod random_walk;
pub mod render;

pub use domain::{Maze2D, RandomWalk2D};

opof_sdk::export_plugin! {
    domains: [RandomWalk2D, Maze2D],
    algorithms: [],
}
