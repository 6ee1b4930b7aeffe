//! `tetherdyn deploy`: one short-tether deployment from one initial position, under any deployer
//! law: constant or quadratic friction (ends at L' = 0 or L = Lf), feedback control (ends at
//! `length_reached`, `full`, `collapsed` or the time limit, then runs on for the settle window) or a
//! prescribed length (ends at L = Lf, the table's end or the time limit; the tension is computed
//! and every `slack` interval reported). The CSV carries the tension (tension_nd, tension_n).

use crate::error::input;
use crate::input_bail;
use crate::mission::{check_range, constants_line, MissionArgs};
use crate::numargs::NumArgs;
use crate::outln;
use crate::output::OutputArgs;
use crate::output::{csv_bytes, write_figure_atomic, OutputGuard};
use crate::plot::{init_fonts, FONT};
use anyhow::Result;
use plotters::prelude::*;
use serde::Serialize;
use std::path::Path;
use tetherdyn_analysis::brake::{stick_slip_from, BrakePhase};
use tetherdyn_analysis::control::{run_feedback, run_prescribed, ControlEvent, Libration, Sample};
use tetherdyn_analysis::sweep::{deploy_scalar, deploy_scalar_sampled, SweepOptions};
use tetherdyn_models::short::brake::demanded_tension;
use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::{Formulation, InitialPosition, TensionLaw};

/// Flags of `tetherdyn deploy`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub mission: MissionArgs,
    /// Initial in-plane angle theta0 in degrees (a bare number, or 5deg, 5°), in [-90, 90].
    #[arg(
        long,
        value_name = "ANGLE",
        default_value = "0",
        value_parser = crate::units::angle_deg,
        allow_hyphen_values = true,
        help_heading = "Initial position"
    )]
    pub theta: f64,
    /// Initial out-of-plane angle phi0 in degrees (a bare number, or -30deg), in [-90, 90].
    #[arg(
        long,
        value_name = "ANGLE",
        default_value = "0",
        value_parser = crate::units::angle_deg,
        allow_hyphen_values = true,
        help_heading = "Initial position"
    )]
    pub phi: f64,
    #[command(flatten)]
    pub num: NumArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// One row of the time-series CSV.
#[derive(Serialize)]
struct Row {
    t_nd: f64,
    t_s: Option<f64>,
    length_frac: f64,
    length_m: Option<f64>,
    length_rate_nd: f64,
    length_rate_m_s: Option<f64>,
    theta_deg: f64,
    phi_deg: f64,
    theta_rate_nd: f64,
    phi_rate_nd: f64,
    /// Tension acting (friction and feedback laws) or required (prescribed law, unclipped).
    tension_nd: f64,
    tension_n: Option<f64>,
}

/// An event in the report, with dimensional values where the mission has them.
#[derive(Serialize)]
struct EventOut {
    name: &'static str,
    t_nd: f64,
    t_s: Option<f64>,
    length_fraction: f64,
    length_m: Option<f64>,
    length_rate_m_s: Option<f64>,
}

#[derive(Serialize)]
struct LibrationOut {
    window_orbits: f64,
    theta_max_abs_deg: f64,
    phi_max_abs_deg: f64,
    length_error_max_fraction_of_lc: f64,
    length_rate_max_abs_m_s: Option<f64>,
    length_rate_max_abs_nd: f64,
}

#[derive(Serialize)]
struct Report {
    outcome: &'static str,
    law: &'static str,
    /// The brake at L' = 0: locking or stick-slip (events held / slides / slack).
    brake: &'static str,
    final_length_m: Option<f64>,
    final_length_fraction: f64,
    final_speed_m_s: Option<f64>,
    final_speed_nd: f64,
    stop_time_s: Option<f64>,
    stop_time_nd: f64,
    stop_time_orbits: f64,
    nd_tension: f64,
    nd_speed: f64,
    theta0_deg: f64,
    phi0_deg: f64,
    /// Largest |theta| and |phi| up to the end event.
    theta_max_abs_deg: f64,
    phi_max_abs_deg: f64,
    tension_min_n: Option<f64>,
    tension_max_n: Option<f64>,
    tension_min_nd: f64,
    tension_max_nd: f64,
    /// First `slack` event (prescribed: required tension < 0; feedback with T_min = 0: command < 0).
    slack_time_s: Option<f64>,
    slack_time_nd: Option<f64>,
    events: Vec<EventOut>,
    /// Feedback runs: libration over the settle window after length_reached.
    libration_after: Option<LibrationOut>,
    steps: u32,
    rejected_steps: u32,
    rhs_evaluations: usize,
    formulation: Option<Formulation>,
    out_dir: String,
}

/// What every law's run gives the report.
struct RunOut {
    outcome: &'static str,
    end: Sample,
    events: Vec<ControlEvent>,
    libration: Option<Libration>,
    steps: u32,
    rejected: u32,
    rhs_evals: usize,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    crate::output::check_given(args.output.out.as_deref())?;
    let m = args.mission.resolve_for_deploy()?;
    let theta = check_range("theta", args.theta, -90.0, 90.0)?;
    let phi = check_range("phi", args.phi, -90.0, 90.0)?;
    let mut opts = args.num.options()?;
    opts.brake = m.brake;
    if m.prescribed.is_some() {
        if args.num.formulation.is_some() {
            input_bail!(
                "formulation: does not apply to law prescribed (its model has its own state theta, phi and their rates)"
            );
        }
        if phi.abs() == 90.0 {
            input_bail!("phi: the prescribed model's angles are singular at ±90 degrees; use |phi| < 90");
        }
    }
    let ip = InitialPosition::from_deg(theta, phi);

    let mut samples: Vec<Sample> = Vec::new();
    let out = if let Some(profile) = &m.prescribed {
        let r = run_prescribed(profile, ip.theta0_rad, ip.phi0_rad, &opts, true, &mut |s| {
            samples.push(*s)
        });
        RunOut {
            outcome: r.end.as_str(),
            end: r.at_end,
            events: r.events,
            libration: None,
            steps: r.stats.accepted as u32,
            rejected: r.stats.rejected as u32,
            rhs_evals: r.stats.rhs_evals,
        }
    } else if let TensionLaw::Feedback { .. } = m.law {
        let r = run_feedback(&m.law, m.nd.nd_speed, ip, &opts, &m.feedback, &mut |s| {
            samples.push(*s)
        });
        RunOut {
            outcome: r.end.as_str(),
            end: r.at_end,
            events: r.events,
            libration: r.libration,
            steps: r.stats.accepted as u32,
            rejected: r.stats.rejected as u32,
            rhs_evals: r.stats.rhs_evals,
        }
    } else if let Some(ts) = opts.brake.static_friction(m.law.tension(opts.eps, 0.0)) {
        // Stick-slip brake: the phase log gives each sample its tension (sliding: the law; held:
        // the demanded tension the brake supplies; slack: 0) and the report its events.
        let law = m.law;
        let ts = ts.max(law.tension(opts.eps, 0.0));
        let y0 = Cartesian::initial_state(ip, opts.eps, m.nd.nd_speed);
        let first = stick_slip_from(&law, ts, y0, BrakePhase::Sliding, &opts, None, &mut |_, _| {});
        let dt = (first.end.stop_time / 500.0).max(1e-12);
        let cart = SweepOptions {
            formulation: Formulation::Cartesian,
            ..opts
        };
        let mut raw: Vec<(f64, [f64; 6])> = Vec::new();
        let r = stick_slip_from(&law, ts, y0, BrakePhase::Sliding, &cart, Some(dt), &mut |t, y| {
            raw.push((t, *y))
        });
        let phase_at = |t: f64| {
            // The phase of the segment holding t (a switch time belongs to the segment it ends).
            let k = r.switches.partition_point(|s| s.0 < t).max(1) - 1;
            r.switches[k].1
        };
        for (t, y) in &raw {
            let s = Cartesian::to_spherical(y);
            let tension = match phase_at(*t) {
                BrakePhase::Sliding => law.tension(s[0], s[3]),
                BrakePhase::Held => demanded_tension(y),
                BrakePhase::Slack => 0.0,
            };
            samples.push(Sample {
                t: *t,
                length: s[0],
                length_rate: s[3],
                theta: s[1],
                phi: s[2],
                theta_rate: s[4],
                phi_rate: s[5],
                tension,
            });
        }
        let events = r
            .switches
            .iter()
            .skip(1)
            .map(|&(t, p)| {
                let k = raw.partition_point(|x| x.0 < t).min(raw.len() - 1);
                let y = &raw[k].1;
                ControlEvent {
                    name: match p {
                        BrakePhase::Sliding => "slides",
                        BrakePhase::Held => "held",
                        BrakePhase::Slack => "slack",
                    },
                    t,
                    length: Cartesian::length(y),
                    length_rate: Cartesian::length_rate(y),
                }
            })
            .collect();
        let last = *samples.last().expect("the observer sees the start");
        RunOut {
            outcome: r.end.outcome.as_str(),
            end: Sample {
                t: r.end.stop_time,
                length: r.end.final_fraction,
                ..last
            },
            events,
            libration: None,
            steps: r.end.steps,
            rejected: r.end.rejected,
            rhs_evals: r.stats.rhs_evals,
        }
    } else {
        let law = m.law;
        let form = opts.formulation;
        // A first pass finds the stop time; the second, identical integration samples its dense
        // output 500 times for a smooth time series (the step ends alone are too coarse to plot).
        let (first, _) = deploy_scalar(&m.law, m.nd.nd_speed, ip, &opts, &mut |_, _| {});
        let dt = (first.stop_time / 500.0).max(1e-12);
        let (end, stats) = deploy_scalar_sampled(&m.law, m.nd.nd_speed, ip, &opts, Some(dt), &mut |t, y| {
            let s = match form {
                Formulation::Cartesian => Cartesian::to_spherical(y),
                Formulation::Spherical => *y,
            };
            samples.push(Sample {
                t,
                length: s[0],
                length_rate: s[3],
                theta: s[1],
                phi: s[2],
                theta_rate: s[4],
                phi_rate: s[5],
                tension: law.tension(s[0], s[3]),
            })
        });
        let last = *samples.last().expect("the observer sees the start");
        RunOut {
            outcome: end.outcome.as_str(),
            end: Sample {
                t: end.stop_time,
                length: end.final_fraction,
                ..last
            },
            events: Vec::new(),
            libration: None,
            steps: end.steps,
            rejected: end.rejected,
            rhs_evals: stats.rhs_evals,
        }
    };
    if out.outcome == "integration_failed" {
        anyhow::bail!(
            "integration: the integration failed at theta0 = {theta} deg, phi0 = {phi} deg after {} accepted \
             and {} rejected steps (step-size underflow, a non-finite state or the step budget spent); \
             the mission or the tolerances are outside what the integrator resolves",
            out.steps,
            out.rejected
        );
    }
    let omega = m.dim.as_ref().map(|d| d.orbital_rate());
    let lf = m.dim.as_ref().map(|d| d.length_m);
    let vscale = omega.zip(lf).map(|(w, l)| w * l);
    let fscale = m
        .dim
        .as_ref()
        .map(|d| d.mass_kg * d.length_m * d.orbital_rate().powi(2));
    let rows: Vec<Row> = samples
        .iter()
        .map(|s| Row {
            t_nd: s.t,
            t_s: omega.map(|w| s.t / w),
            length_frac: s.length,
            length_m: lf.map(|l| s.length * l),
            length_rate_nd: s.length_rate,
            length_rate_m_s: vscale.map(|v| s.length_rate * v),
            theta_deg: s.theta.to_degrees(),
            phi_deg: s.phi.to_degrees(),
            theta_rate_nd: s.theta_rate,
            phi_rate_nd: s.phi_rate,
            tension_nd: s.tension,
            tension_n: fscale.map(|f| s.tension * f),
        })
        .collect();
    if rows.iter().any(|r| {
        !(r.length_frac.is_finite()
            && r.theta_deg.is_finite()
            && r.phi_deg.is_finite()
            && r.tension_nd.is_finite())
    }) {
        return Err(input(
            "mission: the integration produced non-finite values; check the inputs",
        ));
    }
    let t_end = out.end.t;
    let upto = |s: &&Sample| s.t <= t_end;
    let theta_max = samples
        .iter()
        .filter(upto)
        .fold(0.0f64, |a, s| a.max(s.theta.abs()));
    let phi_max = samples
        .iter()
        .filter(upto)
        .fold(0.0f64, |a, s| a.max(s.phi.abs()));
    let tmin = samples.iter().fold(f64::INFINITY, |a, s| a.min(s.tension));
    let tmax = samples.iter().fold(f64::NEG_INFINITY, |a, s| a.max(s.tension));
    let slack = out.events.iter().find(|e| e.name == "slack").map(|e| e.t);
    let law_name = if m.prescribed.is_some() {
        "prescribed"
    } else {
        m.law.name()
    };
    let with_tension = law_name != "constant" || m.brake.is_stick_slip();
    let marker = out.libration.map(|_| t_end);

    let mut files = OutputGuard::create(args.output.out.as_deref(), "deploy")?;
    let dir = files.dir().to_path_buf();
    files.write("trajectory.csv", &csv_bytes(&rows)?)?;
    let fig = Figure {
        rows: &rows,
        label: &m.label,
        theta,
        phi,
        with_tension,
        marker,
    };
    write_figure_atomic(&files.track("deploy.png"), |p| fig.draw(p, false))?;
    if args.output.svg {
        write_figure_atomic(&files.track("deploy.svg"), |p| fig.draw(p, true))?;
    }
    files.commit();

    let report = Report {
        outcome: out.outcome,
        law: law_name,
        brake: m.brake.name(),
        final_length_m: lf.map(|l| out.end.length * l),
        final_length_fraction: out.end.length,
        final_speed_m_s: vscale.map(|v| out.end.length_rate * v),
        final_speed_nd: out.end.length_rate,
        stop_time_s: omega.map(|w| t_end / w),
        stop_time_nd: t_end,
        stop_time_orbits: t_end / (2.0 * std::f64::consts::PI),
        nd_tension: m.nd.nd_tension,
        nd_speed: m.nd.nd_speed,
        theta0_deg: theta,
        phi0_deg: phi,
        theta_max_abs_deg: theta_max.to_degrees(),
        phi_max_abs_deg: phi_max.to_degrees(),
        tension_min_n: fscale.map(|f| tmin * f),
        tension_max_n: fscale.map(|f| tmax * f),
        tension_min_nd: tmin,
        tension_max_nd: tmax,
        slack_time_s: slack.zip(omega).map(|(t, w)| t / w),
        slack_time_nd: slack,
        events: out
            .events
            .iter()
            .map(|e| EventOut {
                name: e.name,
                t_nd: e.t,
                t_s: omega.map(|w| e.t / w),
                length_fraction: e.length,
                length_m: lf.map(|l| e.length * l),
                length_rate_m_s: vscale.map(|v| e.length_rate * v),
            })
            .collect(),
        libration_after: out.libration.map(|l| LibrationOut {
            window_orbits: l.window / (2.0 * std::f64::consts::PI),
            theta_max_abs_deg: l.theta_max_abs_rad.to_degrees(),
            phi_max_abs_deg: l.phi_max_abs_rad.to_degrees(),
            length_error_max_fraction_of_lc: l.length_error_max,
            length_rate_max_abs_m_s: vscale.map(|v| l.length_rate_max_abs * v),
            length_rate_max_abs_nd: l.length_rate_max_abs,
        }),
        steps: out.steps,
        rejected_steps: out.rejected,
        rhs_evaluations: out.rhs_evals,
        formulation: m.prescribed.is_none().then_some(opts.formulation),
        out_dir: dir.display().to_string(),
    };
    if args.output.json {
        outln!("{}", serde_json::to_string(&report)?)?;
    } else {
        print_report(&report, &m.label, &constants_line(&m), theta, phi)?;
    }
    Ok(())
}

fn print_report(r: &Report, label: &str, constants: &str, theta: f64, phi: f64) -> Result<()> {
    outln!("mission      {label}")?;
    outln!("constants    {constants}")?;
    outln!("law          {}", r.law)?;
    if r.brake != "locking" {
        outln!("brake        {}", r.brake)?;
    }
    if r.law != "prescribed" {
        outln!("nondim       T~0 = {:.6}, L~'0 = {:.6}", r.nd_tension, r.nd_speed)?;
    }
    outln!("IP           theta0 = {theta} deg, phi0 = {phi} deg")?;
    outln!("outcome      {}", r.outcome)?;
    match r.final_length_m {
        Some(l) => outln!(
            "final length {:.3} m ({:.4} % of Lf)",
            l,
            100.0 * r.final_length_fraction
        )?,
        None => outln!("final length {:.4} % of Lf", 100.0 * r.final_length_fraction)?,
    }
    let time = match r.stop_time_s {
        Some(t) => format!(
            "{:.3} s = {:.2} min ({:.5} orbits)",
            t,
            t / 60.0,
            r.stop_time_orbits
        ),
        None => format!("t~ = {:.6} ({:.5} orbits)", r.stop_time_nd, r.stop_time_orbits),
    };
    outln!("stop time    {time}")?;
    if r.law != "constant" {
        match r.final_speed_m_s {
            Some(v) => outln!("final speed  {v:.5} m/s")?,
            None => outln!("final speed  L~' = {:.6}", r.final_speed_nd)?,
        }
        match (r.tension_min_n, r.tension_max_n) {
            (Some(a), Some(b)) => outln!("tension      {a:.5} N to {b:.5} N")?,
            _ => outln!(
                "tension      T~ from {:.6} to {:.6}",
                r.tension_min_nd,
                r.tension_max_nd
            )?,
        }
        outln!(
            "libration    max |theta| = {:.3} deg, max |phi| = {:.3} deg (to the end event)",
            r.theta_max_abs_deg,
            r.phi_max_abs_deg
        )?;
    }
    if let Some(l) = &r.libration_after {
        outln!(
            "after        {:.2} orbits at Lc: max |theta| = {:.4} deg, max |phi| = {:.4} deg, max |L - Lc| = {:.4} % of Lc",
            l.window_orbits,
            l.theta_max_abs_deg,
            l.phi_max_abs_deg,
            100.0 * l.length_error_max_fraction_of_lc
        )?;
    }
    match (r.slack_time_s, r.slack_time_nd) {
        (Some(t), _) => outln!("slack        first at {t:.3} s")?,
        (None, Some(t)) => outln!("slack        first at t~ = {t:.6}")?,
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
            Some(t) => format!("{t:.3} s"),
            None => format!("t~ = {:.6}", e.t_nd),
        };
        let at = match (e.length_m, e.length_rate_m_s) {
            (Some(l), Some(v)) => format!("L = {l:.3} m, L' = {v:.5} m/s"),
            _ => format!("L~ = {:.6}", e.length_fraction),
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

/// The time-history figure: L, theta, phi; with L', tension for laws other than constant.
struct Figure<'a> {
    rows: &'a [Row],
    label: &'a str,
    theta: f64,
    phi: f64,
    with_tension: bool,
    /// Time (t~) of the end event when the run went on after it (feedback settle window).
    marker: Option<f64>,
}

type Getter = Box<dyn Fn(&Row) -> f64>;

impl Figure<'_> {
    fn draw(&self, path: &Path, svg: bool) -> Result<()> {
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
            let fx = crate::plot::axis_formatter(0.0, x_end);
            let fy = crate::plot::axis_formatter(lo - pad, hi + pad);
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
