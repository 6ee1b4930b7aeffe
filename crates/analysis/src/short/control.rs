//! Single runs of the realistic deployment laws (issue 8): closed-loop feedback deployments with
//! their `length_reached` / saturation / slack events, and prescribed-length deployments with the
//! required tension and the `slack` event. Pure functions; the CLI writes the files.
//!
//! Feedback runs (law [`TensionLaw::Feedback`], and the reference law [`TensionLaw::Reference`]
//! with L~c its final length) do not end at L~' = 0: the controller may let the
//! rate pass through zero or go negative (a reel) on its way to L~c. They end at
//! - `length_reached`: |L~ - L~c| <= `length_tol` · L~c and |L~'| <= `speed_tol` (defaults 1 % of
//!   Lc and 1e-3, i.e. 1e-3 Omega Lf: 0.023 m/s for Lf = 20 km at h = 350 km);
//! - `full`: L~ = 1, the tether ran out before the controller stopped it;
//! - `collapsed`: L~ fell below eps/2 (the controller reeled the tether in);
//! - the time limit (`did_not_finish`).
//!
//! Non-terminal events recorded along the way: `saturated_min` (the command falls below T~min;
//! named `slack` when T~min = 0, where the tether then carries no tension), `saturated_max`,
//! `length_rate_zero` (L~' falls through 0, the dissertation's stop condition, not terminal here).
//! After `length_reached` the run continues for `settle_time` (default one orbit, 2 pi) under the
//! same law to measure the residual libration amplitude (max |theta|, |phi| over that window).
//!
//! Prescribed runs ([`tetherdyn_models::short::prescribed`]) integrate [theta, phi, theta', phi']
//! with L~(t~) given, compute T~ from eq. 2.7 at every output point, and report every interval in
//! which T~ < 0 (`slack` when it falls below zero, `taut` when it recovers; a start with T~ < 0
//! is `slack` at t~0; a table knot where L~' rises needs an impulsive push and is `slack` at the
//! knot). Nothing is clipped: the reported tension is the one the law requires.

use crate::short::ip::{DeployEnd, Outcome, SweepOptions};
use serde::Serialize;
use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::prescribed::{LengthProfile, Prescribed};
use tetherdyn_models::short::spherical::Spherical;
use tetherdyn_models::short::{Formulation, InitialPosition, TensionLaw};
use tetherdyn_numerics::{solve, Direction, Event, Method, Options, Span, Stats, Termination};

/// One output point of a run, in spherical variables (nondimensional; angles in radians).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time t~ = Omega t, nondimensional.
    pub t: f64,
    /// Length L~ = L/Lf, nondimensional.
    pub length: f64,
    /// Deployment rate L~' = L' / (Omega Lf), nondimensional.
    pub length_rate: f64,
    /// In-plane angle theta from the local vertical, in rad.
    pub theta: f64,
    /// Out-of-plane angle phi, in rad.
    pub phi: f64,
    /// In-plane rate theta' = d theta / dt~, in rad per unit t~.
    pub theta_rate: f64,
    /// Out-of-plane rate phi' = d phi / dt~, in rad per unit t~.
    pub phi_rate: f64,
    /// Tension T~ acting (feedback: after saturation; prescribed: the required one, unclipped).
    pub tension: f64,
}

/// A named event with its time and the length and rate there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ControlEvent {
    /// The event's name: feedback runs `length_reached`, `full`, `collapsed`, `saturated_min`
    /// (`slack` when T~min = 0), `saturated_max`, `length_rate_zero`, `time_limit`; prescribed
    /// runs `slack`, `taut`, `full` (module docs); [`crate::short::deploy`] adds `held`, `slides` and
    /// `slack` for the stick-slip brake.
    pub name: &'static str,
    /// Time t~ of the event, nondimensional (Omega t).
    pub t: f64,
    /// Length L~ = L/Lf at the event, nondimensional.
    pub length: f64,
    /// Deployment rate L~' at the event, nondimensional (units of Omega Lf).
    pub length_rate: f64,
}

/// End-condition settings of feedback runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FeedbackSettings {
    /// `length_reached` needs |L~ - L~c| <= length_tol · L~c.
    pub length_tol: f64,
    /// ... and |L~'| <= speed_tol (units of Omega Lf).
    pub speed_tol: f64,
    /// Time (t~) integrated after `length_reached` to measure the residual libration; 0 = none.
    pub settle_time: f64,
}

impl Default for FeedbackSettings {
    fn default() -> Self {
        Self {
            length_tol: 0.01,
            speed_tol: 1e-3,
            settle_time: 2.0 * std::f64::consts::PI,
        }
    }
}

impl FeedbackSettings {
    /// Checks tolerances are finite and positive, the settle time >= 0.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.length_tol.is_finite() && self.length_tol > 0.0 && self.length_tol < 1.0) {
            return Err(format!(
                "reach-tol: must be in (0, 1) as a fraction of Lc, got {}",
                self.length_tol
            ));
        }
        if !(self.speed_tol.is_finite() && self.speed_tol > 0.0) {
            return Err(format!("reach-speed: must be > 0, got {}", self.speed_tol));
        }
        if !(self.settle_time.is_finite() && self.settle_time >= 0.0) {
            return Err(format!(
                "settle-orbits: must give a finite settle time >= 0, got {}",
                self.settle_time
            ));
        }
        Ok(())
    }
}

/// How a feedback run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ControlEnd {
    /// The controller brought the length to L~c: |L~ - L~c| <= `length_tol` · L~c and
    /// |L~'| <= `speed_tol`.
    LengthReached,
    /// L~ reached 1: the tether ran out before the controller stopped it.
    Full,
    /// L~ fell below eps/2: the controller reeled the tether in.
    Collapsed,
    /// None of the above within the time limit.
    DidNotFinish,
    /// The integration failed (see [`crate::short::sweep::Outcome::Failed`]).
    Failed,
}

impl ControlEnd {
    /// Name used in CSV and JSON (`integration_failed` for [`ControlEnd::Failed`]).
    pub fn as_str(&self) -> &'static str {
        match self {
            ControlEnd::LengthReached => "length_reached",
            ControlEnd::Full => "full",
            ControlEnd::Collapsed => "collapsed",
            ControlEnd::DidNotFinish => "did_not_finish",
            ControlEnd::Failed => "integration_failed",
        }
    }
}

/// Residual libration after `length_reached`, over the settle window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Libration {
    /// Window length (t~).
    pub window: f64,
    /// Largest |theta| in the window, in rad.
    pub theta_max_abs_rad: f64,
    /// Largest |phi| in the window, in rad.
    pub phi_max_abs_rad: f64,
    /// Largest |L~ - L~c| / L~c in the window (a fraction of L~c).
    pub length_error_max: f64,
    /// Largest |L~'| in the window, nondimensional (units of Omega Lf).
    pub length_rate_max_abs: f64,
}

/// Result of a feedback run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeedbackRun {
    /// How the run ended.
    pub end: ControlEnd,
    /// Time of the end event (t~), before the settle window.
    pub t_end: f64,
    /// State at the end event, spherical variables.
    pub at_end: Sample,
    /// Non-terminal and terminal events in time order.
    pub events: Vec<ControlEvent>,
    /// Largest |theta| during the deployment (up to `t_end`), in rad.
    pub theta_max_abs_rad: f64,
    /// Largest |phi| during the deployment (up to `t_end`), in rad.
    pub phi_max_abs_rad: f64,
    /// Largest tension T~ during the deployment.
    pub tension_max: f64,
    /// Residual libration over the settle window; `None` unless the run ended `length_reached`
    /// and the settle time is > 0.
    pub libration: Option<Libration>,
    /// Work counters of the deployment and the settle window together.
    #[serde(skip)]
    pub stats: Stats,
}

fn options(opts: &SweepOptions) -> Options {
    Options {
        rtol: opts.rtol,
        atol: opts.atol,
        ..Options::default()
    }
}

fn spherical_of(formulation: Formulation, y: &[f64; 6]) -> [f64; 6] {
    match formulation {
        Formulation::Cartesian => Cartesian::to_spherical(y),
        Formulation::Spherical => *y,
    }
}

/// The sample of state `y` (in the formulation's variables) at `t`, with the law's tension.
pub(crate) fn sample_of(formulation: Formulation, law: &TensionLaw, t: f64, y: &[f64; 6]) -> Sample {
    let s = spherical_of(formulation, y);
    Sample {
        t,
        length: s[0],
        length_rate: s[3],
        theta: s[1],
        phi: s[2],
        theta_rate: s[4],
        phi_rate: s[5],
        tension: law.tension_at(t, s[0], s[3]),
    }
}

fn add_stats(a: Stats, b: Stats) -> Stats {
    Stats {
        accepted: a.accepted + b.accepted,
        rejected: a.rejected + b.rejected,
        rhs_evals: a.rhs_evals + b.rhs_evals,
    }
}

/// Length and rate in either formulation's variables.
fn l_ld(formulation: Formulation, y: &[f64; 6]) -> (f64, f64) {
    match formulation {
        Formulation::Cartesian => (Cartesian::length(y), Cartesian::length_rate(y)),
        Formulation::Spherical => (y[0], y[3]),
    }
}

/// What every segment of a feedback run shares: the law, the formulation's variables, the
/// sweep's eps, the end conditions and the integrator.
struct FeedbackCtx<'a> {
    law: &'a TensionLaw,
    formulation: Formulation,
    eps: f64,
    settings: &'a FeedbackSettings,
    method: Method,
    so: &'a Options,
}

/// Integrates `sys` over `span` with the feedback run's events (the length-reached event and the
/// saturation and rate events only `with_reach`); returns the solution.
fn integrate<S: tetherdyn_numerics::OdeSystem<6>>(
    sys: &S,
    ctx: &FeedbackCtx<'_>,
    span: &Span<6>,
    with_reach: bool,
    observer: &mut dyn FnMut(f64, &[f64; 6]),
) -> tetherdyn_numerics::Solution<6> {
    let FeedbackCtx {
        law,
        formulation,
        eps,
        settings,
        method,
        so,
    } = *ctx;
    let Some((lc, nd_min, nd_max)) = law.controlled() else {
        unreachable!("feedback or reference law")
    };
    let f = formulation;
    let full = move |_t: f64, y: &[f64; 6]| l_ld(f, y).0 - 1.0;
    let collapse = move |_t: f64, y: &[f64; 6]| l_ld(f, y).0 - 0.5 * eps;
    let (ltol, stol) = (settings.length_tol * lc, settings.speed_tol);
    let reach = move |_t: f64, y: &[f64; 6]| {
        let (l, ld) = l_ld(f, y);
        ((l - lc).abs() - ltol).max(ld.abs() - stol)
    };
    let law = *law;
    let at_min = move |t: f64, y: &[f64; 6]| {
        let (l, ld) = l_ld(f, y);
        law.command_at(t, l, ld) - nd_min
    };
    let at_max = move |t: f64, y: &[f64; 6]| {
        let (l, ld) = l_ld(f, y);
        law.command_at(t, l, ld) - nd_max
    };
    let rate_zero = move |_t: f64, y: &[f64; 6]| l_ld(f, y).1;
    let events = [
        Event {
            g: &full,
            direction: Direction::Rising,
            terminal: true,
        },
        Event {
            g: &collapse,
            direction: Direction::Falling,
            terminal: true,
        },
        Event {
            g: &reach,
            direction: Direction::Falling,
            terminal: with_reach,
        },
        Event {
            g: &at_min,
            direction: Direction::Falling,
            terminal: false,
        },
        Event {
            g: &at_max,
            direction: Direction::Rising,
            terminal: false,
        },
        Event {
            g: &rate_zero,
            direction: Direction::Falling,
            terminal: false,
        },
    ];
    let n = if with_reach { 6 } else { 2 };
    solve(method, sys, span, so, &events[..n], observer)
}

const EV_FULL: usize = 0;
const EV_COLLAPSED: usize = 1;
const EV_REACHED: usize = 2;

fn event_name(index: usize, nd_min: f64) -> &'static str {
    match index {
        EV_FULL => "full",
        EV_COLLAPSED => "collapsed",
        EV_REACHED => "length_reached",
        3 if nd_min == 0.0 => "slack",
        3 => "saturated_min",
        4 => "saturated_max",
        _ => "length_rate_zero",
    }
}

/// Runs one feedback deployment from `ip` at initial speed `nd_speed`; `observer` gets every
/// output point (deployment, then the settle window) as a [`Sample`].
pub fn run_feedback(
    law: &TensionLaw,
    nd_speed: f64,
    ip: InitialPosition,
    opts: &SweepOptions,
    settings: &FeedbackSettings,
    observer: &mut dyn FnMut(&Sample),
) -> FeedbackRun {
    let f = opts.formulation;
    let l = *law;
    feedback_raw(law, nd_speed, ip, opts, settings, &mut |t, y| {
        observer(&sample_of(f, &l, t, y))
    })
}

/// [`run_feedback`] with the observer in the formulation's own variables.
pub fn feedback_raw(
    law: &TensionLaw,
    nd_speed: f64,
    ip: InitialPosition,
    opts: &SweepOptions,
    settings: &FeedbackSettings,
    observer: &mut dyn FnMut(f64, &[f64; 6]),
) -> FeedbackRun {
    let Some((lc, nd_min, nd_max)) = law.controlled() else {
        panic!(
            "run_feedback needs a feedback or reference law, got {}",
            law.name()
        )
    };
    let so = options(opts);
    let method: Method = opts.method.into();
    let f = opts.formulation;
    let mut theta_max: f64 = 0.0;
    let mut phi_max: f64 = 0.0;
    let mut tension_max: f64 = 0.0;
    let mut track = |t: f64, y: &[f64; 6]| {
        let s = sample_of(f, law, t, y);
        theta_max = theta_max.max(s.theta.abs());
        phi_max = phi_max.max(s.phi.abs());
        tension_max = tension_max.max(s.tension);
        observer(t, y);
    };
    let cart = Cartesian { law: *law };
    let sph = Spherical { law: *law };
    let ctx = FeedbackCtx {
        law,
        formulation: f,
        eps: opts.eps,
        settings,
        method,
        so: &so,
    };
    let run = |t0: f64, y0: [f64; 6], t_end: f64, reach: bool, obs: &mut dyn FnMut(f64, &[f64; 6])| {
        let span = Span::new(t0, y0, t_end);
        match f {
            Formulation::Cartesian => integrate(&cart, &ctx, &span, reach, obs),
            Formulation::Spherical => integrate(&sph, &ctx, &span, reach, obs),
        }
    };
    let y0 = match f {
        Formulation::Cartesian => Cartesian::initial_state(ip, opts.eps, nd_speed),
        Formulation::Spherical => Spherical::initial_state(ip, opts.eps, nd_speed),
    };
    let sol = run(0.0, y0, opts.t_max, true, &mut track);
    let end = match sol.termination {
        Termination::Event { index: EV_REACHED } => ControlEnd::LengthReached,
        Termination::Event { index: EV_FULL } => ControlEnd::Full,
        Termination::Event { index: EV_COLLAPSED } => ControlEnd::Collapsed,
        Termination::EndTime => ControlEnd::DidNotFinish,
        _ => ControlEnd::Failed,
    };
    // A start already in saturation is an event at t~ = 0 (no sign change to detect).
    let (l0, ld0) = l_ld(f, &y0);
    let cmd0 = law.command_at(0.0, l0, ld0);
    let initial = [(cmd0 < nd_min, 3), (cmd0 > nd_max, 4)];
    let mut events: Vec<ControlEvent> = initial
        .iter()
        .filter(|(on, _)| *on)
        .map(|&(_, i)| (i, 0.0, y0))
        .chain(sol.events.iter().copied())
        .map(|(i, t, y)| {
            let (l, ld) = l_ld(f, &y);
            ControlEvent {
                name: event_name(i, nd_min),
                t,
                length: l,
                length_rate: ld,
            }
        })
        .collect();
    if end == ControlEnd::DidNotFinish {
        let (l, ld) = l_ld(f, &sol.y);
        events.push(ControlEvent {
            name: "time_limit",
            t: sol.t,
            length: l,
            length_rate: ld,
        });
    }
    let at_end = sample_of(f, law, sol.t, &sol.y);
    let mut stats = sol.stats;
    let mut libration = None;
    if end == ControlEnd::LengthReached && settings.settle_time > 0.0 {
        let mut lib = Libration {
            window: settings.settle_time,
            theta_max_abs_rad: 0.0,
            phi_max_abs_rad: 0.0,
            length_error_max: 0.0,
            length_rate_max_abs: 0.0,
        };
        let mut obs = |t: f64, y: &[f64; 6]| {
            let s = sample_of(f, law, t, y);
            lib.theta_max_abs_rad = lib.theta_max_abs_rad.max(s.theta.abs());
            lib.phi_max_abs_rad = lib.phi_max_abs_rad.max(s.phi.abs());
            lib.length_error_max = lib.length_error_max.max((s.length - lc).abs() / lc);
            lib.length_rate_max_abs = lib.length_rate_max_abs.max(s.length_rate.abs());
            if t > sol.t {
                observer(t, y);
            }
        };
        let post = run(sol.t, sol.y, sol.t + settings.settle_time, false, &mut obs);
        stats = add_stats(stats, post.stats);
        if let Termination::Event { index } = post.termination {
            let (l, ld) = l_ld(f, &post.y);
            events.push(ControlEvent {
                name: event_name(index, nd_min),
                t: post.t,
                length: l,
                length_rate: ld,
            });
        }
        libration = Some(lib);
    }
    FeedbackRun {
        end,
        t_end: sol.t,
        at_end,
        events,
        theta_max_abs_rad: theta_max,
        phi_max_abs_rad: phi_max,
        tension_max,
        libration,
        stats,
    }
}

/// A feedback run as a sweep's [`DeployEnd`] (used by `sweep::deploy_scalar`, hence by `map`):
/// `length_reached` and `full` count as full deployment (the controller completed it), a
/// `collapsed` run as stopped, the time limit as did-not-finish; the final fraction is L~ at the
/// end event. No settle window.
pub fn deploy_feedback_scalar(
    law: &TensionLaw,
    nd_speed: f64,
    ip: InitialPosition,
    opts: &SweepOptions,
    observer: &mut dyn FnMut(f64, &[f64; 6]),
) -> (DeployEnd, Stats) {
    let settings = FeedbackSettings {
        settle_time: 0.0,
        ..FeedbackSettings::default()
    };
    let r = feedback_raw(law, nd_speed, ip, opts, &settings, observer);
    let outcome = match r.end {
        ControlEnd::LengthReached | ControlEnd::Full => Outcome::Full,
        ControlEnd::Collapsed => Outcome::Stopped,
        ControlEnd::DidNotFinish => Outcome::DidNotFinish,
        ControlEnd::Failed => Outcome::Failed,
    };
    (
        DeployEnd {
            outcome,
            final_fraction: r.at_end.length,
            stop_time: r.t_end,
            steps: r.stats.accepted as u32,
            rejected: r.stats.rejected as u32,
            closest_rate: f64::INFINITY,
        },
        r.stats,
    )
}

/// How a prescribed run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum PrescribedEnd {
    /// L~ reached 1 (with `stop_at_full`).
    Full,
    /// The table's last time, or the time limit.
    EndTime,
    /// The integrator failed (step-size underflow, non-finite state).
    Failed,
}

impl PrescribedEnd {
    /// Name used in CSV and JSON.
    pub fn as_str(&self) -> &'static str {
        match self {
            PrescribedEnd::Full => "full",
            PrescribedEnd::EndTime => "end_time",
            PrescribedEnd::Failed => "integration_failed",
        }
    }
}

/// Result of a prescribed run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PrescribedRun {
    /// How the run ended.
    pub end: PrescribedEnd,
    /// The last output point, with its required tension.
    pub at_end: Sample,
    /// `slack` / `taut` (and `full`) events in time order.
    pub events: Vec<ControlEvent>,
    /// Smallest required tension T~ over the output points and located events, nondimensional
    /// (negative: slack).
    pub tension_min: f64,
    /// Largest required tension T~ over the output points and located events, nondimensional.
    pub tension_max: f64,
    /// Work counters summed over the table's segments.
    #[serde(skip)]
    pub stats: Stats,
}

impl PrescribedRun {
    /// Time of the first `slack` event, if any.
    pub fn first_slack(&self) -> Option<f64> {
        self.events.iter().find(|e| e.name == "slack").map(|e| e.t)
    }
}

/// Runs one prescribed-length deployment from angles (theta0, phi0) in radians, at rest in the
/// orbital frame, from the profile's start time to its end (table) or `opts.t_max` (measured from
/// the start), stopping at L~ = 1 when `stop_at_full`. `observer` gets every output point with the
/// required tension. `opts.formulation` does not apply (the model has its own 4-state form).
pub fn run_prescribed(
    profile: &LengthProfile,
    theta0_rad: f64,
    phi0_rad: f64,
    opts: &SweepOptions,
    stop_at_full: bool,
    observer: &mut dyn FnMut(&Sample),
) -> PrescribedRun {
    let so = options(opts);
    let method: Method = opts.method.into();
    let t_start = profile.start_time();
    let t_stop = match profile.end_time() {
        Some(te) => te.min(t_start + opts.t_max),
        None => t_start + opts.t_max,
    };
    let mut y = Prescribed::initial_state(theta0_rad, phi0_rad);
    let mut t = t_start;
    let mut events = Vec::new();
    let mut stats = Stats::default();
    let mut tmin = f64::INFINITY;
    let mut tmax = f64::NEG_INFINITY;
    let mut end = PrescribedEnd::EndTime;
    let mut last = None;
    let table = matches!(profile, LengthProfile::Table { .. });
    let mk = |name: &'static str, t: f64, sys: &Prescribed| {
        let (l, ld, _) = sys.length(t);
        ControlEvent {
            name,
            t,
            length: l,
            length_rate: ld,
        }
    };
    for seg in 0..profile.segments() {
        let sys = Prescribed {
            profile,
            segment: table.then_some(seg),
        };
        let seg_end = if table {
            profile.knots()[seg + 1].min(t_stop)
        } else {
            t_stop
        };
        if seg_end <= t {
            break;
        }
        let tension0 = sys.required_tension(t, &y);
        if seg == 0 && tension0 < 0.0 {
            events.push(mk("slack", t, &sys));
        }
        if seg > 0 && profile.knot_rate_jump(seg) > 0.0 {
            // L~' rises at this knot: an impulsive push would be needed.
            events.push(mk("slack", t, &sys));
        }
        let g_t = |t: f64, s: &[f64; 4]| sys.required_tension(t, s);
        let g_full = |t: f64, _s: &[f64; 4]| sys.length(t).0 - 1.0;
        let evs = [
            Event {
                g: &g_t,
                direction: Direction::Either,
                terminal: false,
            },
            Event {
                g: &g_full,
                direction: Direction::Rising,
                terminal: stop_at_full,
            },
        ];
        let mut obs = |tt: f64, s: &[f64; 4]| {
            let (l, ld, _) = sys.length(tt);
            let tension = sys.required_tension(tt, s);
            tmin = tmin.min(tension);
            tmax = tmax.max(tension);
            let smp = Sample {
                t: tt,
                length: l,
                length_rate: ld,
                theta: s[0],
                phi: s[1],
                theta_rate: s[2],
                phi_rate: s[3],
                tension,
            };
            // The first point of a later segment repeats the previous segment's last.
            if seg == 0 || tt > t {
                observer(&smp);
            }
            last = Some(smp);
        };
        let sol = solve(method, &sys, &Span::new(t, y, seg_end), &so, &evs, &mut obs);
        stats = add_stats(stats, sol.stats);
        for (i, te, ye) in &sol.events {
            let name = match *i {
                0 if sys.required_tension(*te, ye) <= 0.0 => "slack",
                0 => "taut",
                _ => "full",
            };
            if *i == 0 {
                let v = sys.required_tension(*te, ye);
                tmin = tmin.min(v);
                tmax = tmax.max(v);
            }
            if *i == 1 && !stop_at_full {
                continue;
            }
            events.push(mk(name, *te, &sys));
        }
        t = sol.t;
        y = sol.y;
        match sol.termination {
            Termination::Event { index: 1 } => {
                end = PrescribedEnd::Full;
                break;
            }
            Termination::EndTime => {}
            _ => {
                end = PrescribedEnd::Failed;
                break;
            }
        }
    }
    let at_end = last.unwrap_or(Sample {
        t,
        length: profile.eval(t, None).0,
        length_rate: profile.eval(t, None).1,
        theta: y[0],
        phi: y[1],
        theta_rate: y[2],
        phi_rate: y[3],
        tension: f64::NAN,
    });
    PrescribedRun {
        end,
        at_end,
        events,
        tension_min: tmin,
        tension_max: tmax,
        stats,
    }
}
