//! Long-tether runs and studies (chapter 4): outcomes, events, invariants, ordering.

mod long {
    use tetherdyn_analysis::fixtures::geo_case;
    use tetherdyn_analysis::long::{
        run_case, run_study, trace_samples_for, Case, ModelKind, Outcome, Start, Study, MAX_BEADS,
        MAX_SPEED_M_S, MAX_TRACE_SAMPLES,
    };

    fn fast(c: Case) -> Case {
        Case { samples: 500, ..c }
    }

    #[test]
    fn symmetric_deployment_from_geo_lowers_the_orbit_until_the_lower_body_lands() {
        let c = fast(Case {
            speed_m_s: 25.0,
            ..geo_case()
        });
        let r = run_case(&c).unwrap();
        assert_eq!(r.outcome, Outcome::Surface);
        let contact = r.contact.expect("contact");
        assert_eq!(contact.end, 'B');
        assert!((contact.t_s - r.event_time_s).abs() < 1e-6);
        // The lower body is on the ground at the event (last sample), the orbit of C went down.
        let last = r.samples.last().unwrap();
        assert!(
            last.altitude_b_m.abs() < 1.0,
            "altitude of B at contact {} m",
            last.altitude_b_m
        );
        assert!((last.t_s - r.event_time_s).abs() < 1e-6);
        assert!(
            r.r_final_m < 0.5 * c.initial_radius_m(),
            "R_final {}",
            r.r_final_m
        );
        assert!(r.full_length_time_s.is_none() && r.final_length_m < c.final_length_m);
        // Length at the event follows the law.
        assert!((r.final_length_m - (c.initial_length_m + c.speed_m_s * r.event_time_s)).abs() < 1e-3);
        assert!(
            r.angular_momentum_rel_drift.abs() < 1e-9,
            "{}",
            r.angular_momentum_rel_drift
        );
        // First sample: the initial state, ends straddling C by the initial length.
        let s0 = r.samples[0];
        assert_eq!(s0.t_s, 0.0);
        assert!((s0.altitude_a_m - s0.altitude_b_m - c.initial_length_m).abs() < 1e-6);
        assert!((s0.r_m - c.initial_radius_m()).abs() < 1e-6);
    }

    #[test]
    fn full_length_outcome_from_high_orbit_both_models() {
        for model in [ModelKind::Massless, ModelKind::Bead] {
            let c = fast(Case {
                model,
                altitude_m: 2.5e8,
                final_length_m: 2.0e7,
                speed_m_s: 25.0,
                bead_spacing_m: 2.0e5,
                ..geo_case()
            });
            let r = run_case(&c).unwrap();
            assert_eq!(r.outcome, Outcome::FullLength, "{model:?}");
            let t_full = (c.final_length_m - c.initial_length_m) / c.speed_m_s;
            assert!((r.event_time_s - t_full).abs() < 1e-6 * t_full);
            assert_eq!(
                r.full_length_time_s.map(|t| (t - t_full).abs() < 1e-6 * t_full),
                Some(true)
            );
            assert!((r.final_length_m - c.final_length_m).abs() < 1e-3);
            assert!(
                r.angular_momentum_rel_drift.abs() < 1e-9,
                "{model:?}: {}",
                r.angular_momentum_rel_drift
            );
            if model == ModelKind::Bead {
                assert_eq!(r.beads_final, 99);
            }
        }
    }

    #[test]
    fn time_limit_and_fixed_length_orbits() {
        // A fixed 100 m tether on an elliptical orbit from apogee for 2 days: R stays within
        // [perigee, apogee] of the Kepler orbit and reaches both.
        let c = fast(Case {
            speed_m_s: 0.0,
            eccentricity: 0.3,
            start: Start::Apogee,
            duration_s: Some(2.0 * 86_400.0),
            samples: 5000,
            ..geo_case()
        });
        let r = run_case(&c).unwrap();
        assert_eq!(r.outcome, Outcome::TimeLimit);
        assert!((r.event_time_s - 2.0 * 86_400.0).abs() < 1e-6);
        let ra = c.initial_radius_m();
        let rp = ra * (1.0 - 0.3) / (1.0 + 0.3);
        assert!((r.r_max_m - ra).abs() < 1.0, "{} vs {ra}", r.r_max_m);
        // r_min is taken at the accepted step ends, not at the exact perigee: with steps of a few
        // minutes there it lies about 2.4 km (1e-4 rp) above it, never below.
        assert!(r.r_min_m >= rp - 1.0, "{} vs {rp}", r.r_min_m);
        assert!(r.r_min_m - rp < 3e-4 * rp, "{} vs {rp}", r.r_min_m);
    }

    #[test]
    fn strong_outward_thrust_makes_the_centre_of_mass_escape() {
        let c = fast(Case {
            speed_m_s: 0.0,
            thrust_a_n: 1.0e4,
            duration_s: Some(60.0 * 86_400.0),
            ..geo_case()
        });
        let r = run_case(&c).unwrap();
        assert_eq!(r.outcome, Outcome::Escape);
        assert!(r.r_final_m >= 5.0 * c.initial_radius_m() * (1.0 - 1e-9));
        assert!(r.samples.last().unwrap().specific_energy_c_j_kg > 0.0);
        // Without the thrust the same case ends at the time limit.
        let r = run_case(&Case { thrust_a_n: 0.0, ..c }).unwrap();
        assert_eq!(r.outcome, Outcome::TimeLimit);
    }

    #[test]
    fn bad_cases_are_rejected_naming_the_field() {
        let bad = [
            (
                Case {
                    mass_ratio: -1.0,
                    ..geo_case()
                },
                "mass-ratio:",
            ),
            (
                Case {
                    altitude_m: -5.0,
                    ..geo_case()
                },
                "altitude:",
            ),
            (
                Case {
                    duration_s: Some(0.0),
                    ..geo_case()
                },
                "duration:",
            ),
            (
                Case {
                    model: ModelKind::Bead,
                    bead_spacing_m: 0.0,
                    ..geo_case()
                },
                "bead-spacing:",
            ),
            (
                Case {
                    model: ModelKind::Bead,
                    linear_density_kg_m: 1.0,
                    ..geo_case()
                },
                "linear-density:",
            ),
        ];
        for (c, field) in bad {
            let e = run_case(&c).unwrap_err();
            assert!(e.0.starts_with(field), "{e} should start with {field}");
        }
    }

    #[test]
    fn study_rows_are_in_index_order_whatever_the_thread_count() {
        let study = Study {
            base: Case {
                final_length_m: 3.0e6,
                samples: 200,
                ..geo_case()
            },
            mass_ratios: vec![-0.4, 0.4],
            speeds_m_s: vec![10.0, 25.0],
            eccentricities: vec![0.0, 0.1],
            thetas_rad: vec![0.0, 0.2],
            trace_samples: 200,
            ..Study::default()
        };
        let cases = study.cases();
        assert_eq!(cases.len(), 16);
        let run = |n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
                .install(|| run_study(&study))
                .unwrap()
        };
        let (one, three) = (run(1), run(3));
        for (k, (a, b)) in one.iter().zip(three.iter()).enumerate() {
            assert_eq!(a.index, k);
            assert_eq!(a.case, cases[k]);
            assert_eq!(a.result, b.result, "case {k}");
            assert_eq!(a.result.samples, b.result.samples);
        }
        // Faster deployment reaches the same length sooner.
        assert_eq!(one[4].case.speed_m_s, 25.0);
        assert!(one[4].result.event_time_s < one[0].result.event_time_s);
    }

    #[test]
    fn bead_spacing_speed_and_span_are_bounded() {
        let bead = |d: f64, lf: f64| Case {
            model: ModelKind::Bead,
            bead_spacing_m: d,
            final_length_m: lf,
            ..geo_case()
        };
        // More than MAX_BEADS beads (Lf/d), and one bead standing for the whole tether (d > Lf/2,
        // no stage change): both refused, naming bead-spacing and the allowed range.
        for c in [bead(1.0, 1e5), bead(2e8, 1e5), bead(5e4, 1e5), bead(9.0, 1e5)] {
            let e = c.validate().unwrap_err().0;
            assert!(e.starts_with("bead-spacing: must be in [Lf/10000, Lf/2)"), "{e}");
        }
        assert!(bead(10.0, 1e5).validate().is_ok()); // exactly 10 000 beads
        assert!(bead(4.99e4, 1e5).validate().is_ok()); // one stage change
        let r = run_case(&Case {
            speed_m_s: 25.0,
            ..bead(4.9e4, 1e5)
        })
        .unwrap();
        assert_eq!(r.beads_final, 3, "one stage change: 1 bead, then 3");
        assert_eq!(MAX_BEADS, 1e4);

        let with = |speed_m_s: f64, duration_s: Option<f64>| Case {
            speed_m_s,
            duration_s,
            ..geo_case()
        };
        for (c, field) in [
            (
                with(1e300, None),
                "speed: must be in [0, 1000] m/s, got 1.000e300 m/s",
            ),
            (with(-5.0, None), "speed: must be in [0, 1000] m/s, got -5 m/s"),
            (with(1e-6, None), "speed: deploying to the final length"),
            (with(10.0, Some(1e12)), "duration: at most 1e5 periods"),
            (
                Case {
                    thrust_b_n: 1e9,
                    ..geo_case()
                },
                "thrust-b:",
            ),
            (
                Case {
                    mass_kg: 1e300,
                    ..geo_case()
                },
                "mass:",
            ),
            (
                Case {
                    final_length_m: 1e300,
                    ..geo_case()
                },
                "final-length:",
            ),
        ] {
            let e = c.validate().unwrap_err().0;
            assert!(e.starts_with(field), "{e} should start with {field}");
        }
        assert!(with(MAX_SPEED_M_S, None).validate().is_ok());
    }

    #[test]
    fn eccentric_study_traces_keep_100_samples_per_orbit() {
        let study = Study {
            eccentricities: vec![0.0, 0.1],
            speeds_m_s: vec![1.0],
            mass_ratios: vec![0.0],
            ..Study::default()
        };
        let cases = study.cases();
        assert_eq!(cases[0].samples, study.trace_samples, "circular: unchanged");
        let c = &cases[1];
        let r0 = c.initial_radius_m();
        let period = std::f64::consts::TAU * (r0.powi(3) / c.body.gm_m3_s2).sqrt();
        let span = (c.final_length_m - c.initial_length_m) / c.speed_m_s;
        assert!(c.samples as f64 >= 100.0 * span / period, "{}", c.samples);
        assert!(c.samples <= MAX_TRACE_SAMPLES);
        // A short eccentric run: samples actually stored are spaced under 1/100 orbit.
        let short = Case {
            final_length_m: 3.0e6,
            speed_m_s: 25.0,
            eccentricity: 0.1,
            samples: trace_samples_for(
                &Case {
                    final_length_m: 3.0e6,
                    speed_m_s: 25.0,
                    eccentricity: 0.1,
                    ..geo_case()
                },
                200,
            ),
            ..geo_case()
        };
        let r = run_case(&short).unwrap();
        let dt = r.samples[2].t_s - r.samples[1].t_s;
        assert!(dt <= period / 100.0 * 1.001, "{dt} s vs {period} s");
    }
}

/// The demanded tension (eq. 4.17d, the bead model's segment tensions), stress and slack, against
/// closed forms computed here from the state (docs/long.md, "Tension and feasibility").
mod tension {
    use tetherdyn_analysis::fixtures::geo_case;
    use tetherdyn_analysis::long::{resolve_section, run_case, stress_of, Case, ModelKind, Outcome};
    use tetherdyn_models::long::{Bead, BeadParams, ConstantRate, LengthMotion, LongTether, Massless};
    use tetherdyn_models::material::Material;

    /// 3000 km at 25 m/s from GEO.
    fn fast(c: Case) -> Case {
        Case {
            final_length_m: 3.0e6,
            speed_m_s: 25.0,
            samples: 400,
            ..c
        }
    }

    /// Eq. 4.17d solved for T, in SI, from one sample's state (L'' = 0 on a constant-rate piece).
    fn eq_4_17d(c: &Case, s: &tetherdyn_analysis::long::Sample) -> f64 {
        let gm = c.body.gm_m3_s2;
        let m = c.mass_kg;
        let (ma, mb) = (0.5 * (1.0 + c.mass_ratio) * m, 0.5 * (1.0 - c.mass_ratio) * m);
        let l = s.length_m;
        let (la, lb) = (mb / m * l, ma / m * l);
        let (r, th) = (s.r_m, s.theta_rad);
        let ka = -gm / (r * r + la * la + 2.0 * r * la * th.cos()).powf(1.5);
        let kb = -gm / (r * r + lb * lb - 2.0 * r * lb * th.cos()).powf(1.5);
        let w = s.theta_rate_rad_s + s.nu_rate_rad_s;
        let mbar = ma * mb / m;
        mbar * (ka * la
            + kb * lb
            + r * (ka - kb) * th.cos()
            + c.thrust_a_n / ma
            + c.thrust_b_n / mb
            + w * w * l)
    }

    #[test]
    fn massless_deployer_tension_is_eq_4_17d_of_the_state_and_uniform() {
        let c = fast(Case {
            mass_ratio: 0.3,
            theta0_rad: 0.2,
            thrust_a_n: 3.0,
            thrust_b_n: -1.0,
            ..geo_case()
        });
        let r = run_case(&c).unwrap();
        assert_eq!(r.outcome, Outcome::FullLength);
        let mut max = f64::NEG_INFINITY;
        for s in &r.samples {
            let t = eq_4_17d(&c, s);
            let tol = 1e-9 * t.abs().max(1.0);
            assert!(
                (s.tension_a_n - t).abs() < tol,
                "t = {} s: {} vs {t}",
                s.t_s,
                s.tension_a_n
            );
            // Uniform along a massless tether: the same at both ends.
            assert_eq!(s.tension_b_n, s.tension_a_n);
            assert_eq!(s.tension_max_n, s.tension_a_n);
            assert_eq!(s.tension_min_n, s.tension_a_n);
            max = max.max(t);
        }
        // The summary's maximum is over the steps and samples: at least the samples' maximum, and
        // its time is inside the run.
        assert!(
            r.tension.max_n >= max - 1e-9 * max.abs(),
            "{} < {max}",
            r.tension.max_n
        );
        assert!(
            r.tension.max_n <= max * (1.0 + 1e-2),
            "{} vs {max}",
            r.tension.max_n
        );
        assert!((0.0..=r.event_time_s).contains(&r.tension.max_time_s));
        assert_eq!(r.tension.max_a_n, r.tension.max_b_n);
    }

    /// A straight radial chain of point masses (mu = 1) rotating rigidly at its equilibrium rate:
    /// every body is in uniform circular motion, so the tension above body k is the sum over the
    /// bodies farther out of m_j (w^2 r_j - 1/r_j^2).
    fn chain_tensions(masses: &[f64], radii: &[f64]) -> (f64, Vec<f64>) {
        let w2 = masses.iter().zip(radii).map(|(m, r)| m / (r * r)).sum::<f64>()
            / masses.iter().zip(radii).map(|(m, r)| m * r).sum::<f64>();
        let t = (0..masses.len() - 1)
            .map(|k| {
                (k + 1..masses.len())
                    .map(|j| masses[j] * (w2 * radii[j] - 1.0 / (radii[j] * radii[j])))
                    .sum()
            })
            .collect();
        (w2, t)
    }

    #[test]
    fn static_vertical_tethers_carry_the_closed_form_tension() {
        // Massless: two bodies.
        let (l, mt) = (0.3, 0.2);
        let model = Massless::new(1.0, 1.0, mt, ConstantRate::fixed(l)).unwrap();
        let (ma, mb) = (0.5 * (1.0 + mt), 0.5 * (1.0 - mt));
        let (rb, ra) = (1.0 - ma * l, 1.0 + mb * l);
        let (w2, t) = chain_tensions(&[mb, ma], &[rb, ra]);
        let seg = model.segments(1.0)[0];
        let tn = model.tensions(&seg, 0.0, &[1.0, 0.0, 0.0, 0.0, w2.sqrt(), 0.0]);
        assert!((tn.at_a - t[0]).abs() < 1e-14, "{} vs {}", tn.at_a, t[0]);
        // The lower body's own balance gives the same: mb (1/rb^2 - w^2 rb).
        assert!((tn.at_b - mb * (1.0 / (rb * rb) - w2 * rb)).abs() < 1e-14);

        // Bead model: 5 beads (stage 3) of total mass 0.15 between ends that share the rest.
        let d = l / 5.0;
        let lambda = 0.5;
        let bead = Bead::new(BeadParams::new(1.0, 1.0, mt, lambda, d), ConstantRate::fixed(l)).unwrap();
        let seg = bead.segments(1.0)[0];
        let st = bead.stage(seg.stage);
        assert_eq!(st.beads, 5);
        let mbd = lambda * d;
        let free = 1.0 - 5.0 * mbd;
        let (ma, mb) = (0.5 * (1.0 + mt) * free, 0.5 * (1.0 - mt) * free);
        // Along the tether from B: B, beads at x + k d with L = 4 d + 2 x, A.
        let x = 0.5 * (l - 4.0 * d);
        let mut u = vec![0.0];
        u.extend((0..5).map(|k| x + k as f64 * d));
        u.push(l);
        let mut m = vec![mb];
        m.extend([mbd; 5]);
        m.push(ma);
        let uc = m.iter().zip(&u).map(|(m, u)| m * u).sum::<f64>();
        let radii: Vec<f64> = u.iter().map(|u| 1.0 + u - uc).collect();
        let (w2, expect) = chain_tensions(&m, &radii);
        let y = [1.0, 0.0, 0.0, 0.0, w2.sqrt(), 0.0];
        let mut got = Vec::new();
        let own_a = bead.segment_tensions(&st, LengthMotion { l, dl: 0.0, ddl: 0.0 }, &y, |k, t| {
            assert_eq!(k, got.len());
            got.push(t)
        });
        assert_eq!(got.len(), 6);
        for (g, e) in got.iter().zip(&expect) {
            assert!((g - e).abs() < 1e-14, "{got:?} vs {expect:?}");
        }
        assert!((own_a - expect[5]).abs() < 1e-14);
        let tn = bead.tensions(&seg, 0.0, &y);
        let emax = expect.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!((tn.at_b, tn.at_a), (got[0], got[5]));
        assert!((tn.max - emax).abs() < 1e-14);
        // A massive tether in a gravity gradient is pulled hardest in the middle, not at the ends.
        assert!(tn.max > tn.at_a && tn.max > tn.at_b, "{tn:?}");
    }

    #[test]
    fn bead_tensions_approach_the_massless_tension_as_the_bead_mass_vanishes() {
        let base = fast(Case {
            mass_ratio: 0.2,
            bead_spacing_m: 3.0e5,
            ..geo_case()
        });
        let massless = run_case(&base).unwrap();
        let end = massless.samples.last().unwrap();
        let errs: Vec<f64> = [5e-5, 5e-6, 5e-7]
            .iter()
            .map(|&lambda| {
                let r = run_case(&Case {
                    model: ModelKind::Bead,
                    linear_density_kg_m: lambda,
                    ..base.clone()
                })
                .unwrap();
                let e = r.samples.last().unwrap();
                assert!((e.t_s - end.t_s).abs() < 1e-6);
                let scale = end.tension_a_n.abs();
                [
                    (e.tension_a_n - end.tension_a_n).abs() / scale,
                    (e.tension_b_n - end.tension_a_n).abs() / scale,
                    (e.tension_max_n - end.tension_a_n).abs() / scale,
                    (r.tension.max_n - massless.tension.max_n).abs() / massless.tension.max_n.abs(),
                ]
                .into_iter()
                .fold(0.0, f64::max)
            })
            .collect();
        // Linear convergence in the tether mass, and close at the smallest.
        assert!(errs[1] < 0.2 * errs[0] && errs[2] < 0.2 * errs[1], "{errs:?}");
        assert!(errs[2] < 1e-3, "{errs:?}");
    }

    #[test]
    fn stress_and_safety_factor_follow_from_the_section() {
        let c = fast(geo_case());
        let r = run_case(&c).unwrap();
        let kevlar = Material::kevlar();
        // Material and linear density: area = lambda / density.
        let (s, lam) = resolve_section(Some(&kevlar), None, 5e-5, false).unwrap();
        let s = s.unwrap();
        assert_eq!(lam, 5e-5);
        assert!((s.area_m2 - 5e-5 / 1440.0).abs() < 1e-20);
        let st = stress_of(&r.tension, &s);
        let stress = r.tension.max_n / (5e-5 / 1440.0);
        assert!((st.max_stress_pa - stress).abs() < 1e-9 * stress);
        let sf = st.safety_factor.unwrap();
        assert!((sf - 3.6e9 / stress).abs() < 1e-9 * sf);
        // Area only: stress, no safety factor.
        let (s, lam) = resolve_section(None, Some(0.5e-6), 5e-5, true).unwrap();
        let st = stress_of(&r.tension, s.as_ref().unwrap());
        assert_eq!(lam, 5e-5);
        assert!((st.max_stress_pa - r.tension.max_n / 0.5e-6).abs() < 1e-9 * st.max_stress_pa);
        assert!(st.safety_factor.is_none());
        // Material and area, lambda defaulted: the area wins, lambda = density x area.
        let (s, lam) = resolve_section(Some(&kevlar), Some(0.5e-6), 5e-5, false).unwrap();
        assert_eq!(s.unwrap().area_m2, 0.5e-6);
        assert!((lam - 1440.0 * 0.5e-6).abs() < 1e-15);
        // All three: consistent is fine, inconsistent names the area.
        assert!(resolve_section(Some(&kevlar), Some(5e-5 / 1440.0), 5e-5, true).is_ok());
        let e = resolve_section(Some(&kevlar), Some(0.5e-6), 5e-5, true).unwrap_err();
        assert!(e.0.starts_with("area: ") && !e.0.contains('\n'), "{}", e.0);
        for bad in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
            let e = resolve_section(None, Some(bad), 5e-5, false).unwrap_err();
            assert!(e.0.starts_with("area: must be"), "{}", e.0);
        }
        let e = resolve_section(Some(&kevlar), None, 0.0, true).unwrap_err();
        assert!(e.0.starts_with("linear-density: must be > 0"), "{}", e.0);
        assert_eq!(resolve_section(None, None, 5e-5, false).unwrap(), (None, 5e-5));
    }

    #[test]
    fn slack_is_flagged_with_its_intervals_and_the_run_goes_on() {
        // A fixed 1000 km tether on an eccentric orbit (e = 0.5, from perigee): the gravity
        // gradient, and so the tension, is ~27 times larger at perigee than at apogee. Equal
        // thrusts pulling both ends inwards (fa = fb = -F) leave the motion unchanged (f2 = 0 in
        // eq. 4.17a-b) and lower the demanded tension by exactly F (eq. 4.17d: mbar (F/ma + F/mb)
        // = F): the tether goes slack around every apogee.
        let r0 = geo_case().initial_radius_m();
        let gm = geo_case().body.gm_m3_s2;
        let a = r0 / (1.0 - 0.5);
        let period = std::f64::consts::TAU * (a * a * a / gm).sqrt();
        let base = Case {
            speed_m_s: 0.0,
            initial_length_m: 1.0e6,
            final_length_m: 1.0e6,
            eccentricity: 0.5,
            duration_s: Some(2.25 * period),
            samples: 4000,
            ..geo_case()
        };
        let taut = run_case(&base).unwrap();
        assert_eq!(taut.tension.slack_first_time_s, None, "{:?}", taut.tension);
        assert_eq!(
            (taut.tension.slack_intervals, taut.tension.slack_duration_s),
            (0, 0.0)
        );
        let f = (taut.tension.max_n * taut.tension.min_n).sqrt();
        let r = run_case(&Case {
            thrust_a_n: -f,
            thrust_b_n: -f,
            ..base.clone()
        })
        .unwrap();
        assert_eq!(r.samples.len(), taut.samples.len());
        for (s, s0) in r.samples.iter().zip(&taut.samples) {
            assert!((s.tension_a_n - (s0.tension_a_n - f)).abs() < 1e-6 * f, "{s:?}");
        }
        let t = &r.tension;
        // Taut at perigee, slack before the first apogee, taut again by the next perigee: the
        // first interval opens and closes inside the run (the libration excited by the
        // eccentric orbit shapes the rest).
        assert!(t.slack_intervals >= 2, "{t:?}");
        assert_eq!(t.slack_s.len(), t.slack_intervals);
        assert!(t.slack_s[0][0] > 0.0 && t.slack_s[0][0] < 0.5 * period, "{t:?}");
        assert!(
            t.slack_s[0][1] > 0.5 * period && t.slack_s[0][1] < period,
            "{t:?}"
        );
        assert_eq!(t.slack_first_time_s, Some(t.slack_s[0][0]));
        let total: f64 = t.slack_s.iter().map(|iv| iv[1] - iv[0]).sum();
        assert!((t.slack_duration_s - total).abs() < 1e-9 * total);
        assert!((t.min_n - (taut.tension.min_n - f)).abs() < 1e-6 * f);
        // The run was not stopped by the slack.
        assert_eq!(r.outcome, Outcome::TimeLimit);
        assert!((r.event_time_s - 2.25 * period).abs() < 1e-6 * period);
        // The intervals are where the unthrusted tension is below F: every sample of the
        // unthrusted run below F lies inside one, every sample above F outside.
        let t_end = r.event_time_s;
        // An interval still open at the end closes there.
        let inside = |ts: f64| {
            t.slack_s
                .iter()
                .any(|iv| ts > iv[0] && (ts < iv[1] || iv[1] >= t_end))
        };
        for s0 in &taut.samples {
            let margin = (s0.tension_a_n - f).abs() > 1e-3 * f;
            if margin {
                assert_eq!(
                    inside(s0.t_s),
                    s0.tension_a_n < f,
                    "t = {} s, T0 = {}",
                    s0.t_s,
                    s0.tension_a_n
                );
            }
        }
        // And the interval ends sit on crossings of T0 = F, between two samples.
        for iv in &t.slack_s {
            for te in iv.iter().filter(|&&te| te < t_end) {
                let bracket = taut.samples.windows(2).any(|w| {
                    w[0].t_s <= *te
                        && w[1].t_s >= *te
                        && (w[0].tension_a_n - f) * (w[1].tension_a_n - f) <= 0.0
                });
                assert!(bracket, "no crossing of T0 = F around t = {te} s");
            }
        }
    }
}

/// Eq. 4.29 against an independent Cartesian constrained two-body run (m~ = 0.3 from GEO at
/// 25 m/s for 5 days: R to 1e-8 R0, nu and theta to 1e-7 rad, the orbit moving by 0.05 R0 or
/// more), Kepler periods and apsides, the vertical tether's equilibrium rate: the
/// `long-two-body` validation case (one implementation,
/// `tetherdyn_analysis::validation::long_two_body_checks`).
#[test]
fn long_tether_two_body_checks_pass() {
    let checks = tetherdyn_analysis::validation::long_two_body_checks();
    assert!(
        checks.iter().any(|c| c.quantity.contains("Cartesian")),
        "the Cartesian comparison is among the checks"
    );
    for c in &checks {
        assert!(c.pass, "{c:?}");
    }
}
