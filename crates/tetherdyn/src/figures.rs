//! Figures of the short-tether analyses: deployment maps over the IP plane (Fig. 2.3 style) and
//! AD/PFD heatmaps over (L~'0, T~0) (Figs. 2.12–2.15 style). PNG always, SVG on request.

use crate::output::write_figure_atomic;
use crate::plot::{axis_formatter, init_fonts, FONT};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use tetherdyn_analysis::sweep::{band_of, Outcome, Sweep, BAND_LABELS};

/// Grey shade of each band, darkest for [0,25) %, white for full deployment.
pub const BAND_GREYS: [RGBColor; 5] = [
    RGBColor(60, 60, 60),
    RGBColor(110, 110, 110),
    RGBColor(160, 160, 160),
    RGBColor(210, 210, 210),
    WHITE,
];

/// Colour of IPs that did not finish within the time limit (in no band).
pub const DNF_COLOUR: RGBColor = RGBColor(220, 60, 60);

/// Renders `draw` to `base.png` and, when `svg`, to `base.svg`, each atomically.
pub fn render(
    dir: &Path,
    base: &str,
    size: (u32, u32),
    svg: bool,
    draw: impl Fn(DrawingArea<BitMapBackend, Shift>) -> Result<()>,
    draw_svg: impl Fn(DrawingArea<SVGBackend, Shift>) -> Result<()>,
) -> Result<()> {
    init_fonts();
    write_figure_atomic(&dir.join(format!("{base}.png")), |p| {
        let root = BitMapBackend::new(p, size).into_drawing_area();
        draw(root)
    })?;
    if svg {
        write_figure_atomic(&dir.join(format!("{base}.svg")), |p| {
            let root = SVGBackend::new(p, size).into_drawing_area();
            draw_svg(root)
        })?;
    }
    Ok(())
}

/// Writes both deployment-map figures of one sweep: `<base>_map` (2D bands) and `<base>_surface` (3D).
pub fn deployment_maps(dir: &Path, base: &str, sweep: &Sweep, title: &str, svg: bool) -> Result<()> {
    render(
        dir,
        &format!("{base}_map"),
        (900, 820),
        svg,
        |r| band_map(r, sweep, title),
        |r| band_map(r, sweep, title),
    )?;
    render(
        dir,
        &format!("{base}_surface"),
        (900, 760),
        svg,
        |r| surface(r, sweep, title),
        |r| surface(r, sweep, title),
    )
}

/// 2D map: phi0 horizontal, theta0 vertical, each IP cell shaded by its band (Fig. 2.3b).
pub fn band_map<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, sweep: &Sweep, title: &str) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let g = &sweep.grid;
    let h = g.step_deg / 2.0;
    let s = &sweep.summary;
    let caption = format!("{title}\nAD = {:.2} %, PFD = {:.2} %", s.ad, s.pfd);
    let (top, rest) = root.split_vertically(60);
    for (i, line) in caption.lines().enumerate() {
        top.draw(&Text::new(line.to_string(), (20, 8 + 24 * i as i32), (FONT, 18)))?;
    }
    let (plot_area, legend_area) = rest.split_horizontally(720);
    let (xr, yr) = (
        (g.phi_min_deg - h)..(g.phi_max_deg + h),
        (g.theta_min_deg - h)..(g.theta_max_deg + h),
    );
    let (fx, fy) = (axis_formatter(xr.start, xr.end), axis_formatter(yr.start, yr.end));
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(xr, yr)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("phi0 (deg)")
        .y_desc("theta0 (deg)")
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()?;
    chart.draw_series(sweep.ips.iter().map(|ip| {
        let c = if ip.end.outcome == Outcome::DidNotFinish {
            DNF_COLOUR
        } else {
            BAND_GREYS[band_of(&ip.end)]
        };
        Rectangle::new(
            [
                (ip.phi0_deg - h, ip.theta0_deg - h),
                (ip.phi0_deg + h, ip.theta0_deg + h),
            ],
            c.filled(),
        )
    }))?;
    // Frame.
    chart.draw_series(std::iter::once(Rectangle::new(
        [
            (g.phi_min_deg - h, g.theta_min_deg - h),
            (g.phi_max_deg + h, g.theta_max_deg + h),
        ],
        BLACK.stroke_width(1),
    )))?;
    // Legend: swatches with labels and shares.
    for b in 0..5 {
        let y = 60 + 40 * (4 - b) as i32;
        legend_area.draw(&Rectangle::new([(10, y), (40, y + 26)], BAND_GREYS[b].filled()))?;
        legend_area.draw(&Rectangle::new([(10, y), (40, y + 26)], BLACK.stroke_width(1)))?;
        legend_area.draw(&Text::new(BAND_LABELS[b].to_string(), (48, y + 2), (FONT, 14)))?;
        legend_area.draw(&Text::new(
            format!("{:.1} %", s.bands[b]),
            (48, y + 16),
            (FONT, 11),
        ))?;
    }
    legend_area.draw(&Text::new("deployed".to_string(), (10, 30), (FONT, 14)))?;
    if s.did_not_finish > 0 {
        let y = 60 + 40 * 5;
        legend_area.draw(&Rectangle::new([(10, y), (40, y + 26)], DNF_COLOUR.filled()))?;
        legend_area.draw(&Text::new("did not".to_string(), (48, y + 2), (FONT, 14)))?;
        legend_area.draw(&Text::new(
            format!("finish: {}", s.did_not_finish),
            (48, y + 16),
            (FONT, 12),
        ))?;
    }
    root.present()?;
    Ok(())
}

/// 3D surface of deployed length (% of Lf) over the IP plane (Fig. 2.3a).
pub fn surface<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, sweep: &Sweep, title: &str) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let g = &sweep.grid;
    let thetas = g.thetas();
    let phis = g.phis();
    let np = phis.len();
    let value = |ti: usize, pi: usize| {
        let e = &sweep.ips[ti * np + pi].end;
        100.0 * e.final_fraction.min(1.0)
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{title}: deployed length over the IPs"), (FONT, 17))
        .margin(20)
        .build_cartesian_3d(
            g.phi_min_deg..g.phi_max_deg,
            0.0..100.0,
            g.theta_min_deg..g.theta_max_deg,
        )?;
    chart.with_projection(|mut p| {
        p.pitch = 0.45;
        p.yaw = 0.7;
        p.scale = 0.8;
        p.into_matrix()
    });
    let fx = axis_formatter(g.phi_min_deg, g.phi_max_deg);
    let fy = axis_formatter(0.0, 100.0);
    let fz = axis_formatter(g.theta_min_deg, g.theta_max_deg);
    chart
        .configure_axes()
        .x_formatter(&fx)
        .y_formatter(&fy)
        .z_formatter(&fz)
        .label_style((FONT, 13))
        .light_grid_style(BLACK.mix(0.1))
        .max_light_lines(3)
        .draw()?;
    // Quads coloured by height, drawn back to front by the painter's order of the projection.
    let mut quads = Vec::new();
    for ti in 0..thetas.len().saturating_sub(1) {
        for pi in 0..np.saturating_sub(1) {
            let v = [
                value(ti, pi),
                value(ti, pi + 1),
                value(ti + 1, pi + 1),
                value(ti + 1, pi),
            ];
            let pts = [
                (phis[pi], v[0], thetas[ti]),
                (phis[pi + 1], v[1], thetas[ti]),
                (phis[pi + 1], v[2], thetas[ti + 1]),
                (phis[pi], v[3], thetas[ti + 1]),
            ];
            let mean = (v[0] + v[1] + v[2] + v[3]) / 4.0;
            // Painter's algorithm: the projected depth of the quad's footprint centre (larger is
            // farther from the viewer); farthest drawn first.
            let (cx, cz) = (
                (phis[pi] + phis[pi + 1]) / 2.0,
                (thetas[ti] + thetas[ti + 1]) / 2.0,
            );
            let depth = chart.as_coord_spec().projected_depth(&cx, &0.0, &cz) as f64;
            quads.push((pts, mean, depth));
        }
    }
    quads.sort_by(|a, b| b.2.total_cmp(&a.2));
    chart.draw_series(quads.into_iter().map(|(pts, mean, _)| {
        let c = ViridisRGB::get_color(mean / 100.0);
        Polygon::new(pts.to_vec(), c.filled())
    }))?;
    root.draw(&Text::new(
        "horizontal: phi0 (deg), depth: theta0 (deg), height: L/Lf (%)",
        (20, 730),
        (FONT, 13),
    ))?;
    root.present()?;
    Ok(())
}
