//! The 3-D scene of a problem, in the SDK's primitives: obstacles and robot shapes as
//! boxes, cylinders, balls and hull triangles (a capsule is a cylinder between two
//! balls), the robot also at a few waypoints of the path (faint), and the end-effector
//! trace as a line.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use opof_sdk::scene::{Color, Entity, Pose, Primitive, Scene};
use parry3d::shape::Shape;

use super::{end_effector_traces, obstacle_color, palette, robot_shapes, Picture};

/// How many intermediate waypoints of the path the scene shows the robot at.
const WAYPOINTS_SHOWN: usize = 8;

fn color([r, g, b]: [f64; 3], a: f64) -> Color {
    Color::rgba(r, g, b, a)
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose {
        position: iso.translation.vector.into(),
        orientation: [q.i, q.j, q.k, q.w],
    }
}

fn point(p: Point3<f64>) -> [f64; 3] {
    p.coords.into()
}

/// The rotation taking the z axis onto `direction`.
fn z_onto(direction: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::z(), direction).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

/// The primitives of `shape` placed at `at`; shapes other than boxes, cylinders,
/// capsules, balls and convex hulls are left out.
fn primitives(shape: &dyn Shape, at: &Isometry3<f64>, c: Color, out: &mut Vec<Primitive>) {
    let ball = |centre: Point3<f64>, radius: f64| Primitive::Sphere {
        pose: Pose::at(point(centre)),
        size: [2.0 * radius; 3],
        color: c,
    };
    if let Some(b) = shape.as_cuboid() {
        out.push(Primitive::Box {
            pose: pose(at),
            size: (2.0 * b.half_extents.cast::<f64>()).into(),
            color: c,
        });
    } else if let Some(cyl) = shape.as_cylinder() {
        // parry's cylinders stand on their y axis, the scene's on their z axis.
        let upright =
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2);
        let d = 2.0 * f64::from(cyl.radius);
        out.push(Primitive::Cylinder {
            pose: pose(&(at * upright)),
            size: [d, d, 2.0 * f64::from(cyl.half_height)],
            color: c,
        });
    } else if let Some(cap) = shape.as_capsule() {
        let a = at * cap.segment.a.cast::<f64>();
        let b = at * cap.segment.b.cast::<f64>();
        let r = f64::from(cap.radius);
        let axis = b - a;
        if axis.norm() > 1e-9 {
            out.push(Primitive::Cylinder {
                pose: pose(&Isometry3::from_parts(
                    nalgebra::center(&a, &b).into(),
                    z_onto(&axis),
                )),
                size: [2.0 * r, 2.0 * r, axis.norm()],
                color: c,
            });
        }
        out.push(ball(a, r));
        out.push(ball(b, r));
    } else if let Some(b) = shape.as_ball() {
        out.push(ball(at * Point3::origin(), f64::from(b.radius)));
    } else if let Some(hull) = shape.as_convex_polyhedron() {
        let (vertices, faces) = hull.to_trimesh();
        let points = faces
            .iter()
            .flat_map(|f| {
                f.iter()
                    .map(|&i| point(at * vertices[i as usize].cast::<f64>()))
            })
            .collect();
        out.push(Primitive::Triangles { points, color: c });
    }
}

fn robot_entity(id: &str, picture: &Picture<'_>, qs: &[&[f64]], c: Color) -> Entity {
    let mut entity = Entity::new(id);
    for q in qs {
        for (shape, at) in robot_shapes(picture.robot, q) {
            primitives(shape, &at, c, &mut entity.primitives);
        }
    }
    entity
}

/// The scene of `picture`: entities `obstacles`, `robot/start`, `robot/goal`, and with
/// a path `robot/waypoints` and `path` (the end-effector trace).
pub fn scene(picture: &Picture<'_>) -> Scene {
    let mut obstacles = Entity::new("obstacles");
    for o in picture.obstacles {
        primitives(
            &*o.shape,
            &o.pose,
            color(obstacle_color(o), 1.0),
            &mut obstacles.primitives,
        );
    }
    let mut entities = vec![
        obstacles,
        robot_entity(
            "robot/start",
            picture,
            &[picture.start],
            color(palette::START, 0.9),
        ),
        robot_entity(
            "robot/goal",
            picture,
            &[picture.goal],
            color(palette::GOAL, 0.9),
        ),
    ];
    let inner = picture.path.len().saturating_sub(2);
    if inner > 0 {
        let shown = inner.min(WAYPOINTS_SHOWN);
        let waypoints: Vec<&[f64]> = (0..shown)
            .map(|k| picture.path[1 + k * inner / shown].as_slice())
            .collect();
        entities.push(robot_entity(
            "robot/waypoints",
            picture,
            &waypoints,
            color(palette::START, 0.2),
        ));
    }
    if !picture.path.is_empty() {
        let mut path = Entity::new("path");
        for trace in end_effector_traces(picture.robot, picture.path) {
            path.push(Primitive::Line {
                points: trace.into_iter().map(point).collect(),
                thickness: 0.01,
                color: color(palette::TRACE, 1.0),
            });
        }
        entities.push(path);
    }
    Scene {
        frame: "world".into(),
        entities,
    }
}

#[cfg(test)]
mod tests {
    use parry3d::shape::{Capsule, Cuboid, Cylinder};

    use super::*;

    const GREY: Color = Color::rgba(0.5, 0.5, 0.5, 1.0);

    #[test]
    fn a_parry_cylinder_stands_on_the_scene_z_axis_after_turning() {
        let mut out = Vec::new();
        primitives(
            &Cylinder::new(0.5, 0.1),
            &Isometry3::identity(),
            GREY,
            &mut out,
        );
        let Primitive::Cylinder { pose, size, .. } = &out[0] else {
            panic!("{out:?}")
        };
        assert!((size[0] - 0.2).abs() < 1e-6 && (size[2] - 1.0).abs() < 1e-6);
        let [x, y, z, w] = pose.orientation;
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        // The scene cylinder's axis (z) is parry's axis (y).
        assert!((q * Vector3::z() - Vector3::y()).norm() < 1e-12);
    }

    #[test]
    fn a_capsule_is_a_cylinder_between_two_balls() {
        let mut out = Vec::new();
        let capsule = Capsule::new(Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), 0.1);
        primitives(
            &capsule,
            &Isometry3::translation(0.0, 0.0, 2.0),
            GREY,
            &mut out,
        );
        assert_eq!(out.len(), 3);
        let Primitive::Cylinder { pose, size, .. } = &out[0] else {
            panic!("{out:?}")
        };
        assert!((pose.position[0] - 0.5).abs() < 1e-6 && (pose.position[2] - 2.0).abs() < 1e-6);
        assert!((size[2] - 1.0).abs() < 1e-6);
        let Primitive::Sphere { pose, .. } = &out[2] else {
            panic!("{out:?}")
        };
        assert!((pose.position[0] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn a_path_adds_faint_waypoints_and_the_end_effector_trace() {
        let robot = crate::robot::builtin::Builtin::Ur5.robot().unwrap();
        let start = vec![0.0; robot.dof()];
        let goal = vec![0.5; robot.dof()];
        let middle = vec![0.25; robot.dof()];
        let path = vec![start.clone(), middle, goal.clone()];
        let picture = |path| Picture {
            robot: &robot,
            obstacles: &[],
            start: &start,
            goal: &goal,
            path,
        };
        let ids = |scene: &Scene| {
            scene
                .entities
                .iter()
                .map(|e| e.id.clone())
                .collect::<Vec<_>>()
        };
        let bare = scene(&picture(&[]));
        assert_eq!(ids(&bare), ["obstacles", "robot/start", "robot/goal"]);
        let planned = scene(&picture(&path));
        assert_eq!(
            ids(&planned),
            [
                "obstacles",
                "robot/start",
                "robot/goal",
                "robot/waypoints",
                "path"
            ]
        );
        // One intermediate waypoint: the faint robot has as many pieces as the start one.
        assert_eq!(
            planned.entities[3].primitives.len(),
            planned.entities[1].primitives.len()
        );
        let Primitive::Line { points, .. } = &planned.entities[4].primitives[0] else {
            panic!("{:?}", planned.entities[4])
        };
        assert_eq!(points.len(), 3);
    }

    #[test]
    fn a_box_keeps_its_size_and_pose() {
        let mut out = Vec::new();
        let at = Isometry3::translation(1.0, 2.0, 3.0);
        primitives(
            &Cuboid::new(Vector3::new(0.1, 0.2, 0.3)),
            &at,
            GREY,
            &mut out,
        );
        let Primitive::Box { pose, size, .. } = &out[0] else {
            panic!("{out:?}")
        };
        assert_eq!(pose.position, [1.0, 2.0, 3.0]);
        assert!((size[1] - 0.4).abs() < 1e-6);
    }
}
