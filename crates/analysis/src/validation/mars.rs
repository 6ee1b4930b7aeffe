//! The Mars graphite-whisker tether-to-payload mass ratio "about 42" of dissertation §3.4.1
//! (after its ref. 58): which definition of the ratio gives it, with the cited material data.

use super::case::{check, CaseInfo, Check, Def, Tolerance};
use crate::elevator::{balance_radius_m, size, Anchor, ElevatorInput};
use tetherdyn_models::body::{Body, G_MANTRI_M_S2};
use tetherdyn_models::material::Material;

pub(super) fn def() -> Def {
    Def {
        info: CaseInfo {
            name: "mars-mass-ratio",
            title: "§3.4.1: the Mars graphite-whisker tether-to-payload mass ratio of about 42",
            quick: true,
        },
        source: "Mantri 2007, §3.4.1 (after its ref. 58, whose definitions the text does not give); \
                 graphite whiskers 20 GPa, 2.2 g/cm^3 (Bacon 1960, the data Pearson 1975 used); Mars GM, \
                 R and sidereal day of docs/model.md §1; the sizing of docs/elevator.md",
        why: "42 printed to two digits: ±0.5. Every definition of the ratio tried (tether end: synchronous \
              orbit, balance radius, balance radius with counterweight; payload weight: Mars' net g, Mars' \
              GM/R^2, Earth's 9.8 m/s^2) is reported; the nearest one is the check",
        command: "tetherdyn elevator --body mars --material graphite-whisker",
        run,
    }
}

/// The tether-to-payload mass ratio of a material on a body under every definition:
/// (label, ratio), tether ends × payload weights.
pub(super) fn definitions(body: &Body, material: &Material) -> Vec<(String, f64)> {
    let Ok(top) = balance_radius_m(body) else {
        return Vec::new();
    };
    let input = ElevatorInput {
        body: body.clone(),
        material: material.clone(),
        safety_factor: 1.0,
        top_radius_m: top,
        anchor: Anchor::TensionN(1.0),
    };
    let Ok(s) = size(&input) else {
        return Vec::new();
    };
    let t0 = s.anchor_tension_n;
    let g_surface = body.gm_m3_s2 / body.radius_m.powi(2);
    let mut out = Vec::new();
    for (end, mass) in [
        ("to synchronous orbit", s.tether_mass_to_synchronous_kg),
        ("to the balance radius", s.tether_mass_kg),
        (
            "to the balance radius + counterweight",
            s.tether_mass_kg + s.counterweight_mass_kg,
        ),
    ] {
        for (weight, g) in [
            ("Mars net g", s.effective_surface_gravity_m_s2),
            ("Mars GM/R^2", g_surface),
            ("Earth 9.8 m/s^2", G_MANTRI_M_S2),
        ] {
            out.push((format!("tether {end}, payload by {weight}"), mass / (t0 / g)));
        }
    }
    out
}

/// The specific strength (J/kg) at which the ratio under definition `k` of [`definitions`] is
/// `target` (bisection in log sigma/rho; the ratio falls as sigma/rho rises).
fn specific_strength_for(body: &Body, k: usize, target: f64) -> f64 {
    let ratio = |sr: f64| {
        let m = Material::new("trial", sr * 1000.0, 1000.0, "trial");
        definitions(body, &m).get(k).map_or(f64::NAN, |d| d.1)
    };
    let (mut lo, mut hi) = (1e6f64.ln(), 1e9f64.ln());
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid.exp()) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (0.5 * (lo + hi)).exp()
}

fn run() -> Vec<Check> {
    let mars = Body::mars();
    let whisker = Material::graphite_whisker();
    let defs = definitions(&mars, &whisker);
    let Some((k, (label, nearest))) = defs
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 .1 - 42.0).abs().total_cmp(&(b.1 .1 - 42.0).abs()))
    else {
        return vec![check("mass ratio", 42.0, f64::NAN, Tolerance::Absolute(0.5))];
    };
    let all: Vec<String> = defs.iter().map(|(l, r)| format!("{l}: {r:.1}")).collect();
    let needed = specific_strength_for(&mars, k, 42.0);
    let cited = whisker.strength_pa / whisker.density_kg_m3;
    let c = check(
        format!("mass ratio, graphite whiskers, sf = 1, nearest definition: {label}"),
        42.0,
        *nearest,
        Tolerance::Absolute(0.5),
    )
    .noted(format!(
        "every definition (graphite whiskers, sf = 1, Mars): {}. The nearest gives 42 with sigma/rho = \
         {:.2} MJ/kg, {:.1} % above the cited whiskers' {:.2} MJ/kg",
        all.join("; "),
        needed / 1e6,
        (needed / cited - 1.0) * 100.0,
        cited / 1e6
    ));
    if c.pass {
        return vec![c];
    }
    let gap = (nearest / 42.0 - 1.0) * 100.0;
    vec![c.unsupported(format!(
        "no definition gives 42 with the cited whisker data: the nearest ({label}) gives {nearest:.1} \
         ({gap:+.1} %); ref. 58's definitions and material data are not in the dissertation"
    ))]
}
