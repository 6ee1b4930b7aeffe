//! Mission design from AD/PFD (§2.4 of the dissertation): adjust a given mission until it meets a
//! deployment target (§2.4.1, [`design`]), and choose design parameters for a new mission from
//! operating ranges (§2.4.2, [`identify`]).
//!
//! Every number reported here comes from a direct IP sweep ([`crate::short::sweep::sweep`]) of the
//! mission in question; the sub-grids are only used to pick candidates and to measure margins.
//!
//! ## Assumptions and definitions
//!
//! * **Monotonicity.** The search assumes the target metric (PFD or AD) does not decrease when
//!   L'0 rises, when T0 falls or when mbar rises (each of these lowers the ratio of friction to
//!   the initial momentum: T~0 = T0/(mbar Lf Omega^2) falls with mbar, L~'0 = L'0/(Omega Lf) rises
//!   with L'0; for the quadratic law k~ = k Lf/mbar also falls with mbar). It is checked, not
//!   trusted: each single-parameter search samples its bracket at evenly spaced points before
//!   bisecting, and every evaluation (samples and bisection steps) is tested for a decrease of the
//!   metric along the favourable direction ([`MonotonicityCheck`]). The bisection starts from the
//!   first sample that meets the target, so a non-monotone stretch beyond it cannot hide a smaller
//!   change at sample resolution.
//! * **Smallest single change.** For each parameter moved in its favourable direction inside its
//!   operating range: the value closest to the current one that meets the target, bracketed by
//!   bisection to `tol_fraction` of the range width. The recommended value (`to`) meets the target
//!   in a direct run; the other end of the final bracket (`just_short`, at most one tolerance
//!   closer to the start) does not. A start outside the range moves first to the nearest range end.
//! * **Best combined change.** The change of smallest normalised Euclidean length
//!   sqrt(sum_p (delta_p / width_p)^2), width_p the operating-range width, over rays in the
//!   favourable orthant of the 2D/3D box of the parameters that have room to move. Ray directions
//!   are a simplex lattice (all (i, j, k) >= 0 with i + j + k = `combined_lattice`, normalised),
//!   which contains the single-parameter axes, so the combined change is never longer than the
//!   best single one; along each ray the monotonicity assumption makes bisection valid.
//! * **Margin of an identified design.** Normalise both nondimensional axes of the sub-grid to
//!   [0, 1] by their ranges; the margin is the Euclidean distance, in those coordinates, from the
//!   design's grid point to the nearest sub-grid point that fails the target; sqrt(2) (the
//!   diagonal) when no sub-grid point fails.

use crate::short::sweep::{sweep, IpGrid, Summary, Sweep, SweepOptions};
use serde::{Deserialize, Serialize};
use tetherdyn_models::short::{DimMission, TensionLaw};

mod adjust;
mod identify;

pub use adjust::*;
pub use identify::*;

/// Invalid design input; names the field and the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// A setting lies outside its allowed range (or is not finite).
    #[error(transparent)]
    Range(#[from] tetherdyn_numerics::RangeError),
}

impl From<DesignError> for crate::InputError {
    fn from(e: DesignError) -> Self {
        match e {
            DesignError::Range(r) => r.into(),
        }
    }
}

fn check(ok: bool, field: &'static str, allowed: &'static str, value: f64) -> Result<(), DesignError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(DesignError::Range(tetherdyn_numerics::RangeError::new(
            field, allowed, value,
        )))
    }
}

/// The deployer's tension law in dimensional form (the nondimensional law depends on mbar and Lf).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "law", rename_all = "lowercase")]
pub enum Deployer {
    /// T = T0.
    #[default]
    Constant,
    /// T = T0 + k L'^2, k in N s^2/m^2; k~ = k Lf / mbar.
    Quadratic {
        /// Coefficient k of the speed-squared term, in N s^2/m^2 (>= 0).
        k_n_s2_per_m2: f64,
    },
}

impl Deployer {
    /// The nondimensional law of a dimensional mission.
    pub fn law(&self, m: &DimMission) -> TensionLaw {
        let nd = m.nondimensional();
        match *self {
            Deployer::Constant => TensionLaw::Constant {
                nd_tension: nd.nd_tension,
            },
            Deployer::Quadratic { k_n_s2_per_m2 } => TensionLaw::Quadratic {
                nd_tension: nd.nd_tension,
                nd_k: k_n_s2_per_m2 * m.length_m / m.mass_kg,
            },
        }
    }

    /// The dimensional deployer behind a nondimensional law, for a mission of mass `mass_kg` and
    /// length `length_m` (feedback laws are not passive designs and map to `None`).
    pub fn from_law(law: &TensionLaw, mass_kg: f64, length_m: f64) -> Option<Self> {
        match *law {
            TensionLaw::Constant { .. } => Some(Deployer::Constant),
            TensionLaw::Quadratic { nd_k, .. } => Some(Deployer::Quadratic {
                k_n_s2_per_m2: nd_k * mass_kg / length_m,
            }),
            _ => None,
        }
    }

    fn nd_k(&self, mass_kg: f64, length_m: f64) -> Option<f64> {
        match *self {
            Deployer::Constant => None,
            Deployer::Quadratic { k_n_s2_per_m2 } => Some(k_n_s2_per_m2 * length_m / mass_kg),
        }
    }

    fn validate(&self) -> Result<(), DesignError> {
        if let Deployer::Quadratic { k_n_s2_per_m2 } = *self {
            check(
                k_n_s2_per_m2 >= 0.0,
                "friction-k",
                ">= 0 N s^2/m^2",
                k_n_s2_per_m2,
            )?;
        }
        Ok(())
    }
}

/// A closed interval [min, max] in the unit of its field (SI in [`OperatingRanges`],
/// nondimensional in [`NdRanges`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end (>= `min`).
    pub max: f64,
}

impl Range {
    /// The interval [min, max] (not checked).
    pub fn new(min: f64, max: f64) -> Self {
        Range { min, max }
    }

    /// max - min.
    pub fn width(&self) -> f64 {
        self.max - self.min
    }

    /// True when `x` lies in [min, max].
    pub fn contains(&self, x: f64) -> bool {
        x >= self.min && x <= self.max
    }

    fn validate(&self, field: &'static str) -> Result<(), DesignError> {
        check(self.min > 0.0, field, "a range of finite numbers > 0", self.min)?;
        check(self.max > 0.0, field, "a range of finite numbers > 0", self.max)?;
        check(self.max >= self.min, field, "MIN <= MAX", self.max)
    }
}

/// Operating ranges of the three design parameters, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingRanges {
    /// Deployer friction tension T0, in N.
    pub tension_n: Range,
    /// Effective mass mbar, in kg.
    pub mass_kg: Range,
    /// Initial separation velocity L'0, in m/s.
    pub speed_m_s: Range,
}

impl OperatingRanges {
    /// The dissertation's ranges (§2.3.1): T0 in [50, 200] mN, L'0 in [3, 6] m/s, with the given
    /// mass range.
    pub fn dissertation(mass_kg: Range) -> Self {
        OperatingRanges {
            tension_n: Range::new(0.05, 0.2),
            mass_kg,
            speed_m_s: Range::new(3.0, 6.0),
        }
    }

    /// Checks every range is positive, finite and ordered.
    pub fn validate(&self) -> Result<(), DesignError> {
        self.tension_n.validate("tension-range")?;
        self.mass_kg.validate("mass-range")?;
        self.speed_m_s.validate("speed-range")
    }
}

/// The deployment target: PFD or AD at least `percent`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "metric", rename_all = "lowercase")]
pub enum Target {
    /// PFD (share of IPs that deploy fully) at least `percent`.
    Pfd {
        /// Required PFD, in percent, in [0, 100].
        percent: f64,
    },
    /// AD (mean of min(L/Lf, 1) over the IPs) at least `percent`.
    Ad {
        /// Required AD, in percent, in [0, 100].
        percent: f64,
    },
}

impl Default for Target {
    /// Full deployment from every IP.
    fn default() -> Self {
        Target::Pfd { percent: 100.0 }
    }
}

impl Target {
    /// The metric this target is about, percent.
    pub fn metric(&self, s: &Summary) -> f64 {
        match self {
            Target::Pfd { .. } => s.pfd,
            Target::Ad { .. } => s.ad,
        }
    }

    /// The required value, percent.
    pub fn percent(&self) -> f64 {
        match *self {
            Target::Pfd { percent } | Target::Ad { percent } => percent,
        }
    }

    /// "PFD" or "AD".
    pub fn name(&self) -> &'static str {
        match self {
            Target::Pfd { .. } => "PFD",
            Target::Ad { .. } => "AD",
        }
    }

    /// True when `s` meets the target. PFD is decided on the count of fully deployed IPs
    /// (100·full >= percent·n, exactly up to the rounding of percent·n); AD >= 100 % requires
    /// every IP to deploy fully (AD is 100 only then), so an AD of 99.9999999 % with PFD < 100 %
    /// does not meet it; a lower AD target is compared with a 1e-9 pp slack.
    pub fn met(&self, s: &Summary) -> bool {
        let n = s.n_ips as f64;
        let full = s.band_counts[4] as f64;
        match *self {
            Target::Pfd { percent } => 100.0 * full >= percent * n * (1.0 - 1e-12),
            Target::Ad { percent } if percent >= 100.0 => s.n_ips > 0 && s.band_counts[4] == s.n_ips,
            Target::Ad { percent } => s.ad >= percent - 1e-9,
        }
    }

    /// Checks the percentage lies in [0, 100].
    pub fn validate(&self) -> Result<(), DesignError> {
        let (field, p) = match *self {
            Target::Pfd { percent } => ("target-pfd", percent),
            Target::Ad { percent } => ("target-ad", percent),
        };
        check((0.0..=100.0).contains(&p), field, "in [0, 100] percent", p)
    }
}

/// Numerical settings of the design tools.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesignOptions {
    /// The IPs of every sweep.
    pub grid: IpGrid,
    /// Numerical settings of every sweep.
    pub sweep: SweepOptions,
    /// Bisection tolerance as a fraction of the operating-range width (single changes) or of the
    /// normalised ray length (combined change).
    pub tol_fraction: f64,
    /// Evenly spaced samples of each single-parameter bracket (ends included), for the
    /// monotonicity check and the first bracket.
    pub monotonicity_samples: usize,
    /// Resolution n of the simplex lattice of combined-change directions.
    pub combined_lattice: usize,
    /// Static friction in N of a stick-slip brake (`sweep.brake`), fixed while T0, mbar and L'0
    /// move (made nondimensional per mission, [`crate::short::study::brake_for`]); `None` keeps
    /// `sweep.brake` as it is.
    #[serde(default)]
    pub static_friction_n: Option<f64>,
}

impl Default for DesignOptions {
    fn default() -> Self {
        DesignOptions {
            grid: IpGrid::default(),
            sweep: SweepOptions::default(),
            tol_fraction: 1e-3,
            monotonicity_samples: 9,
            combined_lattice: 8,
            static_friction_n: None,
        }
    }
}

impl DesignOptions {
    fn validate(&self) -> Result<(), DesignError> {
        check(
            self.tol_fraction > 0.0 && self.tol_fraction < 0.5,
            "tolerance",
            "in (0, 0.5)",
            self.tol_fraction,
        )?;
        check(
            (2..=1000).contains(&self.monotonicity_samples),
            "monotonicity-samples",
            "in [2, 1000]",
            self.monotonicity_samples as f64,
        )?;
        check(
            (1..=64).contains(&self.combined_lattice),
            "combined-lattice",
            "in [1, 64]",
            self.combined_lattice as f64,
        )
    }
}

/// One direct run: a dimensional mission, its nondimensional point and its AD/PFD.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The mission run (SI units).
    pub mission: DimMission,
    /// T~0 = T0 / (mbar Lf Omega^2), nondimensional (eq. 2.10).
    pub nd_tension: f64,
    /// L~'0 = L'0 / (Omega Lf), nondimensional (eq. 2.10).
    pub nd_speed: f64,
    /// k~ of the quadratic law; `None` for constant friction.
    pub nd_k: Option<f64>,
    /// Average deployment AD, in percent.
    pub ad: f64,
    /// Percentage of full deployment PFD, in percent.
    pub pfd: f64,
    /// IP runs that reached neither event within the time limit.
    pub did_not_finish: usize,
    /// IP runs whose integration failed ([`crate::short::sweep::Outcome::Failed`]).
    #[serde(default)]
    pub failed: usize,
    /// Whether the target is met.
    pub meets: bool,
}

/// Sweeps one dimensional mission over the IP grid.
pub fn evaluate_sweep(
    m: &DimMission,
    deployer: &Deployer,
    target: &Target,
    opts: &DesignOptions,
) -> (Evaluation, Sweep) {
    let nd = m.nondimensional();
    let law = deployer.law(m);
    let so = crate::short::study::brake_for(m, opts.static_friction_n, &opts.sweep);
    let sw = sweep(&law, nd.nd_speed, &opts.grid, &so);
    let e = Evaluation {
        mission: m.clone(),
        nd_tension: nd.nd_tension,
        nd_speed: nd.nd_speed,
        nd_k: deployer.nd_k(m.mass_kg, m.length_m),
        ad: sw.summary.ad,
        pfd: sw.summary.pfd,
        did_not_finish: sw.summary.did_not_finish,
        failed: sw.summary.failed,
        meets: target.met(&sw.summary),
    };
    (e, sw)
}

/// [`evaluate_sweep`] without the per-IP results.
pub fn evaluate(m: &DimMission, deployer: &Deployer, target: &Target, opts: &DesignOptions) -> Evaluation {
    evaluate_sweep(m, deployer, target, opts).0
}

/// `n` evenly spaced values from `a` to `b` (both included; one value `a` when n = 1).
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![a],
        _ => (0..n)
            .map(|i| {
                if i == n - 1 {
                    b
                } else {
                    a + (b - a) * i as f64 / (n - 1) as f64
                }
            })
            .collect(),
    }
}

/// `n` geometrically spaced values from `centre / factor` to `centre * factor`; `centre` is the
/// middle value when `n` is odd.
pub fn zoom_axis(centre: f64, factor: f64, n: usize) -> Vec<f64> {
    linspace(-factor.ln(), factor.ln(), n)
        .into_iter()
        .map(|u| centre * u.exp())
        .collect()
}

/// One point of a nondimensional sub-grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SubGridPoint {
    /// T~0 of the point, nondimensional.
    pub nd_tension: f64,
    /// L~'0 of the point, nondimensional.
    pub nd_speed: f64,
    /// Average deployment AD, in percent.
    pub ad: f64,
    /// Percentage of full deployment PFD, in percent.
    pub pfd: f64,
    /// IP runs that reached neither event within the time limit.
    pub did_not_finish: usize,
    /// IP runs whose integration failed.
    #[serde(default)]
    pub failed: usize,
    /// Whether the point meets the target.
    pub meets: bool,
}

/// AD and PFD over (T~0 rows) x (L~'0 columns), row-major, as in the dissertation's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubGrid {
    /// T~0 values of the rows, nondimensional.
    pub nd_tension: Vec<f64>,
    /// L~'0 values of the columns, nondimensional.
    pub nd_speed: Vec<f64>,
    /// One point per (row, column), row-major.
    pub points: Vec<SubGridPoint>,
}

impl SubGrid {
    /// The point at row `i` (T~0) and column `j` (L~'0).
    pub fn at(&self, i: usize, j: usize) -> &SubGridPoint {
        &self.points[i * self.nd_speed.len() + j]
    }
}

/// Sweeps every (T~0, L~'0) of the axes; `law_at(T~0, L~'0)` gives the law at each point.
pub fn subgrid(
    nd_tension: &[f64],
    nd_speed: &[f64],
    law_at: &dyn Fn(f64, f64) -> TensionLaw,
    target: &Target,
    grid: &IpGrid,
    opts: &SweepOptions,
) -> SubGrid {
    let mut points = Vec::with_capacity(nd_tension.len() * nd_speed.len());
    for &t in nd_tension {
        for &v in nd_speed {
            let s = sweep(&law_at(t, v), v, grid, opts).summary;
            points.push(SubGridPoint {
                nd_tension: t,
                nd_speed: v,
                ad: s.ad,
                pfd: s.pfd,
                did_not_finish: s.did_not_finish,
                failed: s.failed,
                meets: target.met(&s),
            });
        }
    }
    SubGrid {
        nd_tension: nd_tension.to_vec(),
        nd_speed: nd_speed.to_vec(),
        points,
    }
}

/// Parses "MIN,MAX" with units (e.g. `50mN,200mN`) into an SI range for `field`: finite, > 0 and
/// MIN <= MAX.
pub fn parse_range(field: &str, text: &str, dim: crate::units::Dim) -> Result<Range, crate::InputError> {
    use crate::units::Dim;
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        let eg = match dim {
            Dim::Force => "50mN,200mN",
            Dim::Speed => "3m/s,6m/s",
            _ => "10kg,17.5kg",
        };
        return Err(crate::InputError::field(
            field,
            format!("expected MIN,MAX (e.g. {eg}), got '{text}'"),
        ));
    }
    let v = |s: &str| crate::units::parse(s, dim).map_err(|e| crate::InputError::field(field, e.to_string()));
    let (a, b) = (v(parts[0])?, v(parts[1])?);
    if a <= 0.0 || b <= 0.0 {
        return Err(crate::InputError::field(
            field,
            format!("values must be > 0, got '{text}'"),
        ));
    }
    if a > b {
        return Err(crate::InputError::field(
            field,
            format!("MIN must not exceed MAX, got '{text}'"),
        ));
    }
    Ok(Range::new(a, b))
}

/// The operating ranges and the target as the user gives them (`design` and `identify`): ranges
/// as "MIN,MAX" text with units, targets in percent.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RangeRequest {
    /// Range of T0, e.g. "50mN,200mN" [default: the dissertation's].
    pub tension_range: Option<String>,
    /// Range of L'0, e.g. "3m/s,6m/s" [default: the dissertation's].
    pub speed_range: Option<String>,
    /// Range of mbar, e.g. "10kg,17.5kg" [default: the caller's].
    pub mass_range: Option<String>,
    /// Target PFD in percent [default: 100].
    pub target_pfd: Option<f64>,
    /// Target AD in percent (instead of a PFD target).
    pub target_ad: Option<f64>,
}

impl RangeRequest {
    /// The validated operating ranges; `default_mass` when no mass range is given.
    pub fn ranges(&self, default_mass: Range) -> Result<OperatingRanges, crate::InputError> {
        use crate::units::Dim;
        let mut r = OperatingRanges::dissertation(default_mass);
        if let Some(t) = &self.tension_range {
            r.tension_n = parse_range("tension-range", t, Dim::Force)?;
        }
        if let Some(t) = &self.speed_range {
            r.speed_m_s = parse_range("speed-range", t, Dim::Speed)?;
        }
        if let Some(t) = &self.mass_range {
            r.mass_kg = parse_range("mass-range", t, Dim::Mass)?;
        }
        r.validate()?;
        Ok(r)
    }

    /// The validated target (PFD >= 100 % by default).
    pub fn target(&self) -> Result<Target, crate::InputError> {
        let t = match (self.target_pfd, self.target_ad) {
            (Some(_), Some(_)) => {
                return Err(crate::InputError::field(
                    "target-ad",
                    "give either --target-pfd or --target-ad",
                ))
            }
            (_, Some(p)) => Target::Ad { percent: p },
            (Some(p), None) => Target::Pfd { percent: p },
            (None, None) => Target::default(),
        };
        t.validate()?;
        Ok(t)
    }
}
