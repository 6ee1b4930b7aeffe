//! Long-tether models (chapter 4): invariants, reductions and limits.
//!
//! Everything runs in nondimensional units: length = initial orbit radius R0, time = 1/n0 with
//! n0 = sqrt(mu/R0^3) (so mu = 1), mass = total mass.

mod long {
    use tetherdyn_models::long::{idx, Bead, BeadParams, ConstantRate, LongTether, Massless, Segment, N};
    use tetherdyn_numerics::{solve, Method, OdeSystem, Options, Span, Termination};

    /// GEO radius in m, and a length/speed in SI converted to units of R0 = GEO, 1/n0.
    const R_GEO_M: f64 = 42_164_000.0;
    fn nd_len(m: f64) -> f64 {
        m / R_GEO_M
    }
    fn nd_speed(m_s: f64) -> f64 {
        let n0 = (3.986_004_418e14 / R_GEO_M.powi(3)).sqrt();
        m_s / (R_GEO_M * n0)
    }

    fn tight() -> Options {
        Options {
            rtol: 1e-13,
            atol: 1e-15,
            max_steps: 5_000_000,
            ..Default::default()
        }
    }

    /// Circular orbit of radius 1 (mu = 1), tether along the local vertical rotating with the orbit.
    fn circular(theta0: f64) -> [f64; N] {
        [1.0, 0.0, theta0, 0.0, 1.0, 0.0]
    }

    /// Integrates every segment exactly to its end; returns the final state and a snapshot at the
    /// start, at every segment boundary (both sides) and at the end.
    fn run<M: LongTether>(
        model: &M,
        y0: [f64; N],
        t_end: f64,
        opts: &Options,
    ) -> ([f64; N], Vec<(f64, f64, f64)>) {
        let mut y = y0;
        let mut snaps = Vec::new();
        for seg in model.segments(t_end) {
            let s0 = model.snapshot(&seg, seg.t0, &y);
            snaps.push((seg.t0, s0.angular_momentum, s0.energy));
            let sys = model.system(&seg);
            let sol = solve(
                Method::Dop853,
                &sys,
                &Span::new(seg.t0, y, seg.t1),
                opts,
                &[],
                &mut |_, _| {},
            );
            assert_eq!(sol.termination, Termination::EndTime, "segment {seg:?}");
            y = sol.y;
            let s1 = model.snapshot(&seg, seg.t1, &y);
            snaps.push((seg.t1, s1.angular_momentum, s1.energy));
        }
        (y, snaps)
    }

    fn max_rel_drift(snaps: &[(f64, f64, f64)], pick: impl Fn(&(f64, f64, f64)) -> f64) -> f64 {
        let h0 = pick(&snaps[0]);
        snaps
            .iter()
            .map(|s| ((pick(s) - h0) / h0).abs())
            .fold(0.0, f64::max)
    }

    fn geo_law(final_m: f64, speed_m_s: f64) -> ConstantRate {
        ConstantRate {
            initial_length: nd_len(100.0),
            rate: nd_speed(speed_m_s),
            final_length: nd_len(final_m),
        }
    }

    /// d/dt of H = m R^2 nu' + I (theta' + nu') evaluated from the model's own right-hand side,
    /// with I and I' by central differences in time of the snapshot's H at frozen rates.
    fn dh_dt<M: LongTether>(model: &M, seg: &Segment, t: f64, y: &[f64; N]) -> f64 {
        let sys = model.system(seg);
        let mut f = [0.0; N];
        sys.rhs(t, y, &mut f);
        // H(t + h) along the exact flow to first order: y + h f.
        let h = 1e-6;
        let mut yp = *y;
        let mut ym = *y;
        for i in 0..N {
            yp[i] += h * f[i];
            ym[i] -= h * f[i];
        }
        let hp = model.snapshot(seg, t + h, &yp).angular_momentum;
        let hm = model.snapshot(seg, t - h, &ym).angular_momentum;
        (hp - hm) / (2.0 * h)
    }

    #[test]
    fn right_hand_sides_conserve_angular_momentum_pointwise() {
        let law = ConstantRate {
            initial_length: 0.05,
            rate: 0.02,
            final_length: 1.0,
        };
        let massless = Massless::new(1.0, 1.0, 0.3, law).unwrap();
        let bead = Bead::new(BeadParams::new(1.0, 1.0, -0.2, 0.2, 0.013), law).unwrap();
        let y = [1.1, 0.4, 0.7, 0.03, 0.9, -0.2];
        for t in [1.0, 10.0, 30.0, 60.0] {
            let seg = massless
                .segments(100.0)
                .into_iter()
                .find(|s| s.t0 <= t && t < s.t1)
                .unwrap();
            let d = dh_dt(&massless, &seg, t, &y);
            let h = massless.snapshot(&seg, t, &y).angular_momentum;
            assert!((d / h).abs() < 1e-8, "massless dH/dt = {d} at t = {t}");
            let seg = bead
                .segments(100.0)
                .into_iter()
                .find(|s| s.t0 <= t && t < s.t1)
                .unwrap();
            let d = dh_dt(&bead, &seg, t, &y);
            let h = bead.snapshot(&seg, t, &y).angular_momentum;
            assert!(
                (d / h).abs() < 1e-8,
                "bead dH/dt = {d} at t = {t}, stage {}",
                seg.stage
            );
        }
        // A thruster pair with a net force along a tilted tether does change H (the check can fail).
        let mut thrust = massless.clone();
        thrust.thrust_a = 0.01;
        let seg = thrust.segments(100.0)[0];
        assert!(dh_dt(&thrust, &seg, 1.0, &y).abs() > 1e-4);
    }

    #[test]
    fn bead_model_with_massless_beads_has_the_massless_right_hand_side() {
        let law = ConstantRate {
            initial_length: 0.001,
            rate: 0.01,
            final_length: 2.0,
        };
        for mt in [-0.8, 0.0, 0.5] {
            let a = Massless::new(1.0, 1.0, mt, law).unwrap();
            let b = Bead::new(BeadParams::new(1.0, 1.0, mt, 0.0, 0.01), law).unwrap();
            for (t, y) in [
                (3.0, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
                (50.0, [1.3, 2.0, -0.4, 0.02, 0.7, 0.1]),
                (150.0, [0.9, 2.0, 1.2, -0.05, 1.1, -0.3]),
            ] {
                let (sa, sb) = (a.segments(200.0), b.segments(200.0));
                let pa = sa.iter().find(|s| s.t0 <= t && t < s.t1).unwrap();
                let pb = sb.iter().find(|s| s.t0 <= t && t < s.t1).unwrap();
                let (mut fa, mut fb) = ([0.0; N], [0.0; N]);
                a.system(pa).rhs(t, &y, &mut fa);
                b.system(pb).rhs(t, &y, &mut fb);
                for i in 0..N {
                    assert!(
                        (fa[i] - fb[i]).abs() <= 1e-13 * (1.0 + fa[i].abs()),
                        "m~ {mt} t {t} i {i}: {fa:?} {fb:?}"
                    );
                }
                let (xa, xb) = (a.snapshot(pa, t, &y), b.snapshot(pb, t, &y));
                assert!((xa.angular_momentum - xb.angular_momentum).abs() < 1e-13);
                assert!(
                    (xa.offset_a - xb.offset_a).abs() < 1e-13 && (xa.offset_b - xb.offset_b).abs() < 1e-13
                );
            }
        }
    }

    #[test]
    fn massless_angular_momentum_conserved_over_5000_km_deployment() {
        // 100 m -> 5000 km at 10 m/s from GEO (about 5.8 days), then half a day at full length.
        let law = geo_law(5.0e6, 10.0);
        let model = Massless::new(1.0, 1.0, 0.0, law).unwrap();
        let t_full = law.final_length.mul_add(1.0, -law.initial_length) / law.rate;
        let (y, snaps) = run(&model, circular(0.0), t_full + 3.0, &tight());
        let drift = max_rel_drift(&snaps, |s| s.1);
        assert!(drift < 1e-10, "relative H drift {drift:e}");
        // Something happened: the orbit of C moved (a symmetric deployment lowers it).
        assert!(y[idx::R] < 1.0 - 1e-4, "R = {}", y[idx::R]);
    }

    #[test]
    fn bead_angular_momentum_conserved_across_stage_changes() {
        // 100 m -> 5000 km at 10 m/s, beads every 100 km (stage changes at 200, 400, ..., 4800 km),
        // tether mass 20 % of
        // the total at full length.
        let law = geo_law(5.0e6, 10.0);
        let lambda = 0.2 / law.final_length;
        let model = Bead::new(BeadParams::new(1.0, 1.0, 0.4, lambda, nd_len(1.0e5)), law).unwrap();
        assert_eq!(model.stage_changes().len(), 24);
        assert_eq!(model.final_stage().beads, 49);
        let t_full = (law.final_length - law.initial_length) / law.rate;
        let (y, snaps) = run(&model, circular(0.1), t_full + 3.0, &tight());
        let drift = max_rel_drift(&snaps, |s| s.1);
        assert!(drift < 1e-10, "relative H drift {drift:e}");
        assert!(y.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn energy_conserved_at_fixed_length() {
        // 5000 km tether librating (theta0 = 0.3 rad) in GEO for about three orbits.
        let law = ConstantRate::fixed(nd_len(5.0e6));
        let massless = Massless::new(1.0, 1.0, 0.4, law).unwrap();
        let (_, snaps) = run(&massless, circular(0.3), 20.0, &tight());
        let de = max_rel_drift(&snaps, |s| s.2);
        assert!(de < 1e-11, "massless energy drift {de:e}");
        let bead = Bead::new(BeadParams::new(1.0, 1.0, -0.4, 0.5, nd_len(5.0e5)), law).unwrap();
        let (_, snaps) = run(&bead, circular(0.3), 20.0, &tight());
        let de = max_rel_drift(&snaps, |s| s.2);
        assert!(de < 1e-11, "bead energy drift {de:e}");
        // While deploying the energy is not conserved (the deployer does work) — the check can fail.
        let deploying = Massless::new(1.0, 1.0, 0.4, geo_law(5.0e6, 10.0)).unwrap();
        let (_, snaps) = run(&deploying, circular(0.3), 20.0, &tight());
        assert!(max_rel_drift(&snaps, |s| s.2) > 1e-6);
    }

    #[test]
    fn bead_model_converges_to_massless_as_tether_mass_vanishes() {
        let law = geo_law(3.0e6, 25.0);
        let t_end = 20.0;
        let opts = tight();
        let massless = Massless::new(1.0, 1.0, 0.2, law).unwrap();
        let (ym, _) = run(&massless, circular(0.05), t_end, &opts);
        let mut errs = Vec::new();
        for lambda in [1e-2, 1e-4, 1e-6] {
            let bead = Bead::new(BeadParams::new(1.0, 1.0, 0.2, lambda, nd_len(2.0e5)), law).unwrap();
            let (yb, _) = run(&bead, circular(0.05), t_end, &opts);
            let err = (0..N).map(|i| (yb[i] - ym[i]).abs()).fold(0.0, f64::max);
            errs.push(err);
        }
        // Linear in the tether mass: each factor 100 less mass gives about 100 times less error.
        assert!(errs[0] > 1e-6, "tether mass has no effect? {errs:?}");
        assert!(errs[1] < errs[0] / 30.0 && errs[2] < errs[1] / 30.0, "{errs:?}");
        assert!(errs[2] < 1e-7, "{errs:?}");
    }

    #[test]
    fn fixed_short_tether_keeps_keplerian_period_circular_and_elliptical() {
        let law = ConstantRate::fixed(nd_len(100.0));
        let model = Massless::new(1.0, 1.0, 0.0, law).unwrap();
        let period = 2.0 * std::f64::consts::PI;
        let opts = tight();
        // Circular.
        let (y, _) = run(&model, circular(0.0), period, &opts);
        assert!(
            (y[idx::R] - 1.0).abs() < 1e-10 && (y[idx::NU] - period).abs() < 1e-9,
            "{y:?}"
        );
        // Elliptical e = 0.3 from perigee (radius 1): a = 1/(1 - e), period 2 pi a^1.5.
        for (e, start_at_apogee) in [(0.3_f64, false), (0.3, true), (0.6, false)] {
            let (nu0, v) = if start_at_apogee {
                (std::f64::consts::PI, (1.0 - e).sqrt())
            } else {
                (0.0, (1.0 + e).sqrt())
            };
            let a: f64 = if start_at_apogee {
                1.0 / (1.0 + e)
            } else {
                1.0 / (1.0 - e)
            };
            let p = period * a.powf(1.5);
            let y0 = [1.0, nu0, 0.0, 0.0, v, 0.0];
            let (y, _) = run(&model, y0, p, &opts);
            assert!((y[idx::R] - 1.0).abs() < 1e-9, "e {e}: R = {}", y[idx::R]);
            assert!(
                y[idx::DR].abs() < 1e-9 && (y[idx::NU] - nu0 - period).abs() < 1e-8,
                "{y:?}"
            );
            // Half a period later it is at the other apsis.
            let (y, _) = run(&model, y0, 0.5 * p, &opts);
            let other = if start_at_apogee {
                a * (1.0 - e)
            } else {
                a * (1.0 + e)
            };
            assert!(
                (y[idx::R] - other).abs() < 1e-9,
                "e {e}: R(T/2) = {} vs {other}",
                y[idx::R]
            );
        }
    }

    #[test]
    fn fixed_long_vertical_tether_circles_at_its_equilibrium_rate() {
        // A 20 000 km vertical tether centred at GEO: the exact rigid equilibrium rate differs from
        // Kepler's; with it the orbit stays circular and the tether vertical.
        let l = nd_len(2.0e7);
        let mt = -0.3;
        let model = Massless::new(1.0, 1.0, mt, ConstantRate::fixed(l)).unwrap();
        let (a, b) = (0.5 * (1.0 + mt), 0.5 * (1.0 - mt));
        let (la, lb) = (b * l, a * l);
        let (ka, kb) = (-1.0 / (1.0 + la).powi(3), -1.0 / (1.0 - lb).powi(3));
        let (k1, k2) = (ka + kb, ka - kb);
        let w2 = -(0.25 * (1.0 - mt * mt) * l * k2 + 0.5 * (k1 + mt * k2));
        let w = w2.sqrt();
        assert!(
            (w - 1.0).abs() > 1e-3,
            "equilibrium rate {w} should differ from Kepler"
        );
        let y0 = [1.0, 0.0, 0.0, 0.0, w, 0.0];
        let (y, _) = run(&model, y0, 2.0 * std::f64::consts::PI / w, &tight());
        assert!(
            (y[idx::R] - 1.0).abs() < 1e-10 && y[idx::THETA].abs() < 1e-10,
            "{y:?}"
        );
        assert!((y[idx::NU] - 2.0 * std::f64::consts::PI).abs() < 1e-9);
        let bead = Bead::new(
            BeadParams::new(1.0, 1.0, mt, 0.0, l / 3.0),
            ConstantRate::fixed(l),
        )
        .unwrap();
        let (yb, _) = run(&bead, y0, 2.0 * std::f64::consts::PI / w, &tight());
        assert!(
            (yb[idx::R] - 1.0).abs() < 1e-10 && yb[idx::THETA].abs() < 1e-10,
            "{yb:?}"
        );
    }

    /// Linearised in-plane short-tether dynamics at constant orbital rate Omega = 1 (docs/model.md
    /// §2, in-plane, phi = 0): theta'' = -2 (L'/L)(theta' + 1) - 3 sin theta cos theta.
    struct Linearised {
        law: ConstantRate,
    }

    impl OdeSystem<2> for Linearised {
        fn rhs(&self, t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
            let l = self.law.initial_length + self.law.rate * t;
            f[0] = y[1];
            f[1] = -2.0 * self.law.rate / l * (y[1] + 1.0) - 3.0 * y[0].sin() * y[0].cos();
        }
    }

    #[test]
    fn short_tether_in_low_orbit_matches_linearised_in_plane_dynamics() {
        // 1000 km circular orbit around Earth, 100 m -> 20 km at 5 m/s (about 66 min, 0.7 orbits).
        let r0: f64 = 6_378_137.0 + 1.0e6;
        let n0 = (3.986_004_418e14 / r0.powi(3)).sqrt();
        let law = ConstantRate {
            initial_length: 100.0 / r0,
            rate: 5.0 / (r0 * n0),
            final_length: 2.0e4 / r0,
        };
        let t_full = (law.final_length - law.initial_length) / law.rate;
        let model = Massless::new(1.0, 1.0, 0.6, law).unwrap();
        let opts = Options {
            rtol: 1e-11,
            atol: 1e-13,
            ..Default::default()
        };
        let lin = Linearised { law };
        let ts: Vec<f64> = (1..=10).map(|k| t_full * k as f64 / 10.0).collect();
        let mut worst: f64 = 0.0;
        let mut swing: f64 = 0.0;
        for &t in &ts {
            let (y, _) = run(&model, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0], t, &opts);
            let sol = solve(
                Method::Dop853,
                &lin,
                &Span {
                    t0: 0.0,
                    y0: [0.0, 0.0],
                    t_end: t,
                },
                &opts,
                &[],
                &mut |_, _| {},
            );
            worst = worst.max((y[idx::THETA] - sol.y[0]).abs());
            swing = swing.max(sol.y[0].abs());
        }
        // The tether swings back by tens of degrees (Coriolis); both models agree to L/R ~ 3e-3.
        assert!(swing > 0.3, "swing {swing}");
        assert!(worst < 3e-3, "max |theta_long - theta_linearised| = {worst}");
    }

    #[test]
    fn end_body_running_out_of_tether_is_an_error() {
        let law = geo_law(1.0e8, 10.0);
        // Tether mass of 100 000 km is 2x the total mass.
        let lambda = 2.0 / law.final_length;
        let err = Bead::new(BeadParams::new(1.0, 1.0, 0.0, lambda, nd_len(1.0e6)), law).unwrap_err();
        assert!(err.to_string().contains("run out"), "{err}");
        // The smaller end body runs out first.
        let lambda = 0.5 / law.final_length;
        let err = Bead::new(BeadParams::new(1.0, 1.0, 0.8, lambda, nd_len(1.0e6)), law).unwrap_err();
        assert!(err.to_string().contains("end body B"), "{err}");
        assert!(Bead::new(BeadParams::new(1.0, 1.0, 0.0, lambda, nd_len(1.0e6)), law).is_ok());
        assert!(Massless::new(1.0, 1.0, 1.0, law).is_err());
        assert!(Bead::new(BeadParams::new(1.0, 1.0, 0.0, lambda, 0.0), law).is_err());
    }
}
