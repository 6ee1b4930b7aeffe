//! The driver: integrates with a [`Stepper`], locates event crossings on the dense output and
//! reports them.

use crate::crossing::{brent, crosses, may_cross_inside, step_crossing};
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

/// Integrates `sys` from `(t0, y0)` to `t_end` (> t0) or until a terminal event. `observer` is
/// called with (t0, y0), after every accepted step with the step-end state, and finally with the
/// terminal event's (t, y) instead of that step's end. In each accepted step, every event whose sign
/// changes between the step ends, or whose values and rates at the ends allow a pair of crossings
/// inside the step (the mean-value filter of [`crate::crossing`]), is searched on the dense output
/// for its earliest crossing, which Brent's method locates to |Δt| ≲ 1e-13·max(1, |t|). The
/// earliest terminal crossing wins, and every other event is checked at that time, so that no
/// crossing before it goes unseen (g exactly 0 at a crossing time counts). With
/// `opts.sample_interval = Some(dt)` the observer sees (t0, y0), the dense output at every
/// t0 + k·dt, and the final state, instead of the step ends.
#[allow(clippy::too_many_arguments)]
pub fn solve<S: OdeSystem<N> + ?Sized, const N: usize>(
    method: Method,
    sys: &S,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    opts: &Options,
    events: &[Event<'_, N>],
    observer: &mut dyn FnMut(f64, &[f64; N]),
) -> Solution<N> {
    let mut st = Stepper::new(method, sys, t0, y0, t_end, opts);
    observer(t0, &y0);
    // Per-event scratch, allocated once before the loop: values and time rates at the last step end.
    let mut g_prev: Vec<f64> = events.iter().map(|e| (e.g)(t0, &y0)).collect();
    let mut gd_prev: Vec<f64> = vec![0.0; events.len()];
    let mut g_new = vec![0.0; events.len()];
    let mut gd_new = vec![0.0; events.len()];
    let mut roots: Vec<Option<f64>> = vec![None; events.len()];
    let mut closest = vec![f64::INFINITY; events.len()];
    let mut found = Vec::with_capacity(events.len());
    let sample = opts.sample_interval.filter(|d| d.is_finite() && *d > 0.0);
    let mut k_sample = 1u64;
    let mut first = true;
    // Observer calls at the sample times in (t_prev, upto), from the step's dense output.
    macro_rules! emit_samples {
        ($upto:expr) => {
            if let Some(dt) = sample {
                let mut ys = [0.0; N];
                loop {
                    let ts = t0 + k_sample as f64 * dt;
                    if ts >= $upto {
                        break;
                    }
                    st.dense(ts, &mut ys);
                    observer(ts, &ys);
                    k_sample += 1;
                }
            }
        };
    }
    let termination = loop {
        match st.step() {
            Ok(more) => {
                let (tp, tn) = (st.t_prev(), st.t());
                let h = tn - tp;
                // Rates dg/dt along the flow at a state (t, y) with y' = f, by a forward difference
                // of relative size 1e-6 of the step (only the filter uses them).
                let delta = 1e-6 * h;
                let rate = |ev: &Event<'_, N>, t: f64, y: &[f64; N], f: &[f64; N], g: f64| {
                    let mut yd = [0.0; N];
                    for n in 0..N {
                        yd[n] = y[n] + delta * f[n];
                    }
                    ((ev.g)(t + delta, &yd) - g) / delta
                };
                if first {
                    let f0 = st.f_prev();
                    for (i, ev) in events.iter().enumerate() {
                        gd_prev[i] = rate(ev, tp, st.y_prev(), &f0, g_prev[i]);
                    }
                    first = false;
                }
                let fnew = st.f();
                let mut any = false;
                let tol = 1e-13 * tn.abs().max(1.0) / h;
                for (i, ev) in events.iter().enumerate() {
                    g_new[i] = (ev.g)(tn, st.y());
                    gd_new[i] = rate(ev, tn, st.y(), &fnew, g_new[i]);
                    roots[i] = None;
                    let flagged = crosses(ev.direction, g_prev[i], g_new[i])
                        || may_cross_inside(g_prev[i], g_new[i], gd_prev[i], gd_new[i], h);
                    if flagged {
                        let mut yd = [0.0; N];
                        let mut gf = |s: f64| {
                            let t = tp + s * h;
                            st.dense(t, &mut yd);
                            (ev.g)(t, &yd)
                        };
                        let r = step_crossing(
                            &mut gf,
                            g_prev[i],
                            g_new[i],
                            gd_prev[i] * h,
                            gd_new[i] * h,
                            ev.direction,
                            tol,
                            &mut closest[i],
                        );
                        roots[i] = r.map(|s| if s >= 1.0 { tn } else { tp + s * h });
                        any |= r.is_some();
                    }
                }
                if any {
                    // No event may have crossed before the earliest terminal crossing unseen: check
                    // every other event's sign there and locate a crossing on [tp, te] if it has.
                    loop {
                        let te = roots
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
                            if roots[j].is_some_and(|r| r <= te) {
                                continue;
                            }
                            st.dense(te, &mut yd);
                            let ge = (ev.g)(te, &yd);
                            if crosses(ev.direction, g_prev[j], ge) {
                                let mut gf = |t: f64| {
                                    st.dense(t, &mut yd);
                                    (ev.g)(t, &yd)
                                };
                                let r = brent(&mut gf, tp, te, g_prev[j], ge, tol * h);
                                roots[j] = Some(r.min(te));
                                changed = true;
                            }
                        }
                        if !changed {
                            break;
                        }
                    }
                    // Report crossings in time order (ties by index) up to the first terminal one.
                    loop {
                        let mut best: Option<(usize, f64)> = None;
                        for (i, r) in roots.iter().enumerate() {
                            if let Some(tr) = *r {
                                if best.is_none_or(|(_, tb)| tr < tb) {
                                    best = Some((i, tr));
                                }
                            }
                        }
                        let Some((i, te)) = best else { break };
                        roots[i] = None;
                        let mut ye = [0.0; N];
                        st.dense(te, &mut ye);
                        found.push((i, te, ye));
                        if events[i].terminal {
                            emit_samples!(te);
                            observer(te, &ye);
                            return Solution {
                                t: te,
                                y: ye,
                                termination: Termination::Event { index: i },
                                stats: st.stats(),
                                events: found,
                                closest,
                            };
                        }
                    }
                }
                g_prev.copy_from_slice(&g_new);
                gd_prev.copy_from_slice(&gd_new);
                if sample.is_some() {
                    emit_samples!(tn);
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
        events: found,
        closest,
    }
}
