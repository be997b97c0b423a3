//! The three environments (`docs/original/sbmp.md` §4): their obstacles, randomization,
//! inverse-kinematics targets and scene features.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use opof_sdk::{bail, rand::Rng, Result};
use parry3d::{bounding_volume::Aabb, shape::SharedShape};
use serde::{Deserialize, Serialize};

use crate::profile::Profile;
use crate::robot::builtin::Builtin;

/// An environment of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Env {
    /// UR5 reaching into a cage above a cube.
    Cage,
    /// Fetch reaching for a can on a bookshelf.
    Bookshelf,
    /// Baxter with crossed arms under a table, between two bar groups.
    Table,
}

/// An obstacle: a convex shape at a world pose.
#[derive(Clone)]
pub struct Obstacle {
    /// Which scene object it belongs to.
    pub object: &'static str,
    /// The shape.
    pub shape: SharedShape,
    /// Its world pose.
    pub pose: Isometry3<f64>,
    /// The piece's box in its object's frame (the object's mesh is the union of its
    /// pieces; [`Contacts::Bullet`](crate::collision::Contacts::Bullet) sizes the
    /// object's contact threshold from the union's box).
    pub extent: Aabb,
}

impl Obstacle {
    /// `shape`, placed at `offset` in its object's frame, with its object at `at`.
    fn new(
        object: &'static str,
        shape: SharedShape,
        at: &Isometry3<f64>,
        offset: Isometry3<f64>,
    ) -> Obstacle {
        Obstacle {
            object,
            extent: shape.compute_aabb(&offset.cast::<f32>()),
            shape,
            pose: at * offset,
        }
    }
}

/// A scene's layout: the world pose of each named object, as in the original's scene
/// files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    /// (name, pose) of every object, in the environment's order.
    pub objects: Vec<(String, Isometry3<f64>)>,
}

impl Layout {
    /// The pose of the object called `name`.
    pub fn pose(&self, name: &str) -> Option<&Isometry3<f64>> {
        self.objects.iter().find(|(n, _)| n == name).map(|(_, p)| p)
    }
}

/// A box given by centre and full size in its object's frame.
struct Part {
    centre: [f64; 3],
    size: [f64; 3],
}

const CAGE: [Part; 7] = [
    Part {
        centre: [-0.369819, 0.0, 0.263918],
        size: [0.04, 0.70, 0.04],
    },
    Part {
        centre: [-0.369819, 0.0, 0.487461],
        size: [0.04, 0.70, 0.04],
    },
    Part {
        centre: [-0.019819, 0.0, 0.027461],
        size: [0.70, 0.70, 0.04],
    },
    Part {
        centre: [-0.019819, -0.35, 0.387461],
        size: [0.70, 0.04, 0.70],
    },
    Part {
        centre: [-0.019819, 0.35, 0.387461],
        size: [0.70, 0.04, 0.70],
    },
    Part {
        centre: [0.330181, 0.0, 0.387461],
        size: [0.04, 0.70, 0.70],
    },
    Part {
        centre: [0.030181, 0.0, 0.737461],
        size: [0.65, 0.65, 0.04],
    },
];

/// Cube edge (centred on its frame).
const CUBE: f64 = 0.07;

const TABLE: [Part; 4] = [
    Part {
        centre: [0.590055, 0.0, 0.878776],
        size: [1.3, 2.0, 0.06],
    },
    Part {
        centre: [0.740055, -0.965951, 0.386552],
        size: [1.0, 0.06, 0.92],
    },
    Part {
        centre: [0.740055, 0.97, 0.386552],
        size: [1.0, 0.06, 0.92],
    },
    Part {
        centre: [0.740055, 0.0, 0.509756],
        size: [1.0, 2.0, 0.06],
    },
];

const BAR_RADIUS: f64 = 0.036;
const BAR_Z: [f64; 2] = [-0.006855, 0.897796];
const BARS_LEFT: [[f64; 2]; 2] = [[0.01722, 0.34502], [0.14537, 0.43006]];
const BARS_RIGHT: [[f64; 2]; 2] = [[0.01722, -0.34502], [0.14024, -0.43006]];

const CAN_RADIUS: f64 = 0.03;
const CAN_HEIGHT: f64 = 0.14;

fn shelves(geometry: Profile) -> Vec<Part> {
    let (levels, side_z, side_h) = match geometry {
        Profile::Package => ([0.525, 0.825, 1.125, 1.425], 0.75, 1.5),
        Profile::Paper => ([0.70, 1.00, 1.30, 1.60], 0.82, 1.64),
    };
    let mut parts: Vec<Part> = levels
        .iter()
        .map(|&z| Part {
            centre: [0.0, 0.0, z],
            size: [1.2, 1.0, 0.04],
        })
        .collect();
    for y in [-0.5, 0.5] {
        parts.push(Part {
            centre: [0.0, y, side_z],
            size: [1.3, 0.08, side_h],
        });
    }
    parts
}

/// The can rows' heights.
fn can_levels(geometry: Profile) -> [f64; 3] {
    match geometry {
        Profile::Package => [1.205, 0.905, 0.605],
        Profile::Paper => [1.38, 1.08, 0.78],
    }
}

fn yaw(theta: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta)
}

fn boxes(object: &'static str, at: &Isometry3<f64>, parts: &[Part]) -> Vec<Obstacle> {
    parts
        .iter()
        .map(|p| {
            let half = p.size.map(|s| s / 2.0);
            Obstacle::new(
                object,
                SharedShape::cuboid(half[0] as f32, half[1] as f32, half[2] as f32),
                at,
                Translation3::new(p.centre[0], p.centre[1], p.centre[2]).into(),
            )
        })
        .collect()
}

/// A z-axis cylinder obstacle (parry's cylinders run along y).
fn cylinder(object: &'static str, at: &Isometry3<f64>, radius: f64, height: f64) -> Obstacle {
    Obstacle::new(
        object,
        SharedShape::cylinder(height as f32 / 2.0, radius as f32),
        at,
        Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI / 2.0),
        ),
    )
}

/// The convex hull of two z cylinders (32-gons), as the original's single-object OBJ
/// collides (`docs/original/sbmp.md` §4.3).
fn bar_pair(object: &'static str, at: &Isometry3<f64>, bars: [[f64; 2]; 2]) -> Obstacle {
    let mut points = Vec::with_capacity(128);
    for [x, y] in bars {
        for k in 0..32 {
            let a = k as f64 / 32.0 * 2.0 * PI;
            for z in BAR_Z {
                points.push(Point3::new(
                    (x + BAR_RADIUS * a.cos()) as f32,
                    (y + BAR_RADIUS * a.sin()) as f32,
                    z as f32,
                ));
            }
        }
    }
    Obstacle::new(
        object,
        SharedShape::convex_hull(&points).expect("two bars have a hull"),
        at,
        Isometry3::identity(),
    )
}

impl Env {
    /// Parses `Cage`, `Bookshelf` or `Table`.
    pub fn parse(name: &str) -> Result<Env> {
        Ok(match name {
            "Cage" => Env::Cage,
            "Bookshelf" => Env::Bookshelf,
            "Table" => Env::Table,
            other => bail!("SBMPHyp has no environment '{other}': use Cage, Bookshelf or Table"),
        })
    }

    /// The name as in spec strings.
    pub fn name(self) -> &'static str {
        match self {
            Env::Cage => "Cage",
            Env::Bookshelf => "Bookshelf",
            Env::Table => "Table",
        }
    }

    /// The robot of the environment.
    pub fn robot(self) -> Builtin {
        match self {
            Env::Cage => Builtin::Ur5,
            Env::Bookshelf => Builtin::Fetch,
            Env::Table => Builtin::Baxter,
        }
    }

    /// The names of the scene's objects, in file order.
    pub fn objects(self) -> Vec<String> {
        match self {
            Env::Cage => vec!["cage".into(), "cube".into()],
            Env::Bookshelf => std::iter::once("bookshelf".to_string())
                .chain((0..9).map(|i| format!("can{i}")))
                .collect(),
            Env::Table => vec!["table".into(), "bars_left".into(), "bars_right".into()],
        }
    }

    /// The obstacles of `scene`.
    pub fn obstacles(self, scene: &Layout, geometry: Profile) -> Result<Vec<Obstacle>> {
        let pose = |name: &str| {
            scene
                .pose(name)
                .copied()
                .ok_or_else(|| opof_sdk::Error::new(format!("the scene has no {name}")))
        };
        Ok(match self {
            Env::Cage => {
                let mut o = boxes("cage", &pose("cage")?, &CAGE);
                let h = CUBE / 2.0;
                o.push(Obstacle::new(
                    "cube",
                    SharedShape::cuboid(h as f32, h as f32, h as f32),
                    &pose("cube")?,
                    Isometry3::identity(),
                ));
                o
            }
            Env::Bookshelf => {
                let mut o = boxes("bookshelf", &pose("bookshelf")?, &shelves(geometry));
                for i in 0..9 {
                    o.push(cylinder(
                        "can",
                        &pose(&format!("can{i}"))?,
                        CAN_RADIUS,
                        CAN_HEIGHT,
                    ));
                }
                o
            }
            Env::Table => {
                let mut o = boxes("table", &pose("table")?, &TABLE);
                o.push(bar_pair("bars_left", &pose("bars_left")?, BARS_LEFT));
                o.push(bar_pair("bars_right", &pose("bars_right")?, BARS_RIGHT));
                o
            }
        })
    }

    /// A random scene (`rand_scene`, `docs/original/sbmp.md` §4).
    pub fn random_scene<R: Rng + ?Sized>(self, rng: &mut R, geometry: Profile) -> Layout {
        let objects = match self {
            Env::Cage => {
                let r = rng.gen_range(0.5..0.9);
                let theta = rng.gen_range(-PI / 3.0..PI / 3.0);
                let cage = Isometry3::from_parts(
                    Translation3::new(r * theta.cos(), r * theta.sin(), 0.0),
                    yaw(theta),
                );
                let (u, v) = (rng.gen_range(-0.1..0.1), rng.gen_range(-0.1..0.1));
                let cube = cage * Translation3::new(u, v, 0.0825);
                vec![("cage".into(), cage), ("cube".into(), cube)]
            }
            Env::Bookshelf => {
                let delta = rng.gen_range(-0.1..0.3);
                let theta = rng.gen_range(-PI / 3.0..PI / 3.0);
                let turn = yaw(theta);
                let shelf = Isometry3::from_parts(
                    Translation3::from(turn * Vector3::new(0.8 + delta, 0.0, 0.0)),
                    turn,
                );
                let mut objects = vec![("bookshelf".to_string(), shelf)];
                for z in can_levels(geometry) {
                    for x in [0.7, 0.5, 0.3] {
                        let y = rng.gen_range(-0.4..0.4);
                        let at = turn * Vector3::new(x + delta, y, z);
                        let i = objects.len() - 1;
                        objects.push((format!("can{i}"), Isometry3::from_parts(at.into(), turn)));
                    }
                }
                objects
            }
            Env::Table => {
                let (a, b) = (rng.gen_range(-0.1..0.1), rng.gen_range(-0.1..0.1));
                vec![
                    ("table".into(), Isometry3::identity()),
                    ("bars_left".into(), Isometry3::translation(0.0, a, 0.0)),
                    ("bars_right".into(), Isometry3::translation(0.0, b, 0.0)),
                ]
            }
        };
        Layout { objects }
    }

    /// One inverse-kinematics target per end effector (`rand_target`,
    /// `docs/original/sbmp.md` §4).
    pub fn targets<R: Rng + ?Sized>(self, scene: &Layout, rng: &mut R) -> Vec<Isometry3<f64>> {
        match self {
            Env::Cage => {
                let cube = scene.pose("cube").expect("a cage scene has a cube");
                let down = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), PI / 2.0);
                vec![cube * down * Translation3::new(-0.2, 0.0, 0.0)]
            }
            Env::Bookshelf => {
                let can = [0, 3, 6][rng.gen_range(0..3)];
                vec![*scene
                    .pose(&format!("can{can}"))
                    .expect("a shelf scene has 9 cans")]
            }
            Env::Table => {
                let mut arm = |y: f64| {
                    let u: [f64; 3] = std::array::from_fn(|_| rng.gen_range(-0.1..0.1));
                    let phi = rng.gen_range(-PI..PI);
                    Isometry3::from_parts(
                        Translation3::new(0.35 + u[0], y + u[1], 0.25 + u[2]),
                        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), phi),
                    )
                };
                let left = arm(-0.2);
                let right = arm(0.2);
                vec![left, right]
            }
        }
    }

    /// The scene features (`docs/original/sbmp.md` §4; Table's are the bar groups' z,
    /// always 0, as the original's: their y offsets were meant).
    pub fn scene_features(self, scene: &Layout) -> Vec<f32> {
        match self {
            Env::Table => ["bars_left", "bars_right"]
                .iter()
                .map(|n| scene.pose(n).map_or(0.0, |p| p.translation.vector.z as f32))
                .collect(),
            _ => scene
                .objects
                .iter()
                .flat_map(|(_, p)| {
                    let t = p.translation.vector;
                    let q = p.rotation.coords; // (x, y, z, w)
                    [t.x, t.y, t.z, q.x, q.y, q.z, q.w].map(|v| v as f32)
                })
                .collect(),
        }
    }

    /// The number of scene features: 14, 70, 2.
    pub fn scene_feature_len(self) -> usize {
        match self {
            Env::Cage => 14,
            Env::Bookshelf => 70,
            Env::Table => 2,
        }
    }
}

#[cfg(test)]
mod tests {
    use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

    use super::*;

    #[test]
    fn scenes_have_the_spec_feature_sizes() {
        let mut rng = SmallRng::seed_from_u64(3);
        for env in [Env::Cage, Env::Bookshelf, Env::Table] {
            let s = env.random_scene(&mut rng, Profile::Paper);
            assert_eq!(env.scene_features(&s).len(), env.scene_feature_len());
            assert_eq!(
                s.objects.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>(),
                env.objects()
            );
            assert!(!env.obstacles(&s, Profile::Paper).unwrap().is_empty());
        }
    }

    #[test]
    fn the_cage_target_is_above_the_cube_pointing_down() {
        let mut rng = SmallRng::seed_from_u64(4);
        let s = Env::Cage.random_scene(&mut rng, Profile::Paper);
        let cube = s.pose("cube").unwrap().translation.vector;
        let t = Env::Cage.targets(&s, &mut rng)[0];
        assert!((t.translation.vector - (cube + Vector3::new(0.0, 0.0, 0.2))).norm() < 1e-12);
        let x = t.rotation * Vector3::x();
        assert!((x - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
        let cage = s.pose("cage").unwrap().translation.vector;
        let r = (cage.x * cage.x + cage.y * cage.y).sqrt();
        assert!((0.5..0.9).contains(&r));
    }

    #[test]
    fn table_features_are_zero_unless_fixed() {
        let mut rng = SmallRng::seed_from_u64(5);
        let s = Env::Table.random_scene(&mut rng, Profile::Paper);
        assert_eq!(Env::Table.scene_features(&s), vec![0.0, 0.0]);
        // What was meant: the groups' y offsets, which do vary.
        for group in ["bars_left", "bars_right"] {
            assert!(s.pose(group).unwrap().translation.vector.y.abs() <= 0.1);
        }
    }

    #[test]
    fn cans_sit_at_the_shelf_rows_of_the_profile() {
        let mut rng = SmallRng::seed_from_u64(6);
        let s = Env::Bookshelf.random_scene(&mut rng, Profile::Package);
        let z: Vec<f64> = (0..9)
            .map(|i| s.pose(&format!("can{i}")).unwrap().translation.z)
            .collect();
        assert_eq!(
            z,
            vec![1.205, 1.205, 1.205, 0.905, 0.905, 0.905, 0.605, 0.605, 0.605]
        );
    }
}
