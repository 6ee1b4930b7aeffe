//! The grid run's files as the CLI writes and prints them, shared by `grid` and `merge`: the
//! manifest, the checkpoint and the rows of grid.csv and summary.json are the library's
//! (`tetherdyn_analysis::resume::grid`, `tetherdyn_analysis::formats`), written by
//! `tetherdyn_analysis::api::grid`; here are the figures, the text report and how the CLI shows a
//! run of the command layer.

use crate::outln;
use crate::output::{num, num_sig, short};
use anyhow::Result;
use std::path::{Path, PathBuf};
use tetherdyn_analysis::error::Failures;
use tetherdyn_analysis::short::grid::{Axis, GridResult, GridSpec, Shard};
use tetherdyn_analysis::short::sweep::Summary;
use tetherdyn_figures::heatmap::grid_figures;

pub use tetherdyn_analysis::formats::{grid_title as figure_title, GridSummary};

/// The CLI's failure policy: `--keep-going` keeps the results with a warning.
pub fn failures(keep_going: bool) -> Failures {
    Failures {
        keep_going,
        remedy: "pass --keep-going to write the results anyway".into(),
        kept: Some("written as integration_failed (--keep-going)".into()),
    }
}

/// A new folder under ./runs/ for `command` (made only after the run's checks), unlocked: the
/// command layer locks it.
pub fn new_folder(command: &str) -> Result<PathBuf> {
    let d = crate::output::out_dir(None, command)?;
    Ok(d.path().to_path_buf())
}

/// Writes the figures of a complete grid (grid.csv and summary.json are the library's,
/// `tetherdyn_analysis::api::grid`); `points` sorted by index.
pub fn write_figures(
    dir: &Path,
    spec: &GridSpec,
    shard: Shard,
    points: &[(usize, Summary)],
    svg: bool,
) -> Result<()> {
    if shard.n == 1 {
        let g = GridResult::from_points(*spec, points.iter().copied()).map_err(|e| anyhow::anyhow!("{e}"))?;
        grid_figures(dir, "grid", &g, &figure_title(spec), svg)?;
    }
    Ok(())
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
