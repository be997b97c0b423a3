//! The RandomWalk2D planner: a walk with fixed direction probabilities
//! (`docs/original/grid2d.md` §2).

use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, Rng, SeedableRng},
    Outcome, Parameters, Planner, Problem, Result,
};

use crate::grid::{Grid, MOVES};

/// What happens on a move off the board or into an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IllegalMove {
    /// The original's code (the default, and what the paper's numbers reflect): the
    /// move is taken, the walker is stuck from then on, and the walk scores −1.
    Absorb,
    /// The original's README (an explicit deviation): the walker stays put and the
    /// step still counts.
    Bounce,
}

/// How a walk ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Walk {
    /// Steps counted, at most `4·size²`.
    pub steps: usize,
    /// Whether the goal was reached within the step cap.
    pub reached: bool,
}

impl Walk {
    /// The objective `−steps / (4·size²)`, −1 for a walk that failed.
    pub fn objective(&self, size: usize) -> f64 {
        let cap = (4 * size * size) as f64;
        if self.reached {
            -(self.steps as f64) / cap
        } else {
            -1.0
        }
    }
}

/// Cumulative thresholds of a probability vector, normalised by its sum: direction
/// `i` is the first whose threshold exceeds a uniform draw (NumPy's `choice`).
pub fn thresholds(p: &[f32]) -> Result<[f64; 3]> {
    if p.len() != 4 {
        bail!(
            "RandomWalk2D needs 4 direction probabilities, got {}",
            p.len()
        );
    }
    if p.iter().any(|v| v.is_nan() || *v < 0.0) {
        bail!("direction probabilities must be non-negative numbers, got {p:?}");
    }
    let total: f64 = p.iter().map(|&v| v as f64).sum();
    if total <= 0.0 {
        bail!("direction probabilities must not all be zero");
    }
    let mut acc = 0.0;
    let mut t = [0.0; 3];
    for (i, slot) in t.iter_mut().enumerate() {
        acc += p[i] as f64;
        *slot = acc / total;
    }
    Ok(t)
}

/// Walks from the start with direction thresholds `t` until the goal, the step cap
/// `4·size²`, or (under [`IllegalMove::Absorb`]) the first illegal move.
pub fn walk(grid: &Grid, t: &[f64; 3], rule: IllegalMove, rng: &mut SmallRng) -> Walk {
    let cap = 4 * grid.size * grid.size;
    let size = grid.size as isize;
    let (mut r, mut c) = (grid.start.0 as isize, grid.start.1 as isize);
    let (gr, gc) = (grid.goal.0 as isize, grid.goal.1 as isize);
    for step in 1..=cap {
        let u: f64 = rng.gen();
        let a = (u >= t[0]) as usize + (u >= t[1]) as usize + (u >= t[2]) as usize;
        let (nr, nc) = (r + MOVES[a].0, c + MOVES[a].1);
        let legal = nr >= 0
            && nc >= 0
            && nr < size
            && nc < size
            && grid.blocked[(nr * size + nc) as usize] == 0;
        if legal {
            (r, c) = (nr, nc);
            if (r, c) == (gr, gc) {
                return Walk {
                    steps: step,
                    reached: step < cap,
                };
            }
        } else if rule == IllegalMove::Absorb {
            return Walk {
                steps: cap,
                reached: false,
            };
        }
    }
    Walk {
        steps: cap,
        reached: false,
    }
}

/// The RandomWalk2D planner. Each call seeds its own generator from the call seed.
pub struct RandomWalkPlanner {
    /// The illegal-move rule.
    pub rule: IllegalMove,
}

impl Planner for RandomWalkPlanner {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        let grid = Grid::from_payload(&problem.payload)?;
        let p = parameters.0.first().ok_or_else(|| {
            opof_sdk::Error::new("RandomWalk2D needs one Simplex(1, 4) parameter")
        })?;
        let t = thresholds(&p.data)?;
        let walk = walk(&grid, &t, self.rule, &mut SmallRng::seed_from_u64(seed));
        Ok(Outcome::new(walk.objective(grid.size))
            .with_metric("steps", walk.steps as f64)
            .with_metric("reached", walk.reached as u8 as f64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact expected objective, by propagating the walker's distribution step by
    /// step (an absorbing Markov chain), independent of the sampling code.
    fn exact(grid: &Grid, p: [f64; 4], rule: IllegalMove) -> f64 {
        let n = grid.size;
        let cap = 4 * n * n;
        let mut mass = vec![0.0; n * n];
        mass[grid.index(grid.start)] = 1.0;
        let mut value = 0.0;
        for step in 1..=cap {
            let mut next = vec![0.0; n * n];
            for cell in 0..n * n {
                if mass[cell] == 0.0 {
                    continue;
                }
                for (a, mv) in MOVES.iter().enumerate() {
                    let w = mass[cell] * p[a];
                    match grid
                        .step((cell / n, cell % n), *mv)
                        .filter(|&x| grid.is_free(x))
                    {
                        Some(to) if to == grid.goal => {
                            value -= w * if step < cap {
                                step as f64 / cap as f64
                            } else {
                                1.0
                            }
                        }
                        Some(to) => next[grid.index(to)] += w,
                        None if rule == IllegalMove::Bounce => next[cell] += w,
                        None => value -= w,
                    }
                }
            }
            mass = next;
        }
        value - mass.iter().sum::<f64>()
    }

    fn mean(grid: &Grid, p: [f32; 4], rule: IllegalMove, calls: u64) -> f64 {
        let t = thresholds(&p).unwrap();
        let mut rng = SmallRng::seed_from_u64(11);
        (0..calls)
            .map(|_| walk(grid, &t, rule, &mut rng).objective(grid.size))
            .sum::<f64>()
            / calls as f64
    }

    fn test0() -> Grid {
        Grid::from_rows(
            &["...#.", ".....", ".....", ".....", ".#..."],
            (3, 4),
            (4, 3),
        )
    }

    fn test1() -> Grid {
        Grid::from_rows(
            &["...#.", ".....", ".....", "..#..", "....."],
            (2, 3),
            (2, 1),
        )
    }

    #[test]
    fn exact_expectations_match_the_worked_instances() {
        let cases = [
            (test0(), [0.25; 4], -0.803691, -0.312131),
            (test0(), [0.1, 0.4, 0.2, 0.3], -0.919270, -0.851997),
            (test1(), [0.25; 4], -0.870370, -0.401555),
            (test1(), [0.1, 0.4, 0.2, 0.3], -0.856260, -0.589511),
        ];
        for (grid, p, absorb, bounce) in cases {
            assert!((exact(&grid, p, IllegalMove::Absorb) - absorb).abs() < 1e-6);
            assert!((exact(&grid, p, IllegalMove::Bounce) - bounce).abs() < 1e-6);
        }
    }

    #[test]
    fn sampled_walks_match_the_exact_expectations() {
        // 40 000 seeded walks: the standard error is below 0.002, the bound is 0.01.
        for grid in [test0(), test1()] {
            for p in [[0.25f32; 4], [0.1, 0.4, 0.2, 0.3]] {
                let pf = p.map(|v| v as f64);
                for rule in [IllegalMove::Absorb, IllegalMove::Bounce] {
                    let sampled = mean(&grid, p, rule, 40_000);
                    let expected = exact(&grid, pf, rule);
                    assert!(
                        (sampled - expected).abs() < 0.01,
                        "{rule:?} {p:?}: {sampled} vs {expected}"
                    );
                }
            }
        }
    }

    #[test]
    fn thresholds_normalise_and_reject_bad_vectors() {
        assert_eq!(
            thresholds(&[1.0, 1.0, 1.0, 1.0]).unwrap(),
            [0.25, 0.5, 0.75]
        );
        assert!(thresholds(&[0.5, -0.1, 0.3, 0.3]).is_err());
        assert!(thresholds(&[f32::NAN, 0.1, 0.3, 0.3]).is_err());
        assert!(thresholds(&[0.0; 4]).is_err());
    }

    #[test]
    fn a_certain_first_move_off_the_board_absorbs() {
        // From the bottom row, "row + 1" with certainty leaves the board at once.
        let grid = Grid::from_rows(&["...", "...", "..."], (2, 0), (0, 0));
        let t = thresholds(&[1.0, 0.0, 0.0, 0.0]).unwrap();
        let w = walk(
            &grid,
            &t,
            IllegalMove::Absorb,
            &mut SmallRng::seed_from_u64(0),
        );
        assert_eq!((w.steps, w.reached, w.objective(3)), (36, false, -1.0));
        let t = thresholds(&[0.0, 1.0, 0.0, 0.0]).unwrap();
        let w = walk(
            &grid,
            &t,
            IllegalMove::Absorb,
            &mut SmallRng::seed_from_u64(0),
        );
        assert_eq!((w.steps, w.objective(3)), (2, -2.0 / 36.0));
    }
}
