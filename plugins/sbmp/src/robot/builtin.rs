//! The paper's three robots as shipped with this crate (`robots/*.urdf`, `*.srdf`):
//! kinematics from their public descriptions, one primitive per collision mesh, and
//! the planning setup of `docs/original/sbmp.md` §3.1.

use nalgebra::Isometry3;
use opof_sdk::Result;

use super::{urdf::MeshDir, Robot, Setup};

/// A robot of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Builtin {
    /// UR5 with a Robotiq 2F-85 gripper (Cage), 6 planning joints.
    Ur5,
    /// Fetch, torso and arm (Bookshelf), 8 planning joints.
    Fetch,
    /// Baxter, both arms (Table), 14 planning joints.
    Baxter,
}

impl Builtin {
    /// The URDF text.
    pub fn urdf(self) -> &'static str {
        match self {
            Builtin::Ur5 => include_str!("../../robots/ur5.urdf"),
            Builtin::Fetch => include_str!("../../robots/fetch.urdf"),
            Builtin::Baxter => include_str!("../../robots/baxter.urdf"),
        }
    }

    /// The SRDF text (its `disable_collisions` pairs).
    pub fn srdf(self) -> &'static str {
        match self {
            Builtin::Ur5 => include_str!("../../robots/ur5.srdf"),
            Builtin::Fetch => include_str!("../../robots/fetch.srdf"),
            Builtin::Baxter => include_str!("../../robots/baxter.srdf"),
        }
    }

    /// The planning setup: group, held joints, placement, end effectors
    /// (`docs/original/sbmp.md` §3.1).
    pub fn setup(self) -> Setup {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        match self {
            Builtin::Ur5 => Setup {
                group: names(&[
                    "shoulder_pan_joint",
                    "shoulder_lift_joint",
                    "elbow_joint",
                    "wrist_1_joint",
                    "wrist_2_joint",
                    "wrist_3_joint",
                ]),
                held: Vec::new(),
                base: Isometry3::translation(0.0, 0.0, 0.5),
                end_effectors: names(&["ee_link"]),
            },
            Builtin::Fetch => Setup {
                group: names(&[
                    "torso_lift_joint",
                    "shoulder_pan_joint",
                    "shoulder_lift_joint",
                    "upperarm_roll_joint",
                    "elbow_flex_joint",
                    "forearm_roll_joint",
                    "wrist_flex_joint",
                    "wrist_roll_joint",
                ]),
                held: vec![
                    ("l_gripper_finger_joint".into(), 0.05),
                    ("r_gripper_finger_joint".into(), 0.05),
                ],
                base: Isometry3::identity(),
                end_effectors: names(&["gripper_link"]),
            },
            Builtin::Baxter => {
                let arm = |side: &str| {
                    ["s0", "s1", "e0", "e1", "w0", "w1", "w2"]
                        .map(|j| format!("{side}_{j}"))
                        .to_vec()
                };
                let mut group = arm("left");
                group.extend(arm("right"));
                Setup {
                    group,
                    held: ["l", "r"]
                        .iter()
                        .flat_map(|s| {
                            [
                                (format!("{s}_gripper_l_finger_joint"), 0.020833),
                                (format!("{s}_gripper_r_finger_joint"), -0.020833),
                            ]
                        })
                        .collect(),
                    base: Isometry3::translation(-0.45, 0.0, 0.1),
                    end_effectors: names(&["left_gripper", "right_gripper"]),
                }
            }
        }
    }

    /// Where the original package (`opof_sbmp`, unpacked) keeps this robot's URDF and
    /// SRDF, relative to the package folder: its meshes sit beside them.
    pub fn original_files(self) -> (&'static str, &'static str) {
        match self {
            Builtin::Ur5 => (
                "descriptions/ur5_description/ur5.urdf",
                "descriptions/ur5_description/ur5.srdf",
            ),
            Builtin::Fetch => (
                "descriptions/fetch_description/fetch.urdf",
                "descriptions/fetch_description/fetch.srdf",
            ),
            Builtin::Baxter => (
                "descriptions/baxter_description/baxter.urdf",
                "descriptions/baxter_description/baxter.srdf",
            ),
        }
    }

    /// The robot, ready for planning.
    pub fn robot(self) -> Result<Robot> {
        Robot::from_urdf(
            self.urdf(),
            Some(self.srdf()),
            &self.setup(),
            &MeshDir(None),
        )
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use nalgebra::Vector3;

    use super::*;

    #[test]
    fn the_robots_load_with_their_planning_groups() {
        for (b, d, extent) in [
            (Builtin::Ur5, 6, 6.0 * PI),
            (Builtin::Fetch, 8, 7.0 * PI + 0.38615),
            (Builtin::Baxter, 14, 14.0 * PI),
        ] {
            let r = b.robot().unwrap();
            assert_eq!(r.dof(), d, "{b:?}");
            assert!((r.space().max_extent() - extent).abs() < 1e-9, "{b:?}");
        }
    }

    #[test]
    fn ur5_kinematics_match_the_spec_table() {
        let r = Builtin::Ur5.robot().unwrap();
        let mut poses = Vec::new();
        r.link_poses(&[0.0; 6], &mut poses);
        let ee = poses[r.link("ee_link").unwrap()];
        // At q = 0 the arm lies along +x of its shoulder-lift frame: base (0,0,0.5),
        // up 0.089159, out along the rotated axes by 0.425 + 0.39225, wrist offsets.
        let y = 0.13585 - 0.1197 + 0.093 + 0.0823;
        let x = 0.425 + 0.39225;
        let z = 0.5 + 0.089159 - 0.09465;
        let t = ee.translation.vector;
        assert!((t - Vector3::new(x, y, z)).norm() < 1e-4, "{t}");
    }

    #[test]
    fn fetch_torso_is_the_only_interval() {
        let r = Builtin::Fetch.robot().unwrap();
        let s = r.space();
        assert!(matches!(
            s.components()[0],
            crate::space::Component::Interval { lo: 0.0, hi } if (hi - 0.38615).abs() < 1e-12
        ));
        assert!(s.components()[1..]
            .iter()
            .all(|c| *c == crate::space::Component::So2));
    }
}
