//! Validation cases: every published number, closed form and conservation law tetherdyn checks
//! itself against, each with its source, its expected value, the tolerance and why that
//! tolerance. [`run`] computes them; `tetherdyn validate` prints and writes the report
//! (docs/validation.md).
//!
//! A case's expected value never comes from the code under test: it is a published number
//! (the dissertation's tables and examples), a closed form derived independently, or an exact
//! identity. A case the sources cannot support (a misprint, a missing parameter) says so in its
//! note instead of being tuned to pass: such a check is marked [`Check::unsupported`] with the
//! reason and the gap, and does not count as a failure.
//!
//! A case may also record figures ([`Figure`]: labelled curves, plain data) with [`figure`];
//! `tetherdyn validate` draws them into its output folder.

pub(crate) mod case;
mod constants;
mod flexible_forms;
mod long;
mod mars;
pub mod rigid_limit;

pub use flexible_forms::{
    rigid_limit_checks, static_tension_checks, string_mode_checks, STRING_MODE_SEGMENTS,
};
pub use long::{long_angular_momentum_checks, long_two_body_checks};

use case::{check, curves_figure, Def, FIGURES};
pub use case::{figure, CaseInfo, Check, Figure, Tolerance};

use crate::fixtures::{section_2_4_2_design, tag_like};
use crate::short::control::run_prescribed;
use crate::short::design::{evaluate, Deployer, DesignOptions, Target};
use crate::short::study::{table_2_1_missions, TABLE_2_1};
use crate::short::sweep::{sweep, IpGrid, SweepOptions};
use serde::Serialize;
use tetherdyn_models::body::Body;
use tetherdyn_models::material::Material;
use tetherdyn_models::short::prescribed::LengthProfile;
use tetherdyn_models::short::TensionLaw;

/// A validation case: a named group of checks sharing a source and a reason for its tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    /// The case's name (`--case NAME`).
    pub name: &'static str,
    /// One line: what is checked.
    pub title: &'static str,
    /// Where the expected values come from (dissertation table or equation, closed form and its
    /// derivation, publication).
    pub source: &'static str,
    /// Why the tolerance is what it is.
    pub why: &'static str,
    /// The command that shows the same numbers.
    pub command: &'static str,
    /// The checks.
    pub checks: Vec<Check>,
    /// Whether every check passed (or is marked unsupported).
    pub pass: bool,
    /// The figures the case recorded.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub figures: Vec<Figure>,
}

fn defs() -> Vec<Def> {
    let mut cases = vec![
        Def {
            info: CaseInfo {
                name: "table-2-1",
                title: "Table 2.1: AD and PFD of the nine missions (h = 1200 km, Lf = 2.85 km, 1369 IPs)",
                quick: true,
            },
            source: "Mantri 2007, Table 2.1 (§2.3.3)",
            why: "PFD within 0.15 pp (two of 1369 IPs, 0.073 pp each); AD within 0.3 pp: the located L' = 0 \
                  event gives AD 0.08-0.13 pp above every published row, consistent with the dissertation \
                  recording each stopped length slightly before the event (README, Validation: Table 2.1)",
            command: "tetherdyn study --table-2-1",
            run: table_2_1,
        },
        Def {
            info: CaseInfo {
                name: "section-2-4-1",
                title: "§2.4.1: the TAG-like mission sits at (L~'0, T~0) = (1.01, 5.02) with AD < 25 % and PFD 0",
                quick: true,
            },
            source: "Mantri 2007, §2.4.1 (the point printed to two decimals; AD below 25 %, PFD 0)",
            why: "the point within half a unit of its last printed digit (0.005) plus the rounding of the \
                  SI inputs chosen to realise it (T0 to 0.1 mN: 0.005 in T~0); AD's bound and PFD = 0 exactly",
            command: "tetherdyn design --mission examples/tag-like-2-4-1.toml",
            run: section_2_4_1,
        },
        Def {
            info: CaseInfo {
                name: "section-2-4-2",
                title: "§2.4.2: the identified design (T0 67.3 mN, mbar 17.5 kg, L'0 5.75 m/s) deploys fully",
                quick: true,
            },
            source: "Mantri 2007, §2.4.2 (the design's point (L~'0, T~0) = (2.0, 1.4), PFD 100 %)",
            why: "the point within half a unit of its last printed digit (0.05 printed as 2.0 and 1.4); PFD exactly 100",
            command: "tetherdyn identify --mission examples/identify-2-4-2.toml",
            run: section_2_4_2,
        },
        Def {
            info: CaseInfo {
                name: "libration",
                title: "Libration of a fixed-length tether: in-plane sqrt(3) n, out-of-plane 2 n",
                quick: true,
            },
            source: "closed form: the linearised Hill equations of the dumbbell at fixed length \
                     (docs/model.md §2; Beletsky & Levin 1993, ch. 2)",
            why: "a 0.1 deg amplitude: the amplitude-dependent frequency shift is of order amplitude^2 \
                  (3e-6); 1e-5 relative leaves room for the integrator (rtol 1e-10) and the period fit",
            command: "tetherdyn deploy --law prescribed --rate 0 --start-length 2.85km --theta 0.1",
            run: libration,
        },
        Def {
            info: CaseInfo {
                name: "exponential-angle",
                title: "Exponential deployment L' = c Omega L holds the in-plane angle sin 2 theta = -4c/3",
                quick: true,
            },
            source: "closed form: the in-plane equation with L~''/L~ = c^2 and L~'/L~ = c has the \
                     equilibrium sin 2 theta = -4c/3 (Modi & Misra 1979; docs/laws.md)",
            why: "started on the equilibrium, the angle must stay there to the integrator's accuracy \
                  (rtol 1e-10): 1e-6 rad over 10 time units",
            command: "tetherdyn deploy --law prescribed --exp-c 0.3 --theta=-11.79",
            run: exponential_angle,
        },
        Def {
            info: CaseInfo {
                name: "table-3-1",
                title: "Table 3.1: Earth-elevator taper ratios at safety factor 1 and 2",
                quick: true,
            },
            source: "Mantri 2007, Table 3.1 (after its ref. 69), eq. 3.1; material data cited in docs/elevator.md",
            why: "the table prints one or two digits and its material data are not given: 10 % at sf = 1; \
                  at sf = 2 the exponent doubles (TR(2) = TR(1)^2 exactly, checked to 1e-12), so 25 %. \
                  The published pairs are not exact squares (2e6^2 = 4e12 vs 4.5e12)",
            command: "tetherdyn elevator --compare",
            run: table_3_1,
        },
        Def {
            info: CaseInfo {
                name: "table-3-1-implied",
                title: "Table 3.1 read again: the specific strength each row implies reproduces the row",
                quick: true,
            },
            source: "Mantri 2007, Table 3.1 and eq. 3.1 (TR = exp(0.776 R / Lc), Lc = sigma / (rho g), \
                     R = 6378 km, g = 9.8 m/s^2; the safety factor divides sigma, so ln TR doubles; 0.776 is \
                     the exact bracket with the stated G·Me = 3.99117e14, docs/elevator.md)",
            why: "exact to the printed digits: each printed taper ratio allows the interval of sigma/rho \
                  that rounds to it (by the source's eq. 3.1); a row is self-consistent when its two \
                  intervals overlap (else the check is not computed), and tetherdyn's taper ratio \
                  (elevator::taper_ratio, the dissertation's Earth) of a sigma/rho from the overlap must \
                  print both ratios exactly as the table does",
            command: "tetherdyn validate --case table-3-1-implied",
            run: table_3_1_implied,
        },
        mars::def(),
        constants::def(),
        Def {
            info: CaseInfo {
                name: "integral-c",
                title: "Short tether: the integral C = |r'|^2/2 - 3x^2/2 + z^2/2 + T~0 L~ is conserved while paying out",
                quick: true,
            },
            source: "exact first integral of the Cartesian equations with constant tension (docs/model.md §2)",
            why: "a conserved quantity: DOP853 at rtol 1e-12 keeps it to about 1e-11; 1e-9 relative",
            command: "tetherdyn deploy --nd-tension 1.2 --nd-speed 1.3 --theta=-30",
            run: integral_c,
        },
        long::angular_momentum_def(),
        long::two_body_def(),
        Def {
            info: CaseInfo {
                name: "flexible-bounce",
                title: "Flexible tether: the bounce frequency of two bodies on an elastic line on the local vertical",
                quick: true,
            },
            source: "closed form: Hill's equations with the spring, w^4 - (K + 4n^2) w^2 + 3n^2 (K - 3n^2) = 0 \
                     (docs/flexible.md, tests)",
            why: "a 0.2 % stretch (linear regime); 1e-3 relative, while the n^2 terms move w by 0.5 % \
                  (so a wrong coupling fails)",
            command: "tetherdyn deploy --model flexible --mission examples/seds2-flexible.toml --start deployed --stretch 0.002 --duration 1h",
            run: flexible_bounce,
        },
        flexible_forms::static_tension_def(),
        flexible_forms::string_mode_def(),
        flexible_forms::rigid_limit_def(),
        Def {
            info: CaseInfo {
                name: "flexible-conservation",
                title: "Flexible tether: energy and angular momentum over 10 orbits (no damping, drag, J2 or deployment)",
                quick: false,
            },
            source: "exact conservation laws of the undamped lumped-mass model in point-mass gravity",
            why: "the issue's criterion, drift below 1e-9 relative (DOP853 at rtol 1e-12 reaches about 1e-13)",
            command: "tetherdyn deploy --model flexible --mission examples/seds2-flexible.toml --start deployed --damping-ratio 0 --duration 16h",
            run: flexible_conservation,
        },
    ];
    // The flown missions keep their physics in crate::flights.
    cases.extend(crate::flights::cases());
    cases
}

fn table_2_1() -> Vec<Check> {
    let missions = table_2_1_missions(&Body::earth_mantri2007());
    let mut out = Vec::new();
    for (row, m) in TABLE_2_1.iter().zip(&missions) {
        let nd = m.nondimensional();
        let law = TensionLaw::Constant {
            nd_tension: nd.nd_tension,
        };
        let s = sweep(&law, nd.nd_speed, &IpGrid::default(), &SweepOptions::default()).summary;
        let what = format!(
            "T0 = {} mN, mbar = {} kg, L'0 = {} m/s",
            row.tension_mn, row.mass_kg, row.speed_ms
        );
        out.push(check(
            format!("AD (%), {what}"),
            row.ad,
            s.ad,
            Tolerance::Absolute(0.3),
        ));
        out.push(check(
            format!("PFD (%), {what}"),
            row.pfd,
            s.pfd,
            Tolerance::Absolute(0.15),
        ));
    }
    out
}

fn section_2_4_1() -> Vec<Check> {
    let m = tag_like();
    let nd = m.nondimensional();
    let e = evaluate(
        &m,
        &Deployer::Constant,
        &Target::default(),
        &DesignOptions::default(),
    );
    vec![
        check("L~'0", 1.01, nd.nd_speed, Tolerance::Absolute(0.005)),
        check("T~0", 5.02, nd.nd_tension, Tolerance::Absolute(0.01)),
        // AD below 25 %: expected 0 with an absolute tolerance of 25 on min(AD, 25) - 0 is
        // awkward; compare the shortfall instead: max(AD - 25, 0) must be 0.
        check(
            "AD above 25 % (pp; published: below 25 %)",
            0.0,
            (e.ad - 25.0).max(0.0),
            Tolerance::Absolute(0.0),
        ),
        check("PFD (%)", 0.0, e.pfd, Tolerance::Absolute(0.0)),
    ]
}

fn section_2_4_2() -> Vec<Check> {
    let m = section_2_4_2_design();
    let nd = m.nondimensional();
    let e = evaluate(
        &m,
        &Deployer::Constant,
        &Target::default(),
        &DesignOptions::default(),
    );
    vec![
        check("L~'0", 2.0, nd.nd_speed, Tolerance::Absolute(0.05)),
        check("T~0", 1.4, nd.nd_tension, Tolerance::Absolute(0.05)),
        check("PFD (%)", 100.0, e.pfd, Tolerance::Absolute(0.0)),
    ]
}

/// Mean period of the upward zero crossings of `f` over the samples (linear interpolation).
fn period(samples: &[(f64, f64)]) -> f64 {
    let mut ups = Vec::new();
    for w in samples.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        if a < 0.0 && b >= 0.0 {
            ups.push(t0 + (t1 - t0) * (-a) / (b - a));
        }
    }
    if ups.len() < 2 {
        return f64::NAN;
    }
    (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
}

fn fixed_length_run(theta0: f64, phi0: f64, t_max: f64) -> Vec<(f64, f64, f64)> {
    let opts = SweepOptions {
        rtol: 1e-10,
        atol: 1e-12,
        t_max,
        ..SweepOptions::default()
    };
    let profile = LengthProfile::ConstantRate { l0: 1.0, rate: 0.0 };
    let mut s = Vec::new();
    run_prescribed(&profile, theta0, phi0, &opts, false, &mut |x| {
        s.push((x.t, x.theta, x.phi))
    });
    s
}

fn libration() -> Vec<Check> {
    let amp = 0.1f64.to_radians();
    // Time in units of 1/n (t~ = n t): frequencies sqrt(3) and 2, periods 2 pi / sqrt(3) and pi.
    let inplane = fixed_length_run(amp, 0.0, 40.0);
    let t_in = period(&inplane.iter().map(|&(t, th, _)| (t, th)).collect::<Vec<_>>());
    let outplane = fixed_length_run(0.0, amp, 40.0);
    let t_out = period(&outplane.iter().map(|&(t, _, ph)| (t, ph)).collect::<Vec<_>>());
    figure(curves_figure(
        "libration_angles",
        "Fixed-length tether released 0.1 deg off the local vertical: in-plane and out-of-plane libration",
        "time (units of 1/n)",
        "angle (deg)",
        vec![
            (
                "in-plane theta (sqrt(3) n)",
                inplane.iter().map(|&(t, th, _)| (t, th.to_degrees())).collect(),
            ),
            (
                "out-of-plane phi (2 n)",
                outplane.iter().map(|&(t, _, ph)| (t, ph.to_degrees())).collect(),
            ),
        ],
    ));
    vec![
        check(
            "in-plane libration frequency (units of n)",
            3f64.sqrt(),
            2.0 * std::f64::consts::PI / t_in,
            Tolerance::Relative(1e-5),
        ),
        check(
            "out-of-plane libration frequency (units of n)",
            2.0,
            2.0 * std::f64::consts::PI / t_out,
            Tolerance::Relative(1e-5),
        ),
    ]
}

fn exponential_angle() -> Vec<Check> {
    let mut out = Vec::new();
    let mut curves = Vec::new();
    for c in [0.1, 0.3, 0.5] {
        let theta_e = 0.5 * (-4.0 * c / 3.0f64).asin();
        let opts = SweepOptions {
            rtol: 1e-10,
            atol: 1e-12,
            t_max: 10.0,
            ..SweepOptions::default()
        };
        let profile = LengthProfile::Exponential { l0: 1e-3, c };
        let (mut worst, mut n, mut t_end) = (0.0f64, 0usize, 0.0f64);
        let mut hist = Vec::new();
        run_prescribed(&profile, theta_e, 0.0, &opts, false, &mut |x| {
            worst = worst.max((x.theta - theta_e).abs());
            n += 1;
            t_end = x.t;
            hist.push((x.t, x.theta - theta_e));
        });
        curves.push((format!("c = {c}"), hist));
        // A run that never sampled, or stopped early, proves nothing.
        if n < 2 || t_end < 10.0 - 1e-9 {
            worst = f64::NAN;
        }
        out.push(check(
            format!(
                "largest |theta - theta_e| (rad), c = {c}, theta_e = {:.4} deg",
                theta_e.to_degrees()
            ),
            0.0,
            worst,
            Tolerance::Absolute(1e-6),
        ));
    }
    figure(curves_figure(
        "exponential-angle_theta",
        "Exponential deployment L' = c Omega L started on its equilibrium angle: departure from it",
        "time (units of 1/Omega)",
        "theta - theta_e (rad)",
        curves,
    ));
    out
}

fn table_3_1() -> Vec<Check> {
    let e = Body::earth();
    let mut out = Vec::new();
    for (m, tr1, tr2) in [
        (Material::spectra(), 2e6, 4.5e12),
        (Material::graphite(), 100.0, 9000.0),
        (Material::fullerene(), 1.7, 2.8),
    ] {
        let t1 = crate::elevator::taper_ratio(&e, &m, 1.0).unwrap_or(f64::NAN);
        let t2 = crate::elevator::taper_ratio(&e, &m, 2.0).unwrap_or(f64::NAN);
        out.push(check(
            format!("{} taper ratio, sf = 1", m.name),
            tr1,
            t1,
            Tolerance::Relative(0.10),
        ));
        out.push(check(
            format!("{} taper ratio, sf = 2", m.name),
            tr2,
            t2,
            Tolerance::Relative(0.25),
        ));
        out.push(check(
            format!("{} ln TR(sf = 2) / ln TR(sf = 1) (exact: 2)", m.name),
            2.0,
            t2.ln() / t1.ln(),
            Tolerance::Relative(1e-12),
        ));
    }
    out
}

fn integral_c() -> Vec<Check> {
    use crate::short::sweep::{deploy_scalar, MethodName};
    use tetherdyn_models::short::cartesian::Cartesian;
    use tetherdyn_models::short::InitialPosition;
    let t0 = 1.2;
    let tight = SweepOptions {
        rtol: 1e-12,
        atol: 1e-14,
        method: MethodName::Dop853,
        ..SweepOptions::default()
    };
    let mut out = Vec::new();
    let mut curves = Vec::new();
    for (th, ph) in [(-30.0, 0.0), (40.0, 35.0)] {
        let ip = InitialPosition::from_deg(th, ph);
        let y0 = Cartesian::initial_state(ip, tight.eps, 1.3);
        let c0 = Cartesian::integral_c(t0, &y0);
        let (mut worst, mut n) = (0.0f64, 0usize);
        let law = TensionLaw::Constant { nd_tension: t0 };
        let mut hist = Vec::new();
        let (end, _) = deploy_scalar(&law, 1.3, ip, &tight, &mut |t, y| {
            let d = (Cartesian::integral_c(t0, y) - c0) / c0.abs();
            worst = worst.max(d.abs());
            n += 1;
            hist.push((t, d));
        });
        curves.push((format!("IP ({th}, {ph}) deg"), hist));
        // Only a real deployment counts.
        if n < 10 || end.final_fraction < 0.3 {
            worst = f64::NAN;
        }
        out.push(check(
            format!("largest relative change of C, T~0 = 1.2, L~'0 = 1.3, IP ({th}, {ph}) deg"),
            0.0,
            worst,
            Tolerance::Absolute(1e-9),
        ));
    }
    figure(curves_figure(
        "integral-c_drift",
        "Short tether paying out under constant tension: relative change of the integral C",
        "time (units of 1/Omega)",
        "(C - C0) / |C0|",
        curves,
    ));
    out
}

const MU_EARTH: f64 = 3.986_004_418e14;

fn flexible_bounce() -> Vec<Check> {
    use crate::flexible::{run, Start};
    let (ma, mb, l) = (1000.0, 100.0, 1000.0);
    let r_a = Body::earth().radius_m + 350e3;
    let n2_a = MU_EARTH / r_a.powi(3);
    let m_red = ma * mb / (ma + mb);
    let k_target = 100.0 * n2_a;
    let ea = k_target * m_red * l;
    let mut input = crate::fixtures::flexible_on_vertical(ma, mb, 0.0, l, ea, 1);
    input.start = Start::Deployed {
        theta_deg: 180.0,
        phi_deg: 0.0,
        stretch: 2e-3,
        duration_s: 30.0 * 2.0 * std::f64::consts::PI / k_target.sqrt(),
    };
    input.sample_interval_s = 2.0;
    input.rtol = 1e-11;
    input.atol = 1e-9;
    let w_sim = match run(&input) {
        Ok(out) => {
            let mean =
                out.samples.iter().map(|s| s.distance_ab_m).sum::<f64>() / out.samples.len().max(1) as f64;
            let p: Vec<(f64, f64)> = out
                .samples
                .iter()
                .map(|s| (s.t_s, s.distance_ab_m - mean))
                .collect();
            figure(curves_figure(
                "flexible-bounce_distance",
                "Two bodies on an elastic tether on the local vertical: the bounce (stretch 0.2 %)",
                "time (s)",
                "distance A-B minus its mean (m)",
                vec![("flexible model", p.clone())],
            ));
            2.0 * std::f64::consts::PI / period(&p)
        }
        Err(_) => f64::NAN,
    };
    // The centre of mass's circular rate at its radius, with x0 = K l / (K - 3 n^2) the Hill
    // equilibrium length; the bounce is the larger root of the quartic.
    let k = ea / l / m_red;
    let x0 = k * l / (k - 3.0 * n2_a);
    let n2 = MU_EARTH / (r_a - mb / (ma + mb) * x0).powi(3);
    let b = k + 4.0 * n2;
    let w_hill = (0.5 * (b + (b * b - 12.0 * n2 * (k - 3.0 * n2)).sqrt())).sqrt();
    vec![check(
        "bounce frequency (rad/s), K = 100 n^2",
        w_hill,
        w_sim,
        Tolerance::Relative(1e-3),
    )]
}

fn flexible_conservation() -> Vec<Check> {
    use crate::flexible::{run, Start};
    let mut input = crate::fixtures::flexible_on_vertical(500.0, 50.0, 1e-3, 2000.0, 1e3, 4);
    let r = Body::earth().radius_m + 350e3;
    let period = 2.0 * std::f64::consts::PI * (r.powi(3) / MU_EARTH).sqrt();
    input.start = Start::Deployed {
        theta_deg: 200.0,
        phi_deg: 5.0,
        stretch: 1e-3,
        duration_s: 10.0 * period,
    };
    input.sample_interval_s = period / 20.0;
    input.rtol = 1e-12;
    input.atol = 1e-10;
    let (e, h) = match run(&input) {
        Ok(out) if out.summary.outcome.name() == "completed" => (
            out.summary.energy_drift_rel.abs(),
            out.summary.angular_momentum_drift_rel.abs(),
        ),
        _ => (f64::NAN, f64::NAN),
    };
    vec![
        check(
            "relative energy drift over 10 orbits",
            0.0,
            e,
            Tolerance::Absolute(1e-9),
        ),
        check(
            "relative angular-momentum drift over 10 orbits",
            0.0,
            h,
            Tolerance::Absolute(1e-9),
        ),
    ]
}

/// `x` rounded to `digits` significant digits.
fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = x.abs().log10().floor() as i32 - digits + 1;
    let q = 10f64.powi(e);
    (x / q).round() * q
}

/// The interval of values that print as `p` with `digits` significant digits: half a unit of
/// the last digit either side, except below a power of ten, where the unit is ten times smaller
/// (95 prints as 100 at one digit, 94 as 90).
fn rounding_interval(p: f64, digits: i32) -> (f64, f64) {
    let e = p.log10().floor() as i32;
    let unit = 10f64.powi(e - digits + 1);
    let mantissa_is_one = (p / 10f64.powi(e) - 1.0).abs() < 1e-12;
    let below = if mantissa_is_one { unit / 20.0 } else { unit / 2.0 };
    (p - below, p + unit / 2.0)
}

fn table_3_1_implied() -> Vec<Check> {
    // eq. 3.1 with the dissertation's numbers: ln TR(sf) = sf * 0.776 R g / (sigma / rho).
    let k = 0.776 * 6378e3 * 9.8;
    let sr_of = |tr: f64, sf: f64| sf * k / tr.ln();
    let mut out = Vec::new();
    // (material, TR(sf=1) and its significant digits, TR(sf=2) and its digits, the cited material)
    for (name, tr1, d1, tr2, d2, cited) in [
        ("spectra", 2e6, 1, 4.5e12, 2, Material::spectra()),
        ("graphite", 100.0, 1, 9000.0, 1, Material::graphite_whisker()),
        ("fullerene", 1.7, 2, 2.8, 2, Material::fullerene()),
    ] {
        let (lo1, hi1) = rounding_interval(tr1, d1);
        let (lo2, hi2) = rounding_interval(tr2, d2);
        // sigma/rho falls as TR rises.
        let (a1, b1) = (sr_of(hi1, 1.0), sr_of(lo1, 1.0));
        let (a2, b2) = (sr_of(hi2, 2.0), sr_of(lo2, 2.0));
        let (a, b) = (a1.max(a2), b1.min(b2));
        let mid = if a < b { 0.5 * (a + b) } else { f64::NAN };
        let cited_sr = cited.strength_pa / cited.density_kg_m3;
        let where_cited = if cited_sr < a {
            format!("{:.1} % below", (1.0 - cited_sr / a) * 100.0)
        } else if cited_sr > b {
            format!("{:.1} % above", (cited_sr / b - 1.0) * 100.0)
        } else {
            "inside".to_string()
        };
        let note = format!(
            "implied sigma/rho in [{:.4}, {:.4}] MJ/kg (sf = 1 alone: [{:.4}, {:.4}], sf = 2 alone: [{:.4}, {:.4}]); \
             {} as cited ({}): {:.4} MJ/kg, {where_cited}",
            a / 1e6,
            b / 1e6,
            a1 / 1e6,
            b1 / 1e6,
            a2 / 1e6,
            b2 / 1e6,
            cited.name,
            cited.source,
            cited_sr / 1e6
        );
        // tetherdyn's eq. 3.1 (the exact bracket, the dissertation's Earth) for a material of the
        // implied specific strength must print the table's ratios.
        let implied = Material::new(name, mid * 1000.0, 1000.0, "implied by Table 3.1");
        // Eq. 3.1's 0.776 is the bracket 0.7749 times (GM/R^2)/g with the G·Me the dissertation
        // states (GM/R^2 = 9.8115 m/s^2: 0.7758), not with the GM its chapter-2 arithmetic used
        // (9.8002 m/s^2: 0.7749; docs/model.md §1): the table is adapted from its ref. 69.
        let body = Body {
            gm_m3_s2: tetherdyn_models::body::GM_MANTRI2007_STATED_M3_S2,
            ..Body::earth_mantri2007()
        };
        for (sf, tr, d) in [(1.0, tr1, d1), (2.0, tr2, d2)] {
            let computed = crate::elevator::taper_ratio(&body, &implied, sf).unwrap_or(f64::NAN);
            let mut c = check(
                format!("{name} TR(sf = {sf}) of the implied sigma/rho, to {d} printed digit(s)"),
                tr,
                round_sig(computed, d),
                Tolerance::Relative(1e-12),
            );
            c.note = note.clone();
            out.push(c);
        }
    }
    out
}

/// Every case, in report order.
pub fn list() -> Vec<CaseInfo> {
    defs().into_iter().map(|d| d.info).collect()
}

/// Checks case names: an unknown one is an input error naming it and the allowed names.
pub fn check_names(names: &[String]) -> Result<(), crate::InputError> {
    let all = list();
    for n in names {
        if !all.iter().any(|d| d.name == n) {
            let allowed: Vec<&str> = all.iter().map(|d| d.name).collect();
            return Err(crate::fields::choices::unknown("case", n, &allowed));
        }
    }
    Ok(())
}

/// Runs the cases named in `names` (all, or with `quick` the quick ones, when empty).
/// Unknown names are an input error ([`check_names`]).
pub fn run(names: &[String], quick: bool) -> Result<Vec<CaseResult>, crate::InputError> {
    run_until(names, quick, &|| false)
}

/// [`run`] that asks `stop` before each case and returns the cases run so far once it says yes.
pub fn run_until(
    names: &[String],
    quick: bool,
    stop: &dyn Fn() -> bool,
) -> Result<Vec<CaseResult>, crate::InputError> {
    check_names(names)?;
    let all = defs();
    Ok(all
        .into_iter()
        .filter(|d| {
            if names.is_empty() {
                !quick || d.info.quick
            } else {
                names.iter().any(|n| n == d.info.name)
            }
        })
        .take_while(|_| !stop())
        .map(|d| {
            FIGURES.with(|v| v.borrow_mut().clear());
            let checks = (d.run)();
            let figures = FIGURES.with(|v| std::mem::take(&mut *v.borrow_mut()));
            let pass = !checks.is_empty() && checks.iter().all(|c| !c.failed());
            CaseResult {
                name: d.info.name,
                title: d.info.title,
                source: d.source,
                why: d.why,
                command: d.command,
                checks,
                pass,
                figures,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerances_refuse_non_finite_values_and_measure_both_ways() {
        assert!(Tolerance::Absolute(0.1).holds(1.0, 1.05));
        assert!(!Tolerance::Absolute(0.1).holds(1.0, 1.2));
        assert!(Tolerance::Relative(0.1).holds(100.0, 109.0));
        assert!(!Tolerance::Relative(0.1).holds(100.0, 111.0));
        assert!(!Tolerance::Absolute(1.0).holds(0.0, f64::NAN));
    }

    #[test]
    fn a_zero_crossing_period_is_measured_exactly_on_a_sine() {
        let s: Vec<(f64, f64)> = (0..4000)
            .map(|i| i as f64 * 0.01)
            .map(|t| (t, (2.0 * t).sin()))
            .collect();
        assert!((period(&s) - std::f64::consts::PI).abs() < 1e-4);
    }

    #[test]
    fn printed_digits_allow_the_right_intervals() {
        assert_eq!(round_sig(94.8, 1), 90.0);
        assert_eq!(round_sig(95.0, 1), 100.0);
        let (lo, hi) = rounding_interval(100.0, 1);
        assert!((lo - 95.0).abs() < 1e-9 && (hi - 150.0).abs() < 1e-9);
        let (lo, hi) = rounding_interval(4.5e12, 2);
        assert!((lo / 4.45e12 - 1.0).abs() < 1e-12 && (hi / 4.55e12 - 1.0).abs() < 1e-12);
        let (lo, hi) = rounding_interval(2e6, 1);
        assert!((lo / 1.5e6 - 1.0).abs() < 1e-12 && (hi / 2.5e6 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn unknown_case_names_are_refused_with_the_list() {
        let e = run(&["table-9".into()], false).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("case: unknown 'table-9' (allowed: table-2-1,"),
            "{e}"
        );
    }
}
