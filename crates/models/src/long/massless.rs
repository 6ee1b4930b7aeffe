//! The massless long-tether model (dissertation §4.4, eqs. 4.17 and 4.29; docs/model.md §4.2).
//!
//! Two end bodies, A (upper) and B (lower), of masses ma = mbar_a m and mb = mbar_b m joined by a
//! straight massless tether of prescribed length L(t); m~ = mbar_a - mbar_b in (-1, 1), so
//! mbar_a = (1 + m~)/2, mbar_b = (1 - m~)/2, and A, B sit at La = mbar_b L, Lb = mbar_a L from C
//! (eqs. 4.25–4.28). With exact point-mass gravity (docs/model.md §4.1)
//!
//! ```text
//! ka = -mu / (R^2 + La^2 + 2 R La cos theta)^(3/2),  kb = -mu / (R^2 + Lb^2 - 2 R Lb cos theta)^(3/2)
//! K1 = ka + kb,  K2 = ka - kb
//! ```
//!
//! the equations of motion are (4.29a–c), with the thruster terms of (4.17) for forces fa on A
//! along +e and fb on B along -e (e the unit vector from B to A; f2 = fa - fb):
//!
//! ```text
//! R''     = (1 - m~^2)/4 · L K2 cos theta + R (K1 + m~ K2)/2 + nu'^2 R + f2 cos theta / m
//! nu''    = (1 - m~^2)/(4R) · L K2 sin theta - 2 (R'/R) nu' + f2 sin theta / (m R)
//! theta'' = -R K2 sin theta / L - 2 (L'/L)(theta' + nu') - nu''
//! ```
//!
//! The tether length equation (4.17d) gives the tension T the prescribed L(t) demands
//! (mbar = ma mb / m the effective mass, a Newton balance along the tether of A minus B):
//!
//! ```text
//! L'' = (ka La + kb Lb) + R K2 cos theta - T/mbar + fa/ma + fb/mb + (theta' + nu')^2 L
//! ```
//!
//! so T = mbar [(ka La + kb Lb) + R K2 cos theta + fa/ma + fb/mb + (theta' + nu')^2 L - L''],
//! uniform along the massless tether ([`Massless::tension`]). A massless tether cannot carry a
//! compression: T < 0 means the prescribed law would need the tether to push (slack); the
//! equations of motion above do not contain T, so the run goes on and only reports it.
//!
//! Without thrusters H = m R^2 nu' + m mbar_a mbar_b L^2 (theta' + nu') is conserved for any L(t);
//! at fixed L so is the energy
//! E = m (R'^2 + R^2 nu'^2)/2 + m mbar_a mbar_b L^2 (theta' + nu')^2 / 2 - mu (ma/ra + mb/rb).

use super::law::{ConstantRate, DeploymentLaw};
use super::{check_range, gravity_factor, idx, radius_of, split_segments, LongError, LongTether, Segment};
use super::{Snapshot, Tensions, N};
use tetherdyn_numerics::OdeSystem;

/// Parameters of the massless model (consistent units of the caller's choice).
#[derive(Debug, Clone, PartialEq)]
pub struct Massless<D: DeploymentLaw = ConstantRate> {
    /// Gravitational parameter GM of the central body.
    pub mu: f64,
    /// Total mass m = ma + mb.
    pub mass: f64,
    /// Mass ratio m~ = (ma - mb)/m in (-1, 1).
    pub mass_ratio: f64,
    /// Prescribed length L(t).
    pub law: D,
    /// Thruster force on A along +e (away from B).
    pub thrust_a: f64,
    /// Thruster force on B along -e (away from A).
    pub thrust_b: f64,
}

impl<D: DeploymentLaw> Massless<D> {
    /// Validated constructor without thrusters.
    pub fn new(mu: f64, mass: f64, mass_ratio: f64, law: D) -> Result<Self, LongError> {
        let m = Massless {
            mu,
            mass,
            mass_ratio,
            law,
            thrust_a: 0.0,
            thrust_b: 0.0,
        };
        m.validate()?;
        Ok(m)
    }

    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<(), LongError> {
        check_range("mu", self.mu, self.mu > 0.0, "must be > 0")?;
        check_range("mass", self.mass, self.mass > 0.0, "must be > 0")?;
        check_range(
            "mass_ratio",
            self.mass_ratio,
            self.mass_ratio > -1.0 && self.mass_ratio < 1.0,
            "must lie in (-1, 1)",
        )?;
        let (l0, _, _) = self.law.at(0.0);
        check_range("initial_length", l0, l0 > 0.0, "must be > 0")?;
        check_range("thrust_a", self.thrust_a, true, "must be finite")?;
        check_range("thrust_b", self.thrust_b, true, "must be finite")
    }

    /// mbar_a = (1 + m~)/2.
    pub fn mbar_a(&self) -> f64 {
        0.5 * (1.0 + self.mass_ratio)
    }

    /// mbar_b = (1 - m~)/2.
    pub fn mbar_b(&self) -> f64 {
        0.5 * (1.0 - self.mass_ratio)
    }

    /// Right-hand side of eq. 4.29 (with 4.17's thruster terms) for given L, L'.
    #[inline]
    pub fn accelerations(&self, l: f64, dl: f64, y: &[f64; N]) -> [f64; 3] {
        let (r, th, dr, dnu, dth) = (y[idx::R], y[idx::THETA], y[idx::DR], y[idx::DNU], y[idx::DTHETA]);
        let mt = self.mass_ratio;
        let (s, c) = th.sin_cos();
        let la = self.mbar_b() * l;
        let lb = self.mbar_a() * l;
        let ka = gravity_factor(self.mu, r, la, c);
        let kb = gravity_factor(self.mu, r, -lb, c);
        let (k1, k2) = (ka + kb, ka - kb);
        let f2 = (self.thrust_a - self.thrust_b) / self.mass;
        let q = 0.25 * (1.0 - mt * mt);
        let ddr = q * l * k2 * c + r * 0.5 * (k1 + mt * k2) + dnu * dnu * r + f2 * c;
        let ddnu = q / r * l * k2 * s - 2.0 * dr / r * dnu + f2 * s / r;
        let ddth = -r * k2 * s / l - 2.0 * dl / l * (dth + dnu) - ddnu;
        [ddr, ddnu, ddth]
    }

    /// The tension demanded by the prescribed length L and its acceleration L'' in state `y`:
    /// eq. 4.17d solved for T (module docs; docs/long.md, "Tension and feasibility"). L' does not
    /// enter.
    #[inline]
    pub fn tension(&self, l: f64, ddl: f64, y: &[f64; N]) -> f64 {
        let (r, th, dnu, dth) = (y[idx::R], y[idx::THETA], y[idx::DNU], y[idx::DTHETA]);
        let c = th.cos();
        let (la, lb) = (self.mbar_b() * l, self.mbar_a() * l);
        let ka = gravity_factor(self.mu, r, la, c);
        let kb = gravity_factor(self.mu, r, -lb, c);
        let (ma, mb) = (self.mbar_a() * self.mass, self.mbar_b() * self.mass);
        let mbar = ma * mb / self.mass;
        let w = dth + dnu;
        mbar * (ka * la + kb * lb + r * (ka - kb) * c + self.thrust_a / ma + self.thrust_b / mb + w * w * l
            - ddl)
    }
}

/// The smooth system of one segment of a [`Massless`] run.
#[derive(Debug, Clone, Copy)]
pub struct MasslessSegment<'a, D: DeploymentLaw> {
    model: &'a Massless<D>,
    piece: usize,
}

impl<D: DeploymentLaw> OdeSystem<N> for MasslessSegment<'_, D> {
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        let (l, dl, _) = self.model.law.eval(self.piece, t);
        let [ddr, ddnu, ddth] = self.model.accelerations(l, dl, y);
        dydt[idx::R] = y[idx::DR];
        dydt[idx::NU] = y[idx::DNU];
        dydt[idx::THETA] = y[idx::DTHETA];
        dydt[idx::DR] = ddr;
        dydt[idx::DNU] = ddnu;
        dydt[idx::DTHETA] = ddth;
    }
}

impl<D: DeploymentLaw> LongTether for Massless<D> {
    type System<'a>
        = MasslessSegment<'a, D>
    where
        D: 'a;

    fn mu(&self) -> f64 {
        self.mu
    }

    fn total_mass(&self) -> f64 {
        self.mass
    }

    fn law(&self) -> &dyn DeploymentLaw {
        &self.law
    }

    fn segments(&self, t_end: f64) -> Vec<Segment> {
        split_segments(&self.law, t_end, &[], 0)
    }

    fn system<'a>(&'a self, seg: &Segment) -> MasslessSegment<'a, D> {
        MasslessSegment {
            model: self,
            piece: seg.piece,
        }
    }

    fn end_offsets(&self, seg: &Segment, t: f64) -> [f64; 4] {
        let (l, dl, _) = self.law.eval(seg.piece, t);
        let (a, b) = (self.mbar_a(), self.mbar_b());
        [b * l, -a * l, b * dl, -a * dl]
    }

    fn tensions(&self, seg: &Segment, t: f64, y: &[f64; N]) -> Tensions {
        let (l, _, ddl) = self.law.eval(seg.piece, t);
        Tensions::uniform(self.tension(l, ddl, y))
    }

    fn snapshot(&self, seg: &Segment, t: f64, y: &[f64; N]) -> Snapshot {
        let (l, dl, _) = self.law.eval(seg.piece, t);
        let (r, th, dr, dnu, dth) = (y[idx::R], y[idx::THETA], y[idx::DR], y[idx::DNU], y[idx::DTHETA]);
        let c = th.cos();
        let (ma, mb) = (self.mbar_a() * self.mass, self.mbar_b() * self.mass);
        let la = self.mbar_b() * l;
        let lb = self.mbar_a() * l;
        let (ra, rb) = (radius_of(r, la, c), radius_of(r, -lb, c));
        let inertia = self.mass * self.mbar_a() * self.mbar_b() * l * l;
        let w = dth + dnu;
        let kinetic = 0.5 * self.mass * (dr * dr + r * r * dnu * dnu)
            + 0.5 * self.mass * self.mbar_a() * self.mbar_b() * dl * dl
            + 0.5 * inertia * w * w;
        Snapshot {
            length: l,
            length_rate: dl,
            offset_a: la,
            offset_b: -lb,
            radius_a: ra,
            radius_b: rb,
            mass_a: ma,
            mass_b: mb,
            beads: 0,
            angular_momentum: self.mass * r * r * dnu + inertia * w,
            energy: kinetic - self.mu * (ma / ra + mb / rb),
        }
    }
}
