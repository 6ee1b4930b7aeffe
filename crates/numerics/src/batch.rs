//! Batched Dormand–Prince 5(4) over `W` SIMD lanes: `W` independent trajectories advance together,
//! each with its own time, step size, error control and terminal events; a lane whose trajectory
//! ends is refilled from the job queue at once. Written as plain lane loops that the compiler turns
//! into vector instructions; an AVX2 build of the same code is chosen at run time when the CPU has it.
//!
//! Every lane performs exactly the arithmetic of a one-lane run (Rust never fuses or reorders
//! floating-point operations), so a trajectory's result does not depend on its lane, the lane
//! width, the job order, the thread that ran it or the instruction set chosen.
//!
//! The step-size controller is a PI controller whose exponents are powers of two fractions,
//! fac = err^(3/16) / err_prev^(1/32), evaluated with square roots only (no `powf`), so that it
//! vectorises and is exact and portable.

#![allow(clippy::needless_range_loop)] // lane loops index several arrays by lane

use crate::crossing::{brent, crosses, step_crossing, StepEnds, FILTER_SAFETY};
use crate::tableau::{DP5_A, DP5_D, DP5_E};
use crate::Direction;

// Dormand & Prince (1980) 5(4) coefficients, taken from the order-checked tableau (tableau.rs).
const A21: f64 = DP5_A[1][0];
const A31: f64 = DP5_A[2][0];
const A32: f64 = DP5_A[2][1];
const A41: f64 = DP5_A[3][0];
const A42: f64 = DP5_A[3][1];
const A43: f64 = DP5_A[3][2];
const A51: f64 = DP5_A[4][0];
const A52: f64 = DP5_A[4][1];
const A53: f64 = DP5_A[4][2];
const A54: f64 = DP5_A[4][3];
const A61: f64 = DP5_A[5][0];
const A62: f64 = DP5_A[5][1];
const A63: f64 = DP5_A[5][2];
const A64: f64 = DP5_A[5][3];
const A65: f64 = DP5_A[5][4];
const A71: f64 = DP5_A[6][0];
const A73: f64 = DP5_A[6][2];
const A74: f64 = DP5_A[6][3];
const A75: f64 = DP5_A[6][4];
const A76: f64 = DP5_A[6][5];
const E1: f64 = DP5_E[0];
const E3: f64 = DP5_E[2];
const E4: f64 = DP5_E[3];
const E5: f64 = DP5_E[4];
const E6: f64 = DP5_E[5];
const E7: f64 = DP5_E[6];
// Dense output (Hairer's contd5, Shampine's 4th-order continuous extension).
const D1: f64 = DP5_D[0];
const D3: f64 = DP5_D[2];
const D4: f64 = DP5_D[3];
const D5: f64 = DP5_D[4];
const D6: f64 = DP5_D[5];
const D7: f64 = DP5_D[6];

const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// A family of autonomous ODE problems solved `W` at a time. Implementations should mark
/// [`LaneProblem::rhs`] and [`LaneProblem::events`] `#[inline(always)]` so they are compiled into
/// the vectorised driver.
pub trait LaneProblem<const N: usize, const W: usize, const E: usize> {
    /// What distinguishes one trajectory from another (initial state, parameters).
    type Job;
    /// Loads `job` into `lane` (storing its per-lane parameters); returns its initial state.
    fn load(&mut self, lane: usize, job: &Self::Job) -> [f64; N];
    /// y' = f(y) for all lanes; `y[i][l]` is component `i` of lane `l`.
    fn rhs(&self, y: &[[f64; W]; N], dy: &mut [[f64; W]; N]);
    /// Event function values g_k(y) for all lanes.
    fn events(&self, y: &[[f64; W]; N], g: &mut [[f64; W]; E]);
    /// The event function values of one lane at a single state (used to locate crossings).
    fn events_lane(&self, lane: usize, y: &[f64; N], g: &mut [f64; E]);
    /// Time derivatives of the event functions along the flow, dg_k/dt = ∇g_k(y) · f(y), for all
    /// lanes, given `dy` = f(y). They feed the filter that flags steps which may hide a pair of
    /// crossings between their ends ([`crate::crossing::may_cross_inside`]).
    fn event_rates(&self, y: &[[f64; W]; N], dy: &[[f64; W]; N], gd: &mut [[f64; W]; E]);
    /// Direction of each event; every event is terminal.
    fn directions(&self) -> [Direction; E];
}

/// Tolerances and limits of a batch run (the same for every job).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchOptions {
    /// Relative tolerance of the local error estimate (scaled by the larger of |y| at the step's
    /// two ends, per component).
    pub rtol: f64,
    /// Absolute tolerance of the local error estimate, in the units of the state.
    pub atol: f64,
    /// First trial step of every trajectory.
    pub h_init: f64,
    /// Largest step.
    pub h_max: f64,
    /// Integration ends at this time when no event occurred.
    pub t_end: f64,
    /// Attempted steps (accepted + rejected) after which a trajectory is abandoned.
    pub max_steps: u32,
}

/// How a batched trajectory ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BatchEnd {
    /// Terminal event `index` occurred.
    Event {
        /// Index of the event that fired, among the problem's `E` event functions.
        index: usize,
    },
    /// `t_end` reached without an event.
    #[default]
    EndTime,
    /// `max_steps` attempted.
    MaxSteps,
    /// The step size fell below the resolution of t.
    StepSizeUnderflow,
    /// The state or the error estimate became non-finite.
    NonFinite,
}

/// The end of one batched trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneOutcome<const N: usize> {
    /// Time at which the trajectory ended (the event time, `t_end`, or the end of the last accepted step).
    pub t: f64,
    /// State at `t` (from the dense output when an event ended the trajectory).
    pub y: [f64; N],
    /// Why the trajectory ended.
    pub end: BatchEnd,
    /// Accepted steps.
    pub accepted: u32,
    /// Rejected step attempts.
    pub rejected: u32,
    /// Closest approach to zero of event 0 at an extremum the in-step search refined (infinite
    /// when none): how near the trajectory came to grazing that event.
    pub closest: f64,
}

impl<const N: usize> Default for LaneOutcome<N> {
    fn default() -> Self {
        Self {
            t: 0.0,
            y: [0.0; N],
            end: BatchEnd::EndTime,
            accepted: 0,
            rejected: 0,
            closest: f64::INFINITY,
        }
    }
}

/// Solves every job; `out[i]` receives the end of `jobs[i]`. Chooses the AVX2 build when available.
pub fn run_batch<P, const N: usize, const W: usize, const E: usize>(
    problem: &mut P,
    jobs: &[P::Job],
    opts: &BatchOptions,
    out: &mut [LaneOutcome<N>],
) where
    P: LaneProblem<N, W, E>,
{
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU supports the features the function is compiled for.
            unsafe { run_avx2::<P, N, W, E>(problem, jobs, opts, out) };
            return;
        }
    }
    run_impl::<P, N, W, E>(problem, jobs, opts, out);
}

/// The portable (baseline instruction set) build of [`run_batch`], for tests and comparison.
pub fn run_batch_baseline<P, const N: usize, const W: usize, const E: usize>(
    problem: &mut P,
    jobs: &[P::Job],
    opts: &BatchOptions,
    out: &mut [LaneOutcome<N>],
) where
    P: LaneProblem<N, W, E>,
{
    run_impl::<P, N, W, E>(problem, jobs, opts, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2<P, const N: usize, const W: usize, const E: usize>(
    problem: &mut P,
    jobs: &[P::Job],
    opts: &BatchOptions,
    out: &mut [LaneOutcome<N>],
) where
    P: LaneProblem<N, W, E>,
{
    run_impl::<P, N, W, E>(problem, jobs, opts, out);
}

/// Per-lane bookkeeping that is not part of the vector arithmetic.
#[derive(Clone, Copy)]
struct LaneInfo {
    job: usize,
    active: bool,
    accepted: u32,
    rejected: u32,
}

/// Dense-output coefficients of one lane's accepted step (Hairer's rcont1..5).
struct Dense<const N: usize> {
    r: [[f64; N]; 5],
}

impl<const N: usize> Dense<N> {
    #[inline(always)]
    fn eval(&self, s: f64, out: &mut [f64; N]) {
        let s1 = 1.0 - s;
        for i in 0..N {
            let r = &self.r;
            out[i] = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])));
        }
    }
}

#[inline(always)]
fn run_impl<P, const N: usize, const W: usize, const E: usize>(
    problem: &mut P,
    jobs: &[P::Job],
    opts: &BatchOptions,
    out: &mut [LaneOutcome<N>],
) where
    P: LaneProblem<N, W, E>,
{
    assert_eq!(jobs.len(), out.len(), "one outcome slot per job");
    let dirs = problem.directions();
    let z = [[0.0f64; W]; N];
    let (mut y, mut ynew, mut ytmp) = (z, z, z);
    let (mut k1, mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) = (z, z, z, z, z, z, z);
    let mut t = [0.0f64; W];
    let mut h = [opts.h_init; W];
    // err_prev^(1/32) of the last accepted step (1e-4 floor as in Hairer's codes).
    let mut prev32 = [1.0f64; W];
    let mut g_old = [[0.0f64; W]; E];
    let mut g_new = [[0.0f64; W]; E];
    // Event rates dg/dt at the start (old) and end (new) of the current step.
    let mut gd_old = [[0.0f64; W]; E];
    let mut gd_new = [[0.0f64; W]; E];
    let mut info = [LaneInfo {
        job: 0,
        active: false,
        accepted: 0,
        rejected: 0,
    }; W];
    let mut next_job = 0usize;
    let mut closest = [f64::INFINITY; W];
    let mut need_k1 = [false; W];
    let tiny32 = (1e-4f64).sqrt().sqrt().sqrt().sqrt().sqrt();

    // Loads the next job into `lane`, or deactivates it (keeping a finite state) when none is left.
    macro_rules! refill {
        ($lane:expr) => {{
            let l = $lane;
            if next_job < jobs.len() {
                let y0 = problem.load(l, &jobs[next_job]);
                for i in 0..N {
                    y[i][l] = y0[i];
                }
                let mut g = [0.0; E];
                problem.events_lane(l, &y0, &mut g);
                for e in 0..E {
                    g_old[e][l] = g[e];
                }
                info[l] = LaneInfo {
                    job: next_job,
                    active: true,
                    accepted: 0,
                    rejected: 0,
                };
                t[l] = 0.0;
                h[l] = opts.h_init.min(opts.t_end);
                prev32[l] = 1.0;
                closest[l] = f64::INFINITY;
                need_k1[l] = true;
                next_job += 1;
            } else {
                info[l].active = false;
                h[l] = opts.h_init.min(opts.t_end);
                t[l] = 0.0;
            }
        }};
    }

    for l in 0..W {
        refill!(l);
    }
    problem.rhs(&y, &mut k1);
    problem.event_rates(&y, &k1, &mut gd_old);
    need_k1 = [false; W];

    while info.iter().any(|i| i.active) {
        if need_k1.iter().any(|&b| b) {
            problem.rhs(&y, &mut k7);
            for i in 0..N {
                for l in 0..W {
                    if need_k1[l] {
                        k1[i][l] = k7[i][l];
                    }
                }
            }
            problem.event_rates(&y, &k1, &mut gd_new);
            for e in 0..E {
                for l in 0..W {
                    if need_k1[l] {
                        gd_old[e][l] = gd_new[e][l];
                    }
                }
            }
            need_k1 = [false; W];
        }
        // Stages 2..7.
        for i in 0..N {
            for l in 0..W {
                ytmp[i][l] = y[i][l] + h[l] * (A21 * k1[i][l]);
            }
        }
        problem.rhs(&ytmp, &mut k2);
        for i in 0..N {
            for l in 0..W {
                ytmp[i][l] = y[i][l] + h[l] * (A31 * k1[i][l] + A32 * k2[i][l]);
            }
        }
        problem.rhs(&ytmp, &mut k3);
        for i in 0..N {
            for l in 0..W {
                ytmp[i][l] = y[i][l] + h[l] * (A41 * k1[i][l] + A42 * k2[i][l] + A43 * k3[i][l]);
            }
        }
        problem.rhs(&ytmp, &mut k4);
        for i in 0..N {
            for l in 0..W {
                ytmp[i][l] =
                    y[i][l] + h[l] * (A51 * k1[i][l] + A52 * k2[i][l] + A53 * k3[i][l] + A54 * k4[i][l]);
            }
        }
        problem.rhs(&ytmp, &mut k5);
        for i in 0..N {
            for l in 0..W {
                ytmp[i][l] = y[i][l]
                    + h[l]
                        * (A61 * k1[i][l]
                            + A62 * k2[i][l]
                            + A63 * k3[i][l]
                            + A64 * k4[i][l]
                            + A65 * k5[i][l]);
            }
        }
        problem.rhs(&ytmp, &mut k6);
        for i in 0..N {
            for l in 0..W {
                ynew[i][l] = y[i][l]
                    + h[l]
                        * (A71 * k1[i][l]
                            + A73 * k3[i][l]
                            + A74 * k4[i][l]
                            + A75 * k5[i][l]
                            + A76 * k6[i][l]);
            }
        }
        problem.rhs(&ynew, &mut k7);

        // Error norm per lane.
        let mut err2 = [0.0f64; W];
        for i in 0..N {
            for l in 0..W {
                let e = h[l]
                    * (E1 * k1[i][l]
                        + E3 * k3[i][l]
                        + E4 * k4[i][l]
                        + E5 * k5[i][l]
                        + E6 * k6[i][l]
                        + E7 * k7[i][l]);
                let sk = opts.atol + opts.rtol * y[i][l].abs().max(ynew[i][l].abs());
                let q = e / sk;
                err2[l] += q * q;
            }
        }
        let mut accept = [false; W];
        let mut hnew = [0.0f64; W];
        let mut new32 = [0.0f64; W];
        for l in 0..W {
            let err = (err2[l] * (1.0 / N as f64)).sqrt();
            let s1 = err.sqrt();
            let s2 = s1.sqrt();
            let s3 = s2.sqrt(); // err^(1/8)
            let s4 = s3.sqrt(); // err^(1/16)
            let s5 = s4.sqrt(); // err^(1/32)
            let ok = err <= 1.0;
            accept[l] = ok;
            let fac = if ok { (s3 * s4) / prev32[l] } else { s3 * s4 };
            // h_new = h * clamp(safety / fac, FAC_MIN, FAC_MAX); after a rejection never grow.
            // A non-finite error (overflow in a stage) shrinks the step hard and retries, as the
            // scalar stepper does; repeated failure ends in step-size underflow (NonFinite):
            // SAFETY / fac is NaN or 0 then, and f64::max picks FAC_MIN (branch-free).
            // Not `clamp`: it returns NaN for NaN, which must become FAC_MIN here.
            #[allow(clippy::manual_clamp)]
            let mut f = (SAFETY / fac).max(FAC_MIN).min(FAC_MAX);
            if !ok {
                f = f.min(1.0);
            }
            hnew[l] = (h[l] * f).min(opts.h_max);
            new32[l] = if err >= 1e-4 { s5 } else { tiny32 };
        }

        problem.events(&ynew, &mut g_new);
        problem.event_rates(&ynew, &k7, &mut gd_new);

        // Event flags per lane, branch-free so that the loops vectorise: a sign change in the
        // event's direction, or a step the mean-value filter says may hide a pair of crossings
        // (crossing::may_cross_inside, written out).
        let mut flag = [false; W];
        for e in 0..E {
            let dir = dirs[e];
            let (rise, fall) = match dir {
                Direction::Rising => (true, false),
                Direction::Falling => (false, true),
                Direction::Either => (true, true),
            };
            for l in 0..W {
                let (g0, g1) = (g_old[e][l], g_new[e][l]);
                let (d0, d1) = (gd_old[e][l], gd_new[e][l]);
                let cross = (rise & (g0 < 0.0) & (g1 >= 0.0)) | (fall & (g0 > 0.0) & (g1 <= 0.0));
                let finite = (g0 + g1 + d0 + d1).abs() < f64::INFINITY;
                let monotone = d0 * d1 > 0.0;
                let far = g0.abs() + g1.abs() > FILTER_SAFETY * h[l] * d0.abs().max(d1.abs());
                flag[l] |= cross | !finite | !(monotone | far);
            }
        }
        // Lanes that may end in this step: an event, the end time, or a failure.
        let mut special = [false; W];
        let mut any_special = false;
        for l in 0..W {
            let steps = info[l].accepted + info[l].rejected + 1;
            let mut s = steps >= opts.max_steps || !hnew[l].is_finite() || hnew[l] <= 0.0;
            if accept[l] {
                s |= t[l] + h[l] >= opts.t_end;
                s |= flag[l];
            } else {
                s |= h[l] <= f64::EPSILON * t[l].abs().max(1.0) * 4.0;
            }
            special[l] = s && info[l].active;
            any_special |= special[l];
        }

        // Lanes flagged `special` are examined one by one; those that really end are in `ended`.
        let mut ended = [false; W];
        if any_special {
            for l in 0..W {
                if !special[l] {
                    continue;
                }
                let i0 = info[l];
                let mut oc = LaneOutcome {
                    t: t[l],
                    y: [0.0; N],
                    end: BatchEnd::EndTime,
                    accepted: i0.accepted,
                    rejected: i0.rejected,
                    closest: closest[l],
                };
                for i in 0..N {
                    oc.y[i] = y[i][l];
                }
                let finite_new = (0..N).all(|i| ynew[i][l].is_finite());
                let steps = i0.accepted + i0.rejected + 1;
                if accept[l] && finite_new {
                    oc.accepted += 1;
                    // Earliest crossing among the events, searched on the dense output.
                    let hl = h[l];
                    let mut dense = Dense { r: [[0.0; N]; 5] };
                    for i in 0..N {
                        let ydiff = ynew[i][l] - y[i][l];
                        let bspl = hl * k1[i][l] - ydiff;
                        dense.r[0][i] = y[i][l];
                        dense.r[1][i] = ydiff;
                        dense.r[2][i] = bspl;
                        dense.r[3][i] = ydiff - hl * k7[i][l] - bspl;
                        dense.r[4][i] = hl
                            * (D1 * k1[i][l]
                                + D3 * k3[i][l]
                                + D4 * k4[i][l]
                                + D5 * k5[i][l]
                                + D6 * k6[i][l]
                                + D7 * k7[i][l]);
                    }
                    let tol = 1e-13 * t[l].abs().max(1.0) / hl;
                    let pb = &*problem;
                    let mut ys = [0.0; N];
                    let mut gs = [0.0; E];
                    let mut roots: [Option<f64>; E] = [None; E];
                    let mut c0 = closest[l];
                    let mut other = f64::INFINITY;
                    for e in 0..E {
                        let (g0, g1) = (g_old[e][l], g_new[e][l]);
                        let (r0, r1) = (gd_old[e][l] * hl, gd_new[e][l] * hl);
                        let mut gf = |s: f64| {
                            dense.eval(s, &mut ys);
                            pb.events_lane(l, &ys, &mut gs);
                            gs[e]
                        };
                        let c = if e == 0 { &mut c0 } else { &mut other };
                        roots[e] = step_crossing(&mut gf, &StepEnds::new(g0, g1, r0, r1), dirs[e], tol, c);
                    }
                    // No event may cross unseen before the earliest crossing: check each other
                    // event's sign there, and locate a crossing on [0, s] where it has changed.
                    loop {
                        let se = roots.iter().flatten().fold(f64::INFINITY, |a, &b| a.min(b));
                        if !se.is_finite() {
                            break;
                        }
                        dense.eval(se, &mut ys);
                        let mut ge = [0.0; E];
                        pb.events_lane(l, &ys, &mut ge);
                        let mut changed = false;
                        for e in 0..E {
                            if roots[e].is_some_and(|r| r <= se) {
                                continue;
                            }
                            if crosses(dirs[e], g_old[e][l], ge[e]) {
                                let mut gf = |s: f64| {
                                    dense.eval(s, &mut ys);
                                    pb.events_lane(l, &ys, &mut gs);
                                    gs[e]
                                };
                                let r = brent(&mut gf, 0.0, se, g_old[e][l], ge[e], tol);
                                roots[e] = Some(r.min(se));
                                changed = true;
                            }
                        }
                        if !changed {
                            break;
                        }
                    }
                    closest[l] = c0;
                    oc.closest = c0;
                    let mut best: Option<(usize, f64)> = None;
                    for (e, r) in roots.iter().enumerate() {
                        if let Some(sr) = *r {
                            if best.is_none_or(|(_, sb)| sr < sb) {
                                best = Some((e, sr));
                            }
                        }
                    }
                    if let Some((e, s)) = best {
                        dense.eval(s, &mut oc.y);
                        oc.t = t[l] + s * hl;
                        oc.end = BatchEnd::Event { index: e };
                    } else if t[l] + hl >= opts.t_end {
                        for i in 0..N {
                            oc.y[i] = ynew[i][l];
                        }
                        oc.t = opts.t_end;
                        oc.end = BatchEnd::EndTime;
                    } else if !hnew[l].is_finite() || hnew[l] <= 0.0 {
                        for i in 0..N {
                            oc.y[i] = ynew[i][l];
                        }
                        oc.t = t[l] + hl;
                        oc.end = BatchEnd::NonFinite;
                    } else if steps >= opts.max_steps {
                        for i in 0..N {
                            oc.y[i] = ynew[i][l];
                        }
                        oc.t = t[l] + hl;
                        oc.end = BatchEnd::MaxSteps;
                    } else {
                        // Flagged by the filter only, and no crossing: the lane goes on.
                        continue;
                    }
                } else {
                    oc.rejected += u32::from(!accept[l]);
                    oc.end = if !finite_new || !hnew[l].is_finite() {
                        BatchEnd::NonFinite
                    } else if steps >= opts.max_steps {
                        BatchEnd::MaxSteps
                    } else {
                        BatchEnd::StepSizeUnderflow
                    };
                }
                ended[l] = true;
                out[i0.job] = oc;
            }
        }

        // Advance every lane (vector selects), then refill the lanes that ended.
        for i in 0..N {
            for l in 0..W {
                let a = accept[l];
                y[i][l] = if a { ynew[i][l] } else { y[i][l] };
                k1[i][l] = if a { k7[i][l] } else { k1[i][l] };
            }
        }
        for e in 0..E {
            for l in 0..W {
                g_old[e][l] = if accept[l] { g_new[e][l] } else { g_old[e][l] };
                gd_old[e][l] = if accept[l] { gd_new[e][l] } else { gd_old[e][l] };
            }
        }
        for l in 0..W {
            let a = accept[l];
            t[l] = if a { t[l] + h[l] } else { t[l] };
            prev32[l] = if a { new32[l] } else { prev32[l] };
            h[l] = hnew[l].min(opts.t_end - t[l]).max(0.0);
            if a {
                info[l].accepted += 1;
            } else {
                info[l].rejected += 1;
            }
        }
        if any_special {
            for l in 0..W {
                if ended[l] {
                    refill!(l);
                }
            }
        }
        // Inactive lanes keep stepping harmlessly from a finite state; stop them from running far.
        for l in 0..W {
            if !info[l].active && (t[l] >= opts.t_end || h[l] <= 0.0) {
                t[l] = 0.0;
                h[l] = opts.h_init.min(opts.t_end);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = -y in lanes, each lane with its own frequency; event: y crosses zero falling.
    struct Osc<const W: usize> {
        w2: [f64; W],
    }

    impl<const W: usize> LaneProblem<2, W, 1> for Osc<W> {
        type Job = f64;
        fn load(&mut self, lane: usize, job: &f64) -> [f64; 2] {
            self.w2[lane] = job * job;
            [1.0, 0.0]
        }
        #[inline(always)]
        fn rhs(&self, y: &[[f64; W]; 2], dy: &mut [[f64; W]; 2]) {
            for l in 0..W {
                dy[0][l] = y[1][l];
                dy[1][l] = -self.w2[l] * y[0][l];
            }
        }
        #[inline(always)]
        fn events(&self, y: &[[f64; W]; 2], g: &mut [[f64; W]; 1]) {
            g[0] = y[0];
        }
        fn events_lane(&self, _lane: usize, y: &[f64; 2], g: &mut [f64; 1]) {
            g[0] = y[0];
        }
        fn event_rates(&self, _y: &[[f64; W]; 2], dy: &[[f64; W]; 2], gd: &mut [[f64; W]; 1]) {
            gd[0] = dy[0];
        }
        fn directions(&self) -> [Direction; 1] {
            [Direction::Falling]
        }
    }

    fn opts() -> BatchOptions {
        BatchOptions {
            rtol: 1e-10,
            atol: 1e-12,
            h_init: 1e-3,
            h_max: 1.0,
            t_end: 100.0,
            max_steps: 100_000,
        }
    }

    fn solve<const W: usize>(jobs: &[f64], baseline: bool) -> Vec<LaneOutcome<2>> {
        let mut p = Osc::<W> { w2: [0.0; W] };
        let mut out = vec![LaneOutcome::default(); jobs.len()];
        if baseline {
            run_batch_baseline::<_, 2, W, 1>(&mut p, jobs, &opts(), &mut out);
        } else {
            run_batch::<_, 2, W, 1>(&mut p, jobs, &opts(), &mut out);
        }
        out
    }

    #[test]
    fn event_time_of_cosine_is_quarter_period() {
        let jobs: Vec<f64> = (1..=13).map(|k| 0.5 + 0.25 * k as f64).collect();
        for (o, w) in solve::<4>(&jobs, false).iter().zip(&jobs) {
            assert_eq!(o.end, BatchEnd::Event { index: 0 });
            let exact = std::f64::consts::FRAC_PI_2 / w;
            assert!((o.t - exact).abs() < 1e-9, "w={w}: t={} exact={exact}", o.t);
            // The state is interpolated at the event: y ~ 0, y' = -w.
            assert!(o.y[0].abs() < 1e-9 && (o.y[1] + w).abs() < 1e-8, "{:?}", o.y);
        }
    }

    #[test]
    fn results_do_not_depend_on_lane_width_order_or_instruction_set() {
        let jobs: Vec<f64> = (0..37).map(|k| 0.3 + 0.11 * k as f64).collect();
        let a = solve::<1>(&jobs, true);
        let b = solve::<4>(&jobs, false);
        let c = solve::<8>(&jobs, false);
        let d = solve::<8>(&jobs, true);
        assert_eq!(a, b);
        assert_eq!(a, c);
        assert_eq!(a, d);
        let rev: Vec<f64> = jobs.iter().rev().copied().collect();
        let mut e = solve::<8>(&rev, false);
        e.reverse();
        assert_eq!(a, e);
    }

    #[test]
    fn end_time_without_event() {
        // With the event never firing (rising direction on a cosine that starts at 1 falls first,
        // but with t_end before the quarter period nothing crosses).
        let mut p = Osc::<4> { w2: [0.0; 4] };
        let jobs = [1.0, 2.0];
        let mut out = vec![LaneOutcome::default(); 2];
        let o = BatchOptions { t_end: 0.5, ..opts() };
        run_batch::<_, 2, 4, 1>(&mut p, &jobs, &o, &mut out);
        for (oc, w) in out.iter().zip(jobs) {
            assert_eq!(oc.end, BatchEnd::EndTime);
            assert_eq!(oc.t, 0.5);
            assert!((oc.y[0] - (w * 0.5f64).cos()).abs() < 1e-9);
        }
    }

    #[test]
    fn max_steps_is_reported() {
        let mut p = Osc::<4> { w2: [0.0; 4] };
        let jobs = [1.0];
        let mut out = vec![LaneOutcome::default(); 1];
        let o = BatchOptions {
            max_steps: 5,
            ..opts()
        };
        run_batch::<_, 2, 4, 1>(&mut p, &jobs, &o, &mut out);
        assert_eq!(out[0].end, BatchEnd::MaxSteps);
        assert_eq!(out[0].accepted + out[0].rejected, 5);
    }

    /// x'' = -w^2 x from (1, 0) with the event x = -1 + delta (falling): a dip far narrower than a
    /// step around t = pi / w, invisible to a sign test at the step ends.
    struct Dip<const W: usize> {
        w2: [f64; W],
        level: f64,
    }

    impl<const W: usize> LaneProblem<2, W, 1> for Dip<W> {
        type Job = f64;
        fn load(&mut self, lane: usize, job: &f64) -> [f64; 2] {
            self.w2[lane] = job * job;
            [1.0, 0.0]
        }
        fn rhs(&self, y: &[[f64; W]; 2], dy: &mut [[f64; W]; 2]) {
            for l in 0..W {
                dy[0][l] = y[1][l];
                dy[1][l] = -self.w2[l] * y[0][l];
            }
        }
        fn events(&self, y: &[[f64; W]; 2], g: &mut [[f64; W]; 1]) {
            for l in 0..W {
                g[0][l] = y[0][l] - self.level;
            }
        }
        fn events_lane(&self, _lane: usize, y: &[f64; 2], g: &mut [f64; 1]) {
            g[0] = y[0] - self.level;
        }
        fn event_rates(&self, _y: &[[f64; W]; 2], dy: &[[f64; W]; 2], gd: &mut [[f64; W]; 1]) {
            gd[0] = dy[0];
        }
        fn directions(&self) -> [Direction; 1] {
            [Direction::Falling]
        }
    }

    #[test]
    fn pair_of_crossings_inside_one_step_is_found_in_every_lane() {
        for delta in [1e-3, 1e-5, 1e-6] {
            let level = -1.0 + delta;
            let mut p = Dip::<4> { w2: [0.0; 4], level };
            let jobs: Vec<f64> = (0..11).map(|k| 0.5 + 0.1 * k as f64).collect();
            let mut out = vec![LaneOutcome::default(); jobs.len()];
            let o = BatchOptions {
                rtol: 1e-9,
                atol: 1e-12,
                ..opts()
            };
            run_batch::<_, 2, 4, 1>(&mut p, &jobs, &o, &mut out);
            for (oc, w) in out.iter().zip(&jobs) {
                let exact = level.acos() / w;
                assert_eq!(oc.end, BatchEnd::Event { index: 0 }, "w={w} delta={delta}");
                assert!(
                    (oc.t - exact).abs() < 1e-5 / w,
                    "w={w} delta={delta}: {} vs {exact}",
                    oc.t
                );
                assert!(oc.y[0] - level <= 1e-12);
            }
        }
    }
}
