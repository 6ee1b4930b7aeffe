//! AD and PFD heatmaps over the nondimensional design space, like Figs. 2.12–2.15 of the
//! dissertation: L~'0 on the horizontal axis (columns), T~0 on the vertical axis (rows), each grid
//! point a cell shaded from black (0 %) to white (100 %), logarithmic axes where the grid is
//! log-spaced, a labelled shade bar, contour lines at 25, 50 and 75 % (marching squares on the
//! grid, interpolated in the plotted coordinates) and the boundary of full deployment (the 100 %
//! contour: every IP deploys fully, where AD = PFD = 100 %) in red.
//!
//! The same drawing serves the sub-grids of `design` and `identify` (Figs. 2.16–2.17 and 2.23),
//! which add their value in every cell, a frame around the cells meeting the target and marked
//! points (the mission, recommendations, designs); their axes are drawn logarithmic where they are
//! geometric (the design zoom) and linear otherwise.

use crate::figures::{render, render_to};
use crate::{axis_formatter, tick_label, FONT};
use anyhow::Result;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use tetherdyn_analysis::short::design::SubGrid;
use tetherdyn_analysis::short::grid::{Axis, GridResult, GridSpec};

/// Which metric a heatmap shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// Average deployment, %.
    Ad,
    /// Percentage of full deployment, %.
    Pfd,
}

impl Metric {
    fn short(self) -> &'static str {
        match self {
            Metric::Ad => "AD",
            Metric::Pfd => "PFD",
        }
    }

    fn long(self) -> &'static str {
        match self {
            Metric::Ad => "Average deployment AD",
            Metric::Pfd => "Percentage of full deployment PFD",
        }
    }
}

/// Figure size in pixels.
const SIZE: (u32, u32) = (940, 800);
/// Width of the shade bar and legend column.
const SIDE: u32 = 200;

/// Contour levels (%) and their colours; the 100 % level is the full-deployment boundary.
const LEVELS: [(f64, RGBColor); 3] = [
    (25.0, RGBColor(86, 180, 233)),
    (50.0, RGBColor(0, 170, 120)),
    (75.0, RGBColor(230, 159, 0)),
];
const FULL: RGBColor = RGBColor(213, 0, 0);
/// Frame of the sub-grid cells meeting the target, and the marked points.
const TARGET: RGBColor = RGBColor(0, 110, 220);
const MARK: RGBColor = RGBColor(200, 0, 200);

/// A point to mark on a heatmap: (L~'0, T~0) and a short label.
pub struct Mark {
    /// Nondimensional deployment speed L~'0 (horizontal).
    pub nd_speed: f64,
    /// Nondimensional tension T~0 (vertical).
    pub nd_tension: f64,
    /// The label drawn beside the point.
    pub label: String,
}

/// What one heatmap shows, whatever it comes from: the axes (L~'0 columns, T~0 rows), AD and PFD
/// at every point (`[row][column]`) and the optional layers of the sub-grid figures.
struct Plane<'a> {
    speeds: Vec<f64>,
    speed_log: bool,
    tensions: Vec<f64>,
    tension_log: bool,
    ad: Vec<Vec<f64>>,
    pfd: Vec<Vec<f64>>,
    /// Print each point's value in its cell.
    cell_values: bool,
    /// Points meeting a target, framed; `None`: no target.
    meets: Option<Vec<Vec<bool>>>,
    marks: &'a [Mark],
}

impl Plane<'_> {
    fn values(&self, metric: Metric) -> &[Vec<f64>] {
        match metric {
            Metric::Ad => &self.ad,
            Metric::Pfd => &self.pfd,
        }
    }
}

/// Writes `<base>_ad.png` and `<base>_pfd.png` (and `.svg` with `svg`) of `plane` into `dir`,
/// each atomically; `caption(metric)` gives the two caption lines.
fn figures(
    dir: &Path,
    base: &str,
    plane: &Plane,
    caption: impl Fn(Metric) -> [String; 2],
    svg: bool,
) -> Result<()> {
    for (metric, name) in [(Metric::Ad, "ad"), (Metric::Pfd, "pfd")] {
        let caption = caption(metric);
        render(
            dir,
            &format!("{base}_{name}"),
            SIZE,
            svg,
            |r| heatmap(r, plane, metric, &caption),
            |r| heatmap(r, plane, metric, &caption),
        )?;
    }
    Ok(())
}

/// What the heatmaps of a complete grid show: its spec and AD and PFD (%) at every point,
/// `[row = T~0][column = L~'0]`; from a [`GridResult`] ([`GridValues::of`]) or from the arrays
/// of a result already computed (the Python `GridResult`).
#[derive(Debug, Clone, PartialEq)]
pub struct GridValues<'a> {
    /// The grid's spec: the axes and the IPs per point of the caption.
    pub spec: &'a GridSpec,
    /// Average deployment AD (%) at every point.
    pub ad: Vec<Vec<f64>>,
    /// Percentage of full deployment PFD (%) at every point.
    pub pfd: Vec<Vec<f64>>,
}

impl<'a> GridValues<'a> {
    /// AD and PFD of every point of `grid`.
    pub fn of(grid: &'a GridResult) -> Self {
        let (nt, ns) = (grid.spec.nd_tension.points, grid.spec.nd_speed.points);
        let matrix = |f: fn(&tetherdyn_analysis::short::sweep::Summary) -> f64| -> Vec<Vec<f64>> {
            (0..nt)
                .map(|it| (0..ns).map(|is| f(grid.at(it, is))).collect())
                .collect()
        };
        Self {
            spec: &grid.spec,
            ad: matrix(|s| s.ad),
            pfd: matrix(|s| s.pfd),
        }
    }

    /// The plane of the heatmaps: the axes of the spec, no cell values, target or marks.
    fn plane(&self) -> Plane<'static> {
        let spec = self.spec;
        Plane {
            speeds: spec.nd_speed.values(),
            speed_log: spec.nd_speed.log,
            tensions: spec.nd_tension.values(),
            tension_log: spec.nd_tension.log,
            ad: self.ad.clone(),
            pfd: self.pfd.clone(),
            cell_values: false,
            meets: None,
            marks: &[],
        }
    }

    /// The two caption lines of the `metric` heatmap under the first-line `title`.
    fn caption(&self, metric: Metric, title: &str) -> [String; 2] {
        let spec = self.spec;
        let (xa, ya) = (&spec.nd_speed, &spec.nd_tension);
        [
            format!("{} (%) over (L~'0, T~0) - {title}", metric.long()),
            format!(
                "{} x {} grid: T~0 {}, L~'0 {}; {} IPs per point",
                ya.points,
                xa.points,
                axis_note(ya),
                axis_note(xa),
                spec.ips_per_point()
            ),
        ]
    }
}

pub use tetherdyn_analysis::formats::grid_title;

/// Writes `<base>_ad.png` and `<base>_pfd.png` (and `.svg` with `svg`) of a complete grid into
/// `dir`, each atomically; `title` is the first caption line (the mission family, a zoom, ...).
pub fn grid_figures(dir: &Path, base: &str, grid: &GridResult, title: &str, svg: bool) -> Result<()> {
    let values = GridValues::of(grid);
    figures(dir, base, &values.plane(), |m| values.caption(m, title), svg)
}

/// Writes the `metric` heatmap of a complete grid to `path` atomically (PNG, or SVG when `svg`),
/// the same figure as [`grid_figures`]' `<base>_ad` or `<base>_pfd`; `title` is the first caption
/// line ([`grid_title`] for a `grid` run).
pub fn grid_figure(path: &Path, values: &GridValues, metric: Metric, title: &str, svg: bool) -> Result<()> {
    let (plane, caption) = (values.plane(), values.caption(metric, title));
    render_to(
        path,
        SIZE,
        svg,
        |r| heatmap(r, &plane, metric, &caption),
        |r| heatmap(r, &plane, metric, &caption),
    )
}

/// Writes `<base>_ad.png` and `<base>_pfd.png` (and `.svg` with `svg`) of a `design` or
/// `identify` sub-grid: `title` is the first caption line, `marks` the points to mark.
pub fn subgrid_figures(
    dir: &Path,
    base: &str,
    sg: &SubGrid,
    title: &str,
    marks: &[Mark],
    svg: bool,
) -> Result<()> {
    let (nt, ns) = (sg.nd_tension.len(), sg.nd_speed.len());
    let matrix = |f: &dyn Fn(&tetherdyn_analysis::short::design::SubGridPoint) -> f64| -> Vec<Vec<f64>> {
        (0..nt)
            .map(|i| (0..ns).map(|j| f(sg.at(i, j))).collect())
            .collect()
    };
    let plane = Plane {
        speeds: sg.nd_speed.clone(),
        speed_log: log_axis(&sg.nd_speed),
        tensions: sg.nd_tension.clone(),
        tension_log: log_axis(&sg.nd_tension),
        ad: matrix(&|p| p.ad),
        pfd: matrix(&|p| p.pfd),
        cell_values: true,
        meets: Some(
            (0..nt)
                .map(|i| (0..ns).map(|j| sg.at(i, j).meets).collect())
                .collect(),
        ),
        marks,
    };
    let caption = |metric: Metric| {
        [
            title.to_string(),
            format!(
                "{} (%) over the {nt} x {ns} sub-grid (T~0 x L~'0); framed cells meet the target",
                metric.short()
            ),
        ]
    };
    figures(dir, base, &plane, caption, svg)
}

/// Whether a sub-grid axis is drawn logarithmic: at least 3 positive values in a constant ratio
/// spanning a decade or more (a narrower one looks nearly uniform on a linear axis, which has the
/// finer ticks).
fn log_axis(v: &[f64]) -> bool {
    if v.len() < 3 || v[0] <= 0.0 {
        return false;
    }
    let r = v[1] / v[0];
    v[v.len() - 1] / v[0] >= 10.0 && v.windows(2).all(|w| (w[1] / w[0] - r).abs() <= 1e-9 * r)
}

/// Plotted coordinate of an axis value: log10 on log axes.
fn to_u(log: bool, v: f64) -> f64 {
    if log {
        v.log10()
    } else {
        v
    }
}

fn from_u(log: bool, u: f64) -> f64 {
    if log {
        10f64.powf(u)
    } else {
        u
    }
}

/// Cell edges around the plotted coordinates `u` (midpoints; half a spacing beyond the ends).
fn edges(u: &[f64], log: bool) -> Vec<f64> {
    let n = u.len();
    if n == 1 {
        let w = if log { 0.1 } else { (u[0].abs() * 0.05).max(0.05) };
        return vec![u[0] - w, u[0] + w];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(u[0] - (u[1] - u[0]) / 2.0);
    for i in 0..n - 1 {
        e.push((u[i] + u[i + 1]) / 2.0);
    }
    e.push(u[n - 1] + (u[n - 1] - u[n - 2]) / 2.0);
    e
}

/// Tick positions (plotted coordinates) within [lo, hi].
fn ticks(log: bool, lo: f64, hi: f64) -> Vec<f64> {
    if log {
        let mut out = Vec::new();
        for mult in [
            &[1.0, 2.0, 5.0][..],
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0][..],
        ] {
            out.clear();
            for k in (lo.floor() as i32 - 1)..=(hi.ceil() as i32 + 1) {
                for &m in mult {
                    let u = (m * 10f64.powi(k)).log10();
                    if u >= lo && u <= hi {
                        out.push(u);
                    }
                }
            }
            if out.len() >= 3 {
                break;
            }
        }
        return out;
    }
    let raw = (hi - lo) / 6.0;
    if raw.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return vec![lo];
    }
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// Line segments of the `level` contour of `f` (rows = y, columns = x) by marching squares,
/// linear interpolation along cell edges; saddles resolved by the cell-centre mean.
pub fn contour_segments(x: &[f64], y: &[f64], f: &[Vec<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    if x.len() < 2 || y.len() < 2 {
        return out;
    }
    for r in 0..y.len() - 1 {
        for c in 0..x.len() - 1 {
            // Corners counter-clockwise from bottom-left.
            let p = [
                (x[c], y[r]),
                (x[c + 1], y[r]),
                (x[c + 1], y[r + 1]),
                (x[c], y[r + 1]),
            ];
            let v = [f[r][c], f[r][c + 1], f[r + 1][c + 1], f[r + 1][c]];
            let inside: Vec<bool> = v.iter().map(|&a| a >= level).collect();
            let case = inside
                .iter()
                .enumerate()
                .fold(0usize, |acc, (i, &b)| acc | ((b as usize) << i));
            // Edge k joins corner k and corner k+1.
            let at = |k: usize| {
                let (a, b) = (k, (k + 1) % 4);
                let t = ((level - v[a]) / (v[b] - v[a])).clamp(0.0, 1.0);
                (p[a].0 + t * (p[b].0 - p[a].0), p[a].1 + t * (p[b].1 - p[a].1))
            };
            let centre_in = (v[0] + v[1] + v[2] + v[3]) / 4.0 >= level;
            let pairs: &[(usize, usize)] = match case {
                0 | 15 => &[],
                1 | 14 => &[(3, 0)],
                2 | 13 => &[(0, 1)],
                3 | 12 => &[(3, 1)],
                4 | 11 => &[(1, 2)],
                6 | 9 => &[(0, 2)],
                7 | 8 => &[(3, 2)],
                5 if centre_in => &[(0, 1), (2, 3)],
                5 => &[(3, 0), (1, 2)],
                10 if centre_in => &[(3, 0), (1, 2)],
                _ => &[(0, 1), (2, 3)],
            };
            for &(a, b) in pairs {
                out.push([at(a), at(b)]);
            }
        }
    }
    out
}

/// One contour drawn on a heatmap: a level of the metric (`None`: the full-deployment
/// boundary), its line and its segments (never empty).
struct Contour {
    level: Option<f64>,
    colour: RGBColor,
    width: u32,
    segments: Vec<[(f64, f64); 2]>,
}

/// The contours of a heatmap that some cell crosses, in legend order: the 25/50/75 % levels of
/// `values`, then the boundary of full deployment (PFD = 100 %) from `pfd`; a level with no
/// segment of positive length is left out, so the legend lists only what is drawn.
fn contour_layers(x: &[f64], y: &[f64], values: &[Vec<f64>], pfd: &[Vec<f64>]) -> Vec<Contour> {
    let drawn = |mut s: Vec<[(f64, f64); 2]>| {
        s.retain(|[a, b]| a != b);
        s
    };
    let mut out: Vec<Contour> = LEVELS
        .iter()
        .map(|&(level, colour)| Contour {
            level: Some(level),
            colour,
            width: 2,
            segments: drawn(contour_segments(x, y, values, level)),
        })
        .collect();
    // Full deployment at every IP (PFD = 100 %, hence AD = 100 %): the boundary of that set,
    // half-way between a full point and its not-full neighbour.
    let full: Vec<Vec<f64>> = pfd
        .iter()
        .map(|row| row.iter().map(|&p| if p >= 100.0 { 1.0 } else { 0.0 }).collect())
        .collect();
    out.push(Contour {
        level: None,
        colour: FULL,
        width: 3,
        segments: drawn(contour_segments(x, y, &full, 0.5)),
    });
    out.retain(|c| !c.segments.is_empty());
    out
}

fn grey(v: f64) -> RGBColor {
    let g = (v.clamp(0.0, 100.0) / 100.0 * 255.0).round() as u8;
    RGBColor(g, g, g)
}

/// The caption's note on one axis: `[min, max] log|linear`, or `= value` for a one-point axis.
fn axis_note(a: &Axis) -> String {
    if a.points == 1 {
        return format!("= {}", a.min);
    }
    format!(
        "[{}, {}] {}",
        tick_label(a.min),
        tick_label(a.max),
        if a.log { "log" } else { "linear" }
    )
}

/// One heatmap of `metric` over the plane, under the two `caption` lines.
fn heatmap<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    plane: &Plane,
    metric: Metric,
    caption: &[String; 2],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (top, rest) = root.split_vertically(58);
    for (i, line) in caption.iter().enumerate() {
        top.draw(&Text::new(
            line.clone(),
            (20, 8 + 24 * i as i32),
            (FONT, if i == 0 { 18 } else { 14 }),
        ))?;
    }
    let (plot_area, side) = rest.split_horizontally(SIZE.0 - SIDE);

    let (lx, ly) = (plane.speed_log, plane.tension_log);
    let ux: Vec<f64> = plane.speeds.iter().map(|&v| to_u(lx, v)).collect();
    let uy: Vec<f64> = plane.tensions.iter().map(|&v| to_u(ly, v)).collect();
    let ex = edges(&ux, lx);
    let ey = edges(&uy, ly);
    let (x0, x1) = (ex[0], ex[ex.len() - 1]);
    let (y0, y1) = (ey[0], ey[ey.len() - 1]);
    let kx = ticks(lx, x0, x1);
    let ky = ticks(ly, y0, y1);
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(15)
        .margin_right(25)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    // Axis descriptions by plotters; ticks and labels drawn below (log axes need their own).
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(0)
        .y_labels(0)
        .x_desc(if lx {
            "L~'0, nondimensional initial speed (log scale)"
        } else {
            "L~'0, nondimensional initial speed"
        })
        .y_desc(if ly {
            "T~0, nondimensional tension (log scale)"
        } else {
            "T~0, nondimensional tension"
        })
        .axis_desc_style((FONT, 16))
        .draw()?;
    let label = TextStyle::from((FONT, 14).into_font());
    // The shared tick labels: as they are on a log axis, one notation per linear axis.
    let axis_label = |log: bool, lo: f64, hi: f64| -> Box<dyn Fn(f64) -> String> {
        if log {
            Box::new(|u| tick_label(from_u(true, u)))
        } else {
            let f = axis_formatter(lo, hi);
            Box::new(move |u| f(&u))
        }
    };
    let (label_x, label_y) = (axis_label(lx, x0, x1), axis_label(ly, y0, y1));
    for &u in &kx {
        let (px, py) = chart.backend_coord(&(u, y0));
        root.draw(&PathElement::new(
            vec![(px, py), (px, py + 6)],
            BLACK.stroke_width(1),
        ))?;
        root.draw(&Text::new(
            label_x(u),
            (px, py + 9),
            label.pos(Pos::new(HPos::Center, VPos::Top)),
        ))?;
    }
    for &u in &ky {
        let (px, py) = chart.backend_coord(&(x0, u));
        root.draw(&PathElement::new(
            vec![(px - 6, py), (px, py)],
            BLACK.stroke_width(1),
        ))?;
        root.draw(&Text::new(
            label_y(u),
            (px - 9, py),
            label.pos(Pos::new(HPos::Right, VPos::Center)),
        ))?;
    }

    let (nt, ns) = (uy.len(), ux.len());
    let values = plane.values(metric);
    chart.draw_series((0..nt).flat_map(|it| {
        let (ex, ey) = (&ex, &ey);
        (0..ns).map(move |is| {
            Rectangle::new(
                [(ex[is], ey[it]), (ex[is + 1], ey[it + 1])],
                grey(values[it][is]).filled(),
            )
        })
    }))?;
    // Smallest cell in pixels: sizes the value labels and the markers.
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let cell_px = |e: &[f64], span: f64, px: u32| {
        e.windows(2)
            .map(|w| (w[1] - w[0]) / span * px as f64)
            .fold(f64::INFINITY, f64::min)
    };
    let cell = cell_px(&ex, x1 - x0, pw).min(cell_px(&ey, y1 - y0, ph));
    if let Some(meets) = &plane.meets {
        chart.draw_series((0..nt).flat_map(|it| {
            let (ex, ey) = (&ex, &ey);
            (0..ns).filter(move |&is| meets[it][is]).map(move |is| {
                let (dx, dy) = (0.04 * (ex[is + 1] - ex[is]), 0.04 * (ey[it + 1] - ey[it]));
                Rectangle::new(
                    [(ex[is] + dx, ey[it] + dy), (ex[is + 1] - dx, ey[it + 1] - dy)],
                    TARGET.stroke_width(3),
                )
            })
        }))?;
    }
    // Contours (only those that some cell crosses), then the cell values over them: each on a
    // small opaque box in its cell's shade, so no contour line runs through a value.
    let contours = contour_layers(&ux, &uy, values, &plane.pfd);
    for c in &contours {
        chart.draw_series(
            c.segments
                .iter()
                .map(|s| PathElement::new(s.to_vec(), c.colour.stroke_width(c.width))),
        )?;
    }
    if plane.cell_values && cell >= 16.0 {
        let cells = Cells {
            ux: &ux,
            uy: &uy,
            ex: &ex,
            ey: &ey,
        };
        draw_cell_values(&root, &chart, &cells, values, cell)?;
    }
    draw_marks(&root, &chart, plane, (lx, ly), cell)?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(x0, y0), (x1, y1)],
        BLACK.stroke_width(1),
    )))?;

    draw_side(&side, metric, &contours, plane)?;
    root.present()?;
    Ok(())
}

/// The heatmap's chart: the plotted coordinates (u, v) of [`to_u`] on both axes.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The cells in plotted coordinates: centres (`ux`, `uy`) and edges (`ex`, `ey`).
struct Cells<'a> {
    ux: &'a [f64],
    uy: &'a [f64],
    ex: &'a [f64],
    ey: &'a [f64],
}

/// Every cell's value (`values[it][is]`) on a small opaque box in its cell's shade, so that no
/// contour line runs through a value; `cell` the smallest cell in pixels.
fn draw_cell_values<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    cells: &Cells<'_>,
    values: &[Vec<f64>],
    cell: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let Cells { ux, uy, ex, ey } = *cells;
    let (nt, ns) = (uy.len(), ux.len());
    let size = if cell >= 40.0 { 12 } else { 9 };
    for it in 0..nt {
        for is in 0..ns {
            let v = values[it][is];
            let text = format!("{v:.0}");
            let style = TextStyle::from((FONT, size).into_font())
                .color(if v > 55.0 { &BLACK } else { &WHITE })
                .pos(Pos::new(HPos::Center, VPos::Center));
            let (w, h) = root.estimate_text_size(&text, &style)?;
            let (px, py) = chart.backend_coord(&(ux[is], uy[it]));
            // The box stays inside the cell, clear of the target frame at its edge.
            let (ax, ay) = chart.backend_coord(&(ex[is], ey[it]));
            let (bx, by) = chart.backend_coord(&(ex[is + 1], ey[it + 1]));
            let inset = (0.04 * (bx - ax) as f64) as i32 + 3;
            let (half_w, half_h) = (w as i32 / 2 + 3, h as i32 / 2 + 2);
            let boxed = [
                ((px - half_w).max(ax + inset), (py - half_h).max(by + inset)),
                ((px + half_w).min(bx - inset), (py + half_h).min(ay - inset)),
            ];
            root.draw(&Rectangle::new(boxed, grey(v).filled()))?;
            root.draw(&Text::new(text, (px, py), style))?;
        }
    }
    Ok(())
}

/// The plane's marked points inside the plotted range, each labelled on white above its circle
/// (below it at the top edge), kept inside the plot; `(lx, ly)`: log axes; `cell` the smallest
/// cell in pixels.
fn draw_marks<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    plane: &Plane,
    (lx, ly): (bool, bool),
    cell: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let (x0, x1, y0, y1) = (xr.start, xr.end, yr.start, yr.end);
    let radius = (0.3 * cell).clamp(4.0, 16.0) as i32;
    let mark_style = TextStyle::from((FONT, if cell < 40.0 { 11 } else { 13 }).into_font()).color(&MARK);
    let (left, top) = chart.backend_coord(&(x0, y1));
    let (right, _) = chart.backend_coord(&(x1, y0));
    for m in plane.marks {
        let (u, v) = (to_u(lx, m.nd_speed), to_u(ly, m.nd_tension));
        if !((x0..=x1).contains(&u) && (y0..=y1).contains(&v)) {
            continue;
        }
        let (px, py) = chart.backend_coord(&(u, v));
        root.draw(&Circle::new((px, py), radius, MARK.stroke_width(3)))?;
        let (w, h) = root.estimate_text_size(&m.label, &mark_style)?;
        let (w, h) = (w as i32, h as i32);
        let tx = (px - w / 2).clamp(left + 3, (right - 3 - w).max(left + 3));
        let ty = if py - radius - 4 - h >= top + 2 {
            py - radius - 4 - h
        } else {
            py + radius + 4
        };
        root.draw(&Rectangle::new(
            [(tx - 2, ty - 1), (tx + w + 2, ty + h + 1)],
            WHITE.filled(),
        ))?;
        root.draw(&Text::new(m.label.clone(), (tx, ty), mark_style.clone()))?;
    }
    Ok(())
}

/// The side panel: the shade bar (0 %, black, at the bottom to 100 %, white, at the top) and the
/// legend of the contours drawn, the target frame and the marked points.
fn draw_side<DB: DrawingBackend>(
    side: &DrawingArea<DB, Shift>,
    metric: Metric,
    contours: &[Contour],
    plane: &Plane,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    // Shade bar: 0 % (black, bottom) to 100 % (white, top).
    let (bx0, bx1, by0, by1) = (24, 54, 70, 440);
    side.draw(&Text::new(
        format!("{} (%)", metric.short()),
        (bx0, 40),
        (FONT, 16),
    ))?;
    let steps = 100;
    for k in 0..steps {
        let ya = by1 - (by1 - by0) * k / steps;
        let yb = by1 - (by1 - by0) * (k + 1) / steps;
        let v = 100.0 * (k as f64 + 0.5) / steps as f64;
        side.draw(&Rectangle::new([(bx0, yb), (bx1, ya)], grey(v).filled()))?;
    }
    side.draw(&Rectangle::new([(bx0, by0), (bx1, by1)], BLACK.stroke_width(1)))?;
    for t in [0, 25, 50, 75, 100] {
        let y = by1 - (by1 - by0) * t / 100;
        side.draw(&PathElement::new(
            vec![(bx1, y), (bx1 + 6, y)],
            BLACK.stroke_width(1),
        ))?;
        side.draw(&Text::new(format!("{t}"), (bx1 + 10, y - 7), (FONT, 13)))?;
    }
    // Legend of the contour lines drawn (a level no cell crosses is not listed).
    let mut y = 480;
    if !contours.is_empty() {
        side.draw(&Text::new("contours".to_string(), (bx0 - 10, y), (FONT, 14)))?;
        y += 26;
    }
    for c in contours {
        side.draw(&PathElement::new(
            vec![(bx0 - 10, y + 7), (bx0 + 20, y + 7)],
            c.colour.stroke_width(c.width),
        ))?;
        let lines: Vec<String> = match c.level {
            Some(level) => vec![format!("{level:.0} %")],
            None => ["100 %: full", "deployment at", "every IP"]
                .map(String::from)
                .to_vec(),
        };
        for (k, line) in lines.iter().enumerate() {
            side.draw(&Text::new(
                line.clone(),
                (bx0 + 28, y + 16 * k as i32),
                (FONT, 13),
            ))?;
        }
        y += if lines.len() > 1 { 60 } else { 24 };
    }
    if !contours.is_empty() && contours.last().is_some_and(|c| c.level.is_some()) {
        y += 12;
    }
    if plane.meets.is_some() {
        side.draw(&Rectangle::new(
            [(bx0 - 8, y), (bx0 + 18, y + 16)],
            TARGET.stroke_width(3),
        ))?;
        side.draw(&Text::new("meets the".to_string(), (bx0 + 28, y), (FONT, 13)))?;
        side.draw(&Text::new("target".to_string(), (bx0 + 28, y + 16), (FONT, 13)))?;
        y += 42;
    }
    if !plane.marks.is_empty() {
        side.draw(&Circle::new((bx0 + 5, y + 8), 8, MARK.stroke_width(3)))?;
        side.draw(&Text::new("marked point".to_string(), (bx0 + 28, y), (FONT, 13)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_grid_figure_is_the_same_file_as_the_pair() {
        use tetherdyn_analysis::short::sweep::Summary;
        let spec = GridSpec {
            nd_tension: Axis {
                min: 0.1,
                max: 10.0,
                points: 4,
                log: true,
            },
            nd_speed: Axis {
                min: 0.5,
                max: 2.0,
                points: 3,
                log: false,
            },
            nd_k: Some(0.5),
            ..GridSpec::default()
        };
        let points = (0..spec.len()).map(|i| {
            let v = 100.0 * i as f64 / spec.len() as f64;
            let s = Summary {
                ad: v,
                pfd: v / 2.0,
                ..Summary::default()
            };
            (i, s)
        });
        let grid = GridResult::from_points(spec, points).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let title = grid_title(&spec);
        assert_eq!(title, "quadratic friction, k~ = 0.5");
        grid_figures(dir.path(), "grid", &grid, &title, true).unwrap();
        let values = GridValues::of(&grid);
        for (metric, name) in [(Metric::Ad, "ad"), (Metric::Pfd, "pfd")] {
            for ext in ["png", "svg"] {
                let one = dir.path().join(format!("one_{name}.{ext}"));
                grid_figure(&one, &values, metric, &title, ext == "svg").unwrap();
                let pair = dir.path().join(format!("grid_{name}.{ext}"));
                let (a, b) = (std::fs::read(&one).unwrap(), std::fs::read(&pair).unwrap());
                assert!(a.len() > 1000 && a == b, "{}", pair.display());
            }
        }
    }

    #[test]
    fn marching_squares_finds_a_straight_contour() {
        // f = x on a 3 x 3 grid: the 0.5 contour is the vertical line x = 0.5.
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, 1.0, 2.0];
        let f: Vec<Vec<f64>> = y.iter().map(|_| x.to_vec()).collect();
        let segs = contour_segments(&x, &y, &f, 0.5);
        assert_eq!(segs.len(), 2);
        for s in segs {
            for (px, _) in s {
                assert!((px - 0.5).abs() < 1e-12);
            }
        }
        assert!(contour_segments(&x, &y, &f, 5.0).is_empty());
    }

    #[test]
    fn sub_grid_axes_are_log_when_geometric_over_a_decade() {
        use tetherdyn_analysis::short::design::{linspace, zoom_axis};
        assert!(log_axis(&zoom_axis(5.0, 10.0, 9)));
        assert!(!log_axis(&zoom_axis(5.0, 1.25, 9)));
        assert!(!log_axis(&linspace(1.0, 20.0, 9)));
        assert!(!log_axis(&[1.0, 10.0]));
    }

    #[test]
    fn one_point_axis_is_labelled_with_its_value() {
        let mut a = Axis {
            min: 0.1,
            max: 220.0,
            points: 30,
            log: true,
        };
        assert_eq!(axis_note(&a), "[0.1, 220] log");
        a.points = 1;
        a.max = 0.1;
        assert_eq!(axis_note(&a), "= 0.1");
    }

    #[test]
    fn legend_lists_only_the_contours_some_cell_crosses() {
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, 1.0];
        let levels = |f: &[Vec<f64>], pfd: &[Vec<f64>]| -> Vec<Option<f64>> {
            contour_layers(&x, &y, f, pfd).iter().map(|c| c.level).collect()
        };
        // 40 .. 60: only the 50 % level is crossed; no point is full.
        let f = vec![vec![40.0, 50.0, 60.0]; 2];
        let none = vec![vec![0.0; 3]; 2];
        assert_eq!(levels(&f, &none), [Some(50.0)]);
        // 20 .. 100 with full points: 25, 50, 75 and the full-deployment boundary.
        let f = vec![vec![20.0, 60.0, 100.0]; 2];
        let pfd = vec![vec![0.0, 10.0, 100.0]; 2];
        assert_eq!(levels(&f, &pfd), [Some(25.0), Some(50.0), Some(75.0), None]);
        // Everything full: no contour at all (the boundary would be outside the grid).
        let f = vec![vec![100.0; 3]; 2];
        assert!(levels(&f, &f).is_empty());
        // A level touched only at a corner (a zero-length segment) is not drawn.
        let f = vec![vec![10.0, 20.0, 25.0], vec![10.0, 20.0, 20.0]];
        assert!(levels(&f, &none).is_empty(), "{:?}", levels(&f, &none));
    }

    #[test]
    fn ticks_are_inside_and_labels_short() {
        let t = ticks(true, (0.1f64).log10(), (220f64).log10());
        assert!(t.len() >= 5);
        let labels: Vec<String> = t.iter().map(|&u| tick_label(from_u(true, u))).collect();
        assert!(
            labels.contains(&"0.1".to_string()) && labels.contains(&"200".to_string()),
            "{labels:?}"
        );
        let l = ticks(false, -3.7, 223.8);
        assert!(
            l.iter().all(|&v| (-3.7..=223.8).contains(&v)) && l.len() >= 4,
            "{l:?}"
        );
    }
}
