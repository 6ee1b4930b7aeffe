//! Stepper mechanics: statistics, clipping to t_end, limits and failure modes.

use tetherdyn_numerics::problems::*;
use tetherdyn_numerics::*;

const METHODS: [Method; 2] = [Method::Dopri5, Method::Dop853];

/// rhs evaluations follow the FSAL accounting: DOPRI5 = 1 + 1 (initial step) + 6 per attempt;
/// DOP853 = 1 + 1 + 11 per attempt + 1 per accepted step (+ 3 per step whose dense output is used).
#[test]
fn stats_count_fsal_evaluations() {
    let a = Arenstorf;
    let o = Options {
        rtol: 1e-8,
        atol: 1e-8,
        ..Default::default()
    };
    for m in METHODS {
        let s = solve(
            m,
            &a,
            &Span::new(0.0, a.initial_state(), Arenstorf::PERIOD),
            &o,
            &[],
            &mut |_, _| {},
        );
        let st = s.stats;
        assert!(st.rejected > 0 && st.accepted > 10, "{m:?}: {st:?}");
        let expect = match m {
            Method::Dopri5 => 2 + 6 * (st.accepted + st.rejected),
            Method::Dop853 => 2 + 11 * (st.accepted + st.rejected) + st.accepted,
            other => panic!("no evaluation count for {other:?}"),
        };
        assert_eq!(st.rhs_evals, expect, "{m:?}: {st:?}");
        // A given first step skips the estimator's evaluation.
        let o2 = Options {
            h_init: Some(1e-3),
            ..o.clone()
        };
        let s = solve(
            m,
            &a,
            &Span::new(0.0, a.initial_state(), Arenstorf::PERIOD),
            &o2,
            &[],
            &mut |_, _| {},
        );
        let st = s.stats;
        let expect = match m {
            Method::Dopri5 => 1 + 6 * (st.accepted + st.rejected),
            Method::Dop853 => 1 + 11 * (st.accepted + st.rejected) + st.accepted,
            other => panic!("no evaluation count for {other:?}"),
        };
        assert_eq!(st.rhs_evals, expect, "{m:?}: {st:?}");
    }
    // DOP853's dense output costs three extra evaluations, once per step where it is used.
    let ball = FallingBall { g: 9.81, h0: 10.0 };
    let ground = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event {
        g: &ground,
        direction: Direction::Falling,
        terminal: true,
    }];
    let s = solve(
        Method::Dop853,
        &ball,
        &Span::new(0.0, ball.initial_state(), 10.0),
        &o,
        &events,
        &mut |_, _| {},
    );
    let st = s.stats;
    assert_eq!(
        st.rhs_evals,
        2 + 11 * (st.accepted + st.rejected) + st.accepted + 3
    );
}

/// The last step is clipped onto t_end exactly and never oversteps it.
#[test]
fn steps_never_overstep_t_end() {
    let ho = HarmonicOscillator { omega: 3.0 };
    for m in METHODS {
        let o = Options {
            h_max: 0.07,
            ..Default::default()
        };
        let mut st = Stepper::new(m, &ho, 0.5, ho.exact(0.5), 4.321, &o);
        assert_eq!(st.t(), 0.5);
        let mut n = 0;
        loop {
            let more = st.step().unwrap();
            n += 1;
            assert!(st.t() <= 4.321);
            assert!(
                st.t() - st.t_prev() <= 0.07 + 1e-14,
                "h_max violated: {}",
                st.t() - st.t_prev()
            );
            if !more {
                break;
            }
        }
        assert_eq!(st.t(), 4.321);
        assert_eq!(st.stats().accepted, n);
        assert!(n >= (3.821 / 0.07) as usize);
        assert_eq!(st.step(), Ok(false));
        assert_eq!(st.stats().accepted, n);
        assert!(max_abs_diff(st.y(), &ho.exact(4.321)) < 1e-7);
    }
}

#[test]
fn max_steps_is_reported() {
    let k = Kepler { e: 0.5 };
    for m in METHODS {
        let o = Options {
            max_steps: 10,
            ..Default::default()
        };
        let s = solve(
            m,
            &k,
            &Span::new(0.0, k.initial_state(), 100.0),
            &o,
            &[],
            &mut |_, _| {},
        );
        assert_eq!(s.termination, Termination::MaxSteps);
        assert_eq!(s.stats.accepted + s.stats.rejected, 10);
        assert!(s.t > 0.0 && s.t < 100.0);
    }
}

/// y' = y² blows up at t = 1: the step size collapses before t_end.
#[test]
fn blow_up_ends_in_step_size_underflow() {
    let sys = FnSystem(|_t: f64, y: &[f64; 1], d: &mut [f64; 1]| d[0] = y[0] * y[0]);
    for m in METHODS {
        let s = solve(
            m,
            &sys,
            &Span::new(0.0, [1.0], 2.0),
            &Options::default(),
            &[],
            &mut |_, _| {},
        );
        assert!(
            matches!(
                s.termination,
                Termination::StepSizeUnderflow | Termination::NonFinite
            ),
            "{m:?}: {:?}",
            s.termination
        );
        assert!((s.t - 1.0).abs() < 1e-6, "{m:?}: stopped at {}", s.t);
    }
}

/// A right-hand side that turns NaN is reported as NonFinite, after the last good state.
#[test]
fn non_finite_rhs_is_reported() {
    let sys =
        FnSystem(|t: f64, y: &[f64; 1], d: &mut [f64; 1]| d[0] = if t > 0.5 { f64::NAN } else { -y[0] });
    for m in METHODS {
        let s = solve(
            m,
            &sys,
            &Span::new(0.0, [1.0], 1.0),
            &Options::default(),
            &[],
            &mut |_, _| {},
        );
        assert_eq!(s.termination, Termination::NonFinite, "{m:?}");
        assert!(s.t <= 0.5 && s.t > 0.49, "{m:?}: {}", s.t);
        assert!(s.y[0].is_finite());
        // Non-finite initial data fails at once.
        let s = solve(
            m,
            &sys,
            &Span::new(0.0, [f64::NAN], 1.0),
            &Options::default(),
            &[],
            &mut |_, _| {},
        );
        assert_eq!(s.termination, Termination::NonFinite);
        assert_eq!(s.stats.accepted, 0);
    }
}

/// The automatic initial step is sensible: small enough to be accepted at once on a smooth problem.
#[test]
fn initial_step_is_accepted() {
    let k = Kepler { e: 0.5 };
    for m in METHODS {
        let o = Options::default();
        let mut st = Stepper::new(m, &k, 0.0, k.initial_state(), 1.0, &o);
        assert_eq!(st.step(), Ok(true));
        assert_eq!(st.stats().rejected, 0, "{m:?}");
        let h = st.t() - st.t_prev();
        assert!(h > 1e-4 && h < 0.2, "{m:?}: first step {h}");
    }
}

/// Integrating up to t0 is a no-op.
#[test]
fn empty_interval() {
    let ho = HarmonicOscillator { omega: 1.0 };
    let s = solve(
        Method::Dopri5,
        &ho,
        &Span {
            t0: 1.0,
            y0: [1.0, 0.0],
            t_end: 1.0,
        },
        &Options::default(),
        &[],
        &mut |_, _| {},
    );
    assert_eq!(s.termination, Termination::EndTime);
    assert_eq!(s.stats.accepted, 0);
    assert_eq!(s.y, [1.0, 0.0]);
}
