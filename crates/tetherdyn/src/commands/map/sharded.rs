//! `map --shard K/N` (and `--resume`): the IPs of shard K of N, computed in chunks by the
//! library's resumable runner (`tetherdyn_analysis::map::run_map`), each finished chunk appended
//! to `checkpoint.jsonl` before the next starts; `map_manifest.json` holds the map's head and the
//! computation's fingerprint, so that `--resume` continues only the same map and `tetherdyn merge`
//! combines only shards of one map. A shard of N > 1 writes its IPs' rows of ips.csv and a shard
//! summary.json; `--shard 1/1` (and `merge`) writes the whole map's files, byte for byte those of
//! a plain `map` (summary.json's `runtime_s` aside: it is the summed compute time).

use super::Args;
use crate::checkpoint_file::{chunk_points, stop_flag};
use crate::grid_store::{resume_command, total_runtime};
use crate::map_store::{
    print_report, warn_did_not_finish, write_outputs, Manifest, MapHead, ShardSummary, CHECKPOINT,
};
use crate::output::{lock_dir, num, out_dir, write_atomic, Cli};
use crate::progress::bar;
use crate::{errln, outln};
use anyhow::Result;
use tetherdyn_analysis::map::{run_map, IpEnd, MapSpec};
use tetherdyn_analysis::resume;
use tetherdyn_analysis::short::checkpoint::ResumeOptions;
use tetherdyn_analysis::short::grid::Shard;
use tetherdyn_analysis::short::sweep::{IpResult, Outcome};

/// Runs shard `--shard` (default 1/1) of the map, resuming `--out` with `--resume`.
pub fn run(head: MapHead, spec: MapSpec, args: &Args) -> Result<()> {
    let shard = match &args.shard {
        Some(t) => crate::args::shard::from_flag(t)?,
        None => Shard::default(),
    };
    let manifest = Manifest::new(&head, &spec, shard).cli()?;
    let out = args.output.out.as_deref();
    resume::check_start(&manifest, out, args.resume).cli()?;
    let dir = match (out, args.resume) {
        (Some(d), true) => lock_dir(d.to_path_buf(), false)?,
        _ => out_dir(out, "map")?,
    };
    let total = spec.len();
    let begun = resume::begin::<_, IpEnd>(&dir, &manifest, total, args.resume).cli()?;
    if let Some(note) = resume::dropped_note(begun.dropped, "IPs") {
        errln!("{note}")?;
    }
    let resumed = begun.resumed;
    let in_shard = shard.indices(total).len();
    let todo = in_shard - resumed.len();

    let stop = stop_flag();
    let pb = bar(todo as u64, args.output.json, "map", "IPs");
    let mut store = crate::checkpoint_file::open(&dir.join(CHECKPOINT))?;
    let opts = ResumeOptions {
        chunk_points: chunk_points(),
        stop: Some(&stop),
    };
    let run = run_map(&spec, shard, resumed, &opts, &mut store, &|k| pb.inc(k as u64)).cli()?;
    pb.finish_and_clear();
    if !run.is_complete() {
        return Err(crate::error::interrupted(format!(
            "interrupted: {} of {in_shard} IPs are checkpointed in {}; continue with:\n  {}",
            run.done.len(),
            dir.display(),
            resume_command(&dir)
        )));
    }
    let runtime_s = total_runtime(&run.done);
    let points = spec.grid.points();
    let ips: Vec<IpResult> = run
        .done
        .iter()
        .map(|f| IpResult {
            theta0_deg: points[f.index].0,
            phi0_deg: points[f.index].1,
            end: f.summary.end,
        })
        .collect();
    let failed = ips.iter().filter(|r| r.end.outcome == Outcome::Failed).count();
    if failed > 0 {
        let r = ips
            .iter()
            .find(|r| r.end.outcome == Outcome::Failed)
            .expect("a failed IP");
        let first = format!("theta0 = {} deg, phi0 = {} deg", r.theta0_deg, r.phi0_deg);
        args.num.check_failures(failed, ips.len(), &first)?;
    }
    if shard.n == 1 {
        let result = spec.assemble(run.points())?;
        warn_did_not_finish(&head, &result.sweep.summary)?;
        write_outputs(&dir, &head, &result, runtime_s, args.output.svg)?;
        return print_report(&dir, &head, &result, runtime_s, args.output.json);
    }
    write_atomic(
        &dir.join("ips.csv"),
        &tetherdyn_analysis::formats::ips_csv_bytes(&ips, head.dim())?,
    )?;
    let did_not_finish = ips
        .iter()
        .filter(|r| r.end.outcome == Outcome::DidNotFinish)
        .count();
    if did_not_finish > 0 {
        errln!(
            "warning: {did_not_finish} of {} IPs of this shard did not finish within the time limit (see the merged map)",
            ips.len()
        )?;
    }
    let summary = ShardSummary {
        command: "map",
        model: head.model(),
        label: head.label(),
        shard,
        ips_total: total,
        ips_in_output: ips.len(),
        ips_computed: run.computed,
        did_not_finish,
        failed,
        runtime_s,
        runtime_invocation_s: run.runtime_s,
    };
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    if args.output.json {
        return outln!("{}", serde_json::to_string(&summary)?);
    }
    outln!("mission   {}", head.label())?;
    outln!(
        "shard     {}/{}: {} of {total} IPs ({} model)",
        shard.k,
        shard.n,
        ips.len(),
        head.model()
    )?;
    outln!(
        "computed  {} IPs in {} s ({} from the checkpoint); {} s in all",
        run.computed,
        num(run.runtime_s, 2),
        run.resumed,
        num(runtime_s, 2)
    )?;
    outln!(
        "wrote     {}/ips.csv, summary.json (AD, PFD and figures after tetherdyn merge)",
        dir.display()
    )
}
