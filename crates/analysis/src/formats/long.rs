//! The rows of `long`'s trajectory.csv, its summary.json, and `long-study`'s summary.csv.

use crate::long::{stress_of, Case, RunResult, Section, Start, StudyRow as LongStudyRow};
use serde::Serialize;

/// One row of `long`'s trajectory.csv.
#[derive(Serialize)]
pub struct TrajectoryRow {
    /// The model's name.
    pub model: &'static str,
    /// Time, s.
    pub t_s: f64,
    /// Time, days.
    pub t_days: f64,
    /// Deployed length, km.
    pub length_km: f64,
    /// Distance of C from the body's centre, km.
    pub r_km: f64,
    /// True anomaly of C, deg.
    pub nu_deg: f64,
    /// Tether angle from the local vertical, deg.
    pub theta_deg: f64,
    /// dR/dt, m/s.
    pub r_rate_m_s: f64,
    /// dnu/dt, deg/s.
    pub nu_rate_deg_s: f64,
    /// dtheta/dt, deg/s.
    pub theta_rate_deg_s: f64,
    /// dL/dt, m/s.
    pub length_rate_m_s: f64,
    /// Altitude of end body A, km.
    pub altitude_a_km: f64,
    /// Altitude of end body B, km.
    pub altitude_b_km: f64,
    /// Angular momentum, kg m^2/s.
    pub angular_momentum_kg_m2_s: f64,
    /// Energy, J.
    pub energy_j: f64,
    /// Specific orbital energy of C, J/kg.
    pub specific_energy_c_j_kg: f64,
    /// Beads deployed (bead model).
    pub beads: usize,
    /// Tension at the deployer (A), N.
    pub tension_deployer_n: f64,
    /// Tension at end body B, N.
    pub tension_end_n: f64,
    /// Largest segment tension, N.
    pub tension_max_n: f64,
    /// Smallest segment tension, N.
    pub tension_min_n: f64,
}

/// The report of one `long` run (its JSON output).
#[derive(Serialize)]
pub struct LongRunReport {
    /// The model's name.
    pub model: &'static str,
    /// The outcome's name.
    pub outcome: &'static str,
    /// Time of the ending event, s.
    pub event_time_s: f64,
    /// The same, days.
    pub event_time_days: f64,
    /// When the full length was reached, s.
    pub full_length_time_s: Option<f64>,
    /// Final deployed length, km.
    pub final_length_km: f64,
    /// Smallest distance of C from the body's centre, km.
    pub r_min_km: f64,
    /// Largest distance, km.
    pub r_max_km: f64,
    /// Final distance, km.
    pub r_final_km: f64,
    /// Largest tether angle from the local vertical, deg.
    pub theta_max_deg: f64,
    /// Lowest altitude of an end body, km.
    pub min_end_altitude_km: f64,
    /// The end body that touched the surface (A or B), if any.
    pub contact_end: Option<char>,
    /// Longitude of the contact, deg.
    pub contact_longitude_deg: Option<f64>,
    /// Speed over the ground at contact, m/s.
    pub contact_ground_speed_m_s: Option<f64>,
    /// Descent speed at contact, m/s.
    pub contact_descent_speed_m_s: Option<f64>,
    /// Relative drift of the angular momentum (a check of the integration).
    pub angular_momentum_rel_drift: f64,
    /// Beads at the end (bead model).
    pub beads_final: usize,
    /// Largest tension, N.
    pub max_tension_n: f64,
    /// When it occurred, s.
    pub max_tension_time_s: f64,
    /// Largest tension at the deployer (A), N.
    pub max_tension_deployer_n: f64,
    /// Largest tension at end body B, N.
    pub max_tension_end_n: f64,
    /// Smallest tension, N.
    pub min_tension_n: f64,
    /// When it occurred, s.
    pub min_tension_time_s: f64,
    /// First time the tether went slack, s.
    pub slack_first_time_s: Option<f64>,
    /// Slack intervals.
    pub slack_intervals: usize,
    /// Total slack time, s.
    pub slack_duration_s: f64,
    /// Tether cross-section, m^2 (with a material or an area).
    pub area_m2: Option<f64>,
    /// Largest stress, Pa.
    pub max_stress_pa: Option<f64>,
    /// The material's strength, Pa.
    pub strength_pa: Option<f64>,
    /// Strength over the largest stress.
    pub safety_factor: Option<f64>,
    /// Integration steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
}

impl LongRunReport {
    /// The report of `r`, with the stress over `section` when one is given.
    pub fn new(r: &RunResult, wall_time_s: f64, section: Option<&Section>) -> Self {
        let t = &r.tension;
        let stress = section.map(|s| stress_of(t, s));
        LongRunReport {
            model: r.model.name(),
            outcome: r.outcome.name(),
            event_time_s: r.event_time_s,
            event_time_days: r.event_time_s / 86_400.0,
            full_length_time_s: r.full_length_time_s,
            final_length_km: r.final_length_m / 1e3,
            r_min_km: r.r_min_m / 1e3,
            r_max_km: r.r_max_m / 1e3,
            r_final_km: r.r_final_m / 1e3,
            theta_max_deg: r.theta_max_rad.to_degrees(),
            min_end_altitude_km: r.min_end_altitude_m / 1e3,
            contact_end: r.contact.map(|c| c.end),
            contact_longitude_deg: r.contact.map(|c| c.longitude_deg),
            contact_ground_speed_m_s: r.contact.map(|c| c.ground_speed_m_s),
            contact_descent_speed_m_s: r.contact.map(|c| c.descent_speed_m_s),
            angular_momentum_rel_drift: r.angular_momentum_rel_drift,
            beads_final: r.beads_final,
            max_tension_n: t.max_n,
            max_tension_time_s: t.max_time_s,
            max_tension_deployer_n: t.max_a_n,
            max_tension_end_n: t.max_b_n,
            min_tension_n: t.min_n,
            min_tension_time_s: t.min_time_s,
            slack_first_time_s: t.slack_first_time_s,
            slack_intervals: t.slack_intervals,
            slack_duration_s: t.slack_duration_s,
            area_m2: section.map(|s| s.area_m2),
            max_stress_pa: stress.map(|s| s.max_stress_pa),
            strength_pa: section.and_then(|s| s.strength_pa),
            safety_factor: stress.and_then(|s| s.safety_factor),
            steps: r.steps,
            rhs_evals: r.rhs_evals,
            wall_time_s,
        }
    }
}

/// The rows of trajectory.csv of one run (its samples).
pub fn trajectory_rows(r: &RunResult) -> Vec<TrajectoryRow> {
    r.samples
        .iter()
        .map(|s| TrajectoryRow {
            model: r.model.name(),
            t_s: s.t_s,
            t_days: s.t_s / 86_400.0,
            length_km: s.length_m / 1e3,
            r_km: s.r_m / 1e3,
            nu_deg: s.nu_rad.to_degrees(),
            theta_deg: s.theta_rad.to_degrees(),
            r_rate_m_s: s.r_rate_m_s,
            nu_rate_deg_s: s.nu_rate_rad_s.to_degrees(),
            theta_rate_deg_s: s.theta_rate_rad_s.to_degrees(),
            length_rate_m_s: s.length_rate_m_s,
            altitude_a_km: s.altitude_a_m / 1e3,
            altitude_b_km: s.altitude_b_m / 1e3,
            angular_momentum_kg_m2_s: s.angular_momentum_kg_m2_s,
            energy_j: s.energy_j,
            specific_energy_c_j_kg: s.specific_energy_c_j_kg,
            beads: s.beads,
            tension_deployer_n: s.tension_a_n,
            tension_end_n: s.tension_b_n,
            tension_max_n: s.tension_max_n,
            tension_min_n: s.tension_min_n,
        })
        .collect()
}

/// One row of `long-study`'s summary.csv.
#[derive(Serialize)]
pub struct LongStudyCsvRow {
    /// Position in the study (mass ratio slowest, then speed, e, altitude, theta).
    pub index: usize,
    /// The model's name.
    pub model: &'static str,
    /// Mass ratio m~.
    pub mass_ratio: f64,
    /// Deployment rate L'0, m/s.
    pub speed_m_s: f64,
    /// Eccentricity of C's initial orbit.
    pub eccentricity: f64,
    /// Starting altitude, km.
    pub altitude_km: f64,
    /// Initial tether angle theta(0), deg.
    pub theta0_deg: f64,
    /// The outcome's name.
    pub outcome: &'static str,
    /// Time of the ending event, s.
    pub event_time_s: f64,
    /// The same, days.
    pub event_time_days: f64,
    /// When the full length was reached, s.
    pub full_length_time_s: Option<f64>,
    /// Final deployed length, km.
    pub final_length_km: f64,
    /// Smallest distance of C from the body's centre, km.
    pub r_min_km: f64,
    /// Largest distance, km.
    pub r_max_km: f64,
    /// Final distance, km.
    pub r_final_km: f64,
    /// Largest tether angle from the local vertical, deg.
    pub theta_max_deg: f64,
    /// Lowest altitude of an end body, km.
    pub min_end_altitude_km: f64,
    /// Longitude of a surface contact, deg.
    pub contact_longitude_deg: Option<f64>,
    /// Speed over the ground at contact, m/s.
    pub contact_ground_speed_m_s: Option<f64>,
    /// Integration steps.
    pub steps: usize,
}

/// The summary.csv row of one case of a long-tether study.
pub fn long_study_row(r: &LongStudyRow) -> LongStudyCsvRow {
    let (c, x) = (&r.case, &r.result);
    LongStudyCsvRow {
        index: r.index,
        model: x.model.name(),
        mass_ratio: c.mass_ratio,
        speed_m_s: c.speed_m_s,
        eccentricity: c.eccentricity,
        altitude_km: c.altitude_m / 1e3,
        theta0_deg: c.theta0_rad.to_degrees(),
        outcome: x.outcome.name(),
        event_time_s: x.event_time_s,
        event_time_days: x.event_time_s / 86_400.0,
        full_length_time_s: x.full_length_time_s,
        final_length_km: x.final_length_m / 1e3,
        r_min_km: x.r_min_m / 1e3,
        r_max_km: x.r_max_m / 1e3,
        r_final_km: x.r_final_m / 1e3,
        theta_max_deg: x.theta_max_rad.to_degrees(),
        min_end_altitude_km: x.min_end_altitude_m / 1e3,
        contact_longitude_deg: x.contact.map(|k| k.longitude_deg),
        contact_ground_speed_m_s: x.contact.map(|k| k.ground_speed_m_s),
        steps: x.steps,
    }
}

/// summary.json and the `--json` output of `long`: the first (or only) run's figures at the top
/// level, every run, the case's main parameters and the output folder.
#[derive(Serialize)]
pub struct LongReport<'a> {
    /// The first (or only) run's figures at the top level.
    #[serde(flatten)]
    first: &'a LongRunReport,
    runs: &'a [LongRunReport],
    case: CaseEcho<'a>,
    out_dir: String,
}

/// The case's main parameters, echoed in the report.
#[derive(Serialize)]
struct CaseEcho<'a> {
    body: &'a str,
    mass_kg: f64,
    mass_ratio: f64,
    speed_m_s: f64,
    initial_length_m: f64,
    final_length_km: f64,
    altitude_km: f64,
    eccentricity: f64,
    start: &'static str,
    theta0_deg: f64,
    duration_s: Option<f64>,
    linear_density_kg_m: f64,
    bead_spacing_km: f64,
    material: Option<&'a str>,
    area_m2: Option<f64>,
    /// "area" (given) or "linear-density/density".
    area_from: Option<&'static str>,
}

impl<'a> LongReport<'a> {
    /// The report of the runs `reports` (at least one) of the case `base` (its cross-section
    /// `section`, if any), written into `out_dir`.
    pub fn new(
        reports: &'a [LongRunReport],
        base: &'a Case,
        section: Option<&'a Section>,
        out_dir: String,
    ) -> Self {
        LongReport {
            first: &reports[0],
            runs: reports,
            case: CaseEcho {
                body: &base.body.name,
                mass_kg: base.mass_kg,
                mass_ratio: base.mass_ratio,
                speed_m_s: base.speed_m_s,
                initial_length_m: base.initial_length_m,
                final_length_km: base.final_length_m / 1e3,
                altitude_km: base.altitude_m / 1e3,
                eccentricity: base.eccentricity,
                start: if base.start == Start::Perigee {
                    "perigee"
                } else {
                    "apogee"
                },
                theta0_deg: base.theta0_rad.to_degrees(),
                duration_s: base.duration_s,
                linear_density_kg_m: base.linear_density_kg_m,
                bead_spacing_km: base.bead_spacing_m / 1e3,
                material: section.and_then(|s| s.material.as_deref()),
                area_m2: section.map(|s| s.area_m2),
                area_from: section.map(|s| s.area_from),
            },
            out_dir,
        }
    }
}
