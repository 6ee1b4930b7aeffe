//! `tetherdyn merge`: combines the output folders of `tetherdyn grid --shard K/N` runs into the
//! grid.csv, summary.json and figures of one unsharded run, bit for bit (the shards' checkpoints
//! hold every summary as bit patterns); and those of `tetherdyn map --shard K/N` runs into the
//! ips.csv, summary.json and figures of one unsharded map. Which of the two, the first folder's
//! manifest says. Refuses mismatched grids or maps, overlapping, missing or unfinished shards.
//! The merged folder is itself a complete run (manifest of shard 1/1 and checkpoint).

use crate::grid_store::{
    print_report, refuse_used_out, spec_difference, total_runtime, warn_did_not_finish, write_outputs,
    RunInfo, CHECKPOINT, MANIFEST,
};
use crate::input_bail;
use crate::map_store;
use crate::outln;
use crate::output::{out_dir, write_atomic, Cli};
use crate::progress::Bars;
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::api::map::{merge_in, MergeRequest};
use tetherdyn_analysis::api::{Cancel, Control};
use tetherdyn_analysis::resume::{read_checkpoint, Shards};
use tetherdyn_analysis::short::checkpoint::Finished;
use tetherdyn_analysis::short::grid::Shard;
use tetherdyn_analysis::short::sweep::Summary;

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
    let first = &args.dirs[0];
    let m0 = crate::grid_store::read_manifest_for(first, "folders").cli()?;
    let spec = m0.exact_spec().cli()?;
    let mut shards = Shards::new(first, m0.shard, args.out.as_deref());
    let mut points = Vec::new();
    let mut runtime = 0.0;
    for d in &args.dirs {
        shards.not_the_output(d).cli()?;
        let m = crate::grid_store::read_manifest_for(d, "folders").cli()?;
        if let Some(diff) = spec_difference(&m0.normalized_exact().cli()?, &m.normalized_exact().cli()?) {
            input_bail!(
                "{}: a different grid from {} ({diff}); shards must come from the same grid flags",
                d.display(),
                first.display()
            );
        }
        shards.claim(d, m.shard, true).cli()?;
        let (recs, _) = read_checkpoint::<Summary>(&d.join(CHECKPOINT)).cli()?;
        let indices = recs.iter().map(|f| f.index);
        Shards::complete(d, m.shard, indices, spec.len(), "grid point", "grid").cli()?;
        // The shard's total compute time, from its checkpoint (older checkpoints without
        // per-point times: from its summary.json).
        let t = total_runtime(&recs);
        runtime += if t > 0.0 {
            t
        } else {
            std::fs::read_to_string(d.join("summary.json"))
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                .and_then(|v| v["runtime_s"].as_f64())
                .unwrap_or(0.0)
        };
        points.extend(recs);
    }
    shards.all_given().cli()?;
    if let Some(o) = &args.out {
        refuse_used_out(o, false).cli()?;
    }
    points.sort_by_key(|f| f.index);

    let dir = out_dir(args.out.as_deref(), "merge")?;
    let whole = Shard::default();
    let manifest = crate::grid_store::Manifest::new(&spec, whole).cli()?;
    write_atomic(
        &dir.join(MANIFEST),
        serde_json::to_string_pretty(&manifest)?.as_bytes(),
    )?;
    let ckpt: String = points.iter().map(Finished::to_line).collect();
    write_atomic(&dir.join(CHECKPOINT), ckpt.as_bytes())?;
    let info = RunInfo {
        command: "merge",
        // Every point, over the shards' summed computing time.
        points_computed: points.len(),
        runtime_s: runtime,
        runtime_invocation_s: 0.0,
        merged_from: Some(args.dirs.iter().map(|d| d.display().to_string()).collect()),
    };
    let points: Vec<(usize, Summary)> = points.iter().map(|f| (f.index, f.summary)).collect();
    let summary = write_outputs(&dir, &spec, whole, &points, info, args.svg)?;
    warn_did_not_finish(&spec, &summary, &points)?;
    if args.json {
        outln!("{}", serde_json::to_string(&summary)?)?;
    } else {
        print_report(&dir, &spec, &summary, 0)?;
    }
    Ok(())
}

/// Merges the shards of one map (`tetherdyn map --shard K/N`) into the files of the whole map
/// (the library's [`tetherdyn_analysis::api::map::merge_in`]; the figures and the report here).
fn merge_maps(args: &Args) -> Result<()> {
    let req = MergeRequest {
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
