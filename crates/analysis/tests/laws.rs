//! Validation of the realistic deployment laws (issue 8): exponential deployment (Modi and Misra
//! 1979), fixed-length libration frequencies, the required tension of a constant-rate deployment,
//! quadratic friction with k = 0 against constant friction (bit for bit, scalar and lanes paths),
//! and the feedback law's events.

use std::f64::consts::PI;
use tetherdyn_analysis::short::control::{
    run_feedback, run_prescribed, ControlEnd, FeedbackSettings, PrescribedEnd, Sample,
};
use tetherdyn_analysis::short::sweep::{deploy_scalar, sweep, IpGrid, Outcome, SweepOptions};
use tetherdyn_models::short::prescribed::{LengthProfile, Prescribed};
use tetherdyn_models::short::{Formulation, InitialPosition, TensionLaw};
use tetherdyn_numerics::{solve, Direction, Event, Method, OdeSystem, Options, Span};

fn tight() -> SweepOptions {
    SweepOptions {
        rtol: 1e-11,
        atol: 1e-13,
        ..SweepOptions::default()
    }
}

fn exponential_end(c: f64, t_max: f64) -> (Sample, Vec<Sample>) {
    let profile = LengthProfile::Exponential { l0: 1e-3, c };
    let opts = SweepOptions { t_max, ..tight() };
    let mut samples = Vec::new();
    let run = run_prescribed(&profile, 0.0, 0.0, &opts, false, &mut |s| samples.push(*s));
    assert_eq!(run.end, PrescribedEnd::EndTime, "c = {c}");
    (run.at_end, samples)
}

#[test]
fn exponential_deployment_settles_at_modi_misra_angle() {
    // sin(2 theta) = -4c/3; published angles (Modi and Misra 1979) to 0.01 deg.
    for (c, published_deg) in [(0.1, -3.83), (0.3, -11.79), (0.5, -20.90), (0.7, -34.48)] {
        let expected = 0.5 * (-4.0 * c / 3.0f64).asin();
        assert!(
            (expected.to_degrees() - published_deg).abs() < 0.006,
            "formula vs published at c = {c}"
        );
        // The in-plane transient decays like exp(-c t~): 30/c leaves exp(-30).
        let (end, _) = exponential_end(c, 30.0 / c);
        assert!(
            (end.theta - expected).abs() < 1e-7,
            "c = {c}: theta = {} deg, expected {} deg",
            end.theta.to_degrees(),
            expected.to_degrees()
        );
        assert!(
            end.theta_rate.abs() < 1e-7,
            "c = {c}: theta' = {}",
            end.theta_rate
        );
        assert!(end.phi.abs() < 1e-12);
    }
}

#[test]
fn exponential_deployment_beyond_three_quarters_tumbles() {
    // No equilibrium for c > 3/4: theta' tends to -1 (the tether stops rotating with the orbit)
    // and the in-plane angle runs through whole turns instead of settling.
    for c in [0.8, 1.0, 1.5] {
        let (end, samples) = exponential_end(c, 60.0);
        assert!(
            end.theta < -6.0 * PI,
            "c = {c}: theta(60) = {} rad should have passed three whole turns",
            end.theta
        );
        let late: Vec<f64> = samples
            .iter()
            .filter(|s| s.t > 40.0)
            .map(|s| s.theta_rate)
            .collect();
        let mean = late.iter().sum::<f64>() / late.len() as f64;
        assert!(mean < -0.5, "c = {c}: mean theta' = {mean}");
    }
    // Just below the limit it still settles (a bounded angle).
    let (end, _) = exponential_end(0.74, 60.0);
    assert!(end.theta.abs() < PI / 2.0, "c = 0.74: theta = {}", end.theta);
}

/// Zero crossings of state component `k` of the fixed-length model, started at rest with
/// (theta0, phi0); returns the mean period from the first to the last crossing.
fn libration_period(theta0: f64, phi0: f64, k: usize) -> f64 {
    let profile = LengthProfile::ConstantRate { l0: 1.0, rate: 0.0 };
    let sys = Prescribed {
        profile: &profile,
        segment: None,
    };
    let g = move |_t: f64, y: &[f64; 4]| y[k];
    let events = [Event {
        g: &g,
        direction: Direction::Either,
        terminal: false,
    }];
    let opts = Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    };
    let y0 = Prescribed::initial_state(theta0, phi0);
    let sol = solve(
        Method::Dop853,
        &sys,
        &Span::new(0.0, y0, 60.0),
        &opts,
        &events,
        &mut |_, _| {},
    );
    let times: Vec<f64> = sol.events.iter().map(|e| e.1).collect();
    assert!(times.len() >= 20, "{} crossings", times.len());
    // Successive zero crossings are half a period apart.
    2.0 * (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64
}

#[test]
fn fixed_length_libration_frequencies() {
    // Small amplitude (1e-3 rad): the nonlinear frequency shift is ~ (2A)^2/16 = 2.5e-7.
    let in_plane = libration_period(1e-3, 0.0, 0);
    let expected = 2.0 * PI / 3f64.sqrt();
    assert!(
        (in_plane / expected - 1.0).abs() < 1e-5,
        "in-plane period {in_plane}, expected 2 pi / sqrt(3) = {expected}"
    );
    let out_of_plane = libration_period(0.0, 1e-3, 1);
    assert!(
        (out_of_plane / PI - 1.0).abs() < 1e-5,
        "out-of-plane period {out_of_plane}, expected 2 pi / 2 = {PI}"
    );
}

/// The prescribed model and the free Cartesian model (x, y, z and rates, written out here
/// independently of the crate) integrated together; the Cartesian model is driven by the tension
/// the prescribed model requires. If that tension is right, the Cartesian length follows the law.
struct Coupled<'a> {
    pre: Prescribed<'a>,
}

impl OdeSystem<10> for Coupled<'_> {
    fn rhs(&self, t: f64, y: &[f64; 10], d: &mut [f64; 10]) {
        let mut a = [0.0; 4];
        let mut da = [0.0; 4];
        a.copy_from_slice(&y[..4]);
        self.pre.rhs(t, &a, &mut da);
        d[..4].copy_from_slice(&da);
        let tension = self.pre.required_tension(t, &a);
        let (x, yy, z, vx, vy, vz) = (y[4], y[5], y[6], y[7], y[8], y[9]);
        let rho = (x * x + yy * yy + z * z).sqrt();
        let k = tension / rho;
        d[4] = vx;
        d[5] = vy;
        d[6] = vz;
        d[7] = 2.0 * vy + 3.0 * x - k * x;
        d[8] = -2.0 * vx - k * yy;
        d[9] = -z - k * z;
    }
}

#[test]
fn constant_rate_tension_matches_the_radial_equation() {
    let (l0, rate, th0, ph0) = (0.05, 0.5, 0.3, 0.2);
    let profile = LengthProfile::ConstantRate { l0, rate };
    let mut samples = Vec::new();
    let run = run_prescribed(&profile, th0, ph0, &tight(), true, &mut |s| samples.push(*s));
    assert_eq!(run.end, PrescribedEnd::Full);
    assert!(
        (run.at_end.t - (1.0 - l0) / rate).abs() < 1e-10,
        "full at {}",
        run.at_end.t
    );
    assert!(samples.len() > 20);
    // (a) The closed form of eq. 2.7 with L'' = 0, L = l0 + v t, along the trajectory.
    for s in &samples {
        let l = l0 + rate * s.t;
        assert!((s.length - l).abs() < 1e-14);
        let (c2t, c2p) = (s.theta.cos().powi(2), s.phi.cos().powi(2));
        let closed = l * ((s.theta_rate + 1.0).powi(2) * c2p + s.phi_rate.powi(2) + 3.0 * c2t * c2p - 1.0);
        assert!(
            (s.tension - closed).abs() < 1e-12 * closed.abs().max(1.0),
            "t = {}: {} vs {closed}",
            s.t,
            s.tension
        );
    }
    assert!(run.tension_min > 0.0, "this deployment stays taut");
    assert!(run.first_slack().is_none());
    // (b) Driving the free Cartesian model with that tension reproduces the prescribed length.
    let sys = Coupled {
        pre: Prescribed {
            profile: &profile,
            segment: None,
        },
    };
    let e = InitialPosition {
        theta0_rad: th0,
        phi0_rad: ph0,
    }
    .unit_vector();
    let y0 = [
        th0,
        ph0,
        0.0,
        0.0,
        l0 * e[0],
        l0 * e[1],
        l0 * e[2],
        rate * e[0],
        rate * e[1],
        rate * e[2],
    ];
    let opts = Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    };
    let mut worst: f64 = 0.0;
    let mut worst_theta: f64 = 0.0;
    solve(
        Method::Dop853,
        &sys,
        &Span::new(0.0, y0, 1.8),
        &opts,
        &[],
        &mut |t, y| {
            let rho = (y[4] * y[4] + y[5] * y[5] + y[6] * y[6]).sqrt();
            worst = worst.max((rho - (l0 + rate * t)).abs());
            worst_theta = worst_theta.max((y[5].atan2(y[4]) - y[0]).abs());
        },
    );
    assert!(worst < 1e-7, "Cartesian length departs from the law by {worst}");
    assert!(worst_theta < 1e-7, "Cartesian theta departs by {worst_theta}");
}

#[test]
fn negative_required_tension_is_reported_as_slack_not_clipped() {
    // Exponential at c = 2: L'' = 4 L exceeds what gravity gradient supplies (T~ = L (3 - 1 + ...) - 4 L < 0).
    let profile = LengthProfile::Exponential { l0: 0.01, c: 2.0 };
    let run = run_prescribed(&profile, 0.0, 0.0, &tight(), true, &mut |_| {});
    assert_eq!(run.first_slack(), Some(0.0));
    assert!(run.tension_min < 0.0, "reported unclipped: {}", run.tension_min);
    // A table whose speed rises at a knot needs an impulsive push there.
    let table = LengthProfile::Table {
        t: vec![0.0, 0.5, 1.0],
        l: vec![0.1, 0.12, 0.3],
    };
    let run = run_prescribed(&table, 0.0, 0.0, &tight(), true, &mut |_| {});
    assert_eq!(run.end, PrescribedEnd::EndTime);
    assert!((run.at_end.t - 1.0).abs() < 1e-15 && (run.at_end.length - 0.3).abs() < 1e-14);
    assert!(
        run.events.iter().any(|e| e.name == "slack" && e.t == 0.5),
        "{:?}",
        run.events
    );
    // A slowing table (speed drops at the knot) stays taut at low speeds.
    let table = LengthProfile::Table {
        t: vec![0.0, 0.5, 1.0],
        l: vec![0.1, 0.2, 0.22],
    };
    let run = run_prescribed(&table, 0.0, 0.0, &tight(), true, &mut |_| {});
    assert!(run.first_slack().is_none(), "{:?}", run.events);
}

#[test]
fn quadratic_with_zero_k_equals_constant_bit_for_bit() {
    let grid = IpGrid {
        step_deg: 15.0,
        ..IpGrid::default()
    };
    // The default mission (Table 2.1 row 5: PFD 18.41 %).
    let t0 = 1.64;
    let v0 = 1.467;
    let constant = TensionLaw::Constant { nd_tension: t0 };
    let zero_k = TensionLaw::Quadratic {
        nd_tension: t0,
        nd_k: 0.0,
    };
    // Lanes path (Cartesian) and scalar path (spherical falls back to deploy_scalar).
    for formulation in [Formulation::Cartesian, Formulation::Spherical] {
        let opts = SweepOptions {
            formulation,
            ..SweepOptions::default()
        };
        let a = sweep(&constant, v0, &grid, &opts);
        let b = sweep(&zero_k, v0, &grid, &opts);
        assert!(a == b, "{formulation:?}: sweeps differ");
        assert!(a.summary.pfd > 0.0 && a.summary.pfd < 100.0, "a mixed mission");
        // The law is really used: a positive k changes the result.
        let c = sweep(
            &TensionLaw::Quadratic {
                nd_tension: t0,
                nd_k: 0.5,
            },
            v0,
            &grid,
            &opts,
        );
        assert!(c.summary.ad < a.summary.ad, "{formulation:?}");
    }
    // Scalar path directly, trajectory point by point.
    let ip = InitialPosition::from_deg(-30.0, 20.0);
    let opts = SweepOptions::default();
    let mut ya = Vec::new();
    let mut yb = Vec::new();
    let ea = deploy_scalar(&constant, v0, ip, &opts, &mut |t, y| ya.push((t, *y))).0;
    let eb = deploy_scalar(&zero_k, v0, ip, &opts, &mut |t, y| yb.push((t, *y))).0;
    assert!(ea == eb && ya == yb);
}

#[test]
fn quadratic_lanes_agree_with_the_scalar_path() {
    let grid = IpGrid {
        step_deg: 30.0,
        ..IpGrid::default()
    };
    let law = TensionLaw::Quadratic {
        nd_tension: 2.0,
        nd_k: 0.8,
    };
    let opts = SweepOptions {
        symmetry: false,
        ..SweepOptions::default()
    };
    let lanes = sweep(&law, 1.5, &grid, &opts);
    for ip in &lanes.ips {
        let (e, _) = deploy_scalar(
            &law,
            1.5,
            InitialPosition::from_deg(ip.theta0_deg, ip.phi0_deg),
            &opts,
            &mut |_, _| {},
        );
        assert_eq!(e.outcome, ip.end.outcome);
        assert!((e.final_fraction - ip.end.final_fraction).abs() < 1e-6);
    }
}

fn seds_like() -> TensionLaw {
    TensionLaw::Feedback {
        a: 1.0,
        b: 3.0,
        c: 3.0,
        nd_commanded_length: 1.0,
        nd_min: 0.01,
        nd_max: 6.0,
    }
}

#[test]
fn feedback_reaches_the_commanded_length_in_both_formulations() {
    let settings = FeedbackSettings::default();
    let ip = InitialPosition::from_deg(0.0, 5.0);
    let mut ends = Vec::new();
    for formulation in [Formulation::Cartesian, Formulation::Spherical] {
        let opts = SweepOptions {
            formulation,
            ..tight()
        };
        let mut n = 0;
        let run = run_feedback(&seds_like(), 0.07, ip, &opts, &settings, &mut |_| n += 1);
        assert_eq!(
            run.end,
            ControlEnd::LengthReached,
            "{formulation:?}: {:?}",
            run.events
        );
        let e = run.at_end;
        assert!((e.length - 1.0).abs() <= 0.01 + 1e-9 && e.length_rate.abs() <= 1e-3 + 1e-9);
        assert!(run.events.iter().any(|e| e.name == "saturated_min"));
        let lib = run.libration.expect("settle window");
        assert!(lib.theta_max_abs_rad < PI / 2.0);
        assert!(n > 10);
        ends.push(run.t_end);
    }
    assert!((ends[0] - ends[1]).abs() < 1e-5, "{ends:?}");
    // Through the sweep's scalar path, length_reached counts as full.
    let (end, _) = deploy_scalar(&seds_like(), 0.07, ip, &tight(), &mut |_, _| {});
    assert_eq!(end.outcome, Outcome::Full);
}

#[test]
fn feedback_without_reach_ends_at_the_time_limit() {
    // Gains that cannot hold the length (c = 0: no gravity-gradient compensation, a = 0) never
    // settle: the run must end at the time limit, reported as such.
    let law = TensionLaw::Feedback {
        a: 0.0,
        b: 0.0,
        c: 0.0,
        nd_commanded_length: 0.5,
        nd_min: 0.0,
        nd_max: 0.0,
    };
    let opts = SweepOptions {
        t_max: 3.0,
        ..SweepOptions::default()
    };
    let run = run_feedback(
        &law,
        0.01,
        InitialPosition::from_deg(0.0, 0.0),
        &opts,
        &FeedbackSettings::default(),
        &mut |_| {},
    );
    assert_eq!(run.end, ControlEnd::DidNotFinish, "{:?}", run.events);
    assert!((run.t_end - 3.0).abs() < 1e-12, "{}", run.t_end);
    assert!(run.events.iter().all(|e| e.name != "length_reached"));
    // With the tension saturated at zero the end bodies move freely: Clohessy-Wiltshire (Hill)
    // motion from x0 = eps, x0' = 0.01 along the local vertical, y0 = y0' = 0 (Omega = 1):
    // x = (4 - 3 cos t) x0 + x0' sin t, y = 6 (sin t - t) x0 - 2 (1 - cos t) x0'.
    let (x0, v0, t) = (opts.eps, 0.01, 3.0_f64);
    let x = (4.0 - 3.0 * t.cos()) * x0 + v0 * t.sin();
    let y = 6.0 * (t.sin() - t) * x0 - 2.0 * (1.0 - t.cos()) * v0;
    let (vx, vy) = (
        3.0 * t.sin() * x0 + v0 * t.cos(),
        6.0 * (t.cos() - 1.0) * x0 - 2.0 * t.sin() * v0,
    );
    let l = x.hypot(y);
    let e = run.at_end;
    assert!((e.length / l - 1.0).abs() < 1e-6, "L {} vs Hill {l}", e.length);
    let rate = (x * vx + y * vy) / l;
    assert!(
        (e.length_rate - rate).abs() < 1e-6 * v0,
        "L' {} vs Hill {rate}",
        e.length_rate
    );
}

/// The SEDS-2 reference law of docs/laws.md in nondimensional form (Omega at 350 km, Lf = 20 km).
fn seds2_reference() -> TensionLaw {
    let w = 1.1436e-3;
    TensionLaw::Reference {
        a: 100.0,
        b: 20.0,
        shape: 4.0,
        nd_final_length: 0.985,
        nd_duration: w * 108.0 * 60.0,
        nd_start_speed: 2.5 / (w * 20_000.0),
        nd_min: 0.01 / (24.324 * 20_000.0 * w * w),
        nd_max: 4.0 / (24.324 * 20_000.0 * w * w),
    }
}

#[test]
fn reference_law_runs_alike_in_both_formulations_and_counts_as_full_in_sweeps() {
    // Both formulations evaluate the law at the integrator's time: a formulation that dropped the
    // time would follow the reference at t = 0 and never deploy.
    let settings = FeedbackSettings {
        speed_tol: 0.02 / (1.1436e-3 * 20_000.0),
        ..FeedbackSettings::default()
    };
    let law = seds2_reference();
    let v0 = 2.5 / (1.1436e-3 * 20_000.0);
    let ip = InitialPosition::from_deg(0.0, 0.0);
    let mut ends = Vec::new();
    for formulation in [Formulation::Cartesian, Formulation::Spherical] {
        let opts = SweepOptions {
            formulation,
            eps: 1e-3,
            ..tight()
        };
        let run = run_feedback(&law, v0, ip, &opts, &settings, &mut |_| {});
        assert_eq!(
            run.end,
            ControlEnd::LengthReached,
            "{formulation:?}: {:?}",
            run.events
        );
        ends.push((run.t_end, run.at_end.length));
    }
    assert!(
        (ends[0].0 - ends[1].0).abs() < 1e-4 && (ends[0].1 - ends[1].1).abs() < 1e-6,
        "{ends:?}"
    );
    // Near the reference's end (t~f = 7.41): within 10 % of its duration.
    let tf = 1.1436e-3 * 108.0 * 60.0;
    assert!((ends[0].0 / tf - 1.0).abs() < 0.1, "{ends:?}");
    let (end, _) = deploy_scalar(
        &law,
        v0,
        ip,
        &SweepOptions { eps: 1e-3, ..tight() },
        &mut |_, _| {},
    );
    assert_eq!(end.outcome, Outcome::Full);
}
