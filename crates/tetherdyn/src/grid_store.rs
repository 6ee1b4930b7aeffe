//! The grid run's files as the CLI writes and prints them, shared by `grid` and `merge`: the
//! manifest, the checkpoint and the rows of grid.csv and summary.json are the library's
//! (`tetherdyn_analysis::resume::grid`, `tetherdyn_analysis::formats`); here are the figures, the
//! text report and the warnings.

use crate::output::{num, num_sig, short, write_atomic};
use tetherdyn_figures::heatmap::grid_figures;
use crate::{errln, outln};
use anyhow::Result;
use std::path::Path;
use tetherdyn_analysis::short::grid::{Axis, GridResult, GridSpec, Shard};
use tetherdyn_analysis::short::sweep::Summary;

pub use tetherdyn_analysis::formats::{
    grid_csv_bytes, grid_summary, grid_title as figure_title, with_points, GridSummary, RunInfo,
};
pub use tetherdyn_analysis::resume::grid::{read_manifest_for, refuse_used_out, Manifest, MANIFEST};
pub use tetherdyn_analysis::resume::{spec_difference, total_runtime, CHECKPOINT};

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
