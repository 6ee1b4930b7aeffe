//! The rows of `map`'s ips.csv and its summary.json (either model, whole or one shard), and the
//! map's head.

use super::csv_bytes;
use crate::map::MapResult;
use crate::mission::Resolved;
use crate::short::grid::Shard;
use crate::short::sweep::{IpGrid, IpResult, Sweep, SweepOptions};
use serde::{Deserialize, Serialize};
use tetherdyn_models::short::{DimMission, TensionLaw};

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
