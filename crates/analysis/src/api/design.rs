//! `design`: adjusts a given mission until it meets a deployment target (§2.4.1), see
//! [`crate::api`] and [`crate::short::design`] for the definitions.
//!
//! The run: the mission resolved, its design inputs checked ([`design_inputs`]), the
//! recommendations ([`design`], every one verified by a direct run), the failure policy, then
//! on request the zoomed AD/PFD sub-grid around the mission's point (Figs. 2.16–2.17), the grid
//! over the operating box, and the sweeps of the deployment maps before and after each change
//! (Figs. 2.20–2.22). `ctl.cancel` is looked at between these sweeps.

use crate::api::Control;
use crate::error::{input, Error, Failures};
use crate::mission::{constants_line, MissionInput};
use crate::short::design::{
    design, design_inputs, evaluate_sweep, linspace, nd_ranges, subgrid, zoom_axis, Deployer, DesignOptions,
    DesignReport, IdentifyInput, OperatingRanges, RangeRequest, SubGrid, Target,
};
use crate::short::sweep::{IpGrid, Sweep, SweepOptions};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use tetherdyn_models::short::{DimMission, TensionLaw};

/// Points per axis of the operating-box grid.
pub const SPACE_POINTS: usize = 13;

/// The inputs of a design.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Request {
    /// The mission's fields as given (flags, keywords).
    pub mission: MissionInput,
    /// A mission file read under `mission`.
    pub file: Option<PathBuf>,
    /// The operating ranges and the target.
    pub ranges: RangeRequest,
    /// Zoom of the sub-grid: T~0 and L~'0 from x/F to x*F around the mission's point, in (1,
    /// 100] [default: 1.25].
    pub zoom: Option<f64>,
    /// Points per axis of the zoomed sub-grid, in [1, 41] [default: 9].
    pub subgrid_points: Option<usize>,
    /// The IPs of every run.
    pub ip_grid: IpGrid,
    /// The integrator options (the brake is the mission's).
    pub options: SweepOptions,
    /// The failure policy.
    pub failures: Failures,
    /// Also sweep the zoomed sub-grid and the operating box.
    pub subgrids: bool,
    /// Also keep the sweeps of the deployment maps (before, and after each change that moves).
    pub maps: bool,
}

/// What a design found.
#[derive(Serialize)]
pub struct Report {
    /// The mission's label.
    pub label: String,
    /// The constants line of the mission.
    pub constants: String,
    /// The mission's law.
    pub law: TensionLaw,
    /// The dimensional mission.
    pub mission: DimMission,
    /// Its deployer law.
    pub deployer: Deployer,
    /// The operating ranges.
    pub ranges: OperatingRanges,
    /// The target.
    pub target: Target,
    /// The sub-grid's zoom.
    pub zoom: f64,
    /// The start and the recommendations.
    pub design: DesignReport,
    /// The zoomed sub-grid (with `subgrids`).
    pub subgrid: Option<SubGrid>,
    /// The operating box's grid (with `subgrids`).
    pub space: Option<SubGrid>,
    /// Compute time of the design and the sub-grids, s.
    pub runtime_s: f64,
    /// The sweep of the mission (with `maps`).
    #[serde(skip)]
    pub before: Option<Sweep>,
    /// The sweeps after each change that moves (with `maps`): (index of the recommendation,
    /// sweep).
    #[serde(skip)]
    pub after: Vec<(usize, Sweep)>,
}

/// The mission's fields over the file's, and the file's note.
fn mission_input(req: &Request) -> Result<(MissionInput, Option<String>), Error> {
    match &req.file {
        Some(p) => {
            let f = MissionInput::from_file(p)?;
            Ok((req.mission.clone().over(f.input), f.note))
        }
        None => Ok((req.mission.clone(), None)),
    }
}

/// The zoom and the sub-grid's size, checked.
fn subgrid_size(req: &Request) -> Result<(f64, usize), Error> {
    let zoom = req.zoom.unwrap_or(1.25);
    if !(zoom.is_finite() && zoom > 1.0 && zoom <= 100.0) {
        return Err(input(format!("zoom: must be in (1, 100], got {zoom}")).into());
    }
    let n_sub = req.subgrid_points.unwrap_or(9);
    if !(1..=41).contains(&n_sub) {
        return Err(input(format!("subgrid-points: must be in [1, 41], got {n_sub}")).into());
    }
    Ok((zoom, n_sub))
}

/// Runs the design.
pub fn run(req: &Request, ctl: &Control) -> Result<Report, Error> {
    let start_time = std::time::Instant::now();
    let (i, note) = mission_input(req)?;
    let m = i.resolve_sweepable()?;
    // The deprecation note only once the mission is accepted (never before an error line).
    if let Some(note) = note {
        ctl.note(&note);
    }
    let (dim, deployer, ranges, target) = design_inputs(&m, &req.ranges)?;
    let (zoom, n_sub) = subgrid_size(req)?;
    let opts = DesignOptions {
        grid: req.ip_grid,
        sweep: SweepOptions {
            brake: m.brake,
            ..req.options
        },
        static_friction_n: m.static_friction_n,
        ..DesignOptions::default()
    };
    ctl.cancel.check("interrupted: the design did not run")?;
    let rep = design(&dim, &deployer, &ranges, &target, &opts).map_err(|e| input(e.to_string()))?;
    if let Some(w) = req
        .failures
        .check(rep.failed_runs(), 0, "in the design's direct runs")?
    {
        ctl.note(&w);
    }
    let mut out = Report {
        label: m.label.clone(),
        constants: constants_line(&m),
        law: m.law,
        mission: dim,
        deployer,
        ranges,
        target,
        zoom,
        design: rep,
        subgrid: None,
        space: None,
        runtime_s: 0.0,
        before: None,
        after: Vec::new(),
    };
    if req.subgrids {
        subgrids(&mut out, n_sub, &opts, ctl)?;
    }
    out.runtime_s = start_time.elapsed().as_secs_f64();
    if req.maps {
        maps(&mut out, &opts, ctl)?;
    }
    Ok(out)
}

/// The zoomed sub-grid around the mission's point and the grid over the operating box (and the
/// mission) at this h and Lf, where the changes lead.
fn subgrids(out: &mut Report, n_sub: usize, opts: &DesignOptions, ctl: &Control) -> Result<(), Error> {
    let s = &out.design.start;
    let law = out.law;
    let law_at = move |t: f64, _v: f64| match law {
        TensionLaw::Quadratic { nd_k, .. } => TensionLaw::Quadratic { nd_tension: t, nd_k },
        _ => TensionLaw::Constant { nd_tension: t },
    };
    let ts = zoom_axis(s.nd_tension, out.zoom, n_sub);
    let vs = zoom_axis(s.nd_speed, out.zoom, n_sub);
    ctl.cancel
        .check("interrupted: the design's sub-grid did not run")?;
    let sg = subgrid(&ts, &vs, &law_at, &out.target, &opts.grid, &opts.sweep);
    let box_nd = nd_ranges(&IdentifyInput {
        altitude_m: out.mission.altitude_m,
        length_m: out.mission.length_m,
        body: out.mission.body.clone(),
        deployer: out.deployer,
        ranges: out.ranges,
        target: out.target,
    });
    ctl.cancel
        .check("interrupted: the design's operating box did not run")?;
    let space = subgrid(
        &linspace(
            box_nd.nd_tension.min.min(s.nd_tension),
            box_nd.nd_tension.max.max(s.nd_tension),
            SPACE_POINTS,
        ),
        &linspace(
            box_nd.nd_speed.min.min(s.nd_speed),
            box_nd.nd_speed.max.max(s.nd_speed),
            SPACE_POINTS,
        ),
        &law_at,
        &out.target,
        &opts.grid,
        &opts.sweep,
    );
    out.subgrid = Some(sg);
    out.space = Some(space);
    Ok(())
}

/// The sweeps of the deployment maps: the mission, then each recommendation that moves.
fn maps(out: &mut Report, opts: &DesignOptions, ctl: &Control) -> Result<(), Error> {
    ctl.cancel.check("interrupted: the deployment maps did not run")?;
    out.before = Some(evaluate_sweep(&out.mission, &out.deployer, &out.target, opts).1);
    for (k, r) in out.design.recommendations.iter().enumerate() {
        if !r.changes.iter().any(|c| c.to_si != c.from_si) {
            continue;
        }
        ctl.cancel.check("interrupted: the deployment maps did not run")?;
        let (_, sw) = evaluate_sweep(&r.result.mission, &out.deployer, &out.target, opts);
        out.after.push((k, sw));
    }
    Ok(())
}
