//! `map`: deploy one mission from every initial position of an IP grid (docs/model.md §2.3),
//! either model, in one go or as shard K of N checkpointed in a run folder and resumable
//! ([`crate::map`], [`crate::resume`]); the command's Request -> Report (see [`crate::api`]).
//!
//! The order of the checks and notes is the CLI's: the model, then (unsharded) the dumbbell's
//! refusal of the flexible integrator and the output folder, then the mission (its file's note),
//! the IP grid, the numerics, the threads, the ip-step note, the long-run note; after the run
//! the failure policy and the did-not-finish warning. Figures and the text report stay with the
//! front end (they are drawn from the [`Report`]).

use super::Control;
use crate::error::{check_failures, Error, InputError};
use crate::fields::Dialect;
use crate::flexible;
use crate::formats::{ips_csv_bytes, DumbbellHead, FlexHead, MapHead, ShardSummary};
use crate::map::{run_map, IpEnd, MapModel, MapResult, MapSpec};
use crate::mission::{body_constants, MissionInput};
use crate::resume::map::{resume_error, Manifest};
use crate::resume::{self, FileCheckpoint, RunDir, CHECKPOINT};
use crate::short::checkpoint::{GridRun, ResumeOptions};
use crate::short::grid::Shard;
use crate::short::sweep::{sweep_with_stop, IpGrid, IpResult, Numerics, Outcome, Summary, Sweep};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to map.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Request {
    /// The mission: the front end's fields over the mission file's.
    pub mission: MissionInput,
    /// The mission file's deprecation note, shown once the mission is accepted.
    pub mission_note: Option<String>,
    /// `dumbbell` (default) or `flexible`.
    pub model: Option<String>,
    /// The initial positions.
    pub grid: IpGrid,
    /// Tolerances and the integrator.
    pub numerics: Numerics,
    /// Worker threads (default: all cores), in [1, 1024]; installed once per process.
    pub threads: Option<usize>,
    /// Write the results even when some IPs' integration failed.
    pub keep_going: bool,
    /// Which front end asks: the wording of a refusal's remedy (`--keep-going`, `keep_going=True`).
    pub dialect: Dialect,
    /// The output folder: checked before any work (unsharded), or the run folder of a sharded
    /// map (required by [`run`]; see [`Folders`]).
    pub out: Option<PathBuf>,
    /// Run as shard K of N, checkpointed and resumable in the output folder.
    pub sharded: Option<Sharded>,
}

impl Default for Request {
    fn default() -> Self {
        Request {
            mission: MissionInput::default(),
            mission_note: None,
            model: None,
            grid: IpGrid::default(),
            numerics: Numerics::default(),
            threads: None,
            keep_going: false,
            dialect: Dialect::Cli,
            out: None,
            sharded: None,
        }
    }
}

/// A sharded (or resumed) map.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
pub struct Sharded {
    /// Which shard (1/1: the whole map, checkpointed).
    pub shard: Shard,
    /// Continue the interrupted run in the output folder.
    pub resume: bool,
    /// IPs per chunk (0: the work's default).
    pub chunk_points: usize,
    /// Sleep after every chunk, ms (a test hook; 0 in use).
    pub chunk_delay_ms: u64,
}

/// What a map gives.
#[derive(Debug)]
pub enum Report {
    /// The whole map (unsharded, shard 1/1 or merged): its files are the front end's to write.
    Whole(Box<WholeMap>),
    /// Shard K of N > 1: its ips.csv and summary.json are written in its folder.
    Shard(Box<ShardMap>),
}

/// A whole map.
#[derive(Debug)]
pub struct WholeMap {
    /// The map's mission, model and grid, as summary.json names them.
    pub head: MapHead,
    /// What was computed: the model (the flexible input with its tolerances) and the grid
    /// (`None` for a merge, which has the head only).
    pub spec: Option<MapSpec>,
    /// Per-IP ends, the summary, the distinct trajectories; the flexible model's largest tension.
    pub result: MapResult,
    /// Compute time, s (a sharded map: the summed compute time of its checkpoint).
    pub runtime_s: f64,
    /// Flexible model, unsharded: every IP's largest tension, N (theta-major).
    pub ip_max_tension_n: Option<Vec<f64>>,
    /// A sharded map of one shard: its run folder (locked), where the whole map's files go.
    pub folder: Option<RunDir>,
}

/// Shard K of N > 1 of a map.
#[derive(Debug)]
pub struct ShardMap {
    /// The shard's folder (locked), holding its ips.csv and summary.json.
    pub folder: RunDir,
    /// The shard's summary.json (the mission's label is [`ShardMap::label`]).
    pub summary: ShardSummaryData,
    /// The map's head.
    pub head: MapHead,
}

/// The numbers of a shard's summary.json ([`ShardSummary`] without the borrowed label).
#[derive(Debug, Clone, Copy)]
pub struct ShardSummaryData {
    /// The shard.
    pub shard: Shard,
    /// IPs of the whole map.
    pub ips_total: usize,
    /// IPs of this shard.
    pub ips_in_output: usize,
    /// IPs computed by this invocation.
    pub ips_computed: usize,
    /// IPs taken from the checkpoint.
    pub ips_resumed: usize,
    /// IPs that did not finish within the time limit.
    pub did_not_finish: usize,
    /// IPs whose integration failed (`--keep-going`).
    pub failed: usize,
    /// Summed compute time of the shard's IPs, s.
    pub runtime_s: f64,
    /// Compute time of this invocation, s.
    pub runtime_invocation_s: f64,
}

impl ShardMap {
    /// The mission's label.
    pub fn label(&self) -> &str {
        self.head.label()
    }

    /// The shard's summary.json, as written.
    pub fn summary_json(&self) -> ShardSummary<'_> {
        let s = &self.summary;
        ShardSummary {
            command: "map",
            model: self.head.model(),
            label: self.head.label(),
            shard: s.shard,
            ips_total: s.ips_total,
            ips_in_output: s.ips_in_output,
            ips_computed: s.ips_computed,
            did_not_finish: s.did_not_finish,
            failed: s.failed,
            runtime_s: s.runtime_s,
            runtime_invocation_s: s.runtime_invocation_s,
        }
    }
}

/// How a sharded map gets its run folder, and how an interrupted one is continued: the front
/// end's (the CLI makes a new folder under ./runs/ when none is given, and names its command line).
pub trait Folders {
    /// The run folder, locked: `out` (for a resume, the existing folder; else created, empty),
    /// or a new one for `command` (`map`, `merge`) when `out` is `None`.
    fn open(&self, out: Option<&Path>, resume: bool, command: &str) -> Result<RunDir, Error>;
    /// How to continue the run interrupted in `dir`.
    fn resume_hint(&self, dir: &Path) -> String;
}

/// [`Folders`] for a given output folder only (the default of [`run`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct GivenFolder;

impl Folders for GivenFolder {
    fn open(&self, out: Option<&Path>, resume: bool, _command: &str) -> Result<RunDir, Error> {
        let d = out.ok_or_else(|| InputError::field("out", "a sharded map needs an output folder"))?;
        if !resume {
            resume::check_out(d).map_err(resume_error)?;
            std::fs::create_dir_all(d)
                .map_err(|e| Error::Io(format!("cannot create output folder {}: {e}", d.display())))?;
        }
        RunDir::lock(d.to_path_buf(), !resume).map_err(resume_error)
    }

    fn resume_hint(&self, dir: &Path) -> String {
        format!("the same map with resume, out = {}", dir.display())
    }
}

/// Runs the map ([`run_in`] with [`GivenFolder`]).
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    run_in(req, ctl, &GivenFolder)
}

/// Runs the map; a sharded one in the folder `folders` opens.
pub fn run_in(req: &Request, ctl: &Control, folders: &dyn Folders) -> Result<Report, Error> {
    let flexible = crate::map::is_flexible(req.model.as_deref())?;
    if let Some(s) = &req.sharded {
        let (head, spec) = if flexible {
            prepare_flexible(req, ctl)?
        } else {
            let p = prepare_dumbbell(req, ctl)?;
            (p.head, p.spec)
        };
        return sharded(&Job { req, head, spec }, s, ctl, folders);
    }
    if !flexible && req.numerics.integrator.is_some() {
        return Err(InputError::field(
            "integrator",
            "only used by the flexible model (--model flexible; the dumbbell's integrator is --method)",
        )
        .into());
    }
    if let Some(d) = &req.out {
        resume::check_out(d).map_err(resume_error)?;
    }
    if flexible {
        whole_flexible(req, ctl)
    } else {
        whole_dumbbell(req, ctl)
    }
}

/// The remedy a refusal of failed integrations names, in the front end's words.
pub fn keep_going_remedy(dialect: Dialect) -> &'static str {
    match dialect {
        Dialect::Python => "pass keep_going=True",
        _ => "pass --keep-going to write the results anyway",
    }
}

/// The library's failure policy over `failed` of `total` IPs (`first`: the first one), with the
/// warning of `keep_going` as a note.
fn apply_failure_policy(
    req: &Request,
    ctl: &Control,
    failed: usize,
    total: usize,
    first: &str,
) -> Result<(), Error> {
    let remedy = keep_going_remedy(req.dialect);
    if let Some(w) = check_failures(failed, total, first, req.keep_going, remedy)? {
        ctl.note(&format!(
            "warning: {w}; written as integration_failed (--keep-going)"
        ));
    }
    Ok(())
}

/// The first IP whose integration failed, as the failure message names it.
pub fn first_failed(ips: &[IpResult]) -> String {
    ips.iter()
        .find(|r| r.end.outcome == Outcome::Failed)
        .map(|r| format!("theta0 = {} deg, phi0 = {} deg", r.theta0_deg, r.phi0_deg))
        .unwrap_or_default()
}

/// The warning of a whole map whose IPs did not all finish within the time limit.
pub fn did_not_finish_note(head: &MapHead, s: &Summary) -> Option<String> {
    if s.did_not_finish == 0 {
        return None;
    }
    Some(match head {
        MapHead::Dumbbell(h) => format!(
            "warning: {} of {} IPs did not finish within the time limit t~ = {}: they are in no band, \
             count in AD at their length at the limit, and are red in the map; raise --time-limit",
            s.did_not_finish, s.n_ips, h.options.t_max
        ),
        MapHead::Flexible(h) => format!(
            "warning: {} of {} IPs did not finish within max-duration {} s: they are in no band and count in AD at their length then; raise --max-duration",
            s.did_not_finish, s.n_ips, h.max_duration_s
        ),
    })
}

/// Trajectories one thread integrates per second, conservatively (SIMD lanes; the scalar path
/// is about 10x slower), for the long-run note.
pub const LANE_RATE_PER_THREAD: f64 = 2.5e5;

/// The note of a run of `trajectories` that will take more than a minute by a conservative
/// estimate on the current thread pool (`lanes`: in SIMD lanes).
pub fn long_run_note(trajectories: usize, lanes: bool) -> Option<String> {
    let threads = rayon::current_num_threads().max(1) as f64;
    let rate = if lanes {
        LANE_RATE_PER_THREAD
    } else {
        LANE_RATE_PER_THREAD / 10.0
    };
    let est = trajectories as f64 / (rate * threads);
    (est > 60.0).then(|| {
        format!(
            "note: {trajectories} trajectories to integrate; estimated {} min on {} thread(s)",
            (est / 60.0).ceil(),
            threads
        )
    })
}

/// Installs the thread pool size (once per process; a later call keeps the first pool).
pub fn install_threads(threads: Option<usize>) -> Result<(), Error> {
    if let Some(n) = threads {
        if n == 0 || n > 1024 {
            return Err(InputError::field("threads", format!("must be in [1, 1024], got {n}")).into());
        }
        let _ = rayon::ThreadPoolBuilder::new().num_threads(n).build_global();
    }
    Ok(())
}

/// The validated IP grid of a request.
fn checked_grid(g: &IpGrid) -> Result<IpGrid, Error> {
    g.validate().map_err(|e| crate::error::input(e.to_string()))?;
    Ok(*g)
}

/// A prepared dumbbell map.
struct Dumbbell {
    head: MapHead,
    spec: MapSpec,
    /// Whether it runs in SIMD lanes (for the long-run estimate).
    lanes: bool,
}

/// The dumbbell map's head and spec from the request (validated; notes shown).
fn prepare_dumbbell(req: &Request, ctl: &Control) -> Result<Dumbbell, Error> {
    let m = req.mission.resolve_sweepable()?;
    if let Some(note) = &req.mission_note {
        ctl.note(note);
    }
    let grid = checked_grid(&req.grid)?;
    let mut opts = req.numerics.sweep_options()?;
    opts.brake = m.brake;
    install_threads(req.threads)?;
    if !grid.ends_on_max() {
        let (t, p) = (grid.thetas(), grid.phis());
        ctl.note(&format!(
            "note: ip-step {} does not divide the ranges: theta0 ends at {}, phi0 at {}",
            grid.step_deg,
            t[t.len() - 1],
            p[p.len() - 1]
        ));
    }
    let lanes = opts.formulation == tetherdyn_models::short::Formulation::Cartesian && m.law.is_friction();
    let head = MapHead::Dumbbell(DumbbellHead {
        mission: m.dim.clone(),
        label: m.label.clone(),
        law: m.law,
        nd_tension: m.nd.nd_tension,
        nd_speed: m.nd.nd_speed,
        brake: opts.brake.name().to_string(),
        ip_grid: grid,
        options: opts,
    });
    let spec = MapSpec {
        model: MapModel::Dumbbell {
            law: m.law,
            nd_speed: m.nd.nd_speed,
            options: opts,
        },
        grid,
    };
    Ok(Dumbbell { head, spec, lanes })
}

/// The flexible map's head and spec from the request (validated; the mission file's note shown).
fn prepare_flexible(req: &Request, ctl: &Control) -> Result<(MapHead, MapSpec), Error> {
    let fm = flexible::resolve_with_numerics(&req.mission, &req.numerics)?;
    if let Some(note) = &req.mission_note {
        ctl.note(note);
    }
    let grid = checked_grid(&req.grid)?;
    install_threads(req.threads)?;
    let dim = fm
        .short
        .dim
        .clone()
        .ok_or_else(|| InputError::field("mission", "the flexible model takes a dimensional mission"))?;
    let omega = dim.orbital_rate();
    let head = MapHead::Flexible(FlexHead {
        dim,
        label: fm.label.clone(),
        constants: body_constants(&fm.input.body, false),
        law: fm.short.law.name().to_string(),
        segments: fm.input.segments,
        mass_a_kg: fm.input.mass_a_kg,
        mass_b_kg: fm.input.mass_b_kg,
        mbar_kg: fm.mbar_kg,
        nd_tension: fm.short.nd.nd_tension,
        nd_speed: fm.short.nd.nd_speed,
        ip_grid: grid,
        max_duration_s: fm.input.max_duration_s,
    });
    let spec = MapSpec {
        model: MapModel::Flexible {
            input: Box::new(fm.input),
            omega_rad_s: omega,
        },
        grid,
    };
    Ok((head, spec))
}

/// The message of a whole map stopped before it finished (nothing is written).
const STOPPED: &str = "interrupted: the map was stopped before it finished; nothing was written";

/// The unsharded dumbbell map.
fn whole_dumbbell(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let Dumbbell { head, spec, lanes } = prepare_dumbbell(req, ctl)?;
    let MapModel::Dumbbell {
        law,
        nd_speed,
        options,
    } = &spec.model
    else {
        unreachable!("a dumbbell map")
    };
    let n = spec.len();
    if let Some(note) = long_run_note(n, lanes) {
        ctl.note(&note);
    }
    ctl.observer.start("map", n as u64, "IPs");
    let start = Instant::now();
    let progress = |k: usize| ctl.observer.advance(k as u64);
    let stop = Some(ctl.cancel.flag());
    let sw = sweep_with_stop(law, *nd_speed, &spec.grid, options, &progress, stop);
    let runtime_s = start.elapsed().as_secs_f64();
    ctl.observer.finish();
    let sweep = sw.ok_or_else(|| Error::Interrupted(STOPPED.into()))?;
    let result = MapResult {
        sweep,
        max_tension_n: None,
    };
    finish_whole(req, ctl, (head, spec), result, runtime_s, None)
}

/// The unsharded flexible map.
fn whole_flexible(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let (head, spec) = prepare_flexible(req, ctl)?;
    let MapModel::Flexible { input, omega_rad_s } = &spec.model else {
        unreachable!("a flexible map")
    };
    ctl.observer.start("map", spec.len() as u64, "IPs");
    let start = Instant::now();
    let progress = |k: usize| ctl.observer.advance(k as u64);
    let stop = Some(ctl.cancel.flag());
    let m = flexible::map_with_stop(input, &spec.grid, *omega_rad_s, &progress, stop)?;
    let runtime_s = start.elapsed().as_secs_f64();
    ctl.observer.finish();
    let m = m.ok_or_else(|| Error::Interrupted(STOPPED.into()))?;
    let tensions: Vec<f64> = m.ips.iter().map(|ip| ip.summary.max_tension_n).collect();
    let result = MapResult {
        max_tension_n: Some(tensions.iter().copied().fold(0.0, f64::max)),
        sweep: m.sweep,
    };
    finish_whole(req, ctl, (head, spec), result, runtime_s, Some(tensions))
}

/// The failure policy and the warnings of a whole map, and its report.
fn finish_whole(
    req: &Request,
    ctl: &Control,
    (head, spec): (MapHead, MapSpec),
    result: MapResult,
    runtime_s: f64,
    ip_max_tension_n: Option<Vec<f64>>,
) -> Result<Report, Error> {
    let s = &result.sweep.summary;
    apply_failure_policy(req, ctl, s.failed, s.n_ips, &first_failed(&result.sweep.ips))?;
    if let Some(w) = did_not_finish_note(&head, s) {
        ctl.note(&w);
    }
    Ok(Report::Whole(Box::new(WholeMap {
        head,
        spec: Some(spec),
        result,
        runtime_s,
        ip_max_tension_n,
        folder: None,
    })))
}

/// A sharded map's request, head and spec.
struct Job<'a> {
    req: &'a Request,
    head: MapHead,
    spec: MapSpec,
}

/// Shard K of N of the map, resuming its folder when asked: each finished chunk is appended to
/// the checkpoint before the next starts; stops after the chunk in progress when cancelled.
fn sharded(job: &Job, s: &Sharded, ctl: &Control, folders: &dyn Folders) -> Result<Report, Error> {
    let Job { req, head, spec } = job;
    let manifest = Manifest::new(head, spec, s.shard).map_err(resume_error)?;
    let out = req.out.as_deref();
    resume::check_start(&manifest, out, s.resume).map_err(resume_error)?;
    let mut dir = folders.open(out, s.resume, "map")?;
    if let Some(note) = dir.take_note() {
        ctl.note(&note);
    }
    let total = spec.len();
    let begun = resume::begin::<_, IpEnd>(dir.path(), &manifest, total, s.resume).map_err(resume_error)?;
    if let Some(note) = resume::dropped_note(begun.dropped, "IPs") {
        ctl.note(&note);
    }
    let in_shard = s.shard.indices(total).len();
    let todo = in_shard - begun.resumed.len();
    let mut store = FileCheckpoint::open(&dir.path().join(CHECKPOINT))
        .map_err(resume_error)?
        .with_delay_ms(s.chunk_delay_ms);
    let opts = ResumeOptions {
        chunk_points: s.chunk_points,
        stop: Some(ctl.cancel.flag()),
    };
    ctl.observer.start("map", todo as u64, "IPs");
    let progress = |k: usize| ctl.observer.advance(k as u64);
    let run = run_map(spec, s.shard, begun.resumed, &opts, &mut store, &progress);
    ctl.observer.finish();
    let run = run.map_err(resume_error)?;
    if !run.is_complete() {
        return Err(Error::Interrupted(format!(
            "interrupted: {} of {in_shard} IPs are checkpointed in {}; continue with:\n  {}",
            run.done.len(),
            dir.path().display(),
            folders.resume_hint(dir.path())
        )));
    }
    finish_shard(job, s, ctl, dir, run)
}

/// The end of a complete shard: the failure policy, then the whole map (shard 1/1) or the
/// shard's ips.csv and summary.json.
fn finish_shard(
    job: &Job,
    s: &Sharded,
    ctl: &Control,
    dir: RunDir,
    run: GridRun<IpEnd>,
) -> Result<Report, Error> {
    let Job { req, head, spec } = job;
    let runtime_s = resume::total_runtime(&run.done);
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
        apply_failure_policy(req, ctl, failed, ips.len(), &first_failed(&ips))?;
    }
    if s.shard.n == 1 {
        let result = spec.assemble(run.points()).map_err(|e| Error::Input(e.into()))?;
        if let Some(w) = did_not_finish_note(head, &result.sweep.summary) {
            ctl.note(&w);
        }
        return Ok(Report::Whole(Box::new(WholeMap {
            head: head.clone(),
            spec: Some(spec.clone()),
            result,
            runtime_s,
            ip_max_tension_n: None,
            folder: Some(dir),
        })));
    }
    let csv = ips_csv_bytes(&ips, head.dim()).map_err(|e| Error::Internal(e.to_string()))?;
    resume::write_atomic(&dir.path().join("ips.csv"), &csv).map_err(resume_error)?;
    let did_not_finish = ips
        .iter()
        .filter(|r| r.end.outcome == Outcome::DidNotFinish)
        .count();
    if did_not_finish > 0 {
        ctl.note(&format!(
            "warning: {did_not_finish} of {} IPs of this shard did not finish within the time limit (see the merged map)",
            ips.len()
        ));
    }
    let shard = ShardMap {
        folder: dir,
        head: head.clone(),
        summary: ShardSummaryData {
            shard: s.shard,
            ips_total: spec.len(),
            ips_in_output: ips.len(),
            ips_computed: run.computed,
            ips_resumed: run.resumed,
            did_not_finish,
            failed,
            runtime_s,
            runtime_invocation_s: run.runtime_s,
        },
    };
    let json =
        serde_json::to_string_pretty(&shard.summary_json()).map_err(|e| Error::Internal(e.to_string()))?;
    resume::write_atomic(&shard.folder.path().join("summary.json"), json.as_bytes()).map_err(resume_error)?;
    Ok(Report::Shard(Box::new(shard)))
}

/// What to merge: the folders of all N shards of one map (`map --shard K/N`), and the output
/// folder of the merged map (default: the front end's new folder).
#[derive(Debug, Clone, Default)]
pub struct MergeRequest {
    /// The shards' folders.
    pub dirs: Vec<PathBuf>,
    /// The merged map's folder.
    pub out: Option<PathBuf>,
}

/// Merges the shards of one map into the whole map ([`merge_in`] with [`GivenFolder`]).
pub fn merge(req: &MergeRequest, ctl: &Control) -> Result<Box<WholeMap>, Error> {
    merge_in(req, ctl, &GivenFolder)
}

/// Merges the shards of one map into the whole map, bit for bit an unsharded map's (the
/// checkpoints hold every end as bit patterns): refuses mismatched maps and overlapping,
/// missing or unfinished shards; writes the merged folder's manifest (shard 1/1) and checkpoint,
/// so that it is itself a complete run. Its ips.csv, summary.json and figures are the front
/// end's to write into [`WholeMap::folder`].
pub fn merge_in(req: &MergeRequest, ctl: &Control, folders: &dyn Folders) -> Result<Box<WholeMap>, Error> {
    use crate::resume::map::{read_manifest_for, refuse_used_out, MANIFEST};
    use crate::resume::{read_checkpoint, Shards};
    let first = req
        .dirs
        .first()
        .ok_or_else(|| InputError::field("folders", "no shard folders given"))?;
    let m0 = read_manifest_for(first, "folders").map_err(resume_error)?;
    let head = m0.exact_head().map_err(resume_error)?;
    let total = m0.ips_total;
    let mut shards = Shards::new(first, m0.shard, req.out.as_deref());
    let mut points = Vec::new();
    let mut runtime_s = 0.0;
    for d in &req.dirs {
        shards.not_the_output(d).map_err(resume_error)?;
        let m = read_manifest_for(d, "folders").map_err(resume_error)?;
        if let Some(diff) = m0.difference(&m).map_err(resume_error)? {
            return Err(crate::error::input(format!(
                "{}: a different map from {} ({diff}); shards must come from the same map flags",
                d.display(),
                first.display()
            ))
            .into());
        }
        shards
            .claim(d, m.shard, m.ips_total == total)
            .map_err(resume_error)?;
        let (recs, _) = read_checkpoint::<IpEnd>(&d.join(CHECKPOINT)).map_err(resume_error)?;
        Shards::complete(d, m.shard, recs.iter().map(|f| f.index), total, "IP", "map")
            .map_err(resume_error)?;
        runtime_s += resume::total_runtime(&recs);
        points.extend(recs);
    }
    shards.all_given().map_err(resume_error)?;
    if let Some(o) = &req.out {
        refuse_used_out(o, false).map_err(resume_error)?;
    }
    points.sort_by_key(|f| f.index);
    let result = crate::map::assemble_map(
        head.ip_grid(),
        m0.trajectories,
        points.iter().map(|f| (f.index, f.summary)),
    )
    .map_err(|e| crate::error::input(format!("folders: {e}")))?;
    let mut dir = folders.open(req.out.as_deref(), false, "merge")?;
    if let Some(note) = dir.take_note() {
        ctl.note(&note);
    }
    let mut manifest = m0.clone();
    manifest.shard = Shard::default();
    manifest.ips_in_shard = total;
    let json = serde_json::to_string_pretty(&manifest).map_err(|e| Error::Internal(e.to_string()))?;
    resume::write_atomic(&dir.path().join(MANIFEST), json.as_bytes()).map_err(resume_error)?;
    let ckpt: String = points.iter().map(|f| f.to_line()).collect();
    resume::write_atomic(&dir.path().join(CHECKPOINT), ckpt.as_bytes()).map_err(resume_error)?;
    if let Some(w) = did_not_finish_note(&head, &result.sweep.summary) {
        ctl.note(&w);
    }
    Ok(Box::new(WholeMap {
        head,
        spec: None,
        result,
        runtime_s,
        ip_max_tension_n: None,
        folder: Some(dir),
    }))
}

/// The per-IP sweep of a whole map (for the front ends' arrays).
impl WholeMap {
    /// The sweep: per-IP results (theta-major), summary, distinct trajectories.
    pub fn sweep(&self) -> &Sweep {
        &self.result.sweep
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::{Cancel, Observer};
    use crate::short::sweep::sweep;

    /// Cancels its token at the first progress report.
    struct CancelAtFirst(Cancel);

    impl Observer for CancelAtFirst {
        fn advance(&self, _n: u64) {
            self.0.cancel();
        }
    }

    fn request() -> Request {
        Request {
            grid: IpGrid {
                step_deg: 2.0,
                ..IpGrid::default()
            },
            ..Request::default()
        }
    }

    #[test]
    fn an_uncancelled_map_is_the_sweep_bit_for_bit() {
        let req = request();
        let Report::Whole(w) = run(&req, &Control::quiet()).unwrap() else {
            panic!("a whole map")
        };
        let m = req.mission.resolve_sweepable().unwrap();
        let mut o = req.numerics.sweep_options().unwrap();
        o.brake = m.brake;
        let sw = sweep(&m.law, m.nd.nd_speed, &req.grid, &o);
        assert_eq!(w.result.sweep, sw);
        assert_eq!(w.result.max_tension_n, None);
    }

    #[test]
    fn a_request_is_plain_data_that_round_trips_through_json() {
        let req = request();
        let text = serde_json::to_string(&req).unwrap();
        let back: Request = serde_json::from_str(&text).unwrap();
        assert_eq!(serde_json::to_string(&back).unwrap(), text);
        let (Report::Whole(a), Report::Whole(b)) = (
            run(&req, &Control::quiet()).unwrap(),
            run(&back, &Control::quiet()).unwrap(),
        ) else {
            panic!("whole maps")
        };
        assert_eq!(a.result.sweep, b.result.sweep);
    }

    #[test]
    fn a_cancelled_map_stops_and_is_interrupted() {
        let cancel = Cancel::new();
        let obs = CancelAtFirst(cancel.clone());
        let ctl = Control::new(cancel, &obs);
        let e = run(&request(), &ctl).unwrap_err();
        assert_eq!(e.kind(), crate::ErrorKind::Interrupted, "{e}");
        let cancel = Cancel::new();
        cancel.cancel();
        let e = run(&request(), &Control::new(cancel, &crate::api::Silent)).unwrap_err();
        assert_eq!(e.kind(), crate::ErrorKind::Interrupted);
    }

    #[test]
    fn bad_input_names_its_field() {
        let mut req = request();
        req.model = Some("rigid".into());
        assert_eq!(
            run(&req, &Control::quiet()).unwrap_err().field_name(),
            Some("model")
        );
        let mut req = request();
        req.numerics.integrator = Some("implicit".into());
        assert_eq!(
            run(&req, &Control::quiet()).unwrap_err().field_name(),
            Some("integrator")
        );
        let mut req = request();
        req.threads = Some(0);
        assert_eq!(
            run(&req, &Control::quiet()).unwrap_err().field_name(),
            Some("threads")
        );
    }
}
