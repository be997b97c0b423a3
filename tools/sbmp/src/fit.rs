//! Fitting primitives (boxes, cylinders, capsules) around a convex hull: how the
//! project's robot models approximate each collision mesh with shapes parry tests fast.
//!
//! Candidates are boxes in the link frame and in the principal-axes frame, and
//! cylinders and capsules along each of those six axes (their cross-section the
//! smallest enclosing circle of the projected points). Every candidate encloses every
//! point. [`fit_hull`] cuts a hull into a few slabs and keeps, per slab, the candidate
//! that reaches least far beyond it.

use nalgebra::{
    Isometry3, Matrix3, Point2, Point3, Rotation3, Translation3, UnitQuaternion, Vector3,
};
use parry3d::{query::PointQuery, shape::ConvexPolyhedron};

/// A fitted primitive; cylinders and capsules run along the z axis of their pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// A box of these half extents.
    Box {
        /// Half extents along x, y, z.
        half: Vector3<f64>,
    },
    /// A cylinder.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// A capsule: a cylinder of this length with hemispherical caps.
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the cylinder part along z.
        length: f64,
    },
}

impl Primitive {
    /// The enclosed volume.
    pub fn volume(&self) -> f64 {
        use std::f64::consts::PI;
        match *self {
            Primitive::Box { half } => 8.0 * half.x * half.y * half.z,
            Primitive::Cylinder { radius, length } => PI * radius * radius * length,
            Primitive::Capsule { radius, length } => {
                PI * radius * radius * length + 4.0 / 3.0 * PI * radius.powi(3)
            }
        }
    }
}

/// Which candidates a fit may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kinds {
    /// Boxes, cylinders and capsules.
    Any,
    /// Cylinders and capsules (links whose ends turn about a joint, where a box's
    /// corners sweep far beyond the mesh).
    Round,
    /// Boxes only (box-like links next to others, where a round shape bulges).
    Boxes,
}

/// A primitive and its pose in the frame of the fitted points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// The shape.
    pub primitive: Primitive,
    /// Points frame → primitive frame.
    pub pose: Isometry3<f64>,
}

/// Where [`fit_hull`] may cut: these fractions of the hull's length.
const CUTS: usize = 16;

/// Which axes [`fit_hull`] cuts across.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CutAxes {
    /// The hull's principal axis (of largest spread) only.
    Principal,
    /// Its three principal axes and the three axes of its frame, keeping the best
    /// (for bulky links, such as a torso wide at the shoulders, whose principal axis
    /// is not the one along which their width changes).
    Any,
}

/// The pieces fitting a convex hull: the hull is cut into 1 to `max_pieces` slabs
/// across an axis of `axes` (cuts at sixteenths of its length, every combination
/// tried) and each slab (the hull clipped to it) gets its best candidate by
/// [`fit_tight`] (of the `kinds` allowed). The cutting kept is the one of least total
/// volume, each extra piece having to gain at least 2%.
pub fn fit_hull(
    hull: &ConvexPolyhedron,
    max_pieces: usize,
    kinds: Kinds,
    axes: CutAxes,
) -> Vec<Fit> {
    let points: Vec<Point3<f64>> = hull.points().iter().map(|p| p.cast()).collect();
    let principal = principal_axes(&points);
    let column = |k: usize| principal.matrix().column(k).into_owned();
    let candidates: Vec<Vector3<f64>> = match axes {
        CutAxes::Principal => vec![column(2)],
        CutAxes::Any => vec![
            column(2),
            column(1),
            column(0),
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
        ],
    };
    candidates
        .iter()
        .map(|axis| fit_across(hull, &points, axis, max_pieces, kinds))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("at least one axis")
        .1
}

/// [`fit_hull`]'s best cutting across `axis`, with its score (total volume, raised 2%
/// per cut).
fn fit_across(
    hull: &ConvexPolyhedron,
    points: &[Point3<f64>],
    axis: &Vector3<f64>,
    max_pieces: usize,
    kinds: Kinds,
) -> (f64, Vec<Fit>) {
    let along: Vec<f64> = points.iter().map(|p| p.coords.dot(axis)).collect();
    let (t0, t1) = along
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t), b.max(t))
        });
    let at = |c: usize| t0 + (t1 - t0) * c as f64 / CUTS as f64;
    // The best fit of every slab between two cut positions, computed once.
    let mut slab_fits = std::collections::HashMap::new();
    let mut slab = |a: usize, b: usize| -> (Fit, f64) {
        *slab_fits
            .entry((a, b))
            .or_insert_with(|| fit_tight(&clip(hull, points, &along, at(a), at(b)), kinds))
    };
    let mut best: Option<(f64, Vec<Fit>)> = None;
    for cuts in cut_sets(max_pieces.max(1) - 1) {
        let bounds: Vec<usize> = std::iter::once(0)
            .chain(cuts.iter().copied())
            .chain(std::iter::once(CUTS))
            .collect();
        let mut pieces = Vec::with_capacity(bounds.len() - 1);
        let mut volume = 0.0f64;
        for w in bounds.windows(2) {
            let (f, _) = slab(w[0], w[1]);
            volume += f.primitive.volume();
            pieces.push(f);
        }
        let score = volume * (1.0 + 0.02 * cuts.len() as f64);
        if best.as_ref().is_none_or(|(b, _)| score < *b) {
            best = Some((score, pieces));
        }
    }
    best.expect("at least the uncut hull")
}

/// Every increasing list of at most `most` cut positions in 1..CUTS.
fn cut_sets(most: usize) -> Vec<Vec<usize>> {
    let mut sets = vec![Vec::new()];
    let mut frontier = vec![Vec::new()];
    for _ in 0..most {
        let mut next = Vec::new();
        for set in &frontier {
            let from = set.last().map_or(1, |&c| c + 1);
            for c in from..CUTS {
                let mut s: Vec<usize> = set.clone();
                s.push(c);
                next.push(s);
            }
        }
        sets.extend(next.iter().cloned());
        frontier = next;
    }
    sets
}

/// The vertices of the hull clipped to the slab a ≤ p·axis ≤ b: the hull's vertices in
/// the slab and the points where its edges cross the slab's planes.
fn clip(
    hull: &ConvexPolyhedron,
    points: &[Point3<f64>],
    along: &[f64],
    a: f64,
    b: f64,
) -> Vec<Point3<f64>> {
    let eps = 1e-12;
    let mut out: Vec<Point3<f64>> = points
        .iter()
        .zip(along)
        .filter(|(_, &t)| t >= a - eps && t <= b + eps)
        .map(|(p, _)| *p)
        .collect();
    for e in hull.edges() {
        let (i, j) = (e.vertices.x as usize, e.vertices.y as usize);
        for plane in [a, b] {
            let (ti, tj) = (along[i], along[j]);
            if (ti - plane) * (tj - plane) < 0.0 {
                let f = (plane - ti) / (tj - ti);
                out.push(points[i] + (points[j] - points[i]) * f);
            }
        }
    }
    out
}

/// How far (metres) the farthest of `pieces` reaches beyond `hull`.
pub fn reach_beyond(pieces: &[Fit], hull: &ConvexPolyhedron) -> f64 {
    pieces
        .iter()
        .flat_map(surface)
        .map(|p| hull.distance_to_local_point(&p.cast::<f32>(), true) as f64)
        .fold(0.0, f64::max)
}

/// The candidate of [`fit`]'s family whose surface reaches least far beyond the hull
/// of `points`, and that overreach (the largest distance from the candidate's surface
/// to the hull, in the points' units), among the `kinds` allowed.
pub fn fit_tight(points: &[Point3<f64>], kinds: Kinds) -> (Fit, f64) {
    let hull_points: Vec<Point3<f32>> = points.iter().map(|p| p.cast()).collect();
    let hull = ConvexPolyhedron::from_convex_hull(&hull_points);
    let overreach = |f: &Fit| -> f64 {
        match &hull {
            Some(hull) => reach_beyond(std::slice::from_ref(f), hull),
            None => f.primitive.volume(),
        }
    };
    candidates(points)
        .into_iter()
        .filter(|f| match kinds {
            Kinds::Any => true,
            Kinds::Round => !matches!(f.primitive, Primitive::Box { .. }),
            Kinds::Boxes => matches!(f.primitive, Primitive::Box { .. }),
        })
        .map(|f| {
            let o = overreach(&f);
            (f, o)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("at least one candidate")
}

/// Points on the candidate's surface where its distance to an enclosed convex set
/// peaks: a box's corners, rings on a cylinder's rims and a capsule's caps.
fn surface(f: &Fit) -> Vec<Point3<f64>> {
    let ring = |r: f64, z: f64| -> Vec<Point3<f64>> {
        (0..32)
            .map(|k| {
                let a = k as f64 / 32.0 * std::f64::consts::TAU;
                Point3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    let local: Vec<Point3<f64>> = match f.primitive {
        Primitive::Box { half } => (0..8)
            .map(|c| {
                Point3::new(
                    if c & 1 == 0 { -half.x } else { half.x },
                    if c & 2 == 0 { -half.y } else { half.y },
                    if c & 4 == 0 { -half.z } else { half.z },
                )
            })
            .collect(),
        Primitive::Cylinder { radius, length } => {
            [ring(radius, -length / 2.0), ring(radius, length / 2.0)].concat()
        }
        Primitive::Capsule { radius, length } => {
            let mut pts = Vec::new();
            for step in 0..=4 {
                let phi = step as f64 / 4.0 * std::f64::consts::FRAC_PI_2;
                let (r, h) = (radius * phi.cos(), radius * phi.sin());
                pts.extend(ring(r, length / 2.0 + h));
                pts.extend(ring(r, -length / 2.0 - h));
            }
            pts
        }
    };
    local.iter().map(|p| f.pose * p).collect()
}

/// The smallest-volume candidate enclosing `points` (at least one point).
pub fn fit(points: &[Point3<f64>]) -> Fit {
    candidates(points)
        .into_iter()
        .min_by(|a, b| a.primitive.volume().total_cmp(&b.primitive.volume()))
        .expect("at least one candidate")
}

/// Boxes in the points' frame and their principal-axes frame, cylinders and capsules
/// along each of those six axes; each encloses every point.
fn candidates(points: &[Point3<f64>]) -> Vec<Fit> {
    let frames = [Rotation3::identity(), principal_axes(points)];
    let mut all = Vec::with_capacity(14);
    for frame in frames {
        all.push(fit_box(points, frame));
        for axis in 0..3 {
            // A frame whose z axis is the frame's `axis`-th column.
            let z = frame.matrix().column(axis).into_owned();
            let (cylinder, capsule) = fit_round(points, axis_frame(z));
            all.push(cylinder);
            all.push(capsule);
        }
    }
    all
}

/// The principal axes of `points`, the one of largest spread as the third column.
fn principal_axes(points: &[Point3<f64>]) -> Rotation3<f64> {
    let n = points.len() as f64;
    let mean = points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / n;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p.coords - mean;
        cov += d * d.transpose();
    }
    let eig = (cov / n).symmetric_eigen();
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let mut m = Matrix3::from_columns(&order.map(|i| eig.eigenvectors.column(i).into_owned()));
    if m.determinant() < 0.0 {
        m.column_mut(2).neg_mut();
    }
    Rotation3::from_matrix_eps(&m, 1e-9, 100, Rotation3::identity())
}

/// A rotation whose third column is `z`.
fn axis_frame(z: Vector3<f64>) -> Rotation3<f64> {
    let z = z.normalize();
    let helper = if z.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let x = helper.cross(&z).normalize();
    let y = z.cross(&x);
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]))
}

fn fit_box(points: &[Point3<f64>], frame: Rotation3<f64>) -> Fit {
    let inv = frame.inverse();
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in points {
        let l = inv * p.coords;
        lo = lo.inf(&l);
        hi = hi.sup(&l);
    }
    let centre = frame * ((lo + hi) / 2.0);
    Fit {
        primitive: Primitive::Box {
            half: (hi - lo) / 2.0,
        },
        pose: Isometry3::from_parts(
            Translation3::from(centre),
            UnitQuaternion::from_rotation_matrix(&frame),
        ),
    }
}

/// The cylinder and the capsule along `frame`'s z axis.
fn fit_round(points: &[Point3<f64>], frame: Rotation3<f64>) -> (Fit, Fit) {
    let inv = frame.inverse();
    let local: Vec<Vector3<f64>> = points.iter().map(|p| inv * p.coords).collect();
    let flat: Vec<Point2<f64>> = local.iter().map(|l| Point2::new(l.x, l.y)).collect();
    let (centre, radius) = enclosing_circle(&flat);
    let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut s0, mut s1) = (f64::INFINITY, f64::NEG_INFINITY);
    for l in &local {
        let rho2 = (l.x - centre.x).powi(2) + (l.y - centre.y).powi(2);
        let cap = (radius * radius - rho2).max(0.0).sqrt();
        t0 = t0.min(l.z);
        t1 = t1.max(l.z);
        s0 = s0.min(l.z + cap);
        s1 = s1.max(l.z - cap);
    }
    let pose_at = |z: f64| {
        Isometry3::from_parts(
            Translation3::from(frame * Vector3::new(centre.x, centre.y, z)),
            UnitQuaternion::from_rotation_matrix(&frame),
        )
    };
    let cylinder = Fit {
        primitive: Primitive::Cylinder {
            radius,
            length: t1 - t0,
        },
        pose: pose_at((t0 + t1) / 2.0),
    };
    // When every point's cap overlaps, a sphere of the radius at the middle encloses
    // them all (length 0).
    let (s0, s1) = if s0 > s1 {
        let m = (s0 + s1) / 2.0;
        (m, m)
    } else {
        (s0, s1)
    };
    let capsule = Fit {
        primitive: Primitive::Capsule {
            radius,
            length: s1 - s0,
        },
        pose: pose_at((s0 + s1) / 2.0),
    };
    (cylinder, capsule)
}

/// The smallest circle enclosing `points` (Welzl's incremental algorithm over the
/// points in their given order, which is deterministic), grown by a relative 1e-9.
pub fn enclosing_circle(points: &[Point2<f64>]) -> (Point2<f64>, f64) {
    let inside =
        |c: Point2<f64>, r: f64, p: &Point2<f64>| (p - c).norm() <= r * (1.0 + 1e-9) + 1e-12;
    let mut c = points[0];
    let mut r = 0.0;
    for i in 1..points.len() {
        if inside(c, r, &points[i]) {
            continue;
        }
        c = points[i];
        r = 0.0;
        for j in 0..i {
            if inside(c, r, &points[j]) {
                continue;
            }
            c = nalgebra::center(&points[i], &points[j]);
            r = (points[i] - c).norm();
            for k in 0..j {
                if inside(c, r, &points[k]) {
                    continue;
                }
                (c, r) = circumcircle(points[i], points[j], points[k]);
            }
        }
    }
    (c, r * (1.0 + 1e-9))
}

fn circumcircle(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> (Point2<f64>, f64) {
    let d = 2.0 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
    if d.abs() < 1e-15 {
        // Collinear: the circle on the farthest pair.
        let pairs = [(a, b), (a, c), (b, c)];
        let (p, q) = pairs
            .into_iter()
            .max_by(|x, y| (x.0 - x.1).norm().total_cmp(&(y.0 - y.1).norm()))
            .expect("three pairs");
        let m = nalgebra::center(&p, &q);
        return (m, (p - m).norm());
    }
    let (a2, b2, c2) = (
        a.coords.norm_squared(),
        b.coords.norm_squared(),
        c.coords.norm_squared(),
    );
    let ux = (a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d;
    let uy = (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d;
    let centre = Point2::new(ux, uy);
    (centre, (a - centre).norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contains(f: &Fit, p: &Point3<f64>) -> bool {
        let l = f.pose.inverse_transform_point(p);
        let eps = 1e-9;
        match f.primitive {
            Primitive::Box { half } => {
                l.x.abs() <= half.x + eps && l.y.abs() <= half.y + eps && l.z.abs() <= half.z + eps
            }
            Primitive::Cylinder { radius, length } => {
                (l.x * l.x + l.y * l.y).sqrt() <= radius + eps && l.z.abs() <= length / 2.0 + eps
            }
            Primitive::Capsule { radius, length } => {
                let z = l.z.clamp(-length / 2.0, length / 2.0);
                (l.coords - Vector3::new(0.0, 0.0, z)).norm() <= radius + eps
            }
        }
    }

    #[test]
    fn a_box_of_points_is_fitted_by_that_box() {
        let mut pts = Vec::new();
        for x in [-0.1, 0.3] {
            for y in [-0.05, 0.05] {
                for z in [0.0, 0.02] {
                    pts.push(Point3::new(x, y, z));
                }
            }
        }
        let f = fit(&pts);
        let Primitive::Box { half } = f.primitive else {
            panic!("{f:?}")
        };
        assert!((half.x * half.y * half.z * 8.0 - 0.4 * 0.1 * 0.02).abs() < 1e-9);
        assert!(pts.iter().all(|p| contains(&f, p)));
    }

    #[test]
    fn a_rod_of_points_is_fitted_by_a_round_shape_that_encloses_them() {
        let mut pts = Vec::new();
        for k in 0..32 {
            let a = k as f64 / 32.0 * std::f64::consts::TAU;
            for z in [-0.2, 0.25] {
                pts.push(Point3::new(0.03 * a.cos() + 0.01, 0.03 * a.sin(), z));
            }
        }
        let f = fit(&pts);
        assert!(matches!(f.primitive, Primitive::Cylinder { .. }), "{f:?}");
        assert!(pts.iter().all(|p| contains(&f, p)));
        assert!(f.primitive.volume() < std::f64::consts::PI * 0.03f64.powi(2) * 0.45 * 1.01);
    }

    #[test]
    fn the_enclosing_circle_of_a_triangle_is_tight() {
        let pts = [
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(1.0, 0.1),
        ];
        let (c, r) = enclosing_circle(&pts);
        assert!((c - Point2::new(1.0, 0.0)).norm() < 1e-9 && (r - 1.0).abs() < 1e-6);
    }
}
