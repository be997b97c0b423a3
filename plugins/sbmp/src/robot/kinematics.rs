//! Forward kinematics: a configuration of the planning group to the world pose of every
//! link, and the geometric Jacobian of a link for inverse kinematics.

use nalgebra::{Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3};

use super::{JointKind, Robot};

impl Robot {
    /// The value of joint `j` in configuration `q`.
    #[inline]
    pub fn joint_value(&self, j: usize, q: &[f64]) -> f64 {
        match self.variable[j] {
            Some(k) => q[k],
            None => self.rest[j],
        }
    }

    /// The world pose of every link for the planning-group configuration `q`, written
    /// into `poses` (resized to the number of links).
    pub fn link_poses(&self, q: &[f64], poses: &mut Vec<Isometry3<f64>>) {
        poses.clear();
        poses.resize(self.links.len(), Isometry3::identity());
        poses[self.root] = self.base;
        for (j, joint) in self.joints.iter().enumerate() {
            let frame = poses[joint.parent] * joint.origin;
            poses[joint.child] = match joint.kind {
                JointKind::Fixed => frame,
                JointKind::Revolute => {
                    frame * UnitQuaternion::from_axis_angle(&joint.axis, self.joint_value(j, q))
                }
                JointKind::Prismatic => {
                    frame * Translation3::from(joint.axis.into_inner() * self.joint_value(j, q))
                }
            };
        }
    }

    /// The planning joints on the path from the root to `link`, as group indices.
    pub fn chain(&self, link: usize) -> Vec<usize> {
        let mut chain = Vec::new();
        let mut at = link;
        while let Some(j) = self.parent_joint[at] {
            if let Some(k) = self.variable[j] {
                chain.push(k);
            }
            at = self.joints[j].parent;
        }
        chain.reverse();
        chain
    }

    /// The 6 × d geometric Jacobian of `link`'s origin (rows: linear velocity, then
    /// angular velocity, in the world frame) at `poses` (from [`Robot::link_poses`]).
    pub fn jacobian(&self, link: usize, poses: &[Isometry3<f64>]) -> Matrix6xX<f64> {
        let mut jac = Matrix6xX::zeros(self.dof());
        let target = poses[link].translation.vector;
        let mut at = link;
        while let Some(j) = self.parent_joint[at] {
            let joint = &self.joints[j];
            if let Some(k) = self.variable[j] {
                let frame = poses[joint.child];
                let axis: Vector3<f64> = frame.rotation * joint.axis.into_inner();
                match joint.kind {
                    JointKind::Revolute => {
                        let lever = target - frame.translation.vector;
                        jac.fixed_view_mut::<3, 1>(0, k)
                            .copy_from(&axis.cross(&lever));
                        jac.fixed_view_mut::<3, 1>(3, k).copy_from(&axis);
                    }
                    JointKind::Prismatic => {
                        jac.fixed_view_mut::<3, 1>(0, k).copy_from(&axis);
                    }
                    JointKind::Fixed => {}
                }
            }
            at = joint.parent;
        }
        jac
    }
}
