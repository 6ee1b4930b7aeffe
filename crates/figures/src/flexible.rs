//! The figures of one flexible-tether run (`deploy --model flexible`): the tether's shape in the
//! orbital frame at several snapshots (in-plane: along track y against radial x; out of plane:
//! orbit normal z against radial x), and length, exit speed and the end tensions against time.

use crate::{axis_formatter, init_fonts, FONT, PALETTE};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;
use tetherdyn_analysis::flexible::{FlexSample, FlexSnapshot};

/// Snapshots drawn in the shape figure.
const SHAPES: usize = 8;

/// The tether's shape figure.
pub struct ShapeFigure<'a> {
    /// The run's shape snapshots (a few, evenly spread, are drawn).
    pub snapshots: &'a [FlexSnapshot],
    /// The mission's label (the title).
    pub label: &'a str,
}

/// Snapshots evenly spread over the run (always the last one).
fn picked(s: &[FlexSnapshot]) -> Vec<&FlexSnapshot> {
    if s.len() <= SHAPES {
        return s.iter().collect();
    }
    (0..SHAPES)
        .map(|k| &s[(k * (s.len() - 1)) / (SHAPES - 1)])
        .collect()
}

/// Range of `v` padded by 5 % (1 either side when flat).
fn padded(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    if lo > hi {
        return (-1.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-6);
    (lo - pad, hi + pad)
}

impl ShapeFigure<'_> {
    /// Draws into `path` (PNG, or SVG when `svg`).
    pub fn draw(&self, path: &Path, svg: bool) -> Result<()> {
        init_fonts();
        if svg {
            self.draw_on(SVGBackend::new(path, (1200, 650)).into_drawing_area())
        } else {
            self.draw_on(BitMapBackend::new(path, (1200, 650)).into_drawing_area())
        }
    }

    fn draw_on<DB: DrawingBackend>(&self, root: DrawingArea<DB, plotters::coord::Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!("{}: tether shape in the orbital frame (from A)", self.label),
            (FONT, 15),
        )?;
        let panels = root.split_evenly((1, 2));
        let snaps = picked(self.snapshots);
        let km = |v: f64| v / 1e3;
        let (xlo, xhi) = padded(snaps.iter().flat_map(|s| s.positions_m.iter().map(|p| km(p[0]))));
        // (horizontal coordinate index, its axis name)
        for (area, (h, name)) in panels
            .iter()
            .zip([(1usize, "y along track (km)"), (2usize, "z orbit normal (km)")])
        {
            let (mut hlo, mut hhi) =
                padded(snaps.iter().flat_map(|s| s.positions_m.iter().map(|p| km(p[h]))));
            // Out of plane: at least a tenth of the radial span either side, so that a planar
            // run shows as a straight line rather than rounding noise blown up.
            if h == 2 {
                let half = (0.1 * (xhi - xlo)).max(hlo.abs()).max(hhi.abs());
                (hlo, hhi) = (-half, half);
            }
            let fx = axis_formatter(hlo, hhi);
            let fy = axis_formatter(xlo, xhi);
            let mut chart = ChartBuilder::on(area)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(65)
                .caption(if h == 1 { "in plane" } else { "out of plane" }, (FONT, 14))
                .build_cartesian_2d(hlo..hhi, xlo..xhi)?;
            chart
                .configure_mesh()
                .x_desc(name)
                .y_desc("x radial out (km)")
                .x_label_formatter(&fx)
                .y_label_formatter(&fy)
                .label_style((FONT, 13))
                .axis_desc_style((FONT, 14))
                .draw()?;
            for (k, s) in snaps.iter().enumerate() {
                let c = PALETTE[k % PALETTE.len()];
                let pts: Vec<(f64, f64)> = s.positions_m.iter().map(|p| (km(p[h]), km(p[0]))).collect();
                let series = chart.draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?;
                if h == 1 {
                    series
                        .label(format!(
                            "t = {} min",
                            tetherdyn_analysis::numfmt::num_sig(s.t_s / 60.0, 1, 3)
                        ))
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
                }
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 2, c.filled())))?;
            }
            if h == 1 {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK.mix(0.3))
                    .label_font((FONT, 12))
                    .position(SeriesLabelPosition::UpperLeft)
                    .draw()?;
            }
        }
        root.present()?;
        Ok(())
    }
}

/// Length, exit speed and tensions against time.
pub struct HistoryFigure<'a> {
    /// The run's samples over time.
    pub samples: &'a [FlexSample],
    /// The mission's label (the title).
    pub label: &'a str,
    /// Full length Lf, m.
    pub length_m: f64,
}

type Getter = fn(&FlexSample) -> f64;

/// The samples with theta made continuous (multiples of 360 deg removed between neighbours), so
/// that a libration about B below A (theta = 180) is not drawn as jumps between +180 and -180.
fn unwrapped(samples: &[FlexSample]) -> Vec<FlexSample> {
    let mut out = samples.to_vec();
    for i in 1..out.len() {
        let d = out[i].theta_deg - out[i - 1].theta_deg;
        out[i].theta_deg -= 360.0 * (d / 360.0).round();
    }
    out
}

impl HistoryFigure<'_> {
    /// Draws into `path` (PNG, or SVG when `svg`).
    pub fn draw(&self, path: &Path, svg: bool) -> Result<()> {
        init_fonts();
        let samples = unwrapped(self.samples);
        let fig = HistoryFigure {
            samples: &samples,
            ..*self
        };
        if svg {
            fig.draw_on(SVGBackend::new(path, (900, 1100)).into_drawing_area())
        } else {
            fig.draw_on(BitMapBackend::new(path, (900, 1100)).into_drawing_area())
        }
    }

    fn draw_on<DB: DrawingBackend>(&self, root: DrawingArea<DB, plotters::coord::Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!(
                "{} (Lf = {} km)",
                self.label,
                tetherdyn_analysis::numfmt::short(self.length_m / 1e3)
            ),
            (FONT, 15),
        )?;
        let panels: Vec<(&str, Vec<(&str, Getter)>)> = vec![
            (
                "length (km)",
                vec![
                    ("paid out", |s| s.length_deployed_m / 1e3),
                    ("distance A-B", |s| s.distance_ab_m / 1e3),
                ],
            ),
            ("exit speed (m/s)", vec![("exit speed", |s| s.exit_speed_m_s)]),
            (
                "tension (N)",
                vec![("at A", |s| s.tension_a_n), ("at B", |s| s.tension_b_n)],
            ),
            (
                "angle (deg)",
                vec![
                    ("theta (180 = B below A)", |s| s.theta_deg),
                    ("phi", |s| s.phi_deg),
                ],
            ),
        ];
        let areas = root.split_evenly((panels.len(), 1));
        let x = |s: &FlexSample| s.t_s / 60.0;
        let x_end = self.samples.last().map(x).unwrap_or(1.0).max(1e-9);
        for (area, (name, curves)) in areas.iter().zip(&panels) {
            let (lo, hi) = padded(curves.iter().flat_map(|(_, f)| self.samples.iter().map(f)));
            let fx = axis_formatter(0.0, x_end);
            let fy = axis_formatter(lo, hi);
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .x_label_area_size(38)
                .y_label_area_size(65)
                .build_cartesian_2d(0.0..x_end, lo..hi)?;
            chart
                .configure_mesh()
                .x_desc("time (min)")
                .y_desc(*name)
                .x_label_formatter(&fx)
                .y_label_formatter(&fy)
                .label_style((FONT, 13))
                .axis_desc_style((FONT, 14))
                .draw()?;
            for (k, (label, f)) in curves.iter().enumerate() {
                let c = PALETTE[k % PALETTE.len()];
                chart
                    .draw_series(LineSeries::new(
                        self.samples.iter().map(|s| (x(s), f(s))),
                        c.stroke_width(2),
                    ))?
                    .label(*label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
            }
            if curves.len() > 1 {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK.mix(0.3))
                    .label_font((FONT, 12))
                    .position(SeriesLabelPosition::UpperLeft)
                    .draw()?;
            }
        }
        root.present()?;
        Ok(())
    }
}
