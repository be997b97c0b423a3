//! A collision piece as the exact tests use it, and what makes repeated tests of the
//! same pair cheap.
//!
//! GJK asks each shape for its support point (its farthest point along a direction) a
//! few times per query. A mesh hull of a thousand vertices answers by scanning them
//! all; [`Climbing`] walks the hull's edges instead, from where the pair's last answer
//! was, and on a convex polytope ends at the same farthest vertex after a few steps. A
//! planner tests the same pairs in nearby configurations over and over, so each pair
//! also keeps the direction that last separated it ([`LastSeparation`]): when the pieces are
//! still apart along it, two support points settle the test without GJK.

use std::cell::Cell;

use nalgebra::{Isometry3, Point3, Unit, Vector3};
use parry3d::{
    query::{
        self, details,
        gjk::{CSOPoint, GJKResult, VoronoiSimplex},
        ClosestPoints,
    },
    shape::{ConvexPolyhedron, Shape, SharedShape, SupportMap},
};

/// Hulls with more vertices than this are climbed; smaller ones are scanned.
const CLIMB_ABOVE: usize = 24;

/// A convex polytope's vertices with their edge graph, for support points found by
/// hill climbing.
pub struct Climbing {
    points: Vec<Point3<f32>>,
    /// The neighbours of vertex `v` are `neighbours[offsets[v]..offsets[v + 1]]`.
    offsets: Vec<u32>,
    neighbours: Vec<u32>,
}

impl Climbing {
    /// The climbing form of `hull`, with every edge of its triangulated faces (the
    /// diagonals of flat faces included: more edges only shorten climbs). Points on no
    /// edge are not vertices of the hull and are left out.
    pub fn new(hull: &ConvexPolyhedron) -> Self {
        let mut adjacent = vec![Vec::new(); hull.points().len()];
        for e in hull.edges() {
            let (a, b) = (e.vertices.x as usize, e.vertices.y as usize);
            adjacent[a].push(b);
            adjacent[b].push(a);
        }
        let mut index = vec![u32::MAX; adjacent.len()];
        let mut points = Vec::new();
        for (v, list) in adjacent.iter().enumerate() {
            if !list.is_empty() {
                index[v] = points.len() as u32;
                points.push(hull.points()[v]);
            }
        }
        let mut offsets = vec![0];
        let mut neighbours = Vec::new();
        for list in adjacent.iter().filter(|l| !l.is_empty()) {
            let mut list: Vec<u32> = list.iter().map(|&n| index[n]).collect();
            list.sort_unstable();
            list.dedup();
            neighbours.extend(list);
            offsets.push(neighbours.len() as u32);
        }
        Climbing {
            points,
            offsets,
            neighbours,
        }
    }

    /// The vertex farthest along `dir`, climbing from vertex `from`.
    fn climb(&self, from: u32, dir: &Vector3<f32>) -> u32 {
        let mut v = from as usize % self.points.len();
        let mut best = self.points[v].coords.dot(dir);
        loop {
            let mut next = v;
            for &n in &self.neighbours[self.offsets[v] as usize..self.offsets[v + 1] as usize] {
                let d = self.points[n as usize].coords.dot(dir);
                if d > best {
                    best = d;
                    next = n as usize;
                }
            }
            if next == v {
                return v as u32;
            }
            v = next;
        }
    }
}

/// A piece's support map during one test: a hull climbed from a remembered vertex, or
/// the shape's own.
enum Support<'a> {
    Climb(&'a Climbing, Cell<u32>),
    Plain(&'a dyn SupportMap),
}

impl Support<'_> {
    /// Where the last climb ended (0 for a shape that is not climbed).
    fn at(&self) -> u32 {
        match self {
            Support::Climb(_, at) => at.get(),
            Support::Plain(_) => 0,
        }
    }
}

impl SupportMap for Support<'_> {
    fn local_support_point(&self, dir: &Vector3<f32>) -> Point3<f32> {
        match self {
            Support::Climb(hull, at) => {
                let v = hull.climb(at.get(), dir);
                at.set(v);
                hull.points[v as usize]
            }
            Support::Plain(s) => s.local_support_point(dir),
        }
    }
}

/// What a pair's last test learned, for its next one: the direction (in the first
/// piece's frame) that separated the pieces, and where each hull's climb ended.
#[derive(Clone, Default)]
pub struct LastSeparation {
    dir: Option<Unit<Vector3<f32>>>,
    at: [u32; 2],
}

/// A collision piece: its parry shape, and for a large mesh hull the climbing form the
/// exact tests use instead of the shape's own support map.
#[derive(Clone)]
pub struct Piece {
    /// The shape, in its own frame.
    pub shape: SharedShape,
    climbing: Option<std::sync::Arc<Climbing>>,
}

impl Piece {
    /// The piece of `shape`.
    pub fn new(shape: SharedShape) -> Self {
        let climbing = shape
            .as_convex_polyhedron()
            .filter(|h| h.points().len() > CLIMB_ABOVE)
            .map(|h| std::sync::Arc::new(Climbing::new(h)));
        Piece { shape, climbing }
    }

    fn support(&self, at: u32) -> Option<Support<'_>> {
        match &self.climbing {
            Some(c) => Some(Support::Climb(c, Cell::new(at))),
            None => self.shape.as_support_map().map(Support::Plain),
        }
    }

    /// The parry shape.
    pub fn shape(&self) -> &dyn Shape {
        &*self.shape
    }
}

/// Whether pieces `a` and `b`, placed at `pa` and `pb`, come closer than `near` metres
/// (overlap when `near` is 0); a pair with a climbed hull starts from what `warm`
/// remembers of it and updates it. Shapes parry cannot test count as touching.
pub fn touch(
    pa: &Isometry3<f32>,
    a: &Piece,
    pb: &Isometry3<f32>,
    b: &Piece,
    near: f32,
    warm: &mut LastSeparation,
) -> bool {
    // Pairs of primitives go to parry's own tests, which know closed forms for many.
    let climbed = a.climbing.is_some() || b.climbing.is_some();
    let (true, Some(sa), Some(sb)) = (climbed, a.support(warm.at[0]), b.support(warm.at[1])) else {
        let (sa, sb) = (a.shape(), b.shape());
        return if near > 0.0 {
            match query::closest_points(pa, sa, pb, sb, near) {
                // GJK may stop short of `near` and still answer with points (in the
                // world frame here): trust their distance, not the variant.
                Ok(ClosestPoints::WithinMargin(p1, p2)) => (p1 - p2).norm() < near,
                Ok(ClosestPoints::Disjoint) => false,
                Ok(ClosestPoints::Intersecting) | Err(_) => true,
            }
        } else {
            query::intersection_test(pa, sa, pb, sb).unwrap_or(true)
        };
    };
    let pos12 = pa.inv_mul(pb);
    // Still apart along the last separating direction by more than `near`: then apart.
    let apart = warm.dir.is_some_and(|d| {
        CSOPoint::from_shapes(&pos12, &sa, &sb, &d)
            .point
            .coords
            .dot(&d)
            < -near
    });
    let hit = !apart && {
        let mut simplex = VoronoiSimplex::new();
        if near > 0.0 {
            // GJK stops as soon as the pieces are proven farther apart than `near`.
            match details::closest_points_support_map_support_map_with_params(
                &pos12,
                &sa,
                &sb,
                near,
                &mut simplex,
                warm.dir.map(|d| *d),
            ) {
                GJKResult::NoIntersection(d) => {
                    warm.dir = Some(d);
                    false
                }
                // GJK also stops here when it cannot improve its bound, whatever the
                // distance: both points are in the first piece's frame.
                GJKResult::ClosestPoints(p1, p2, d) => {
                    let close = (p1 - p2).norm() < near;
                    if !close {
                        warm.dir = Some(d);
                    }
                    close
                }
                GJKResult::Intersection | GJKResult::Proximity(_) => true,
            }
        } else {
            let (hit, d) = details::intersection_test_support_map_support_map_with_params(
                &pos12,
                &sa,
                &sb,
                &mut simplex,
                warm.dir,
            );
            if !hit {
                warm.dir = Some(d);
            }
            hit
        }
    };
    warm.at = [sa.at(), sb.at()];
    hit
}

/// How deep pieces `a` and `b`, placed at `pa` and `pb`, overlap (metres; 0 when they
/// do not; infinite when parry cannot tell).
pub fn depth(pa: &Isometry3<f32>, a: &Piece, pb: &Isometry3<f32>, b: &Piece) -> f32 {
    let climbed = a.climbing.is_some() || b.climbing.is_some();
    let contact = match (climbed, a.support(0), b.support(0)) {
        (true, Some(sa), Some(sb)) => Ok(details::contact_support_map_support_map(
            &pa.inv_mul(pb),
            &sa,
            &sb,
            0.0,
        )),
        _ => query::contact(pa, a.shape(), pb, b.shape(), 0.0),
    };
    match contact {
        Ok(Some(c)) => (-c.dist).max(0.0),
        Ok(None) => 0.0,
        Err(_) => f32::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use opof_sdk::rand::{rngs::SmallRng, Rng, SeedableRng};

    use super::*;

    fn random_hull(n: usize, rng: &mut SmallRng) -> ConvexPolyhedron {
        // Points in a squashed ball, so the hull has hundreds of vertices and flat-ish
        // regions.
        let points: Vec<_> = (0..n)
            .map(|_| {
                let v = Vector3::new(
                    rng.gen_range(-1.0..1.0f32),
                    rng.gen_range(-1.0..1.0f32),
                    rng.gen_range(-1.0..1.0f32),
                );
                Point3::from(v.normalize().component_mul(&Vector3::new(0.3, 0.1, 0.05)))
            })
            .collect();
        ConvexPolyhedron::from_convex_hull(&points).unwrap()
    }

    #[test]
    fn climbing_finds_the_farthest_vertex_as_a_scan_does() {
        let mut rng = SmallRng::seed_from_u64(3);
        let hull = random_hull(2000, &mut rng);
        assert!(hull.points().len() > 500, "{}", hull.points().len());
        let climbing = Climbing::new(&hull);
        let mut at = 0;
        for _ in 0..5000 {
            let dir = Vector3::new(
                rng.gen_range(-1.0..1.0f32),
                rng.gen_range(-1.0..1.0f32),
                rng.gen_range(-1.0..1.0f32),
            );
            let scanned = hull.local_support_point(&dir).coords.dot(&dir);
            at = climbing.climb(at, &dir);
            let climbed = climbing.points[at as usize].coords.dot(&dir);
            assert_eq!(climbed, scanned, "direction {dir:?}");
        }
    }

    #[test]
    fn warm_tests_on_climbed_hulls_answer_as_parry_does() {
        let mut rng = SmallRng::seed_from_u64(4);
        let a = Piece::new(SharedShape::new(random_hull(1000, &mut rng)));
        let b = Piece::new(SharedShape::cuboid(0.05, 0.2, 0.1));
        assert!(a.climbing.is_some() && b.climbing.is_none());
        let (mut warm_near, mut warm_touch) =
            (LastSeparation::default(), LastSeparation::default());
        let (mut x, mut angles) = (Vector3::zeros(), Vector3::zeros());
        let (mut near_misses, mut overlaps) = (0, 0);
        for step in 0..4000 {
            // A random walk of poses, as a planner's checks are, with a jump now and then.
            if step % 200 == 0 {
                x = Vector3::new(rng.gen_range(-0.5..0.5), rng.gen_range(-0.3..0.3), 0.0);
            }
            x += Vector3::new(rng.gen_range(-0.02..0.02), rng.gen_range(-0.02..0.02), 0.0);
            angles += Vector3::new(rng.gen_range(-0.1..0.1), rng.gen_range(-0.1..0.1), 0.0);
            let pa = Isometry3::new(x, angles);
            let pb = Isometry3::identity();
            let near = 0.01;
            let distance = query::distance(&pa, a.shape(), &pb, b.shape()).unwrap();
            // Away from the decision boundaries both ways agree (GJK in f32 on a hull
            // of a thousand vertices stops within a few tenths of a millimetre).
            if (distance - near).abs() > 5e-4 {
                let touching = touch(&pa, &a, &pb, &b, near, &mut warm_near);
                assert_eq!(touching, distance < near, "step {step}: {pa:?}");
            }
            if distance > 1e-4 {
                assert!(
                    !touch(&pa, &a, &pb, &b, 0.0, &mut warm_touch),
                    "step {step}"
                );
                assert_eq!(depth(&pa, &a, &pb, &b), 0.0);
            }
            if distance == 0.0 {
                assert!(touch(&pa, &a, &pb, &b, 0.0, &mut warm_touch), "step {step}");
                overlaps += 1;
            }
            near_misses += usize::from(distance > 0.0 && distance < near);
        }
        assert!(
            near_misses > 20 && overlaps > 100,
            "{near_misses} near misses, {overlaps} overlaps: the walk tests too little"
        );
    }
}
