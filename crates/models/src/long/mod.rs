//! Long tethers (chapter 4 of the dissertation; `docs/model.md` §4): planar motion of a tether of
//! prescribed length L(t) about a central body with exact point-mass gravity, the orbit of the
//! centre of mass C free to change.
//!
//! Two models share the state `y = [R, nu, theta, R', nu', theta']` (N = 6; [`idx`]):
//! R the distance from the body's centre E to C, nu the polar angle of C (the true anomaly when
//! measured from perigee), theta the tether's angle from the local vertical (end body A is the
//! upper one when theta = 0, B the lower one), primes d/dt.
//!
//! * [`massless::Massless`]: all mass in the end bodies (eqs. 4.17, 4.29; docs/model.md §4.2);
//! * [`bead::Bead`]: the tether's mass lumped into beads (eq. 4.30; docs/model.md §4.3).
//!
//! Both are unit-agnostic: any consistent set of units works (GM as `mu`). The analysis layer
//! runs them in nondimensional units (length: initial orbit radius, time: 1/mean motion,
//! mass: total mass), where every state component is of order one.
//!
//! Both models are piecewise smooth in time (the deployment law's breakpoints, and for the bead
//! model the stage changes); [`LongTether::segments`] lists the pieces and
//! [`LongTether::system`] gives the smooth ODE system of one piece, so an integrator runs each
//! piece exactly to its end and restarts with the (continuous) state.

pub mod bead;
pub mod law;
pub mod massless;

pub use bead::{Bead, BeadParams, LengthMotion};
pub use law::{ConstantRate, DeploymentLaw};
pub use massless::Massless;

use tetherdyn_numerics::OdeSystem;

/// State dimension of both long-tether models.
pub const N: usize = 6;

/// Indices into the state vector.
pub mod idx {
    /// R: distance from the body's centre to the centre of mass C.
    pub const R: usize = 0;
    /// nu: polar angle (true anomaly) of C.
    pub const NU: usize = 1;
    /// theta: tether angle from the local vertical.
    pub const THETA: usize = 2;
    /// R'.
    pub const DR: usize = 3;
    /// nu'.
    pub const DNU: usize = 4;
    /// theta'.
    pub const DTHETA: usize = 5;
}

/// Invalid model parameters; each message names the field and the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LongError {
    /// A parameter is out of its range.
    #[error("{field}: {allowed} (got {value})")]
    Range {
        /// The parameter.
        field: &'static str,
        /// What is allowed.
        allowed: &'static str,
        /// What was given.
        value: f64,
    },
    /// An end body would run out of tether mass before the final length is reached.
    #[error(
        "linear_density: end body {body} would run out of tether mass ({needed:.6e} needed, \
         {available:.6e} available); lower the linear density or the final length"
    )]
    EndMassExhausted {
        /// 'A' (upper) or 'B' (lower).
        body: char,
        /// Tether mass the body must pay out.
        needed: f64,
        /// Mass the body has at the start.
        available: f64,
    },
}

pub(crate) fn check_range(
    field: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), LongError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(LongError::Range {
            field,
            allowed,
            value,
        })
    }
}

/// One smooth piece of a run: [t0, t1] on law piece `piece` and bead stage `stage`
/// (stage numbers count from 1; the massless model has stage 0 throughout).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t1: f64,
    /// The deployment law's piece.
    pub piece: usize,
    /// The bead stage (0 for the massless model).
    pub stage: usize,
}

/// Derived quantities of a state (model units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    /// Deployed length L.
    pub length: f64,
    /// L'.
    pub length_rate: f64,
    /// Signed distance of end body A from C along the tether direction e (> 0).
    pub offset_a: f64,
    /// Signed distance of end body B from C along e (< 0).
    pub offset_b: f64,
    /// Distance of A from the body's centre.
    pub radius_a: f64,
    /// Distance of B from the body's centre.
    pub radius_b: f64,
    /// Mass of end body A (including its tether still on the spool).
    pub mass_a: f64,
    /// Mass of end body B.
    pub mass_b: f64,
    /// Number of beads deployed (0 for the massless model).
    pub beads: usize,
    /// Total orbital angular momentum about the body's centre, m R^2 nu' + I (theta' + nu').
    pub angular_momentum: f64,
    /// Total mechanical energy (kinetic + gravitational); conserved when L is fixed.
    pub energy: f64,
}

/// The tension the prescribed deployment demands of the tether at one instant (model units).
///
/// L(t) is prescribed, so the tension is not a state: it is whatever force along the tether keeps
/// the end bodies (and beads) on the prescribed length — eq. 4.17d solved for T in the massless
/// model, the along-tether force balance of every body in the bead model (docs/long.md,
/// "Tension and feasibility"). A negative value is a compression the tether cannot carry (slack):
/// the models do not represent slack, they only report it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tensions {
    /// Tension where the tether leaves end body A (the upper one; the deployer's end).
    pub at_a: f64,
    /// Tension where the tether leaves end body B (the lower one).
    pub at_b: f64,
    /// Largest tension along the tether (massless: the uniform tension).
    pub max: f64,
    /// Smallest tension along the tether (< 0: slack demanded somewhere).
    pub min: f64,
}

impl Tensions {
    /// A uniform tension (massless tether).
    pub fn uniform(t: f64) -> Self {
        Tensions {
            at_a: t,
            at_b: t,
            max: t,
            min: t,
        }
    }
}

/// A long-tether model: piecewise-smooth ODE systems plus the derived quantities.
pub trait LongTether: Sync {
    /// The smooth system of one segment.
    type System<'a>: OdeSystem<N> + Sync
    where
        Self: 'a;
    /// Gravitational parameter GM.
    fn mu(&self) -> f64;
    /// Total mass m (end bodies and tether).
    fn total_mass(&self) -> f64;
    /// The deployment law.
    fn law(&self) -> &dyn DeploymentLaw;
    /// The smooth pieces of [0, t_end], in order, covering it.
    fn segments(&self, t_end: f64) -> Vec<Segment>;
    /// The ODE system of `seg`.
    fn system<'a>(&'a self, seg: &Segment) -> Self::System<'a>;
    /// Derived quantities at (t, y) on `seg`.
    fn snapshot(&self, seg: &Segment, t: f64, y: &[f64; N]) -> Snapshot;
    /// Signed offsets of A and B from C along e and their rates, `[s_a, s_b, s_a', s_b']`, at `t`
    /// on `seg` (cheap: no loop over beads).
    fn end_offsets(&self, seg: &Segment, t: f64) -> [f64; 4];
    /// The tension the deployment demands at (t, y) on `seg` (see [`Tensions`]).
    fn tensions(&self, seg: &Segment, t: f64, y: &[f64; N]) -> Tensions;
}

/// Splits [0, t_end] at the law's breakpoints and at `stage_changes` (ascending times; stage
/// `first_stage + k + 1` starts at `stage_changes[k]`).
pub(crate) fn split_segments(
    law: &dyn DeploymentLaw,
    t_end: f64,
    stage_changes: &[f64],
    first_stage: usize,
) -> Vec<Segment> {
    let breaks = law.breakpoints();
    let mut cuts: Vec<f64> = breaks
        .iter()
        .chain(stage_changes.iter())
        .copied()
        .filter(|&t| t > 0.0 && t < t_end)
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut out = Vec::with_capacity(cuts.len() + 1);
    let mut t0 = 0.0;
    for t1 in cuts.into_iter().chain(std::iter::once(t_end.max(0.0))) {
        out.push(Segment {
            t0,
            t1,
            piece: breaks.iter().take_while(|&&b| b <= t0).count(),
            stage: first_stage + stage_changes.iter().take_while(|&&b| b <= t0).count(),
        });
        t0 = t1;
    }
    out
}

/// Gravity factor k = -mu / |r|^3 of a body at signed distance `s` from C along
/// e = (cos theta, sin theta), with C at distance `r` on the local vertical (docs/model.md §4.1).
#[inline]
pub(crate) fn gravity_factor(mu: f64, r: f64, s: f64, cos_theta: f64) -> f64 {
    let d2 = r * r + s * s + 2.0 * r * s * cos_theta;
    -mu / (d2 * d2.sqrt())
}

/// Distance from the body's centre of a point at signed distance `s` along the tether.
#[inline]
pub(crate) fn radius_of(r: f64, s: f64, cos_theta: f64) -> f64 {
    (r * r + s * s + 2.0 * r * s * cos_theta).max(0.0).sqrt()
}
