//! The sub-grid rows and ranges of `design` and `identify`.

use super::csv_bytes;
use crate::short::design::{OperatingRanges, SubGrid};
use serde::Serialize;

/// The operating ranges of `design` and `identify` in display units (summary.json, `--json`).
#[derive(Serialize)]
pub struct RangesOut {
    /// T0 range, mN.
    pub tension_mn: [f64; 2],
    /// mbar range, kg.
    pub mass_kg: [f64; 2],
    /// L'0 range, m/s.
    pub speed_ms: [f64; 2],
}

impl RangesOut {
    /// The ranges `r` (SI) in display units.
    pub fn from(r: &OperatingRanges) -> Self {
        RangesOut {
            tension_mn: [r.tension_n.min * 1e3, r.tension_n.max * 1e3],
            mass_kg: [r.mass_kg.min, r.mass_kg.max],
            speed_ms: [r.speed_m_s.min, r.speed_m_s.max],
        }
    }
}

/// One row of subgrid.csv (`design`, `identify`).
#[derive(Serialize)]
pub struct SubGridRow {
    /// Nondimensional tension T~0.
    pub nd_tension: f64,
    /// Nondimensional deployment speed L~'0.
    pub nd_speed: f64,
    /// Average deployment, %.
    pub ad: f64,
    /// Probability of full deployment, %.
    pub pfd: f64,
    /// IPs that did not finish within the time limit.
    pub did_not_finish: usize,
    /// Whether the point meets the design target.
    pub meets_target: bool,
}

/// subgrid.csv of the sub-grid `sg`, in memory.
pub fn subgrid_csv(sg: &SubGrid) -> std::io::Result<Vec<u8>> {
    csv_bytes(sg.points.iter().map(|p| SubGridRow {
        nd_tension: p.nd_tension,
        nd_speed: p.nd_speed,
        ad: p.ad,
        pfd: p.pfd,
        did_not_finish: p.did_not_finish,
        meets_target: p.meets,
    }))
}
