//! `long`: one long-tether deployment from high orbit (chapter 4), massless model, bead model or
//! both (see [`crate::api`] for the conventions). The case is the front end's fields over a case
//! file's keys ([`CaseInput::over`], [`CaseInput::from_file`]; format: docs/long.md and the CLI's
//! `long --help`); every run is done before the report exists, and a failed integration is an
//! [`crate::ErrorKind::Integration`] error ([`check_integration`]).

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

use super::Control;
use crate::formats::{LongReport, LongRunReport};
use crate::long::{check_integration, run_case_until, Case, CaseInput, RunResult, Section};
use crate::Error;

/// The message of a `long` run stopped by its [`super::Cancel`].
pub const STOPPED: &str = "long: stopped before the end; nothing was written";

/// What `long` runs.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Request {
    /// The case as given (flags, keywords); each field given wins over the case file's.
    pub case: CaseInput,
    /// A TOML case file read under `case`.
    pub case_file: Option<PathBuf>,
}

/// One run of the report: the library's result (its samples included, not serialized) and the
/// wall-clock time it took.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    /// The run's result.
    pub result: RunResult,
    /// Its wall-clock time, s.
    pub wall_time_s: f64,
}

/// What `long` found: the cases run (one per model), their cross-section and runs, and the
/// rows of summary.json.
#[derive(Serialize)]
pub struct Report {
    /// The cases run, one per model (`both`: massless, then bead).
    pub cases: Vec<Case>,
    /// The tether's cross-section, with a material or an area.
    pub section: Option<Section>,
    /// One run per case.
    pub runs: Vec<Run>,
    /// The summary of each run (summary.json's `runs`, `--json`).
    pub reports: Vec<LongRunReport>,
}

impl Report {
    /// The first (or only) case: the one the text, the titles and the summary's `case` show.
    pub fn base(&self) -> &Case {
        &self.cases[0]
    }

    /// summary.json and the `--json` output, with the output folder `out_dir`.
    pub fn summary(&self, out_dir: String) -> LongReport<'_> {
        LongReport::new(&self.reports, self.base(), self.section.as_ref(), out_dir)
    }
}

/// Runs `long`: reads the case file, validates the case (one per model), runs every case (looking
/// at `ctl.cancel` between runs and between a run's segments), refuses failed integrations and
/// non-finite trajectories, then shows the case file's deprecation note.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let (file, note) = match &req.case_file {
        Some(p) => CaseInput::from_file(p)?,
        None => (CaseInput::default(), None),
    };
    let (cases, section) = req.case.clone().over(file).cases()?;
    // Run everything before any output exists.
    let mut runs = Vec::new();
    for c in &cases {
        ctl.cancel.check(STOPPED)?;
        let t0 = std::time::Instant::now();
        let result = run_case_until(c, ctl.cancel.flag())
            .map_err(|e| crate::error::input(e.0))?
            .ok_or_else(|| Error::interrupted(STOPPED))?;
        runs.push(Run {
            result,
            wall_time_s: t0.elapsed().as_secs_f64(),
        });
    }
    check_integration(runs.iter().map(|r| &r.result))?;
    check_finite(&runs)?;
    // The case file's deprecation note once the case is accepted (never before an error line).
    if let Some(n) = note {
        ctl.note(&n);
    }
    let reports = runs
        .iter()
        .map(|r| LongRunReport::new(&r.result, r.wall_time_s, section.as_ref()))
        .collect();
    Ok(Report {
        cases,
        section,
        runs,
        reports,
    })
}

/// Refuses a trajectory with a non-finite R, theta or tension (the columns of trajectory.csv).
fn check_finite(runs: &[Run]) -> Result<(), Error> {
    let bad = runs.iter().flat_map(|r| &r.result.samples).any(|s| {
        !((s.r_m / 1e3).is_finite()
            && s.theta_rad.to_degrees().is_finite()
            && s.tension_a_n.is_finite()
            && s.tension_b_n.is_finite()
            && s.tension_max_n.is_finite()
            && s.tension_min_n.is_finite())
    });
    if bad {
        return Err(crate::error::input(
            "case: the integration produced non-finite values; check the inputs",
        )
        .into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::long::{run_case, Outcome};

    #[test]
    fn a_long_run_reports_one_run_per_model() {
        let req = Request {
            case: CaseInput {
                final_length: Some("3000km".into()),
                speed: Some("25m/s".into()),
                model: Some("both".into()),
                ..CaseInput::default()
            },
            case_file: None,
        };
        let r = run(&req, &Control::quiet()).unwrap();
        assert_eq!(r.runs.len(), 2);
        assert_eq!(r.reports[1].model, "bead");
        let bad = Request {
            case: CaseInput {
                model: Some("sticky".into()),
                ..CaseInput::default()
            },
            case_file: None,
        };
        let e = run(&bad, &Control::quiet()).err().unwrap();
        assert_eq!(e.field_name(), Some("model"));
        let ctl = Control::quiet();
        ctl.cancel.cancel();
        let e = run(&req, &ctl).err().unwrap();
        assert_eq!(e.kind(), crate::ErrorKind::Interrupted);
    }

    #[test]
    fn failed_integrations_are_refused() {
        let c = Case {
            final_length_m: 3.0e6,
            speed_m_s: 25.0,
            ..Case::default()
        };
        let mut r = run_case(&c).unwrap();
        assert!(check_integration([&r]).is_ok());
        r.outcome = Outcome::IntegrationFailed;
        let e = check_integration([&r]).unwrap_err();
        assert!(e.to_string().contains("integration failed"), "{e}");
        assert!(e.to_string().ends_with("; nothing was written"), "{e}");
        assert_eq!(e.kind(), crate::ErrorKind::Integration);
    }
}
