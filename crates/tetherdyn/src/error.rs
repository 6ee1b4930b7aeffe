//! The CLI's error convention: the library's [`tetherdyn_analysis::Error`] and its kind decide the
//! exit code ([`tetherdyn_analysis::ErrorKind::exit_code`]): bad input is an [`InputError`] (one
//! line, exit code 2), a run stopped by the user exits with 130; anything else (I/O, internal)
//! with 1.

/// A user-input error: names the field and what is allowed (the library's type, so that a
/// library error returned through `?` keeps exit code 2).
#[allow(unused_imports)] // used by the commands as they move to the library
pub use tetherdyn_analysis::InputError;

/// Builds an `anyhow::Error` carrying an [`InputError`]; the field is the text before the first
/// `": "` (transitional, [`tetherdyn_analysis::error::input`]).
pub fn input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(tetherdyn_analysis::error::input(msg))
}

/// `bail!`-like shortcut for input errors.
#[macro_export]
macro_rules! input_bail {
    ($($arg:tt)*) => { return Err($crate::error::input(format!($($arg)*))) };
}

pub use tetherdyn_analysis::error::compact_numbers;

/// A run stopped by the user (Ctrl-C) with its finished work saved; the message says how to
/// continue. The CLI prints it as it is and exits with code 130 (128 + SIGINT): the library's
/// [`tetherdyn_analysis::ErrorKind::Interrupted`].
pub fn interrupted(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(tetherdyn_analysis::Error::interrupted(msg))
}

/// The kind of `e`: that of the first library error along its chain, else internal.
pub fn kind(e: &anyhow::Error) -> tetherdyn_analysis::ErrorKind {
    e.chain()
        .find_map(tetherdyn_analysis::error::kind_of)
        .unwrap_or(tetherdyn_analysis::ErrorKind::Internal)
}
