//! `tetherdyn study`: one-at-a-time parameter studies and the dissertation's Table 2.1; with
//! `--model flexible` the same studies with the flexible tether (docs/flexible.md).

mod flexible;

use crate::args::flexible::FlexArgs;
use crate::args::mission::MissionArgs;
use crate::args::num::{IpArgs, NumArgs};
use crate::grid_store::failures;
use crate::outln;
use crate::output::{csv_bytes, OutputGuard};
use crate::output::{num, num_sig, short, signed};
use crate::progress::Bars;
use anyhow::Result;
use std::path::PathBuf;
use tetherdyn_analysis::api::study::{Report, Request, Rows, VaryLists};
use tetherdyn_analysis::api::{self, Cancel, Control};
use tetherdyn_analysis::formats::StudyCsvRow;
use tetherdyn_analysis::short::sweep::SweepOptions;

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

impl Args {
    /// The lists as given.
    fn lists(&self) -> VaryLists {
        VaryLists {
            tension: self.vary_tension.clone(),
            mass: self.vary_mass.clone(),
            mass_a: self.vary_mass_a.clone(),
            mass_b: self.vary_mass_b.clone(),
            speed: self.vary_speed.clone(),
            altitude: self.vary_altitude.clone(),
            length: self.vary_length.clone(),
        }
    }

    /// The command layer's request ([`tetherdyn_analysis::api::study`]): the mission flags (the
    /// flexible model's included), the lists, the IPs and the numerics.
    fn request(&self, flexible: bool) -> Result<Request> {
        let ip_grid = self.ips.grid()?;
        let options = if flexible {
            SweepOptions::default()
        } else {
            self.num.options()?
        };
        let mut mission = self.mission.flags()?;
        self.flex.fill(&mut mission);
        Ok(Request {
            mission,
            file: self.mission.mission.clone(),
            flexible,
            table_2_1: self.table_2_1,
            vary: self.lists(),
            ip_grid,
            options,
            rtol: self.num.rtol,
            atol: self.num.atol,
            failures: failures(self.num.keep_going),
        })
    }
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    args.flex.check_model()?;
    if args.flex.flexible() {
        return flexible::study(args);
    }
    args.flex.refuse_for_dumbbell()?;
    crate::output::check_given(args.out.as_deref())?;
    let req = args.request(false)?;
    args.num.install_threads()?;
    let shown = Bars::new(args.json);
    let rep = api::study::run(&req, &Control::new(Cancel::new(), &shown))?;
    let Rows::Dumbbell(rows) = &rep.rows else {
        unreachable!("the dumbbell's study has the dumbbell's rows")
    };
    let dir = write_rows(&args, &rep.rows)?;
    if args.json {
        outln!("{}", serde_json::to_string(&rows)?)?;
        return Ok(());
    }
    print_table(&rep, rows)?;
    outln!("wrote {}/study.csv", dir.display())?;
    Ok(())
}

/// Writes study.csv; returns the folder.
fn write_rows(args: &Args, rows: &Rows) -> Result<PathBuf> {
    let mut out = OutputGuard::create(args.out.as_deref(), "study")?;
    let dir = out.dir().to_path_buf();
    let bytes = match rows {
        Rows::Dumbbell(r) => csv_bytes(r)?,
        Rows::Flexible(r) => csv_bytes(r)?,
    };
    out.write("study.csv", &bytes)?;
    out.commit();
    Ok(dir)
}

/// Prints the dumbbell's table.
fn print_table(rep: &Report, rows: &[StudyCsvRow]) -> Result<()> {
    let opts = &rep.options;
    outln!("constants {}", rep.constants)?;
    if rep.table_2_1 {
        outln!(
            "Table 2.1 (h = 1200 km, Lf = 2.85 km, {} IPs, eps = {:e}, rtol = {:e}, atol = {:e})",
            rep.ips,
            opts.eps,
            opts.rtol,
            opts.atol
        )?;
        outln!("T0 mN  mbar kg  L'0 m/s |   AD %  publ.   diff |  PFD %  publ.   diff | AD sa %  PFD sa %")?;
        for r in rows {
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
        for r in rows {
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
    Ok(())
}
