//! The nondimensional design space (§2.3.3–2.3.4 of the dissertation): AD and PFD over a grid of
//! (T~0, L~'0), each grid point a full IP sweep.
//!
//! Grid points are numbered row-major with T~0 by rows and L~'0 by columns:
//! `index = i_tension * speed.points + i_speed`. A chunk of grid points is computed by putting
//! all its IPs into one batch of SIMD lane jobs (`short::lanes`), so lanes stay full across
//! grid points; every trajectory's result depends only on its own job, so the summaries are
//! bitwise independent of the thread count and of how the points are split into chunks or shards.
//!
//! Sharding ([`Shard`]): shard K of N (K in 1..=N) holds the points with `index % N == K - 1`.
//! Interleaving (rather than contiguous blocks) spreads the expensive region of the grid (slow,
//! long deployments) evenly over the shards.

pub use crate::short::checkpoint::Shard;
use crate::short::checkpoint::{CheckpointError, Resumable};
use crate::short::lanes::{lane_jobs_for, run_lane_jobs};
use crate::short::sweep::{
    deploy_scalar, lanes_apply, summarize_weighted, DeployEnd, IpGrid, Summary, SweepError, SweepOptions,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use tetherdyn_models::short::{InitialPosition, TensionLaw};

/// Largest number of points on one axis.
pub const MAX_AXIS_POINTS: usize = 2001;
/// Largest value of T~0, L~'0 and k~ accepted.
pub const MAX_ND: f64 = 1e6;

/// Invalid grid settings or inconsistent grid data; the message names the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// A setting lies outside its allowed range (or is not finite).
    #[error(transparent)]
    Range(#[from] tetherdyn_numerics::RangeError),
    /// The IP grid or the sweep options of the spec are invalid.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// The mission of a map is invalid ([`crate::map::MapSpec`]; the message names the field).
    #[error(transparent)]
    Input(#[from] crate::InputError),
    /// Assembling a grid: one grid point came twice.
    #[error("grid point {index} is given twice")]
    Duplicate {
        /// Index of the point (row-major, see the module docs).
        index: usize,
    },
    /// Assembling a grid: a point's index is not below the number of grid points.
    #[error("grid point {index} is outside the grid of {total} points")]
    OutOfGrid {
        /// Index of the point given.
        index: usize,
        /// Number of points of the grid.
        total: usize,
    },
    /// Assembling a grid: some points were not given.
    #[error("{missing} of {total} grid points are missing (first: {first})")]
    Incomplete {
        /// How many points are missing.
        missing: usize,
        /// Number of points of the grid.
        total: usize,
        /// Index of the first missing point.
        first: usize,
    },
}

fn bad(field: &'static str, allowed: &'static str, value: impl ToString) -> GridError {
    GridError::Range(tetherdyn_numerics::RangeError::new(
        field,
        allowed,
        value.to_string(),
    ))
}

/// One axis of the grid: `points` values from `min` to `max`, linearly or logarithmically spaced.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// First value, in the axis's quantity (nondimensional T~0 or L~'0 in a [`GridSpec`]).
    pub min: f64,
    /// Last value, same unit as `min`; equal to `min` on a one-point axis.
    pub max: f64,
    /// Number of values, in [1, [`MAX_AXIS_POINTS`]].
    pub points: usize,
    /// Logarithmic spacing (equal ratios) instead of linear.
    pub log: bool,
}

impl Axis {
    /// The axis values; the first is exactly `min` and the last exactly `max` (one point: `min`,
    /// which a valid one-point axis has equal to `max`).
    pub fn values(&self) -> Vec<f64> {
        let n = self.points;
        if n == 1 {
            return vec![self.min];
        }
        let d = (n - 1) as f64;
        (0..n)
            .map(|i| {
                if i == 0 {
                    self.min
                } else if i == n - 1 {
                    self.max
                } else if self.log {
                    let (a, b) = (self.min.ln(), self.max.ln());
                    (a + (b - a) * (i as f64 / d)).exp()
                } else {
                    self.min + (self.max - self.min) * (i as f64 / d)
                }
            })
            .collect()
    }

    fn validate(
        &self,
        range_field: &'static str,
        points_field: &'static str,
        one_point: &'static str,
        zero_ok: bool,
    ) -> Result<(), GridError> {
        let finite = self.min.is_finite() && self.max.is_finite();
        if !finite {
            return Err(bad(
                range_field,
                "finite numbers",
                format!("{},{}", self.min, self.max),
            ));
        }
        if self.log && self.min <= 0.0 {
            return Err(bad(range_field, "MIN > 0 with log spacing", self.min));
        }
        if zero_ok {
            if !(0.0..=MAX_ND).contains(&self.min) {
                return Err(bad(range_field, "MIN in [0, 1e6]", self.min));
            }
        } else if !(self.min > 0.0 && self.min <= MAX_ND) {
            return Err(bad(range_field, "MIN in (0, 1e6]", self.min));
        }
        if self.max > MAX_ND {
            return Err(bad(range_field, "MAX <= 1e6", self.max));
        }
        if !(1..=MAX_AXIS_POINTS).contains(&self.points) {
            return Err(bad(points_field, "in [1, 2001]", self.points));
        }
        if self.points > 1 && self.max <= self.min {
            return Err(bad(
                range_field,
                "MAX > MIN when the axis has more than one point",
                self.max,
            ));
        }
        // A one-point axis is the single value MIN = MAX: a wider range would be computed at
        // MIN only and labelled as a range.
        if self.points == 1 && self.max != self.min {
            return Err(bad(range_field, one_point, format!("{},{}", self.min, self.max)));
        }
        Ok(())
    }
}

/// A grid over the nondimensional design space (T~0 by rows, L~'0 by columns).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridSpec {
    /// T~0 = T0 / (mbar Lf Omega^2), the rows.
    pub nd_tension: Axis,
    /// L~'0 = L'0 / (Omega Lf), the columns.
    pub nd_speed: Axis,
    /// The IPs of every grid point's sweep.
    pub ip_grid: IpGrid,
    /// Numerical settings of every sweep (tolerances, eps, time limit, brake).
    pub options: SweepOptions,
    /// k~ = k Lf / mbar of the quadratic law T~ = T~0 + k~ L~'^2, the same at every grid point;
    /// `None` = constant friction (the dissertation's model).
    pub nd_k: Option<f64>,
}

impl Default for GridSpec {
    /// The dissertation's 30 x 30 grid (Figs. 2.12–2.13): T~0 in [0.1, 220], L~'0 in [0.2, 22],
    /// linear spacing, 1369 IPs per point, constant friction.
    fn default() -> Self {
        Self {
            nd_tension: Axis {
                min: 0.1,
                max: 220.0,
                points: 30,
                log: false,
            },
            nd_speed: Axis {
                min: 0.2,
                max: 22.0,
                points: 30,
                log: false,
            },
            ip_grid: IpGrid::default(),
            options: SweepOptions::default(),
            nd_k: None,
        }
    }
}

/// One point of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridPoint {
    /// Row-major index, `i_tension * speed.points + i_speed`.
    pub index: usize,
    /// Row (T~0 axis index).
    pub i_tension: usize,
    /// Column (L~'0 axis index).
    pub i_speed: usize,
    /// T~0 = T0 / (mbar Lf Omega^2) of the point, nondimensional.
    pub nd_tension: f64,
    /// L~'0 = L'0 / (Omega Lf) of the point, nondimensional.
    pub nd_speed: f64,
}

impl GridSpec {
    /// Checks every field; errors name the CLI flag (`nd-tension-range`, `speed-points`, ...).
    pub fn validate(&self) -> Result<(), GridError> {
        self.nd_tension.validate(
            "nd-tension-range",
            "tension-points",
            "MIN = MAX on a one-point axis (tension-points 1; give --nd-tension-range X,X)",
            true,
        )?;
        self.nd_speed.validate(
            "nd-speed-range",
            "speed-points",
            "MIN = MAX on a one-point axis (speed-points 1; give --nd-speed-range X,X)",
            false,
        )?;
        if let Some(k) = self.nd_k {
            if !(k.is_finite() && (0.0..=MAX_ND).contains(&k)) {
                return Err(bad("friction-k-nd", "in [0, 1e6]", k));
            }
        }
        self.ip_grid.validate()?;
        self.options.validate()?;
        Ok(())
    }

    /// Checks the deployer law by name against `nd_k`: `constant` (no `nd_k`) or `quadratic`
    /// (which needs `nd_k`); `None` lets `nd_k` choose, as the CLI's `--friction-k-nd` does.
    pub fn check_law(&self, law: Option<&str>) -> Result<(), crate::InputError> {
        use crate::error::input;
        match (law, self.nd_k) {
            (None, _) | (Some("constant"), None) | (Some("quadratic"), Some(_)) => Ok(()),
            (Some("constant"), Some(_)) => Err(input(
                "friction-k-nd: only used by the quadratic law (the law is constant)",
            )),
            (Some("quadratic"), None) => Err(input(
                "friction-k-nd: the quadratic law needs k~ = k Lf/mbar (friction_k_nd)",
            )),
            (Some(other), _) => Err(crate::fields::choices::unknown(
                "law",
                other,
                &["constant", "quadratic"],
            )),
        }
    }

    /// Sets the brake at L' = 0 by name: `locking` (the default) or `stick-slip`, whose static
    /// friction T~s, the same at every point, must lie in [the largest T~0, 1e6] (`None`: T~s =
    /// T~0 at each point). The axes must be set first.
    pub fn set_brake(
        &mut self,
        brake: Option<&str>,
        nd_static_friction: Option<f64>,
    ) -> Result<(), crate::InputError> {
        use crate::error::input;
        self.options.brake = match brake.unwrap_or("locking") {
            "locking" => {
                if nd_static_friction.is_some() {
                    return Err(input(
                        "nd-static-friction: only used by brake stick-slip (the brake is locking)",
                    ));
                }
                tetherdyn_models::short::Brake::Locking
            }
            "stick-slip" => {
                if let Some(v) = nd_static_friction {
                    if !(v.is_finite() && v >= self.nd_tension.max && v <= 1e6) {
                        return Err(input(format!(
                            "nd-static-friction: must be in [the largest T~0 = {}, 1e6] (static friction is at least the sliding friction), got {v}",
                            self.nd_tension.max
                        )));
                    }
                }
                tetherdyn_models::short::Brake::StickSlip { nd_static_friction }
            }
            other => {
                return Err(input(format!(
                    "brake: unknown brake '{other}' (allowed: {})",
                    crate::fields::choices::BRAKE.join(", ")
                )))
            }
        };
        Ok(())
    }

    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.nd_tension.points * self.nd_speed.points
    }

    /// True when the grid has no points (never for a validated spec).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The tension law at one T~0.
    pub fn law(&self, nd_tension: f64) -> TensionLaw {
        match self.nd_k {
            None => TensionLaw::Constant { nd_tension },
            Some(nd_k) => TensionLaw::Quadratic { nd_tension, nd_k },
        }
    }

    /// All grid points in index order (T~0 by rows, L~'0 by columns).
    pub fn points(&self) -> Vec<GridPoint> {
        let ts = self.nd_tension.values();
        let vs = self.nd_speed.values();
        let ns = vs.len();
        ts.iter()
            .enumerate()
            .flat_map(|(it, &t)| {
                vs.iter().enumerate().map(move |(is, &v)| GridPoint {
                    index: it * ns + is,
                    i_tension: it,
                    i_speed: is,
                    nd_tension: t,
                    nd_speed: v,
                })
            })
            .collect()
    }

    /// IPs of every grid point's sweep.
    pub fn ips_per_point(&self) -> usize {
        self.ip_grid.points().len()
    }

    /// Trajectories actually integrated per grid point (fewer than the IPs when the phi0 mirror
    /// symmetry is used; all IPs with the spherical form).
    pub fn trajectories_per_point(&self) -> usize {
        if !lanes_apply(&self.law(self.nd_tension.min), &self.options) {
            return self.ips_per_point();
        }
        let mut jobs = Vec::new();
        let law = self.law(self.nd_tension.min);
        lane_jobs_for(&law, self.nd_speed.min, &self.ip_grid, &self.options, &mut jobs);
        jobs.len()
    }

    /// A chunk size (grid points) that keeps every core's lanes busy: about 16384 trajectories
    /// per thread of the current rayon pool. Results do not depend on it.
    pub fn default_chunk_points(&self) -> usize {
        let per = self.trajectories_per_point().max(1);
        let target = 16_384 * rayon::current_num_threads().max(1);
        (target / per).clamp(1, 4096)
    }
}

/// Computes the IP-sweep summary of each grid point in `indices` (all of them in one batch of lane
/// jobs); `result[k]` belongs to `indices[k]`. `progress(n)` reports `n` more finished
/// trajectories (of [`GridSpec::trajectories_per_point`] per point). Indices must be < `spec.len()`.
pub fn compute_points(spec: &GridSpec, indices: &[usize], progress: &(dyn Fn(usize) + Sync)) -> Vec<Summary> {
    let ts = spec.nd_tension.values();
    let vs = spec.nd_speed.values();
    let ns = vs.len();
    let at = |i: usize| (ts[i / ns], vs[i % ns]);
    let opts = &spec.options;
    let weights = spec.ip_grid.solid_angle_weights();
    let summarize = |e: &[DeployEnd]| summarize_weighted(e, Some(&weights));
    if lanes_apply(&spec.law(ts[0]), opts) {
        let mut jobs = Vec::new();
        let maps: Vec<Vec<usize>> = indices
            .iter()
            .map(|&i| {
                let (t, v) = at(i);
                lane_jobs_for(&spec.law(t), v, &spec.ip_grid, opts, &mut jobs)
            })
            .collect();
        let ends = run_lane_jobs(&jobs, opts, progress);
        maps.iter()
            .map(|m| {
                let e: Vec<DeployEnd> = m.iter().map(|&j| ends[j]).collect();
                summarize(&e)
            })
            .collect()
    } else {
        // The spherical form and the stick-slip brake have no lane kernel: scalar integrations,
        // in parallel, by index.
        let ips = spec.ip_grid.points();
        let nip = ips.len();
        let ends: Vec<DeployEnd> = (0..indices.len() * nip)
            .into_par_iter()
            .map(|k| {
                let (t, v) = at(indices[k / nip]);
                let (th, ph) = ips[k % nip];
                let ip = InitialPosition::from_deg(th, ph);
                let end = deploy_scalar(&spec.law(t), v, ip, opts, &mut |_, _| {}).0;
                progress(1);
                end
            })
            .collect();
        ends.chunks(nip.max(1)).map(summarize).collect()
    }
}

/// A complete grid: one summary per grid point, in index order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridResult {
    /// The grid computed.
    pub spec: GridSpec,
    /// One IP-sweep summary per grid point, in index order (row-major).
    pub summaries: Vec<Summary>,
}

impl GridResult {
    /// Assembles a grid from (index, summary) pairs in any order; every point exactly once.
    pub fn from_points(
        spec: GridSpec,
        points: impl IntoIterator<Item = (usize, Summary)>,
    ) -> Result<Self, GridError> {
        Ok(Self {
            summaries: crate::short::checkpoint::assemble(spec.len(), points)?,
            spec,
        })
    }

    /// T~0 values (rows).
    pub fn tensions(&self) -> Vec<f64> {
        self.spec.nd_tension.values()
    }

    /// L~'0 values (columns).
    pub fn speeds(&self) -> Vec<f64> {
        self.spec.nd_speed.values()
    }

    /// The summary at row `i_tension`, column `i_speed`.
    pub fn at(&self, i_tension: usize, i_speed: usize) -> &Summary {
        &self.summaries[i_tension * self.spec.nd_speed.points + i_speed]
    }
}

/// Computes a whole grid in chunks of `chunk_points` (0 = [`GridSpec::default_chunk_points`]).
pub fn run_grid(
    spec: &GridSpec,
    chunk_points: usize,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<GridResult, GridError> {
    spec.validate()?;
    let chunk = if chunk_points == 0 {
        spec.default_chunk_points()
    } else {
        chunk_points
    };
    let all: Vec<usize> = (0..spec.len()).collect();
    let mut summaries = Vec::with_capacity(all.len());
    for c in all.chunks(chunk) {
        summaries.extend(compute_points(spec, c, progress));
    }
    Ok(GridResult {
        spec: *spec,
        summaries,
    })
}

impl Shard {
    /// Checks 1 <= k <= n <= 100000.
    pub fn new(k: usize, n: usize) -> Result<Self, GridError> {
        if !(1..=100_000).contains(&n) {
            return Err(bad("shard", "K/N with N in [1, 100000]", format!("{k}/{n}")));
        }
        if !(1..=n).contains(&k) {
            return Err(bad("shard", "K/N with K in 1..=N", format!("{k}/{n}")));
        }
        Ok(Self { k, n })
    }

    /// Shard from a SLURM array task: `K = id - min + 1` when the array's first id `min` is known
    /// (SLURM sets SLURM_ARRAY_TASK_MIN), else `K = id`, so that `--array=1-N` and `--array=0-(N-1)`
    /// both map onto K = 1..=N.
    pub fn from_slurm(id: usize, min: Option<usize>, n: usize) -> Result<Self, GridError> {
        let k = match min {
            Some(m) if id >= m => id - m + 1,
            Some(_) => return Err(bad("shard", "SLURM_ARRAY_TASK_ID >= SLURM_ARRAY_TASK_MIN", id)),
            None => id,
        };
        Self::new(k, n)
    }
}

impl From<GridError> for crate::InputError {
    fn from(e: GridError) -> Self {
        match e {
            GridError::Range(r) => r.into(),
            GridError::Sweep(e) => e.into(),
            GridError::Input(e) => e,
            other => crate::InputError::new(other.to_string()),
        }
    }
}

impl From<CheckpointError> for GridError {
    fn from(e: CheckpointError) -> Self {
        match e {
            CheckpointError::Input(e) => GridError::Input(e),
            CheckpointError::Duplicate { index } => GridError::Duplicate { index },
            CheckpointError::OutOfGrid { index, total } => GridError::OutOfGrid { index, total },
            CheckpointError::Incomplete {
                missing,
                total,
                first,
            } => GridError::Incomplete {
                missing,
                total,
                first,
            },
        }
    }
}

impl From<GridError> for CheckpointError {
    fn from(e: GridError) -> Self {
        match e {
            GridError::Duplicate { index } => CheckpointError::Duplicate { index },
            GridError::OutOfGrid { index, total } => CheckpointError::OutOfGrid { index, total },
            GridError::Incomplete {
                missing,
                total,
                first,
            } => CheckpointError::Incomplete {
                missing,
                total,
                first,
            },
            other => CheckpointError::Input(other.into()),
        }
    }
}

impl Resumable for GridSpec {
    type Output = Summary;
    type Error = GridError;
    fn total(&self) -> usize {
        self.len()
    }
    fn check(&self) -> Result<(), GridError> {
        self.validate()
    }
    fn default_chunk(&self) -> usize {
        self.default_chunk_points()
    }
    /// Progress in trajectories.
    fn compute(
        &self,
        indices: &[usize],
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<Vec<Summary>, GridError> {
        Ok(compute_points(self, indices, progress))
    }
}

#[cfg(test)]
mod law_brake_tests {
    use super::*;

    #[test]
    fn the_law_and_the_brake_are_checked_by_name() {
        let mut s = GridSpec::default();
        assert!(s.check_law(Some("constant")).is_ok());
        assert_eq!(
            s.check_law(Some("quadratic")).unwrap_err().to_string(),
            "friction-k-nd: the quadratic law needs k~ = k Lf/mbar (friction_k_nd)"
        );
        assert_eq!(
            s.set_brake(None, Some(300.0)).unwrap_err().to_string(),
            "nd-static-friction: only used by brake stick-slip (the brake is locking)"
        );
        assert!(s.set_brake(Some("stick-slip"), Some(100.0)).is_err());
        s.set_brake(Some("stick-slip"), Some(300.0)).unwrap();
        assert_eq!(
            s.options.brake,
            tetherdyn_models::short::Brake::StickSlip {
                nd_static_friction: Some(300.0)
            }
        );
        assert_eq!(
            s.set_brake(Some("pawl"), None).unwrap_err().to_string(),
            "brake: unknown brake 'pawl' (allowed: locking, stick-slip)"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_values_hit_both_ends_and_are_monotone() {
        for log in [false, true] {
            let a = Axis {
                min: 0.1,
                max: 220.0,
                points: 101,
                log,
            };
            let v = a.values();
            assert_eq!(v.len(), 101);
            assert_eq!(v[0], 0.1);
            assert_eq!(v[100], 220.0);
            assert!(v.windows(2).all(|w| w[1] > w[0]));
        }
        let log = Axis {
            min: 1.0,
            max: 100.0,
            points: 3,
            log: true,
        };
        assert!((log.values()[1] - 10.0).abs() < 1e-12);
    }

    #[test]
    fn validation_names_the_field() {
        let mut s = GridSpec::default();
        assert!(s.validate().is_ok());
        s.nd_tension.log = true;
        s.nd_tension.min = 0.0;
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("nd-tension-range"));
        s = GridSpec::default();
        s.nd_speed.points = 0;
        assert!(s.validate().unwrap_err().to_string().starts_with("speed-points"));
        s = GridSpec::default();
        s.nd_speed.max = f64::NAN;
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("nd-speed-range"));
        s = GridSpec::default();
        s.nd_k = Some(-1.0);
        assert!(s.validate().unwrap_err().to_string().starts_with("friction-k-nd"));
        // A one-point axis is one value: MIN = MAX, else the range would be mislabelled.
        s = GridSpec::default();
        s.nd_tension.points = 1;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.starts_with("nd-tension-range: must be MIN = MAX"), "{e}");
        assert!(e.ends_with("got 0.1,220"), "{e}");
        s.nd_tension.max = 0.1;
        assert!(s.validate().is_ok());
        s.nd_speed.points = 1;
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("nd-speed-range"));
        s.nd_speed.min = 22.0;
        assert!(s.validate().is_ok());
        assert_eq!(s.nd_speed.values(), vec![22.0]);
        assert!(Shard::new(0, 3).is_err());
        assert!(Shard::new(4, 3).is_err());
    }

    #[test]
    fn shards_partition_the_grid() {
        let total = 47;
        let mut seen = vec![0; total];
        for k in 1..=5 {
            let s = Shard::new(k, 5).unwrap();
            for i in s.indices(total) {
                assert!(s.contains(i));
                seen[i] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        assert_eq!(Shard::from_slurm(0, Some(0), 3).unwrap(), Shard { k: 1, n: 3 });
        assert_eq!(Shard::from_slurm(3, Some(1), 3).unwrap(), Shard { k: 3, n: 3 });
        assert_eq!(Shard::from_slurm(2, None, 3).unwrap(), Shard { k: 2, n: 3 });
        assert!(Shard::from_slurm(3, Some(0), 3).is_err());
    }
}

/// The resumable runs of a grid ([`crate::short::checkpoint`]), moved here with the grid they run.
#[cfg(test)]
mod resume_tests {
    use super::*;
    use crate::short::checkpoint::{
        parse_lines, run_resumable, Checkpoint, Finished, MemoryCheckpoint, ResumeOptions,
    };
    use std::sync::atomic::{AtomicBool, Ordering};

    fn small() -> GridSpec {
        GridSpec {
            nd_tension: Axis {
                min: 1.0,
                max: 3.0,
                points: 3,
                log: false,
            },
            nd_speed: Axis {
                min: 1.0,
                max: 2.0,
                points: 2,
                log: false,
            },
            ip_grid: IpGrid {
                step_deg: 45.0,
                ..IpGrid::default()
            },
            ..GridSpec::default()
        }
    }

    /// A store that asks the run to stop after `after` saves.
    struct StopAfter<'a> {
        inner: MemoryCheckpoint,
        after: usize,
        stop: &'a AtomicBool,
    }

    impl Checkpoint for StopAfter<'_> {
        type Error = GridError;
        fn save(&mut self, chunk: &[Finished]) -> Result<(), GridError> {
            self.inner.save(chunk)?;
            if self.inner.points.len() >= self.after {
                self.stop.store(true, Ordering::SeqCst);
            }
            Ok(())
        }
    }

    #[test]
    fn a_stopped_run_resumed_gives_the_uninterrupted_grid_bit_for_bit() {
        let spec = small();
        let shard = Shard::new(1, 1).unwrap();
        let mut all = MemoryCheckpoint::default();
        let full = run_resumable(
            &spec,
            shard,
            Vec::new(),
            &ResumeOptions::default(),
            &mut all,
            &|_| {},
        )
        .unwrap();
        assert!(full.is_complete());
        assert_eq!(full.computed, 6);
        assert_eq!(all.points.len(), 6);

        let stop = AtomicBool::new(false);
        let mut first = StopAfter {
            inner: MemoryCheckpoint::default(),
            after: 2,
            stop: &stop,
        };
        let opts = ResumeOptions {
            chunk_points: 1,
            stop: Some(&stop),
        };
        let part = run_resumable(&spec, shard, Vec::new(), &opts, &mut first, &|_| {}).unwrap();
        assert_eq!((part.computed, part.remaining), (2, 4));
        assert!(!part.is_complete());
        // Resume from the stored lines, as a file store would.
        let text: String = first.inner.points.iter().map(Finished::to_line).collect();
        let (back, dropped) = parse_lines(text.as_bytes());
        assert_eq!(dropped, 0);
        let mut rest = MemoryCheckpoint::default();
        let done = run_resumable(&spec, shard, back, &ResumeOptions::default(), &mut rest, &|_| {}).unwrap();
        assert_eq!((done.resumed, done.computed, done.remaining), (2, 4, 0));
        assert_eq!(rest.points.len(), 4);
        assert_eq!(done.points(), full.points());
    }

    #[test]
    fn lines_round_trip_and_damage_is_dropped() {
        let spec = small();
        let mut store = MemoryCheckpoint::default();
        let run = run_resumable(
            &spec,
            Shard::new(2, 3).unwrap(),
            Vec::new(),
            &ResumeOptions::default(),
            &mut store,
            &|_| {},
        )
        .unwrap();
        assert_eq!(run.done.iter().map(|f| f.index).collect::<Vec<_>>(), vec![1, 4]);
        let mut text: String = run.done.iter().map(Finished::to_line).collect();
        // A line with a flipped digit, a duplicate, and a torn last line.
        let bad = run.done[0].to_line().replacen("\"i\":1", "\"i\":2", 1);
        text.push_str(&bad);
        text.push_str(&run.done[0].to_line());
        text.push_str("{\"i\":5");
        let (back, dropped) = parse_lines(text.as_bytes());
        assert_eq!(dropped, 2);
        assert_eq!(back, run.done);
    }

    #[test]
    fn points_outside_the_shard_are_ignored_on_resume() {
        let spec = small();
        let mut store = MemoryCheckpoint::default();
        let all = run_resumable(
            &spec,
            Shard::new(1, 1).unwrap(),
            Vec::new(),
            &ResumeOptions::default(),
            &mut store,
            &|_| {},
        )
        .unwrap();
        let mut s2 = MemoryCheckpoint::default();
        let r = run_resumable(
            &spec,
            Shard::new(1, 2).unwrap(),
            all.done.clone(),
            &ResumeOptions::default(),
            &mut s2,
            &|_| {},
        )
        .unwrap();
        assert_eq!((r.resumed, r.computed), (3, 0));
        assert!(s2.points.is_empty());
    }
}
