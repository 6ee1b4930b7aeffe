//! `tetherdyn deploy`: one short-tether deployment from one initial position, under any deployer
//! law: constant or quadratic friction (ends at L' = 0 or L = Lf), feedback control (ends at
//! `length_reached`, `full`, `collapsed` or the time limit, then runs on for the settle window) or a
//! prescribed length (ends at L = Lf, the table's end or the time limit; the tension is computed
//! and every `slack` interval reported). The CSV carries the tension (tension_nd, tension_n).

mod flexible;

use crate::args::flexible::FlexArgs;
use crate::args::mission::{constants_line, MissionArgs};
use crate::args::num::NumArgs;
use crate::outln;
use crate::output::OutputArgs;
use crate::output::{csv_bytes, OutputGuard};
use crate::output::{num, num_sig, short};
use crate::progress::Bars;
use anyhow::Result;
use serde::Serialize;
use tetherdyn_analysis::api::deploy::{DumbbellDeploy, Report, Request};
use tetherdyn_analysis::api::{Cancel, Control};
use tetherdyn_analysis::fields::Dialect;
use tetherdyn_analysis::short::deploy::DeploySummary;
use tetherdyn_figures::deploy::Figure;
use tetherdyn_figures::write_figure_atomic;

/// Flags of `tetherdyn deploy`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub mission: MissionArgs,
    /// Initial in-plane angle theta0 in degrees (a bare number, or 5deg, 5°), in [-90, 90]
    /// (flexible model: [-360, 360], 180 = B below A) [default: 0; flexible start deployed: 180].
    #[arg(
        long,
        value_name = "ANGLE",
        value_parser = crate::units::angle_deg,
        allow_hyphen_values = true,
        help_heading = "Initial position"
    )]
    pub theta: Option<f64>,
    /// Initial out-of-plane angle phi0 in degrees (a bare number, or -30deg), in [-90, 90]
    /// [default: 0].
    #[arg(
        long,
        value_name = "ANGLE",
        value_parser = crate::units::angle_deg,
        allow_hyphen_values = true,
        help_heading = "Initial position"
    )]
    pub phi: Option<f64>,
    #[command(flatten)]
    pub flex: FlexArgs,
    #[command(flatten)]
    pub num: NumArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The JSON report: the library's summary and the output folder.
#[derive(Serialize)]
struct CliReport {
    #[serde(flatten)]
    summary: DeploySummary,
    out_dir: String,
}

impl std::ops::Deref for CliReport {
    type Target = DeploySummary;
    fn deref(&self) -> &DeploySummary {
        &self.summary
    }
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    args.flex.check_model()?;
    let (mission, mission_note) = args.mission.input_with(|m| args.flex.fill(m))?;
    let req = Request {
        mission,
        mission_note,
        model: args.flex.model.clone(),
        theta: args.theta,
        phi: args.phi,
        numerics: args.num.numerics(args.flex.integrator.clone())?,
        dialect: Dialect::Cli,
        out: args.output.out.clone(),
    };
    let bars = Bars::new(args.output.json);
    let ctl = Control::new(Cancel::new(), &bars);
    match tetherdyn_analysis::api::deploy::run(&req, &ctl)? {
        Report::Dumbbell(d) => write_dumbbell(&args.output, &d),
        Report::Flexible(f) => flexible::write(&args.output, &f),
    }
}

/// Writes trajectory.csv and the figure of a dumbbell deployment and prints the report.
fn write_dumbbell(o: &OutputArgs, d: &DumbbellDeploy) -> Result<()> {
    let (m, theta, phi) = (&d.mission, d.theta, d.phi);
    let rows = &d.deployment.rows;
    let mut files = OutputGuard::create(o.out.as_deref(), "deploy")?;
    let dir = files.dir().to_path_buf();
    files.write("trajectory.csv", &csv_bytes(rows)?)?;
    let fig = Figure {
        rows,
        label: &m.label,
        theta,
        phi,
        with_tension: d.deployment.with_tension,
        marker: d.deployment.marker,
    };
    write_figure_atomic(&files.track("deploy.png"), |p| fig.draw(p, false))?;
    if o.svg {
        write_figure_atomic(&files.track("deploy.svg"), |p| fig.draw(p, true))?;
    }
    files.commit();
    let report = CliReport {
        summary: d.deployment.summary.clone(),
        out_dir: dir.display().to_string(),
    };
    if o.json {
        outln!("{}", serde_json::to_string(&report)?)?;
    } else {
        let speed_scale = m.dim.as_ref().map_or(1.0, |d| d.orbital_rate() * d.length_m);
        print_report(&report, &m.label, &constants_line(m), theta, phi, speed_scale)?;
    }
    Ok(())
}

fn print_report(
    r: &CliReport,
    label: &str,
    constants: &str,
    theta: f64,
    phi: f64,
    speed_scale: f64,
) -> Result<()> {
    // A rate below 1e-9 of the mission's speed scale Omega Lf is the integrator's rounding (L' at
    // a length_rate_zero event): it prints as 0, not as -7e-15 m/s.
    let snap = |v: f64, scale: f64| if v.abs() < 1e-9 * scale { 0.0 } else { v };
    let speed = |v: f64| num_sig(snap(v, speed_scale), 5, 3);
    outln!("mission      {label}")?;
    outln!("constants    {constants}")?;
    outln!("law          {}", r.law)?;
    if r.brake != "locking" {
        outln!("brake        {}", r.brake)?;
    }
    if r.law != "prescribed" {
        outln!(
            "nondim       T~0 = {}, L~'0 = {}",
            num_sig(r.nd_tension, 6, 4),
            num_sig(r.nd_speed, 6, 4)
        )?;
    }
    outln!(
        "IP           theta0 = {} deg, phi0 = {} deg",
        short(theta),
        short(phi)
    )?;
    outln!("outcome      {}", r.outcome)?;
    match r.final_length_m {
        Some(l) => outln!(
            "final length {} m ({} % of Lf)",
            num_sig(l, 3, 4),
            num_sig(100.0 * r.final_length_fraction, 4, 3)
        )?,
        None => outln!(
            "final length {} % of Lf",
            num_sig(100.0 * r.final_length_fraction, 4, 3)
        )?,
    }
    let time = match r.stop_time_s {
        Some(t) => format!(
            "{} s = {} min ({} orbits)",
            num_sig(t, 3, 4),
            num_sig(t / 60.0, 2, 3),
            num_sig(r.stop_time_orbits, 5, 3)
        ),
        None => format!(
            "t~ = {} ({} orbits)",
            num_sig(r.stop_time_nd, 6, 4),
            num_sig(r.stop_time_orbits, 5, 3)
        ),
    };
    outln!("stop time    {time}")?;
    if r.law != "constant" {
        match r.final_speed_m_s {
            Some(v) => outln!("final speed  {} m/s", speed(v))?,
            None => outln!(
                "final speed  L~' = {}",
                num_sig(snap(r.final_speed_nd, 1.0), 6, 4)
            )?,
        }
        match (r.tension_min_n, r.tension_max_n) {
            (Some(a), Some(b)) => outln!("tension      {} N to {} N", num_sig(a, 5, 3), num_sig(b, 5, 3))?,
            _ => outln!(
                "tension      T~ from {} to {}",
                num_sig(r.tension_min_nd, 6, 4),
                num_sig(r.tension_max_nd, 6, 4)
            )?,
        }
        outln!(
            "libration    max |theta| = {} deg, max |phi| = {} deg (to the end event)",
            num(r.theta_max_abs_deg, 3),
            num(r.phi_max_abs_deg, 3)
        )?;
    }
    if let Some(l) = &r.libration_after {
        outln!(
            "after        {} orbits at Lc: max |theta| = {} deg, max |phi| = {} deg, max |L - Lc| = {} % of Lc",
            num_sig(l.window_orbits, 2, 3),
            num(l.theta_max_abs_deg, 4),
            num(l.phi_max_abs_deg, 4),
            num(100.0 * l.length_error_max_fraction_of_lc, 4)
        )?;
    }
    match (r.slack_time_s, r.slack_time_nd) {
        (Some(t), _) => outln!("slack        first at {} s", num_sig(t, 3, 4))?,
        (None, Some(t)) => outln!("slack        first at t~ = {}", num_sig(t, 6, 4))?,
        _ if r.law == "prescribed" => outln!("slack        none (the required tension stays >= 0)")?,
        _ => {}
    }
    const SHOWN: usize = 20;
    if r.events.len() > SHOWN {
        outln!(
            "events       {} (the first {SHOWN} below; all in --json)",
            r.events.len()
        )?;
    }
    for e in r.events.iter().take(SHOWN) {
        let when = match e.t_s {
            Some(t) => format!("{} s", num_sig(t, 3, 4)),
            None => format!("t~ = {}", num_sig(e.t_nd, 6, 4)),
        };
        let at = match (e.length_m, e.length_rate_m_s) {
            (Some(l), Some(v)) => format!("L = {} m, L' = {} m/s", num_sig(l, 3, 4), speed(v)),
            _ => format!("L~ = {}", num_sig(e.length_fraction, 6, 4)),
        };
        outln!("event        {:<17} {when:>14}  {at}", e.name)?;
    }
    outln!(
        "steps        {} accepted, {} rejected, {} RHS evaluations",
        r.steps,
        r.rejected_steps,
        r.rhs_evaluations
    )?;
    outln!("wrote        {}/trajectory.csv, deploy.png", r.out_dir)?;
    Ok(())
}
