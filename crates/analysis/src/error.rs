//! The input error shared by the library's front ends (CLI, Python, server).

use std::fmt;

/// Bad input: one line naming the field (as the CLI flag and the file key spell it), the allowed
/// range and the value given, e.g. `tension: must be >= 0 N, got -1 N`. Front ends show it as it
/// is (exit code 2 in the CLI, `ValueError` in Python).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// An [`InputError`] with this message.
pub fn input(msg: impl Into<String>) -> InputError {
    InputError(msg.into())
}

/// `bail!` for input errors inside the library.
macro_rules! bail_input {
    ($($arg:tt)*) => { return Err($crate::error::input(format!($($arg)*))) };
}
pub(crate) use bail_input;
