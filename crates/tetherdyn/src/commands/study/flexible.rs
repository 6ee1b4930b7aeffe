//! `study --model flexible`: one-at-a-time studies with the flexible tether; every row is a
//! flexible map over the IP grid ([`tetherdyn_analysis::flexible::study`]) with the dumbbell
//! study's columns, then the end masses, the largest tension and the dumbbell's AD/PFD of the
//! same mission on the same grid.

use crate::args::flexible::refuse_dumbbell_numerics;
use crate::output::{csv_bytes, num, num_sig, short, OutputGuard};
use crate::progress::bar;
use crate::units::Dim;
use crate::{errln, input_bail, outln};
use anyhow::Result;
use tetherdyn_analysis::flexible::{self as flexible_lib, FlexParameter};
use tetherdyn_analysis::formats::{flex_study_row, FlexStudyCsvRow};
use tetherdyn_analysis::short::sweep::SweepOptions;

/// `study --model flexible`.
pub fn study(args: super::Args) -> Result<()> {
    crate::output::check_given(args.out.as_deref())?;
    refuse_dumbbell_numerics(&args.num)?;
    if args.table_2_1 {
        input_bail!(
            "table-2-1: the dumbbell's published table (mbar only); with --model flexible give --vary-* lists around a mission with mass-a and mass-b"
        );
    }
    if args.vary_mass.is_some() {
        input_bail!(
            "vary-mass: the flexible model varies an end mass: give --vary-mass-a or --vary-mass-b (mbar = ma mb/(ma+mb) follows)"
        );
    }
    let grid = args.ips.grid()?;
    let (base, note) = args.mission.input_with(|m| args.flex.fill(m))?;
    if base.law.as_deref() == Some("feedback") {
        input_bail!("law: study supports the constant and quadratic laws");
    }
    // The base mission's own errors first, without a list's name.
    flexible_lib::resolve_mission(&base)?;
    let mut vary = Vec::new();
    for (flag, p, dim) in [
        (&args.vary_tension, FlexParameter::Tension, Dim::Force),
        (&args.vary_mass_a, FlexParameter::MassA, Dim::Mass),
        (&args.vary_mass_b, FlexParameter::MassB, Dim::Mass),
        (&args.vary_speed, FlexParameter::Speed, Dim::Speed),
        (&args.vary_altitude, FlexParameter::Altitude, Dim::Length),
        (&args.vary_length, FlexParameter::Length, Dim::Length),
    ] {
        if let Some(t) = flag {
            vary.push((p, super::list(&p.flag(), t, dim)?));
        }
    }
    if vary.is_empty() {
        input_bail!(
            "study: give at least one --vary-tension/-mass-a/-mass-b/-speed/-altitude/-length list (--model flexible)"
        );
    }
    let mut cases = flexible_lib::one_at_a_time(&base, &vary)?;
    for (_, fm) in &mut cases {
        if let Some(v) = args.num.rtol {
            fm.input.rtol = v;
        }
        if let Some(v) = args.num.atol {
            fm.input.atol = v;
        }
        fm.input.validate()?;
    }
    if let Some(note) = note {
        errln!("{note}")?;
    }
    args.num.install_threads()?;
    let n_ips = grid.points().len();
    let pb = bar((n_ips * cases.len()) as u64, args.json, "study", "IPs");
    let res = flexible_lib::study(&cases, &grid, &SweepOptions::default(), &|k| pb.inc(k as u64))?;
    pb.finish_and_clear();
    let rows: Vec<FlexStudyCsvRow> = res.iter().map(flex_study_row).collect();
    let failed: usize = rows.iter().map(|r| r.failed).sum();
    let first = rows
        .iter()
        .find(|r| r.failed > 0)
        .map(|r| {
            format!(
                "the mission T0 = {} mN, ma = {} kg, mb = {} kg, L'0 = {} m/s",
                r.tension_mn, r.mass_a_kg, r.mass_b_kg, r.speed_ms
            )
        })
        .unwrap_or_default();
    args.num.check_failures(failed, rows.len() * n_ips, &first)?;
    let dnf: usize = rows.iter().map(|r| r.did_not_finish).sum();
    if dnf > 0 {
        errln!(
            "warning: {dnf} flexible IP runs did not finish within max-duration {} s: they are in no band and count in AD at their length then; raise --max-duration",
            cases[0].1.input.max_duration_s
        )?;
    }
    let mut out = OutputGuard::create(args.out.as_deref(), "study")?;
    let dir = out.dir().to_path_buf();
    out.write("study.csv", &csv_bytes(&rows)?)?;
    out.commit();
    if args.json {
        outln!("{}", serde_json::to_string(&rows)?)?;
        return Ok(());
    }
    let fm = &cases[0].1;
    outln!(
        "constants {}",
        tetherdyn_analysis::mission::body_constants(&fm.input.body, false)
    )?;
    outln!(
        "model     flexible, {} segments, law {} ({} IPs each; dumbbell: the same mission with mbar)",
        fm.input.segments,
        fm.short.law.name(),
        n_ips
    )?;
    outln!(
        "varied    T0 mN   ma kg   mb kg  mbar kg  L'0 m/s   h km  Lf km |    T~0   L~'0 |   AD %  PFD % | dumbbell AD %  PFD % | max T N  DNF"
    )?;
    for r in &rows {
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
