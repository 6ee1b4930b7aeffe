//! `tetherdyn study`: one-at-a-time parameter studies and the dissertation's Table 2.1; with
//! `--model flexible` the same studies with the flexible tether (docs/flexible.md).

mod flexible;

use crate::args::flexible::FlexArgs;
use crate::args::mission::{constants_body, constants_line, MissionArgs};
use crate::args::num::{IpArgs, NumArgs};
use crate::error::input;
use crate::input_bail;
use crate::outln;
use crate::output::{csv_bytes, OutputGuard};
use crate::output::{num, num_sig, short, signed};
use crate::units::Dim;
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::formats::{study_row, StudyCsvRow};
use tetherdyn_analysis::short::study::{
    check_cases, check_static_friction, one_at_a_time, run_study_braked, table_2_1_missions, vary_list,
    DimFriction, Parameter, TABLE_2_1,
};
use tetherdyn_models::short::TensionLaw;

/// Flags of `tetherdyn study`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub mission: MissionArgs,
    /// Run exactly the nine rows of Table 2.1 (h = 1200 km, Lf = 2.85 km) and compare with the
    /// published AD and PFD. Uses the dissertation's constants unless --constants is given.
    #[arg(long = "table-2-1", help_heading = "Study")]
    pub table_2_1: bool,
    /// Values of T0 to try, e.g. 50mN,75mN,100mN.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Study")]
    pub vary_tension: Option<String>,
    /// Values of mbar to try, e.g. 10kg,15kg,17.5kg.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Study")]
    pub vary_mass: Option<String>,
    /// Flexible model: values of the deployer side's mass ma to try, e.g. 500kg,900kg.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Study")]
    pub vary_mass_a: Option<String>,
    /// Flexible model: values of the end body's mass mb to try, e.g. 20kg,25kg.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Study")]
    pub vary_mass_b: Option<String>,
    /// Values of L'0 to try, e.g. 3m/s,4m/s,5m/s.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Study")]
    pub vary_speed: Option<String>,
    /// Values of h to try, e.g. 300km,1200km.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Study")]
    pub vary_altitude: Option<String>,
    /// Values of Lf to try, e.g. 1km,2.85km,10km.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true, help_heading = "Study")]
    pub vary_length: Option<String>,
    #[command(flatten)]
    pub ips: IpArgs,
    #[command(flatten)]
    pub flex: FlexArgs,
    #[command(flatten)]
    pub num: NumArgs,
    /// Output folder for study.csv (default: a new folder under ./runs/).
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Print a JSON array of rows on stdout instead of the table.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
}

/// A `--vary-*` list: the library's rule ([`vary_list`]).
fn list(field: &str, text: &str, dim: Dim) -> Result<Vec<f64>> {
    Ok(vary_list(field, text, dim)?)
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    args.flex.check_model()?;
    if args.flex.flexible() {
        return flexible::study(args);
    }
    args.flex.refuse_for_dumbbell()?;
    for (flag, given) in [
        ("vary-mass-a", args.vary_mass_a.is_some()),
        ("vary-mass-b", args.vary_mass_b.is_some()),
    ] {
        if given {
            input_bail!(
                "{flag}: only used by the flexible model (--model flexible); the dumbbell varies mbar with --vary-mass"
            );
        }
    }
    crate::output::check_given(args.out.as_deref())?;
    let grid = args.ips.grid()?;
    let mut opts = args.num.options()?;
    args.num.install_threads()?;
    let mut margs = args.mission.clone();
    if args.table_2_1 && margs.constants.is_none() {
        margs.constants = Some("mantri2007".into());
    }
    // The flexible model's flags go in too: the library refuses them for the dumbbell by name
    // (it takes --mass-a and --mass-b as mbar).
    let (i, note) = margs.input_with(|m| args.flex.fill(m))?;
    let m = MissionArgs::resolve_input(i, note)?;
    opts.brake = m.brake;
    let base = m
        .dim
        .clone()
        .ok_or_else(|| input("study: needs a dimensional mission (not nd-tension/nd-speed)"))?;
    let friction = match m.law {
        TensionLaw::Constant { .. } => DimFriction::Constant,
        TensionLaw::Quadratic { nd_k, .. } => DimFriction::Quadratic {
            k_n_s2_m2: nd_k * base.mass_kg / base.length_m,
        },
        TensionLaw::Feedback { .. } | TensionLaw::Reference { .. } => {
            input_bail!("law: study supports the constant, quadratic and barberpole laws")
        }
    };

    let mut vary = Vec::new();
    for (flag, p, dim, field) in [
        (&args.vary_tension, Parameter::Tension, Dim::Force, "vary-tension"),
        (&args.vary_mass, Parameter::Mass, Dim::Mass, "vary-mass"),
        (&args.vary_speed, Parameter::Speed, Dim::Speed, "vary-speed"),
        (
            &args.vary_altitude,
            Parameter::Altitude,
            Dim::Length,
            "vary-altitude",
        ),
        (&args.vary_length, Parameter::Length, Dim::Length, "vary-length"),
    ] {
        if let Some(t) = flag {
            vary.push((p, list(field, t, dim)?));
        }
    }
    if args.table_2_1 && !vary.is_empty() {
        input_bail!("table-2-1: cannot be combined with --vary-* flags");
    }

    let rows: Vec<StudyCsvRow> = if args.table_2_1 {
        let body = constants_body(args.mission.constants.as_deref().unwrap_or("mantri2007"))?;
        let missions = table_2_1_missions(&body);
        check_static_friction(m.static_friction_n, missions.iter())?;
        let res = run_study_braked(&missions, friction, m.static_friction_n, &grid, &opts);
        res.iter()
            .zip(TABLE_2_1.iter())
            .map(|(r, p)| study_row(r, None, Some((p.ad, p.pfd))))
            .collect()
    } else {
        if vary.is_empty() {
            input_bail!(
                "study: give --table-2-1 or at least one --vary-tension/-mass/-speed/-altitude/-length list"
            );
        }
        let cases = one_at_a_time(&base, &vary);
        check_cases(&cases)?;
        check_static_friction(m.static_friction_n, cases.iter().map(|(_, c)| c))?;
        let missions: Vec<_> = cases.iter().map(|(_, c)| c.clone()).collect();
        let res = run_study_braked(&missions, friction, m.static_friction_n, &grid, &opts);
        res.iter()
            .zip(&cases)
            .map(|(r, (p, _))| study_row(r, Some(*p), None))
            .collect()
    };

    // A failed integration is an error before anything is written (unless --keep-going).
    let failed: usize = rows.iter().map(|r| r.failed).sum();
    let first = rows
        .iter()
        .find(|r| r.failed > 0)
        .map(|r| {
            format!(
                "the mission T0 = {} mN, mbar = {} kg, L'0 = {} m/s",
                r.tension_mn, r.mass_kg, r.speed_ms
            )
        })
        .unwrap_or_default();
    args.num
        .check_failures(failed, rows.len() * grid.points().len(), &first)?;
    let mut out = OutputGuard::create(args.out.as_deref(), "study")?;
    let dir = out.dir().to_path_buf();
    out.write("study.csv", &csv_bytes(&rows)?)?;
    out.commit();
    if args.json {
        outln!("{}", serde_json::to_string(&rows)?)?;
        return Ok(());
    }
    outln!("constants {}", constants_line(&m))?;
    if args.table_2_1 {
        outln!(
            "Table 2.1 (h = 1200 km, Lf = 2.85 km, {} IPs, eps = {:e}, rtol = {:e}, atol = {:e})",
            grid.points().len(),
            opts.eps,
            opts.rtol,
            opts.atol
        )?;
        outln!("T0 mN  mbar kg  L'0 m/s |   AD %  publ.   diff |  PFD %  publ.   diff | AD sa %  PFD sa %")?;
        for r in &rows {
            outln!(
                "{:>5} {:>8} {:>8} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>7} {:>8}",
                short(r.tension_mn),
                short(r.mass_kg),
                short(r.speed_ms),
                num(r.ad, 2),
                num(r.published_ad.unwrap_or(f64::NAN), 2),
                signed(r.ad_diff.unwrap_or(0.0), 2),
                num(r.pfd, 2),
                num(r.published_pfd.unwrap_or(f64::NAN), 2),
                signed(r.pfd_diff.unwrap_or(0.0), 2),
                num(r.ad_solid_angle, 2),
                num(r.pfd_solid_angle, 2)
            )?;
        }
        outln!("AD sa, PFD sa: each IP weighted by the solid angle of its initial directions")?;
    } else {
        outln!(
            "varied    T0 mN  mbar kg  L'0 m/s   h km  Lf km |    T~0   L~'0 |   AD %  PFD % | AD sa %  PFD sa %  DNF"
        )?;
        for r in &rows {
            outln!(
                "{:<8} {:>6} {:>8} {:>8} {:>6} {:>6} | {:>6} {:>6} | {:>6} {:>6} | {:>7} {:>8} {:>4}",
                r.varied
                    .map(|p| format!("{p:?}").to_lowercase())
                    .unwrap_or_default(),
                short(r.tension_mn),
                short(r.mass_kg),
                short(r.speed_ms),
                short(r.altitude_km),
                short(r.length_km),
                num_sig(r.nd_tension, 3, 3),
                num_sig(r.nd_speed, 3, 3),
                num_sig(r.ad, 2, 2),
                num(r.pfd, 2),
                num_sig(r.ad_solid_angle, 2, 2),
                num(r.pfd_solid_angle, 2),
                r.did_not_finish
            )?;
        }
        outln!("AD sa, PFD sa: each IP weighted by the solid angle of its initial directions")?;
    }
    outln!("wrote {}/study.csv", dir.display())?;
    Ok(())
}
