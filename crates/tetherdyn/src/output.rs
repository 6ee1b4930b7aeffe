//! Output files: atomic writes (temporary file, then rename) so that an interrupted or failed run
//! never leaves a partial file, and the default run folder under `./runs/`.

use anyhow::{Context, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use tetherdyn_analysis::resume::{self, ResumeError};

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

/// Writes `bytes` to `path` atomically (the library's [`resume::write_atomic`]: a sibling
/// temporary file is written, synced and renamed; on any failure it is removed).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    resume::write_atomic(path, bytes).cli()
}

/// A library error of the run folders as the CLI reports it: an input error stays an
/// `InputError` (exit code 2), a grid error stays a `GridError`, anything else keeps its
/// message and cause.
pub fn from_resume(e: ResumeError) -> anyhow::Error {
    match e {
        ResumeError::Input(i) => anyhow::Error::new(i),
        ResumeError::Work(g) => anyhow::Error::new(g),
        e => anyhow::Error::new(e),
    }
}

/// `.cli()`: a library result of the run folders as the CLI's ([`from_resume`]).
pub trait Cli<T> {
    /// The result with its error converted by [`from_resume`].
    fn cli(self) -> Result<T>;
}

impl<T> Cli<T> for std::result::Result<T, ResumeError> {
    fn cli(self) -> Result<T> {
        self.map_err(from_resume)
    }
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
            dir: dir.path().to_path_buf(),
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
    lock_dir(dir, true)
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
    Ok(tetherdyn_analysis::formats::csv_bytes(rows)?)
}

/// The lock of a run folder and the checks of an `--out` folder: the library's
/// (see [`tetherdyn_analysis::resume`]).
pub use tetherdyn_analysis::resume::RunDir;

/// Refuses an `--out` folder that exists and is not a folder, is locked by a live run or holds
/// anything but a stale lock: nothing of another run or another tool is ever overwritten.
pub fn check_out(d: &Path) -> Result<()> {
    resume::check_out(d).cli()
}

/// [`check_out`] of an optional `--out` (none: a new folder under `./runs/`), called by every
/// command before any work.
pub fn check_given(given: Option<&Path>) -> Result<()> {
    given.map_or(Ok(()), check_out)
}

/// Locks the existing folder `dir` ([`RunDir::lock`]); the note of a stale lock taken over goes to
/// stderr once the folder is ours.
pub fn lock_dir(dir: PathBuf, fresh: bool) -> Result<RunDir> {
    let mut lock = RunDir::lock(dir, fresh).cli()?;
    if let Some(note) = lock.take_note() {
        crate::errln!("{note}")?;
    }
    Ok(lock)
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
