//! The vocabulary of validation cases, shared by [`crate::validation`], its case modules and
//! [`crate::flights`]: a check and its tolerance, the figures a case records, and a case's
//! registration. Below every case: it imports none of them.

use serde::Serialize;

/// How close a computed value must be to the expected one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum Tolerance {
    /// |computed - expected| <= this.
    Absolute(f64),
    /// |computed / expected - 1| <= this.
    Relative(f64),
}

impl Tolerance {
    /// Whether `computed` is within the tolerance of `expected` (never for a non-finite value).
    pub fn holds(&self, expected: f64, computed: f64) -> bool {
        if !computed.is_finite() {
            return false;
        }
        match *self {
            Tolerance::Absolute(t) => (computed - expected).abs() <= t,
            Tolerance::Relative(t) => (computed / expected - 1.0).abs() <= t,
        }
    }
}

/// One checked quantity of a case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// What is compared, with its unit (e.g. `AD (%), T0 = 75 mN, mbar = 17.5 kg, L'0 = 4 m/s`).
    pub quantity: String,
    /// The expected value: published, closed form or exact.
    pub expected: f64,
    /// tetherdyn's value.
    pub computed: f64,
    /// The tolerance.
    pub tolerance: Tolerance,
    /// Whether the computed value is within the tolerance.
    pub pass: bool,
    /// What the check shows beyond pass or fail (e.g. how a cited material differs from what the
    /// source must have used); empty when nothing.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub note: String,
    /// Why the source cannot support this check (a misprint, numbers that contradict each other,
    /// a missing parameter), with the gap; empty for a supported check. An unsupported check is
    /// reported, never counted as a failure, and never tuned to pass.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub unsupported: String,
}

impl Check {
    /// `pass`, `FAIL` or `unsupported`.
    pub fn verdict(&self) -> &'static str {
        if !self.unsupported.is_empty() {
            "unsupported"
        } else if self.pass {
            "pass"
        } else {
            "FAIL"
        }
    }

    /// Whether the check counts as failed: out of tolerance and not marked unsupported.
    pub fn failed(&self) -> bool {
        !self.pass && self.unsupported.is_empty()
    }

    /// The check marked unsupported by the source, with `why` (the reason and the gap).
    pub fn unsupported(mut self, why: impl Into<String>) -> Self {
        self.unsupported = why.into();
        self
    }

    /// The check with a note.
    pub fn noted(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }
}

/// A figure a case can show: labelled curves of plain data, drawn by the CLI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// File stem in the output folder (`<case>_<what>`, written as `<stem>.png`).
    pub stem: String,
    /// The figure's title.
    pub title: String,
    /// The x axis, with its unit.
    pub x_label: String,
    /// The y axis, with its unit.
    pub y_label: String,
    /// The curves: (label, points).
    pub curves: Vec<(String, Vec<(f64, f64)>)>,
}

thread_local! {
    pub(crate) static FIGURES: std::cell::RefCell<Vec<Figure>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Records a figure for the case now running (call from the thread that runs the case).
pub fn figure(f: Figure) {
    FIGURES.with(|v| v.borrow_mut().push(f));
}

/// A figure of time histories (or any x-y curves) for [`figure`], thinned to at most 2000
/// points a curve (no NaN kept).
pub(crate) fn curves_figure<L: Into<String>>(
    stem: &str,
    title: &str,
    x: &str,
    y: &str,
    curves: Vec<(L, Vec<(f64, f64)>)>,
) -> Figure {
    Figure {
        stem: stem.into(),
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        curves: curves
            .into_iter()
            .map(|(l, p)| {
                let p: Vec<(f64, f64)> = p
                    .into_iter()
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .collect();
                let step = p.len().div_ceil(2000).max(1);
                (l.into(), p.into_iter().step_by(step).collect())
            })
            .collect(),
    }
}

/// A case as listed by `--list`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CaseInfo {
    /// The case's name.
    pub name: &'static str,
    /// One line: what is checked.
    pub title: &'static str,
    /// Whether `--quick` runs it.
    pub quick: bool,
}

/// A registered case: what `--list` shows, where its numbers come from, and how to run it.
pub(crate) struct Def {
    pub(crate) info: CaseInfo,
    pub(crate) source: &'static str,
    pub(crate) why: &'static str,
    pub(crate) command: &'static str,
    pub(crate) run: fn() -> Vec<Check>,
}

/// A check of `computed` against `expected` within `tolerance`.
pub(crate) fn check(
    quantity: impl Into<String>,
    expected: f64,
    computed: f64,
    tolerance: Tolerance,
) -> Check {
    Check {
        quantity: quantity.into(),
        expected,
        computed,
        tolerance,
        pass: tolerance.holds(expected, computed),
        note: String::new(),
        unsupported: String::new(),
    }
}
