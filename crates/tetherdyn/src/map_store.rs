//! The map run's files, shared by `map` and `merge`: what a map writes (ips.csv, summary.json,
//! the figures) from its head (the mission's description, [`MapHead`]) and its result, the text
//! report, and for a sharded or resumable map (`map --shard K/N`) the manifest (the head and the
//! computation's fingerprint, floats as bit patterns) beside the checkpoint of finished IPs (the
//! library's checksummed line format, `tetherdyn_analysis::short::checkpoint`, one line per IP).

use crate::formats::{ips_csv_bytes, MapSummary};
use crate::grid_store::{exact, inexact, spec_difference};
use crate::input_bail;
use crate::output::{num, num_sig, write_atomic};
use crate::{errln, outln};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;
use tetherdyn_analysis::map::{IpEnd, MapResult, MapSpec};
use tetherdyn_analysis::mission::body_constants;
use tetherdyn_analysis::short::checkpoint::Finished;
use tetherdyn_analysis::short::grid::Shard;
use tetherdyn_analysis::short::sweep::{IpGrid, Summary, Sweep, SweepOptions, BAND_LABELS};
use tetherdyn_figures::figures::deployment_maps;
use tetherdyn_models::short::{DimMission, TensionLaw};

/// Name of the manifest file in a sharded map's output folder.
pub const MANIFEST: &str = "map_manifest.json";
/// Name of the checkpoint file (as for grids).
pub use crate::grid_store::CHECKPOINT;
const FORMAT: &str = "tetherdyn-map-1";

/// What a map's outputs say about its mission besides the results: everything summary.json and
/// the report hold that the IPs do not decide.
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
    pub mission: Option<DimMission>,
    pub label: String,
    pub law: TensionLaw,
    pub nd_tension: f64,
    pub nd_speed: f64,
    pub brake: String,
    pub ip_grid: IpGrid,
    pub options: SweepOptions,
}

/// The head of a flexible map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FlexHead {
    /// The dumbbell mission of the same masses, law, speed, length and orbit (ips.csv's lengths
    /// and times).
    pub dim: DimMission,
    pub label: String,
    pub constants: String,
    pub law: String,
    pub segments: usize,
    pub mass_a_kg: f64,
    pub mass_b_kg: f64,
    pub mbar_kg: f64,
    pub nd_tension: f64,
    pub nd_speed: f64,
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
pub enum Report<'a> {
    Dumbbell(MapSummary<'a>),
    Flexible(FlexMapSummary<'a>),
}

/// The summary of a whole map: its head, its result, its compute time.
pub fn report<'a>(head: &'a MapHead, r: &MapResult, runtime_s: f64) -> Report<'a> {
    let s = &r.sweep.summary;
    match head {
        MapHead::Dumbbell(h) => Report::Dumbbell(MapSummary {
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
        MapHead::Flexible(h) => Report::Flexible(FlexMapSummary {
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

/// The files a whole map writes into its folder (for an [`crate::output::OutputGuard`]).
pub fn output_files(svg: bool) -> Vec<String> {
    let mut v = vec!["ips.csv".to_string(), "summary.json".to_string()];
    for f in ["deployment_map", "deployment_surface"] {
        v.push(format!("{f}.png"));
        if svg {
            v.push(format!("{f}.svg"));
        }
    }
    v
}

/// Writes the files of a whole map: ips.csv, summary.json, the figures.
pub fn write_outputs(dir: &Path, head: &MapHead, r: &MapResult, runtime_s: f64, svg: bool) -> Result<()> {
    write_atomic(&dir.join("ips.csv"), &ips_csv_bytes(&r.sweep.ips, head.dim())?)?;
    let json = serde_json::to_string_pretty(&report(head, r, runtime_s))?;
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    deployment_maps(dir, "deployment", &r.sweep, head.label(), svg)
}

/// The warnings of a whole map: IPs that did not finish within the time limit.
pub fn warn_did_not_finish(head: &MapHead, s: &Summary) -> Result<()> {
    if s.did_not_finish == 0 {
        return Ok(());
    }
    match head {
        MapHead::Dumbbell(h) => errln!(
            "warning: {} of {} IPs did not finish within the time limit t~ = {}: they are in no band, \
             count in AD at their length at the limit, and are red in the map; raise --time-limit",
            s.did_not_finish,
            s.n_ips,
            h.options.t_max
        ),
        MapHead::Flexible(h) => errln!(
            "warning: {} of {} IPs did not finish within max-duration {} s: they are in no band and count in AD at their length then; raise --max-duration",
            s.did_not_finish,
            s.n_ips,
            h.max_duration_s
        ),
    }
}

/// The first IP whose integration failed, as the failure message names it.
pub fn first_failed(sw: &Sweep) -> String {
    sw.ips
        .iter()
        .find(|r| r.end.outcome == tetherdyn_analysis::short::sweep::Outcome::Failed)
        .map(|r| format!("theta0 = {} deg, phi0 = {} deg", r.theta0_deg, r.phi0_deg))
        .unwrap_or_default()
}

/// Prints the AD/PFD report of one sweep.
pub fn print_summary(label: &str, nd_t: f64, nd_v: f64, s: &Summary) -> Result<()> {
    outln!("mission   {label}")?;
    outln!(
        "nondim    T~0 = {}, L~'0 = {}",
        num_sig(nd_t, 6, 4),
        num_sig(nd_v, 6, 4)
    )?;
    outln!("AD        {} %", num_sig(s.ad, 2, 2))?;
    outln!("PFD       {} %", num(s.pfd, 2))?;
    outln!(
        "solid angle  AD {} %, PFD {} % (each IP weighted by its share of the directions)",
        num_sig(s.ad_solid_angle, 2, 2),
        num(s.pfd_solid_angle, 2)
    )?;
    outln!("band        IPs   share")?;
    for ((label, count), share) in BAND_LABELS.iter().zip(s.band_counts).zip(s.bands) {
        outln!("{label:<10} {count:>5} {:>6} %", num(share, 2))?;
    }
    outln!("did not finish: {} of {} IPs", s.did_not_finish, s.n_ips)?;
    if s.failed > 0 {
        outln!(
            "integration failed: {} of {} IPs (--keep-going)",
            s.failed,
            s.n_ips
        )?;
    }
    if s.grazing > 0 {
        outln!(
            "grazing: {} of {} IPs come within 1e-6 of L~' = 0 (no tolerance settles their outcome)",
            s.grazing,
            s.n_ips
        )?;
    }
    if s.held > 0 {
        outln!(
            "held by the brake at the time limit: {} of {} IPs (in their length bands)",
            s.held,
            s.n_ips
        )?;
    }
    Ok(())
}

/// Prints the text report of a whole map (or its `--json` line).
pub fn print_report(dir: &Path, head: &MapHead, r: &MapResult, runtime_s: f64, json: bool) -> Result<()> {
    if json {
        return outln!("{}", serde_json::to_string(&report(head, r, runtime_s))?);
    }
    let s = &r.sweep.summary;
    match head {
        MapHead::Dumbbell(h) => {
            let constants = match &h.mission {
                None => "none (nondimensional mission)".to_string(),
                Some(d) => body_constants(&d.body, false),
            };
            outln!("constants {constants}")?;
            print_summary(&h.label, h.nd_tension, h.nd_speed, s)?;
            outln!(
                "runtime   {} s for {} IPs ({} trajectories integrated)",
                num(runtime_s, 3),
                s.n_ips,
                r.sweep.trajectories
            )?;
        }
        MapHead::Flexible(h) => {
            outln!("constants {}", h.constants)?;
            outln!("model     flexible, {} segments, law {}", h.segments, h.law)?;
            print_summary(&h.label, h.nd_tension, h.nd_speed, s)?;
            outln!(
                "max tension {} N (over all IPs)",
                num_sig(r.max_tension_n.unwrap_or(0.0), 5, 3)
            )?;
            outln!("runtime   {} s for {} IPs", num(runtime_s, 3), s.n_ips)?;
        }
    }
    outln!(
        "wrote     {}/ips.csv, summary.json, deployment_map.png, deployment_surface.png",
        dir.display()
    )
}

/// summary.json (and the `--json` line) of one shard of a map (N > 1): what it holds and what it
/// cost; AD, PFD and the figures come with `tetherdyn merge`.
#[derive(Serialize)]
pub struct ShardSummary<'a> {
    pub command: &'static str,
    pub model: &'static str,
    pub label: &'a str,
    pub shard: Shard,
    pub ips_total: usize,
    /// IPs in this output (the shard's).
    pub ips_in_output: usize,
    /// IPs integrated by this invocation (the others came from the checkpoint).
    pub ips_computed: usize,
    pub did_not_finish: usize,
    pub failed: usize,
    /// Compute time of the shard's IPs over every invocation (resumes), s.
    pub runtime_s: f64,
    /// Compute time of this invocation, s.
    pub runtime_invocation_s: f64,
}

/// The manifest of a sharded map's folder.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    /// The map's head, readable (floats in decimal).
    pub head: MapHead,
    /// The same with every float as `"f64:<hex bits>"`: the one read back by resume and merge.
    pub head_exact: Value,
    /// The computation's fingerprint (`MapSpec::fingerprint`): every setting that decides an IP's
    /// end, each float in its shortest round-trip form.
    pub spec: String,
    pub shard: Shard,
    pub ips_total: usize,
    pub ips_in_shard: usize,
    /// Distinct trajectories of the whole map (`MapSpec::trajectories`).
    pub trajectories: usize,
}

impl Manifest {
    pub fn new(head: &MapHead, spec: &MapSpec, shard: Shard) -> Result<Self> {
        Ok(Self {
            format: FORMAT.to_string(),
            head: head.clone(),
            head_exact: exact(serde_json::to_value(head)?),
            spec: spec.fingerprint(),
            shard,
            ips_total: spec.len(),
            ips_in_shard: shard.indices(spec.len()).len(),
            trajectories: spec.trajectories(),
        })
    }

    /// The bit-exact head.
    pub fn exact_head(&self) -> Result<MapHead> {
        Ok(serde_json::from_value(inexact(self.head_exact.clone())?)?)
    }

    /// Where this manifest's map differs from `other`'s (head or computation), readable; `None`
    /// when they are the same map.
    pub fn difference(&self, other: &Manifest) -> Result<Option<String>> {
        let a = exact(serde_json::to_value(self.exact_head()?)?);
        let b = exact(serde_json::to_value(other.exact_head()?)?);
        if let Some(d) = spec_difference(&a, &b) {
            return Ok(Some(d));
        }
        Ok(fingerprint_difference(&self.spec, &other.spec))
    }
}

/// The first place where two fingerprints differ, with a little context of each.
fn fingerprint_difference(a: &str, b: &str) -> Option<String> {
    if a == b {
        return None;
    }
    let at = a
        .char_indices()
        .zip(b.chars())
        .find(|((_, x), y)| x != y)
        .map(|((i, _), _)| i)
        .unwrap_or(a.len().min(b.len()));
    // From the start of the field (`name: value`) that holds the difference.
    let head = &a[..at];
    let start = [
        head.rfind(", ").map(|i| i + 2),
        head.rfind("{ ").map(|i| i + 2),
        head.rfind('(').map(|i| i + 1),
    ]
    .into_iter()
    .flatten()
    .max()
    .unwrap_or(0);
    let excerpt = |s: &str| -> String { s.get(start..).unwrap_or("").chars().take(48).collect() };
    Some(format!("settings: '{}...' vs '{}...'", excerpt(a), excerpt(b)))
}

/// Reads `DIR/map_manifest.json`; an input error naming `field` when it is missing or unreadable.
pub fn read_manifest_for(dir: &Path, field: &str) -> Result<Manifest> {
    crate::grid_store::read_manifest_file(
        dir,
        MANIFEST,
        "a sharded map's output folder",
        field,
        FORMAT,
        |m: &Manifest| &m.format,
    )
}

/// Reads a map checkpoint: the valid IPs (first of each index kept) and the number of lines
/// dropped (torn last line, damage). A missing file has no IPs.
pub fn read_checkpoint(path: &Path) -> Result<(Vec<Finished<IpEnd>>, usize)> {
    match std::fs::read(path) {
        Ok(b) => Ok(tetherdyn_analysis::short::checkpoint::parse_lines(&b)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok((Vec::new(), 0)),
        Err(e) => Err(e).with_context(|| format!("cannot read {}", path.display())),
    }
}

/// Refuses an `--out` folder that is neither new nor empty (a sharded map is continued only with
/// `--resume`): nothing of another run is ever overwritten.
pub fn refuse_used_out(d: &Path, resume_hint: bool) -> Result<()> {
    crate::output::check_out_with(d, |d| {
        if d.join(MANIFEST).exists() {
            if resume_hint {
                input_bail!(
                    "out: {} already holds a sharded map ({MANIFEST}); continue it with --resume or choose another folder",
                    d.display()
                );
            }
            input_bail!(
                "out: {} already holds a sharded map ({MANIFEST}); choose another folder",
                d.display()
            );
        }
        Ok(())
    })
}
