//! The flexible model's mission from user input: the short-tether mission's fields
//! ([`MissionInput`]: tension law, speed, length, altitude, constants) plus the end masses and
//! the [`FlexFields`] (tether, orbit, start), resolved to a [`FlexInput`]. Flags, keyword
//! arguments and the mission file's `[tether]` / `[orbit]` tables all come through here, so every
//! front end reports the same one-line errors. Keys and defaults: docs/flexible.md, "Command line
//! and mission file".

use tetherdyn_models::flexible::ExitLaw;
use tetherdyn_models::material::ElasticMaterial;
use tetherdyn_models::short::TensionLaw;

use super::input::{law_from_short, DragInput, FlexInput, Orbit, Start, Stiffness};
use crate::error::{bail_input, input, input as input_err, InputError};
use crate::mission::{fmt_num, q, FlexFields, MissionInput, Resolved};
use crate::units::Dim;

type Result<T> = std::result::Result<T, InputError>;

/// A resolved flexible mission.
#[derive(Debug, Clone)]
pub struct FlexMission {
    /// The run's input (SI).
    pub input: FlexInput,
    /// The dumbbell mission of the same end masses (mbar = ma mb / (ma + mb)), law, speed,
    /// length and orbit (its altitude that of the orbit's semi-major axis): its nondimensional
    /// law is the exit law, and its scales make a map's AD/PFD comparable with the dumbbell's.
    pub short: Resolved,
    /// Effective mass mbar = ma mb / (ma + mb), kg.
    pub mbar_kg: f64,
    /// Human description for titles and reports.
    pub label: String,
}

fn opt_q(field: &str, v: &Option<String>, dim: Dim) -> Result<Option<f64>> {
    v.as_deref().map(|t| q(field, t, dim)).transpose()
}

/// Resolves a flexible mission (`--model flexible`). Needs `mass-a` and `mass-b`; refuses the
/// nondimensional mission, `mass`, the prescribed law, the brake flags and the feedback law's end
/// conditions (the flexible run has its own ends: docs/flexible.md §4, §7).
pub fn resolve_mission(m: &MissionInput) -> Result<FlexMission> {
    let (ma, mb) = end_masses(m)?;
    check_unused(m)?;
    let x = &m.flex;
    let body = crate::mission::constants_body(m.constants.as_deref().unwrap_or("earth"))?;
    let orbit = orbit_of(m, &body)?;
    // The dumbbell of the same mission (altitude of the semi-major axis: its Omega is the mean
    // motion) resolves the law, speed, length and their ranges.
    let mbar = ma * mb / (ma + mb);
    let sma = (body.radius_m + orbit.perigee_altitude_m) / (1.0 - orbit.eccentricity);
    let dumbbell = MissionInput {
        mass: Some(format!("{mbar}kg")),
        mass_a: None,
        mass_b: None,
        altitude: Some(format!("{}m", sma - body.radius_m)),
        flex: FlexFields::default(),
        ..m.clone()
    };
    let short = dumbbell.resolve()?;
    let dim = short
        .dim
        .clone()
        .ok_or_else(|| input("mission: the flexible model takes a dimensional mission"))?;
    let omega = dim.orbital_rate();
    let law = match short.law {
        TensionLaw::Constant { .. } => ExitLaw::Constant {
            tension_n: dim.tension_n,
        },
        TensionLaw::Quadratic { nd_k, .. } => ExitLaw::Quadratic {
            tension_n: dim.tension_n,
            k_n_s2_m2: nd_k * mbar / dim.length_m,
        },
        l => law_from_short(l, mbar, dim.length_m, omega),
    };
    // Tether.
    let mut input = FlexInput::seds_class();
    input.body = body;
    input.mass_a_kg = ma;
    input.mass_b_kg = mb;
    input.length_m = dim.length_m;
    input.orbit = orbit;
    input.law = law;
    tether_fields(x, &mut input)?;
    start_of(m, dim.speed_m_s, omega, &mut input)?;
    validate_renamed(&input, x.perigee.is_some())?;
    let label = flex_label(m, &input, ma, mb);
    Ok(FlexMission {
        input,
        short,
        mbar_kg: mbar,
        label,
    })
}

/// The end masses (mass-a, mass-b) in kg; refuses the nondimensional mission and `mass`.
fn end_masses(m: &MissionInput) -> Result<(f64, f64)> {
    if m.nd_tension.is_some() || m.nd_speed.is_some() {
        let f = if m.nd_tension.is_some() {
            "nd-tension"
        } else {
            "nd-speed"
        };
        bail_input!(
            "{f}: not used by the flexible model (--model flexible takes a dimensional mission: tension, speed, altitude, length, mass-a, mass-b)"
        );
    }
    let (ma, mb) = match (&m.mass, &m.mass_a, &m.mass_b) {
        (Some(_), None, None) => bail_input!(
            "mass: the flexible model needs the end masses mass-a and mass-b (e.g. 900kg and 25kg; mbar = ma mb/(ma+mb) is derived from them), got mass only"
        ),
        (_, None, _) => bail_input!(
            "mass-a: missing for the flexible model (the deployer side's mass with the undeployed tether, e.g. 900kg)"
        ),
        (_, _, None) => bail_input!(
            "mass-b: missing for the flexible model (the end body's mass, e.g. 25kg)"
        ),
        (Some(_), _, _) => bail_input!(
            "mass: give mass (the effective mass mbar) or mass-a and mass-b (the end masses), not both"
        ),
        (None, Some(a), Some(b)) => (q("mass-a", a, Dim::Mass)?, q("mass-b", b, Dim::Mass)?),
    };
    for (f, v) in [("mass-a", ma), ("mass-b", mb)] {
        if !(v.is_finite() && v > 0.0 && v <= 1e12) {
            bail_input!("{f}: must be in (0, 1e12] kg, got {v} kg");
        }
    }
    Ok((ma, mb))
}

/// Refuses the prescribed law, the brake's fields and the feedback law's end conditions.
fn check_unused(m: &MissionInput) -> Result<()> {
    let law_name = m.law.as_deref().unwrap_or("constant");
    if law_name == "prescribed" {
        bail_input!(
            "law: prescribed does not run with the flexible model (its deployer sets a tension: constant, quadratic or feedback)"
        );
    }
    // The brake's fields (the table's group).
    let given = m.given();
    if let Some((f, _)) = crate::fields::FIELDS
        .iter()
        .zip(&given)
        .find(|(f, g)| **g && f.group == crate::fields::Group::Brake)
    {
        bail_input!(
            "{}: not used by the flexible model (its deployer holds the line while the tension stays below the law's tension at zero speed, docs/flexible.md §4)",
            f.name
        );
    }
    for (f, given) in [
        ("reach-tol", m.reach_tol.is_some()),
        ("reach-speed", m.reach_speed.is_some()),
        ("settle-orbits", m.settle_orbits.is_some()),
    ] {
        if given {
            bail_input!(
                "{f}: not used by the flexible model (a run ends deployed, stopped, collapsed or at max-duration)"
            );
        }
    }
    Ok(())
}

/// The orbit: altitude (circular), or perigee with apogee or eccentricity, in range.
fn orbit_of(m: &MissionInput, body: &tetherdyn_models::body::Body) -> Result<Orbit> {
    let x = &m.flex;
    let inclination = x.inclination.unwrap_or(0.0);
    let orbit = match (&m.altitude, &x.perigee) {
        (Some(_), Some(_)) => bail_input!(
            "perigee: give altitude (a circular orbit) or perigee (with apogee or eccentricity), not both"
        ),
        (alt, None) => {
            if x.apogee.is_some() {
                bail_input!("apogee: needs perigee (the perigee altitude), not altitude");
            }
            if x.eccentricity.is_some() {
                bail_input!("eccentricity: needs perigee (the perigee altitude), not altitude");
            }
            let h = q(
                "altitude",
                alt.as_deref().unwrap_or(crate::mission::DEFAULT_MISSION[3].1),
                Dim::Length,
            )?;
            Orbit::circular(h, inclination)
        }
        (None, Some(p)) => {
            let hp = q("perigee", p, Dim::Length)?;
            // Checked here, before the dumbbell of the same orbit (whose altitude is derived)
            // could name a field the user did not give.
            if !(hp.is_finite() && hp > 0.0 && hp <= 1e10) {
                bail_input!("perigee: must be in (0, 1e10] m, got {hp} m");
            }
            match (&x.apogee, x.eccentricity) {
                (Some(_), Some(_)) => {
                    bail_input!("eccentricity: give apogee or eccentricity with perigee, not both")
                }
                (Some(a), None) => {
                    let ha = q("apogee", a, Dim::Length)?;
                    if !(ha.is_finite() && ha >= hp) {
                        bail_input!("apogee: must be >= perigee ({hp} m), got {ha} m");
                    }
                    Orbit::from_perigee_apogee(hp, ha, body.radius_m, inclination)
                }
                (None, e) => Orbit {
                    perigee_altitude_m: hp,
                    eccentricity: e.unwrap_or(0.0),
                    inclination_deg: inclination,
                },
            }
        }
    };
    if !(orbit.eccentricity.is_finite() && (0.0..=0.9).contains(&orbit.eccentricity)) {
        bail_input!("eccentricity: must be in [0, 0.9], got {}", orbit.eccentricity);
    }
    let sma_altitude =
        (body.radius_m + orbit.perigee_altitude_m) / (1.0 - orbit.eccentricity) - body.radius_m;
    if x.perigee.is_some() && (sma_altitude.is_nan() || sma_altitude > 1e10) {
        bail_input!(
            "perigee: the orbit's semi-major axis must stay within 1e10 m of the surface, got {} m (perigee {} m, eccentricity {})",
            crate::numfmt::short(sma_altitude),
            crate::numfmt::short(orbit.perigee_altitude_m),
            orbit.eccentricity
        );
    }
    Ok(orbit)
}

/// The tether's fields (density, diameter, stiffness, damping, segments), J2, drag and the sample
/// interval, into `input`.
fn tether_fields(x: &FlexFields, input: &mut FlexInput) -> Result<()> {
    if let Some(v) = opt_q("linear-density", &x.linear_density, Dim::LinearDensity)? {
        input.density_kg_m = v;
    }
    if let Some(v) = opt_q("diameter", &x.diameter, Dim::Length)? {
        input.tether_diameter_m = v;
    }
    input.stiffness = match (&x.stiffness, &x.material) {
        (Some(_), Some(_)) => {
            bail_input!("stiffness: give stiffness (EA, N) or material (with diameter), not both")
        }
        (Some(t), None) => Stiffness::AxialStiffness {
            ea_n: q("stiffness", t, Dim::Force)?,
        },
        (None, Some(name)) => Stiffness::Material(ElasticMaterial::by_name(name).ok_or_else(|| {
            crate::fields::choices::unknown("material", name, crate::fields::choices::ELASTIC_MATERIAL)
        })?),
        (None, None) => Stiffness::Material(ElasticMaterial::spectra()),
    };
    if let Some(z) = x.damping_ratio {
        input.damping_ratio = z;
    }
    if let Some(n) = x.segments {
        if n == 0 || n > 2000 {
            bail_input!("segments: must be in [1, 2000], got {n}");
        }
        input.segments = n as usize;
    }
    input.j2 = x.j2.unwrap_or(false);
    if let Some(d) = drag_input(x)? {
        input.drag = Some(d);
    }
    if let Some(v) = opt_q("sample-interval", &x.sample_interval, Dim::Duration)? {
        input.sample_interval_s = v;
    }
    Ok(())
}

/// The drag fields: the drag input with drag on; refused with drag off.
fn drag_input(x: &FlexFields) -> Result<Option<DragInput>> {
    let drag_given = [
        ("area-a", x.area_a.is_some()),
        ("area-b", x.area_b.is_some()),
        ("cd-a", x.cd_a.is_some()),
        ("cd-b", x.cd_b.is_some()),
        ("tether-cd", x.tether_cd.is_some()),
    ];
    if x.drag.unwrap_or(false) {
        let mut d = DragInput::default();
        if let Some(v) = opt_q("area-a", &x.area_a, Dim::Area)? {
            d.area_a_m2 = v;
        }
        if let Some(v) = opt_q("area-b", &x.area_b, Dim::Area)? {
            d.area_b_m2 = v;
        }
        d.cd_a = x.cd_a.unwrap_or(d.cd_a);
        d.cd_b = x.cd_b.unwrap_or(d.cd_b);
        d.tether_cd = x.tether_cd.unwrap_or(d.tether_cd);
        return Ok(Some(d));
    } else if let Some((f, _)) = drag_given.iter().find(|(_, g)| *g) {
        bail_input!("{f}: only used with drag on (--drag, or [orbit] drag = true)");
    }
    Ok(None)
}

/// The start (deploying at `speed_m_s`, or deployed), into `input`; `omega` the orbital rate.
fn start_of(m: &MissionInput, speed_m_s: f64, omega: f64, input: &mut FlexInput) -> Result<()> {
    let x = &m.flex;
    let theta = m.theta.unwrap_or(0.0);
    let phi = m.phi.unwrap_or(0.0);
    let seg = input.length_m / input.segments as f64;
    match x.start.as_deref().unwrap_or("deploying") {
        "deploying" => {
            if x.stretch.is_some() {
                bail_input!("stretch: only used by start deployed (the start is deploying)");
            }
            if x.duration.is_some() {
                bail_input!(
                    "duration: only used by start deployed (a deploying run ends by itself; its limit is max-duration)"
                );
            }
            input.start = Start::Deploying {
                speed_m_s,
                theta_deg: theta,
                phi_deg: phi,
                initial_length_m: (0.25 * seg).min(1.0),
            };
            if let Some(v) = opt_q("max-duration", &x.max_duration, Dim::Duration)? {
                input.max_duration_s = v;
            }
        }
        "deployed" => {
            if x.max_duration.is_some() {
                bail_input!("max-duration: only used by start deploying (a deployed run lasts duration)");
            }
            let period = 2.0 * std::f64::consts::PI / omega;
            input.start = Start::Deployed {
                theta_deg: if m.theta.is_some() { theta } else { 180.0 },
                phi_deg: phi,
                stretch: x.stretch.unwrap_or(0.0),
                duration_s: opt_q("duration", &x.duration, Dim::Duration)?.unwrap_or(period),
            };
        }
        other => {
            return Err(crate::fields::choices::unknown(
                "start",
                other,
                crate::fields::choices::FLEX_START,
            ))
        }
    }
    Ok(())
}

/// [`FlexInput::validate`], its messages naming the user's fields (flags and keys) rather than the
/// library's; `perigee_given`: the orbit was given by perigee rather than altitude.
fn validate_renamed(input: &FlexInput, perigee_given: bool) -> Result<()> {
    // The run's checks name the library's fields; the user gave the flags and keys.
    let perigee_name = if perigee_given { "perigee" } else { "altitude" };
    input.validate().map_err(|e| {
        let msg = e.to_string();
        let renamed = [
            ("density:", "linear-density:"),
            ("tether-diameter:", "diameter:"),
            ("ea:", "stiffness:"),
            ("material:", "material:"),
            (
                "perigee-altitude:",
                if perigee_name == "perigee" {
                    "perigee:"
                } else {
                    "altitude:"
                },
            ),
        ]
        .iter()
        .find_map(|(from, to)| msg.strip_prefix(from).map(|rest| format!("{to}{rest}")));
        input_err(renamed.unwrap_or(msg))
    })
}

/// The mission's label for titles and reports.
fn flex_label(m: &MissionInput, input: &FlexInput, ma: f64, mb: f64) -> String {
    let ea = format!("{:.3e}", input.ea_n());
    format!(
        "{}flexible N={}, ma={} kg, mb={} kg, Lf={} km, {} kg/km, EA={} N, h={} km{}{}",
        m.name.as_ref().map(|n| format!("{n}: ")).unwrap_or_default(),
        input.segments,
        fmt_num(ma),
        fmt_num(mb),
        fmt_num(input.length_m / 1e3),
        fmt_num(input.density_kg_m * 1e3),
        ea,
        fmt_num(input.orbit.perigee_altitude_m / 1e3),
        if input.orbit.eccentricity > 0.0 {
            format!(" (perigee), e={}", fmt_num(input.orbit.eccentricity))
        } else {
            String::new()
        },
        if input.orbit.inclination_deg != 0.0 {
            format!(", i={} deg", fmt_num(input.orbit.inclination_deg))
        } else {
            String::new()
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::short::sweep::{summarize_on_grid, IpGrid};

    fn small() -> MissionInput {
        MissionInput {
            mass_a: Some("200kg".into()),
            mass_b: Some("20kg".into()),
            tension: Some("10mN".into()),
            speed: Some("2m/s".into()),
            altitude: Some("350km".into()),
            length: Some("2km".into()),
            flex: FlexFields {
                segments: Some(4),
                ..FlexFields::default()
            },
            ..MissionInput::default()
        }
    }

    #[test]
    fn end_masses_are_required_and_mass_alone_is_refused() {
        let mut m = small();
        m.mass_a = None;
        m.mass_b = None;
        m.mass = Some("17.5kg".into());
        let e = resolve_mission(&m).unwrap_err().to_string();
        assert!(e.starts_with("mass:") && e.contains("mass-a"), "{e}");
        m.mass = None;
        m.mass_a = Some("1kg".into());
        assert!(resolve_mission(&m)
            .unwrap_err()
            .to_string()
            .starts_with("mass-b:"));
    }

    #[test]
    fn laws_and_orbits_map_onto_the_input() {
        let mut m = small();
        m.law = Some("quadratic".into());
        m.friction_k = Some("0.003".into());
        let fm = resolve_mission(&m).unwrap();
        match fm.input.law {
            ExitLaw::Quadratic { tension_n, k_n_s2_m2 } => {
                assert!((tension_n - 0.01).abs() < 1e-15);
                assert!((k_n_s2_m2 - 0.003).abs() < 1e-15);
            }
            ref l => panic!("{l:?}"),
        }
        assert!((fm.mbar_kg - 4000.0 / 220.0).abs() < 1e-12);
        // Perigee and apogee give the eccentricity (rp, ra from the body's radius).
        let mut m = small();
        m.altitude = None;
        m.flex.perigee = Some("300km".into());
        m.flex.apogee = Some("800km".into());
        let fm = resolve_mission(&m).unwrap();
        let r = fm.input.body.radius_m;
        let e = ((r + 800e3) - (r + 300e3)) / ((r + 800e3) + (r + 300e3));
        assert!((fm.input.orbit.eccentricity - e).abs() < 1e-15);
        // The dumbbell's altitude is the semi-major axis's: its Omega is the mean motion.
        let a = r + 550e3;
        let n = (fm.input.body.gm_m3_s2 / a.powi(3)).sqrt();
        assert!((fm.short.dim.unwrap().orbital_rate() - n).abs() < 1e-12 * n);
    }

    #[test]
    fn map_is_deterministic_and_summarised_like_the_dumbbell() {
        let fm = resolve_mission(&small()).unwrap();
        let grid = IpGrid {
            step_deg: 90.0,
            ..IpGrid::default()
        };
        let omega = fm.short.dim.as_ref().unwrap().orbital_rate();
        let a = super::super::map(&fm.input, &grid, omega, &|_| {}).unwrap();
        let b = super::super::map(&fm.input, &grid, omega, &|_| {}).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.ips.len(), 9);
        let ends: Vec<_> = a.sweep.ips.iter().map(|ip| ip.end).collect();
        assert_eq!(a.sweep.summary, summarize_on_grid(&ends, &grid));
        for (ip, p) in a.ips.iter().zip(grid.points()) {
            assert_eq!((ip.theta0_deg, ip.phi0_deg), p);
        }
    }
}
