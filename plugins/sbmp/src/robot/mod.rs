//! Robots: kinematic trees read from URDF (with the SRDF's collision matrix), their
//! planning groups, forward kinematics and inverse kinematics.
//!
//! The three robots of the paper (UR5, Fetch, Baxter) ship with this crate as the
//! project's own URDFs, whose collision geometry is a few primitives per link measured
//! from the original meshes ([`builtin`]); users load their own URDF, with primitives or
//! STL meshes (one convex hull per mesh), with [`Robot::from_urdf`]; a domain names
//! either in a [`source::RobotSource`].

pub mod builtin;
pub mod ik;
pub mod kinematics;
pub mod source;
pub mod urdf;

use nalgebra::{Isometry3, Unit, Vector3};
use parry3d::shape::SharedShape;

use crate::space::{Component, Space};

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rigid.
    Fixed,
    /// A rotation about the axis (URDF `revolute` and `continuous`).
    Revolute,
    /// A translation along the axis.
    Prismatic,
}

/// A joint of the kinematic tree.
#[derive(Clone, Debug)]
pub struct Joint {
    /// The URDF name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// The parent link's index.
    pub parent: usize,
    /// The child link's index.
    pub child: usize,
    /// Parent frame → joint frame at q = 0.
    pub origin: Isometry3<f64>,
    /// The unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Position limits (revolute joints without distinct limits get (−π, π)).
    pub limits: (f64, f64),
}

/// One piece of a link's collision geometry.
#[derive(Clone)]
pub struct Collider {
    /// The shape, in its own frame.
    pub shape: SharedShape,
    /// Link frame → shape frame.
    pub origin: Isometry3<f32>,
}

/// A link: a frame with optional collision geometry.
#[derive(Clone)]
pub struct Link {
    /// The URDF name.
    pub name: String,
    /// The collision geometry (empty for frame-only links).
    pub colliders: Vec<Collider>,
    /// Link frame → its centre-of-mass frame (the URDF's inertial origin), where Bullet
    /// places the link's collision shapes.
    pub inertial: Isometry3<f32>,
}

/// How a robot is set up for planning: which joints the planner moves, where the others
/// are held, and where the root link is placed in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// The planning group's joints, in state-vector order.
    pub group: Vec<String>,
    /// Values of joints outside the group (others are held at 0).
    pub held: Vec<(String, f64)>,
    /// World pose of the root link.
    pub base: Isometry3<f64>,
    /// The end-effector links, one per inverse-kinematics target.
    pub end_effectors: Vec<String>,
}

/// A robot ready for planning: the tree, its planning group, and the link pairs that
/// are checked for self-collision.
#[derive(Clone)]
pub struct Robot {
    /// The URDF robot name.
    pub name: String,
    /// The links; index 0 is not necessarily the root.
    pub links: Vec<Link>,
    /// The joints, in an order where every joint's parent link is placed before it.
    pub joints: Vec<Joint>,
    /// The root link.
    pub root: usize,
    /// World pose of the root link.
    pub base: Isometry3<f64>,
    /// For each planning-group entry, its joint index.
    pub group: Vec<usize>,
    /// For each joint, its value when the group does not set it.
    pub rest: Vec<f64>,
    /// For each link, the joint whose child it is (`None` for the root).
    pub parent_joint: Vec<Option<usize>>,
    /// For each joint, its index in `group`, if it is a planning joint.
    pub variable: Vec<Option<usize>>,
    /// For each link, the index (into `group`) of the nearest planning joint above it,
    /// or `None` for links that never move.
    pub mover: Vec<Option<usize>>,
    /// Link pairs (a < b) the SRDF disables.
    pub disabled: Vec<(usize, usize)>,
    /// The end-effector links.
    pub end_effectors: Vec<usize>,
}

impl Robot {
    /// The number of planning joints (the state dimension d).
    pub fn dof(&self) -> usize {
        self.group.len()
    }

    /// The index of the link called `name`.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The planning group's joints.
    pub fn group_joints(&self) -> impl Iterator<Item = &Joint> {
        self.group.iter().map(|&j| &self.joints[j])
    }

    /// The configuration space (`docs/original/sbmp.md` §3.2): SO(2) per revolute joint,
    /// the prismatic joints as bounded intervals of their limits.
    pub fn space(&self) -> Space {
        Space::new(
            self.group_joints()
                .map(|j| match j.kind {
                    JointKind::Prismatic => Component::Interval {
                        lo: j.limits.0,
                        hi: j.limits.1,
                    },
                    _ => Component::So2,
                })
                .collect(),
        )
    }

    /// Whether every planning joint of `q` is within its limits (inclusive).
    pub fn within_limits(&self, q: &[f64]) -> bool {
        self.within_limits_at(q, 0..self.dof())
    }

    /// Whether the planning joints `ks` (group indices, as [`Robot::chain`] gives them)
    /// of `q` are within their limits (inclusive).
    pub fn within_limits_at(&self, q: &[f64], ks: impl IntoIterator<Item = usize>) -> bool {
        ks.into_iter().all(|k| {
            let (lo, hi) = self.joints[self.group[k]].limits;
            q[k] >= lo && q[k] <= hi
        })
    }

    /// A configuration drawn uniformly within the joint limits (`docs/original/sbmp.md`
    /// §4.4).
    pub fn random_configuration<R: opof_sdk::rand::Rng + ?Sized>(&self, rng: &mut R) -> Vec<f64> {
        self.group_joints()
            .map(|j| rng.gen_range(j.limits.0..=j.limits.1))
            .collect()
    }
}
