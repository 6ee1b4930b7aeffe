//! One long-tether case: its inputs (SI, validated), the tether cross-section, and the case as
//! the user gives it ([`CaseInput`]).

use serde::{Deserialize, Serialize};
use tetherdyn_models::body::Body;
use tetherdyn_models::long::{Bead, BeadParams, ConstantRate, LongError, Massless, N};
use tetherdyn_models::material::Material;

use super::*;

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

pub(super) fn need(ok: bool, msg: impl FnOnce() -> String) -> Result<(), CaseError> {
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
        self.validate_sizes()?;
        self.validate_span()?;
        self.validate_thrusts_and_numerics()?;
        if self.model == ModelKind::Bead {
            self.validate_bead()?;
        }
        Ok(())
    }

    /// The body, the masses, the speed, the lengths, the orbit and the angle.
    fn validate_sizes(&self) -> Result<(), CaseError> {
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
        Ok(())
    }

    /// The duration, the initial length against the altitude and the escape radius.
    fn validate_span(&self) -> Result<(), CaseError> {
        let fin = |v: f64| v.is_finite();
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
        Ok(())
    }

    /// The thrusters (their force and the acceleration they give), the run's length in orbits,
    /// the samples and the tolerance.
    fn validate_thrusts_and_numerics(&self) -> Result<(), CaseError> {
        let fin = |v: f64| v.is_finite();
        let r0 = self.initial_radius_m();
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
        Ok(())
    }

    /// The bead model's linear density and spacing, and its model built once.
    fn validate_bead(&self) -> Result<(), CaseError> {
        let fin = |v: f64| v.is_finite();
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
        Ok(())
    }

    pub(super) fn scales(&self) -> Scales {
        let r0 = self.initial_radius_m();
        let n0 = (self.body.gm_m3_s2 / (r0 * r0 * r0)).sqrt();
        Scales {
            length_m: r0,
            time_s: 1.0 / n0,
            mass_kg: self.mass_kg,
        }
    }

    pub(super) fn law(&self, sc: &Scales) -> ConstantRate {
        ConstantRate {
            initial_length: self.initial_length_m / sc.length_m,
            rate: self.speed_m_s / sc.speed_m_s(),
            final_length: self.final_length_m / sc.length_m,
        }
    }

    pub(super) fn build_massless(&self, sc: &Scales) -> Result<Massless, CaseError> {
        let mut m = Massless::new(1.0, 1.0, self.mass_ratio, self.law(sc))?;
        m.thrust_a = self.thrust_a_n / sc.force_n();
        m.thrust_b = self.thrust_b_n / sc.force_n();
        m.validate()?;
        Ok(m)
    }

    pub(super) fn build_bead(&self, sc: &Scales) -> Result<Bead, CaseError> {
        let lambda = self.linear_density_kg_m * sc.length_m / sc.mass_kg;
        Bead::new(
            BeadParams {
                thrust_a: self.thrust_a_n / sc.force_n(),
                thrust_b: self.thrust_b_n / sc.force_n(),
                ..BeadParams::new(
                    1.0,
                    1.0,
                    self.mass_ratio,
                    lambda,
                    self.bead_spacing_m / sc.length_m,
                )
            },
            self.law(sc),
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
    pub(super) fn initial_state(&self) -> [f64; N] {
        let e = self.eccentricity;
        let (nu0, v2) = match self.start {
            Start::Perigee => (0.0, 1.0 + e),
            Start::Apogee => (std::f64::consts::PI, 1.0 - e),
        };
        [1.0, nu0, self.theta0_rad, 0.0, v2.sqrt(), 0.0]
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

/// A long-tether case as the user gives it (the CLI's flags and case files, the Python keywords):
/// every field optional, quantities as text with a unit or a bare SI number; defaults are
/// [`Case::default`]'s. [`CaseInput::cases`] validates it into one [`Case`] per model.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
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
        use crate::fields::{number, quantity};
        use crate::units::{angle_deg, Dim};
        let mut c = Case::default();
        if let Some(b) = &self.body {
            c.body = Body::by_name(b).ok_or_else(|| {
                crate::InputError::field(
                    "body",
                    format!("unknown '{b}' (allowed: {})", Body::NAMES.join(", ")),
                )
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
                    return Err(crate::fields::choices::unknown(
                        "start",
                        other,
                        crate::fields::choices::START,
                    ))
                }
            };
        }
        if let Some(t) = &self.theta {
            let v = angle_deg(t).map_err(|e| crate::InputError::field("theta", e.to_string()))?;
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
                return Err(crate::InputError::field(
                    "samples",
                    "must be an integer in [2, 10^7]",
                ));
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
                return Err(crate::fields::choices::unknown(
                    "model",
                    other,
                    crate::fields::choices::LONG_MODEL,
                ))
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

/// The keys of a case file (as the flags spell them, kebab-case; unknown ones refused): TOML
/// quantities are a string with a unit or a bare number (SI).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct CaseKeys {
    #[serde(default, deserialize_with = "de_quantity")]
    mass: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    mass_ratio: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    speed: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    initial_length: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    final_length: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    altitude: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    eccentricity: Option<String>,
    start: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    theta: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    duration: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    linear_density: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    bead_spacing: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    thrust_a: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    thrust_b: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    escape_radius: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    rtol: Option<String>,
    #[serde(default, deserialize_with = "de_quantity")]
    samples: Option<String>,
}

/// A TOML value that is a quantity: a string with a unit or a bare number (SI).
fn de_quantity<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Q {
        S(String),
        F(f64),
        I(i64),
    }
    Ok(Option::<Q>::deserialize(d)?.map(|q| match q {
        Q::S(s) => s,
        Q::F(f) => f.to_string(),
        Q::I(i) => i.to_string(),
    }))
}

/// The body keys of the first format, still read with a deprecation note.
const OLD_BODY_KEYS: [&str; 3] = ["gm_m3_s2", "radius_m", "rotation_period_s"];

/// A body table (case file `[body]`, elevator `--body-file`): kebab-case keys, unknown ones refused.
#[derive(Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
struct BodyTable {
    name: Option<String>,
    gm_m3_s2: f64,
    radius_m: f64,
    rotation_period_s: f64,
}

/// The keys of a body table, for error messages.
pub const BODY_KEYS: &str = "name, gm-m3-s2, radius-m, rotation-period-s";

/// Reads a body table (`name` defaults to `default_name`, required when `None`); the deprecated
/// snake_case keys (`gm_m3_s2`, ...) are renamed and recorded in `renamed`. Errors are the bare
/// message after `prefix`, on one line.
pub fn body_table(
    mut table: toml::Table,
    default_name: Option<&str>,
    prefix: &str,
    renamed: &mut Vec<(String, String)>,
) -> Result<Body, crate::InputError> {
    use crate::error::input;
    crate::mission::kebab_keys(&mut table, &OLD_BODY_KEYS, prefix, renamed)?;
    let b: BodyTable = toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| input(format!("{prefix}{}", one_line(&e.message()))))?;
    let name = match (b.name, default_name) {
        (Some(n), _) => n,
        (None, Some(d)) => d.to_string(),
        (None, None) => return Err(input(format!("{prefix}missing field `name`"))),
    };
    Ok(Body {
        name,
        gm_m3_s2: b.gm_m3_s2,
        radius_m: b.radius_m,
        rotation_period_s: b.rotation_period_s,
    })
}

/// Reads a body file (`elevator --body-file`: a body table, `name` optional, default `custom`;
/// `field` names it in messages) and the deprecation note of old-style keys, if any.
pub fn read_body_file(
    path: &std::path::Path,
    field: &str,
) -> Result<(Body, Option<String>), crate::InputError> {
    use crate::error::input;
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("{field}: cannot read {}: {e}", path.display())))?;
    let prefix = format!("{field}: {}: ", path.display());
    let table: toml::Table = toml::from_str(&text).map_err(|e| {
        input(format!(
            "{prefix}needs {BODY_KEYS} (SI numbers, name optional): {}",
            e.message().replace('\n', " ")
        ))
    })?;
    let mut renamed = Vec::new();
    let b = body_table(table, Some("custom"), &prefix, &mut renamed)?;
    Ok((b, crate::mission::deprecation_note(field, path, &renamed)))
}

fn one_line(e: &impl std::fmt::Display) -> String {
    e.to_string().split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A case file read ([`CaseFile::read`]): its case keys, the whole table (for other keys such as
/// a study's lists) and the deprecation note of old-style body keys (to show once the run goes on).
#[derive(Debug, Clone)]
pub struct CaseFile {
    /// The file's case: the flag-named keys, its body (a name or a `[body]` table) as
    /// [`CaseInput::custom_body`]; `body`, `model`, `material` and `area` are `None`.
    pub input: CaseInput,
    /// The whole table.
    pub table: toml::Table,
    /// The deprecation note of old-style body keys, if any.
    pub note: Option<String>,
}

impl CaseFile {
    /// Reads the TOML case file `path` (format: docs of `tetherdyn long`): the flag-named keys
    /// (unknown ones refused, except `extra_keys`, which the caller reads from
    /// [`CaseFile::table`]) and the body (a name or a table of [`Body`] data).
    pub fn read(path: &std::path::Path, extra_keys: &[&str]) -> Result<Self, crate::InputError> {
        use crate::error::input;
        let text = std::fs::read_to_string(path)
            .map_err(|e| input(format!("case: cannot read {}: {e}", path.display())))?;
        let table: toml::Table = toml::from_str(&text)
            .map_err(|e| input(format!("case: {}: {}", path.display(), one_line(&e))))?;
        let mut flags = table.clone();
        flags.remove("body");
        for k in extra_keys {
            flags.remove(*k);
        }
        let k: CaseKeys = toml::Value::Table(flags)
            .try_into()
            .map_err(|e| input(format!("case: {}: {}", path.display(), one_line(&e))))?;
        let mut renamed = Vec::new();
        let body = match table.get("body") {
            None => None,
            Some(toml::Value::String(n)) => Some(crate::fields::body(n)?),
            Some(toml::Value::Table(t)) => Some(body_table(
                t.clone(),
                None,
                &format!("body: {}: [body] ", path.display()),
                &mut renamed,
            )?),
            Some(_) => return Err(input(format!("body: must be a name or a table ({BODY_KEYS})"))),
        };
        let input = CaseInput {
            mass: k.mass,
            mass_ratio: k.mass_ratio,
            speed: k.speed,
            initial_length: k.initial_length,
            final_length: k.final_length,
            altitude: k.altitude,
            eccentricity: k.eccentricity,
            start: k.start,
            theta: k.theta,
            duration: k.duration,
            linear_density: k.linear_density,
            bead_spacing: k.bead_spacing,
            thrust_a: k.thrust_a,
            thrust_b: k.thrust_b,
            escape_radius: k.escape_radius,
            body: None,
            custom_body: body,
            rtol: k.rtol,
            samples: k.samples,
            model: None,
            material: None,
            area: None,
        };
        Ok(CaseFile {
            input,
            table,
            note: crate::mission::deprecation_note("case", path, &renamed),
        })
    }

    /// Reads the case file of `tetherdyn long`: [`CaseFile::read`] with its `model`, `material`
    /// and `area` keys in [`CaseFile::input`].
    pub fn read_long(path: &std::path::Path) -> Result<Self, crate::InputError> {
        use crate::error::input;
        let mut f = Self::read(path, &["model", "material", "area"])?;
        let t = &f.table;
        f.input.model = match t.get("model") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.clone()),
            Some(_) => return Err(input("model: must be a string (massless, bead, both)")),
        };
        f.input.material = match t.get("material") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.clone()),
            Some(_) => {
                return Err(input(format!(
                    "material: must be a string ({})",
                    Material::NAMES.join(", ")
                )))
            }
        };
        f.input.area = match t.get("area") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.clone()),
            Some(toml::Value::Float(x)) => Some(x.to_string()),
            Some(toml::Value::Integer(i)) => Some(i.to_string()),
            Some(_) => return Err(input("area: must be a cross-section, e.g. \"0.5mm2\"")),
        };
        Ok(f)
    }
}

impl CaseInput {
    /// This case's fields over `file`'s: each field given here wins, the others come from `file`
    /// (flags over a case file).
    pub fn over(self, file: CaseInput) -> CaseInput {
        macro_rules! pick {
            ($($f:ident),*) => { CaseInput { $($f: self.$f.or(file.$f)),* } };
        }
        pick!(
            mass,
            mass_ratio,
            speed,
            initial_length,
            final_length,
            altitude,
            eccentricity,
            start,
            theta,
            duration,
            linear_density,
            bead_spacing,
            thrust_a,
            thrust_b,
            escape_radius,
            body,
            custom_body,
            rtol,
            samples,
            model,
            material,
            area
        )
    }

    /// The case of the case file `path` of `tetherdyn long` ([`CaseFile::read_long`]) and its
    /// deprecation note, if any.
    pub fn from_file(path: &std::path::Path) -> Result<(CaseInput, Option<String>), crate::InputError> {
        let f = CaseFile::read_long(path)?;
        Ok((f.input, f.note))
    }
}

#[cfg(test)]
mod file_tests {
    use super::*;

    fn write(name: &str, text: &str) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("tetherdyn-case-{}-{name}.toml", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn a_case_file_reads_quantities_bodies_and_the_long_keys() {
        let p = write(
            "good",
            "mass = \"10t\"\nspeed = 5\nmodel = \"bead\"\narea = 0.5\n[body]\nname = \"x\"\ngm-m3-s2 = 1e14\nradius-m = 6e6\nrotation-period-s = 86400.0\n",
        );
        let (c, note) = CaseInput::from_file(&p).unwrap();
        assert_eq!(c.mass.as_deref(), Some("10t"));
        assert_eq!(c.speed.as_deref(), Some("5"));
        assert_eq!(c.model.as_deref(), Some("bead"));
        assert_eq!(c.area.as_deref(), Some("0.5"));
        assert_eq!(c.custom_body.as_ref().map(|b| b.name.as_str()), Some("x"));
        assert!(note.is_none());
        let flags = CaseInput {
            mass: Some("1t".into()),
            ..CaseInput::default()
        };
        let both = flags.over(c);
        assert_eq!(both.mass.as_deref(), Some("1t"));
        assert_eq!(both.speed.as_deref(), Some("5"));
        std::fs::remove_file(p).ok();
    }

    #[test]
    fn a_bad_case_file_is_one_line_naming_the_key() {
        let p = write("bad", "mass = \"10t\"\nwat = 1\n");
        let e = CaseFile::read(&p, &[]).unwrap_err().to_string();
        assert!(
            e.starts_with("case: ") && e.contains("wat") && !e.contains('\n'),
            "{e}"
        );
        let p2 = write("badmodel", "model = 3\n");
        let e = CaseFile::read_long(&p2).unwrap_err().to_string();
        assert_eq!(e, "model: must be a string (massless, bead, both)");
        std::fs::remove_file(p).ok();
        std::fs::remove_file(p2).ok();
    }
}
