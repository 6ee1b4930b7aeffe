//! `study`: one-at-a-time parameter studies and the dissertation's Table 2.1 (§2.3.2), with the
//! dumbbell or (`flexible`) the flexible tether (docs/flexible.md); see [`crate::api`].
//!
//! Every rule of the command lives here: which lists each model takes, the list rule
//! ([`vary_list`]), the law a study takes, the missions each list entry makes
//! ([`check_cases`], [`check_static_friction`]), the failure policy and the rows
//! ([`crate::formats::study_row`], [`crate::formats::flex_study_row`]).

use crate::api::Control;
use crate::error::{input, Error, Failures};
use crate::flexible::{self as flex, FlexMission, FlexParameter};
use crate::formats::{flex_study_row, study_row, FlexStudyCsvRow, StudyCsvRow};
use crate::mission::{body_constants, constants_body, constants_line, MissionInput, Resolved};
use crate::short::study::{
    check_cases, check_static_friction, one_at_a_time, run_study_braked, table_2_1_missions, vary_list,
    DimFriction, Parameter, TABLE_2_1,
};
use crate::short::sweep::{IpGrid, SweepOptions};
use crate::units::Dim;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use tetherdyn_models::short::{DimMission, TensionLaw};

/// The `--vary-*` lists as given (comma-separated quantities with units).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct VaryLists {
    /// T0 values (`vary-tension`).
    pub tension: Option<String>,
    /// mbar values (`vary-mass`, the dumbbell).
    pub mass: Option<String>,
    /// ma values (`vary-mass-a`, the flexible model).
    pub mass_a: Option<String>,
    /// mb values (`vary-mass-b`, the flexible model).
    pub mass_b: Option<String>,
    /// L'0 values (`vary-speed`).
    pub speed: Option<String>,
    /// h values (`vary-altitude`).
    pub altitude: Option<String>,
    /// Lf values (`vary-length`).
    pub length: Option<String>,
}

/// The inputs of a study.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Request {
    /// The mission's fields as given (flags, keywords), the flexible model's included.
    pub mission: MissionInput,
    /// A mission file read under `mission` (its fields are overridden by those given).
    pub file: Option<PathBuf>,
    /// The flexible model (else the dumbbell).
    pub flexible: bool,
    /// The nine rows of Table 2.1 (the dumbbell; the dissertation's constants unless given).
    pub table_2_1: bool,
    /// The lists to vary.
    pub vary: VaryLists,
    /// The IPs of every row.
    pub ip_grid: IpGrid,
    /// The dumbbell's integrator options.
    pub options: SweepOptions,
    /// The flexible model's relative tolerance, when given.
    pub rtol: Option<f64>,
    /// The flexible model's absolute tolerance, when given.
    pub atol: Option<f64>,
    /// The failure policy.
    pub failures: Failures,
}

/// The rows of study.csv (and of `--json`), of either model.
#[derive(Serialize)]
#[serde(untagged)]
pub enum Rows {
    /// The dumbbell's rows.
    Dumbbell(Vec<StudyCsvRow>),
    /// The flexible model's rows.
    Flexible(Vec<FlexStudyCsvRow>),
}

/// The flexible study's model line.
#[derive(Debug, Clone, Serialize)]
pub struct FlexHead {
    /// Segments of the tether.
    pub segments: usize,
    /// The deployer law's name.
    pub law: String,
}

/// What a study found.
#[derive(Serialize)]
pub struct Report {
    /// The rows.
    pub rows: Rows,
    /// Whether these are Table 2.1's rows (with the published AD and PFD).
    pub table_2_1: bool,
    /// The constants line of the mission.
    pub constants: String,
    /// IPs per row.
    pub ips: usize,
    /// The dumbbell's integrator options used.
    pub options: SweepOptions,
    /// The flexible model's head line (`None` for the dumbbell).
    pub flexible: Option<FlexHead>,
}

/// The mission's fields over the file's, and the file's note.
fn mission_input(req: &Request, flags: MissionInput) -> Result<(MissionInput, Option<String>), Error> {
    match &req.file {
        Some(p) => {
            let f = MissionInput::from_file(p)?;
            Ok((flags.over(f.input), f.note))
        }
        None => Ok((flags, None)),
    }
}

/// Runs the study.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    if req.flexible {
        flexible(req, ctl)
    } else {
        dumbbell(req, ctl)
    }
}

/// The deployer friction a dumbbell study follows: constant or quadratic (in N s^2/m^2).
fn friction(m: &Resolved, base: &DimMission) -> Result<DimFriction, Error> {
    match m.law {
        TensionLaw::Constant { .. } => Ok(DimFriction::Constant),
        TensionLaw::Quadratic { nd_k, .. } => Ok(DimFriction::Quadratic {
            k_n_s2_m2: nd_k * base.mass_kg / base.length_m,
        }),
        TensionLaw::Feedback { .. } | TensionLaw::Reference { .. } => {
            Err(input("law: study supports the constant, quadratic and barberpole laws").into())
        }
    }
}

/// The dumbbell's lists, parsed, in the order of the flags.
fn dumbbell_lists(v: &VaryLists) -> Result<Vec<(Parameter, Vec<f64>)>, Error> {
    let mut vary = Vec::new();
    for (text, p, dim) in [
        (&v.tension, Parameter::Tension, Dim::Force),
        (&v.mass, Parameter::Mass, Dim::Mass),
        (&v.speed, Parameter::Speed, Dim::Speed),
        (&v.altitude, Parameter::Altitude, Dim::Length),
        (&v.length, Parameter::Length, Dim::Length),
    ] {
        if let Some(t) = text {
            vary.push((p, vary_list(p.flag(), t, dim)?));
        }
    }
    Ok(vary)
}

/// The dumbbell's study.
fn dumbbell(req: &Request, ctl: &Control) -> Result<Report, Error> {
    for (flag, given) in [
        ("vary-mass-a", req.vary.mass_a.is_some()),
        ("vary-mass-b", req.vary.mass_b.is_some()),
    ] {
        if given {
            return Err(input(format!(
                "{flag}: only used by the flexible model (--model flexible); the dumbbell varies mbar with --vary-mass"
            ))
            .into());
        }
    }
    let mut flags = req.mission.clone();
    if req.table_2_1 && flags.constants.is_none() {
        flags.constants = Some("mantri2007".into());
    }
    let table_constants = flags.constants.clone().unwrap_or_else(|| "mantri2007".into());
    // The flexible model's fields go in too: the library refuses them for the dumbbell by name.
    let (i, note) = mission_input(req, flags)?;
    let m = i.resolve_sweepable()?;
    // The deprecation note only once the mission is accepted (never before an error line).
    if let Some(note) = note {
        ctl.note(&note);
    }
    let opts = SweepOptions {
        brake: m.brake,
        ..req.options
    };
    let base = m
        .dim
        .clone()
        .ok_or_else(|| input("study: needs a dimensional mission (not nd-tension/nd-speed)"))?;
    let friction = friction(&m, &base)?;
    let vary = dumbbell_lists(&req.vary)?;
    if req.table_2_1 && !vary.is_empty() {
        return Err(input("table-2-1: cannot be combined with --vary-* flags").into());
    }
    let grid = &req.ip_grid;
    let rows: Vec<StudyCsvRow> = if req.table_2_1 {
        let missions = table_2_1_missions(&constants_body(&table_constants)?);
        check_static_friction(m.static_friction_n, missions.iter())?;
        ctl.cancel.check("interrupted: the study did not run")?;
        let res = run_study_braked(&missions, friction, m.static_friction_n, grid, &opts);
        res.iter()
            .zip(TABLE_2_1.iter())
            .map(|(r, p)| study_row(r, None, Some((p.ad, p.pfd))))
            .collect()
    } else {
        if vary.is_empty() {
            return Err(input(
                "study: give --table-2-1 or at least one --vary-tension/-mass/-speed/-altitude/-length list",
            )
            .into());
        }
        let cases = one_at_a_time(&base, &vary);
        check_cases(&cases)?;
        check_static_friction(m.static_friction_n, cases.iter().map(|(_, c)| c))?;
        let missions: Vec<_> = cases.iter().map(|(_, c)| c.clone()).collect();
        ctl.cancel.check("interrupted: the study did not run")?;
        let res = run_study_braked(&missions, friction, m.static_friction_n, grid, &opts);
        res.iter()
            .zip(&cases)
            .map(|(r, (p, _))| study_row(r, Some(*p), None))
            .collect()
    };
    // A failed integration is an error before anything is written (unless kept going).
    let failed: usize = rows.iter().map(|r| r.failed).sum();
    let first = rows
        .iter()
        .find(|r| r.failed > 0)
        .map(|r| {
            format!(
                "the mission T0 = {} mN, mbar = {} kg, L'0 = {} m/s",
                r.tension_mn, r.mass_kg, r.speed_ms
            )
        })
        .unwrap_or_default();
    if let Some(w) = req
        .failures
        .check(failed, rows.len() * grid.points().len(), &first)?
    {
        ctl.note(&w);
    }
    Ok(Report {
        rows: Rows::Dumbbell(rows),
        table_2_1: req.table_2_1,
        constants: constants_line(&m),
        ips: grid.points().len(),
        options: opts,
        flexible: None,
    })
}

/// The flexible model's lists, parsed, in the order of the flags.
fn flexible_lists(v: &VaryLists) -> Result<Vec<(FlexParameter, Vec<f64>)>, Error> {
    let mut vary = Vec::new();
    for (text, p, dim) in [
        (&v.tension, FlexParameter::Tension, Dim::Force),
        (&v.mass_a, FlexParameter::MassA, Dim::Mass),
        (&v.mass_b, FlexParameter::MassB, Dim::Mass),
        (&v.speed, FlexParameter::Speed, Dim::Speed),
        (&v.altitude, FlexParameter::Altitude, Dim::Length),
        (&v.length, FlexParameter::Length, Dim::Length),
    ] {
        if let Some(t) = text {
            vary.push((p, vary_list(&p.flag(), t, dim)?));
        }
    }
    Ok(vary)
}

/// The flexible study's missions: the base mission checked, the lists, the tolerances given.
fn flexible_cases(req: &Request, base: &MissionInput) -> Result<Vec<(FlexParameter, FlexMission)>, Error> {
    if base.law.as_deref() == Some("feedback") {
        return Err(input("law: study supports the constant and quadratic laws").into());
    }
    // The base mission's own errors first, without a list's name.
    flex::resolve_mission(base)?;
    let vary = flexible_lists(&req.vary)?;
    if vary.is_empty() {
        return Err(input(
            "study: give at least one --vary-tension/-mass-a/-mass-b/-speed/-altitude/-length list (--model flexible)",
        )
        .into());
    }
    let mut cases = flex::one_at_a_time(base, &vary)?;
    for (_, fm) in &mut cases {
        if let Some(v) = req.rtol {
            fm.input.rtol = v;
        }
        if let Some(v) = req.atol {
            fm.input.atol = v;
        }
        fm.input.validate()?;
    }
    Ok(cases)
}

/// The flexible model's study: every row a flexible map over the IP grid with the dumbbell's AD
/// and PFD of the same mission ([`crate::flexible::study`]).
fn flexible(req: &Request, ctl: &Control) -> Result<Report, Error> {
    if req.table_2_1 {
        return Err(input(
            "table-2-1: the dumbbell's published table (mbar only); with --model flexible give --vary-* lists around a mission with mass-a and mass-b",
        )
        .into());
    }
    if req.vary.mass.is_some() {
        return Err(input(
            "vary-mass: the flexible model varies an end mass: give --vary-mass-a or --vary-mass-b (mbar = ma mb/(ma+mb) follows)",
        )
        .into());
    }
    let (base, note) = mission_input(req, req.mission.clone())?;
    let cases = flexible_cases(req, &base)?;
    if let Some(note) = note {
        ctl.note(&note);
    }
    let grid = &req.ip_grid;
    let n_ips = grid.points().len();
    ctl.cancel.check("interrupted: the study did not run")?;
    ctl.observer.start("study", (n_ips * cases.len()) as u64, "IPs");
    let res = flex::study(&cases, grid, &SweepOptions::default(), &|k| {
        ctl.observer.advance(k as u64)
    });
    ctl.observer.finish();
    let rows: Vec<FlexStudyCsvRow> = res?.iter().map(flex_study_row).collect();
    let failed: usize = rows.iter().map(|r| r.failed).sum();
    let first = rows
        .iter()
        .find(|r| r.failed > 0)
        .map(|r| {
            format!(
                "the mission T0 = {} mN, ma = {} kg, mb = {} kg, L'0 = {} m/s",
                r.tension_mn, r.mass_a_kg, r.mass_b_kg, r.speed_ms
            )
        })
        .unwrap_or_default();
    if let Some(w) = req.failures.check(failed, rows.len() * n_ips, &first)? {
        ctl.note(&w);
    }
    let dnf: usize = rows.iter().map(|r| r.did_not_finish).sum();
    if dnf > 0 {
        ctl.note(&format!(
            "warning: {dnf} flexible IP runs did not finish within max-duration {} s: they are in no band and count in AD at their length then; raise --max-duration",
            cases[0].1.input.max_duration_s
        ));
    }
    let fm = &cases[0].1;
    Ok(Report {
        rows: Rows::Flexible(rows),
        table_2_1: false,
        constants: body_constants(&fm.input.body, false),
        ips: n_ips,
        options: SweepOptions::default(),
        flexible: Some(FlexHead {
            segments: fm.input.segments,
            law: fm.short.law.name().to_string(),
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_model_refuses_the_others_lists_by_name() {
        let req = Request {
            vary: VaryLists {
                mass_a: Some("500kg".into()),
                ..VaryLists::default()
            },
            ..Request::default()
        };
        let e = run(&req, &Control::quiet()).err().expect("an error");
        assert_eq!(e.field_name(), Some("vary-mass-a"));
        let req = Request {
            flexible: true,
            vary: VaryLists {
                mass: Some("10kg".into()),
                ..VaryLists::default()
            },
            ..Request::default()
        };
        let e = run(&req, &Control::quiet()).err().expect("an error");
        assert_eq!(e.field_name(), Some("vary-mass"));
        let req = Request {
            flexible: true,
            table_2_1: true,
            ..Request::default()
        };
        assert_eq!(
            run(&req, &Control::quiet()).err().expect("an error").field_name(),
            Some("table-2-1")
        );
    }

    #[test]
    fn a_study_needs_a_list() {
        let e = run(&Request::default(), &Control::quiet())
            .err()
            .expect("an error");
        assert!(e.to_string().starts_with("study: give --table-2-1"), "{e}");
    }
}
