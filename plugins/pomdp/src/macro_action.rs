//! Macro-actions from the learned joint control vector (`docs/original/pomdp.md` §5): each
//! of the 8 rows of the `Sphere(8, 6)` parameter gives a cubic Bezier curve from the
//! robot's position, stretched until it cuts into exactly `L` chords of unit length, whose
//! directions are the macro-action's headings.
//!
//! The original walks the curve with a parameter step of `1e-5` accumulated in `f32`, and
//! every chord starts where the previous one ended, so all the parameters it visits lie
//! on one fixed sequence `τ₀ = 0, τₖ₊₁ = fl(τₖ + 1e-5)`. This module walks the same
//! sequence and stops at the same points, but skips ahead: a Bezier curve moves at most
//! `3·max‖Cᵢ₊₁ − Cᵢ‖` per unit of parameter, so from a point at distance `d < 1` from the
//! chord's start no point closer than `(1 − d) / speed` can end the chord. The chords are
//! exactly the original's, at a few dozen curve evaluations each instead of 10⁵ steps.

use std::sync::OnceLock;

use opof_sdk::{bail, Result};

use crate::task::distance;

/// The parameter step of the original's walk along a curve.
pub const STEP: f32 = 1e-5;

/// Curves per macro-action set, and floats per curve.
pub const CURVES: usize = 8;
pub const CURVE_FLOATS: usize = 6;

/// Below this many steps, a safe jump is replaced by stepping.
const SCAN: usize = 16;

/// The tolerance of the stretch factor's bisection.
const SCALE_TOLERANCE: f32 = 1e-4;

/// The walk's parameters, `τ₀ = 0` to the first `τₖ ≥ 1`, accumulated in `f32`, and
/// the largest step between two of them.
fn walk() -> &'static (Vec<f32>, f32) {
    static WALK: OnceLock<(Vec<f32>, f32)> = OnceLock::new();
    WALK.get_or_init(|| {
        let mut taus = vec![0.0f32];
        let mut t = 0.0f32;
        let mut widest = 0.0f32;
        while t < 1.0 {
            let next = t + STEP;
            widest = widest.max(next - t);
            t = next;
            taus.push(t);
        }
        (taus, widest)
    })
}

/// A cubic Bezier curve from the origin: `C0 = 0`, then `C1, C2, C3`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curve {
    /// The control points `C1, C2, C3`.
    pub controls: [[f32; 2]; 3],
}

impl Curve {
    /// The curve of one parameter row `(p0..p5)`: `C1 = (p0, p1)`, `C2 = (p2, p3)`,
    /// `C3 = (p4, p5)`.
    pub fn from_row(row: &[f32]) -> Result<Curve> {
        if row.len() != CURVE_FLOATS {
            bail!("a curve takes {CURVE_FLOATS} floats, got {}", row.len());
        }
        Ok(Curve {
            controls: [[row[0], row[1]], [row[2], row[3]], [row[4], row[5]]],
        })
    }

    /// The curve with every control point multiplied by `scale`.
    fn scaled(&self, scale: f32) -> Curve {
        Curve {
            controls: self.controls.map(|[x, y]| [x * scale, y * scale]),
        }
    }

    /// `P(t)`, with `P(t) = C0` for `t ≤ 0` and `C3` for `t ≥ 1`.
    pub fn point(&self, t: f32) -> [f32; 2] {
        let [c1, c2, c3] = self.controls;
        if t <= 0.0 {
            return [0.0, 0.0];
        }
        if t >= 1.0 {
            return c3;
        }
        let u = 1.0 - t;
        let (b1, b2, b3) = (3.0 * u * u * t, 3.0 * u * t * t, t * t * t);
        [
            b1 * c1[0] + b2 * c2[0] + b3 * c3[0],
            b1 * c1[1] + b2 * c2[1] + b3 * c3[1],
        ]
    }

    /// Cuts the curve, scaled by `scale`, into at most `n` successive chords of length just
    /// under 1 (`docs/original/pomdp.md` §5.1); a chord that would end at or after `t = 1`
    /// is dropped.
    pub fn discretize(&self, scale: f32, n: usize) -> Vec<[f32; 2]> {
        let curve = self.scaled(scale);
        let (taus, widest) = walk();
        let last = taus.len() - 1;
        let at = |k: usize| curve.point(taus[k]);
        let global = curve.global_speed_bound();
        let mut segments = Vec::with_capacity(n);
        let mut start = 0usize;
        while segments.len() < n {
            let origin = at(start);
            // The original stops at the first k ≥ start with τₖ ≥ 1 or
            // ‖P(τₖ₊₁) − P(t)‖ ≥ 1. From k, with d = ‖P(τₖ₊₁) − P(t)‖ < 1, the curve
            // cannot reach distance 1 within a parameter span s whose speed bound times s
            // stays under 1 − d, so the walk jumps over the steps inside that span.
            // A jump of fewer than SCAN steps is cheaper taken one step at a time, as the
            // original does.
            let mut k = start;
            'chord: while k < last {
                let d = distance(at(k + 1), origin);
                if d >= 1.0 {
                    break;
                }
                let span = curve.safe_span(taus[k + 1], 1.0 - d, global);
                let steps = (span / widest) as usize;
                if steps >= SCAN {
                    k = (k + steps).min(last);
                    continue;
                }
                for _ in 0..SCAN {
                    k += 1;
                    if k >= last || distance(at(k + 1), origin) >= 1.0 {
                        break 'chord;
                    }
                }
            }
            if k >= last {
                break;
            }
            let end = at(k);
            segments.push([end[0] - origin[0], end[1] - origin[1]]);
            start = k;
        }
        segments
    }

    /// A bound on `‖P'(t)‖` for `t` in `[a, b]`. `P'` is 3 times the quadratic Bezier
    /// of the differences `Dᵢ = Cᵢ₊₁ − Cᵢ`; on `[a, b]` that quadratic is the Bezier of
    /// `D(a)`, the blossom `D(a, b)` and `D(b)`, and lies in their convex hull.
    fn speed_bound(&self, a: f32, b: f32) -> f32 {
        3.0 * self.squared_blossom_bound(a, b).sqrt()
    }

    /// The largest squared norm of `D(a)`, `D(a, b)` and `D(b)`.
    fn squared_blossom_bound(&self, a: f32, b: f32) -> f32 {
        let [c1, c2, c3] = self.controls;
        let d = [
            c1,
            [c2[0] - c1[0], c2[1] - c1[1]],
            [c3[0] - c2[0], c3[1] - c2[1]],
        ];
        let blossom = |s: f32, t: f32| {
            let w = [(1.0 - s) * (1.0 - t), (1.0 - s) * t + s * (1.0 - t), s * t];
            let x = w[0] * d[0][0] + w[1] * d[1][0] + w[2] * d[2][0];
            let y = w[0] * d[0][1] + w[1] * d[1][1] + w[2] * d[2][1];
            x * x + y * y
        };
        blossom(a, a).max(blossom(a, b)).max(blossom(b, b))
    }

    /// The speed bound over the whole curve, with a margin for the rounding of f32
    /// evaluations.
    fn global_speed_bound(&self) -> f32 {
        1.001 * self.speed_bound(0.0, 1.0)
    }

    /// A parameter span `s` from `a` over which the curve moves less than `room`:
    /// `speed_bound(a, a + s)·s < room`, found by doubling from `global`, the bound over
    /// the whole curve.
    fn safe_span(&self, a: f32, room: f32, global: f32) -> f32 {
        // A margin for the rounding of f32 evaluations.
        let fits = |span: f32| 1.001 * self.speed_bound(a, (a + span).min(1.0)) * span < room;
        if global <= 0.0 {
            return 1.0;
        }
        let mut span = room / global * 0.999;
        while a + span < 1.0 && fits(2.0 * span) {
            span *= 2.0;
        }
        span
    }

    /// An upper bound on the curve's arc length: the control polygons of 16 equal
    /// pieces (each piece's Bezier lies in its polygon's hull and is no longer than it),
    /// in f64, with a margin for the f32 evaluations of the walk.
    fn arc_length_bound(&self) -> f32 {
        const PIECES: usize = 16;
        let [c1, c2, c3] = self.controls.map(|[x, y]| [x as f64, y as f64]);
        let control = [[0.0, 0.0], c1, c2, c3];
        // The polar form P(a, b, c) of the cubic: its control points on a piece.
        let blossom = |t: [f64; 3]| {
            let mut points = control;
            for (level, &ti) in t.iter().enumerate() {
                for i in 0..3 - level {
                    let next = points[i + 1];
                    for (value, later) in points[i].iter_mut().zip(next) {
                        *value = (1.0 - ti) * *value + ti * later;
                    }
                }
            }
            points[0]
        };
        let length =
            |p: [f64; 2], q: [f64; 2]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        let mut total = 0.0;
        for piece in 0..PIECES {
            let (a, b) = (
                piece as f64 / PIECES as f64,
                (piece + 1) as f64 / PIECES as f64,
            );
            let polygon = [
                blossom([a, a, a]),
                blossom([a, a, b]),
                blossom([a, b, b]),
                blossom([b, b, b]),
            ];
            total += polygon.windows(2).map(|w| length(w[0], w[1])).sum::<f64>();
        }
        (1.001 * total) as f32
    }

    /// Whether the walk at `scale` provably cuts fewer than `n` chords: each chord is at
    /// least `1 − scale·speed·step` long (the next point of the walk is at distance 1),
    /// and the chords together are no longer than the arc.
    fn too_short_for(&self, scale: f32, n: usize, arc: f32, speed: f32) -> bool {
        let (_, widest) = walk();
        let shortest_chord = 1.0 - scale * speed * widest;
        n as f32 * shortest_chord > scale * arc
    }

    /// The curve cut into exactly `n` chords (`docs/original/pomdp.md` §5.2), and the
    /// stretch factor used. The bisection visits the original's scales; a scale whose curve
    /// is provably too short for `n` chords is decided without walking it.
    pub fn stretch(&self, n: usize) -> (Vec<[f32; 2]>, f32) {
        let (arc, speed) = (self.arc_length_bound(), self.global_speed_bound());
        // The chords at the current `hi`, which always reaches `n` chords.
        let reaching = |scale: f32| {
            if self.too_short_for(scale, n, arc, speed) {
                return None;
            }
            Some(self.discretize(scale, n)).filter(|c| c.len() >= n)
        };
        let mut hi = 2.0f32;
        let mut chords = loop {
            match reaching(hi) {
                Some(chords) => break chords,
                None => hi *= 2.0,
            }
        };
        let mut lo = 1.0f32;
        while reaching(lo).is_some() {
            lo /= 2.0;
        }
        while hi - lo > SCALE_TOLERANCE {
            let mid = (lo + hi) / 2.0;
            match reaching(mid) {
                Some(at_mid) => (hi, chords) = (mid, at_mid),
                None => lo = mid,
            }
        }
        (chords, hi)
    }

    /// The `n` headings of the curve's macro-action (`docs/original/pomdp.md` §5.3).
    pub fn headings(&self, n: usize) -> Vec<f32> {
        self.stretch(n).0.iter().map(|[x, y]| y.atan2(*x)).collect()
    }
}

/// The headings of the 8 curve macro-actions of one `Sphere(8, 6)` parameter, `length`
/// moves each, in curve order.
pub fn curve_headings(parameters: &[f32], length: usize) -> Result<Vec<Vec<f32>>> {
    if parameters.len() != CURVES * CURVE_FLOATS {
        bail!(
            "the macro-actions take {} floats ({CURVES} curves of {CURVE_FLOATS}), got {}",
            CURVES * CURVE_FLOATS,
            parameters.len()
        );
    }
    if length == 0 {
        bail!("a macro-action needs at least one step");
    }
    parameters
        .chunks(CURVE_FLOATS)
        .map(|row| {
            let curve = Curve::from_row(row)?;
            let norm = row.iter().map(|v| v * v).sum::<f32>().sqrt();
            if !norm.is_finite() || norm <= 0.0 {
                bail!("a curve's control points must be finite and not all zero");
            }
            Ok(curve.headings(length))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(row: [f32; 6]) -> Curve {
        let norm = row.iter().map(|v| v * v).sum::<f32>().sqrt();
        Curve::from_row(&row.map(|v| v / norm)).unwrap()
    }

    /// The original's macro-actions for reference rows (`docs/original/pomdp.md` §5.1
    /// to §5.3): (row, n, final σ, headings), to 1e-3 rad.
    #[test]
    fn reference_vectors() {
        let s3 = 1.0 / 3f32.sqrt();
        let cases: [([f32; 6], usize, f32, &[f32]); 6] = [
            ([s3, 0.0, s3, 0.0, s3, 0.0], 5, 8.65993, &[0.0; 5]),
            ([s3, 0.0, s3, 0.0, s3, 0.0], 8, 13.85526, &[0.0; 8]),
            (
                [0.0, 0.5, 0.5, 0.5, 0.5, 0.0],
                5,
                5.09980,
                &[1.4108, 0.9076, 0.0000, -0.9075, -1.4108],
            ),
            (
                [0.0, 0.5, 0.5, 0.5, 0.5, 0.0],
                8,
                8.06089,
                &[
                    1.4775, 1.2357, 0.8691, 0.3249, -0.3248, -0.8690, -1.2356, -1.4775,
                ],
            ),
            (
                [-0.3, 0.4, 0.2, -0.5, 0.6, 0.3],
                5,
                6.56290,
                &[-0.2638, 0.0803, 0.5604, 0.8681, 1.0446],
            ),
            (
                [-0.3, 0.4, 0.2, -0.5, 0.6, 0.3],
                8,
                7.95952,
                &[
                    2.2526, -0.7310, -0.4070, -0.0273, 0.3954, 0.7198, 0.9254, 1.0570,
                ],
            ),
        ];
        for (row, n, sigma, headings) in cases {
            let curve = unit(row);
            let (segments, scale) = curve.stretch(n);
            assert_eq!(segments.len(), n);
            assert!(
                (scale - sigma).abs() < 2e-3,
                "{row:?} n={n}: σ {scale} vs {sigma}"
            );
            let got = curve.headings(n);
            for (k, (g, want)) in got.iter().zip(headings).enumerate() {
                assert!(
                    (g - want).abs() < 1e-3,
                    "{row:?} n={n} heading {k}: {g} vs {want}"
                );
            }
        }
    }

    #[test]
    fn chords_are_just_under_unit_length() {
        let curve = unit([0.0, 0.5, 0.5, 0.5, 0.5, 0.0]);
        for segment in curve.stretch(8).0 {
            let length = distance(segment, [0.0, 0.0]);
            assert!((0.999..1.0).contains(&length), "{length}");
        }
    }

    /// The original's walk, one step at a time (`docs/original/pomdp.md` §5.1).
    fn discretize_step_by_step(curve: &Curve, scale: f32, n: usize) -> Vec<[f32; 2]> {
        let curve = curve.scaled(scale);
        let mut t = 0.0f32;
        let mut segments = Vec::new();
        while segments.len() < n {
            let origin = curve.point(t);
            let mut tau = t;
            while tau < 1.0 && distance(curve.point(tau + STEP), origin) < 1.0 {
                tau += STEP;
            }
            if tau >= 1.0 {
                break;
            }
            let end = curve.point(tau);
            segments.push([end[0] - origin[0], end[1] - origin[1]]);
            t = tau;
        }
        segments
    }

    #[test]
    fn skipping_ahead_cuts_exactly_the_original_chords() {
        let rows = [
            [0.0, 0.5, 0.5, 0.5, 0.5, 0.0],
            [-0.3, 0.4, 0.2, -0.5, 0.6, 0.3],
            // A curve that doubles back on itself.
            [0.6, 0.0, -0.6, 0.3, 0.3, 0.3],
        ];
        for row in rows {
            let curve = unit(row);
            for scale in [1.5, 4.0, 7.3, 12.0] {
                assert_eq!(
                    curve.discretize(scale, 20),
                    discretize_step_by_step(&curve, scale, 20),
                    "{row:?} at scale {scale}"
                );
            }
        }
    }

    #[test]
    fn scales_decided_without_walking_are_those_the_walk_rejects() {
        use opof_sdk::{
            rand::{rngs::SmallRng, SeedableRng},
            ParameterSpace,
        };
        let space = ParameterSpace::Sphere { count: 1, dim: 6 };
        let mut rng = SmallRng::seed_from_u64(5);
        let mut decided = 0;
        for _ in 0..40 {
            let curve = Curve::from_row(&space.sample(&mut rng).data).unwrap();
            let (arc, speed) = (curve.arc_length_bound(), curve.global_speed_bound());
            // The bound is above the length of a fine polyline on the curve.
            let polyline: f32 = (0..1000)
                .map(|i| {
                    distance(
                        curve.point(i as f32 / 1000.0),
                        curve.point((i + 1) as f32 / 1000.0),
                    )
                })
                .sum();
            assert!(
                arc >= polyline && arc <= 1.01 * polyline,
                "{arc} vs {polyline}"
            );
            for n in [1, 5, 8] {
                for scale in [0.5f32, 1.0, 2.0, 3.1, 4.0, 6.2, 8.0, 11.5, 16.0] {
                    if curve.too_short_for(scale, n, arc, speed) {
                        decided += 1;
                        assert!(
                            curve.discretize(scale, n).len() < n,
                            "{curve:?} {scale} {n}"
                        );
                    }
                }
            }
        }
        assert!(decided > 200, "only {decided} scales decided");
    }

    #[test]
    fn the_walk_matches_the_original_f32_accumulation() {
        let (taus, _) = walk();
        let mut t = 0.0f32;
        for (k, &tau) in taus.iter().enumerate().take(5000) {
            assert_eq!(tau, t, "step {k}");
            t += STEP;
        }
        assert!(*taus.last().unwrap() >= 1.0 && taus[taus.len() - 2] < 1.0);
    }

    #[test]
    fn bad_vectors_are_refused() {
        assert!(curve_headings(&[0.1; 47], 8).is_err());
        assert!(curve_headings(&[0.0; 48], 8).is_err());
        assert!(curve_headings(&[0.4; 48], 0).is_err());
        let ok = curve_headings(&[0.4; 48], 3).unwrap();
        assert_eq!((ok.len(), ok[0].len()), (8, 3));
    }
}
