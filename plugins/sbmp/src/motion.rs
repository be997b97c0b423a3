//! Motion validation at the state-validity resolution (`docs/original/sbmp.md` §7.1): a
//! straight motion is valid if its states every 1% of each joint's extent are.

use crate::{collision::Validity, space::Space};

/// Checks the motion `a → b` (`a` assumed valid): `b` first, then the interior points
/// j/n in bisection order; stops at the first invalid one.
pub fn check_motion(space: &Space, checker: &mut dyn Validity, a: &[f64], b: &[f64]) -> bool {
    if !checker.valid(b) {
        return false;
    }
    let n = space.segments(a, b);
    if n < 2 {
        return true;
    }
    let mut state = vec![0.0; a.len()];
    let mut queue = std::collections::VecDeque::from([(1usize, n - 1)]);
    while let Some((lo, hi)) = queue.pop_front() {
        let mid = (lo + hi) / 2;
        space.interpolate(a, b, mid as f64 / n as f64, &mut state);
        if !checker.valid(&state) {
            return false;
        }
        if lo < mid {
            queue.push_back((lo, mid - 1));
        }
        if mid < hi {
            queue.push_back((mid + 1, hi));
        }
    }
    true
}

/// Checks the motion `a → b` in order from `a`; on failure returns the fraction of the last
/// valid point and that state (`docs/original/sbmp.md` §7.1, OMPL's checkMotion with last
/// valid).
pub fn check_motion_last_valid(
    space: &Space,
    checker: &mut dyn Validity,
    a: &[f64],
    b: &[f64],
) -> Result<(), (f64, Vec<f64>)> {
    let n = space.segments(a, b);
    let mut state = vec![0.0; a.len()];
    for j in 1..n {
        space.interpolate(a, b, j as f64 / n as f64, &mut state);
        if !checker.valid(&state) {
            let t = (j - 1) as f64 / n as f64;
            space.interpolate(a, b, t, &mut state);
            return Err((t, state));
        }
    }
    if !checker.valid(b) {
        let t = if n >= 1 {
            (n - 1) as f64 / n as f64
        } else {
            0.0
        };
        space.interpolate(a, b, t, &mut state);
        return Err((t, state));
    }
    Ok(())
}
