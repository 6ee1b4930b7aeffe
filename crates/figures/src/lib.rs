//! Every figure of tetherdyn, drawn from the library's results (`tetherdyn_analysis`): used by
//! the CLI (`tetherdyn`) and the Python package (`to_png`), so both write the same bytes.
//!
//! The modules: [`figures`] (deployment maps and the rendering of one figure to PNG and SVG),
//! [`deploy`] (one deployment's time history), [`flexible`] (a flexible tether's shape and time
//! history), [`elevator`] (the taper profile), [`heatmap`] (grid and sub-grid heatmaps),
//! [`lineplot`] (line figures of studies, long tethers and validation); and the shared helpers
//! here: the embedded DejaVu Sans font registered with plotters' pure-Rust (ab_glyph) text path,
//! so figures render text on machines without any system fonts, the palette, the tick formatter
//! and the atomic write of a figure file ([`write_figure_atomic`]).
#![warn(missing_docs)]

pub mod deploy;
pub mod elevator;
pub mod figures;
pub mod flexible;
pub mod heatmap;
pub mod lineplot;

use anyhow::{Context, Result};
use plotters::style::RGBColor;
use std::fs;
use std::path::Path;
use std::sync::Once;

/// Renders a figure to a temporary sibling path (`.NAME.tmpPID.EXT`, the extension kept so that
/// plotters picks the image format) and renames it into place when it succeeded; on any failure
/// the temporary file is removed, so an interrupted or failed run never leaves a partial figure.
pub fn write_figure_atomic(path: &Path, draw: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("fig");
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("png");
    let tmp = dir.join(format!(".{name}.tmp{}.{ext}", std::process::id()));
    let result = draw(&tmp)
        .and_then(|()| fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display())));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Font family name used by every figure.
pub const FONT: &str = "sans-serif";

static REGISTER: Once = Once::new();

/// Registers the embedded font once per process; call before drawing any text.
pub fn init_fonts() {
    REGISTER.call_once(|| {
        use plotters::style::{register_font, FontStyle};
        // The bytes are 'static and a valid TTF shipped in the dejavu crate; failure is a bug.
        let _ = register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
        let _ = register_font(FONT, FontStyle::Italic, dejavu::sans::oblique());
        let _ = register_font(FONT, FontStyle::Oblique, dejavu::sans::oblique());
    });
}

/// The tick label of a value, compact, for every axis of every figure (used as is on logarithmic
/// axes, through [`axis_formatter`] on linear ones): integers without a needless `.0` (`40000.0`
/// prints `40000`), at most 8 significant digits (`0.1 + 0.2` prints `0.3`), never `-0`, and the
/// exponent form with at most 4 significant digits for magnitudes of 1e5 and above or below 1e-3
/// (`1e5`, `1.235e8`, `1e-7`). A non-finite value prints empty.
pub fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a > 0.0 && !(1e-3..1e5).contains(&a) {
        exponent_label(v)
    } else {
        plain_label(v)
    }
}

/// `v` with at most 8 significant digits, trailing zeros trimmed, never `-0`.
fn plain_label(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let decimals = (7 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = trim_zeros(&format!("{v:.decimals$}"));
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

/// `v` as `<mantissa>e<exponent>` with at most 4 significant digits (`4e4`, `1.235e8`), 0 as `0`.
fn exponent_label(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let s = format!("{v:.3e}");
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    format!("{}e{exponent}", trim_zeros(mantissa))
}

/// Trailing zeros of a decimal fraction removed, and the point with them (`2.50` -> `2.5`).
fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// The tick-label formatter of a linear axis over `[lo, hi]` (for plotters' `x_label_formatter`
/// and the like), one notation for the whole axis: the exponent form of [`tick_label`] for every
/// tick when the axis reaches 1e5 in magnitude or stays below 1e-2 (`0, 5e4, 1e5, 1.5e5`, not
/// `50000, 1e5, 1.5e5`), the plain form otherwise; a tick within 1e-9 of the span of zero is zero
/// (a tick computed as `lo + k * step` misses zero by rounding, e.g. 5.55e-17).
pub fn axis_formatter(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let eps = 1e-9 * (hi - lo).abs();
    let m = lo.abs().max(hi.abs());
    let exponent = !(1e-2..1e5).contains(&m);
    move |&v| {
        let v = if v.abs() <= eps { 0.0 } else { v };
        if exponent {
            exponent_label(v)
        } else {
            plain_label(v)
        }
    }
}

/// Marker drawn along a curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// No marker: the line alone.
    None,
    /// A filled circle.
    Circle,
    /// A filled triangle.
    Triangle,
    /// A filled square.
    Square,
    /// A cross.
    Cross,
}

/// The look of one curve of a line plot: colour, dash pattern (dash and gap in pixels; `None`:
/// solid) and marker, so that curves differ in more than their colour (also printed in grey).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineStyle {
    /// The curve's colour (from [`PALETTE`]).
    pub colour: RGBColor,
    /// Dash and gap in pixels; `None`: solid.
    pub dash: Option<(u32, u32)>,
    /// The marker drawn along the curve.
    pub marker: Marker,
}

/// Colours of successive curves.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];

const DASHES: [Option<(u32, u32)>; 4] = [None, Some((12, 6)), Some((3, 5)), Some((22, 6))];
const MARKERS: [Marker; 5] = [
    Marker::None,
    Marker::Circle,
    Marker::Triangle,
    Marker::Square,
    Marker::Cross,
];

/// The style of the `i`-th curve of a line plot: the first solid without markers, the next ones
/// dashed, dotted, long-dashed, each with its own marker; the first 8 all differ in colour, dash
/// and marker from one another... (colours repeat after 8, dash-and-marker pairs after 20).
pub fn line_style(i: usize) -> LineStyle {
    LineStyle {
        colour: PALETTE[i % PALETTE.len()],
        dash: DASHES[i % DASHES.len()],
        marker: MARKERS[i % MARKERS.len()],
    }
}

/// Points at every `spacing` along a polyline (pixel coordinates), the first at `phase`: where
/// to draw a curve's markers evenly whatever the spacing of its samples.
pub fn along(points: &[(f64, f64)], spacing: f64, phase: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    if spacing <= 0.0 {
        return out;
    }
    let mut next = phase.max(0.0);
    let mut run = 0.0;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d = (b.0 - a.0).hypot(b.1 - a.1);
        if !d.is_finite() {
            continue;
        }
        while next <= run + d && d > 0.0 {
            let t = (next - run) / d;
            out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            next += spacing;
        }
        run += d;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_styles_differ_beyond_colour() {
        for i in 0..20 {
            for j in 0..i {
                let (a, b) = (line_style(i), line_style(j));
                assert!((a.dash, a.marker) != (b.dash, b.marker), "{i} {j}");
            }
        }
        // The massless and bead models of `long --model both` (curves 0 and 1).
        let (m, b) = (line_style(0), line_style(1));
        assert!(m.colour != b.colour && m.dash != b.dash && m.marker != b.marker);
    }

    #[test]
    fn markers_are_spaced_along_the_curve() {
        let pts = [(0.0, 0.0), (10.0, 0.0), (10.0, 0.0), (10.0, 30.0)];
        let m = along(&pts, 10.0, 5.0);
        assert_eq!(m, [(5.0, 0.0), (10.0, 5.0), (10.0, 15.0), (10.0, 25.0)]);
        assert!(along(&pts, 0.0, 0.0).is_empty());
        assert!(along(&pts[..1], 10.0, 0.0).is_empty());
    }

    #[test]
    fn tick_labels_are_compact() {
        assert_eq!(tick_label(-0.0), "0");
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(-1e-12), "-1e-12");
        assert_eq!(tick_label(40000.0), "40000");
        assert_eq!(tick_label(-40000.0), "-40000");
        assert_eq!(tick_label(0.1 + 0.2), "0.3");
        assert_eq!(tick_label(1e-7), "1e-7");
        assert_eq!(tick_label(123456789.0), "1.235e8");
        assert_eq!(tick_label(1e5), "1e5");
        assert_eq!(tick_label(1e8), "1e8");
        assert_eq!(tick_label(2.5e-4), "2.5e-4");
        assert_eq!(tick_label(0.001), "0.001");
        assert_eq!(tick_label(0.5), "0.5");
        assert_eq!(tick_label(-80.0), "-80");
        assert_eq!(tick_label(2.0), "2");
        assert_eq!(tick_label(199.99999999999997), "200");
        assert_eq!(tick_label(42164.05), "42164.05");
        assert_eq!(tick_label(99999.0), "99999");
        assert_eq!(tick_label(f64::NAN), "");
        // No label ends in ".0", is "-0" or is longer than 9 characters over a range of values.
        for k in -2000..=2000 {
            for v in [
                k as f64 * 0.1,
                k as f64 * 0.25,
                k as f64 * 1e-4,
                k as f64 * 1e3,
                k as f64 * 7.7e6,
            ] {
                let s = tick_label(v);
                assert!(
                    !s.ends_with(".0") && !s.contains(".0e") && s != "-0" && s.len() <= 9,
                    "{v}: {s}"
                );
            }
        }
    }

    #[test]
    fn axis_formatter_snaps_rounding_residue_to_zero() {
        let f = axis_formatter(-1.05, 1.05);
        assert_eq!(f(&(-1.0 + 0.2 * 5.0)), "0");
        assert_eq!(f(&-5.551115123125783e-17), "0");
        assert_eq!(f(&0.4), "0.4");
        let g = axis_formatter(0.0, 1e-6);
        assert_eq!(g(&2e-7), "2e-7");
        assert_eq!(g(&0.0), "0");
        // One notation per axis: exponent form throughout once the axis reaches 1e5.
        let big = axis_formatter(0.0, 1.44e5);
        let labels: Vec<String> = [0.0, 20000.0, 80000.0, 1e5, 1.4e5].iter().map(&big).collect();
        assert_eq!(labels, ["0", "2e4", "8e4", "1e5", "1.4e5"]);
        let km = axis_formatter(14000.0, 43000.0);
        assert_eq!(km(&40000.0), "40000");
        let small = axis_formatter(0.0, 0.005);
        assert_eq!(small(&0.001), "1e-3");
        assert_eq!(small(&0.0025), "2.5e-3");
        let mid = axis_formatter(0.0, 0.02);
        assert_eq!(mid(&0.0025), "0.0025");
        assert_eq!(mid(&0.0005), "0.0005");
    }
}
