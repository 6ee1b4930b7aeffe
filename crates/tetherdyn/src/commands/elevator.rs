//! `tetherdyn elevator`: space elevator sizing (dissertation chapter 3, docs/model.md §3).
//! Synchronous radius, characteristic length, Pearson's constant-stress taper, tether and
//! counterweight masses; a material comparison table, a taper-profile CSV and a figure.

use crate::args::case::control;
use crate::args::mission::body_constants;
use crate::outln;
use crate::output::{csv_bytes, num, num_sig, out_dir, short, sig, write_atomic};
use crate::progress::Bars;
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::api::elevator::{self as api, Report};
use tetherdyn_analysis::elevator::ElevatorRequest;
use tetherdyn_figures::elevator::draw_figure;
use tetherdyn_figures::write_figure_atomic;

/// Flags of `tetherdyn elevator`.
#[derive(clap::Args)]
pub struct Args {
    /// Central body: earth, mantri2007 (the dissertation's Earth constants), mars, moon.
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::BODY), value_name = "BODY", default_value = "earth")]
    body: String,
    /// TOML file with gm-m3-s2, radius-m, rotation-period-s (SI numbers) and optional name.
    #[arg(long, value_name = "FILE")]
    body_file: Option<PathBuf>,
    /// Override the body's gravitational parameter (e.g. 4.2828e13m3/s2).
    #[arg(long, value_name = "GM", allow_hyphen_values = true)]
    gm: Option<String>,
    /// Override the body's equatorial radius (e.g. 3396km).
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    radius: Option<String>,
    /// Override the body's sidereal rotation period (e.g. 24.6229h).
    #[arg(long, value_name = "DURATION", allow_hyphen_values = true)]
    rotation_period: Option<String>,
    /// Tether material: steel, kevlar, spectra, graphite, graphite-whisker, fullerene.
    /// Default fullerene, unless --strength and --density give a custom material.
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::MATERIAL), value_name = "NAME")]
    material: Option<String>,
    /// Ultimate tensile strength of a custom material (e.g. 50GPa); overrides --material's.
    #[arg(long, value_name = "STRESS", allow_hyphen_values = true)]
    strength: Option<String>,
    /// Density of a custom material (e.g. 1300kg/m3); overrides --material's.
    #[arg(long, value_name = "DENSITY", allow_hyphen_values = true)]
    density: Option<String>,
    /// Safety factor (>= 1); the working stress is strength / safety factor.
    #[arg(long, value_name = "X", default_value_t = 1.0, allow_hyphen_values = true)]
    safety_factor: f64,
    /// Radius of the tether top / counterweight (e.g. 100000km); default: Pearson's balance radius,
    /// where the cross-section returns to the anchor's (150 150 km for Earth, 69 174 km for Mars).
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    top_radius: Option<String>,
    /// Payload mass the anchor tension can hold at the surface (T0 = payload · g_eff); default 1t.
    #[arg(
        long,
        value_name = "MASS",
        conflicts_with = "anchor_tension",
        allow_hyphen_values = true
    )]
    payload: Option<String>,
    /// Anchor tension T0 (e.g. 10kN), instead of --payload.
    #[arg(long, value_name = "FORCE", allow_hyphen_values = true)]
    anchor_tension: Option<String>,
    /// Also print (or put in the JSON) the table of all built-in materials.
    #[arg(long)]
    compare: bool,
    /// Output folder for taper_profile.csv, the figure (and material_comparison.csv with --compare)
    /// [default: a new folder runs/elevator-<local time>].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Also write the figure as SVG (next to the PNG).
    #[arg(long)]
    svg: bool,
    /// Number of points of the taper profile, in [2, 100000].
    #[arg(long, value_name = "N", default_value_t = 501, allow_hyphen_values = true)]
    points: usize,
    /// Print one JSON object on stdout instead of text.
    #[arg(long)]
    json: bool,
}

/// The library's request of these flags.
fn request(a: &Args) -> api::Request {
    api::Request {
        elevator: ElevatorRequest {
            body: Some(a.body.clone()),
            custom_body: None,
            gm: a.gm.clone(),
            radius: a.radius.clone(),
            rotation_period: a.rotation_period.clone(),
            material: a.material.clone(),
            strength: a.strength.clone(),
            density: a.density.clone(),
            safety_factor: Some(a.safety_factor),
            top_radius: a.top_radius.clone(),
            payload: a.payload.clone(),
            anchor_tension: a.anchor_tension.clone(),
        },
        body_file: a.body_file.clone(),
        points: a.points,
        compare: a.compare,
        curves: true,
    }
}

/// Runs the subcommand: validates every input, computes, then writes the files (into --out or a
/// new folder under ./runs/).
pub fn run(args: Args) -> Result<()> {
    crate::output::check_given(args.out.as_deref())?;
    // Validate and compute everything before touching the file system.
    let report = api::run(&request(&args), &control(&Bars::new(true)))?;
    let written = write_files(&args, &report)?;
    // Every compared material is in the figure, or said here why not (it stays in the table).
    if args.compare {
        for why in &report.left_out {
            crate::errln!("warning: compare: {why}; its row is in material_comparison.csv")?;
        }
    }
    if args.json {
        print_json(&report, &written)?;
    } else {
        print_text(&report, &written)?;
    }
    Ok(())
}

/// The figure(s), taper_profile.csv and with --compare material_comparison.csv; prepared in
/// memory first, the folder is created only when everything is valid.
fn write_files(args: &Args, report: &Report) -> Result<Vec<PathBuf>> {
    let (body, sf) = (&report.input.body, report.input.safety_factor);
    let profile_csv = csv_bytes(report.profile_rows())?;
    let compare_csv = report.compare.as_ref().map(|c| csv_bytes(c.iter())).transpose()?;
    let dir = out_dir(args.out.as_deref(), "elevator")?;
    let title = format!("Constant-stress taper, {}, safety factor {}", body.name, sf);
    let formats: &[(&str, bool)] = if args.svg {
        &[("taper_profile.png", false), ("taper_profile.svg", true)]
    } else {
        &[("taper_profile.png", false)]
    };
    let sync_altitude = body.synchronous_radius_m() - body.radius_m;
    let mut written = Vec::new();
    for &(name, svg) in formats {
        let fig = dir.join(name);
        write_figure_atomic(&fig, |p| {
            draw_figure(p, svg, &title, &report.curves, sync_altitude)
        })?;
        written.push(fig);
    }
    let p = dir.join("taper_profile.csv");
    write_atomic(&p, &profile_csv)?;
    written.push(p);
    if let Some(bytes) = compare_csv {
        let p = dir.join("material_comparison.csv");
        write_atomic(&p, &bytes)?;
        written.push(p);
    }
    Ok(written)
}

fn print_json(report: &Report, written: &[PathBuf]) -> Result<()> {
    let mut v = report.summary_json()?;
    if !written.is_empty() {
        v["files"] = serde_json::to_value(
            written
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>(),
        )?;
    }
    outln!("{}", serde_json::to_string(&v)?)?;
    Ok(())
}

fn fmt_ratio(x: Option<f64>) -> String {
    x.map(|v| sig(v, 4)).unwrap_or_else(|| "overflow".into())
}

fn print_text(report: &Report, written: &[PathBuf]) -> Result<()> {
    let (body, m, sf, s) = (
        &report.input.body,
        &report.input.material,
        report.input.safety_factor,
        &report.sizing,
    );
    let (tr1, tr2, top_default) = (report.taper_ratio_sf1, report.taper_ratio_sf2, report.top_default);
    let r = body.radius_m;
    outln!(
        "space elevator: {}, {} ({} GPa, {} kg/m3), safety factor {}",
        body.name,
        m.name,
        short(m.strength_pa / 1e9),
        short(m.density_kg_m3),
        short(sf)
    )?;
    outln!("  constants                 {}", body_constants(body, true))?;
    outln!(
        "  synchronous radius        {} km (altitude {} km)",
        num(s.synchronous_radius_m / 1e3, 1),
        num((s.synchronous_radius_m - r) / 1e3, 1)
    )?;
    outln!(
        "  top radius                {} km (altitude {} km){}",
        num(s.top_radius_m / 1e3, 1),
        num((s.top_radius_m - r) / 1e3, 1),
        if top_default {
            ", Pearson balance radius A(top) = A(surface)"
        } else {
            ""
        }
    )?;
    outln!(
        "  working strength          {} GPa",
        num_sig(s.working_strength_pa / 1e9, 4, 3)
    )?;
    outln!(
        "  characteristic length Lc  {} km (free-standing height in 1 g; {} km at safety factor {}; {} km under {}'s gravity)",
        num_sig(s.characteristic_length_m / 1e3, 1, 3),
        num_sig(s.working_characteristic_length_m / 1e3, 1, 3),
        short(sf),
        num_sig(s.free_standing_height_surface_gravity_m / 1e3, 1, 3),
        body.name
    )?;
    outln!(
        "  taper ratio A(rs)/A(R)    {} (sf 1: {}, sf 2: {}; bracket {})",
        fmt_ratio(Some(s.taper_ratio)),
        fmt_ratio(tr1),
        fmt_ratio(tr2),
        num_sig(s.taper_bracket, 5, 3)
    )?;
    outln!(
        "  anchor tension            {:.4e} N (payload {:.4e} kg at g_eff {} m/s2); base area {:.4e} m2",
        s.anchor_tension_n,
        s.payload_mass_kg,
        num_sig(s.effective_surface_gravity_m_s2, 4, 3),
        s.base_area_m2
    )?;
    outln!(
        "  tether mass               {:.4e} kg to the top ({:.4e} kg to synchronous orbit)",
        s.tether_mass_kg,
        s.tether_mass_to_synchronous_kg
    )?;
    outln!(
        "  counterweight             {:.4e} kg at the top",
        s.counterweight_mass_kg
    )?;
    outln!(
        "  mass ratio tether/payload {} ({} to synchronous orbit; {} with counterweight)",
        sig(s.mass_ratio, 5),
        sig(s.mass_ratio_to_synchronous, 5),
        sig(s.total_mass_ratio, 5)
    )?;
    if let Some(rows) = &report.compare {
        print_compare(rows, sf)?;
    }
    for p in written {
        outln!("wrote {}", p.display())?;
    }
    Ok(())
}

/// The material comparison table (--compare).
fn print_compare(rows: &[tetherdyn_analysis::elevator::CompareRow], sf: f64) -> Result<()> {
    // The run's own safety factor gets a column when it is neither 1 nor 2.
    let extra = sf != 1.0 && sf != 2.0;
    outln!()?;
    let mut head = format!(
        "{:<22} {:>9} {:>8} {:>9} {:>10} {:>10}",
        "material", "sigma_GPa", "rho_kg_m3", "Lc_km", "TR_sf1", "TR_sf2"
    );
    if extra {
        head += &format!(" {:>10}", format!("TR_sf{}", short(sf)));
    }
    outln!("{head} {:>11} {:>11}", "mass_ratio", "with_cw")?;
    for c in rows {
        let mut line = format!(
            "{:<22} {:>9} {:>9} {:>9} {:>10} {:>10}",
            c.material,
            num_sig(c.strength_gpa, 3, 3),
            num(c.density_kg_m3, 0),
            num_sig(c.characteristic_length_km, 1, 3),
            fmt_ratio(c.taper_ratio_sf1),
            fmt_ratio(c.taper_ratio_sf2)
        );
        if extra {
            line += &format!(" {:>10}", fmt_ratio(c.taper_ratio));
        }
        outln!(
            "{line} {:>11} {:>11}",
            fmt_ratio(c.mass_ratio),
            fmt_ratio(c.total_mass_ratio)
        )?;
    }
    outln!(
        "(mass ratios at safety factor {}: tether / payload, and with the counterweight)",
        short(sf)
    )?;
    Ok(())
}
