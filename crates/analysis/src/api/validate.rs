//! `validate`: the library's validation cases ([`crate::validation`]) and their totals (see
//! [`crate::api`] for the conventions). A failed check is not an error of the run: the report is
//! whole and says so ([`Report::failure`]), and a front end decides (the CLI writes the report,
//! then exits with code 1).

use serde::{Deserialize, Serialize};

use super::Control;
use crate::validation::{check_names, run_until, CaseResult};
use crate::Error;

/// The message of a validation stopped by its [`super::Cancel`].
pub const STOPPED: &str = "validate: stopped before the end; nothing was written";

/// Which validation cases run.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Request {
    /// Case names (`--case`); empty: every case.
    pub cases: Vec<String>,
    /// With no names, only the quick cases.
    pub quick: bool,
}

/// The validation report: the cases run and their totals.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Checks run.
    pub checks: usize,
    /// Checks failed.
    pub failed: usize,
    /// Checks the source cannot support (not failures).
    pub unsupported: usize,
    /// Whether no check failed.
    pub pass: bool,
    /// The cases run, in report order.
    pub cases: Vec<CaseResult>,
}

impl Report {
    /// The report as JSON: validation.json and the `--json` output (keys sorted).
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "checks": self.checks,
            "failed": self.failed,
            "unsupported": self.unsupported,
            "pass": self.pass,
            "cases": self.cases,
        })
    }

    /// Checks that pass.
    pub fn passed(&self) -> usize {
        self.checks - self.failed - self.unsupported
    }

    /// The names of the cases with a failed check.
    pub fn failed_cases(&self) -> Vec<&'static str> {
        self.cases.iter().filter(|c| !c.pass).map(|c| c.name).collect()
    }

    /// The line of a failed validation (`None` when every check passed).
    pub fn failure(&self) -> Option<String> {
        (self.failed > 0).then(|| format!("validation: {} of {} checks failed", self.failed, self.checks))
    }
}

/// Checks the request's case names (before a front end makes its output folder).
pub fn check(req: &Request) -> Result<(), Error> {
    Ok(check_names(&req.cases)?)
}

/// Runs the cases of `req` (looking at `ctl.cancel` before each case) and totals their checks.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    check(req)?;
    let cases = run_until(&req.cases, req.quick, &|| ctl.cancel.is_cancelled())?;
    ctl.cancel.check(STOPPED)?;
    let checks = cases.iter().map(|c| c.checks.len()).sum();
    let failed = cases
        .iter()
        .map(|c| c.checks.iter().filter(|k| k.failed()).count())
        .sum();
    let unsupported = cases
        .iter()
        .map(|c| c.checks.iter().filter(|k| !k.unsupported.is_empty()).count())
        .sum();
    Ok(Report {
        checks,
        failed,
        unsupported,
        pass: failed == 0,
        cases,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_totals_count_every_check() {
        let req = Request {
            cases: vec!["table-3-1".into()],
            quick: true,
        };
        let r = run(&req, &Control::quiet()).unwrap();
        assert_eq!(r.cases.len(), 1);
        assert_eq!(r.checks, r.cases[0].checks.len());
        assert!(r.pass && r.failure().is_none());
        assert_eq!(r.json()["checks"], r.checks);
        let bad = Request {
            cases: vec!["nope".into()],
            quick: false,
        };
        assert_eq!(check(&bad).unwrap_err().field_name(), Some("case"));
    }
}
