//! The driver: integrates with a [`Stepper`], locates event crossings on the dense output and
//! reports them.

use crate::crossing::{brent, crosses, may_cross_inside, step_crossing, StepEnds};
use crate::stepper::{Method, Options, Stats, Stepper, Termination};
use crate::{Direction, OdeSystem};

/// A scalar event function g(t, y) whose sign change in `direction` is a crossing.
pub struct Event<'a, const N: usize> {
    /// The event function.
    pub g: &'a dyn Fn(f64, &[f64; N]) -> f64,
    /// Which sign changes count.
    pub direction: Direction,
    /// Whether a crossing stops the integration.
    pub terminal: bool,
}

/// Result of [`solve`].
#[derive(Clone, Debug)]
pub struct Solution<const N: usize> {
    /// Final time: t_end, the terminal event's time, or where the integration failed.
    pub t: f64,
    /// State at `t` (interpolated for a terminal event).
    pub y: [f64; N],
    /// Why the integration stopped.
    pub termination: Termination,
    /// Work counters.
    pub stats: Stats,
    /// Every event crossing found, in time order: (event index, time, interpolated state),
    /// the terminal one included.
    pub events: Vec<(usize, f64, [f64; N])>,
    /// Per event, the closest approach of g to zero at an extremum the in-step search refined
    /// (infinite when none): how near the trajectory came to grazing it.
    pub closest: Vec<f64>,
}

/// The interval of an integration: from the state `y0` at `t0` to the end time `t_end`.
#[derive(Clone, Copy, Debug)]
pub struct Span<const N: usize> {
    /// Start time.
    pub t0: f64,
    /// State at `t0`.
    pub y0: [f64; N],
    /// End time (> t0).
    pub t_end: f64,
}

impl<const N: usize> Span<N> {
    /// From `y0` at `t0` to `t_end`.
    pub const fn new(t0: f64, y0: [f64; N], t_end: f64) -> Self {
        Span { t0, y0, t_end }
    }
}

/// Integrates `sys` over `span`, from `(t0, y0)` to `t_end` (> t0), or until a terminal event. `observer` is
/// called with (t0, y0), after every accepted step with the step-end state, and finally with the
/// terminal event's (t, y) instead of that step's end. In each accepted step, every event whose sign
/// changes between the step ends, or whose values and rates at the ends allow a pair of crossings
/// inside the step (the mean-value filter of [`crate::crossing`]), is searched on the dense output
/// for its earliest crossing, which Brent's method locates to |Δt| ≲ 1e-13·max(1, |t|). The
/// earliest terminal crossing wins, and every other event is checked at that time, so that no
/// crossing before it goes unseen (g exactly 0 at a crossing time counts). With
/// `opts.sample_interval = Some(dt)` the observer sees (t0, y0), the dense output at every
/// t0 + k·dt, and the final state, instead of the step ends.
pub fn solve<S: OdeSystem<N> + ?Sized, const N: usize>(
    method: Method,
    sys: &S,
    span: &Span<N>,
    opts: &Options,
    events: &[Event<'_, N>],
    observer: &mut dyn FnMut(f64, &[f64; N]),
) -> Solution<N> {
    let Span { t0, y0, t_end } = *span;
    let mut st = Stepper::new(method, sys, t0, y0, t_end, opts);
    observer(t0, &y0);
    let mut ev = Scratch::new(events, t0, &y0);
    let mut samples = Samples {
        dt: opts.sample_interval.filter(|d| d.is_finite() && *d > 0.0),
        t0,
        k: 1,
    };
    let mut first = true;
    let termination = loop {
        match st.step() {
            Ok(more) => {
                let (tp, tn) = (st.t_prev(), st.t());
                let h = tn - tp;
                if first {
                    ev.rates_at_start(&st, events, h);
                    first = false;
                }
                let tol = 1e-13 * tn.abs().max(1.0) / h;
                if ev.locate(&st, events, h, tol) {
                    ev.check_before_terminal(&st, events, tol * h);
                    if let Some(sol) = ev.report(&st, events, &mut samples, observer) {
                        return sol;
                    }
                }
                ev.g_prev.copy_from_slice(&ev.g_new);
                ev.gd_prev.copy_from_slice(&ev.gd_new);
                if samples.dt.is_some() {
                    samples.emit(&st, tn, observer);
                    if !more {
                        observer(tn, st.y());
                    }
                } else {
                    observer(tn, st.y());
                }
                if !more {
                    break Termination::EndTime;
                }
            }
            Err(e) => break e,
        }
    };
    Solution {
        t: st.t(),
        y: *st.y(),
        termination,
        stats: st.stats(),
        events: ev.found,
        closest: ev.closest,
    }
}

/// Rate dg/dt of `ev` along the flow at a state (t, y) with y' = f and g = g(t, y), by a forward
/// difference of size `delta` (only the mean-value filter uses it).
fn rate<const N: usize>(ev: &Event<'_, N>, t: f64, y: &[f64; N], f: &[f64; N], g: f64, delta: f64) -> f64 {
    let mut yd = [0.0; N];
    for n in 0..N {
        yd[n] = y[n] + delta * f[n];
    }
    ((ev.g)(t + delta, &yd) - g) / delta
}

/// The observer calls at the sample times t0 + k·dt, from the steps' dense output.
struct Samples {
    dt: Option<f64>,
    t0: f64,
    k: u64,
}

impl Samples {
    /// Observer calls at the sample times in (t_prev, upto).
    fn emit<S: OdeSystem<N> + ?Sized, const N: usize>(
        &mut self,
        st: &Stepper<'_, S, N>,
        upto: f64,
        observer: &mut dyn FnMut(f64, &[f64; N]),
    ) {
        if let Some(dt) = self.dt {
            let mut ys = [0.0; N];
            loop {
                let ts = self.t0 + self.k as f64 * dt;
                if ts >= upto {
                    break;
                }
                st.dense(ts, &mut ys);
                observer(ts, &ys);
                self.k += 1;
            }
        }
    }
}

/// Per-event scratch, allocated once before the step loop: values and time rates at the last
/// step end and at the new one, the crossings located in the current step, and the results.
struct Scratch<const N: usize> {
    g_prev: Vec<f64>,
    gd_prev: Vec<f64>,
    g_new: Vec<f64>,
    gd_new: Vec<f64>,
    roots: Vec<Option<f64>>,
    closest: Vec<f64>,
    found: Vec<(usize, f64, [f64; N])>,
}

impl<const N: usize> Scratch<N> {
    fn new(events: &[Event<'_, N>], t0: f64, y0: &[f64; N]) -> Self {
        Scratch {
            g_prev: events.iter().map(|e| (e.g)(t0, y0)).collect(),
            gd_prev: vec![0.0; events.len()],
            g_new: vec![0.0; events.len()],
            gd_new: vec![0.0; events.len()],
            roots: vec![None; events.len()],
            closest: vec![f64::INFINITY; events.len()],
            found: Vec::with_capacity(events.len()),
        }
    }

    /// The events' rates at the start of the first step (of length `h`).
    fn rates_at_start<S: OdeSystem<N> + ?Sized>(
        &mut self,
        st: &Stepper<'_, S, N>,
        events: &[Event<'_, N>],
        h: f64,
    ) {
        let delta = 1e-6 * h;
        let f0 = st.f_prev();
        for (i, ev) in events.iter().enumerate() {
            self.gd_prev[i] = rate(ev, st.t_prev(), st.y_prev(), &f0, self.g_prev[i], delta);
        }
    }

    /// Evaluates every event at the end of the accepted step (of length `h`) and, where its sign
    /// changes or the mean-value filter allows a pair of crossings inside, locates its earliest
    /// crossing on the dense output to `tol` (relative to `h`). Whether any was found.
    fn locate<S: OdeSystem<N> + ?Sized>(
        &mut self,
        st: &Stepper<'_, S, N>,
        events: &[Event<'_, N>],
        h: f64,
        tol: f64,
    ) -> bool {
        let (tp, tn) = (st.t_prev(), st.t());
        let delta = 1e-6 * h;
        let fnew = st.f();
        let mut any = false;
        for (i, ev) in events.iter().enumerate() {
            self.g_new[i] = (ev.g)(tn, st.y());
            self.gd_new[i] = rate(ev, tn, st.y(), &fnew, self.g_new[i], delta);
            self.roots[i] = None;
            let (g0, g1, gd0, gd1) = (self.g_prev[i], self.g_new[i], self.gd_prev[i], self.gd_new[i]);
            let flagged = crosses(ev.direction, g0, g1) || may_cross_inside(g0, g1, gd0, gd1, h);
            if flagged {
                let mut yd = [0.0; N];
                let mut gf = |s: f64| {
                    let t = tp + s * h;
                    st.dense(t, &mut yd);
                    (ev.g)(t, &yd)
                };
                let r = step_crossing(
                    &mut gf,
                    &StepEnds::new(g0, g1, gd0 * h, gd1 * h),
                    ev.direction,
                    tol,
                    &mut self.closest[i],
                );
                self.roots[i] = r.map(|s| if s >= 1.0 { tn } else { tp + s * h });
                any |= r.is_some();
            }
        }
        any
    }

    /// No event may have crossed before the earliest terminal crossing unseen: checks every other
    /// event's sign there and locates a crossing on [tp, te] (to `tol_t`) if it has.
    fn check_before_terminal<S: OdeSystem<N> + ?Sized>(
        &mut self,
        st: &Stepper<'_, S, N>,
        events: &[Event<'_, N>],
        tol_t: f64,
    ) {
        let tp = st.t_prev();
        loop {
            let te = self
                .roots
                .iter()
                .enumerate()
                .filter(|(i, r)| r.is_some() && events[*i].terminal)
                .map(|(_, r)| r.unwrap())
                .fold(f64::INFINITY, f64::min);
            if !te.is_finite() {
                break;
            }
            let mut changed = false;
            let mut yd = [0.0; N];
            for (j, ev) in events.iter().enumerate() {
                if self.roots[j].is_some_and(|r| r <= te) {
                    continue;
                }
                st.dense(te, &mut yd);
                let ge = (ev.g)(te, &yd);
                if crosses(ev.direction, self.g_prev[j], ge) {
                    let mut gf = |t: f64| {
                        st.dense(t, &mut yd);
                        (ev.g)(t, &yd)
                    };
                    let r = brent(&mut gf, tp, te, self.g_prev[j], ge, tol_t);
                    self.roots[j] = Some(r.min(te));
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }

    /// Reports the step's crossings in time order (ties by index) up to the first terminal one,
    /// and returns the solution if that one stops the integration.
    fn report<S: OdeSystem<N> + ?Sized>(
        &mut self,
        st: &Stepper<'_, S, N>,
        events: &[Event<'_, N>],
        samples: &mut Samples,
        observer: &mut dyn FnMut(f64, &[f64; N]),
    ) -> Option<Solution<N>> {
        loop {
            let mut best: Option<(usize, f64)> = None;
            for (i, r) in self.roots.iter().enumerate() {
                if let Some(tr) = *r {
                    if best.is_none_or(|(_, tb)| tr < tb) {
                        best = Some((i, tr));
                    }
                }
            }
            let (i, te) = best?;
            self.roots[i] = None;
            let mut ye = [0.0; N];
            st.dense(te, &mut ye);
            self.found.push((i, te, ye));
            if events[i].terminal {
                samples.emit(st, te, observer);
                observer(te, &ye);
                return Some(Solution {
                    t: te,
                    y: ye,
                    termination: Termination::Event { index: i },
                    stats: st.stats(),
                    events: std::mem::take(&mut self.found),
                    closest: std::mem::take(&mut self.closest),
                });
            }
        }
    }
}
