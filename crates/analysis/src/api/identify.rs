//! `identify`: chooses design parameters for a new mission from operating ranges (§2.4.2), see
//! [`crate::api`] and [`crate::short::design`] for the definitions.
//!
//! The run: the request planned ([`IdentifyRequest::plan`]: the law, h, Lf, the constants, the
//! ranges, the target), the sub-grid over the ranges' nondimensional box and the designs ranked
//! by margin, each verified by a direct run ([`identify`]), the failure policy, then the mission
//! file's own design (when a file was given) evaluated at this h, Lf and constants. `ctl.cancel`
//! is looked at between these sweeps.

use crate::api::Control;
use crate::error::{input, Error, Failures};
use crate::mission::{body_constants, MissionInput};
use crate::short::design::{
    evaluate_sweep, identify, DesignOptions, Evaluation, IdentifyInput, IdentifyOptions, IdentifyReport,
    IdentifyRequest, RangeRequest,
};
use crate::short::sweep::{IpGrid, Sweep, SweepOptions};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The inputs of an identification.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Request {
    /// The deployer law's fields as given (and any other mission field).
    pub mission: MissionInput,
    /// A mission file read under `mission`: h, Lf, the constants and the law come from it (the
    /// fields given override), and its T0, mbar and L'0 are evaluated as the file's design.
    pub file: Option<PathBuf>,
    /// Orbital altitude h [default: 1200 km; or the file's].
    pub altitude: Option<String>,
    /// Tether length Lf [default: 3 km; or the file's].
    pub length: Option<String>,
    /// Constants set: earth (default; or the file's) or mantri2007.
    pub constants: Option<String>,
    /// The operating ranges and the target.
    pub ranges: RangeRequest,
    /// Sub-grid points per axis [default: 15].
    pub subgrid_points: Option<usize>,
    /// Designs to report [default: 5].
    pub designs: Option<usize>,
    /// The IPs of every run.
    pub ip_grid: IpGrid,
    /// The integrator options (the brake is the law's).
    pub options: SweepOptions,
    /// The failure policy.
    pub failures: Failures,
    /// Also keep the sweeps of the deployment maps (the best design's and the file design's).
    pub maps: bool,
}

/// What an identification found.
#[derive(Serialize)]
pub struct Report {
    /// The identification's input (h, Lf, the body, the deployer, the ranges, the target).
    pub input: IdentifyInput,
    /// The name of the constants set used (earth or mantri2007).
    pub constants: String,
    /// The constants line of the body.
    pub constants_line: String,
    /// The sub-grid, the region and the designs.
    pub identify: IdentifyReport,
    /// The mission file's own design at this h, Lf and constants, evaluated.
    pub file_design: Option<Evaluation>,
    /// Compute time, s.
    pub runtime_s: f64,
    /// The best design's sweep (with `maps`, when there is a design).
    #[serde(skip)]
    pub best_sweep: Option<Sweep>,
    /// The file design's sweep (with `maps`, when a file was given).
    #[serde(skip)]
    pub file_sweep: Option<Sweep>,
}

/// The law's fields over the file's, and the file's note.
fn mission_input(req: &Request) -> Result<(MissionInput, Option<String>), Error> {
    match &req.file {
        Some(p) => {
            let f = MissionInput::from_file(p)?;
            Ok((req.mission.clone().over(f.input), f.note))
        }
        None => Ok((req.mission.clone(), None)),
    }
}

/// Runs the identification.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let start_time = std::time::Instant::now();
    let (mission, note) = mission_input(req)?;
    let plan = IdentifyRequest {
        mission,
        from_file: req.file.is_some(),
        altitude: req.altitude.clone(),
        length: req.length.clone(),
        constants: req.constants.clone(),
        ranges: req.ranges.clone(),
        subgrid_points: req.subgrid_points,
        designs: req.designs,
    }
    .plan()?;
    if let Some(note) = note {
        ctl.note(&note);
    }
    let opts = IdentifyOptions {
        n_tension: plan.points,
        n_speed: plan.points,
        max_designs: plan.designs,
        grid: req.ip_grid,
        sweep: SweepOptions {
            brake: plan.brake,
            ..req.options
        },
    };
    ctl.cancel.check("interrupted: the identification did not run")?;
    let rep = identify(&plan.input, &opts).map_err(|e| input(e.to_string()))?;
    if let Some(w) = req
        .failures
        .check(rep.failed_runs(), 0, "in the sub-grid or the direct runs")?
    {
        ctl.note(&w);
    }
    let dopts = DesignOptions {
        grid: opts.grid,
        sweep: opts.sweep,
        ..DesignOptions::default()
    };
    let input_ = &plan.input;
    // The file's own design, moved to this h, Lf and constants.
    ctl.cancel.check("interrupted: the file's design did not run")?;
    let file_eval = plan
        .file_design
        .as_ref()
        .map(|m| evaluate_sweep(m, &input_.deployer, &input_.target, &dopts));
    let runtime_s = start_time.elapsed().as_secs_f64();
    let best_sweep = match rep.designs.first().filter(|_| req.maps) {
        Some(best) => {
            ctl.cancel.check("interrupted: the deployment maps did not run")?;
            Some(evaluate_sweep(&best.verified.mission, &input_.deployer, &input_.target, &dopts).1)
        }
        None => None,
    };
    let (file_design, file_sweep) = match file_eval {
        Some((e, sw)) => (Some(e), req.maps.then_some(sw)),
        None => (None, None),
    };
    Ok(Report {
        constants_line: body_constants(&input_.body, false),
        input: plan.input,
        constants: plan.constants,
        identify: rep,
        file_design,
        runtime_s,
        best_sweep,
        file_sweep,
    })
}
