//! `tetherdyn map`: deploy one mission from every initial position; AD, PFD, bands and figures.
//! With `--shard K/N` (or `--resume`) the IPs are split into shards, checkpointed and resumable;
//! `tetherdyn merge` combines the shards into the files of the whole map. The command is the
//! library's [`tetherdyn_analysis::api::map`]; here are the flags, the progress bars, the run
//! folder, the figures and the text report.
//!
//! A shard of N > 1 writes its IPs' rows of ips.csv and a shard summary.json; `--shard 1/1` (and
//! `merge`) writes the whole map's files, byte for byte those of a plain `map` (summary.json's
//! `runtime_s` aside: it is the summed compute time).

use crate::args::flexible::FlexArgs;
use crate::args::mission::MissionArgs;
use crate::args::num::{IpArgs, NumArgs};
use crate::checkpoint_file::{cancel_on_signal, chunk_delay_ms, chunk_points};
use crate::map_store::{output_files, print_report, write_outputs, CliFolders};
use crate::outln;
use crate::output::{num, OutputArgs, OutputGuard};
use crate::progress::Bars;
use anyhow::Result;
use tetherdyn_analysis::api::map::{self as api, Report, Request, ShardMap, Sharded, WholeMap};
use tetherdyn_analysis::api::Control;
use tetherdyn_analysis::fields::Dialect;
use tetherdyn_analysis::short::grid::Shard;

/// Flags of `tetherdyn map`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub mission: MissionArgs,
    #[command(flatten)]
    pub ips: IpArgs,
    #[command(flatten)]
    pub flex: FlexArgs,
    #[command(flatten)]
    pub num: NumArgs,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Compute only shard K of N of the IPs (index % N == K-1, theta-major), checkpointed in
    /// --out; `--shard /N` takes K from SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN, plus 1).
    /// Combine the shards with `tetherdyn merge` (docs/cluster.md).
    #[arg(long, value_name = "K/N", help_heading = "Output")]
    pub shard: Option<String>,
    /// Continue the interrupted sharded map in --out DIR (the map's flags must be the same).
    #[arg(long, help_heading = "Output")]
    pub resume: bool,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    args.flex.check_model()?;
    // Validated before any work: the shard (K from SLURM's environment), then the mission.
    let sharded = if args.shard.is_some() || args.resume {
        let shard = match &args.shard {
            Some(t) => crate::args::shard::from_flag(t)?,
            None => Shard::default(),
        };
        Some(Sharded {
            shard,
            resume: args.resume,
            chunk_points: chunk_points(),
            chunk_delay_ms: chunk_delay_ms(),
        })
    } else {
        None
    };
    let (mission, mission_note) = args.mission.input_with(|m| args.flex.fill(m))?;
    let req = Request {
        mission,
        mission_note,
        model: args.flex.model.clone(),
        grid: args.ips.grid()?,
        numerics: args.num.numerics(args.flex.integrator.clone())?,
        threads: args.num.threads,
        keep_going: args.num.keep_going,
        dialect: Dialect::Cli,
        out: args.output.out.clone(),
        sharded,
    };
    let bars = Bars::new(args.output.json);
    let ctl = Control::new(cancel_on_signal(), &bars);
    match api::run_in(&req, &ctl, &CliFolders)? {
        Report::Whole(w) => write_whole(&args.output, &w),
        Report::Shard(s) => print_shard(&s, args.output.json),
    }
}

/// Writes the files of a whole map atomically (into the run folder of a sharded one, else a new
/// or the given folder) and prints the report.
fn write_whole(o: &OutputArgs, w: &WholeMap) -> Result<()> {
    if let Some(dir) = &w.folder {
        write_outputs(dir.path(), &w.head, &w.result, w.runtime_s, o.svg)?;
        return print_report(dir.path(), &w.head, &w.result, w.runtime_s, o.json);
    }
    let mut out = OutputGuard::create(o.out.as_deref(), "map")?;
    let dir = out.dir().to_path_buf();
    for f in output_files(o.svg) {
        out.track(&f);
    }
    write_outputs(&dir, &w.head, &w.result, w.runtime_s, o.svg)?;
    out.commit();
    print_report(&dir, &w.head, &w.result, w.runtime_s, o.json)
}

/// The report of shard K of N > 1 (its files are written).
fn print_shard(s: &ShardMap, json: bool) -> Result<()> {
    if json {
        return outln!("{}", serde_json::to_string(&s.summary_json())?);
    }
    let n = &s.summary;
    outln!("mission   {}", s.label())?;
    outln!(
        "shard     {}/{}: {} of {} IPs ({} model)",
        n.shard.k,
        n.shard.n,
        n.ips_in_output,
        n.ips_total,
        s.head.model()
    )?;
    outln!(
        "computed  {} IPs in {} s ({} from the checkpoint); {} s in all",
        n.ips_computed,
        num(n.runtime_invocation_s, 2),
        n.ips_resumed,
        num(n.runtime_s, 2)
    )?;
    outln!(
        "wrote     {}/ips.csv, summary.json (AD, PFD and figures after tetherdyn merge)",
        s.folder.path().display()
    )
}
