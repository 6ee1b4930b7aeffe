//! The adaptive step loop shared by both methods: stages, error norm, PI step-size control,
//! automatic initial step and lazily built dense output. Arrays only; nothing is allocated.

use std::cell::{Cell, RefCell};

use crate::tableau::*;
use crate::OdeSystem;

/// Which Runge–Kutta pair to integrate with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Method {
    /// Dormand–Prince 5(4) with Shampine's 4th-order dense output (MATLAB's `ode45`, Hairer's DOPRI5).
    Dopri5,
    /// Dormand–Prince 8(5,3) with 7th-order dense output (Hairer's DOP853).
    Dop853,
}

impl Method {
    /// Order used by the initial-step heuristic.
    pub(crate) fn order(self) -> i32 {
        match self {
            Method::Dopri5 => 5,
            Method::Dop853 => 8,
        }
    }

    /// Step-size controller constants (beta, exponent, 1/fac_min, 1/fac_max) as in Hairer's codes.
    pub(crate) fn controller(self) -> Controller {
        match self {
            // dopri5.f: fac1 = 0.2, fac2 = 10, beta = 0.04, expo1 = 1/5 - 0.75 beta.
            Method::Dopri5 => Controller {
                beta: 0.04,
                expo: 0.2 - 0.04 * 0.75,
                fac_min: 0.2,
                fac_max: 10.0,
            },
            // dop853.f: fac1 = 0.333, fac2 = 6, expo1 = 1/8 - 0.2 beta; its default beta is 0, but we
            // use the allowed 0.04 (PI control): fewer rejections on Kepler e = 0.5, same accuracy.
            Method::Dop853 => Controller {
                beta: 0.04,
                expo: 1.0 / 8.0 - 0.2 * 0.04,
                fac_min: 0.333,
                fac_max: 6.0,
            },
        }
    }

    pub(crate) fn last_stage(self) -> usize {
        match self {
            Method::Dopri5 => DP5_S - 1,
            Method::Dop853 => D8_STEP,
        }
    }
}

/// The step-size controller of both steppers (this one and [`crate::dynamic`]).
#[derive(Clone, Copy)]
pub(crate) struct Controller {
    pub(crate) beta: f64,
    pub(crate) expo: f64,
    pub(crate) fac_min: f64,
    pub(crate) fac_max: f64,
}

const SAFE: f64 = 0.9;

impl Controller {
    /// The step after an accepted one of size `h` with `fac11` = err^expo: PI control
    /// (Gustafsson), h_new = h · safe · err^-expo · err_old^beta, bounded; no growth right after
    /// a rejection.
    pub(crate) fn after_accepted(&self, h: f64, fac11: f64, facold: f64, last_rejected: bool) -> f64 {
        let fac = fac11 / facold.powf(self.beta);
        let fac = (1.0 / self.fac_max).max((1.0 / self.fac_min).min(fac / SAFE));
        let h_new = h / fac;
        if last_rejected {
            h_new.min(h)
        } else {
            h_new
        }
    }

    /// The retry after a rejected step of size `h` with `fac11` = err^expo.
    pub(crate) fn after_rejected(&self, h: f64, fac11: f64) -> f64 {
        h / (1.0 / self.fac_min).min(fac11 / SAFE)
    }
}

/// The step to try from `t` towards `t_end` given the controller's proposal `h_next`, and
/// whether it lands on `t_end`: the last step is stretched by at most 1 % (as dopri5.f does)
/// but never beyond h_max (then the rest is split in two). A step too small to change t is
/// step-size underflow, reported as `NonFinite` when the shrinking came from non-finite
/// states.
pub(crate) fn plan_step(
    t: f64,
    t_end: f64,
    h_next: f64,
    opts: &Options,
    last_nonfinite: bool,
) -> Result<(f64, bool), Termination> {
    let mut h = match opts.fixed_step {
        Some(hf) => hf,
        None => h_next.min(opts.h_max),
    };
    let mut last = false;
    let rest = t_end - t;
    if t + 1.01 * h >= t_end {
        if opts.fixed_step.is_some() || rest <= opts.h_max {
            h = rest;
            last = true;
        } else {
            h = 0.5 * rest;
        }
    }
    if h.is_nan() || h <= 0.0 || 0.1 * h <= t.abs() * f64::EPSILON {
        return Err(if last_nonfinite {
            Termination::NonFinite
        } else {
            Termination::StepSizeUnderflow
        });
    }
    Ok((h, last))
}

/// Tolerances and limits of an integration.
#[derive(Clone, Debug)]
pub struct Options {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// First step; `None` picks it automatically (Hairer's `hinit`).
    pub h_init: Option<f64>,
    /// Largest step allowed.
    pub h_max: f64,
    /// Most step attempts (accepted + rejected) before giving up with [`Termination::MaxSteps`].
    pub max_steps: usize,
    /// Extension: integrate with this constant step and no error control (for convergence
    /// studies); the last step is clipped to land on `t_end`. `None` (default) = adaptive.
    pub fixed_step: Option<f64>,
    /// Output sampling for [`crate::solve`]: `Some(dt)` calls the observer at t0 + k·dt from the
    /// dense output (and at the end or terminal event) instead of at every step end.
    pub sample_interval: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_init: None,
            h_max: f64::INFINITY,
            max_steps: 1_000_000,
            fixed_step: None,
            sample_interval: None,
        }
    }
}

/// Work counters of an integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Calls of [`OdeSystem::rhs`], including the initial-step estimate and dense-output stages.
    pub rhs_evals: usize,
}

/// Why an integration stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Termination {
    /// Reached `t_end`.
    EndTime,
    /// A terminal event fired (index into the event slice).
    Event {
        /// Index of the event that fired, into the event slice.
        index: usize,
    },
    /// `Options::max_steps` attempts were used up.
    MaxSteps,
    /// The step size fell below the resolution of `t`.
    StepSizeUnderflow,
    /// The state or its derivative became non-finite and shrinking the step did not help.
    NonFinite,
}

/// Stage storage and dense-output coefficients; in a `RefCell` so that [`Stepper::dense`] can build
/// the coefficients lazily through `&self` (DOP853 needs three extra stages for them).
struct Work<const N: usize> {
    k: [[f64; N]; D8_S],
    r: [[f64; N]; 8],
    ready: bool,
}

/// Step-by-step integrator with dense output over the last accepted step.
pub struct Stepper<'s, S: OdeSystem<N> + ?Sized, const N: usize> {
    method: Method,
    sys: &'s S,
    opts: Options,
    t_end: f64,
    t: f64,
    y: [f64; N],
    t_prev: f64,
    y_prev: [f64; N],
    /// Length of the last accepted step (0 before the first).
    h_last: f64,
    /// Proposed next step.
    h: f64,
    facold: f64,
    last_rejected: bool,
    last_nonfinite: bool,
    /// k[last_stage] holds f(t, y) and must become k[0] before the next attempt.
    fsal_pending: bool,
    failed: Option<Termination>,
    stats: Stats,
    dense_evals: Cell<usize>,
    work: RefCell<Work<N>>,
}

fn all_finite<const N: usize>(v: &[f64; N]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The stage coefficients of a Runge–Kutta tableau: the matrix `a` and the nodes `c`.
struct Tableau<'t, const M: usize> {
    a: &'t [[f64; M]; M],
    c: &'t [f64; M],
}

const DP5: Tableau<'static, DP5_S> = Tableau { a: &DP5_A, c: &DP5_C };
const D8: Tableau<'static, D8_S> = Tableau { a: &D8_A, c: &D8_C };

/// A step of length `h` from `(t, y)`.
struct StepFrom<'y, const N: usize> {
    t: f64,
    y: &'y [f64; N],
    h: f64,
}

/// Evaluates the stages `range` of the tableau `tab` for the step `step` into `k`.
fn stages<S: OdeSystem<N> + ?Sized, const N: usize, const M: usize>(
    sys: &S,
    step: &StepFrom<'_, N>,
    tab: &Tableau<'_, M>,
    k: &mut [[f64; N]],
    range: std::ops::Range<usize>,
) {
    let StepFrom { t, y, h } = *step;
    let mut ytmp = [0.0; N];
    for i in range {
        let (done, rest) = k.split_at_mut(i);
        combine(y, h, &tab.a[i], done, &mut ytmp);
        sys.rhs(t + tab.c[i] * h, &ytmp, &mut rest[0]);
    }
}

/// out = y + h Σ_j w_j k_j over the stages in `k`.
#[inline]
fn combine<const N: usize>(y: &[f64; N], h: f64, w: &[f64], k: &[[f64; N]], out: &mut [f64; N]) {
    let mut acc = [0.0; N];
    for (wj, kj) in w.iter().zip(k) {
        if *wj != 0.0 {
            for n in 0..N {
                acc[n] += wj * kj[n];
            }
        }
    }
    for n in 0..N {
        out[n] = y[n] + h * acc[n];
    }
}

impl<'s, S: OdeSystem<N> + ?Sized, const N: usize> Stepper<'s, S, N> {
    /// Prepares an integration of `sys` from `(t0, y0)` towards `t_end` (≥ t0): evaluates f(t0, y0)
    /// and, unless given, estimates the first step (one more evaluation).
    pub fn new(method: Method, sys: &'s S, t0: f64, y0: [f64; N], t_end: f64, opts: &Options) -> Self {
        assert!(
            t_end >= t0,
            "Stepper integrates forward only: t_end ({t_end}) < t0 ({t0})"
        );
        let mut work = Work {
            k: [[0.0; N]; D8_S],
            r: [[0.0; N]; 8],
            ready: false,
        };
        sys.rhs(t0, &y0, &mut work.k[0]);
        let mut stats = Stats {
            rhs_evals: 1,
            ..Stats::default()
        };
        let finite = all_finite(&y0) && all_finite(&work.k[0]);
        let h = if let Some(h) = opts.fixed_step {
            h
        } else if let Some(h) = opts.h_init {
            h.min(opts.h_max)
        } else if finite {
            stats.rhs_evals += 1;
            initial_step(method, sys, t0, &y0, &work.k[0], opts)
        } else {
            0.0
        };
        Self {
            method,
            sys,
            opts: opts.clone(),
            t_end,
            t: t0,
            y: y0,
            t_prev: t0,
            y_prev: y0,
            h_last: 0.0,
            h,
            facold: 1e-4,
            last_rejected: false,
            last_nonfinite: false,
            fsal_pending: false,
            failed: if finite {
                None
            } else {
                Some(Termination::NonFinite)
            },
            stats,
            dense_evals: Cell::new(0),
            work: RefCell::new(work),
        }
    }

    /// Advances by one accepted step (retrying rejected attempts internally). `Ok(true)`: a step was
    /// taken and t < t_end; `Ok(false)`: t_end is reached (repeats without work).
    pub fn step(&mut self) -> Result<bool, Termination> {
        if let Some(e) = self.failed {
            return Err(e);
        }
        if self.t >= self.t_end {
            return Ok(false);
        }
        let method = self.method;
        let last_stage = method.last_stage();
        let ctrl = method.controller();
        let n_f = N.max(1) as f64;
        let w = self.work.get_mut();
        if self.fsal_pending {
            w.k[0] = w.k[last_stage];
            self.fsal_pending = false;
        }
        w.ready = false;
        let (t, y) = (self.t, self.y);
        loop {
            if self.stats.accepted + self.stats.rejected >= self.opts.max_steps {
                self.failed = Some(Termination::MaxSteps);
                return Err(Termination::MaxSteps);
            }
            let (h, last) = match plan_step(t, self.t_end, self.h, &self.opts, self.last_nonfinite) {
                Ok(p) => p,
                Err(e) => {
                    self.failed = Some(e);
                    return Err(e);
                }
            };
            let t_new = if last { self.t_end } else { t + h };

            // Stages, new state and error norm.
            let mut y_new = [0.0; N];
            let err = match method {
                Method::Dopri5 => {
                    stages(self.sys, &StepFrom { t, y: &y, h }, &DP5, &mut w.k, 1..DP5_S - 1);
                    combine(&y, h, &DP5_B, &w.k[..DP5_S - 1], &mut y_new);
                    self.sys.rhs(t_new, &y_new, &mut w.k[DP5_S - 1]);
                    self.stats.rhs_evals += DP5_S - 1;
                    let mut sum = 0.0;
                    for n in 0..N {
                        let mut e = 0.0;
                        for (ej, kj) in DP5_E.iter().zip(&w.k) {
                            e += ej * kj[n];
                        }
                        let sk = self.opts.atol + self.opts.rtol * y[n].abs().max(y_new[n].abs());
                        sum += (h * e / sk).powi(2);
                    }
                    (sum / n_f).sqrt()
                }
                Method::Dop853 => {
                    stages(self.sys, &StepFrom { t, y: &y, h }, &D8, &mut w.k, 1..D8_STEP);
                    combine(&y, h, &D8_B, &w.k[..D8_STEP], &mut y_new);
                    self.stats.rhs_evals += D8_STEP - 1;
                    // Hairer's combined 5th/3rd-order estimate (dop853.f), an RMS norm of
                    // err5 damped where the 3rd-order estimate says it is unreliable.
                    let (mut e5s, mut e3s) = (0.0, 0.0);
                    for n in 0..N {
                        let (mut e5, mut e3) = (0.0, 0.0);
                        for j in 0..D8_STEP {
                            e5 += D8_E5[j] * w.k[j][n];
                            e3 += D8_E3[j] * w.k[j][n];
                        }
                        let sk = self.opts.atol + self.opts.rtol * y[n].abs().max(y_new[n].abs());
                        e5s += (e5 / sk).powi(2);
                        e3s += (e3 / sk).powi(2);
                    }
                    let mut deno = e5s + 0.01 * e3s;
                    if deno <= 0.0 {
                        deno = 1.0;
                    }
                    h * e5s * (1.0 / (n_f * deno)).sqrt()
                }
            };

            let fixed = self.opts.fixed_step.is_some();
            let mut ok = all_finite(&y_new) && err.is_finite();
            if ok && (fixed || err <= 1.0) && method == Method::Dop853 {
                self.sys.rhs(t_new, &y_new, &mut w.k[D8_STEP]);
                self.stats.rhs_evals += 1;
                ok = all_finite(&w.k[D8_STEP]);
            }
            if ok && method == Method::Dopri5 {
                ok = all_finite(&w.k[DP5_S - 1]);
            }
            if !ok {
                if fixed {
                    self.failed = Some(Termination::NonFinite);
                    return Err(Termination::NonFinite);
                }
                // Shrink hard and retry; repeated failure ends in underflow reported as NonFinite.
                self.stats.rejected += 1;
                self.last_rejected = true;
                self.last_nonfinite = true;
                self.h = h * ctrl.fac_min;
                continue;
            }

            let fac11 = err.powf(ctrl.expo);
            if fixed || err <= 1.0 {
                if !fixed {
                    self.h = ctrl.after_accepted(h, fac11, self.facold, self.last_rejected);
                    self.facold = err.max(1e-4);
                }
                self.stats.accepted += 1;
                self.last_rejected = false;
                self.last_nonfinite = false;
                self.fsal_pending = true;
                self.t_prev = t;
                self.y_prev = y;
                self.t = t_new;
                self.y = y_new;
                self.h_last = h;
                return Ok(self.t < self.t_end);
            }
            self.stats.rejected += 1;
            self.last_rejected = true;
            self.last_nonfinite = false;
            self.h = ctrl.after_rejected(h, fac11);
        }
    }

    /// Current time (end of the last accepted step).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    /// Start of the last accepted step (t0 before the first step).
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// State at [`Stepper::t_prev`].
    pub fn y_prev(&self) -> &[f64; N] {
        &self.y_prev
    }

    /// f(t_prev, y_prev): the derivative at the start of the last accepted step (no evaluation).
    pub fn f_prev(&self) -> [f64; N] {
        self.work.borrow().k[0]
    }

    /// f(t, y): the derivative at the current state (no evaluation; both methods have it).
    pub fn f(&self) -> [f64; N] {
        let w = self.work.borrow();
        if self.h_last == 0.0 {
            w.k[0]
        } else {
            w.k[self.method.last_stage()]
        }
    }

    /// Method's own continuous extension over the last accepted step, valid for t in
    /// [t_prev, t] after a successful [`Stepper::step`] (4th order for DOPRI5, 7th for DOP853).
    /// The first call per step for DOP853 costs three evaluations of f.
    pub fn dense(&self, t: f64, out: &mut [f64; N]) {
        if self.h_last == 0.0 {
            *out = self.y;
            return;
        }
        let mut guard = self.work.borrow_mut();
        let w = &mut *guard;
        if !w.ready {
            match self.method {
                Method::Dopri5 => dp5_dense_coeffs(&self.y_prev, &self.y, &w.k, self.h_last, &mut w.r),
                Method::Dop853 => {
                    let step = StepFrom {
                        t: self.t_prev,
                        y: &self.y_prev,
                        h: self.h_last,
                    };
                    stages(self.sys, &step, &D8, &mut w.k, 13..D8_S);
                    self.dense_evals.set(self.dense_evals.get() + (D8_S - 13));
                    d8_dense_coeffs(&self.y_prev, &self.y, &w.k, self.h_last, &mut w.r);
                }
            }
            w.ready = true;
        }
        let theta = (t - self.t_prev) / self.h_last;
        match self.method {
            Method::Dopri5 => dp5_dense_eval(&w.r, theta, out),
            Method::Dop853 => d8_dense_eval(&w.r, theta, out),
        }
    }

    /// Work done so far.
    pub fn stats(&self) -> Stats {
        let mut s = self.stats;
        s.rhs_evals += self.dense_evals.get();
        s
    }
}

/// Hairer's initial step size (HNW I, §II.4): an explicit Euler step of size h0 = 0.01‖y‖/‖f‖
/// estimates ‖y''‖, then h = min(100 h0, (0.01 / max(‖f‖, ‖y''‖))^(1/p)). One evaluation of f.
fn initial_step<S: OdeSystem<N> + ?Sized, const N: usize>(
    method: Method,
    sys: &S,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    opts: &Options,
) -> f64 {
    let mut sk = [0.0; N];
    let (mut dnf, mut dny) = (0.0, 0.0);
    for n in 0..N {
        sk[n] = opts.atol + opts.rtol * y0[n].abs();
        dnf += (f0[n] / sk[n]).powi(2);
        dny += (y0[n] / sk[n]).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(opts.h_max);
    let mut y1 = [0.0; N];
    for n in 0..N {
        y1[n] = y0[n] + h * f0[n];
    }
    let mut f1 = [0.0; N];
    sys.rhs(t0 + h, &y1, &mut f1);
    let mut der2 = 0.0;
    for n in 0..N {
        der2 += ((f1[n] - f0[n]) / sk[n]).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / method.order() as f64)
    };
    let h = (100.0 * h).min(h1).min(opts.h_max);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        1e-6_f64.min(opts.h_max)
    }
}
