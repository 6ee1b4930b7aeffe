//! The output formats that more than one front end writes: the rows of `map`'s ips.csv and its
//! summary.json (either model, whole or one shard), the rows of `grid`'s grid.csv and its
//! summary.json, the sub-grid and ranges of `design` and `identify`, and the trajectory rows
//! and run report of `long`. The CLI writes them into run folders, the server serves them (so a download from
//! the page is byte for byte the CLI's file), and Python can write the same files.
//!
//! CSV and JSON keep Rust's round-trip float formatting (serde), so that a file read back gives
//! the same numbers bit for bit.

use crate::flexible::FlexStudyRow;
use crate::long::{stress_of, Case, RunResult, Section, Start, StudyRow as LongStudyRow};
use crate::map::MapResult;
use crate::mission::Resolved;
use crate::numfmt::short;
use crate::short::design::{OperatingRanges, SubGrid};
use crate::short::grid::{Axis, GridSpec, Shard};
use crate::short::study::{Parameter, StudyRow};
use crate::short::sweep::{IpGrid, IpResult, Summary, Sweep, SweepOptions};
use serde::{Deserialize, Serialize};
use tetherdyn_models::short::{Brake, DimMission, TensionLaw};

/// Serialises rows to CSV in memory (then written atomically by the caller).
pub fn csv_bytes<T: Serialize>(rows: impl IntoIterator<Item = T>) -> std::io::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(std::io::Error::other)?;
    }
    w.into_inner()
        .map_err(|e| std::io::Error::other(format!("csv: {e}")))
}

/// One row of ips.csv.
#[derive(Serialize)]
pub struct IpRow {
    /// The IP's in-plane angle, deg.
    pub theta0_deg: f64,
    /// The IP's out-of-plane angle, deg.
    pub phi0_deg: f64,
    /// Final deployed length, m (dimensional missions only).
    pub final_length_m: Option<f64>,
    /// Final deployed length over the full length.
    pub final_length_fraction: f64,
    /// The outcome's name (`full`, `stopped`, ...).
    pub outcome: &'static str,
    /// Stop time, s (dimensional missions only).
    pub stop_time_s: Option<f64>,
    /// Nondimensional stop time.
    pub stop_time_nd: f64,
    /// Integration steps.
    pub steps: u32,
}

/// summary.json and the `--json` output of a dumbbell map.
#[derive(Serialize)]
pub struct MapSummary<'a> {
    /// The dimensional mission, if any.
    pub mission: Option<&'a DimMission>,
    /// The mission's label.
    pub label: &'a str,
    /// The tension law.
    pub law: TensionLaw,
    /// Nondimensional tension T~0.
    pub nd_tension: f64,
    /// Nondimensional deployment speed L~'0.
    pub nd_speed: f64,
    /// Average deployment, %.
    pub ad: f64,
    /// Probability of full deployment, %.
    pub pfd: f64,
    /// AD and PFD with each IP weighted by the solid angle of its initial directions.
    pub ad_solid_angle: f64,
    /// PFD weighted by solid angle, %.
    pub pfd_solid_angle: f64,
    /// Shares of the five bands in percent: [0,25), [25,50), [50,75), [75,100) %, full.
    pub bands: [f64; 5],
    /// IPs in each band.
    pub band_counts: [usize; 5],
    /// IPs that did not finish within the time limit.
    pub did_not_finish: usize,
    /// Stick-slip brake: IPs held by the brake at the time limit (in their length bands).
    pub held: usize,
    /// IPs whose integration failed (only with --keep-going; otherwise the run is an error).
    pub failed: usize,
    /// IPs that graze L~' = 0 (closest approach within 1e-6): no tolerance settles their outcome.
    pub grazing: usize,
    /// The brake's name.
    pub brake: &'a str,
    /// Number of IPs.
    pub n_ips: usize,
    /// Trajectories integrated (fewer than the IPs with the phi0 mirror symmetry).
    pub trajectories_integrated: usize,
    /// The IPs.
    pub ip_grid: IpGrid,
    /// The sweep's options.
    pub options: SweepOptions,
    /// Compute time, s.
    pub runtime_s: f64,
}

impl<'a> MapSummary<'a> {
    /// The summary of sweep `sw` of mission `m` over `grid` with `opts` (its brake the mission's),
    /// which took `runtime_s`.
    pub fn new(m: &'a Resolved, sw: &Sweep, grid: IpGrid, opts: SweepOptions, runtime_s: f64) -> Self {
        let s = &sw.summary;
        MapSummary {
            mission: m.dim.as_ref(),
            label: &m.label,
            law: m.law,
            nd_tension: m.nd.nd_tension,
            nd_speed: m.nd.nd_speed,
            ad: s.ad,
            pfd: s.pfd,
            ad_solid_angle: s.ad_solid_angle,
            pfd_solid_angle: s.pfd_solid_angle,
            bands: s.bands,
            band_counts: s.band_counts,
            did_not_finish: s.did_not_finish,
            held: s.held,
            failed: s.failed,
            grazing: s.grazing,
            brake: opts.brake.name(),
            n_ips: s.n_ips,
            trajectories_integrated: sw.trajectories,
            ip_grid: grid,
            options: opts,
            runtime_s,
        }
    }
}

/// The rows of ips.csv for IP results `ips` (a whole sweep's or a shard's), in their order.
pub fn ip_rows<'s>(ips: &'s [IpResult], dim: Option<&DimMission>) -> impl Iterator<Item = IpRow> + 's {
    let omega = dim.map(|d| d.orbital_rate());
    let length_m = dim.map(|d| d.length_m);
    ips.iter().map(move |ip| IpRow {
        theta0_deg: ip.theta0_deg,
        phi0_deg: ip.phi0_deg,
        final_length_m: length_m.map(|l| ip.end.final_fraction * l),
        final_length_fraction: ip.end.final_fraction,
        outcome: ip.end.outcome.as_str(),
        stop_time_s: omega.map(|w| ip.end.stop_time / w),
        stop_time_nd: ip.end.stop_time,
        steps: ip.end.steps,
    })
}

/// ips.csv of IP results `ips` (a whole sweep's or a shard's), in memory.
pub fn ips_csv_bytes(ips: &[IpResult], dim: Option<&DimMission>) -> std::io::Result<Vec<u8>> {
    csv_bytes(ip_rows(ips, dim))
}

/// What a map's outputs say about its mission besides the results: everything summary.json and
/// the report hold that the IPs do not decide (also the head of a sharded map's manifest,
/// [`crate::resume::map::Manifest`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum MapHead {
    /// The dumbbell model.
    Dumbbell(DumbbellHead),
    /// The flexible tether.
    Flexible(FlexHead),
}

/// The head of a dumbbell map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DumbbellHead {
    /// The dimensional mission, if any.
    pub mission: Option<DimMission>,
    /// The mission's label.
    pub label: String,
    /// The tension law.
    pub law: TensionLaw,
    /// Nondimensional tension T~0.
    pub nd_tension: f64,
    /// Nondimensional deployment speed L~'0.
    pub nd_speed: f64,
    /// The brake's name.
    pub brake: String,
    /// The IPs.
    pub ip_grid: IpGrid,
    /// The sweep's options.
    pub options: SweepOptions,
}

/// The head of a flexible map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FlexHead {
    /// The dumbbell mission of the same masses, law, speed, length and orbit (ips.csv's lengths
    /// and times).
    pub dim: DimMission,
    /// The mission's label.
    pub label: String,
    /// The body's constants, as the report shows them.
    pub constants: String,
    /// The tension law, as the report names it.
    pub law: String,
    /// Tether segments.
    pub segments: usize,
    /// Mass of end body A, kg.
    pub mass_a_kg: f64,
    /// Mass of end body B, kg.
    pub mass_b_kg: f64,
    /// Reduced mass, kg.
    pub mbar_kg: f64,
    /// Nondimensional tension T~0.
    pub nd_tension: f64,
    /// Nondimensional deployment speed L~'0.
    pub nd_speed: f64,
    /// The IPs.
    pub ip_grid: IpGrid,
    /// The runs' time limit, s (the did-not-finish warning).
    pub max_duration_s: f64,
}

impl MapHead {
    /// The model's name as `--model` spells it.
    pub fn model(&self) -> &'static str {
        match self {
            MapHead::Dumbbell(_) => "dumbbell",
            MapHead::Flexible(_) => "flexible",
        }
    }

    /// The IPs.
    pub fn ip_grid(&self) -> &IpGrid {
        match self {
            MapHead::Dumbbell(h) => &h.ip_grid,
            MapHead::Flexible(h) => &h.ip_grid,
        }
    }

    /// The mission's label.
    pub fn label(&self) -> &str {
        match self {
            MapHead::Dumbbell(h) => &h.label,
            MapHead::Flexible(h) => &h.label,
        }
    }

    /// The dimensional mission (lengths and times of ips.csv), if any.
    pub fn dim(&self) -> Option<&DimMission> {
        match self {
            MapHead::Dumbbell(h) => h.mission.as_ref(),
            MapHead::Flexible(h) => Some(&h.dim),
        }
    }
}

/// summary.json and the `--json` line of `map --model flexible`.
#[derive(Serialize)]
pub struct FlexMapSummary<'a> {
    model: &'static str,
    label: &'a str,
    constants: &'a str,
    law: &'a str,
    segments: usize,
    mass_a_kg: f64,
    mass_b_kg: f64,
    mbar_kg: f64,
    nd_tension: f64,
    nd_speed: f64,
    ad: f64,
    pfd: f64,
    ad_solid_angle: f64,
    pfd_solid_angle: f64,
    bands: [f64; 5],
    band_counts: [usize; 5],
    did_not_finish: usize,
    failed: usize,
    n_ips: usize,
    max_tension_n: f64,
    ip_grid: IpGrid,
    runtime_s: f64,
}

/// summary.json of a whole map, either model.
#[derive(Serialize)]
#[serde(untagged)]
pub enum MapReport<'a> {
    /// The dumbbell model's.
    Dumbbell(MapSummary<'a>),
    /// The flexible tether's.
    Flexible(FlexMapSummary<'a>),
}

/// The summary of a whole map: its head, its result, its compute time.
pub fn map_report<'a>(head: &'a MapHead, r: &MapResult, runtime_s: f64) -> MapReport<'a> {
    let s = &r.sweep.summary;
    match head {
        MapHead::Dumbbell(h) => MapReport::Dumbbell(MapSummary {
            mission: h.mission.as_ref(),
            label: &h.label,
            law: h.law,
            nd_tension: h.nd_tension,
            nd_speed: h.nd_speed,
            ad: s.ad,
            pfd: s.pfd,
            ad_solid_angle: s.ad_solid_angle,
            pfd_solid_angle: s.pfd_solid_angle,
            bands: s.bands,
            band_counts: s.band_counts,
            did_not_finish: s.did_not_finish,
            held: s.held,
            failed: s.failed,
            grazing: s.grazing,
            brake: &h.brake,
            n_ips: s.n_ips,
            trajectories_integrated: r.sweep.trajectories,
            ip_grid: h.ip_grid,
            options: h.options,
            runtime_s,
        }),
        MapHead::Flexible(h) => MapReport::Flexible(FlexMapSummary {
            model: "flexible",
            label: &h.label,
            constants: &h.constants,
            law: &h.law,
            segments: h.segments,
            mass_a_kg: h.mass_a_kg,
            mass_b_kg: h.mass_b_kg,
            mbar_kg: h.mbar_kg,
            nd_tension: h.nd_tension,
            nd_speed: h.nd_speed,
            ad: s.ad,
            pfd: s.pfd,
            ad_solid_angle: s.ad_solid_angle,
            pfd_solid_angle: s.pfd_solid_angle,
            bands: s.bands,
            band_counts: s.band_counts,
            did_not_finish: s.did_not_finish,
            failed: s.failed,
            n_ips: s.n_ips,
            max_tension_n: r.max_tension_n.unwrap_or(0.0),
            ip_grid: h.ip_grid,
            runtime_s,
        }),
    }
}

/// summary.json (and the `--json` line) of one shard of a map (N > 1): what it holds and what it
/// cost; AD, PFD and the figures come with the merge.
#[derive(Serialize)]
pub struct ShardSummary<'a> {
    /// The command that wrote it (`map`).
    pub command: &'static str,
    /// The model's name.
    pub model: &'static str,
    /// The mission's label.
    pub label: &'a str,
    /// The shard.
    pub shard: Shard,
    /// IPs of the whole map.
    pub ips_total: usize,
    /// IPs in this output (the shard's).
    pub ips_in_output: usize,
    /// IPs integrated by this invocation (the others came from the checkpoint).
    pub ips_computed: usize,
    /// IPs of the shard that did not finish within the time limit.
    pub did_not_finish: usize,
    /// IPs of the shard whose integration failed.
    pub failed: usize,
    /// Compute time of the shard's IPs over every invocation (resumes), s.
    pub runtime_s: f64,
    /// Compute time of this invocation, s.
    pub runtime_invocation_s: f64,
}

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
