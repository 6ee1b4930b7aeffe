//! Output files: atomic writes (temporary file, then rename) so that an interrupted or failed run
//! never leaves a partial file, and the default run folder under `./runs/`.

use anyhow::{Context, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The output flags shared by the commands that write files and figures.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct OutputArgs {
    /// Output folder (default: a new folder under ./runs/).
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout instead of the text report.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Also write the figures as SVG.
    #[arg(long, help_heading = "Output")]
    pub svg: bool,
}

/// Writes `bytes` to `path` atomically: a sibling temporary file is written, synced and renamed.
/// On any failure the temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| -> Result<()> {
        let mut f = fs::File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all().ok();
        fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Guards the files of one run: if dropped before [`OutputGuard::commit`] (an error part-way),
/// it removes every file it was told about, its lock and the output folder if this run created
/// it, so a failed run leaves no partial output. The lock is held until the guard goes.
pub struct OutputGuard {
    dir: PathBuf,
    created_dir: bool,
    files: Vec<PathBuf>,
    committed: bool,
    lock: Option<RunDir>,
}

impl OutputGuard {
    /// Resolves, checks, creates and locks the output folder like [`out_dir`].
    pub fn create(given: Option<&Path>, command: &str) -> Result<Self> {
        let existed = given.is_some_and(|d| d.exists());
        let dir = out_dir(given, command)?;
        Ok(Self {
            dir: dir.path.clone(),
            created_dir: !existed,
            files: Vec::new(),
            committed: false,
            lock: Some(dir),
        })
    }

    /// The output folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Registers `name` (in the folder) as written by this run and returns its path.
    pub fn track(&mut self, name: &str) -> PathBuf {
        let p = self.dir.join(name);
        self.files.push(p.clone());
        p
    }

    /// Writes `name` atomically and registers it.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        let p = self.track(name);
        write_atomic(&p, bytes)
    }

    /// Keeps the files: the run succeeded.
    pub fn commit(mut self) {
        self.committed = true;
    }
}

impl Drop for OutputGuard {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        for f in &self.files {
            let _ = fs::remove_file(f);
        }
        // The lock goes before the folder, so that a folder this run made can be removed.
        drop(self.lock.take());
        if self.created_dir {
            let _ = fs::remove_dir(&self.dir);
        }
    }
}

/// Resolves the output folder: the one given (refused unless new or empty, see [`check_out`]), or
/// a new `./runs/<command>-<local time>` folder (`runs/map-2026-12-14T21-30-05`, then `-2`, `-3`…
/// when that exists); creates it and locks it for this run ([`RunDir`]).
pub fn out_dir(given: Option<&Path>, command: &str) -> Result<RunDir> {
    let dir = match given {
        Some(d) => {
            check_out(d)?;
            fs::create_dir_all(d).with_context(|| format!("cannot create output folder {}", d.display()))?;
            d.to_path_buf()
        }
        None => {
            let base = Path::new("runs");
            fs::create_dir_all(base)
                .with_context(|| format!("cannot create output folder {}", base.display()))?;
            let stamp = local_stamp();
            let mut n = 1;
            loop {
                let cand = base.join(if n == 1 {
                    format!("{command}-{stamp}")
                } else {
                    format!("{command}-{stamp}-{n}")
                });
                // create_dir, not exists + create: two runs started in the same second get two folders.
                match fs::create_dir(&cand) {
                    Ok(()) => break cand,
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => n += 1,
                    Err(e) => {
                        return Err(e)
                            .with_context(|| format!("cannot create output folder {}", cand.display()))
                    }
                }
            }
        }
    };
    RunDir::lock(dir, true)
}

/// The local time now as `YYYY-MM-DDTHH-MM-SS` (no colons, so the name is valid everywhere); UTC
/// where the local time offset is unknown.
fn local_stamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    #[cfg(unix)]
    {
        let t = secs as libc::time_t;
        // SAFETY: localtime_r writes only into `tm`, a plain C struct we own; a null return is
        // handled.
        let mut tm: libc::tm = unsafe { std::mem::zeroed() };
        if unsafe { !libc::localtime_r(&t, &mut tm).is_null() } {
            return format!(
                "{:04}-{:02}-{:02}T{:02}-{:02}-{:02}",
                tm.tm_year + 1900,
                tm.tm_mon + 1,
                tm.tm_mday,
                tm.tm_hour,
                tm.tm_min,
                tm.tm_sec
            );
        }
    }
    // UTC from the Unix time (days to civil date, Howard Hinnant's algorithm).
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}-{:02}-{:02}",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// Serialises rows to CSV in memory (then written atomically by the caller).
pub fn csv_bytes<T: serde::Serialize>(rows: impl IntoIterator<Item = T>) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

/// The name of the lock file of a run folder (holds the pid of the run).
pub const LOCK: &str = ".lock";

/// Refuses an `--out` folder that exists and is not a folder, is locked by a live run or holds
/// anything but a stale lock: nothing of another run or another tool is ever overwritten.
pub fn check_out(d: &Path) -> Result<()> {
    check_out_with(d, |_| Ok(()))
}

/// [`check_out`] of an optional `--out` (none: a new folder under `./runs/`), called by every
/// command before any work.
pub fn check_given(given: Option<&Path>) -> Result<()> {
    given.map_or(Ok(()), check_out)
}

/// [`check_out`] with a command-specific refusal `used` of a non-empty folder (tried before the
/// generic one), such as grid's hint to `--resume` a grid run.
pub fn check_out_with(d: &Path, used: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    if !d.exists() {
        return Ok(());
    }
    if !d.is_dir() {
        crate::input_bail!(
            "out: {} exists and is not a folder; choose a new or empty folder",
            d.display()
        );
    }
    refuse_live_lock(d)?;
    if !is_empty(d) {
        used(d)?;
        crate::input_bail!("out: {} is not empty; choose a new or empty folder", d.display());
    }
    Ok(())
}

/// Refuses a folder whose lock is held by a live process.
pub fn refuse_live_lock(d: &Path) -> Result<()> {
    if let Some(Holder::Live(pid)) = lock_holder(d) {
        crate::input_bail!(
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
}

impl RunDir {
    /// Locks the existing folder `dir`; a lock held by a live process is refused, a stale one is
    /// taken over (with a note on stderr once the folder is ours). `fresh`: the folder must hold
    /// nothing else (checked again under the lock, against a run that filled it meanwhile).
    pub fn lock(dir: PathBuf, fresh: bool) -> Result<Self> {
        let p = dir.join(LOCK);
        let mut stale = None;
        let mut tries = 0;
        let lock = loop {
            match fs::File::options().write(true).create_new(true).open(&p) {
                Ok(mut f) => {
                    f.write_all(std::process::id().to_string().as_bytes())
                        .and_then(|()| f.sync_all())
                        .with_context(|| format!("cannot write {}", p.display()))?;
                    break Self { path: dir };
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && tries < 3 => {
                    tries += 1;
                    match lock_holder(&dir) {
                        Some(Holder::Live(pid)) => crate::input_bail!(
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
                Err(e) => return Err(e).with_context(|| format!("cannot create {}", p.display())),
            }
        };
        if fresh && !is_empty(&lock.path) {
            crate::input_bail!(
                "out: {} is not empty; choose a new or empty folder",
                lock.path.display()
            );
        }
        if let Some(pid) = stale {
            let by = pid.map(|n| format!(" of pid {n}")).unwrap_or_default();
            crate::errln!(
                "note: took over the stale lock{by} in {} (an earlier run did not end cleanly)",
                lock.path.display()
            )?;
        }
        Ok(lock)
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

/// Writes formatted text to the locked stdout; an error (a full disk, a closed file) is returned
/// with the context `stdout`, never a panic as in `print!`.
pub fn write_stdout(args: std::fmt::Arguments) -> Result<()> {
    std::io::stdout().lock().write_fmt(args).context("stdout")
}

/// Like [`write_stdout`] for stderr.
pub fn write_stderr(args: std::fmt::Arguments) -> Result<()> {
    std::io::stderr().lock().write_fmt(args).context("stderr")
}

/// Flushes stdout at the end of a command: a buffered line that cannot be written is an error.
pub fn flush_stdout() -> Result<()> {
    std::io::stdout().lock().flush().context("stdout")
}

/// `print!` that returns `anyhow::Result<()>` instead of panicking.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => { $crate::output::write_stdout(format_args!($($arg)*)) };
}

/// `println!` that returns `anyhow::Result<()>` instead of panicking.
#[macro_export]
macro_rules! outln {
    () => { $crate::output::write_stdout(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::output::write_stdout(format_args!("{}\n", format_args!($($arg)*))) };
}

/// `eprintln!` that returns `anyhow::Result<()>` instead of panicking.
#[macro_export]
macro_rules! errln {
    () => { $crate::output::write_stderr(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::output::write_stderr(format_args!("{}\n", format_args!($($arg)*))) };
}

/// The numbers of the text reports (shared with the analyses' notes): see
/// [`tetherdyn_analysis::numfmt`]. CSV and JSON keep Rust's round-trip `{}` and serde.
pub use tetherdyn_analysis::numfmt::{num, num_sig, short, sig, sig_trimmed, signed};
