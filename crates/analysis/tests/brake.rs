//! The stick-slip brake (docs/laws.md "The brake"): the closed-form threshold L~ > T~s/3 on the
//! local vertical, the locking limit of a huge static friction, conservation of the integral C
//! while sliding, and the fixed length while held.

use tetherdyn_analysis::short::brake::{stick_slip_from, BrakePhase, StickSlip};
use tetherdyn_analysis::short::sweep::{deploy_scalar, sweep, IpGrid, Outcome, SweepOptions};
use tetherdyn_models::short::brake::{at_rest, demanded_tension};
use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::{Brake, InitialPosition, TensionLaw};

fn stick_slip(ts: Option<f64>) -> SweepOptions {
    SweepOptions {
        brake: Brake::StickSlip {
            nd_static_friction: ts,
        },
        ..SweepOptions::default()
    }
}

#[test]
fn on_the_local_vertical_the_brake_slips_once_l_exceeds_ts_over_3() {
    // At rest on the local vertical T~dem = 3 L~ (tension balancing the gravity gradient), and
    // the held state is an equilibrium: below T~s/3 it holds for ever, above it slides at once.
    let law = TensionLaw::Constant { nd_tension: 1.2 };
    let vertical = InitialPosition::from_deg(0.0, 0.0);
    for ts in [1.2, 1.5, 2.4] {
        let edge = ts / 3.0;
        let opts = stick_slip(Some(ts));
        let below = at_rest(vertical, edge * (1.0 - 1e-6));
        let r = stick_slip_from(
            &StickSlip {
                law: &law,
                nd_static_friction: ts,
            },
            below,
            BrakePhase::Held,
            &opts,
            None,
            &mut |_, _| {},
        );
        assert_eq!(r.end.outcome, Outcome::Held, "T~s {ts}");
        assert_eq!(r.end.final_fraction, edge * (1.0 - 1e-6));
        assert_eq!(r.end.stop_time, opts.t_max);
        assert_eq!(r.switches.len(), 1, "{:?}", r.switches);
        let above = at_rest(vertical, edge * (1.0 + 1e-6));
        let r = stick_slip_from(
            &StickSlip {
                law: &law,
                nd_static_friction: ts,
            },
            above,
            BrakePhase::Held,
            &opts,
            None,
            &mut |_, _| {},
        );
        // It slides at t~ = 0 and, pulled out by 3 L~ > T~s >= T~0, deploys fully.
        assert_eq!(r.switches[1], (0.0, BrakePhase::Sliding), "{:?}", r.switches);
        assert_eq!(r.end.outcome, Outcome::Full);
    }
}

#[test]
fn a_deployment_stopping_below_ts_over_3_on_the_vertical_holds() {
    // Nearly radial approach up the local vertical (tiny outward speed): it stops at once, held.
    let law = TensionLaw::Constant { nd_tension: 1.5 };
    let ts = 1.5;
    let l0 = 0.4; // 3 L~ = 1.2 < T~s
    let y0 = [l0, 0.0, 0.0, 1e-6, 0.0, 0.0];
    let opts = stick_slip(Some(ts));
    let r = stick_slip_from(
        &StickSlip {
            law: &law,
            nd_static_friction: ts,
        },
        y0,
        BrakePhase::Sliding,
        &opts,
        None,
        &mut |_, _| {},
    );
    assert_eq!(r.end.outcome, Outcome::Held);
    assert!((r.end.final_fraction - l0).abs() < 1e-9, "{:?}", r.end);
    assert_eq!(r.switches.len(), 2, "{:?}", r.switches);
    // The same with T~s just below the demanded 3 L~ cannot happen with T~s >= T~0 at a stop
    // (L~'' = T~dem - T~0 <= 0 there); above the edge a held tether slides (previous test).
}

#[test]
fn a_huge_static_friction_is_the_locking_brake() {
    let law = TensionLaw::Constant { nd_tension: 1.64 };
    let grid = IpGrid {
        step_deg: 15.0,
        ..IpGrid::default()
    };
    let locking = SweepOptions::default();
    let huge = stick_slip(Some(1e6));
    let a = sweep(&law, 1.47, &grid, &locking);
    let b = sweep(&law, 1.47, &grid, &huge);
    assert!(b.summary.held > 0);
    for (x, y) in a.ips.iter().zip(&b.ips) {
        let ip = InitialPosition::from_deg(x.theta0_deg, x.phi0_deg);
        // The scalar locking run is the stick-slip run's first segment, bit for bit.
        let s = deploy_scalar(&law, 1.47, ip, &locking, &mut |_, _| {}).0;
        match s.outcome {
            Outcome::Stopped => {
                assert_eq!(y.end.outcome, Outcome::Held, "{ip:?}");
                assert_eq!(y.end.final_fraction, s.final_fraction, "{ip:?}");
            }
            o => assert_eq!(y.end.outcome, o, "{ip:?}"),
        }
        // And the lanes agree with the scalar path to 1e-6.
        assert!(
            (x.end.final_fraction - y.end.final_fraction).abs() < 1e-6,
            "{ip:?}"
        );
    }
    assert_eq!(a.summary.band_counts, b.summary.band_counts);
    assert!((a.summary.ad - b.summary.ad).abs() < 1e-4);
    assert_eq!(a.summary.pfd, b.summary.pfd);
}

#[test]
fn c_is_conserved_while_sliding_and_the_length_is_fixed_while_held() {
    // T~s = T~0 (the default): find IPs whose tether is held and then slides again.
    let t0 = 1.64;
    let law = TensionLaw::Constant { nd_tension: t0 };
    let opts = SweepOptions {
        rtol: 1e-11,
        atol: 1e-13,
        ..stick_slip(None)
    };
    let mut reslid = 0;
    for th in [-60.0, -30.0, 0.0, 30.0, 60.0] {
        for ph in [0.0, 30.0, 60.0] {
            let ip = InitialPosition::from_deg(th, ph);
            let y0 = Cartesian::initial_state(ip, opts.eps, 1.47);
            let mut trace: Vec<(f64, [f64; 6])> = Vec::new();
            let r = stick_slip_from(
                &StickSlip {
                    law: &law,
                    nd_static_friction: t0,
                },
                y0,
                BrakePhase::Sliding,
                &opts,
                None,
                &mut |t, y| trace.push((t, *y)),
            );
            let sw = &r.switches;
            let mut held_length = 0.0;
            for k in 0..sw.len() {
                let (ta, phase) = sw[k];
                let tb = sw.get(k + 1).map_or(f64::INFINITY, |s| s.0);
                let seg: Vec<&(f64, [f64; 6])> = trace
                    .iter()
                    .filter(|(t, _)| (k == 0 || *t > ta) && *t <= tb)
                    .collect();
                if seg.len() < 2 {
                    continue;
                }
                match phase {
                    BrakePhase::Sliding => {
                        let c0 = Cartesian::integral_c(t0, &seg[0].1);
                        for (_, y) in &seg {
                            let c = Cartesian::integral_c(t0, y);
                            assert!((c - c0).abs() < 1e-9, "{ip:?} segment {k}: {c} vs {c0}");
                        }
                        if k > 0 {
                            reslid += 1;
                        }
                    }
                    BrakePhase::Held => {
                        let l0 = Cartesian::length(&seg[0].1);
                        held_length = l0;
                        for (_, y) in &seg {
                            assert!((Cartesian::length(y) - l0).abs() < 1e-8, "{ip:?} segment {k}");
                            // Held means the demanded tension stays within the static friction.
                            let td = demanded_tension(y);
                            assert!(
                                td <= t0 + 1e-9,
                                "{ip:?} segment {k}: T~dem {td} at the end of {seg_len} points",
                                seg_len = seg.len()
                            );
                        }
                    }
                    BrakePhase::Slack => {
                        // Free flight inside the sphere of the held length.
                        for (_, y) in &seg {
                            assert!(Cartesian::length(y) <= held_length + 1e-9, "{ip:?} segment {k}");
                        }
                    }
                }
            }
            assert!(r.end.final_fraction.is_finite() && r.end.final_fraction <= 1.0);
        }
    }
    assert!(reslid > 0, "no IP slid again");
}

#[test]
fn locking_brake_results_are_unchanged() {
    // The brake field defaults to locking; explicit Locking is the same sweep, bit for bit.
    let law = TensionLaw::Constant { nd_tension: 1.64 };
    let a = sweep(&law, 1.47, &IpGrid::default(), &SweepOptions::default());
    let b = sweep(
        &law,
        1.47,
        &IpGrid::default(),
        &SweepOptions {
            brake: Brake::Locking,
            ..SweepOptions::default()
        },
    );
    assert_eq!(a, b);
    assert_eq!(a.summary.held, 0);
}
