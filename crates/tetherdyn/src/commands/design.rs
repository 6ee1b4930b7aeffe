//! `tetherdyn design`: adjust a given mission until it meets a deployment target (§2.4.1).
//!
//! Prints the mission's nondimensional point and its AD/PFD (direct run), a zoomed AD/PFD
//! sub-grid around it (Figs. 2.16–2.17), and recommendations — for L'0 (raise), T0 (lower) and
//! mbar (raise) the smallest change inside the operating range that meets the target, found by
//! bisection on direct runs, then the best combined change (see
//! [`tetherdyn_analysis::short::design`] for the definitions). Writes the sub-grid figures and the
//! deployment maps before and after each change (Figs. 2.20–2.22).

use crate::args::mission::{fmt_num, MissionArgs};
use crate::args::num::{IpArgs, NumArgs};
use crate::args::ranges::RangeArgs;
use crate::design_tables::{print_subgrid, shown, subgrid_csv, RangesOut};
use crate::grid_store::failures;
use crate::outln;
use crate::output::OutputArgs;
use crate::output::{num, num_sig, out_dir, short, write_atomic};
use crate::progress::Bars;
use anyhow::Result;
use serde::Serialize;
use tetherdyn_analysis::api::design::{Report, Request};
use tetherdyn_analysis::api::{self, Cancel, Control};
use tetherdyn_analysis::short::design::{Evaluation, Parameter, Recommendation, SubGrid, Target};
use tetherdyn_figures::figures::deployment_maps;
use tetherdyn_figures::heatmap::{subgrid_figures, Mark};
use tetherdyn_models::short::{DimMission, TensionLaw};

/// What `design --help` says about the search (the assumption behind the bisection).
const SEARCH_HELP: &str = "\
Search: raising L'0, lowering T0 and raising mbar are the favourable moves. The bisection ASSUMES
that the target metric (PFD, or AD with --target-ad) does not decrease along each of them
(monotonicity); that is what lets it find the smallest change. The assumption is checked, not
trusted: each single-parameter bracket is sampled at 9 points before bisecting, and every run
along it and along each ray of the combined search is tested for a decrease, reported as a
WARNING (JSON: monotone = false). Every AD and PFD printed is a direct run over all IPs.";

/// Flags of `tetherdyn design`.
#[derive(clap::Args)]
#[command(after_help = SEARCH_HELP)]
pub struct Args {
    #[command(flatten)]
    pub mission: MissionArgs,
    #[command(flatten)]
    pub ranges: RangeArgs,
    /// Zoom of the sub-grid: T~0 and L~'0 from x/F to x*F around the mission's point [default: 1.25].
    #[arg(long, value_name = "F", help_heading = "Sub-grid")]
    pub zoom: Option<f64>,
    /// Points per axis of the zoomed sub-grid (odd keeps the mission at the centre) [default: 9].
    #[arg(long, value_name = "N", help_heading = "Sub-grid")]
    pub subgrid_points: Option<usize>,
    #[command(flatten)]
    pub ips: IpArgs,
    #[command(flatten)]
    pub num: NumArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// A parameter change in display units.
#[derive(Serialize)]
pub struct ChangeOut {
    pub parameter: &'static str,
    pub from: f64,
    pub to: f64,
    pub unit: &'static str,
    /// |to - from| / operating-range width.
    pub normalised: f64,
}

/// One recommendation in `--json` and design.json.
#[derive(Serialize)]
pub struct RecommendationOut {
    /// "speed", "tension", "mass" or "combined".
    pub parameter: &'static str,
    /// Single parameter: current value. Combined: 0 (the normalised change starts at zero).
    pub from: f64,
    /// Single parameter: recommended value (the range end when not reachable). Combined: the
    /// normalised length of the change.
    pub to: f64,
    /// "m/s", "mN", "kg", or "normalised" for combined.
    pub unit: &'static str,
    /// AD and PFD of the direct run at `to` (all `changes` for combined).
    pub ad: f64,
    pub pfd: f64,
    pub reachable: bool,
    pub nd_speed: f64,
    pub nd_tension: f64,
    pub normalised_change: f64,
    /// Every parameter changed, in display units.
    pub changes: Vec<ChangeOut>,
    /// AD and PFD one bisection tolerance short of the change (fails the target), when bisected.
    pub just_short_ad: Option<f64>,
    pub just_short_pfd: Option<f64>,
    /// Monotonicity check: along the single-parameter bracket, or along the rays of the
    /// combined search (None: not checked, e.g. no search was needed).
    pub monotone: Option<bool>,
    pub evaluations: usize,
    pub note: String,
}

impl RecommendationOut {
    pub fn from(r: &Recommendation) -> Self {
        let changes: Vec<ChangeOut> = r
            .changes
            .iter()
            .map(|c| {
                let (from, unit) = shown(c.parameter, c.from_si);
                ChangeOut {
                    parameter: c.parameter.as_str(),
                    from,
                    to: shown(c.parameter, c.to_si).0,
                    unit,
                    normalised: c.normalised,
                }
            })
            .collect();
        let (from, to, unit) = if r.parameter == Parameter::Combined {
            (0.0, r.normalised_change, "normalised")
        } else {
            let c = &changes[0];
            (c.from, c.to, c.unit)
        };
        RecommendationOut {
            parameter: r.parameter.as_str(),
            from,
            to,
            unit,
            ad: r.result.ad,
            pfd: r.result.pfd,
            reachable: r.reachable,
            nd_speed: r.result.nd_speed,
            nd_tension: r.result.nd_tension,
            normalised_change: r.normalised_change,
            changes,
            just_short_ad: r.just_short.as_ref().map(|e| e.ad),
            just_short_pfd: r.just_short.as_ref().map(|e| e.pfd),
            monotone: r.monotonicity.as_ref().map(|m| m.monotone),
            evaluations: r.evaluations,
            note: r.note.clone(),
        }
    }
}

/// `--json` and design.json.
#[derive(Serialize)]
struct DesignOut<'a> {
    label: &'a str,
    mission: &'a DimMission,
    law: TensionLaw,
    nd_speed: f64,
    nd_tension: f64,
    ad: f64,
    pfd: f64,
    did_not_finish: usize,
    target: Target,
    meets_target: bool,
    ranges: RangesOut,
    subgrid: &'a SubGrid,
    /// A 13 x 13 grid over the operating box (T~0 and L~'0 spanned by the ranges, stretched to
    /// include the mission).
    space_subgrid: &'a SubGrid,
    recommendations: Vec<RecommendationOut>,
    runtime_s: f64,
}

fn describe(e: &Evaluation) -> String {
    format!(
        "T0={} mN, mbar={} kg, L'0={} m/s",
        fmt_num(e.mission.tension_n * 1e3),
        fmt_num(e.mission.mass_kg),
        fmt_num(e.mission.speed_m_s)
    )
}

/// Runs the subcommand: the flags to the command layer's request
/// ([`tetherdyn_analysis::api::design`]), then the files and the report.
pub fn run(args: Args) -> Result<()> {
    crate::output::check_given(args.output.out.as_deref())?;
    let req = Request {
        mission: args.mission.flags()?,
        file: args.mission.mission.clone(),
        ranges: args.ranges.request(),
        zoom: args.zoom,
        subgrid_points: args.subgrid_points,
        ip_grid: args.ips.grid()?,
        options: args.num.options()?,
        failures: failures(args.num.keep_going),
        subgrids: true,
        maps: true,
    };
    args.num.install_threads()?;
    let shown = Bars::new(args.output.json);
    let rep = api::design::run(&req, &Control::new(Cancel::new(), &shown))?;
    let (sg, space) = match (&rep.subgrid, &rep.space) {
        (Some(a), Some(b)) => (a, b),
        _ => unreachable!("the CLI asks for the sub-grids"),
    };
    let dir = out_dir(args.output.out.as_deref(), "design")?;
    let written = write_figures(&dir, &rep, args.output.svg)?;
    let s = &rep.design.start;
    let out = DesignOut {
        label: &rep.label,
        mission: &rep.mission,
        law: rep.law,
        nd_speed: s.nd_speed,
        nd_tension: s.nd_tension,
        ad: s.ad,
        pfd: s.pfd,
        did_not_finish: s.did_not_finish,
        target: rep.target,
        meets_target: s.meets,
        ranges: RangesOut::from(&rep.ranges),
        subgrid: sg,
        space_subgrid: space,
        recommendations: rep
            .design
            .recommendations
            .iter()
            .map(RecommendationOut::from)
            .collect(),
        runtime_s: rep.runtime_s,
    };
    write_atomic(
        &dir.join("design.json"),
        serde_json::to_string_pretty(&out)?.as_bytes(),
    )?;
    if args.output.json {
        outln!("{}", serde_json::to_string(&out)?)?;
        return Ok(());
    }
    print_head(&rep)?;
    outln!()?;
    print_subgrid(sg, &rep.target)?;
    outln!()?;
    print_recommendations(&rep, &out.recommendations)?;
    outln!()?;
    outln!("runtime   {} s", num(rep.runtime_s, 2))?;
    outln!(
        "wrote     {}/design.json, subgrid.csv, subgrid_ad.png, subgrid_pfd.png, space_ad.png, space_pfd.png, {}",
        dir.display(),
        written.join(", ")
    )?;
    Ok(())
}

/// Writes subgrid.csv, the sub-grid and operating-box figures and the deployment maps; returns
/// the maps' file names.
fn write_figures(dir: &std::path::Path, rep: &Report, svg: bool) -> Result<Vec<String>> {
    let (Some(sg), Some(space)) = (&rep.subgrid, &rep.space) else {
        return Ok(Vec::new());
    };
    let s = &rep.design.start;
    write_atomic(&dir.join("subgrid.csv"), &subgrid_csv(sg)?)?;
    let mut marks = vec![Mark {
        nd_speed: s.nd_speed,
        nd_tension: s.nd_tension,
        label: "mission".into(),
    }];
    for r in rep.design.recommendations.iter().filter(|r| r.reachable) {
        marks.push(Mark {
            nd_speed: r.result.nd_speed,
            nd_tension: r.result.nd_tension,
            label: r.parameter.as_str().into(),
        });
    }
    let zoom = rep.zoom;
    let title = format!(
        "Sub-grid around (L~'0 = {:.3}, T~0 = {:.3}), x/{zoom}..x*{zoom}",
        s.nd_speed, s.nd_tension
    );
    subgrid_figures(dir, "subgrid", sg, &title, &marks, svg)?;
    subgrid_figures(
        dir,
        "space",
        space,
        &format!(
            "Operating box at h={} km, Lf={} km, with the mission and the reachable changes",
            fmt_num(rep.mission.altitude_m / 1e3),
            fmt_num(rep.mission.length_m / 1e3)
        ),
        &marks,
        svg,
    )?;
    let mut written = Vec::new();
    if let Some(before) = &rep.before {
        deployment_maps(
            dir,
            "before",
            before,
            &format!(
                "Before: {} (L~'0={:.3}, T~0={:.3})",
                describe(s),
                s.nd_speed,
                s.nd_tension
            ),
            svg,
        )?;
        written.push("before_map.png".to_string());
    }
    for (k, sw) in &rep.after {
        let r = &rep.design.recommendations[*k];
        let what = if r.reachable {
            "After"
        } else {
            "Range end (not reachable)"
        };
        let base = format!("after_{}", r.parameter.as_str());
        deployment_maps(
            dir,
            &base,
            sw,
            &format!(
                "{what}, {}: {} (L~'0={:.3}, T~0={:.3})",
                r.parameter.as_str(),
                describe(&r.result),
                r.result.nd_speed,
                r.result.nd_tension
            ),
            svg,
        )?;
        written.push(format!("{base}_map.png"));
    }
    Ok(written)
}

/// Prints the mission, its point, its AD and PFD, the target and the ranges.
fn print_head(rep: &Report) -> Result<()> {
    let s = &rep.design.start;
    let (target, ranges) = (&rep.target, &rep.ranges);
    outln!("mission   {}", rep.label)?;
    outln!("constants {}", rep.constants)?;
    outln!(
        "point     (L~'0 = {}, T~0 = {})",
        num_sig(s.nd_speed, 4, 3),
        num_sig(s.nd_tension, 4, 3)
    )?;
    outln!("AD        {} %", num_sig(s.ad, 2, 2))?;
    outln!("PFD       {} %", num(s.pfd, 2))?;
    outln!(
        "target    {} >= {} %: {}",
        target.name(),
        short(target.percent()),
        if s.meets { "met" } else { "not met" }
    )?;
    outln!(
        "ranges    T0 [{}, {}] mN, mbar [{}, {}] kg, L'0 [{}, {}] m/s",
        fmt_num(ranges.tension_n.min * 1e3),
        fmt_num(ranges.tension_n.max * 1e3),
        fmt_num(ranges.mass_kg.min),
        fmt_num(ranges.mass_kg.max),
        fmt_num(ranges.speed_m_s.min),
        fmt_num(ranges.speed_m_s.max)
    )?;
    Ok(())
}

/// Prints the recommendations, each verified by a direct run.
fn print_recommendations(rep: &Report, outs: &[RecommendationOut]) -> Result<()> {
    let s = &rep.design.start;
    let ranges = &rep.ranges;
    outln!("recommendations (each verified by a direct run):")?;
    for (r, o) in rep.design.recommendations.iter().zip(outs) {
        let what = match r.parameter {
            Parameter::Speed => "raise L'0",
            Parameter::Tension => "lower T0",
            Parameter::Mass => "raise mbar",
            Parameter::Combined => "combined",
        };
        let change = o
            .changes
            .iter()
            .map(|c| {
                format!(
                    "{} {} -> {} {}",
                    c.parameter,
                    fmt_num(c.from),
                    fmt_num(c.to),
                    c.unit
                )
            })
            .collect::<Vec<_>>()
            .join(", ");
        let moved = o.changes.iter().any(|c| c.to != c.from);
        if r.reachable && !moved {
            outln!(
                "  {what:<11} {}  (AD {} %, PFD {} %)",
                r.note,
                num_sig(o.ad, 2, 2),
                num(o.pfd, 2)
            )?;
        } else if r.reachable {
            outln!(
                "  {what:<11} {change}  => AD {} %, PFD {} % at (L~'0 = {}, T~0 = {})",
                num_sig(o.ad, 2, 2),
                num(o.pfd, 2),
                num_sig(o.nd_speed, 3, 3),
                num_sig(o.nd_tension, 3, 3)
            )?;
            if let Some(near) = &r.just_short {
                let label = if near.mission == s.mission {
                    "the start (outside the range) fails"
                } else {
                    "one tolerance short"
                };
                outln!(
                    "              {label}: AD {} %, PFD {} %",
                    num_sig(near.ad, 2, 2),
                    num(near.pfd, 2)
                )?;
            }
        } else if moved {
            let one_point = r.parameter != Parameter::Combined
                && r.changes.iter().all(|c| match c.parameter {
                    Parameter::Speed => ranges.speed_m_s.width() == 0.0,
                    Parameter::Tension => ranges.tension_n.width() == 0.0,
                    _ => ranges.mass_kg.width() == 0.0,
                });
            let at = if one_point {
                "at the range's only value"
            } else {
                "at the range end"
            };
            outln!(
                "  {what:<11} not reachable within range: {at} ({change}) AD {} %, PFD {} %",
                num_sig(o.ad, 2, 2),
                num(o.pfd, 2)
            )?;
        } else {
            outln!("  {what:<11} {}", r.note)?;
        }
        if let Some(mono) = &r.monotonicity {
            outln!(
                "              monotonicity check on {} evaluations{}: {}",
                mono.values_si.len(),
                if r.parameter == Parameter::Combined {
                    " along the chosen ray"
                } else {
                    ""
                },
                if mono.monotone { "monotone" } else { "NOT monotone" }
            )?;
        }
    }
    Ok(())
}
