//! The library's one error type, shared by its front ends (CLI, server, Python).
//!
//! Every failure the front ends show is an [`Error`] of one [`ErrorKind`]; the kind alone decides
//! how a front end reports it, through one table ([`ErrorKind::exit_code`],
//! [`ErrorKind::http_status`], [`ErrorKind::python_exception`]). Bad input is an [`InputError`],
//! which carries the field it names as data ([`InputError::field_name`]).
//!
//! This module is the bottom of the crate: it imports no other module of it, and each module
//! converts its own error into [`InputError`] or [`Error`] where it defines it.

use std::fmt;

/// What went wrong, as the front ends tell it apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// Bad input: a field outside its range, an unknown name, a malformed file.
    Input,
    /// An integration failed (step-size underflow, a non-finite state or the step budget spent).
    Integration,
    /// Reading or writing a file failed.
    Io,
    /// The user (Ctrl-C, a disconnected client, `KeyboardInterrupt`) stopped the run.
    Interrupted,
    /// Anything else: a bug or a broken invariant.
    Internal,
}

/// How one kind is reported by each front end: a row of [`KINDS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KindRow {
    /// The kind.
    pub kind: ErrorKind,
    /// The CLI's exit code.
    pub exit_code: i32,
    /// The server's HTTP status.
    pub http_status: u16,
    /// The name of the Python exception class.
    pub python_exception: &'static str,
}

/// The one table: each kind's CLI exit code, HTTP status and Python exception (in the order of
/// [`ErrorKind`]). Exit 130 is 128 + SIGINT; HTTP 499 is "client closed request".
pub const KINDS: [KindRow; 5] = [
    KindRow {
        kind: ErrorKind::Input,
        exit_code: 2,
        http_status: 400,
        python_exception: "ValueError",
    },
    KindRow {
        kind: ErrorKind::Integration,
        exit_code: 1,
        http_status: 422,
        python_exception: "IntegrationError",
    },
    KindRow {
        kind: ErrorKind::Io,
        exit_code: 1,
        http_status: 500,
        python_exception: "OSError",
    },
    KindRow {
        kind: ErrorKind::Interrupted,
        exit_code: 130,
        http_status: 499,
        python_exception: "KeyboardInterrupt",
    },
    KindRow {
        kind: ErrorKind::Internal,
        exit_code: 1,
        http_status: 500,
        python_exception: "RuntimeError",
    },
];

impl ErrorKind {
    /// This kind's row of [`KINDS`].
    pub fn row(self) -> &'static KindRow {
        &KINDS[self as usize]
    }

    /// The CLI's exit code for this kind.
    pub fn exit_code(self) -> i32 {
        self.row().exit_code
    }

    /// The server's HTTP status for this kind.
    pub fn http_status(self) -> u16 {
        self.row().http_status
    }

    /// The name of the Python exception class for this kind.
    pub fn python_exception(self) -> &'static str {
        self.row().python_exception
    }
}

/// Bad input: one line naming the field (as the CLI flag and the file key spell it), the allowed
/// range and the value given, e.g. `tension: must be >= 0 N, got -1 N`. The field is data
/// ([`InputError::field_name`]); the line is `field: message` ([`fmt::Display`]). Front ends
/// show it as it is (exit code 2 in the CLI, status 400 in the server, `ValueError` in Python).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError {
    field: Option<String>,
    message: String,
}

impl InputError {
    /// An input error about `field`: shown as `field: message`.
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// An input error that names no single field: shown as `message`.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            field: None,
            message: message.into(),
        }
    }

    /// Transitional: an input error from its whole line, the field being the text before the
    /// first `": "` when that holds no space (`tension: must be ...` names `tension`). For the
    /// construction sites that still format the field into the text ([`input`]).
    pub fn parse(line: impl Into<String>) -> Self {
        let line = line.into();
        match line.split_once(": ") {
            Some((f, rest)) if !f.is_empty() && !f.contains(' ') => Self::field(f, rest),
            _ => Self::new(line),
        }
    }

    /// The field this error names, if any.
    pub fn field_name(&self) -> Option<&str> {
        self.field.as_deref()
    }

    /// What is wrong, without the field.
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.field {
            Some(field) => write!(f, "{field}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for InputError {}

impl From<tetherdyn_numerics::RangeError> for InputError {
    fn from(e: tetherdyn_numerics::RangeError) -> Self {
        InputError::field(e.field, format!("must be {}, got {}", e.allowed, e.value))
    }
}

impl From<tetherdyn_models::short::MissionError> for InputError {
    fn from(e: tetherdyn_models::short::MissionError) -> Self {
        match e {
            tetherdyn_models::short::MissionError::Range(r) => r.into(),
            #[allow(unreachable_patterns)]
            other => InputError::parse(other.to_string()),
        }
    }
}

impl From<tetherdyn_models::short::prescribed::ProfileError> for InputError {
    fn from(e: tetherdyn_models::short::prescribed::ProfileError) -> Self {
        InputError::field(e.field, e.message)
    }
}

/// Transitional: an [`InputError`] from its whole line, the field split off the text
/// ([`InputError::parse`]). New code names the field with [`InputError::field`].
pub fn input(msg: impl Into<String>) -> InputError {
    InputError::parse(msg)
}

/// The library's error: one of the [`ErrorKind`]s with its one-line message.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// Bad input ([`ErrorKind::Input`]).
    Input(InputError),
    /// An integration failed ([`ErrorKind::Integration`]); the message starts `integration: `.
    Integration(String),
    /// Reading or writing a file failed ([`ErrorKind::Io`]).
    Io(String),
    /// The run was stopped with its finished work saved ([`ErrorKind::Interrupted`]); the
    /// message says how to continue.
    Interrupted(String),
    /// Anything else ([`ErrorKind::Internal`]).
    Internal(String),
}

impl Error {
    /// Which kind of failure this is.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::Input(_) => ErrorKind::Input,
            Error::Integration(_) => ErrorKind::Integration,
            Error::Io(_) => ErrorKind::Io,
            Error::Interrupted(_) => ErrorKind::Interrupted,
            Error::Internal(_) => ErrorKind::Internal,
        }
    }

    /// The field an input error names (`None` for the other kinds).
    pub fn field_name(&self) -> Option<&str> {
        match self {
            Error::Input(e) => e.field_name(),
            _ => None,
        }
    }

    /// A failed integration with this message.
    pub fn integration(msg: impl Into<String>) -> Self {
        Error::Integration(msg.into())
    }

    /// A stopped run with this message.
    pub fn interrupted(msg: impl Into<String>) -> Self {
        Error::Interrupted(msg.into())
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(e) => e.fmt(f),
            Error::Integration(m) | Error::Io(m) | Error::Interrupted(m) | Error::Internal(m) => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for Error {}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(e)
    }
}

impl From<tetherdyn_numerics::RangeError> for Error {
    fn from(e: tetherdyn_numerics::RangeError) -> Self {
        Error::Input(e.into())
    }
}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Io(e.to_string())
    }
}

/// The kind of `e` when it is one of the library's errors ([`Error`], [`InputError`]), else
/// `None`. Front ends look for it along an error's chain of causes.
pub fn kind_of(e: &(dyn std::error::Error + 'static)) -> Option<ErrorKind> {
    if let Some(e) = e.downcast_ref::<Error>() {
        Some(e.kind())
    } else if e.is::<InputError>() {
        Some(ErrorKind::Input)
    } else {
        None
    }
}

/// The field named by `e` when it is one of the library's input errors, else `None`.
pub fn field_of<'a>(e: &'a (dyn std::error::Error + 'static)) -> Option<&'a str> {
    if let Some(e) = e.downcast_ref::<Error>() {
        e.field_name()
    } else {
        e.downcast_ref::<InputError>().and_then(InputError::field_name)
    }
}

/// The failure policy for results that hold failed integrations (`failed` of `total` IP runs,
/// `total` 0 when not known; `first` describes the first failure): `Ok(None)` when none failed;
/// with `keep_going`, `Ok(Some(warning))`, the line a front end warns with (it starts
/// `integration: `); else the [`Error::Integration`] that ends the run, its advice ending in
/// `remedy` (how this front end asks to keep going, e.g. `pass --keep-going to ...`).
pub fn check_failures(
    failed: usize,
    total: usize,
    first: &str,
    keep_going: bool,
    remedy: &str,
) -> Result<Option<String>, Error> {
    if failed == 0 {
        return Ok(None);
    }
    let of = if total > 0 {
        format!(" of {total}")
    } else {
        String::new()
    };
    let what = format!(
        "{failed}{of} IP runs failed to integrate (step-size underflow, a non-finite state or \
         the step budget spent; first: {first})"
    );
    if keep_going {
        Ok(Some(format!("integration: {what}")))
    } else {
        Err(Error::Integration(format!(
            "integration: {what}; the mission or the tolerances are outside what the integrator \
             resolves: check them, or {remedy}"
        )))
    }
}

/// A front end's failure policy for the commands of [`crate::api`]: whether to keep going past
/// failed integrations, and how the front end says it ([`check_failures`]).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Failures {
    /// Keep the results that hold failed integrations (with a warning) instead of refusing them.
    pub keep_going: bool,
    /// How this front end asks to keep going (`pass --keep-going to write the results anyway`).
    pub remedy: String,
    /// What the kept-going warning ends with (`written as integration_failed (--keep-going)`);
    /// `None`: no warning is shown.
    pub kept: Option<String>,
}

impl Failures {
    /// [`check_failures`] under this policy: `Ok(Some(line))` is the warning to show
    /// (`warning: integration: ...; <kept>`).
    pub fn check(&self, failed: usize, total: usize, first: &str) -> Result<Option<String>, Error> {
        let w = check_failures(failed, total, first, self.keep_going, &self.remedy)?;
        Ok(match (w, &self.kept) {
            (Some(w), Some(kept)) => Some(format!("warning: {w}; {kept}")),
            _ => None,
        })
    }
}

/// Rewrites every decimal number of more than 16 digits in `msg` (how Rust prints 1e308 or 1e-300
/// with `{}`) in scientific notation, so that a message stays one short line.
pub fn compact_numbers(msg: &str) -> String {
    let b = msg.as_bytes();
    let mut out = String::with_capacity(msg.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let starts =
            c.is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.'));
        if starts {
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.') {
                j += 1;
            }
            let tok = &msg[i..j];
            let digits = tok.bytes().filter(u8::is_ascii_digit).count();
            match tok.parse::<f64>() {
                Ok(v) if digits > 16 => out.push_str(&format!("{v:e}")),
                _ => out.push_str(tok),
            }
            i = j;
        } else {
            let ch = msg[i..].chars().next().expect("in bounds");
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

/// `bail!` for input errors inside the library. `bail_input!(field = "name", "fmt", args..)`
/// names the field as data; the plain form (`bail_input!("name: ...")`) is transitional and
/// splits the field off the text ([`input`]).
macro_rules! bail_input {
    (field = $field:expr, $($arg:tt)*) => {
        return Err($crate::error::InputError::field($field, format!($($arg)*)).into())
    };
    ($($arg:tt)*) => { return Err($crate::error::input(format!($($arg)*)).into()) };
}
pub(crate) use bail_input;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_decimals_become_scientific() {
        let big = format!("mass: must be in (0, 1e12] kg, got {}", 1e308f64);
        assert_eq!(compact_numbers(&big), "mass: must be in (0, 1e12] kg, got 1e308");
        let small = format!("eps: got {}", 1e-300f64);
        assert_eq!(compact_numbers(&small), "eps: got 1e-300");
        // Ordinary numbers and names with digits stay as they are.
        let s = "T~0 = 1.64, L~'0 = 1.47, x2 = 3, 75mN, theta 12.5";
        assert_eq!(compact_numbers(s), s);
    }

    #[test]
    fn one_table_maps_every_kind() {
        use ErrorKind::*;
        let want = [
            (Input, 2, 400, "ValueError"),
            (Integration, 1, 422, "IntegrationError"),
            (Io, 1, 500, "OSError"),
            (Interrupted, 130, 499, "KeyboardInterrupt"),
            (Internal, 1, 500, "RuntimeError"),
        ];
        for (k, code, status, exc) in want {
            assert_eq!(k.row().kind, k);
            assert_eq!(k.exit_code(), code, "{k:?}");
            assert_eq!(k.http_status(), status, "{k:?}");
            assert_eq!(k.python_exception(), exc, "{k:?}");
        }
        assert_eq!(KINDS.len(), want.len());
    }

    #[test]
    fn input_errors_carry_their_field() {
        let e = InputError::field("tension", "must be >= 0 N, got -1 N");
        assert_eq!(e.to_string(), "tension: must be >= 0 N, got -1 N");
        assert_eq!(e.field_name(), Some("tension"));
        assert_eq!(e.message(), "must be >= 0 N, got -1 N");
        let e = Error::from(e);
        assert_eq!(e.kind(), ErrorKind::Input);
        assert_eq!(e.field_name(), Some("tension"));
        assert_eq!(kind_of(&e), Some(ErrorKind::Input));
        assert_eq!(field_of(&e), Some("tension"));
        let r = tetherdyn_numerics::RangeError::new("rtol", "in (0, 1)", 2.0);
        let e = InputError::from(r.clone());
        assert_eq!(e.to_string(), r.to_string());
        assert_eq!(e.field_name(), Some("rtol"));
        // The transitional parse names what the server named before: the text before ": "
        // when it holds no space.
        assert_eq!(input("ip-step: must be > 0").field_name(), Some("ip-step"));
        assert_eq!(input("mission file a.toml: bad").field_name(), None);
        assert_eq!(
            input("mission file a.toml: bad").to_string(),
            "mission file a.toml: bad"
        );
        assert_eq!(input("no colon").field_name(), None);
        assert_eq!(kind_of(&std::io::Error::other("x")), None);
        assert_eq!(Error::interrupted("stopped").kind(), ErrorKind::Interrupted);
    }

    #[test]
    fn failure_policy_has_one_shape() {
        assert_eq!(check_failures(0, 10, "", false, "x"), Ok(None));
        let w = check_failures(2, 10, "theta0 = 1 deg, phi0 = 2 deg", true, "x")
            .unwrap()
            .unwrap();
        assert!(
            w.starts_with("integration: 2 of 10 IP runs failed to integrate"),
            "{w}"
        );
        let e = check_failures(2, 0, "in the design", false, "pass keep_going=True").unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Integration);
        let s = e.to_string();
        assert!(s.starts_with("integration: 2 IP runs failed"), "{s}");
        assert!(s.ends_with("check them, or pass keep_going=True"), "{s}");
        // The CLI's refusal, word for word.
        let e = check_failures(
            1,
            4,
            "theta0 = 0 deg, phi0 = 0 deg",
            false,
            "pass --keep-going to x",
        );
        assert_eq!(
            e.unwrap_err().to_string(),
            "integration: 1 of 4 IP runs failed to integrate (step-size underflow, a non-finite state or \
             the step budget spent; first: theta0 = 0 deg, phi0 = 0 deg); the mission or the tolerances \
             are outside what the integrator resolves: check them, or pass --keep-going to x"
        );
    }
}
