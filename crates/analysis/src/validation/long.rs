//! Long-tether checks (docs/long.md, dissertation chapter 4): angular momentum conservation while
//! deploying, and the two-body checks (Kepler's period with a short fixed tether, the exact
//! equilibrium rate of a long vertical tether, and an independent Cartesian constrained two-body
//! integration). Everything in nondimensional units: length = the initial orbit radius R0 (GEO),
//! time = 1/n0, mu = 1, mass = the total mass.

use super::case::{check, curves_figure, figure, CaseInfo, Check, Def, Tolerance};
use tetherdyn_models::long::{idx, Bead, BeadParams, ConstantRate, LongTether, Massless, N};
use tetherdyn_numerics::{solve, Method, OdeSystem, Options, Span, Termination};

pub(super) fn angular_momentum_def() -> Def {
    Def {
        info: CaseInfo {
            name: "long-angular-momentum",
            title: "Long tether: angular momentum H = m R^2 nu' + I (theta' + nu') is conserved while deploying 5000 km from GEO",
            quick: true,
        },
        source: "exact: no external torque about the planet's centre (docs/long.md, 'Angular momentum is shared'; \
                 dissertation eqs. 4.29-4.30)",
        why: "a conserved quantity: DOP853 at rtol 1e-13 keeps it to about 1e-13 over 6 days; 1e-10 relative \
              (the bead model across its 24 stage changes, where beads are added, too)",
        command: "tetherdyn long --final-length 5000km --speed 10m/s --time-limit 7d",
        run: long_angular_momentum_checks,
    }
}

pub(super) fn two_body_def() -> Def {
    Def {
        info: CaseInfo {
            name: "long-two-body",
            title: "Long tether, two-body checks: Kepler periods, the vertical tether's equilibrium rate, a Cartesian two-body integration",
            quick: true,
        },
        source: "closed forms: Kepler's period 2 pi a^1.5 and apsides a(1 -/+ e) for a 100 m fixed tether; the \
                 rigid vertical tether's rate w^2 = -(m~ terms of eq. 4.30); independent Cartesian equations of \
                 two point masses with |rA - rB| = L(t) (docs/long.md)",
        why: "the integrator's accuracy (rtol 1e-13): radius and true anomaly to 1e-9 after a period; the \
              Cartesian run (a different formulation and state) to 1e-8 in R and 1e-7 rad in nu and theta \
              after 5 days, while the orbit moves by 0.05 R0 or more",
        command: "tetherdyn long --final-length 10800km --speed 25m/s --mass-ratio 0.3 --time-limit 5d",
        run: long_two_body_checks,
    }
}

/// GEO radius in m, and SI lengths and speeds in units of R0 = GEO and 1/n0.
const R_GEO_M: f64 = 42_164_000.0;
const MU_EARTH: f64 = 3.986_004_418e14;

fn nd_len(m: f64) -> f64 {
    m / R_GEO_M
}

fn n0() -> f64 {
    (MU_EARTH / R_GEO_M.powi(3)).sqrt()
}

fn nd_speed(m_s: f64) -> f64 {
    m_s / (R_GEO_M * n0())
}

fn tight() -> Options {
    Options {
        rtol: 1e-13,
        atol: 1e-15,
        max_steps: 5_000_000,
        ..Default::default()
    }
}

/// Circular orbit of radius 1, tether at theta0 from the local vertical rotating with the orbit.
fn circular(theta0: f64) -> [f64; N] {
    [1.0, 0.0, theta0, 0.0, 1.0, 0.0]
}

fn geo_law(final_m: f64, speed_m_s: f64) -> ConstantRate {
    ConstantRate {
        initial_length: nd_len(100.0),
        rate: nd_speed(speed_m_s),
        final_length: nd_len(final_m),
    }
}

/// Integrates every segment to its end; the final state (None if a segment stopped early) and
/// (t, H) at the start, on both sides of every boundary and at `every` within segments.
/// A run's final state (None if it stopped early) and its (t, H) history.
type ModelRun = (Option<[f64; N]>, Vec<(f64, f64)>);

fn run_model<M: LongTether>(model: &M, y0: [f64; N], t_end: f64, every: f64) -> ModelRun {
    let mut y = y0;
    let mut h = Vec::new();
    let opts = tight();
    for seg in model.segments(t_end) {
        h.push((seg.t0, model.snapshot(&seg, seg.t0, &y).angular_momentum));
        let sys = model.system(&seg);
        let mut t = seg.t0;
        while t < seg.t1 {
            let t1 = (t + every).min(seg.t1);
            let sol = solve(
                Method::Dop853,
                &sys,
                &Span::new(t, y, t1),
                &opts,
                &[],
                &mut |_, _| {},
            );
            if sol.termination != Termination::EndTime {
                return (None, h);
            }
            y = sol.y;
            t = t1;
            h.push((t, model.snapshot(&seg, t, &y).angular_momentum));
        }
    }
    (Some(y), h)
}

fn max_rel_drift(h: &[(f64, f64)]) -> f64 {
    let h0 = h.first().map_or(f64::NAN, |x| x.1);
    h.iter().map(|x| ((x.1 - h0) / h0).abs()).fold(0.0, f64::max)
}

/// Angular momentum over a 5000 km deployment from GEO at 10 m/s (massless; bead model with a
/// bead every 100 km and the tether 20 % of the total mass), then half a day at full length.
pub fn long_angular_momentum_checks() -> Vec<Check> {
    let law = geo_law(5.0e6, 10.0);
    let t_full = (law.final_length - law.initial_length) / law.rate;
    let t_end = t_full + 3.0;
    let mut out = Vec::new();
    let mut curves = Vec::new();
    let massless = Massless::new(1.0, 1.0, 0.0, law).ok();
    let bead = Bead::new(
        BeadParams::new(1.0, 1.0, 0.4, 0.2 / law.final_length, nd_len(1.0e5)),
        law,
    )
    .ok();
    let runs: [(&str, Option<ModelRun>); 2] = [
        (
            "massless, m~ = 0",
            massless.map(|m| run_model(&m, circular(0.0), t_end, 0.5)),
        ),
        (
            "bead, m~ = 0.4, 49 beads, tether 20 % of the mass",
            bead.map(|m| run_model(&m, circular(0.1), t_end, 0.5)),
        ),
    ];
    for (label, r) in runs {
        let (drift, moved) = match &r {
            Some((Some(y), h)) => (max_rel_drift(h), (y[idx::R] - 1.0).abs()),
            _ => (f64::NAN, 0.0),
        };
        // Only a deployment that moved the orbit counts (a symmetric deployment lowers it).
        let drift = if moved > 1e-5 { drift } else { f64::NAN };
        out.push(check(
            format!("largest relative change of H, {label}"),
            0.0,
            drift,
            Tolerance::Absolute(1e-10),
        ));
        if let Some((_, h)) = r {
            let h0 = h.first().map_or(1.0, |x| x.1);
            curves.push((
                label,
                h.iter()
                    .map(|&(t, v)| (t / n0() / 86_400.0, (v - h0) / h0))
                    .collect(),
            ));
        }
    }
    figure(curves_figure(
        "long-angular-momentum_h",
        "Long tether deploying 5000 km from GEO: relative change of angular momentum",
        "time (d)",
        "(H - H0) / H0",
        curves,
    ));
    out
}

/// Two point masses in the plane joined by |rA - rB| = L(t) (a Lagrange multiplier), exact
/// gravity, mu = 1: the independent check of eq. 4.29 in Cartesian coordinates.
struct Cartesian {
    ma: f64,
    mb: f64,
    law: ConstantRate,
}

impl OdeSystem<8> for Cartesian {
    fn rhs(&self, t: f64, y: &[f64; 8], f: &mut [f64; 8]) {
        let (l, dl) = (self.law.initial_length + self.law.rate * t, self.law.rate);
        let g = |x: f64, y: f64| {
            let r3 = (x * x + y * y).powf(1.5);
            (-x / r3, -y / r3)
        };
        let (gax, gay) = g(y[0], y[1]);
        let (gbx, gby) = g(y[2], y[3]);
        let (dx, dy) = (y[0] - y[2], y[1] - y[3]);
        let (dvx, dvy) = (y[4] - y[6], y[5] - y[7]);
        // d.d'' + |d'|^2 = L L'' + L'^2 with d'' = ga - gb - (T/L) d (1/ma + 1/mb), L'' = 0.
        let k = 1.0 / self.ma + 1.0 / self.mb;
        let tl = (dx * (gax - gbx) + dy * (gay - gby) + dvx * dvx + dvy * dvy - dl * dl) / (l * l * k);
        f[..4].copy_from_slice(&y[4..]);
        f[4] = gax - tl * dx / self.ma;
        f[5] = gay - tl * dy / self.ma;
        f[6] = gbx + tl * dx / self.mb;
        f[7] = gby + tl * dy / self.mb;
    }
}

fn final_state<M: LongTether>(model: &M, y0: [f64; N], t_end: f64) -> [f64; N] {
    run_model(model, y0, t_end, f64::INFINITY)
        .0
        .unwrap_or([f64::NAN; N])
}

fn wrap(x: f64) -> f64 {
    use std::f64::consts::PI;
    (x + PI).rem_euclid(2.0 * PI) - PI
}

/// Kepler periods (circular; e = 0.3 from perigee and from apogee; e = 0.6), the long vertical
/// tether's equilibrium rate, and the Cartesian cross-check.
pub fn long_two_body_checks() -> Vec<Check> {
    use std::f64::consts::PI;
    let mut out = Vec::new();
    let period = 2.0 * PI;
    // A 100 m fixed tether: a point mass to 1e-11.
    if let Ok(model) = Massless::new(1.0, 1.0, 0.0, ConstantRate::fixed(nd_len(100.0))) {
        for (e, apogee) in [(0.0f64, false), (0.3, false), (0.3, true), (0.6, false)] {
            let (nu0, v, a) = if apogee {
                (PI, (1.0 - e).sqrt(), 1.0 / (1.0 + e))
            } else {
                (0.0, (1.0 + e).sqrt(), 1.0 / (1.0 - e))
            };
            let p = period * a.powf(1.5);
            let y0 = [1.0, nu0, 0.0, 0.0, v, 0.0];
            let y = final_state(&model, y0, p);
            let from = if apogee { "apogee" } else { "perigee" };
            out.push(check(
                format!("R / R0 after one Kepler period 2 pi a^1.5, e = {e}, from {from}"),
                1.0,
                y[idx::R],
                Tolerance::Absolute(1e-9),
            ));
            out.push(check(
                format!("true anomaly advance after one period - 2 pi (rad), e = {e}, from {from}"),
                0.0,
                y[idx::NU] - nu0 - period,
                Tolerance::Absolute(1e-8),
            ));
            if e > 0.0 {
                let y = final_state(&model, y0, 0.5 * p);
                let other = if apogee { a * (1.0 - e) } else { a * (1.0 + e) };
                out.push(check(
                    format!("R / R0 half a period later (the other apsis a(1 -/+ e)), e = {e}, from {from}"),
                    other,
                    y[idx::R],
                    Tolerance::Absolute(1e-9),
                ));
            }
        }
    }
    // A 20 000 km vertical tether centred at GEO, m~ = -0.3, at its exact equilibrium rate.
    let l = nd_len(2.0e7);
    let mt = -0.3;
    let (a, b) = (0.5 * (1.0 + mt), 0.5 * (1.0 - mt));
    let (ka, kb) = (-1.0 / (1.0 + b * l).powi(3), -1.0 / (1.0 - a * l).powi(3));
    let (k1, k2) = (ka + kb, ka - kb);
    let w = (-(0.25 * (1.0 - mt * mt) * l * k2 + 0.5 * (k1 + mt * k2))).sqrt();
    let y = match Massless::new(1.0, 1.0, mt, ConstantRate::fixed(l)) {
        Ok(m) => final_state(&m, [1.0, 0.0, 0.0, 0.0, w, 0.0], 2.0 * PI / w),
        Err(_) => [f64::NAN; N],
    };
    out.push(
        check(
            "20 000 km vertical tether at its equilibrium rate: largest of |R - 1|, |theta| after one turn",
            0.0,
            (y[idx::R] - 1.0).abs().max(wrap(y[idx::THETA]).abs()),
            Tolerance::Absolute(1e-9),
        )
        .noted(format!("the equilibrium rate is {w:.6} n0, not Kepler's 1")),
    );
    // The Cartesian cross-check: m~ = 0.3 from GEO at 25 m/s for 5 days.
    let law = geo_law(1.0e8, 25.0);
    let mt = 0.3;
    let (a, b) = (0.5 * (1.0 + mt), 0.5 * (1.0 - mt));
    let t_end = 5.0 * 86_400.0 * n0();
    let mut polar = Vec::new();
    let y = match Massless::new(1.0, 1.0, mt, law) {
        Ok(m) => {
            let mut y = circular(0.0);
            let mut t = 0.0;
            polar.push((0.0, 1.0));
            while t < t_end {
                let t1 = (t + 0.25).min(t_end);
                let seg = m.segments(t_end).into_iter().find(|s| s.t0 <= t && t < s.t1);
                let Some(seg) = seg else { break };
                let sol = solve(
                    Method::Dop853,
                    &m.system(&seg),
                    &Span::new(t, y, t1),
                    &tight(),
                    &[],
                    &mut |_, _| {},
                );
                y = sol.y;
                t = t1;
                polar.push((t / n0() / 86_400.0, y[idx::R]));
            }
            y
        }
        Err(_) => [f64::NAN; N],
    };
    let (l0, dl) = (law.initial_length, law.rate);
    let (la, lb) = (b * l0, a * l0);
    let y0 = [1.0 + la, 0.0, 1.0 - lb, 0.0, b * dl, 1.0 + la, -a * dl, 1.0 - lb];
    let cart = Cartesian { ma: a, mb: b, law };
    let mut z = y0;
    let mut t = 0.0;
    let mut cpolar = vec![(0.0, 1.0)];
    while t < t_end {
        let t1 = (t + 0.25).min(t_end);
        z = solve(
            Method::Dop853,
            &cart,
            &Span::new(t, z, t1),
            &tight(),
            &[],
            &mut |_, _| {},
        )
        .y;
        t = t1;
        let (cx, cy) = (a * z[0] + b * z[2], a * z[1] + b * z[3]);
        cpolar.push((t / n0() / 86_400.0, (cx * cx + cy * cy).sqrt()));
    }
    let (cx, cy) = (a * z[0] + b * z[2], a * z[1] + b * z[3]);
    let r = (cx * cx + cy * cy).sqrt();
    let nu = cy.atan2(cx);
    let th = (z[1] - z[3]).atan2(z[0] - z[2]) - nu;
    // The orbit must really move for the comparison to mean anything.
    let moved = (y[idx::R] - 1.0).abs() > 0.05;
    let guard = |x: f64| if moved { x } else { f64::NAN };
    out.push(check(
        "Cartesian two-body vs eq. 4.29 after 5 days (m~ = 0.3, 25 m/s): |R - R_cart| / R0",
        0.0,
        guard((r - y[idx::R]).abs()),
        Tolerance::Absolute(1e-8),
    ));
    out.push(check(
        "Cartesian two-body vs eq. 4.29 after 5 days: |nu - nu_cart| (rad)",
        0.0,
        guard(wrap(nu - y[idx::NU]).abs()),
        Tolerance::Absolute(1e-7),
    ));
    out.push(check(
        "Cartesian two-body vs eq. 4.29 after 5 days: |theta - theta_cart| (rad)",
        0.0,
        guard(wrap(th - y[idx::THETA]).abs()),
        Tolerance::Absolute(1e-7),
    ));
    figure(curves_figure(
        "long-two-body_radius",
        "Deploying from GEO at 25 m/s (m~ = 0.3): the centre of mass's radius, two formulations",
        "time (d)",
        "R / R0",
        vec![("eq. 4.29 (tetherdyn)", polar), ("Cartesian two-body", cpolar)],
    ));
    out
}
