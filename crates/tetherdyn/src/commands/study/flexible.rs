//! `study --model flexible`: one-at-a-time studies with the flexible tether; every row is a
//! flexible map over the IP grid (`tetherdyn_analysis::api::study`, [`tetherdyn_analysis::flexible::study`]) with the dumbbell
//! study's columns, then the end masses, the largest tension and the dumbbell's AD/PFD of the
//! same mission on the same grid.

use crate::args::flexible::refuse_dumbbell_numerics;
use crate::outln;
use crate::output::{num, num_sig, short};
use crate::progress::Bars;
use anyhow::Result;
use tetherdyn_analysis::api::study::Rows;
use tetherdyn_analysis::api::{self, Cancel, Control};

/// `study --model flexible`.
pub fn study(args: super::Args) -> Result<()> {
    crate::output::check_given(args.out.as_deref())?;
    refuse_dumbbell_numerics(&args.num)?;
    let req = args.request(true)?;
    args.num.install_threads()?;
    let shown = Bars::new(args.json);
    let rep = api::study::run(&req, &Control::new(Cancel::new(), &shown))?;
    let (Rows::Flexible(rows), Some(head)) = (&rep.rows, &rep.flexible) else {
        unreachable!("the flexible study has the flexible rows")
    };
    let dir = super::write_rows(&args, &rep.rows)?;
    if args.json {
        outln!("{}", serde_json::to_string(&rows)?)?;
        return Ok(());
    }
    outln!("constants {}", rep.constants)?;
    outln!(
        "model     flexible, {} segments, law {} ({} IPs each; dumbbell: the same mission with mbar)",
        head.segments,
        head.law,
        rep.ips
    )?;
    outln!(
        "varied    T0 mN   ma kg   mb kg  mbar kg  L'0 m/s   h km  Lf km |    T~0   L~'0 |   AD %  PFD % | dumbbell AD %  PFD % | max T N  DNF"
    )?;
    for r in rows {
        outln!(
            "{:<8} {:>6} {:>7} {:>7} {:>8} {:>8} {:>6} {:>6} | {:>6} {:>6} | {:>6} {:>6} | {:>13} {:>6} | {:>7} {:>4}",
            r.varied,
            short(r.tension_mn),
            short(r.mass_a_kg),
            short(r.mass_b_kg),
            num_sig(r.mass_kg, 3, 4),
            short(r.speed_ms),
            short(r.altitude_km),
            short(r.length_km),
            num_sig(r.nd_tension, 3, 3),
            num_sig(r.nd_speed, 3, 3),
            num_sig(r.ad, 2, 2),
            num(r.pfd, 2),
            num_sig(r.dumbbell_ad, 2, 2),
            num(r.dumbbell_pfd, 2),
            num_sig(r.max_tension_n, 3, 3),
            r.did_not_finish
        )?;
    }
    outln!("wrote {}/study.csv", dir.display())?;
    Ok(())
}
