//! The rows of `grid`'s grid.csv and its summary.json (also `merge`'s and the server's).

use super::csv_bytes;
use crate::numfmt::short;
use crate::short::grid::{Axis, GridSpec, Shard};
use crate::short::sweep::{IpGrid, Summary, SweepOptions};
use serde::Serialize;
use tetherdyn_models::short::Brake;

/// One row of grid.csv.
#[derive(Serialize)]
struct GridRow {
    nd_tension: f64,
    nd_speed: f64,
    ad: f64,
    pfd: f64,
    share_0_25: f64,
    share_25_50: f64,
    share_50_75: f64,
    share_75_100: f64,
    share_full: f64,
    did_not_finish: usize,
}

/// One axis in a grid's summary.json.
#[derive(Serialize)]
pub struct AxisOut {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values.
    pub points: usize,
    /// `log` or `linear`.
    pub spacing: &'static str,
    /// The values.
    pub values: Vec<f64>,
}

impl AxisOut {
    fn new(a: &Axis) -> Self {
        Self {
            min: a.min,
            max: a.max,
            points: a.points,
            spacing: if a.log { "log" } else { "linear" },
            values: a.values(),
        }
    }
}

/// The axes in a grid's summary.json.
#[derive(Serialize)]
pub struct Axes {
    /// Rows.
    pub nd_tension: AxisOut,
    /// Columns.
    pub nd_speed: AxisOut,
}

/// One grid point in the `--json` output.
#[derive(Serialize)]
pub struct PointOut {
    /// The point's index (row-major).
    pub index: usize,
    /// Nondimensional tension T~0.
    pub nd_tension: f64,
    /// Nondimensional deployment speed L~'0.
    pub nd_speed: f64,
    /// Average deployment, %.
    pub ad: f64,
    /// Probability of full deployment, %.
    pub pfd: f64,
    /// Shares of the five bands, %.
    pub bands: [f64; 5],
    /// IPs in each band.
    pub band_counts: [usize; 5],
    /// IPs that did not finish within the time limit.
    pub did_not_finish: usize,
    /// AD weighted by solid angle, %.
    pub ad_solid_angle: f64,
    /// PFD weighted by solid angle, %.
    pub pfd_solid_angle: f64,
    /// IPs held by the brake at the time limit.
    pub held: usize,
}

/// A grid's summary.json and (with `points`) its `--json` output.
#[derive(Serialize)]
pub struct GridSummary {
    /// The command that wrote it (`grid`, `merge`).
    pub command: &'static str,
    /// "constant" or "quadratic".
    pub law: &'static str,
    /// The quadratic law's k~, if any.
    pub nd_k: Option<f64>,
    /// The axes.
    pub axes: Axes,
    /// The shard of this output.
    pub shard: Shard,
    /// Points of the whole grid.
    pub points_total: usize,
    /// Points in this output (the shard's, or all).
    pub points_in_output: usize,
    /// Points integrated by this invocation (the others came from the checkpoint or shards).
    pub points_computed: usize,
    /// IPs per point.
    pub ips_per_point: usize,
    /// Trajectories integrated per point (fewer than the IPs with the phi0 mirror symmetry).
    pub trajectories_integrated_per_point: usize,
    /// Total compute time of the points in this output, s: summed over every invocation of a
    /// resumed run (from the checkpoint) and over the shards for merge.
    pub runtime_s: f64,
    /// Compute time of this invocation alone, s (0 for merge).
    pub runtime_invocation_s: f64,
    /// Deployments (IPs x points) in this output.
    pub trajectories: usize,
    /// Deployments per second of `runtime_s`.
    pub trajectories_per_s: f64,
    /// Trajectories integrated in this output.
    pub trajectories_integrated: usize,
    /// Trajectories integrated per second of `runtime_s`.
    pub trajectories_integrated_per_s: f64,
    /// Smallest AD of the points, %.
    pub ad_min: f64,
    /// Largest AD of the points, %.
    pub ad_max: f64,
    /// Points where every IP deploys fully (PFD = 100 %).
    pub points_full_deployment: usize,
    /// Sum of did-not-finish runs over all points in this output.
    pub did_not_finish: usize,
    /// The IPs of every point.
    pub ip_grid: IpGrid,
    /// The sweeps' options.
    pub options: SweepOptions,
    /// The shard folders of a merge.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub merged_from: Option<Vec<String>>,
    /// Every point (the `--json` output).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<PointOut>>,
}

/// What a finished grid computation hands to [`grid_summary`].
pub struct RunInfo {
    /// The command (`grid`, `merge`).
    pub command: &'static str,
    /// Points integrated by this invocation.
    pub points_computed: usize,
    /// Total compute time of all points in the output, s.
    pub runtime_s: f64,
    /// Compute time of this invocation, s.
    pub runtime_invocation_s: f64,
    /// The shard folders of a merge.
    pub merged_from: Option<Vec<String>>,
}

fn rate(n: usize, s: f64) -> f64 {
    if s > 0.0 {
        n as f64 / s
    } else {
        0.0
    }
}

/// The title of a grid (its figures and its report): the tension law and the brake.
pub fn grid_title(spec: &GridSpec) -> String {
    let law = match spec.nd_k {
        None => "constant friction".to_string(),
        Some(k) => format!("quadratic friction, k~ = {}", short(k)),
    };
    match spec.options.brake {
        Brake::Locking => law,
        Brake::StickSlip {
            nd_static_friction: None,
        } => format!("{law}, stick-slip brake (T~s = T~0)"),
        Brake::StickSlip {
            nd_static_friction: Some(v),
        } => format!("{law}, stick-slip brake (T~s = {})", short(v)),
    }
}

/// grid.csv of the points (sorted by index), in memory.
pub fn grid_csv_bytes(spec: &GridSpec, points: &[(usize, Summary)]) -> std::io::Result<Vec<u8>> {
    let all = spec.points();
    let rows = points.iter().map(|(i, s)| GridRow {
        nd_tension: all[*i].nd_tension,
        nd_speed: all[*i].nd_speed,
        ad: s.ad,
        pfd: s.pfd,
        share_0_25: s.bands[0],
        share_25_50: s.bands[1],
        share_50_75: s.bands[2],
        share_75_100: s.bands[3],
        share_full: s.bands[4],
        did_not_finish: s.did_not_finish,
    });
    csv_bytes(rows)
}

/// summary.json of the points (sorted by index), without the points ([`with_points`] adds them).
pub fn grid_summary(
    spec: &GridSpec,
    shard: Shard,
    points: &[(usize, Summary)],
    info: RunInfo,
) -> GridSummary {
    let ips = spec.ips_per_point();
    let per = spec.trajectories_per_point();
    let (mut ad_min, mut ad_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, s) in points {
        ad_min = ad_min.min(s.ad);
        ad_max = ad_max.max(s.ad);
    }
    if points.is_empty() {
        (ad_min, ad_max) = (0.0, 0.0);
    }
    GridSummary {
        command: info.command,
        law: if spec.nd_k.is_some() {
            "quadratic"
        } else {
            "constant"
        },
        nd_k: spec.nd_k,
        axes: Axes {
            nd_tension: AxisOut::new(&spec.nd_tension),
            nd_speed: AxisOut::new(&spec.nd_speed),
        },
        shard,
        points_total: spec.len(),
        points_in_output: points.len(),
        points_computed: info.points_computed,
        ips_per_point: ips,
        trajectories_integrated_per_point: per,
        runtime_s: info.runtime_s,
        runtime_invocation_s: info.runtime_invocation_s,
        trajectories: points.len() * ips,
        trajectories_per_s: rate(points.len() * ips, info.runtime_s),
        trajectories_integrated: points.len() * per,
        trajectories_integrated_per_s: rate(points.len() * per, info.runtime_s),
        ad_min,
        ad_max,
        points_full_deployment: points.iter().filter(|(_, s)| s.pfd >= 100.0).count(),
        did_not_finish: points.iter().map(|(_, s)| s.did_not_finish).sum(),
        ip_grid: spec.ip_grid,
        options: spec.options,
        merged_from: info.merged_from,
        points: None,
    }
}

/// The summary with every point attached (the `--json` output of `grid`).
pub fn with_points(mut summary: GridSummary, spec: &GridSpec, points: &[(usize, Summary)]) -> GridSummary {
    let all = spec.points();
    summary.points = Some(
        points
            .iter()
            .map(|(i, s)| PointOut {
                index: *i,
                nd_tension: all[*i].nd_tension,
                nd_speed: all[*i].nd_speed,
                ad: s.ad,
                pfd: s.pfd,
                bands: s.bands,
                band_counts: s.band_counts,
                did_not_finish: s.did_not_finish,
                ad_solid_angle: s.ad_solid_angle,
                pfd_solid_angle: s.pfd_solid_angle,
                held: s.held,
            })
            .collect(),
    );
    summary
}
