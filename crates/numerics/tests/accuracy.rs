//! Long-time and tolerance-proportional accuracy of both methods on problems with known solutions.

use tetherdyn_numerics::problems::*;
use tetherdyn_numerics::*;

const METHODS: [Method; 2] = [Method::Dopri5, Method::Dop853];

fn tol(t: f64) -> Options {
    Options {
        rtol: t,
        atol: t,
        ..Default::default()
    }
}

fn run<S: OdeSystem<N>, const N: usize>(m: Method, s: &S, y0: [f64; N], t1: f64, o: &Options) -> Solution<N> {
    let sol = solve(m, s, &Span::new(0.0, y0, t1), o, &[], &mut |_, _| {});
    assert_eq!(sol.termination, Termination::EndTime);
    assert_eq!(sol.t, t1);
    sol
}

/// 100 periods of x'' = -x: amplitude and phase drift stay at the tolerance level.
#[test]
fn oscillator_phase_and_amplitude_after_100_periods() {
    let ho = HarmonicOscillator { omega: 1.0 };
    for m in METHODS {
        let s = run(m, &ho, ho.initial_state(), 100.0 * ho.period(), &tol(1e-10));
        let amp = s.y[0].hypot(s.y[1]);
        let phase = (-s.y[1]).atan2(s.y[0]);
        assert!((amp - 1.0).abs() < 1e-7, "{m:?}: amplitude error {:e}", amp - 1.0);
        assert!(phase.abs() < 1e-7, "{m:?}: phase error {phase:e}");
        // And the error really is small compared with a sloppier run (not an artefact).
        let loose = run(m, &ho, ho.initial_state(), 100.0 * ho.period(), &tol(1e-6));
        assert!(max_abs_diff(&loose.y, &ho.initial_state()) > 10.0 * max_abs_diff(&s.y, &ho.initial_state()));
    }
}

/// Kepler e = 0.5 over one period: energy, angular momentum and return to pericentre.
#[test]
fn kepler_invariants_and_return_after_one_period() {
    let k = Kepler { e: 0.5 };
    let l0 = (1.0f64 - 0.25).sqrt();
    for m in METHODS {
        let s = run(m, &k, k.initial_state(), k.period(), &tol(1e-10));
        let de = Kepler::energy(&s.y) + 0.5;
        let dl = Kepler::angular_momentum(&s.y) - l0;
        let ret = max_abs_diff(&s.y, &k.initial_state());
        assert!(de.abs() < 2e-9, "{m:?}: energy error {de:e}");
        assert!(dl.abs() < 2e-9, "{m:?}: angular momentum error {dl:e}");
        assert!(ret < 1e-7, "{m:?}: return error {ret:e}");
        // The exact solution of the problem module agrees with the integrator mid-orbit.
        let mid = run(m, &k, k.initial_state(), 2.0, &tol(1e-12));
        assert!(max_abs_diff(&mid.y, &k.exact(2.0)) < 1e-9);
    }
}

/// The Arenstorf orbit closes after one period (HNW I, §II.0): a very sensitive problem.
#[test]
fn arenstorf_returns_to_start() {
    let a = Arenstorf;
    for (m, tl, bound) in [
        (Method::Dopri5, 1e-12, 2e-7),
        (Method::Dop853, 1e-12, 5e-9),
        (Method::Dop853, 1e-8, 1e-3),
    ] {
        let s = run(m, &a, a.initial_state(), Arenstorf::PERIOD, &tol(tl));
        let err = max_abs_diff(&s.y, &a.initial_state());
        assert!(err < bound, "{m:?} tol {tl:e}: return error {err:e}");
    }
}

/// Tightening the tolerance by 100 shrinks the global error by at least 10 (and the work grows).
#[test]
fn adaptive_error_shrinks_with_tolerance() {
    let k = Kepler { e: 0.5 };
    for m in METHODS {
        let mut prev: Option<(f64, usize)> = None;
        for tl in [1e-5, 1e-7, 1e-9, 1e-11] {
            let s = run(m, &k, k.initial_state(), k.period(), &tol(tl));
            let err = max_abs_diff(&s.y, &k.initial_state());
            assert!(err < 1e4 * tl, "{m:?} tol {tl:e}: error {err:e}");
            if let Some((pe, pn)) = prev {
                assert!(err < pe / 10.0, "{m:?} tol {tl:e}: error {err:e} vs {pe:e}");
                assert!(s.stats.accepted > pn);
            }
            prev = Some((err, s.stats.accepted));
        }
    }
}

/// DOP853 is the more efficient method at tight tolerance (sanity of the 8th-order pair).
#[test]
fn dop853_needs_fewer_evaluations_at_tight_tolerance() {
    let a = Arenstorf;
    let o = tol(1e-12);
    let s5 = run(Method::Dopri5, &a, a.initial_state(), Arenstorf::PERIOD, &o);
    let s8 = run(Method::Dop853, &a, a.initial_state(), Arenstorf::PERIOD, &o);
    assert!(
        s8.stats.rhs_evals * 2 < s5.stats.rhs_evals,
        "{:?} vs {:?}",
        s8.stats,
        s5.stats
    );
}
