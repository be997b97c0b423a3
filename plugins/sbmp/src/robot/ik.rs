//! Inverse kinematics by damped least squares with a null-space pull towards a rest
//! pose, the scheme of PyBullet's `calculateInverseKinematics` the original used to
//! make goal configurations (spec §3.4). Only the joints on the end effector's chain
//! move.

use nalgebra::{DMatrix, DVector, Isometry3, Vector6};

use super::{JointKind, Robot};

/// Settings of one solve.
#[derive(Clone, Copy, Debug)]
pub struct IkSettings {
    /// Iterations at most.
    pub iterations: usize,
    /// Stop when the pose error (metres + radians) is below this.
    pub residual: f64,
    /// Damping λ of (J Jᵀ + λ² I).
    pub damping: f64,
    /// Gain of the null-space pull towards the rest pose.
    pub rest_gain: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            iterations: 500,
            residual: 1e-6,
            damping: 1e-3,
            rest_gain: 0.05,
        }
    }
}

/// The pose error of `link` against `target`: translation, then rotation vector.
pub fn pose_error(current: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

impl Robot {
    /// Moves the joints of `link`'s chain in `q` towards placing `link` at `target`,
    /// starting from `q` and pulling towards `rest` in the null space. Revolute joints are
    /// wrapped into [−π, π) at the end; the caller checks limits and accuracy.
    pub fn solve_ik(
        &self,
        link: usize,
        target: &Isometry3<f64>,
        q: &mut [f64],
        rest: &[f64],
        settings: &IkSettings,
    ) {
        let d = self.dof();
        let mut poses = Vec::new();
        let lambda2 = settings.damping * settings.damping;
        for _ in 0..settings.iterations {
            self.link_poses(q, &mut poses);
            let e = pose_error(&poses[link], target);
            if e.norm() < settings.residual {
                break;
            }
            let jac = self.jacobian(link, &poses);
            let jjt = &jac * jac.transpose() + DMatrix::<f64>::identity(6, 6) * lambda2;
            let Some(inv) = jjt.try_inverse() else { break };
            let pinv = jac.transpose() * inv;
            let mut dq: DVector<f64> = &pinv * DVector::from_column_slice(e.as_slice());
            let pull = DVector::from_iterator(d, (0..d).map(|k| rest[k] - q[k]));
            let null = DMatrix::<f64>::identity(d, d) - &pinv * &jac;
            dq += null * pull * settings.rest_gain;
            // Joints off the chain have zero Jacobian columns; keep them put.
            for (k, v) in q.iter_mut().enumerate() {
                if jac.column(k).norm() > 0.0 {
                    *v += dq[k].clamp(-0.5, 0.5);
                }
            }
        }
        for (k, v) in q.iter_mut().enumerate() {
            let joint = &self.joints[self.group[k]];
            if joint.kind == JointKind::Revolute {
                *v = crate::space::Component::So2.wrap(*v);
            }
        }
    }
}
