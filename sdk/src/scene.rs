//! 3-D pictures of a problem: plain primitives in one world frame, which the host writes
//! to the run record as a Foxglove `SceneUpdate` (so the Foxglove 3D panel shows them).
//!
//! A domain builds a [`Scene`] in [`Domain::scene`](crate::Domain::scene):
//!
//! ```
//! use opof_sdk::scene::{Color, Entity, Pose, Primitive, Scene};
//!
//! let mut obstacles = Entity::new("obstacles");
//! obstacles.push(Primitive::Box {
//!     pose: Pose::at([0.5, 0.0, 0.2]),
//!     size: [0.1, 0.4, 0.4],
//!     color: Color::rgba(0.8, 0.7, 0.6, 1.0),
//! });
//! let scene = Scene { frame: "world".into(), entities: vec![obstacles] };
//! assert_eq!(scene.entities[0].primitives.len(), 1);
//! ```

use serde::{Deserialize, Serialize};

/// A 3-D scene: named groups of primitives in the frame `frame`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// The frame every position is in (`"world"`); z is up, lengths in metres.
    pub frame: String,
    /// The scene's entities.
    pub entities: Vec<Entity>,
}

/// A named group of primitives (the obstacles, the robot at its start...), which a
/// viewer can show or hide as one.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Entity {
    /// A name unique within the scene.
    pub id: String,
    /// The entity's shapes.
    pub primitives: Vec<Primitive>,
}

impl Entity {
    /// An empty entity named `id`.
    pub fn new(id: impl Into<String>) -> Self {
        Entity {
            id: id.into(),
            primitives: Vec::new(),
        }
    }

    /// Adds a primitive.
    pub fn push(&mut self, primitive: Primitive) {
        self.primitives.push(primitive);
    }
}

/// A position and an orientation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position `[x, y, z]`.
    pub position: [f64; 3],
    /// Orientation as a unit quaternion `[x, y, z, w]`.
    pub orientation: [f64; 4],
}

impl Pose {
    /// The pose at `position` with no rotation.
    pub fn at(position: [f64; 3]) -> Self {
        Pose {
            position,
            orientation: [0.0, 0.0, 0.0, 1.0],
        }
    }
}

/// A colour with components in `[0, 1]`; `a` is the opacity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Opacity.
    pub a: f64,
}

impl Color {
    /// The colour `(r, g, b)` with opacity `a`.
    pub const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Self {
        Color { r, g, b, a }
    }
}

/// One shape of an entity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Primitive {
    /// A box centred on `pose` with edge lengths `size` along its own axes.
    Box {
        /// Centre and orientation.
        pose: Pose,
        /// Edge lengths `[x, y, z]`.
        size: [f64; 3],
        /// Colour.
        color: Color,
    },
    /// An ellipsoid centred on `pose` with diameters `size` (a ball if all are equal).
    Sphere {
        /// Centre and orientation.
        pose: Pose,
        /// Diameters `[x, y, z]`.
        size: [f64; 3],
        /// Colour.
        color: Color,
    },
    /// A cylinder centred on `pose`, its axis along the pose's z axis: `size` holds the
    /// diameters along x and y and the height.
    Cylinder {
        /// Centre and orientation.
        pose: Pose,
        /// `[diameter x, diameter y, height]`.
        size: [f64; 3],
        /// Colour.
        color: Color,
    },
    /// A polyline through `points` (scene frame), `thickness` metres wide.
    Line {
        /// The vertices, in order.
        points: Vec<[f64; 3]>,
        /// Width in metres.
        thickness: f64,
        /// Colour.
        color: Color,
    },
    /// Triangles in the scene frame: every three consecutive points are one triangle
    /// (meshes, convex hulls).
    Triangles {
        /// `3 × k` vertices.
        points: Vec<[f64; 3]>,
        /// Colour.
        color: Color,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_round_trips_through_json() {
        let mut e = Entity::new("path");
        e.push(Primitive::Line {
            points: vec![[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]],
            thickness: 0.01,
            color: Color::rgba(1.0, 0.0, 0.0, 1.0),
        });
        e.push(Primitive::Cylinder {
            pose: Pose::at([0.0, 0.0, 0.5]),
            size: [0.1, 0.1, 1.0],
            color: Color::rgba(0.5, 0.5, 0.5, 0.5),
        });
        let scene = Scene {
            frame: "world".into(),
            entities: vec![e],
        };
        let json = serde_json::to_string(&scene).unwrap();
        assert!(json.contains(r#""shape":"line""#), "{json}");
        assert_eq!(serde_json::from_str::<Scene>(&json).unwrap(), scene);
    }
}
