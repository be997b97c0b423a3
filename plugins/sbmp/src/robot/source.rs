//! Where a domain's robot comes from: one of the paper's, shipped with the crate, or a
//! user's URDF (primitives and STL meshes) read at run time, and the text that names
//! its model for the generated-problem cache.

use std::path::{Path, PathBuf};

use opof_sdk::{Error, Result};

use super::{
    builtin::Builtin,
    urdf::{read_text, resolve_mesh, MeshDir},
    Robot, Setup,
};

/// A robot model and its planning setup.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotSource {
    /// One of the paper's robots with its own setup.
    Builtin(Builtin),
    /// A URDF file (meshes relative to its folder), an optional SRDF file whose
    /// `disable_collisions` pairs are exempt from self-collision, and the setup.
    File {
        /// The URDF file.
        urdf: PathBuf,
        /// The SRDF file, if any.
        srdf: Option<PathBuf>,
        /// The planning group, held joints, placement and end effectors.
        setup: Setup,
    },
}

impl RobotSource {
    /// The original package's own description of `robot` (its URDF, SRDF and meshes,
    /// the meshes collided as convex hulls) in the unpacked package at `dir`, set up as
    /// ours (`docs/original/sbmp.md` §3.1).
    pub fn original(robot: Builtin, dir: &Path) -> RobotSource {
        let (urdf, srdf) = robot.original_files();
        RobotSource::File {
            urdf: dir.join(urdf),
            srdf: Some(dir.join(srdf)),
            setup: robot.setup(),
        }
    }

    /// Reads the robot.
    pub fn load(&self) -> Result<Robot> {
        match self {
            RobotSource::Builtin(b) => b.robot(),
            RobotSource::File { urdf, srdf, setup } => {
                Robot::from_urdf_file(urdf, srdf.as_deref(), setup)
            }
        }
    }

    /// Everything that decides the model, as text: a built-in robot's URDF and SRDF; a
    /// file's URDF and SRDF text, its setup and a digest of every mesh file it names
    /// (not its path, so a moved copy keeps its cached problems).
    pub fn description(&self) -> Result<String> {
        match self {
            RobotSource::Builtin(b) => Ok(format!("{}{}", b.urdf(), b.srdf())),
            RobotSource::File { urdf, srdf, setup } => {
                let text = read_text(urdf)?;
                let srdf_text = srdf
                    .as_deref()
                    .map(read_text)
                    .transpose()?
                    .unwrap_or_default();
                let mut meshes = String::new();
                let model = urdf_rs::read_from_string(&text).map_err(|e| {
                    Error::new(format!("{}: not a readable URDF: {e}", urdf.display()))
                })?;
                let dir = MeshDir(urdf.parent().map(Path::to_path_buf));
                for link in &model.links {
                    for c in &link.collision {
                        if let urdf_rs::Geometry::Mesh { filename, .. } = &c.geometry {
                            let path = resolve_mesh(filename, &dir)?;
                            let bytes = std::fs::read(&path).map_err(|e| {
                                Error::new(format!("cannot read mesh {}: {e}", path.display()))
                            })?;
                            meshes.push_str(&format!("{filename}:{:016x};", fnv1a(&bytes)));
                        }
                    }
                }
                Ok(format!("{text}{srdf_text}{setup:?}{meshes}"))
            }
        }
    }
}

/// The 64-bit FNV-1a digest of `bytes`.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use nalgebra::{Isometry3, Point3};

    use super::*;

    /// Writes a binary STL of the axis-aligned box from `lo` to `hi`.
    pub(crate) fn write_box_stl(path: &Path, lo: [f32; 3], hi: [f32; 3]) {
        let corner = |i: usize| {
            stl_io::Vector::new([
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            ])
        };
        // Two triangles per face; the hull does not need consistent winding.
        let faces = [
            [0, 1, 3, 2],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 3, 7, 5],
        ];
        let triangles: Vec<stl_io::Triangle> = faces
            .iter()
            .flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]])
            .map(|t| stl_io::Triangle {
                normal: stl_io::Vector::new([0.0, 0.0, 0.0]),
                vertices: t.map(corner),
            })
            .collect();
        let mut file = std::fs::File::create(path).unwrap();
        stl_io::write_stl(&mut file, triangles.iter()).unwrap();
    }

    const ARM: &str = r#"<robot name="arm">
  <link name="base"/>
  <link name="upper">
    <collision><geometry><mesh filename="package://arm/meshes/upper.stl" scale="2 1 1"/></geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="swing" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="upper"/><child link="tip"/><origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
</robot>"#;

    fn arm_files(dir: &Path) -> RobotSource {
        std::fs::create_dir_all(dir.join("meshes")).unwrap();
        write_box_stl(
            &dir.join("meshes/upper.stl"),
            [0.0, -0.05, -0.05],
            [0.2, 0.05, 0.05],
        );
        std::fs::write(dir.join("arm.urdf"), ARM).unwrap();
        RobotSource::File {
            urdf: dir.join("arm.urdf"),
            srdf: None,
            setup: Setup {
                group: vec!["swing".into()],
                held: Vec::new(),
                base: Isometry3::translation(0.0, 0.0, 1.0),
                end_effectors: vec!["tip".into()],
            },
        }
    }

    #[test]
    fn a_urdf_file_with_a_mesh_loads_as_the_meshs_convex_hull() {
        let dir = tempfile::tempdir().unwrap();
        let source = arm_files(dir.path());
        let robot = source.load().unwrap();
        assert_eq!((robot.dof(), robot.name.as_str()), (1, "arm"));
        let upper = &robot.links[robot.link("upper").unwrap()];
        let [collider] = upper.colliders.as_slice() else {
            panic!("one collider per mesh: {}", upper.colliders.len());
        };
        let hull = collider
            .shape
            .as_convex_polyhedron()
            .expect("a convex hull");
        let aabb = hull.local_aabb();
        // The URDF's scale stretches x twice.
        assert!(
            (aabb.maxs - Point3::new(0.4, 0.05, 0.05)).norm() < 1e-6,
            "{aabb:?}"
        );
        assert!(
            (aabb.mins - Point3::new(0.0, -0.05, -0.05)).norm() < 1e-6,
            "{aabb:?}"
        );
        let mut poses = Vec::new();
        robot.link_poses(&[0.5], &mut poses);
        let tip = poses[robot.link("tip").unwrap()].translation.vector;
        let expected = [0.4 * 0.5f64.cos(), 0.4 * 0.5f64.sin(), 1.0];
        assert!(
            (tip - nalgebra::Vector3::from(expected)).norm() < 1e-9,
            "{tip}"
        );
    }

    #[test]
    fn the_description_follows_the_files_contents_not_their_place() {
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let (first, second) = (arm_files(a.path()), arm_files(b.path()));
        let description = first.description().unwrap();
        assert_eq!(description, second.description().unwrap());
        write_box_stl(
            &b.path().join("meshes/upper.stl"),
            [0.0, -0.05, -0.05],
            [0.3, 0.05, 0.05],
        );
        assert_ne!(description, second.description().unwrap(), "a changed mesh");
        std::fs::remove_file(b.path().join("meshes/upper.stl")).unwrap();
        let missing = second.description().unwrap_err().to_string();
        assert!(missing.contains("upper.stl not found"), "{missing}");
        assert_ne!(
            description,
            RobotSource::Builtin(Builtin::Ur5).description().unwrap()
        );
    }
}
