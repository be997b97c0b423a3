//! `SBMPHyp[env, planner, ...]`: the domain the host loads. This module holds its
//! arguments and its info; `shared` is what every problem set and call shares,
//! `problems` the generated training problems, `call` one planner call (the settings
//! decoded, the planner run, the result scored), `robots` the choice of the robot it
//! plans for.

use std::{
    path::PathBuf,
    sync::{Arc, OnceLock},
    time::Duration,
};

use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, seq::SliceRandom, SeedableRng},
    util::ProblemList,
    Args, Domain, DomainFactory, DomainInfo, Error, FeatureKind, FeatureSpec, Outcome, Parameters,
    Planner, Problem, ProblemSet, Result, Signature, Split, Value,
};

use crate::{
    collision::Contacts,
    dataset::{original_problems, Basis, Instance, OriginalProblems, World},
    env::Env,
    planner::Budget,
    render,
    robot::source::RobotSource,
};

mod call;
mod problems;
mod robots;
mod shared;

use call::SbmpPlanner;
use problems::Generated;
use robots::{original_robot, robot_source};
use shared::Shared;

use crate::profile::{iterations, seconds};
pub use crate::profile::{PlannerKind, Profile};

/// `SBMPHyp[env, planner]`.
pub struct SbmpHyp {
    spec: String,
    shared: Arc<Shared>,
}

impl DomainFactory for SbmpHyp {
    fn signature() -> Signature {
        Signature::new(
            "SBMPHyp",
            "learned parameters of a sampling-based motion planner (UR5 in a cage, Fetch at a bookshelf)",
        )
        .required("env", "Cage or Bookshelf (Table: with original=DIR, data=DIR or robot=FILE only)")
        .required("planner", "RRTConnect or LBKPIECE1")
        .optional("profile", Value::Str("paper".into()), "paper (v0.2.0) or package (v0.3.0)")
        .optional(
            "budget",
            Value::Str("default".into()),
            "time (1/2/3 s, objective -seconds), iterations (objective -iterations/budget), or the profile's default",
        )
        .optional("train", Value::Int(1000), "generated training problems")
        .optional("test", Value::Int(100), "generated test problems")
        .optional("experiences", Value::Int(50), "paths in RRTConnect's experience library")
        .optional("data_seed", Value::Int(0), "seed of the generated problems")
        .optional(
            "data",
            Value::None,
            "a folder of the original's scene/task/basis YAML files instead of generated problems",
        )
        .optional(
            "original",
            Value::None,
            "the original opof_sbmp package, unpacked (scripts/fetch-original.sh): its dataset of env and its robot, meshes as convex hulls",
        )
        .optional(
            "contacts",
            Value::None,
            "exact (shapes collide when they overlap) or bullet (closer than PyBullet's contact threshold, as the original counted); default bullet with original=, else exact",
        )
        .optional(
            "sigma",
            Value::Float(0.2),
            "σ of the experience sampler, divided by the number of joints as in the original",
        )
        .optional(
            "robot",
            Value::None,
            "a URDF file (primitives, or STL meshes beside it as convex hulls) instead of the environment's robot",
        )
        .optional(
            "srdf",
            Value::None,
            "with robot=: an SRDF file whose disable_collisions pairs skip self-collision",
        )
        .optional(
            "group",
            Value::None,
            "with robot=: the planning joints, [j1, j2, ...] (default: the environment robot's; joints outside it stay at 0)",
        )
        .optional(
            "tips",
            Value::None,
            "with robot=: the links the environment's IK targets are for (default: the environment robot's)",
        )
        .optional(
            "base",
            Value::None,
            "with robot=: the root link's world pose, [x, y, z] or [x, y, z, roll, pitch, yaw] (default: the environment robot's)",
        )
    }

    fn create(args: &Args) -> Result<Self> {
        let env = Env::parse(&args.get::<String>("env")?)?;
        let planner = match args.get::<String>("planner")?.as_str() {
            "RRTConnect" => PlannerKind::RrtConnect,
            "LBKPIECE1" => PlannerKind::Lbkpiece1,
            other => bail!("SBMPHyp has no planner '{other}': use RRTConnect or LBKPIECE1"),
        };
        let profile = match args.get::<String>("profile")?.as_str() {
            "paper" => Profile::Paper,
            "package" => Profile::Package,
            other => bail!("unknown profile '{other}': use paper or package"),
        };
        let budget = match (args.get::<String>("budget")?.as_str(), profile) {
            ("time", _) | ("default", Profile::Paper) => {
                Budget::Time(Duration::from_secs_f64(seconds(env)))
            }
            ("iterations", _) | ("default", Profile::Package) => {
                Budget::Iterations(iterations(env, planner))
            }
            (other, _) => bail!("unknown budget '{other}': use time, iterations or default"),
        };
        let positive = |name: &str| -> Result<usize> {
            let v: i64 = args.get(name)?;
            if v < 1 {
                bail!("{name} must be at least 1, got {v}");
            }
            Ok(v as usize)
        };
        let (train, test, experiences) = (
            positive("train")?,
            positive("test")?,
            positive("experiences")?,
        );
        let geometry = profile;
        let original = args.get::<Option<String>>("original")?.map(PathBuf::from);
        let source = match &original {
            Some(dir) => original_robot(args, env, dir, profile)?,
            None => robot_source(args, env)?,
        };
        let robot = Arc::new(source.load().map_err(|e| match &source {
            RobotSource::Builtin(_) => e,
            RobotSource::File { .. } => e.context(format!(
                "cannot set the robot up for {} (group=[...], tips=[...] and base=[...] name its planning joints, IK links and placement; they default to the {:?}'s)",
                env.name(),
                env.robot()
            )),
        })?);
        let d = robot.dof();
        let data = match &original {
            Some(dir) => Some(original_problems(dir, env)),
            None => args.get::<Option<String>>("data")?.map(PathBuf::from),
        };
        let folder = data
            .map(|dir| OriginalProblems::read(&dir, env, d))
            .transpose()?;
        if folder.is_none() && env == Env::Table && matches!(source, RobotSource::Builtin(_)) {
            bail!(
                "Table problems with the built-in Baxter take over 15 CPU-minutes each to generate: pass original=DIR (the original package, plugins/sbmp/scripts/fetch-original.sh), data=DIR or robot=FILE.urdf (its primitives reject 43 % of the original's own Table goals, and LBKPIECE1 solves almost none of the crossed-arm goals it accepts)"
            );
        }
        let (train, test) = match &folder {
            Some(f) => (f.train.len(), f.test.len()),
            None => (train, test),
        };
        if experiences > train {
            bail!("experiences ({experiences}) cannot exceed the training problems ({train})");
        }
        let data_seed = args.get::<i64>("data_seed")? as u64;
        let sigma: f64 = args.get("sigma")?;
        let contacts = match args.get::<Option<String>>("contacts")?.as_deref() {
            Some("bullet") => Contacts::Bullet,
            Some("exact") => Contacts::default(),
            None if original.is_some() => Contacts::Bullet,
            None => Contacts::default(),
            Some(other) => bail!("unknown contacts '{other}': use exact or bullet"),
        };
        let world = World::with_contacts(
            env,
            geometry,
            robot,
            source.description()?,
            if profile == Profile::Package && env == Env::Bookshelf {
                Basis::Interpolated
            } else {
                Basis::Waypoints
            },
            contacts,
        );
        Ok(SbmpHyp {
            spec: args.canonical(),
            shared: Arc::new(Shared {
                env,
                planner,
                profile,
                budget,
                key: world.fingerprint(data_seed),
                world,
                data_seed,
                train,
                test,
                experiences,
                sigma,
                folder,
                library: OnceLock::new(),
            }),
        })
    }

    fn default_spec() -> String {
        "SBMPHyp[Cage, RRTConnect, budget=iterations]".into()
    }
}

impl SbmpHyp {
    /// Draws `problem` with the path of `outcome` (if any) through `draw`.
    fn picture<T>(
        &self,
        problem: &Problem,
        outcome: Option<&Outcome>,
        draw: impl FnOnce(&render::Picture<'_>) -> T,
    ) -> Result<T> {
        let s = &self.shared;
        let instance: Instance = serde_json::from_slice(&problem.payload)
            .map_err(|e| Error::new(format!("not an SBMPHyp problem: {e}")))?;
        let path: Vec<Vec<f64>> = outcome
            .and_then(|o| o.artifact.as_deref())
            .map(serde_json::from_slice)
            .transpose()
            .map_err(|e| Error::new(format!("not an SBMPHyp path: {e}")))?
            .unwrap_or_default();
        let obstacles = s.env.obstacles(&instance.scene, s.world.geometry)?;
        Ok(draw(&render::Picture {
            robot: s.world.robot(),
            obstacles: &obstacles,
            start: &instance.start,
            goal: &instance.goal,
            path: &path,
        }))
    }
}

impl Domain for SbmpHyp {
    fn info(&self) -> DomainInfo {
        let s = &self.shared;
        let dim = s.env.scene_feature_len() + 2 * s.world.space.dim();
        DomainInfo {
            spec: self.spec.clone(),
            description: Self::signature().doc,
            parameters: s.spaces(),
            features: vec![FeatureSpec {
                name: "scene features, start, goal".into(),
                kind: FeatureKind::Flat { len: dim },
            }],
            objective_range: match s.budget {
                Budget::Time(t) => [-t.as_secs_f64(), 0.0],
                Budget::Iterations(_) => [-1.0, 0.0],
            },
            references: s.paper_references(),
            defaults: Some(s.defaults()),
        }
    }

    fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>> {
        let s = &self.shared;
        let n = match split {
            Split::Train => s.train,
            Split::Test => s.test,
        };
        if split == Split::Test || s.folder.is_some() {
            // Made up front (in parallel): evaluation visits them all.
            s.prepare(split, n)?;
            let problems = (0..n)
                .map(|i| s.problem(split, i).and_then(|p| s.to_problem(i, &p)))
                .collect::<Result<Vec<_>>>()?;
            return Ok(Box::new(ProblemList::new(problems, split, seed)));
        }
        let mut order: Vec<usize> = (0..n).collect();
        let mut rng = SmallRng::seed_from_u64(seed);
        order.shuffle(&mut rng);
        Ok(Box::new(Generated {
            shared: self.shared.clone(),
            order,
            cursor: 0,
            rng,
        }))
    }

    fn planner(&self) -> Result<Box<dyn Planner>> {
        Ok(Box::new(SbmpPlanner {
            shared: self.shared.clone(),
        }))
    }

    /// Top and side views of the scene, the robot at start (grey) and goal (blue), and
    /// the end-effector trace of the outcome's path (red).
    fn render(
        &self,
        problem: &Problem,
        _parameters: Option<&Parameters>,
        outcome: Option<&Outcome>,
    ) -> Result<Option<String>> {
        let title = format!("{} problem {}", self.spec, problem.id);
        self.picture(problem, outcome, |picture| {
            render::svg::scene_svg(&title, picture)
        })
        .map(Some)
    }

    /// The same in 3-D, with the robot also at a few waypoints of the path.
    fn scene(
        &self,
        problem: &Problem,
        _parameters: Option<&Parameters>,
        outcome: Option<&Outcome>,
    ) -> Result<Option<opof_sdk::scene::Scene>> {
        self.picture(problem, outcome, render::scene::scene)
            .map(Some)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parameters;

    fn domain(spec: &str) -> Result<SbmpHyp> {
        SbmpHyp::create(&SbmpHyp::signature().parse(spec)?)
    }

    fn widths(d: &SbmpHyp) -> (usize, usize) {
        let info = d.info();
        let x = info.parameters.iter().map(|p| p.size()).sum();
        let c = match info.features[0].kind {
            FeatureKind::Flat { len } => len,
            _ => unreachable!("one flat feature"),
        };
        (x, c)
    }

    #[test]
    fn parameter_and_feature_widths_follow_the_spec() {
        for (spec, x, c) in [
            ("SBMPHyp[Cage, RRTConnect]", 51, 26),
            ("SBMPHyp[Cage, RRTConnect, profile=package]", 50, 26),
            ("SBMPHyp[Cage, LBKPIECE1]", 15, 26),
            ("SBMPHyp[Bookshelf, LBKPIECE1]", 19, 86),
            ("SBMPHyp[Bookshelf, RRTConnect]", 51, 86),
        ] {
            assert_eq!(widths(&domain(spec).unwrap()), (x, c), "{spec}");
        }
    }

    #[test]
    fn the_defaults_are_ompls_settings_inside_the_space() {
        for spec in [
            "SBMPHyp[Cage, RRTConnect]",
            "SBMPHyp[Cage, RRTConnect, profile=package]",
            "SBMPHyp[Cage, LBKPIECE1]",
            "SBMPHyp[Bookshelf, LBKPIECE1]",
        ] {
            let info = domain(spec).unwrap().info();
            info.defaults.unwrap().validate(&info.parameters).unwrap();
        }
        let paper = domain("SBMPHyp[Cage, RRTConnect]").unwrap().info();
        let p = paper.defaults.unwrap();
        // OMPL's automatic range for the UR5: a fifth of 6π.
        assert!((parameters::RANGE.decode(p.0[0].data[0]) - 3.7699).abs() < 1e-4);
        assert!(p.0[1].data.iter().all(|&w| (w - 0.02).abs() < 1e-7));
        let lbkpiece = domain("SBMPHyp[Cage, LBKPIECE1]").unwrap().info();
        let h = &lbkpiece.defaults.unwrap().0[0].data;
        assert!((parameters::BORDER_FRACTION.decode(h[1]) - 0.9).abs() < 1e-6);
        assert!((parameters::MIN_VALID_PATH_FRACTION.decode(h[2]) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn the_paper_figures_come_with_the_paper_setting_only() {
        let paper = domain("SBMPHyp[Cage, LBKPIECE1]").unwrap().info();
        let figures: Vec<(&str, f64)> = paper
            .references
            .iter()
            .map(|r| (r.algorithm.as_str(), r.objective))
            .collect();
        assert_eq!(figures, [("gc", -0.695), ("smac", -0.619)]);
        for other in [
            "SBMPHyp[Cage, LBKPIECE1, budget=iterations]",
            "SBMPHyp[Cage, LBKPIECE1, profile=package]",
        ] {
            assert!(
                domain(other).unwrap().info().references.is_empty(),
                "{other}"
            );
        }
    }

    #[test]
    fn budgets_follow_the_profiles() {
        let paper = domain("SBMPHyp[Bookshelf, RRTConnect]").unwrap();
        assert_eq!(paper.shared.budget, Budget::Time(Duration::from_secs(2)));
        let package = domain("SBMPHyp[Cage, LBKPIECE1, profile=package]").unwrap();
        assert_eq!(package.shared.budget, Budget::Iterations(2000));
        assert_eq!(package.info().objective_range, [-1.0, 0.0]);
    }

    #[test]
    fn lbkpiece_parameters_decode_row_major() {
        // 2 × d projection: the first d values are row 0.
        let d =
            domain("SBMPHyp[Cage, LBKPIECE1, budget=iterations, train=2, test=1, experiences=1]")
                .unwrap();
        let set = d.problem_set(Split::Test, 0).unwrap();
        let problem = set.get(0).unwrap();
        let mut planner = d.planner().unwrap();
        let params = Parameters(vec![
            opof_sdk::Tensor::new(vec![3, 1], vec![0.5, 0.9, 0.5]).unwrap(),
            opof_sdk::Tensor::new(
                vec![12, 1],
                (0..12).map(|i| (i as f32 + 1.0) / 13.0).collect(),
            )
            .unwrap(),
        ]);
        let a = planner.plan(&problem, &params, 3).unwrap();
        let b = planner.plan(&problem, &params, 3).unwrap();
        // An iteration budget is deterministic (the wall time is not).
        assert_eq!(a.objective, b.objective);
        assert_eq!(a.artifact, b.artifact);
        assert!(planner
            .plan(&problem, &Parameters(vec![params.0[0].clone()]), 3)
            .is_err());
    }

    #[test]
    fn a_robot_file_replaces_the_environments_robot() {
        use crate::robot::{builtin::Builtin, source::tests::write_box_stl};
        let dir = tempfile::tempdir().unwrap();
        // The UR5 with its base plate as an STL mesh of about the same size.
        let urdf = Builtin::Ur5.urdf().replacen(
            r#"<cylinder radius="0.078332" length="0.024003"/>"#,
            r#"<mesh filename="meshes/base.stl"/>"#,
            1,
        );
        std::fs::create_dir(dir.path().join("meshes")).unwrap();
        write_box_stl(
            &dir.path().join("meshes/base.stl"),
            [-0.07, -0.07, -0.012],
            [0.07, 0.07, 0.012],
        );
        let file = dir.path().join("ur5.urdf");
        std::fs::write(&file, urdf).unwrap();
        std::fs::write(dir.path().join("ur5.srdf"), Builtin::Ur5.srdf()).unwrap();
        let spec = |extra: &str| {
            format!(
                "SBMPHyp[Cage, RRTConnect, budget=iterations, train=2, test=1, experiences=1, robot=\"{}\"{extra}]",
                file.display()
            )
        };
        let srdf = format!(", srdf=\"{}\"", dir.path().join("ur5.srdf").display());
        let d = domain(&spec(&srdf)).unwrap();
        let robot = d.shared.world.robot();
        let base = &robot.links[robot.link("base_link").unwrap()];
        assert!(base.colliders[0].shape.as_convex_polyhedron().is_some());
        assert!(!robot.disabled.is_empty(), "the SRDF's pairs");
        let own =
            domain("SBMPHyp[Cage, RRTConnect, budget=iterations, train=2, test=1, experiences=1]")
                .unwrap();
        assert_eq!(d.info().parameters, own.info().parameters);
        assert_eq!(d.info().features, own.info().features);
        assert_ne!(d.shared.key, own.shared.key, "its own generated problems");
        // Its problems are generated with it, and it plans.
        let set = d.problem_set(Split::Test, 0).unwrap();
        let problem = set.get(0).unwrap();
        let outcome = d
            .planner()
            .unwrap()
            .plan(&problem, &d.shared.defaults(), 0)
            .unwrap();
        assert!(
            (-1.0..0.0).contains(&outcome.objective),
            "{}",
            outcome.objective
        );

        // Mistakes, each with its own message.
        let error = |spec: &str| domain(spec).err().expect("refused").to_string();
        let no_joint = error(&spec(", group=[shoulder_pan_joint, nope]"));
        assert!(
            no_joint.contains("no joint nope") && no_joint.contains("group=["),
            "{no_joint}"
        );
        let tips = error(&spec(", tips=[ee_link, ee_link]"));
        assert!(
            tips.contains("IK targets for 1 link(s), but tips names 2"),
            "{tips}"
        );
        let base = error(&spec(", base=[0, 0, 0, 1]"));
        assert!(base.contains("got 4 numbers"), "{base}");
        let alone = error("SBMPHyp[Cage, RRTConnect, group=[a]]");
        assert!(alone.contains("pass robot=FILE.urdf too"), "{alone}");
        let missing = error("SBMPHyp[Cage, RRTConnect, robot=/no/such/robot.urdf]");
        assert!(
            missing.contains("cannot read /no/such/robot.urdf"),
            "{missing}"
        );
    }

    #[test]
    fn the_original_package_is_refused_with_a_reason() {
        let error = |spec: &str| domain(spec).err().expect("refused").to_string();
        let empty = tempfile::tempdir().unwrap();
        let dir = empty.path().display();
        let not_package = error(&format!("SBMPHyp[Cage, RRTConnect, original={dir}]"));
        assert!(
            not_package.contains("not the unpacked opof_sbmp package")
                && not_package.contains("fetch-original.sh"),
            "{not_package}"
        );
        let both = error(&format!(
            "SBMPHyp[Cage, RRTConnect, original={dir}, data={dir}]"
        ));
        assert!(both.contains("leave out data="), "{both}");
        let robot = error(&format!(
            "SBMPHyp[Cage, RRTConnect, original={dir}, robot=r.urdf]"
        ));
        assert!(robot.contains("leave out robot="), "{robot}");
        let shelf = error(&format!("SBMPHyp[Bookshelf, RRTConnect, original={dir}]"));
        assert!(shelf.contains("add profile=package"), "{shelf}");
        let contacts = error("SBMPHyp[Cage, RRTConnect, contacts=soft]");
        assert!(contacts.contains("use exact or bullet"), "{contacts}");
    }
}
