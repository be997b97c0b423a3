//! The two domains: `RandomWalk2D[size]` and `Maze2D[size]`.

use std::path::PathBuf;

use opof_sdk::{
    bail, util::ProblemList, Args, Domain, DomainFactory, DomainInfo, FeatureKind, FeatureSpec,
    Outcome, ParameterSpace, Parameters, Planner, Problem, ProblemSet, Result, Signature, Split,
    Value,
};

use crate::{
    astar::MazePlanner,
    dataset::{self, Splits},
    generate,
    grid::Grid,
    paper,
    random_walk::{IllegalMove, RandomWalkPlanner},
    render,
};

/// The arguments both domains share: where the instances come from.
struct InstanceSource {
    count: usize,
    data_seed: u64,
    data: Option<PathBuf>,
    original: Option<PathBuf>,
}

fn with_source(signature: Signature) -> Signature {
    signature
        .optional(
            "count",
            Value::Int(1000),
            "instances per split when generated",
        )
        .optional(
            "data_seed",
            Value::Int(0),
            "seed of the generated instances",
        )
        .optional(
            "data",
            Value::None,
            "a JSON Lines file of instances to use instead of generated ones",
        )
        .optional(
            "original",
            Value::None,
            "the folder of the original package's files (scripts/fetch-original.sh): plan on its own train and test instances",
        )
}

impl InstanceSource {
    fn from_args(args: &Args) -> Result<Self> {
        let count: usize = args.get("count")?;
        if !(1..=dataset::MAX_INSTANCES).contains(&count) {
            bail!(
                "count must be between 1 and {} instances per split, got {count}",
                dataset::MAX_INSTANCES
            );
        }
        let path = |key: &str| -> Result<Option<PathBuf>> {
            Ok(args.get::<Option<String>>(key)?.map(PathBuf::from))
        };
        let (data, original) = (path("data")?, path("original")?);
        if data.is_some() && original.is_some() {
            bail!("data= and original= both name the instances: give one");
        }
        Ok(InstanceSource {
            count,
            data_seed: args.get("data_seed")?,
            data,
            original,
        })
    }

    /// Refuses a `count` of generated instances of `size` that would not fit in memory.
    fn check_generated(&self, size: usize) -> Result<()> {
        if self.count.saturating_mul(size * size) > dataset::MAX_GENERATED_CELLS {
            bail!(
                "count={} instances of size {size} are more than the {} board cells generated per split: give a smaller count",
                self.count,
                dataset::MAX_GENERATED_CELLS
            );
        }
        Ok(())
    }

    fn lists(
        &self,
        size: usize,
        stream: &str,
        generate: impl Fn(&mut opof_sdk::rand::rngs::SmallRng) -> Grid,
    ) -> Result<Splits> {
        match (&self.data, &self.original) {
            (Some(path), _) => dataset::from_file(path, size),
            (_, Some(dir)) => dataset::original(dir, stream, size),
            (None, None) => self
                .check_generated(size)
                .map(|()| dataset::generated(self.count, self.data_seed, stream, generate)),
        }
    }
}

fn grid_features(size: usize) -> Vec<FeatureSpec> {
    vec![FeatureSpec {
        name: "board, start, goal".into(),
        kind: FeatureKind::Flat {
            len: size * size + 4,
        },
    }]
}

fn problem_set(lists: &Splits, split: Split, seed: u64) -> Box<dyn ProblemSet> {
    Box::new(ProblemList::new(lists.get(split).to_vec(), split, seed))
}

/// `RandomWalk2D[size]`: a random walk from start to goal among ⌊size/2⌋ obstacles,
/// with learned direction probabilities; objective `−steps / (4·size²)`.
pub struct RandomWalk2D {
    spec: String,
    size: usize,
    rule: IllegalMove,
    lists: Splits,
}

impl DomainFactory for RandomWalk2D {
    fn signature() -> Signature {
        with_source(
            Signature::new(
                "RandomWalk2D",
                "random walk to a goal with learned direction probabilities",
            )
            .required("size", "side of the board (at least 2)")
            .optional(
                "bounce",
                Value::Bool(false),
                "stay put on an illegal move (the README's rule) instead of failing (the original's code)",
            ),
        )
    }

    fn create(args: &Args) -> Result<Self> {
        let size: usize = args.get("size")?;
        if !(2..=255).contains(&size) {
            bail!("RandomWalk2D needs 2 <= size <= 255, got {size}");
        }
        let rule = if args.get("bounce")? {
            IllegalMove::Bounce
        } else {
            IllegalMove::Absorb
        };
        let source = InstanceSource::from_args(args)?;
        let lists = source.lists(size, "random_walk2d", |rng| {
            generate::random_obstacles(size, size / 2, rng)
        })?;
        Ok(RandomWalk2D {
            spec: args.canonical(),
            size,
            rule,
            lists,
        })
    }

    fn default_spec() -> String {
        "RandomWalk2D[5]".into()
    }
}

impl Domain for RandomWalk2D {
    fn info(&self) -> DomainInfo {
        DomainInfo {
            spec: self.spec.clone(),
            description: Self::signature().doc,
            parameters: vec![ParameterSpace::Simplex { count: 1, dim: 4 }],
            features: grid_features(self.size),
            objective_range: [-1.0, -1.0 / (4 * self.size * self.size) as f64],
            // The paper ran the as-coded absorbing walk (`docs/original/grid2d.md` §2.1).
            defaults: None,
            references: match self.rule {
                IllegalMove::Absorb => paper::random_walk(self.size),
                IllegalMove::Bounce => Vec::new(),
            },
        }
    }

    fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>> {
        Ok(problem_set(&self.lists, split, seed))
    }

    fn planner(&self) -> Result<Box<dyn Planner>> {
        Ok(Box::new(RandomWalkPlanner { rule: self.rule }))
    }

    fn render(
        &self,
        problem: &Problem,
        parameters: Option<&Parameters>,
        outcome: Option<&Outcome>,
    ) -> Result<Option<String>> {
        let grid = Grid::from_payload(&problem.payload)?;
        let p = parameters
            .and_then(|p| p.0.first())
            .map(|t| t.data.as_slice());
        Ok(Some(render::random_walk(&self.spec, &grid, p, outcome)))
    }
}

/// `Maze2D[size]`: A* through a perfect maze with a learned per-cell heuristic;
/// objective `−expansions / n_free`.
pub struct Maze2D {
    spec: String,
    size: usize,
    lists: Splits,
}

impl DomainFactory for Maze2D {
    fn signature() -> Signature {
        with_source(
            Signature::new(
                "Maze2D",
                "A* through a perfect maze with a learned heuristic",
            )
            .required("size", "side of the maze (odd, at least 5)")
            .optional(
                "pool",
                Value::Int(0),
                "generate as the original's script on N processes did, every worker replaying one start/goal stream (the shipped data: 16); 0 draws each instance independently",
            ),
        )
    }

    fn create(args: &Args) -> Result<Self> {
        let size: usize = args.get("size")?;
        if size < 5 || size.is_multiple_of(2) || size > 255 {
            bail!("Maze2D needs an odd size between 5 and 255, got {size}");
        }
        let source = InstanceSource::from_args(args)?;
        let pool: usize = args.get("pool")?;
        let lists = match (pool, source.data.is_some() || source.original.is_some()) {
            (0, _) => source.lists(size, "maze2d", |rng| generate::maze(size, rng))?,
            (_, true) => {
                bail!("pool shapes generated instances: drop it when reading data= or original=")
            }
            (workers, false) => source.check_generated(size).map(|()| {
                dataset::pooled(
                    source.count,
                    source.data_seed,
                    workers,
                    "maze2d",
                    |mazes, points| generate::maze_with_points(size, mazes, points),
                )
            })?,
        };
        Ok(Maze2D {
            spec: args.canonical(),
            size,
            lists,
        })
    }

    fn default_spec() -> String {
        "Maze2D[5]".into()
    }
}

impl Domain for Maze2D {
    fn info(&self) -> DomainInfo {
        DomainInfo {
            spec: self.spec.clone(),
            description: Self::signature().doc,
            parameters: vec![ParameterSpace::Interval {
                count: self.size * self.size,
            }],
            features: grid_features(self.size),
            objective_range: [-1.0, 0.0],
            defaults: None,
            references: paper::maze(self.size),
        }
    }

    fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>> {
        Ok(problem_set(&self.lists, split, seed))
    }

    fn planner(&self) -> Result<Box<dyn Planner>> {
        Ok(Box::new(MazePlanner::default()))
    }

    fn render(
        &self,
        problem: &Problem,
        parameters: Option<&Parameters>,
        outcome: Option<&Outcome>,
    ) -> Result<Option<String>> {
        let grid = Grid::from_payload(&problem.payload)?;
        let h = match parameters {
            Some(p) => Some(crate::astar::heuristic(&grid, p)?),
            None => None,
        };
        Ok(Some(render::maze(&self.spec, &grid, h, outcome)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Cell;
    use opof_sdk::rand::{rngs::SmallRng, SeedableRng};
    use std::collections::HashSet;

    fn rw(spec: &str) -> RandomWalk2D {
        RandomWalk2D::create(&RandomWalk2D::signature().parse(spec).unwrap()).unwrap()
    }

    fn maze(spec: &str) -> Maze2D {
        Maze2D::create(&Maze2D::signature().parse(spec).unwrap()).unwrap()
    }

    #[test]
    fn infos_follow_the_spec_table() {
        let d = rw("RandomWalk2D[11, bounce=false]");
        let info = d.info();
        assert_eq!(info.spec, "RandomWalk2D[11]");
        assert_eq!(
            info.parameters,
            vec![ParameterSpace::Simplex { count: 1, dim: 4 }]
        );
        assert_eq!(info.features[0].kind, FeatureKind::Flat { len: 125 });
        let m = maze("Maze2D[21, count=3]").info();
        assert_eq!(m.spec, "Maze2D[21, count=3]");
        assert_eq!(m.parameters, vec![ParameterSpace::Interval { count: 441 }]);
        assert_eq!(m.features[0].kind, FeatureKind::Flat { len: 445 });
    }

    #[test]
    fn sizes_are_checked() {
        let err = |sig: Signature, spec: &str, make: fn(&Args) -> Result<()>| {
            make(&sig.parse(spec).unwrap()).unwrap_err().to_string()
        };
        assert!(err(Maze2D::signature(), "Maze2D[4]", |a| Maze2D::create(a)
            .map(drop))
        .contains("odd size"));
        assert!(err(RandomWalk2D::signature(), "RandomWalk2D[1]", |a| {
            RandomWalk2D::create(a).map(drop)
        })
        .contains("size"));
    }

    #[test]
    fn test_split_is_fixed_and_train_is_shuffled_by_seed() {
        let d = rw("RandomWalk2D[5, count=50]");
        let ids = |split, seed| -> Vec<u64> {
            let mut set = d.problem_set(split, seed).unwrap();
            (0..50).map(|_| set.next(None).unwrap().id).collect()
        };
        assert_eq!(ids(Split::Test, 1), (0..50).collect::<Vec<_>>());
        assert_eq!(ids(Split::Test, 2), ids(Split::Test, 1));
        assert_ne!(ids(Split::Train, 1), ids(Split::Train, 2));
        assert_eq!(d.problem_set(Split::Test, 0).unwrap().len(), Some(50));
    }

    /// Uniform parameters on generated instances land near the spec's reference
    /// expectations for the shipped data (which differ only in the instances drawn).
    #[test]
    fn uniform_random_walk_matches_the_reference_level() {
        for (size, reference) in [(5, -0.8931), (11, -0.9403)] {
            let d = rw(&format!("RandomWalk2D[{size}]"));
            let mut planner = d.planner().unwrap();
            let p = Parameters(vec![
                opof_sdk::Tensor::new(vec![1, 4], vec![0.25; 4]).unwrap()
            ]);
            let mean = d
                .lists
                .test
                .iter()
                .enumerate()
                .map(|(i, pr)| planner.plan(pr, &p, i as u64).unwrap().objective)
                .sum::<f64>()
                / 1000.0;
            assert!(
                (mean - reference).abs() < 0.03,
                "size {size}: {mean} vs {reference}"
            );
        }
    }

    #[test]
    fn zero_heuristic_on_generated_mazes_matches_the_reference_level() {
        // Shipped data: h ≡ 0 gives −0.5405 (5) and −0.5533 (11). Its splits hold only
        // 115–178 distinct (start, goal) pairs (the forked-RNG artifact of
        // `docs/original/grid2d.md` §1.1),
        // so its means carry a sampling error of a few hundredths; ours are drawn
        // independently (generated means: −0.56 and −0.52 on train).
        for (size, reference) in [(5, -0.5405), (11, -0.5533)] {
            let d = maze(&format!("Maze2D[{size}]"));
            let mut planner = d.planner().unwrap();
            let n = size * size;
            let p = Parameters(vec![opof_sdk::Tensor::zeros(vec![n, 1])]);
            let mean = d
                .lists
                .test
                .iter()
                .map(|pr| planner.plan(pr, &p, 0).unwrap().objective)
                .sum::<f64>()
                / 1000.0;
            assert!(
                (mean - reference).abs() < 0.05,
                "size {size}: {mean} vs {reference}"
            );
        }
    }

    /// The start/goal pairs of a list.
    fn pairs(list: &[Problem]) -> HashSet<(Cell, Cell)> {
        list.iter()
            .map(|p| Grid::from_payload(&p.payload).unwrap())
            .map(|g| (g.start, g.goal))
            .collect()
    }

    #[test]
    fn pooled_mazes_repeat_their_pairs_within_and_across_splits() {
        // The shipped splits of 1000 hold 115–178 distinct pairs, most in both splits
        // (`docs/original/grid2d.md` §1.1); drawn independently, a size-11 split has nearly 1000.
        let pooled = maze("Maze2D[11, pool=16]");
        let (train, test) = (pairs(&pooled.lists.train), pairs(&pooled.lists.test));
        assert!((100..=200).contains(&train.len()), "{}", train.len());
        assert!(train.intersection(&test).count() * 10 >= train.len() * 9);
        let independent = maze("Maze2D[11]");
        assert!(pairs(&independent.lists.train).len() > 900);
        // The mazes stay perfect, and differ between the splits.
        for problem in pooled.lists.train.iter().chain(&pooled.lists.test) {
            let grid = Grid::from_payload(&problem.payload).unwrap();
            assert_eq!(grid.free_cells(), 2 * 6 * 6 - 1);
        }
        assert_ne!(pooled.lists.train[0], pooled.lists.test[0]);
        let again = maze("Maze2D[11, pool=16]");
        assert_eq!(again.lists.test, pooled.lists.test);
    }

    #[test]
    fn pool_is_refused_with_a_data_file() {
        let args = Maze2D::signature()
            .parse("Maze2D[5, pool=16, data=mine.jsonl]")
            .unwrap();
        let message = Maze2D::create(&args).err().unwrap().to_string();
        assert!(message.contains("drop it"), "{message}");
    }

    #[test]
    fn renders_are_svg() {
        let d = maze("Maze2D[5, count=2]");
        let problem = d.lists.test[0].clone();
        let info = d.info();
        let params = Parameters::sample(&info.parameters, &mut SmallRng::seed_from_u64(0));
        let outcome = d.planner().unwrap().plan(&problem, &params, 0).unwrap();
        let svg = d
            .render(&problem, Some(&params), Some(&outcome))
            .unwrap()
            .unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        let r = rw("RandomWalk2D[5, count=2]");
        let svg = r.render(&r.lists.test[0], None, None).unwrap().unwrap();
        assert!(svg.contains("#33ff33"));
    }
}
