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
        for j in 0..self.joints.len() {
            self.place_child(j, q, poses);
        }
    }

    /// The joints on the path from the root to `link`, root side first.
    pub fn path_to(&self, link: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut at = link;
        while let Some(j) = self.parent_joint[at] {
            path.push(j);
            at = self.joints[j].parent;
        }
        path.reverse();
        path
    }

    /// The world poses of the root and of the links on `path` (from [`Robot::path_to`])
    /// for `q`, the same values [`Robot::link_poses`] gives them; the other entries of
    /// `poses` are left as they were. Inverse kinematics needs no more than these.
    pub fn path_poses(&self, q: &[f64], path: &[usize], poses: &mut Vec<Isometry3<f64>>) {
        poses.resize(self.links.len(), Isometry3::identity());
        poses[self.root] = self.base;
        for &j in path {
            self.place_child(j, q, poses);
        }
    }

    /// Sets the pose of joint `j`'s child link from its parent's.
    #[inline]
    fn place_child(&self, j: usize, q: &[f64], poses: &mut [Isometry3<f64>]) {
        let joint = &self.joints[j];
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

    /// The planning joints on the path from the root to `link`, as group indices.
    pub fn chain(&self, link: usize) -> Vec<usize> {
        self.path_to(link)
            .into_iter()
            .filter_map(|j| self.variable[j])
            .collect()
    }

    /// The 6 × d geometric Jacobian of `link`'s origin (rows: linear velocity, then
    /// angular velocity, in the world frame) at `poses` (from [`Robot::link_poses`] or
    /// [`Robot::path_poses`]).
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

#[cfg(test)]
mod tests {
    use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

    use crate::robot::builtin::Builtin;

    #[test]
    fn poses_along_a_path_equal_the_whole_trees() {
        let robot = Builtin::Baxter.robot().unwrap();
        let mut rng = SmallRng::seed_from_u64(3);
        let (mut all, mut along) = (Vec::new(), Vec::new());
        for &ee in &robot.end_effectors {
            let path = robot.path_to(ee);
            assert_eq!(robot.joints[path[0]].parent, robot.root);
            assert_eq!(robot.joints[*path.last().unwrap()].child, ee);
            for _ in 0..5 {
                let q = robot.random_configuration(&mut rng);
                robot.link_poses(&q, &mut all);
                robot.path_poses(&q, &path, &mut along);
                for &j in &path {
                    let c = robot.joints[j].child;
                    assert_eq!(along[c], all[c], "{}", robot.links[c].name);
                }
                assert_eq!(robot.jacobian(ee, &along), robot.jacobian(ee, &all));
            }
        }
    }
}
