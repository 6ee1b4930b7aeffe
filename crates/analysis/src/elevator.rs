//! Space elevator sizing (dissertation chapter 3, docs/model.md §3): synchronous radius, the
//! characteristic length of a material, Pearson's constant-stress taper, and the tether and
//! counterweight masses for a given anchor tension.
//!
//! Model: a radial tether rotating rigidly with the body at rate omega, anchored on the equator at
//! radius R with tension T0, working stress sigma_w = sigma / sf everywhere (constant stress), ending
//! at a counterweight at the top radius r_t > r_s. The balance of an element is
//!
//! ```text
//!     sigma_w dA/dr = rho A (GM/r^2 - omega^2 r)                                  (force balance)
//!     A(r)/A(R) = exp[ (rho/sigma_w) (GM (1/R - 1/r) - omega^2 (r^2 - R^2)/2) ]     (docs/model.md §3)
//!     TR = A(r_s)/A(R) = exp[ (rho GM / (sigma_w R)) (1 + (R/r_s)^3/2 - 3R/(2 r_s)) ]  (eq. 3.1)
//! ```
//!
//! The dissertation writes eq. (3.1) as TR = exp(0.776 R / Lc) with Lc = sigma/(rho g), g = 9.8 m/s^2;
//! that is the same expression with GM/R^2 replaced by g. Here Lc uses g = 9.8 m/s^2 (as the
//! dissertation does), and the taper profile uses the body's GM and rotation rate exactly.

use tetherdyn_models::body::{Body, G_MANTRI_M_S2};
use tetherdyn_models::material::Material;

/// Largest top radius accepted, in synchronous radii. Pearson's balance radius is
/// sqrt(2 rs/R) rs (3.6 rs for Earth, 10 rs for the Moon), well inside; so is every body's Hill
/// sphere (Earth's is 36 rs), beyond which the one-body model means nothing.
pub const MAX_TOP_RADIUS_SYNCHRONOUS: f64 = 100.0;

/// Why a sizing cannot be computed; each names the offending input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ElevatorError {
    /// Strength must be a positive finite number.
    #[error("strength: must be positive and finite (got {0} Pa)")]
    NonPositiveStrength(f64),
    /// Density must be a positive finite number.
    #[error("density: must be positive and finite (got {0} kg/m^3)")]
    NonPositiveDensity(f64),
    /// The safety factor divides the strength; below 1 it would raise it.
    #[error("safety factor: must be at least 1 (got {0})")]
    SafetyFactorBelowOne(f64),
    /// GM, radius and rotation period must be positive and finite.
    #[error("body: {0}")]
    BadBody(String),
    /// The synchronous orbit lies inside the body: no elevator can stand.
    #[error("body: synchronous radius {rs_km:.1} km is not above the surface radius {radius_km:.1} km")]
    SynchronousInsideBody {
        /// Synchronous radius rs, in km.
        rs_km: f64,
        /// The body's surface (equatorial) radius R, in km.
        radius_km: f64,
    },
    /// The counterweight must sit beyond synchronous orbit to pull outward.
    #[error("top radius: must be above the synchronous radius {rs_km:.1} km (got {top_km:.1} km)")]
    TopRadiusBelowSynchronous {
        /// The top radius given, in km.
        top_km: f64,
        /// Synchronous radius rs, in km.
        rs_km: f64,
    },
    /// The top radius is capped at [`MAX_TOP_RADIUS_SYNCHRONOUS`] synchronous radii.
    #[error(
        "top radius: must be at most {max_synchronous} synchronous radii ({max_km:.0} km; far beyond any \
         body's Hill sphere, where this one-body model stops meaning anything), got {top_km:.1} km"
    )]
    TopRadiusTooHigh {
        /// The top radius given, in km.
        top_km: f64,
        /// The largest top radius accepted, in km.
        max_km: f64,
        /// The same limit in synchronous radii ([`MAX_TOP_RADIUS_SYNCHRONOUS`]).
        max_synchronous: f64,
    },
    /// Anchor tension or payload must be positive and finite.
    #[error("anchor: tension or payload must be positive and finite (got {0})")]
    NonPositiveAnchor(f64),
    /// The taper grows beyond the range of f64 (exp(709)).
    #[error(
        "taper: area ratio exp({ln_ratio:.0}) overflows; use a stronger material or a lower safety factor"
    )]
    Overflow {
        /// ln A(r)/A(R) of the ratio that overflows (ln TR when the tether mass overflows).
        ln_ratio: f64,
    },
}

/// What holds the tether down at the anchor.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Anchor {
    /// Anchor tension T0 in N.
    TensionN(f64),
    /// Payload mass in kg: the tether can hold this mass at rest at the anchor, so
    /// T0 = payload · g_eff with g_eff = GM/R^2 - omega^2 R (the equator's net gravity).
    PayloadKg(f64),
}

/// Inputs of one elevator sizing.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ElevatorInput {
    /// The central body (GM, equatorial radius, rotation period).
    pub body: Body,
    /// The tether material (strength sigma, density rho).
    pub material: Material,
    /// Divides the material strength: sigma_w = sigma / sf (>= 1).
    pub safety_factor: f64,
    /// Radius of the counterweight (tether top), m; must exceed the synchronous radius.
    pub top_radius_m: f64,
    /// What holds the tether down: the anchor tension T0 or a payload mass.
    pub anchor: Anchor,
}

/// One sizing's results; all SI, units in the names.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Sizing {
    /// Synchronous radius rs = (GM / omega^2)^(1/3), m (from the body's centre).
    pub synchronous_radius_m: f64,
    /// Radius of the counterweight (tether top) r_t, m (from the body's centre).
    pub top_radius_m: f64,
    /// sigma / sf, Pa.
    pub working_strength_pa: f64,
    /// Lc = sigma / (rho · 9.8 m/s^2) of the material (no safety factor, dissertation §3.3): also the
    /// free-standing height of a uniform column in 1 g.
    pub characteristic_length_m: f64,
    /// sigma_w / (rho · 9.8 m/s^2) = Lc / sf; TR = exp(0.776 R / this) for Earth.
    pub working_characteristic_length_m: f64,
    /// sigma / (rho GM/R^2): free-standing height of a uniform column under the body's gravity.
    pub free_standing_height_surface_gravity_m: f64,
    /// 1 + (R/rs)^3/2 - 3R/(2 rs) of eq. (3.1).
    pub taper_bracket: f64,
    /// ln A(rs)/A(R).
    pub ln_taper_ratio: f64,
    /// A(rs)/A(R), eq. (3.1).
    pub taper_ratio: f64,
    /// A(r_top)/A(R).
    pub top_area_ratio: f64,
    /// Anchor tension T0, N (given, or payload · g_eff).
    pub anchor_tension_n: f64,
    /// T0 / g_eff, kg.
    pub payload_mass_kg: f64,
    /// GM/R^2 - omega^2 R, m/s^2.
    pub effective_surface_gravity_m_s2: f64,
    /// A(R) = T0 / sigma_w, m^2.
    pub base_area_m2: f64,
    /// Tether mass from the surface to the top radius, kg.
    pub tether_mass_kg: f64,
    /// Tether mass from the surface to synchronous orbit, kg.
    pub tether_mass_to_synchronous_kg: f64,
    /// Point mass at the top radius that makes the net force on the system equal T0, kg.
    pub counterweight_mass_kg: f64,
    /// tether_mass / payload_mass.
    pub mass_ratio: f64,
    /// tether_mass_to_synchronous / payload_mass.
    pub mass_ratio_to_synchronous: f64,
    /// (tether_mass + counterweight_mass) / payload_mass.
    pub total_mass_ratio: f64,
}

/// One point of the taper profile.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ProfilePoint {
    /// Radius r from the body's centre, m.
    pub radius_m: f64,
    /// Altitude r - R above the surface, m.
    pub altitude_m: f64,
    /// A(r)/A(R).
    pub area_ratio: f64,
}

fn finite_pos(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// Checks GM, radius and period, and that synchronous orbit lies above the surface.
pub fn validate_body(body: &Body) -> Result<(), ElevatorError> {
    if !finite_pos(body.gm_m3_s2) {
        return Err(ElevatorError::BadBody(format!(
            "GM must be positive (got {} m^3/s^2)",
            body.gm_m3_s2
        )));
    }
    if !finite_pos(body.radius_m) {
        return Err(ElevatorError::BadBody(format!(
            "radius must be positive (got {} m)",
            body.radius_m
        )));
    }
    if !(body.rotation_period_s.is_finite() && body.rotation_period_s != 0.0) {
        return Err(ElevatorError::BadBody(format!(
            "rotation period must be non-zero and finite (got {} s)",
            body.rotation_period_s
        )));
    }
    let rs = body.synchronous_radius_m();
    if rs <= body.radius_m {
        return Err(ElevatorError::SynchronousInsideBody {
            rs_km: rs / 1e3,
            radius_km: body.radius_m / 1e3,
        });
    }
    Ok(())
}

/// Checks strength, density and safety factor; returns the working strength sigma / sf in Pa.
pub fn working_strength_pa(material: &Material, safety_factor: f64) -> Result<f64, ElevatorError> {
    if !finite_pos(material.strength_pa) {
        return Err(ElevatorError::NonPositiveStrength(material.strength_pa));
    }
    if !finite_pos(material.density_kg_m3) {
        return Err(ElevatorError::NonPositiveDensity(material.density_kg_m3));
    }
    if !(safety_factor.is_finite() && safety_factor >= 1.0) {
        return Err(ElevatorError::SafetyFactorBelowOne(safety_factor));
    }
    Ok(material.strength_pa / safety_factor)
}

/// Synchronous radius (GM/omega^2)^(1/3), m, after validating the body.
pub fn synchronous_radius_m(body: &Body) -> Result<f64, ElevatorError> {
    validate_body(body)?;
    Ok(body.synchronous_radius_m())
}

/// Characteristic length Lc = sigma_w / (rho g) with the dissertation's g = 9.8 m/s^2 (§3.3), m.
/// It is also the height a uniform column can reach under its own weight in 1 g.
pub fn characteristic_length_m(material: &Material, safety_factor: f64) -> Result<f64, ElevatorError> {
    Ok(working_strength_pa(material, safety_factor)? / (material.density_kg_m3 * G_MANTRI_M_S2))
}

/// The bracket of eq. (3.1): 1 + (R/rs)^3/2 - 3R/(2 rs) (0.775 for Earth).
pub fn taper_bracket(radius_m: f64, synchronous_radius_m: f64) -> f64 {
    let x = radius_m / synchronous_radius_m;
    1.0 + 0.5 * x * x * x - 1.5 * x
}

/// ln A(r)/A(R) of the constant-stress tether (docs/model.md §3), for working strength
/// `sigma_w_pa` and density `rho_kg_m3`; no validation (see [`size`]).
pub fn ln_area_ratio(body: &Body, sigma_w_pa: f64, rho_kg_m3: f64, radius_m: f64) -> f64 {
    let w = body.rotation_rate();
    let big_r = body.radius_m;
    let potential =
        body.gm_m3_s2 * (1.0 / big_r - 1.0 / radius_m) - 0.5 * w * w * (radius_m * radius_m - big_r * big_r);
    rho_kg_m3 / sigma_w_pa * potential
}

/// Taper ratio A(rs)/A(R) at synchronous orbit, eq. (3.1), with the body's GM and rotation.
pub fn taper_ratio(body: &Body, material: &Material, safety_factor: f64) -> Result<f64, ElevatorError> {
    let sw = working_strength_pa(material, safety_factor)?;
    let rs = synchronous_radius_m(body)?;
    let ln = ln_area_ratio(body, sw, material.density_kg_m3, rs);
    checked_exp(ln)
}

fn checked_exp(ln: f64) -> Result<f64, ElevatorError> {
    let v = ln.exp();
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ElevatorError::Overflow { ln_ratio: ln })
    }
}

/// Pearson's balance radius, m: beyond synchronous orbit, where the constant-stress cross-section
/// returns to the anchor's, A(r) = A(R), for every material. Solving GM(1/R - 1/r) =
/// omega^2 (r^2 - R^2)/2 for r != R gives r = (R/2)(sqrt(1 + 8 rs^3/R^3) - 1) (150 159 km for
/// Earth: Pearson's 1975 tower height, 144 000 km in his constants).
pub fn balance_radius_m(body: &Body) -> Result<f64, ElevatorError> {
    let rs = synchronous_radius_m(body)?;
    let r = body.radius_m;
    Ok(0.5 * r * ((1.0 + 8.0 * (rs / r).powi(3)).sqrt() - 1.0))
}

/// A(r)/A(R) at `n` radii evenly spaced in altitude from the surface to `top_radius_m` (n >= 2).
pub fn taper_profile(
    body: &Body,
    material: &Material,
    safety_factor: f64,
    top_radius_m: f64,
    n: usize,
) -> Result<Vec<ProfilePoint>, ElevatorError> {
    let sw = working_strength_pa(material, safety_factor)?;
    validate_body(body)?;
    let rs = body.synchronous_radius_m();
    check_top_radius(top_radius_m, rs)?;
    let n = n.max(2);
    let r0 = body.radius_m;
    (0..n)
        .map(|i| {
            let r = r0 + (top_radius_m - r0) * i as f64 / (n - 1) as f64;
            let ratio = checked_exp(ln_area_ratio(body, sw, material.density_kg_m3, r))?;
            Ok(ProfilePoint {
                radius_m: r,
                altitude_m: r - r0,
                area_ratio: ratio,
            })
        })
        .collect()
}

/// The top radius must lie in (rs, [`MAX_TOP_RADIUS_SYNCHRONOUS`] rs].
pub fn check_top_radius(top_radius_m: f64, rs: f64) -> Result<(), ElevatorError> {
    if !(top_radius_m.is_finite() && top_radius_m > rs) {
        return Err(ElevatorError::TopRadiusBelowSynchronous {
            top_km: top_radius_m / 1e3,
            rs_km: rs / 1e3,
        });
    }
    if top_radius_m > MAX_TOP_RADIUS_SYNCHRONOUS * rs {
        return Err(ElevatorError::TopRadiusTooHigh {
            top_km: top_radius_m / 1e3,
            max_km: MAX_TOP_RADIUS_SYNCHRONOUS * rs / 1e3,
            max_synchronous: MAX_TOP_RADIUS_SYNCHRONOUS,
        });
    }
    Ok(())
}

/// Net gravity minus centrifugal acceleration at the equatorial surface, GM/R^2 - omega^2 R, m/s^2.
pub fn effective_surface_gravity_m_s2(body: &Body) -> f64 {
    let w = body.rotation_rate();
    body.gm_m3_s2 / (body.radius_m * body.radius_m) - w * w * body.radius_m
}

/// Sizes the elevator: taper, base area from the anchor tension, tether mass (quadrature of
/// rho A(r) dr), and the counterweight M = sigma_w A(r_t) / (omega^2 r_t - GM/r_t^2) that carries the
/// tension at the top, so that the net outward force on tether plus counterweight equals T0.
pub fn size(input: &ElevatorInput) -> Result<Sizing, ElevatorError> {
    let body = &input.body;
    let m = &input.material;
    let sw = working_strength_pa(m, input.safety_factor)?;
    validate_body(body)?;
    let rs = body.synchronous_radius_m();
    let rt = input.top_radius_m;
    check_top_radius(rt, rs)?;
    let g_eff = effective_surface_gravity_m_s2(body);
    let (t0, payload) = match input.anchor {
        Anchor::TensionN(t) if finite_pos(t) => (t, t / g_eff),
        Anchor::PayloadKg(p) if finite_pos(p) => (p * g_eff, p),
        Anchor::TensionN(x) | Anchor::PayloadKg(x) => return Err(ElevatorError::NonPositiveAnchor(x)),
    };
    let rho = m.density_kg_m3;
    let ln_tr = ln_area_ratio(body, sw, rho, rs);
    let tr = checked_exp(ln_tr)?;
    let ln_top = ln_area_ratio(body, sw, rho, rt);
    let top_ratio = checked_exp(ln_top)?;
    let a0 = t0 / sw;
    let lin = |r: f64| rho * a0 * ln_area_ratio(body, sw, rho, r).exp();
    // Convergence of both quadratures is checked by the tests over every body and material.
    let (tether_sync, _) = integrate(lin, body.radius_m, rs);
    let (tether_top, _) = integrate(lin, rs, rt);
    let tether = tether_sync + tether_top;
    if !tether.is_finite() {
        return Err(ElevatorError::Overflow { ln_ratio: ln_tr });
    }
    let w = body.rotation_rate();
    let counterweight = sw * a0 * top_ratio / (w * w * rt - body.gm_m3_s2 / (rt * rt));
    Ok(Sizing {
        synchronous_radius_m: rs,
        top_radius_m: rt,
        working_strength_pa: sw,
        characteristic_length_m: m.strength_pa / (rho * G_MANTRI_M_S2),
        working_characteristic_length_m: sw / (rho * G_MANTRI_M_S2),
        free_standing_height_surface_gravity_m: m.strength_pa / (rho * body.surface_gravity()),
        taper_bracket: taper_bracket(body.radius_m, rs),
        ln_taper_ratio: ln_tr,
        taper_ratio: tr,
        top_area_ratio: top_ratio,
        anchor_tension_n: t0,
        payload_mass_kg: payload,
        effective_surface_gravity_m_s2: g_eff,
        base_area_m2: a0,
        tether_mass_kg: tether,
        tether_mass_to_synchronous_kg: tether_sync,
        counterweight_mass_kg: counterweight,
        mass_ratio: tether / payload,
        mass_ratio_to_synchronous: tether_sync / payload,
        total_mass_ratio: (tether + counterweight) / payload,
    })
}

/// Net outward force on tether plus counterweight, N, by quadrature of the mass distribution:
/// integral of rho A(r) (omega^2 r - GM/r^2) dr + M (omega^2 r_t - GM/r_t^2). Equals the anchor
/// tension in equilibrium; an independent check of [`size`]'s closed-form counterweight.
pub fn net_outward_force_n(input: &ElevatorInput, sizing: &Sizing) -> f64 {
    let body = &input.body;
    let rho = input.material.density_kg_m3;
    let sw = sizing.working_strength_pa;
    let w2 = body.rotation_rate().powi(2);
    let gm = body.gm_m3_s2;
    let f =
        |r: f64| rho * sizing.base_area_m2 * ln_area_ratio(body, sw, rho, r).exp() * (w2 * r - gm / (r * r));
    let rs = sizing.synchronous_radius_m;
    let rt = sizing.top_radius_m;
    integrate(f, body.radius_m, rs).0
        + integrate(f, rs, rt).0
        + sizing.counterweight_mass_kg * (w2 * rt - gm / (rt * rt))
}

/// Composite 8-point Gauss-Legendre on `n` equal panels.
fn gauss_legendre(f: &impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let h = (b - a) / n as f64;
    let mut sum = 0.0;
    for i in 0..n {
        let c = a + (i as f64 + 0.5) * h;
        let mut s = 0.0;
        for k in 0..4 {
            s += W[k] * (f(c - 0.5 * h * X[k]) + f(c + 0.5 * h * X[k]));
        }
        sum += 0.5 * h * s;
    }
    sum
}

/// Integral of `f` over [a, b] (0 < a < b): the interval is split at a, 2a, 4a, ... (pieces of a
/// factor 2 in r, over which the integrand's scale of variation is a fixed fraction of r, however
/// far out b is), and on each piece the panels are doubled until two estimates agree to 1e-14
/// of the whole integral (estimated first on 64 panels per piece) or of the piece, whichever is
/// larger. Returns the integral and whether every piece converged.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, bool) {
    let mut edges = vec![a];
    while *edges.last().unwrap() * 2.0 < b {
        let next = edges.last().unwrap() * 2.0;
        edges.push(next);
    }
    edges.push(b);
    let pieces: Vec<(f64, f64)> = edges.windows(2).map(|w| (w[0], w[1])).collect();
    let coarse: Vec<f64> = pieces
        .iter()
        .map(|&(x0, x1)| gauss_legendre(&f, x0, x1, 64))
        .collect();
    let scale = coarse.iter().map(|v| v.abs()).sum::<f64>();
    let mut total = 0.0;
    let mut converged = true;
    for (&(x0, x1), &first) in pieces.iter().zip(&coarse) {
        let (mut n, mut prev) = (64, first);
        let mut done = false;
        while n < 1 << 16 {
            n *= 2;
            let next = gauss_legendre(&f, x0, x1, n);
            let tol = 1e-14 * next.abs().max(scale).max(f64::MIN_POSITIVE);
            let change = (next - prev).abs();
            prev = next;
            if change <= tol {
                done = true;
                break;
            }
        }
        converged &= done;
        total += prev;
    }
    (total, converged)
}

/// An elevator sizing as the user gives it (the CLI's flags, the Python keywords): every field
/// optional, quantities as text with a unit or a bare SI number. [`ElevatorRequest::resolve`]
/// validates it into an [`ElevatorInput`] with one-line errors naming the field.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ElevatorRequest {
    /// Body by name (earth, mantri2007, mars, moon) [default: earth].
    pub body: Option<String>,
    /// A body given in full (a body file), instead of `body`.
    pub custom_body: Option<Body>,
    /// Override of the body's gravitational parameter (m^3/s^2).
    pub gm: Option<String>,
    /// Override of the body's equatorial radius.
    pub radius: Option<String>,
    /// Override of the body's sidereal rotation period.
    pub rotation_period: Option<String>,
    /// Material by name [default: fullerene, unless `strength` and `density` give a custom one].
    pub material: Option<String>,
    /// Ultimate tensile strength (overrides the material's).
    pub strength: Option<String>,
    /// Density (overrides the material's).
    pub density: Option<String>,
    /// Safety factor (>= 1) [default: 1].
    pub safety_factor: Option<f64>,
    /// Radius of the tether top [default: the balance radius].
    pub top_radius: Option<String>,
    /// Payload mass the anchor tension holds at the surface [default: 1 t].
    pub payload: Option<String>,
    /// Anchor tension, instead of `payload`.
    pub anchor_tension: Option<String>,
}

/// A validated elevator request.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedElevator {
    /// The sizing input.
    pub input: ElevatorInput,
    /// Whether the top radius is the default balance radius.
    pub top_default: bool,
}

impl ElevatorRequest {
    /// Validates the request (body, material, safety factor, top radius, anchor).
    pub fn resolve(&self) -> Result<ResolvedElevator, crate::InputError> {
        use crate::error::input;
        use crate::mission::q;
        use crate::units::Dim;
        let mut body = match &self.custom_body {
            Some(b) => b.clone(),
            None => {
                let name = self.body.as_deref().unwrap_or("earth");
                crate::fields::body(name)?
            }
        };
        let mut custom = false;
        if let Some(t) = &self.gm {
            body.gm_m3_s2 = q("gm", t, Dim::GravitationalParameter)?;
            custom = true;
        }
        if let Some(t) = &self.radius {
            body.radius_m = q("radius", t, Dim::Length)?;
            custom = true;
        }
        if let Some(t) = &self.rotation_period {
            body.rotation_period_s = q("rotation-period", t, Dim::Duration)?;
            custom = true;
        }
        if custom && self.custom_body.is_none() {
            body.name = format!("{} (modified)", body.name);
        }
        if !(body.gm_m3_s2.is_finite() && body.gm_m3_s2 > 0.0) {
            return Err(crate::InputError::field(
                "gm",
                format!("must be positive (got {} m3/s2)", body.gm_m3_s2),
            ));
        }
        if !(body.radius_m.is_finite() && body.radius_m > 0.0) {
            return Err(crate::InputError::field(
                "radius",
                format!("must be positive (got {} m)", body.radius_m),
            ));
        }
        if !(body.rotation_period_s.is_finite() && body.rotation_period_s != 0.0) {
            return Err(crate::InputError::field(
                "rotation-period",
                format!("must be non-zero (got {} s)", body.rotation_period_s),
            ));
        }
        validate_body(&body).map_err(|e| input(e.to_string()))?;

        let m = self.material()?;

        let sf = self.safety_factor.unwrap_or(1.0);
        if !(sf.is_finite() && sf >= 1.0) {
            return Err(crate::InputError::field(
                "safety-factor",
                format!("must be at least 1 (got {sf})"),
            ));
        }
        let rs = body.synchronous_radius_m();
        let (top_radius_m, top_default) = match &self.top_radius {
            Some(t) => (q("top-radius", t, Dim::Length)?, false),
            None => (balance_radius_m(&body).map_err(|e| input(e.to_string()))?, true),
        };
        let top_max = MAX_TOP_RADIUS_SYNCHRONOUS * rs;
        if !(top_radius_m.is_finite() && top_radius_m > rs && top_radius_m <= top_max) {
            return Err(crate::InputError::field(
                "top-radius",
                format!(
                    "must be above the synchronous radius {:.1} km and at most {} synchronous radii \
                 ({:.0} km) (got {} km)",
                    rs / 1e3,
                    MAX_TOP_RADIUS_SYNCHRONOUS,
                    top_max / 1e3,
                    crate::numfmt::sig(top_radius_m / 1e3, 6)
                ),
            ));
        }
        let anchor = match (&self.payload, &self.anchor_tension) {
            (Some(_), Some(_)) => {
                return Err(crate::InputError::field(
                    "payload",
                    "give payload or anchor-tension, not both",
                ));
            }
            (_, Some(t)) => Anchor::TensionN(q("anchor-tension", t, Dim::Force)?),
            (Some(p), None) => Anchor::PayloadKg(q("payload", p, Dim::Mass)?),
            (None, None) => Anchor::PayloadKg(1000.0),
        };
        match anchor {
            Anchor::TensionN(x) if x <= 0.0 => {
                return Err(crate::InputError::field(
                    "anchor-tension",
                    format!("must be positive (got {x} N)"),
                ))
            }
            Anchor::PayloadKg(x) if x <= 0.0 => {
                return Err(crate::InputError::field(
                    "payload",
                    format!("must be positive (got {x} kg)"),
                ))
            }
            _ => {}
        }
        Ok(ResolvedElevator {
            input: ElevatorInput {
                body,
                material: m,
                safety_factor: sf,
                top_radius_m,
                anchor,
            },
            top_default,
        })
    }

    /// The material: by name, or custom from `strength` and `density` (each overriding the
    /// named material's, which is then "(modified)").
    fn material(&self) -> Result<Material, crate::InputError> {
        use crate::mission::q;
        use crate::units::Dim;
        let mut m = match &self.material {
            Some(n) => crate::fields::material(n)?,
            None => match (&self.strength, &self.density) {
                (Some(_), Some(_)) => Material::new("custom", f64::NAN, f64::NAN, "command line"),
                (Some(_), None) => {
                    return Err(crate::InputError::field(
                        "density",
                        "required with --strength (or give --material)",
                    ))
                }
                (None, Some(_)) => {
                    return Err(crate::InputError::field(
                        "strength",
                        "required with --density (or give --material)",
                    ))
                }
                (None, None) => Material::fullerene(),
            },
        };
        if let Some(t) = &self.strength {
            m.strength_pa = q("strength", t, Dim::Stress)?;
            if self.material.is_some() {
                m.name = format!("{} (modified)", m.name);
            }
        }
        if let Some(t) = &self.density {
            m.density_kg_m3 = q("density", t, Dim::Density)?;
            if self.material.is_some() && !m.name.ends_with("(modified)") {
                m.name = format!("{} (modified)", m.name);
            }
        }
        if !(m.strength_pa.is_finite() && m.strength_pa > 0.0) {
            return Err(crate::InputError::field(
                "strength",
                format!("must be positive (got {} Pa)", m.strength_pa),
            ));
        }
        if !(m.density_kg_m3.is_finite() && m.density_kg_m3 > 0.0) {
            return Err(crate::InputError::field(
                "density",
                format!("must be positive (got {} kg/m3)", m.density_kg_m3),
            ));
        }
        Ok(m)
    }
}

/// Most points of a taper profile (`points`).
pub const MAX_PROFILE_POINTS: usize = 100_000;

/// Refuses a taper profile of fewer than 2 or more than [`MAX_PROFILE_POINTS`] points.
pub fn check_points(points: usize) -> Result<(), crate::InputError> {
    if !(2..=MAX_PROFILE_POINTS).contains(&points) {
        return Err(crate::error::input(format!(
            "points: must be in [2, {MAX_PROFILE_POINTS}] (got {points})"
        )));
    }
    Ok(())
}

/// One row of taper_profile.csv.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ProfileRow {
    /// Altitude above the mean radius, km.
    pub altitude_km: f64,
    /// Radius from the body's centre, km.
    pub radius_km: f64,
    /// A(r)/A(R).
    pub area_ratio: f64,
    /// Cross-section, m^2.
    pub area_m2: f64,
    /// Tether linear density, kg/m.
    pub linear_density_kg_m: f64,
    /// Tension, N.
    pub tension_n: f64,
}

/// The rows of taper_profile.csv of `profile` for the sizing `s` of a tether of density
/// `density_kg_m3`.
pub fn profile_rows(profile: &[ProfilePoint], s: &Sizing, density_kg_m3: f64) -> Vec<ProfileRow> {
    profile
        .iter()
        .map(|p| ProfileRow {
            altitude_km: p.altitude_m / 1e3,
            radius_km: p.radius_m / 1e3,
            area_ratio: p.area_ratio,
            area_m2: p.area_ratio * s.base_area_m2,
            linear_density_kg_m: p.area_ratio * s.base_area_m2 * density_kg_m3,
            tension_n: p.area_ratio * s.anchor_tension_n,
        })
        .collect()
}

/// One row of the material comparison (material_comparison.csv, `--compare`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct CompareRow {
    /// The material's name.
    pub material: String,
    /// Ultimate tensile strength, GPa.
    pub strength_gpa: f64,
    /// Density, kg/m^3.
    pub density_kg_m3: f64,
    /// Characteristic length Lc (safety factor 1), km.
    pub characteristic_length_km: f64,
    /// Taper ratio at safety factor 1 (`None`: overflows).
    pub taper_ratio_sf1: Option<f64>,
    /// Taper ratio at safety factor 2 (`None`: overflows).
    pub taper_ratio_sf2: Option<f64>,
    /// At the run's safety factor.
    pub taper_ratio: Option<f64>,
    /// log10 of the taper ratio at the run's safety factor.
    pub log10_taper_ratio: f64,
    /// Tether mass / payload (`None`: no feasible sizing).
    pub mass_ratio: Option<f64>,
    /// (Tether + counterweight) / payload.
    pub total_mass_ratio: Option<f64>,
}

/// The comparison row of material `m` on the body, top radius and anchor of `input` at its
/// safety factor.
pub fn compare_row(input: &ElevatorInput, m: &Material) -> Result<CompareRow, crate::InputError> {
    let (body, sf) = (&input.body, input.safety_factor);
    let lc = characteristic_length_m(m, 1.0).map_err(|e| crate::error::input(e.to_string()))?;
    let sw = m.strength_pa / sf;
    let ln_tr = ln_area_ratio(body, sw, m.density_kg_m3, body.synchronous_radius_m());
    let sizing = size(&ElevatorInput {
        material: m.clone(),
        ..input.clone()
    })
    .ok();
    Ok(CompareRow {
        material: m.name.clone(),
        strength_gpa: m.strength_pa / 1e9,
        density_kg_m3: m.density_kg_m3,
        characteristic_length_km: lc / 1e3,
        taper_ratio_sf1: taper_ratio(body, m, 1.0).ok(),
        taper_ratio_sf2: taper_ratio(body, m, 2.0).ok(),
        taper_ratio: taper_ratio(body, m, sf).ok(),
        log10_taper_ratio: ln_tr / std::f64::consts::LN_10,
        mass_ratio: sizing.as_ref().map(|s| s.mass_ratio),
        total_mass_ratio: sizing.as_ref().map(|s| s.total_mass_ratio),
    })
}

/// The built-in materials, and `selected` after them when it is none of them.
pub fn compared_materials(selected: &Material) -> Vec<Material> {
    let mut mats = Material::builtin();
    if !mats.iter().any(|m| m == selected) {
        mats.push(selected.clone());
    }
    mats
}

/// The material comparison of `input`: one row per [`compared_materials`].
pub fn compare(input: &ElevatorInput) -> Result<Vec<CompareRow>, crate::InputError> {
    compared_materials(&input.material)
        .iter()
        .map(|m| compare_row(input, m))
        .collect()
}

/// Highest taper ratio of a built-in material drawn beside the selected one: steel's 1e49 would
/// flatten every other curve.
pub const MAX_DRAWN_TAPER_RATIO: f64 = 1e13;

/// One curve of the taper figure: its label and its points (altitude km, area ratio).
pub type TaperCurve = (String, Vec<(f64, f64)>);

/// The taper figure's curves (`n` points each): the selected material and the built-in ones
/// whose taper ratio stays at most [`MAX_DRAWN_TAPER_RATIO`]; with them, each built-in material
/// left out and why (one line each: `<name> not drawn in taper_profile.png: <why>`). The selected
/// material is always drawn, or an error.
pub fn taper_curves(
    body: &Body,
    selected: &Material,
    sf: f64,
    top_radius_m: f64,
    n: usize,
) -> Result<(Vec<TaperCurve>, Vec<String>), crate::InputError> {
    use crate::error::input;
    use crate::numfmt::sig;
    let mut curves = Vec::new();
    let mut left_out = Vec::new();
    for m in compared_materials(selected) {
        let is_selected = &m == selected;
        let tr = match taper_ratio(body, &m, sf) {
            Ok(tr) => tr,
            Err(_) if is_selected => return Err(input("taper: area ratio overflows; cannot plot")),
            Err(_) => {
                left_out.push(format!(
                    "{} not drawn in taper_profile.png: its area ratio overflows at safety factor {sf}, no feasible taper",
                    m.name
                ));
                continue;
            }
        };
        if tr > MAX_DRAWN_TAPER_RATIO && !is_selected {
            left_out.push(format!(
                "{} not drawn in taper_profile.png: its taper ratio {} is above {} and would flatten \
                 the other curves",
                m.name,
                sig(tr, 3),
                sig(MAX_DRAWN_TAPER_RATIO, 1)
            ));
            continue;
        }
        let prof = match taper_profile(body, &m, sf, top_radius_m, n) {
            Ok(p) => p,
            Err(e) if is_selected => return Err(input(e.to_string())),
            Err(e) => {
                left_out.push(format!("{} not drawn in taper_profile.png: {e}", m.name));
                continue;
            }
        };
        let pts: Vec<(f64, f64)> = prof.iter().map(|p| (p.altitude_m / 1e3, p.area_ratio)).collect();
        if !is_selected
            && pts
                .iter()
                .any(|p| !(p.0.is_finite() && p.1.is_finite() && p.1 > 0.0))
        {
            left_out.push(format!(
                "{} not drawn in taper_profile.png: its area ratio leaves the plotted range",
                m.name
            ));
            continue;
        }
        curves.push((format!("{} (TR {})", m.name, sig(tr, 3)), pts));
    }
    Ok((curves, left_out))
}

/// The elevator's summary as JSON (the CLI's `--json` object, without its `files`): the sizing
/// `s` of `input`, whether the top radius is Pearson's balance radius (`top_default`), the
/// taper ratios at safety factors 1 and 2 and, when given, the material comparison.
pub fn summary_json(
    input: &ElevatorInput,
    top_default: bool,
    s: &Sizing,
    compare: Option<&[CompareRow]>,
) -> Result<serde_json::Value, serde_json::Error> {
    let (body, material, sf) = (&input.body, &input.material, input.safety_factor);
    let tr1 = taper_ratio(body, material, 1.0).ok();
    let tr2 = taper_ratio(body, material, 2.0).ok();
    let mut v = serde_json::json!({
        "body": body,
        "material": material,
        "safety_factor": sf,
        "synchronous_radius_km": s.synchronous_radius_m / 1e3,
        "synchronous_altitude_km": (s.synchronous_radius_m - body.radius_m) / 1e3,
        "top_radius_km": s.top_radius_m / 1e3,
        "top_radius_is_balance_radius": top_default,
        "working_strength_pa": s.working_strength_pa,
        "characteristic_length_km": s.characteristic_length_m / 1e3,
        "working_characteristic_length_km": s.working_characteristic_length_m / 1e3,
        "free_standing_height_1g_km": s.characteristic_length_m / 1e3,
        "free_standing_height_surface_gravity_km": s.free_standing_height_surface_gravity_m / 1e3,
        "taper_bracket": s.taper_bracket,
        "taper_ratio": s.taper_ratio,
        "log10_taper_ratio": s.ln_taper_ratio / std::f64::consts::LN_10,
        "taper_ratio_sf1": tr1,
        "taper_ratio_sf2": tr2,
        "top_area_ratio": s.top_area_ratio,
        "anchor_tension_n": s.anchor_tension_n,
        "payload_mass_kg": s.payload_mass_kg,
        "effective_surface_gravity_m_s2": s.effective_surface_gravity_m_s2,
        "base_area_m2": s.base_area_m2,
        "tether_mass_kg": s.tether_mass_kg,
        "tether_mass_to_synchronous_kg": s.tether_mass_to_synchronous_kg,
        "counterweight_mass_kg": s.counterweight_mass_kg,
        "mass_ratio": s.mass_ratio,
        "mass_ratio_to_synchronous": s.mass_ratio_to_synchronous,
        "total_mass_ratio": s.total_mass_ratio,
    });
    if let Some(c) = compare {
        v["materials"] = serde_json::to_value(c)?;
    }
    Ok(v)
}

#[cfg(test)]
mod compare_tests {
    use super::*;

    #[test]
    fn the_comparison_lists_every_builtin_material_and_a_custom_one() {
        let custom = Material {
            name: "custom".into(),
            ..Material::by_name("kevlar").unwrap()
        };
        let body = Body::earth();
        let input = ElevatorInput {
            top_radius_m: balance_radius_m(&body).unwrap(),
            body,
            material: custom,
            safety_factor: 1.0,
            anchor: Anchor::TensionN(1e4),
        };
        let rows = compare(&input).unwrap();
        assert_eq!(rows.len(), Material::builtin().len() + 1);
        assert_eq!(rows.last().unwrap().material, "custom");
        let (curves, left_out) =
            taper_curves(&input.body, &input.material, 1.0, input.top_radius_m, 11).unwrap();
        assert!(curves.iter().any(|c| c.0.starts_with("custom")));
        assert!(left_out
            .iter()
            .all(|w| w.contains("not drawn in taper_profile.png")));
        assert!(check_points(1)
            .unwrap_err()
            .to_string()
            .starts_with("points: must be in [2, 100000]"));
        assert!(check_points(501).is_ok());
    }
}
