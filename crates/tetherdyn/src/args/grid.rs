//! The grid flags of `tetherdyn grid` (axes, deployer law, brake): the library's option fields
//! of group grid ([`tetherdyn_analysis::fields::OPTIONS`]) and the brake fields of the mission's
//! table, converted with the IP and numerics flags by the library's one conversion
//! ([`fields::grid_spec_from`], which the server's `/api/grid` calls too).

use crate::args::num::{IpArgs, NumArgs};
use anyhow::Result;
use tetherdyn_analysis::fields::{self, values_of, Dialect};
use tetherdyn_analysis::short::grid::GridSpec;

/// The grid's axes, law and brake (serialised by their names onto the library's fields).
#[derive(clap::Args, Debug, Clone, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub struct GridArgs {
    /// T~0 = T0/(mbar Lf Omega^2) range (rows) as MIN,MAX [default: 0.1,220].
    #[arg(
        long,
        value_name = "MIN,MAX",
        help_heading = "Grid",
        allow_hyphen_values = true
    )]
    pub nd_tension_range: Option<String>,
    /// L~'0 = L'0/(Omega Lf) range (columns) as MIN,MAX [default: 0.2,22].
    #[arg(
        long,
        value_name = "MIN,MAX",
        help_heading = "Grid",
        allow_hyphen_values = true
    )]
    pub nd_speed_range: Option<String>,
    /// Points on both axes [default: 30].
    #[arg(long, value_name = "N", help_heading = "Grid")]
    pub points: Option<usize>,
    /// Points on the T~0 axis (overrides --points).
    #[arg(long, value_name = "N", help_heading = "Grid")]
    pub tension_points: Option<usize>,
    /// Points on the L~'0 axis (overrides --points).
    #[arg(long, value_name = "N", help_heading = "Grid")]
    pub speed_points: Option<usize>,
    /// Logarithmic spacing on both axes (`--log --points 101`: the log plots, Figs. 2.14-2.15).
    #[arg(long, help_heading = "Grid")]
    pub log: bool,
    /// Logarithmic spacing of T~0 only.
    #[arg(long, help_heading = "Grid")]
    pub log_tension: bool,
    /// Logarithmic spacing of L~'0 only.
    #[arg(long, help_heading = "Grid")]
    pub log_speed: bool,
    /// Quadratic deployer law T~ = T~0 + k~ L~'^2 with this k~ = k Lf/mbar at every grid point
    /// [default: constant friction].
    #[arg(long, value_name = "X", help_heading = "Grid", allow_hyphen_values = true)]
    pub friction_k_nd: Option<f64>,
    /// Brake at L' = 0: locking (default) or stick-slip (held while the demanded tension stays
    /// below the static friction; scalar path, slower).
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::BRAKE), value_name = "BRAKE", help_heading = "Grid")]
    pub brake: Option<String>,
    /// Static friction T~s of the stick-slip brake, the same at every point (>= the largest T~0)
    /// [default: T~s = T~0 at each point].
    #[arg(long, value_name = "X", help_heading = "Grid", allow_hyphen_values = true)]
    pub nd_static_friction: Option<f64>,
}

impl GridArgs {
    /// The validated grid spec (the library's conversion, [`fields::grid_spec_from`]).
    pub fn spec(&self, ips: &IpArgs, num: &NumArgs) -> Result<GridSpec> {
        let mut pairs = values_of(self)?;
        pairs.extend(values_of(ips)?);
        pairs.extend(values_of(num)?);
        Ok(fields::grid_spec_from(pairs, Dialect::Cli)?)
    }
}
