//! The figure of one deployment (`deploy`): L, theta, phi against time, with L' and the tension
//! for laws other than constant friction.

use crate::{init_fonts, FONT};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;
use tetherdyn_analysis::short::deploy::TrajectoryRow as Row;

/// The time-history figure: L, theta, phi; with L', tension for laws other than constant.
pub struct Figure<'a> {
    /// The run's time series.
    pub rows: &'a [Row],
    /// The mission's label (the title).
    pub label: &'a str,
    /// The initial in-plane angle theta0, degrees (the title).
    pub theta: f64,
    /// The initial out-of-plane angle phi0, degrees (the title).
    pub phi: f64,
    /// Draw L' and the tension too (laws other than constant friction, the stick-slip brake).
    pub with_tension: bool,
    /// Time (t~) of the end event when the run went on after it (feedback settle window).
    pub marker: Option<f64>,
}

type Getter = Box<dyn Fn(&Row) -> f64>;

impl Figure<'_> {
    /// Draws the figure into `path` (PNG, or SVG when `svg`).
    pub fn draw(&self, path: &Path, svg: bool) -> Result<()> {
        init_fonts();
        let h = if self.with_tension { 1250 } else { 900 };
        if svg {
            self.draw_on(SVGBackend::new(path, (900, h)).into_drawing_area())
        } else {
            self.draw_on(BitMapBackend::new(path, (900, h)).into_drawing_area())
        }
    }

    fn draw_on<DB: DrawingBackend>(&self, root: DrawingArea<DB, plotters::coord::Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!("{}; IP ({}°, {}°)", self.label, self.theta, self.phi),
            (FONT, 16),
        )?;
        let dimensional = self.rows.first().is_some_and(|r| r.t_s.is_some());
        let (x_name, x): (&str, Getter) = if dimensional {
            ("time (min)", Box::new(|r: &Row| r.t_s.unwrap_or(0.0) / 60.0))
        } else {
            ("nondimensional time t~ = Omega t", Box::new(|r: &Row| r.t_nd))
        };
        let mut series: Vec<(&str, Getter)> = Vec::new();
        if dimensional {
            series.push(("L (km)", Box::new(|r: &Row| r.length_m.unwrap_or(0.0) / 1e3)));
        } else {
            series.push(("L / Lf (%)", Box::new(|r: &Row| 100.0 * r.length_frac)));
        }
        if self.with_tension {
            if dimensional {
                series.push(("L' (m/s)", Box::new(|r: &Row| r.length_rate_m_s.unwrap_or(0.0))));
                series.push(("tension (N)", Box::new(|r: &Row| r.tension_n.unwrap_or(0.0))));
            } else {
                series.push(("L~'", Box::new(|r: &Row| r.length_rate_nd)));
                series.push(("tension T~", Box::new(|r: &Row| r.tension_nd)));
            }
        }
        series.push(("theta (deg)", Box::new(|r: &Row| r.theta_deg)));
        series.push(("phi (deg)", Box::new(|r: &Row| r.phi_deg)));
        let panels = root.split_evenly((series.len(), 1));
        let x_end = self.rows.last().map(&x).unwrap_or(1.0).max(1e-9);
        let marker_x = self
            .marker
            .and_then(|tm| self.rows.iter().find(|r| r.t_nd >= tm).map(&x));
        for (area, (name, f)) in panels.iter().zip(series.iter()) {
            let (mut lo, mut hi) = self
                .rows
                .iter()
                .map(f)
                .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
            if hi - lo < 1e-9 {
                lo -= 1.0;
                hi += 1.0;
            }
            let pad = 0.05 * (hi - lo);
            let fx = crate::axis_formatter(0.0, x_end);
            let fy = crate::axis_formatter(lo - pad, hi + pad);
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(65)
                .build_cartesian_2d(0.0..x_end, (lo - pad)..(hi + pad))?;
            chart
                .configure_mesh()
                .x_desc(x_name)
                .y_desc(*name)
                .x_label_formatter(&fx)
                .y_label_formatter(&fy)
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 15))
                .draw()?;
            if lo < 0.0 && hi > 0.0 && *name != "phi (deg)" && *name != "theta (deg)" {
                chart.draw_series(LineSeries::new([(0.0, 0.0), (x_end, 0.0)], BLACK.mix(0.4)))?;
            }
            if let Some(xm) = marker_x {
                chart.draw_series(LineSeries::new(
                    [(xm, lo - pad), (xm, hi + pad)],
                    RED.mix(0.6).stroke_width(1),
                ))?;
            }
            chart.draw_series(LineSeries::new(
                self.rows.iter().map(|r| (x(r), f(r))),
                BLUE.stroke_width(2),
            ))?;
        }
        root.present()?;
        Ok(())
    }
}
