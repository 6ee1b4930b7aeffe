//! `tetherdyn`: the command-line interface. The only layer that touches the terminal or files.

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

mod args;
mod checkpoint_file;
mod commands;
mod design_tables;
mod error;
mod grid_store;
mod map_store;
mod output;
mod progress;
mod units;

/// Space tether deployment dynamics: simulate, map and design tether deployments
/// (after P. Mantri, "Deployment Dynamics of Space Tether Systems", NCSU 2007).
#[derive(Parser)]
#[command(name = "tetherdyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one short-tether deployment from one initial position.
    Deploy(commands::deploy::Args),
    /// Deploy from every initial position of one mission: AD, PFD, bands and figures.
    Map(commands::map::Args),
    /// One-at-a-time parameter study (Table 2.1 of the dissertation).
    Study(commands::study::Args),
    /// AD/PFD over a grid of nondimensional (T~0, L~'0): grids and log plots.
    Grid(commands::grid::Args),
    /// Combine the outputs of sharded grid runs into one grid.
    Merge(commands::merge::Args),
    /// Adjust a given mission's design parameters to meet a deployment target.
    Design(commands::design::Args),
    /// Choose design parameters for a new mission from operating ranges.
    Identify(commands::identify::Args),
    /// Deploy a long tether from high orbit (massless or bead model).
    Long(commands::long::Args),
    /// Parametric sweeps of long-tether deployments.
    LongStudy(commands::long_study::Args),
    /// Space elevator sizing: taper ratio, material and mass requirements.
    Elevator(commands::elevator::Args),
    /// Every validation case (published numbers, closed forms, conservation) in one report.
    Validate(commands::validate::Args),
    /// Serve the design-space explorer (a local web page) and its JSON API (docs/serve.md).
    Serve(commands::serve::Args),
}

fn main() {
    // Behave like a Unix tool when stdout is a closed pipe (`tetherdyn grid --json | head`):
    // end quietly instead of panicking in println!.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let parsed = args::accepts::command(Cli::command())
        .try_get_matches()
        .and_then(|m| {
            if let Some(msg) = args::accepts::refused(&m) {
                let _ = errln!("error: {msg}");
                std::process::exit(2);
            }
            Cli::from_arg_matches(&m)
        });
    let cli = match parsed {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            match e.kind() {
                ErrorKind::DisplayHelp
                | ErrorKind::DisplayVersion
                | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => e.exit(),
                _ => {
                    // The project's convention: one line naming what is wrong, exit code 2.
                    let text = e.render().to_string();
                    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
                    let mut first = lines.next().unwrap_or("error: invalid arguments").to_string();
                    // "the following required arguments were not provided:" lists them below.
                    if first.ends_with(':') {
                        if let Some(next) = lines.next().filter(|l| !l.starts_with("Usage")) {
                            first = format!("{first} {next}");
                        }
                    }
                    let _ = errln!("{} (see --help)", first.trim_end());
                    std::process::exit(2);
                }
            }
        }
    };
    let result = match cli.command {
        Command::Deploy(a) => commands::deploy::run(a),
        Command::Map(a) => commands::map::run(a),
        Command::Study(a) => commands::study::run(a),
        Command::Grid(a) => commands::grid::run(a),
        Command::Merge(a) => commands::merge::run(a),
        Command::Design(a) => commands::design::run(a),
        Command::Identify(a) => commands::identify::run(a),
        Command::Long(a) => commands::long::run(a),
        Command::LongStudy(a) => commands::long_study::run(a),
        Command::Elevator(a) => commands::elevator::run(a),
        Command::Validate(a) => commands::validate::run(a),
        Command::Serve(a) => commands::serve::run(a),
    };
    // Every report goes through `output::write_stdout`: a write error (a full disk, a closed
    // file) comes back here as an error, and so does a line still buffered at the end.
    let result = result.and_then(|()| output::flush_stdout());
    if let Err(e) = result {
        // A closed pipe with SIGPIPE ignored by a parent: end quietly, as the signal would.
        if e.chain().any(|c| {
            c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
        }) {
            std::process::exit(141);
        }
        let kind = error::kind(&e);
        if kind == tetherdyn_analysis::ErrorKind::Interrupted {
            // The stop's own message (how to continue), as it is.
            let i = e
                .chain()
                .find(|c| tetherdyn_analysis::error::kind_of(*c).is_some());
            let _ = errln!("{}", i.map_or_else(|| e.to_string(), |i| i.to_string()));
            std::process::exit(kind.exit_code());
        }
        let code = kind.exit_code();
        // One line: the outermost context and its causes joined.
        let msg = e.chain().map(|c| c.to_string()).collect::<Vec<_>>().join(": ");
        // Nothing is left to report to when stderr itself fails.
        let _ = errln!("error: {}", error::compact_numbers(&msg.replace('\n', " ")));
        std::process::exit(code);
    }
}
