//! `long_study`: parametric sweeps of long-tether deployments (chapter 4, Figs. 4.15–4.28), every
//! combination of the listed mass ratios, speeds, eccentricities, starting altitudes and initial
//! angles, run in parallel (see [`crate::api`] for the conventions). A study file takes the keys
//! of `long`'s case file plus the lists ([`crate::long::STUDY_FILE_KEYS`]); the fields given win
//! over the file's ([`StudyInput::study`]). A failed integration is an
//! [`crate::ErrorKind::Integration`] error naming the case ([`check_study_integration`]).

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

use super::Control;
use crate::error::{input, InputError};
use crate::formats::{long_study_row, LongStudyCsvRow};
use crate::long::{check_study_integration, run_study_until, Study, StudyInput, StudyRow};
use crate::Error;

/// The message of a study stopped by its [`super::Cancel`].
pub const STOPPED: &str = "long-study: stopped before the end; nothing was written";

/// Most worker threads a study may ask for.
pub const MAX_THREADS: usize = 1024;

/// What `long_study` runs.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Request {
    /// The base case, the model and the lists as given (flags, keywords).
    pub study: StudyInput,
    /// A TOML study file read under `study`.
    pub case_file: Option<PathBuf>,
    /// Worker threads (default: all cores); results do not depend on it.
    pub threads: Option<usize>,
}

/// What `long_study` found: the study run, every case with its result (in index order) and the
/// rows of summary.csv.
#[derive(Serialize)]
pub struct Report {
    /// The study (its lists and base case).
    pub study: Study,
    /// Every case and its result (the trace in each result's samples, not serialized).
    pub rows: Vec<StudyRow>,
    /// The rows of summary.csv (`--json` `cases`).
    pub table: Vec<LongStudyCsvRow>,
}

/// Refuses a thread count outside [1, [`MAX_THREADS`]].
pub fn check_threads(threads: Option<usize>) -> Result<(), InputError> {
    match threads {
        Some(n) if n == 0 || n > MAX_THREADS => {
            Err(input(format!("threads: must lie in [1, {MAX_THREADS}]")))
        }
        _ => Ok(()),
    }
}

/// The study of `req` (its file read), validated, and the file's deprecation note.
fn study_of(req: &Request) -> Result<(Study, Option<String>), Error> {
    let file = match &req.case_file {
        Some(p) => Some(StudyInput::read_file(p)?),
        None => None,
    };
    let note = file.as_ref().and_then(|f| f.note.clone());
    let study = req.study.study(file.as_ref())?;
    check_threads(req.threads)?;
    study.validate().map_err(|e| input(e.0))?;
    Ok((study, note))
}

/// Runs `long_study`: reads the study file, builds and validates the study, runs every case on
/// `req.threads` threads (looking at `ctl.cancel` before each case and inside each run), refuses
/// failed integrations, then shows the file's deprecation note.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let (study, note) = study_of(req)?;
    ctl.cancel.check(STOPPED)?;
    let stop = ctl.cancel.flag();
    let rows = match req.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| Error::Internal(format!("thread pool: {e}")))?
            .install(|| run_study_until(&study, stop)),
        None => run_study_until(&study, stop),
    }
    .map_err(|e| input(e.0))?
    .ok_or_else(|| Error::interrupted(STOPPED))?;
    check_study_integration(&rows)?;
    // The case file's deprecation note once the study is accepted (never before an error line).
    if let Some(n) = note {
        ctl.note(&n);
    }
    let table = rows.iter().map(long_study_row).collect();
    Ok(Report { study, rows, table })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::long::CaseInput;

    fn small() -> Request {
        Request {
            study: StudyInput {
                case: CaseInput {
                    duration: Some("1d".into()),
                    ..CaseInput::default()
                },
                mass_ratios: Some("0,0.4".into()),
                speeds: Some("5m/s".into()),
                ..StudyInput::default()
            },
            case_file: None,
            threads: Some(2),
        }
    }

    #[test]
    fn a_study_runs_every_case_in_index_order() {
        let r = run(&small(), &Control::quiet()).unwrap();
        assert_eq!(r.table.len(), 2);
        assert_eq!(r.table[1].index, 1);
        assert_eq!(r.table[1].mass_ratio, 0.4);
        let e = run(
            &Request {
                threads: Some(0),
                ..small()
            },
            &Control::quiet(),
        )
        .err()
        .unwrap();
        assert_eq!(e.to_string(), "threads: must lie in [1, 1024]");
        let ctl = Control::quiet();
        ctl.cancel.cancel();
        assert_eq!(
            run(&small(), &ctl).err().unwrap().kind(),
            crate::ErrorKind::Interrupted
        );
    }
}
