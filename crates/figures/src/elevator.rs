//! The taper-profile figure of `elevator`: cross-section area ratio against altitude, one curve
//! per material, with the synchronous altitude marked.

use crate::{init_fonts, FONT, PALETTE};
use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// (label, points (altitude_km, area_ratio)) of one curve of the figure.
pub type Curve = (String, Vec<(f64, f64)>);

/// Draws the taper-profile figure into `path` (PNG, or SVG when `svg`): `curves` over altitude,
/// the synchronous altitude `sync_alt_m` (m) marked, `title` above.
pub fn draw_figure(path: &Path, svg: bool, title: &str, curves: &[Curve], sync_alt_m: f64) -> Result<()> {
    init_fonts();
    let size = (1000, 650);
    if svg {
        draw_on(
            SVGBackend::new(path, size).into_drawing_area(),
            title,
            curves,
            sync_alt_m,
        )
    } else {
        draw_on(
            BitMapBackend::new(path, size).into_drawing_area(),
            title,
            curves,
            sync_alt_m,
        )
    }
}

fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    curves: &[Curve],
    sync_alt_m: f64,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Debug| anyhow!("figure: {e:?}");
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let font = FONT;
    let x_max = curves
        .iter()
        .flat_map(|c| c.1.iter().map(|p| p.0))
        .fold(0.0_f64, f64::max);
    let (mut y_min, mut y_max) = (f64::INFINITY, 0.0_f64);
    for (_, pts) in curves {
        for &(_, y) in pts {
            y_min = y_min.min(y);
            y_max = y_max.max(y);
        }
    }
    let y_min = y_min.min(1.0) * 0.8;
    let y_max = (y_max * 2.0).max(3.0);
    // Linear altitudes; the logarithmic area ratio takes the plain tick label (1, 10, ..., 1e5).
    let fx = crate::axis_formatter(0.0, x_max);
    let fy = |v: &f64| crate::tick_label(*v);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (font, 24))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..x_max, (y_min..y_max).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("altitude (km)")
        .y_desc("A(r) / A(surface)")
        .label_style((font, 15))
        .axis_desc_style((font, 17))
        .y_label_formatter(&fy)
        .x_label_formatter(&fx)
        .draw()
        .map_err(|e| err(&e))?;
    let sync_km = sync_alt_m / 1e3;
    chart
        .draw_series(DashedLineSeries::new(
            vec![(sync_km, y_min), (sync_km, y_max)],
            6,
            4,
            BLACK.mix(0.6).stroke_width(1),
        ))
        .map_err(|e| err(&e))?
        .label(format!("synchronous orbit ({sync_km:.0} km)"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], BLACK.mix(0.6)));
    for (i, (label, pts)) in curves.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((font, 15))
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
