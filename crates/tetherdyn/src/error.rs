//! The CLI's error convention: bad input is an [`InputError`] (one line, exit code 2); anything
//! else (I/O, internal) exits with code 1.

/// A user-input error: names the field and what is allowed (the library's type, so that a
/// library error returned through `?` keeps exit code 2).
pub use tetherdyn_analysis::InputError;

/// Builds an `anyhow::Error` carrying an [`InputError`].
pub fn input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(msg.into()))
}

/// `bail!`-like shortcut for input errors.
#[macro_export]
macro_rules! input_bail {
    ($($arg:tt)*) => { return Err($crate::error::input(format!($($arg)*))) };
}

pub use tetherdyn_analysis::error::compact_numbers;
