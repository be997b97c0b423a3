//! What a domain's problem sets and planners share: the environment, the planner and
//! its budget, the world, and the problems (generated, cached or read).

use std::sync::{Arc, OnceLock};

use opof_sdk::{Error, ParameterSpace, Parameters, Problem, Reference, Result, Split};

use crate::{
    dataset::{Cache, OriginalProblems, Solved, World},
    env::Env,
    planner::{experience::Library, lbkpiece, Budget},
};

pub use crate::profile::{PlannerKind, Profile};
use crate::{
    parameters,
    profile::{self},
};

/// What a domain shares with its problem sets and planners: the environment, the
/// planner and its budget, the world problems are made in, and where they come from.
pub(super) struct Shared {
    pub(super) env: Env,
    pub(super) planner: PlannerKind,
    pub(super) profile: Profile,
    pub(super) budget: Budget,
    pub(super) world: World,
    pub(super) key: String,
    pub(super) data_seed: u64,
    pub(super) train: usize,
    pub(super) test: usize,
    pub(super) experiences: usize,
    pub(super) sigma: f64,
    pub(super) folder: Option<OriginalProblems>,
    pub(super) library: OnceLock<std::result::Result<Library, String>>,
}

impl Shared {
    pub(super) fn problem(&self, split: Split, index: usize) -> Result<Arc<Solved>> {
        match &self.folder {
            Some(folder) => {
                let solved = match split {
                    Split::Train => &folder.train,
                    Split::Test => &folder.test,
                };
                Ok(Arc::new(solved[index].clone()))
            }
            None => Cache::global().get(&self.key, &self.world, self.data_seed, split, index),
        }
    }

    /// Makes problems `0..n` of `split` on all cores (each once per process).
    pub(super) fn prepare(&self, split: Split, n: usize) -> Result<()> {
        if self.folder.is_some() {
            return Ok(());
        }
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let next = std::sync::atomic::AtomicUsize::new(0);
        std::thread::scope(|s| {
            let workers: Vec<_> = (0..threads.min(n.max(1)))
                .map(|_| {
                    s.spawn(|| -> Result<()> {
                        loop {
                            let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            if i >= n {
                                return Ok(());
                            }
                            self.problem(split, i)?;
                        }
                    })
                })
                .collect();
            workers.into_iter().try_for_each(|w| {
                w.join()
                    .map_err(|_| Error::new("problem generation panicked"))?
            })
        })
    }

    /// The experience library: the bases of the first training problems.
    pub(super) fn library(&self) -> Result<Library> {
        self.library
            .get_or_init(|| {
                self.prepare(Split::Train, self.experiences)
                    .and_then(|()| {
                        (0..self.experiences)
                            .map(|i| self.problem(Split::Train, i).map(|s| s.basis.clone()))
                            .collect::<Result<Vec<_>>>()
                    })
                    .map(Arc::new)
                    .map_err(|e| e.message().to_owned())
            })
            .clone()
            .map_err(Error::new)
    }

    pub(super) fn to_problem(&self, index: usize, solved: &Solved) -> Result<Problem> {
        let i = &solved.instance;
        let mut features = self.world.env.scene_features(&i.scene);
        features.extend(i.start.iter().map(|&v| v as f32));
        features.extend(i.goal.iter().map(|&v| v as f32));
        Ok(Problem {
            id: index as u64,
            features: vec![opof_sdk::Tensor::vector(features)],
            payload: serde_json::to_vec(i).map_err(|e| Error::new(e.to_string()))?,
        })
    }

    pub(super) fn spaces(&self) -> Vec<ParameterSpace> {
        let d = self.world.space.dim();
        match (self.planner, self.profile) {
            (PlannerKind::RrtConnect, Profile::Paper) => vec![
                ParameterSpace::Interval { count: 1 },
                ParameterSpace::Simplex {
                    count: 1,
                    dim: self.experiences,
                },
            ],
            (PlannerKind::RrtConnect, Profile::Package) => vec![ParameterSpace::Simplex {
                count: 1,
                dim: self.experiences,
            }],
            (PlannerKind::Lbkpiece1, _) => vec![
                ParameterSpace::Interval { count: 3 },
                ParameterSpace::Interval { count: 2 * d },
            ],
        }
    }

    /// The paper's figures, for the paper profile under its time budget (the only
    /// setting they were measured in).
    pub(super) fn paper_references(&self) -> Vec<Reference> {
        match self.profile == Profile::Paper && matches!(self.budget, Budget::Time(_)) {
            true => profile::paper_references(self.env, self.planner),
            false => Vec::new(),
        }
    }

    /// The planner's default settings as a point of [`spaces`](Self::spaces): OMPL's
    /// automatic range (a fifth of the space's extent, 3.77 for the UR5) and LBKPIECE1
    /// fractions; every experience weighted alike; and, for LBKPIECE1's projection, the
    /// first two planning joints' angles (OMPL's default projection of a compound space
    /// of SO(2) joints projects onto its first component; the parameter space needs two
    /// rows, so the second joint is the second).
    pub(super) fn defaults(&self) -> Parameters {
        let d = self.world.space.dim();
        let auto_range = parameters::RANGE.encode(0.2 * self.world.space.max_extent());
        let weights = || {
            let k = self.experiences;
            opof_sdk::Tensor::new(vec![1, k], vec![1.0 / k as f32; k])
                .expect("a 1 × k tensor of k values")
        };
        let column = |values: Vec<f32>| {
            let n = values.len();
            opof_sdk::Tensor::new(vec![n, 1], values).expect("an n × 1 tensor of n values")
        };
        Parameters(match (self.planner, self.profile) {
            (PlannerKind::RrtConnect, Profile::Paper) => vec![column(vec![auto_range]), weights()],
            (PlannerKind::RrtConnect, Profile::Package) => vec![weights()],
            (PlannerKind::Lbkpiece1, _) => {
                let ompl = lbkpiece::Settings::defaults(d);
                let border = parameters::BORDER_FRACTION.encode(ompl.border_fraction);
                let valid =
                    parameters::MIN_VALID_PATH_FRACTION.encode(ompl.min_valid_path_fraction);
                let projection = ompl
                    .projection
                    .concat()
                    .into_iter()
                    .map(|v| v as f32)
                    .collect();
                vec![column(vec![auto_range, border, valid]), column(projection)]
            }
        })
    }
}
