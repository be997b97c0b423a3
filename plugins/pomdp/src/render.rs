//! SVG pictures of a decision point (`docs/original/pomdp.md` §10, drawn as vector graphics
//! instead of BGR frames): the world, a sample of the belief, the true state and, with
//! parameters, the macro-actions drawn from the robot.

use std::fmt::Write as _;

use crate::{
    episode::Instance,
    light_dark::{self, Action, LightDark},
    puck_push::{self, PuckPush},
    task::PomdpTask,
};

/// Particles drawn of a belief.
pub const DRAWN_PARTICLES: usize = 1000;

/// The macro-actions' colours, index 0..7 (the original's palette, as RGB).
const PALETTE: [&str; 8] = [
    "#e6194b", "#f58231", "#ffe119", "#46f0f0", "#3cb44b", "#911eb4", "#f032e6", "#4363d8",
];

/// Every `len / DRAWN_PARTICLES`-th particle: a deterministic sample.
fn drawn<T: Copy>(particles: &[T]) -> impl Iterator<Item = T> + '_ {
    let stride = particles.len().div_ceil(DRAWN_PARTICLES).max(1);
    particles.iter().step_by(stride).copied()
}

/// A tilted cross (an "x") of half-size `r` at `(x, y)`.
fn cross(out: &mut String, x: f32, y: f32, r: f32, colour: &str, width: f32) {
    let _ = write!(
        out,
        r#"<path d="M{:.1} {:.1}L{:.1} {:.1}M{:.1} {:.1}L{:.1} {:.1}" stroke="{colour}" stroke-width="{width}"/>"#,
        x - r,
        y - r,
        x + r,
        y + r,
        x - r,
        y + r,
        x + r,
        y - r
    );
}

/// The polyline of a macro-action's headings from `start`, `step` long each.
fn polyline(out: &mut String, points: &[[f32; 2]], colour: &str, width: f32) {
    let coords: Vec<String> = points
        .iter()
        .map(|[x, y]| format!("{x:.1},{y:.1}"))
        .collect();
    let _ = write!(
        out,
        r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{width}" stroke-linejoin="round"/>"#,
        coords.join(" ")
    );
}

fn walk(start: [f32; 2], headings: &[f32], step: f32) -> Vec<[f32; 2]> {
    let mut points = vec![start];
    let mut at = start;
    for h in headings {
        at = [at[0] + step * h.cos(), at[1] + step * h.sin()];
        points.push(at);
    }
    points
}

/// LightDark: a 700-pixel square of the world `[−7, 7]²`, y up.
pub fn light_dark(instance: &Instance<LightDark>, macros: Option<&[Vec<Action>]>) -> String {
    const SCALE: f32 = 50.0;
    let px = |[x, y]: [f32; 2]| [(x + 7.0) * SCALE, (7.0 - y) * SCALE];
    let task = &instance.task;
    let mut out = String::from(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="700" height="700" viewBox="0 0 700 700"><rect width="700" height="700" fill="#808080"/>"##,
    );
    let left = px([task.light_x - light_dark::LIGHT_WIDTH, 0.0])[0];
    let _ = write!(
        out,
        r##"<rect x="{left:.1}" y="0" width="{:.1}" height="700" fill="#ffffff"/>"##,
        2.0 * light_dark::LIGHT_WIDTH * SCALE
    );
    let [sx, sy] = px(task.start_mean);
    cross(&mut out, sx, sy, 15.0, "#00ffff", 2.0);
    let [gx, gy] = px(task.goal);
    cross(&mut out, gx, gy, 15.0, "#00c000", 2.0);
    for p in drawn(instance.belief.particles()) {
        let [x, y] = px(p.position);
        cross(&mut out, x, y, 1.5, "#ffff00", 1.0);
    }
    let [rx, ry] = px(instance.state.position);
    let _ = write!(
        out,
        r##"<circle cx="{rx:.1}" cy="{ry:.1}" r="{:.1}" fill="#0000ff" stroke="#000000" stroke-width="2"/>"##,
        light_dark::EGO_RADIUS * SCALE
    );
    for (i, m) in macros.unwrap_or(&[]).iter().enumerate().take(8) {
        let headings: Vec<f32> = m
            .iter()
            .filter_map(|a| match a {
                Action::Move(h) => Some(*h),
                Action::Stop => None,
            })
            .collect();
        let points: Vec<[f32; 2]> = walk(instance.state.position, &headings, light_dark::MOVE)
            .into_iter()
            .map(px)
            .collect();
        polyline(&mut out, &points, PALETTE[i], 5.0);
    }
    out.push_str("</svg>");
    out
}

/// PuckPush: the board in its own units (1 per pixel, y down), `x ∈ [−30, 1310]`,
/// `y ∈ [−30, 617]`.
pub fn puck_push(instance: &Instance<PuckPush>, macros: Option<&[Vec<f32>]>) -> String {
    let px = |[x, y]: [f32; 2]| [x + 30.0, y + 30.0];
    let mut out = String::from(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="1340" height="647" viewBox="0 0 1340 647"><rect width="1340" height="647" fill="#ffffff"/>"##,
    );
    for x0 in [590.0f32, 790.0] {
        let [x, y] = px([x0, 40.0]);
        let _ = write!(
            out,
            r##"<rect x="{x}" y="{y}" width="110" height="518" fill="#ffd319"/>"##
        );
    }
    let [bx, by] = px([37.0, 40.0]);
    let _ = write!(
        out,
        r##"<rect x="{bx}" y="{by}" width="1213" height="518" fill="none" stroke="#000000" stroke-width="5"/>"##
    );
    let [ax, ay] = px([900.0, 45.0]);
    let _ = write!(
        out,
        r##"<rect x="{ax}" y="{ay}" width="347" height="510" fill="none" stroke="#00c000" stroke-width="1"/>"##
    );
    let [gx, gy] = px(instance.task.goal);
    let _ = write!(
        out,
        r##"<circle cx="{gx:.1}" cy="{gy:.1}" r="{}" fill="none" stroke="#00c000" stroke-width="3"/>"##,
        puck_push::GOAL_RADIUS
    );
    let [sx, sy] = px(puck_push::BOT_START);
    cross(&mut out, sx, sy, 10.0, "#00ffff", 4.0);
    let [qx, qy] = px(puck_push::PUCK_START);
    cross(&mut out, qx, qy, 10.0, "#ffdd3c", 4.0);
    for p in drawn(instance.belief.particles()) {
        for at in [p.bot, p.puck] {
            let [x, y] = px(at);
            cross(&mut out, x, y, 1.0, "#ff0000", 1.0);
        }
    }
    let state = &instance.state;
    let [rx, ry] = px(state.bot);
    let _ = write!(
        out,
        r##"<circle cx="{rx:.1}" cy="{ry:.1}" r="{}" fill="#0000ff" stroke="#000000" stroke-width="2"/>"##,
        puck_push::BOT_RADIUS
    );
    let [ux, uy] = px(state.puck);
    let _ = write!(
        out,
        r##"<circle cx="{ux:.1}" cy="{uy:.1}" r="{}" fill="#ffd319" stroke="#000000" stroke-width="2"/>"##,
        puck_push::PUCK_RADIUS
    );
    let step = puck_push::BOT_SPEED * puck_push::DELTA;
    for (i, headings) in macros.unwrap_or(&[]).iter().enumerate().take(8) {
        let points: Vec<[f32; 2]> = walk(state.bot, headings, step)
            .into_iter()
            .map(px)
            .collect();
        let colour = if i == 3 { "#66ff99" } else { PALETTE[i] };
        polyline(&mut out, &points, colour, 2.0);
    }
    out.push_str("</svg>");
    out
}

/// A task's picture, for the domain's `render`.
pub trait Render: PomdpTask {
    /// The SVG of `instance`, with the macro-actions of `parameters` if given.
    fn render(instance: &Instance<Self>, macros: Option<&[Vec<Self::Action>]>) -> String;
}

impl Render for LightDark {
    fn render(instance: &Instance<Self>, macros: Option<&[Vec<Action>]>) -> String {
        light_dark(instance, macros)
    }
}

impl Render for PuckPush {
    fn render(instance: &Instance<Self>, macros: Option<&[Vec<f32>]>) -> String {
        puck_push(instance, macros)
    }
}
