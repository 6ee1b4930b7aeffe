//! Running one case: the nondimensional scales, the integration of every smooth segment, samples,
//! tension tracking, contact and escape.

use serde::{Deserialize, Serialize};
use tetherdyn_models::long::{idx, LongTether, Segment, Tensions, N};
use tetherdyn_numerics::{solve, Direction, Event, Method, OdeSystem, Options, Span, Termination};

use super::*;

/// Unit scales of the nondimensional core.
#[derive(Debug, Clone, Copy)]
pub(super) struct Scales {
    pub(super) length_m: f64,
    pub(super) time_s: f64,
    pub(super) mass_kg: f64,
}

impl Scales {
    pub(super) fn speed_m_s(&self) -> f64 {
        self.length_m / self.time_s
    }
    pub(super) fn force_n(&self) -> f64 {
        self.mass_kg * self.length_m / (self.time_s * self.time_s)
    }
    fn angular_momentum(&self) -> f64 {
        self.mass_kg * self.length_m * self.length_m / self.time_s
    }
    fn energy_j(&self) -> f64 {
        self.mass_kg * self.speed_m_s() * self.speed_m_s()
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Outcome {
    /// An end body reached the surface (for an elevator: the moment it can be anchored).
    Surface,
    /// C escaped: positive Keplerian energy and R beyond the escape radius.
    Escape,
    /// The full length was reached (the run stops there when no duration is given).
    FullLength,
    /// The time limit was reached (after full length, if it was reached: see
    /// [`RunResult::full_length_time_s`]).
    TimeLimit,
    /// The integrator failed (step-size underflow, non-finite state or step limit).
    IntegrationFailed,
}

impl Outcome {
    /// Name used in output.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Surface => "surface",
            Outcome::Escape => "escape",
            Outcome::FullLength => "full-length",
            Outcome::TimeLimit => "time-limit",
            Outcome::IntegrationFailed => "integration-failed",
        }
    }
}

/// One trajectory sample, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Deployed length, m.
    pub length_m: f64,
    /// Distance of C from the body's centre, m.
    pub r_m: f64,
    /// Polar angle of C, rad.
    pub nu_rad: f64,
    /// Tether angle from the local vertical, rad.
    pub theta_rad: f64,
    /// R', m/s.
    pub r_rate_m_s: f64,
    /// nu', rad/s.
    pub nu_rate_rad_s: f64,
    /// theta', rad/s.
    pub theta_rate_rad_s: f64,
    /// L', m/s.
    pub length_rate_m_s: f64,
    /// Altitude of A (upper body), m.
    pub altitude_a_m: f64,
    /// Altitude of B (lower body), m.
    pub altitude_b_m: f64,
    /// Total angular momentum about the body's centre, kg m^2/s.
    pub angular_momentum_kg_m2_s: f64,
    /// Total mechanical energy, J.
    pub energy_j: f64,
    /// Keplerian specific energy of C, J/kg.
    pub specific_energy_c_j_kg: f64,
    /// Beads deployed (0 for the massless model).
    pub beads: usize,
    /// Tension demanded where the tether leaves A (the upper body), N.
    pub tension_a_n: f64,
    /// Tension demanded where the tether leaves B (the lower body), N.
    pub tension_b_n: f64,
    /// Largest tension along the tether, N (massless: the uniform tension).
    pub tension_max_n: f64,
    /// Smallest tension along the tether, N (< 0: slack demanded).
    pub tension_min_n: f64,
}

/// The demanded tension over a run (the accepted steps' ends, the samples and the slack
/// events), SI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TensionSummary {
    /// Largest tension anywhere along the tether over the run, N.
    pub max_n: f64,
    /// When, s.
    pub max_time_s: f64,
    /// Largest tension at A over the run, N.
    pub max_a_n: f64,
    /// Largest tension at B over the run, N.
    pub max_b_n: f64,
    /// Smallest tension anywhere along the tether over the run, N.
    pub min_n: f64,
    /// When, s.
    pub min_time_s: f64,
    /// First time the smallest tension goes negative (slack demanded), s; `None` if never.
    pub slack_first_time_s: Option<f64>,
    /// Number of slack intervals (one still open at the end counts).
    pub slack_intervals: usize,
    /// Their total duration, s.
    pub slack_duration_s: f64,
    /// The slack intervals [start, end], s (the last may end at the end of the run).
    #[serde(skip)]
    pub slack_s: Vec<[f64; 2]>,
}

/// Accumulates a [`TensionSummary`] in model units.
#[derive(Debug, Clone)]
struct TensionTrack {
    max: (f64, f64),
    max_a: f64,
    max_b: f64,
    min: (f64, f64),
    slack_since: Option<f64>,
    intervals: Vec<[f64; 2]>,
}

impl TensionTrack {
    fn new() -> Self {
        TensionTrack {
            max: (f64::NEG_INFINITY, 0.0),
            max_a: f64::NEG_INFINITY,
            max_b: f64::NEG_INFINITY,
            min: (f64::INFINITY, 0.0),
            slack_since: None,
            intervals: Vec::new(),
        }
    }

    fn observe(&mut self, t: f64, tn: &Tensions) {
        if tn.max > self.max.0 {
            self.max = (tn.max, t);
        }
        if tn.min < self.min.0 {
            self.min = (tn.min, t);
        }
        self.max_a = self.max_a.max(tn.at_a);
        self.max_b = self.max_b.max(tn.at_b);
    }

    /// The tension goes negative at `t` (ignored if already slack).
    fn slack_starts(&mut self, t: f64) {
        if self.slack_since.is_none() {
            self.slack_since = Some(t);
        }
    }

    /// The tension is back to >= 0 at `t` (ignored if not slack).
    fn slack_ends(&mut self, t: f64) {
        if let Some(t0) = self.slack_since.take() {
            // A touch of zero (no time under compression) is not slack.
            if t > t0 {
                self.intervals.push([t0, t]);
            }
        }
    }

    /// Sets the slack state from the sign of the smallest tension at `t` (segment starts).
    fn sync(&mut self, t: f64, min: f64) {
        if min < 0.0 {
            self.slack_starts(t);
        } else {
            self.slack_ends(t);
        }
    }

    fn finish(mut self, t_stop: f64, sc: &Scales) -> TensionSummary {
        self.slack_ends(t_stop);
        let f = sc.force_n();
        TensionSummary {
            max_n: self.max.0 * f,
            max_time_s: self.max.1 * sc.time_s,
            max_a_n: self.max_a * f,
            max_b_n: self.max_b * f,
            min_n: self.min.0 * f,
            min_time_s: self.min.1 * sc.time_s,
            slack_first_time_s: self.intervals.first().map(|iv| iv[0] * sc.time_s),
            slack_intervals: self.intervals.len(),
            slack_duration_s: self.intervals.iter().fold(0.0, |a, iv| a + (iv[1] - iv[0])) * sc.time_s,
            slack_s: self
                .intervals
                .iter()
                .map(|iv| [iv[0] * sc.time_s, iv[1] * sc.time_s])
                .collect(),
        }
    }
}

/// Where and how an end body reached the surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Contact {
    /// Time, s.
    pub t_s: f64,
    /// Which end ('B' normally; 'A' if the tether flipped).
    pub end: char,
    /// Inertial polar angle of the end body, deg (from C's initial perigee direction).
    pub inertial_angle_deg: f64,
    /// Longitude on the rotating body, deg in (-180, 180], east of the meridian under C at t = 0.
    pub longitude_deg: f64,
    /// Speed of the end body relative to the rotating surface, m/s.
    pub ground_speed_m_s: f64,
    /// Its vertical (downward > 0) component, m/s.
    pub descent_speed_m_s: f64,
}

/// Result of one case, SI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// Model run.
    pub model: ModelKind,
    /// How it ended.
    pub outcome: Outcome,
    /// Time of the terminal event or of the end of the run, s.
    pub event_time_s: f64,
    /// When the full length was reached, if it was.
    pub full_length_time_s: Option<f64>,
    /// Length at the end, m.
    pub final_length_m: f64,
    /// Smallest R over the run (at steps), m.
    pub r_min_m: f64,
    /// Largest R over the run, m.
    pub r_max_m: f64,
    /// R at the end, m.
    pub r_final_m: f64,
    /// Largest |theta|, rad.
    pub theta_max_rad: f64,
    /// Lowest altitude of either end body, m.
    pub min_end_altitude_m: f64,
    /// Surface contact, if it happened.
    pub contact: Option<Contact>,
    /// Relative change of the total angular momentum from start to end (no thrusters: ~0).
    pub angular_momentum_rel_drift: f64,
    /// Beads at the end (bead model).
    pub beads_final: usize,
    /// The demanded tension over the run.
    pub tension: TensionSummary,
    /// Accepted integrator steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Sampled trajectory.
    #[serde(skip)]
    pub samples: Vec<Sample>,
}

/// Runs one case (validated first).
pub fn run_case(case: &Case) -> Result<RunResult, CaseError> {
    let never = std::sync::atomic::AtomicBool::new(false);
    Ok(run_case_until(case, &never)?.expect("never stopped"))
}

/// [`run_case`] that looks at `stop` between the smooth segments of the run (deployment-law
/// pieces, bead stages) and gives up (`Ok(None)`) once it is set.
pub fn run_case_until(
    case: &Case,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<Option<RunResult>, CaseError> {
    case.validate()?;
    let sc = case.scales();
    match case.model {
        ModelKind::Massless => Ok(run_model(case, &sc, &case.build_massless(&sc)?, stop)),
        ModelKind::Bead => Ok(run_model(case, &sc, &case.build_bead(&sc)?, stop)),
    }
}

/// The message of a failed integration of `r`, `None` when it did not fail.
pub fn integration_failure(r: &RunResult) -> Option<String> {
    (r.outcome == Outcome::IntegrationFailed).then(|| {
        format!(
            "{} model: the integration failed at t = {:.6e} s ({} steps; step-size underflow, \
             non-finite state or step limit); nothing was written",
            r.model.name(),
            r.event_time_s,
            r.steps
        )
    })
}

/// The failure policy of long-tether runs: a failed integration is an error
/// ([`crate::ErrorKind::Integration`]), its truncated trajectory would read as a result.
pub fn check_integration<'a>(results: impl IntoIterator<Item = &'a RunResult>) -> Result<(), crate::Error> {
    match results.into_iter().find_map(integration_failure) {
        Some(m) => Err(crate::Error::integration(m)),
        None => Ok(()),
    }
}

/// The fixed inputs of one run: its end time, the body's radius and the escape radius (model
/// units), the integrator's options and the sampling interval.
struct RunSetup {
    t_end: f64,
    rb: f64,
    r_esc: f64,
    opts: Options,
    dt_sample: f64,
}

impl RunSetup {
    fn new<M: LongTether>(case: &Case, sc: &Scales, model: &M) -> Self {
        let t_full = model.law().full_length_time().filter(|&t| t > 0.0);
        let t_end = match case.duration_s {
            Some(d) => d / sc.time_s,
            // validate() guarantees a deploying law here.
            None => t_full.unwrap_or(1.0),
        };
        RunSetup {
            t_end,
            rb: case.body.radius_m / sc.length_m,
            r_esc: case.escape_radius_m.map(|r| r / sc.length_m).unwrap_or(5.0),
            opts: Options {
                rtol: case.rtol,
                atol: case.rtol * 1e-2,
                max_steps: 20_000_000,
                // At least 64 steps per initial orbit, so that the sampled trajectory is smooth.
                h_max: std::f64::consts::TAU / 64.0,
                ..Default::default()
            },
            dt_sample: t_end / (case.samples.max(2) - 1) as f64,
        }
    }
}

/// What a run accumulates over its segments (model units).
struct RunState {
    y: [f64; N],
    samples: Vec<Sample>,
    r_min: f64,
    r_max: f64,
    th_max: f64,
    alt_min: f64,
    steps: usize,
    evals: usize,
    outcome: Outcome,
    t_stop: f64,
    contact: Option<Contact>,
    last_seg: Option<Segment>,
    last_sample_t: Option<f64>,
    track: TensionTrack,
}

/// How one segment's integration ended, for the segment loop.
enum SegmentEnd {
    /// The segment's end time: go on with the next.
    Next,
    /// A terminal event or a failure: the run ends.
    Stop,
}

fn run_model<M: LongTether>(
    case: &Case,
    sc: &Scales,
    model: &M,
    stop: &std::sync::atomic::AtomicBool,
) -> Option<RunResult> {
    let setup = RunSetup::new(case, sc, model);
    let h0 = {
        let segs = model.segments(setup.t_end);
        model
            .snapshot(&segs[0], 0.0, &case.initial_state())
            .angular_momentum
    };
    let mut st = RunState {
        y: case.initial_state(),
        samples: Vec::with_capacity((case.samples + 64).min(1 << 14)),
        r_min: f64::INFINITY,
        r_max: f64::NEG_INFINITY,
        th_max: 0.0,
        alt_min: f64::INFINITY,
        steps: 0,
        evals: 0,
        outcome: Outcome::TimeLimit,
        t_stop: setup.t_end,
        contact: None,
        last_seg: None,
        last_sample_t: None,
        track: TensionTrack::new(),
    };
    for seg in model.segments(setup.t_end) {
        if stop.load(std::sync::atomic::Ordering::SeqCst) {
            return None;
        }
        st.last_seg = Some(seg);
        if let SegmentEnd::Stop = run_segment(case, sc, model, &setup, seg, &mut st) {
            break;
        }
    }
    Some(finish_run(case, sc, model, h0, st))
}

/// Integrates one smooth segment from `st.y`, watching the surface, escape, slack and
/// tension-peak events, sampling and tracking into `st`.
fn run_segment<M: LongTether>(
    case: &Case,
    sc: &Scales,
    model: &M,
    setup: &RunSetup,
    seg: Segment,
    st: &mut RunState,
) -> SegmentEnd {
    let (rb, r_esc, dt_sample) = (setup.rb, setup.r_esc, setup.dt_sample);
    let sys = model.system(&seg);
    {
        let tn = model.tensions(&seg, seg.t0, &st.y);
        st.track.sync(seg.t0, tn.min);
    }
    let slack = |t: f64, y: &[f64; N]| model.tensions(&seg, t, y).min;
    // d/dt of the largest tension along the flow (forward difference): its falling zeros are
    // the tension's local maxima, so the maximum is located between steps too.
    let peak = |t: f64, y: &[f64; N]| {
        let mut f = [0.0; N];
        sys.rhs(t, y, &mut f);
        let dt = 1e-7;
        let mut yd = *y;
        for (a, b) in yd.iter_mut().zip(&f) {
            *a += dt * b;
        }
        (model.tensions(&seg, t + dt, &yd).max - model.tensions(&seg, t, y).max) / dt
    };
    let surface = |t: f64, y: &[f64; N]| {
        let [sa, sb, _, _] = model.end_offsets(&seg, t);
        let c = y[idx::THETA].cos();
        let ra = (y[0] * y[0] + sa * sa + 2.0 * y[0] * sa * c).sqrt();
        let rbb = (y[0] * y[0] + sb * sb + 2.0 * y[0] * sb * c).sqrt();
        ra.min(rbb) - rb
    };
    let escape = |_t: f64, y: &[f64; N]| {
        let e = 0.5 * (y[idx::DR].powi(2) + (y[0] * y[idx::DNU]).powi(2)) - 1.0 / y[0];
        e.min(y[0] - r_esc)
    };
    let events = [
        Event {
            g: &surface,
            direction: Direction::Falling,
            terminal: true,
        },
        Event {
            g: &escape,
            direction: Direction::Rising,
            terminal: true,
        },
        // Slack starts (2) and ends (3): not terminal.
        Event {
            g: &slack,
            direction: Direction::Falling,
            terminal: false,
        },
        Event {
            g: &slack,
            direction: Direction::Rising,
            terminal: false,
        },
        // Local maxima of the tension (4): not terminal.
        Event {
            g: &peak,
            direction: Direction::Falling,
            terminal: false,
        },
    ];
    let y0 = st.y;
    let mut observe = |t: f64, yy: &[f64; N]| {
        st.r_min = st.r_min.min(yy[0]);
        st.r_max = st.r_max.max(yy[0]);
        st.th_max = st.th_max.max(yy[idx::THETA].abs());
        st.alt_min = st.alt_min.min(surface(t, yy));
        st.track.observe(t, &model.tensions(&seg, t, yy));
        if st
            .last_sample_t
            .is_none_or(|ts| t - ts >= dt_sample * (1.0 - 1e-9))
        {
            st.samples.push(sample(model, &seg, sc, rb, t, yy));
            st.last_sample_t = Some(t);
        }
    };
    let sol = solve(
        Method::Dop853,
        &sys,
        &Span::new(seg.t0, y0, seg.t1),
        &setup.opts,
        &events,
        &mut observe,
    );
    st.steps += sol.stats.accepted;
    st.evals += sol.stats.rhs_evals;
    for (i, te, ye) in &sol.events {
        match i {
            2 => st.track.slack_starts(*te),
            3 => st.track.slack_ends(*te),
            _ => {}
        }
        st.track.observe(*te, &model.tensions(&seg, *te, ye));
    }
    st.y = sol.y;
    if st.last_sample_t.is_none_or(|ts| ts < sol.t) {
        st.samples.push(sample(model, &seg, sc, rb, sol.t, &st.y));
        st.last_sample_t = Some(sol.t);
    }
    st.outcome = match sol.termination {
        Termination::EndTime => return SegmentEnd::Next,
        Termination::Event { index: 0 } => {
            st.contact = Some(contact_at(case, model, &seg, sc, sol.t, &st.y));
            Outcome::Surface
        }
        Termination::Event { .. } => Outcome::Escape,
        _ => Outcome::IntegrationFailed,
    };
    st.t_stop = sol.t;
    SegmentEnd::Stop
}

/// The result of a run from its accumulated state (`h0`: the initial angular momentum).
fn finish_run<M: LongTether>(case: &Case, sc: &Scales, model: &M, h0: f64, st: RunState) -> RunResult {
    let law = model.law();
    let t_stop = st.t_stop;
    let full_reached = law.full_length_time().filter(|&tf| tf <= t_stop * (1.0 + 1e-12));
    let mut outcome = st.outcome;
    if outcome == Outcome::TimeLimit && case.duration_s.is_none() {
        outcome = Outcome::FullLength;
    }
    let seg = st.last_seg.expect("at least one segment");
    let y = st.y;
    let snap = model.snapshot(&seg, t_stop, &y);
    RunResult {
        model: case.model,
        outcome,
        event_time_s: t_stop * sc.time_s,
        full_length_time_s: full_reached.map(|t| t * sc.time_s),
        final_length_m: snap.length * sc.length_m,
        r_min_m: st.r_min * sc.length_m,
        r_max_m: st.r_max * sc.length_m,
        r_final_m: y[0] * sc.length_m,
        theta_max_rad: st.th_max,
        min_end_altitude_m: st.alt_min * sc.length_m,
        contact: st.contact,
        angular_momentum_rel_drift: (snap.angular_momentum - h0) / h0,
        beads_final: snap.beads,
        tension: st.track.finish(t_stop, sc),
        steps: st.steps,
        rhs_evals: st.evals,
        samples: st.samples,
    }
}

fn sample<M: LongTether>(model: &M, seg: &Segment, sc: &Scales, rb: f64, t: f64, y: &[f64; N]) -> Sample {
    let s = model.snapshot(seg, t, y);
    let tn = model.tensions(seg, t, y);
    let f = sc.force_n();
    Sample {
        t_s: t * sc.time_s,
        length_m: s.length * sc.length_m,
        r_m: y[idx::R] * sc.length_m,
        nu_rad: y[idx::NU],
        theta_rad: y[idx::THETA],
        r_rate_m_s: y[idx::DR] * sc.speed_m_s(),
        nu_rate_rad_s: y[idx::DNU] / sc.time_s,
        theta_rate_rad_s: y[idx::DTHETA] / sc.time_s,
        length_rate_m_s: s.length_rate * sc.speed_m_s(),
        altitude_a_m: (s.radius_a - rb) * sc.length_m,
        altitude_b_m: (s.radius_b - rb) * sc.length_m,
        angular_momentum_kg_m2_s: s.angular_momentum * sc.angular_momentum(),
        energy_j: s.energy * sc.energy_j(),
        specific_energy_c_j_kg: (0.5 * (y[idx::DR].powi(2) + (y[0] * y[idx::DNU]).powi(2)) - 1.0 / y[0])
            * sc.speed_m_s()
            * sc.speed_m_s(),
        beads: s.beads,
        tension_a_n: tn.at_a * f,
        tension_b_n: tn.at_b * f,
        tension_max_n: tn.max * f,
        tension_min_n: tn.min * f,
    }
}

fn contact_at<M: LongTether>(
    case: &Case,
    model: &M,
    seg: &Segment,
    sc: &Scales,
    t: f64,
    y: &[f64; N],
) -> Contact {
    let [sa, sb, dsa, dsb] = model.end_offsets(seg, t);
    let (r, nu, th, dr, dnu, dth) = (y[0], y[1], y[2], y[3], y[4], y[5]);
    let (sn, c) = th.sin_cos();
    let ra = (r * r + sa * sa + 2.0 * r * sa * c).sqrt();
    let rbb = (r * r + sb * sb + 2.0 * r * sb * c).sqrt();
    let (end, s, ds) = if rbb <= ra { ('B', sb, dsb) } else { ('A', sa, dsa) };
    // Position and inertial velocity in the orbital frame (x radial, y along track).
    let (px, py) = (r + s * c, s * sn);
    // d/dt of the components plus the frame's rotation nu' z x p.
    let (vx, vy) = (
        dr + ds * c - s * dth * sn - dnu * py,
        ds * sn + s * dth * c + dnu * px,
    );
    // Ground velocity of the rotating body at that point: omega z x p.
    let wb = case.body.rotation_rate() * sc.time_s;
    let (gx, gy) = (-wb * py, wb * px);
    let (ux, uy) = (vx - gx, vy - gy);
    let pr = (px * px + py * py).sqrt();
    let radial = (ux * px + uy * py) / pr;
    let phi = nu + py.atan2(px);
    let lon = (phi - wb * t).to_degrees();
    let lon = lon - 360.0 * ((lon + 180.0) / 360.0).ceil() + 360.0;
    Contact {
        t_s: t * sc.time_s,
        end,
        inertial_angle_deg: phi.to_degrees(),
        longitude_deg: lon,
        ground_speed_m_s: (ux * ux + uy * uy).sqrt() * sc.speed_m_s(),
        descent_speed_m_s: -radial * sc.speed_m_s(),
    }
}
