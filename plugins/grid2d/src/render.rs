//! SVG pictures of grid instances: the board, start and goal; the direction
//! probabilities of a random walk; the heuristic and the expanded cells of a maze search.
//!
//! Colours follow the original's README figures: free cells white, obstacles dark grey,
//! maze walls silver, start lime, goal fuchsia. Row 0 is drawn at the top.

use std::fmt::Write;

use opof_sdk::Outcome;

use crate::{
    astar::{AStar, Trace},
    grid::Grid,
};

const START: &str = "#33ff33";
const GOAL: &str = "#ff33ff";
const BORDER: &str = "#c0c0c0";
/// Space around the board, so arrows and labels at its edges stay in the picture.
const MARGIN: f64 = 36.0;
/// Top of the board, below the title.
const TOP: f64 = 34.0 + MARGIN;

struct Canvas {
    svg: String,
    cell: f64,
    size: usize,
}

impl Canvas {
    fn new(grid: &Grid, title: &str) -> Canvas {
        let cell = (480.0 / grid.size as f64).clamp(4.0, 32.0);
        let side = cell * grid.size as f64;
        let mut svg = String::new();
        let _ = write!(
            svg,
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif"><defs><marker id="head" viewBox="0 0 10 10" refX="8" refY="5" markerWidth="5" markerHeight="5" orient="auto"><path d="M0,0 L10,5 L0,10 z" fill="#555555"/></marker></defs><rect width="{w}" height="{h}" fill="#ffffff"/>"##,
            w = side + 2.0 * MARGIN,
            h = TOP + side + MARGIN + 20.0
        );
        let _ = write!(
            svg,
            r#"<text x="{MARGIN}" y="22" font-size="14">{}</text>"#,
            escape(title)
        );
        Canvas {
            svg,
            cell,
            size: grid.size,
        }
    }

    fn origin(&self, (r, c): (usize, usize)) -> (f64, f64) {
        (MARGIN + c as f64 * self.cell, TOP + r as f64 * self.cell)
    }

    fn centre(&self, cell: (usize, usize)) -> (f64, f64) {
        let (x, y) = self.origin(cell);
        (x + self.cell / 2.0, y + self.cell / 2.0)
    }

    fn fill(&mut self, cell: (usize, usize), colour: &str) {
        let (x, y) = self.origin(cell);
        let _ = write!(
            self.svg,
            r#"<rect x="{x}" y="{y}" width="{s}" height="{s}" fill="{colour}" stroke="{BORDER}" stroke-width="1"/>"#,
            s = self.cell
        );
    }

    fn dot(&mut self, cell: (usize, usize), colour: &str) {
        let (x, y) = self.centre(cell);
        let _ = write!(
            self.svg,
            r#"<circle cx="{x}" cy="{y}" r="{}" fill="{colour}"/>"#,
            self.cell / 6.0
        );
    }

    fn finish(mut self, outcome: Option<&Outcome>) -> String {
        if let Some(o) = outcome {
            let y = TOP + self.cell * self.size as f64 + MARGIN;
            let mut line = format!("objective {:.4}", o.objective);
            for (k, v) in &o.metrics {
                let _ = write!(line, ", {k} {v}");
            }
            let _ = write!(
                self.svg,
                r#"<text x="{MARGIN}" y="{y}" font-size="12">{}</text>"#,
                escape(&line)
            );
        }
        self.svg.push_str("</svg>\n");
        self.svg
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn cells(size: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..size).flat_map(move |r| (0..size).map(move |c| (r, c)))
}

/// A random-walk instance; with `p`, an arrow per direction from the start whose
/// length is its probability.
pub fn random_walk(
    title: &str,
    grid: &Grid,
    p: Option<&[f32]>,
    outcome: Option<&Outcome>,
) -> String {
    let mut canvas = Canvas::new(grid, title);
    for cell in cells(grid.size) {
        let colour = if cell == grid.start {
            START
        } else if cell == grid.goal {
            GOAL
        } else if grid.is_free(cell) {
            "#ffffff"
        } else {
            "#333333"
        };
        canvas.fill(cell, colour);
    }
    if let Some(p) = p.filter(|p| p.len() == 4) {
        let (x, y) = canvas.centre(grid.start);
        let reach = canvas.cell * 2.5;
        for (prob, (dr, dc)) in p.iter().zip(crate::grid::MOVES) {
            let len = reach * *prob as f64;
            let (x2, y2) = (x + dc as f64 * len, y + dr as f64 * len);
            let (tx, ty) = (
                x + dc as f64 * (len + 16.0),
                y + dr as f64 * (len + 12.0) + 4.0,
            );
            if len > 1.0 {
                let _ = write!(
                    canvas.svg,
                    r##"<line x1="{x}" y1="{y}" x2="{x2}" y2="{y2}" stroke="#555555" stroke-width="2" marker-end="url(#head)"/>"##
                );
            }
            let _ = write!(
                canvas.svg,
                r##"<text x="{tx}" y="{ty}" font-size="11" text-anchor="middle" fill="#222222">{prob:.2}</text>"##
            );
        }
    }
    canvas.finish(outcome)
}

/// A maze instance; with a heuristic `x` (one value in (0, 1) per cell), free cells
/// shaded from red (low heuristic, promising) to white, and the cells the search
/// expanded marked with a dot.
pub fn maze(title: &str, grid: &Grid, x: Option<&[f32]>, outcome: Option<&Outcome>) -> String {
    let mut canvas = Canvas::new(grid, title);
    let range = x.map(|x| {
        let free = cells(grid.size)
            .filter(|&c| grid.is_free(c))
            .map(|c| x[grid.index(c)]);
        free.fold((f32::MAX, f32::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)))
    });
    for cell in cells(grid.size) {
        let colour = if cell == grid.start {
            START.to_string()
        } else if cell == grid.goal {
            GOAL.to_string()
        } else if !grid.is_free(cell) {
            BORDER.to_string()
        } else if let (Some(x), Some((lo, hi))) = (x, range) {
            let t = if hi > lo {
                (x[grid.index(cell)] - lo) / (hi - lo)
            } else {
                1.0
            };
            let shade = (255.0 * (0.35 + 0.65 * t)) as u8;
            format!("#ff{shade:02x}{shade:02x}")
        } else {
            "#ffffff".to_string()
        };
        canvas.fill(cell, &colour);
    }
    if let Some(x) = x {
        let mut search = AStar::default();
        search.search(grid, x, Trace::Mark);
        for cell in cells(grid.size) {
            if search.expanded[grid.index(cell)] {
                canvas.dot(cell, "#202020");
            }
        }
    }
    canvas.finish(outcome)
}
