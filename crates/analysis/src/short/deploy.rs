//! One short-tether deployment from one initial position, under any deployer law: constant or
//! quadratic friction (ends at L' = 0 or L = Lf), feedback control (ends at `length_reached`,
//! `full`, `collapsed` or the time limit, then runs on for the settle window), a prescribed length
//! (ends at L = Lf, the table's end or the time limit; the tension is computed and every `slack`
//! interval reported) or the stick-slip brake. Returns the dense-sampled time series (500 samples
//! of the dense output over the run) with dimensional columns where the mission has them, and the
//! run's summary. The equations are those of docs/model.md.

use crate::error::InputError;
use crate::mission::Resolved;
use crate::short::brake::{stick_slip_from, BrakePhase, StickSlip};
use crate::short::control::{run_feedback, run_prescribed, sample_of, ControlEvent, Libration, Sample};
use crate::short::sweep::{deploy_scalar, deploy_scalar_sampled, SweepOptions};
use serde::Serialize;
use tetherdyn_models::short::brake::demanded_tension;
use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::{Formulation, InitialPosition};

/// One row of the time-series CSV.
#[derive(Debug, Clone, Serialize)]
pub struct TrajectoryRow {
    /// Time t~ = Omega t, nondimensional.
    pub t_nd: f64,
    /// Time t, in s (dimensional missions only).
    pub t_s: Option<f64>,
    /// Deployed length L~ = L/Lf, nondimensional.
    pub length_frac: f64,
    /// Deployed length L, in m (dimensional missions only).
    pub length_m: Option<f64>,
    /// Deployment rate L~' = L' / (Omega Lf), nondimensional.
    pub length_rate_nd: f64,
    /// Deployment rate L', in m/s (dimensional missions only).
    pub length_rate_m_s: Option<f64>,
    /// In-plane angle theta from the local vertical, in degrees.
    pub theta_deg: f64,
    /// Out-of-plane angle phi, in degrees.
    pub phi_deg: f64,
    /// In-plane rate theta' = d theta / dt~, in rad per unit t~ (i.e. in units of Omega).
    pub theta_rate_nd: f64,
    /// Out-of-plane rate phi' = d phi / dt~, in rad per unit t~ (i.e. in units of Omega).
    pub phi_rate_nd: f64,
    /// Tension T~ = T / (mbar Lf Omega^2), nondimensional: acting (friction and feedback laws,
    /// stick-slip brake) or required (prescribed law, unclipped).
    pub tension_nd: f64,
    /// The same tension T, in N (dimensional missions only).
    pub tension_n: Option<f64>,
}

impl TrajectoryRow {
    /// The end body's position relative to the deployer in the orbital frame (x radial, y along
    /// the orbit, z normal to it), in units of Lf: r~ = L~ (cos phi cos theta, cos phi sin theta,
    /// sin phi) (docs/model.md, §2.4).
    pub fn orbital_position_nd(&self) -> [f64; 3] {
        let (th, ph) = (self.theta_deg.to_radians(), self.phi_deg.to_radians());
        let l = self.length_frac;
        [l * ph.cos() * th.cos(), l * ph.cos() * th.sin(), l * ph.sin()]
    }
}

/// An event in the report, with dimensional values where the mission has them.
#[derive(Debug, Clone, Serialize)]
pub struct DeployEvent {
    /// The event's name (see [`ControlEvent::name`]).
    pub name: &'static str,
    /// Time t~ of the event, nondimensional (Omega t).
    pub t_nd: f64,
    /// Time of the event, in s (dimensional missions only).
    pub t_s: Option<f64>,
    /// Length L~ = L/Lf at the event, nondimensional.
    pub length_fraction: f64,
    /// Length at the event, in m (dimensional missions only).
    pub length_m: Option<f64>,
    /// Deployment rate L' at the event, in m/s (dimensional missions only).
    pub length_rate_m_s: Option<f64>,
}

/// A feedback run's residual libration over the settle window after `length_reached`
/// ([`Libration`] in report units).
#[derive(Debug, Clone, Serialize)]
pub struct LibrationSummary {
    /// Length of the settle window, in orbits (t~ / 2 pi).
    pub window_orbits: f64,
    /// Largest |theta| in the window, in degrees.
    pub theta_max_abs_deg: f64,
    /// Largest |phi| in the window, in degrees.
    pub phi_max_abs_deg: f64,
    /// Largest |L - Lc| / Lc in the window, as a fraction of the commanded length Lc.
    pub length_error_max_fraction_of_lc: f64,
    /// Largest |L'| in the window, in m/s (dimensional missions only).
    pub length_rate_max_abs_m_s: Option<f64>,
    /// Largest |L~'| in the window, nondimensional (units of Omega Lf).
    pub length_rate_max_abs_nd: f64,
}

/// The report of one deployment: outcome, final state, extremes, events and work counters, with
/// dimensional values (the `Option`s) where the mission has them.
#[derive(Debug, Clone, Serialize)]
pub struct DeploySummary {
    /// How the run ended, named as by [`crate::short::sweep::Outcome::as_str`] (friction laws),
    /// [`ControlEnd::as_str`](crate::short::control::ControlEnd::as_str) (feedback) or
    /// [`PrescribedEnd::as_str`](crate::short::control::PrescribedEnd::as_str) (prescribed length).
    pub outcome: &'static str,
    /// The deployer law: `constant`, `quadratic`, `feedback` or `prescribed`.
    pub law: &'static str,
    /// The brake at L' = 0: locking or stick-slip (events held / slides / slack).
    pub brake: &'static str,
    /// Final length L at the end event, in m (dimensional missions only).
    pub final_length_m: Option<f64>,
    /// Final length L~ = L/Lf at the end event, nondimensional.
    pub final_length_fraction: f64,
    /// Deployment rate L' at the end event, in m/s (dimensional missions only).
    pub final_speed_m_s: Option<f64>,
    /// Deployment rate L~' at the end event, nondimensional (units of Omega Lf).
    pub final_speed_nd: f64,
    /// Time of the end event, in s (dimensional missions only).
    pub stop_time_s: Option<f64>,
    /// Time t~ of the end event, nondimensional (Omega t).
    pub stop_time_nd: f64,
    /// Time of the end event, in orbits (t~ / 2 pi).
    pub stop_time_orbits: f64,
    /// The mission's T~0, nondimensional (eq. 2.10; T~min for the feedback law).
    pub nd_tension: f64,
    /// The mission's L~'0 = L'0 / (Omega Lf), nondimensional (eq. 2.10).
    pub nd_speed: f64,
    /// Initial in-plane angle theta0, in degrees.
    pub theta0_deg: f64,
    /// Initial out-of-plane angle phi0, in degrees.
    pub phi0_deg: f64,
    /// Largest |theta| up to the end event, in degrees.
    pub theta_max_abs_deg: f64,
    /// Largest |phi| up to the end event, in degrees.
    pub phi_max_abs_deg: f64,
    /// Smallest tension over the time series, in N (dimensional missions only).
    pub tension_min_n: Option<f64>,
    /// Largest tension over the time series, in N (dimensional missions only).
    pub tension_max_n: Option<f64>,
    /// Smallest tension T~ over the time series, nondimensional (negative: slack).
    pub tension_min_nd: f64,
    /// Largest tension T~ over the time series, nondimensional.
    pub tension_max_nd: f64,
    /// Time of the first `slack` event, in s (prescribed: required tension < 0; feedback with
    /// T_min = 0: command < 0); dimensional missions only.
    pub slack_time_s: Option<f64>,
    /// Time t~ of the first `slack` event, nondimensional; `None` when the tether never went slack.
    pub slack_time_nd: Option<f64>,
    /// The run's events in time order (none for the friction laws with the locking brake).
    pub events: Vec<DeployEvent>,
    /// Feedback runs: libration over the settle window after length_reached.
    pub libration_after: Option<LibrationSummary>,
    /// Accepted integration steps.
    pub steps: u32,
    /// Rejected integration steps.
    pub rejected_steps: u32,
    /// Evaluations of the equations' right-hand side.
    pub rhs_evaluations: usize,
    /// Formulation integrated; `None` for the prescribed law (its own 4-state form).
    pub formulation: Option<Formulation>,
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

/// Why a deployment gave no result: the library's one error ([`crate::Error`]), bad input
/// ([`crate::Error::Input`]) or a failed integration ([`crate::Error::Integration`]).
pub type DeployError = crate::Error;

/// A finished deployment.
#[derive(Debug, Clone)]
pub struct Deployment {
    /// The run's summary (outcome, final state, extremes, events).
    pub summary: DeploySummary,
    /// The time series, dense-sampled.
    pub rows: Vec<TrajectoryRow>,
    /// Whether the tension varies (any law but constant friction, or the stick-slip brake): then
    /// the tension is worth plotting.
    pub with_tension: bool,
    /// The time (nondimensional) of the end event after which a feedback run settles.
    pub marker: Option<f64>,
}

/// Deploys mission `m` from the initial position (`theta_deg`, `phi_deg`) in [-90, 90] degrees
/// under `opts` (its brake is taken from the mission).
pub fn deploy(
    m: &Resolved,
    theta_deg: f64,
    phi_deg: f64,
    opts: &SweepOptions,
) -> Result<Deployment, DeployError> {
    let (theta, phi) = (theta_deg, phi_deg);
    for (field, v) in [("theta", theta), ("phi", phi)] {
        if !(v.is_finite() && (-90.0..=90.0).contains(&v)) {
            return Err(InputError::field(field, format!("must be in [-90, 90], got {v}")).into());
        }
    }
    let mut opts = *opts;
    opts.brake = m.brake;
    if m.prescribed.is_some() && phi.abs() == 90.0 {
        return Err(InputError::field(
            "phi",
            "the prescribed model's angles are singular at ±90 degrees; use |phi| < 90",
        )
        .into());
    }
    let ip = InitialPosition::from_deg(theta, phi);

    let mut samples: Vec<Sample> = Vec::new();
    let out = run_law(m, ip, &opts, &mut samples);
    if out.outcome == "integration_failed" {
        return Err(DeployError::Integration(format!(
            "integration: the integration failed at theta0 = {theta} deg, phi0 = {phi} deg after {} accepted \
             and {} rejected steps (step-size underflow, a non-finite state or the step budget spent); \
             the mission or the tolerances are outside what the integrator resolves",
            out.steps,
            out.rejected
        )));
    }
    let sc = Scales::of(m);
    let rows = rows_of(&sc, &samples);
    if rows.iter().any(|r| {
        !(r.length_frac.is_finite()
            && r.theta_deg.is_finite()
            && r.phi_deg.is_finite()
            && r.tension_nd.is_finite())
    }) {
        return Err(DeployError::Input(InputError::field(
            "mission",
            "the integration produced non-finite values; check the inputs",
        )));
    }
    let with_tension = law_name(m) != "constant" || m.brake.is_stick_slip();
    let marker = out.libration.map(|_| out.end.t);
    let summary = summary_of(m, &out, &samples, (theta, phi), opts.formulation);
    Ok(Deployment {
        summary,
        rows,
        with_tension,
        marker,
    })
}

/// The law's name in the report ("prescribed" for a prescribed length).
fn law_name(m: &Resolved) -> &'static str {
    if m.prescribed.is_some() {
        "prescribed"
    } else {
        m.law.name()
    }
}

/// Runs the mission's law from `ip`, its samples into `samples`.
fn run_law(m: &Resolved, ip: InitialPosition, opts: &SweepOptions, samples: &mut Vec<Sample>) -> RunOut {
    if let Some(profile) = &m.prescribed {
        let r = run_prescribed(profile, ip.theta0_rad, ip.phi0_rad, opts, true, &mut |s| {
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
    } else if m.law.controlled().is_some() {
        let r = run_feedback(&m.law, m.nd.nd_speed, ip, opts, &m.feedback, &mut |s| {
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
        run_stick_slip(m, ts, ip, opts, samples)
    } else {
        run_friction(m, ip, opts, samples)
    }
}

/// The stick-slip brake's run (static friction `ts`).
fn run_stick_slip(
    m: &Resolved,
    ts: f64,
    ip: InitialPosition,
    opts: &SweepOptions,
    samples: &mut Vec<Sample>,
) -> RunOut {
    // Stick-slip brake: the phase log gives each sample its tension (sliding: the law; held:
    // the demanded tension the brake supplies; slack: 0) and the report its events.
    let law = m.law;
    let ts = ts.max(law.tension(opts.eps, 0.0));
    let brake = StickSlip {
        law: &law,
        nd_static_friction: ts,
    };
    let y0 = Cartesian::initial_state(ip, opts.eps, m.nd.nd_speed);
    let first = stick_slip_from(&brake, y0, BrakePhase::Sliding, opts, None, &mut |_, _| {});
    let dt = (first.end.stop_time / 500.0).max(1e-12);
    let cart = SweepOptions {
        formulation: Formulation::Cartesian,
        ..*opts
    };
    let mut raw: Vec<(f64, [f64; 6])> = Vec::new();
    let r = stick_slip_from(&brake, y0, BrakePhase::Sliding, &cart, Some(dt), &mut |t, y| {
        raw.push((t, *y))
    });
    let phase_at = |t: f64| {
        // The phase of the segment holding t (a switch time belongs to the segment it ends).
        let k = r.switches.partition_point(|s| s.0 < t).max(1) - 1;
        r.switches[k].1
    };
    for (t, y) in &raw {
        // The law's tension while sliding; held: the demanded tension the brake supplies.
        let mut smp = sample_of(Formulation::Cartesian, &law, *t, y);
        match phase_at(*t) {
            BrakePhase::Sliding => {}
            BrakePhase::Held => smp.tension = demanded_tension(y),
            BrakePhase::Slack => smp.tension = 0.0,
        }
        samples.push(smp);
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
}

/// The friction law's run without a brake.
fn run_friction(m: &Resolved, ip: InitialPosition, opts: &SweepOptions, samples: &mut Vec<Sample>) -> RunOut {
    let law = m.law;
    let form = opts.formulation;
    // A first pass finds the stop time; the second, identical integration samples its dense
    // output 500 times for a smooth time series (the step ends alone are too coarse to plot).
    let (first, _) = deploy_scalar(&m.law, m.nd.nd_speed, ip, opts, &mut |_, _| {});
    let dt = (first.stop_time / 500.0).max(1e-12);
    let (end, stats) = deploy_scalar_sampled(&m.law, m.nd.nd_speed, ip, opts, Some(dt), &mut |t, y| {
        samples.push(sample_of(form, &law, t, y))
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
}

/// The dimensional scales of a mission (`None` for a nondimensional one).
struct Scales {
    /// Orbital rate Omega, 1/s.
    omega: Option<f64>,
    /// Full length Lf, m.
    lf: Option<f64>,
    /// Speed scale Omega Lf, m/s.
    vscale: Option<f64>,
    /// Force scale mbar Lf Omega^2, N.
    fscale: Option<f64>,
}

impl Scales {
    fn of(m: &Resolved) -> Scales {
        let omega = m.dim.as_ref().map(|d| d.orbital_rate());
        let lf = m.dim.as_ref().map(|d| d.length_m);
        let vscale = omega.zip(lf).map(|(w, l)| w * l);
        let fscale = m
            .dim
            .as_ref()
            .map(|d| d.mass_kg * d.length_m * d.orbital_rate().powi(2));
        Scales {
            omega,
            lf,
            vscale,
            fscale,
        }
    }
}

/// The time-series rows of the samples.
fn rows_of(sc: &Scales, samples: &[Sample]) -> Vec<TrajectoryRow> {
    let Scales {
        omega,
        lf,
        vscale,
        fscale,
    } = *sc;
    samples
        .iter()
        .map(|s| TrajectoryRow {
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
        .collect()
}

/// The run's summary; `(theta, phi)` the initial position in degrees.
fn summary_of(
    m: &Resolved,
    out: &RunOut,
    samples: &[Sample],
    (theta, phi): (f64, f64),
    formulation: Formulation,
) -> DeploySummary {
    let Scales {
        omega,
        lf,
        vscale,
        fscale,
    } = Scales::of(m);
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
    let law_name = law_name(m);
    DeploySummary {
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
            .map(|e| DeployEvent {
                name: e.name,
                t_nd: e.t,
                t_s: omega.map(|w| e.t / w),
                length_fraction: e.length,
                length_m: lf.map(|l| e.length * l),
                length_rate_m_s: vscale.map(|v| e.length_rate * v),
            })
            .collect(),
        libration_after: out.libration.map(|l| LibrationSummary {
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
        formulation: m.prescribed.is_none().then_some(formulation),
    }
}

#[cfg(test)]
mod tests {
    use crate::short::control::{ControlEnd, PrescribedEnd};
    use crate::short::sweep::Outcome;

    /// `deploy` refuses a run by the name "integration_failed": every law's failed end must
    /// carry it (a prescribed run reported "failed" and so passed as a result).
    #[test]
    fn every_law_names_a_failed_integration_alike() {
        assert_eq!(Outcome::Failed.as_str(), "integration_failed");
        assert_eq!(ControlEnd::Failed.as_str(), "integration_failed");
        assert_eq!(PrescribedEnd::Failed.as_str(), "integration_failed");
    }
}
