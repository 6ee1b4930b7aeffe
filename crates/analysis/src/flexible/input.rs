//! The flexible model's input and its validation.

use std::sync::Arc;

use tetherdyn_models::body::Body;
use tetherdyn_models::flexible::{env, Drag, ExitLaw, FlexParams};
use tetherdyn_models::material::ElasticMaterial;
use tetherdyn_models::short::TensionLaw;

use crate::error::{bail_input, InputError};

/// How the tether's axial stiffness EA is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Stiffness {
    /// EA directly, N.
    AxialStiffness {
        /// EA in N.
        ea_n: f64,
    },
    /// From a material's Young's modulus and [`FlexInput::tether_diameter_m`]: EA = E pi d^2 / 4.
    Material(ElasticMaterial),
}

/// The orbit at the start: A at perigee (ascending node on the x axis, argument of perigee 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Perigee altitude above the body's mean radius, m.
    pub perigee_altitude_m: f64,
    /// Eccentricity in [0, 0.9].
    pub eccentricity: f64,
    /// Inclination to the body's equator, degrees.
    pub inclination_deg: f64,
}

impl Orbit {
    /// A circular orbit at `altitude_m`.
    pub fn circular(altitude_m: f64, inclination_deg: f64) -> Self {
        Orbit {
            perigee_altitude_m: altitude_m,
            eccentricity: 0.0,
            inclination_deg,
        }
    }

    /// An ellipse from perigee and apogee altitudes above a body of radius `radius_m`.
    pub fn from_perigee_apogee(perigee_m: f64, apogee_m: f64, radius_m: f64, inclination_deg: f64) -> Self {
        let (rp, ra) = (radius_m + perigee_m, radius_m + apogee_m);
        Orbit {
            perigee_altitude_m: perigee_m,
            eccentricity: (ra - rp) / (ra + rp),
            inclination_deg,
        }
    }
}

/// Drag options (the tether's width is [`FlexInput::tether_diameter_m`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragInput {
    /// Drag coefficient of the tether on the normal wind.
    pub tether_cd: f64,
    /// A's drag area, m^2.
    pub area_a_m2: f64,
    /// A's drag coefficient.
    pub cd_a: f64,
    /// B's drag area, m^2.
    pub area_b_m2: f64,
    /// B's drag coefficient.
    pub cd_b: f64,
}

impl Default for DragInput {
    fn default() -> Self {
        DragInput {
            tether_cd: 2.2,
            area_a_m2: 1.0,
            cd_a: 2.2,
            area_b_m2: 0.25,
            cd_b: 2.2,
        }
    }
}

/// How a run starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// B leaves A at `speed_m_s` along the direction (theta, phi) in the orbital frame, from
    /// `initial_length_m` away, and the deployer pays out.
    Deploying {
        /// Initial separation speed, m/s.
        speed_m_s: f64,
        /// In-plane angle of A->B from the local vertical (+x radial out, +y along track), deg.
        theta_deg: f64,
        /// Out-of-plane angle of A->B, deg.
        phi_deg: f64,
        /// Initial distance A-B (the exit segment's first rest length), m.
        initial_length_m: f64,
    },
    /// The full length hangs on the local vertical (below A if cos theta < 0, else above) in
    /// static equilibrium, then is tilted to (theta, phi) about A and stretched by `stretch`
    /// (relative), and runs for `duration_s`.
    Deployed {
        /// In-plane angle of A->B from the local vertical, deg (180 = B straight below A).
        theta_deg: f64,
        /// Out-of-plane angle, deg.
        phi_deg: f64,
        /// Extra relative stretch of every segment (0 = equilibrium).
        stretch: f64,
        /// Run length, s.
        duration_s: f64,
    },
}

/// The integrator of a flexible run (docs/flexible.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FlexIntegrator {
    /// Automatic: the implicit method while its steps are longer than a quarter of the explicit
    /// method's stability limit, the explicit one while they are not (a snap or slack waves
    /// resolved at the segment crossing time, where DOP853's order 8 wins); the default.
    #[default]
    Auto,
    /// Linearly implicit Rosenbrock-W (ROS34PW2, order 3) with the elastic segments' Jacobian
    /// solved in O(N): the step is set by accuracy, not by the axial wave crossing a segment, so
    /// the cost grows about linearly in N while the motion is smooth.
    Implicit,
    /// Explicit adaptive DOP853 (order 8): the step is limited to about s/c (the axial wave's
    /// crossing time of a segment), so the cost grows like N^2; the most accurate per step, kept
    /// for the closed-form and conservation tests at tight tolerances.
    Explicit,
}

impl FlexIntegrator {
    /// Short name (`auto`, `implicit`, `explicit`).
    pub fn name(self) -> &'static str {
        match self {
            FlexIntegrator::Auto => "auto",
            FlexIntegrator::Implicit => "implicit",
            FlexIntegrator::Explicit => "explicit",
        }
    }

    /// Parses [`FlexIntegrator::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "auto" => Some(FlexIntegrator::Auto),
            "implicit" => Some(FlexIntegrator::Implicit),
            "explicit" => Some(FlexIntegrator::Explicit),
            _ => None,
        }
    }
}

/// Most node positions (samples x bodies) a run keeps, about 1 GB of snapshots.
pub const MAX_SNAPSHOT_ROWS: f64 = 2e7;

/// Input of a flexible-tether run (SI units).
#[derive(Debug, Clone)]
pub struct FlexInput {
    /// Central body.
    pub body: Body,
    /// Mass of A at the start including all the undeployed tether, kg.
    pub mass_a_kg: f64,
    /// Mass of the end body B, kg.
    pub mass_b_kg: f64,
    /// Tether linear density, kg/m (0 = massless tether).
    pub density_kg_m: f64,
    /// Full tether length Lf, m.
    pub length_m: f64,
    /// Axial stiffness.
    pub stiffness: Stiffness,
    /// Tether diameter (drag width; and EA with [`Stiffness::Material`]), m.
    pub tether_diameter_m: f64,
    /// Damping ratio of a segment's axial mode.
    pub damping_ratio: f64,
    /// Segments N of the full tether.
    pub segments: usize,
    /// Orbit at the start.
    pub orbit: Orbit,
    /// Aerodynamic drag (None = vacuum).
    pub drag: Option<DragInput>,
    /// Include the body's J2.
    pub j2: bool,
    /// Deployer law at the exit.
    pub law: ExitLaw,
    /// Effective mass J / R^2 of the deployer's spool, kg (0 = no spool inertia).
    pub spool_mass_kg: f64,
    /// How the run starts.
    pub start: Start,
    /// Deploying: time limit, s.
    pub max_duration_s: f64,
    /// Deploying: how long to keep running after the full length is out (the snap and after), s.
    pub post_deploy_s: f64,
    /// Deploying: the deployment counts as stopped once no tether has paid out for this long, s.
    pub stop_hold_s: f64,
    /// Interval between samples, s.
    pub sample_interval_s: f64,
    /// A node snapshot every this many samples (0 = only the last state).
    pub snapshot_every: usize,
    /// Integrator relative tolerance.
    pub rtol: f64,
    /// Integrator absolute tolerance (m and m/s).
    pub atol: f64,
    /// Most integrator steps.
    pub max_steps: usize,
    /// The integrator (automatic choice by default, docs/flexible.md §6).
    pub integrator: FlexIntegrator,
}

/// Checks `lo < v <= hi` (`lo_open`) or `lo <= v <= hi`; the error names `field` and `unit`.
fn range(field: &str, v: f64, lo: f64, hi: f64, lo_open: bool, unit: &str) -> Result<(), InputError> {
    let ok = v.is_finite() && (if lo_open { v > lo } else { v >= lo }) && v <= hi;
    if !ok {
        let b = if lo_open { "(" } else { "[" };
        bail_input!("{field}: must be in {b}{lo}, {hi}]{unit}, got {v}{unit}");
    }
    Ok(())
}

impl FlexInput {
    /// A SEDS-class case: 20 km of 0.33 kg/km Spectra-class 0.75 mm line, 25 kg end body,
    /// 1000 kg deployer, 350 km circular orbit at 28.5 deg, downward at 2 m/s, T = 0.01 N +
    /// 0.001 v^2 (illustrative, not the flight's law), 10 segments, no drag, no J2.
    pub fn seds_class() -> Self {
        FlexInput {
            body: Body::earth(),
            mass_a_kg: 1000.0,
            mass_b_kg: 25.0,
            density_kg_m: 0.33e-3,
            length_m: 20_000.0,
            stiffness: Stiffness::Material(ElasticMaterial::spectra()),
            tether_diameter_m: 0.75e-3,
            damping_ratio: 0.1,
            segments: 10,
            orbit: Orbit::circular(350e3, 28.5),
            drag: None,
            j2: false,
            law: ExitLaw::Quadratic {
                tension_n: 0.01,
                k_n_s2_m2: 0.001,
            },
            spool_mass_kg: 0.0,
            start: Start::Deploying {
                speed_m_s: 2.0,
                theta_deg: 180.0,
                phi_deg: 0.0,
                initial_length_m: 1.0,
            },
            max_duration_s: 4.0 * 3600.0,
            post_deploy_s: 300.0,
            stop_hold_s: 300.0,
            sample_interval_s: 10.0,
            snapshot_every: 0,
            rtol: 1e-9,
            atol: 1e-6,
            max_steps: 50_000_000,
            integrator: FlexIntegrator::Auto,
        }
    }

    /// EA in N from the stiffness choice.
    pub fn ea_n(&self) -> f64 {
        match &self.stiffness {
            Stiffness::AxialStiffness { ea_n } => *ea_n,
            Stiffness::Material(m) => m.axial_stiffness_n(self.tether_diameter_m),
        }
    }

    /// Checks every field; the error names the field, the allowed range and the value.
    pub fn validate(&self) -> Result<(), InputError> {
        self.validate_body()?;
        self.validate_tether()?;
        self.validate_orbit()?;
        self.validate_law_and_start()?;
        self.validate_sampling()
    }

    /// The central body: GM, radius and rotation period.
    fn validate_body(&self) -> Result<(), InputError> {
        let b = &self.body;
        if !(b.gm_m3_s2.is_finite() && b.gm_m3_s2 > 0.0 && b.radius_m.is_finite() && b.radius_m > 0.0) {
            bail_input!(
                "body: must have GM > 0 and radius > 0, got GM {} and radius {}",
                b.gm_m3_s2,
                b.radius_m
            );
        }
        if !b.rotation_period_s.is_finite() || b.rotation_period_s == 0.0 {
            bail_input!(
                "body: must have a finite non-zero rotation period, got {} s",
                b.rotation_period_s
            );
        }
        Ok(())
    }

    /// The end masses, the tether (density, length, diameter, stiffness, damping) and its segments.
    fn validate_tether(&self) -> Result<(), InputError> {
        range("mass-a", self.mass_a_kg, 0.0, 1e12, true, " kg")?;
        range("mass-b", self.mass_b_kg, 0.0, 1e12, true, " kg")?;
        range("density", self.density_kg_m, 0.0, 1e3, false, " kg/m")?;
        range("length", self.length_m, 0.0, 1e8, true, " m")?;
        let tether = self.density_kg_m * self.length_m;
        if self.mass_a_kg <= tether * (1.0 + 1e-12) + 1e-9 {
            bail_input!(
                "mass-a: must exceed the tether's mass {tether} kg (A holds the undeployed tether), got {} kg",
                self.mass_a_kg
            );
        }
        range("tether-diameter", self.tether_diameter_m, 0.0, 1.0, false, " m")?;
        match &self.stiffness {
            Stiffness::AxialStiffness { ea_n } => range("ea", *ea_n, 0.0, 1e12, true, " N")?,
            Stiffness::Material(m) => {
                range(
                    "material",
                    m.youngs_modulus_pa,
                    0.0,
                    1e13,
                    true,
                    " Pa (Young's modulus)",
                )?;
                range(
                    "tether-diameter",
                    self.tether_diameter_m,
                    0.0,
                    1.0,
                    true,
                    " m (with a material)",
                )?;
            }
        }
        range("ea", self.ea_n(), 0.0, 1e12, true, " N")?;
        range("damping-ratio", self.damping_ratio, 0.0, 10.0, false, "")?;
        if self.segments == 0 || self.segments > 2000 {
            bail_input!("segments: must be in [1, 2000], got {}", self.segments);
        }
        Ok(())
    }

    /// The orbit, the drag and J2.
    fn validate_orbit(&self) -> Result<(), InputError> {
        let b = &self.body;
        let o = &self.orbit;
        range("perigee-altitude", o.perigee_altitude_m, 0.0, 1e10, false, " m")?;
        range("eccentricity", o.eccentricity, 0.0, 0.9, false, "")?;
        range("inclination", o.inclination_deg, -180.0, 180.0, false, " deg")?;
        if let Some(d) = &self.drag {
            if o.perigee_altitude_m < 100e3 {
                bail_input!(
                    "perigee-altitude: must be >= 100000 m with drag (the atmosphere table starts at 100 km), got {} m",
                    o.perigee_altitude_m
                );
            }
            range("tether-cd", d.tether_cd, 0.0, 10.0, false, "")?;
            range("area-a", d.area_a_m2, 0.0, 1e6, false, " m^2")?;
            range("cd-a", d.cd_a, 0.0, 10.0, false, "")?;
            range("area-b", d.area_b_m2, 0.0, 1e6, false, " m^2")?;
            range("cd-b", d.cd_b, 0.0, 10.0, false, "")?;
            if d.tether_cd > 0.0 && self.tether_diameter_m <= 0.0 {
                bail_input!(
                    "tether-diameter: must be > 0 m with tether drag, got {} m",
                    self.tether_diameter_m
                );
            }
        }
        if self.j2 && env::j2_of_body(&b.name).is_none() {
            bail_input!(
                "j2: must be off for body '{}' (no J2 known for it), got on",
                b.name
            );
        }
        Ok(())
    }

    /// The exit law, the spool and the start.
    fn validate_law_and_start(&self) -> Result<(), InputError> {
        match &self.law {
            ExitLaw::Constant { tension_n } => range("tension", *tension_n, 0.0, 1e9, false, " N")?,
            ExitLaw::Quadratic { tension_n, k_n_s2_m2 } => {
                range("tension", *tension_n, 0.0, 1e9, false, " N")?;
                range("friction-k", *k_n_s2_m2, 0.0, 1e9, false, " N s^2/m^2")?;
            }
            ExitLaw::Custom(_) | ExitLaw::Timed(_) => {}
        }
        range("spool-mass", self.spool_mass_kg, 0.0, 1e9, false, " kg")?;
        let seg = self.length_m / self.segments as f64;
        match self.start {
            Start::Deploying {
                speed_m_s,
                theta_deg,
                phi_deg,
                initial_length_m,
            } => {
                range("speed", speed_m_s, 0.0, 1e3, true, " m/s")?;
                range("theta", theta_deg, -360.0, 360.0, false, " deg")?;
                range("phi", phi_deg, -90.0, 90.0, false, " deg")?;
                range(
                    "initial-length",
                    initial_length_m,
                    0.0,
                    0.5 * seg,
                    true,
                    " m (half a segment)",
                )?;
                range("max-duration", self.max_duration_s, 0.0, 1e9, true, " s")?;
                range("post-deploy", self.post_deploy_s, 0.0, 1e9, false, " s")?;
                range("stop-hold", self.stop_hold_s, 0.0, 1e9, true, " s")?;
            }
            Start::Deployed {
                theta_deg,
                phi_deg,
                stretch,
                duration_s,
            } => {
                range("theta", theta_deg, -360.0, 360.0, false, " deg")?;
                range("phi", phi_deg, -90.0, 90.0, false, " deg")?;
                range("stretch", stretch, -0.5, 1.0, true, "")?;
                range("duration", duration_s, 0.0, 1e9, true, " s")?;
            }
        }
        Ok(())
    }

    /// The sampling (bounded number of node positions kept) and the integrator's settings.
    fn validate_sampling(&self) -> Result<(), InputError> {
        range("sample-interval", self.sample_interval_s, 0.0, 1e9, true, " s")?;
        // The node positions are kept at every sample: bound their number before any work.
        let span_s = match self.start {
            Start::Deploying { .. } => self.max_duration_s + self.post_deploy_s,
            Start::Deployed { duration_s, .. } => duration_s,
        };
        let rows = (span_s / self.sample_interval_s + 1.0) * (self.segments as f64 + 2.0);
        if rows > MAX_SNAPSHOT_ROWS {
            bail_input!(
                "sample-interval: must be at least {} s for this run ({} s with {} segments keeps at most {:e} node positions), got {} s",
                crate::numfmt::short(span_s * (self.segments as f64 + 2.0) / MAX_SNAPSHOT_ROWS),
                crate::numfmt::short(span_s),
                self.segments,
                MAX_SNAPSHOT_ROWS,
                crate::numfmt::short(self.sample_interval_s)
            );
        }
        range("rtol", self.rtol, 1e-15, 1e-2, false, "")?;
        range("atol", self.atol, 0.0, 1e3, true, "")?;
        if self.max_steps == 0 {
            bail_input!("max-steps: must be >= 1, got 0");
        }
        Ok(())
    }

    /// The model's parameters (assumes [`FlexInput::validate`] passed).
    pub(crate) fn params(&self) -> FlexParams {
        FlexParams {
            mu_m3_s2: self.body.gm_m3_s2,
            radius_m: self.body.radius_m,
            rotation_rate_rad_s: self.body.rotation_rate(),
            j2: if self.j2 {
                env::j2_of_body(&self.body.name)
            } else {
                None
            },
            drag: self.drag.map(|d| Drag {
                tether_diameter_m: self.tether_diameter_m,
                tether_cd: d.tether_cd,
                area_a_m2: d.area_a_m2,
                cd_a: d.cd_a,
                area_b_m2: d.area_b_m2,
                cd_b: d.cd_b,
            }),
            density_kg_m: self.density_kg_m,
            ea_n: self.ea_n(),
            damping_ratio: self.damping_ratio,
            segments: self.segments,
            full_length_m: self.length_m,
            law: self.law.clone(),
            spool_mass_kg: self.spool_mass_kg,
        }
    }
}

/// One of the short model's nondimensional [`TensionLaw`]s as an exit law in SI units:
/// T = mbar Lf Omega^2 T~(L / Lf, v / (Omega Lf)) (eq. 2.10), `mbar_kg` the short model's effective
/// mass m_a m_b / (m_a + m_b), `omega_rad_s` the orbital rate. A law that depends on time (the
/// reference law) becomes [`ExitLaw::Timed`] with t~ = Omega t.
pub fn law_from_short(law: TensionLaw, mbar_kg: f64, length_m: f64, omega_rad_s: f64) -> ExitLaw {
    let scale = mbar_kg * length_m * omega_rad_s * omega_rad_s;
    let vs = omega_rad_s * length_m;
    if law.reference(0.0).is_some() {
        return ExitLaw::Timed(Arc::new(move |t: f64, l: f64, v: f64| {
            scale * law.tension_at(omega_rad_s * t, l / length_m, v / vs)
        }));
    }
    ExitLaw::Custom(Arc::new(move |l: f64, v: f64| {
        scale * law.tension(l / length_m, v / vs)
    }))
}
