//! The flexible model over the initial-position grid of the dumbbell's map (docs/model.md §2.3):
//! one deploying run per IP (theta0, phi0), in parallel, results in the grid's order whatever
//! the threads. Each run becomes a [`DeployEnd`] so that AD, PFD and the bands are computed by the
//! short sweep's own [`summarize_on_grid`]: final length fraction = paid-out length / Lf, full
//! deployment when the deployer locked at Lf.

use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

use super::input::{FlexInput, Start};
use super::run::{run, FlexOutcome, FlexSummary};
use crate::error::{bail_input, InputError};
use crate::short::sweep::{summarize_on_grid, DeployEnd, IpGrid, IpResult, Outcome, Sweep};

/// One IP of a flexible map.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexIp {
    /// In-plane initial angle theta0, degrees.
    pub theta0_deg: f64,
    /// Out-of-plane initial angle phi0, degrees.
    pub phi0_deg: f64,
    /// The run's summary.
    pub summary: FlexSummary,
}

/// A flexible map: the runs and the dumbbell-style sweep built from them.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexMap {
    /// One run per IP, theta-major (as [`IpGrid::points`]).
    pub ips: Vec<FlexIp>,
    /// The same as a short sweep (ends, summary): `stop_time` is nondimensional, t Omega with
    /// `omega_rad_s` given to [`map`].
    pub sweep: Sweep,
}

/// How a flexible run counts in a map.
pub fn deploy_end(s: &FlexSummary, length_m: f64, omega_rad_s: f64) -> DeployEnd {
    let frac = s.final_length_m / length_m;
    let outcome = match s.outcome {
        FlexOutcome::Deployed => Outcome::Full,
        _ if frac >= 1.0 - 1e-9 => Outcome::Full,
        FlexOutcome::Stopped | FlexOutcome::Collapsed => Outcome::Stopped,
        FlexOutcome::IntegrationFailed(_) => Outcome::Failed,
        _ => Outcome::DidNotFinish,
    };
    let t = s.deployed_at_s.unwrap_or(s.final_time_s);
    DeployEnd {
        outcome,
        final_fraction: frac.min(1.0),
        stop_time: t * omega_rad_s,
        steps: s.steps.min(u32::MAX as usize) as u32,
        rejected: 0,
        closest_rate: f64::INFINITY,
    }
}

/// The input every IP of a map of `input` starts from: the deploying start checked, no
/// post-deployment time, no samples beyond the run's end. Errors name the field.
pub fn map_base(input: &FlexInput) -> Result<FlexInput, InputError> {
    let Start::Deploying { .. } = input.start else {
        bail_input!(
            field = "start",
            "a map runs the deploying start (the IP is where the deployment starts), got deployed"
        );
    };
    let mut base = input.clone();
    base.post_deploy_s = 0.0;
    base.snapshot_every = 0;
    base.sample_interval_s = base.max_duration_s;
    base.validate()?;
    Ok(base)
}

/// One IP of a map: `base` (from [`map_base`]) deploying from (theta0, phi0) in degrees. The
/// run depends on nothing else, so a map split into shards or chunks gives the same summaries.
pub fn run_ip(base: &FlexInput, theta_deg: f64, phi_deg: f64) -> Result<FlexSummary, InputError> {
    let Start::Deploying {
        speed_m_s,
        initial_length_m,
        ..
    } = base.start
    else {
        bail_input!(field = "start", "a map runs the deploying start, got deployed");
    };
    let mut i = base.clone();
    i.start = Start::Deploying {
        speed_m_s,
        theta_deg,
        phi_deg,
        initial_length_m,
    };
    Ok(run(&i)?.summary)
}

/// Runs `input` (a deploying start; its theta and phi are replaced by each IP's) from every IP of
/// `grid` in parallel, reporting each finished IP through `progress`. The runs stop at the lock
/// (no post-deployment time) and keep no samples beyond their ends. `omega_rad_s` scales the
/// nondimensional stop times (the orbit's mean motion).
pub fn map(
    input: &FlexInput,
    grid: &IpGrid,
    omega_rad_s: f64,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<FlexMap, InputError> {
    Ok(map_with_stop(input, grid, omega_rad_s, progress, None)?.expect("no stop flag"))
}

/// [`map`] that looks at `stop` before every IP's run: once it is set, the runs not yet started
/// are skipped and the result is `Ok(None)`. Unstopped, the map is bit for bit [`map`]'s.
pub fn map_with_stop(
    input: &FlexInput,
    grid: &IpGrid,
    omega_rad_s: f64,
    progress: &(dyn Fn(usize) + Sync),
    stop: Option<&AtomicBool>,
) -> Result<Option<FlexMap>, InputError> {
    grid.validate()?;
    let base = map_base(input)?;
    let points = grid.points();
    let runs: Vec<Option<Result<FlexIp, InputError>>> = points
        .par_iter()
        .map(|&(theta, phi)| {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return None;
            }
            let r = run_ip(&base, theta, phi);
            progress(1);
            Some(r.map(|summary| FlexIp {
                theta0_deg: theta,
                phi0_deg: phi,
                summary,
            }))
        })
        .collect();
    let Some(runs) = runs.into_iter().collect::<Option<Vec<_>>>() else {
        return Ok(None);
    };
    let ips = runs.into_iter().collect::<Result<Vec<_>, _>>()?;
    Ok(Some(assemble(ips, input.length_m, grid, omega_rad_s)))
}

/// The map of the runs `ips` (theta-major over `grid`).
fn assemble(ips: Vec<FlexIp>, length_m: f64, grid: &IpGrid, omega_rad_s: f64) -> FlexMap {
    let ends: Vec<DeployEnd> = ips
        .iter()
        .map(|ip| deploy_end(&ip.summary, length_m, omega_rad_s))
        .collect();
    let summary = summarize_on_grid(&ends, grid);
    let sweep = Sweep {
        grid: *grid,
        ips: ips
            .iter()
            .zip(&ends)
            .map(|(ip, e)| IpResult {
                theta0_deg: ip.theta0_deg,
                phi0_deg: ip.phi0_deg,
                end: *e,
            })
            .collect(),
        summary,
        trajectories: ips.len(),
    };
    FlexMap { ips, sweep }
}
