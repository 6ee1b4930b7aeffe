//! Validation of the short-tether model and the IP sweep: Table 2.1, formulations, invariants,
//! thread-count independence.

use tetherdyn_analysis::fixtures::table_2_1_base;
use tetherdyn_analysis::short::study::{run_study, table_2_1_missions, DimFriction, TABLE_2_1};
use tetherdyn_analysis::short::sweep::{deploy_scalar, sweep, IpGrid, MethodName, Outcome, SweepOptions};
use tetherdyn_models::body::Body;
use tetherdyn_models::short::cartesian::Cartesian;
use tetherdyn_models::short::{DimMission, Formulation, InitialPosition, TensionLaw};

fn law(t: f64) -> TensionLaw {
    TensionLaw::Constant { nd_tension: t }
}

/// The project's headline test: every row of Table 2.1 within ±0.15 pp PFD and ±0.3 pp AD.
#[test]
fn table_2_1_is_reproduced() {
    // Table 2.1 of the dissertation, typed in from the thesis (T0 mN, mbar kg, L'0 m/s, AD %,
    // PFD %), so that the comparison does not rest on the program's own copy of the table.
    const PUBLISHED: [(f64, f64, f64, f64, f64); 9] = [
        (100.0, 10.0, 5.0, 43.32, 0.0),
        (100.0, 15.0, 5.0, 66.25, 0.51),
        (100.0, 17.5, 5.0, 76.98, 16.58),
        (100.0, 17.5, 4.0, 49.03, 0.0),
        (75.0, 17.5, 4.0, 68.65, 18.41),
        (50.0, 17.5, 4.0, 88.43, 48.14),
        (50.0, 17.5, 3.0, 64.07, 27.98),
        (50.0, 17.5, 4.0, 88.43, 48.14),
        (50.0, 17.5, 5.0, 100.0, 100.0),
    ];
    for (p, &(t, m, v, ad, pfd)) in TABLE_2_1.iter().zip(PUBLISHED.iter()) {
        assert_eq!(
            (p.tension_mn, p.mass_kg, p.speed_ms, p.ad, p.pfd),
            (t, m, v, ad, pfd)
        );
    }
    let missions = table_2_1_missions(&Body::earth_mantri2007());
    assert_eq!(missions.len(), PUBLISHED.len());
    for (mission, &(t, m, v, _, _)) in missions.iter().zip(PUBLISHED.iter()) {
        assert_eq!(
            (mission.tension_n, mission.mass_kg, mission.speed_m_s),
            (t * 1e-3, m, v)
        );
        assert_eq!((mission.altitude_m, mission.length_m), (1.2e6, 2850.0));
    }
    let rows = run_study(
        &missions,
        DimFriction::Constant,
        &IpGrid::default(),
        &SweepOptions::default(),
    );
    for (r, p) in rows.iter().zip(TABLE_2_1.iter()) {
        assert_eq!(r.did_not_finish, 0);
        assert!(
            (r.pfd - p.pfd).abs() <= 0.15,
            "PFD {} mN {} kg {} m/s: {} vs published {}",
            p.tension_mn,
            p.mass_kg,
            p.speed_ms,
            r.pfd,
            p.pfd
        );
        assert!(
            (r.ad - p.ad).abs() <= 0.3,
            "AD {} mN {} kg {} m/s: {} vs published {}",
            p.tension_mn,
            p.mass_kg,
            p.speed_ms,
            r.ad,
            p.ad
        );
    }
}

#[test]
fn results_are_bitwise_identical_for_1_2_and_8_threads() {
    let grid = IpGrid::default();
    let opts = SweepOptions::default();
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| sweep(&law(1.64), 1.47, &grid, &opts))
    };
    let a = run(1);
    assert_eq!(a, run(2));
    assert_eq!(a, run(8));
}

#[test]
fn mirror_symmetry_in_phi_is_exact() {
    let grid = IpGrid::default();
    let with = sweep(&law(2.0), 1.8, &grid, &SweepOptions::default());
    let without = sweep(
        &law(2.0),
        1.8,
        &grid,
        &SweepOptions {
            symmetry: false,
            ..SweepOptions::default()
        },
    );
    assert!(with.trajectories < without.trajectories);
    assert_eq!(with.ips, without.ips);
    assert_eq!(with.summary, without.summary);
}

fn spread() -> Vec<InitialPosition> {
    let mut v = Vec::new();
    for t in [-90.0, -60.0, -30.0, -5.0, 0.0, 20.0, 45.0, 75.0, 90.0] {
        for p in [-90.0, -45.0, 0.0, 10.0, 60.0, 90.0] {
            v.push(InitialPosition::from_deg(t, p));
        }
    }
    v
}

#[test]
fn formulations_agree_per_initial_position() {
    let tight = SweepOptions {
        rtol: 1e-11,
        atol: 1e-13,
        method: MethodName::Dop853,
        ..SweepOptions::default()
    };
    for (t0, v0) in [(1.64, 1.47), (0.5, 0.9), (3.0, 3.5)] {
        for ip in spread() {
            let c = deploy_scalar(&law(t0), v0, ip, &tight, &mut |_, _| {}).0;
            let s = deploy_scalar(
                &law(t0),
                v0,
                ip,
                &SweepOptions {
                    formulation: Formulation::Spherical,
                    ..tight
                },
                &mut |_, _| {},
            )
            .0;
            assert_eq!(c.outcome, s.outcome, "{ip:?}");
            assert!(
                (c.final_fraction - s.final_fraction).abs() < 1e-7,
                "T~0={t0} L~'0={v0} {ip:?}: cartesian {} spherical {}",
                c.final_fraction,
                s.final_fraction
            );
        }
    }
}

#[test]
fn positive_theta_deploys_further_than_negative() {
    let sw = sweep(&law(1.64), 1.47, &IpGrid::default(), &SweepOptions::default());
    let mean = |pos: bool| {
        let v: Vec<f64> = sw
            .ips
            .iter()
            .filter(|r| {
                if pos {
                    r.theta0_deg > 0.0
                } else {
                    r.theta0_deg < 0.0
                }
            })
            .map(|r| r.end.final_fraction.min(1.0))
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert!(
        mean(true) > mean(false) + 0.05,
        "{} vs {}",
        mean(true),
        mean(false)
    );
    // And IP by IP on the in-plane axis.
    for t in [10.0, 30.0, 50.0] {
        let f = |th: f64| {
            deploy_scalar(
                &law(1.64),
                1.47,
                InitialPosition::from_deg(th, 0.0),
                &SweepOptions::default(),
                &mut |_, _| {},
            )
            .0
            .final_fraction
        };
        assert!(f(t) > f(-t), "theta0 = ±{t}");
    }
}

#[test]
fn integral_c_is_conserved_while_paying_out() {
    let t0 = 1.2;
    let tight = SweepOptions {
        rtol: 1e-12,
        atol: 1e-14,
        method: MethodName::Dop853,
        ..SweepOptions::default()
    };
    for ip in [
        InitialPosition::from_deg(-30.0, 0.0),
        InitialPosition::from_deg(40.0, 35.0),
    ] {
        let y0 = Cartesian::initial_state(ip, tight.eps, 1.3);
        let c0 = Cartesian::integral_c(t0, &y0);
        let mut worst = 0.0f64;
        let mut n = 0;
        let (end, _) = deploy_scalar(&law(t0), 1.3, ip, &tight, &mut |_, y| {
            worst = worst.max((Cartesian::integral_c(t0, y) - c0).abs() / c0.abs());
            n += 1;
        });
        assert!(n > 10 && end.final_fraction > 0.3, "a real deployment: {end:?}");
        assert!(worst < 1e-9, "relative drift of C: {worst:e}");
    }
}

#[test]
fn dimensional_and_nondimensional_missions_agree() {
    let dim = DimMission {
        body: Body::earth(),
        ..table_2_1_base()
    };
    let nd = dim.nondimensional();
    // The same nondimensional point reached from a very different dimensional mission.
    let mut other = DimMission {
        altitude_m: 400e3,
        length_m: 10_000.0,
        mass_kg: 3.0,
        ..dim.clone()
    };
    let w = other.orbital_rate();
    other.tension_n = nd.nd_tension * other.mass_kg * other.length_m * w * w;
    other.speed_m_s = nd.nd_speed * w * other.length_m;
    let o = SweepOptions::default();
    for ip in spread() {
        let a = deploy_scalar(&law(nd.nd_tension), nd.nd_speed, ip, &o, &mut |_, _| {}).0;
        let n2 = other.nondimensional();
        let b = deploy_scalar(&law(n2.nd_tension), n2.nd_speed, ip, &o, &mut |_, _| {}).0;
        assert!((a.final_fraction - b.final_fraction).abs() < 1e-9, "{ip:?}");
        assert_eq!(a.outcome, b.outcome);
    }
}

/// The nondimensionalisation (eq. 2.10) checked in SI units: two very different dimensional
/// missions with the same (T~0, L~'0), integrated in seconds and metres, end at the same L/Lf per
/// IP, and so does the nondimensional model.
#[test]
fn dimensional_integration_in_si_units_confirms_the_invariance() {
    use tetherdyn_models::short::dimensional::DimensionalCartesian;
    use tetherdyn_numerics::{solve, Direction, Event, Method, Options, Span};
    let a = DimMission {
        body: Body::earth(),
        ..table_2_1_base()
    };
    let nd = a.nondimensional();
    let mut b = DimMission {
        altitude_m: 2000e3,
        length_m: 20_000.0,
        mass_kg: 250.0,
        body: Body::mars(),
        ..a.clone()
    };
    let w = b.orbital_rate();
    b.tension_n = nd.nd_tension * b.mass_kg * b.length_m * w * w;
    b.speed_m_s = nd.nd_speed * w * b.length_m;
    let eps = 1e-6;
    let final_fraction = |m: &DimMission, ip: InitialPosition| {
        let sys = DimensionalCartesian::new(m);
        let lf = m.length_m;
        let stop = |_t: f64, y: &[f64; 6]| y[0] * y[3] + y[1] * y[4] + y[2] * y[5];
        let full = |_t: f64, y: &[f64; 6]| (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) / (lf * lf) - 1.0;
        let events = [
            Event {
                g: &stop,
                direction: Direction::Falling,
                terminal: true,
            },
            Event {
                g: &full,
                direction: Direction::Rising,
                terminal: true,
            },
        ];
        let opts = Options {
            rtol: 1e-11,
            atol: 1e-11 * lf,
            ..Options::default()
        };
        let y0 = DimensionalCartesian::initial_state(ip, eps * lf, m.speed_m_s);
        let t_end = 100.0 / m.orbital_rate();
        let sol = solve(
            Method::Dop853,
            &sys,
            &Span::new(0.0, y0, t_end),
            &opts,
            &events,
            &mut |_, _| {},
        );
        (
            (sol.y[0] * sol.y[0] + sol.y[1] * sol.y[1] + sol.y[2] * sol.y[2]).sqrt() / lf,
            sol.t * m.orbital_rate(),
        )
    };
    let tight = SweepOptions {
        rtol: 1e-11,
        atol: 1e-13,
        method: MethodName::Dop853,
        ..SweepOptions::default()
    };
    for ip in spread() {
        let (fa, ta) = final_fraction(&a, ip);
        let (fb, tb) = final_fraction(&b, ip);
        let n = deploy_scalar(&law(nd.nd_tension), nd.nd_speed, ip, &tight, &mut |_, _| {}).0;
        let n_frac = if n.outcome == Outcome::Full {
            1.0
        } else {
            n.final_fraction
        };
        assert!((fa - fb).abs() < 1e-7, "{ip:?}: {fa} vs {fb}");
        assert!(
            (fa - n_frac).abs() < 1e-7,
            "{ip:?}: SI {fa} vs nondimensional {n_frac}"
        );
        assert!(
            (ta - tb).abs() < 1e-6 * ta.max(1.0),
            "{ip:?}: Omega t {ta} vs {tb}"
        );
    }
    // And the two missions really are different.
    assert!((a.orbital_rate() / b.orbital_rate() - 1.0).abs() > 0.1 && b.length_m / a.length_m > 5.0);
}

#[test]
fn halving_eps_changes_final_lengths_by_less_than_1e_5() {
    let o = SweepOptions {
        rtol: 1e-11,
        atol: 1e-14,
        method: MethodName::Dop853,
        ..SweepOptions::default()
    };
    let half = SweepOptions {
        eps: o.eps / 2.0,
        ..o
    };
    for ip in spread() {
        let a = deploy_scalar(&law(1.64), 1.47, ip, &o, &mut |_, _| {}).0;
        let b = deploy_scalar(&law(1.64), 1.47, ip, &half, &mut |_, _| {}).0;
        assert!((a.final_fraction - b.final_fraction).abs() < 1e-5, "{ip:?}");
    }
}

/// The batched lanes (map/grid engine) agree with a tight scalar reference to 1e-6 per IP — the
/// accuracy the grid speed target is stated at.
#[test]
fn batched_sweep_matches_tight_reference_to_1e_6() {
    let grid = IpGrid {
        step_deg: 15.0,
        ..IpGrid::default()
    };
    let tight = SweepOptions {
        rtol: 1e-12,
        atol: 1e-14,
        method: MethodName::Dop853,
        ..SweepOptions::default()
    };
    for (t0, v0) in [
        (1.64, 1.47),
        (0.3, 0.5),
        (20.0, 8.0),
        (5.0, 1.0),
        (0.1, 22.0),
        (220.0, 0.2),
        (220.0, 22.0),
        (0.1, 0.2),
    ] {
        let fast = sweep(&law(t0), v0, &grid, &SweepOptions::default());
        for r in &fast.ips {
            let ip = InitialPosition::from_deg(r.theta0_deg, r.phi0_deg);
            let reference = deploy_scalar(&law(t0), v0, ip, &tight, &mut |_, _| {}).0;
            assert_eq!(r.end.outcome, reference.outcome, "T~0={t0} L~'0={v0} {ip:?}");
            assert_ne!(r.end.outcome, Outcome::DidNotFinish);
            assert!(
                (r.end.final_fraction - reference.final_fraction).abs() < 1e-6,
                "T~0={t0} L~'0={v0} {ip:?}: {} vs {}",
                r.end.final_fraction,
                reference.final_fraction
            );
        }
    }
}
