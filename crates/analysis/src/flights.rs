//! Flown deployments reproduced with the flexible tether model, drag and J2 (issue 15;
//! docs/validation.md, "Flown missions"): SEDS-2 (1994) under the reference-trajectory controller
//! ([`tetherdyn_models::short::TensionLaw::Reference`]) and YES2 stage 1 (2007) under a barberpole
//! brake (the capstan law of docs/laws.md, "Barberpole brake"). Each mission is the example file
//! in `examples/` (compiled in, so the validation case and `deploy --mission` run the same thing);
//! [`fly`] runs it and measures what the flight reports: the deployment's duration, its final
//! length and speed, and the libration.

use std::path::Path;

use crate::error::InputError;
use crate::flexible::{resolve_mission, run, FlexMission, FlexRun, FlexSample};
use crate::mission::MissionInput;

/// `examples/seds2-flight.toml`.
pub const SEDS2_FILE: &str = "examples/seds2-flight.toml";
/// `examples/yes2-stage1.toml`.
pub const YES2_FILE: &str = "examples/yes2-stage1.toml";
const SEDS2_TOML: &str = include_str!("../../../examples/seds2-flight.toml");
const YES2_TOML: &str = include_str!("../../../examples/yes2-stage1.toml");

/// A reference-law deployment counts as ended once the payout speed has fallen to this (the
/// SEDS-2 flight's final speed bound, Lorenzini et al. 1996), m/s.
pub const END_SPEED_M_S: f64 = 0.02;
/// Window before the end over which the SEDS-2 case bounds the libration, s (issue 15).
pub const LAST_WINDOW_S: f64 = 1800.0;

/// Which flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flight {
    /// SEDS-2, 10 March 1994.
    Seds2,
    /// YES2 stage 1, 25 September 2007.
    Yes2Stage1,
}

impl Flight {
    /// The mission file's path in the repository.
    pub fn file(&self) -> &'static str {
        match self {
            Flight::Seds2 => SEDS2_FILE,
            Flight::Yes2Stage1 => YES2_FILE,
        }
    }

    fn text(&self) -> &'static str {
        match self {
            Flight::Seds2 => SEDS2_TOML,
            Flight::Yes2Stage1 => YES2_TOML,
        }
    }

    /// The mission file's input (the file compiled in).
    pub fn input(&self) -> Result<MissionInput, InputError> {
        Ok(MissionInput::from_toml(self.text(), Path::new(self.file()))?.input)
    }

    /// The resolved flexible mission; `segments` overrides the file's N. YES2 runs one hour past
    /// the block (about one in-plane libration period at 270 km) to measure the oscillation.
    pub fn mission(&self, segments: Option<u64>) -> Result<FlexMission, InputError> {
        let mut input = self.input()?;
        if segments.is_some() {
            input.flex.segments = segments;
        }
        let mut m = resolve_mission(&input)?;
        if *self == Flight::Yes2Stage1 {
            m.input.post_deploy_s = 3600.0;
        }
        Ok(m)
    }
}

/// What a flight reports, measured on a run (docs/validation.md, "Flown missions").
#[derive(Debug, Clone, PartialEq)]
pub struct FlightMetrics {
    /// End of the deployment, s: the lock at full length if the deployer locked (YES2: the
    /// block), otherwise the first sample at which the payout speed is down to
    /// [`END_SPEED_M_S`] with at least 90 % of the final length out (SEDS-2).
    pub end_s: f64,
    /// Paid-out length at the end of the run, m.
    pub final_length_m: f64,
    /// SEDS-2: the largest payout speed from the end on (the line must stay stopped); YES2: the
    /// payout speed at the block, m/s.
    pub final_speed_m_s: f64,
    /// Largest |in-plane angle from the local vertical| during the deployment, deg.
    pub libration_max_deg: f64,
    /// Largest |in-plane angle| over the [`LAST_WINDOW_S`] before the end, deg.
    pub libration_last_window_deg: f64,
    /// Largest |in-plane angle| after the end (the post-deployment window), deg.
    pub libration_after_deg: f64,
    /// Largest |out-of-plane angle| during the whole run, deg.
    pub out_of_plane_max_deg: f64,
    /// Largest tension at the deployer, N.
    pub tension_max_n: f64,
    /// How the run ended (`deployed`, `stopped`, ...).
    pub outcome: &'static str,
}

/// The in-plane angle of A->B from the downward local vertical, deg, in (-180, 180]
/// (the flexible model's theta is 180 for B straight below A; positive toward the velocity).
pub fn libration_deg(s: &FlexSample) -> f64 {
    let d = s.theta_deg - 180.0;
    d - 360.0 * ((d + 180.0) / 360.0).floor()
}

/// Measures a run (see [`FlightMetrics`]).
pub fn metrics(run: &FlexRun) -> FlightMetrics {
    let s = &run.samples;
    let sum = &run.summary;
    let final_length_m = sum.final_length_m;
    let (end_s, final_speed_m_s) = match sum.deployed_at_s {
        Some(t) => {
            // The payout speed at the block: the last sample before it.
            let v = s
                .iter()
                .rev()
                .find(|x| x.t_s < t)
                .map_or(0.0, |x| x.exit_speed_m_s);
            (t, v)
        }
        None => {
            let end = s
                .iter()
                .find(|x| {
                    x.t_s > 0.0
                        && x.exit_speed_m_s <= END_SPEED_M_S
                        && x.length_deployed_m >= 0.9 * final_length_m
                })
                .map_or(sum.final_time_s, |x| x.t_s);
            let v = s
                .iter()
                .filter(|x| x.t_s >= end)
                .map(|x| x.exit_speed_m_s)
                .fold(0.0, f64::max);
            (end, v)
        }
    };
    let max_abs = |f: &dyn Fn(&FlexSample) -> bool| {
        s.iter()
            .filter(|x| f(x))
            .map(|x| libration_deg(x).abs())
            .fold(0.0, f64::max)
    };
    FlightMetrics {
        end_s,
        final_length_m,
        final_speed_m_s,
        libration_max_deg: max_abs(&|x| x.t_s <= end_s),
        libration_last_window_deg: max_abs(&|x| x.t_s <= end_s && x.t_s >= end_s - LAST_WINDOW_S),
        libration_after_deg: max_abs(&|x| x.t_s > end_s),
        out_of_plane_max_deg: s.iter().map(|x| x.phi_deg.abs()).fold(0.0, f64::max),
        tension_max_n: s.iter().map(|x| x.tension_a_n).fold(0.0, f64::max),
        outcome: sum.outcome.name(),
    }
}

/// Runs a flight (its mission file, `segments` overriding N) and measures it.
pub fn fly(
    flight: Flight,
    segments: Option<u64>,
) -> Result<(FlexMission, FlexRun, FlightMetrics), InputError> {
    let m = flight.mission(segments)?;
    let r = run(&m.input)?;
    let k = metrics(&r);
    Ok((m, r, k))
}

/// The validation cases of the flown missions, registered by [`crate::validation`].
pub(crate) fn cases() -> Vec<crate::validation::case::Def> {
    use crate::validation::case::{CaseInfo, Def};
    vec![
        Def {
            info: CaseInfo {
                name: "seds2",
                title: "SEDS-2 (1994): 19.7 km in 1 h 48 min under reference-trajectory control (flexible model, drag, J2)",
                quick: true,
            },
            source: "Lorenzini et al., J. Guidance, Control, and Dynamics 19(5), 1148-1156, 1996 (flight: 19.7 km in \
                     1 h 48 min, libration < 4 deg, final speed < 0.02 m/s); mission in examples/seds2-flight.toml",
            why: "the issue's bounds: duration within 10 min, length within 0.2 km, libration < 10 deg over the last \
                  30 min, final speed < 0.1 m/s. The reference's duration is the flight's 108 min and its shape and \
                  gains were chosen on the dumbbell model (docs/laws.md), so the duration checks how closely the \
                  flexible tether with drag and J2 follows that design, not an independent prediction",
            command: "tetherdyn deploy --model flexible --mission examples/seds2-flight.toml",
            run: seds2_case,
        },
        Def {
            info: CaseInfo {
                name: "yes2-stage1",
                title: "YES2 stage 1 (2007): 3.5 km in 90 min under a barberpole brake (flexible model, drag, J2)",
                quick: true,
            },
            source: "ESA, YES2 technical facts and 'YES2 deployment in pictures' (3 m/s spring ejection; 3.5 km in \
                     90 min planned); Kruijff et al., J. Spacecraft and Rockets 2009 (3.4 km flown, an oscillation of \
                     about 10 deg at the end); mission in examples/yes2-stage1.toml",
            why: "the issue's bounds: within 0.3 km of the flown 3.4 km and 15 min of the planned 90 min. The length is \
                  the commanded block (3.5 km by construction) and the pull-off tension T0 was set on the dumbbell to \
                  the planned 90 min (a fit to the plan, said in the row); the largest angle from the vertical after the block is compared \
                  with the flight's oscillation of 'about 10 deg' within 5 deg (one significant figure of a reconstructed \
                  amplitude)",
            command: "tetherdyn deploy --model flexible --mission examples/yes2-stage1.toml",
            run: yes2_case,
        },
    ]
}

fn not_computed(
    quantity: &str,
    expected: f64,
    tol: crate::validation::case::Tolerance,
    e: &InputError,
) -> crate::validation::case::Check {
    let mut c = crate::validation::case::check(quantity, expected, f64::NAN, tol);
    c.note = format!("not computed: {e}");
    c
}

fn seds2_case() -> Vec<crate::validation::case::Check> {
    use crate::validation::case::{check, Tolerance::Absolute};
    let (_, _, k) = match fly(Flight::Seds2, None) {
        Ok(x) => x,
        Err(e) => return vec![not_computed("SEDS-2 duration (min)", 108.0, Absolute(10.0), &e)],
    };
    let mut duration = check(
        "deployment duration (min), flight 1 h 48 min",
        108.0,
        k.end_s / 60.0,
        Absolute(10.0),
    );
    duration.note = format!(
        "end = payout speed down to {END_SPEED_M_S} m/s; run outcome {}; reference duration 108 min (the flight's, a design input)",
        k.outcome
    );
    let length = check(
        "final length (km), flight 19.7 km",
        19.7,
        k.final_length_m / 1e3,
        Absolute(0.2),
    );
    let mut lib = check(
        "largest libration over the last 30 min (deg), flight < 4, aim < 10",
        0.0,
        k.libration_last_window_deg,
        Absolute(10.0),
    );
    lib.note = format!(
        "largest during the deployment {:.1} deg (the swing behind the vertical after ejection); {:.1} deg after the end",
        k.libration_max_deg, k.libration_after_deg
    );
    let mut speed = check(
        "largest payout speed after the end (m/s), flight < 0.02, aim < 0.1",
        0.0,
        k.final_speed_m_s,
        Absolute(0.1),
    );
    speed.note = format!("largest deployer tension {:.2} N", k.tension_max_n);
    vec![duration, length, lib, speed]
}

fn yes2_case() -> Vec<crate::validation::case::Check> {
    use crate::validation::case::{check, Tolerance::Absolute};
    let (_, _, k) = match fly(Flight::Yes2Stage1, None) {
        Ok(x) => x,
        Err(e) => {
            return vec![not_computed(
                "YES2 stage-1 duration (min)",
                90.0,
                Absolute(15.0),
                &e,
            )]
        }
    };
    let mut length = check(
        "stage-1 length (km), flown 3.4 km",
        3.4,
        k.final_length_m / 1e3,
        Absolute(0.3),
    );
    length.note = "the commanded block at 3.5 km (the planned stage length), not a prediction".to_string();
    let mut duration = check(
        "stage-1 duration (min), planned 90 min",
        90.0,
        k.end_s / 60.0,
        Absolute(15.0),
    );
    duration.note = format!(
        "pull-off tension fitted on the dumbbell to the planned 90 min; line speed at the block {:.2} m/s; run outcome {}",
        k.final_speed_m_s, k.outcome
    );
    let mut lib = check(
        "largest angle from the vertical in the hour after the block (deg), flight: an oscillation of about 10",
        10.0,
        k.libration_after_deg,
        Absolute(5.0),
    );
    lib.note = format!(
        "largest during stage 1 {:.1} deg; over its last 30 min {:.1} deg",
        k.libration_max_deg, k.libration_last_window_deg
    );
    vec![length, duration, lib]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn libration_is_measured_from_the_downward_vertical_and_wrapped() {
        let mk = |theta_deg: f64| FlexSample {
            t_s: 0.0,
            length_deployed_m: 0.0,
            exit_speed_m_s: 0.0,
            distance_ab_m: 0.0,
            theta_deg,
            phi_deg: 0.0,
            tension_a_n: 0.0,
            tension_b_n: 0.0,
            max_strain: 0.0,
            slack_segments: 0,
            nodes: 0,
            energy_j: 0.0,
        };
        for (theta, lib) in [
            (180.0, 0.0),
            (170.0, -10.0),
            (190.0, 10.0),
            (-170.0, 10.0),
            (0.0, -180.0),
        ] {
            assert!((libration_deg(&mk(theta)) - lib).abs() < 1e-12, "{theta}");
        }
    }

    #[test]
    fn both_mission_files_resolve_with_their_laws() {
        let s = Flight::Seds2.mission(None).unwrap();
        assert_eq!(s.short.law.name(), "reference");
        assert!(s.input.drag.is_some() && s.input.j2);
        let y = Flight::Yes2Stage1.mission(None).unwrap();
        // The barberpole resolves to the quadratic law of the exit tension.
        assert_eq!(y.short.law.name(), "quadratic");
        assert_eq!(y.input.length_m, 3500.0);
    }
}
