//! Reading a [`Robot`] from URDF and SRDF text.
//!
//! Collision geometry: URDF boxes, cylinders (axis z), capsules (axis z, `length` is
//! the cylinder part) and spheres become the matching parry shapes; a mesh becomes the
//! convex hull of its vertices, as PyBullet collides it. Meshes are STL files, found
//! relative to the URDF's folder (`model://`, `package://NAME/` and plain relative
//! paths); a COLLADA (`.dae`) reference is read from its STL twin of the same name.

use std::{
    collections::HashMap,
    f64::consts::PI,
    path::{Path, PathBuf},
};

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use opof_sdk::{bail, Error, Result};
use parry3d::shape::SharedShape;

use super::{Collider, Joint, JointKind, Link, Robot, Setup};

/// Where mesh files are looked up.
#[derive(Clone, Debug, Default)]
pub struct MeshDir(pub Option<PathBuf>);

/// A URDF `origin`: translation, then Rz(yaw)·Ry(pitch)·Rx(roll).
pub fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// A text file's contents, or an error naming the file.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| Error::new(format!("cannot read {}: {e}", path.display())))
}

impl Robot {
    /// Reads a robot from a URDF file (meshes relative to its folder) and an optional
    /// SRDF file whose `disable_collisions` entries exempt link pairs from self-collision.
    pub fn from_urdf_file(urdf: &Path, srdf: Option<&Path>, setup: &Setup) -> Result<Robot> {
        let text = read_text(urdf)?;
        let srdf_text = srdf.map(read_text).transpose()?;
        Robot::from_urdf(
            &text,
            srdf_text.as_deref(),
            setup,
            &MeshDir(urdf.parent().map(Path::to_path_buf)),
        )
        .map_err(|e| e.context(urdf.display()))
    }

    /// Reads a robot from URDF text and optional SRDF text.
    pub fn from_urdf(
        urdf: &str,
        srdf: Option<&str>,
        setup: &Setup,
        meshes: &MeshDir,
    ) -> Result<Robot> {
        let model = urdf_rs::read_from_string(urdf)
            .map_err(|e| Error::new(format!("not a readable URDF: {e}")))?;
        let index: HashMap<&str, usize> = model
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let mut links = Vec::with_capacity(model.links.len());
        for l in &model.links {
            let mut colliders = Vec::new();
            for c in &l.collision {
                let origin = pose(*c.origin.xyz, *c.origin.rpy);
                let (shape, inner) = shape_of(&c.geometry, meshes)
                    .map_err(|e| e.context(format!("link {}", l.name)))?;
                colliders.push(Collider {
                    shape,
                    origin: (origin * inner).cast::<f32>(),
                });
            }
            let inertial = pose(*l.inertial.origin.xyz, *l.inertial.origin.rpy).cast::<f32>();
            links.push(Link {
                name: l.name.clone(),
                colliders,
                inertial,
            });
        }
        let mut joints = Vec::with_capacity(model.joints.len());
        let mut has_parent = vec![false; links.len()];
        for j in &model.joints {
            let link = |name: &str| {
                index
                    .get(name)
                    .copied()
                    .ok_or_else(|| Error::new(format!("joint {} names no link {name}", j.name)))
            };
            let (parent, child) = (link(&j.parent.link)?, link(&j.child.link)?);
            if has_parent[child] {
                bail!("link {} has two parent joints", j.child.link);
            }
            has_parent[child] = true;
            let kind = match j.joint_type {
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    JointKind::Revolute
                }
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                ref other => bail!(
                    "joint {} is {other:?}: only fixed, revolute, continuous and prismatic joints are supported",
                    j.name
                ),
            };
            let limits = match j.joint_type {
                urdf_rs::JointType::Continuous => (-PI, PI),
                _ if j.limit.lower < j.limit.upper => (j.limit.lower, j.limit.upper),
                _ if kind == JointKind::Prismatic => {
                    bail!("prismatic joint {} needs limits with lower < upper", j.name)
                }
                _ => (-PI, PI),
            };
            let axis = Vector3::from(*j.axis.xyz);
            if kind != JointKind::Fixed && axis.norm() < 1e-9 {
                bail!("joint {} has a zero axis", j.name);
            }
            joints.push(Joint {
                name: j.name.clone(),
                kind,
                parent,
                child,
                origin: pose(*j.origin.xyz, *j.origin.rpy),
                axis: Unit::new_normalize(if axis.norm() < 1e-9 {
                    Vector3::z()
                } else {
                    axis
                }),
                limits,
            });
        }
        let roots: Vec<usize> = (0..links.len()).filter(|&i| !has_parent[i]).collect();
        let [root] = roots[..] else {
            bail!(
                "the URDF must form one tree, found {} root links",
                roots.len()
            );
        };
        let joints = topological(joints, root, links.len())?;
        let joint_index = |name: &str| {
            joints
                .iter()
                .position(|j| j.name == name)
                .ok_or_else(|| Error::new(format!("the robot has no joint {name}")))
        };
        let mut group = Vec::with_capacity(setup.group.len());
        for name in &setup.group {
            let j = joint_index(name)?;
            if joints[j].kind == JointKind::Fixed {
                bail!("planning joint {name} is fixed");
            }
            if group.contains(&j) {
                bail!("planning joint {name} is listed twice");
            }
            group.push(j);
        }
        let mut parent_joint = vec![None; links.len()];
        for (j, joint) in joints.iter().enumerate() {
            parent_joint[joint.child] = Some(j);
        }
        let mut variable = vec![None; joints.len()];
        for (k, &j) in group.iter().enumerate() {
            variable[j] = Some(k);
        }
        let mut rest = vec![0.0; joints.len()];
        for (name, value) in &setup.held {
            rest[joint_index(name)?] = *value;
        }
        // The planning joint nearest above each link; links above every planning joint
        // never move.
        let mut mover = vec![None; links.len()];
        for (j, joint) in joints.iter().enumerate() {
            mover[joint.child] = match group.iter().position(|&g| g == j) {
                Some(k) => Some(k),
                None => mover[joint.parent],
            };
        }
        let mut end_effectors = Vec::new();
        for name in &setup.end_effectors {
            end_effectors.push(
                index
                    .get(name.as_str())
                    .copied()
                    .ok_or_else(|| Error::new(format!("the robot has no link {name}")))?,
            );
        }
        let disabled = match srdf {
            Some(text) => disabled_pairs(text, &index)?,
            None => Vec::new(),
        };
        Ok(Robot {
            name: model.name,
            links,
            joints,
            root,
            base: setup.base,
            group,
            rest,
            parent_joint,
            variable,
            mover,
            disabled,
            end_effectors,
        })
    }
}

/// The joints ordered from the root down (every joint after the one placing its parent).
fn topological(joints: Vec<Joint>, root: usize, links: usize) -> Result<Vec<Joint>> {
    let mut placed = vec![false; links];
    placed[root] = true;
    let mut pending = joints;
    let mut ordered = Vec::with_capacity(pending.len());
    while !pending.is_empty() {
        let before = pending.len();
        let (ready, rest): (Vec<Joint>, Vec<Joint>) =
            pending.into_iter().partition(|j| placed[j.parent]);
        for j in &ready {
            placed[j.child] = true;
        }
        ordered.extend(ready);
        pending = rest;
        if pending.len() == before {
            bail!("the URDF's joints do not form a tree below its root link");
        }
    }
    Ok(ordered)
}

/// The link pairs of the SRDF's `disable_collisions` entries, as sorted index pairs;
/// entries naming links this robot does not have are ignored (`docs/original/sbmp.md`
/// §3.3).
pub fn disabled_pairs(srdf: &str, links: &HashMap<&str, usize>) -> Result<Vec<(usize, usize)>> {
    let doc = roxmltree::Document::parse(srdf)
        .map_err(|e| Error::new(format!("not a readable SRDF: {e}")))?;
    let mut pairs: Vec<(usize, usize)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("disable_collisions"))
        .filter_map(|n| {
            let a = *links.get(n.attribute("link1")?)?;
            let b = *links.get(n.attribute("link2")?)?;
            Some((a.min(b), a.max(b)))
        })
        .collect();
    pairs.sort_unstable();
    pairs.dedup();
    Ok(pairs)
}

/// The parry shape of a URDF geometry and the rotation from URDF's axis convention to
/// parry's (cylinders and capsules: parry's axis is y, URDF's is z).
fn shape_of(
    geometry: &urdf_rs::Geometry,
    meshes: &MeshDir,
) -> Result<(SharedShape, Isometry3<f64>)> {
    let z_from_y = Isometry3::rotation(Vector3::x() * (PI / 2.0));
    Ok(match geometry {
        urdf_rs::Geometry::Box { size } => (
            SharedShape::cuboid(
                size[0] as f32 / 2.0,
                size[1] as f32 / 2.0,
                size[2] as f32 / 2.0,
            ),
            Isometry3::identity(),
        ),
        urdf_rs::Geometry::Cylinder { radius, length } => (
            SharedShape::cylinder(*length as f32 / 2.0, *radius as f32),
            z_from_y,
        ),
        urdf_rs::Geometry::Capsule { radius, length } => (
            SharedShape::capsule_z(*length as f32 / 2.0, *radius as f32),
            Isometry3::identity(),
        ),
        urdf_rs::Geometry::Sphere { radius } => {
            (SharedShape::ball(*radius as f32), Isometry3::identity())
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let path = resolve_mesh(filename, meshes)?;
            let scale = scale.as_ref().map(|s| **s).unwrap_or([1.0; 3]);
            let points = read_stl_points(&path, scale)?;
            let hull = SharedShape::convex_hull(&points).ok_or_else(|| {
                Error::new(format!(
                    "mesh {} has no convex hull (too few or degenerate vertices)",
                    path.display()
                ))
            })?;
            (hull, Isometry3::identity())
        }
    })
}

/// The STL file a URDF mesh reference names.
pub fn resolve_mesh(filename: &str, meshes: &MeshDir) -> Result<PathBuf> {
    let relative = filename
        .strip_prefix("model://")
        .map(str::to_owned)
        .or_else(|| {
            filename
                .strip_prefix("package://")
                .map(|rest| rest.split_once('/').map_or(rest, |(_, p)| p).to_owned())
        })
        .or_else(|| filename.strip_prefix("file://").map(str::to_owned))
        .unwrap_or_else(|| filename.to_owned());
    let path = match &meshes.0 {
        Some(dir) if Path::new(&relative).is_relative() => dir.join(&relative),
        _ => PathBuf::from(&relative),
    };
    let is_dae = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("dae"));
    let candidates = if is_dae {
        vec![path.with_extension("STL"), path.with_extension("stl")]
    } else {
        vec![path.clone()]
    };
    candidates
        .into_iter()
        .find(|p| p.is_file())
        .ok_or_else(|| {
            Error::new(format!(
                "mesh {filename} not found (looked for {}{}); meshes must be STL files next to the URDF",
                path.display(),
                if is_dae { " as its .STL twin" } else { "" }
            ))
        })
}

/// The vertices of an STL file, scaled.
pub fn read_stl_points(path: &Path, scale: [f64; 3]) -> Result<Vec<Point3<f32>>> {
    let mut file = std::fs::File::open(path)
        .map_err(|e| Error::new(format!("cannot open mesh {}: {e}", path.display())))?;
    let mesh = stl_io::read_stl(&mut file).map_err(|e| {
        Error::new(format!(
            "mesh {} is not a readable STL: {e}",
            path.display()
        ))
    })?;
    Ok(mesh
        .vertices
        .iter()
        .map(|v| {
            Point3::new(
                v[0] * scale[0] as f32,
                v[1] * scale[1] as f32,
                v[2] * scale[2] as f32,
            )
        })
        .collect())
}
