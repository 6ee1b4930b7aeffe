//! `tetherdyn long-study`: parametric sweeps of long-tether deployments (chapter 4, Figs.
//! 4.15–4.28): every combination of the listed mass ratios, speeds, eccentricities, starting
//! altitudes and initial angles, run in parallel; a summary table (printed and CSV) and figures.
//!
//! A study file (`--case FILE.toml`) takes the keys of `tetherdyn long`'s case file for the
//! fixed parameters plus the lists `mass-ratios`, `speeds`, `eccentricities`, `altitudes`,
//! `thetas` (arrays of numbers or strings with units).

use crate::args::case::{control, CaseArgs};
use crate::args::mission::body_constants;
use crate::outln;
use crate::output::{csv_bytes, num, num_sig, short, OutputGuard};
use crate::progress::Bars;
use anyhow::Result;
use serde::Serialize;
use std::path::PathBuf;
use tetherdyn_analysis::api::long_study::{self as api, Report};
use tetherdyn_analysis::formats::LongStudyCsvRow;
use tetherdyn_analysis::long::{Case, Study, StudyInput, StudyRow};
use tetherdyn_figures::lineplot::{save_plot, Curve, Labels};

/// Flags of `tetherdyn long-study`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Model: massless or bead [default: massless].
    #[arg(long, value_parser = crate::args::choices::OneOf(&crate::args::choices::LONG_MODEL[..2]), value_name = "MODEL", help_heading = "Case")]
    pub model: Option<String>,
    /// Mass ratios m~, comma-separated [default: -0.8,-0.4,0,0.4,0.8].
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Sweep")]
    pub mass_ratios: Option<String>,
    /// Deployment rates L'0, comma-separated, e.g. 1m/s,5m/s [default: 1,5,10,25 m/s].
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Sweep")]
    pub speeds: Option<String>,
    /// Eccentricities of C's initial orbit, comma-separated [default: the case's, 0].
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Sweep")]
    pub eccentricities: Option<String>,
    /// Starting altitudes, comma-separated, e.g. 20000km,35786km [default: the case's, GEO].
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Sweep")]
    pub altitudes: Option<String>,
    /// Initial angles theta(0) in degrees, comma-separated [default: the case's, 0].
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Sweep")]
    pub thetas: Option<String>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, help_heading = "Sweep")]
    pub threads: Option<usize>,
    /// Read the study from a TOML file (flags override its keys).
    #[arg(long = "case", value_name = "FILE.toml", help_heading = "Case")]
    pub case_file: Option<PathBuf>,
    /// Output folder (default: a new folder under ./runs/).
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout instead of the table.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Also write the figures as SVG.
    #[arg(long, help_heading = "Output")]
    pub svg: bool,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    crate::output::check_given(args.out.as_deref())?;
    let req = api::Request {
        study: StudyInput {
            case: args.case.input(),
            model: args.model.clone(),
            mass_ratios: args.mass_ratios.clone(),
            speeds: args.speeds.clone(),
            eccentricities: args.eccentricities.clone(),
            altitudes: args.altitudes.clone(),
            thetas: args.thetas.clone(),
        },
        case_file: args.case_file.clone(),
        threads: args.threads,
    };
    let report = api::run(&req, &control(&Bars::new(true)))?;
    let mut out = OutputGuard::create(args.out.as_deref(), "long-study")?;
    let dir = out.dir().to_path_buf();
    out.write("summary.csv", &csv_bytes(&report.table)?)?;
    let figures = figures(&mut out, &report.study, &report.rows, args.svg)?;
    out.commit();
    if args.json {
        #[derive(Serialize)]
        struct Out<'a> {
            cases: &'a [LongStudyCsvRow],
            figures: &'a [String],
            out_dir: String,
        }
        let out = Out {
            cases: &report.table,
            figures: &figures,
            out_dir: dir.display().to_string(),
        };
        outln!("{}", serde_json::to_string(&out)?)?;
    } else {
        print_table(&report)?;
        outln!(
            "wrote {}/summary.csv and {} figures",
            dir.display(),
            figures.len()
        )?;
    }
    Ok(())
}

/// The text table: the constants, then one line per case.
fn print_table(report: &Report) -> Result<()> {
    outln!("constants {}", body_constants(&report.study.base.body, true))?;
    outln!(
        "{:>4} {:>6} {:>7} {:>5} {:>9} {:>10} {:>12} {:>10} {:>11} {:>10} {:>10} {:>13}",
        "#",
        "m~",
        "L'0_m/s",
        "e",
        "h0_km",
        "theta0_deg",
        "outcome",
        "t_end_days",
        "L_end_km",
        "R_min_km",
        "R_max_km",
        "theta_max_deg"
    )?;
    for r in &report.table {
        outln!(
            "{:>4} {:>6} {:>7} {:>5} {:>9} {:>10} {:>12} {:>10} {:>11} {:>10} {:>10} {:>13}",
            r.index,
            num_sig(r.mass_ratio, 2, 2),
            num_sig(r.speed_m_s, 2, 2),
            num_sig(r.eccentricity, 2, 2),
            num(r.altitude_km, 0),
            num(r.theta0_deg, 1),
            r.outcome,
            num_sig(r.event_time_days, 3, 3),
            num_sig(r.final_length_km, 1, 3),
            num(r.r_min_km, 1),
            num(r.r_max_km, 1),
            num(r.theta_max_deg, 2)
        )?;
    }
    Ok(())
}

/// Figs. 4.15–4.19: R against time, one curve per speed, one figure per mass ratio
/// (`r_vs_time_mass_ratio_<m~>.png`); Figs. 4.20–4.23: R against the deployed length L, one curve
/// per (m~, e), one figure per speed (`r_vs_length_speed_<L'0>m_s.png`). Other swept parameters
/// are held at their first value in these figures (the CSV has all).
fn figures(out: &mut OutputGuard, study: &Study, rows: &[StudyRow], svg: bool) -> Result<Vec<String>> {
    let dir = out.dir().to_path_buf();
    let dir = dir.as_path();
    let mut used = std::collections::HashSet::new();
    let mut track = |base: String, i: usize| {
        // Two values that print alike (or a value listed twice) get the list index too.
        let name = if used.insert(base.clone()) {
            base
        } else {
            format!("{base}_{i}")
        };
        used.insert(name.clone());
        out.track(&format!("{name}.png"));
        if svg {
            out.track(&format!("{name}.svg"));
        }
        name
    };
    let (e0, h0, th0) = (study.eccentricities[0], study.altitudes_m[0], study.thetas_rad[0]);
    let at = |c: &Case| c.altitude_m == h0 && c.theta0_rad == th0;
    let mut names = Vec::new();
    for (i, &m) in study.mass_ratios.iter().enumerate() {
        let curves: Vec<Curve> = rows
            .iter()
            .filter(|r| r.case.mass_ratio == m && r.case.eccentricity == e0 && at(&r.case))
            .map(|r| Curve {
                label: format!(
                    "L'0 = {} m/s ({})",
                    short(r.case.speed_m_s),
                    r.result.outcome.name()
                ),
                points: r
                    .result
                    .samples
                    .iter()
                    .map(|s| (s.t_s / 86_400.0, s.r_m / 1e3))
                    .collect(),
            })
            .collect();
        let name = track(format!("r_vs_time_mass_ratio_{}", short(m)), i);
        let title = format!(
            "Deployment at various speeds ({} model): m~ = {}, Lf = {} km, h0 = {} km, e = {}",
            study.base.model.name(),
            short(m),
            short(study.base.final_length_m / 1e3),
            short(h0 / 1e3),
            short(e0)
        );
        save_plot(
            dir,
            &name,
            svg,
            Labels {
                title: &title,
                x: "time (days)",
                y: "R (km)",
            },
            &curves,
        )?;
        names.push(format!("{name}.png"));
    }
    // With several eccentricities: one curve per e at the mass ratio nearest 0; else one per m~.
    let m_mid =
        study.mass_ratios.iter().copied().fold(
            f64::NAN,
            |a, m| if a.is_nan() || m.abs() < a.abs() { m } else { a },
        );
    let by_e = study.eccentricities.len() > 1;
    for (i, &v) in study.speeds_m_s.iter().enumerate() {
        let curves: Vec<Curve> = rows
            .iter()
            .filter(|r| r.case.speed_m_s == v && at(&r.case))
            .filter(|r| {
                if by_e {
                    r.case.mass_ratio == m_mid
                } else {
                    r.case.eccentricity == e0
                }
            })
            .map(|r| Curve {
                label: if by_e {
                    format!("e = {}", short(r.case.eccentricity))
                } else {
                    format!("m~ = {}", short(r.case.mass_ratio))
                },
                points: r
                    .result
                    .samples
                    .iter()
                    .map(|s| (s.length_m / 1e3, s.r_m / 1e3))
                    .collect(),
            })
            .collect();
        let name = track(format!("r_vs_length_speed_{}m_s", short(v)), i);
        let fixed = if by_e {
            format!("m~ = {}", short(m_mid))
        } else {
            format!("e = {}", short(e0))
        };
        let title = format!(
            "R against deployed length ({} model): L'0 = {} m/s, {fixed}, h0 = {} km",
            study.base.model.name(),
            short(v),
            short(h0 / 1e3)
        );
        save_plot(
            dir,
            &name,
            svg,
            Labels {
                title: &title,
                x: "deployed length L (km)",
                y: "R (km)",
            },
            &curves,
        )?;
        names.push(format!("{name}.png"));
    }
    Ok(names)
}
