//! Adaptive explicit Runge–Kutta integrators (Dormand–Prince 5(4), DOP853) with dense output,
//! terminal event location and run statistics, and a linearly implicit Rosenbrock-W integrator
//! for stiff systems ([`rosenbrock`]). Knows nothing of tethers.
//!
//! The state dimension is a const generic `N`, so the step loop never allocates.
//!
//! [`solve`] integrates to an end time or a terminal [`Event`]; [`Stepper`] gives step-by-step
//! access with each method's own dense output. [`problems`] holds test problems with known
//! solutions.
#![warn(missing_docs)]

pub mod crossing;
mod error;
pub mod problems;
mod solve;
mod stepper;
mod tableau;

pub use error::RangeError;
pub use solve::{solve, Event, Solution, Span};
pub use stepper::{Method, Options, Stats, Stepper, Termination};

pub mod batch;
pub mod dynamic;
pub mod rosenbrock;

/// A first-order ODE system y' = f(t, y) of fixed dimension `N`.
pub trait OdeSystem<const N: usize> {
    /// Writes f(t, y) into `dydt`.
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);
}

/// Which sign change of an event function counts as a crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// g goes from negative to non-negative.
    Rising,
    /// g goes from positive to non-positive.
    Falling,
    /// Either sign change.
    Either,
}
