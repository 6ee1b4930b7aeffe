//! `tetherdyn serve`: starts the server of the crate `tetherdyn-server` (the design-space
//! explorer and its JSON API, docs/serve.md) with these flags.

use anyhow::Result;

/// Flags of `tetherdyn serve`.
#[derive(clap::Args)]
pub struct Args {
    /// Address to listen on; anything but a loopback address serves every machine that can reach
    /// it (a warning says so: there is no authentication).
    #[arg(long, default_value = "127.0.0.1", value_name = "ADDR")]
    pub host: String,
    /// Port to listen on (0: any free port; the URL printed names it).
    #[arg(long, default_value_t = 8017, value_name = "PORT")]
    pub port: u16,
    /// Heavy requests (map, deploy, grid) computed at once; more wait, then get HTTP 503.
    #[arg(long, default_value_t = 2, value_name = "N")]
    pub max_heavy: usize,
    /// Most IPs in one map, and per grid point (5329 = ip-step 2.5 over the full range).
    #[arg(long, default_value_t = 5329, value_name = "N")]
    pub max_ips: usize,
    /// Most deployments in one grid request (grid points x IPs per point).
    #[arg(long, default_value_t = 20_000_000, value_name = "N")]
    pub max_grid_ips: usize,
    /// Wall-clock limit of one grid request in seconds (it stops after the chunk in progress).
    #[arg(long, default_value_t = 300.0, value_name = "S")]
    pub grid_seconds: f64,
    /// How long a heavy request waits for a free slot before it is refused with HTTP 503, in s.
    #[arg(long, default_value_t = 20.0, value_name = "S")]
    pub queue_seconds: f64,
    /// Worker threads of the computations (default: all cores). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Runs the subcommand: serves until killed.
pub fn run(args: Args) -> Result<()> {
    let config = tetherdyn_server::Config {
        host: args.host,
        port: args.port,
        max_heavy: args.max_heavy,
        max_ips: args.max_ips,
        max_grid_ips: args.max_grid_ips,
        grid_seconds: args.grid_seconds,
        queue_seconds: args.queue_seconds,
        threads: args.threads,
    };
    Ok(tetherdyn_server::run(config)?)
}
