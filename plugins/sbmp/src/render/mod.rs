//! Pictures of a problem: the SVG of two orthographic views ([`svg`]) and the 3-D scene
//! the host records for Foxglove ([`scene`]). Both draw the same things: the obstacles,
//! the robot at its start (grey) and goal (blue), and the end-effector trace of a planned
//! path (red).

use nalgebra::{Isometry3, Point3};
use parry3d::shape::Shape;

use crate::{env::Obstacle, robot::Robot};

pub mod scene;
pub mod svg;

/// What a picture shows.
pub struct Picture<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// The placed obstacles.
    pub obstacles: &'a [Obstacle],
    /// The start configuration.
    pub start: &'a [f64],
    /// The goal configuration.
    pub goal: &'a [f64],
    /// The planned path's waypoints (empty if none).
    pub path: &'a [Vec<f64>],
}

/// The colours of the pictures, as `[r, g, b]` in `[0, 1]`.
mod palette {
    /// The parts the original rendered green (the cube, the bars).
    pub const HIGHLIGHT: [f64; 3] = [0.298, 0.686, 0.314];
    /// Furniture.
    pub const FURNITURE: [f64; 3] = [0.784, 0.722, 0.604];
    /// The robot at its start.
    pub const START: [f64; 3] = [0.62, 0.62, 0.62];
    /// The robot at its goal.
    pub const GOAL: [f64; 3] = [0.361, 0.561, 0.839];
    /// The end-effector trace.
    pub const TRACE: [f64; 3] = [0.827, 0.184, 0.184];
}

/// The colour of an obstacle.
fn obstacle_color(obstacle: &Obstacle) -> [f64; 3] {
    if matches!(obstacle.object, "cube" | "bars_left" | "bars_right") {
        palette::HIGHLIGHT
    } else {
        palette::FURNITURE
    }
}

/// Every collision shape of the robot at `q` with its world pose.
fn robot_shapes<'r>(robot: &'r Robot, q: &[f64]) -> Vec<(&'r dyn Shape, Isometry3<f64>)> {
    let mut poses = Vec::new();
    robot.link_poses(q, &mut poses);
    robot
        .links
        .iter()
        .enumerate()
        .flat_map(|(l, link)| {
            let pose = poses[l];
            link.colliders
                .iter()
                .map(move |c| (&*c.shape, pose * c.origin.cast::<f64>()))
        })
        .collect()
}

/// The world positions of each end effector along `path`.
fn end_effector_traces(robot: &Robot, path: &[Vec<f64>]) -> Vec<Vec<Point3<f64>>> {
    let mut poses = Vec::new();
    robot
        .end_effectors
        .iter()
        .map(|&ee| {
            path.iter()
                .map(|q| {
                    robot.link_poses(q, &mut poses);
                    poses[ee].translation.vector.into()
                })
                .collect()
        })
        .collect()
}
