//! One run of the flexible model: initial state, the step loop with node releases, the lock at
//! full length and the stop criteria, samples and the summary.

use std::sync::atomic::{AtomicBool, Ordering};
use tetherdyn_models::flexible::implicit::FlexJacobian;
use tetherdyn_models::flexible::FlexTether;
use tetherdyn_numerics::dynamic::DynStepper;
use tetherdyn_numerics::rosenbrock::RosWStepper;
use tetherdyn_numerics::{Method, Options, Stats, Termination};

use super::input::{FlexInput, FlexIntegrator, Start};
use crate::error::InputError;

/// The run's integrator (docs/flexible.md §6): explicit DOP853, Rosenbrock-W with the tether's
/// block-tridiagonal W, or the automatic switch between them. One calling pattern for the step
/// loop.
struct Integrator {
    kind: FlexIntegrator,
    ex: DynStepper,
    im: RosWStepper,
    w: FlexJacobian,
    /// Whether the explicit stepper holds the state now.
    explicit_now: bool,
    /// The explicit method's stable step estimate, 5 / omega_max (s).
    h_stab: f64,
    /// Running mean of ln(proposed step / h_stab) of the active method.
    mean_ln: f64,
    /// Accepted steps since the last switch.
    dwell: usize,
    /// Explicit steps required (stability-limited) before the next try of the implicit method.
    patience: usize,
    switches: usize,
    stats_before: Stats,
    /// The state handed over at a switch (sized once).
    scratch: Vec<f64>,
}

/// Auto: leave the implicit method when its steps average below this fraction of h_stab.
const AUTO_TO_EXPLICIT: f64 = 0.25;
/// Auto: try the implicit method again once the explicit steps average above this fraction.
const AUTO_TO_IMPLICIT: f64 = 0.7;
/// Auto: steps before a switch is considered; the explicit patience doubles after a failed try.
const AUTO_DWELL: usize = 50;
const AUTO_PATIENCE: usize = 200;

impl Integrator {
    fn new(kind: FlexIntegrator, opts: &Options, cap: usize, segments: usize) -> Self {
        // Only the stepper(s) a kind uses get full buffers.
        let (ce, ci) = match kind {
            FlexIntegrator::Explicit => (cap, 1),
            FlexIntegrator::Implicit => (1, cap),
            FlexIntegrator::Auto => (cap, cap),
        };
        Integrator {
            kind,
            ex: DynStepper::with_capacity(Method::Dop853, opts, ce),
            im: RosWStepper::with_capacity(opts, ci),
            w: FlexJacobian::with_capacity(if ci > 1 { segments } else { 1 }),
            explicit_now: kind == FlexIntegrator::Explicit,
            h_stab: f64::INFINITY,
            mean_ln: 0.0,
            dwell: 0,
            patience: AUTO_PATIENCE,
            switches: 0,
            stats_before: Stats::default(),
            scratch: Vec::with_capacity(if kind == FlexIntegrator::Auto { cap } else { 0 }),
        }
    }

    fn reset(&mut self, m: &FlexTether, t: f64, y: &[f64], h: Option<f64>) {
        let w = m.axial_frequency_max_rad_s(y);
        self.h_stab = if w > 0.0 { 5.0 / w } else { f64::INFINITY };
        if self.explicit_now {
            self.ex.reset(m, t, y, h)
        } else {
            self.im.reset(m, t, y, h)
        }
    }

    fn step(&mut self, m: &FlexTether, t_end: f64) -> Result<bool, Termination> {
        let r = if self.explicit_now {
            self.ex.step(m, t_end)
        } else {
            self.im.step(m, &mut self.w, t_end)
        };
        if self.kind == FlexIntegrator::Auto && r.is_ok() && self.h_stab.is_finite() {
            self.auto_switch(m);
        }
        r
    }

    /// The automatic choice after an accepted step: implicit while its steps stay above
    /// AUTO_TO_EXPLICIT h_stab on average, explicit until its own steps sit near its stability
    /// limit (the dynamics no longer need resolving at that scale).
    fn auto_switch(&mut self, m: &FlexTether) {
        let ratio = (self.next_step() / self.h_stab).max(1e-12);
        self.mean_ln = 0.9 * self.mean_ln + 0.1 * ratio.ln();
        self.dwell += 1;
        let go = if self.explicit_now {
            self.dwell >= self.patience && self.mean_ln > AUTO_TO_IMPLICIT.ln()
        } else {
            self.dwell >= AUTO_DWELL && self.mean_ln < AUTO_TO_EXPLICIT.ln()
        };
        if !go {
            return;
        }
        if !self.explicit_now {
            // A try of the implicit method that came back at once: wait longer next time.
            self.patience = if self.dwell < 2 * AUTO_DWELL {
                (2 * self.patience).min(64 * AUTO_PATIENCE)
            } else {
                AUTO_PATIENCE
            };
        }
        let stats = self.stats();
        let (t, h) = (self.t(), self.next_step());
        self.scratch.clear();
        if self.explicit_now {
            self.scratch.extend_from_slice(self.ex.y());
            self.explicit_now = false;
            self.im.reset(m, t, &self.scratch, Some(h));
        } else {
            self.scratch.extend_from_slice(self.im.y());
            self.explicit_now = true;
            self.ex.reset(m, t, &self.scratch, Some(h.min(self.h_stab)));
        }
        // Counters of both steppers accumulate separately; keep the total continuous.
        self.stats_before = stats;
        let now = self.active_stats();
        self.stats_before.accepted -= now.accepted;
        self.stats_before.rejected -= now.rejected;
        self.stats_before.rhs_evals -= now.rhs_evals;
        self.mean_ln = 0.0;
        self.dwell = 0;
        self.switches += 1;
    }

    fn active_stats(&self) -> Stats {
        if self.explicit_now {
            self.ex.stats()
        } else {
            self.im.stats()
        }
    }

    fn t(&self) -> f64 {
        if self.explicit_now {
            self.ex.t()
        } else {
            self.im.t()
        }
    }
    fn y(&self) -> &[f64] {
        if self.explicit_now {
            self.ex.y()
        } else {
            self.im.y()
        }
    }
    fn f(&self) -> &[f64] {
        if self.explicit_now {
            self.ex.f()
        } else {
            self.im.f()
        }
    }
    fn next_step(&self) -> f64 {
        if self.explicit_now {
            self.ex.next_step()
        } else {
            self.im.next_step()
        }
    }
    /// Work of both steppers together.
    fn stats(&self) -> Stats {
        let (b, a) = (self.stats_before, self.active_stats());
        Stats {
            accepted: b.accepted + a.accepted,
            rejected: b.rejected + a.rejected,
            rhs_evals: b.rhs_evals + a.rhs_evals,
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum FlexOutcome {
    /// The full length paid out (and the post-deployment time ran).
    Deployed,
    /// Payout stopped (no tether paid out for `stop_hold_s`: held by the deployer's static
    /// friction or slack) short of the full length.
    Stopped,
    /// B came back onto A: the A-B distance fell below 2 % of the paid-out length.
    Collapsed,
    /// Deploying: the time limit came first.
    TimeLimit,
    /// Deployed start: the requested duration ran.
    Completed,
    /// The integrator gave up (its reason).
    IntegrationFailed(String),
}

impl FlexOutcome {
    /// Short name for output (`deployed`, `stopped`, `retracted-collapse`, `time-limit`,
    /// `completed`, `integration-failed`).
    pub fn name(&self) -> &'static str {
        match self {
            FlexOutcome::Deployed => "deployed",
            FlexOutcome::Stopped => "stopped",
            FlexOutcome::Collapsed => "retracted-collapse",
            FlexOutcome::TimeLimit => "time-limit",
            FlexOutcome::Completed => "completed",
            FlexOutcome::IntegrationFailed(_) => "integration-failed",
        }
    }
}

/// One sample of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlexSample {
    /// Time, s.
    pub t_s: f64,
    /// Paid-out (unstretched) tether length, m.
    pub length_deployed_m: f64,
    /// Payout speed at the exit (0 when slack or locked), m/s.
    pub exit_speed_m_s: f64,
    /// Distance A-B, m.
    pub distance_ab_m: f64,
    /// In-plane angle of A->B in the orbital frame of the centre of mass, deg (0 = radially
    /// up, 180 = down, positive toward the velocity).
    pub theta_deg: f64,
    /// Out-of-plane angle of A->B, deg.
    pub phi_deg: f64,
    /// Tension of the link at A (the exit segment while deploying), N.
    pub tension_a_n: f64,
    /// Tension of the link at B, N.
    pub tension_b_n: f64,
    /// Largest strain of the elastic segments (negative if all are shorter than at rest).
    pub max_strain: f64,
    /// Links carrying no tension.
    pub slack_segments: usize,
    /// Tether nodes released so far.
    pub nodes: usize,
    /// Total mechanical energy, J.
    pub energy_j: f64,
}

/// Body positions and link tensions at one time, in the orbital (LVLH) frame of the centre of
/// mass (x radial out, y along track, z orbit normal), relative to A.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexSnapshot {
    /// Time, s.
    pub t_s: f64,
    /// Positions from A (first, at the origin) along the tether to B (last), m.
    pub positions_m: Vec<[f64; 3]>,
    /// Link tensions from A's link to B's, N.
    pub tensions_n: Vec<f64>,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexSummary {
    /// How it ended.
    pub outcome: FlexOutcome,
    /// Paid-out length at the end, m.
    pub final_length_m: f64,
    /// Time at the end, s.
    pub final_time_s: f64,
    /// Time the full length was out (deployer locked), s.
    pub deployed_at_s: Option<f64>,
    /// Largest link tension seen at any step end, N.
    pub max_tension_n: f64,
    /// When, s.
    pub max_tension_t_s: f64,
    /// Where: link index counted from A (0 = A's link).
    pub max_tension_link: usize,
    /// Where: unstretched arc length from A to the middle of that link, m.
    pub max_tension_arc_m: f64,
    /// Largest tension after the deployer locked (the snap load), N.
    pub snap_peak_n: f64,
    /// Times an elastic segment went from taut to slack (counted at step ends).
    pub slack_events: usize,
    /// First time a link went slack, s.
    pub first_slack_t_s: Option<f64>,
    /// Nodes released.
    pub releases: usize,
    /// Energy at the start and the end, J.
    pub energy_initial_j: f64,
    /// Energy at the end, J.
    pub energy_final_j: f64,
    /// (E_end - E_0) / |E_0|.
    pub energy_drift_rel: f64,
    /// |H_end - H_0| / |H_0| of the angular momentum about the planet's centre.
    pub angular_momentum_drift_rel: f64,
    /// Total mass at the start and the end, kg (equal: mass is moved, never made).
    pub mass_initial_kg: f64,
    /// Total mass at the end, kg.
    pub mass_final_kg: f64,
    /// Largest |p_after - p_before| / |p| over all node releases.
    pub release_momentum_jump_rel: f64,
    /// Times the deployer stuck (static friction held the line at zero payout speed).
    pub holds: usize,
    /// Spool inertia: inelastic catches of the line by a slower spool.
    pub spool_catches: usize,
    /// Accepted integrator steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Switches between the implicit and explicit integrators (automatic choice only).
    pub integrator_switches: usize,
}

/// A run's samples, snapshots and summary.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexRun {
    /// Samples at `sample_interval_s` (and the last state).
    pub samples: Vec<FlexSample>,
    /// Node snapshots every `snapshot_every` samples, and the last state.
    pub snapshots: Vec<FlexSnapshot>,
    /// The summary.
    pub summary: FlexSummary,
}

type V3 = [f64; 3];

/// Separation rate below which a friction deployer sticks (Karnopp's zero-velocity band), m/s.
const V_STICK: f64 = 1e-4;

fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: &V3) -> f64 {
    dot(a, a).sqrt()
}
fn scale(k: f64, a: &V3) -> V3 {
    [k * a[0], k * a[1], k * a[2]]
}
fn add(a: &V3, b: &V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn unit(a: &V3) -> V3 {
    let n = norm(a);
    if n > 0.0 {
        scale(1.0 / n, a)
    } else {
        [0.0; 3]
    }
}

/// Orbital frame (x radial, y along track, z normal) at inertial r, v.
fn lvlh(r: &V3, v: &V3) -> [V3; 3] {
    let x = unit(r);
    let z = unit(&cross(r, v));
    let y = cross(&z, &x);
    [x, y, z]
}

/// Rodrigues rotation of `p` taking unit vector `a` onto unit vector `b`.
fn rotate_onto(a: &V3, b: &V3, p: &V3) -> V3 {
    let k = cross(a, b);
    let s = norm(&k);
    let c = dot(a, b);
    if s < 1e-15 {
        if c > 0.0 {
            return *p;
        }
        // Half turn about any axis normal to a: pick one.
        let t = if a[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let ax = unit(&cross(a, &t));
        let d = dot(&ax, p);
        return [
            2.0 * d * ax[0] - p[0],
            2.0 * d * ax[1] - p[1],
            2.0 * d * ax[2] - p[2],
        ];
    }
    let k = scale(1.0 / s, &k);
    let kp = cross(&k, p);
    let kd = dot(&k, p);
    [
        p[0] * c + kp[0] * s + k[0] * kd * (1.0 - c),
        p[1] * c + kp[1] * s + k[1] * kd * (1.0 - c),
        p[2] * c + kp[2] * s + k[2] * kd * (1.0 - c),
    ]
}

/// Perigee state of the input's orbit: r_p on +x, velocity in the plane of inclination i, and
/// the LVLH frame there.
fn perigee(input: &FlexInput) -> (V3, V3, [V3; 3], f64) {
    let o = &input.orbit;
    let mu = input.body.gm_m3_s2;
    let rp = input.body.radius_m + o.perigee_altitude_m;
    let vp = (mu * (1.0 + o.eccentricity) / rp).sqrt();
    let (si, ci) = o.inclination_deg.to_radians().sin_cos();
    let x = [1.0, 0.0, 0.0];
    let y = [0.0, ci, si];
    let z = cross(&x, &y);
    (scale(rp, &x), scale(vp, &y), [x, y, z], vp / rp)
}

fn direction(frame: &[V3; 3], theta_deg: f64, phi_deg: f64) -> V3 {
    let (st, ct) = theta_deg.to_radians().sin_cos();
    let (sp, cp) = phi_deg.to_radians().sin_cos();
    let e = [cp * ct, cp * st, sp];
    add(
        &add(&scale(e[0], &frame[0]), &scale(e[1], &frame[1])),
        &scale(e[2], &frame[2]),
    )
}

/// Model and initial state.
fn initial(input: &FlexInput) -> Result<(FlexTether, Vec<f64>), InputError> {
    let params = input.params();
    let (ra, va, frame, rate) = perigee(input);
    match input.start {
        Start::Deploying {
            speed_m_s,
            theta_deg,
            phi_deg,
            initial_length_m,
        } => {
            let model = FlexTether::deploying(params, input.mass_a_kg, input.mass_b_kg);
            let e = direction(&frame, theta_deg, phi_deg);
            let d = scale(initial_length_m, &e);
            // At rest in the rotating orbital frame, plus the separation speed along e.
            let w = scale(rate, &frame[2]);
            let dv = add(&cross(&w, &d), &scale(speed_m_s, &e));
            let y = model.deploying_state(ra, va, d, dv);
            Ok((model, y))
        }
        Start::Deployed {
            theta_deg,
            phi_deg,
            stretch,
            ..
        } => {
            let model = FlexTether::deployed(params, input.mass_a_kg, input.mass_b_kg);
            let e = direction(&frame, theta_deg, phi_deg);
            let below = dot(&e, &frame[0]) < 0.0;
            let eq = model.equilibrium(norm(&ra), below).ok_or_else(|| {
                InputError::field(
                    "start",
                    format!(
                        "must admit a taut static equilibrium on the local vertical, got none for these masses and EA {} N",
                        model.params.ea_n
                    ),
                )
            })?;
            let base = if below { scale(-1.0, &frame[0]) } else { frame[0] };
            // Rigid rotation at the equilibrium rate (times the perigee speed ratio sqrt(1 + e)
            // on an ellipse, where no equilibrium exists).
            let w = scale(eq.rate_rad_s * (1.0 + input.orbit.eccentricity).sqrt(), &frame[2]);
            let va = cross(&w, &ra);
            let mut y = Vec::with_capacity(model.dim());
            y.extend_from_slice(&ra);
            y.extend_from_slice(&va);
            for k in 1..model.bodies() {
                let d0 = scale(eq.offsets_m[k] * (1.0 + stretch), &frame[0]);
                let p = rotate_onto(&base, &e, &d0);
                let v = cross(&w, &p);
                y.extend_from_slice(&p);
                y.extend_from_slice(&v);
            }
            y.push(0.0);
            y.push(0.0);
            Ok((model, y))
        }
    }
}

/// Everything a sample needs, without allocating.
fn sample_of(model: &FlexTether, y: &[f64], t: f64, tens: &mut [f64]) -> FlexSample {
    let links = model.links();
    let (max_strain, slack) = model.tensions(t, y, &mut tens[..links]);
    let (c, w) = model.centre_of_mass_rel(y);
    let rc = [y[0] + c[0], y[1] + c[1], y[2] + c[2]];
    let vc = [y[3] + w[0], y[4] + w[1], y[5] + w[2]];
    let fr = lvlh(&rc, &vc);
    let db = model.rel_position(y, 1);
    let dist = norm(&db);
    let e = unit(&db);
    let (ex, ey, ez) = (dot(&e, &fr[0]), dot(&e, &fr[1]), dot(&e, &fr[2]));
    let theta = if dist > 0.0 {
        ey.atan2(ex).to_degrees()
    } else {
        0.0
    };
    let phi = if dist > 0.0 {
        ez.clamp(-1.0, 1.0).asin().to_degrees()
    } else {
        0.0
    };
    let exit = if model.locked() {
        0.0
    } else {
        model.exit_state(t, y).payout_m_s
    };
    FlexSample {
        t_s: t,
        length_deployed_m: model.paid_out_m(y),
        exit_speed_m_s: exit,
        distance_ab_m: dist,
        theta_deg: theta,
        phi_deg: phi,
        tension_a_n: tens[links - 1],
        tension_b_n: tens[0],
        max_strain,
        slack_segments: slack,
        nodes: model.nodes(),
        energy_j: model.energy(y),
    }
}

fn snapshot_of(model: &FlexTether, y: &[f64], t: f64, tens: &mut [f64]) -> FlexSnapshot {
    let links = model.links();
    model.tensions(t, y, &mut tens[..links]);
    let (c, w) = model.centre_of_mass_rel(y);
    let rc = [y[0] + c[0], y[1] + c[1], y[2] + c[2]];
    let vc = [y[3] + w[0], y[4] + w[1], y[5] + w[2]];
    let fr = lvlh(&rc, &vc);
    let positions = (0..=links)
        .rev()
        .map(|j| {
            let d = model.rel_position(y, model.chain_body(j));
            [dot(&d, &fr[0]), dot(&d, &fr[1]), dot(&d, &fr[2])]
        })
        .collect();
    FlexSnapshot {
        t_s: t,
        positions_m: positions,
        tensions_n: tens[..links].iter().rev().copied().collect(),
    }
}

/// Runs the flexible model (validates first). Integrates with DOP853 on the slice state (no
/// allocation in the step loop apart from samples and snapshots); node releases and the lock are
/// landed on by predicting their time from the payout speed.
pub fn run(input: &FlexInput) -> Result<FlexRun, InputError> {
    Ok(run_with_stop(input, None)?.expect("no stop flag"))
}

/// [`run`] that looks at `stop` before every integration step: `Ok(None)` once it is set (the
/// run is abandoned). Unstopped, the run is bit for bit [`run`]'s.
pub fn run_with_stop(input: &FlexInput, stop: Option<&AtomicBool>) -> Result<Option<FlexRun>, InputError> {
    input.validate()?;
    let (mut model, y0) = initial(input)?;
    if input.integrator != FlexIntegrator::Explicit {
        model.set_taut_allowance(1e-6);
    }
    let t_limit = match input.start {
        Start::Deploying { .. } => input.max_duration_s,
        Start::Deployed { duration_s, .. } => duration_s,
    };
    let n_seg = input.segments;
    // Largest state: A, B and N - 1 nodes, plus s_x and v_s.
    let cap = 6 * (n_seg + 1) + 2;
    let opts = Options {
        rtol: input.rtol,
        atol: input.atol,
        max_steps: input.max_steps,
        ..Options::default()
    };
    let mut st = Integrator::new(input.integrator, &opts, cap, n_seg);
    st.reset(&model, 0.0, &y0, None);
    let mut r = Runner {
        input,
        deploying: matches!(input.start, Start::Deploying { .. }),
        n_seg,
        l_nom: input.length_m / n_seg as f64,
        model,
        st,
        ybuf: Vec::with_capacity(cap),
        tens: vec![0.0; n_seg + 1],
        slack_prev: vec![false; n_seg + 1],
        t_stop: t_limit,
        deployed_at: None,
        peaks: Peaks::default(),
        jump: 0.0,
        holds: 0,
        catches: 0,
        was_paying: false,
        zero_since: None,
    };
    let start = Start0 {
        energy_j: r.model.energy(&y0),
        momentum: r.model.angular_momentum(&y0),
        mass_kg: r.model.total_mass(),
    };
    let mut samples = vec![sample_of(&r.model, &y0, 0.0, &mut r.tens)];
    let mut snapshots = vec![];
    if input.snapshot_every > 0 {
        snapshots.push(snapshot_of(&r.model, &y0, 0.0, &mut r.tens));
    }
    let Some(outcome) = r.integrate(&mut samples, &mut snapshots, stop) else {
        return Ok(None);
    };
    let t_end = r.st.t();
    let y = r.st.y().to_vec();
    if samples.last().map(|s| s.t_s) != Some(t_end) {
        samples.push(sample_of(&r.model, &y, t_end, &mut r.tens));
    }
    snapshots.push(snapshot_of(&r.model, &y, t_end, &mut r.tens));
    let summary = r.summary(outcome, &start, &y);
    Ok(Some(FlexRun {
        samples,
        snapshots,
        summary,
    }))
}

/// The bookkeeping of a run's start: energy, angular momentum and mass.
struct Start0 {
    energy_j: f64,
    momentum: V3,
    mass_kg: f64,
}

/// The largest tension of a run and where, the snap peak after the lock and the slack events.
#[derive(Default)]
struct Peaks {
    max_t: f64,
    max_t_time: f64,
    max_link: usize,
    snap_peak: f64,
    slack_events: usize,
    first_slack: Option<f64>,
}

/// One flexible run in progress: the model, the integrator and what is monitored.
struct Runner<'a> {
    input: &'a FlexInput,
    deploying: bool,
    n_seg: usize,
    /// Nominal segment length, m.
    l_nom: f64,
    model: FlexTether,
    st: Integrator,
    ybuf: Vec<f64>,
    tens: Vec<f64>,
    slack_prev: Vec<bool>,
    t_stop: f64,
    deployed_at: Option<f64>,
    peaks: Peaks,
    jump: f64,
    holds: usize,
    catches: usize,
    was_paying: bool,
    zero_since: Option<f64>,
}

impl Runner<'_> {
    /// Integrates to the end, sampling; `None` when `stop` was set.
    fn integrate(
        &mut self,
        samples: &mut Vec<FlexSample>,
        snapshots: &mut Vec<FlexSnapshot>,
        stop: Option<&AtomicBool>,
    ) -> Option<FlexOutcome> {
        let input = self.input;
        let dt_s = input.sample_interval_s;
        let mut k_sample = 1usize;
        loop {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return None;
            }
            let t = self.st.t();
            // Times closer than this to t count as reached (a step that short would underflow).
            let eps_t = 1e3 * f64::EPSILON * t.abs().max(1.0);
            if self.t_stop - t <= eps_t {
                return Some(if !self.deploying {
                    FlexOutcome::Completed
                } else if self.model.locked() {
                    FlexOutcome::Deployed
                } else {
                    FlexOutcome::TimeLimit
                });
            }
            let t_sample = k_sample as f64 * dt_s;
            if t_sample - t <= eps_t {
                samples.push(sample_of(&self.model, self.st.y(), t, &mut self.tens));
                if input.snapshot_every > 0 && k_sample.is_multiple_of(input.snapshot_every) {
                    snapshots.push(snapshot_of(&self.model, self.st.y(), t, &mut self.tens));
                }
                k_sample += 1;
                continue;
            }
            let target = self.target(t, t_sample.min(self.t_stop), eps_t);
            if let Err(e) = self.st.step(&self.model, target) {
                return Some(FlexOutcome::IntegrationFailed(format!(
                    "{e:?} at t = {} s",
                    self.st.t()
                )));
            }
            let t = self.st.t();
            let outcome = self.monitor(t);
            if t >= t_sample {
                let s = sample_of(&self.model, self.st.y(), t, &mut self.tens);
                samples.push(s);
                if input.snapshot_every > 0 && k_sample.is_multiple_of(input.snapshot_every) {
                    snapshots.push(snapshot_of(&self.model, self.st.y(), t, &mut self.tens));
                }
                k_sample += 1;
            }
            if outcome.is_some() {
                return outcome;
            }
            self.spool_catch(t);
            self.stick_or_slip(t);
            self.release_or_lock(t);
        }
    }

    /// The end of the next step: `target` or earlier, to land on the next release (or the
    /// lock), predicted from the payout speed, and inside the stick band of a massless spool.
    fn target(&self, t: f64, mut target: f64, eps_t: f64) -> f64 {
        let (model, st, input) = (&self.model, &self.st, self.input);
        if !self.deploying || model.locked() {
            return target;
        }
        let sx = st.y()[model.sx_index()];
        let threshold = if model.nodes() + 1 < self.n_seg {
            self.l_nom
        } else {
            input.length_m - model.paid_out_m(st.y()) + sx
        };
        let rate = st.f()[model.sx_index()];
        if rate > 0.0 {
            let dt = (threshold - sx) / rate;
            if dt > 0.0 {
                target = target.min(t + (dt * (1.0 + 1e-6)).max(16.0 * eps_t));
            }
        }
        // Land inside the stick band rather than overshoot it (massless spool).
        if input.spool_mass_kg <= 0.0 && !model.held() && rate > V_STICK {
            let y = st.y();
            let f = model.chain_body(model.nodes());
            let (d, v) = (model.rel_position(y, f), model.rel_velocity(y, f));
            let dist = norm(&d);
            let acc = &st.f()[6 * f + 3..6 * f + 6];
            let a_line = (dot(&[acc[0], acc[1], acc[2]], &d) + dot(&v, &v) - rate * rate) / dist;
            if a_line < 0.0 {
                let dt = (rate - 0.5 * V_STICK) / -a_line;
                target = target.min(t + dt.max(16.0 * eps_t));
            }
        }
        target
    }

    /// Monitoring at a step end: the largest tension, slack events, a collapse or a stop.
    fn monitor(&mut self, t: f64) -> Option<FlexOutcome> {
        let mut outcome = None;
        let (model, input) = (&self.model, self.input);
        let y = self.st.y();
        let links = model.links();
        model.tensions(t, y, &mut self.tens[..links]);
        let p = &mut self.peaks;
        for j in 0..links {
            let tj = self.tens[j];
            if tj > p.max_t {
                p.max_t = tj;
                p.max_t_time = t;
                p.max_link = links - 1 - j;
            }
            if model.locked() {
                p.snap_peak = p.snap_peak.max(tj);
            }
            // Slack events count elastic segments; the exit segment's slack shows as a zero
            // payout speed (and a brief one follows every node release by design).
            let slack = tj <= 0.0 && j < model.rest_lengths().len();
            if slack && !self.slack_prev[j] {
                p.slack_events += 1;
                p.first_slack.get_or_insert(t);
            }
            self.slack_prev[j] = slack;
        }
        let dist = norm(&model.rel_position(y, 1));
        let paid = model.paid_out_m(y);
        if self.deploying && paid > 1.0 && dist < 0.02 * paid {
            outcome = Some(FlexOutcome::Collapsed);
        }
        if self.deploying && !model.locked() {
            if model.exit_state(t, y).payout_m_s > 0.0 {
                self.zero_since = None;
            } else {
                let since = *self.zero_since.get_or_insert(t);
                if t - since >= input.stop_hold_s {
                    outcome = Some(FlexOutcome::Stopped);
                }
            }
        }
        outcome
    }

    /// Spool inertia: the inelastic catch when the line comes taut on a slower spool.
    fn spool_catch(&mut self, t: f64) {
        if self.deploying && !self.model.locked() && self.input.spool_mass_kg > 0.0 {
            self.ybuf.clear();
            self.ybuf.extend_from_slice(self.st.y());
            if self.model.spool_catch(&mut self.ybuf) {
                let h = self.st.next_step();
                self.st.reset(&self.model, t, &self.ybuf, Some(h));
                self.catches += 1;
            }
        }
    }

    /// Stick (static friction holds the line) or slip; with spool inertia the spool's own
    /// static friction does this inside the equations.
    fn stick_or_slip(&mut self, t: f64) {
        if !(self.deploying && !self.model.locked() && self.input.spool_mass_kg <= 0.0) {
            return;
        }
        let model = &mut self.model;
        let y = self.st.y();
        let ex = model.exit_state(t, y);
        let sx = y[model.sx_index()];
        let friction = model.static_friction_n(t, y);
        // Stick (Karnopp's zero-velocity band) when the line is, or was at the last step end,
        // paying out and F's separation rate has fallen below V_STICK (within a step F may
        // have come back a little: d within 1e-3 of s_x).
        let change = if model.held() {
            ex.tension_n > friction && ex.rate_m_s > 0.0
        } else {
            ex.rate_m_s < V_STICK
                && (self.was_paying || ex.taut)
                && ex.distance_m > 0.0
                && ex.distance_m >= sx * (1.0 - 1e-3)
                && friction > 0.0
        };
        self.was_paying = ex.payout_m_s > 0.0;
        if change {
            self.ybuf.clear();
            self.ybuf.extend_from_slice(y);
            let h = self.st.next_step();
            if model.held() {
                model.slip();
            } else {
                model.hold(&mut self.ybuf);
                self.holds += 1;
            }
            self.st.reset(model, t, &self.ybuf, Some(h));
        }
    }

    /// A node's release, or the lock at full length.
    fn release_or_lock(&mut self, t: f64) {
        if !self.deploying || self.model.locked() {
            return;
        }
        let (model, input) = (&mut self.model, self.input);
        let sx = self.st.y()[model.sx_index()];
        let release = model.nodes() + 1 < self.n_seg;
        let threshold = if release {
            self.l_nom
        } else {
            input.length_m - model.paid_out_m(self.st.y()) + sx
        };
        if sx >= threshold * (1.0 - 1e-9) {
            self.release_at(t, release);
        }
    }

    /// Releases the next node (`release`) or locks the deployer at t.
    fn release_at(&mut self, t: f64, release: bool) {
        let (model, input) = (&mut self.model, self.input);
        let ybuf = &mut self.ybuf;
        ybuf.clear();
        ybuf.extend_from_slice(self.st.y());
        let h = self.st.next_step();
        if release {
            let p0 = model.momentum(ybuf);
            model.release(t, ybuf);
            let p1 = model.momentum(ybuf);
            let dp = norm(&[p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]]) / norm(&p0).max(f64::MIN_POSITIVE);
            self.jump = self.jump.max(dp);
        } else {
            model.lock(ybuf);
            self.deployed_at = Some(t);
            self.t_stop = t + input.post_deploy_s;
        }
        self.st.reset(model, t, ybuf, Some(h));
        self.slack_prev.iter_mut().for_each(|s| *s = false);
        let links = model.links();
        model.tensions(t, ybuf, &mut self.tens[..links]);
        for j in 0..links {
            self.slack_prev[j] = self.tens[j] <= 0.0 && j < model.rest_lengths().len();
        }
    }

    /// Arc length from A to the middle of the max-tension link, m.
    fn max_tension_arc(&self, y: &[f64]) -> f64 {
        let model = &self.model;
        let links = model.links();
        let rest = model.rest_lengths();
        let mut s = 0.0;
        for i in 0..links {
            // Link i from A is chain link links - 1 - i.
            let j = links - 1 - i;
            let len = if j < rest.len() {
                rest[j]
            } else {
                y[model.sx_index()]
            };
            if i == self.peaks.max_link {
                return s + 0.5 * len;
            }
            s += len;
        }
        0.0
    }

    /// The run's summary at its end state `y`.
    fn summary(&self, outcome: FlexOutcome, start: &Start0, y: &[f64]) -> FlexSummary {
        let model = &self.model;
        let (e0, h0) = (start.energy_j, start.momentum);
        let e1 = model.energy(y);
        let h1 = model.angular_momentum(y);
        let dh = norm(&[h1[0] - h0[0], h1[1] - h0[1], h1[2] - h0[2]]) / norm(&h0);
        let stats = self.st.stats();
        let p = &self.peaks;
        FlexSummary {
            outcome,
            final_length_m: model.paid_out_m(y),
            final_time_s: self.st.t(),
            deployed_at_s: self.deployed_at,
            max_tension_n: p.max_t,
            max_tension_t_s: p.max_t_time,
            max_tension_link: p.max_link,
            max_tension_arc_m: self.max_tension_arc(y),
            snap_peak_n: p.snap_peak,
            slack_events: p.slack_events,
            first_slack_t_s: p.first_slack,
            releases: model.releases(),
            energy_initial_j: e0,
            energy_final_j: e1,
            energy_drift_rel: (e1 - e0) / e0.abs(),
            angular_momentum_drift_rel: dh,
            mass_initial_kg: start.mass_kg,
            mass_final_kg: model.total_mass(),
            release_momentum_jump_rel: self.jump,
            holds: self.holds,
            spool_catches: self.catches,
            steps: stats.accepted,
            rhs_evals: stats.rhs_evals,
            integrator_switches: self.st.switches,
        }
    }
}
