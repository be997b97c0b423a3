//! State validity (`docs/original/sbmp.md` §6): joint limits, then robot–environment and
//! robot self collisions with parry3d.
//!
//! Only pairs whose answer can change are tested: robot links that never move are not
//! tested against the scene, and links rigidly attached to each other (no planning
//! joint between them) are not tested against each other. Each test is culled first by
//! the link shape's bounding sphere (against the obstacle's AABB or the other link's
//! sphere), so exact tests are rare. Shapes collide when they overlap, or, as the
//! original's PyBullet counted contacts, when they come closer than Bullet's contact
//! threshold ([`Contacts`]). Exact tests of mesh hulls find support points by climbing
//! the hull's edges and start from what the pair's last test learned (`piece`), so a
//! robot of thousand-vertex hulls checks about as fast as one of primitives.

mod piece;

use std::sync::Arc;

use nalgebra::{Isometry3, Point3};
use parry3d::{
    bounding_volume::{Aabb, BoundingVolume},
    query::{self, PointQuery},
};

use self::piece::{depth, touch, LastSeparation, Piece};
use crate::{env::Obstacle, robot::Robot};

/// A state-validity test, as the planners use it.
pub trait Validity {
    /// Whether configuration `q` is valid.
    fn valid(&mut self, q: &[f64]) -> bool;
}

impl<F: FnMut(&[f64]) -> bool> Validity for F {
    fn valid(&mut self, q: &[f64]) -> bool {
        self(q)
    }
}

impl Validity for Checker {
    fn valid(&mut self, q: &[f64]) -> bool {
        Checker::valid(self, q)
    }
}

/// A robot collision shape in the check's tables.
#[derive(Clone)]
struct Part {
    link: usize,
    piece: Piece,
    origin: Isometry3<f32>,
    /// The shape's box in its own frame; placed, it bounds the shape as Bullet's boxes
    /// do (`Checker::boxes`).
    local_box: Aabb,
    /// The bounding sphere, in the link frame.
    centre: Point3<f32>,
    radius: f32,
    moves: bool,
    /// Bullet's contact threshold of the shape's link, a body ([`Contacts::Bullet`]);
    /// 0 otherwise.
    threshold: f32,
}

/// When two shapes count as colliding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Contacts {
    /// When they overlap; two robot links when they overlap by more than `allowance`
    /// metres ([`SELF_ALLOWANCE`] for the project's primitive models, which reach
    /// beyond the meshes they enclose).
    Exact {
        /// The self-collision allowance.
        allowance: f64,
    },
    /// As PyBullet reported contacts to the original: two pieces whose world boxes
    /// (each piece's own box placed and bounded again, as Bullet bounds a convex
    /// piece, grown by [`BULLET_MARGIN`]) overlap and which are closer than
    /// [`BULLET_CONTACT_FACTOR`] × the smaller bounding radius of their bodies (a
    /// link's shapes in its centre-of-mass frame, an object's pieces in its frame; the
    /// radius is the distance from the frame's origin to the centre of the body's box
    /// plus the box's half-diagonal: Bullet's contact breaking threshold) plus both
    /// pieces' margins, so a UR5 forearm counts as touching the cage up to about 8 mm
    /// away and a finger tip the cube 3 mm.
    Bullet,
}

impl Default for Contacts {
    /// Overlaps, robot links by more than [`SELF_ALLOWANCE`]: the rule for the project's
    /// own primitive models.
    fn default() -> Self {
        Contacts::Exact {
            allowance: SELF_ALLOWANCE,
        }
    }
}

/// Bullet's default contact breaking threshold factor (`gContactBreakingThreshold`).
pub const BULLET_CONTACT_FACTOR: f64 = 0.02;

/// The collision margin PyBullet gives every convex mesh piece (metres): Bullet's
/// boxes and distances are those of the pieces grown by it. Measured: with it our
/// checker and PyBullet agree on 1199 of 1200 perturbed Cage states (with the pieces'
/// tight boxes 1197; with tight boxes and no margin 1166).
pub const BULLET_MARGIN: f64 = 0.001;

impl Contacts {
    /// The contact threshold of a body whose shapes fill `extent` in its frame.
    fn threshold(self, extent: &Aabb) -> f32 {
        match self {
            Contacts::Exact { .. } => 0.0,
            Contacts::Bullet => {
                let disc = extent.center().coords.norm() + extent.half_extents().norm();
                BULLET_CONTACT_FACTOR as f32 * disc
            }
        }
    }

    /// What two pieces' margins add to their contact threshold.
    fn margins(self) -> f32 {
        match self {
            Contacts::Exact { .. } => 0.0,
            Contacts::Bullet => 2.0 * BULLET_MARGIN as f32,
        }
    }

    fn allowance(self) -> f32 {
        match self {
            Contacts::Exact { allowance } => allowance as f32,
            Contacts::Bullet => 0.0,
        }
    }
}

/// The scene-independent part of a checker: the robot's shapes and its self pairs.
pub struct RobotShapes {
    robot: Arc<Robot>,
    parts: Vec<Part>,
    self_pairs: Vec<(u16, u16)>,
    contacts: Contacts,
    always: Vec<(String, String)>,
}

/// The default self-collision allowance (metres): the project's primitive robot models
/// reach up to a few centimetres beyond the meshes they enclose, so two links count as
/// colliding only when they overlap by more than this.
pub const SELF_ALLOWANCE: f64 = 0.01;

/// Self pairs in collision in at least this fraction of random configurations are
/// structural overlaps of the model and are not checked (MoveIt's "always in
/// collision" rule).
pub const ALWAYS: f64 = 0.95;

impl RobotShapes {
    /// The shapes and active self-collision pairs of `robot`: every pair of links with
    /// geometry, minus the SRDF's disabled pairs, rigidly attached pairs, and pairs
    /// that overlap (by more than `allowance`) in at least 95% of 1000 random
    /// configurations within the joint limits.
    pub fn new(robot: Arc<Robot>, allowance: f64) -> Self {
        Self::with_contacts(robot, Contacts::Exact { allowance })
    }

    /// As [`RobotShapes::new`], two shapes colliding as `contacts` says (the
    /// always-colliding pairs found under the same rule).
    pub fn with_contacts(robot: Arc<Robot>, contacts: Contacts) -> Self {
        let mut parts = Vec::new();
        for (l, link) in robot.links.iter().enumerate() {
            let to_mass = link.inertial.inverse();
            let extent = link
                .colliders
                .iter()
                .map(|c| c.shape.compute_aabb(&(to_mass * c.origin)))
                .reduce(|a, b| a.merged(&b));
            for c in &link.colliders {
                let sphere = c.shape.compute_bounding_sphere(&c.origin);
                parts.push(Part {
                    link: l,
                    piece: Piece::new(c.shape.clone()),
                    origin: c.origin,
                    local_box: c.shape.compute_local_aabb(),
                    centre: sphere.center,
                    radius: sphere.radius,
                    moves: robot.mover[l].is_some(),
                    threshold: extent.map_or(0.0, |e| contacts.threshold(&e)),
                });
            }
        }
        let mut self_pairs = Vec::new();
        for i in 0..parts.len() {
            for j in i + 1..parts.len() {
                let (a, b) = (parts[i].link, parts[j].link);
                let pair = (a.min(b), a.max(b));
                if a == b
                    || robot.mover[a] == robot.mover[b]
                    || robot.disabled.binary_search(&pair).is_ok()
                {
                    continue;
                }
                self_pairs.push((i as u16, j as u16));
            }
        }
        RobotShapes {
            robot,
            parts,
            self_pairs,
            contacts,
            always: Vec::new(),
        }
        .without_always_colliding()
    }

    /// These shapes without the self pairs that collide in at least [`ALWAYS`] of 1000
    /// random configurations (recorded in `always`).
    fn without_always_colliding(self) -> Self {
        use opof_sdk::rand::{rngs::SmallRng, SeedableRng};
        const SAMPLES: usize = 1000;
        let mut rng = SmallRng::seed_from_u64(0x5e1f);
        let shapes = Arc::new(self);
        let mut hits = vec![0usize; shapes.self_pairs.len()];
        let mut c = Checker::new(shapes.clone(), &[], 0.0);
        for _ in 0..SAMPLES {
            c.place(&shapes.robot.random_configuration(&mut rng));
            for (p, hit) in hits.iter_mut().enumerate() {
                if c.pair_hits(p) {
                    *hit += 1;
                }
            }
        }
        drop(c);
        let mut shapes = Arc::try_unwrap(shapes)
            .unwrap_or_else(|_| unreachable!("the sampling checker is dropped"));
        let pairs = std::mem::take(&mut shapes.self_pairs);
        for (&(i, j), &h) in pairs.iter().zip(&hits) {
            if (h as f64) < ALWAYS * SAMPLES as f64 {
                shapes.self_pairs.push((i, j));
            } else {
                let name = |p: u16| {
                    shapes.robot.links[shapes.parts[p as usize].link]
                        .name
                        .clone()
                };
                let pair = (name(i), name(j));
                shapes.always.push(pair);
            }
        }
        shapes
    }

    /// The link pairs found overlapping in nearly every configuration, and not checked.
    pub fn always_colliding(&self) -> &[(String, String)] {
        &self.always
    }

    /// The robot.
    pub fn robot(&self) -> &Arc<Robot> {
        &self.robot
    }

    /// The number of active self-collision pairs.
    pub fn self_pairs(&self) -> usize {
        self.self_pairs.len()
    }

    /// When two shapes count as colliding.
    pub fn contacts(&self) -> Contacts {
        self.contacts
    }
}

/// An obstacle in the check's tables.
struct Placed {
    object: &'static str,
    piece: Piece,
    pose: Isometry3<f32>,
    aabb: Aabb,
    threshold: f32,
}

/// A state-validity checker for one robot in one scene.
pub struct Checker {
    shapes: Arc<RobotShapes>,
    obstacles: Vec<Placed>,
    /// The margin asked for plus what the contact rule adds to every pair.
    near: f32,
    allowance: f32,
    poses: Vec<Isometry3<f64>>,
    world: Vec<Isometry3<f32>>,
    centres: Vec<Point3<f32>>,
    /// Under [`Contacts::Bullet`], each robot shape's world box as Bullet bounds a
    /// convex piece: its box in its own frame, placed, and bounded again (looser than
    /// the placed shape's own box, and far cheaper than bounding a placed mesh hull's
    /// vertices); empty otherwise.
    boxes: Vec<Aabb>,
    /// Per (robot shape, obstacle) pair, row by row, and per self pair: what its last
    /// exact test learned.
    warm_scene: Vec<LastSeparation>,
    warm_self: Vec<LastSeparation>,
    checks: u64,
}

impl Checker {
    /// A checker of `shapes` among `obstacles`; states closer than `margin` (metres) to
    /// a collision count as invalid (0: touching only).
    pub fn new(shapes: Arc<RobotShapes>, obstacles: &[Obstacle], margin: f64) -> Self {
        let contacts = shapes.contacts;
        // An object's threshold comes from the box of all its pieces.
        let object_threshold = |name: &str| {
            obstacles
                .iter()
                .filter(|o| o.object == name)
                .map(|o| o.extent)
                .reduce(|a, b| a.merged(&b))
                .map_or(0.0, |e| contacts.threshold(&e))
        };
        let obstacles: Vec<Placed> = obstacles
            .iter()
            .map(|o| {
                let pose = o.pose.cast::<f32>();
                Placed {
                    object: o.object,
                    aabb: o.shape.compute_aabb(&pose),
                    piece: Piece::new(o.shape.clone()),
                    pose,
                    threshold: object_threshold(o.object),
                }
            })
            .collect();
        let n = shapes.parts.len();
        let allowance = contacts.allowance();
        let warm_scene = vec![LastSeparation::default(); n * obstacles.len()];
        let warm_self = vec![LastSeparation::default(); shapes.self_pairs.len()];
        Checker {
            warm_scene,
            warm_self,
            shapes,
            obstacles,
            near: margin as f32 + contacts.margins(),
            allowance,
            poses: Vec::new(),
            world: vec![Isometry3::identity(); n],
            centres: vec![Point3::origin(); n],
            boxes: if contacts == Contacts::Bullet {
                vec![Aabb::new_invalid(); n]
            } else {
                Vec::new()
            },
            checks: 0,
        }
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.shapes.robot
    }

    /// How many states were checked.
    pub fn checks(&self) -> u64 {
        self.checks
    }

    /// Whether `q` is within the joint limits and collision-free.
    pub fn valid(&mut self, q: &[f64]) -> bool {
        self.checks += 1;
        if !self.shapes.robot.within_limits(q) {
            return false;
        }
        self.place(q);
        !self.hits_scene() && !self.hits_itself()
    }

    /// Places every robot shape for configuration `q`.
    fn place(&mut self, q: &[f64]) {
        self.shapes.robot.link_poses(q, &mut self.poses);
        for (k, part) in self.shapes.parts.iter().enumerate() {
            let link = self.poses[part.link].cast::<f32>();
            // The bounding sphere's centre is in the link frame.
            self.centres[k] = link * part.centre;
            self.world[k] = link * part.origin;
            if let Some(b) = self.boxes.get_mut(k) {
                *b = part.local_box.transform_by(&self.world[k]);
            }
        }
    }

    fn hits_scene(&mut self) -> bool {
        let shapes = self.shapes.clone();
        for (k, part) in shapes.parts.iter().enumerate().filter(|(_, p)| p.moves) {
            for o in 0..self.obstacles.len() {
                if self.scene_pair_hits(k, part, o) {
                    return true;
                }
            }
        }
        false
    }

    /// Whether robot shape `k` (`part`), as placed, collides with obstacle `o`.
    #[inline(always)]
    fn scene_pair_hits(&mut self, k: usize, part: &Part, o: usize) -> bool {
        let obstacle = &self.obstacles[o];
        let near = self.near + part.threshold.min(obstacle.threshold);
        if obstacle
            .aabb
            .distance_to_local_point(&self.centres[k], true)
            > part.radius + near
            || self.boxes_apart(k, &obstacle.aabb)
        {
            return false;
        }
        let warm = &mut self.warm_scene[k * self.obstacles.len() + o];
        touch(
            &self.world[k],
            &part.piece,
            &obstacle.pose,
            &obstacle.piece,
            near,
            warm,
        )
    }

    fn hits_itself(&mut self) -> bool {
        (0..self.shapes.self_pairs.len()).any(|p| self.pair_hits(p))
    }

    /// Whether the shapes of self pair `p`, as placed, collide.
    #[inline(always)]
    fn pair_hits(&mut self, p: usize) -> bool {
        let (i, j) = self.shapes.self_pairs[p];
        let (i, j) = (i as usize, j as usize);
        let parts = &self.shapes.parts;
        let near = self.near + parts[i].threshold.min(parts[j].threshold);
        let reach = parts[i].radius + parts[j].radius + near;
        if (self.centres[i] - self.centres[j]).norm_squared() > reach * reach {
            return false;
        }
        if self.shapes.contacts == Contacts::Bullet && self.boxes_apart(i, &self.boxes[j]) {
            return false;
        }
        let (a, b) = (
            (&self.world[i], &parts[i].piece),
            (&self.world[j], &parts[j].piece),
        );
        touch(a.0, a.1, b.0, b.1, near, &mut self.warm_self[p])
            && (self.allowance <= 0.0 || depth(a.0, a.1, b.0, b.1) > self.allowance)
    }

    /// Under [`Contacts::Bullet`], whether robot shape `k`'s world box misses `other`
    /// (Bullet tests two pieces only when their boxes overlap); never otherwise.
    fn boxes_apart(&self, k: usize, other: &Aabb) -> bool {
        if self.shapes.contacts != Contacts::Bullet {
            return false;
        }
        // Both boxes grown by their pieces' margins, as Bullet's are.
        let grown = self.boxes[k].loosened(2.0 * BULLET_MARGIN as f32);
        !grown.intersects(other)
    }

    /// What makes `q` invalid: each colliding (robot link, scene object) and (link,
    /// link) pair, by name, as the validity check sees them (empty for a valid state
    /// or one outside the joint limits only).
    pub fn collisions(&mut self, q: &[f64]) -> Vec<(String, String)> {
        self.place(q);
        let shapes = self.shapes.clone();
        let link = |k: usize| shapes.robot.links[shapes.parts[k].link].name.clone();
        let mut found = Vec::new();
        for (k, part) in shapes.parts.iter().enumerate().filter(|(_, p)| p.moves) {
            for o in 0..self.obstacles.len() {
                if self.scene_pair_hits(k, part, o) {
                    found.push((link(k), self.obstacles[o].object.to_string()));
                }
            }
        }
        for (p, &(i, j)) in shapes.self_pairs.iter().enumerate() {
            if self.pair_hits(p) {
                found.push((link(i as usize), link(j as usize)));
            }
        }
        found.dedup();
        found
    }

    /// The smallest distance from the robot's moving links to the scene, and between
    /// the links of active self pairs, at `q` (for measuring a dataset's clearance).
    pub fn clearance(&mut self, q: &[f64]) -> (f64, f64) {
        self.place(q);
        let parts = &self.shapes.parts;
        let mut scene = f64::INFINITY;
        for (k, part) in parts.iter().enumerate().filter(|(_, p)| p.moves) {
            for o in &self.obstacles {
                if let Ok(d) =
                    query::distance(&self.world[k], part.piece.shape(), &o.pose, o.piece.shape())
                {
                    scene = scene.min(d as f64);
                }
            }
        }
        let mut own = f64::INFINITY;
        for &(i, j) in &self.shapes.self_pairs {
            let (i, j) = (i as usize, j as usize);
            if let Ok(d) = query::distance(
                &self.world[i],
                parts[i].piece.shape(),
                &self.world[j],
                parts[j].piece.shape(),
            ) {
                own = own.min(d as f64);
            }
        }
        (scene, own)
    }
}

#[cfg(test)]
mod tests;
