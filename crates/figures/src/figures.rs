//! Figures of the short-tether analyses: deployment maps over the IP plane (Fig. 2.3 style) and
//! AD/PFD heatmaps over (L~'0, T~0) (Figs. 2.12–2.15 style). PNG always, SVG on request.

use crate::write_figure_atomic;
use crate::{axis_formatter, init_fonts, FONT};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use tetherdyn_analysis::short::sweep::{band_of, Outcome, Sweep, BAND_LABELS};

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
    render_to(&dir.join(format!("{base}.png")), size, false, &draw, &draw_svg)?;
    if svg {
        render_to(&dir.join(format!("{base}.svg")), size, true, &draw, &draw_svg)?;
    }
    Ok(())
}

/// Renders one figure of `size` pixels to `path` atomically: `draw` to a PNG, or `draw_svg` to an
/// SVG when `svg` (the file name's extension is the caller's).
pub fn render_to(
    path: &Path,
    size: (u32, u32),
    svg: bool,
    draw: impl Fn(DrawingArea<BitMapBackend, Shift>) -> Result<()>,
    draw_svg: impl Fn(DrawingArea<SVGBackend, Shift>) -> Result<()>,
) -> Result<()> {
    init_fonts();
    write_figure_atomic(path, |p| {
        if svg {
            draw_svg(SVGBackend::new(p, size).into_drawing_area())
        } else {
            draw(BitMapBackend::new(p, size).into_drawing_area())
        }
    })
}

/// The two figures of a deployment map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapFigure {
    /// The 2D map of the bands over the IP plane, `<base>_map` ([`band_map`], Fig. 2.3b).
    Bands,
    /// The 3D surface of the deployed length, `<base>_surface` ([`surface`], Fig. 2.3a).
    Surface,
}

impl MapFigure {
    /// The suffix of the figure's file name after the base (`_map`, `_surface`).
    pub fn suffix(self) -> &'static str {
        match self {
            MapFigure::Bands => "_map",
            MapFigure::Surface => "_surface",
        }
    }

    /// The figure's size in pixels.
    fn size(self) -> (u32, u32) {
        match self {
            MapFigure::Bands => (900, 820),
            MapFigure::Surface => (900, 760),
        }
    }
}

/// Writes both deployment-map figures of one sweep: `<base>_map` (2D bands) and `<base>_surface` (3D).
pub fn deployment_maps(dir: &Path, base: &str, sweep: &Sweep, title: &str, svg: bool) -> Result<()> {
    for which in [MapFigure::Bands, MapFigure::Surface] {
        let name = format!("{base}{}", which.suffix());
        deployment_map(&dir.join(format!("{name}.png")), which, sweep, title, false)?;
        if svg {
            deployment_map(&dir.join(format!("{name}.svg")), which, sweep, title, true)?;
        }
    }
    Ok(())
}

/// Writes one deployment-map figure of `sweep` to `path` atomically (PNG, or SVG when `svg`);
/// `title` is the caption's first line (the mission's label).
pub fn deployment_map(path: &Path, which: MapFigure, sweep: &Sweep, title: &str, svg: bool) -> Result<()> {
    match which {
        MapFigure::Bands => render_to(
            path,
            which.size(),
            svg,
            |r| band_map(r, sweep, title),
            |r| band_map(r, sweep, title),
        ),
        MapFigure::Surface => render_to(
            path,
            which.size(),
            svg,
            |r| surface(r, sweep, title),
            |r| surface(r, sweep, title),
        ),
    }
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
    // Axis titles (plotters draws none on 3D axes): each along its axis, outside its tick labels.
    let at = |x: f64, y: f64, z: f64| chart.plotting_area().map_coordinate(&(x, y, z));
    let (x0, x1, z0, z1) = (g.phi_min_deg, g.phi_max_deg, g.theta_min_deg, g.theta_max_deg);
    for (text, (ax, ay), (bx, by), centre) in surface_axis_titles(
        [at(x0, 0.0, z0), at(x1, 0.0, z0), at(x0, 0.0, z1), at(x1, 0.0, z1)],
        at(x0, 100.0, z0).1,
    ) {
        let style = TextStyle::from((FONT, 15).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        let style = if ax == bx {
            style.transform(FontTransform::Rotate270)
        } else {
            style
        };
        let mid = ((ax + bx) / 2, (ay + by) / 2);
        let (nx, ny) = outward((ax, ay), (bx, by), centre);
        let off = if ax == bx { 42.0 } else { 72.0 };
        let pos = (mid.0 + (off * nx) as i32, mid.1 + (off * ny) as i32);
        root.draw(&Text::new(text, pos, style))?;
    }
    root.present()?;
    Ok(())
}

/// A 3D axis title: text, the ends of its edge (pixels) and a point inside the edge.
type AxisTitle = (&'static str, (i32, i32), (i32, i32), (i32, i32));

/// Titles of the 3D surface's axes with the edges that carry plotters' tick labels, from the
/// projected bottom corners `[(x0, z0), (x1, z0), (x0, z1), (x1, z1)]` (x = phi0, z = theta0) and
/// the projected height of the top: phi0 and theta0 along the two bottom edges meeting at the
/// front corner (lowest on screen), the height up the left-most vertical edge. Each item: text,
/// edge ends, and a point on the inside of the edge (the titles go to the other side).
fn surface_axis_titles(c: [(i32, i32); 4], top_y: i32) -> Vec<AxisTitle> {
    let front = (0..4).max_by_key(|&i| (c[i].1, c[i].0)).unwrap_or(0);
    let left = (0..4).min_by_key(|&i| c[i].0).unwrap_or(0);
    let centre = (
        c.iter().map(|p| p.0).sum::<i32>() / 4,
        c.iter().map(|p| p.1).sum::<i32>() / 4,
    );
    // Corner index bit 0: x1 instead of x0; bit 1: z1 instead of z0.
    let (along_x, along_z) = (front ^ 1, front ^ 2);
    let (lx, ly) = c[left];
    vec![
        ("phi0 (deg)", c[front], c[along_x], centre),
        ("theta0 (deg)", c[front], c[along_z], centre),
        ("final length L/Lf (%)", (lx, ly), (lx, top_y), (lx + 1, ly)),
    ]
}

/// Unit normal of the segment a-b on the side away from `inside`.
fn outward(a: (i32, i32), b: (i32, i32), inside: (i32, i32)) -> (f64, f64) {
    let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
    let len = dx.hypot(dy).max(1e-9);
    let (nx, ny) = (-dy / len, dx / len);
    let (mx, my) = ((a.0 + b.0) as f64 / 2.0, (a.1 + b.1) as f64 / 2.0);
    if nx * (inside.0 as f64 - mx) + ny * (inside.1 as f64 - my) > 0.0 {
        (-nx, -ny)
    } else {
        (nx, ny)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tetherdyn_analysis::short::sweep::{summarize_on_grid, DeployEnd, IpGrid, IpResult};

    #[test]
    fn surface_titles_sit_on_the_front_edges_outside_the_box() {
        // The projection of `surface`: corners (x0,z0) top, (x1,z0) right, (x0,z1) left,
        // (x1,z1) front (lowest on screen).
        let c = [(450, 500), (760, 580), (140, 600), (470, 735)];
        let t = surface_axis_titles(c, 200);
        let names: Vec<&str> = t.iter().map(|x| x.0).collect();
        assert_eq!(names, ["phi0 (deg)", "theta0 (deg)", "final length L/Lf (%)"]);
        assert_eq!((t[0].1, t[0].2), (c[3], c[2]));
        assert_eq!((t[1].1, t[1].2), (c[3], c[1]));
        assert_eq!((t[2].1, t[2].2), ((140, 600), (140, 200)));
        // phi0 goes below-left of its edge, theta0 below-right, the height title to the left.
        let (nx, ny) = outward(t[0].1, t[0].2, t[0].3);
        assert!(nx < 0.0 && ny > 0.0, "{nx} {ny}");
        let (nx, ny) = outward(t[1].1, t[1].2, t[1].3);
        assert!(nx > 0.0 && ny > 0.0, "{nx} {ny}");
        assert_eq!(outward(t[2].1, t[2].2, t[2].3), (-1.0, 0.0));
    }

    /// A small synthetic sweep: every band, a did-not-finish IP and full deployments.
    fn sweep() -> Sweep {
        let grid = IpGrid {
            step_deg: 45.0,
            ..IpGrid::default()
        };
        let points = grid.points();
        let ends: Vec<DeployEnd> = (0..points.len())
            .map(|k| DeployEnd {
                outcome: match k % 4 {
                    0 => Outcome::Full,
                    1 => Outcome::DidNotFinish,
                    _ => Outcome::Stopped,
                },
                final_fraction: if k % 4 == 0 { 1.0 } else { (k % 7) as f64 / 7.0 },
                stop_time: 1.0,
                steps: 1,
                rejected: 0,
                closest_rate: f64::INFINITY,
            })
            .collect();
        let summary = summarize_on_grid(&ends, &grid);
        Sweep {
            grid,
            ips: points
                .iter()
                .zip(&ends)
                .map(|(&(t, p), &end)| IpResult {
                    theta0_deg: t,
                    phi0_deg: p,
                    end,
                })
                .collect(),
            summary,
            trajectories: points.len(),
        }
    }

    #[test]
    fn one_map_figure_is_the_same_file_as_the_pair() {
        let dir = tempfile::tempdir().unwrap();
        let sw = sweep();
        deployment_maps(dir.path(), "deployment", &sw, "a title", true).unwrap();
        for which in [MapFigure::Bands, MapFigure::Surface] {
            for ext in ["png", "svg"] {
                let one = dir.path().join(format!("one{}.{ext}", which.suffix()));
                deployment_map(&one, which, &sw, "a title", ext == "svg").unwrap();
                let pair = dir.path().join(format!("deployment{}.{ext}", which.suffix()));
                let (a, b) = (std::fs::read(&one).unwrap(), std::fs::read(&pair).unwrap());
                assert!(a.len() > 1000 && a == b, "{}", pair.display());
            }
        }
        // Nothing else is left in the folder (no temporary files).
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 8);
    }

    #[test]
    fn a_figure_that_fails_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.png");
        let r = write_figure_atomic(&path, |p| {
            std::fs::write(p, b"partial")?;
            anyhow::bail!("drawing failed")
        });
        assert_eq!(r.unwrap_err().to_string(), "drawing failed");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        let missing = dir.path().join("no such folder").join("x.png");
        assert!(deployment_map(&missing, MapFigure::Bands, &sweep(), "t", false).is_err());
    }
}
