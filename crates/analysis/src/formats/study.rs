//! The rows of `study`'s study.csv and `--json` output, either model.

use crate::flexible::FlexStudyRow;
use crate::short::study::{Parameter, StudyRow};
use serde::Serialize;

/// One row of `study`'s study.csv and `--json` output.
#[derive(Serialize)]
pub struct StudyCsvRow {
    /// The parameter varied (none for Table 2.1).
    pub varied: Option<Parameter>,
    /// T0, mN.
    pub tension_mn: f64,
    /// mbar, kg.
    pub mass_kg: f64,
    /// L'0, m/s.
    pub speed_ms: f64,
    /// Orbital altitude h, km.
    pub altitude_km: f64,
    /// Tether length Lf, km.
    pub length_km: f64,
    /// Nondimensional tension T~0.
    pub nd_tension: f64,
    /// Nondimensional deployment speed L~'0.
    pub nd_speed: f64,
    /// Average deployment, %.
    pub ad: f64,
    /// Probability of full deployment, %.
    pub pfd: f64,
    /// AD weighted by solid angle, %.
    pub ad_solid_angle: f64,
    /// PFD weighted by solid angle, %.
    pub pfd_solid_angle: f64,
    /// IPs that did not finish within the time limit.
    pub did_not_finish: usize,
    /// IPs held by the brake at the time limit.
    pub held: usize,
    #[serde(skip)]
    /// IPs whose integration failed (not written).
    pub failed: usize,
    /// Table 2.1: the published AD, %.
    pub published_ad: Option<f64>,
    /// Table 2.1: the published PFD, %.
    pub published_pfd: Option<f64>,
    /// Table 2.1: AD minus the published AD.
    pub ad_diff: Option<f64>,
    /// Table 2.1: PFD minus the published PFD.
    pub pfd_diff: Option<f64>,
}

/// The study.csv row of one study mission: the parameter `varied`, Table 2.1's published
/// (AD, PFD) when given.
pub fn study_row(r: &StudyRow, varied: Option<Parameter>, published: Option<(f64, f64)>) -> StudyCsvRow {
    StudyCsvRow {
        varied,
        tension_mn: r.tension_mn,
        mass_kg: r.mass_kg,
        speed_ms: r.speed_ms,
        altitude_km: r.altitude_km,
        length_km: r.length_km,
        nd_tension: r.nd_tension,
        nd_speed: r.nd_speed,
        ad: r.ad,
        pfd: r.pfd,
        ad_solid_angle: r.ad_solid_angle,
        pfd_solid_angle: r.pfd_solid_angle,
        did_not_finish: r.did_not_finish,
        held: r.summary.held,
        failed: r.summary.failed,
        published_ad: published.map(|p| p.0),
        published_pfd: published.map(|p| p.1),
        ad_diff: published.map(|p| r.ad - p.0),
        pfd_diff: published.map(|p| r.pfd - p.1),
    }
}

/// One row of `study --model flexible`'s study.csv and `--json` output: the dumbbell study's columns (`varied` to `held`), then the flexible
/// model's and the dumbbell's of the same mission.
#[derive(Serialize)]
pub struct FlexStudyCsvRow {
    /// The parameter varied.
    pub varied: &'static str,
    /// T0, mN.
    pub tension_mn: f64,
    /// mbar, kg.
    pub mass_kg: f64,
    /// L'0, m/s.
    pub speed_ms: f64,
    /// Orbital altitude h, km.
    pub altitude_km: f64,
    /// Tether length Lf, km.
    pub length_km: f64,
    /// Nondimensional tension T~0.
    pub nd_tension: f64,
    /// Nondimensional deployment speed L~'0.
    pub nd_speed: f64,
    /// Average deployment, %.
    pub ad: f64,
    /// Probability of full deployment, %.
    pub pfd: f64,
    /// AD weighted by solid angle, %.
    pub ad_solid_angle: f64,
    /// PFD weighted by solid angle, %.
    pub pfd_solid_angle: f64,
    /// IPs that did not finish within the time limit.
    pub did_not_finish: usize,
    /// IPs held by the brake at the time limit.
    pub held: usize,
    /// The deployer side's mass ma, kg.
    pub mass_a_kg: f64,
    /// The end body's mass mb, kg.
    pub mass_b_kg: f64,
    /// Tether segments.
    pub segments: usize,
    /// Largest tension over all IPs, N.
    pub max_tension_n: f64,
    /// The dumbbell's AD of the same mission, %.
    pub dumbbell_ad: f64,
    /// The dumbbell's PFD, %.
    pub dumbbell_pfd: f64,
    /// The dumbbell's AD weighted by solid angle, %.
    pub dumbbell_ad_solid_angle: f64,
    /// The dumbbell's PFD weighted by solid angle, %.
    pub dumbbell_pfd_solid_angle: f64,
    /// The dumbbell's IPs that did not finish.
    pub dumbbell_did_not_finish: usize,
    #[serde(skip)]
    /// IPs whose integration failed (not written).
    pub failed: usize,
}

/// The study.csv row of one flexible study mission.
pub fn flex_study_row(r: &FlexStudyRow) -> FlexStudyCsvRow {
    let s = &r.row;
    FlexStudyCsvRow {
        varied: r.varied.name(),
        tension_mn: s.tension_mn,
        mass_kg: s.mass_kg,
        speed_ms: s.speed_ms,
        altitude_km: s.altitude_km,
        length_km: s.length_km,
        nd_tension: s.nd_tension,
        nd_speed: s.nd_speed,
        ad: s.ad,
        pfd: s.pfd,
        ad_solid_angle: s.ad_solid_angle,
        pfd_solid_angle: s.pfd_solid_angle,
        did_not_finish: s.did_not_finish,
        held: s.summary.held,
        mass_a_kg: r.mass_a_kg,
        mass_b_kg: r.mass_b_kg,
        segments: r.segments,
        max_tension_n: r.max_tension_n,
        dumbbell_ad: r.dumbbell.ad,
        dumbbell_pfd: r.dumbbell.pfd,
        dumbbell_ad_solid_angle: r.dumbbell.ad_solid_angle,
        dumbbell_pfd_solid_angle: r.dumbbell.pfd_solid_angle,
        dumbbell_did_not_finish: r.dumbbell.did_not_finish,
        failed: s.summary.failed,
    }
}
