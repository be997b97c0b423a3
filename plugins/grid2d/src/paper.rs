//! The OPOF paper's results on the grid world (Lee et al. 2023, Table 2;
//! `docs/original/grid2d.md` §4), with the budgets they were trained on.

use opof_sdk::Reference;

/// Where the figures come from.
const SOURCE: &str = "OPOF paper, Table 2";

/// `(size, GC objective, GC hours, SMAC objective, SMAC hours)` per domain.
const RANDOM_WALK: [(usize, f64, f64, f64, f64); 3] = [
    (5, -0.518, 1.1, -0.905, 0.6),
    (11, -0.749, 1.1, -0.946, 0.7),
    (21, -0.856, 1.2, -0.966, 1.0),
];
const MAZE: [(usize, f64, f64, f64, f64); 3] = [
    (5, -0.379, 0.5, -0.524, 1.6),
    (11, -0.468, 0.5, -0.545, 8.3),
    (21, -0.472, 0.5, -0.508, 12.3),
];

/// Both domains trained with 8 workers.
const WORKERS: usize = 8;

fn lookup(table: &[(usize, f64, f64, f64, f64)], size: usize, calls: u64) -> Vec<Reference> {
    let Some(&(_, gc, gc_hours, smac, smac_hours)) = table.iter().find(|row| row.0 == size) else {
        return Vec::new();
    };
    [("gc", gc, gc_hours), ("smac", smac, smac_hours)]
        .into_iter()
        .map(|(algorithm, objective, hours)| Reference {
            source: SOURCE.into(),
            algorithm: algorithm.into(),
            objective,
            calls,
            workers: WORKERS,
            hours: Some(hours),
        })
        .collect()
}

/// The paper's figures for `RandomWalk2D[size]` (200K calls), as the paper ran it.
pub fn random_walk(size: usize) -> Vec<Reference> {
    lookup(&RANDOM_WALK, size, 200_000)
}

/// The paper's figures for `Maze2D[size]` (150K calls).
pub fn maze(size: usize) -> Vec<Reference> {
    lookup(&MAZE, size, 150_000)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_has_gc_and_smac_for_the_published_sizes_only() {
        let rw = random_walk(11);
        assert_eq!(rw.len(), 2);
        assert_eq!((rw[0].algorithm.as_str(), rw[0].objective), ("gc", -0.749));
        assert_eq!(
            (rw[1].algorithm.as_str(), rw[1].objective),
            ("smac", -0.946)
        );
        assert_eq!(maze(21)[1].hours, Some(12.3));
        assert_eq!(maze(5)[0].calls, 150_000);
        assert!(random_walk(7).is_empty());
    }
}
