//! What a collision model says of a dataset's problems (`docs/original/sbmp.md` §6.1): the
//! original accepted every start, goal and basis waypoint as valid and every consecutive
//! pair of waypoints as a valid motion, so a faithful model must too, and the smallest
//! clearance over those states shows the original's effective margin.

use std::collections::BTreeMap;

use opof_sbmp::{dataset::Solved, dataset::World, motion::check_motion};
use opof_sdk::Result;

/// Counts of states and motions a model rejects among a dataset's problems.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Audit {
    /// Problems looked at.
    pub problems: usize,
    /// Starts the model rejects.
    pub invalid_starts: usize,
    /// Goals the model rejects.
    pub invalid_goals: usize,
    /// Basis waypoints looked at.
    pub waypoints: usize,
    /// Basis waypoints the model rejects.
    pub invalid_waypoints: usize,
    /// Motions between consecutive basis waypoints looked at.
    pub motions: usize,
    /// Those motions the model rejects at the validity resolution (`docs/original/sbmp.md`
    /// §7.1).
    pub invalid_motions: usize,
    /// The smallest distance of the robot's moving links to the scene over all starts
    /// and goals (metres).
    pub scene_clearance: f64,
    /// The smallest distance between the links of an active self pair over all starts
    /// and goals.
    pub self_clearance: f64,
    /// How many rejected starts, goals and basis waypoints each colliding pair (robot
    /// link, object or link) took part in.
    pub pairs: BTreeMap<(String, String), usize>,
}

impl Audit {
    /// Checks every start and goal of `problems` with `world`'s robot and geometry, and
    /// the bases of the first `with_bases` problems.
    pub fn of(world: &World, problems: &[Solved], with_bases: usize) -> Result<Audit> {
        let mut audit = Audit {
            problems: problems.len(),
            scene_clearance: f64::INFINITY,
            self_clearance: f64::INFINITY,
            ..Audit::default()
        };
        for (k, solved) in problems.iter().enumerate() {
            let instance = &solved.instance;
            let mut checker = world.checker(&instance.scene)?;
            for (q, invalid) in [
                (&instance.start, &mut audit.invalid_starts),
                (&instance.goal, &mut audit.invalid_goals),
            ] {
                if !checker.valid(q) {
                    *invalid += 1;
                    for pair in checker.collisions(q) {
                        *audit.pairs.entry(pair).or_default() += 1;
                    }
                }
                let (scene, own) = checker.clearance(q);
                audit.scene_clearance = audit.scene_clearance.min(scene);
                audit.self_clearance = audit.self_clearance.min(own);
            }
            if k >= with_bases {
                continue;
            }
            for w in &solved.basis {
                audit.waypoints += 1;
                if !checker.valid(w) {
                    audit.invalid_waypoints += 1;
                    for pair in checker.collisions(w) {
                        *audit.pairs.entry(pair).or_default() += 1;
                    }
                }
            }
            for pair in solved.basis.windows(2) {
                audit.motions += 1;
                let ok = check_motion(&world.space, &mut checker, &pair[0], &pair[1]);
                audit.invalid_motions += usize::from(!ok);
            }
        }
        Ok(audit)
    }

    /// Whether the model accepts everything looked at.
    pub fn all_valid(&self) -> bool {
        self.invalid_starts == 0
            && self.invalid_goals == 0
            && self.invalid_waypoints == 0
            && self.invalid_motions == 0
    }
}

impl std::fmt::Display for Audit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{} problems: {} starts and {} goals invalid; {} of {} basis waypoints and {} of {} motions invalid",
            self.problems,
            self.invalid_starts,
            self.invalid_goals,
            self.invalid_waypoints,
            self.waypoints,
            self.invalid_motions,
            self.motions
        )?;
        write!(
            f,
            "smallest clearance of starts and goals: {:.4} m to the scene, {:.4} m between links",
            self.scene_clearance, self.self_clearance
        )?;
        let mut pairs: Vec<_> = self.pairs.iter().collect();
        pairs.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        for ((a, b), n) in pairs.iter().take(10) {
            write!(f, "\n  {n:5} {a} / {b}")?;
        }
        Ok(())
    }
}
