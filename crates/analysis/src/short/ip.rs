//! The vocabulary of IP sweeps (§2.3.2 of the dissertation), shared by the sweep driver
//! ([`crate::short::sweep`]), the SIMD lanes (`short::lanes`), grids, maps and designs:
//! the IP grid, the sweep options, how one deployment ended, the five bands and the AD/PFD
//! summary. No integration runs here.
//!
//! Every item is re-exported by [`crate::short::sweep`], so `short::sweep::IpGrid` and
//! `short::ip::IpGrid` name the same type.

use serde::{Deserialize, Serialize};
use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::lanes::{EVENT_FULL, EVENT_STOPPED};
use tetherdyn_models::short::{Brake, Formulation};
use tetherdyn_numerics::batch::{BatchEnd, LaneOutcome};
use tetherdyn_numerics::{Direction, Event, Method};

/// Lanes per batch: 8 f64 lanes = two AVX2 registers per operation.
pub const LANES: usize = 8;
/// Trajectories per work block handed to one thread.
pub(crate) const BLOCK: usize = 128;

/// Invalid sweep settings; names the field and the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A setting lies outside its allowed range (or is not finite).
    #[error(transparent)]
    Range(#[from] tetherdyn_numerics::RangeError),
}

impl From<SweepError> for crate::InputError {
    fn from(e: SweepError) -> Self {
        match e {
            SweepError::Range(r) => r.into(),
        }
    }
}

fn check(ok: bool, field: &'static str, allowed: &'static str, value: f64) -> Result<(), SweepError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SweepError::Range(tetherdyn_numerics::RangeError::new(
            field, allowed, value,
        )))
    }
}

/// The grid of initial positions: theta0 (rows) and phi0 (columns), in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IpGrid {
    /// Smallest in-plane angle theta0, in degrees (>= -90).
    pub theta_min_deg: f64,
    /// Largest in-plane angle theta0, in degrees (<= 90); reached when the step divides the range.
    pub theta_max_deg: f64,
    /// Smallest out-of-plane angle phi0, in degrees (>= -90).
    pub phi_min_deg: f64,
    /// Largest out-of-plane angle phi0, in degrees (<= 90); reached when the step divides the range.
    pub phi_max_deg: f64,
    /// Spacing of both axes, in degrees, in (0, 180].
    pub step_deg: f64,
}

impl Default for IpGrid {
    /// The dissertation's 37 x 37 = 1369 IPs: -90° to 90° in 5° steps.
    fn default() -> Self {
        Self {
            theta_min_deg: -90.0,
            theta_max_deg: 90.0,
            phi_min_deg: -90.0,
            phi_max_deg: 90.0,
            step_deg: 5.0,
        }
    }
}

impl IpGrid {
    /// Checks ranges lie in [-90, 90], min <= max and the step is positive.
    pub fn validate(&self) -> Result<(), SweepError> {
        let r = "in [-90, 90] degrees";
        check(
            (-90.0..=90.0).contains(&self.theta_min_deg),
            "theta-min",
            r,
            self.theta_min_deg,
        )?;
        check(
            (-90.0..=90.0).contains(&self.theta_max_deg),
            "theta-max",
            r,
            self.theta_max_deg,
        )?;
        check(
            (-90.0..=90.0).contains(&self.phi_min_deg),
            "phi-min",
            r,
            self.phi_min_deg,
        )?;
        check(
            (-90.0..=90.0).contains(&self.phi_max_deg),
            "phi-max",
            r,
            self.phi_max_deg,
        )?;
        check(
            self.theta_max_deg >= self.theta_min_deg,
            "theta-max",
            ">= theta-min",
            self.theta_max_deg,
        )?;
        check(
            self.phi_max_deg >= self.phi_min_deg,
            "phi-max",
            ">= phi-min",
            self.phi_max_deg,
        )?;
        check(
            self.step_deg > 0.0 && self.step_deg <= 180.0,
            "ip-step",
            "in (0, 180] degrees",
            self.step_deg,
        )?;
        // Count arithmetically before building any axis (a tiny step must not allocate first).
        let count = |min: f64, max: f64| ((max - min) / self.step_deg + 1e-9).floor() + 1.0;
        let n = count(self.theta_min_deg, self.theta_max_deg) * count(self.phi_min_deg, self.phi_max_deg);
        check(
            n <= 4e6,
            "ip-step",
            "coarse enough for at most 4e6 IPs",
            self.step_deg,
        )?;
        Ok(())
    }

    fn axis(min: f64, max: f64, step: f64) -> Vec<f64> {
        let n = ((max - min) / step + 1e-9).floor() as usize + 1;
        // Rounded to 1e-9 degrees so that 0.7-degree steps read 89.9, not 89.89999999999998.
        (0..n)
            .map(|i| ((min + i as f64 * step) * 1e9).round() / 1e9 + 0.0)
            .collect()
    }

    /// True when the step divides both ranges, so each axis ends exactly on its MAX.
    pub fn ends_on_max(&self) -> bool {
        let t = self.thetas();
        let p = self.phis();
        (t[t.len() - 1] - self.theta_max_deg).abs() < 1e-9 && (p[p.len() - 1] - self.phi_max_deg).abs() < 1e-9
    }

    /// theta0 values, degrees.
    pub fn thetas(&self) -> Vec<f64> {
        Self::axis(self.theta_min_deg, self.theta_max_deg, self.step_deg)
    }

    /// phi0 values, degrees.
    pub fn phis(&self) -> Vec<f64> {
        Self::axis(self.phi_min_deg, self.phi_max_deg, self.step_deg)
    }

    /// All IPs as (theta0, phi0) in degrees, theta-major (row = theta0).
    pub fn points(&self) -> Vec<(f64, f64)> {
        let phis = self.phis();
        self.thetas()
            .into_iter()
            .flat_map(|t| phis.iter().map(move |&p| (t, p)))
            .collect()
    }

    /// The solid angle (steradians) of the initial directions each IP represents, theta-major like
    /// [`IpGrid::points`]. The direction is e = (cos phi cos theta, cos phi sin theta, sin phi) and
    /// the solid-angle element is cos(phi) dphi dtheta; the cell of an IP spans half a step each
    /// side of it on both axes, clipped to the grid's range, so IP (theta_i, phi_j) weighs
    /// dtheta_i (sin phi_hi - sin phi_lo) (radians). An IP at phi = ±90° gets the small polar cap
    /// next to the pole. On a one-point axis (MIN = MAX) the cells have no width; that axis then
    /// weighs every IP alike (factor 1), so the weights stay finite and positive.
    pub fn solid_angle_weights(&self) -> Vec<f64> {
        let h = self.step_deg / 2.0;
        let cells = |values: &[f64], min: f64, max: f64| -> Vec<(f64, f64)> {
            values
                .iter()
                .map(|&v| ((v - h).max(min).to_radians(), (v + h).min(max).to_radians()))
                .collect()
        };
        let thetas = self.thetas();
        let phis = self.phis();
        let dtheta: Vec<f64> = if self.theta_max_deg > self.theta_min_deg {
            cells(&thetas, self.theta_min_deg, self.theta_max_deg)
                .iter()
                .map(|(lo, hi)| hi - lo)
                .collect()
        } else {
            vec![1.0; thetas.len()]
        };
        let dsin: Vec<f64> = if self.phi_max_deg > self.phi_min_deg {
            cells(&phis, self.phi_min_deg, self.phi_max_deg)
                .iter()
                .map(|(lo, hi)| hi.sin() - lo.sin())
                .collect()
        } else {
            vec![1.0; phis.len()]
        };
        dtheta
            .iter()
            .flat_map(|&dt| dsin.iter().map(move |&ds| dt * ds))
            .collect()
    }

    /// True when the phi axis is symmetric about 0 (then phi0 and -phi0 give identical results).
    pub fn phi_symmetric(&self) -> bool {
        let p = self.phis();
        let n = p.len();
        (0..n).all(|i| p[i] == -p[n - 1 - i])
    }
}

/// Numerical settings of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SweepOptions {
    /// Form of the equations to integrate (Cartesian, the default, or spherical).
    pub formulation: Formulation,
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Initial length L~(0) = L(0)/Lf.
    pub eps: f64,
    /// Time limit in nondimensional time (orbits x 2 pi).
    pub t_max: f64,
    /// Integrator of the scalar (non-batched) path.
    pub method: MethodName,
    /// Use the phi0 -> -phi0 mirror symmetry of the Cartesian form (bitwise exact).
    pub symmetry: bool,
    /// The brake at L~' = 0 (friction laws): locking (the dissertation's rule, default) or
    /// stick-slip ([`crate::short::brake`]; scalar path, Cartesian form).
    #[serde(default)]
    pub brake: Brake,
}

/// Serializable name of a scalar method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum MethodName {
    /// Dormand–Prince 5(4), [`Method::Dopri5`] (the default).
    #[default]
    Dopri5,
    /// Dormand–Prince 8(5,3), [`Method::Dop853`].
    Dop853,
}

impl From<MethodName> for Method {
    fn from(m: MethodName) -> Method {
        match m {
            MethodName::Dopri5 => Method::Dopri5,
            MethodName::Dop853 => Method::Dop853,
        }
    }
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self {
            formulation: Formulation::Cartesian,
            rtol: 1e-8,
            atol: 1e-10,
            eps: 1e-6,
            t_max: 100.0,
            method: MethodName::Dopri5,
            symmetry: true,
            brake: Brake::Locking,
        }
    }
}

impl SweepOptions {
    /// Sets the formulation by name: `cartesian` (the orbital frame) or `spherical` (eqs. 2.7-2.9).
    pub fn set_formulation(&mut self, name: &str) -> Result<(), crate::InputError> {
        self.formulation = match name {
            "cartesian" => Formulation::Cartesian,
            "spherical" => Formulation::Spherical,
            other => {
                return Err(crate::fields::choices::unknown(
                    "formulation",
                    other,
                    crate::fields::choices::FORMULATION,
                ))
            }
        };
        Ok(())
    }

    /// Sets the scalar integrator by name: `dopri5` (also `rk45`, `dp5`) or `dop853`.
    pub fn set_method(&mut self, name: &str) -> Result<(), crate::InputError> {
        self.method = match name {
            "dopri5" | "rk45" | "dp5" => MethodName::Dopri5,
            "dop853" => MethodName::Dop853,
            other => {
                return Err(crate::fields::choices::unknown(
                    "method",
                    other,
                    crate::fields::choices::METHOD,
                ))
            }
        };
        Ok(())
    }

    /// Checks tolerances, eps, the time limit and a stick-slip brake's static friction.
    pub fn validate(&self) -> Result<(), SweepError> {
        // Tolerances below these cannot be met in double precision (the step size underflows or
        // the step budget is spent), and eps below 1e-12 overflows the first derivatives.
        check(
            (1e-14..0.1).contains(&self.rtol),
            "rtol",
            "in [1e-14, 0.1)",
            self.rtol,
        )?;
        check(
            (1e-16..0.1).contains(&self.atol),
            "atol",
            "in [1e-16, 0.1)",
            self.atol,
        )?;
        check(
            (1e-12..0.1).contains(&self.eps),
            "eps",
            "in [1e-12, 0.1)",
            self.eps,
        )?;
        check(
            self.t_max >= 1e-6 && self.t_max <= 1e6,
            "time-limit",
            "in [1e-6, 1e6] nondimensional units",
            self.t_max,
        )?;
        if let Brake::StickSlip {
            nd_static_friction: Some(ts),
        } = self.brake
        {
            check((0.0..=1e6).contains(&ts), "nd-static-friction", "in [0, 1e6]", ts)?;
        }
        Ok(())
    }
}

/// How one deployment ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Outcome {
    /// The separation velocity reached zero before full length.
    Stopped,
    /// The full tether length was reached.
    Full,
    /// Neither within the time limit, with a healthy integration; never mixed with the others.
    DidNotFinish,
    /// The integration itself failed (no accepted step, step budget spent, step-size underflow or
    /// a non-finite state): an integration error, not an outcome of the physics. Commands refuse
    /// such results unless asked to keep going; it is in no band and counts in AD at the last
    /// finite length reached (0 when none).
    Failed,
    /// Stick-slip brake: the tether was held by the brake (or slack behind it) at the time limit;
    /// its length counts in AD and in its band.
    Held,
}

impl Outcome {
    /// Name used in CSV and JSON.
    pub fn as_str(&self) -> &'static str {
        match self {
            Outcome::Stopped => "stopped",
            Outcome::Full => "full",
            Outcome::DidNotFinish => "did_not_finish",
            Outcome::Held => "held",
            Outcome::Failed => "integration_failed",
        }
    }
}

/// The end of one deployment, nondimensional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DeployEnd {
    /// How the deployment ended.
    pub outcome: Outcome,
    /// Final length L~ = L/Lf (at the event; at the time limit for did-not-finish).
    pub final_fraction: f64,
    /// Nondimensional time of the end.
    pub stop_time: f64,
    /// Accepted steps.
    pub steps: u32,
    /// Rejected steps.
    pub rejected: u32,
    /// Closest approach of L~' to zero at a local minimum the event search refined (before the
    /// end, or the dip of a crossing found through its minimum); infinite when none was refined.
    /// Below [`GRAZE_TOLERANCE`] the run *grazes* L~' = 0 and no finite tolerance settles its
    /// outcome. Only the friction-law paths measure it.
    #[serde(default = "infinite", skip_serializing_if = "is_infinite")]
    pub closest_rate: f64,
}

/// |L~'| below which a run's closest approach to L~' = 0 counts as a graze.
pub const GRAZE_TOLERANCE: f64 = 1e-6;

fn infinite() -> f64 {
    f64::INFINITY
}

fn is_infinite(x: &f64) -> bool {
    x.is_infinite()
}

impl DeployEnd {
    /// Whether the run grazes L~' = 0 (see [`DeployEnd::closest_rate`]).
    pub fn is_grazing(&self) -> bool {
        self.closest_rate < GRAZE_TOLERANCE
    }
}

pub(crate) fn classify_batch(o: &LaneOutcome<6>) -> DeployEnd {
    let outcome = match o.end {
        BatchEnd::Event { index } if index == EVENT_FULL => Outcome::Full,
        BatchEnd::Event { index } if index == EVENT_STOPPED => Outcome::Stopped,
        BatchEnd::EndTime => Outcome::DidNotFinish,
        BatchEnd::Event { .. } | BatchEnd::MaxSteps | BatchEnd::StepSizeUnderflow | BatchEnd::NonFinite => {
            Outcome::Failed
        }
    };
    DeployEnd {
        outcome,
        // The event is located to ~1e-13 in time; report full deployment as exactly Lf.
        final_fraction: if outcome == Outcome::Full {
            1.0
        } else {
            let l = Cartesian::length(&o.y);
            if l.is_finite() {
                l
            } else {
                0.0
            }
        },
        stop_time: o.t,
        steps: o.accepted,
        rejected: o.rejected,
        // Event 0 is r~·r~' = L~ L~'; L~ at the graze is at most the largest length, which the
        // final length bounds while paying out, so this never understates a graze.
        closest_rate: o.closest / Cartesian::length(&o.y).max(f64::MIN_POSITIVE),
    }
}

/// r~·r~' = L~ L~': falls through 0 when a Cartesian-form deployment stops (L~' = 0).
pub fn cartesian_stop(_t: f64, y: &[f64; 6]) -> f64 {
    y[0] * y[3] + y[1] * y[4] + y[2] * y[5]
}

/// |r~|^2 - 1: rises through 0 when a Cartesian-form deployment reaches full length.
pub fn cartesian_full(_t: f64, y: &[f64; 6]) -> f64 {
    y[0] * y[0] + y[1] * y[1] + y[2] * y[2] - 1.0
}

/// The terminal end events of a friction-law deployment in the Cartesian form for the scalar
/// driver: index 0 stopped (L~' = 0), index 1 full (L~ = 1), as in the lanes.
pub fn cartesian_end_events() -> [Event<'static, 6>; 2] {
    [
        Event {
            g: &cartesian_stop,
            direction: Direction::Falling,
            terminal: true,
        },
        Event {
            g: &cartesian_full,
            direction: Direction::Rising,
            terminal: true,
        },
    ]
}

/// Counts and shares of the dissertation's five bands plus did-not-finish. A did-not-finish run
/// is in no band (the five shares then add up to 100 % minus its share); AD counts it at its
/// length at the time limit, and callers warn when there are any.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Summary {
    /// Average deployment: mean of min(L/Lf, 1), percent.
    pub ad: f64,
    /// Percentage of full deployment.
    pub pfd: f64,
    /// Finished IPs in [0,25), [25,50), [50,75), [75,100) % and full.
    pub band_counts: [usize; 5],
    /// The same as shares of all IPs, percent.
    pub bands: [f64; 5],
    /// Runs that reached neither event within the time limit.
    pub did_not_finish: usize,
    /// Runs whose integration failed ([`Outcome::Failed`]); in no band.
    #[serde(default)]
    pub failed: usize,
    /// Runs that graze L~' = 0 ([`DeployEnd::is_grazing`]): their outcome is not settled by any
    /// finite tolerance. Counted, and in their bands as computed.
    #[serde(default)]
    pub grazing: usize,
    /// Number of IPs (ends) summarised.
    pub n_ips: usize,
    /// Stick-slip brake: runs held by the brake at the time limit (counted in their length band).
    #[serde(default)]
    pub held: usize,
    /// AD with each IP weighted by the solid angle of the initial directions it represents
    /// ([`IpGrid::solid_angle_weights`]), percent: the expected min(L/Lf, 1) for a uniformly random
    /// initial direction in the region the grid covers. Equal to `ad` when summarised without a
    /// grid ([`summarize`]).
    #[serde(default)]
    pub ad_solid_angle: f64,
    /// PFD weighted the same way, percent: the probability of full deployment for a uniformly
    /// random initial direction in the covered region.
    #[serde(default)]
    pub pfd_solid_angle: f64,
}

/// Upper edges of the first four bands, as fractions.
pub const BAND_EDGES: [f64; 4] = [0.25, 0.5, 0.75, 1.0];
/// Band labels for tables and legends.
pub const BAND_LABELS: [&str; 5] = ["[0,25)%", "[25,50)%", "[50,75)%", "[75,100)%", "full"];

/// Band index (0..5) of one end.
pub fn band_of(end: &DeployEnd) -> usize {
    if end.outcome == Outcome::Full {
        return 4;
    }
    let f = end.final_fraction;
    BAND_EDGES.iter().position(|&e| f < e).unwrap_or(3)
}

/// AD, PFD, bands and did-not-finish over a set of ends, every end weighing the same (also in
/// `ad_solid_angle` and `pfd_solid_angle`, which then equal AD and PFD; use [`summarize_on_grid`]
/// for IP-grid sweeps).
pub fn summarize(ends: &[DeployEnd]) -> Summary {
    summarize_weighted(ends, None)
}

/// [`summarize`] for the ends of a sweep over `grid` (theta-major, as [`IpGrid::points`]), with
/// the solid-angle weighted AD and PFD.
///
/// # Panics
/// If `ends` does not have one end per IP of `grid`.
pub fn summarize_on_grid(ends: &[DeployEnd], grid: &IpGrid) -> Summary {
    let w = grid.solid_angle_weights();
    assert_eq!(w.len(), ends.len(), "one end per IP of the grid");
    summarize_weighted(ends, Some(&w))
}

/// [`summarize`] with per-end weights for the solid-angle metrics (`None`: equal weights).
pub fn summarize_weighted(ends: &[DeployEnd], weights: Option<&[f64]>) -> Summary {
    let n = ends.len();
    let mut s = Summary {
        n_ips: n,
        ..Summary::default()
    };
    if n == 0 {
        return s;
    }
    let mut sum = 0.0;
    let (mut wsum, mut wad, mut wfull) = (0.0, 0.0, 0.0);
    for (i, e) in ends.iter().enumerate() {
        let f = if e.outcome == Outcome::Full {
            1.0
        } else if e.final_fraction.is_finite() {
            e.final_fraction.min(1.0)
        } else {
            0.0
        };
        sum += f;
        let w = weights.map_or(1.0, |w| w[i]);
        wsum += w;
        wad += w * f;
        if e.outcome == Outcome::Full {
            wfull += w;
        }
        if e.outcome == Outcome::Held {
            s.held += 1;
        }
        if e.is_grazing() {
            s.grazing += 1;
        }
        if e.outcome == Outcome::DidNotFinish {
            s.did_not_finish += 1;
        } else if e.outcome == Outcome::Failed {
            s.failed += 1;
        } else {
            s.band_counts[band_of(e)] += 1;
        }
    }
    s.ad = 100.0 * sum / n as f64;
    s.pfd = 100.0 * s.band_counts[4] as f64 / n as f64;
    for b in 0..5 {
        s.bands[b] = 100.0 * s.band_counts[b] as f64 / n as f64;
    }
    if weights.is_none() {
        (s.ad_solid_angle, s.pfd_solid_angle) = (s.ad, s.pfd);
    } else if wsum > 0.0 {
        s.ad_solid_angle = 100.0 * wad / wsum;
        s.pfd_solid_angle = 100.0 * wfull / wsum;
    }
    s
}

/// One IP's result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IpResult {
    /// In-plane initial angle theta0, in degrees.
    pub theta0_deg: f64,
    /// Out-of-plane initial angle phi0, in degrees.
    pub phi0_deg: f64,
    /// How the deployment from this IP ended.
    pub end: DeployEnd,
}

/// A whole sweep: per-IP results (theta-major) and the summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    /// The grid of initial positions swept.
    pub grid: IpGrid,
    /// One result per IP, theta-major (as [`IpGrid::points`]).
    pub ips: Vec<IpResult>,
    /// AD, PFD and the band counts over all IPs (solid-angle metrics on the grid).
    pub summary: Summary,
    /// Trajectories actually integrated (fewer than IPs when the mirror symmetry was used).
    pub trajectories: usize,
}
