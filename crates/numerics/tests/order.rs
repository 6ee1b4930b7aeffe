//! Observed orders with a fixed step, of the methods and of their dense outputs.

use tetherdyn_numerics::problems::*;
use tetherdyn_numerics::*;

fn fixed(h: f64) -> Options {
    Options {
        fixed_step: Some(h),
        ..Default::default()
    }
}

/// Global error at t1 with n fixed steps.
fn global_error<S: OdeSystem<N>, const N: usize>(
    m: Method,
    s: &S,
    y0: [f64; N],
    t1: f64,
    n: usize,
    exact: &[f64; N],
) -> f64 {
    let sol = solve(
        m,
        s,
        &Span::new(0.0, y0, t1),
        &fixed(t1 / n as f64),
        &[],
        &mut |_, _| {},
    );
    assert_eq!(sol.stats.accepted, n, "fixed step count");
    assert_eq!(sol.stats.rejected, 0);
    max_abs_diff(&sol.y, exact)
}

/// log2 of successive error ratios under step halving.
fn orders(errs: &[f64]) -> Vec<f64> {
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

fn assert_band(m: Method, what: &str, ord: &[f64], lo: f64, hi: f64) {
    for &p in ord {
        assert!(
            p > lo && p < hi,
            "{m:?} {what}: observed orders {ord:?} outside ({lo}, {hi})"
        );
    }
}

#[test]
fn dopri5_fixed_step_order_is_5() {
    let m = Method::Dopri5;
    let c = Convergence;
    let errs: Vec<f64> = [8, 16, 32, 64]
        .iter()
        .map(|&n| global_error(m, &c, c.initial_state(), 1.0, n, &c.exact(1.0)))
        .collect();
    assert_band(m, "convergence problem", &orders(&errs), 4.6, 5.5);
    let k = Kepler { e: 0.2 };
    let errs: Vec<f64> = [128, 256, 512]
        .iter()
        .map(|&n| global_error(m, &k, k.initial_state(), k.period(), n, &k.initial_state()))
        .collect();
    assert_band(m, "Kepler e=0.2", &orders(&errs), 4.6, 5.5);
}

#[test]
fn dop853_fixed_step_order_is_8() {
    let m = Method::Dop853;
    let c = Convergence;
    let errs: Vec<f64> = [32, 64, 128]
        .iter()
        .map(|&n| global_error(m, &c, c.initial_state(), 10.0, n, &c.exact(10.0)))
        .collect();
    assert_band(m, "convergence problem", &orders(&errs), 7.5, 9.0);
    let k = Kepler { e: 0.0 };
    let errs: Vec<f64> = [16, 32, 64]
        .iter()
        .map(|&n| global_error(m, &k, k.initial_state(), k.period(), n, &k.initial_state()))
        .collect();
    assert_band(m, "Kepler e=0", &orders(&errs), 7.5, 8.6);
}

/// Error of the dense output at θ within one step of length h started on the exact solution:
/// the local interpolation error, O(h^(q+1)) for a continuous extension of order q.
fn dense_local_error(m: Method, h: f64, theta: f64) -> f64 {
    let k = Kepler { e: 0.5 };
    let t0 = 3.0; // near apocentre, where the asymptotic regime starts at larger h
    let mut st = Stepper::new(m, &k, t0, k.exact(t0), t0 + h, &fixed(h));
    assert_eq!(st.step(), Ok(false));
    let mut out = [0.0; 4];
    let tm = t0 + theta * h;
    st.dense(tm, &mut out);
    max_abs_diff(&out, &k.exact(tm))
}

#[test]
fn dense_output_orders() {
    // DOPRI5: 4th-order extension -> local error h^5.
    for theta in [0.3, 0.5, 0.8] {
        let e: Vec<f64> = [0.2, 0.1, 0.05]
            .iter()
            .map(|&h| dense_local_error(Method::Dopri5, h, theta))
            .collect();
        assert_band(Method::Dopri5, &format!("dense θ={theta}"), &orders(&e), 4.6, 5.4);
    }
    // DOP853: 7th-order extension -> local error h^8.
    for theta in [0.3, 0.5, 0.8] {
        let e: Vec<f64> = [0.8, 0.4, 0.2]
            .iter()
            .map(|&h| dense_local_error(Method::Dop853, h, theta))
            .collect();
        assert_band(Method::Dop853, &format!("dense θ={theta}"), &orders(&e), 7.6, 8.5);
    }
}

/// In an adaptive run, the dense output between steps is as accurate as the step ends.
#[test]
fn dense_output_accuracy_in_adaptive_run() {
    let k = Kepler { e: 0.5 };
    for m in [Method::Dopri5, Method::Dop853] {
        let o = Options {
            rtol: 1e-10,
            atol: 1e-10,
            ..Default::default()
        };
        let mut st = Stepper::new(m, &k, 0.0, k.initial_state(), k.period(), &o);
        let (mut worst_mid, mut worst_end): (f64, f64) = (0.0, 0.0);
        let mut out = [0.0; 4];
        loop {
            let more = st.step().unwrap();
            for theta in [0.25, 0.5, 0.75] {
                let t = st.t_prev() + theta * (st.t() - st.t_prev());
                st.dense(t, &mut out);
                worst_mid = worst_mid.max(max_abs_diff(&out, &k.exact(t)));
            }
            // Both ends are reproduced.
            st.dense(st.t(), &mut out);
            assert!(max_abs_diff(&out, st.y()) < 1e-14);
            worst_end = worst_end.max(max_abs_diff(st.y(), &k.exact(st.t())));
            if !more {
                break;
            }
        }
        assert!(
            worst_mid < 3.0 * worst_end + 1e-9,
            "{m:?}: dense {worst_mid:e} vs steps {worst_end:e}"
        );
        assert!(worst_mid < 1e-7, "{m:?}: dense error {worst_mid:e}");
    }
}
