//! The constants the dissertation computed with (docs/model.md §1): every number it prints that
//! depends on Earth's GM, against the `mantri2007` set, each to half a unit of its last printed
//! digit. The notes give the interval of GM each printed number allows at Re = 6378 km, so the
//! choice of 3.98654e14 m^3/s^2 can be checked against the source row by row.

use super::case::{check, CaseInfo, Check, Def, Tolerance};
use tetherdyn_models::body::{Body, GM_MANTRI2007_STATED_M3_S2};

pub(super) fn def() -> Def {
    Def {
        info: CaseInfo {
            name: "constants-mantri2007",
            title: "The dissertation's arithmetic: eq. 2.11 and the range bounds of §2.3.3 and §2.4.2 with --constants mantri2007",
            quick: true,
        },
        source: "Mantri 2007, eq. 2.11 (Lf·Omega^2 = 0.0027482 m/s^2, Omega·Lf = 2.8714 m/s at h = 1200 km, \
                 Lf = 3 km), the nondimensional range bounds of §2.3.3 and §2.4.2, Re = 6378 km (docs/model.md §1)",
        why: "half a unit of each number's last printed digit (the §2.4.2 T~0 bounds are truncations of \
              eq. 2.11's own quotients, so: the truncated value exactly); numbers that contradict eq. 2.11 \
              whatever GM, or misprints, are marked unsupported with the gap",
        command: "tetherdyn validate --case constants-mantri2007",
        run,
    }
}

/// How a printed number depends on GM: `value = c · GM^power` at fixed inputs.
struct Printed {
    what: &'static str,
    printed: f64,
    /// Half a unit of the last printed digit.
    half_unit: f64,
    /// The value at a given GM (m^3/s^2).
    value: fn(f64) -> f64,
    /// The exponent of GM in `value` (1, 1/2, -1, -1/2).
    power: f64,
}

const RE_M: f64 = 6_378_000.0;

fn omega2(gm: f64, h_m: f64) -> f64 {
    gm / (RE_M + h_m).powi(3)
}

/// The interval of GM (m^3/s^2) whose value prints as `p.printed`.
fn gm_interval(p: &Printed) -> (f64, f64) {
    let g0 = 3.99e14;
    let v0 = (p.value)(g0);
    let at = |v: f64| g0 * (v / v0).powf(1.0 / p.power);
    let (a, b) = (at(p.printed - p.half_unit), at(p.printed + p.half_unit));
    (a.min(b), a.max(b))
}

fn rows() -> [Printed; 6] {
    [
        Printed {
            what: "eq. 2.11: Lf·Omega^2 (m/s^2), h = 1200 km, Lf = 3 km",
            printed: 0.0027482,
            half_unit: 5e-8,
            value: |gm| 3000.0 * omega2(gm, 1.2e6),
            power: 1.0,
        },
        Printed {
            what: "eq. 2.11: Omega·Lf (m/s), h = 1200 km, Lf = 3 km",
            printed: 2.8714,
            half_unit: 5e-5,
            value: |gm| 3000.0 * omega2(gm, 1.2e6).sqrt(),
            power: 0.5,
        },
        Printed {
            what: "§2.4.2: L~'0 max = 6 m/s / (Omega·Lf), h = 1200 km, Lf = 3 km",
            printed: 2.0896,
            half_unit: 5e-5,
            value: |gm| 6.0 / (3000.0 * omega2(gm, 1.2e6).sqrt()),
            power: -0.5,
        },
        Printed {
            what: "§2.3.3: L~'0 min = 3 m/s / (Omega·Lf), h = 300 km, Lf = 10 km",
            printed: 0.25929,
            half_unit: 5e-6,
            value: |gm| 3.0 / (1e4 * omega2(gm, 3e5).sqrt()),
            power: -0.5,
        },
        Printed {
            what: "§2.3.3: T~0 min = 50 mN / (17.5 kg · Lf · Omega^2), h = 300 km, Lf = 10 km",
            printed: 0.21343,
            half_unit: 5e-6,
            value: |gm| 0.05 / (17.5 * 1e4 * omega2(gm, 3e5)),
            power: -1.0,
        },
        Printed {
            what: "§2.3.3: T~0 max = 200 mN / (10 kg · Lf · Omega^2), h = 1200 km, Lf = 100 m",
            printed: 218.31,
            half_unit: 5e-3,
            value: |gm| 0.2 / (10.0 * 100.0 * omega2(gm, 1.2e6)),
            power: -1.0,
        },
    ]
}

fn e14(x: f64) -> String {
    format!("{:.6}e14", x / 1e14)
}

fn run() -> Vec<Check> {
    let body = Body::earth_mantri2007();
    let gm = body.gm_m3_s2;
    let rows = rows();
    // eq. 2.11's two numbers together.
    let (a0, b0) = gm_interval(&rows[0]);
    let (a1, b1) = gm_interval(&rows[1]);
    let (lo_211, hi_211) = (a0.max(a1), b0.min(b1));
    let mut out = Vec::new();
    for (i, p) in rows.iter().enumerate() {
        let (a, b) = gm_interval(p);
        let computed = (p.value)(gm);
        let mut c = check(p.what, p.printed, computed, Tolerance::Absolute(p.half_unit)).noted(format!(
            "{}: GM in [{}, {}] m^3/s^2 at Re = 6378 km; the stated G·Me = 3.99117e14 gives {:.6}, \
             the modern 3.986004418e14 {:.6}",
            p.what,
            e14(a),
            e14(b),
            (p.value)(GM_MANTRI2007_STATED_M3_S2),
            (p.value)(3.986_004_418e14)
        ));
        // Rows 4 and 5 cannot hold together with eq. 2.11: report how far apart they are.
        if i >= 4 && a > hi_211 {
            c = c.unsupported(format!(
                "contradicts eq. 2.11: needs GM >= {} where eq. 2.11 allows at most {} ({:.1e} apart){}",
                e14(a),
                e14(hi_211),
                a / hi_211 - 1.0,
                if i == 5 {
                    "; both at h = 1200 km, so no Re reconciles them (eq. 2.11's own Omega gives 218.32)"
                } else {
                    "; an Re of 6377.0-6377.5 km would, the printed Re is 6378 km"
                }
            ));
        }
        out.push(c);
    }
    // The check that eq. 2.11's interval holds the set's GM at all (so the rows above test it).
    out.push(
        check(
            "GM of --constants mantri2007 inside eq. 2.11's interval (1 = inside)",
            1.0,
            if (lo_211..=hi_211).contains(&gm) { 1.0 } else { 0.0 },
            Tolerance::Absolute(0.0),
        )
        .noted(format!(
            "eq. 2.11's two numbers allow GM in [{}, {}]; mantri2007 uses {}",
            e14(lo_211),
            e14(hi_211),
            e14(gm)
        )),
    );
    // §2.4.2's T~0 bounds: eq. 2.11's printed Lf·Omega^2 divides the T0/mbar range
    // [0.0028571, 0.02] N/kg, and the quotients 1.0396 and 7.2775 are printed truncated.
    let lw2 = 3000.0 * omega2(gm, 1.2e6);
    for (what, tm, printed) in [
        (
            "§2.4.2: T~0 min = 0.0028571 N/kg / (Lf·Omega^2), printed truncated",
            0.0028571,
            1.039,
        ),
        (
            "§2.4.2: T~0 max = 0.02 N/kg / (Lf·Omega^2), printed truncated",
            0.02,
            7.27,
        ),
    ] {
        let digits = if printed < 2.0 { 1000.0 } else { 100.0 };
        let v = tm / lw2;
        out.push(
            check(
                what,
                printed,
                (v * digits).floor() / digits,
                Tolerance::Absolute(1e-12),
            )
            .noted(format!("{what}: {v:.5} before truncation")),
        );
    }
    // §2.4.2's L~'0 min and §2.3.3's L~'0 max: misprints.
    let w1200 = omega2(gm, 1.2e6).sqrt();
    out.push(
        check(
            "§2.4.2: L~'0 min = 3 m/s / (Omega·Lf), h = 1200 km, Lf = 3 km",
            1.048,
            3.0 / (3000.0 * w1200),
            Tolerance::Absolute(5e-4),
        )
        .unsupported(
            "misprint: eq. 2.11's own 3 / 2.8714 = 1.0448; 1.048 would need GM 0.6 % below eq. 2.11's",
        ),
    );
    out.push(
        check(
            "§2.3.3: L~'0 max = 6 m/s / (Omega·Lf), h = 1200 km, Lf = 100 m",
            62.87,
            6.0 / (100.0 * w1200),
            Tolerance::Absolute(5e-3),
        )
        .unsupported(
            "misprint: eq. 2.11's own 6 / (2.8714 / 30) = 62.69; 62.87 would need GM 0.6 % below eq. 2.11's",
        ),
    );
    out
}
