//! The slice-based integrator against closed forms, and against the fixed-size stepper it mirrors.

use tetherdyn_numerics::dynamic::{DynFn, DynStepper, DynSystem};
use tetherdyn_numerics::problems::{HarmonicOscillator, Kepler};
use tetherdyn_numerics::*;

const METHODS: [Method; 2] = [Method::Dopri5, Method::Dop853];

fn tol(t: f64) -> Options {
    Options {
        rtol: t,
        atol: t,
        ..Default::default()
    }
}

/// x'' = -w^2 x with w = 3.
fn oscillator() -> impl DynSystem {
    DynFn(|_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = y[1];
        d[1] = -9.0 * y[0];
    })
}

/// Kepler, mu = 1, y = (x, y, vx, vy).
fn kepler() -> impl DynSystem {
    DynFn(|_t: f64, y: &[f64], d: &mut [f64]| {
        let r2 = y[0] * y[0] + y[1] * y[1];
        let r3 = r2 * r2.sqrt();
        d[0] = y[2];
        d[1] = y[3];
        d[2] = -y[0] / r3;
        d[3] = -y[1] / r3;
    })
}

/// 100 periods of x'' = -9x: amplitude and phase of cos 3t at the tolerance level.
#[test]
fn oscillator_phase_and_amplitude_after_100_periods() {
    let sys = oscillator();
    let period = 2.0 * std::f64::consts::PI / 3.0;
    for m in METHODS {
        let mut st = DynStepper::with_capacity(m, &tol(1e-11), 2);
        st.reset(&sys, 0.0, &[1.0, 0.0], None);
        st.advance_to(&sys, 100.0 * period).unwrap();
        assert_eq!(st.t(), 100.0 * period);
        let y = st.y();
        let amp = y[0].hypot(y[1] / 3.0);
        let phase = (-y[1] / 3.0).atan2(y[0]);
        assert!((amp - 1.0).abs() < 1e-8, "{m:?}: amplitude error {:e}", amp - 1.0);
        assert!(phase.abs() < 1e-8, "{m:?}: phase error {phase:e}");
    }
}

/// Kepler e = 0.5, one period: energy, angular momentum, return to pericentre; and sampling on the
/// way (advance_to intermediate times) matches the exact solution from Kepler's equation.
#[test]
fn kepler_invariants_return_and_samples() {
    let k = Kepler { e: 0.5 };
    let sys = kepler();
    for m in METHODS {
        let mut st = DynStepper::with_capacity(m, &tol(1e-12), 4);
        st.reset(&sys, 0.0, &k.initial_state(), None);
        for i in 1..=10 {
            let t = k.period() * i as f64 / 10.0;
            st.advance_to(&sys, t).unwrap();
            let ex = k.exact(t);
            for (a, b) in st.y().iter().zip(ex) {
                assert!((a - b).abs() < 1e-8, "{m:?} t = {t}: {a} vs {b}");
            }
        }
        let y: [f64; 4] = st.y().try_into().unwrap();
        assert!((Kepler::energy(&y) + 0.5).abs() < 1e-10, "{m:?}");
        assert!(
            (Kepler::angular_momentum(&y) - 0.75f64.sqrt()).abs() < 1e-10,
            "{m:?}"
        );
    }
}

/// The same algorithm as the fixed-size stepper: one run to the same end gives the same state
/// (to rounding: the stage sums are accumulated in another order) with the same number of steps.
#[test]
fn matches_fixed_size_stepper() {
    let ho = HarmonicOscillator { omega: 3.0 };
    let sys = oscillator();
    for m in METHODS {
        let o = tol(1e-9);
        let fixed = solve(
            m,
            &ho,
            &Span {
                t0: 0.0,
                y0: [1.0, 0.0],
                t_end: 20.0,
            },
            &o,
            &[],
            &mut |_, _| {},
        );
        let mut st = DynStepper::with_capacity(m, &o, 2);
        st.reset(&sys, 0.0, &[1.0, 0.0], None);
        st.advance_to(&sys, 20.0).unwrap();
        assert_eq!(st.stats().accepted, fixed.stats.accepted, "{m:?}");
        assert_eq!(st.stats().rejected, fixed.stats.rejected, "{m:?}");
        for (a, b) in st.y().iter().zip(fixed.y) {
            assert!((a - b).abs() < 1e-12, "{m:?}: {a} vs {b}");
        }
    }
}

/// Error is proportional to tol^(p/(p+1)) roughly: a 1e-3 tighter tolerance gives a much smaller
/// error on y' = -y (exact e^-t), and the error is near the tolerance.
#[test]
fn decay_error_tracks_tolerance() {
    let sys = DynFn(|_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0]);
    for m in METHODS {
        let mut errs = vec![];
        for t in [1e-6, 1e-9] {
            let mut st = DynStepper::with_capacity(m, &tol(t), 1);
            st.reset(&sys, 0.0, &[1.0], None);
            st.advance_to(&sys, 5.0).unwrap();
            errs.push((st.y()[0] - (-5.0f64).exp()).abs());
        }
        assert!(errs[0] < 1e-5 && errs[1] < 1e-8, "{m:?}: {errs:?}");
        assert!(errs[1] < errs[0] / 30.0, "{m:?}: {errs:?}");
    }
}

/// Restart with a different dimension (oscillator, then Kepler) within the capacity; then a
/// non-finite derivative fails cleanly instead of panicking.
#[test]
fn reset_changes_dimension_and_nonfinite_fails() {
    let k = Kepler { e: 0.1 };
    let mut st = DynStepper::with_capacity(Method::Dop853, &tol(1e-12), 4);
    st.reset(&oscillator(), 0.0, &[1.0, 0.0], None);
    st.advance_to(&oscillator(), 1.0).unwrap();
    assert!((st.y()[0] - 3.0f64.cos()).abs() < 1e-10);
    st.reset(&kepler(), 1.0, &k.initial_state(), Some(st.next_step()));
    assert_eq!(st.dim(), 4);
    st.advance_to(&kepler(), 1.0 + k.period()).unwrap();
    for (a, b) in st.y().iter().zip(k.initial_state()) {
        assert!((a - b).abs() < 1e-9);
    }
    let bad = DynFn(|t: f64, _y: &[f64], d: &mut [f64]| d[0] = if t > 0.5 { f64::NAN } else { 1.0 });
    st.reset(&bad, 0.0, &[0.0], None);
    assert!(st.advance_to(&bad, 1.0).is_err());
}
