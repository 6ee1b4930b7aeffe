//! Choosing the design parameters of a new mission from operating ranges (§2.4.2, [`identify`]):
//! the nondimensional ranges they span, the sub-grid over them, and verified designs.

use crate::short::sweep::{IpGrid, SweepOptions};
use serde::{Deserialize, Serialize};
use tetherdyn_models::body::Body;
use tetherdyn_models::short::{DimMission, TensionLaw};

use super::*;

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

/// Checks an identification's input and sub-grid size.
fn check_input(input: &IdentifyInput, opts: &IdentifyOptions) -> Result<(), DesignError> {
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
    Ok(())
}

/// §2.4.2: the nondimensional ranges spanned by the operating ranges, the AD/PFD sub-grid over
/// them, the region meeting the target, and dimensional designs ranked by margin, each verified.
pub fn identify(input: &IdentifyInput, opts: &IdentifyOptions) -> Result<IdentifyReport, DesignError> {
    check_input(input, opts)?;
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

/// An identification as the user gives it (`identify`): the law (and, from a mission file, h,
/// Lf, the constants and a design to evaluate) as a [`crate::mission::MissionInput`], overrides of
/// h, Lf and the constants, the operating ranges and target, and the sub-grid's size.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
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
        let length = |field: &str, text: &str| -> Result<f64, crate::InputError> {
            let v = crate::units::parse(text, crate::units::Dim::Length)
                .map_err(|e| crate::InputError::field(field, e.to_string()))?;
            if v <= 0.0 {
                return Err(crate::InputError::field(
                    field,
                    format!("must be > 0, got '{text}'"),
                ));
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
            return Err(crate::InputError::field(
                "static-friction",
                "identify maps nondimensional ranges, where a fixed force in N is no fixed T~s; give \
                 nd-static-friction or leave it at the default (Ts = T0 at every point)",
            ));
        }
        let Some(dim) = resolved.dim else {
            return Err(crate::InputError::field(
                "mission",
                "identify needs a dimensional mission file (altitude and length)",
            ));
        };
        let Some(deployer) = Deployer::from_law(&resolved.law, dim.mass_kg, dim.length_m) else {
            return Err(crate::InputError::field(
                "law",
                "identify works with the passive laws constant and quadratic",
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
            return Err(crate::InputError::field(
                "subgrid-points",
                format!("must be in [2, 61], got {points}"),
            ));
        }
        let designs = self.designs.unwrap_or(5);
        if !(1..=1000).contains(&designs) {
            return Err(crate::InputError::field(
                "designs",
                format!("must be in [1, 1000], got {designs}"),
            ));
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
                return Err(crate::InputError::field(
                    "nd-static-friction",
                    format!(
                        "must be >= the largest T~0 of the ranges ({}), got {ts}",
                        crate::mission::fmt_num(top)
                    ),
                ));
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
