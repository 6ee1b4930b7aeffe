//! One-at-a-time parameter studies (§2.3.2) and the dissertation's Table 2.1.

use crate::short::sweep::{sweep, IpGrid, Summary, SweepOptions};
use serde::{Deserialize, Serialize};
use tetherdyn_models::short::{Brake, DimMission, TensionLaw};

/// A deployer friction law in dimensional units, so it can follow a mission as parameters vary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum DimFriction {
    /// T = T0.
    Constant,
    /// T = T0 + k L'^2 with k in N s^2/m^2.
    Quadratic {
        /// Coefficient k of the speed-squared term, in N s^2/m^2.
        k_n_s2_m2: f64,
    },
}

impl DimFriction {
    /// The nondimensional law of `m` (k~ = k Lf / mbar).
    pub fn law_for(&self, m: &DimMission) -> TensionLaw {
        let nd = m.nondimensional();
        match *self {
            DimFriction::Constant => TensionLaw::Constant {
                nd_tension: nd.nd_tension,
            },
            DimFriction::Quadratic { k_n_s2_m2 } => TensionLaw::Quadratic {
                nd_tension: nd.nd_tension,
                nd_k: k_n_s2_m2 * m.length_m / m.mass_kg,
            },
        }
    }
}

/// One row of a study: the mission, its nondimensional point and the sweep summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRow {
    /// Deployer friction tension T0, in mN.
    pub tension_mn: f64,
    /// Effective mass mbar, in kg.
    pub mass_kg: f64,
    /// Initial separation velocity L'0, in m/s.
    pub speed_ms: f64,
    /// Orbital altitude h, in km.
    pub altitude_km: f64,
    /// Tether length Lf, in km.
    pub length_km: f64,
    /// T~0 = T0 / (mbar Lf Omega^2), nondimensional (eq. 2.10).
    pub nd_tension: f64,
    /// L~'0 = L'0 / (Omega Lf), nondimensional (eq. 2.10).
    pub nd_speed: f64,
    /// Average deployment AD, in percent.
    pub ad: f64,
    /// Percentage of full deployment PFD, in percent.
    pub pfd: f64,
    /// AD weighted by the solid angle of each IP's initial directions, in percent.
    pub ad_solid_angle: f64,
    /// PFD weighted by the solid angle of each IP's initial directions, in percent.
    pub pfd_solid_angle: f64,
    /// Runs that reached neither event within the time limit.
    pub did_not_finish: usize,
    /// The mission's full sweep summary (bands, counts).
    pub summary: Summary,
}

/// Sweeps each mission over the IP grid.
pub fn run_study(
    missions: &[DimMission],
    friction: DimFriction,
    grid: &IpGrid,
    opts: &SweepOptions,
) -> Vec<StudyRow> {
    run_study_braked(missions, friction, None, grid, opts)
}

/// The brake of `opts` for mission `m`, with a stick-slip brake's static friction given in N
/// (`static_friction_n`) made nondimensional with that mission's scale mbar Lf Omega^2; `None`
/// leaves `opts.brake` as it is (a stick-slip default follows T~0 of each mission).
pub fn brake_for(m: &DimMission, static_friction_n: Option<f64>, opts: &SweepOptions) -> SweepOptions {
    match (opts.brake, static_friction_n) {
        (Brake::StickSlip { .. }, Some(f)) => SweepOptions {
            brake: Brake::StickSlip {
                nd_static_friction: Some(f / (m.mass_kg * m.length_m * m.orbital_rate().powi(2))),
            },
            ..*opts
        },
        _ => *opts,
    }
}

/// [`run_study`] with a stick-slip brake's static friction in N that stays fixed while the
/// missions vary (see [`brake_for`]).
pub fn run_study_braked(
    missions: &[DimMission],
    friction: DimFriction,
    static_friction_n: Option<f64>,
    grid: &IpGrid,
    opts: &SweepOptions,
) -> Vec<StudyRow> {
    missions
        .iter()
        .map(|m| {
            let nd = m.nondimensional();
            let o = brake_for(m, static_friction_n, opts);
            let s = sweep(&friction.law_for(m), nd.nd_speed, grid, &o).summary;
            StudyRow {
                tension_mn: m.tension_n * 1e3,
                mass_kg: m.mass_kg,
                speed_ms: m.speed_m_s,
                altitude_km: m.altitude_m / 1e3,
                length_km: m.length_m / 1e3,
                nd_tension: nd.nd_tension,
                nd_speed: nd.nd_speed,
                ad: s.ad,
                pfd: s.pfd,
                ad_solid_angle: s.ad_solid_angle,
                pfd_solid_angle: s.pfd_solid_angle,
                did_not_finish: s.did_not_finish,
                summary: s,
            }
        })
        .collect()
}

/// Which parameter a one-at-a-time study varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Parameter {
    /// Deployer friction tension T0, N.
    Tension,
    /// Effective mass mbar, kg.
    Mass,
    /// Initial separation velocity L'0, m/s.
    Speed,
    /// Orbital altitude h, m.
    Altitude,
    /// Tether length Lf, m.
    Length,
}

/// The missions of a one-at-a-time study: the base with one parameter replaced by each value (SI).
pub fn one_at_a_time(base: &DimMission, vary: &[(Parameter, Vec<f64>)]) -> Vec<(Parameter, DimMission)> {
    let mut out = Vec::new();
    for (p, values) in vary {
        for &v in values {
            let mut m = base.clone();
            match p {
                Parameter::Tension => m.tension_n = v,
                Parameter::Mass => m.mass_kg = v,
                Parameter::Speed => m.speed_m_s = v,
                Parameter::Altitude => m.altitude_m = v,
                Parameter::Length => m.length_m = v,
            }
            out.push((*p, m));
        }
    }
    out
}

/// A published row of Table 2.1 (h = 1200 km, Lf = 2.85 km, 1369 IPs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PublishedRow {
    /// Deployer friction tension T0, in mN.
    pub tension_mn: f64,
    /// Effective mass mbar, in kg.
    pub mass_kg: f64,
    /// Initial separation velocity L'0, in m/s.
    pub speed_ms: f64,
    /// Published average deployment AD, in percent.
    pub ad: f64,
    /// Published percentage of full deployment PFD, in percent.
    pub pfd: f64,
}

/// Table 2.1 of the dissertation, row by row as printed (the 50 mN / 4 m/s row appears twice).
pub const TABLE_2_1: [PublishedRow; 9] = [
    PublishedRow {
        tension_mn: 100.0,
        mass_kg: 10.0,
        speed_ms: 5.0,
        ad: 43.32,
        pfd: 0.0,
    },
    PublishedRow {
        tension_mn: 100.0,
        mass_kg: 15.0,
        speed_ms: 5.0,
        ad: 66.25,
        pfd: 0.51,
    },
    PublishedRow {
        tension_mn: 100.0,
        mass_kg: 17.5,
        speed_ms: 5.0,
        ad: 76.98,
        pfd: 16.58,
    },
    PublishedRow {
        tension_mn: 100.0,
        mass_kg: 17.5,
        speed_ms: 4.0,
        ad: 49.03,
        pfd: 0.0,
    },
    PublishedRow {
        tension_mn: 75.0,
        mass_kg: 17.5,
        speed_ms: 4.0,
        ad: 68.65,
        pfd: 18.41,
    },
    PublishedRow {
        tension_mn: 50.0,
        mass_kg: 17.5,
        speed_ms: 4.0,
        ad: 88.43,
        pfd: 48.14,
    },
    PublishedRow {
        tension_mn: 50.0,
        mass_kg: 17.5,
        speed_ms: 3.0,
        ad: 64.07,
        pfd: 27.98,
    },
    PublishedRow {
        tension_mn: 50.0,
        mass_kg: 17.5,
        speed_ms: 4.0,
        ad: 88.43,
        pfd: 48.14,
    },
    PublishedRow {
        tension_mn: 50.0,
        mass_kg: 17.5,
        speed_ms: 5.0,
        ad: 100.0,
        pfd: 100.0,
    },
];

/// The missions of Table 2.1 around `body` (h = 1200 km, Lf = 2.85 km).
pub fn table_2_1_missions(body: &tetherdyn_models::body::Body) -> Vec<DimMission> {
    TABLE_2_1
        .iter()
        .map(|r| DimMission {
            tension_n: r.tension_mn * 1e-3,
            mass_kg: r.mass_kg,
            speed_m_s: r.speed_ms,
            altitude_m: 1.2e6,
            length_m: 2850.0,
            body: body.clone(),
        })
        .collect()
}

impl Parameter {
    /// The `--vary-*` flag (and file key) of the parameter's list.
    pub fn flag(self) -> &'static str {
        match self {
            Parameter::Tension => "vary-tension",
            Parameter::Mass => "vary-mass",
            Parameter::Speed => "vary-speed",
            Parameter::Altitude => "vary-altitude",
            Parameter::Length => "vary-length",
        }
    }
}

/// A `--vary-*` list (`field` its flag): 1 to 1000 comma-separated quantities of dimension `dim`,
/// each finite and > 0 (>= 0 for `vary-tension`).
pub fn vary_list(field: &str, text: &str, dim: crate::units::Dim) -> Result<Vec<f64>, crate::InputError> {
    use crate::error::input;
    let v: Vec<f64> = text
        .split(',')
        .map(|s| crate::units::parse(s, dim).map_err(|e| input(format!("{field}: {e}"))))
        .collect::<Result<_, _>>()?;
    if v.is_empty() || v.len() > 1000 {
        return Err(input(format!("{field}: give 1 to 1000 comma-separated values")));
    }
    let tension = field == "vary-tension";
    for &x in &v {
        if !(x.is_finite() && (x > 0.0 || (tension && x >= 0.0))) {
            let rule = if tension { ">= 0" } else { "> 0" };
            return Err(input(format!("{field}: values must be {rule}, got {x}")));
        }
    }
    Ok(v)
}

/// Refuses a study mission made invalid by its list entry, naming the list and the value, then
/// the derived quantity.
pub fn check_cases(cases: &[(Parameter, DimMission)]) -> Result<(), crate::InputError> {
    for (p, c) in cases {
        c.validate().map_err(|e| {
            let value = match p {
                Parameter::Tension => format!("{} N", c.tension_n),
                Parameter::Mass => format!("{} kg", c.mass_kg),
                Parameter::Speed => format!("{} m/s", c.speed_m_s),
                Parameter::Altitude => format!("{} m", c.altitude_m),
                Parameter::Length => format!("{} m", c.length_m),
            };
            crate::error::input(format!(
                "{}: the value {value} gives an invalid mission: {e}",
                p.flag()
            ))
        })?;
    }
    Ok(())
}

/// A fixed static friction must be at least every mission's sliding friction T0.
pub fn check_static_friction<'a>(
    static_friction_n: Option<f64>,
    missions: impl Iterator<Item = &'a DimMission>,
) -> Result<(), crate::InputError> {
    if let Some(f) = static_friction_n {
        for c in missions {
            if c.tension_n > f {
                return Err(crate::error::input(format!(
                    "static-friction: must be >= every mission's T0 ({} mN), got {} mN",
                    c.tension_n * 1e3,
                    f * 1e3
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod list_tests {
    use super::*;
    use crate::units::Dim;

    #[test]
    fn vary_lists_parse_units_and_refuse_bad_values() {
        assert_eq!(
            vary_list("vary-tension", "50mN,0", Dim::Force).unwrap(),
            vec![0.05, 0.0]
        );
        assert_eq!(
            vary_list("vary-mass", "0kg", Dim::Mass).unwrap_err().to_string(),
            "vary-mass: values must be > 0, got 0"
        );
        assert!(vary_list("vary-speed", "1m/s,x", Dim::Speed)
            .unwrap_err()
            .to_string()
            .starts_with("vary-speed: "));
    }

    #[test]
    fn a_static_friction_below_a_missions_t0_is_refused() {
        // Table 2.1's base mission (T0 = 75 mN), built here: this module imports no fixture.
        let m = DimMission {
            tension_n: 0.075,
            mass_kg: 17.5,
            speed_m_s: 4.0,
            altitude_m: 1200e3,
            length_m: 2850.0,
            body: tetherdyn_models::body::Body::earth_mantri2007(),
        };
        assert!(check_static_friction(Some(1.0), [&m].into_iter()).is_ok());
        let e = check_static_friction(Some(0.01), [&m].into_iter()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "static-friction: must be >= every mission's T0 (75 mN), got 10 mN"
        );
    }
}
