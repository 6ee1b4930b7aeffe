//! A tight reference for one short-tether deployment, independent of the SIMD lanes: DOP853 at
//! rtol 1e-12, atol 1e-14 with a small maximum step on the Cartesian form, with the same
//! outcome rules. It also measures how close the trajectory comes to a **graze** of L~' = 0: the
//! smallest |L~'| at a local minimum of L~' before the end, and for a stopped deployment the depth
//! of the dip of L~' below zero just after the stop. When either is within [`GRAZE_TOLERANCE`] of
//! zero, no finite tolerance can settle the outcome (the dip either reaches zero or it does not),
//! and comparisons of outcomes exclude such IPs and count them.

use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::{InitialPosition, TensionLaw};
use tetherdyn_numerics::{solve, Direction, Event, Method, OdeSystem, Options, Span, Termination};

use crate::short::sweep::{DeployEnd, Outcome};

/// |L~'| below which a local minimum of L~' counts as a graze (see the module docs).
pub use crate::short::sweep::GRAZE_TOLERANCE;

/// Settings of the reference integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceOptions {
    /// Relative tolerance of DOP853.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step, nondimensional time.
    pub h_max: f64,
    /// Initial length L~(0).
    pub eps: f64,
    /// Time limit, nondimensional.
    pub t_max: f64,
}

impl Default for ReferenceOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-12,
            atol: 1e-14,
            h_max: 0.02,
            eps: 1e-6,
            t_max: 100.0,
        }
    }
}

/// The reference end of one deployment with its graze measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceEnd {
    /// Outcome, final length and time, as the sweeps report them.
    pub end: DeployEnd,
    /// Smallest |L~'| at a local minimum of L~' before the end (infinite when none), and, for a
    /// stopped deployment, at the first local minimum of L~' after the stop.
    pub closest_graze: f64,
}

impl ReferenceEnd {
    /// Whether the outcome cannot be settled by any finite tolerance (see the module docs).
    pub fn is_grazing(&self) -> bool {
        self.closest_graze < GRAZE_TOLERANCE
    }
}

/// L~'' along the Cartesian flow: d/dt (r·v / |r|) = (|v|^2 + r·a − L~'^2) / L~.
fn length_accel(sys: &Cartesian, y: &[f64; 6]) -> f64 {
    let mut d = [0.0; 6];
    sys.rhs(0.0, y, &mut d);
    let l = Cartesian::length(y);
    let ld = Cartesian::length_rate(y);
    let v2 = y[3] * y[3] + y[4] * y[4] + y[5] * y[5];
    (v2 + y[0] * d[3] + y[1] * d[4] + y[2] * d[5] - ld * ld) / l
}

/// Integrates one friction-law deployment (constant or quadratic) to the reference tolerances.
pub fn deploy_reference(
    law: &TensionLaw,
    nd_speed: f64,
    ip: InitialPosition,
    o: &ReferenceOptions,
) -> ReferenceEnd {
    let sys = Cartesian { law: *law };
    let opts = Options {
        rtol: o.rtol,
        atol: o.atol,
        h_max: o.h_max,
        max_steps: 50_000_000,
        ..Options::default()
    };
    // L~'' rising through 0 = a local minimum of L~' (non-terminal).
    let accel = |_t: f64, y: &[f64; 6]| length_accel(&sys, y);
    let [stop, full] = crate::short::sweep::cartesian_end_events();
    let events = [
        stop,
        full,
        Event {
            g: &accel,
            direction: Direction::Rising,
            terminal: false,
        },
    ];
    let y0 = Cartesian::initial_state(ip, o.eps, nd_speed);
    let sol = solve(
        Method::Dop853,
        &sys,
        &Span::new(0.0, y0, o.t_max),
        &opts,
        &events,
        &mut |_, _| {},
    );
    let mut closest = f64::INFINITY;
    for (i, _t, y) in &sol.events {
        if *i == 2 {
            closest = closest.min(Cartesian::length_rate(y).abs());
        }
    }
    let outcome = match sol.termination {
        Termination::Event { index: 0 } => Outcome::Stopped,
        Termination::Event { index: 1 } => Outcome::Full,
        Termination::EndTime => Outcome::DidNotFinish,
        _ => Outcome::Failed,
    };
    if outcome == Outcome::Stopped {
        // Continue through the stop (mathematically, not physically) to the first minimum of L~'
        // after it: a shallow dip below zero is a graze from the other side.
        let after = [Event {
            g: &accel,
            direction: Direction::Rising,
            terminal: true,
        }];
        let horizon = (sol.t + 2.0).min(o.t_max.max(sol.t + 1e-9));
        let s2 = solve(
            Method::Dop853,
            &sys,
            &Span::new(sol.t, sol.y, horizon),
            &opts,
            &after,
            &mut |_, _| {},
        );
        if matches!(s2.termination, Termination::Event { .. }) && Cartesian::length(&s2.y) > 0.0 {
            closest = closest.min(Cartesian::length_rate(&s2.y).abs());
        }
    }
    let length = Cartesian::length(&sol.y);
    ReferenceEnd {
        end: DeployEnd {
            outcome,
            final_fraction: if outcome == Outcome::Full { 1.0 } else { length },
            stop_time: sol.t,
            steps: sol.stats.accepted as u32,
            rejected: sol.stats.rejected as u32,
            closest_rate: closest,
        },
        closest_graze: closest,
    }
}
