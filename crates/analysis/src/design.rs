//! Mission design from AD/PFD (§2.4 of the dissertation): adjust a given mission until it meets a
//! deployment target (§2.4.1, [`design`]), and choose design parameters for a new mission from
//! operating ranges (§2.4.2, [`identify`]).
//!
//! Every number reported here comes from a direct IP sweep ([`crate::sweep::sweep`]) of the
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

use crate::sweep::{sweep, IpGrid, Summary, Sweep, SweepOptions};
use serde::{Deserialize, Serialize};
use tetherdyn_models::body::Body;
use tetherdyn_models::short::{DimMission, TensionLaw};

/// Invalid design input; names the field and the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// An input lies outside its allowed range (or is not finite).
    #[error("{field}: must be {allowed}, got {value}")]
    OutOfRange {
        /// Name of the offending input as the CLI spells it (e.g. `tension-range`, `target-pfd`).
        field: &'static str,
        /// The allowed range, in words.
        allowed: &'static str,
        /// The value given, in the input's own unit (SI, percent or a count).
        value: f64,
    },
}

fn check(ok: bool, field: &'static str, allowed: &'static str, value: f64) -> Result<(), DesignError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(DesignError::OutOfRange {
            field,
            allowed,
            value,
        })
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
    /// move (made nondimensional per mission, [`crate::study::brake_for`]); `None` keeps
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
    /// IP runs whose integration failed ([`crate::sweep::Outcome::Failed`]).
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
    let so = crate::study::brake_for(m, opts.static_friction_n, &opts.sweep);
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

/// A design parameter; `Combined` names a change of several at once.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Parameter {
    /// Initial separation velocity L'0, m/s (raising it helps deployment).
    Speed,
    /// Deployer friction tension T0, N (lowering it helps deployment).
    Tension,
    /// Effective mass mbar, kg (raising it helps deployment).
    Mass,
    /// A change of several parameters at once (the best combined change).
    Combined,
}

impl Parameter {
    /// Name used in JSON and on the command line.
    pub fn as_str(&self) -> &'static str {
        match self {
            Parameter::Speed => "speed",
            Parameter::Tension => "tension",
            Parameter::Mass => "mass",
            Parameter::Combined => "combined",
        }
    }

    /// +1 when raising the parameter helps deployment, -1 when lowering it does.
    fn direction(&self) -> f64 {
        match self {
            Parameter::Tension => -1.0,
            _ => 1.0,
        }
    }

    fn get(&self, m: &DimMission) -> f64 {
        match self {
            Parameter::Speed => m.speed_m_s,
            Parameter::Tension => m.tension_n,
            Parameter::Mass => m.mass_kg,
            Parameter::Combined => f64::NAN,
        }
    }

    fn set(&self, m: &mut DimMission, x: f64) {
        match self {
            Parameter::Speed => m.speed_m_s = x,
            Parameter::Tension => m.tension_n = x,
            Parameter::Mass => m.mass_kg = x,
            Parameter::Combined => {}
        }
    }

    fn range(&self, r: &OperatingRanges) -> Range {
        match self {
            Parameter::Speed => r.speed_m_s,
            Parameter::Tension => r.tension_n,
            Parameter::Mass => r.mass_kg,
            Parameter::Combined => Range::new(f64::NAN, f64::NAN),
        }
    }

    /// A value in the unit of the parameter's flag (T0 in mN, mbar in kg, L'0 in m/s).
    pub fn shown(&self, si: f64) -> (f64, &'static str) {
        match self {
            Parameter::Tension => (si * 1e3, "mN"),
            Parameter::Mass => (si, "kg"),
            Parameter::Speed => (si, "m/s"),
            Parameter::Combined => (si, "normalised"),
        }
    }

    /// `shown` as text: at most 4 decimals, trailing zeros dropped ("100 mN", "2.415 m/s"; outside
    /// [1e-3, 1e6) in scientific notation, "1e12 kg").
    pub fn fmt_shown(&self, si: f64) -> String {
        let (v, unit) = self.shown(si);
        format!("{} {unit}", fmt_short(v))
    }

    /// SI unit of the parameter.
    pub fn unit_si(&self) -> &'static str {
        match self {
            Parameter::Speed => "m/s",
            Parameter::Tension => "N",
            Parameter::Mass => "kg",
            Parameter::Combined => "",
        }
    }
}

/// A number with at most 4 decimals, trailing zeros dropped ([`crate::numfmt::short`]).
fn fmt_short(x: f64) -> String {
    crate::numfmt::short(x)
}

/// The single parameters, in the order they are reported.
pub const SINGLE: [Parameter; 3] = [Parameter::Speed, Parameter::Tension, Parameter::Mass];

/// The change of one parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamChange {
    /// The parameter changed (a single one, never `Combined`).
    pub parameter: Parameter,
    /// Current value, SI (`unit_si`).
    pub from_si: f64,
    /// Recommended value, SI.
    pub to_si: f64,
    /// SI unit of `from_si` and `to_si` ([`Parameter::unit_si`]).
    pub unit_si: String,
    /// |to - from| / operating-range width.
    pub normalised: f64,
}

/// Metric values along a bracket, ordered along the favourable direction, and whether they
/// never decrease.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct MonotonicityCheck {
    /// Parameter values (SI) of every evaluation, ordered from the start towards the range end.
    pub values_si: Vec<f64>,
    /// The target metric (percent) at each value.
    pub metric: Vec<f64>,
    /// AD (percent) at each value: a finer witness when the PFD is flat (all 0 or all 100).
    pub ad: Vec<f64>,
    /// True when the target metric never decreases along the favourable direction.
    pub monotone: bool,
    /// True when AD never decreases either (to 1e-6 pp).
    pub ad_monotone: bool,
    /// Largest decrease of the target metric between consecutive evaluations, percentage points.
    pub worst_drop_pp: f64,
}

impl MonotonicityCheck {
    fn from_points(mut pts: Vec<(f64, f64, f64)>, direction: f64) -> Self {
        pts.sort_by(|a, b| (direction * a.0).total_cmp(&(direction * b.0)));
        pts.dedup_by(|a, b| a.0 == b.0);
        let mut worst: f64 = 0.0;
        let mut worst_ad: f64 = 0.0;
        for w in pts.windows(2) {
            worst = worst.max(w[0].1 - w[1].1);
            worst_ad = worst_ad.max(w[0].2 - w[1].2);
        }
        MonotonicityCheck {
            values_si: pts.iter().map(|p| p.0).collect(),
            metric: pts.iter().map(|p| p.1).collect(),
            ad: pts.iter().map(|p| p.2).collect(),
            monotone: worst <= 1e-9,
            ad_monotone: worst_ad <= 1e-6,
            worst_drop_pp: worst.max(0.0),
        }
    }
}

/// One recommendation of [`design`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recommendation {
    /// The parameter changed, or `Combined` for the best combined change.
    pub parameter: Parameter,
    /// Whether the target can be met inside the operating range(s).
    pub reachable: bool,
    /// The parameter changes: one for a single parameter, one per moved parameter for
    /// `Combined`. When not reachable, `to_si` is the range end (the best the range allows).
    pub changes: Vec<ParamChange>,
    /// Normalised Euclidean length of the change (see the module notes).
    pub normalised_change: f64,
    /// Direct run at the recommended mission (at the range end when not reachable).
    pub result: Evaluation,
    /// Direct run at the failing end of the final bisection bracket, one tolerance short.
    pub just_short: Option<Evaluation>,
    /// The monotonicity check of a single-parameter bracket.
    pub monotonicity: Option<MonotonicityCheck>,
    /// Sweeps this recommendation cost.
    pub evaluations: usize,
    /// Human note ("already meets the target", "no room in the operating range", ...).
    pub note: String,
}

/// Everything [`design`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignReport {
    /// Direct run of the mission as given.
    pub start: Evaluation,
    /// The deployment target.
    pub target: Target,
    /// The operating ranges the changes stay inside (SI).
    pub ranges: OperatingRanges,
    /// Single-parameter recommendations (speed, tension, mass) and then the combined one.
    pub recommendations: Vec<Recommendation>,
}

fn validate_mission(m: &DimMission) -> Result<(), DesignError> {
    m.validate().map_err(|e| match e {
        tetherdyn_models::short::MissionError::OutOfRange {
            field,
            allowed,
            value,
        } => DesignError::OutOfRange {
            field,
            allowed,
            value,
        },
    })
}

/// Counts sweeps and evaluates missions.
struct Evaluator<'a> {
    deployer: &'a Deployer,
    target: &'a Target,
    opts: &'a DesignOptions,
    count: usize,
}

impl Evaluator<'_> {
    fn eval(&mut self, m: &DimMission) -> Evaluation {
        self.count += 1;
        evaluate(m, self.deployer, self.target, self.opts)
    }

    fn metric(&self, e: &Evaluation) -> f64 {
        match self.target {
            Target::Pfd { .. } => e.pfd,
            Target::Ad { .. } => e.ad,
        }
    }
}

/// The favourable bracket of a single parameter: (the start moved into the range, range end).
/// `None` when the current value already lies at or beyond the favourable end (no favourable
/// move exists). The two ends coincide for a one-point range [x, x] with the start on the
/// unfavourable side of it (moving to x is then the only, and a favourable, change).
fn bracket(p: Parameter, x0: f64, r: Range) -> Option<(f64, f64)> {
    let (lo, end) = if p.direction() > 0.0 {
        (x0.max(r.min), r.max)
    } else {
        (x0.min(r.max), r.min)
    };
    if p.direction() * (end - x0) <= 0.0 {
        None
    } else {
        Some((lo, end))
    }
}

/// The just-short run of a change whose failing end is the start itself: none when the start
/// meets the target (then nothing "short" of the change fails).
fn start_if_failing(start: &Evaluation) -> Option<Evaluation> {
    (!start.meets).then(|| start.clone())
}

fn single(ev: &mut Evaluator, start: &Evaluation, p: Parameter, ranges: &OperatingRanges) -> Recommendation {
    ev.count = 0;
    let base = &start.mission;
    let x0 = p.get(base);
    let r = p.range(ranges);
    let width = r.width();
    let change = |to: f64| ParamChange {
        parameter: p,
        from_si: x0,
        to_si: to,
        unit_si: p.unit_si().into(),
        normalised: if width > 0.0 { (to - x0).abs() / width } else { 0.0 },
    };
    let with = |x: f64| {
        let mut m = base.clone();
        p.set(&mut m, x);
        m
    };
    if start.meets && r.contains(x0) {
        return Recommendation {
            parameter: p,
            reachable: true,
            changes: vec![change(x0)],
            normalised_change: 0.0,
            result: start.clone(),
            just_short: None,
            monotonicity: None,
            evaluations: 0,
            note: "already meets the target; no change needed".into(),
        };
    }
    let Some((lo, end)) = bracket(p, x0, r) else {
        return Recommendation {
            parameter: p,
            reachable: start.meets,
            changes: vec![change(x0)],
            normalised_change: 0.0,
            result: start.clone(),
            just_short: None,
            monotonicity: None,
            evaluations: 0,
            note: format!(
                "{}no room to {} {} inside [{}, {}] {} (at {})",
                if start.meets {
                    "meets the target, but "
                } else {
                    "not reachable within range: "
                },
                if p.direction() > 0.0 { "raise" } else { "lower" },
                p.as_str(),
                fmt_short(p.shown(r.min).0),
                fmt_short(p.shown(r.max).0),
                p.shown(0.0).1,
                p.fmt_shown(x0)
            ),
        };
    };
    if lo == end {
        // A one-point range: the clamped value is the only candidate; run it.
        let e = ev.eval(&with(lo));
        let mono = MonotonicityCheck::from_points(
            vec![(x0, ev.metric(start), start.ad), (lo, ev.metric(&e), e.ad)],
            p.direction(),
        );
        let reachable = e.meets;
        return Recommendation {
            parameter: p,
            reachable,
            changes: vec![change(lo)],
            normalised_change: 0.0,
            note: if reachable {
                format!(
                    "the range is the single value {}, which meets the target",
                    p.fmt_shown(lo)
                )
            } else {
                format!(
                    "not reachable within range: at the single value of the range, {}, {} = {:.2} %",
                    p.fmt_shown(lo),
                    ev.target.name(),
                    ev.metric(&e)
                )
            },
            just_short: if reachable { start_if_failing(start) } else { None },
            result: e,
            monotonicity: Some(mono),
            evaluations: ev.count,
        };
    }
    // Evenly spaced samples of the bracket, the start side first.
    let n = ev.opts.monotonicity_samples;
    let xs: Vec<f64> = (0..n)
        .map(|i| {
            if i == n - 1 {
                end
            } else {
                lo + (end - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect();
    let mut evals: Vec<Evaluation> = xs.iter().map(|&x| ev.eval(&with(x))).collect();
    let mut points: Vec<(f64, f64, f64)> = xs
        .iter()
        .zip(&evals)
        .map(|(&x, e)| (x, ev.metric(e), e.ad))
        .collect();
    let first = evals.iter().position(|e| e.meets);
    let rec = match first {
        None => {
            let last = evals.pop().expect("samples");
            Recommendation {
                parameter: p,
                reachable: false,
                changes: vec![change(end)],
                normalised_change: change(end).normalised,
                note: format!(
                    "not reachable within range: at the range end {} {} = {:.2} %",
                    p.fmt_shown(end),
                    ev.target.name(),
                    ev.metric(&last)
                ),
                result: last,
                just_short: None,
                monotonicity: None,
                evaluations: 0,
            }
        }
        Some(0) => {
            // Only when the start lies outside the range: the first value inside meets.
            let e = evals.swap_remove(0);
            Recommendation {
                parameter: p,
                reachable: true,
                changes: vec![change(lo)],
                normalised_change: change(lo).normalised,
                note: if start.meets {
                    "the start meets the target but lies outside the operating range; the nearest \
                     value inside it meets too"
                        .into()
                } else {
                    "the nearest value inside the operating range already meets the target (the \
                     start, outside it, does not)"
                        .into()
                },
                result: e,
                just_short: start_if_failing(start),
                monotonicity: None,
                evaluations: 0,
            }
        }
        Some(i) => {
            let tol = ev.opts.tol_fraction * width;
            let (mut a, mut b) = (xs[i - 1], xs[i]);
            let mut ea = evals[i - 1].clone();
            let mut eb = evals[i].clone();
            while (b - a).abs() > tol {
                let mid = 0.5 * (a + b);
                let em = ev.eval(&with(mid));
                points.push((mid, ev.metric(&em), em.ad));
                if em.meets {
                    b = mid;
                    eb = em;
                } else {
                    a = mid;
                    ea = em;
                }
            }
            Recommendation {
                parameter: p,
                reachable: true,
                changes: vec![change(b)],
                normalised_change: change(b).normalised,
                note: {
                    let (t, unit) = p.shown(tol);
                    format!("bisection to {t:.3e} {unit}")
                },
                result: eb,
                just_short: Some(ea),
                monotonicity: None,
                evaluations: 0,
            }
        }
    };
    let mono = MonotonicityCheck::from_points(points, p.direction());
    let mut rec = rec;
    if !mono.monotone {
        rec.note.push_str(&format!(
            "; WARNING: {} is not monotone in {} on the bracket (largest drop {:.3} pp)",
            ev.target.name(),
            p.as_str(),
            mono.worst_drop_pp
        ));
    } else if !mono.ad_monotone {
        rec.note.push_str(&format!(
            "; note: AD is not monotone in {} on the bracket",
            p.as_str()
        ));
    }
    rec.monotonicity = Some(mono);
    rec.evaluations = ev.count;
    rec
}

/// All (i_1..i_d) >= 0 with sum n, as normalised direction vectors.
fn simplex_lattice(d: usize, n: usize) -> Vec<Vec<f64>> {
    fn rec(d: usize, left: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if d == 1 {
            cur.push(left);
            out.push(cur.clone());
            cur.pop();
            return;
        }
        for i in (0..=left).rev() {
            cur.push(i);
            rec(d - 1, left - i, cur, out);
            cur.pop();
        }
    }
    let mut out = Vec::new();
    rec(d, n, &mut Vec::new(), &mut out);
    out.into_iter()
        .map(|v| {
            let norm = v.iter().map(|&x| (x * x) as f64).sum::<f64>().sqrt();
            v.iter().map(|&x| x as f64 / norm).collect()
        })
        .collect()
}

fn combined(ev: &mut Evaluator, start: &Evaluation, ranges: &OperatingRanges) -> Recommendation {
    ev.count = 0;
    let base = &start.mission;
    // Every parameter with a favourable move: (parameter, start inside the range, range end).
    let brackets: Vec<(Parameter, f64, f64)> = SINGLE
        .iter()
        .filter_map(|&p| bracket(p, p.get(base), p.range(ranges)).map(|(lo, end)| (p, lo, end)))
        .collect();
    // The common origin of all rays: the start with each of those moved into its range.
    let mut origin = base.clone();
    for &(p, lo, _) in &brackets {
        p.set(&mut origin, lo);
    }
    // Parameters a ray can move: (parameter, start inside the range, width, room normalised).
    let movable: Vec<(Parameter, f64, f64, f64)> = brackets
        .iter()
        .filter_map(|&(p, lo, end)| {
            let w = p.range(ranges).width();
            (w > 0.0 && end != lo).then_some((p, lo, w, (end - lo).abs() / w))
        })
        .collect();
    let at = |s: f64, dir: &[f64]| {
        let mut m = origin.clone();
        for (k, &(p, lo, w, _)) in movable.iter().enumerate() {
            p.set(&mut m, lo + p.direction() * s * dir[k] * w);
        }
        m
    };
    let cost = |m: &DimMission| {
        SINGLE
            .iter()
            .map(|p| {
                let w = p.range(ranges).width();
                if w > 0.0 {
                    ((p.get(m) - p.get(base)) / w).powi(2)
                } else {
                    0.0
                }
            })
            .sum::<f64>()
            .sqrt()
    };
    let changes = |m: &DimMission| -> Vec<ParamChange> {
        SINGLE
            .iter()
            .filter(|p| p.get(m) != p.get(base))
            .map(|&p| {
                let w = p.range(ranges).width();
                ParamChange {
                    parameter: p,
                    from_si: p.get(base),
                    to_si: p.get(m),
                    unit_si: p.unit_si().into(),
                    normalised: if w > 0.0 {
                        (p.get(m) - p.get(base)).abs() / w
                    } else {
                        0.0
                    },
                }
            })
            .collect()
    };
    let recommendation =
        |reachable: bool, result: Evaluation, just_short: Option<Evaluation>, note: String, count: usize| {
            Recommendation {
                parameter: Parameter::Combined,
                reachable,
                changes: changes(&result.mission),
                normalised_change: cost(&result.mission),
                result,
                just_short,
                monotonicity: None,
                evaluations: count,
                note,
            }
        };
    if origin == *base {
        if start.meets {
            return recommendation(
                true,
                start.clone(),
                None,
                "already meets the target; no change needed".into(),
                0,
            );
        }
        if movable.is_empty() {
            return recommendation(
                false,
                start.clone(),
                None,
                "not reachable within range: no parameter has room to move".into(),
                0,
            );
        }
    }
    // The start moved into the box (a direct run unless nothing moved).
    let near = if origin == *base {
        start.clone()
    } else {
        ev.eval(&origin)
    };
    if near.meets {
        let note = if start.meets {
            "the start meets the target but lies outside the operating ranges; the nearest mission \
             inside them meets too"
        } else {
            "the nearest mission inside the operating ranges already meets the target (the start, \
             outside them, does not)"
        };
        let count = ev.count;
        return recommendation(true, near, start_if_failing(start), note.into(), count);
    }
    if movable.is_empty() {
        let count = ev.count;
        return recommendation(
            false,
            near,
            None,
            "not reachable within range: the nearest mission inside the (one-point) ranges fails and \
             no parameter has room to move"
                .into(),
            count,
        );
    }
    let dirs = simplex_lattice(movable.len(), ev.opts.combined_lattice);
    let mut best: Option<(f64, Evaluation, Evaluation)> = None;
    let mut best_dir: Vec<f64> = Vec::new();
    let mut best_mono: Option<MonotonicityCheck> = None;
    let mut best_far: Option<(f64, Evaluation, MonotonicityCheck)> = None;
    let mut non_monotone_rays = 0;
    let near_point = (0.0, ev.metric(&near), near.ad);
    let n_coarse = ev.opts.combined_lattice;
    // Coarse lattice, then a 4x finer lattice within one coarse step of the best direction.
    let mut n_rays = 0;
    for pass in 0..2 {
        let list: Vec<Vec<f64>> = if pass == 0 {
            dirs.clone()
        } else {
            if best.is_none() || movable.len() < 2 {
                break;
            }
            let cos_step = (std::f64::consts::FRAC_PI_2 / n_coarse as f64).cos();
            simplex_lattice(movable.len(), 4 * n_coarse)
                .into_iter()
                .filter(|d| {
                    let dot: f64 = d.iter().zip(&best_dir).map(|(x, y)| x * y).sum();
                    dot >= cos_step - 1e-12 && !dirs.iter().any(|c| c == d)
                })
                .collect()
        };
        for dir in &list {
            n_rays += 1;
            // Ray length to the box boundary.
            let s_max = movable
                .iter()
                .zip(dir)
                .filter(|(_, &d)| d > 0.0)
                .map(|(&(_, _, _, room), &d)| room / d)
                .fold(f64::INFINITY, f64::min);
            let far = ev.eval(&at(s_max, dir));
            // Every run along the ray, ordered by the distance s from the origin.
            let mut points = vec![near_point, (s_max, ev.metric(&far), far.ad)];
            if !far.meets {
                let mono = MonotonicityCheck::from_points(points, 1.0);
                non_monotone_rays += usize::from(!mono.monotone);
                let m = ev.metric(&far);
                if best_far.as_ref().is_none_or(|(bm, _, _)| m > *bm) {
                    best_far = Some((m, far, mono));
                }
                continue;
            }
            let (mut a, mut b) = (0.0, s_max);
            let (mut ea, mut eb) = (near.clone(), far);
            while b - a > ev.opts.tol_fraction {
                let mid = 0.5 * (a + b);
                let em = ev.eval(&at(mid, dir));
                points.push((mid, ev.metric(&em), em.ad));
                if em.meets {
                    b = mid;
                    eb = em;
                } else {
                    a = mid;
                    ea = em;
                }
            }
            let mono = MonotonicityCheck::from_points(points, 1.0);
            non_monotone_rays += usize::from(!mono.monotone);
            let c = cost(&eb.mission);
            if best.as_ref().is_none_or(|(bc, _, _)| c < *bc) {
                best = Some((c, eb, ea));
                best_dir = dir.clone();
                best_mono = Some(mono);
            }
        }
    }
    let warning = if non_monotone_rays > 0 {
        format!(
            "; WARNING: {} decreases along {non_monotone_rays} of the {n_rays} rays",
            ev.target.name()
        )
    } else {
        String::new()
    };
    let count = ev.count;
    let mut rec = match best {
        Some((_, e, short)) => recommendation(
            true,
            e,
            Some(short),
            format!(
                "smallest normalised change over {} ray directions in the {}-parameter box{warning}",
                n_rays,
                movable.len()
            ),
            count,
        ),
        None => {
            let (_, far, mono) = best_far.expect("at least one direction");
            best_mono = Some(mono);
            recommendation(
                false,
                far,
                None,
                format!(
                    "not reachable within range: no corner or edge of the operating box meets the \
                     target{warning}"
                ),
                count,
            )
        }
    };
    rec.monotonicity = best_mono;
    rec
}

/// Every corner of the operating ranges must be a valid mission at this altitude and length
/// (finite scales, T~0 and L~'0 in the engine's range): an error names the range flag.
fn validate_corners(ranges: &OperatingRanges, base: &DimMission) -> Result<(), DesignError> {
    for &t in &[ranges.tension_n.min, ranges.tension_n.max] {
        for &m in &[ranges.mass_kg.min, ranges.mass_kg.max] {
            for &v in &[ranges.speed_m_s.min, ranges.speed_m_s.max] {
                let c = DimMission {
                    tension_n: t,
                    mass_kg: m,
                    speed_m_s: v,
                    ..base.clone()
                };
                if let Err(tetherdyn_models::short::MissionError::OutOfRange { field, allowed, .. }) =
                    c.validate()
                {
                    let (flag, value) = match field {
                        "tension" => ("tension-range", t),
                        "mass" => ("mass-range", m),
                        "speed" => ("speed-range", v),
                        other => (other, f64::NAN),
                    };
                    let _ = allowed;
                    return Err(DesignError::OutOfRange {
                        field: flag,
                        allowed: "ends that give valid missions (T~0 = T0/(mbar Lf Omega^2) in [0, 1e6], \
                                  L~'0 = L'0/(Omega Lf) in (0, 1e6], mass <= 1e12 kg)",
                        value,
                    });
                }
            }
        }
    }
    Ok(())
}

/// §2.4.1: for a given mission, the smallest single-parameter changes (raise L'0, lower T0,
/// raise mbar) inside the operating ranges that meet the target, and the best combined change.
pub fn design(
    mission: &DimMission,
    deployer: &Deployer,
    ranges: &OperatingRanges,
    target: &Target,
    opts: &DesignOptions,
) -> Result<DesignReport, DesignError> {
    validate_mission(mission)?;
    deployer.validate()?;
    ranges.validate()?;
    validate_corners(ranges, mission)?;
    target.validate()?;
    opts.validate()?;
    let mut ev = Evaluator {
        deployer,
        target,
        opts,
        count: 0,
    };
    let start = ev.eval(mission);
    let mut recommendations: Vec<Recommendation> = SINGLE
        .iter()
        .map(|&p| single(&mut ev, &start, p, ranges))
        .collect();
    recommendations.push(combined(&mut ev, &start, ranges));
    Ok(DesignReport {
        start,
        target: *target,
        ranges: *ranges,
        recommendations,
    })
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

/// Input of [`identify`]: the mission parameters, the deployer and the operating ranges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IdentifyInput {
    /// Orbital altitude h of the centre of mass, in m.
    pub altitude_m: f64,
    /// Tether length Lf, in m.
    pub length_m: f64,
    /// The central body.
    pub body: Body,
    /// The deployer's tension law (dimensional).
    pub deployer: Deployer,
    /// Operating ranges of T0, mbar and L'0 (SI).
    pub ranges: OperatingRanges,
    /// The deployment target.
    pub target: Target,
}

/// Settings of [`identify`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IdentifyOptions {
    /// Sub-grid rows (T~0 values).
    pub n_tension: usize,
    /// Sub-grid columns (L~'0 values).
    pub n_speed: usize,
    /// At most this many designs are returned.
    pub max_designs: usize,
    /// The IPs of every sweep.
    pub grid: IpGrid,
    /// Numerical settings of every sweep.
    pub sweep: SweepOptions,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        IdentifyOptions {
            n_tension: 15,
            n_speed: 15,
            max_designs: 5,
            grid: IpGrid::default(),
            sweep: SweepOptions::default(),
        }
    }
}

/// The nondimensional ranges spanned by the operating ranges.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NdRanges {
    /// [T0min / (mbar_max Lf Omega^2), T0max / (mbar_min Lf Omega^2)].
    pub nd_tension: Range,
    /// [L'0min, L'0max] / (Omega Lf).
    pub nd_speed: Range,
}

/// A concrete dimensional design found by [`identify`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Deployer friction tension T0, in N (rounded to 0.01 mN).
    pub tension_n: f64,
    /// Effective mass mbar, in kg (rounded to 1 g).
    pub mass_kg: f64,
    /// Initial separation velocity L'0, in m/s (rounded to 1 mm/s).
    pub speed_m_s: f64,
    /// T~0 of the sub-grid point it realises, nondimensional.
    pub grid_nd_tension: f64,
    /// L~'0 of the sub-grid point it realises, nondimensional.
    pub grid_nd_speed: f64,
    /// Distance to the nearest failing sub-grid point, normalised coordinates (module notes).
    pub margin: f64,
    /// Direct run of the (rounded) dimensional design.
    pub verified: Evaluation,
}

/// The best sub-grid point by the target metric, realised and run directly; it answers "how
/// close did the ranges get" when no design meets the target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BestPoint {
    /// Deployer friction tension T0 of the realising design, in N (rounded to 0.01 mN).
    pub tension_n: f64,
    /// Effective mass mbar of the realising design, in kg (rounded to 1 g).
    pub mass_kg: f64,
    /// Initial separation velocity L'0 of the realising design, in m/s (rounded to 1 mm/s).
    pub speed_m_s: f64,
    /// The sub-grid point and its AD/PFD.
    pub grid: SubGridPoint,
    /// Direct run of the (rounded) dimensional design realising it.
    pub verified: Evaluation,
}

impl DesignReport {
    /// IP runs whose integration failed, over every evaluation of the report.
    pub fn failed_runs(&self) -> usize {
        self.start.failed
            + self
                .recommendations
                .iter()
                .map(|r| r.result.failed + r.just_short.as_ref().map_or(0, |e| e.failed))
                .sum::<usize>()
    }
}

impl IdentifyReport {
    /// IP runs whose integration failed, over the sub-grid and every direct run.
    pub fn failed_runs(&self) -> usize {
        self.subgrid.points.iter().map(|p| p.failed).sum::<usize>()
            + self.designs.iter().map(|d| d.verified.failed).sum::<usize>()
            + self.best.verified.failed
    }
}

/// Everything [`identify`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IdentifyReport {
    /// The nondimensional ranges spanned by the operating ranges (eq. 2.10).
    pub nd_ranges: NdRanges,
    /// AD and PFD over the nondimensional ranges.
    pub subgrid: SubGrid,
    /// Sub-grid points meeting the target.
    pub n_meeting: usize,
    /// Designs ranked by margin (largest first), each verified by a direct run.
    pub designs: Vec<Design>,
    /// Candidates whose direct run of the rounded design missed the target (dropped).
    pub rejected_on_verification: usize,
    /// The sub-grid point with the highest target metric (ties: higher AD, then lower T~0),
    /// realised and run directly, whether or not it meets the target.
    pub best: BestPoint,
}

/// The dimensional mission realising (T~0, L~'0) inside the ranges: the largest feasible mbar
/// (least sensitive to k~ for the quadratic law; the dissertation's choice of 17.5 kg), then T0 and
/// L'0 from eq. 2.10, rounded to 0.01 mN, 1 g and 1 mm/s and kept inside the ranges.
fn realise(input: &IdentifyInput, nd_tension: f64, nd_speed: f64) -> DimMission {
    let w = input.body.orbital_rate(input.altitude_m);
    let ratio = nd_tension * input.length_m * w * w; // T0 / mbar, N/kg
    let r = &input.ranges;
    let m_lo = (r.tension_n.min / ratio).max(r.mass_kg.min);
    let m_hi = (r.tension_n.max / ratio).min(r.mass_kg.max);
    let round_in = |x: f64, q: f64, rg: Range| ((x / q).round() * q).clamp(rg.min, rg.max);
    let mass = round_in(m_hi.max(m_lo), 1e-3, r.mass_kg);
    let tension = round_in(ratio * mass, 1e-5, r.tension_n);
    let speed = round_in(nd_speed * w * input.length_m, 1e-3, r.speed_m_s);
    DimMission {
        tension_n: tension,
        mass_kg: mass,
        speed_m_s: speed,
        altitude_m: input.altitude_m,
        length_m: input.length_m,
        body: input.body.clone(),
    }
}

/// Nondimensional ranges of the operating ranges (eq. 2.10).
pub fn nd_ranges(input: &IdentifyInput) -> NdRanges {
    let w = input.body.orbital_rate(input.altitude_m);
    let lw2 = input.length_m * w * w;
    let r = &input.ranges;
    NdRanges {
        nd_tension: Range::new(
            r.tension_n.min / (r.mass_kg.max * lw2),
            r.tension_n.max / (r.mass_kg.min * lw2),
        ),
        nd_speed: Range::new(
            r.speed_m_s.min / (w * input.length_m),
            r.speed_m_s.max / (w * input.length_m),
        ),
    }
}

/// §2.4.2: the nondimensional ranges spanned by the operating ranges, the AD/PFD sub-grid over
/// them, the region meeting the target, and dimensional designs ranked by margin, each verified.
pub fn identify(input: &IdentifyInput, opts: &IdentifyOptions) -> Result<IdentifyReport, DesignError> {
    check(
        input.altitude_m > 0.0,
        "altitude",
        "a finite number > 0",
        input.altitude_m,
    )?;
    check(
        input.length_m > 0.0,
        "length",
        "a finite number > 0",
        input.length_m,
    )?;
    input.deployer.validate()?;
    input.ranges.validate()?;
    validate_corners(
        &input.ranges,
        &DimMission {
            tension_n: input.ranges.tension_n.min,
            mass_kg: input.ranges.mass_kg.min,
            speed_m_s: input.ranges.speed_m_s.min,
            altitude_m: input.altitude_m,
            length_m: input.length_m,
            body: input.body.clone(),
        },
    )?;
    input.target.validate()?;
    check(
        (1..=200).contains(&opts.n_tension),
        "subgrid-points",
        "in [1, 200]",
        opts.n_tension as f64,
    )?;
    check(
        (1..=200).contains(&opts.n_speed),
        "subgrid-points",
        "in [1, 200]",
        opts.n_speed as f64,
    )?;
    let nr = nd_ranges(input);
    // A one-point nondimensional range is one sub-grid row (column), not n identical ones.
    let axis = |r: Range, n: usize| linspace(r.min, r.max, if r.width() > 0.0 { n } else { 1 });
    let ts = axis(nr.nd_tension, opts.n_tension);
    let vs = axis(nr.nd_speed, opts.n_speed);
    // The law at each grid point is that of the design realising it (k~ depends on its mbar).
    let law_at = |t: f64, v: f64| {
        let m = realise(input, t, v);
        match input.deployer {
            Deployer::Constant => TensionLaw::Constant { nd_tension: t },
            Deployer::Quadratic { k_n_s2_per_m2 } => TensionLaw::Quadratic {
                nd_tension: t,
                nd_k: k_n_s2_per_m2 * m.length_m / m.mass_kg,
            },
        }
    };
    let sg = subgrid(&ts, &vs, &law_at, &input.target, &opts.grid, &opts.sweep);
    let norm = |p: &SubGridPoint| {
        let u = if nr.nd_tension.width() > 0.0 {
            (p.nd_tension - nr.nd_tension.min) / nr.nd_tension.width()
        } else {
            0.0
        };
        let v = if nr.nd_speed.width() > 0.0 {
            (p.nd_speed - nr.nd_speed.min) / nr.nd_speed.width()
        } else {
            0.0
        };
        (u, v)
    };
    let failing: Vec<(f64, f64)> = sg.points.iter().filter(|p| !p.meets).map(norm).collect();
    let mut candidates: Vec<(f64, usize)> = sg
        .points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.meets)
        .map(|(i, p)| {
            let (u, v) = norm(p);
            let margin = failing
                .iter()
                .map(|&(fu, fv)| ((u - fu).powi(2) + (v - fv).powi(2)).sqrt())
                .fold(std::f64::consts::SQRT_2, f64::min);
            (margin, i)
        })
        .collect();
    let n_meeting = candidates.len();
    // Largest margin first; ties: higher AD, then lower T~0 (less friction), then grid order.
    candidates.sort_by(|a, b| {
        let (pa, pb) = (&sg.points[a.1], &sg.points[b.1]);
        b.0.total_cmp(&a.0)
            .then(pb.ad.total_cmp(&pa.ad))
            .then(pa.nd_tension.total_cmp(&pb.nd_tension))
            .then(a.1.cmp(&b.1))
    });
    let dopts = DesignOptions {
        grid: opts.grid,
        sweep: opts.sweep,
        ..DesignOptions::default()
    };
    let mut designs = Vec::new();
    let mut rejected = 0;
    for (margin, i) in candidates {
        if designs.len() >= opts.max_designs {
            break;
        }
        let p = &sg.points[i];
        let m = realise(input, p.nd_tension, p.nd_speed);
        let e = evaluate(&m, &input.deployer, &input.target, &dopts);
        if !e.meets {
            rejected += 1;
            continue;
        }
        designs.push(Design {
            tension_n: m.tension_n,
            mass_kg: m.mass_kg,
            speed_m_s: m.speed_m_s,
            grid_nd_tension: p.nd_tension,
            grid_nd_speed: p.nd_speed,
            margin,
            verified: e,
        });
    }
    let metric = |p: &SubGridPoint| match input.target {
        Target::Pfd { .. } => p.pfd,
        Target::Ad { .. } => p.ad,
    };
    let top = sg
        .points
        .iter()
        .min_by(|a, b| {
            metric(b)
                .total_cmp(&metric(a))
                .then(b.ad.total_cmp(&a.ad))
                .then(a.nd_tension.total_cmp(&b.nd_tension))
        })
        .copied()
        .expect("a sub-grid has at least one point");
    let m = realise(input, top.nd_tension, top.nd_speed);
    let best = BestPoint {
        tension_n: m.tension_n,
        mass_kg: m.mass_kg,
        speed_m_s: m.speed_m_s,
        grid: top,
        verified: evaluate(&m, &input.deployer, &input.target, &dopts),
    };
    Ok(IdentifyReport {
        nd_ranges: nr,
        subgrid: sg,
        n_meeting,
        designs,
        rejected_on_verification: rejected,
        best,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplex_lattice_contains_the_axes_and_unit_vectors() {
        let d = simplex_lattice(3, 4);
        assert_eq!(d.len(), 15);
        for v in &d {
            assert!((v.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
        }
        for axis in 0..3 {
            assert!(d.iter().any(|v| v[axis] == 1.0));
        }
        assert_eq!(simplex_lattice(1, 5), vec![vec![1.0]]);
    }

    #[test]
    fn monotonicity_check_orders_along_the_favourable_direction() {
        let m =
            MonotonicityCheck::from_points(vec![(3.0, 10.0, 1.0), (1.0, 30.0, 3.0), (2.0, 20.0, 2.0)], -1.0);
        assert!(m.monotone && m.ad_monotone);
        assert_eq!(m.values_si, vec![3.0, 2.0, 1.0]);
        let m =
            MonotonicityCheck::from_points(vec![(1.0, 10.0, 1.0), (2.0, 5.0, 2.0), (3.0, 20.0, 1.5)], 1.0);
        assert!(!m.monotone && !m.ad_monotone);
        assert_eq!(m.worst_drop_pp, 5.0);
    }

    #[test]
    fn zoom_axis_is_centred() {
        let z = zoom_axis(2.0, 1.25, 5);
        assert!((z[2] - 2.0).abs() < 1e-12);
        assert!((z[0] - 1.6).abs() < 1e-12 && (z[4] - 2.5).abs() < 1e-12);
    }

    #[test]
    fn bracket_moves_into_the_range_and_refuses_without_room() {
        let r = Range::new(0.05, 0.2);
        assert_eq!(bracket(Parameter::Tension, 0.2092, r), Some((0.2, 0.05)));
        assert_eq!(bracket(Parameter::Tension, 0.05, r), None);
        assert_eq!(
            bracket(Parameter::Speed, 2.4, Range::new(3.0, 6.0)),
            Some((3.0, 6.0))
        );
        assert_eq!(bracket(Parameter::Mass, 17.5, Range::new(17.5, 17.5)), None);
        // A one-point range on the unfavourable side of the start is a favourable move.
        let point = Range::new(0.1, 0.1);
        assert_eq!(bracket(Parameter::Tension, 0.2092, point), Some((0.1, 0.1)));
        assert_eq!(bracket(Parameter::Tension, 0.05, point), None);
        assert_eq!(
            bracket(Parameter::Speed, 2.415, Range::new(4.0, 4.0)),
            Some((4.0, 4.0))
        );
    }

    fn summary(ad: f64, full: usize, n: usize) -> Summary {
        Summary {
            ad,
            pfd: 100.0 * full as f64 / n as f64,
            band_counts: [0, 0, 0, n - full, full],
            n_ips: n,
            ..Summary::default()
        }
    }

    #[test]
    fn ad_100_needs_every_ip_fully_deployed() {
        // Two IPs stopping a hair short of Lf: AD within 1e-9 pp of 100, PFD 99.85 %.
        let s = summary(100.0 - 1e-11, 1367, 1369);
        assert!(!Target::Ad { percent: 100.0 }.met(&s));
        assert!(!Target::Pfd { percent: 100.0 }.met(&s));
        assert!(Target::Ad { percent: 99.9 }.met(&s));
        assert!(Target::Pfd { percent: 99.85 }.met(&s));
        let all = summary(100.0, 1369, 1369);
        assert!(Target::Ad { percent: 100.0 }.met(&all));
        assert!(Target::Pfd { percent: 100.0 }.met(&all));
        // PFD on counts: 1366 of 1369 is 99.78 %, below 99.8 %.
        assert!(!Target::Pfd { percent: 99.8 }.met(&summary(99.0, 1366, 1369)));
        assert!(Target::Pfd { percent: 0.0 }.met(&summary(0.0, 0, 1369)));
    }

    #[test]
    fn parameters_are_shown_in_the_units_of_their_flags() {
        assert_eq!(Parameter::Tension.fmt_shown(0.1), "100 mN");
        assert_eq!(Parameter::Tension.fmt_shown(0.2092), "209.2 mN");
        assert_eq!(Parameter::Speed.fmt_shown(2.415), "2.415 m/s");
        assert_eq!(Parameter::Mass.fmt_shown(17.5), "17.5 kg");
    }
}

/// Parses "MIN,MAX" with units (e.g. `50mN,200mN`) into an SI range for `field`: finite, > 0 and
/// MIN <= MAX.
pub fn parse_range(field: &str, text: &str, dim: crate::units::Dim) -> Result<Range, crate::InputError> {
    use crate::error::input;
    use crate::units::Dim;
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        let eg = match dim {
            Dim::Force => "50mN,200mN",
            Dim::Speed => "3m/s,6m/s",
            _ => "10kg,17.5kg",
        };
        return Err(input(format!(
            "{field}: expected MIN,MAX (e.g. {eg}), got '{text}'"
        )));
    }
    let v = |s: &str| crate::units::parse(s, dim).map_err(|e| input(format!("{field}: {e}")));
    let (a, b) = (v(parts[0])?, v(parts[1])?);
    if a <= 0.0 || b <= 0.0 {
        return Err(input(format!("{field}: values must be > 0, got '{text}'")));
    }
    if a > b {
        return Err(input(format!("{field}: MIN must not exceed MAX, got '{text}'")));
    }
    Ok(Range::new(a, b))
}

/// The operating ranges and the target as the user gives them (`design` and `identify`): ranges
/// as "MIN,MAX" text with units, targets in percent.
#[derive(Debug, Clone, Default, PartialEq)]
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
        r.validate().map_err(|e| crate::error::input(e.to_string()))?;
        Ok(r)
    }

    /// The validated target (PFD >= 100 % by default).
    pub fn target(&self) -> Result<Target, crate::InputError> {
        use crate::error::input;
        let t = match (self.target_pfd, self.target_ad) {
            (Some(_), Some(_)) => return Err(input("target-ad: give either --target-pfd or --target-ad")),
            (_, Some(p)) => Target::Ad { percent: p },
            (Some(p), None) => Target::Pfd { percent: p },
            (None, None) => Target::default(),
        };
        t.validate().map_err(|e| input(e.to_string()))?;
        Ok(t)
    }
}

/// Checks that mission `m` can be designed (dimensional, a passive law, a stick-slip brake's
/// static friction at least every T0 the design runs) and returns its dimensional mission,
/// deployer, operating ranges and target.
pub fn design_inputs(
    m: &crate::mission::Resolved,
    req: &RangeRequest,
) -> Result<(DimMission, Deployer, OperatingRanges, Target), crate::InputError> {
    use crate::error::input;
    let Some(dim) = m.dim.clone() else {
        return Err(input(
            "mission: design needs a dimensional mission (tension, mass, speed, altitude, length), \
             not nd-tension/nd-speed",
        ));
    };
    let Some(deployer) = Deployer::from_law(&m.law, dim.mass_kg, dim.length_m) else {
        return Err(input(
            "law: design works with the passive laws constant and quadratic",
        ));
    };
    let ranges = req.ranges(Range::new(dim.mass_kg, dim.mass_kg))?;
    let target = req.target()?;
    if let Some(f) = m.static_friction_n {
        // Design lowers T0 from the start (moved into the range first): the largest T0 it runs.
        let t0 = dim.tension_n.clamp(ranges.tension_n.min, ranges.tension_n.max);
        if f < t0 {
            return Err(input(format!(
                "static-friction: must be >= the largest T0 design runs ({} mN, the start moved into tension-range), got {} mN",
                crate::mission::fmt_num(t0 * 1e3),
                crate::mission::fmt_num(f * 1e3)
            )));
        }
    }
    Ok((dim, deployer, ranges, target))
}

/// An identification as the user gives it (`identify`): the law (and, from a mission file, h,
/// Lf, the constants and a design to evaluate) as a [`crate::mission::MissionInput`], overrides of
/// h, Lf and the constants, the operating ranges and target, and the sub-grid's size.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IdentifyRequest {
    /// The deployer law and, when `from_file`, the file's mission.
    pub mission: crate::mission::MissionInput,
    /// Whether `mission` came from a mission file: then its h, Lf and constants are the defaults
    /// and its T0, mbar and L'0 are evaluated as the file's design.
    pub from_file: bool,
    /// Orbital altitude h [default: 1200 km, the §2.4.2 mission; or the file's].
    pub altitude: Option<String>,
    /// Tether length Lf [default: 3 km; or the file's].
    pub length: Option<String>,
    /// Constants set: earth (default; or the file's) or mantri2007.
    pub constants: Option<String>,
    /// Operating ranges and target (default mass range [10, 17.5] kg).
    pub ranges: RangeRequest,
    /// Sub-grid points per axis, in [2, 61] [default: 15].
    pub subgrid_points: Option<usize>,
    /// Designs to report, in [1, 1000] [default: 5].
    pub designs: Option<usize>,
}

/// A validated identification: the library's input, the brake, the sub-grid size and the file's
/// design (moved to this h, Lf and constants) when a mission file was given.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyPlan {
    /// The identification input.
    pub input: IdentifyInput,
    /// The brake at L' = 0 of the law.
    pub brake: tetherdyn_models::short::Brake,
    /// Sub-grid points per axis.
    pub points: usize,
    /// Designs to report.
    pub designs: usize,
    /// The mission file's own design at this h, Lf and constants, to evaluate.
    pub file_design: Option<DimMission>,
    /// The name of the constants set used (earth or mantri2007).
    pub constants: String,
}

impl IdentifyRequest {
    /// Validates the request (law, h, Lf, constants, ranges, target, sizes, brake).
    pub fn plan(&self) -> Result<IdentifyPlan, crate::InputError> {
        use crate::error::input;
        let length = |field: &str, text: &str| -> Result<f64, crate::InputError> {
            let v = crate::units::parse(text, crate::units::Dim::Length)
                .map_err(|e| input(format!("{field}: {e}")))?;
            if v <= 0.0 {
                return Err(input(format!("{field}: must be > 0, got '{text}'")));
            }
            Ok(v)
        };
        let mut mi = self.mission.clone();
        if mi.law.is_none() && mi.friction_k.is_some() {
            // identify's shorthand: friction-k alone means the quadratic law.
            mi.law = Some("quadratic".into());
        }
        if let Some(c) = &self.constants {
            mi.constants = Some(c.clone());
        }
        let resolved = mi.resolve_sweepable()?;
        if resolved.static_friction_n.is_some() {
            return Err(input(
                "static-friction: identify maps nondimensional ranges, where a fixed force in N is no fixed T~s; give nd-static-friction or leave it at the default (Ts = T0 at every point)",
            ));
        }
        let Some(dim) = resolved.dim else {
            return Err(input(
                "mission: identify needs a dimensional mission file (altitude and length)",
            ));
        };
        let Some(deployer) = Deployer::from_law(&resolved.law, dim.mass_kg, dim.length_m) else {
            return Err(input(
                "law: identify works with the passive laws constant and quadratic",
            ));
        };
        let file = self.from_file.then_some(dim);
        let mut altitude_m = file.as_ref().map_or(1.2e6, |d| d.altitude_m);
        let mut length_m = file.as_ref().map_or(3000.0, |d| d.length_m);
        if let Some(a) = &self.altitude {
            altitude_m = length("altitude", a)?;
        }
        if let Some(l) = &self.length {
            length_m = length("length", l)?;
        }
        let constants = self.constants.clone().unwrap_or_else(|| {
            file.as_ref().map_or("earth".to_string(), |d| {
                if d.body.name == "earth" {
                    "earth".into()
                } else {
                    "mantri2007".into()
                }
            })
        });
        let body = crate::mission::constants_body(&constants)?;
        let ranges = self.ranges.ranges(Range::new(10.0, 17.5))?;
        let target = self.ranges.target()?;
        let points = self.subgrid_points.unwrap_or(15);
        if !(2..=61).contains(&points) {
            return Err(input(format!("subgrid-points: must be in [2, 61], got {points}")));
        }
        let designs = self.designs.unwrap_or(5);
        if !(1..=1000).contains(&designs) {
            return Err(input(format!("designs: must be in [1, 1000], got {designs}")));
        }
        let input_ = IdentifyInput {
            altitude_m,
            length_m,
            body: body.clone(),
            deployer,
            ranges,
            target,
        };
        if let tetherdyn_models::short::Brake::StickSlip {
            nd_static_friction: Some(ts),
        } = resolved.brake
        {
            let top = nd_ranges(&input_).nd_tension.max;
            if ts < top {
                return Err(input(format!(
                    "nd-static-friction: must be >= the largest T~0 of the ranges ({}), got {ts}",
                    crate::mission::fmt_num(top)
                )));
            }
        }
        let file_design = file.map(|d| DimMission {
            altitude_m,
            length_m,
            body,
            ..d
        });
        Ok(IdentifyPlan {
            input: input_,
            brake: resolved.brake,
            points,
            designs,
            file_design,
            constants,
        })
    }
}
