//! `map --shard K/N` (and `--resume`): the IPs of shard K of N, computed in chunks by the
//! library's resumable runner (`tetherdyn_analysis::map::run_map`), each finished chunk appended
//! to `checkpoint.jsonl` before the next starts; `map_manifest.json` holds the map's head and the
//! computation's fingerprint, so that `--resume` continues only the same map and `tetherdyn merge`
//! combines only shards of one map. A shard of N > 1 writes its IPs' rows of ips.csv and a shard
//! summary.json; `--shard 1/1` (and `merge`) writes the whole map's files, byte for byte those of
//! a plain `map` (summary.json's `runtime_s` aside: it is the summed compute time).

use super::Args;
use crate::checkpoint_file::{chunk_points, stop_flag, FileCheckpoint};
use crate::grid_store::{resume_command, total_runtime};
use crate::map_store::{
    print_report, read_checkpoint, read_manifest_for, refuse_used_out, warn_did_not_finish, write_outputs,
    Manifest, MapHead, ShardSummary, CHECKPOINT, MANIFEST,
};
use crate::output::{num, out_dir, write_atomic, RunDir};
use crate::progress::bar;
use crate::{errln, input_bail, outln};
use anyhow::Result;
use tetherdyn_analysis::map::{run_map, MapSpec};
use tetherdyn_analysis::short::checkpoint::{Finished, ResumeOptions};
use tetherdyn_analysis::short::grid::Shard;
use tetherdyn_analysis::short::sweep::{IpResult, Outcome};

/// Runs shard `--shard` (default 1/1) of the map, resuming `--out` with `--resume`.
pub fn run(head: MapHead, spec: MapSpec, args: &Args) -> Result<()> {
    let shard = match &args.shard {
        Some(t) => crate::args::shard::from_flag(t)?,
        None => Shard::default(),
    };
    let manifest = Manifest::new(&head, &spec, shard)?;
    let out = args.output.out.as_deref();
    if args.resume {
        let Some(d) = out else {
            input_bail!("resume: needs --out DIR, the folder of the map to continue");
        };
        let old = read_manifest_for(d, "resume")?;
        if let Some(diff) = old.difference(&manifest)? {
            input_bail!(
                "resume: the map differs from the one in {} ({diff}; stored vs given); use the same flags or a new --out folder",
                d.join(MANIFEST).display()
            );
        }
        if old.shard != shard {
            input_bail!(
                "resume: {} holds shard {}/{}, not {}/{}",
                d.display(),
                old.shard.k,
                old.shard.n,
                shard.k,
                shard.n
            );
        }
    } else if let Some(d) = out {
        refuse_used_out(d, true)?;
    }
    let dir = match (out, args.resume) {
        (Some(d), true) => RunDir::lock(d.to_path_buf(), false)?,
        _ => out_dir(out, "map")?,
    };
    let ckpt = dir.join(CHECKPOINT);
    let total = spec.len();
    let mut resumed: Vec<Finished<_>> = Vec::new();
    if args.resume {
        let (recs, dropped) = read_checkpoint(&ckpt)?;
        resumed = recs
            .into_iter()
            .filter(|f| f.index < total && shard.contains(f.index))
            .collect();
        if dropped > 0 {
            errln!("note: dropped {dropped} damaged or torn checkpoint line(s); those IPs are recomputed")?;
        }
        // Rewrite the clean checkpoint so that appends never follow a torn line.
        let clean: String = resumed.iter().map(Finished::to_line).collect();
        write_atomic(&ckpt, clean.as_bytes())?;
    } else {
        // The manifest first: a run killed between the two writes leaves a folder that resumes.
        write_atomic(
            &dir.join(MANIFEST),
            serde_json::to_string_pretty(&manifest)?.as_bytes(),
        )?;
        write_atomic(&ckpt, b"")?;
    }
    let in_shard = shard.indices(total).len();
    let todo = in_shard - resumed.len();

    let stop = stop_flag();
    let pb = bar(todo as u64, args.output.json, "map", "IPs");
    let mut store = FileCheckpoint::open(&ckpt)?;
    let opts = ResumeOptions {
        chunk_points: chunk_points(),
        stop: Some(&stop),
    };
    let run = run_map(&spec, shard, resumed, &opts, &mut store, &|k| pb.inc(k as u64))?;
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
        &crate::formats::ips_csv_bytes(&ips, head.dim())?,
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
