//! The flexible model's closed forms as validation cases (docs/flexible.md §8): the static
//! tension of a heavy hanging tether (test 3), the out-of-plane string modes (test 4) and the
//! rigid, massless limit against the dumbbell (test 11a). The tests in `crates/analysis/tests/`
//! and `crates/models/tests/` call these functions, so the cases and the tests are one
//! implementation.

use super::case::{check, curves_figure, figure, CaseInfo, Check, Def, Tolerance};
use super::rigid_limit::{budget, flex_end, flex_input, mission, reference, split, IPS, S_MAX};
use crate::flexible::run;
use rayon::prelude::*;
use tetherdyn_models::flexible::{ExitLaw, FlexParams, FlexTether};
use tetherdyn_models::short::Formulation;
use tetherdyn_numerics::dynamic::DynStepper;
use tetherdyn_numerics::{Method, Options};

const MU: f64 = 3.986_004_418e14;
const RE: f64 = 6_378_137.0;

pub(super) fn static_tension_def() -> Def {
    Def {
        info: CaseInfo {
            name: "flexible-static-tension",
            title: "Flexible tether: every segment's tension of a heavy hanging tether equals the continuous static profile",
            quick: true,
        },
        source: "closed form: the continuous static equations dT/ds = lambda (mu/r^2 - n^2 r), dr/ds = 1 + T/EA with \
                 both ends' balances, solved independently (RK4 in arc length, shooting on r_B and n^2; docs/flexible.md §8.2)",
        why: "half-segment lumping makes the node sums a midpoint rule of the continuous profile: its error at \
              40 segments is about 2e-5; 1e-4 relative over 1000 s of damped runs",
        command: "tetherdyn deploy --model flexible --mission examples/seds2-flexible.toml --start deployed --duration 1000s",
        run: static_tension_checks,
    }
}

pub(super) fn string_mode_def() -> Def {
    Def {
        info: CaseInfo {
            name: "flexible-string-modes",
            title: "Flexible tether: the first out-of-plane string mode against the beaded and the taut string",
            quick: true,
        },
        source: "closed forms: the beaded string w^2 = (4T/(m s)) sin^2(pi/2N) + n^2 and the taut string \
                 w^2 = (pi/L)^2 T/lambda + n^2, T the Hill tension at the middle (docs/flexible.md §8.3)",
        why: "1e-3 relative: the tension varies 0.1 % along the light tether (the beaded form uses the middle's) \
              and the 0.2 m amplitude is linear; differences shrink 4x per doubling of N (second order) to ±0.5",
        command: "cargo test -p tetherdyn-models --test flexible transverse",
        run: string_mode_checks,
    }
}

pub(super) fn rigid_limit_def() -> Def {
    Def {
        info: CaseInfo {
            name: "flexible-rigid-limit",
            title: "Flexible tether, rigid massless limit: the Table 2.1 base mission IP by IP against the dumbbell",
            quick: false,
        },
        source: "the dumbbell of docs/model.md §2 (short::sweep, a separate model and integrator); the budget of \
                 what the dumbbell neglects (docs/flexible.md §8.11)",
        why: "same outcome at every IP, final fractions within S_MAX = 2 times the summed relative size of \
              what the dumbbell neglects (exact gravity, the centre of mass's kick, tether mass and strain)",
        command: "cargo test --release -p tetherdyn-analysis --test flexible_limits",
        run: rigid_limit_checks,
    }
}

/// Test 3: a heavy tether (SEDS-class: 20 km, 6.6 kg, 25 kg end body, 40 segments, EA 5e4 N)
/// hanging below A: the worst relative difference of every segment's tension over 1000 s from the
/// continuous exact static profile at the segments' midpoints, and the top tension (whose
/// gravity-gradient value, about 2 N rather than the 9 N full weight, shows the orbit matters).
pub fn static_tension_checks() -> Vec<Check> {
    let (ma, mb, lam, lf, ea, n) = (1000.0, 25.0, 0.33e-3, 20_000.0, 5e4, 40);
    let mut input = crate::fixtures::flexible_on_vertical(ma, mb, lam, lf, ea, n);
    input.damping_ratio = 0.2;
    input.sample_interval_s = 50.0;
    input.snapshot_every = 4;
    input.rtol = 1e-10;
    input.atol = 1e-8;
    let s = lf / n as f64;
    let arcs: Vec<f64> = (0..n).map(|j| (j as f64 + 0.5) * s).collect();
    // A's own point mass: mass_a less the tether (the continuous tether starts at A's centre).
    let r_a = RE + 350e3;
    let (_, prof) = continuous_profile(
        &ContinuousTether {
            ma: ma - lam * lf,
            mb,
            lam,
            lf,
            ea,
        },
        r_a,
        &arcs,
    );
    let (worst, top, sim_profile) = match run(&input) {
        Ok(out) if out.snapshots.len() >= 5 && prof.len() == n => {
            let mut worst = 0.0f64;
            for snap in &out.snapshots {
                // Snapshot tensions run from A's link to B's; the profile from B's.
                for (j, t_cont) in prof.iter().enumerate() {
                    worst = worst.max((snap.tensions_n[n - 1 - j] / t_cont - 1.0).abs());
                }
            }
            let last = &out.snapshots[out.snapshots.len() - 1];
            let sim: Vec<(f64, f64)> = (0..n)
                .map(|j| (arcs[j] / 1e3, last.tensions_n[n - 1 - j]))
                .collect();
            (worst, last.tensions_n[0], sim)
        }
        _ => (f64::NAN, f64::NAN, Vec::new()),
    };
    figure(curves_figure(
        "flexible-static-tension_profile",
        "Heavy hanging tether (20 km, 0.33 kg/km, 25 kg): segment tensions against the continuous static profile",
        "arc length from B (km)",
        "tension (N)",
        vec![
            ("continuous static profile", arcs.iter().zip(&prof).map(|(a, t)| (a / 1e3, *t)).collect()),
            ("flexible model, 40 segments (last snapshot)", sim_profile),
        ],
    ));
    vec![
        check(
            "worst relative difference of the 40 segment tensions from the continuous profile",
            0.0,
            worst,
            Tolerance::Absolute(1e-4),
        ),
        check(
            "top tension (N), continuous profile's top segment",
            prof.last().copied().unwrap_or(f64::NAN),
            top,
            Tolerance::Relative(1e-4),
        ),
    ]
}

/// (simulated, beaded, taut string) rad/s and the middle's offset history (s, m).
type ModeRun = (f64, f64, f64, Vec<(f64, f64)>);

/// The segment counts of the string-mode case.
pub const STRING_MODE_SEGMENTS: [usize; 3] = [4, 8, 16];

/// Out-of-plane frequency of the first transverse mode of a light tether (2 km, 0.1 kg/km, EA 1e4
/// N) between a 1000 kg A and a 100 kg B hanging on the local vertical at 350 km, excited as the
/// discrete mode shape sin(pi j / N): (simulated, beaded string, taut string) in rad/s, and the
/// middle's offset history (s, m).
fn transverse_frequency(n: usize) -> ModeRun {
    let (ma, mb, lam, lf) = (1000.0, 100.0, 1e-4, 2000.0);
    let p = FlexParams {
        mu_m3_s2: MU,
        radius_m: RE,
        rotation_rate_rad_s: 7.292_115e-5,
        j2: None,
        drag: None,
        density_kg_m: lam,
        ea_n: 1e4,
        damping_ratio: 0.0,
        segments: n,
        full_length_m: lf,
        law: ExitLaw::Constant { tension_n: 0.02 },
        spool_mass_kg: 0.0,
    };
    let nan = (f64::NAN, f64::NAN, f64::NAN, Vec::new());
    let m = FlexTether::deployed(p, ma + lam * lf, mb);
    let r = RE + 350e3;
    let Some(eq) = m.equilibrium(r, true) else {
        return nan;
    };
    let w = eq.rate_rad_s;
    let eps = 0.2;
    let mut y = vec![r, 0.0, 0.0, 0.0, w * r, 0.0];
    for k in 1..m.bodies() {
        let off = eq.offsets_m[k];
        y.extend_from_slice(&[off, 0.0, 0.0, 0.0, w * off, 0.0]);
    }
    y.push(0.0);
    y.push(0.0);
    for j in 1..n {
        let b = m.chain_body(j);
        y[6 * b + 2] = eps * (std::f64::consts::PI * j as f64 / n as f64).sin();
    }
    // Closed forms: Hill tension at the middle, 3 n^2 [m_B (L - x_c) + lambda (3 L^2 / 8 - x_c L / 2)]
    // with x_c the centre of mass's depth below A; out-of-plane gravity adds n^2 to w^2.
    let mt = ma + mb + lam * lf;
    let xc = (mb * lf + lam * lf * lf / 2.0) / mt;
    let n2 = MU / (r - xc).powi(3);
    let t_mid = 3.0 * n2 * (mb * (lf - xc) + lam * (3.0 * lf * lf / 8.0 - xc * lf / 2.0));
    let s = lf / n as f64;
    let beaded =
        (4.0 * t_mid / (lam * s * s) * (std::f64::consts::PI / (2.0 * n as f64)).sin().powi(2) + n2).sqrt();
    let string = ((std::f64::consts::PI / lf).powi(2) * t_mid / lam + n2).sqrt();
    // About 20 periods, sampling the middle's out-of-plane offset from the A-B chord.
    let opts = Options {
        rtol: 1e-10,
        atol: 1e-9,
        ..Options::default()
    };
    let mut st = DynStepper::with_capacity(Method::Dop853, &opts, y.len());
    st.reset(&m, 0.0, &y, None);
    let period = 2.0 * std::f64::consts::PI / beaded;
    let dt = period / 50.0;
    let mid = m.chain_body(n / 2);
    let frac = (n / 2) as f64 / n as f64; // chord weight of B (chain position 0) at the middle
    let offset = |y: &[f64]| y[6 * mid + 2] - (1.0 - frac) * y[6 + 2];
    let (mut prev, mut t_prev) = (offset(st.y()), 0.0);
    let mut crossings = vec![];
    let mut history = vec![(0.0, prev)];
    for i in 1..=(20 * 50) {
        let t = i as f64 * dt;
        if st.advance_to(&m, t).is_err() {
            return nan;
        }
        let z = offset(st.y());
        history.push((t, z));
        if prev > 0.0 && z <= 0.0 {
            crossings.push(t_prev + dt * prev / (prev - z));
        }
        prev = z;
        t_prev = t;
    }
    let k = crossings.len();
    if k < 2 {
        return nan;
    }
    let sim = 2.0 * std::f64::consts::PI * (k - 1) as f64 / (crossings[k - 1] - crossings[0]);
    (sim, beaded, string, history)
}

/// Test 4: the simulated first out-of-plane string mode matches the beaded string at N = 4, 8,
/// 16 (1e-3), the N = 4 chain sits where the beaded form puts it against the taut string,
/// successive differences shrink by 4 per doubling of N, and the Richardson limit is the taut
/// string (1e-3).
pub fn string_mode_checks() -> Vec<Check> {
    let runs: Vec<(usize, ModeRun)> = STRING_MODE_SEGMENTS
        .par_iter()
        .map(|&n| (n, transverse_frequency(n)))
        .collect();
    let mut out = Vec::new();
    let mut curves = Vec::new();
    for (n, (sim, beaded, _, hist)) in &runs {
        out.push(check(
            format!("first out-of-plane mode (rad/s), N = {n}: beaded string"),
            *beaded,
            *sim,
            Tolerance::Relative(1e-3),
        ));
        curves.push((format!("N = {n}"), hist.clone()));
    }
    let sims: Vec<f64> = runs.iter().map(|r| r.1 .0).collect();
    let string = runs[2].1 .2;
    let (b4, s4) = (runs[0].1 .1, runs[0].1 .0);
    out.push(check(
        "N = 4 against the taut string: w/w_string - 1 (closed form: beaded/string - 1)",
        b4 / string - 1.0,
        s4 / string - 1.0,
        Tolerance::Absolute(1e-3),
    ));
    out.push(check(
        "ratio of successive differences (N 4 -> 8 -> 16; second order: 4)",
        4.0,
        (sims[1] - sims[0]) / (sims[2] - sims[1]),
        Tolerance::Absolute(0.5),
    ));
    out.push(check(
        "Richardson limit of N = 8, 16 (rad/s): taut string",
        string,
        sims[2] + (sims[2] - sims[1]) / 3.0,
        Tolerance::Relative(1e-3),
    ));
    figure(curves_figure(
        "flexible-string-modes_offset",
        "First out-of-plane string mode of a 2 km tether: the middle's offset from the A-B chord",
        "time (s)",
        "offset (m)",
        curves,
    ));
    out
}

/// Test 11a: IP by IP, N = 4, equal end masses (35 kg + 35 kg) and a heavy deployer (35 t +
/// 17.5 kg): the same outcome as the dumbbell in both formulations at all 12 IPs, every IP robust
/// in the dumbbell, final fractions within S_MAX times the budget, and both outcomes exercised.
pub fn rigid_limit_checks() -> Vec<Check> {
    let m = mission();
    let mbar = m.dim.mass_kg;
    let mut out = Vec::new();
    for (name, masses) in [
        ("35 kg + 35 kg", split(35.0, mbar)),
        ("35 t + 17.5 kg", split(35_000.0, mbar)),
    ] {
        let tol = S_MAX * budget(&m, masses);
        // (outcome disagreements, non-robust IPs, worst |diff|, full count) per IP, in IP order.
        let per_ip: Vec<(usize, usize, f64, usize)> = IPS
            .par_iter()
            .map(|&(theta, phi)| {
                let Some((full, frac)) = flex_end(&m, &flex_input(&m, masses, 4, theta, phi)) else {
                    return (2, 0, f64::NAN, 0);
                };
                let (mut differ, mut fragile, mut worst) = (0, 0, 0.0f64);
                for f in [Formulation::Cartesian, Formulation::Spherical] {
                    let (end, sens) = reference(&m, theta, phi, f);
                    if sens.is_none() {
                        fragile += 1;
                    }
                    if full != (end.outcome == crate::short::sweep::Outcome::Full) {
                        differ += 1;
                    }
                    worst = worst.max((frac - end.final_fraction).abs());
                }
                (differ, fragile, worst, full as usize)
            })
            .collect();
        let differ: usize = per_ip.iter().map(|x| x.0).sum();
        let fragile: usize = per_ip.iter().map(|x| x.1).sum();
        let full: usize = per_ip.iter().map(|x| x.3).sum();
        let worst = per_ip
            .iter()
            .map(|x| x.2)
            .fold(0.0, |a: f64, b| if b.is_nan() { f64::NAN } else { a.max(b) });
        out.push(check(
            format!("{name}: IP-formulation pairs whose outcome differs from the dumbbell's (of 24)"),
            0.0,
            differ as f64,
            Tolerance::Absolute(0.0),
        ));
        out.push(check(
            format!("{name}: IP-formulation pairs not robust in the dumbbell (of 24)"),
            0.0,
            fragile as f64,
            Tolerance::Absolute(0.0),
        ));
        // Both outcomes must be exercised for the comparison to mean anything.
        let worst = if (1..12).contains(&full) { worst } else { f64::NAN };
        out.push(
            check(
                format!("{name}: worst |final fraction - dumbbell's| over the 12 IPs"),
                0.0,
                worst,
                Tolerance::Absolute(tol),
            )
            .noted(format!(
                "{name}: {full} of 12 IPs deploy fully; tolerance S_MAX x budget = {tol:.2e}"
            )),
        );
    }
    out
}

/// The continuous tether of [`continuous_profile`]: end masses, line density, length, stiffness.
#[derive(Clone, Copy)]
pub(crate) struct ContinuousTether {
    /// A's own point mass (kg).
    pub ma: f64,
    /// B's point mass (kg).
    pub mb: f64,
    /// Line density lambda (kg/m).
    pub lam: f64,
    /// Tether length Lf (m).
    pub lf: f64,
    /// Axial stiffness EA (N).
    pub ea: f64,
}

/// Continuous static tether on the local vertical, from B (arc s = 0) up to A (s = Lf), with
/// exact gravity and centrifugal force at rate n: dT/ds = lambda (mu / r^2 - n^2 r),
/// dr/ds = 1 + T / EA, T(0) = m_B (mu / r_B^2 - n^2 r_B), r(Lf) = r_A, and A's own balance
/// T(Lf) = m_A (n^2 r_A - mu / r_A^2). Shooting on (r_B, n^2) with RK4 in s. Returns n^2 and a
/// closure-free table of T at the requested arc lengths.
pub(crate) fn continuous_profile(tether: &ContinuousTether, r_a: f64, at: &[f64]) -> (f64, Vec<f64>) {
    let ContinuousTether { ma, mb, lam, lf, ea } = *tether;
    let steps = 4000;
    let h = lf / steps as f64;
    let integrate = |r_b: f64, n2: f64, out: &mut Vec<f64>| -> (f64, f64) {
        let f = |r: f64, t: f64| (1.0 + t / ea, lam * (MU / (r * r) - n2 * r));
        let (mut r, mut t) = (r_b, mb * (MU / (r_b * r_b) - n2 * r_b));
        out.clear();
        let mut next = 0;
        for i in 0..steps {
            let s0 = i as f64 * h;
            while next < at.len() && at[next] < s0 + h && at[next] >= s0 {
                // RK4 sub-step to the requested arc.
                let hh = at[next] - s0;
                let (k1r, k1t) = f(r, t);
                let (k2r, k2t) = f(r + 0.5 * hh * k1r, t + 0.5 * hh * k1t);
                let (k3r, k3t) = f(r + 0.5 * hh * k2r, t + 0.5 * hh * k2t);
                let (_, k4t) = f(r + hh * k3r, t + hh * k3t);
                out.push(t + hh / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t));
                next += 1;
            }
            let (k1r, k1t) = f(r, t);
            let (k2r, k2t) = f(r + 0.5 * h * k1r, t + 0.5 * h * k1t);
            let (k3r, k3t) = f(r + 0.5 * h * k2r, t + 0.5 * h * k2t);
            let (k4r, k4t) = f(r + h * k3r, t + h * k3t);
            r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
            t += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
        }
        (r, t)
    };
    let mut out = vec![];
    // For a given n^2, r_B by fixed point on r(Lf) = r_A; then the residual of A's balance.
    let residual = |n2: f64, out: &mut Vec<f64>| -> (f64, f64) {
        let mut r_b = r_a - lf;
        for _ in 0..20 {
            let (r_top, _) = integrate(r_b, n2, out);
            r_b -= r_top - r_a;
        }
        let (_, t_top) = integrate(r_b, n2, out);
        (t_top - ma * (n2 * r_a - MU / (r_a * r_a)), r_b)
    };
    let mut n2a = MU / r_a.powi(3);
    let mut n2b = n2a * (1.0 + 1e-3);
    let (mut fa, _) = residual(n2a, &mut out);
    for _ in 0..60 {
        let (fb, _) = residual(n2b, &mut out);
        if fb == fa {
            break;
        }
        let n2c = n2b - fb * (n2b - n2a) / (fb - fa);
        n2a = n2b;
        fa = fb;
        n2b = n2c;
        if (n2b - n2a).abs() < 1e-16 * n2b {
            break;
        }
    }
    residual(n2b, &mut out);
    (n2b, out)
}
