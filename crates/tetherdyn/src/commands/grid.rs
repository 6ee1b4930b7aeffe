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
//! The run itself, its folder's files and their checks: `tetherdyn_analysis::api::grid` and
//! `tetherdyn_analysis::resume`; the checkpoint file's test hooks: `crate::checkpoint_file`.

use crate::args::grid::GridArgs;
use crate::args::num::{IpArgs, NumArgs};
#[allow(clippy::wildcard_imports)]
use crate::checkpoint_file::cancel_on_signal;
use crate::grid_store::*;
use crate::outln;
use crate::progress::Bars;
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::api::{self, grid::Request, Control};
use tetherdyn_analysis::short::grid::{GridSpec, Shard};
use tetherdyn_analysis::ErrorKind;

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

/// Runs the subcommand: the grid flags to the command layer's request
/// ([`tetherdyn_analysis::api::grid`]), then the figures and the report.
pub fn run(args: Args) -> Result<()> {
    // Everything is validated before any folder or file is created.
    let spec = args.spec()?;
    let shard = args.shard()?;
    args.num.install_threads()?;
    let mut req = Request {
        spec,
        shard,
        out: args.out.clone(),
        resume: args.resume,
        failures: failures(args.num.keep_going),
        chunk_points: crate::checkpoint_file::chunk_points(),
        checkpoint_delay_ms: env_usize("TETHERDYN_TEST_CHUNK_DELAY_MS").unwrap_or(0) as u64,
    };
    api::grid::check(&req)?;
    if req.out.is_none() && !req.resume {
        req.out = Some(new_folder("grid")?);
    }
    let lanes = spec.options.formulation == tetherdyn_models::short::Formulation::Cartesian;
    let shown = Bars::noting_long_runs(args.json, lanes);
    let ctl = Control::new(cancel_on_signal(), &shown);
    let rep = match api::grid::run(&req, &ctl) {
        Err(e) if e.kind() == ErrorKind::Interrupted => {
            let dir = req.out.as_deref().unwrap_or(std::path::Path::new("."));
            return Err(crate::error::interrupted(format!(
                "{e}; continue with:\n  {}",
                resume_command(dir)
            )));
        }
        r => r?,
    };
    let dir = rep.dir.clone().unwrap_or_default();
    write_figures(&dir, &spec, shard, &rep.points, args.svg)?;
    if args.json {
        outln!("{}", serde_json::to_string(&rep.summary)?)?;
    } else {
        print_report(&dir, &spec, &rep.summary, rep.from_checkpoint)?;
    }
    Ok(())
}
