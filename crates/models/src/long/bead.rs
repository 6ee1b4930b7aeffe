//! The massive long-tether model: the bead model (dissertation §4.5, eq. 4.30; docs/model.md §4.3,
//! which completes the derivation where the dissertation's text is cut off).
//!
//! The tether (linear density lambda) is lumped into beads of mass mu_b = lambda d, d the bead
//! spacing. Stage s carries n = 2s - 1 beads. Deployment starts with a short tether holding one
//! bead at its middle (stage 1; a longer initial tether starts at the stage its length implies,
//! s0 = floor(L0 / 2d) + 1). At the start of each later stage one bead leaves each end body, which
//! loses mu_b. Adjacent beads stay d apart and only the two end segments grow:
//!
//! ```text
//! L = (n - 1) d + 2 x,  x in [0, d)          (stage s spans 2(s-1)d <= L < 2sd)
//! ```
//!
//! Measured from B along the tether the bodies sit at u = 0 (B), x + k d (bead k = 0..n-1), L (A),
//! with rates 0, L'/2 (every bead), L'. C sits at u_C = sum(m_j u_j)/m, so body j is at
//! r_j/C = s_j e with s_j = u_j - u_C, e = (cos theta, sin theta) in the orbital frame (x^ radial).
//! Each body feels only gravity (internal tether forces cancel in the sums):
//!
//! ```text
//! k_j  = -mu / (R^2 + s_j^2 + 2 R s_j cos theta)^(3/2)
//! F    = sum_j m_j k_j (R x^ + s_j e)                       (4.30)
//! R''  = F_x / m + R nu'^2,    nu'' = (F_y / m - 2 R' nu') / R
//! I    = sum_j m_j s_j^2,       I' = 2 sum_j m_j s_j s_j'
//! tau  = -R sin theta · sum_j m_j k_j s_j                    (gravity torque about C)
//! theta'' = tau / I - (I'/I)(theta' + nu') - nu''           (d/dt [I (theta' + nu')] = tau)
//! ```
//!
//! Thrusters fa (on A along +e) and fb (on B along -e) add (fa - fb) e to F, as in 4.17. With all
//! bead masses zero these reduce to eq. 4.29 (I = m mbar_a mbar_b L^2, I'/I = 2L'/L).
//!
//! At a stage change x reaches d and the two new beads appear exactly at the end bodies' positions
//! (u = 0 and u = L), so the mass distribution, C, I and the state (R, nu, theta and their rates)
//! are continuous; only the new beads' along-tether speeds jump (from 0 and L' to L'/2), which
//! leaves u_C' unchanged and carries no angular momentum about C. The total angular momentum
//! H = m R^2 nu' + I (theta' + nu') is therefore conserved through the stage changes (no thrusters);
//! the energy is conserved at fixed length. A run integrates exactly to each stage change (its time
//! is known from the prescribed L(t)) and restarts.
//!
//! Segment tensions ([`LongTether::tensions`]). The length is prescribed, so every body's motion
//! along the tether is known: body j at r_j = R x^ + s_j e has the along-tether acceleration
//! a_j · e = a_C · e + s_j'' - s_j (theta' + nu')^2, with a_C = F/m and s_j'' = u_j'' - u_C''
//! (u'' = 0, L''/2, L'' for B, the beads, A). Its gravity along e is k_j (R cos theta + s_j).
//! With q_j = (a_j - g_j) · e the balance of each body along the tether gives the segment
//! tensions from B upwards,
//!
//! ```text
//! T_{B,1} = fb + m_B q_B,   T_{k,k+1} = T_{k-1,k} + m_k q_k,   (last segment) = fa - m_A q_A
//! ```
//!
//! the last equality holding because the sum of all m_j q_j is the along-tether part of the
//! total force balance. With zero bead mass this is eq. 4.17d. Negative values are slack, which
//! the straight-tether model cannot represent; runs only report it (docs/long.md, "Tension and
//! feasibility").
//!
//! The right-hand side computes the bead positions on the fly from the stage parameters and
//! allocates nothing, whatever the number of beads.

use super::law::{ConstantRate, DeploymentLaw};
use super::{check_range, gravity_factor, idx, radius_of, split_segments, LongError, LongTether, Segment};
use super::{Snapshot, Tensions, N};
use tetherdyn_numerics::OdeSystem;

/// Most beads a model may use (memory and run time guard).
pub const MAX_BEADS: usize = 2_000_001;

/// Parameters of the bead model (consistent units of the caller's choice).
#[derive(Debug, Clone, PartialEq)]
pub struct Bead<D: DeploymentLaw = ConstantRate> {
    mu: f64,
    mass: f64,
    mass_ratio: f64,
    linear_density: f64,
    spacing: f64,
    law: D,
    thrust_a: f64,
    thrust_b: f64,
    first_stage: usize,
    stage_changes: Vec<f64>,
    mass_a0: f64,
    mass_b0: f64,
}

/// The mass distribution of one stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// Stage number s (from 1).
    pub index: usize,
    /// Beads deployed, n = 2s - 1.
    pub beads: usize,
    /// Mass of A (with its spooled tether).
    pub mass_a: f64,
    /// Mass of B.
    pub mass_b: f64,
}

/// The physical parameters of a bead model (consistent units of the caller's choice):
/// [`Bead::new`] validates them with a deployment law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeadParams {
    /// Gravitational parameter GM.
    pub mu: f64,
    /// Total mass m (end bodies and all tether, constant).
    pub mass: f64,
    /// Mass ratio m~ = (ma - mb)/m of what is not deployed at t = 0, in (-1, 1).
    pub mass_ratio: f64,
    /// Linear density of the tether (>= 0; 0: massless beads).
    pub linear_density: f64,
    /// Bead spacing d (> 0).
    pub spacing: f64,
    /// Thruster force on A along the tether, away from B.
    pub thrust_a: f64,
    /// Thruster force on B along the tether, away from A.
    pub thrust_b: f64,
}

impl BeadParams {
    /// The parameters without thrusters.
    pub fn new(mu: f64, mass: f64, mass_ratio: f64, linear_density: f64, spacing: f64) -> Self {
        BeadParams {
            mu,
            mass,
            mass_ratio,
            linear_density,
            spacing,
            thrust_a: 0.0,
            thrust_b: 0.0,
        }
    }
}

/// The deployed length L, its rate L' and its acceleration L'' at one instant (a deployment
/// law's value, [`DeploymentLaw::at`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthMotion {
    /// L.
    pub l: f64,
    /// L'.
    pub dl: f64,
    /// L''.
    pub ddl: f64,
}

impl<D: DeploymentLaw> Bead<D> {
    /// Builds and validates a bead model.
    ///
    /// `mass` is the total mass (end bodies and all tether, constant). The mass ratio m~ splits
    /// what is not yet deployed at t = 0 between A and B: ma(0) = mbar_a (m - n0 mu_b),
    /// mb(0) = mbar_b (m - n0 mu_b), n0 the initial number of beads. Errors if an end body would
    /// run out of tether mass before the law's final length.
    pub fn new(p: BeadParams, law: D) -> Result<Self, LongError> {
        let BeadParams {
            mu,
            mass,
            mass_ratio,
            linear_density,
            spacing,
            thrust_a,
            thrust_b,
        } = p;
        check_range("mu", mu, mu > 0.0, "must be > 0")?;
        check_range("mass", mass, mass > 0.0, "must be > 0")?;
        check_range(
            "mass_ratio",
            mass_ratio,
            mass_ratio > -1.0 && mass_ratio < 1.0,
            "must lie in (-1, 1)",
        )?;
        check_range(
            "linear_density",
            linear_density,
            linear_density >= 0.0,
            "must be >= 0",
        )?;
        check_range("bead_spacing", spacing, spacing > 0.0, "must be > 0")?;
        check_range("thrust_a", thrust_a, true, "must be finite")?;
        check_range("thrust_b", thrust_b, true, "must be finite")?;
        let (l0, _, _) = law.at(0.0);
        check_range("initial_length", l0, l0 > 0.0, "must be > 0")?;
        let lf = law.final_length().ok_or(LongError::Range {
            field: "final_length",
            allowed: "the deployment law must stop at a final length",
            value: f64::INFINITY,
        })?;
        let first_stage = (l0 / (2.0 * spacing)).floor() as usize + 1;
        // Stage s + 1 starts when L reaches 2 s d strictly before the final length (a length
        // within rounding of Lf opens no new stage).
        let x_last = (lf - 1e-9 * spacing) / (2.0 * spacing);
        if x_last.is_nan() || x_last >= MAX_BEADS as f64 {
            return Err(LongError::Range {
                field: "bead_spacing",
                allowed: "too small for the final length (more than 2 000 001 beads)",
                value: spacing,
            });
        }
        let last_stage = (x_last.ceil().max(0.0) as usize).max(first_stage);
        check_range(
            "bead_spacing",
            spacing,
            2 * last_stage - 1 <= MAX_BEADS,
            "too small for the final length (more than 2 000 001 beads)",
        )?;
        let bead_mass = linear_density * spacing;
        let n0 = 2 * first_stage - 1;
        let free = mass - n0 as f64 * bead_mass;
        check_range(
            "linear_density",
            linear_density,
            free > 0.0,
            "too large: the initial beads outweigh the total mass",
        )?;
        let mass_a0 = 0.5 * (1.0 + mass_ratio) * free;
        let mass_b0 = 0.5 * (1.0 - mass_ratio) * free;
        let paid = (last_stage - first_stage) as f64 * bead_mass;
        for (body, avail) in [('A', mass_a0), ('B', mass_b0)] {
            if paid >= avail {
                return Err(LongError::EndMassExhausted {
                    body,
                    needed: paid,
                    available: avail,
                });
            }
        }
        let stage_changes = (first_stage..last_stage)
            .filter_map(|s| law.time_at_length(2.0 * s as f64 * spacing))
            .collect::<Vec<_>>();
        Ok(Bead {
            mu,
            mass,
            mass_ratio,
            linear_density,
            spacing,
            law,
            thrust_a,
            thrust_b,
            first_stage,
            stage_changes,
            mass_a0,
            mass_b0,
        })
    }

    /// Mass ratio m~.
    pub fn mass_ratio(&self) -> f64 {
        self.mass_ratio
    }

    /// Linear density lambda.
    pub fn linear_density(&self) -> f64 {
        self.linear_density
    }

    /// Bead spacing d.
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Bead mass mu_b = lambda d.
    pub fn bead_mass(&self) -> f64 {
        self.linear_density * self.spacing
    }

    /// Times of the stage changes (ascending).
    pub fn stage_changes(&self) -> &[f64] {
        &self.stage_changes
    }

    /// The stage in force on [0, t_end] last, i.e. the number of beads at full length.
    pub fn final_stage(&self) -> Stage {
        self.stage(self.first_stage + self.stage_changes.len())
    }

    /// Mass distribution of stage `s` (s >= the initial stage).
    pub fn stage(&self, s: usize) -> Stage {
        let paid = s.saturating_sub(self.first_stage) as f64 * self.bead_mass();
        Stage {
            index: s,
            beads: 2 * s - 1,
            mass_a: self.mass_a0 - paid,
            mass_b: self.mass_b0 - paid,
        }
    }

    /// u_C: distance of C from B along the tether, sum(m_j u_j)/m.
    #[inline]
    fn centre_offset(&self, st: &Stage, l: f64) -> f64 {
        let (d, nf) = (self.spacing, st.beads as f64);
        let x = 0.5 * (l - (nf - 1.0) * d);
        (st.mass_a * l + self.bead_mass() * (nf * x + d * 0.5 * nf * (nf - 1.0))) / self.mass
    }

    /// Calls `f(m_j, s_j, s_j')` for every body of stage `st` at length `l`, rate `dl`
    /// (B, the beads from B to A, then A); allocation-free.
    #[inline(always)]
    fn for_each_body(&self, st: &Stage, l: f64, dl: f64, mut f: impl FnMut(f64, f64, f64)) {
        let d = self.spacing;
        let mb = self.bead_mass();
        let n = st.beads;
        let nf = n as f64;
        let x = 0.5 * (l - (nf - 1.0) * d);
        let uc = self.centre_offset(st, l);
        let duc = (st.mass_a * dl + mb * nf * 0.5 * dl) / self.mass;
        f(st.mass_b, -uc, -duc);
        if mb > 0.0 {
            let ds = 0.5 * dl - duc;
            let s0 = x - uc;
            for k in 0..n {
                f(mb, s0 + k as f64 * d, ds);
            }
        }
        f(st.mass_a, l - uc, dl - duc);
    }

    /// Accelerations [R'', nu'', theta''] of stage `st` at length `l`, rate `dl`.
    #[inline]
    pub fn accelerations(&self, st: &Stage, l: f64, dl: f64, y: &[f64; N]) -> [f64; 3] {
        let (r, th, dr, dnu, dth) = (y[idx::R], y[idx::THETA], y[idx::DR], y[idx::DNU], y[idx::DTHETA]);
        let (sn, c) = th.sin_cos();
        let (mut smk, mut smks, mut inertia, mut dinertia) = (0.0, 0.0, 0.0, 0.0);
        let mu = self.mu;
        self.for_each_body(st, l, dl, |m, s, ds| {
            let k = gravity_factor(mu, r, s, c);
            smk += m * k;
            smks += m * k * s;
            inertia += m * s * s;
            dinertia += 2.0 * m * s * ds;
        });
        let f2 = self.thrust_a - self.thrust_b;
        let fx = smk * r + smks * c + f2 * c;
        let fy = smks * sn + f2 * sn;
        let ddr = fx / self.mass + r * dnu * dnu;
        let ddnu = (fy / self.mass - 2.0 * dr * dnu) / r;
        let tau = -r * sn * smks;
        let ddth = tau / inertia - dinertia / inertia * (dth + dnu) - ddnu;
        [ddr, ddnu, ddth]
    }

    /// Tensions of every tether segment of stage `st` at length `m.l`, rate `m.dl`, acceleration
    /// `m.ddl` in state `y`, calling `f(k, T)` for segment k = 0 (B to the first bead) up to the
    /// last (the last bead to A; one segment B to A when the beads are massless). Returns
    /// A's own balance fa - m_A q_A, which equals the last segment's tension (module docs).
    pub fn segment_tensions(
        &self,
        st: &Stage,
        m: LengthMotion,
        y: &[f64; N],
        mut f: impl FnMut(usize, f64),
    ) -> f64 {
        let LengthMotion { l, dl, ddl } = m;
        let (r, th, dr, dnu, dth) = (y[idx::R], y[idx::THETA], y[idx::DR], y[idx::DNU], y[idx::DTHETA]);
        let [ddr, ddnu, _] = self.accelerations(st, l, dl, y);
        let (sn, c) = th.sin_cos();
        // a_C · e, from the translational equations (a_C = F/m).
        let ac = (ddr - r * dnu * dnu) * c + (r * ddnu + 2.0 * dr * dnu) * sn;
        let w2 = (dth + dnu) * (dth + dnu);
        let mbd = self.bead_mass();
        let n = st.beads;
        let nf = n as f64;
        let dduc = (st.mass_a * ddl + mbd * nf * 0.5 * ddl) / self.mass;
        let uc = self.centre_offset(st, l);
        let mu = self.mu;
        let q = |s: f64, dds: f64| ac + dds - s * w2 - gravity_factor(mu, r, s, c) * (r * c + s);
        let mut t = self.thrust_b + st.mass_b * q(-uc, -dduc);
        f(0, t);
        if mbd > 0.0 {
            let d = self.spacing;
            let s0 = 0.5 * (l - (nf - 1.0) * d) - uc;
            let dds = 0.5 * ddl - dduc;
            for k in 0..n {
                t += mbd * q(s0 + k as f64 * d, dds);
                f(k + 1, t);
            }
        }
        self.thrust_a - st.mass_a * q(l - uc, ddl - dduc)
    }
}

/// The smooth system of one segment (one law piece within one stage) of a [`Bead`] run.
#[derive(Debug, Clone, Copy)]
pub struct BeadSegment<'a, D: DeploymentLaw> {
    model: &'a Bead<D>,
    stage: Stage,
    piece: usize,
}

impl<D: DeploymentLaw> OdeSystem<N> for BeadSegment<'_, D> {
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        let (l, dl, _) = self.model.law.eval(self.piece, t);
        let [ddr, ddnu, ddth] = self.model.accelerations(&self.stage, l, dl, y);
        dydt[idx::R] = y[idx::DR];
        dydt[idx::NU] = y[idx::DNU];
        dydt[idx::THETA] = y[idx::DTHETA];
        dydt[idx::DR] = ddr;
        dydt[idx::DNU] = ddnu;
        dydt[idx::DTHETA] = ddth;
    }
}

impl<D: DeploymentLaw> LongTether for Bead<D> {
    type System<'a>
        = BeadSegment<'a, D>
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
        split_segments(&self.law, t_end, &self.stage_changes, self.first_stage)
    }

    fn system<'a>(&'a self, seg: &Segment) -> BeadSegment<'a, D> {
        BeadSegment {
            model: self,
            stage: self.stage(seg.stage),
            piece: seg.piece,
        }
    }

    fn end_offsets(&self, seg: &Segment, t: f64) -> [f64; 4] {
        let st = self.stage(seg.stage);
        let (l, dl, _) = self.law.eval(seg.piece, t);
        let uc = self.centre_offset(&st, l);
        let duc = (st.mass_a * dl + self.bead_mass() * st.beads as f64 * 0.5 * dl) / self.mass;
        [l - uc, -uc, dl - duc, -duc]
    }

    fn tensions(&self, seg: &Segment, t: f64, y: &[f64; N]) -> Tensions {
        let st = self.stage(seg.stage);
        let (l, dl, ddl) = self.law.eval(seg.piece, t);
        let (mut first, mut last) = (f64::NAN, f64::NAN);
        let (mut max, mut min) = (f64::NEG_INFINITY, f64::INFINITY);
        self.segment_tensions(&st, LengthMotion { l, dl, ddl }, y, |k, tk| {
            if k == 0 {
                first = tk;
            }
            last = tk;
            max = max.max(tk);
            min = min.min(tk);
        });
        Tensions {
            at_a: last,
            at_b: first,
            max,
            min,
        }
    }

    fn snapshot(&self, seg: &Segment, t: f64, y: &[f64; N]) -> Snapshot {
        let st = self.stage(seg.stage);
        let (l, dl, _) = self.law.eval(seg.piece, t);
        let (r, th, dr, dnu, dth) = (y[idx::R], y[idx::THETA], y[idx::DR], y[idx::DNU], y[idx::DTHETA]);
        let c = th.cos();
        let (mut inertia, mut t_rel, mut pot) = (0.0, 0.0, 0.0);
        let mu = self.mu;
        self.for_each_body(&st, l, dl, |m, s, ds| {
            inertia += m * s * s;
            t_rel += 0.5 * m * ds * ds;
            pot -= mu * m / radius_of(r, s, c);
        });
        let uc = self.centre_offset(&st, l);
        let (sa, sb) = (l - uc, -uc);
        let w = dth + dnu;
        Snapshot {
            length: l,
            length_rate: dl,
            offset_a: sa,
            offset_b: sb,
            radius_a: radius_of(r, sa, c),
            radius_b: radius_of(r, sb, c),
            mass_a: st.mass_a,
            mass_b: st.mass_b,
            beads: st.beads,
            angular_momentum: self.mass * r * r * dnu + inertia * w,
            energy: 0.5 * self.mass * (dr * dr + r * r * dnu * dnu) + t_rel + 0.5 * inertia * w * w + pot,
        }
    }
}
