//! `deploy`: one deployment from one initial position, either model; the command's Request ->
//! Report (see [`crate::api`]).
//!
//! The dumbbell ([`crate::short::deploy`]) runs any deployer law, the prescribed length among
//! them (the only command that does); the flexible tether ([`crate::flexible`]) its lumped-mass
//! model with node snapshots at every sample. The order of the checks and notes is the CLI's:
//! the model, the dumbbell's refusal of the flexible integrator, the output folder, the mission
//! (its file's note, the exponential law's note), the numerics; after the run the failure of the
//! integration. Files and figures are the front end's, from the [`Report`].

use super::Control;
use crate::error::{Error, InputError};
use crate::fields::Dialect;
use crate::flexible::{self, FlexMission, FlexOutcome, FlexReport, FlexRun};
use crate::mission::{exponential_note, MissionInput, Resolved};
use crate::short::deploy::{deploy, Deployment};
use crate::short::sweep::Numerics;
use std::path::PathBuf;
use std::time::Instant;

/// What to deploy.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Request {
    /// The mission: the front end's fields over the mission file's.
    pub mission: MissionInput,
    /// The mission file's deprecation note, shown once the mission is accepted.
    pub mission_note: Option<String>,
    /// `dumbbell` (default) or `flexible`.
    pub model: Option<String>,
    /// Initial in-plane angle theta0, degrees, over the mission's (default 0; the flexible
    /// deployed start: 180).
    pub theta: Option<f64>,
    /// Initial out-of-plane angle phi0, degrees, over the mission's (default 0).
    pub phi: Option<f64>,
    /// Tolerances and the integrator.
    pub numerics: Numerics,
    /// Which front end asks: the wording of the remedies (`--rtol/--atol`, `rtol/atol`).
    pub dialect: Dialect,
    /// The output folder, checked before any work (the front end writes it).
    pub out: Option<PathBuf>,
}

impl Default for Request {
    fn default() -> Self {
        Request {
            mission: MissionInput::default(),
            mission_note: None,
            model: None,
            theta: None,
            phi: None,
            numerics: Numerics::default(),
            dialect: Dialect::Cli,
            out: None,
        }
    }
}

/// What a deployment gives.
#[derive(Debug, Clone)]
pub enum Report {
    /// The dumbbell model.
    Dumbbell(Box<DumbbellDeploy>),
    /// The flexible tether.
    Flexible(Box<FlexDeploy>),
}

/// One dumbbell deployment.
#[derive(Debug, Clone)]
pub struct DumbbellDeploy {
    /// The resolved mission.
    pub mission: Resolved,
    /// theta0, degrees.
    pub theta: f64,
    /// phi0, degrees.
    pub phi: f64,
    /// The summary, the time series and what the figure marks.
    pub deployment: Deployment,
}

/// One flexible run.
#[derive(Debug, Clone)]
pub struct FlexDeploy {
    /// The resolved flexible mission (snapshots at every sample).
    pub mission: FlexMission,
    /// The samples, node snapshots and summary.
    pub run: FlexRun,
    /// The report (summary.json without the run time and the folder).
    pub report: FlexReport,
    /// Wall-clock time of the run, s.
    pub runtime_s: f64,
}

/// Runs the deployment.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let flexible = crate::map::is_flexible(req.model.as_deref())?;
    if !flexible && req.numerics.integrator.is_some() {
        return Err(InputError::field(
            "integrator",
            "only used by the flexible model (--model flexible; the dumbbell's integrator is --method)",
        )
        .into());
    }
    if let Some(d) = &req.out {
        crate::resume::check_out(d).map_err(crate::resume::map::resume_error)?;
    }
    if flexible {
        run_flexible(req, ctl).map(|d| Report::Flexible(Box::new(d)))
    } else {
        run_dumbbell(req, ctl).map(|d| Report::Dumbbell(Box::new(d)))
    }
}

/// The dumbbell's deployment.
fn run_dumbbell(req: &Request, ctl: &Control) -> Result<DumbbellDeploy, Error> {
    let theta = req.theta.or(req.mission.theta).unwrap_or(0.0);
    let phi = req.phi.or(req.mission.phi).unwrap_or(0.0);
    let m = req.mission.resolve()?;
    if let Some(note) = &req.mission_note {
        ctl.note(note);
    }
    if let Some(note) = m.prescribed.as_ref().and_then(exponential_note) {
        ctl.note(&note);
    }
    let opts = req.numerics.sweep_options()?;
    if m.prescribed.is_some() && req.numerics.formulation.is_some() {
        return Err(InputError::field(
            "formulation",
            "does not apply to law prescribed (its model has its own state theta, phi and their rates)",
        )
        .into());
    }
    ctl.cancel.check(STOPPED)?;
    let deployment = deploy(&m, theta, phi, &opts)?;
    Ok(DumbbellDeploy {
        mission: m,
        theta,
        phi,
        deployment,
    })
}

/// The message of a deployment stopped before it finished (nothing is written).
const STOPPED: &str = "interrupted: the deployment was stopped before it finished; nothing was written";

/// The flexible model's run.
fn run_flexible(req: &Request, ctl: &Control) -> Result<FlexDeploy, Error> {
    let mut mission = req.mission.clone();
    mission.theta = req.theta.or(mission.theta);
    mission.phi = req.phi.or(mission.phi);
    let mut fm = flexible::resolve_with_numerics(&mission, &req.numerics)?;
    if let Some(note) = &req.mission_note {
        ctl.note(note);
    }
    fm.input.snapshot_every = 1;
    let start = Instant::now();
    let r = flexible::run_with_stop(&fm.input, Some(ctl.cancel.flag()))?;
    let runtime_s = start.elapsed().as_secs_f64();
    let r = r.ok_or_else(|| Error::Interrupted(STOPPED.into()))?;
    if let FlexOutcome::IntegrationFailed(msg) = &r.summary.outcome {
        let tolerances = match req.dialect {
            Dialect::Python => "rtol/atol",
            _ => "--rtol/--atol",
        };
        return Err(Error::Integration(format!(
            "integration: the flexible run failed ({msg}); check the mission or loosen {tolerances}"
        )));
    }
    if let Some(msg) = flexible::first_non_finite(&r) {
        return Err(Error::Integration(msg));
    }
    let report = FlexReport::new(&fm, &r);
    Ok(FlexDeploy {
        mission: fm,
        run: r,
        report,
        runtime_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::Cancel;

    #[test]
    fn a_deployment_is_the_librarys_bit_for_bit() {
        let req = Request {
            theta: Some(10.0),
            phi: Some(-5.0),
            ..Request::default()
        };
        let Report::Dumbbell(d) = run(&req, &Control::quiet()).unwrap() else {
            panic!("the dumbbell")
        };
        let m = req.mission.resolve().unwrap();
        let old = deploy(&m, 10.0, -5.0, &Numerics::default().sweep_options().unwrap()).unwrap();
        assert_eq!(format!("{:?}", d.deployment.rows), format!("{:?}", old.rows));
        assert_eq!((d.theta, d.phi), (10.0, -5.0));
    }

    #[test]
    fn a_cancelled_deployment_is_interrupted() {
        let cancel = Cancel::new();
        cancel.cancel();
        let e = run(&Request::default(), &Control::new(cancel, &crate::api::Silent)).unwrap_err();
        assert_eq!(e.kind(), crate::ErrorKind::Interrupted);
    }

    #[test]
    fn the_dumbbell_refuses_the_flexible_integrator() {
        let req = Request {
            numerics: Numerics {
                integrator: Some("implicit".into()),
                ..Numerics::default()
            },
            ..Request::default()
        };
        let e = run(&req, &Control::quiet()).unwrap_err();
        assert_eq!(e.field_name(), Some("integrator"));
    }
}
