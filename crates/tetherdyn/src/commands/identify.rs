//! `tetherdyn identify`: choose design parameters for a new mission from operating ranges
//! (§2.4.2). Prints the nondimensional ranges the operating ranges span, the AD/PFD sub-grid over
//! them (Fig. 2.23), the region meeting the target and concrete dimensional designs ranked by
//! margin, each verified by a direct run (definitions in [`tetherdyn_analysis::short::design`]).

use crate::args::mission::{fmt_num, DeployerArgs, MissionArgs};
use crate::args::num::{IpArgs, NumArgs};
use crate::args::ranges::RangeArgs;
use crate::design_tables::{print_subgrid, subgrid_csv, RangesOut};
use crate::grid_store::failures;
use crate::outln;
use crate::output::OutputArgs;
use crate::output::{num, num_sig, short};
use crate::output::{out_dir, write_atomic};
use crate::progress::Bars;
use anyhow::Result;
use serde::Serialize;
use std::path::PathBuf;
use tetherdyn_analysis::api::identify::{Report, Request};
use tetherdyn_analysis::api::{self, Cancel, Control};
use tetherdyn_analysis::short::design::{Deployer, SubGrid, Target};
use tetherdyn_figures::figures::deployment_maps;
use tetherdyn_figures::heatmap::{subgrid_figures, Mark};

/// Flags of `tetherdyn identify`.
#[derive(clap::Args)]
pub struct Args {
    /// Orbital altitude h [default: 1200km, the §2.4.2 mission; or the mission file's].
    #[arg(
        long,
        value_name = "LENGTH",
        help_heading = "Mission",
        allow_hyphen_values = true
    )]
    pub altitude: Option<String>,
    /// Total tether length Lf [default: 3km; or the mission file's].
    #[arg(
        long,
        value_name = "LENGTH",
        help_heading = "Mission",
        allow_hyphen_values = true
    )]
    pub length: Option<String>,
    /// Physical constants: earth (default) or mantri2007.
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::CONSTANTS), value_name = "SET", help_heading = "Mission")]
    pub constants: Option<String>,
    /// Take h, Lf, the constants and the deployer law from a mission file (flags override); its
    /// T0, mbar and L'0 are evaluated and reported as the file's design.
    #[arg(long, value_name = "FILE.toml", help_heading = "Mission")]
    pub mission: Option<PathBuf>,
    // The deployer law, as for `design` and `map` (`--law quadratic --friction-k 0.003`; here
    // `--friction-k` alone implies the quadratic law); identify takes constant and quadratic.
    #[command(flatten)]
    pub deployer: DeployerArgs,
    #[command(flatten)]
    pub ranges: RangeArgs,
    /// Sub-grid points per axis (T~0 rows and L~'0 columns) [default: 15].
    #[arg(long, value_name = "N", help_heading = "Sub-grid")]
    pub subgrid_points: Option<usize>,
    /// Number of designs to report [default: 5].
    #[arg(long, value_name = "N", help_heading = "Sub-grid")]
    pub designs: Option<usize>,
    #[command(flatten)]
    pub ips: IpArgs,
    #[command(flatten)]
    pub num: NumArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Serialize)]
struct DesignOut {
    rank: usize,
    tension_mn: f64,
    mass_kg: f64,
    speed_ms: f64,
    nd_tension: f64,
    nd_speed: f64,
    ad: f64,
    pfd: f64,
    margin: f64,
    meets_target: bool,
}

#[derive(Serialize)]
struct FileDesignOut {
    tension_mn: f64,
    mass_kg: f64,
    speed_ms: f64,
    nd_tension: f64,
    nd_speed: f64,
    ad: f64,
    pfd: f64,
    meets_target: bool,
}

/// The best sub-grid point found (highest target metric), realised and run directly.
#[derive(Serialize)]
struct BestOut {
    tension_mn: f64,
    mass_kg: f64,
    speed_ms: f64,
    nd_tension: f64,
    nd_speed: f64,
    ad: f64,
    pfd: f64,
    meets_target: bool,
    /// AD and PFD of the sub-grid point itself.
    grid_ad: f64,
    grid_pfd: f64,
}

#[derive(Serialize)]
struct RegionPoint {
    nd_tension: f64,
    nd_speed: f64,
}

#[derive(Serialize)]
struct IdentifyOut<'a> {
    altitude_km: f64,
    length_km: f64,
    constants: &'a str,
    deployer: Deployer,
    target: Target,
    ranges: RangesOut,
    nd_tension_range: [f64; 2],
    nd_speed_range: [f64; 2],
    subgrid: &'a SubGrid,
    n_meeting: usize,
    region: Vec<RegionPoint>,
    designs: Vec<DesignOut>,
    rejected_on_verification: usize,
    /// The best sub-grid point, whether or not any design meets the target.
    best: BestOut,
    file_design: Option<FileDesignOut>,
    runtime_s: f64,
}

/// k in N s^2/m^2 with 6 significant digits (k is typically 1e-3).
fn fmt_k(k: f64) -> String {
    crate::output::sig_trimmed(k, 6)
}

/// Runs the subcommand: the flags to the command layer's request
/// ([`tetherdyn_analysis::api::identify`]), then the files and the report.
pub fn run(args: Args) -> Result<()> {
    crate::output::check_given(args.output.out.as_deref())?;
    // The mission file (if any) supplies h, Lf, constants, the law and its own design; the law
    // flags are resolved exactly as for `design` (flags over the file).
    let margs = MissionArgs {
        mission: args.mission.clone(),
        deployer: args.deployer.clone(),
        ..MissionArgs::default()
    };
    let req = Request {
        mission: margs.flags()?,
        file: args.mission.clone(),
        altitude: args.altitude.clone(),
        length: args.length.clone(),
        constants: args.constants.clone(),
        ranges: args.ranges.request(),
        subgrid_points: args.subgrid_points,
        designs: args.designs,
        ip_grid: args.ips.grid()?,
        options: args.num.options()?,
        failures: failures(args.num.keep_going),
        maps: true,
    };
    args.num.install_threads()?;
    let shown = Bars::new(args.output.json);
    let rep = api::identify::run(&req, &Control::new(Cancel::new(), &shown))?;
    let dir = out_dir(args.output.out.as_deref(), "identify")?;
    let written = write_figures(&dir, &rep, args.output.svg)?;
    let out = identify_out(&rep);
    write_atomic(
        &dir.join("identify.json"),
        serde_json::to_string_pretty(&out)?.as_bytes(),
    )?;
    if args.output.json {
        outln!("{}", serde_json::to_string(&out)?)?;
        return Ok(());
    }
    print_head(&rep)?;
    outln!()?;
    print_subgrid(&rep.identify.subgrid, &rep.input.target)?;
    outln!()?;
    print_region(&rep)?;
    outln!()?;
    print_designs(&rep, &out)?;
    outln!()?;
    outln!("runtime   {} s", num(rep.runtime_s, 2))?;
    outln!(
        "wrote     {}/identify.json, subgrid.csv, subgrid_ad.png, subgrid_pfd.png{}{}",
        dir.display(),
        if written.is_empty() { "" } else { ", " },
        written.join(", ")
    )?;
    Ok(())
}

/// Writes subgrid.csv, the sub-grid figures and the deployment maps of the best design and the
/// file's design; returns the maps' file names.
fn write_figures(dir: &std::path::Path, rep: &Report, svg: bool) -> Result<Vec<&'static str>> {
    let r = &rep.identify;
    let (altitude_m, length_m) = (rep.input.altitude_m, rep.input.length_m);
    write_atomic(&dir.join("subgrid.csv"), &subgrid_csv(&r.subgrid)?)?;
    let mut marks: Vec<Mark> = r
        .designs
        .iter()
        .enumerate()
        .map(|(i, d)| Mark {
            nd_speed: d.grid_nd_speed,
            nd_tension: d.grid_nd_tension,
            label: format!("#{}", i + 1),
        })
        .collect();
    if let Some(e) = &rep.file_design {
        marks.push(Mark {
            nd_speed: e.nd_speed,
            nd_tension: e.nd_tension,
            label: "file".into(),
        });
    }
    let nr = r.nd_ranges;
    let title = format!(
        "Identification: h={} km, Lf={} km; T~0 in [{:.3}, {:.3}], L~'0 in [{:.4}, {:.4}]",
        fmt_num(altitude_m / 1e3),
        fmt_num(length_m / 1e3),
        nr.nd_tension.min,
        nr.nd_tension.max,
        nr.nd_speed.min,
        nr.nd_speed.max
    );
    subgrid_figures(dir, "subgrid", &r.subgrid, &title, &marks, svg)?;
    let mut written = Vec::new();
    if let (Some(best), Some(sw)) = (r.designs.first(), &rep.best_sweep) {
        deployment_maps(
            dir,
            "best_design",
            sw,
            &format!(
                "Design #1: T0={} mN, mbar={} kg, L'0={} m/s (L~'0={:.3}, T~0={:.3})",
                fmt_num(best.tension_n * 1e3),
                fmt_num(best.mass_kg),
                fmt_num(best.speed_m_s),
                best.verified.nd_speed,
                best.verified.nd_tension
            ),
            svg,
        )?;
        written.push("best_design_map.png");
    }
    if let (Some(e), Some(sw)) = (&rep.file_design, &rep.file_sweep) {
        deployment_maps(
            dir,
            "file_design",
            sw,
            &format!(
                "Mission file design: T0={} mN, mbar={} kg, L'0={} m/s (L~'0={:.3}, T~0={:.3})",
                fmt_num(e.mission.tension_n * 1e3),
                fmt_num(e.mission.mass_kg),
                fmt_num(e.mission.speed_m_s),
                e.nd_speed,
                e.nd_tension
            ),
            svg,
        )?;
        written.push("file_design_map.png");
    }
    Ok(written)
}

/// identify.json and `--json`.
fn identify_out(rep: &Report) -> IdentifyOut<'_> {
    let r = &rep.identify;
    let nr = r.nd_ranges;
    let designs: Vec<DesignOut> = r
        .designs
        .iter()
        .enumerate()
        .map(|(i, d)| DesignOut {
            rank: i + 1,
            tension_mn: d.tension_n * 1e3,
            mass_kg: d.mass_kg,
            speed_ms: d.speed_m_s,
            nd_tension: d.verified.nd_tension,
            nd_speed: d.verified.nd_speed,
            ad: d.verified.ad,
            pfd: d.verified.pfd,
            margin: d.margin,
            meets_target: d.verified.meets,
        })
        .collect();
    IdentifyOut {
        altitude_km: rep.input.altitude_m / 1e3,
        length_km: rep.input.length_m / 1e3,
        constants: &rep.constants,
        deployer: rep.input.deployer,
        target: rep.input.target,
        ranges: RangesOut::from(&rep.input.ranges),
        nd_tension_range: [nr.nd_tension.min, nr.nd_tension.max],
        nd_speed_range: [nr.nd_speed.min, nr.nd_speed.max],
        subgrid: &r.subgrid,
        n_meeting: r.n_meeting,
        region: r
            .subgrid
            .points
            .iter()
            .filter(|p| p.meets)
            .map(|p| RegionPoint {
                nd_tension: p.nd_tension,
                nd_speed: p.nd_speed,
            })
            .collect(),
        designs,
        rejected_on_verification: r.rejected_on_verification,
        best: BestOut {
            tension_mn: r.best.tension_n * 1e3,
            mass_kg: r.best.mass_kg,
            speed_ms: r.best.speed_m_s,
            nd_tension: r.best.verified.nd_tension,
            nd_speed: r.best.verified.nd_speed,
            ad: r.best.verified.ad,
            pfd: r.best.verified.pfd,
            meets_target: r.best.verified.meets,
            grid_ad: r.best.grid.ad,
            grid_pfd: r.best.grid.pfd,
        },
        file_design: rep.file_design.as_ref().map(|e| FileDesignOut {
            tension_mn: e.mission.tension_n * 1e3,
            mass_kg: e.mission.mass_kg,
            speed_ms: e.mission.speed_m_s,
            nd_tension: e.nd_tension,
            nd_speed: e.nd_speed,
            ad: e.ad,
            pfd: e.pfd,
            meets_target: e.meets,
        }),
        runtime_s: rep.runtime_s,
    }
}

/// Prints the mission, the constants, the ranges and their nondimensional box.
fn print_head(rep: &Report) -> Result<()> {
    let ranges = &rep.input.ranges;
    let nr = rep.identify.nd_ranges;
    let law = match rep.input.deployer {
        Deployer::Constant => "constant".to_string(),
        Deployer::Quadratic { k_n_s2_per_m2 } => {
            format!("quadratic (k = {} N s^2/m^2)", fmt_k(k_n_s2_per_m2))
        }
    };
    outln!(
        "mission   h = {} km, Lf = {} km, deployer {law}",
        fmt_num(rep.input.altitude_m / 1e3),
        fmt_num(rep.input.length_m / 1e3),
    )?;
    outln!("constants {}", rep.constants_line)?;
    outln!(
        "ranges    T0 [{}, {}] mN, mbar [{}, {}] kg, L'0 [{}, {}] m/s",
        fmt_num(ranges.tension_n.min * 1e3),
        fmt_num(ranges.tension_n.max * 1e3),
        fmt_num(ranges.mass_kg.min),
        fmt_num(ranges.mass_kg.max),
        fmt_num(ranges.speed_m_s.min),
        fmt_num(ranges.speed_m_s.max)
    )?;
    outln!(
        "nondim    T~0 in [{}, {}], L~'0 in [{}, {}]",
        num_sig(nr.nd_tension.min, 4, 3),
        num_sig(nr.nd_tension.max, 4, 3),
        num_sig(nr.nd_speed.min, 4, 3),
        num_sig(nr.nd_speed.max, 4, 3)
    )?;
    Ok(())
}

/// Prints the region of the sub-grid meeting the target.
fn print_region(rep: &Report) -> Result<()> {
    let target = &rep.input.target;
    let region: Vec<_> = rep.identify.subgrid.points.iter().filter(|p| p.meets).collect();
    if region.is_empty() {
        outln!(
            "region    no sub-grid point meets {} >= {} %",
            target.name(),
            short(target.percent())
        )?;
    } else {
        let (tmin, tmax) = region
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.nd_tension), b.max(p.nd_tension))
            });
        let (vmin, vmax) = region
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.nd_speed), b.max(p.nd_speed))
            });
        outln!(
            "region    {} of {} sub-grid points meet {} >= {} % (T~0 {}..{}, L~'0 {}..{})",
            region.len(),
            rep.identify.subgrid.points.len(),
            target.name(),
            short(target.percent()),
            num_sig(tmin, 3, 3),
            num_sig(tmax, 3, 3),
            num_sig(vmin, 3, 3),
            num_sig(vmax, 3, 3)
        )?;
    }
    Ok(())
}

/// Prints the designs (or the best point when none meets the target) and the file's design.
fn print_designs(rep: &Report, out: &IdentifyOut) -> Result<()> {
    let target = &rep.input.target;
    if out.designs.is_empty() {
        let b = &out.best;
        outln!(
            "designs   no design within the ranges meets {} >= {} %{}",
            target.name(),
            short(target.percent()),
            if rep.identify.n_meeting > 0 {
                " (the sub-grid points that do lost it when rounded to a dimensional design)"
            } else {
                ""
            }
        )?;
        outln!(
            "best      AD {} %, PFD {} % at T0={} mN, mbar={} kg, L'0={} m/s (L~'0 = {}, T~0 = {}; direct run)",
            num_sig(b.ad, 2, 2),
            num(b.pfd, 2),
            fmt_num(b.tension_mn),
            fmt_num(b.mass_kg),
            fmt_num(b.speed_ms),
            num_sig(b.nd_speed, 4, 3),
            num_sig(b.nd_tension, 4, 3)
        )?;
    } else {
        outln!(
            "designs (ranked by margin = normalised distance to the nearest failing sub-grid point; verified):"
        )?;
        outln!(
            "{:>4} {:>10} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>7}",
            "rank",
            "T0 (mN)",
            "mbar (kg)",
            "L'0 (m/s)",
            "L~'0",
            "T~0",
            "AD (%)",
            "PFD (%)",
            "margin"
        )?;
        for d in &out.designs {
            outln!(
                "{:>4} {:>10} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>7}",
                d.rank,
                num_sig(d.tension_mn, 2, 3),
                num_sig(d.mass_kg, 3, 3),
                num_sig(d.speed_ms, 3, 3),
                num_sig(d.nd_speed, 4, 3),
                num_sig(d.nd_tension, 4, 3),
                num_sig(d.ad, 2, 2),
                num(d.pfd, 2),
                num(d.margin, 4)
            )?;
        }
    }
    if rep.identify.rejected_on_verification > 0 {
        outln!(
            "({} candidates dropped: their rounded dimensional design missed the target in a direct run)",
            rep.identify.rejected_on_verification
        )?;
    }
    if let Some(f) = &out.file_design {
        outln!(
            "file      T0={} mN, mbar={} kg, L'0={} m/s at (L~'0 = {}, T~0 = {}): AD {} %, PFD {} % ({})",
            fmt_num(f.tension_mn),
            fmt_num(f.mass_kg),
            fmt_num(f.speed_ms),
            num_sig(f.nd_speed, 4, 3),
            num_sig(f.nd_tension, 4, 3),
            num_sig(f.ad, 2, 2),
            num(f.pfd, 2),
            if f.meets_target {
                "meets the target"
            } else {
                "misses the target"
            }
        )?;
    }
    Ok(())
}
