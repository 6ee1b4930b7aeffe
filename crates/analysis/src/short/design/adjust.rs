//! Adjusting a given mission until it meets a deployment target (§2.4.1, [`design`]): the smallest
//! single-parameter changes and the best combined change (assumptions in the parent module).

use serde::{Deserialize, Serialize};
use tetherdyn_models::short::DimMission;

use super::*;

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
        tetherdyn_models::short::MissionError::Range(r) => DesignError::Range(r),
        other => DesignError::Range(tetherdyn_numerics::RangeError::new("mission", "valid", other)),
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

/// One parameter's line of changes from the start: the start's value, the range's width and the
/// mission with another value.
struct Line<'a> {
    p: Parameter,
    x0: f64,
    width: f64,
    base: &'a DimMission,
}

impl Line<'_> {
    /// The change from the start's value to `to`.
    fn change(&self, to: f64) -> ParamChange {
        ParamChange {
            parameter: self.p,
            from_si: self.x0,
            to_si: to,
            unit_si: self.p.unit_si().into(),
            normalised: if self.width > 0.0 {
                (to - self.x0).abs() / self.width
            } else {
                0.0
            },
        }
    }

    /// The start's mission with the value `x`.
    fn with(&self, x: f64) -> DimMission {
        let mut m = self.base.clone();
        self.p.set(&mut m, x);
        m
    }
}

fn single(ev: &mut Evaluator, start: &Evaluation, p: Parameter, ranges: &OperatingRanges) -> Recommendation {
    ev.count = 0;
    let base = &start.mission;
    let x0 = p.get(base);
    let r = p.range(ranges);
    let line = Line {
        p,
        x0,
        width: r.width(),
        base,
    };
    let change = |to: f64| line.change(to);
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
        return no_room(start, &line, r);
    };
    if lo == end {
        return one_point(ev, start, &line, lo);
    }
    search(ev, start, &line, lo, end)
}

/// No room to move the parameter inside its range.
fn no_room(start: &Evaluation, line: &Line, r: Range) -> Recommendation {
    let (p, x0) = (line.p, line.x0);
    let change = |to: f64| line.change(to);
    Recommendation {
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
    }
}

/// A one-point range: the clamped value is the only candidate; run it.
fn one_point(ev: &mut Evaluator, start: &Evaluation, line: &Line, lo: f64) -> Recommendation {
    let (p, x0) = (line.p, line.x0);
    let change = |to: f64| line.change(to);
    let with = |x: f64| line.with(x);
    let e = ev.eval(&with(lo));
    let mono = MonotonicityCheck::from_points(
        vec![(x0, ev.metric(start), start.ad), (lo, ev.metric(&e), e.ad)],
        p.direction(),
    );
    let reachable = e.meets;
    Recommendation {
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
    }
}

/// Samples the bracket [lo, end] (checking monotonicity on the way), then bisects to the
/// smallest change that meets the target.
fn search(ev: &mut Evaluator, start: &Evaluation, line: &Line, lo: f64, end: f64) -> Recommendation {
    let p = line.p;
    let change = |to: f64| line.change(to);
    let with = |x: f64| line.with(x);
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
        Some(i) => bisect(ev, line, (&xs, &evals), i, &mut points),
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

/// Bisects between the failing sample `i - 1` and the first meeting sample `i` down to the
/// tolerance, recording every run in `points`.
fn bisect(
    ev: &mut Evaluator,
    line: &Line,
    samples: (&[f64], &[Evaluation]),
    i: usize,
    points: &mut Vec<(f64, f64, f64)>,
) -> Recommendation {
    let (p, width) = (line.p, line.width);
    let (xs, evals) = samples;
    let change = |to: f64| line.change(to);
    let with = |x: f64| line.with(x);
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

/// The combined search's box: the start, the ranges, the common origin of the rays (the start
/// with each parameter moved into its range) and the parameters a ray can move: (parameter,
/// start inside the range, width, room normalised).
struct Combo<'a> {
    base: &'a DimMission,
    ranges: &'a OperatingRanges,
    origin: DimMission,
    movable: Vec<(Parameter, f64, f64, f64)>,
}

impl Combo<'_> {
    /// The mission at distance `s` from the origin along `dir`.
    fn at(&self, s: f64, dir: &[f64]) -> DimMission {
        let mut m = self.origin.clone();
        for (k, &(p, lo, w, _)) in self.movable.iter().enumerate() {
            p.set(&mut m, lo + p.direction() * s * dir[k] * w);
        }
        m
    }

    /// The normalised length of the change from the start to `m`.
    fn cost(&self, m: &DimMission) -> f64 {
        SINGLE
            .iter()
            .map(|p| {
                let w = p.range(self.ranges).width();
                if w > 0.0 {
                    ((p.get(m) - p.get(self.base)) / w).powi(2)
                } else {
                    0.0
                }
            })
            .sum::<f64>()
            .sqrt()
    }

    /// Every parameter changed from the start to `m`.
    fn changes(&self, m: &DimMission) -> Vec<ParamChange> {
        let base = self.base;
        SINGLE
            .iter()
            .filter(|p| p.get(m) != p.get(base))
            .map(|&p| {
                let w = p.range(self.ranges).width();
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
    }

    /// The combined recommendation leading to `result`.
    fn recommendation(
        &self,
        reachable: bool,
        result: Evaluation,
        just_short: Option<Evaluation>,
        note: String,
        count: usize,
    ) -> Recommendation {
        Recommendation {
            parameter: Parameter::Combined,
            reachable,
            changes: self.changes(&result.mission),
            normalised_change: self.cost(&result.mission),
            result,
            just_short,
            monotonicity: None,
            evaluations: count,
            note,
        }
    }
}

/// What the rays found: the cheapest change meeting the target (cost, result, one tolerance
/// short) with its direction and monotonicity check, the best failing ray end, the counts.
#[derive(Default)]
struct Rays {
    best: Option<(f64, Evaluation, Evaluation)>,
    best_dir: Vec<f64>,
    best_mono: Option<MonotonicityCheck>,
    best_far: Option<(f64, Evaluation, MonotonicityCheck)>,
    non_monotone_rays: usize,
    n_rays: usize,
}

impl Rays {
    /// Runs the ray `dir` from the origin (`near`, its run) to the box boundary, bisecting to
    /// the target where the far end meets it.
    fn try_ray(&mut self, ev: &mut Evaluator, cb: &Combo, dir: &[f64], near: &Evaluation) {
        self.n_rays += 1;
        let near_point = (0.0, ev.metric(near), near.ad);
        // Ray length to the box boundary.
        let s_max = cb
            .movable
            .iter()
            .zip(dir)
            .filter(|(_, &d)| d > 0.0)
            .map(|(&(_, _, _, room), &d)| room / d)
            .fold(f64::INFINITY, f64::min);
        let far = ev.eval(&cb.at(s_max, dir));
        // Every run along the ray, ordered by the distance s from the origin.
        let mut points = vec![near_point, (s_max, ev.metric(&far), far.ad)];
        if !far.meets {
            let mono = MonotonicityCheck::from_points(points, 1.0);
            self.non_monotone_rays += usize::from(!mono.monotone);
            let m = ev.metric(&far);
            if self.best_far.as_ref().is_none_or(|(bm, _, _)| m > *bm) {
                self.best_far = Some((m, far, mono));
            }
            return;
        }
        let (mut a, mut b) = (0.0, s_max);
        let (mut ea, mut eb) = (near.clone(), far);
        while b - a > ev.opts.tol_fraction {
            let mid = 0.5 * (a + b);
            let em = ev.eval(&cb.at(mid, dir));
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
        self.non_monotone_rays += usize::from(!mono.monotone);
        let c = cb.cost(&eb.mission);
        if self.best.as_ref().is_none_or(|(bc, _, _)| c < *bc) {
            self.best = Some((c, eb, ea));
            self.best_dir = dir.to_vec();
            self.best_mono = Some(mono);
        }
    }

    /// The coarse lattice of directions, then a 4x finer lattice within one coarse step of the
    /// best direction.
    fn search(ev: &mut Evaluator, cb: &Combo, near: &Evaluation) -> Rays {
        let mut rays = Rays::default();
        let n_coarse = ev.opts.combined_lattice;
        let dirs = simplex_lattice(cb.movable.len(), n_coarse);
        for dir in &dirs {
            rays.try_ray(ev, cb, dir, near);
        }
        if rays.best.is_none() || cb.movable.len() < 2 {
            return rays;
        }
        let cos_step = (std::f64::consts::FRAC_PI_2 / n_coarse as f64).cos();
        let fine: Vec<Vec<f64>> = simplex_lattice(cb.movable.len(), 4 * n_coarse)
            .into_iter()
            .filter(|d| {
                let dot: f64 = d.iter().zip(&rays.best_dir).map(|(x, y)| x * y).sum();
                dot >= cos_step - 1e-12 && !dirs.iter().any(|c| c == d)
            })
            .collect();
        for dir in &fine {
            rays.try_ray(ev, cb, dir, near);
        }
        rays
    }
}

/// The combined box around the start: the brackets moved into the ranges.
fn combo<'a>(base: &'a DimMission, ranges: &'a OperatingRanges) -> Combo<'a> {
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
    let movable = brackets
        .iter()
        .filter_map(|&(p, lo, end)| {
            let w = p.range(ranges).width();
            (w > 0.0 && end != lo).then_some((p, lo, w, (end - lo).abs() / w))
        })
        .collect();
    Combo {
        base,
        ranges,
        origin,
        movable,
    }
}

/// The answer when no ray search is needed (or possible), else `Err(near)`: the run of the start
/// moved into the box, where the rays begin.
fn combined_without_search(
    ev: &mut Evaluator,
    start: &Evaluation,
    cb: &Combo,
) -> Result<Recommendation, Box<Evaluation>> {
    let base = cb.base;
    if cb.origin == *base {
        if start.meets {
            return Ok(cb.recommendation(
                true,
                start.clone(),
                None,
                "already meets the target; no change needed".into(),
                0,
            ));
        }
        if cb.movable.is_empty() {
            return Ok(cb.recommendation(
                false,
                start.clone(),
                None,
                "not reachable within range: no parameter has room to move".into(),
                0,
            ));
        }
    }
    // The start moved into the box (a direct run unless nothing moved).
    let near = if cb.origin == *base {
        start.clone()
    } else {
        ev.eval(&cb.origin)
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
        return Ok(cb.recommendation(true, near, start_if_failing(start), note.into(), count));
    }
    if cb.movable.is_empty() {
        let count = ev.count;
        return Ok(cb.recommendation(
            false,
            near,
            None,
            "not reachable within range: the nearest mission inside the (one-point) ranges fails and \
             no parameter has room to move"
                .into(),
            count,
        ));
    }
    Err(Box::new(near))
}

fn combined(ev: &mut Evaluator, start: &Evaluation, ranges: &OperatingRanges) -> Recommendation {
    ev.count = 0;
    let cb = combo(&start.mission, ranges);
    let near = match combined_without_search(ev, start, &cb) {
        Ok(rec) => return rec,
        Err(near) => *near,
    };
    let rays = Rays::search(ev, &cb, &near);
    let (n_rays, non_monotone_rays) = (rays.n_rays, rays.non_monotone_rays);
    let mut best_mono = rays.best_mono;
    let warning = if non_monotone_rays > 0 {
        format!(
            "; WARNING: {} decreases along {non_monotone_rays} of the {n_rays} rays",
            ev.target.name()
        )
    } else {
        String::new()
    };
    let count = ev.count;
    let mut rec = match rays.best {
        Some((_, e, short)) => cb.recommendation(
            true,
            e,
            Some(short),
            format!(
                "smallest normalised change over {} ray directions in the {}-parameter box{warning}",
                n_rays,
                cb.movable.len()
            ),
            count,
        ),
        None => {
            let (_, far, mono) = rays.best_far.expect("at least one direction");
            best_mono = Some(mono);
            cb.recommendation(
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
pub(super) fn validate_corners(ranges: &OperatingRanges, base: &DimMission) -> Result<(), DesignError> {
    for &t in &[ranges.tension_n.min, ranges.tension_n.max] {
        for &m in &[ranges.mass_kg.min, ranges.mass_kg.max] {
            for &v in &[ranges.speed_m_s.min, ranges.speed_m_s.max] {
                let c = DimMission {
                    tension_n: t,
                    mass_kg: m,
                    speed_m_s: v,
                    ..base.clone()
                };
                if let Err(tetherdyn_models::short::MissionError::Range(e)) = c.validate() {
                    let (flag, value) = match e.field {
                        "tension" => ("tension-range", t),
                        "mass" => ("mass-range", m),
                        "speed" => ("speed-range", v),
                        other => (other, f64::NAN),
                    };
                    return Err(DesignError::Range(tetherdyn_numerics::RangeError::new(
                        flag,
                        "ends that give valid missions (T~0 = T0/(mbar Lf Omega^2) in [0, 1e6], \
                         L~'0 = L'0/(Omega Lf) in (0, 1e6], mass <= 1e12 kg)",
                        value,
                    )));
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

/// Checks that mission `m` can be designed (dimensional, a passive law, a stick-slip brake's
/// static friction at least every T0 the design runs) and returns its dimensional mission,
/// deployer, operating ranges and target.
pub fn design_inputs(
    m: &crate::mission::Resolved,
    req: &RangeRequest,
) -> Result<(DimMission, Deployer, OperatingRanges, Target), crate::InputError> {
    let Some(dim) = m.dim.clone() else {
        return Err(crate::InputError::field(
            "mission",
            "design needs a dimensional mission (tension, mass, speed, altitude, length), \
             not nd-tension/nd-speed",
        ));
    };
    let Some(deployer) = Deployer::from_law(&m.law, dim.mass_kg, dim.length_m) else {
        return Err(crate::InputError::field(
            "law",
            "design works with the passive laws constant and quadratic",
        ));
    };
    let ranges = req.ranges(Range::new(dim.mass_kg, dim.mass_kg))?;
    let target = req.target()?;
    if let Some(f) = m.static_friction_n {
        // Design lowers T0 from the start (moved into the range first): the largest T0 it runs.
        let t0 = dim.tension_n.clamp(ranges.tension_n.min, ranges.tension_n.max);
        if f < t0 {
            return Err(crate::InputError::field(
                "static-friction",
                format!(
                    "must be >= the largest T0 design runs ({} mN, the start moved into tension-range), got {} mN",
                    crate::mission::fmt_num(t0 * 1e3),
                    crate::mission::fmt_num(f * 1e3)
                ),
            ));
        }
    }
    Ok((dim, deployer, ranges, target))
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
