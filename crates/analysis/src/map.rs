//! A deployment map over the IP grid (§2.3.2 of the dissertation, docs/model.md) for either
//! model, split into shards and resumable: the IPs are the points of a [`Resumable`] work, run by
//! [`crate::short::checkpoint`]'s chunked, checkpointed runner like the (T~0, L~'0) grid.
//!
//! IPs are numbered theta-major as [`IpGrid::points`]; shard K of N holds the IPs with
//! `index % N == K - 1` ([`Shard`]). Every IP's end depends only on the IP and the mission (the
//! dumbbell's through its own lane job or scalar integration, [`sweep_ips`]; the flexible model's
//! through its own run, [`flexible::run_ip`]), so a map computed in any shards and chunks, resumed
//! from any checkpoint, and assembled with [`MapSpec::assemble`] is bit for bit the map
//! [`crate::short::sweep::sweep`] or [`flexible::map`] computes in one go.
//!
//! With the dumbbell's phi0 -> -phi0 mirror symmetry an IP and its mirror image share one
//! trajectory; when they fall in different shards, both shards integrate it (the map's
//! [`MapSpec::trajectories`] counts it once). A dumbbell map takes milliseconds; the flexible map
//! is the one worth sharding.

use crate::error::InputError;
use crate::flexible::{self, FlexInput};
use crate::short::checkpoint::{
    assemble, run_work, Checkpoint, Finished, GridRun, Resumable, ResumeOptions, Stored,
};
use crate::short::grid::{GridError, Shard};
use crate::short::sweep::{
    lanes_apply, summarize_on_grid, sweep_ips, DeployEnd, IpGrid, IpResult, Outcome, Sweep, SweepOptions,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use tetherdyn_models::short::TensionLaw;

/// The model and mission a map deploys from every IP.
#[derive(Debug, Clone)]
pub enum MapModel {
    /// The dumbbell (short-tether) model, nondimensional: the law, L~'0 and the sweep options.
    Dumbbell {
        /// The tension law.
        law: TensionLaw,
        /// L~'0 = L'0 / (Omega Lf).
        nd_speed: f64,
        /// Numerical settings (tolerances, eps, time limit, brake, mirror symmetry).
        options: SweepOptions,
    },
    /// The flexible tether: a deploying start whose theta and phi each IP replaces.
    Flexible {
        /// The mission (its start's angles are replaced by each IP's).
        input: Box<FlexInput>,
        /// The orbit's mean motion, rad/s: nondimensional stop times are t Omega.
        omega_rad_s: f64,
    },
}

/// A map: the mission and model, and the IP grid.
#[derive(Debug, Clone)]
pub struct MapSpec {
    /// What deploys.
    pub model: MapModel,
    /// From where: the IPs.
    pub grid: IpGrid,
}

/// The end of one IP of a map: how it counts in AD, PFD and the bands, and for the flexible
/// model the largest tension of its run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IpEnd {
    /// The deployment's end (nondimensional stop time, as [`DeployEnd`]).
    pub end: DeployEnd,
    /// Flexible model: the largest segment tension of the run, N; `None` for the dumbbell.
    pub max_tension_n: Option<f64>,
}

/// A whole map assembled from its IPs.
#[derive(Debug, Clone, PartialEq)]
pub struct MapResult {
    /// Per-IP results (theta-major), summary, distinct trajectories.
    pub sweep: Sweep,
    /// Flexible model: the largest tension over all IPs, N; `None` for the dumbbell.
    pub max_tension_n: Option<f64>,
}

impl MapSpec {
    /// Number of IPs.
    pub fn len(&self) -> usize {
        self.grid.points().len()
    }

    /// True when the map has no IPs (never for a valid IP grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A text that identifies the computation: equal for two specs exactly when they compute the
    /// same map (every value in its shortest round-trip form, so floats compare bit for bit).
    /// Resumes and merges compare it.
    pub fn fingerprint(&self) -> String {
        format!("{self:?}")
    }

    /// Distinct trajectories of the whole map: fewer than the IPs with the dumbbell's mirror
    /// symmetry (as [`crate::short::sweep::Sweep::trajectories`] of an unsharded sweep).
    pub fn trajectories(&self) -> usize {
        match &self.model {
            MapModel::Dumbbell { law, options, .. } if lanes_apply(law, options) => {
                let np = self.grid.phis().len();
                let first = if options.symmetry && self.grid.phi_symmetric() {
                    np / 2
                } else {
                    0
                };
                self.grid.thetas().len() * (np - first)
            }
            _ => self.len(),
        }
    }

    /// The flexible model's input for every IP ([`flexible::map_base`]).
    fn flex_base(&self) -> Result<Option<FlexInput>, InputError> {
        match &self.model {
            MapModel::Flexible { input, .. } => flexible::map_base(input).map(Some),
            MapModel::Dumbbell { .. } => Ok(None),
        }
    }

    /// Assembles the map from (IP index, end) pairs in any order: every IP exactly once
    /// ([`assemble_map`] with this map's grid and trajectories).
    pub fn assemble(&self, points: impl IntoIterator<Item = (usize, IpEnd)>) -> Result<MapResult, GridError> {
        assemble_map(&self.grid, self.trajectories(), points)
    }

    /// IPs of the whole map in one go, in memory: the unsharded map.
    pub fn run(&self, progress: &(dyn Fn(usize) + Sync)) -> Result<MapResult, GridError> {
        let mut store = crate::short::checkpoint::MemoryCheckpoint::default();
        let run = run_map(
            self,
            Shard::default(),
            Vec::new(),
            &ResumeOptions::default(),
            &mut store,
            progress,
        )?;
        self.assemble(run.points())
    }
}

/// Assembles a map over `grid` from (IP index, end) pairs in any order, every IP exactly once
/// (else the first IP missing, given twice or outside the grid is the error): the sweep (per-IP
/// results theta-major, summary with the solid-angle metrics) with `trajectories` as its
/// distinct trajectories ([`MapSpec::trajectories`]), and the largest tension when the ends carry
/// one (the flexible model). What a merge of shards needs, without the mission.
pub fn assemble_map(
    grid: &IpGrid,
    trajectories: usize,
    points: impl IntoIterator<Item = (usize, IpEnd)>,
) -> Result<MapResult, GridError> {
    let ends = assemble(grid.points().len(), points)?;
    let ips: Vec<IpResult> = grid
        .points()
        .iter()
        .zip(&ends)
        .map(|(&(t, p), e)| IpResult {
            theta0_deg: t,
            phi0_deg: p,
            end: e.end,
        })
        .collect();
    let plain: Vec<DeployEnd> = ends.iter().map(|e| e.end).collect();
    let max_tension_n = ends.iter().any(|e| e.max_tension_n.is_some()).then(|| {
        ends.iter()
            .map(|e| e.max_tension_n.unwrap_or(0.0))
            .fold(0.0, f64::max)
    });
    Ok(MapResult {
        sweep: Sweep {
            grid: *grid,
            summary: summarize_on_grid(&plain, grid),
            ips,
            trajectories,
        },
        max_tension_n,
    })
}

impl Resumable for MapSpec {
    type Output = IpEnd;
    type Error = GridError;

    fn total(&self) -> usize {
        self.len()
    }

    fn check(&self) -> Result<(), GridError> {
        self.grid.validate()?;
        match &self.model {
            MapModel::Dumbbell { options, .. } => options.validate()?,
            MapModel::Flexible { omega_rad_s, .. } => {
                self.flex_base()?;
                if !(omega_rad_s.is_finite() && *omega_rad_s > 0.0) {
                    return Err(InputError::field(
                        "omega",
                        format!("the orbit's mean motion must be finite and > 0 rad/s, got {omega_rad_s}"),
                    )
                    .into());
                }
            }
        }
        Ok(())
    }

    /// The dumbbell: IPs for about 16384 trajectories per thread (a chunk of a dumbbell map is a
    /// few milliseconds); the flexible model: two runs per thread, so that a killed task loses
    /// little work and a chunk keeps every thread busy.
    fn default_chunk(&self) -> usize {
        let threads = rayon::current_num_threads().max(1);
        match self.model {
            MapModel::Dumbbell { .. } => 16_384 * threads,
            MapModel::Flexible { .. } => 2 * threads,
        }
    }

    /// Progress in IPs.
    fn compute(&self, indices: &[usize], progress: &(dyn Fn(usize) + Sync)) -> Result<Vec<IpEnd>, GridError> {
        match &self.model {
            MapModel::Dumbbell {
                law,
                nd_speed,
                options,
            } => {
                let ends = sweep_ips(law, *nd_speed, &self.grid, options, indices, &|_| {});
                progress(indices.len());
                Ok(ends
                    .into_iter()
                    .map(|end| IpEnd {
                        end,
                        max_tension_n: None,
                    })
                    .collect())
            }
            MapModel::Flexible { input, omega_rad_s } => {
                let base = self.flex_base()?.expect("a flexible map");
                let points = self.grid.points();
                let runs: Vec<Result<IpEnd, InputError>> = indices
                    .par_iter()
                    .map(|&i| {
                        let (t, p) = points[i];
                        let s = flexible::run_ip(&base, t, p);
                        progress(1);
                        s.map(|s| IpEnd {
                            end: flexible::deploy_end(&s, input.length_m, *omega_rad_s),
                            max_tension_n: Some(s.max_tension_n),
                        })
                    })
                    .collect();
                Ok(runs.into_iter().collect::<Result<_, _>>()?)
            }
        }
    }
}

/// Computes the IPs of `shard` of `spec` that `resumed` does not hold, chunk by chunk, saving every
/// chunk to `store` before the next starts ([`run_work`]); stops after the chunk in progress when
/// `opts.stop` is set. `progress(n)` reports `n` more finished IPs.
pub fn run_map<C: Checkpoint<IpEnd>>(
    spec: &MapSpec,
    shard: Shard,
    resumed: Vec<Finished<IpEnd>>,
    opts: &ResumeOptions,
    store: &mut C,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<GridRun<IpEnd>, C::Error>
where
    C::Error: From<GridError>,
{
    run_work(spec, shard, resumed, opts, store, progress)
}

/// Whether an IP's run failed as an integration (for the message naming the first one).
pub fn is_failed(e: &IpEnd) -> bool {
    e.end.outcome == Outcome::Failed
}

/// The record of one map IP ([`IpEnd`]) in a checkpoint line: every float as its bit pattern.
#[derive(Serialize, Deserialize)]
pub struct IpRecord {
    i: usize,
    /// Outcome.
    o: Outcome,
    /// Final length fraction.
    f: u64,
    /// Nondimensional stop time.
    s: u64,
    /// Accepted and rejected steps.
    n: u32,
    r: u32,
    /// Closest approach of L~' to 0 (infinite when none was refined).
    c: u64,
    /// Largest tension, N (flexible model only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tm: Option<u64>,
    /// Compute time of the IP, s.
    t: u64,
}

impl Stored for IpEnd {
    type Record = IpRecord;
    fn to_record(&self, index: usize, runtime_s: f64) -> IpRecord {
        let e = &self.end;
        IpRecord {
            i: index,
            o: e.outcome,
            f: e.final_fraction.to_bits(),
            s: e.stop_time.to_bits(),
            n: e.steps,
            r: e.rejected,
            c: e.closest_rate.to_bits(),
            tm: self.max_tension_n.map(f64::to_bits),
            t: runtime_s.to_bits(),
        }
    }
    fn from_record(r: IpRecord) -> Option<(usize, Self, f64)> {
        let e = IpEnd {
            end: DeployEnd {
                outcome: r.o,
                final_fraction: f64::from_bits(r.f),
                stop_time: f64::from_bits(r.s),
                steps: r.n,
                rejected: r.r,
                closest_rate: f64::from_bits(r.c),
            },
            max_tension_n: r.tm.map(f64::from_bits),
        };
        let finite = e.end.final_fraction.is_finite()
            && e.end.stop_time.is_finite()
            && !e.end.closest_rate.is_nan()
            && e.max_tension_n.is_none_or(f64::is_finite);
        finite.then_some((r.i, e, f64::from_bits(r.t)))
    }
}

/// Whether `model` names the flexible model (none: the dumbbell); an unknown name is refused.
pub fn is_flexible(model: Option<&str>) -> Result<bool, crate::Error> {
    match model {
        Some(m) if !crate::fields::choices::SHORT_MODEL.contains(&m) => {
            Err(crate::fields::choices::unknown("model", m, crate::fields::choices::SHORT_MODEL).into())
        }
        m => Ok(m == Some("flexible")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::short::checkpoint::{parse_lines, MemoryCheckpoint};
    use crate::short::sweep::sweep;
    use std::sync::atomic::{AtomicBool, Ordering};
    use tetherdyn_models::short::Formulation;

    fn dumbbell(symmetry: bool, formulation: Formulation) -> MapSpec {
        MapSpec {
            model: MapModel::Dumbbell {
                law: TensionLaw::Constant { nd_tension: 1.5 },
                nd_speed: 2.0,
                options: SweepOptions {
                    symmetry,
                    formulation,
                    ..SweepOptions::default()
                },
            },
            grid: IpGrid {
                step_deg: 20.0,
                ..IpGrid::default()
            },
        }
    }

    fn shards_of(spec: &MapSpec, n: usize, chunk: usize) -> MapResult {
        let mut points = Vec::new();
        for k in 1..=n {
            let mut store = MemoryCheckpoint::default();
            let opts = ResumeOptions {
                chunk_points: chunk,
                stop: None,
            };
            let run = run_map(
                spec,
                Shard::new(k, n).unwrap(),
                Vec::new(),
                &opts,
                &mut store,
                &|_| {},
            )
            .unwrap();
            assert!(run.is_complete());
            points.extend(run.points());
        }
        spec.assemble(points).unwrap()
    }

    /// Shards of a dumbbell map (mirror pairs split over shards, chunks of 3 IPs) assemble into the
    /// sweep computed in one go, bit for bit, for the lane path with and without the mirror
    /// symmetry and for the scalar (spherical) path.
    #[test]
    fn dumbbell_shards_assemble_into_the_unsharded_sweep_bit_for_bit() {
        for (sym, form) in [
            (true, Formulation::Cartesian),
            (false, Formulation::Cartesian),
            (false, Formulation::Spherical),
        ] {
            let spec = dumbbell(sym, form);
            let MapModel::Dumbbell {
                law,
                nd_speed,
                options,
            } = &spec.model
            else {
                unreachable!()
            };
            let whole = sweep(law, *nd_speed, &spec.grid, options);
            let merged = shards_of(&spec, 4, 3);
            assert_eq!(merged.sweep, whole, "symmetry {sym}, {form:?}");
            assert_eq!(merged.max_tension_n, None);
        }
    }

    /// Shards of a small flexible map (2 km, 2 segments, 9 IPs; chunks of 2) assemble into
    /// [`flexible::map`]'s map bit for bit, with its largest tension.
    #[test]
    fn flexible_shards_assemble_into_the_unsharded_map_bit_for_bit() {
        let mut input = FlexInput::seds_class();
        input.length_m = 2_000.0;
        input.segments = 2;
        input.max_duration_s = 3600.0;
        let omega = 1.1e-3;
        let grid = IpGrid {
            step_deg: 90.0,
            ..IpGrid::default()
        };
        let whole = flexible::map(&input, &grid, omega, &|_| {}).unwrap();
        let spec = MapSpec {
            model: MapModel::Flexible {
                input: Box::new(input),
                omega_rad_s: omega,
            },
            grid,
        };
        let merged = shards_of(&spec, 4, 2);
        assert_eq!(merged.sweep, whole.sweep);
        let max = whole
            .ips
            .iter()
            .map(|ip| ip.summary.max_tension_n)
            .fold(0.0, f64::max);
        assert_eq!(merged.max_tension_n, Some(max));
        assert!(max > 0.0);
    }

    #[test]
    fn a_stopped_map_resumed_from_its_lines_is_the_uninterrupted_map() {
        let spec = dumbbell(true, Formulation::Cartesian);
        let whole = spec.run(&|_| {}).unwrap();
        let stop = AtomicBool::new(false);
        struct StopAfterOne<'a>(MemoryCheckpoint<IpEnd>, &'a AtomicBool);
        impl Checkpoint<IpEnd> for StopAfterOne<'_> {
            type Error = GridError;
            fn save(&mut self, chunk: &[Finished<IpEnd>]) -> Result<(), GridError> {
                self.0.save(chunk)?;
                self.1.store(true, Ordering::SeqCst);
                Ok(())
            }
        }
        let shard = Shard::new(2, 3).unwrap();
        let opts = ResumeOptions {
            chunk_points: 4,
            stop: Some(&stop),
        };
        let mut first = StopAfterOne(MemoryCheckpoint::default(), &stop);
        let part = run_map(&spec, shard, Vec::new(), &opts, &mut first, &|_| {}).unwrap();
        assert_eq!(part.computed, 4);
        assert!(!part.is_complete());
        let text: String = first.0.points.iter().map(Finished::to_line).collect();
        let (back, dropped) = parse_lines::<IpEnd>(text.as_bytes());
        assert_eq!((back.len(), dropped), (4, 0));
        assert_eq!(back, first.0.points);
        let mut rest = MemoryCheckpoint::default();
        let done = run_map(&spec, shard, back, &ResumeOptions::default(), &mut rest, &|_| {}).unwrap();
        assert_eq!(done.resumed, 4);
        assert_eq!(done.computed, shard.indices(spec.len()).len() - 4);
        for f in &done.done {
            assert_eq!(f.summary.end, whole.sweep.ips[f.index].end, "IP {}", f.index);
        }
    }

    #[test]
    fn assembling_refuses_missing_duplicated_and_outside_ips() {
        let spec = dumbbell(true, Formulation::Cartesian);
        let whole = spec.run(&|_| {}).unwrap();
        let pts: Vec<(usize, IpEnd)> = whole
            .sweep
            .ips
            .iter()
            .enumerate()
            .map(|(i, r)| {
                (
                    i,
                    IpEnd {
                        end: r.end,
                        max_tension_n: None,
                    },
                )
            })
            .collect();
        let n = pts.len();
        assert_eq!(spec.assemble(pts.clone()).unwrap(), whole);
        let e = spec.assemble(pts[1..].to_vec()).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("1 of {n} grid points are missing (first: 0)")
        );
        let mut dup = pts.clone();
        dup.push(pts[3]);
        assert_eq!(spec.assemble(dup).unwrap_err(), GridError::Duplicate { index: 3 });
        let mut out = pts;
        out.push((n, out[0].1));
        assert!(matches!(spec.assemble(out), Err(GridError::OutOfGrid { .. })));
    }

    #[test]
    fn ip_lines_round_trip_bit_for_bit_and_damage_is_dropped() {
        let f = Finished {
            index: 7,
            summary: IpEnd {
                end: DeployEnd {
                    outcome: Outcome::Stopped,
                    final_fraction: 0.1 + 0.2,
                    stop_time: 1.0 / 3.0,
                    steps: 12,
                    rejected: 3,
                    closest_rate: f64::INFINITY,
                },
                max_tension_n: Some(0.012_345_678_901_234_5),
            },
            runtime_s: 0.25,
        };
        let line = f.to_line();
        let (back, dropped) = parse_lines::<IpEnd>(line.as_bytes());
        assert_eq!((back, dropped), (vec![f], 0));
        let bad = line.replacen("\"i\":7", "\"i\":8", 1);
        assert_eq!(parse_lines::<IpEnd>(bad.as_bytes()).1, 1);
        // A grid point's line is not a map IP's.
        assert_eq!(parse_lines::<IpEnd>(b"{\"i\":1} 0000000000000000\n").1, 1);
    }
}
