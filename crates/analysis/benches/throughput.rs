//! Throughput benchmark (a bench binary, not a timed test): trajectories per second for one map
//! and for AD/PFD grids, batched SIMD lanes against the scalar integrator, 1 thread and all threads.
//!
//! Run: `cargo bench -p tetherdyn-analysis --features internals --bench throughput` (add `-- --quick` for fewer repeats,
//! `-- --log101` to include the 101 x 101 log plot).

use std::time::Instant;
use tetherdyn_analysis::fixtures::table_2_1_base;
use tetherdyn_analysis::short::lanes::{batch_options, lane_jobs_for, run_lane_jobs};
use tetherdyn_analysis::short::sweep::{deploy_scalar, summarize, sweep, IpGrid, SweepOptions, LANES};
use tetherdyn_models::short::lanes::CartesianLanes;
use tetherdyn_models::short::{InitialPosition, TensionLaw};
use tetherdyn_numerics::batch::{run_batch, run_batch_baseline, LaneOutcome};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn axis(lo: f64, hi: f64, n: usize, log: bool) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let f = i as f64 / (n - 1) as f64;
            if log {
                (lo.ln() + f * (hi.ln() - lo.ln())).exp()
            } else {
                lo + f * (hi - lo)
            }
        })
        .collect()
}

/// Runs a grid of missions by batching `chunk` points per lane-job call; returns (seconds, trajectories, IPs).
fn grid(tens: &[f64], speeds: &[f64], opts: &SweepOptions) -> (f64, usize, usize) {
    let g = IpGrid::default();
    let points: Vec<(f64, f64)> = tens
        .iter()
        .flat_map(|&t| speeds.iter().map(move |&v| (t, v)))
        .collect();
    let start = Instant::now();
    let mut trajectories = 0;
    let mut ips = 0;
    let mut ad_sum = 0.0;
    for chunk in points.chunks(32) {
        let mut jobs = Vec::new();
        let idx: Vec<Vec<usize>> = chunk
            .iter()
            .map(|&(t, v)| lane_jobs_for(&TensionLaw::Constant { nd_tension: t }, v, &g, opts, &mut jobs))
            .collect();
        let res = run_lane_jobs(&jobs, opts, &|_| {});
        trajectories += jobs.len();
        for ix in idx {
            ips += ix.len();
            let ends: Vec<_> = ix.iter().map(|&i| res[i]).collect();
            ad_sum += summarize(&ends).ad;
        }
    }
    assert!(ad_sum.is_finite());
    (start.elapsed().as_secs_f64(), trajectories, ips)
}

/// What every case shares: repeats, sweep options, IP grid, the base mission's law and speed, and
/// a one-thread pool.
struct Bench {
    reps: usize,
    opts: SweepOptions,
    g: IpGrid,
    law: TensionLaw,
    v0: f64,
    one: rayon::ThreadPool,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let log101 = args.iter().any(|a| a == "--log101");
    let reps = if quick { 5 } else { 30 };
    let opts = SweepOptions::default();
    let g = IpGrid::default();
    // The Table 2.1 base mission (T~0 = 1.6415, L~'0 = 1.4664 with the dissertation's GM).
    let nd = table_2_1_base().nondimensional();
    let law = TensionLaw::Constant {
        nd_tension: nd.nd_tension,
    };
    let v0 = nd.nd_speed;
    let threads = rayon::current_num_threads();
    println!(
        "tetherdyn throughput (rtol {:e}, atol {:e}, eps {:e}), {threads} threads",
        opts.rtol, opts.atol, opts.eps
    );
    println!("{:<48} {:>12} {:>14} {:>14}", "case", "time", "traj/s", "IPs/s");

    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let b = Bench {
        reps,
        opts,
        g,
        law,
        v0,
        one,
    };
    map_cases(&b);
    lane_cases(&b);
    scalar_case(&b);
    grid_cases(&b, log101);
}

/// The default map, 1 thread and all threads, then without the phi mirror.
fn map_cases(b: &Bench) {
    for (name, pool_threads) in [
        ("default map (1369 IPs), 1 thread", 1usize),
        ("default map (1369 IPs), all threads", 0),
    ] {
        let mut t = Vec::new();
        let mut n = 0;
        for _ in 0..b.reps {
            let s = Instant::now();
            let sw = if pool_threads == 1 {
                b.one.install(|| sweep(&b.law, b.v0, &b.g, &b.opts))
            } else {
                sweep(&b.law, b.v0, &b.g, &b.opts)
            };
            t.push(s.elapsed().as_secs_f64());
            n = sw.trajectories;
        }
        let m = median(t);
        println!(
            "{:<48} {:>10.2}ms {:>14.0} {:>14.0}",
            name,
            m * 1e3,
            n as f64 / m,
            1369.0 / m
        );
    }
    // Same map without the phi mirror (every IP integrated).
    {
        let o = SweepOptions {
            symmetry: false,
            ..b.opts
        };
        let mut t = Vec::new();
        for _ in 0..b.reps {
            let s = Instant::now();
            b.one.install(|| sweep(&b.law, b.v0, &b.g, &o));
            t.push(s.elapsed().as_secs_f64());
        }
        let m = median(t);
        println!(
            "{:<48} {:>10.2}ms {:>14.0} {:>14.0}",
            "default map, no mirror, 1 thread",
            m * 1e3,
            1369.0 / m,
            1369.0 / m
        );
    }
}

/// The default map's lanes with AVX2 dispatch and built for the baseline instruction set (SSE2), 1 thread.
fn lane_cases(b: &Bench) {
    let mut jobs = Vec::new();
    lane_jobs_for(&b.law, b.v0, &b.g, &b.opts, &mut jobs);
    let bo = batch_options(&b.opts);
    let mut out = vec![LaneOutcome::<6>::default(); jobs.len()];
    for (name, avx) in [
        ("default map lanes, AVX2 dispatch, 1 thread", true),
        ("default map lanes, baseline SSE2, 1 thread", false),
    ] {
        let mut t = Vec::new();
        for _ in 0..b.reps {
            let s = Instant::now();
            let mut p = CartesianLanes::<LANES>::default();
            if avx {
                run_batch::<_, 6, LANES, 2>(&mut p, &jobs, &bo, &mut out);
            } else {
                run_batch_baseline::<_, 6, LANES, 2>(&mut p, &jobs, &bo, &mut out);
            }
            t.push(s.elapsed().as_secs_f64());
        }
        let m = median(t);
        println!(
            "{:<48} {:>10.2}ms {:>14.0} {:>14}",
            name,
            m * 1e3,
            jobs.len() as f64 / m,
            ""
        );
    }
}

/// Scalar (one trajectory at a time) DP5 on the same IPs, 1 thread.
fn scalar_case(b: &Bench) {
    let pts = b.g.points();
    let mut t = Vec::new();
    for _ in 0..b.reps.min(5) {
        let s = Instant::now();
        let mut acc = 0.0;
        for &(th, ph) in &pts {
            acc += deploy_scalar(
                &b.law,
                b.v0,
                InitialPosition::from_deg(th, ph),
                &b.opts,
                &mut |_, _| {},
            )
            .0
            .final_fraction;
        }
        assert!(acc > 0.0);
        t.push(s.elapsed().as_secs_f64());
    }
    let m = median(t);
    println!(
        "{:<48} {:>10.2}ms {:>14.0} {:>14.0}",
        "default map, scalar DP5, no mirror, 1 thread",
        m * 1e3,
        1369.0 / m,
        1369.0 / m
    );
}

/// Grids over the dissertation's ranges (and the 101 x 101 log plot with `log101`).
fn grid_cases(b: &Bench, log101: bool) {
    let (opts, one) = (&b.opts, &b.one);
    let lin = (axis(0.1, 220.0, 30, false), axis(0.2, 22.0, 30, false));
    let (s, n, ips) = grid(&lin.0, &lin.1, opts);
    println!(
        "{:<48} {:>11.2}s {:>14.0} {:>14.0}",
        "30 x 30 grid (1.23 M IPs), all threads",
        s,
        n as f64 / s,
        ips as f64 / s
    );
    let lg = (axis(0.1, 220.0, 30, true), axis(0.2, 22.0, 30, true));
    let (s, n, ips) = grid(&lg.0, &lg.1, opts);
    println!(
        "{:<48} {:>11.2}s {:>14.0} {:>14.0}",
        "30 x 30 log grid, all threads",
        s,
        n as f64 / s,
        ips as f64 / s
    );
    let (s, n, ips) = one.install(|| grid(&lg.0, &lg.1, opts));
    println!(
        "{:<48} {:>11.2}s {:>14.0} {:>14.0}",
        "30 x 30 log grid, 1 thread",
        s,
        n as f64 / s,
        ips as f64 / s
    );
    if log101 {
        let lg = (axis(0.1, 220.0, 101, true), axis(0.2, 22.0, 101, true));
        let (s, n, ips) = grid(&lg.0, &lg.1, opts);
        println!(
            "{:<48} {:>11.2}s {:>14.0} {:>14.0}",
            "101 x 101 log plot (13.97 M IPs), all threads",
            s,
            n as f64 / s,
            ips as f64 / s
        );
    }
}
