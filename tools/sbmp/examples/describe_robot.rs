//! Writes a robot description whose collision geometry is a few fitted primitives per
//! mesh: how the crate's `robots/*.urdf` were made from the robots' public URDFs.
//!
//! ```text
//! cargo run -p opof-sbmp-tools --example describe_robot -- IN.urdf IN.srdf OUT_STEM
//! ```
//!
//! Reads `IN.urdf` with its STL meshes (a `.dae` reference is read from its STL twin),
//! fits one to three (`--pieces=N`: up to N) boxes, cylinders or capsules around each
//! mesh's convex hull (`opof_sbmp_tools::fit::fit_hull`), and writes
//! `OUT_STEM.urdf` (kinematics as read, primitives instead of meshes, no visuals or
//! inertias) and `OUT_STEM.srdf` (the `disable_collisions` pairs of links that exist).
//! It prints each link's mesh bounds and the pieces fitted. `--round=LINK,...` fits
//! only cylinders and capsules to those links, `--boxes=LINK,...` only boxes;
//! `--axes=any` cuts meshes across whichever of six axes fits best instead of their
//! principal axis only.
//!
//! The shipped files were made with no option (UR5), `--boxes=torso_lift_link`
//! (Fetch) and `--axes=any --boxes=torso,pedestal` (Baxter: its torso is wide only at
//! the shoulders and its pedestal only at the floor, which boxes stacked along z
//! follow where one cylinder enclosed the arms' workspace in front of the body).

use std::{collections::HashSet, path::Path};

use nalgebra::{Isometry3, Point3};
use opof_sbmp::robot::urdf::{pose, read_stl_points, resolve_mesh, MeshDir};
use opof_sbmp_tools::fit::{fit_hull, reach_beyond, CutAxes, Fit, Kinds, Primitive};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (options, args): (Vec<&String>, Vec<&String>) =
        args.iter().partition(|a| a.starts_with("--"));
    let links = |flag: &str| -> HashSet<String> {
        options
            .iter()
            .filter_map(|a| a.strip_prefix(flag))
            .flat_map(|v| v.split(',').map(str::to_owned))
            .collect()
    };
    let (round, boxes) = (links("--round="), links("--boxes="));
    let axes = match options.iter().find_map(|a| a.strip_prefix("--axes=")) {
        None | Some("principal") => CutAxes::Principal,
        Some("any") => CutAxes::Any,
        Some(other) => {
            eprintln!("--axes takes principal or any, not '{other}'");
            std::process::exit(2);
        }
    };
    let pieces = match options.iter().find_map(|a| a.strip_prefix("--pieces=")) {
        None => 3,
        Some(n) => match n.parse::<usize>() {
            Ok(n) if (1..=6).contains(&n) => n,
            _ => {
                eprintln!("--pieces takes a whole number from 1 to 6, not '{n}'");
                std::process::exit(2);
            }
        },
    };
    let [urdf_path, srdf_path, out] = &args[..] else {
        eprintln!(
            "usage: describe_robot IN.urdf IN.srdf OUT_STEM [--round=LINK,...] [--boxes=LINK,...] [--pieces=N] [--axes=principal|any]"
        );
        std::process::exit(2);
    };
    if let Err(e) = run(
        Path::new(urdf_path),
        Path::new(srdf_path),
        out,
        &round,
        &boxes,
        pieces,
        axes,
    ) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run(
    urdf_path: &Path,
    srdf_path: &Path,
    out: &str,
    round: &HashSet<String>,
    boxes: &HashSet<String>,
    most: usize,
    axes: CutAxes,
) -> Result<(), String> {
    let text = std::fs::read_to_string(urdf_path).map_err(|e| e.to_string())?;
    let mut model = urdf_rs::read_from_string(&text).map_err(|e| e.to_string())?;
    let meshes = MeshDir(urdf_path.parent().map(Path::to_path_buf));
    for link in &mut model.links {
        link.visual.clear();
        link.inertial = Default::default();
        let mut collision = Vec::new();
        for c in &link.collision {
            let urdf_rs::Geometry::Mesh { filename, scale } = &c.geometry else {
                collision.push(c.clone());
                continue;
            };
            let path = resolve_mesh(filename, &meshes).map_err(|e| e.to_string())?;
            let scale = scale.as_ref().map(|s| **s).unwrap_or([1.0; 3]);
            let raw = read_stl_points(&path, scale).map_err(|e| e.to_string())?;
            let hull = parry3d::shape::ConvexPolyhedron::from_convex_hull(&raw)
                .ok_or_else(|| format!("{}: no hull", path.display()))?;
            let origin = pose(*c.origin.xyz, *c.origin.rpy);
            let kinds = if round.contains(&link.name) {
                Kinds::Round
            } else if boxes.contains(&link.name) {
                Kinds::Boxes
            } else {
                Kinds::Any
            };
            let pieces = fit_hull(&hull, most, kinds, axes);
            let points: Vec<Point3<f64>> =
                hull.points().iter().map(|p| origin * p.cast()).collect();
            let (lo, hi) = bounds(points.iter().copied());
            eprintln!(
                "{:36} lo ({:+.3} {:+.3} {:+.3}) hi ({:+.3} {:+.3} {:+.3}): {} (reaching {:.1} mm beyond the hull)",
                link.name,
                lo.x,
                lo.y,
                lo.z,
                hi.x,
                hi.y,
                hi.z,
                pieces
                    .iter()
                    .map(|f| kind(&f.primitive))
                    .collect::<Vec<_>>()
                    .join(" + "),
                1000.0 * reach_beyond(&pieces, &hull)
            );
            for f in pieces {
                collision.push(element(&origin, &f));
            }
        }
        link.collision = collision;
    }
    let urdf = urdf_rs::write_to_string(&model).map_err(|e| e.to_string())?;
    let header = format!(
        "<!-- {}: kinematics of the robot's public description; each collision mesh replaced by one to\n     three boxes, cylinders or capsules enclosing its convex hull (examples/describe_robot.rs). -->\n",
        model.name
    );
    let urdf = match urdf.split_once("?>") {
        Some((decl, rest)) => format!("{decl}?>\n{header}{}", rest.trim_start()),
        None => format!("{header}{urdf}"),
    };
    std::fs::write(format!("{out}.urdf"), urdf).map_err(|e| e.to_string())?;
    let names: HashSet<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
    let srdf = std::fs::read_to_string(srdf_path).map_err(|e| e.to_string())?;
    let doc = roxmltree::Document::parse(&srdf).map_err(|e| e.to_string())?;
    let mut pairs = Vec::new();
    for n in doc
        .descendants()
        .filter(|n| n.has_tag_name("disable_collisions"))
    {
        let (Some(a), Some(b)) = (n.attribute("link1"), n.attribute("link2")) else {
            continue;
        };
        if names.contains(a) && names.contains(b) {
            pairs.push(format!(
                "  <disable_collisions link1=\"{a}\" link2=\"{b}\"/>\n"
            ));
        }
    }
    let srdf = format!(
        "<?xml version=\"1.0\"?>\n<!-- {}: the self-collision pairs its public SRDF disables. -->\n<robot name=\"{}\">\n{}</robot>\n",
        model.name,
        model.name,
        pairs.concat()
    );
    std::fs::write(format!("{out}.srdf"), srdf).map_err(|e| e.to_string())?;
    eprintln!(
        "wrote {out}.urdf and {out}.srdf ({} disabled pairs)",
        pairs.len()
    );
    Ok(())
}

/// To the micrometre (the description's precision).
fn round(v: f64) -> f64 {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// Up to the next micrometre (plus the hull's float slack).
fn round_up(v: f64) -> f64 {
    ((v + 1e-7) * 1e6).ceil() / 1e6
}

/// A URDF collision element for a fitted piece.
fn element(origin: &Isometry3<f64>, f: &Fit) -> urdf_rs::Collision {
    let placed: Isometry3<f64> = origin * f.pose;
    let (r, p, y) = placed.rotation.euler_angles();
    let t = placed.translation.vector;
    urdf_rs::Collision {
        name: None,
        origin: urdf_rs::Pose {
            xyz: urdf_rs::Vec3([t.x, t.y, t.z].map(round)),
            rpy: urdf_rs::Vec3([r, p, y].map(round)),
        },
        // Sizes rounded up, so that the primitive still encloses the hull.
        geometry: match f.primitive {
            Primitive::Box { half } => urdf_rs::Geometry::Box {
                size: urdf_rs::Vec3([half.x, half.y, half.z].map(|h| round_up(2.0 * h))),
            },
            Primitive::Cylinder { radius, length } => urdf_rs::Geometry::Cylinder {
                radius: round_up(radius),
                length: round_up(length),
            },
            Primitive::Capsule { radius, length } => urdf_rs::Geometry::Capsule {
                radius: round_up(radius),
                length: round_up(length),
            },
        },
    }
}

fn kind(p: &Primitive) -> &'static str {
    match p {
        Primitive::Box { .. } => "box",
        Primitive::Cylinder { .. } => "cylinder",
        Primitive::Capsule { .. } => "capsule",
    }
}

fn bounds(points: impl Iterator<Item = Point3<f64>>) -> (Point3<f64>, Point3<f64>) {
    let mut lo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut hi = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    (lo, hi)
}
