//! The map run's files as the CLI writes and prints them, shared by `map` and `merge`: the head
//! ([`MapHead`]), the rows of ips.csv and summary.json and, for a sharded or resumable map, the
//! manifest and the checkpoint are the library's (`tetherdyn_analysis::formats`,
//! `tetherdyn_analysis::resume::map`); here are the figures, the text report and the warnings.

use crate::output::{num, num_sig, write_atomic};
use tetherdyn_figures::figures::deployment_maps;
use crate::{errln, outln};
use anyhow::Result;
use std::path::Path;
use tetherdyn_analysis::formats::{ips_csv_bytes, map_report as report};
use tetherdyn_analysis::map::MapResult;
use tetherdyn_analysis::mission::body_constants;
use tetherdyn_analysis::short::sweep::{Summary, Sweep, BAND_LABELS};

pub use tetherdyn_analysis::formats::{DumbbellHead, FlexHead, MapHead, ShardSummary};
pub use tetherdyn_analysis::resume::map::{read_manifest_for, refuse_used_out, Manifest, MANIFEST};
/// Name of the checkpoint file (as for grids).
pub use tetherdyn_analysis::resume::CHECKPOINT;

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
