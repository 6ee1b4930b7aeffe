//! One-at-a-time parameter studies with the flexible model (`study --model flexible`): the
//! dumbbell study's missions ([`crate::short::study`], docs/model.md §2.3.2) made from a
//! [`MissionInput`] with one field replaced per value, each resolved by [`resolve_mission`] (so a
//! bad value gets that function's one-line error, prefixed by the list's flag) and mapped over
//! the IP grid by [`super::map`]. Each row carries the flexible map as a dumbbell
//! [`StudyRow`] (mbar = ma mb / (ma + mb)) and the dumbbell's own sweep of the same mission on
//! the same grid, so the two models are compared row by row.

use serde::{Deserialize, Serialize};

use super::map::map;
use super::mission::{resolve_mission, FlexMission};
use crate::error::InputError;
use crate::mission::MissionInput;
use crate::short::study::StudyRow;
use crate::short::sweep::{sweep, IpGrid, Summary, SweepOptions};

/// Which mission field a flexible study varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FlexParameter {
    /// Deployer friction tension T0, N.
    Tension,
    /// Mass of A (the deployer side with the undeployed tether), kg.
    MassA,
    /// Mass of the end body B, kg.
    MassB,
    /// Initial separation speed, m/s.
    Speed,
    /// Altitude of the circular orbit, m.
    Altitude,
    /// Full tether length Lf, m.
    Length,
}

impl FlexParameter {
    /// Every parameter, in the order of the study's flags.
    pub const ALL: [FlexParameter; 6] = [
        FlexParameter::Tension,
        FlexParameter::MassA,
        FlexParameter::MassB,
        FlexParameter::Speed,
        FlexParameter::Altitude,
        FlexParameter::Length,
    ];

    /// The name in CSV and JSON (`tension`, `mass-a`, `mass-b`, `speed`, `altitude`, `length`).
    pub fn name(self) -> &'static str {
        match self {
            FlexParameter::Tension => "tension",
            FlexParameter::MassA => "mass-a",
            FlexParameter::MassB => "mass-b",
            FlexParameter::Speed => "speed",
            FlexParameter::Altitude => "altitude",
            FlexParameter::Length => "length",
        }
    }

    /// The flag of its value list (`vary-tension`, `vary-mass-a`, ...).
    pub fn flag(self) -> String {
        format!("vary-{}", self.name())
    }

    /// The SI unit its values are in.
    pub fn unit(self) -> &'static str {
        match self {
            FlexParameter::Tension => "N",
            FlexParameter::MassA | FlexParameter::MassB => "kg",
            FlexParameter::Speed => "m/s",
            FlexParameter::Altitude | FlexParameter::Length => "m",
        }
    }
}

/// The missions of a one-at-a-time flexible study: `base` with one field replaced by each value
/// (SI: N, kg, m/s, m), resolved. A value that makes the mission invalid is an error naming the
/// list and the value, then the resolved field's message; `altitude` sets a circular orbit, so
/// a base with a perigee cannot vary it.
pub fn one_at_a_time(
    base: &MissionInput,
    vary: &[(FlexParameter, Vec<f64>)],
) -> Result<Vec<(FlexParameter, FlexMission)>, InputError> {
    let mut out = Vec::new();
    for (p, values) in vary {
        for &v in values {
            let mut m = base.clone();
            // `{v}` is the shortest decimal that reads back as v: the field gets v exactly.
            let text = Some(format!("{v}{}", p.unit()));
            match p {
                FlexParameter::Tension => m.tension = text,
                FlexParameter::MassA => m.mass_a = text,
                FlexParameter::MassB => m.mass_b = text,
                FlexParameter::Speed => m.speed = text,
                FlexParameter::Altitude => m.altitude = text,
                FlexParameter::Length => m.length = text,
            }
            let fm = resolve_mission(&m).map_err(|e| {
                InputError::field(
                    p.flag(),
                    format!("the value {v} {} gives an invalid mission: {e}", p.unit()),
                )
            })?;
            out.push((*p, fm));
        }
    }
    Ok(out)
}

/// One row of a flexible study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlexStudyRow {
    /// The parameter this row varies.
    pub varied: FlexParameter,
    /// The flexible map as a dumbbell study row: the mission (mass_kg = mbar), its
    /// nondimensional point and AD/PFD over the grid.
    pub row: StudyRow,
    /// Mass of A, kg.
    pub mass_a_kg: f64,
    /// Mass of B, kg.
    pub mass_b_kg: f64,
    /// Segments N of the full tether.
    pub segments: usize,
    /// The largest tension of any IP's run, N.
    pub max_tension_n: f64,
    /// The dumbbell's sweep of the same mission (mbar, law, speed, length, the orbit's mean
    /// motion) on the same grid.
    pub dumbbell: Summary,
}

/// Maps every mission of `cases` over `grid` with the flexible model (in parallel over the IPs,
/// [`super::map`]; `progress` gets each finished IP) and the dumbbell of the same mission with
/// `dumbbell_opts` (its brake is the mission's).
pub fn study(
    cases: &[(FlexParameter, FlexMission)],
    grid: &IpGrid,
    dumbbell_opts: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<FlexStudyRow>, InputError> {
    let mut rows = Vec::with_capacity(cases.len());
    for (p, fm) in cases {
        let dim =
            fm.short.dim.as_ref().ok_or_else(|| {
                InputError::field("mission", "the flexible model takes a dimensional mission")
            })?;
        let fmap = map(&fm.input, grid, dim.orbital_rate(), progress)?;
        let s = fmap.sweep.summary;
        let nd = fm.short.nd;
        let o = SweepOptions {
            brake: fm.short.brake,
            ..*dumbbell_opts
        };
        let dumbbell = sweep(&fm.short.law, nd.nd_speed, grid, &o).summary;
        rows.push(FlexStudyRow {
            varied: *p,
            row: StudyRow {
                tension_mn: dim.tension_n * 1e3,
                mass_kg: dim.mass_kg,
                speed_ms: dim.speed_m_s,
                altitude_km: dim.altitude_m / 1e3,
                length_km: dim.length_m / 1e3,
                nd_tension: nd.nd_tension,
                nd_speed: nd.nd_speed,
                ad: s.ad,
                pfd: s.pfd,
                ad_solid_angle: s.ad_solid_angle,
                pfd_solid_angle: s.pfd_solid_angle,
                did_not_finish: s.did_not_finish,
                summary: s,
            },
            mass_a_kg: fm.input.mass_a_kg,
            mass_b_kg: fm.input.mass_b_kg,
            segments: fm.input.segments,
            max_tension_n: fmap
                .ips
                .iter()
                .map(|ip| ip.summary.max_tension_n)
                .fold(0.0, f64::max),
            dumbbell,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::FlexFields;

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
    fn each_value_replaces_one_field_exactly() {
        let vary = vec![
            (FlexParameter::MassB, vec![10.0, 0.1 + 0.2]),
            (FlexParameter::Tension, vec![0.02]),
            (FlexParameter::Altitude, vec![500e3]),
        ];
        let cases = one_at_a_time(&small(), &vary).unwrap();
        assert_eq!(cases.len(), 4);
        let (p, fm) = &cases[0];
        assert_eq!(*p, FlexParameter::MassB);
        assert_eq!((fm.input.mass_a_kg, fm.input.mass_b_kg), (200.0, 10.0));
        assert_eq!(fm.mbar_kg, 200.0 * 10.0 / 210.0);
        // The shortest decimal of 0.1 + 0.2 (0.30000000000000004) reads back bit for bit.
        assert_eq!(cases[1].1.input.mass_b_kg, 0.1 + 0.2);
        // The others keep the base's values.
        let (_, t) = &cases[2];
        assert_eq!(t.input.mass_b_kg, 20.0);
        assert_eq!(t.short.dim.as_ref().unwrap().tension_n, 0.02);
        assert_eq!(cases[3].1.input.orbit.perigee_altitude_m, 500e3);
        assert_eq!(cases[3].1.short.dim.as_ref().unwrap().tension_n, 0.01);
    }

    #[test]
    fn a_bad_value_names_the_list_and_the_field() {
        let e = one_at_a_time(&small(), &[(FlexParameter::MassA, vec![20.0, -1.0])])
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "vary-mass-a: the value -1 kg gives an invalid mission: mass-a: must be in (0, 1e12] kg, got -1 kg"
        );
        // A base on an ellipse cannot take a circular altitude.
        let mut m = small();
        m.altitude = None;
        m.flex.perigee = Some("300km".into());
        m.flex.eccentricity = Some(0.01);
        let e = one_at_a_time(&m, &[(FlexParameter::Altitude, vec![400e3])])
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("vary-altitude: the value 400000 m gives an invalid mission: perigee:"),
            "{e}"
        );
    }

    #[test]
    fn a_row_is_the_flexible_map_and_the_dumbbell_sweep_of_its_mission() {
        let cases = one_at_a_time(&small(), &[(FlexParameter::Speed, vec![1.5])]).unwrap();
        let grid = IpGrid {
            step_deg: 90.0,
            ..IpGrid::default()
        };
        let count = std::sync::atomic::AtomicUsize::new(0);
        let rows = study(&cases, &grid, &SweepOptions::default(), &|k| {
            count.fetch_add(k, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(count.into_inner(), 9);
        let r = &rows[0];
        let fm = &cases[0].1;
        // The nondimensional point from the mission's numbers (eq. 2.10), Omega of the circular
        // orbit from GM and R.
        let b = &fm.input.body;
        let omega = (b.gm_m3_s2 / (b.radius_m + 350e3).powi(3)).sqrt();
        let mbar = 200.0 * 20.0 / 220.0;
        assert!((r.row.nd_tension - 0.01 / (mbar * 2000.0 * omega * omega)).abs() < 1e-12 * r.row.nd_tension);
        assert!((r.row.nd_speed - 1.5 / (omega * 2000.0)).abs() < 1e-12 * r.row.nd_speed);
        assert_eq!((r.row.mass_kg, r.row.speed_ms, r.row.length_km), (mbar, 1.5, 2.0));
        assert_eq!((r.mass_a_kg, r.mass_b_kg, r.segments), (200.0, 20.0, 4));
        // The same numbers as the flexible map and the dumbbell sweep run on their own.
        let m = map(&fm.input, &grid, omega, &|_| {}).unwrap();
        assert_eq!(r.row.summary, m.sweep.summary);
        assert_eq!((r.row.ad, r.row.pfd), (m.sweep.summary.ad, m.sweep.summary.pfd));
        let max_t = m
            .ips
            .iter()
            .map(|ip| ip.summary.max_tension_n)
            .fold(0.0, f64::max);
        assert_eq!(r.max_tension_n, max_t);
        assert!(max_t > 0.0);
        let d = sweep(
            &fm.short.law,
            fm.short.nd.nd_speed,
            &grid,
            &SweepOptions::default(),
        );
        assert_eq!(r.dumbbell, d.summary);
        assert!(r.row.ad.is_finite() && (0.0..=100.0).contains(&r.row.ad));
    }
}
