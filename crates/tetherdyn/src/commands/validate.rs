//! `tetherdyn validate`: every validation case of the library
//! (`tetherdyn_analysis::validation`) in one table: case, source, expected (published, closed
//! form or exact) and computed values, tolerance, pass or fail. Writes `validation.md` (the
//! table, each case's source, tolerance reason, command and figures), `validation.json` and the
//! figures the cases record (`<case>_<what>.png`) into the output folder. A check the source
//! cannot support is reported `unsupported` with its reason and is not a failure. Exit code 1
//! when any check fails (the report is still written).

use crate::output::{short, sig_trimmed, OutputGuard};
use crate::{errln, outln};
use anyhow::Result;
use std::fmt::Write as _;
use std::path::PathBuf;
use tetherdyn_analysis::api::validate::{self as api, Report};
use tetherdyn_analysis::validation::{list, CaseResult, Check, Tolerance};
use tetherdyn_figures::lineplot::{save_plot, Curve, Labels};

/// Flags of `tetherdyn validate`.
#[derive(clap::Args)]
pub struct Args {
    /// Run only the quick cases (the subset CI runs: all but the 10-orbit flexible conservation and the rigid-limit runs).
    #[arg(long)]
    pub quick: bool,
    /// Run only this case (repeatable); see --list.
    #[arg(long = "case", value_name = "NAME")]
    pub cases: Vec<String>,
    /// List the cases and exit.
    #[arg(long)]
    pub list: bool,
    /// Output folder for validation.md, validation.json and the figures (default: a new folder under ./runs/).
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Print the report as one JSON object on stdout instead of the table.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
}

fn tol_text(t: &Tolerance) -> String {
    match *t {
        Tolerance::Absolute(v) => format!("± {}", short(v)),
        Tolerance::Relative(v) => format!("± {} rel.", short(v)),
    }
}

/// A value for the report; a check that could not be computed says so instead of `NaN`.
fn value(x: f64) -> String {
    if x.is_finite() {
        sig_trimmed(x, 7)
    } else {
        "not computed".to_string()
    }
}

fn verdict(c: &Check) -> &'static str {
    c.verdict()
}

fn markdown(cases: &[CaseResult], failed: usize, unsupported: usize, total: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# tetherdyn validation\n");
    let _ = writeln!(
        s,
        "{} of {} checks pass, {} unsupported by the source (each with its reason), {} fail ({} cases). \
         Expected values are published numbers, closed forms or exact identities, never tetherdyn's own output.\n",
        total - failed - unsupported,
        total,
        unsupported,
        failed,
        cases.len()
    );
    for c in cases {
        let _ = writeln!(s, "## {} — {}\n", c.name, c.title);
        let _ = writeln!(s, "- **Source:** {}", c.source);
        let _ = writeln!(s, "- **Tolerance:** {}", c.why);
        let _ = writeln!(s, "- **Command:** `{}`\n", c.command);
        let _ = writeln!(s, "| quantity | expected | tetherdyn | tolerance | result |");
        let _ = writeln!(s, "|---|---:|---:|---:|---|");
        for k in &c.checks {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} |",
                k.quantity,
                value(k.expected),
                value(k.computed),
                tol_text(&k.tolerance),
                verdict(k)
            );
        }
        let mut notes: Vec<&str> = c
            .checks
            .iter()
            .map(|k| k.note.as_str())
            .filter(|n| !n.is_empty())
            .collect();
        notes.dedup();
        if !notes.is_empty() {
            let _ = writeln!(s);
            for n in notes {
                let _ = writeln!(s, "- {n}");
            }
        }
        let unsup: Vec<(&str, &str)> = c
            .checks
            .iter()
            .filter(|k| !k.unsupported.is_empty())
            .map(|k| (k.quantity.as_str(), k.unsupported.as_str()))
            .collect();
        if !unsup.is_empty() {
            let _ = writeln!(s);
            for (q, why) in unsup {
                let _ = writeln!(s, "- **Unsupported** ({q}): {why}");
            }
        }
        for f in &c.figures {
            let _ = writeln!(s, "\n![{}]({}.png)", f.title, f.stem);
        }
        let _ = writeln!(s);
    }
    s
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    if args.list {
        for c in list() {
            outln!(
                "{:<24} {}{}",
                c.name,
                c.title,
                if c.quick { "" } else { " (full run only)" }
            )?;
        }
        return Ok(());
    }
    let req = api::Request {
        cases: args.cases.clone(),
        quick: args.quick,
    };
    // Names are checked before any folder is made.
    api::check(&req)?;
    let mut files = OutputGuard::create(args.out.as_deref(), "validate")?;
    let report = api::run(
        &req,
        &crate::args::case::control(&tetherdyn_analysis::api::Silent),
    )?;
    let json = report.json();
    for c in &report.cases {
        for f in &c.figures {
            let curves: Vec<Curve> = f
                .curves
                .iter()
                .map(|(label, points)| Curve {
                    label: label.clone(),
                    points: points.clone(),
                })
                .collect();
            files.track(&format!("{}.png", f.stem));
            save_plot(
                files.dir(),
                &f.stem,
                false,
                Labels {
                    title: &f.title,
                    x: &f.x_label,
                    y: &f.y_label,
                },
                &curves,
            )?;
        }
    }
    files.write("validation.json", serde_json::to_string_pretty(&json)?.as_bytes())?;
    files.write(
        "validation.md",
        markdown(&report.cases, report.failed, report.unsupported, report.checks).as_bytes(),
    )?;
    let dir = files.dir().display().to_string();
    files.commit();
    if args.json {
        outln!("{}", serde_json::to_string(&json)?)?;
    } else {
        print_table(&report, &dir)?;
    }
    if let Some(line) = report.failure() {
        errln!("validation failed in: {}", report.failed_cases().join(", "))?;
        anyhow::bail!("{line}");
    }
    Ok(())
}

/// The text table: one line per check, then the totals.
fn print_table(report: &Report, dir: &str) -> Result<()> {
    outln!(
        "{:<24} {:<58} {:>14} {:>14} {:>14} result",
        "case",
        "quantity",
        "expected",
        "tetherdyn",
        "tolerance"
    )?;
    for c in &report.cases {
        for k in &c.checks {
            outln!(
                "{:<24} {:<58} {:>14} {:>14} {:>14} {}",
                c.name,
                k.quantity,
                value(k.expected),
                value(k.computed),
                tol_text(&k.tolerance),
                verdict(k)
            )?;
        }
    }
    outln!(
        "{} of {} checks pass, {} unsupported by the source, {} fail; sources, \
         tolerances, reasons, commands and figures in {dir}/validation.md",
        report.passed(),
        report.checks,
        report.unsupported,
        report.failed
    )?;
    Ok(())
}
