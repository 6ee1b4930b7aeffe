//! The deployer's brake at L~' = 0 (docs/laws.md, "The brake").
//!
//! The dissertation ends a deployment when the separation velocity reaches zero: a brake that
//! locks the tether for good ([`Brake::Locking`], the default). A friction brake instead holds the
//! tether only while the tension the gravity gradient demands stays below its static friction T~s;
//! beyond that the tether slides out again ([`Brake::StickSlip`]).
//!
//! While held, the end bodies move at the fixed length L~ (a spherical pendulum in the orbital
//! frame). In the Cartesian form r~'' = F(r~, r~') - T~ r~/|r~| with F = (2y' + 3x, -2x', -z);
//! keeping |r~| = L~ fixed (r~·r~' = 0 and its derivative |r~'|^2 + r~·r~'' = 0) needs the tension
//!
//! ```text
//! T~dem = (r~·F + |r~'|^2) / L~ ,
//! ```
//! which at rest on the local vertical (x = L~) is 3 L~: a tether stopped there slides again once
//! L~ > T~s / 3.

use super::InitialPosition;
use serde::{Deserialize, Serialize};
use tetherdyn_numerics::OdeSystem;

/// What the deployer does when L~' reaches zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "brake", rename_all = "kebab-case")]
pub enum Brake {
    /// The dissertation's rule: the deployment ends at L~' = 0.
    #[default]
    Locking,
    /// A friction brake with static friction T~s: holds while T~dem <= T~s, slides when it exceeds
    /// it. `None` = the sliding friction at rest, T~0 of the law.
    StickSlip {
        /// Static friction T~s, nondimensional like the tension (T / (mbar Lf Omega^2)); `None`
        /// takes the law's tension at rest, T~0.
        nd_static_friction: Option<f64>,
    },
}

impl Brake {
    /// Name used in CLI output and JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Brake::Locking => "locking",
            Brake::StickSlip { .. } => "stick-slip",
        }
    }

    /// True for the stick-slip brake.
    pub fn is_stick_slip(&self) -> bool {
        matches!(self, Brake::StickSlip { .. })
    }

    /// The static friction T~s for a law whose tension at rest is `nd_tension_at_rest` (T~0):
    /// `None` for the locking brake.
    pub fn static_friction(&self, nd_tension_at_rest: f64) -> Option<f64> {
        match *self {
            Brake::Locking => None,
            Brake::StickSlip { nd_static_friction } => Some(nd_static_friction.unwrap_or(nd_tension_at_rest)),
        }
    }
}

/// The tension T~dem = (r~·F + |r~'|^2)/|r~| that keeps the length fixed (module docs).
#[inline(always)]
pub fn demanded_tension(y: &[f64; 6]) -> f64 {
    let (x, yy, z, vx, vy, vz) = (y[0], y[1], y[2], y[3], y[4], y[5]);
    let rf = x * (2.0 * vy + 3.0 * x) - 2.0 * yy * vx - z * z;
    let v2 = vx * vx + vy * vy + vz * vz;
    (rf + v2) / (x * x + yy * yy + z * z).sqrt()
}

/// Removes the radial velocity component (r~·r~' = 0), as at the start of a held phase.
pub fn remove_radial_velocity(y: &mut [f64; 6]) {
    let r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
    let k = (y[0] * y[3] + y[1] * y[4] + y[2] * y[5]) / r2;
    for i in 0..3 {
        y[3 + i] -= k * y[i];
    }
}

/// The held tether: both bodies at fixed length, the brake supplying T~dem (which may be
/// negative: [`demanded_tension`] is the event that tells the caller the tether went slack).
#[derive(Debug, Clone, Copy, Default)]
pub struct Held;

impl OdeSystem<6> for Held {
    #[inline(always)]
    fn rhs(&self, _t: f64, y: &[f64; 6], dy: &mut [f64; 6]) {
        let rho = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
        let k = demanded_tension(y) / rho;
        dy[0] = y[3];
        dy[1] = y[4];
        dy[2] = y[5];
        dy[3] = 2.0 * y[4] + 3.0 * y[0] - k * y[0];
        dy[4] = -2.0 * y[3] - k * y[1];
        dy[5] = -y[2] - k * y[2];
    }
}

/// A state at rest in the orbital frame at length `l` along the direction of `ip`.
pub fn at_rest(ip: InitialPosition, l: f64) -> [f64; 6] {
    let e = ip.unit_vector();
    [l * e[0], l * e[1], l * e[2], 0.0, 0.0, 0.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn demanded_tension_at_rest_on_the_local_vertical_is_3l() {
        for l in [0.1, 0.5, 1.0] {
            let y = at_rest(InitialPosition::from_deg(0.0, 0.0), l);
            assert!((demanded_tension(&y) - 3.0 * l).abs() < 1e-15);
        }
        // Along the orbit normal the gravity gradient compresses: T~dem = -L~ (slack).
        let y = at_rest(InitialPosition::from_deg(0.0, 90.0), 0.5);
        assert!((demanded_tension(&y) + 0.5).abs() < 1e-15);
    }
}
