//! The grid run's file store, shared by `grid` and `merge`: the manifest (the exact spec, floats
//! as bit patterns), the checkpoint file of finished points (the library's checksummed line format,
//! `tetherdyn_analysis::short::checkpoint`), the output files (grid.csv, summary.json, figures) and the text report.

use crate::error::input;
use crate::input_bail;
use crate::output::{csv_bytes, num, num_sig, short, write_atomic};
use crate::{errln, outln};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;
use tetherdyn_analysis::short::grid::{Axis, GridResult, GridSpec, Shard};
use tetherdyn_analysis::short::sweep::{IpGrid, Summary, SweepOptions};
use tetherdyn_figures::heatmap::{grid_figures, grid_title as figure_title};

/// Name of the manifest file in a grid output folder.
pub const MANIFEST: &str = "grid_manifest.json";
/// Name of the checkpoint file.
pub const CHECKPOINT: &str = "checkpoint.jsonl";
const FORMAT: &str = "tetherdyn-grid-1";

/// The manifest of a grid output folder.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    /// The spec, readable (floats in decimal).
    pub spec: GridSpec,
    /// The same spec with every float as `"f64:<hex bits>"`: the one used on resume and merge.
    pub spec_exact: Value,
    pub shard: Shard,
    pub points_total: usize,
    pub points_in_shard: usize,
}

impl Manifest {
    pub fn new(spec: &GridSpec, shard: Shard) -> Result<Self> {
        Ok(Self {
            format: FORMAT.to_string(),
            spec: *spec,
            spec_exact: exact(serde_json::to_value(spec)?),
            shard,
            points_total: spec.len(),
            points_in_shard: shard.indices(spec.len()).len(),
        })
    }

    /// The bit-exact spec.
    pub fn exact_spec(&self) -> Result<GridSpec> {
        Ok(serde_json::from_value(inexact(self.spec_exact.clone())?)?)
    }

    /// The exact spec read back and written again, so that fields added since the manifest was
    /// written (the brake) appear with their defaults and compare equal to a run that gives them so.
    pub fn normalized_exact(&self) -> Result<Value> {
        Ok(exact(serde_json::to_value(self.exact_spec()?)?))
    }
}

/// Replaces every float of a JSON value by `"f64:<16 hex digits>"` of its bits.
pub fn exact(v: Value) -> Value {
    match v {
        Value::Number(n) if n.is_f64() => {
            Value::String(format!("f64:{:016x}", n.as_f64().unwrap_or(0.0).to_bits()))
        }
        Value::Array(a) => Value::Array(a.into_iter().map(exact).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, exact(v))).collect()),
        other => other,
    }
}

/// Inverse of [`exact`].
pub fn inexact(v: Value) -> Result<Value> {
    Ok(match v {
        Value::String(s) if s.starts_with("f64:") => {
            let bits = u64::from_str_radix(&s[4..], 16).context("bad f64 in manifest")?;
            let n =
                serde_json::Number::from_f64(f64::from_bits(bits)).context("non-finite f64 in manifest")?;
            Value::Number(n)
        }
        Value::Array(a) => Value::Array(a.into_iter().map(inexact).collect::<Result<_>>()?),
        Value::Object(o) => Value::Object(
            o.into_iter()
                .map(|(k, v)| Ok((k, inexact(v)?)))
                .collect::<Result<_>>()?,
        ),
        other => other,
    })
}

/// The first path where two exact specs differ, with both values readable.
pub fn spec_difference(a: &Value, b: &Value) -> Option<String> {
    fn show(v: &Value) -> String {
        match inexact(v.clone()) {
            Ok(x) => x.to_string(),
            Err(_) => v.to_string(),
        }
    }
    fn walk(a: &Value, b: &Value, path: &str) -> Option<String> {
        match (a, b) {
            (Value::Object(x), Value::Object(y)) => {
                for (k, va) in x {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    match y.get(k) {
                        Some(vb) => {
                            if let Some(d) = walk(va, vb, &p) {
                                return Some(d);
                            }
                        }
                        None => return Some(format!("{p}: {} vs missing", show(va))),
                    }
                }
                y.keys()
                    .find(|k| !x.contains_key(*k))
                    .map(|k| format!("{path}.{k}: missing vs {}", show(&y[k])))
            }
            _ if a == b => None,
            _ => Some(format!(
                "{}: {} vs {}",
                if path.is_empty() { "spec" } else { path },
                show(a),
                show(b)
            )),
        }
    }
    walk(a, b, "")
}

/// Reads `DIR/grid_manifest.json`; an input error when missing or unreadable, naming `field`
/// (the flag or argument that gave the folder: `resume`, `folders`).
pub fn read_manifest_for(dir: &Path, field: &str) -> Result<Manifest> {
    read_manifest_file(
        dir,
        MANIFEST,
        "a grid output folder",
        field,
        FORMAT,
        |m: &Manifest| &m.format,
    )
}

/// Reads the manifest `name` of the run folder `dir` (a grid's or a map's, `what` for the
/// message) and checks its `format`; an input error naming `field` when it is missing or
/// unreadable.
pub fn read_manifest_file<M: serde::de::DeserializeOwned>(
    dir: &Path,
    name: &str,
    what: &str,
    field: &str,
    format: &str,
    format_of: impl Fn(&M) -> &String,
) -> Result<M> {
    let p = dir.join(name);
    let text = std::fs::read_to_string(&p)
        .map_err(|_| input(format!("{field}: {} is not {what} (no {name})", dir.display())))?;
    let m: M = serde_json::from_str(&text)
        .map_err(|e| input(format!("{field}: {}: unreadable manifest: {e}", p.display())))?;
    if format_of(&m) != format {
        input_bail!(
            "{}: manifest format '{}', expected '{format}'",
            p.display(),
            format_of(&m)
        );
    }
    Ok(m)
}

/// [`read_manifest_for`] naming the `folders` argument of `merge`.
pub fn read_manifest(dir: &Path) -> Result<Manifest> {
    read_manifest_for(dir, "folders")
}

/// A finished grid point as stored in the checkpoint (the library's type and line format).
pub use tetherdyn_analysis::short::checkpoint::Finished;

/// The checkpoint line of one point, with its newline.
pub fn encode_line(p: &Finished) -> String {
    p.to_line()
}

/// Reads a checkpoint: the valid records (first of each index kept) and the number of lines
/// dropped (torn last line, damage). A missing file has no records.
pub fn read_checkpoint(path: &Path) -> Result<(Vec<Finished>, usize)> {
    match std::fs::read(path) {
        Ok(b) => Ok(tetherdyn_analysis::short::checkpoint::parse_lines(&b)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok((Vec::new(), 0)),
        Err(e) => Err(e).with_context(|| format!("cannot read {}", path.display())),
    }
}

/// One row of grid.csv.
#[derive(Serialize)]
struct Row {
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

/// One axis in summary.json.
#[derive(Serialize)]
pub struct AxisOut {
    pub min: f64,
    pub max: f64,
    pub points: usize,
    pub spacing: &'static str,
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

/// The axes in summary.json.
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
    pub index: usize,
    pub nd_tension: f64,
    pub nd_speed: f64,
    pub ad: f64,
    pub pfd: f64,
    pub bands: [f64; 5],
    pub band_counts: [usize; 5],
    pub did_not_finish: usize,
    pub ad_solid_angle: f64,
    pub pfd_solid_angle: f64,
    pub held: usize,
}

/// summary.json and (with `points`) the `--json` output.
#[derive(Serialize)]
pub struct GridSummary {
    pub command: &'static str,
    /// "constant" or "quadratic".
    pub law: &'static str,
    pub nd_k: Option<f64>,
    pub axes: Axes,
    pub shard: Shard,
    pub points_total: usize,
    /// Points in this output (the shard's, or all).
    pub points_in_output: usize,
    /// Points integrated by this invocation (the others came from the checkpoint or shards).
    pub points_computed: usize,
    pub ips_per_point: usize,
    /// Trajectories integrated per point (fewer than the IPs with the phi0 mirror symmetry).
    pub trajectories_integrated_per_point: usize,
    /// Total compute time of the points in this output, s: summed over every invocation of a
    /// resumed run (from the checkpoint) and over the shards for merge.
    pub runtime_s: f64,
    /// Compute time of this invocation alone, s (0 for merge).
    pub runtime_invocation_s: f64,
    /// Deployments (IPs x points) in this output, and per second of `runtime_s`.
    pub trajectories: usize,
    pub trajectories_per_s: f64,
    pub trajectories_integrated: usize,
    pub trajectories_integrated_per_s: f64,
    pub ad_min: f64,
    pub ad_max: f64,
    /// Points where every IP deploys fully (PFD = 100 %).
    pub points_full_deployment: usize,
    /// Sum of did-not-finish runs over all points in this output.
    pub did_not_finish: usize,
    pub ip_grid: IpGrid,
    pub options: SweepOptions,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub merged_from: Option<Vec<String>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<PointOut>>,
}

/// What a finished computation hands to [`write_outputs`].
pub struct RunInfo {
    pub command: &'static str,
    /// Points integrated by this invocation.
    pub points_computed: usize,
    /// Total compute time of all points in the output, s.
    pub runtime_s: f64,
    /// Compute time of this invocation, s.
    pub runtime_invocation_s: f64,
    pub merged_from: Option<Vec<String>>,
}

/// The compute time of the finished points, s (in index order, so the sum is deterministic).
pub fn total_runtime<T>(done: &[Finished<T>]) -> f64 {
    done.iter().map(|f| f.runtime_s).sum()
}

fn rate(n: usize, s: f64) -> f64 {
    if s > 0.0 {
        n as f64 / s
    } else {
        0.0
    }
}

/// grid.csv of the points (sorted by index), in memory.
pub fn grid_csv_bytes(spec: &GridSpec, points: &[(usize, Summary)]) -> Result<Vec<u8>> {
    let all = spec.points();
    let rows = points.iter().map(|(i, s)| Row {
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

/// Writes grid.csv, summary.json and (for a complete grid) the figures; `points` sorted by index.
/// Returns the summary with the points attached.
pub fn write_outputs(
    dir: &Path,
    spec: &GridSpec,
    shard: Shard,
    points: &[(usize, Summary)],
    info: RunInfo,
    svg: bool,
) -> Result<GridSummary> {
    write_atomic(&dir.join("grid.csv"), &grid_csv_bytes(spec, points)?)?;
    let summary = grid_summary(spec, shard, points, info);
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    if shard.n == 1 {
        let g = GridResult::from_points(*spec, points.iter().copied()).map_err(|e| anyhow::anyhow!("{e}"))?;
        grid_figures(dir, "grid", &g, &figure_title(spec), svg)?;
    }
    Ok(with_points(summary, spec, points))
}

/// Prints the text report.
pub fn print_report(dir: &Path, spec: &GridSpec, s: &GridSummary, from_checkpoint: usize) -> Result<()> {
    let ax = |a: &Axis| {
        if a.points == 1 {
            format!("= {}", short(a.min))
        } else {
            format!(
                "[{}, {}] {}",
                short(a.min),
                short(a.max),
                if a.log { "log" } else { "linear" }
            )
        }
    };
    // The grid's points are nondimensional missions: no body enters them.
    outln!("constants none (nondimensional grid)")?;
    outln!(
        "grid      {} x {} = {} points: T~0 {} (rows), L~'0 {} (columns); {} IPs each; {}",
        spec.nd_tension.points,
        spec.nd_speed.points,
        spec.len(),
        ax(&spec.nd_tension),
        ax(&spec.nd_speed),
        s.ips_per_point,
        figure_title(spec)
    )?;
    if s.shard.n > 1 {
        outln!(
            "shard     {}/{}: {} points",
            s.shard.k,
            s.shard.n,
            s.points_in_output
        )?;
    }
    match &s.merged_from {
        Some(dirs) => outln!(
            "merged    {} points from {} shard folders",
            s.points_in_output,
            dirs.len()
        )?,
        None => outln!(
            "computed  {} points in {} s ({} from the checkpoint)",
            s.points_computed,
            num(s.runtime_invocation_s, 2),
            from_checkpoint
        )?,
    }
    outln!(
        "compute   {} s in all for {} points: {} trajectories/s ({} integrated/s)",
        num(s.runtime_s, 2),
        s.points_in_output,
        num(s.trajectories_per_s, 0),
        num(s.trajectories_integrated_per_s, 0)
    )?;
    outln!(
        "AD        {} % to {} %; full deployment at every IP on {} of {} points",
        num_sig(s.ad_min, 2, 2),
        num_sig(s.ad_max, 2, 2),
        s.points_full_deployment,
        s.points_in_output
    )?;
    outln!("did not finish: {} runs", s.did_not_finish)?;
    let figs = if s.shard.n == 1 {
        ", grid_ad.png, grid_pfd.png"
    } else {
        " (figures after tetherdyn merge)"
    };
    outln!("wrote     {}/grid.csv, summary.json{figs}", dir.display())?;
    Ok(())
}

/// Warns on stderr when IPs of the output did not finish within the time limit.
pub fn warn_did_not_finish(spec: &GridSpec, s: &GridSummary, points: &[(usize, Summary)]) -> Result<()> {
    if s.did_not_finish == 0 {
        return Ok(());
    }
    let at = points.iter().filter(|(_, p)| p.did_not_finish > 0).count();
    errln!(
        "warning: {} of {} IP runs (at {} of {} grid points) did not finish within the time limit \
         t~ = {}: they are in no band and count in AD at their length at the limit; raise --time-limit",
        s.did_not_finish,
        s.trajectories,
        at,
        s.points_in_output,
        spec.options.t_max
    )?;
    Ok(())
}

/// Refuses an `--out` folder that is neither new nor empty (a grid run is continued only with
/// `--resume`, which reads its manifest instead): nothing of another run or another tool is
/// ever overwritten. `resume_hint`: mention `--resume` for an existing grid run.
pub fn refuse_used_out(d: &Path, resume_hint: bool) -> Result<()> {
    crate::output::check_out_with(d, |d| {
        if d.join(MANIFEST).exists() {
            if resume_hint {
                input_bail!(
                    "out: {} already holds a grid run ({MANIFEST}); continue it with --resume or choose another folder",
                    d.display()
                );
            }
            input_bail!(
                "out: {} already holds a grid run ({MANIFEST}); choose another folder",
                d.display()
            );
        }
        Ok(())
    })
}

pub fn env_usize(name: &str) -> Option<usize> {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok())
}

/// The command line to continue an interrupted run.
pub fn resume_command(dir: &Path) -> String {
    let mut args: Vec<String> = std::env::args().filter(|a| a != "--resume").collect();
    if !args.iter().any(|a| a == "--out" || a.starts_with("--out=")) {
        args.push("--out".into());
        args.push(dir.display().to_string());
    }
    args.push("--resume".into());
    args.iter()
        .map(|a| {
            // Quoted for a POSIX shell unless every character is safe as it is.
            let safe = |c: char| c.is_ascii_alphanumeric() || "_-./=:,+@%".contains(c);
            if a.is_empty() || !a.chars().all(safe) {
                format!("'{}'", a.replace('\'', "'\\''"))
            } else {
                a.clone()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}
