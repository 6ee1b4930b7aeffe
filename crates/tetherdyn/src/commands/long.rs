//! `tetherdyn long`: one long-tether deployment from high orbit (chapter 4), massless model,
//! bead model or both on one figure.
//!
//! Case file format (`--case FILE.toml`; every key optional, the same names as the flags; flags
//! override the file; quantities are strings with units or bare SI numbers):
//!
//! ```toml
//! mass = "20t"              # total mass m (end bodies + tether)
//! mass-ratio = 0.4          # m~ = (ma - mb)/m, A the upper body
//! speed = "10m/s"           # deployment rate L'0
//! initial-length = "100m"   # L(0)
//! final-length = "100000km" # Lf
//! altitude = "35786km"      # altitude of C at the start (perigee or apogee if elliptical)
//! eccentricity = 0.1
//! start = "perigee"         # or "apogee"
//! theta = 10                # theta(0), deg
//! duration = "30d"          # time limit (default: stop at full length)
//! model = "both"            # massless | bead | both
//! linear-density = "0.05kg/km" # = 5e-5 kg/m, the default
//! bead-spacing = "1000km"
//! material = "kevlar"       # stress and safety factor (area = linear-density / density)
//! area = "0.5mm2"           # or a cross-section (with a material: linear-density = density x area)
//! body = "earth"            # earth | mantri2007 | mars | moon, or a table:
//! # [body]
//! # name = "ceres"; gm-m3-s2 = 6.26e10; radius-m = 469.7e3; rotation-period-s = 32667
//! # (the first format's gm_m3_s2, radius_m, rotation_period_s are read with a deprecation note)
//! ```

use crate::args::case::{control, CaseArgs};
use crate::args::mission::body_constants;
use crate::outln;
use crate::output::OutputArgs;
use crate::output::{csv_bytes, num, num_sig, short, sig, OutputGuard};
use crate::progress::Bars;
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::api::long::{self as api, Report};
use tetherdyn_analysis::formats::{trajectory_rows, LongRunReport, TrajectoryRow};
use tetherdyn_analysis::long::{Case, CaseInput, ModelKind, Start};
use tetherdyn_figures::lineplot::{save_plot, Curve, Labels};

/// Flags of `tetherdyn long`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Model: massless (eq. 4.29), bead (eq. 4.30) or both (compared on one figure)
    /// [default: massless].
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::LONG_MODEL), value_name = "MODEL", help_heading = "Case")]
    pub model: Option<String>,
    /// Read the case from a TOML file (flags override its keys).
    #[arg(long = "case", value_name = "FILE.toml", help_heading = "Case")]
    pub case_file: Option<PathBuf>,
    /// Tether material for the stress report (strength and density): steel, kevlar, spectra,
    /// graphite, graphite-whisker, fullerene. Without --area the cross-section is
    /// linear-density / density.
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::MATERIAL), value_name = "NAME", help_heading = "Tension")]
    pub material: Option<String>,
    /// Tether cross-section for the stress report, e.g. 0.5mm2 (m2, cm2, mm2; bare: m^2). With
    /// --material and no --linear-density it sets the linear density to density x area; with
    /// all three they must agree.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "AREA",
        help_heading = "Tension"
    )]
    pub area: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    crate::output::check_given(args.output.out.as_deref())?;
    let req = api::Request {
        case: CaseInput {
            model: args.model.clone(),
            material: args.material.clone(),
            area: args.area.clone(),
            ..args.case.input()
        },
        case_file: args.case_file.clone(),
    };
    let report = api::run(&req, &control(&Bars::new(true)))?;
    // Every file goes through the guard: an error part-way removes what was written.
    let mut out = OutputGuard::create(args.output.out.as_deref(), "long")?;
    let dir = out.dir().to_path_buf();
    write_files(&mut out, &report, args.output.svg)?;
    let summary = report.summary(dir.display().to_string());
    let json = serde_json::to_string_pretty(&summary)?;
    out.write("summary.json", json.as_bytes())?;
    out.commit();
    if args.output.json {
        outln!("{}", serde_json::to_string(&summary)?)?;
    } else {
        print_text(&report)?;
        let ext = if args.output.svg { " (+ .svg)" } else { "" };
        outln!(
            "wrote        {}/trajectory.csv, r.png, theta.png, tension.png{ext}, summary.json",
            dir.display()
        )?;
    }
    Ok(())
}

/// trajectory.csv and the figures r, theta and tension (PNG, and SVG with `svg`).
fn write_files(out: &mut OutputGuard, report: &Report, svg: bool) -> Result<()> {
    let rows: Vec<TrajectoryRow> = report
        .runs
        .iter()
        .flat_map(|r| trajectory_rows(&r.result))
        .collect();
    out.write("trajectory.csv", &csv_bytes(&rows)?)?;
    for name in ["r", "theta", "tension"] {
        out.track(&format!("{name}.png"));
        if svg {
            out.track(&format!("{name}.svg"));
        }
    }
    let dir = out.dir().to_path_buf();
    let title = title_of(report.base());
    let curves = |f: fn(&tetherdyn_analysis::long::Sample) -> f64| -> Vec<Curve> {
        report
            .runs
            .iter()
            .map(|r| Curve {
                label: format!("{} model", r.result.model.name()),
                points: r
                    .result
                    .samples
                    .iter()
                    .map(|s| (s.t_s / 86_400.0, f(s)))
                    .collect(),
            })
            .collect()
    };
    save_plot(
        &dir,
        "r",
        svg,
        Labels {
            title: &title,
            x: "time (days)",
            y: "R, distance of C from the body's centre (km)",
        },
        &curves(|s| s.r_m / 1e3),
    )?;
    save_plot(
        &dir,
        "theta",
        svg,
        Labels {
            title: &title,
            x: "time (days)",
            y: "theta, tether angle from the local vertical (deg)",
        },
        &curves(|s| s.theta_rad.to_degrees()),
    )?;
    save_plot(
        &dir,
        "tension",
        svg,
        Labels {
            title: &title,
            x: "time (days)",
            y: "tension demanded by the deployment (N; < 0: slack)",
        },
        &tension_curves(report),
    )?;
    Ok(())
}

/// Tension at the deployer (A) for every model; the bead model's end B and largest segment
/// tension too (the massless tether's tension is uniform).
fn tension_curves(report: &Report) -> Vec<Curve> {
    let mut tension_curves = Vec::new();
    for r in report.runs.iter().map(|r| &r.result) {
        let pts = |f: fn(&tetherdyn_analysis::long::Sample) -> f64| -> Vec<(f64, f64)> {
            r.samples.iter().map(|s| (s.t_s / 86_400.0, f(s))).collect()
        };
        match r.model {
            ModelKind::Massless => tension_curves.push(Curve {
                label: "massless model (uniform, eq. 4.17d)".into(),
                points: pts(|s| s.tension_a_n),
            }),
            ModelKind::Bead => {
                tension_curves.push(Curve {
                    label: "bead model, at A (deployer)".into(),
                    points: pts(|s| s.tension_a_n),
                });
                tension_curves.push(Curve {
                    label: "bead model, at B (end)".into(),
                    points: pts(|s| s.tension_b_n),
                });
                tension_curves.push(Curve {
                    label: "bead model, largest segment".into(),
                    points: pts(|s| s.tension_max_n),
                });
            }
        }
    }
    tension_curves
}

/// The text report: the case, its constants and each run.
fn print_text(report: &Report) -> Result<()> {
    let base = report.base();
    outln!("case         {}", title_of(base))?;
    outln!("constants    {}", body_constants(&base.body, true))?;
    for r in &report.reports {
        print_run(r, base)?;
    }
    Ok(())
}

/// One run of the text report.
fn print_run(r: &LongRunReport, base: &Case) -> Result<()> {
    outln!("[{}]", r.model)?;
    outln!(
        "  outcome    {} at t = {} d ({} s)",
        r.outcome,
        num_sig(r.event_time_days, 4, 3),
        num_sig(r.event_time_s, 1, 3)
    )?;
    if let (Some(end), Some(lon)) = (r.contact_end, r.contact_longitude_deg) {
        outln!(
            "  contact    end body {end} at longitude {} deg, {} m/s relative to the ground \
             ({} m/s downward)",
            num(lon, 2),
            num(r.contact_ground_speed_m_s.unwrap_or(f64::NAN), 1),
            num(r.contact_descent_speed_m_s.unwrap_or(f64::NAN), 1)
        )?;
    }
    match r.full_length_time_s {
        Some(t) => outln!(
            "  full length {} km reached at {} d",
            num_sig(base.final_length_m / 1e3, 1, 3),
            num_sig(t / 86_400.0, 4, 3)
        )?,
        None => outln!(
            "  length     {} km at the end (full length not reached)",
            num_sig(r.final_length_km, 1, 3)
        )?,
    }
    outln!(
        "  R          min {} km, max {} km, final {} km",
        num(r.r_min_km, 1),
        num(r.r_max_km, 1),
        num(r.r_final_km, 1)
    )?;
    outln!("  theta      max |theta| = {} deg", num(r.theta_max_deg, 3))?;
    // An end body at the surface has altitude -1e-10 km: `num` prints it as 0.0.
    outln!(
        "  ends       lowest altitude {} km",
        num(r.min_end_altitude_km, 1)
    )?;
    outln!(
        "  tension    max {} at t = {} d (deployer A: max {}, end B: max {}); min {}",
        newtons(r.max_tension_n),
        num_sig(r.max_tension_time_s / 86_400.0, 4, 3),
        newtons(r.max_tension_deployer_n),
        newtons(r.max_tension_end_n),
        newtons(r.min_tension_n)
    )?;
    if let (Some(a), Some(s)) = (r.area_m2, r.max_stress_pa) {
        let sf = match (r.strength_pa, r.safety_factor) {
            (Some(st), Some(f)) => format!(
                ", strength {st:.3e} Pa: safety factor {}{}",
                num_sig(f, 3, 3),
                if f < 1.0 {
                    " (below 1: the tether would break)"
                } else {
                    ""
                }
            ),
            (Some(st), None) => format!(", strength {st:.3e} Pa: no safety factor (never taut)"),
            _ => String::new(),
        };
        outln!("  stress     max {s:.4e} Pa over {a:.4e} m^2{sf}")?;
    }
    match r.slack_first_time_s {
        Some(t) => outln!(
            "  slack      first at t = {} d ({} s); {} interval(s), {} d in all \
             (flagged only: the {} model cannot represent slack)",
            num_sig(t / 86_400.0, 4, 3),
            num_sig(t, 1, 3),
            r.slack_intervals,
            num_sig(r.slack_duration_s / 86_400.0, 4, 3),
            r.model
        )?,
        None => outln!("  slack      none (the demanded tension stays >= 0)")?,
    }
    outln!(
        "  numerics   {} steps, {} RHS evaluations, H drift {:.2e}, {} s",
        r.steps,
        r.rhs_evals,
        r.angular_momentum_rel_drift,
        num(r.wall_time_s, 3)
    )?;
    Ok(())
}

fn title_of(c: &Case) -> String {
    let mut t = format!(
        "m~ = {}, L'0 = {} m/s, Lf = {} km, h0 = {} km",
        short(c.mass_ratio),
        short(c.speed_m_s),
        short(c.final_length_m / 1e3),
        short(c.altitude_m / 1e3)
    );
    if c.eccentricity > 0.0 {
        t += &format!(
            ", e = {} from {}",
            short(c.eccentricity),
            if c.start == Start::Perigee {
                "perigee"
            } else {
                "apogee"
            }
        );
    }
    if c.theta0_rad != 0.0 {
        t += &format!(", theta0 = {} deg", num(c.theta0_rad.to_degrees(), 1));
    }
    if c.body.name != "earth" {
        t += &format!(" ({})", c.body.name);
    }
    t
}

/// A force for the text report: N with 5 significant digits (`245.28 N`, `7.8490e-3 N`).
fn newtons(x: f64) -> String {
    format!("{} N", sig(x, 5))
}

#[cfg(test)]
mod tests {
    #[test]
    fn negative_zero_is_not_printed() {
        // An end body at the surface has altitude -1e-10 km.
        assert_eq!(crate::output::num(-1e-10, 1), "0.0");
        assert_eq!(crate::output::num(-0.2, 1), "-0.2");
    }
}
