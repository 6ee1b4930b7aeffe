//! The SIMD-lane internals of the sweeps: lane jobs for a mission over the IP grid, and their
//! parallel integration in blocks of [`LANES`]-wide batches. Used by [`crate::short::sweep`] and
//! [`crate::short::grid`]; public only with the crate feature `internals`, for the throughput
//! bench (`cargo bench -p tetherdyn-analysis --features internals --bench throughput`). Not a
//! stable API.

use crate::short::ip::{classify_batch, DeployEnd, IpGrid, SweepOptions, BLOCK, LANES};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use tetherdyn_models::short::lanes::{CartesianLanes, LaneJob};
use tetherdyn_models::short::{InitialPosition, TensionLaw};
use tetherdyn_numerics::batch::{run_batch, BatchOptions, LaneOutcome};

/// Batch options derived from sweep options.
pub fn batch_options(opts: &SweepOptions) -> BatchOptions {
    BatchOptions {
        rtol: opts.rtol,
        atol: opts.atol,
        h_init: 1e-3,
        h_max: 1.0,
        t_end: opts.t_max,
        max_steps: 1_000_000,
    }
}

/// Runs friction-law jobs in SIMD lanes, in parallel blocks; `result[i]` belongs to `jobs[i]`.
/// `progress(n)` is called after each finished block of `n` trajectories.
pub fn run_lane_jobs(
    jobs: &[LaneJob],
    opts: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<DeployEnd> {
    run_lane_jobs_with_stop(jobs, opts, progress, None).expect("no stop flag")
}

/// [`run_lane_jobs`] that looks at `stop` before every block: once it is set, the blocks not
/// yet started are skipped and the result is `None`. Unstopped, the result is bit for bit
/// [`run_lane_jobs`]'s (every block runs exactly as there).
pub fn run_lane_jobs_with_stop(
    jobs: &[LaneJob],
    opts: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
    stop: Option<&AtomicBool>,
) -> Option<Vec<DeployEnd>> {
    let bo = batch_options(opts);
    let mut out = vec![LaneOutcome::<6>::default(); jobs.len()];
    let skipped = AtomicBool::new(false);
    out.par_chunks_mut(BLOCK)
        .zip(jobs.par_chunks(BLOCK))
        .for_each(|(o, j)| {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                skipped.store(true, Ordering::Relaxed);
                return;
            }
            let mut p = CartesianLanes::<LANES>::default();
            run_batch::<_, 6, LANES, 2>(&mut p, j, &bo, o);
            progress(j.len());
        });
    if skipped.load(Ordering::Relaxed) {
        return None;
    }
    Some(out.iter().map(classify_batch).collect())
}

/// Builds the lane jobs for one mission over a grid; returns the jobs and, per IP, the job index.
///
/// # Panics
/// If `law` is not a friction law (constant or quadratic); [`crate::short::sweep::sweep`] routes other laws to the
/// scalar path and never calls this with them.
pub fn lane_jobs_for(
    law: &TensionLaw,
    nd_speed: f64,
    grid: &IpGrid,
    opts: &SweepOptions,
    jobs: &mut Vec<LaneJob>,
) -> Vec<usize> {
    let thetas = grid.thetas();
    let phis = grid.phis();
    let np = phis.len();
    let first_col = first_column(grid, opts);
    let base = jobs.len();
    let ncols = np - first_col;
    for &t in &thetas {
        for &p in &phis[first_col..] {
            jobs.push(
                LaneJob::new(InitialPosition::from_deg(t, p), opts.eps, nd_speed, law).expect("friction law"),
            );
        }
    }
    let mut index = Vec::with_capacity(thetas.len() * np);
    for r in 0..thetas.len() {
        for c in 0..np {
            index.push(base + r * ncols + column_of(c, np, first_col) - first_col);
        }
    }
    index
}

/// The first phi column integrated: 0, or with the phi0 -> -phi0 mirror symmetry the middle one
/// (phi >= 0, the upper half including 0).
fn first_column(grid: &IpGrid, opts: &SweepOptions) -> usize {
    let mirror = opts.symmetry && grid.phi_symmetric();
    if mirror {
        grid.phis().len() / 2
    } else {
        0
    }
}

/// The phi column whose trajectory gives column `c`'s result: `c` itself, or its mirror image
/// when `c` is below the first column integrated.
fn column_of(c: usize, np: usize, first_col: usize) -> usize {
    if c >= first_col {
        c
    } else {
        np - 1 - c
    }
}

/// Builds the lane jobs for the IPs `ips` (indices into [`IpGrid::points`], theta-major) of one
/// mission: exactly the jobs [`lane_jobs_for`] builds for them (an IP below the mirror line takes
/// its mirror image's job), each once. Returns, per IP of `ips`, its job index. Because a lane's
/// result depends only on its job, the results are bitwise those of the whole sweep.
///
/// # Panics
/// If `law` is not a friction law, or an index is outside the grid.
pub fn ip_jobs_for(
    law: &TensionLaw,
    nd_speed: f64,
    grid: &IpGrid,
    opts: &SweepOptions,
    ips: &[usize],
    jobs: &mut Vec<LaneJob>,
) -> Vec<usize> {
    let thetas = grid.thetas();
    let phis = grid.phis();
    let np = phis.len();
    let first_col = first_column(grid, opts);
    let mut job_of = std::collections::HashMap::new();
    ips.iter()
        .map(|&i| {
            let (r, c) = (i / np, column_of(i % np, np, first_col));
            *job_of.entry((r, c)).or_insert_with(|| {
                jobs.push(
                    LaneJob::new(
                        InitialPosition::from_deg(thetas[r], phis[c]),
                        opts.eps,
                        nd_speed,
                        law,
                    )
                    .expect("friction law"),
                );
                jobs.len() - 1
            })
        })
        .collect()
}
