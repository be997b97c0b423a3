//! The SVG of a problem: two orthographic views (top: x–y, side: x–z).

use std::fmt::Write;

use nalgebra::{Isometry3, Point3};
use parry3d::shape::Shape;

use super::{end_effector_traces, obstacle_color, palette, robot_shapes, Picture};

/// The outline points of a shape in its frame (box corners, rings on round shapes,
/// hull vertices).
fn outline(shape: &dyn Shape) -> Vec<Point3<f32>> {
    let ring = |r: f32, z0: f32, z1: f32, along_y: bool| -> Vec<Point3<f32>> {
        let mut pts = Vec::new();
        for k in 0..16 {
            let a = k as f32 / 16.0 * std::f32::consts::TAU;
            for z in [z0, z1] {
                pts.push(if along_y {
                    Point3::new(r * a.cos(), z, r * a.sin())
                } else {
                    Point3::new(r * a.cos(), r * a.sin(), z)
                });
            }
        }
        pts
    };
    if let Some(c) = shape.as_cuboid() {
        let h = c.half_extents;
        return (0..8)
            .map(|i| {
                Point3::new(
                    if i & 1 == 0 { -h.x } else { h.x },
                    if i & 2 == 0 { -h.y } else { h.y },
                    if i & 4 == 0 { -h.z } else { h.z },
                )
            })
            .collect();
    }
    if let Some(c) = shape.as_cylinder() {
        return ring(c.radius, -c.half_height, c.half_height, true);
    }
    // Rings in three planes bound a ball's outline in any axis view.
    let ball = |r: f32| -> Vec<Point3<f32>> {
        ring(r, 0.0, 0.0, false)
            .into_iter()
            .flat_map(|p| [p, Point3::new(p.z, p.x, p.y), Point3::new(p.y, p.z, p.x)])
            .collect()
    };
    if let Some(c) = shape.as_capsule() {
        return [c.segment.a, c.segment.b]
            .iter()
            .flat_map(|centre| ball(c.radius).into_iter().map(move |p| centre + p.coords))
            .collect();
    }
    if let Some(b) = shape.as_ball() {
        return ball(b.radius);
    }
    if let Some(h) = shape.as_convex_polyhedron() {
        return h.points().to_vec();
    }
    Vec::new()
}

/// The convex hull of 2-D points (Andrew's monotone chain), counter-clockwise.
fn hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut lower: Vec<[f64; 2]> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<[f64; 2]> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// One placed shape to draw.
struct Piece {
    points: Vec<Point3<f64>>,
    fill: String,
}

fn hex([r, g, b]: [f64; 3]) -> String {
    let byte = |c: f64| (c * 255.0).round() as u8;
    format!("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b))
}

fn placed(shape: &dyn Shape, pose: &Isometry3<f64>, fill: [f64; 3]) -> Piece {
    Piece {
        points: outline(shape)
            .iter()
            .map(|p| pose * p.cast::<f64>())
            .collect(),
        fill: hex(fill),
    }
}

/// The SVG of `picture`, headed by `title`.
pub fn scene_svg(title: &str, picture: &Picture<'_>) -> String {
    let mut pieces: Vec<Piece> = picture
        .obstacles
        .iter()
        .map(|o| placed(&*o.shape, &o.pose, obstacle_color(o)))
        .collect();
    for (q, fill) in [
        (picture.start, palette::START),
        (picture.goal, palette::GOAL),
    ] {
        for (shape, pose) in robot_shapes(picture.robot, q) {
            pieces.push(placed(shape, &pose, fill));
        }
    }
    let trace = end_effector_traces(picture.robot, picture.path);
    let trace_color = hex(palette::TRACE);
    let (w, h, pad) = (420.0, 420.0, 20.0);
    let views: [(&str, usize, usize); 2] = [("top (x, y)", 0, 1), ("side (x, z)", 0, 2)];
    let all = pieces.iter().flat_map(|p| p.points.iter());
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in all {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let span = (0..3).map(|a| hi[a] - lo[a]).fold(1e-6, f64::max);
    let scale = (w - 2.0 * pad) / span;
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif" font-size="12">"#,
        2.0 * w,
        h + 24.0
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(svg, r#"<text x="8" y="16">{title}</text>"#);
    for (v, (name, a, b)) in views.iter().enumerate() {
        let ox = v as f64 * w;
        let map = |p: &Point3<f64>| {
            [
                ox + pad + (p[*a] - lo[*a]) * scale,
                24.0 + h - pad - (p[*b] - lo[*b]) * scale,
            ]
        };
        let _ = writeln!(svg, r#"<text x="{}" y="{}">{name}</text>"#, ox + 8.0, 36.0);
        for piece in &pieces {
            let poly = hull(piece.points.iter().map(&map).collect());
            let pts: Vec<String> = poly
                .iter()
                .map(|p| format!("{:.1},{:.1}", p[0], p[1]))
                .collect();
            let _ = writeln!(
                svg,
                r##"<polygon points="{}" fill="{}" fill-opacity="0.55" stroke="#444" stroke-width="0.5"/>"##,
                pts.join(" "),
                piece.fill
            );
        }
        for line in &trace {
            let pts: Vec<String> = line
                .iter()
                .map(|p| {
                    let m = map(p);
                    format!("{:.1},{:.1}", m[0], m[1])
                })
                .collect();
            let _ = writeln!(
                svg,
                r##"<polyline points="{}" fill="none" stroke="{trace_color}" stroke-width="1.5"/>"##,
                pts.join(" ")
            );
        }
    }
    svg.push_str("</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_of_a_square_and_its_centre_is_the_square() {
        let h = hull(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.5],
        ]);
        assert_eq!(h.len(), 4);
    }
}
