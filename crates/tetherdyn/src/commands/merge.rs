//! `tetherdyn merge`: combines the output folders of `tetherdyn grid --shard K/N` runs into the
//! grid.csv, summary.json and figures of one unsharded run, bit for bit (the shards' checkpoints
//! hold every summary as bit patterns); and those of `tetherdyn map --shard K/N` runs into the
//! ips.csv, summary.json and figures of one unsharded map. Which of the two, the first folder's
//! manifest says. Refuses mismatched grids or maps, overlapping, missing or unfinished shards.
//! The merged folder is itself a complete run (manifest of shard 1/1 and checkpoint).

use crate::grid_store::{new_folder, print_report, write_figures};
use crate::map_store;
use crate::outln;
use crate::progress::Bars;
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::api::map::{merge_in, MergeRequest as MapMergeRequest};
use tetherdyn_analysis::api::{self, grid::MergeRequest, Cancel, Control};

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
    let shown = Bars::new(args.json);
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

/// Merges the shards of one map (`tetherdyn map --shard K/N`) into the files of the whole map
/// (the library's [`tetherdyn_analysis::api::map::merge_in`]; the figures and the report here).
fn merge_maps(args: &Args) -> Result<()> {
    let req = MapMergeRequest {
        dirs: args.dirs.clone(),
        out: args.out.clone(),
    };
    let bars = Bars::new(args.json);
    let ctl = Control::new(Cancel::new(), &bars);
    let w = merge_in(&req, &ctl, &map_store::CliFolders)?;
    let dir = w.folder.as_ref().expect("a merge writes into its folder").path();
    map_store::write_outputs(dir, &w.head, &w.result, w.runtime_s, args.svg)?;
    map_store::print_report(dir, &w.head, &w.result, w.runtime_s, args.json)
}
