//! The files of a run folder: atomic writes (temporary file, then rename) so that an interrupted
//! or failed run never leaves a partial file; the folder's lock (`.lock`, holding the pid of the
//! run); the checks of an `--out` folder; the checkpoint file, read back and appended to.

use super::bail;
use super::ResumeError;
use crate::short::checkpoint::{parse_lines, Checkpoint, Finished, Stored};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically: a sibling temporary file is written, synced and renamed.
/// On any failure the temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ResumeError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| -> Result<(), ResumeError> {
        let mut f = fs::File::create(&tmp)
            .map_err(|e| ResumeError::io(format!("cannot create {}", tmp.display()), e))?;
        f.write_all(bytes)
            .map_err(|e| ResumeError::io(format!("cannot write {}", tmp.display()), e))?;
        f.sync_all().ok();
        fs::rename(&tmp, path).map_err(|e| ResumeError::io(format!("cannot write {}", path.display()), e))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// The name of the lock file of a run folder (holds the pid of the run).
pub const LOCK: &str = ".lock";

/// Refuses an `--out` folder that exists and is not a folder, is locked by a live run or holds
/// anything but a stale lock: nothing of another run or another tool is ever overwritten.
pub fn check_out(d: &Path) -> Result<(), ResumeError> {
    check_out_with(d, |_| Ok(()))
}

/// [`check_out_with`] for the folders of resumable runs: refuses an `--out` folder that holds
/// the manifest `manifest` (`what`: the run it names, e.g. `a grid run`), mentioning `--resume`
/// with `resume_hint`, or anything else.
pub fn refuse_used_out_of(
    d: &Path,
    manifest: &str,
    what: &str,
    resume_hint: bool,
) -> Result<(), ResumeError> {
    check_out_with(d, |d| {
        if d.join(manifest).exists() {
            let resume = if resume_hint {
                "continue it with --resume or "
            } else {
                ""
            };
            bail!(
                "out: {} already holds {what} ({manifest}); {resume}choose another folder",
                d.display()
            );
        }
        Ok(())
    })
}

/// [`check_out`] with a command-specific refusal `used` of a non-empty folder (tried before the
/// generic one), such as grid's hint to `--resume` a grid run.
pub fn check_out_with(
    d: &Path,
    used: impl FnOnce(&Path) -> Result<(), ResumeError>,
) -> Result<(), ResumeError> {
    if !d.exists() {
        return Ok(());
    }
    if !d.is_dir() {
        bail!(
            "out: {} exists and is not a folder; choose a new or empty folder",
            d.display()
        );
    }
    refuse_live_lock(d)?;
    if !is_empty(d) {
        used(d)?;
        bail!("out: {} is not empty; choose a new or empty folder", d.display());
    }
    Ok(())
}

/// Refuses a folder whose lock is held by a live process.
pub fn refuse_live_lock(d: &Path) -> Result<(), ResumeError> {
    if let Some(Holder::Live(pid)) = lock_holder(d) {
        bail!(
            "out: {} is in use by a running tetherdyn (pid {pid})",
            d.display()
        );
    }
    Ok(())
}

/// Whether `d` holds nothing but (perhaps) a lock file.
fn is_empty(d: &Path) -> bool {
    fs::read_dir(d)
        .map(|r| r.flatten().all(|e| e.file_name() == LOCK))
        .unwrap_or(false)
}

enum Holder {
    Live(u32),
    /// A dead pid, or a lock without one.
    Stale(Option<u32>),
}

fn lock_holder(d: &Path) -> Option<Holder> {
    let p = d.join(LOCK);
    let mut text = fs::read_to_string(&p).ok()?;
    if text.trim().is_empty() {
        // Just created by another run that has not written its pid yet.
        std::thread::sleep(std::time::Duration::from_millis(50));
        text = fs::read_to_string(&p).ok()?;
    }
    Some(match text.trim().parse::<u32>() {
        Ok(pid) if pid_alive(pid) => Holder::Live(pid),
        Ok(pid) => Holder::Stale(Some(pid)),
        Err(_) => Holder::Stale(None),
    })
}

fn pid_alive(pid: u32) -> bool {
    // Our own pid in a lock is a leftover of an earlier process with the same pid.
    if pid == 0 || pid == std::process::id() {
        return false;
    }
    #[cfg(target_os = "linux")]
    {
        Path::new("/proc").join(pid.to_string()).exists()
    }
    #[cfg(all(unix, not(target_os = "linux")))]
    {
        let Ok(p) = libc::pid_t::try_from(pid) else {
            return false;
        };
        // SAFETY: signal 0 only checks that the process exists.
        let r = unsafe { libc::kill(p, 0) };
        r == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
    }
    #[cfg(not(unix))]
    {
        true
    }
}

/// A run folder locked by this process: `DIR/.lock` (created exclusively, holding the pid) is
/// removed when it is dropped. Derefs to the folder's path.
#[derive(Debug)]
pub struct RunDir {
    path: PathBuf,
    note: Option<String>,
}

impl RunDir {
    /// Locks the existing folder `dir`; a lock held by a live process is refused, a stale one is
    /// taken over (with a note, [`RunDir::take_note`], once the folder is ours). `fresh`: the
    /// folder must hold nothing else (checked again under the lock, against a run that filled it
    /// meanwhile).
    pub fn lock(dir: PathBuf, fresh: bool) -> Result<Self, ResumeError> {
        let p = dir.join(LOCK);
        let mut stale = None;
        let mut tries = 0;
        let mut lock = loop {
            match fs::File::options().write(true).create_new(true).open(&p) {
                Ok(mut f) => {
                    f.write_all(std::process::id().to_string().as_bytes())
                        .and_then(|()| f.sync_all())
                        .map_err(|e| ResumeError::io(format!("cannot write {}", p.display()), e))?;
                    break Self {
                        path: dir,
                        note: None,
                    };
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && tries < 3 => {
                    tries += 1;
                    match lock_holder(&dir) {
                        Some(Holder::Live(pid)) => bail!(
                            "out: {} is in use by a running tetherdyn (pid {pid})",
                            dir.display()
                        ),
                        Some(Holder::Stale(pid)) => {
                            let _ = fs::remove_file(&p);
                            stale = Some(pid);
                        }
                        None => {}
                    }
                }
                Err(e) => return Err(ResumeError::io(format!("cannot create {}", p.display()), e)),
            }
        };
        if fresh && !is_empty(&lock.path) {
            bail!(
                "out: {} is not empty; choose a new or empty folder",
                lock.path.display()
            );
        }
        if let Some(pid) = stale {
            let by = pid.map(|n| format!(" of pid {n}")).unwrap_or_default();
            lock.note = Some(format!(
                "note: took over the stale lock{by} in {} (an earlier run did not end cleanly)",
                lock.path.display()
            ));
        }
        Ok(lock)
    }

    /// The note to show once (a stale lock taken over), if any.
    pub fn take_note(&mut self) -> Option<String> {
        self.note.take()
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl std::ops::Deref for RunDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<Path> for RunDir {
    fn as_ref(&self) -> &Path {
        &self.path
    }
}

impl Drop for RunDir {
    fn drop(&mut self) {
        let _ = fs::remove_file(self.path.join(LOCK));
    }
}

/// Reads a checkpoint: the valid records (first of each index kept) and the number of lines
/// dropped (torn last line, damage). A missing file has no records.
pub fn read_checkpoint<T: Stored>(path: &Path) -> Result<(Vec<Finished<T>>, usize), ResumeError> {
    match fs::read(path) {
        Ok(b) => Ok(parse_lines(&b)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok((Vec::new(), 0)),
        Err(e) => Err(ResumeError::io(format!("cannot read {}", path.display()), e)),
    }
}

/// The checkpoint file of a run, opened for appending: every finished chunk is appended (the
/// line format of [`crate::short::checkpoint`]) and synced before the next starts.
pub struct FileCheckpoint {
    file: fs::File,
    path: PathBuf,
    delay_ms: u64,
}

impl FileCheckpoint {
    /// Opens `path` (which exists) for appending.
    pub fn open(path: &Path) -> Result<Self, ResumeError> {
        Ok(Self {
            file: fs::OpenOptions::new()
                .append(true)
                .open(path)
                .map_err(|e| ResumeError::io(format!("cannot open {}", path.display()), e))?,
            path: path.to_path_buf(),
            delay_ms: 0,
        })
    }

    /// Sleeps `ms` after every saved chunk (a test hook that makes a run last long enough to be
    /// interrupted).
    pub fn with_delay_ms(mut self, ms: u64) -> Self {
        self.delay_ms = ms;
        self
    }
}

impl<T: Stored> Checkpoint<T> for FileCheckpoint {
    type Error = ResumeError;
    fn save(&mut self, chunk: &[Finished<T>]) -> Result<(), ResumeError> {
        let lines: String = chunk.iter().map(Finished::to_line).collect();
        self.file
            .write_all(lines.as_bytes())
            .map_err(|e| ResumeError::io(format!("cannot append to {}", self.path.display()), e))?;
        self.file.sync_data().ok();
        if self.delay_ms > 0 {
            std::thread::sleep(std::time::Duration::from_millis(self.delay_ms));
        }
        Ok(())
    }
}
