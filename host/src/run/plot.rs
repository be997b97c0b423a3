//! Training plots: the test objective against planner calls and against wall time, one
//! line per run, with the uniform-random baseline and the published figures as dashed
//! reference lines. Written as SVG and PNG with the same layout.

use std::{path::Path, sync::OnceLock};

use opof_sdk::{Error, Reference, Result};

use crate::run::state::Evaluation;
use plotters::{
    coord::Shift,
    prelude::*,
    style::{register_font, FontStyle},
};

/// One run's curve, or the mean of several with the band they span.
#[derive(Clone, Debug)]
pub struct Curve {
    /// The legend entry.
    pub label: String,
    /// `(planner calls, wall seconds, test objective)` of each evaluation.
    pub points: Vec<(f64, f64, f64)>,
    /// The lowest and highest objective of the runs at each point, when the curve is
    /// their mean.
    pub band: Option<Vec<(f64, f64)>>,
}

impl Curve {
    /// The curve of one run's evaluations.
    pub fn of_run(label: String, evals: &[Evaluation]) -> Curve {
        Curve {
            label,
            points: (evals.iter())
                .map(|e| (e.calls as f64, e.wall_s, e.objective))
                .collect(),
            band: None,
        }
    }

    /// The mean of several runs' evaluations, point by point up to the shortest run,
    /// with the band from the lowest to the highest objective among them.
    pub fn of_seeds(label: String, runs: &[&[Evaluation]]) -> Curve {
        let len = runs.iter().map(|r| r.len()).min().unwrap_or(0);
        let n = runs.len().max(1) as f64;
        let mut points = Vec::with_capacity(len);
        let mut band = Vec::with_capacity(len);
        for i in 0..len {
            let at: Vec<&Evaluation> = runs.iter().map(|r| &r[i]).collect();
            let mean = |f: fn(&Evaluation) -> f64| at.iter().map(|e| f(e)).sum::<f64>() / n;
            points.push((
                mean(|e| e.calls as f64),
                mean(|e| e.wall_s),
                mean(|e| e.objective),
            ));
            let objectives = at.iter().map(|e| e.objective);
            band.push((
                objectives.clone().fold(f64::INFINITY, f64::min),
                objectives.fold(f64::NEG_INFINITY, f64::max),
            ));
        }
        Curve {
            label,
            points,
            band: Some(band),
        }
    }
}

/// A horizontal reference line.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceLine {
    /// The legend entry.
    pub label: String,
    /// The objective.
    pub objective: f64,
}

impl ReferenceLine {
    /// The line of a published figure: `paper gc −0.518 (200K calls)`.
    pub fn from_reference(reference: &Reference) -> ReferenceLine {
        ReferenceLine {
            label: format!(
                "paper {} {:.3} ({})",
                reference.algorithm,
                reference.objective,
                short_count(reference.calls as f64)
            ),
            objective: reference.objective,
        }
    }
}

/// A figure: a title, curves and reference lines.
#[derive(Clone, Debug, Default)]
pub struct Figure {
    /// The title (the domain).
    pub title: String,
    /// The runs.
    pub curves: Vec<Curve>,
    /// Baselines and published figures.
    pub reference_lines: Vec<ReferenceLine>,
}

const SIZE: (u32, u32) = (1280, 560);
/// Legend entries per row at most, the height of a row, the legend's side margins,
/// the room of an entry's line swatch and the gap after its label, and its font size.
const LEGEND_COLUMNS: usize = 3;
const LEGEND_ROW: u32 = 24;
const LEGEND_MARGIN: u32 = 80;
/// The width the legend's columns share.
const LEGEND_WIDTH: u32 = SIZE.0 - 2 * LEGEND_MARGIN;
const LEGEND_SWATCH: u32 = 40;
const LEGEND_GAP: u32 = 24;
/// An even size: at an odd one, plotters' raster text sets a '.' at mid-height (`·`).
const LEGEND_FONT: u32 = 14;
const FONT: &str = "sans-serif";

/// Line colours of the curves, then of the reference lines.
const CURVE_COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];
const REFERENCE_COLORS: [RGBColor; 8] = [
    RGBColor(110, 110, 110),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(0, 0, 0),
    RGBColor(82, 84, 163),
    RGBColor(231, 186, 82),
    RGBColor(99, 121, 57),
];

/// Registers the embedded font once; plotters' text needs it on every backend.
fn fonts() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && register_font(FONT, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    ok.then_some(())
        .ok_or_else(|| Error::new("the embedded plot font failed to load"))
}

/// `12K`, `1.5M`, `800`.
fn short_count(value: f64) -> String {
    let trim = |x: f64| {
        let s = format!("{x:.1}");
        s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
    };
    match value.abs() {
        v if v >= 1e6 => format!("{}M calls", trim(value / 1e6)),
        v if v >= 1e3 => format!("{}K calls", trim(value / 1e3)),
        _ => format!("{value:.0} calls"),
    }
}

/// An axis label for planner calls.
fn calls_label(value: &f64) -> String {
    short_count(*value).trim_end_matches(" calls").to_string()
}

/// An axis label for seconds: seconds, minutes or hours.
fn time_label(seconds: &f64) -> String {
    match *seconds {
        s if s >= 7200.0 => format!("{:.1} h", s / 3600.0),
        s if s >= 120.0 => format!("{:.0} min", s / 60.0),
        s if s >= 10.0 => format!("{s:.0} s"),
        s => format!("{s:.1} s"),
    }
}

/// A horizontal axis: what it shows of an evaluation point, and how.
struct Axis {
    name: &'static str,
    value: fn(&(f64, f64, f64)) -> f64,
    format: fn(&f64) -> String,
}

impl Axis {
    const CALLS: Axis = Axis {
        name: "planner calls",
        value: |p| p.0,
        format: calls_label,
    };
    const WALL_TIME: Axis = Axis {
        name: "wall time",
        value: |p| p.1,
        format: time_label,
    };
}

impl Figure {
    /// The objective range to show: every point and reference line, with a margin.
    fn y_range(&self) -> (f64, f64) {
        let bands = (self.curves.iter())
            .flat_map(|c| c.band.iter().flatten())
            .flat_map(|&(lo, hi)| [lo, hi]);
        let values = (self
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.2)))
        .chain(self.reference_lines.iter().map(|l| l.objective))
        .chain(bands)
        .filter(|v| v.is_finite());
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if !lo.is_finite() {
            return (-1.0, 0.0);
        }
        // Halved first, so that the span of values near ±f64::MAX is a number too.
        let half_span = hi / 2.0 - lo / 2.0;
        let margin = (half_span * 0.12).max(1e-3 * hi.abs().max(1.0));
        let (lo, hi) = (lo - margin, hi + margin);
        if lo.is_finite() && hi.is_finite() {
            (lo, hi)
        } else {
            (lo.max(-f64::MAX / 2.0), hi.min(f64::MAX / 2.0))
        }
    }

    /// The largest value of an x coordinate, at least 1.
    fn x_max(&self, x: impl Fn(&(f64, f64, f64)) -> f64) -> f64 {
        (self.curves.iter().flat_map(|c| c.points.iter().map(&x)))
            .filter(|v| v.is_finite())
            .fold(1.0, f64::max)
    }

    /// Draws the figure onto `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let fail = |e: DrawingAreaErrorKind<DB::ErrorType>| {
            Error::new(format!("cannot draw the plot: {e}"))
        };
        root.fill(&WHITE).map_err(fail)?;
        let root = root
            .titled(&self.title, (FONT, 22).into_font().style(FontStyle::Bold))
            .map_err(fail)?;
        let entries = self.reference_lines.len() + self.curves.len();
        let columns = self.legend_columns(&root).map_err(fail)?;
        let rows = entries.div_ceil(columns).max(1) as u32;
        // The panels keep at least half the figure; a longer legend is cut at the bottom.
        let legend_height = (LEGEND_ROW * rows).min(SIZE.1 / 2);
        let (panels, legend) = root.split_vertically(SIZE.1 - 40 - legend_height);
        let (left, right) = panels.split_horizontally(SIZE.0 / 2);
        let (y_lo, y_hi) = self.y_range();
        let panels = [(&left, Axis::CALLS), (&right, Axis::WALL_TIME)];
        for (area, axis) in panels {
            let (x, x_max) = (axis.value, self.x_max(axis.value));
            let mut chart = ChartBuilder::on(area)
                .margin(16)
                .x_label_area_size(46)
                .y_label_area_size(66)
                .build_cartesian_2d(0.0..x_max * 1.02, y_lo..y_hi)
                .map_err(fail)?;
            chart
                .configure_mesh()
                .x_desc(axis.name)
                .y_desc("test objective")
                .x_label_formatter(&axis.format)
                .y_label_formatter(&|v| format!("{v:.3}"))
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .light_line_style(RGBColor(246, 246, 246))
                .bold_line_style(RGBColor(215, 215, 215))
                .draw()
                .map_err(fail)?;
            for (i, line) in self.reference_lines.iter().enumerate() {
                let color = REFERENCE_COLORS[i % REFERENCE_COLORS.len()];
                chart
                    .draw_series(DashedLineSeries::new(
                        [(0.0, line.objective), (x_max * 1.02, line.objective)],
                        8,
                        5,
                        color.stroke_width(2),
                    ))
                    .map_err(fail)?;
            }
            for (i, curve) in self.curves.iter().enumerate() {
                let color = CURVE_COLORS[i % CURVE_COLORS.len()];
                if let Some(band) = &curve.band {
                    // The polygon along the highs, then back along the lows.
                    let edge = |pick: fn(&(f64, f64)) -> f64| {
                        (curve.points.iter().zip(band))
                            .filter(|(p, b)| x(p).is_finite() && pick(b).is_finite())
                            .map(|(p, b)| (x(p), pick(b)))
                            .collect::<Vec<_>>()
                    };
                    let mut outline = edge(|b| b.1);
                    outline.extend(edge(|b| b.0).into_iter().rev());
                    if outline.len() >= 3 {
                        chart
                            .draw_series(std::iter::once(Polygon::new(
                                outline,
                                color.mix(0.18).filled(),
                            )))
                            .map_err(fail)?;
                    }
                }
                let points = curve
                    .points
                    .iter()
                    .filter(|p| x(p).is_finite() && p.2.is_finite())
                    .map(|p| (x(p), p.2));
                chart
                    .draw_series(LineSeries::new(points, color.stroke_width(2)).point_size(3))
                    .map_err(fail)?;
            }
        }
        self.draw_legend(&legend, columns).map_err(fail)?;
        root.present().map_err(fail)
    }

    /// Legend entries per row: as many as [`LEGEND_COLUMNS`] while the widest label fits
    /// its column, fewer for long labels (an algorithm's spec with its options).
    fn legend_columns<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<usize, DrawingAreaErrorKind<DB::ErrorType>> {
        let font = TextStyle::from((FONT, LEGEND_FONT).into_font());
        let labels = self.reference_lines.iter().map(|l| &l.label);
        let mut widest = 0;
        for label in labels.chain(self.curves.iter().map(|c| &c.label)) {
            widest = widest.max(area.estimate_text_size(label, &font)?.0);
        }
        let entry = LEGEND_SWATCH + widest + LEGEND_GAP;
        let fit = (LEGEND_WIDTH / entry) as usize;
        Ok(fit.clamp(1, LEGEND_COLUMNS))
    }

    /// The legend under both panels, `columns` entries a row: dashed reference lines,
    /// then the runs.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        columns: usize,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let reference_lines = self.reference_lines.iter().enumerate().map(|(i, l)| {
            (
                l.label.as_str(),
                REFERENCE_COLORS[i % REFERENCE_COLORS.len()],
                true,
            )
        });
        let curves = self.curves.iter().enumerate().map(|(i, c)| {
            (
                c.label.as_str(),
                CURVE_COLORS[i % CURVE_COLORS.len()],
                false,
            )
        });
        let width = LEGEND_WIDTH / columns as u32;
        for (i, (label, color, dashed)) in reference_lines.chain(curves).enumerate() {
            let x = (LEGEND_MARGIN + width * (i % columns) as u32) as i32;
            let y = (8 + LEGEND_ROW * (i / columns) as u32 + LEGEND_ROW / 2) as i32;
            let style = color.stroke_width(3);
            if dashed {
                for start in [0, 12, 24] {
                    area.draw(&PathElement::new(
                        [(x + start, y), (x + start + 7, y)],
                        style,
                    ))?;
                }
            } else {
                area.draw(&PathElement::new([(x, y), (x + 31, y)], style))?;
            }
            let font = (FONT, LEGEND_FONT).into_font().color(&BLACK);
            let at = (x + LEGEND_SWATCH as i32, y - 8);
            area.draw(&Text::new(label.to_string(), at, font))?;
        }
        Ok(())
    }

    /// Writes `STEM.svg` and `STEM.png`.
    pub fn write(&self, stem: &Path) -> Result<()> {
        fonts()?;
        if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| Error::new(format!("cannot create {}: {e}", dir.display())))?;
        }
        let svg = stem.with_extension("svg");
        let png = stem.with_extension("png");
        let mut text = String::new();
        self.draw(&SVGBackend::with_string(&mut text, SIZE).into_drawing_area())?;
        crate::run::dir::write_atomic(&svg, text.as_bytes())?;
        // The bitmap backend encodes by extension when it presents: draw to a temporary
        // `.png`, then rename it, as every other run file is written.
        let partial = stem.with_extension("partial.png");
        self.draw(&BitMapBackend::new(&partial, SIZE).into_drawing_area())?;
        std::fs::rename(&partial, &png)
            .map_err(|e| Error::new(format!("cannot write {}: {e}", png.display())))
    }
}

/// What a figure needs of one run.
#[derive(Clone, Debug)]
pub struct RunLine<'a> {
    /// The legend entry.
    pub label: String,
    /// The domain's canonical spec.
    pub domain: &'a str,
    /// The run's evaluations.
    pub evals: &'a [Evaluation],
    /// Uniform random parameters on the same test problems.
    pub baseline: Option<f64>,
    /// The domain's default parameters on the same test problems.
    pub defaults: Option<f64>,
    /// The domain's published figures.
    pub references: &'a [Reference],
}

/// The figure of several runs: one curve each, the distinct baselines and the
/// published figures of their domains.
pub fn runs_figure(runs: &[RunLine<'_>]) -> Figure {
    let mut figure = Figure {
        title: match runs.first() {
            Some(first) if runs.iter().all(|r| r.domain == first.domain) => {
                first.domain.to_string()
            }
            _ => "several domains".into(),
        },
        ..Figure::default()
    };
    for (name, level) in [
        (
            "uniform random",
            (|r| r.baseline) as fn(&RunLine<'_>) -> Option<f64>,
        ),
        ("defaults", |r| r.defaults),
    ] {
        // Each distinct value once, labelled with its run if the runs differ.
        let mut shown: Vec<(&str, f64)> = Vec::new();
        for run in runs {
            if let Some(b) = level(run).filter(|b| b.is_finite()) {
                if shown.iter().all(|v| (v.1 - b).abs() > 1e-9) {
                    shown.push((run.label.as_str(), b));
                }
            }
        }
        for &(label, b) in &shown {
            figure.reference_lines.push(ReferenceLine {
                label: match shown.len() {
                    1 => format!("{name} {b:.3}"),
                    _ => format!("{name} {b:.3} ({label})"),
                },
                objective: b,
            });
        }
    }
    for reference in runs.iter().flat_map(|r| r.references) {
        let line = ReferenceLine::from_reference(reference);
        if !figure.reference_lines.contains(&line) {
            figure.reference_lines.push(line);
        }
    }
    figure.curves = (runs.iter())
        .map(|r| Curve::of_run(r.label.clone(), r.evals))
        .collect();
    figure
}

/// The figure of groups of runs (the seeds of each algorithm): one mean curve with its
/// band per group, the baselines and published figures of each group's first run.
pub fn bands_figure(groups: &[Vec<RunLine<'_>>]) -> Figure {
    let firsts: Vec<RunLine<'_>> = groups.iter().filter_map(|g| g.first().cloned()).collect();
    let mut figure = runs_figure(&firsts);
    figure.curves = (groups.iter())
        .filter(|g| !g.is_empty())
        .map(|g| {
            let evals: Vec<&[Evaluation]> = g.iter().map(|r| r.evals).collect();
            let label = format!("{} ({} seeds, mean and range)", g[0].label, g.len());
            Curve::of_seeds(label, &evals)
        })
        .collect();
    figure
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evals(values: &[(u64, f64)]) -> Vec<Evaluation> {
        values
            .iter()
            .map(|&(calls, objective)| Evaluation {
                calls,
                wall_s: calls as f64 / 1000.0,
                objective,
                metrics: Default::default(),
            })
            .collect()
    }

    #[test]
    fn labels_and_levels() {
        assert_eq!(short_count(200_000.0), "200K calls");
        assert_eq!(short_count(1_500_000.0), "1.5M calls");
        assert_eq!(calls_label(&25_000.0), "25K");
        assert_eq!(time_label(&90.0), "90 s");
        assert_eq!(time_label(&600.0), "10 min");
        assert_eq!(time_label(&36_000.0), "10.0 h");
        let paper = Reference {
            source: "OPOF paper, Table 2".into(),
            algorithm: "gc".into(),
            objective: -0.518,
            calls: 200_000,
            workers: 8,
            hours: Some(1.1),
        };
        let a = evals(&[(0, -0.9), (1000, -0.7)]);
        let b = evals(&[(0, -0.9), (1000, -0.8)]);
        let references = [paper];
        let figure = runs_figure(&[
            RunLine {
                label: "gc".into(),
                domain: "RandomWalk2D[5]",
                evals: &a,
                baseline: Some(-0.893),
                defaults: Some(-0.7),
                references: &references,
            },
            RunLine {
                label: "smac".into(),
                domain: "RandomWalk2D[5]",
                evals: &b,
                baseline: Some(-0.893),
                defaults: Some(-0.7),
                references: &references,
            },
        ]);
        assert_eq!(figure.title, "RandomWalk2D[5]");
        let labels: Vec<&str> = figure
            .reference_lines
            .iter()
            .map(|l| l.label.as_str())
            .collect();
        assert_eq!(
            labels,
            [
                "uniform random -0.893",
                "defaults -0.700",
                "paper gc -0.518 (200K calls)"
            ]
        );
        assert_eq!(figure.curves[1].points[1], (1000.0, 1.0, -0.8));
        let (lo, hi) = figure.y_range();
        assert!(lo < -0.9 && hi > -0.518, "{lo} {hi}");
    }

    #[test]
    fn writes_svg_and_png() {
        let dir = tempfile::tempdir().unwrap();
        let a = evals(&[(0, -0.9), (500, -0.75), (1000, -0.7)]);
        let figure = runs_figure(&[RunLine {
            label: "random[batch=50]".into(),
            domain: "Maze2D[5]",
            evals: &a,
            baseline: Some(-0.88),
            defaults: None,
            references: &[],
        }]);
        let stem = dir.path().join("plots/training");
        figure.write(&stem).unwrap();
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("Maze2D[5]"),
            "{}",
            &svg[..200]
        );
        assert!(svg.contains("uniform random -0.880"));
        let png = std::fs::read(stem.with_extension("png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        assert!(!dir.path().join("plots/training.partial.png").exists());
    }

    #[test]
    fn long_labels_take_fewer_legend_columns() {
        fonts().unwrap();
        // Two runs with baselines of their own: each baseline is labelled with its run.
        let columns = |label: &str| {
            let a = evals(&[(0, -0.9), (1000, -0.7)]);
            let run = |label: &str, baseline| RunLine {
                label: label.into(),
                domain: "Maze2D[5]",
                evals: &a,
                baseline: Some(baseline),
                defaults: None,
                references: &[],
            };
            let figure = runs_figure(&[run(label, -0.88), run("smac", -0.87)]);
            let mut svg = String::new();
            let area = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
            figure.legend_columns(&area).unwrap()
        };
        assert_eq!(columns("smac"), LEGEND_COLUMNS);
        assert!(columns("gc[latent=128, lr=0.0003, min_buffer=100]") < LEGEND_COLUMNS);
        assert_eq!(columns(&"x".repeat(400)), 1);
    }

    #[test]
    fn a_legend_longer_than_the_figure_still_draws() {
        let dir = tempfile::tempdir().unwrap();
        let a = evals(&[(0, -0.9), (1000, -0.7)]);
        let labels: Vec<String> = (0..40)
            .map(|i| format!("gc[latent={i}, lr=0.0003, min_buffer=100]"))
            .collect();
        let runs: Vec<RunLine<'_>> = (labels.iter().enumerate())
            .map(|(i, label)| RunLine {
                label: label.clone(),
                domain: "Maze2D[5]",
                evals: &a,
                baseline: Some(-0.8 - i as f64 / 1000.0),
                defaults: None,
                references: &[],
            })
            .collect();
        let figure = runs_figure(&runs);
        assert_eq!(figure.reference_lines.len() + figure.curves.len(), 80);
        figure.write(&dir.path().join("many")).unwrap();
        assert!(dir.path().join("many.png").is_file());
    }

    #[test]
    fn objectives_at_the_ends_of_the_floats_still_draw() {
        let dir = tempfile::tempdir().unwrap();
        for extreme in [crate::limits::MAX_OBJECTIVE, f64::MAX] {
            let a = evals(&[(0, -extreme), (100, extreme)]);
            let figure = runs_figure(&[RunLine {
                label: "random".into(),
                domain: "Bowl",
                evals: &a,
                baseline: Some(-extreme),
                defaults: None,
                references: &[],
            }]);
            let (lo, hi) = figure.y_range();
            assert!(lo.is_finite() && hi.is_finite() && lo < hi, "{lo} {hi}");
            figure.write(&dir.path().join("extreme")).unwrap();
        }
    }

    #[test]
    fn an_empty_figure_still_draws() {
        let dir = tempfile::tempdir().unwrap();
        runs_figure(&[]).write(&dir.path().join("empty")).unwrap();
        assert!(dir.path().join("empty.png").is_file());
    }
}
