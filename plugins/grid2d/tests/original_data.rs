//! The original package's own instances (`RandomWalk2D[size, original=DIR]`,
//! `Maze2D[size, original=DIR]`, `docs/original/grid2d.md` §1.2): the counts per split,
//! the first instances cell by cell, and the objectives of fixed parameters on the
//! 1000 test instances against the reference values of §5.
//!
//! Needs the original package's files, which the project does not ship:
//! `OPOF_GRID2D_ORIGINAL=$(plugins/grid2d/scripts/fetch-original.sh) cargo test -p
//! opof-grid2d --test original_data -- --ignored` (`.ci/run` does so).

use opof_grid2d::{grid::Grid, Maze2D, RandomWalk2D};
use opof_sdk::{Domain, DomainFactory, Parameters, Problem, Split, Tensor};

fn spec(name: &str, size: usize) -> String {
    let dir = std::env::var("OPOF_GRID2D_ORIGINAL").expect(
        "set OPOF_GRID2D_ORIGINAL to the folder plugins/grid2d/scripts/fetch-original.sh prints",
    );
    format!("{name}[{size}, original={dir}]")
}

fn create<D: DomainFactory>(spec: &str) -> D {
    D::create(&D::signature().parse(spec).unwrap()).unwrap()
}

/// Every problem of a split, in order.
fn problems(domain: &dyn Domain, split: Split) -> Vec<Problem> {
    let mut set = domain.problem_set(split, 0).unwrap();
    let n = set.len().unwrap();
    (0..n).map(|_| set.next(None).unwrap()).collect()
}

/// A grid as rows of `.` and `#`.
fn rows(grid: &Grid) -> Vec<String> {
    (grid.blocked.chunks(grid.size))
        .map(|r| r.iter().map(|&b| if b == 1 { '#' } else { '.' }).collect())
        .collect()
}

fn grid(problem: &Problem) -> Grid {
    Grid::from_payload(&problem.payload).unwrap()
}

/// The mean objective of `parameters(grid)` over the test instances, `repeats` seeds
/// each.
fn mean_objective(
    domain: &dyn Domain,
    repeats: u64,
    parameters: impl Fn(&Grid) -> Parameters,
) -> f64 {
    let mut planner = domain.planner().unwrap();
    let test = problems(domain, Split::Test);
    let mut sum = 0.0;
    for (i, problem) in test.iter().enumerate() {
        let p = parameters(&grid(problem));
        for r in 0..repeats {
            let seed = i as u64 * repeats + r;
            sum += planner.plan(problem, &p, seed).unwrap().objective;
        }
    }
    sum / (test.len() as u64 * repeats) as f64
}

#[test]
#[ignore = "needs the original package's files (OPOF_GRID2D_ORIGINAL)"]
fn every_split_holds_the_shipped_thousand() {
    for size in [5, 11, 21] {
        let walk: RandomWalk2D = create(&spec("RandomWalk2D", size));
        let maze: Maze2D = create(&spec("Maze2D", size));
        for domain in [&walk as &dyn Domain, &maze] {
            for split in [Split::Train, Split::Test] {
                assert_eq!(domain.problem_set(split, 0).unwrap().len(), Some(1000));
            }
        }
    }
}

#[test]
#[ignore = "needs the original package's files (OPOF_GRID2D_ORIGINAL)"]
fn the_first_test_instances_cell_by_cell() {
    let maze: Maze2D = create(&spec("Maze2D", 5));
    let test = problems(&maze, Split::Test);
    let (first, second) = (grid(&test[0]), grid(&test[1]));
    assert_eq!(rows(&first), [".#.#.", ".#.#.", ".....", ".#.#.", ".#.#."]);
    assert_eq!((first.start, first.goal), ((2, 3), (0, 2)));
    assert_eq!(rows(&second), [".....", ".###.", "...#.", "##.##", "....."]);
    assert_eq!((second.start, second.goal), ((4, 4), (0, 3)));
    let walk: RandomWalk2D = create(&spec("RandomWalk2D", 5));
    let test = problems(&walk, Split::Test);
    let (first, second) = (grid(&test[0]), grid(&test[1]));
    assert_eq!(rows(&first), ["...#.", ".....", ".....", ".....", ".#..."]);
    assert_eq!((first.start, first.goal), ((3, 4), (4, 3)));
    assert_eq!(rows(&second), ["...#.", ".....", ".....", "..#..", "....."]);
    assert_eq!((second.start, second.goal), ((2, 3), (2, 1)));
}

/// Maze2D parameters with `h(cell) = value(row, col)` (the planner scales by size²).
fn heuristic(size: usize, value: impl Fn(usize, usize) -> usize) -> Parameters {
    let n = size * size;
    let data = (0..n)
        .map(|i| value(i / size, i % size) as f32 / n as f32)
        .collect();
    Parameters(vec![Tensor::new(vec![n, 1], data).unwrap()])
}

#[test]
#[ignore = "needs the original package's files (OPOF_GRID2D_ORIGINAL)"]
fn fixed_heuristics_score_the_reference_values_exactly() {
    // (size, h ≡ 0, h = Manhattan distance to the goal), `docs/original/grid2d.md` §5.
    let table = [
        (5, -0.5405, -0.3984),
        (11, -0.5533, -0.3597),
        (21, -0.5045, -0.3329),
    ];
    for (size, zero, manhattan) in table {
        let maze: Maze2D = create(&spec("Maze2D", size));
        let got = mean_objective(&maze, 1, |_| heuristic(size, |_, _| 0));
        assert!((got - zero).abs() < 5e-5, "size {size}: h = 0 gives {got}");
        let got = mean_objective(&maze, 1, |g| {
            let (gr, gc) = g.goal;
            heuristic(size, |r, c| r.abs_diff(gr) + c.abs_diff(gc))
        });
        assert!(
            (got - manhattan).abs() < 5e-5,
            "size {size}: Manhattan gives {got}"
        );
    }
}

#[test]
#[ignore = "needs the original package's files (OPOF_GRID2D_ORIGINAL)"]
fn uniform_walks_score_the_reference_expectations() {
    // Expectations over random walks (`docs/original/grid2d.md` §5): 8 walks per
    // instance put the sampling error near 0.003.
    for (size, expected) in [(5, -0.8931), (11, -0.9403), (21, -0.9607)] {
        let walk: RandomWalk2D = create(&spec("RandomWalk2D", size));
        let uniform = Parameters(vec![Tensor::new(vec![1, 4], vec![0.25; 4]).unwrap()]);
        let got = mean_objective(&walk, 8, |_| uniform.clone());
        assert!(
            (got - expected).abs() < 0.015,
            "size {size}: {got} vs {expected}"
        );
    }
}
