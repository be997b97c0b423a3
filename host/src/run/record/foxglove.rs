//! A domain's [`Scene`] as a Foxglove `foxglove.SceneUpdate` JSON message, which the
//! Foxglove 3D panel draws. Each update first deletes every earlier entity of its topic,
//! so stepping through the record shows one problem at a time.

use opof_sdk::scene::{Color, Pose, Primitive, Scene};
use serde_json::{json, Value};

/// The schema name Foxglove recognizes for JSON scene updates.
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";

/// Foxglove's `LineType.LINE_STRIP`.
const LINE_STRIP: u8 = 0;
/// Foxglove's `SceneEntityDeletionType.ALL`.
const DELETE_ALL: u8 = 1;

fn time(ns: u64) -> Value {
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

fn vector([x, y, z]: [f64; 3]) -> Value {
    json!({"x": x, "y": y, "z": z})
}

fn pose(p: &Pose) -> Value {
    let [x, y, z, w] = p.orientation;
    json!({
        "position": vector(p.position),
        "orientation": {"x": x, "y": y, "z": z, "w": w},
    })
}

fn color(c: &Color) -> Value {
    json!({"r": c.r, "g": c.g, "b": c.b, "a": c.a})
}

fn points(points: &[[f64; 3]]) -> Value {
    Value::Array(points.iter().copied().map(vector).collect())
}

/// A box, sphere or cylinder: its pose, size and colour.
fn sized(p: &Pose, size: &[f64; 3], c: &Color) -> Value {
    json!({"pose": pose(p), "size": vector(*size), "color": color(c)})
}

/// A line or triangle list: points in the scene's frame, one colour.
fn in_scene_frame(pts: &[[f64; 3]], c: &Color) -> Value {
    json!({
        "pose": pose(&Pose::at([0.0; 3])),
        "points": points(pts),
        "color": color(c),
        "colors": [],
        "indices": [],
    })
}

/// The `foxglove.SceneUpdate` message of `scene` at `time_ns`.
pub fn scene_update(scene: &Scene, time_ns: u64) -> Value {
    let stamp = time(time_ns);
    let entities: Vec<Value> = scene
        .entities
        .iter()
        .map(|entity| {
            let (mut cubes, mut spheres, mut cylinders, mut lines, mut triangles) =
                (vec![], vec![], vec![], vec![], vec![]);
            for primitive in &entity.primitives {
                match primitive {
                    Primitive::Box { pose, size, color } => {
                        cubes.push(sized(pose, size, color));
                    }
                    Primitive::Sphere { pose, size, color } => {
                        spheres.push(sized(pose, size, color));
                    }
                    Primitive::Cylinder { pose, size, color } => {
                        let mut cylinder = sized(pose, size, color);
                        cylinder["bottom_scale"] = json!(1.0);
                        cylinder["top_scale"] = json!(1.0);
                        cylinders.push(cylinder);
                    }
                    Primitive::Line {
                        points,
                        thickness,
                        color,
                    } => {
                        let mut line = in_scene_frame(points, color);
                        line["type"] = json!(LINE_STRIP);
                        line["thickness"] = json!(thickness);
                        line["scale_invariant"] = json!(false);
                        lines.push(line);
                    }
                    Primitive::Triangles { points, color } => {
                        triangles.push(in_scene_frame(points, color));
                    }
                    _ => {}
                }
            }
            json!({
                "timestamp": stamp,
                "frame_id": scene.frame,
                "id": entity.id,
                "lifetime": {"sec": 0, "nsec": 0},
                "frame_locked": false,
                "metadata": [],
                "arrows": [],
                "cubes": cubes,
                "spheres": spheres,
                "cylinders": cylinders,
                "lines": lines,
                "triangles": triangles,
                "texts": [],
                "models": [],
            })
        })
        .collect();
    json!({
        "deletions": [{"timestamp": stamp, "type": DELETE_ALL, "id": ""}],
        "entities": entities,
    })
}

/// The JSON Schema written with the scene channel: the top level of
/// `foxglove.SceneUpdate` (Foxglove knows the rest by the schema's name).
pub fn scene_update_schema() -> Vec<u8> {
    let schema = json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": SCENE_UPDATE,
        "description": "An update to the entities displayed in a 3D scene",
        "type": "object",
        "properties": {
            "deletions": {"type": "array", "items": {"type": "object"}},
            "entities": {"type": "array", "items": {"type": "object"}},
        },
    });
    serde_json::to_vec(&schema).expect("a JSON value serializes")
}

#[cfg(test)]
mod tests {
    use opof_sdk::scene::Entity;

    use super::*;

    #[test]
    fn primitives_land_in_their_foxglove_lists() {
        let red = Color::rgba(1.0, 0.0, 0.0, 1.0);
        let mut entity = Entity::new("robot");
        entity.push(Primitive::Box {
            pose: Pose::at([1.0, 2.0, 3.0]),
            size: [0.1, 0.2, 0.3],
            color: red,
        });
        entity.push(Primitive::Cylinder {
            pose: Pose::at([0.0; 3]),
            size: [0.2, 0.2, 1.0],
            color: red,
        });
        entity.push(Primitive::Line {
            points: vec![[0.0; 3], [1.0; 3]],
            thickness: 0.01,
            color: red,
        });
        let scene = Scene {
            frame: "world".into(),
            entities: vec![entity],
        };
        let update = scene_update(&scene, 3_500_000_000);
        let e = &update["entities"][0];
        assert_eq!(e["id"], "robot");
        assert_eq!(e["frame_id"], "world");
        assert_eq!(e["timestamp"], json!({"sec": 3, "nsec": 500_000_000}));
        assert_eq!(
            e["cubes"][0]["pose"]["position"],
            json!({"x": 1.0, "y": 2.0, "z": 3.0})
        );
        assert_eq!(e["cubes"][0]["pose"]["orientation"]["w"], 1.0);
        assert_eq!(e["cubes"][0]["size"]["z"], 0.3);
        assert_eq!(e["cylinders"][0]["top_scale"], 1.0);
        assert_eq!(e["lines"][0]["points"].as_array().unwrap().len(), 2);
        assert_eq!(e["spheres"], json!([]));
        assert_eq!(update["deletions"][0]["type"], DELETE_ALL);
    }
}
