//! Numerical and IP-grid flags shared by the short-tether commands.

use crate::error::input;
use crate::input_bail;
use anyhow::Result;
use tetherdyn_analysis::short::sweep::{IpGrid, Numerics, SweepOptions};

/// Integrator flags.
#[derive(clap::Args, Debug, Clone, Default)]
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
    /// Refuses results that hold failed integrations (exit 1, naming the first one and the cause)
    /// unless `--keep-going`; with it, prints one warning. `first` describes the first failure.
    pub fn check_failures(&self, failed: usize, total: usize, first: &str) -> Result<()> {
        // The library's one failure policy; a refusal is its integration error (exit 1).
        let remedy = "pass --keep-going to write the results anyway";
        if let Some(w) =
            tetherdyn_analysis::error::check_failures(failed, total, first, self.keep_going, remedy)?
        {
            crate::errln!("warning: {w}; written as integration_failed (--keep-going)")?;
        }
        Ok(())
    }

    /// Builds validated sweep options.
    pub fn options(&self) -> Result<SweepOptions> {
        let mut o = SweepOptions::default();
        if let Some(f) = &self.formulation {
            o.set_formulation(f)?;
        }
        if let Some(m) = &self.method {
            o.set_method(m)?;
        }
        if let Some(v) = self.rtol {
            o.rtol = v;
        }
        if let Some(v) = self.atol {
            o.atol = v;
        }
        if let Some(v) = self.eps {
            o.eps = v;
        }
        if let Some(v) = self.time_limit {
            o.t_max = v;
        }
        o.validate().map_err(|e| input(e.to_string()))?;
        Ok(o)
    }

    /// Installs the thread pool size (once per process).
    pub fn install_threads(&self) -> Result<()> {
        if let Some(n) = self.threads {
            if n == 0 || n > 1024 {
                input_bail!("threads: must be in [1, 1024], got {n}");
            }
            let _ = rayon::ThreadPoolBuilder::new().num_threads(n).build_global();
        }
        Ok(())
    }
}

/// IP-grid flags.
#[derive(clap::Args, Debug, Clone, Default)]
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

/// Parses "A,B" into two angles in degrees, each a bare number or with `deg`/`°`.
pub fn angle_pair(field: &str, s: &str) -> Result<(f64, f64)> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        input_bail!("{field}: expected MIN,MAX, got '{s}'");
    }
    let one = |t: &str| crate::units::angle_deg(t).map_err(|e| input(format!("{field}: {e}")));
    Ok((one(parts[0])?, one(parts[1])?))
}

/// Parses "A,B" into two finite numbers.
pub fn pair(field: &str, s: &str) -> Result<(f64, f64)> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        input_bail!("{field}: expected MIN,MAX, got '{s}'");
    }
    let a: f64 = parts[0]
        .parse()
        .map_err(|_| input(format!("{field}: '{}' is not a number", parts[0])))?;
    let b: f64 = parts[1]
        .parse()
        .map_err(|_| input(format!("{field}: '{}' is not a number", parts[1])))?;
    if !(a.is_finite() && b.is_finite()) {
        input_bail!("{field}: values must be finite");
    }
    Ok((a, b))
}

impl IpArgs {
    /// Builds a validated IP grid.
    pub fn grid(&self) -> Result<IpGrid> {
        let mut g = IpGrid::default();
        if let Some(s) = self.ip_step {
            g.step_deg = s;
        }
        if let Some(r) = &self.theta_range {
            (g.theta_min_deg, g.theta_max_deg) = angle_pair("theta-range", r)?;
        }
        if let Some(r) = &self.phi_range {
            (g.phi_min_deg, g.phi_max_deg) = angle_pair("phi-range", r)?;
        }
        g.validate().map_err(|e| input(e.to_string()))?;
        Ok(g)
    }
}

impl NumArgs {
    /// The flags as the library's [`Numerics`] (with the flexible model's `--integrator`); the
    /// command layer validates them ([`tetherdyn_analysis::api`]).
    pub fn numerics(&self, integrator: Option<String>) -> Numerics {
        Numerics {
            formulation: self.formulation.clone(),
            method: self.method.clone(),
            rtol: self.rtol,
            atol: self.atol,
            eps: self.eps,
            time_limit: self.time_limit,
            integrator,
        }
    }
}
