//! Deployment over initial positions (§2.3.2 of the dissertation): one trajectory per IP, the final
//! deployed length of each, and the metrics AD and PFD with the dissertation's five bands.
//!
//! Trajectories of the Cartesian form run in SIMD lanes ([`tetherdyn_numerics::batch`]); work is
//! split over threads in fixed blocks whose results are stored by index, so every number is
//! bitwise independent of the thread count.

use crate::short::lanes::{ip_jobs_for, lane_jobs_for, run_lane_jobs, run_lane_jobs_with_stop};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::spherical::Spherical;
use tetherdyn_models::short::{Formulation, InitialPosition, TensionLaw};
use tetherdyn_numerics::{solve, Direction, Event, Method, Options, Span, Termination};

// The vocabulary lives in `short::ip` (below the lanes and this driver); every path through
// `short::sweep` keeps naming it.
pub use crate::short::ip::{
    band_of, cartesian_end_events, cartesian_full, cartesian_stop, summarize, summarize_on_grid,
    summarize_weighted, DeployEnd, IpGrid, IpResult, MethodName, Outcome, Summary, Sweep, SweepError,
    SweepOptions, BAND_EDGES, BAND_LABELS, GRAZE_TOLERANCE, LANES,
};

/// Integrates one deployment with the scalar integrator, calling `observer(t~, state)` after
/// every accepted step; the state is in the formulation's own variables.
pub fn deploy_scalar(
    law: &TensionLaw,
    nd_speed: f64,
    ip: InitialPosition,
    opts: &SweepOptions,
    observer: &mut dyn FnMut(f64, &[f64; 6]),
) -> (DeployEnd, tetherdyn_numerics::Stats) {
    deploy_scalar_sampled(law, nd_speed, ip, opts, None, observer)
}

/// [`deploy_scalar`] with the observer called every `sample_interval` (nondimensional time) from
/// the dense output instead of at step ends (friction laws; the integration itself is unchanged).
pub fn deploy_scalar_sampled(
    law: &TensionLaw,
    nd_speed: f64,
    ip: InitialPosition,
    opts: &SweepOptions,
    sample_interval: Option<f64>,
    observer: &mut dyn FnMut(f64, &[f64; 6]),
) -> (DeployEnd, tetherdyn_numerics::Stats) {
    if !law.is_friction() {
        // Feedback laws end at length_reached, not at L' = 0 (crate::short::control); no brake applies.
        return crate::short::control::deploy_feedback_scalar(law, nd_speed, ip, opts, observer);
    }
    if let Some(ts) = opts.brake.static_friction(law.tension(opts.eps, 0.0)) {
        let brake = crate::short::brake::StickSlip {
            law,
            nd_static_friction: ts,
        };
        return crate::short::brake::deploy_stick_slip(&brake, nd_speed, ip, opts, sample_interval, observer);
    }
    let so = Options {
        rtol: opts.rtol,
        atol: opts.atol,
        sample_interval,
        ..Options::default()
    };
    let method: Method = opts.method.into();
    let (sol, length, closest_rate) = match opts.formulation {
        Formulation::Cartesian => {
            let sys = Cartesian { law: *law };
            let events = cartesian_end_events();
            let y0 = Cartesian::initial_state(ip, opts.eps, nd_speed);
            let sol = solve(
                method,
                &sys,
                &Span::new(0.0, y0, opts.t_max),
                &so,
                &events,
                observer,
            );
            let l = Cartesian::length(&sol.y);
            let c = sol.closest[0] / l.max(f64::MIN_POSITIVE);
            (sol, l, c)
        }
        Formulation::Spherical => {
            let sys = Spherical { law: *law };
            let stop = |_t: f64, y: &[f64; 6]| y[3];
            let full = |_t: f64, y: &[f64; 6]| y[0] - 1.0;
            let events = [
                Event {
                    g: &stop,
                    direction: Direction::Falling,
                    terminal: true,
                },
                Event {
                    g: &full,
                    direction: Direction::Rising,
                    terminal: true,
                },
            ];
            let y0 = Spherical::initial_state(ip, opts.eps, nd_speed);
            let sol = solve(
                method,
                &sys,
                &Span::new(0.0, y0, opts.t_max),
                &so,
                &events,
                observer,
            );
            let l = sol.y[0];
            let c = sol.closest[0];
            (sol, l, c)
        }
    };
    let outcome = match sol.termination {
        Termination::Event { index: 0 } => Outcome::Stopped,
        Termination::Event { index: 1 } => Outcome::Full,
        Termination::EndTime => Outcome::DidNotFinish,
        _ => Outcome::Failed,
    };
    let end = DeployEnd {
        outcome,
        final_fraction: if outcome == Outcome::Full {
            1.0
        } else if length.is_finite() {
            length
        } else {
            0.0
        },
        stop_time: sol.t,
        steps: sol.stats.accepted as u32,
        rejected: sol.stats.rejected as u32,
        closest_rate: if closest_rate.is_nan() { 0.0 } else { closest_rate },
    };
    (end, sol.stats)
}

/// True when a sweep of `law` under `opts` runs in the SIMD lanes: Cartesian form, a friction law
/// and the locking brake (the stick-slip brake and feedback laws take the scalar path).
pub fn lanes_apply(law: &TensionLaw, opts: &SweepOptions) -> bool {
    opts.formulation == Formulation::Cartesian && law.is_friction() && !opts.brake.is_stick_slip()
}

/// Sweeps one mission over the IP grid.
pub fn sweep(law: &TensionLaw, nd_speed: f64, grid: &IpGrid, opts: &SweepOptions) -> Sweep {
    sweep_with_progress(law, nd_speed, grid, opts, &|_| {})
}

/// [`sweep`] reporting finished trajectories through `progress`.
pub fn sweep_with_progress(
    law: &TensionLaw,
    nd_speed: f64,
    grid: &IpGrid,
    opts: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Sweep {
    sweep_with_stop(law, nd_speed, grid, opts, progress, None).expect("no stop flag")
}

/// [`sweep_with_progress`] that looks at `stop` between blocks of trajectories (the lanes'
/// blocks, or each scalar IP): once it is set, the work not yet started is skipped and the
/// result is `None` (a front end reports an interrupted run). Unstopped, the sweep is bit for
/// bit [`sweep_with_progress`]'s.
pub fn sweep_with_stop(
    law: &TensionLaw,
    nd_speed: f64,
    grid: &IpGrid,
    opts: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
    stop: Option<&AtomicBool>,
) -> Option<Sweep> {
    let points = grid.points();
    let stopped = || stop.is_some_and(|s| s.load(Ordering::Relaxed));
    let (ends, trajectories): (Vec<DeployEnd>, usize) = if lanes_apply(law, opts) {
        let mut jobs = Vec::new();
        let index = lane_jobs_for(law, nd_speed, grid, opts, &mut jobs);
        let res = run_lane_jobs_with_stop(&jobs, opts, progress, stop)?;
        (index.iter().map(|&i| res[i]).collect(), jobs.len())
    } else {
        let ends: Option<Vec<DeployEnd>> = points
            .par_iter()
            .map(|&(t, p)| {
                if stopped() {
                    return None;
                }
                let ip = InitialPosition::from_deg(t, p);
                Some(deploy_scalar(law, nd_speed, ip, opts, &mut |_, _| {}).0)
            })
            .collect();
        (ends?, points.len())
    };
    let ips: Vec<IpResult> = points
        .iter()
        .zip(&ends)
        .map(|(&(t, p), &end)| IpResult {
            theta0_deg: t,
            phi0_deg: p,
            end,
        })
        .collect();
    let summary = summarize_on_grid(&ends, grid);
    Some(Sweep {
        grid: *grid,
        ips,
        summary,
        trajectories,
    })
}

/// The ends of the IPs `ips` (indices into [`IpGrid::points`], theta-major) of one mission over
/// `grid`: `result[k]` is the end of IP `ips[k]`, bit for bit the one [`sweep`] gives it (the same
/// lane job or scalar integration; a lane's result depends only on its job). Used to split a map
/// into shards and chunks ([`crate::map`]). `progress(n)` reports `n` more finished trajectories.
///
/// # Panics
/// If an index is outside the grid.
pub fn sweep_ips(
    law: &TensionLaw,
    nd_speed: f64,
    grid: &IpGrid,
    opts: &SweepOptions,
    ips: &[usize],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<DeployEnd> {
    if lanes_apply(law, opts) {
        let mut jobs = Vec::new();
        let index = ip_jobs_for(law, nd_speed, grid, opts, ips, &mut jobs);
        let res = run_lane_jobs(&jobs, opts, progress);
        index.iter().map(|&j| res[j]).collect()
    } else {
        let points = grid.points();
        ips.par_iter()
            .map(|&i| {
                let (t, p) = points[i];
                let end = deploy_scalar(
                    law,
                    nd_speed,
                    InitialPosition::from_deg(t, p),
                    opts,
                    &mut |_, _| {},
                )
                .0;
                progress(1);
                end
            })
            .collect()
    }
}

/// The numerical settings a front end gives, each optional (the CLI's numerics flags, Python's
/// options, the server's fields): [`Numerics::sweep_options`] builds the dumbbell's validated
/// [`SweepOptions`] from them; the flexible model takes `rtol`, `atol` and `integrator` and
/// refuses the others by name ([`crate::flexible::resolve_with_numerics`]).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Numerics {
    /// Equations: `cartesian` or `spherical` (the dumbbell).
    pub formulation: Option<String>,
    /// Scalar integrator: `dopri5` or `dop853` (the dumbbell).
    pub method: Option<String>,
    /// Relative tolerance.
    pub rtol: Option<f64>,
    /// Absolute tolerance.
    pub atol: Option<f64>,
    /// Initial length L(0)/Lf (the dumbbell).
    pub eps: Option<f64>,
    /// Time limit t~ (the dumbbell).
    pub time_limit: Option<f64>,
    /// The flexible model's integrator: `auto`, `implicit` or `explicit`.
    pub integrator: Option<String>,
}

impl Numerics {
    /// The dumbbell's validated sweep options (the defaults where a setting is not given).
    pub fn sweep_options(&self) -> Result<SweepOptions, crate::Error> {
        let mut o = SweepOptions::default();
        if let Some(f) = &self.formulation {
            o.set_formulation(f)?;
        }
        if let Some(m) = &self.method {
            o.set_method(m)?;
        }
        if let Some(v) = self.rtol {
            o.rtol = v;
        }
        if let Some(v) = self.atol {
            o.atol = v;
        }
        if let Some(v) = self.eps {
            o.eps = v;
        }
        if let Some(v) = self.time_limit {
            o.t_max = v;
        }
        o.validate().map_err(|e| crate::error::input(e.to_string()))?;
        Ok(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::short::ip::classify_batch;
    use tetherdyn_models::short::lanes::EVENT_FULL;
    use tetherdyn_numerics::batch::{BatchEnd, LaneOutcome};

    fn lane(end: BatchEnd, y: [f64; 6]) -> LaneOutcome<6> {
        LaneOutcome {
            t: 1.0,
            y,
            end,
            accepted: 3,
            rejected: 9,
            closest: f64::INFINITY,
        }
    }

    /// A failed integration is never an outcome of the physics: not did-not-finish (which means a
    /// healthy run reached the time limit), and never a non-finite length.
    #[test]
    fn failed_integrations_are_their_own_outcome_with_finite_lengths() {
        let y = [0.3, 0.4, 0.0, 0.1, 0.0, 0.0];
        assert_eq!(
            classify_batch(&lane(BatchEnd::EndTime, y)).outcome,
            Outcome::DidNotFinish
        );
        for end in [
            BatchEnd::MaxSteps,
            BatchEnd::StepSizeUnderflow,
            BatchEnd::NonFinite,
        ] {
            let e = classify_batch(&lane(end, y));
            assert_eq!(e.outcome, Outcome::Failed, "{end:?}");
            assert!((e.final_fraction - 0.5).abs() < 1e-15);
            let e = classify_batch(&lane(end, [f64::NAN; 6]));
            assert_eq!(e.outcome, Outcome::Failed);
            assert_eq!(e.final_fraction, 0.0);
        }
        let ends = [
            classify_batch(&lane(BatchEnd::NonFinite, [f64::NAN; 6])),
            classify_batch(&lane(BatchEnd::Event { index: EVENT_FULL }, y)),
            classify_batch(&lane(BatchEnd::EndTime, y)),
        ];
        let s = summarize(&ends);
        assert_eq!((s.failed, s.did_not_finish, s.band_counts[4]), (1, 1, 1));
        assert_eq!(
            s.band_counts.iter().sum::<usize>(),
            1,
            "failed and DNF are in no band"
        );
        assert!(s.ad.is_finite() && (s.ad - 50.0).abs() < 1e-12, "{}", s.ad);
        assert_eq!(Outcome::Failed.as_str(), "integration_failed");
    }
}
