//! Line plots of labelled curves (the long-tether figures): each curve in its own colour, dash
//! pattern and marker, with a legend.

use crate::figures::render;
use crate::{along, line_style, LineStyle, Marker, FONT};
use anyhow::Result;

use plotters::coord::Shift;
use plotters::element::{DashedPathElement, DynElement};
use plotters::prelude::*;
use std::path::Path;

/// One labelled curve of a line plot.
pub struct Curve {
    /// The legend's text of the curve.
    pub label: String,
    /// The curve's points (x, y) in data coordinates, in drawing order.
    pub points: Vec<(f64, f64)>,
}

/// The texts of a line plot: its title and the descriptions of its two axes.
#[derive(Clone, Copy)]
pub struct Labels<'a> {
    /// The plot's title.
    pub title: &'a str,
    /// The x axis's description.
    pub x: &'a str,
    /// The y axis's description.
    pub y: &'a str,
}

/// Writes a line plot to `<name>.png` (and `<name>.svg` when `svg`) in `dir`, atomically.
pub fn save_plot(dir: &Path, name: &str, svg: bool, labels: Labels, curves: &[Curve]) -> Result<()> {
    let Labels {
        title,
        x: x_desc,
        y: y_desc,
    } = labels;
    render(
        dir,
        name,
        (1000, 650),
        svg,
        |r| line_plot(r, title, x_desc, y_desc, curves),
        |r| line_plot(r, title, x_desc, y_desc, curves),
    )
}

fn line_plot<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    curves: &[Curve],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|(x, y)| x.is_finite() && y.is_finite())
    {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 - x0 < 1e-12 {
        x1 = x0 + 1.0;
    }
    if y1 - y0 < 1e-9 * y1.abs().max(1.0) {
        y0 -= 1.0;
        y1 += 1.0;
    }
    let pad = 0.04 * (y1 - y0);
    let fx = crate::axis_formatter(x0, x1);
    let fy = crate::axis_formatter(y0 - pad, y1 + pad);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 20))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .draw()?;
    // Each curve in its own colour, dash pattern and markers (evenly spaced along the drawn
    // curve, staggered between curves so that coinciding curves still show theirs).
    let n = curves.len().max(1) as f64;
    for (i, c) in curves.iter().enumerate() {
        let style = line_style(i);
        let stroke = style.colour.stroke_width(2);
        let pts: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let series = match style.dash {
            None => chart.draw_series(LineSeries::new(pts.iter().copied(), stroke))?,
            Some((dash, gap)) => {
                chart.draw_series(DashedLineSeries::new(pts.iter().copied(), dash, gap, stroke))?
            }
        };
        let series = series.label(c.label.clone());
        // The legend's sample: a stretch of the line with the marker in its middle.
        let fill = style.colour.filled();
        let glyph = move |at: (i32, i32)| EmptyElement::at(at) + legend_line(style);
        match style.marker {
            Marker::None => series.legend(glyph),
            Marker::Circle => series.legend(move |at| glyph(at) + Circle::new((18, 0), 4, fill)),
            Marker::Triangle => series.legend(move |at| glyph(at) + TriangleMarker::new((18, 0), 6, fill)),
            Marker::Square => series.legend(move |at| glyph(at) + Rectangle::new([(14, -4), (22, 4)], fill)),
            Marker::Cross => {
                series.legend(move |at| glyph(at) + Cross::new((18, 0), 5, style.colour.stroke_width(2)))
            }
        };
        let px: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| {
                let (x, y) = chart.backend_coord(p);
                (x as f64, y as f64)
            })
            .collect();
        for (x, y) in along(&px, MARKER_SPACING, MARKER_SPACING * (i as f64 + 0.5) / n) {
            if let Some(m) = marker::<DB>(style, (x.round() as i32, y.round() as i32)) {
                root.draw(&m)?;
            }
        }
    }
    if curves.len() > 1 || curves.iter().any(|c| !c.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .legend_area_size(44)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 15))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// Pixels between two markers along a curve.
const MARKER_SPACING: f64 = 90.0;

/// The marker of `style` centred at `at` (pixels); `None` for a curve without markers.
fn marker<'a, DB: DrawingBackend + 'a>(
    style: LineStyle,
    at: (i32, i32),
) -> Option<DynElement<'a, DB, (i32, i32)>> {
    let e = EmptyElement::at(at);
    let fill = style.colour.filled();
    Some(match style.marker {
        Marker::None => return None,
        Marker::Circle => (e + Circle::new((0, 0), 4, fill)).into_dyn(),
        Marker::Triangle => (e + TriangleMarker::new((0, 0), 6, fill)).into_dyn(),
        Marker::Square => (e + Rectangle::new([(-4, -4), (4, 4)], fill)).into_dyn(),
        Marker::Cross => (e + Cross::new((0, 0), 5, style.colour.stroke_width(2))).into_dyn(),
    })
}

/// The line of a curve's legend sample, 36 pixels from its anchor.
fn legend_line(style: LineStyle) -> DashedPathElement<std::vec::IntoIter<(i32, i32)>, u32> {
    let (dash, gap) = style.dash.unwrap_or((1000, 1));
    DashedPathElement::new(vec![(0, 0), (36, 0)], dash, gap, style.colour.stroke_width(2))
}
