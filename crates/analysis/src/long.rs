//! Long-tether deployments from high orbit (chapter 4): one case ([`run_case`]) and parametric
//! studies ([`run_study`]).
//!
//! Inputs and outputs are SI (names carry units). Internally the models run nondimensionally:
//! length unit R0 (the initial distance of C from the body's centre), time unit 1/n0 with
//! n0 = sqrt(GM/R0^3), mass unit the total mass, so GM = 1 and every state component is of
//! order one (one set of tolerances fits all cases).
//!
//! A run integrates every smooth segment of the model (deployment-law pieces, bead stages) exactly
//! to its end with DOP853 and restarts from the continuous state, watching two terminal events:
//! an end body reaching the body's surface, and C escaping (positive Keplerian energy of C and R
//! beyond a bound). The run ends at the time limit — the given duration or, without one, the
//! moment the full length is reached.
//!
//! Every run also reports the tension the prescribed deployment demands (eq. 4.17d for the
//! massless model, the segment tensions of the bead model; [`Tensions`]): per sample, its maximum
//! over the run, and the slack intervals where it is negative (two non-terminal events on the
//! smallest tension along the tether locate their ends, a third on the tension's rate its local
//! maxima). Neither model can represent slack — L(t)
//! is prescribed and the tether stays straight — so a run never stops for it: slack is flagged,
//! not simulated. [`Section`] and [`stress_of`] turn the maximum into a stress and a safety factor
//! (docs/long.md, "Tension and feasibility").

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use tetherdyn_models::body::Body;
use tetherdyn_models::long::{
    idx, Bead, ConstantRate, LongError, LongTether, Massless, Segment, Tensions, N,
};
use tetherdyn_models::material::Material;
use tetherdyn_numerics::{solve, Direction, Event, Method, OdeSystem, Options, Termination};

/// Which long-tether model to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// All mass in the end bodies (eq. 4.29).
    Massless,
    /// Tether mass in beads (eq. 4.30).
    Bead,
}

impl ModelKind {
    /// Name used in output.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Massless => "massless",
            ModelKind::Bead => "bead",
        }
    }
}

/// Where on an elliptical orbit C starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// At perigee (nu = 0).
    #[default]
    Perigee,
    /// At apogee (nu = 180°).
    Apogee,
}

/// One long-tether deployment, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Case {
    /// Central body.
    pub body: Body,
    /// Total mass m (end bodies and tether), kg.
    pub mass_kg: f64,
    /// Mass ratio m~ = (ma - mb)/m in (-1, 1); A is the upper body.
    pub mass_ratio: f64,
    /// Deployment rate L'0, m/s (0: fixed length).
    pub speed_m_s: f64,
    /// L(0), m.
    pub initial_length_m: f64,
    /// Lf, m.
    pub final_length_m: f64,
    /// Altitude of C above the body's mean radius at the start, m (the perigee or apogee
    /// altitude of an elliptical orbit).
    pub altitude_m: f64,
    /// Eccentricity e of C's initial orbit, [0, 1).
    pub eccentricity: f64,
    /// Where C starts on an elliptical orbit.
    pub start: Start,
    /// theta(0), rad (theta'(0) = 0: the tether turns with the local vertical).
    pub theta0_rad: f64,
    /// Time limit, s; `None` stops when the full length is reached.
    pub duration_s: Option<f64>,
    /// Model.
    pub model: ModelKind,
    /// Linear density of the tether, kg/m (bead model).
    pub linear_density_kg_m: f64,
    /// Bead spacing d, m (bead model).
    pub bead_spacing_m: f64,
    /// Thruster force on A along the tether (away from B), N.
    pub thrust_a_n: f64,
    /// Thruster force on B along the tether (away from A), N.
    pub thrust_b_n: f64,
    /// C has escaped when its Keplerian energy is positive and R exceeds this, m; `None` means
    /// five times the initial R.
    pub escape_radius_m: Option<f64>,
    /// Most trajectory samples kept (evenly spaced in time, plus segment ends and events).
    pub samples: usize,
    /// Relative tolerance of the integrator (absolute = relative / 100, nondimensional).
    pub rtol: f64,
}

/// Geostationary altitude above Earth's equatorial radius, m.
pub const GEO_ALTITUDE_M: f64 = 35_786_000.0;

impl Default for Case {
    fn default() -> Self {
        Case {
            body: Body::earth(),
            mass_kg: 20_000.0,
            mass_ratio: 0.0,
            speed_m_s: 10.0,
            initial_length_m: 100.0,
            final_length_m: 1.0e8,
            altitude_m: GEO_ALTITUDE_M,
            eccentricity: 0.0,
            start: Start::Perigee,
            theta0_rad: 0.0,
            duration_s: None,
            model: ModelKind::Massless,
            linear_density_kg_m: 5.0e-5,
            bead_spacing_m: 1.0e6,
            thrust_a_n: 0.0,
            thrust_b_n: 0.0,
            escape_radius_m: None,
            samples: 2000,
            rtol: 1e-10,
        }
    }
}

/// Most beads a bead-model case may have at full length, Lf/d (the cost of a run grows as the
/// square of the bead count: one restart per stage, each RHS evaluation O(beads); 1.4 s at
/// this limit for a 100 000 km deployment at 10 m/s, release build).
pub const MAX_BEADS: f64 = 1.0e4;
/// Largest deployment rate accepted, m/s (the dissertation's grid tops out at 25 m/s; orbital
/// speeds are a few km/s).
pub const MAX_SPEED_M_S: f64 = 1.0e3;
/// Largest total mass accepted, kg.
pub const MAX_MASS_KG: f64 = 1.0e12;
/// Largest altitude, final length and escape radius accepted, m (ten million kilometres).
pub const MAX_DISTANCE_M: f64 = 1.0e10;
/// Largest thruster force accepted, N.
pub const MAX_THRUST_N: f64 = 1.0e7;
/// Largest thrust acceleration of an end body, m/s^2 (100 g).
pub const MAX_THRUST_ACCEL_M_S2: f64 = 1.0e3;
/// Longest run accepted, in periods of the initial orbit (the integrator takes at least 64 steps
/// per initial orbit): about 270 years at GEO.
pub const MAX_ORBITS: f64 = 1.0e5;

/// Formats a length in km for messages (up to 6 significant digits).
fn km(m: f64) -> String {
    format!("{} km", fmt_g(m / 1e3))
}

/// A number in short form: plain when moderate, exponent form otherwise.
fn fmt_g(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e7 || x.abs() < 1e-3) {
        format!("{x:.3e}")
    } else {
        let s = format!("{x:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Invalid case: one line naming the field and the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct CaseError(pub String);

impl From<LongError> for CaseError {
    fn from(e: LongError) -> Self {
        CaseError(e.to_string())
    }
}

fn need(ok: bool, msg: impl FnOnce() -> String) -> Result<(), CaseError> {
    if ok {
        Ok(())
    } else {
        Err(CaseError(msg()))
    }
}

impl Case {
    /// Initial distance of C from the body's centre, m.
    pub fn initial_radius_m(&self) -> f64 {
        self.body.radius_m + self.altitude_m
    }

    /// Checks every field (and builds the model once, so bead-mass exhaustion is caught too).
    pub fn validate(&self) -> Result<(), CaseError> {
        let fin = |v: f64| v.is_finite();
        need(fin(self.body.gm_m3_s2) && self.body.gm_m3_s2 > 0.0, || {
            "body.gm_m3_s2: must be > 0".into()
        })?;
        need(fin(self.body.radius_m) && self.body.radius_m > 0.0, || {
            "body.radius_m: must be > 0".into()
        })?;
        need(
            fin(self.body.rotation_period_s) && self.body.rotation_period_s != 0.0,
            || "body.rotation_period_s: must be non-zero".into(),
        )?;
        need(
            fin(self.mass_kg) && self.mass_kg > 0.0 && self.mass_kg <= MAX_MASS_KG,
            || {
                format!(
                    "mass: must be in (0, {MAX_MASS_KG:e}] kg, got {} kg",
                    fmt_g(self.mass_kg)
                )
            },
        )?;
        need(
            fin(self.mass_ratio) && self.mass_ratio > -1.0 && self.mass_ratio < 1.0,
            || "mass-ratio: must lie in (-1, 1)".into(),
        )?;
        need(
            fin(self.speed_m_s) && self.speed_m_s >= 0.0 && self.speed_m_s <= MAX_SPEED_M_S,
            || {
                format!(
                    "speed: must be in [0, {MAX_SPEED_M_S}] m/s, got {} m/s",
                    fmt_g(self.speed_m_s)
                )
            },
        )?;
        need(fin(self.initial_length_m) && self.initial_length_m > 0.0, || {
            "initial-length: must be > 0 m".into()
        })?;
        need(
            fin(self.final_length_m) && self.final_length_m >= self.initial_length_m,
            || "final-length: must be >= the initial length".into(),
        )?;
        need(self.final_length_m <= MAX_DISTANCE_M, || {
            format!(
                "final-length: must be at most {}, got {}",
                km(MAX_DISTANCE_M),
                km(self.final_length_m)
            )
        })?;
        need(
            fin(self.altitude_m) && self.altitude_m > 0.0 && self.altitude_m <= MAX_DISTANCE_M,
            || {
                format!(
                    "altitude: must be in (0, {}], got {}",
                    km(MAX_DISTANCE_M),
                    km(self.altitude_m)
                )
            },
        )?;
        need(
            fin(self.eccentricity) && (0.0..0.99).contains(&self.eccentricity),
            || "eccentricity: must lie in [0, 0.99)".into(),
        )?;
        need(
            fin(self.theta0_rad) && self.theta0_rad.abs() < std::f64::consts::FRAC_PI_2,
            || "theta: must lie in (-90, 90) deg".into(),
        )?;
        if let Some(d) = self.duration_s {
            need(fin(d) && d > 0.0, || {
                format!("duration: must be > 0 s, got {} s", fmt_g(d))
            })?;
        } else {
            need(
                self.speed_m_s > 0.0 && self.final_length_m > self.initial_length_m,
                || {
                    "duration: required when the tether does not deploy (speed 0 or final length = initial)"
                        .into()
                },
            )?;
        }
        let r0 = self.initial_radius_m();
        // The whole initial tether must be above the surface.
        need(self.initial_length_m < 2.0 * self.altitude_m, || {
            "initial-length: must be shorter than twice the altitude".into()
        })?;
        if let Some(r) = self.escape_radius_m {
            need(fin(r) && r > r0 && r <= MAX_DISTANCE_M, || {
                format!(
                    "escape-radius: must exceed the initial orbit radius ({}) and be at most {}, got {}",
                    km(r0),
                    km(MAX_DISTANCE_M),
                    km(r)
                )
            })?;
        }
        for (field, f) in [("thrust-a", self.thrust_a_n), ("thrust-b", self.thrust_b_n)] {
            need(fin(f) && f.abs() <= MAX_THRUST_N, || {
                format!(
                    "{field}: must be in [-{MAX_THRUST_N:e}, {MAX_THRUST_N:e}] N, got {} N",
                    fmt_g(f)
                )
            })?;
        }
        // Derived scale: the thrust acceleration of the lighter end body (a 1e-300 kg body with a
        // 1 mN thruster overflows the integration).
        let m_light = 0.5 * self.mass_kg * (1.0 - self.mass_ratio.abs());
        for (field, f) in [("thrust-a", self.thrust_a_n), ("thrust-b", self.thrust_b_n)] {
            let acc = f.abs() / m_light;
            need(acc.is_finite() && acc <= MAX_THRUST_ACCEL_M_S2, || {
                format!(
                    "{field}: must give the lighter end body ({} kg of mass {} kg, mass-ratio {}) an \
                     acceleration of at most {MAX_THRUST_ACCEL_M_S2} m/s^2, got {} m/s^2",
                    fmt_g(m_light),
                    fmt_g(self.mass_kg),
                    fmt_g(self.mass_ratio),
                    fmt_g(acc)
                )
            })?;
        }
        // The run's span, in periods of the initial orbit (the integrator takes >= 64 steps each).
        let period = std::f64::consts::TAU * (r0 * r0 * r0 / self.body.gm_m3_s2).sqrt();
        let span = self
            .duration_s
            .unwrap_or((self.final_length_m - self.initial_length_m) / self.speed_m_s);
        need(span / period <= MAX_ORBITS, || {
            match self.duration_s {
            Some(d) => format!(
                "duration: at most {MAX_ORBITS:e} periods of the initial orbit ({:.0} days here), got {:.0} days",
                MAX_ORBITS * period / 86_400.0,
                d / 86_400.0
            ),
            None => format!(
                "speed: deploying to the final length at {} m/s takes {:.3e} periods of the initial orbit, \
                 at most {MAX_ORBITS:e}; raise the speed, shorten final-length or give a duration",
                fmt_g(self.speed_m_s),
                span / period
            ),
        }
        })?;
        need((2..=10_000_000).contains(&self.samples), || {
            "samples: must lie in [2, 10^7]".into()
        })?;
        need(fin(self.rtol) && (1e-14..=1e-3).contains(&self.rtol), || {
            "rtol: must lie in [1e-14, 1e-3]".into()
        })?;
        if self.model == ModelKind::Bead {
            need(
                fin(self.linear_density_kg_m) && self.linear_density_kg_m >= 0.0,
                || {
                    format!(
                        "linear-density: must be >= 0 kg/m, got {} kg/m",
                        fmt_g(self.linear_density_kg_m)
                    )
                },
            )?;
            // At least one stage change (2d < Lf), and at most MAX_BEADS beads (Lf/d).
            let (d, lf) = (self.bead_spacing_m, self.final_length_m);
            need(fin(d) && d > 0.0 && 2.0 * d < lf && lf / d <= MAX_BEADS, || {
                format!(
                    "bead-spacing: must be in [Lf/{MAX_BEADS}, Lf/2) = [{}, {}) for final-length {} \
                         (at least one stage change, at most {MAX_BEADS} beads), got {}",
                    km(lf / MAX_BEADS),
                    km(lf / 2.0),
                    km(lf),
                    km(d)
                )
            })?;
            self.build_bead(&self.scales())?;
        }
        Ok(())
    }

    fn scales(&self) -> Scales {
        let r0 = self.initial_radius_m();
        let n0 = (self.body.gm_m3_s2 / (r0 * r0 * r0)).sqrt();
        Scales {
            length_m: r0,
            time_s: 1.0 / n0,
            mass_kg: self.mass_kg,
        }
    }

    fn law(&self, sc: &Scales) -> ConstantRate {
        ConstantRate {
            initial_length: self.initial_length_m / sc.length_m,
            rate: self.speed_m_s / sc.speed_m_s(),
            final_length: self.final_length_m / sc.length_m,
        }
    }

    fn build_massless(&self, sc: &Scales) -> Result<Massless, CaseError> {
        let mut m = Massless::new(1.0, 1.0, self.mass_ratio, self.law(sc))?;
        m.thrust_a = self.thrust_a_n / sc.force_n();
        m.thrust_b = self.thrust_b_n / sc.force_n();
        m.validate()?;
        Ok(m)
    }

    fn build_bead(&self, sc: &Scales) -> Result<Bead, CaseError> {
        let lambda = self.linear_density_kg_m * sc.length_m / sc.mass_kg;
        Bead::new(
            1.0,
            1.0,
            self.mass_ratio,
            lambda,
            self.bead_spacing_m / sc.length_m,
            self.law(sc),
            self.thrust_a_n / sc.force_n(),
            self.thrust_b_n / sc.force_n(),
        )
        .map_err(|e| match e {
            LongError::Range {
                field: "bead_spacing",
                allowed,
                ..
            } => CaseError(format!("bead-spacing: {allowed}")),
            LongError::EndMassExhausted {
                body,
                needed,
                available,
            } => CaseError(format!(
                "linear-density: end body {body} would run out of tether mass ({:.1} kg needed, {:.1} kg \
                 available); lower the linear density or the final length, or raise the mass",
                needed * sc.mass_kg,
                available * sc.mass_kg
            )),
            LongError::Range {
                field: "linear_density",
                allowed,
                ..
            } => CaseError(format!("linear-density: {allowed}")),
            other => other.into(),
        })
    }

    /// Initial nondimensional state [R, nu, theta, R', nu', theta'].
    fn initial_state(&self) -> [f64; N] {
        let e = self.eccentricity;
        let (nu0, v2) = match self.start {
            Start::Perigee => (0.0, 1.0 + e),
            Start::Apogee => (std::f64::consts::PI, 1.0 - e),
        };
        [1.0, nu0, self.theta0_rad, 0.0, v2.sqrt(), 0.0]
    }
}

/// Unit scales of the nondimensional core.
#[derive(Debug, Clone, Copy)]
struct Scales {
    length_m: f64,
    time_s: f64,
    mass_kg: f64,
}

impl Scales {
    fn speed_m_s(&self) -> f64 {
        self.length_m / self.time_s
    }
    fn force_n(&self) -> f64 {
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

/// The tether's cross-section and, with a material, its strength: what turns the demanded
/// tension into a stress and a safety factor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    /// Cross-section, m^2.
    pub area_m2: f64,
    /// Where the area comes from: `"area"` (given) or `"linear-density/density"` (a material
    /// and the linear density).
    pub area_from: &'static str,
    /// The material, if one was given.
    pub material: Option<String>,
    /// Its ultimate tensile strength, Pa.
    pub strength_pa: Option<f64>,
    /// Its density, kg/m^3.
    pub density_kg_m3: Option<f64>,
}

/// Relative tolerance of the check linear density = density x area when all three are given.
pub const SECTION_RTOL: f64 = 1e-6;

/// Resolves the cross-section from a material, an area and the linear density lambda
/// (`lambda_given`: whether lambda was given rather than defaulted). Returns the section (`None`
/// when neither a material nor an area is given) and the linear density to use:
///
/// * area only: that area (no strength, so no safety factor); lambda unchanged;
/// * material only: area = lambda / density (lambda must be > 0);
/// * material and area, lambda not given: the area wins and lambda = density x area;
/// * material, area and lambda: they must agree (density x area = lambda to [`SECTION_RTOL`]),
///   else an error naming `area`.
pub fn resolve_section(
    material: Option<&Material>,
    area_m2: Option<f64>,
    linear_density_kg_m: f64,
    lambda_given: bool,
) -> Result<(Option<Section>, f64), CaseError> {
    if let Some(a) = area_m2 {
        need(a.is_finite() && a > 0.0, || {
            format!("area: must be a finite cross-section > 0 m^2 (e.g. 0.5mm2), got {a:e} m^2")
        })?;
    }
    if let Some(m) = material {
        need(
            m.density_kg_m3.is_finite()
                && m.density_kg_m3 > 0.0
                && m.strength_pa.is_finite()
                && m.strength_pa > 0.0,
            || format!("material: {} needs a density and a strength > 0", m.name),
        )?;
    }
    let lam = linear_density_kg_m;
    Ok(match (material, area_m2) {
        (None, None) => (None, lam),
        (None, Some(a)) => (
            Some(Section {
                area_m2: a,
                area_from: "area",
                material: None,
                strength_pa: None,
                density_kg_m3: None,
            }),
            lam,
        ),
        (Some(m), area) => {
            let rho = m.density_kg_m3;
            let (a, from, lam) = match area {
                None => {
                    need(lam.is_finite() && lam > 0.0, || {
                        format!(
                            "linear-density: must be > 0 kg/m with --material (the cross-section is \
                             linear-density / density), got {} kg/m",
                            fmt_g(lam)
                        )
                    })?;
                    (lam / rho, "linear-density/density", lam)
                }
                Some(a) if !lambda_given => (a, "area", rho * a),
                Some(a) => {
                    let implied = lam / rho;
                    need((a - implied).abs() <= SECTION_RTOL * implied.abs().max(a), || {
                        format!(
                            "area: {a:.4e} m^2 disagrees with linear-density / density = {} kg/m / {} kg/m^3 \
                             = {implied:.4e} m^2 ({}); give two of --area, --linear-density, --material",
                            fmt_g(lam),
                            fmt_g(rho),
                            m.name
                        )
                    })?;
                    (a, "area", lam)
                }
            };
            (
                Some(Section {
                    area_m2: a,
                    area_from: from,
                    material: Some(m.name.clone()),
                    strength_pa: Some(m.strength_pa),
                    density_kg_m3: Some(rho),
                }),
                lam,
            )
        }
    })
}

/// Stress and safety factor of a run over a section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stress {
    /// Largest stress, max tension / area, Pa (negative if the tether is slack throughout).
    pub max_stress_pa: f64,
    /// Strength / max stress; `None` without a material or when the max tension is not positive.
    pub safety_factor: Option<f64>,
}

/// The stress of `t`'s maximum tension over `s`.
pub fn stress_of(t: &TensionSummary, s: &Section) -> Stress {
    let max_stress_pa = t.max_n / s.area_m2;
    Stress {
        max_stress_pa,
        safety_factor: s
            .strength_pa
            .filter(|_| max_stress_pa > 0.0)
            .map(|st| st / max_stress_pa)
            .filter(|f| f.is_finite()),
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
    case.validate()?;
    let sc = case.scales();
    match case.model {
        ModelKind::Massless => Ok(run_model(case, &sc, &case.build_massless(&sc)?)),
        ModelKind::Bead => Ok(run_model(case, &sc, &case.build_bead(&sc)?)),
    }
}

fn run_model<M: LongTether>(case: &Case, sc: &Scales, model: &M) -> RunResult {
    let law = model.law();
    let t_full = law.full_length_time().filter(|&t| t > 0.0);
    let t_end = match case.duration_s {
        Some(d) => d / sc.time_s,
        // validate() guarantees a deploying law here.
        None => t_full.unwrap_or(1.0),
    };
    let rb = case.body.radius_m / sc.length_m;
    let r_esc = case.escape_radius_m.map(|r| r / sc.length_m).unwrap_or(5.0);
    let opts = Options {
        rtol: case.rtol,
        atol: case.rtol * 1e-2,
        max_steps: 20_000_000,
        // At least 64 steps per initial orbit, so that the sampled trajectory is smooth.
        h_max: std::f64::consts::TAU / 64.0,
        ..Default::default()
    };
    let dt_sample = t_end / (case.samples.max(2) - 1) as f64;
    let h0 = {
        let segs = model.segments(t_end);
        model
            .snapshot(&segs[0], 0.0, &case.initial_state())
            .angular_momentum
    };

    let mut y = case.initial_state();
    let mut samples: Vec<Sample> = Vec::with_capacity((case.samples + 64).min(1 << 14));
    let (mut r_min, mut r_max, mut th_max) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    let mut alt_min = f64::INFINITY;
    let (mut steps, mut evals) = (0, 0);
    let mut outcome = Outcome::TimeLimit;
    let mut t_stop = t_end;
    let mut contact = None;
    let mut last_seg = None;
    let mut last_sample_t: Option<f64> = None;
    let mut track = TensionTrack::new();

    for seg in model.segments(t_end) {
        last_seg = Some(seg);
        let sys = model.system(&seg);
        {
            let tn = model.tensions(&seg, seg.t0, &y);
            track.sync(seg.t0, tn.min);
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
        let mut observe = |t: f64, yy: &[f64; N]| {
            r_min = r_min.min(yy[0]);
            r_max = r_max.max(yy[0]);
            th_max = th_max.max(yy[idx::THETA].abs());
            alt_min = alt_min.min(surface(t, yy));
            track.observe(t, &model.tensions(&seg, t, yy));
            if last_sample_t.is_none_or(|ts| t - ts >= dt_sample * (1.0 - 1e-9)) {
                samples.push(sample(model, &seg, sc, rb, t, yy));
                last_sample_t = Some(t);
            }
        };
        let sol = solve(
            Method::Dop853,
            &sys,
            seg.t0,
            y,
            seg.t1,
            &opts,
            &events,
            &mut observe,
        );
        steps += sol.stats.accepted;
        evals += sol.stats.rhs_evals;
        for (i, te, ye) in &sol.events {
            match i {
                2 => track.slack_starts(*te),
                3 => track.slack_ends(*te),
                _ => {}
            }
            track.observe(*te, &model.tensions(&seg, *te, ye));
        }
        y = sol.y;
        if last_sample_t.is_none_or(|ts| ts < sol.t) {
            samples.push(sample(model, &seg, sc, rb, sol.t, &y));
            last_sample_t = Some(sol.t);
        }
        match sol.termination {
            Termination::EndTime => {}
            Termination::Event { index: 0 } => {
                outcome = Outcome::Surface;
                t_stop = sol.t;
                contact = Some(contact_at(case, model, &seg, sc, sol.t, &y));
                break;
            }
            Termination::Event { .. } => {
                outcome = Outcome::Escape;
                t_stop = sol.t;
                break;
            }
            _ => {
                outcome = Outcome::IntegrationFailed;
                t_stop = sol.t;
                break;
            }
        }
    }
    let full_reached = law.full_length_time().filter(|&tf| tf <= t_stop * (1.0 + 1e-12));
    if outcome == Outcome::TimeLimit && case.duration_s.is_none() {
        outcome = Outcome::FullLength;
    }
    let seg = last_seg.expect("at least one segment");
    let snap = model.snapshot(&seg, t_stop, &y);
    RunResult {
        model: case.model,
        outcome,
        event_time_s: t_stop * sc.time_s,
        full_length_time_s: full_reached.map(|t| t * sc.time_s),
        final_length_m: snap.length * sc.length_m,
        r_min_m: r_min * sc.length_m,
        r_max_m: r_max * sc.length_m,
        r_final_m: y[0] * sc.length_m,
        theta_max_rad: th_max,
        min_end_altitude_m: alt_min * sc.length_m,
        contact,
        angular_momentum_rel_drift: (snap.angular_momentum - h0) / h0,
        beads_final: snap.beads,
        tension: track.finish(t_stop, sc),
        steps,
        rhs_evals: evals,
        samples,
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

/// A parametric study: the Cartesian product of the lists, each case otherwise `base`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Study {
    /// Everything not swept.
    pub base: Case,
    /// m~ values.
    pub mass_ratios: Vec<f64>,
    /// L'0 values, m/s.
    pub speeds_m_s: Vec<f64>,
    /// Eccentricities.
    pub eccentricities: Vec<f64>,
    /// Starting altitudes, m.
    pub altitudes_m: Vec<f64>,
    /// theta(0) values, rad.
    pub thetas_rad: Vec<f64>,
    /// Samples kept per case's trace.
    pub trace_samples: usize,
}

impl Default for Study {
    fn default() -> Self {
        let base = Case::default();
        Study {
            mass_ratios: vec![-0.8, -0.4, 0.0, 0.4, 0.8],
            speeds_m_s: vec![1.0, 5.0, 10.0, 25.0],
            eccentricities: vec![base.eccentricity],
            altitudes_m: vec![base.altitude_m],
            thetas_rad: vec![base.theta0_rad],
            trace_samples: 8000,
            base,
        }
    }
}

/// One case of a study and its result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRow {
    /// Position in the product (mass ratio slowest, then speed, e, altitude, theta).
    pub index: usize,
    /// The case run.
    #[serde(skip)]
    pub case: Case,
    /// Its result (trace in `samples`, at most `trace_samples`).
    pub result: RunResult,
}

impl Study {
    /// Every case, in index order.
    pub fn cases(&self) -> Vec<Case> {
        let mut out = Vec::new();
        for &m in &self.mass_ratios {
            for &v in &self.speeds_m_s {
                for &e in &self.eccentricities {
                    for &h in &self.altitudes_m {
                        for &th in &self.thetas_rad {
                            let mut c = Case {
                                mass_ratio: m,
                                speed_m_s: v,
                                eccentricity: e,
                                altitude_m: h,
                                theta0_rad: th,
                                samples: self.trace_samples,
                                ..self.base.clone()
                            };
                            c.samples = trace_samples_for(&c, self.trace_samples);
                            out.push(c);
                        }
                    }
                }
            }
        }
        out
    }

    /// Validates every case (error names the first bad one).
    pub fn validate(&self) -> Result<(), CaseError> {
        need(!self.mass_ratios.is_empty(), || {
            "mass-ratios: at least one value".into()
        })?;
        need(!self.speeds_m_s.is_empty(), || {
            "speeds: at least one value".into()
        })?;
        need(!self.eccentricities.is_empty(), || {
            "eccentricities: at least one value".into()
        })?;
        need(!self.altitudes_m.is_empty(), || {
            "altitudes: at least one value".into()
        })?;
        need(!self.thetas_rad.is_empty(), || {
            "thetas: at least one value".into()
        })?;
        let n = self.mass_ratios.len()
            * self.speeds_m_s.len()
            * self.eccentricities.len()
            * self.altitudes_m.len()
            * self.thetas_rad.len();
        need(n <= 100_000, || format!("study: {n} cases, at most 100 000"))?;
        for c in self.cases() {
            c.validate()?;
        }
        Ok(())
    }
}

/// Most samples a study case keeps when its orbit is eccentric (see [`trace_samples_for`]).
pub const MAX_TRACE_SAMPLES: usize = 120_000;

/// Samples kept for one study case: `base`, or for an eccentric orbit (where R oscillates once
/// per orbit) at least 100 per initial orbit over the run's span, so that R(L) does not alias,
/// up to [`MAX_TRACE_SAMPLES`]. Only the samples up to the run's end are stored.
pub fn trace_samples_for(c: &Case, base: usize) -> usize {
    if c.eccentricity.is_nan() || c.eccentricity <= 0.0 {
        return base;
    }
    let r0 = c.initial_radius_m();
    let period = std::f64::consts::TAU * (r0 * r0 * r0 / c.body.gm_m3_s2).sqrt();
    let span = c
        .duration_s
        .unwrap_or((c.final_length_m - c.initial_length_m) / c.speed_m_s);
    let want = (100.0 * span / period).ceil();
    if want.is_finite() {
        (want as usize).clamp(base, MAX_TRACE_SAMPLES.max(base))
    } else {
        base
    }
}

/// Runs every case in parallel (rayon); rows in index order whatever the thread count.
pub fn run_study(study: &Study) -> Result<Vec<StudyRow>, CaseError> {
    study.validate()?;
    study
        .cases()
        .into_par_iter()
        .enumerate()
        .map(|(index, case)| run_case(&case).map(|result| StudyRow { index, case, result }))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_bad_fields_are_named() {
        assert!(Case::default().validate().is_ok());
        let bad = Case {
            mass_ratio: 1.0,
            ..Case::default()
        };
        assert!(bad.validate().unwrap_err().0.starts_with("mass-ratio:"));
        let bad = Case {
            eccentricity: -0.1,
            ..Case::default()
        };
        assert!(bad.validate().unwrap_err().0.starts_with("eccentricity:"));
        let bad = Case {
            speed_m_s: 0.0,
            ..Case::default()
        };
        assert!(bad.validate().unwrap_err().0.starts_with("duration:"));
        let bad = Case {
            model: ModelKind::Bead,
            mass_ratio: 0.8,
            ..Case::default()
        };
        let msg = bad.validate().unwrap_err().0;
        assert!(
            msg.starts_with("linear-density:") && msg.contains("end body B"),
            "{msg}"
        );
    }
}

/// A long-tether case as the user gives it (the CLI's flags and case files, the Python keywords):
/// every field optional, quantities as text with a unit or a bare SI number; defaults are
/// [`Case::default`]'s. [`CaseInput::cases`] validates it into one [`Case`] per model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaseInput {
    /// Total mass m (end bodies plus tether).
    pub mass: Option<String>,
    /// Mass ratio m~ = (ma - mb)/m.
    pub mass_ratio: Option<String>,
    /// Deployment rate L'0.
    pub speed: Option<String>,
    /// Initial deployed length L(0).
    pub initial_length: Option<String>,
    /// Final length Lf.
    pub final_length: Option<String>,
    /// Altitude of C at the start.
    pub altitude: Option<String>,
    /// Eccentricity of C's initial orbit.
    pub eccentricity: Option<String>,
    /// Where C starts on an elliptical orbit: perigee or apogee.
    pub start: Option<String>,
    /// Initial tether angle theta(0), degrees (a bare number or with deg/°).
    pub theta: Option<String>,
    /// Time limit.
    pub duration: Option<String>,
    /// Tether linear density lambda.
    pub linear_density: Option<String>,
    /// Bead spacing of the bead model.
    pub bead_spacing: Option<String>,
    /// Thruster force on A along the tether.
    pub thrust_a: Option<String>,
    /// Thruster force on B along the tether.
    pub thrust_b: Option<String>,
    /// Escape radius.
    pub escape_radius: Option<String>,
    /// Central body by name (earth, mantri2007, mars, moon).
    pub body: Option<String>,
    /// A body given in full (a case file's `[body]` table), used when `body` is not given.
    pub custom_body: Option<Body>,
    /// Relative tolerance of the DOP853 integrator.
    pub rtol: Option<String>,
    /// Most trajectory samples kept per run.
    pub samples: Option<String>,
    /// Model: massless (default), bead or both.
    pub model: Option<String>,
    /// Tether material by name (stress and safety factor; area = linear density / density).
    pub material: Option<String>,
    /// Tether cross-section (with a material: linear density = density x area).
    pub area: Option<String>,
}

impl CaseInput {
    /// The case's fields (model, material and area aside), not yet validated as a whole.
    pub fn case(&self) -> Result<Case, crate::InputError> {
        use crate::error::input;
        use crate::fields::{number, quantity};
        use crate::units::{angle_deg, Dim};
        let mut c = Case::default();
        if let Some(b) = &self.body {
            c.body = Body::by_name(b).ok_or_else(|| {
                input(format!(
                    "body: unknown '{b}' (allowed: {})",
                    Body::NAMES.join(", ")
                ))
            })?;
        } else if let Some(b) = &self.custom_body {
            c.body = b.clone();
        }
        if let Some(v) = quantity("mass", &self.mass, Dim::Mass)? {
            c.mass_kg = v;
        }
        if let Some(v) = number("mass-ratio", &self.mass_ratio)? {
            c.mass_ratio = v;
        }
        if let Some(v) = quantity("speed", &self.speed, Dim::Speed)? {
            c.speed_m_s = v;
        }
        if let Some(v) = quantity("initial-length", &self.initial_length, Dim::Length)? {
            c.initial_length_m = v;
        }
        if let Some(v) = quantity("final-length", &self.final_length, Dim::Length)? {
            c.final_length_m = v;
        }
        if let Some(v) = quantity("altitude", &self.altitude, Dim::Length)? {
            c.altitude_m = v;
        }
        if let Some(v) = number("eccentricity", &self.eccentricity)? {
            c.eccentricity = v;
        }
        if let Some(s) = &self.start {
            c.start = match s.as_str() {
                "perigee" => Start::Perigee,
                "apogee" => Start::Apogee,
                other => {
                    return Err(input(format!(
                        "start: unknown '{other}' (allowed: perigee, apogee)"
                    )))
                }
            };
        }
        if let Some(t) = &self.theta {
            let v = angle_deg(t).map_err(|e| input(format!("theta: {e}")))?;
            c.theta0_rad = v.to_radians();
        }
        c.duration_s = quantity("duration", &self.duration, Dim::Duration)?;
        if let Some(v) = quantity("linear-density", &self.linear_density, Dim::LinearDensity)? {
            c.linear_density_kg_m = v;
        }
        if let Some(v) = quantity("bead-spacing", &self.bead_spacing, Dim::Length)? {
            c.bead_spacing_m = v;
        }
        if let Some(v) = quantity("thrust-a", &self.thrust_a, Dim::Force)? {
            c.thrust_a_n = v;
        }
        if let Some(v) = quantity("thrust-b", &self.thrust_b, Dim::Force)? {
            c.thrust_b_n = v;
        }
        c.escape_radius_m = quantity("escape-radius", &self.escape_radius, Dim::Length)?;
        if let Some(v) = number("rtol", &self.rtol)? {
            c.rtol = v;
        }
        if let Some(v) = number("samples", &self.samples)? {
            if !(2.0..=1e7).contains(&v) || v.fract() != 0.0 {
                return Err(input("samples: must be an integer in [2, 10^7]"));
            }
            c.samples = v as usize;
        }
        Ok(c)
    }

    /// The validated cases, one per model (`both`: massless then bead), and the tether's
    /// cross-section when a material is given.
    pub fn cases(&self) -> Result<(Vec<Case>, Option<Section>), crate::InputError> {
        use crate::error::input;
        let mut base = self.case()?;
        let material = match self.material.as_deref() {
            None => None,
            Some(n) => Some(crate::fields::material(n)?),
        };
        let area = crate::fields::quantity("area", &self.area, crate::units::Dim::Area)?;
        let (section, lambda) = resolve_section(
            material.as_ref(),
            area,
            base.linear_density_kg_m,
            self.linear_density.is_some(),
        )
        .map_err(|e| input(e.0))?;
        base.linear_density_kg_m = lambda;
        let kinds = match self.model.as_deref().unwrap_or("massless") {
            "massless" => vec![ModelKind::Massless],
            "bead" => vec![ModelKind::Bead],
            "both" => vec![ModelKind::Massless, ModelKind::Bead],
            other => {
                return Err(input(format!(
                    "model: unknown '{other}' (allowed: massless, bead, both)"
                )))
            }
        };
        let cases: Vec<Case> = kinds
            .iter()
            .map(|&model| Case {
                model,
                ..base.clone()
            })
            .collect();
        for c in &cases {
            c.validate().map_err(|e| input(e.0))?;
        }
        Ok((cases, section))
    }
}
