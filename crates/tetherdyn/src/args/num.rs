//! Numerical and IP-grid flags shared by the short-tether commands: the library's option fields
//! ([`tetherdyn_analysis::fields::OPTIONS`], groups numerics and IP grid), serialised by their
//! names and converted by the library ([`fields::options_from`], [`fields::ip_grid_from`]).

use anyhow::Result;
use tetherdyn_analysis::fields::{self, values_of, Dialect, OptionInput};
use tetherdyn_analysis::short::sweep::{IpGrid, Numerics, SweepOptions};

/// Integrator flags (serialised by their names onto the library's option fields).
#[derive(clap::Args, Debug, Clone, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
#[command(next_help_heading = "Numerics")]
pub struct NumArgs {
    /// Equations: cartesian (orbital frame, default) or spherical (the dissertation's eqs. 2.7-2.9).
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::FORMULATION), value_name = "FORM")]
    pub formulation: Option<String>,
    /// Scalar integrator for the spherical form and single runs: dopri5 (ode45's method) or dop853.
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::METHOD), value_name = "METHOD")]
    pub method: Option<String>,
    /// Relative tolerance [default: 1e-8].
    #[arg(long, allow_hyphen_values = true)]
    pub rtol: Option<f64>,
    /// Absolute tolerance [default: 1e-10].
    #[arg(long, allow_hyphen_values = true)]
    pub atol: Option<f64>,
    /// Initial length L(0)/Lf [default: 1e-6].
    #[arg(long, allow_hyphen_values = true)]
    pub eps: Option<f64>,
    /// Time limit in nondimensional time t~ = Omega t [default: 100].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub time_limit: Option<f64>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, allow_hyphen_values = true)]
    pub threads: Option<usize>,
    /// Write the results even when some IPs' integration failed (counted as `failed`, outcome
    /// `integration_failed`); by default such a run is an error (exit 1) naming the first one.
    #[arg(long)]
    pub keep_going: bool,
}

/// Trajectories one thread integrates per second, conservatively (SIMD lanes; the scalar path
/// used by the spherical form, feedback laws and the stick-slip brake is about 10x slower), for
/// runtime estimates.
pub const LANE_RATE_PER_THREAD: f64 = 2.5e5;

/// Prints one note on stderr when `trajectories` will take more than a minute by a conservative
/// estimate, before any work.
pub fn warn_long_run(trajectories: usize, lanes: bool) -> Result<()> {
    let threads = rayon::current_num_threads().max(1) as f64;
    let rate = if lanes {
        LANE_RATE_PER_THREAD
    } else {
        LANE_RATE_PER_THREAD / 10.0
    };
    let est = trajectories as f64 / (rate * threads);
    if est > 60.0 {
        crate::errln!(
            "note: {trajectories} trajectories to integrate; estimated {} min on {} thread(s)",
            crate::output::num((est / 60.0).ceil(), 0),
            threads
        )?;
    }
    Ok(())
}

impl NumArgs {
    /// Builds validated sweep options (the library's conversion of the numerics fields).
    pub fn options(&self) -> Result<SweepOptions> {
        Ok(fields::options_from(values_of(self)?, Dialect::Cli)?)
    }

    /// Installs the thread pool size (once per process).
    pub fn install_threads(&self) -> Result<()> {
        if let Some(n) = OptionInput::from_fields(values_of(self)?, Dialect::Cli)?.threads()? {
            let _ = rayon::ThreadPoolBuilder::new().num_threads(n).build_global();
        }
        Ok(())
    }
}

/// IP-grid flags (serialised by their names onto the library's option fields).
#[derive(clap::Args, Debug, Clone, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
#[command(next_help_heading = "Initial positions")]
pub struct IpArgs {
    /// Step of theta0 and phi0 in degrees (5 or 5deg) [default: 5, giving 37 x 37 = 1369 IPs].
    #[arg(long, value_name = "ANGLE", allow_hyphen_values = true, value_parser = crate::units::angle_deg)]
    pub ip_step: Option<f64>,
    /// theta0 range in degrees as MIN,MAX (-90,90 or -90deg,90deg) [default: -90,90].
    #[arg(long, value_name = "MIN,MAX", allow_hyphen_values = true)]
    pub theta_range: Option<String>,
    /// phi0 range in degrees as MIN,MAX (-90,90 or -90deg,90deg) [default: -90,90].
    #[arg(long, value_name = "MIN,MAX", allow_hyphen_values = true)]
    pub phi_range: Option<String>,
}

impl IpArgs {
    /// Builds a validated IP grid (the library's conversion of the IP fields).
    pub fn grid(&self) -> Result<IpGrid> {
        Ok(fields::ip_grid_from(values_of(self)?, Dialect::Cli)?)
    }
}

impl NumArgs {
    /// The flags as the library's [`Numerics`] (with the flexible model's `--integrator`); the
    /// command layer validates them ([`tetherdyn_analysis::api`]).
    pub fn numerics(&self, integrator: Option<String>) -> Result<Numerics> {
        Ok(OptionInput::from_fields(values_of(self)?, Dialect::Cli)?.numerics(integrator))
    }
}

#[cfg(test)]
mod tests {
    use super::{IpArgs, NumArgs};
    use crate::args::grid::GridArgs;
    use clap::{Args, CommandFactory};
    use tetherdyn_analysis::fields::{field, Group, OPTIONS};

    /// The clap ids of an argument group.
    fn ids<A: Args>() -> Vec<String> {
        A::augment_args(clap::Command::new("x"))
            .get_arguments()
            .map(|a| a.get_id().to_string())
            .collect()
    }

    /// Every option field of the library's table is a flag of its name in its group, and every
    /// numerics, IP-grid and grid flag is a field (the grid's brake flags: of the mission's table).
    #[test]
    fn every_option_field_is_a_flag_and_every_flag_a_field() {
        let groups: [(Group, Vec<String>); 3] = [
            (Group::Numerics, ids::<NumArgs>()),
            (Group::IpGrid, ids::<IpArgs>()),
            (Group::Grid, ids::<GridArgs>()),
        ];
        for (group, flags) in &groups {
            for f in OPTIONS.iter().filter(|f| f.group == *group) {
                assert!(
                    flags.contains(&f.python_name()),
                    "no flag --{} in {group:?}",
                    f.name
                );
            }
            for id in flags {
                let name = id.replace('_', "-");
                let f = OPTIONS.iter().find(|f| f.name == name);
                let f = f.or_else(|| field(&name).filter(|f| f.group == Group::Brake));
                assert!(f.is_some(), "flag --{name} is no field of the table");
                assert!(f.unwrap().cli, "--{name}");
            }
        }
        // The flags are the table's names in every command that takes the group.
        let cli = crate::Cli::command();
        for name in ["deploy", "map", "study", "design", "identify", "grid"] {
            let sub = cli.find_subcommand(name).expect(name);
            for a in sub.get_arguments() {
                if let Some(f) = OPTIONS.iter().find(|f| f.python_name() == a.get_id().as_str()) {
                    assert_eq!(a.get_long(), Some(f.name), "{name}");
                }
            }
        }
    }

    /// The flags convert as the library converts its fields.
    #[test]
    fn flags_are_the_tables_fields() {
        let n = NumArgs {
            rtol: Some(1e-9),
            formulation: Some("spherical".into()),
            ..Default::default()
        };
        let o = n.options().unwrap();
        assert_eq!(o.rtol, 1e-9);
        let e = NumArgs {
            threads: Some(0),
            ..Default::default()
        };
        assert_eq!(
            e.install_threads().unwrap_err().to_string(),
            "threads: must be in [1, 1024], got 0"
        );
        let g = IpArgs {
            ip_step: Some(30.0),
            theta_range: Some("-30deg,30".into()),
            ..Default::default()
        };
        let g = g.grid().unwrap();
        assert_eq!(
            (g.step_deg, g.theta_min_deg, g.theta_max_deg),
            (30.0, -30.0, 30.0)
        );
    }
}
