//! The files of a resumable run (`grid`, `map --shard K/N`) and of a merge: the manifests (the
//! exact spec, floats as bit patterns), the checkpoint file of finished points (the line format of
//! [`crate::short::checkpoint`]), the output folder's lock and the atomic writes, the `K/N` shard
//! rule and the checks that shards fit together. Every front end (the CLI, Python, the server)
//! reads and writes the same folders through this module.
//!
//! A fresh run: [`check_start`] (before any folder exists), lock the folder ([`RunDir::lock`]),
//! then [`begin`] writes the manifest and an empty checkpoint; a resumed run: [`check_start`]
//! compares the stored manifest with the given one, [`begin`] reads back the finished points and
//! rewrites the clean checkpoint. The points are then computed by
//! [`crate::short::checkpoint::run_work`] with a [`FileCheckpoint`] as the store.
//!
//! Nothing here prints: what a front end shows (a note, a warning) is returned as text.

mod exact;
mod files;
pub mod grid;
pub mod map;
pub mod shard;

pub use exact::{exact, inexact, read_manifest_file, spec_difference};
pub use files::{
    check_out, check_out_with, read_checkpoint, refuse_live_lock, refuse_used_out_of, write_atomic,
    FileCheckpoint, RunDir, LOCK,
};
pub use shard::{parse_shard, Shards};

use crate::error::InputError;
use crate::short::checkpoint::{Finished, Stored};
use crate::short::grid::{GridError, Shard};
use serde::Serialize;
use std::path::Path;

/// Name of the checkpoint file of a run folder (grids and maps).
pub const CHECKPOINT: &str = "checkpoint.jsonl";

/// Why a resumable run's files could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    /// Bad input: a folder that is not the run's, a different spec, a refused `--out`, a bad
    /// shard (front ends show it as any input error).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The work's own error, from the run's spec (as [`crate::short::checkpoint::run_work`]
    /// returns it).
    #[error(transparent)]
    Work(#[from] GridError),
    /// A file could not be read or written: `context` names it, `source` says why.
    #[error("{context}")]
    Io {
        /// What was done, e.g. `cannot read DIR/checkpoint.jsonl`.
        context: String,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// A manifest could not be written or read back as JSON.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A manifest whose exact floats are damaged.
    #[error("{0}")]
    Damaged(String),
}

impl From<crate::short::checkpoint::CheckpointError> for ResumeError {
    fn from(e: crate::short::checkpoint::CheckpointError) -> Self {
        ResumeError::Work(GridError::from(e))
    }
}

impl From<ResumeError> for crate::Error {
    /// Input and the work's input errors are [`crate::ErrorKind::Input`], file failures
    /// [`crate::ErrorKind::Io`], a damaged or unwritable manifest [`crate::ErrorKind::Internal`].
    fn from(e: ResumeError) -> Self {
        match e {
            ResumeError::Input(i) => crate::Error::Input(i),
            ResumeError::Work(w) => crate::Error::Input(w.into()),
            ResumeError::Io { .. } => crate::Error::Io(e.to_string()),
            ResumeError::Json(_) | ResumeError::Damaged(_) => crate::Error::Internal(e.to_string()),
        }
    }
}

impl ResumeError {
    /// An [`ResumeError::Io`] with its context.
    pub fn io(context: impl Into<String>, source: std::io::Error) -> Self {
        ResumeError::Io {
            context: context.into(),
            source,
        }
    }
}

/// `bail!` for the input errors of this module.
macro_rules! bail {
    ($($arg:tt)*) => { return Err($crate::resume::ResumeError::Input($crate::error::input(format!($($arg)*)))) };
}
pub(crate) use bail;

/// The manifest of a resumable run's folder, as [`check_start`] and [`begin`] use it.
pub trait RunManifest: Serialize {
    /// The manifest's file name (`grid_manifest.json`, `map_manifest.json`).
    const NAME: &'static str;
    /// What the run is, as the messages say it (`grid`, `map`).
    const WHAT: &'static str;
    /// What `--resume` continues, as its message says it (`run`, `map`).
    const CONTINUES: &'static str;
    /// The shard the folder holds.
    fn shard(&self) -> Shard;
    /// Reads the manifest of `dir`; an input error naming `field` when missing or unreadable.
    fn read(dir: &Path, field: &str) -> Result<Self, ResumeError>
    where
        Self: Sized;
    /// Where the run `stored` (read back) differs from the one `given`, readable (stored value
    /// first); `None` when they are the same run.
    fn difference(stored: &Self, given: &Self) -> Result<Option<String>, ResumeError>;
    /// Refuses an `--out` folder that is neither new nor empty; `resume_hint`: mention `--resume`
    /// when it holds a run of this kind.
    fn refuse_used_out(dir: &Path, resume_hint: bool) -> Result<(), ResumeError>;
}

/// Checks, before any folder is created or locked, that the run can start: with `resume`, `out`
/// must hold the same run (`given`) and shard; without, `out` (if given) must be new or empty.
pub fn check_start<M: RunManifest>(given: &M, out: Option<&Path>, resume: bool) -> Result<(), ResumeError> {
    if resume {
        let Some(d) = out else {
            bail!(
                "resume: needs --out DIR, the folder of the {} to continue",
                M::CONTINUES
            );
        };
        let old = M::read(d, "resume")?;
        if let Some(diff) = M::difference(&old, given)? {
            bail!(
                "resume: the {} differs from the one in {} ({diff}; stored vs given); use the same flags or a new --out folder",
                M::WHAT,
                d.join(M::NAME).display()
            );
        }
        let (was, now) = (old.shard(), given.shard());
        if was != now {
            bail!(
                "resume: {} holds shard {}/{}, not {}/{}",
                d.display(),
                was.k,
                was.n,
                now.k,
                now.n
            );
        }
    } else if let Some(d) = out {
        M::refuse_used_out(d, true)?;
    }
    Ok(())
}

/// What [`begin`] found in the (locked) run folder.
#[derive(Debug, Clone)]
pub struct Begun<T> {
    /// The finished points read back (a resumed run), of the shard and the work only.
    pub resumed: Vec<Finished<T>>,
    /// Damaged or torn checkpoint lines dropped (their points are recomputed).
    pub dropped: usize,
}

/// Prepares the locked folder `dir` of a run of `total` points: with `resume`, reads back the
/// finished points of `shard` and rewrites the clean checkpoint (so that appends never follow a
/// torn line); else writes the manifest, then an empty checkpoint (a run killed between the two
/// writes leaves a folder that resumes rather than one that is refused as not empty).
pub fn begin<M: RunManifest, T: Stored>(
    dir: &Path,
    manifest: &M,
    total: usize,
    resume: bool,
) -> Result<Begun<T>, ResumeError> {
    let ckpt = dir.join(CHECKPOINT);
    let shard = manifest.shard();
    if resume {
        let (recs, dropped) = read_checkpoint::<T>(&ckpt)?;
        let resumed: Vec<Finished<T>> = recs
            .into_iter()
            .filter(|f| f.index < total && shard.contains(f.index))
            .collect();
        let clean: String = resumed.iter().map(Finished::to_line).collect();
        write_atomic(&ckpt, clean.as_bytes())?;
        Ok(Begun { resumed, dropped })
    } else {
        write_atomic(
            &dir.join(M::NAME),
            serde_json::to_string_pretty(manifest)?.as_bytes(),
        )?;
        write_atomic(&ckpt, b"")?;
        Ok(Begun {
            resumed: Vec::new(),
            dropped: 0,
        })
    }
}

/// The note on the dropped checkpoint lines of a resumed run (`items`: `points`, `IPs`), if any.
pub fn dropped_note(dropped: usize, items: &str) -> Option<String> {
    (dropped > 0).then(|| {
        format!("note: dropped {dropped} damaged or torn checkpoint line(s); those {items} are recomputed")
    })
}

/// The compute time of the finished points, s (in index order, so the sum is deterministic).
pub fn total_runtime<T>(done: &[Finished<T>]) -> f64 {
    done.iter().map(|f| f.runtime_s).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::short::grid::{Axis, GridSpec};
    use crate::short::sweep::{IpGrid, Summary, SweepOptions};
    use std::path::PathBuf;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("tetherdyn-resume-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    fn spec(points: usize) -> GridSpec {
        let axis = Axis {
            min: 1.0,
            max: 2.0,
            points,
            log: false,
        };
        GridSpec {
            nd_tension: axis,
            nd_speed: axis,
            nd_k: None,
            ip_grid: IpGrid::default(),
            options: SweepOptions::default(),
        }
    }

    #[test]
    fn a_run_folder_starts_resumes_and_refuses_another_run() {
        let d = scratch("run");
        let m = grid::Manifest::new(&spec(2), Shard::default()).unwrap();
        check_start(&m, Some(&d), false).unwrap();
        std::fs::create_dir_all(&d).unwrap();
        let lock = RunDir::lock(d.clone(), true).unwrap();
        let b = begin::<_, Summary>(&lock, &m, 4, false).unwrap();
        assert!(b.resumed.is_empty() && d.join(grid::MANIFEST).exists());
        assert_eq!(std::fs::read(d.join(CHECKPOINT)).unwrap(), b"");
        drop(lock);
        assert!(!d.join(LOCK).exists());
        // The same folder again without --resume: refused with the hint.
        let e = check_start(&m, Some(&d), false).unwrap_err().to_string();
        assert!(
            e.contains("already holds a grid run") && e.contains("--resume"),
            "{e}"
        );
        // With --resume: the same grid is accepted, another is refused naming the difference.
        check_start(&m, Some(&d), true).unwrap();
        let other = grid::Manifest::new(&spec(3), Shard::default()).unwrap();
        let e = check_start(&other, Some(&d), true).unwrap_err().to_string();
        assert!(
            e.starts_with("resume: the grid differs") && e.contains("2 vs 3"),
            "{e}"
        );
        // A torn line is dropped and the clean checkpoint rewritten.
        let f = Finished {
            index: 1,
            summary: Summary::default(),
            runtime_s: 0.5,
        };
        let line = f.to_line();
        std::fs::write(d.join(CHECKPOINT), format!("{line}{}", &line[..10])).unwrap();
        let b = begin::<_, Summary>(&d, &m, 4, true).unwrap();
        assert_eq!((b.resumed.len(), b.dropped), (1, 1));
        assert_eq!(std::fs::read_to_string(d.join(CHECKPOINT)).unwrap(), line);
        assert!(dropped_note(b.dropped, "points")
            .unwrap()
            .contains("those points are recomputed"));
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn a_stale_lock_is_taken_over_with_a_note_and_a_live_one_refused() {
        let d = scratch("lock");
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join(LOCK), "999999999").unwrap();
        let mut lock = RunDir::lock(d.clone(), true).unwrap();
        let note = lock.take_note().unwrap();
        assert!(
            note.starts_with("note: took over the stale lock of pid 999999999"),
            "{note}"
        );
        assert!(lock.take_note().is_none());
        drop(lock);
        if Path::new("/proc/1").exists() {
            std::fs::write(d.join(LOCK), "1").unwrap();
            let e = RunDir::lock(d.clone(), false).unwrap_err().to_string();
            assert!(e.ends_with("is in use by a running tetherdyn (pid 1)"), "{e}");
            std::fs::remove_file(d.join(LOCK)).unwrap();
        }
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn atomic_writes_leave_no_temporary_file() {
        let d = scratch("atomic");
        std::fs::create_dir_all(&d).unwrap();
        write_atomic(&d.join("a.txt"), b"x").unwrap();
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.txt")]);
        let e = write_atomic(&d.join("missing/a.txt"), b"x").unwrap_err();
        assert!(matches!(e, ResumeError::Io { .. }) && e.to_string().starts_with("cannot create"));
        std::fs::remove_dir_all(&d).ok();
    }
}
