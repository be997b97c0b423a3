//! Inverse kinematics by damped least squares with a null-space pull towards a rest pose,
//! the scheme of PyBullet's `calculateInverseKinematics` the original used to make goal
//! configurations (`docs/original/sbmp.md` §4.4). Only the joints on the end effector's
//! chain move.

use nalgebra::{DVector, Isometry3, Matrix6, Vector6};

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
    /// Stop after this many iterations without a 1% gain (0: never).
    pub patience: usize,
    /// Keep the joints within their limits while iterating.
    pub clamp: bool,
    /// When an unclamped solve ends outside the joint limits, clamp it into them and
    /// solve again from there with clamping (a second chance within the limits).
    pub refine: bool,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            iterations: 500,
            residual: 1e-6,
            damping: 1e-3,
            rest_gain: 0.05,
            patience: 20,
            clamp: false,
            refine: true,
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
    /// starting from `q` and pulling towards `rest` in the null space; stops at the
    /// residual, after 20 iterations without a 1% gain, or at the iteration limit. A
    /// result outside the joint limits is refined within them when `settings.refine`
    /// asks for it. Revolute joints are wrapped into [−π, π) at the end; the caller
    /// checks accuracy.
    pub fn solve_ik(
        &self,
        link: usize,
        target: &Isometry3<f64>,
        q: &mut [f64],
        rest: &[f64],
        settings: &IkSettings,
    ) {
        self.descend(link, target, q, rest, settings);
        self.wrap_revolute(q);
        if settings.refine && !settings.clamp && !self.within_limits(q) {
            let within = IkSettings {
                clamp: true,
                ..*settings
            };
            for (k, joint) in self.group_joints().enumerate() {
                q[k] = q[k].clamp(joint.limits.0, joint.limits.1);
            }
            self.descend(link, target, q, rest, &within);
            self.wrap_revolute(q);
        }
    }

    /// Wraps the revolute joints of `q` into [−π, π).
    fn wrap_revolute(&self, q: &mut [f64]) {
        for (v, joint) in q.iter_mut().zip(self.group_joints()) {
            if joint.kind == JointKind::Revolute {
                *v = crate::space::Component::So2.wrap(*v);
            }
        }
    }

    /// The damped-least-squares iterations of [`Robot::solve_ik`].
    fn descend(
        &self,
        link: usize,
        target: &Isometry3<f64>,
        q: &mut [f64],
        rest: &[f64],
        settings: &IkSettings,
    ) {
        let chain = self.chain(link);
        let path = self.path_to(link);
        let mut poses = Vec::new();
        let lambda2 = settings.damping * settings.damping;
        let mut best = f64::INFINITY;
        let mut stalled = 0;
        for _ in 0..settings.iterations {
            self.path_poses(q, &path, &mut poses);
            let e = pose_error(&poses[link], target);
            let error = e.norm();
            if error < settings.residual {
                break;
            }
            // Give up on a solve that stopped improving (a limit or a singularity).
            if error < best * 0.99 {
                best = error;
                stalled = 0;
            } else {
                stalled += 1;
                if stalled == settings.patience {
                    break;
                }
            }
            let jac = self.jacobian(link, &poses);
            // J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹, applied through a Cholesky solve of the 6 × 6 system.
            let jjt: Matrix6<f64> = &jac * jac.transpose() + Matrix6::identity() * lambda2;
            let Some(chol) = jjt.cholesky() else { break };
            let step = jac.transpose() * chol.solve(&e);
            // The null-space pull towards the rest pose: p − J⁺ J p.
            let pull = DVector::from_iterator(q.len(), (0..q.len()).map(|k| rest[k] - q[k]));
            let jp: Vector6<f64> = &jac * &pull;
            let null = &pull - jac.transpose() * chol.solve(&jp);
            // Steps are bounded; clamping into the limits while iterating is optional
            // (it traps the solve at the limits: 14% of Baxter solves converge with it,
            // 93% without, and the limits are checked on the result anyway).
            for &k in &chain {
                let (lo, hi) = self.joints[self.group[k]].limits;
                q[k] += (step[k] + settings.rest_gain * null[k]).clamp(-0.5, 0.5);
                if settings.clamp {
                    q[k] = q[k].clamp(lo, hi);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

    use super::*;
    use crate::{dataset::reaches, env::Env, profile::Profile, robot::builtin::Builtin};

    /// Baxter's crossed-arm Table targets (`docs/original/sbmp.md` §4.3): how many of 60
    /// solves from random seeds end within the joint limits and on their target, with and
    /// without the refinement within the limits.
    fn within_and_on_target(refine: bool) -> usize {
        let robot = Builtin::Baxter.robot().unwrap();
        let settings = IkSettings {
            refine,
            ..IkSettings::default()
        };
        let mut rng = SmallRng::seed_from_u64(11);
        let scene = Env::Table.random_scene(&mut rng, Profile::Paper);
        let mut hits = 0;
        for _ in 0..60 {
            let targets = Env::Table.targets(&scene, &mut rng);
            let mut q = robot.random_configuration(&mut rng);
            for (&ee, target) in robot.end_effectors.iter().zip(&targets) {
                let rest = robot.random_configuration(&mut rng);
                robot.solve_ik(ee, target, &mut q, &rest, &settings);
            }
            if robot.within_limits(&q) && reaches(&robot, &q, &targets, 0.1, 0.05) {
                hits += 1;
            }
        }
        hits
    }

    #[test]
    fn refining_within_the_limits_reaches_crossed_arm_targets() {
        let (plain, refined) = (within_and_on_target(false), within_and_on_target(true));
        assert!(
            refined >= 3 && refined > 2 * plain,
            "plain {plain}, refined {refined}"
        );
    }
}
