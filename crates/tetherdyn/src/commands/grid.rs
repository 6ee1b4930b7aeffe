//! `tetherdyn grid`: AD and PFD over a grid of nondimensional (T~0, L~'0) (§2.3.4 of the
//! dissertation), resumable and sharded.
//!
//! The output folder holds, besides `grid.csv`, `summary.json` and the figures:
//! - `grid_manifest.json`: the grid spec (human-readable and bit-exact) and the shard;
//! - `checkpoint.jsonl`: one line per finished grid point, appended after every chunk. Each line
//!   is `JSON<space>FNV-1a-64 hex` of the JSON, with all floats stored as their bit patterns, so a
//!   torn or damaged line is detected and dropped and resumed results are bit-identical. A line
//!   also holds the point's share of its chunk's compute time (`t`), so that the runtime in
//!   summary.json is the total over every invocation (resumes) and every shard (merge).
//!
//! The folder's files and their checks: `tetherdyn_analysis::resume`; the checkpoint file's test
//! hooks: `crate::checkpoint_file`.

use crate::args::grid::GridArgs;
use crate::args::num::{IpArgs, NumArgs};
#[allow(clippy::wildcard_imports)]
use crate::grid_store::*;
use crate::output::{lock_dir, out_dir, Cli};
use crate::progress::bar;
use crate::{errln, outln};
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::resume;
use tetherdyn_analysis::short::checkpoint::{run_resumable, ResumeOptions};
use tetherdyn_analysis::short::grid::{GridSpec, Shard};
use tetherdyn_analysis::short::sweep::Summary;

/// Flags of `tetherdyn grid`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub grid: GridArgs,
    /// Compute only shard K of N (points with index % N == K-1); `--shard /N` takes K from
    /// SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN, plus 1). Combine shards with `tetherdyn merge`.
    #[arg(long, value_name = "K/N", help_heading = "Grid")]
    pub shard: Option<String>,
    #[command(flatten)]
    pub ips: IpArgs,
    #[command(flatten)]
    pub num: NumArgs,
    /// Output folder (default: a new folder under ./runs/).
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Continue the interrupted run in --out DIR (the grid flags must be the same).
    #[arg(long, help_heading = "Output")]
    pub resume: bool,
    /// Print the summary with every grid point as one JSON object on stdout.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Also write the figures as SVG.
    #[arg(long, help_heading = "Output")]
    pub svg: bool,
}

impl Args {
    /// The validated grid spec.
    pub fn spec(&self) -> Result<GridSpec> {
        self.grid.spec(&self.ips, &self.num)
    }

    /// The shard, from --shard and SLURM's environment.
    pub fn shard(&self) -> Result<Shard> {
        let Some(text) = &self.shard else {
            return Ok(Shard::default());
        };
        crate::args::shard::from_flag(text)
    }
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    // Everything is validated before any folder or file is created.
    let spec = args.spec()?;
    let shard = args.shard()?;
    args.num.install_threads()?;
    let manifest = Manifest::new(&spec, shard).cli()?;
    resume::check_start(&manifest, args.out.as_deref(), args.resume).cli()?;
    let dir = match (&args.out, args.resume) {
        (Some(d), true) => lock_dir(d.clone(), false)?,
        _ => out_dir(args.out.as_deref(), "grid")?,
    };
    let total = spec.len();
    let begun = resume::begin::<_, Summary>(&dir, &manifest, total, args.resume).cli()?;
    if let Some(note) = resume::dropped_note(begun.dropped, "points") {
        errln!("{note}")?;
    }
    let resumed = begun.resumed;
    let from_checkpoint = resumed.len();
    let todo = shard.indices(total).len() - from_checkpoint;

    let stop = crate::checkpoint_file::stop_flag();
    let chunk = Some(crate::checkpoint_file::chunk_points())
        .filter(|&c| c > 0)
        .unwrap_or_else(|| spec.default_chunk_points());
    let per = spec.trajectories_per_point();
    crate::args::num::warn_long_run(
        todo * per,
        spec.options.formulation == tetherdyn_models::short::Formulation::Cartesian,
    )?;
    let pb = bar((todo * per) as u64, args.json, "grid", "trajectories");
    let mut store = crate::checkpoint_file::open(&dir.join(CHECKPOINT))?;
    let opts = ResumeOptions {
        chunk_points: chunk,
        stop: Some(&stop),
    };
    let run = run_resumable(&spec, shard, resumed, &opts, &mut store, &|k| pb.inc(k as u64)).cli()?;
    pb.finish_and_clear();
    if !run.is_complete() {
        return Err(crate::error::interrupted(format!(
            "interrupted: {} of {} points are checkpointed in {}; continue with:\n  {}",
            run.done.len(),
            shard.indices(total).len(),
            dir.display(),
            resume_command(&dir)
        )));
    }
    let (computed, runtime, done) = (run.computed, run.runtime_s, run.done);
    let info = RunInfo {
        command: "grid",
        points_computed: computed,
        runtime_s: total_runtime(&done),
        runtime_invocation_s: runtime,
        merged_from: None,
    };
    let points: Vec<(usize, Summary)> = done.iter().map(|f| (f.index, f.summary)).collect();
    let failed: usize = points.iter().map(|(_, s)| s.failed).sum();
    if failed > 0 {
        let ts = spec.nd_tension.values();
        let vs = spec.nd_speed.values();
        let (i, _) = points.iter().find(|(_, s)| s.failed > 0).expect("a failed point");
        let (t, v) = (ts[i / vs.len()], vs[i % vs.len()]);
        let first = format!("at the grid point T~0 = {t}, L~'0 = {v}");
        let total = points.len() * spec.ips_per_point();
        args.num.check_failures(failed, total, &first)?;
    }
    let summary = write_outputs(&dir, &spec, shard, &points, info, args.svg)?;
    warn_did_not_finish(&spec, &summary, &points)?;
    if args.json {
        outln!("{}", serde_json::to_string(&summary)?)?;
    } else {
        print_report(&dir, &spec, &summary, from_checkpoint)?;
    }
    Ok(())
}
