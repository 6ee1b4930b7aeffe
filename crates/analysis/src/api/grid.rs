//! `grid`: AD and PFD over a grid of nondimensional (T~0, L~'0) (§2.3.4 of the dissertation),
//! resumable and sharded, and `merge` of a grid's shard folders (see [`crate::api`]).
//!
//! A run with an output folder ([`Request::out`]) keeps its manifest and checkpoint there
//! ([`crate::resume`]) and writes grid.csv and summary.json; the front end adds the figures. A
//! run without one computes in memory and writes nothing (Python). The run stops after the chunk
//! in progress once [`crate::api::Cancel`] is set (the CLI's SIGINT/SIGTERM), keeping the
//! checkpoint: [`crate::Error::Interrupted`], whose message the front end completes with how to
//! continue.

use crate::api::Control;
use crate::error::{Error, Failures};
use crate::formats::{grid_csv_bytes, grid_summary, with_points, GridSummary, RunInfo};
use crate::resume::grid::{read_manifest_for, refuse_used_out, Manifest, MANIFEST};
use crate::resume::{self, read_checkpoint, spec_difference, total_runtime, FileCheckpoint, ResumeError};
use crate::resume::{RunDir, Shards, CHECKPOINT};
use crate::short::checkpoint::{run_resumable, Finished, GridRun, MemoryCheckpoint, ResumeOptions};
use crate::short::grid::{GridSpec, Shard};
use crate::short::sweep::Summary;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The inputs of a grid run.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Request {
    /// The grid (axes, law, brake, IPs, options), as the front end built it.
    pub spec: GridSpec,
    /// The shard to compute (default: the whole grid).
    pub shard: Shard,
    /// The run folder: new or empty (created and locked), or with `resume` the folder of the run
    /// to continue. `None` (and no `resume`): computed in memory, nothing written.
    pub out: Option<PathBuf>,
    /// Continue the run in `out`.
    pub resume: bool,
    /// The failure policy.
    pub failures: Failures,
    /// Points per chunk (0: the grid's default), a test hook of the front ends.
    pub chunk_points: usize,
    /// A pause after every saved chunk, ms (0: none), a test hook of the front ends.
    pub checkpoint_delay_ms: u64,
}

/// The inputs of a merge of shard folders.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct MergeRequest {
    /// The shards' folders, all of them (the first one's manifest says the grid).
    pub dirs: Vec<PathBuf>,
    /// The merged folder (new or empty).
    pub out: Option<PathBuf>,
}

/// What a grid run or merge did.
#[derive(Serialize)]
pub struct Report {
    /// The grid.
    pub spec: GridSpec,
    /// The shard of the output.
    pub shard: Shard,
    /// The output folder (`None` in memory).
    pub dir: Option<PathBuf>,
    /// summary.json's content with every point attached (the `--json` output).
    pub summary: GridSummary,
    /// Every point of the output, (index, summary), sorted by index.
    pub points: Vec<(usize, Summary)>,
    /// Points read back from the checkpoint (a resumed run).
    pub from_checkpoint: usize,
    /// The folder's lock, held until the report is dropped (the front end writes the figures
    /// meanwhile).
    #[serde(skip)]
    pub lock: Option<RunDir>,
}

/// The library's error of a run folder, with the system's reason of a failed read or write.
fn folder_error(e: ResumeError) -> Error {
    match e {
        ResumeError::Io { context, source } => Error::Io(format!("{context}: {source}")),
        e => e.into(),
    }
}

/// Whether the run keeps its files in a folder.
fn in_folder(req: &Request) -> bool {
    req.out.is_some() || req.resume
}

/// Checks everything that comes before any folder is created or locked: the grid, the shard,
/// and that `out` can hold this run (new or empty; with `resume`, the same run and shard). A
/// front end that makes a new folder for the run calls it first.
pub fn check(req: &Request) -> Result<(), Error> {
    req.spec.validate().map_err(crate::InputError::from)?;
    if in_folder(req) {
        let manifest = Manifest::new(&req.spec, req.shard).map_err(folder_error)?;
        resume::check_start(&manifest, req.out.as_deref(), req.resume).map_err(folder_error)?;
    }
    Ok(())
}

/// Creates (if needed) and locks the new or empty folder `d`, telling the stale-lock note.
fn lock_new(d: &Path, ctl: &Control) -> Result<RunDir, Error> {
    resume::check_out(d).map_err(folder_error)?;
    std::fs::create_dir_all(d)
        .map_err(|e| Error::Io(format!("cannot create output folder {}: {e}", d.display())))?;
    lock(d.to_path_buf(), true, ctl)
}

/// Locks `d` ([`RunDir::lock`]) and tells the note of a stale lock taken over.
fn lock(d: PathBuf, fresh: bool, ctl: &Control) -> Result<RunDir, Error> {
    let mut l = RunDir::lock(d, fresh).map_err(folder_error)?;
    if let Some(note) = l.take_note() {
        ctl.note(&note);
    }
    Ok(l)
}

/// Runs the grid: checks it, computes the shard's missing points (resuming from `out`'s
/// checkpoint), applies the failure policy and writes grid.csv and summary.json.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    check(req)?;
    let Some(out) = req.out.clone().filter(|_| in_folder(req)) else {
        return run_in_memory(req, ctl);
    };
    let spec = &req.spec;
    let manifest = Manifest::new(spec, req.shard).map_err(folder_error)?;
    let dir = if req.resume {
        lock(out, false, ctl)?
    } else {
        lock_new(&out, ctl)?
    };
    let begun = resume::begin::<_, Summary>(&dir, &manifest, spec.len(), req.resume).map_err(folder_error)?;
    if let Some(note) = resume::dropped_note(begun.dropped, "points") {
        ctl.note(&note);
    }
    let from_checkpoint = begun.resumed.len();
    let mut store = FileCheckpoint::open(&dir.join(CHECKPOINT))
        .map_err(folder_error)?
        .with_delay_ms(req.checkpoint_delay_ms);
    let run = compute(req, begun.resumed, &mut store, ctl).map_err(folder_error)?;
    if !run.is_complete() {
        return Err(Error::interrupted(format!(
            "interrupted: {} of {} points are checkpointed in {}",
            run.done.len(),
            req.shard.indices(spec.len()).len(),
            dir.display()
        )));
    }
    let info = RunInfo {
        command: "grid",
        points_computed: run.computed,
        runtime_s: total_runtime(&run.done),
        runtime_invocation_s: run.runtime_s,
        merged_from: None,
    };
    let points = run.points();
    check_failures(spec, &points, &req.failures, ctl)?;
    let summary = write_outputs(&dir, spec, req.shard, &points, info)?;
    warn_did_not_finish(spec, &summary, &points, ctl);
    Ok(Report {
        spec: *spec,
        shard: req.shard,
        dir: Some(dir.to_path_buf()),
        summary,
        points,
        from_checkpoint,
        lock: Some(dir),
    })
}

/// The shard's missing points, chunk by chunk into `store`, with progress and the stop flag.
fn compute<C>(
    req: &Request,
    resumed: Vec<Finished>,
    store: &mut C,
    ctl: &Control,
) -> Result<GridRun, C::Error>
where
    C: crate::short::checkpoint::Checkpoint,
    C::Error: From<crate::short::grid::GridError>,
{
    let spec = &req.spec;
    let chunk = Some(req.chunk_points)
        .filter(|&c| c > 0)
        .unwrap_or_else(|| spec.default_chunk_points());
    let todo = req.shard.indices(spec.len()).len() - resumed.len();
    let per = spec.trajectories_per_point();
    ctl.observer.start("grid", (todo * per) as u64, "trajectories");
    let opts = ResumeOptions {
        chunk_points: chunk,
        stop: Some(ctl.cancel.flag()),
    };
    let run = run_resumable(spec, req.shard, resumed, &opts, store, &|k| {
        ctl.observer.advance(k as u64)
    });
    ctl.observer.finish();
    run
}

/// A grid without a folder: every point of the shard in memory.
fn run_in_memory(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let spec = &req.spec;
    let mut store = MemoryCheckpoint::default();
    let run = compute(req, Vec::new(), &mut store, ctl).map_err(|e| crate::error::input(e.to_string()))?;
    if !run.is_complete() {
        return Err(Error::interrupted(format!(
            "interrupted: {} of {} points computed",
            run.done.len(),
            req.shard.indices(spec.len()).len()
        )));
    }
    let info = RunInfo {
        command: "grid",
        points_computed: run.computed,
        runtime_s: total_runtime(&run.done),
        runtime_invocation_s: run.runtime_s,
        merged_from: None,
    };
    let points = run.points();
    check_failures(spec, &points, &req.failures, ctl)?;
    let summary = with_points(grid_summary(spec, req.shard, &points, info), spec, &points);
    Ok(Report {
        spec: *spec,
        shard: req.shard,
        dir: None,
        summary,
        points,
        from_checkpoint: 0,
        lock: None,
    })
}

/// The failure policy over the grid's points, naming the first failed point.
fn check_failures(
    spec: &GridSpec,
    points: &[(usize, Summary)],
    f: &Failures,
    ctl: &Control,
) -> Result<(), Error> {
    let failed: usize = points.iter().map(|(_, s)| s.failed).sum();
    let Some((i, _)) = points.iter().find(|(_, s)| s.failed > 0) else {
        return Ok(());
    };
    let ts = spec.nd_tension.values();
    let vs = spec.nd_speed.values();
    let (t, v) = (ts[i / vs.len()], vs[i % vs.len()]);
    let first = format!("at the grid point T~0 = {t}, L~'0 = {v}");
    if let Some(w) = f.check(failed, points.len() * spec.ips_per_point(), &first)? {
        ctl.note(&w);
    }
    Ok(())
}

/// Writes grid.csv and summary.json; `points` sorted by index. Returns the summary with the
/// points attached.
fn write_outputs(
    dir: &Path,
    spec: &GridSpec,
    shard: Shard,
    points: &[(usize, Summary)],
    info: RunInfo,
) -> Result<GridSummary, Error> {
    let csv = grid_csv_bytes(spec, points)?;
    resume::write_atomic(&dir.join("grid.csv"), &csv).map_err(folder_error)?;
    let summary = grid_summary(spec, shard, points, info);
    let json = serde_json::to_string_pretty(&summary).map_err(|e| Error::Internal(e.to_string()))?;
    resume::write_atomic(&dir.join("summary.json"), json.as_bytes()).map_err(folder_error)?;
    Ok(with_points(summary, spec, points))
}

/// The warning when IPs of the output did not finish within the time limit.
fn warn_did_not_finish(spec: &GridSpec, s: &GridSummary, points: &[(usize, Summary)], ctl: &Control) {
    if s.did_not_finish == 0 {
        return;
    }
    let at = points.iter().filter(|(_, p)| p.did_not_finish > 0).count();
    ctl.note(&format!(
        "warning: {} of {} IP runs (at {} of {} grid points) did not finish within the time limit \
         t~ = {}: they are in no band and count in AD at their length at the limit; raise --time-limit",
        s.did_not_finish, s.trajectories, at, s.points_in_output, spec.options.t_max
    ));
}

/// The shards read back and checked: the grid, every finished point sorted, their compute time.
struct Gathered {
    spec: GridSpec,
    points: Vec<Finished>,
    runtime_s: f64,
}

/// One shard's compute time: from its checkpoint, or (older checkpoints without per-point times)
/// from its summary.json.
fn shard_runtime(d: &Path, recs: &[Finished]) -> f64 {
    let t = total_runtime(recs);
    if t > 0.0 {
        return t;
    }
    std::fs::read_to_string(d.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v["runtime_s"].as_f64())
        .unwrap_or(0.0)
}

/// Reads and checks the shards of one grid: the same grid, every shard once and complete, and an
/// output folder that is none of them and new or empty.
fn gather(req: &MergeRequest) -> Result<Gathered, ResumeError> {
    let Some(first) = req.dirs.first() else {
        return Err(crate::error::input("folders: give the shards' folders").into());
    };
    let m0 = read_manifest_for(first, "folders")?;
    let spec = m0.exact_spec()?;
    let mut shards = Shards::new(first, m0.shard, req.out.as_deref());
    let mut points = Vec::new();
    let mut runtime_s = 0.0;
    for d in &req.dirs {
        shards.not_the_output(d)?;
        let m = read_manifest_for(d, "folders")?;
        if let Some(diff) = spec_difference(&m0.normalized_exact()?, &m.normalized_exact()?) {
            return Err(crate::error::input(format!(
                "{}: a different grid from {} ({diff}); shards must come from the same grid flags",
                d.display(),
                first.display()
            ))
            .into());
        }
        shards.claim(d, m.shard, true)?;
        let (recs, _) = read_checkpoint::<Summary>(&d.join(CHECKPOINT))?;
        let indices = recs.iter().map(|f| f.index);
        Shards::complete(d, m.shard, indices, spec.len(), "grid point", "grid")?;
        runtime_s += shard_runtime(d, &recs);
        points.extend(recs);
    }
    shards.all_given()?;
    if let Some(o) = &req.out {
        refuse_used_out(o, false)?;
    }
    points.sort_by_key(|f| f.index);
    Ok(Gathered {
        spec,
        points,
        runtime_s,
    })
}

/// Checks a merge before any folder is created: the shards (see [`merge`]) and the output folder.
pub fn merge_check(req: &MergeRequest) -> Result<(), Error> {
    gather(req).map(|_| ()).map_err(folder_error)
}

/// Merges the shard folders of one grid into the files of one unsharded run in `out`, bit for
/// bit: its manifest (shard 1/1), checkpoint, grid.csv and summary.json (the runtime summed over
/// the shards). Refuses mismatched grids, overlapping, missing or unfinished shards.
pub fn merge(req: &MergeRequest, ctl: &Control) -> Result<Report, Error> {
    let g = gather(req).map_err(folder_error)?;
    let Some(out) = &req.out else {
        return Err(crate::error::input("out: merge needs the merged folder").into());
    };
    let dir = lock_new(out, ctl)?;
    let whole = Shard::default();
    let manifest = Manifest::new(&g.spec, whole).map_err(folder_error)?;
    let json = serde_json::to_string_pretty(&manifest).map_err(|e| Error::Internal(e.to_string()))?;
    resume::write_atomic(&dir.join(MANIFEST), json.as_bytes()).map_err(folder_error)?;
    let ckpt: String = g.points.iter().map(Finished::to_line).collect();
    resume::write_atomic(&dir.join(CHECKPOINT), ckpt.as_bytes()).map_err(folder_error)?;
    let info = RunInfo {
        command: "merge",
        // Every point, over the shards' summed computing time.
        points_computed: g.points.len(),
        runtime_s: g.runtime_s,
        runtime_invocation_s: 0.0,
        merged_from: Some(req.dirs.iter().map(|d| d.display().to_string()).collect()),
    };
    let points: Vec<(usize, Summary)> = g.points.iter().map(|f| (f.index, f.summary)).collect();
    let summary = write_outputs(&dir, &g.spec, whole, &points, info)?;
    warn_did_not_finish(&g.spec, &summary, &points, ctl);
    Ok(Report {
        spec: g.spec,
        shard: whole,
        dir: Some(dir.to_path_buf()),
        summary,
        points,
        from_checkpoint: 0,
        lock: Some(dir),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ErrorKind;

    /// A 2 x 2 grid with few IPs.
    fn small() -> GridSpec {
        let mut s = GridSpec::default();
        s.nd_tension.points = 2;
        s.nd_speed.points = 2;
        s.ip_grid.step_deg = 30.0;
        s
    }

    #[test]
    fn a_grid_in_memory_is_the_grid_of_its_points() {
        let spec = small();
        let req = Request {
            spec,
            ..Request::default()
        };
        let Ok(rep) = run(&req, &Control::quiet()) else {
            panic!("the grid runs")
        };
        let want = crate::short::grid::compute_points(&spec, &[0, 1, 2, 3], &|_| {});
        let got: Vec<Summary> = rep.points.iter().map(|p| p.1).collect();
        assert_eq!(got, want);
        assert!(rep.dir.is_none() && rep.lock.is_none());
        assert_eq!(rep.summary.points_in_output, 4);
    }

    #[test]
    fn a_cancelled_grid_is_interrupted_and_resume_needs_a_folder() {
        let ctl = Control::quiet();
        ctl.cancel.cancel();
        let req = Request {
            spec: small(),
            ..Request::default()
        };
        assert_eq!(
            run(&req, &ctl).err().expect("an error").kind(),
            ErrorKind::Interrupted
        );
        let req = Request { resume: true, ..req };
        let e = check(&req).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Input);
        assert!(e.to_string().starts_with("resume: needs --out DIR"), "{e}");
    }
}
