//! The command layer: one `Request -> Report` function per command, the library's front door.
//!
//! Every front end (the CLI, the web server, the Python package) is thin: it maps its own input
//! (flags, JSON, keyword arguments) onto a command's `Request` (plain data, serde), calls the
//! command's `run` function here with a [`Control`], and writes or shows the `Report` (plain data,
//! serde). Every rule (what a command accepts, the failure policy, the order of the checks) lives
//! in this layer or below it, once; a front end adds no rule of its own. docs/architecture.md
//! draws the layers and says where a new command or field goes.
//!
//! Conventions of every command module (`api::map`, `api::deploy`, ...):
//! - `pub struct Request` (serde `Serialize + Deserialize`, `Default` where a default mission
//!   makes sense) with the command's inputs as the library's types ([`crate::mission::MissionInput`]
//!   for the mission, [`crate::short::sweep::SweepOptions`], [`crate::short::sweep::IpGrid`], ...).
//! - `pub struct Report` (serde `Serialize`): everything a front end shows or writes; the row
//!   formats of [`crate::formats`] build its files.
//! - `pub fn run(req: &Request, ctl: &Control) -> Result<Report, crate::Error>`: validates, runs,
//!   applies the failure policy ([`crate::error::check_failures`]), and checks `ctl.cancel`
//!   between blocks of work (returning [`crate::Error::Interrupted`] when set).
//! - Notes a front end must show as they happen (a deprecation note, "ip-step does not divide
//!   the ranges", a warning) go to [`Observer::note`], in the order the CLI printed them before.
//! - Commands never import each other; shared pieces live in lower modules.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

pub mod deploy;
pub mod design;
pub mod elevator;
pub mod grid;
pub mod identify;
pub mod long;
pub mod long_study;
pub mod map;
pub mod study;
pub mod validate;

/// A cancellation token: cheap to clone, shared by the front end and the run. The CLI sets it on
/// SIGINT/SIGTERM, the server when its client disconnects, Python on `KeyboardInterrupt`; a run
/// looks at it between blocks of work and ends with [`crate::Error::Interrupted`] (keeping what a
/// resumable run has saved).
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A token not yet cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the run to stop (from any thread, or a signal handler's thread).
    pub fn cancel(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Whether [`Cancel::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }

    /// The flag itself, for the engines that take a stop flag
    /// ([`crate::short::checkpoint::ResumeOptions::stop`]).
    pub fn flag(&self) -> &AtomicBool {
        &self.0
    }

    /// `Err(Interrupted(message))` once cancelled, else `Ok(())`.
    pub fn check(&self, message: &str) -> Result<(), crate::Error> {
        if self.is_cancelled() {
            Err(crate::Error::Interrupted(message.to_string()))
        } else {
            Ok(())
        }
    }
}

/// What a run tells its front end while it works. Every method has a do-nothing default.
pub trait Observer: Sync {
    /// A phase of `total` units of work (`unit`: "IPs", "points", "runs") starts.
    fn start(&self, _what: &str, _total: u64, _unit: &str) {}
    /// `n` more units of the current phase are done (called from worker threads).
    fn advance(&self, _n: u64) {}
    /// The current phase ended.
    fn finish(&self) {}
    /// A note or warning for the user, one line, shown as it happens (the CLI: on stderr).
    fn note(&self, _line: &str) {}
}

/// An [`Observer`] that shows nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {}

/// How a front end controls a run: the cancellation token and the progress observer.
#[derive(Clone)]
pub struct Control<'a> {
    /// Set to stop the run.
    pub cancel: Cancel,
    /// Told of progress and notes.
    pub observer: &'a dyn Observer,
}

impl Control<'static> {
    /// No cancellation and no progress (tests, scripts).
    pub fn quiet() -> Self {
        Control {
            cancel: Cancel::new(),
            observer: &Silent,
        }
    }
}

impl<'a> Control<'a> {
    /// A control with this token and observer.
    pub fn new(cancel: Cancel, observer: &'a dyn Observer) -> Self {
        Control { cancel, observer }
    }

    /// Shows one note ([`Observer::note`]).
    pub fn note(&self, line: &str) {
        self.observer.note(line);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cancelled_token_interrupts_every_clone() {
        let c = Cancel::new();
        let d = c.clone();
        assert!(c.check("stopped").is_ok());
        d.cancel();
        assert!(c.is_cancelled());
        let e = c.check("stopped: rerun with --resume").unwrap_err();
        assert_eq!(e.kind(), crate::ErrorKind::Interrupted);
        assert_eq!(e.to_string(), "stopped: rerun with --resume");
    }
}
