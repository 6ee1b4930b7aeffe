//! `tetherdyn merge`: combines the output folders of `tetherdyn grid --shard K/N` runs into the
//! grid.csv, summary.json and figures of one unsharded run, bit for bit (the shards' checkpoints
//! hold every summary as bit patterns); and those of `tetherdyn map --shard K/N` runs into the
//! ips.csv, summary.json and figures of one unsharded map. Which of the two, the first folder's
//! manifest says. Refuses mismatched grids or maps, overlapping, missing or unfinished shards.
//! The merged folder is itself a complete run (manifest of shard 1/1 and checkpoint).

use crate::grid_store::{new_folder, print_report, total_runtime, write_figures, Shown};
use crate::input_bail;
use crate::map_store;
use crate::outln;
use crate::output::{out_dir, write_atomic, Cli};
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::api::{self, grid::MergeRequest, Cancel, Control};
use tetherdyn_analysis::map::IpEnd;
use tetherdyn_analysis::resume::{read_checkpoint, Shards, CHECKPOINT};
use tetherdyn_analysis::short::grid::Shard;

/// Flags of `tetherdyn merge`.
#[derive(clap::Args)]
pub struct Args {
    /// Output folders of the shards (`tetherdyn grid --shard K/N --out DIR` or `tetherdyn map
    /// --shard K/N --out DIR`), all N of them.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output folder of the merged grid (default: a new folder under ./runs/).
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Print the summary with every grid point as one JSON object on stdout.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Also write the figures as SVG.
    #[arg(long, help_heading = "Output")]
    pub svg: bool,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    if args.dirs[0].join(map_store::MANIFEST).exists() {
        return merge_maps(&args);
    }
    // The grid's shards: `tetherdyn_analysis::api::grid::merge`, checked before any folder is made.
    let mut req = MergeRequest {
        dirs: args.dirs.clone(),
        out: args.out.clone(),
    };
    api::grid::merge_check(&req)?;
    if req.out.is_none() {
        req.out = Some(new_folder("merge")?);
    }
    let shown = Shown::new(args.json, None);
    let rep = api::grid::merge(&req, &Control::new(Cancel::new(), &shown))?;
    let dir = rep.dir.clone().unwrap_or_default();
    write_figures(&dir, &rep.spec, rep.shard, &rep.points, args.svg)?;
    if args.json {
        outln!("{}", serde_json::to_string(&rep.summary)?)?;
    } else {
        print_report(&dir, &rep.spec, &rep.summary, 0)?;
    }
    Ok(())
}

/// Merges the shards of one map (`tetherdyn map --shard K/N`) into the files of the whole map.
fn merge_maps(args: &Args) -> Result<()> {
    let first = &args.dirs[0];
    let m0 = map_store::read_manifest_for(first, "folders").cli()?;
    let head = m0.exact_head().cli()?;
    let total = m0.ips_total;
    let mut shards = Shards::new(first, m0.shard, args.out.as_deref());
    let mut points = Vec::new();
    let mut runtime = 0.0;
    for d in &args.dirs {
        shards.not_the_output(d).cli()?;
        let m = map_store::read_manifest_for(d, "folders").cli()?;
        if let Some(diff) = m0.difference(&m).cli()? {
            input_bail!(
                "{}: a different map from {} ({diff}); shards must come from the same map flags",
                d.display(),
                first.display()
            );
        }
        shards.claim(d, m.shard, m.ips_total == total).cli()?;
        let (recs, _) = read_checkpoint::<IpEnd>(&d.join(CHECKPOINT)).cli()?;
        Shards::complete(d, m.shard, recs.iter().map(|f| f.index), total, "IP", "map").cli()?;
        runtime += total_runtime(&recs);
        points.extend(recs);
    }
    shards.all_given().cli()?;
    if let Some(o) = &args.out {
        map_store::refuse_used_out(o, false).cli()?;
    }
    points.sort_by_key(|f| f.index);
    let result = tetherdyn_analysis::map::assemble_map(
        head.ip_grid(),
        m0.trajectories,
        points.iter().map(|f| (f.index, f.summary)),
    )
    .map_err(|e| crate::error::input(format!("folders: {e}")))?;

    let dir = out_dir(args.out.as_deref(), "merge")?;
    let mut manifest = m0.clone();
    manifest.shard = Shard::default();
    manifest.ips_in_shard = total;
    write_atomic(
        &dir.join(map_store::MANIFEST),
        serde_json::to_string_pretty(&manifest)?.as_bytes(),
    )?;
    let ckpt: String = points.iter().map(|f| f.to_line()).collect();
    write_atomic(&dir.join(CHECKPOINT), ckpt.as_bytes())?;
    map_store::warn_did_not_finish(&head, &result.sweep.summary)?;
    map_store::write_outputs(&dir, &head, &result, runtime, args.svg)?;
    map_store::print_report(&dir, &head, &result, runtime, args.json)
}
