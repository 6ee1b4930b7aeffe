//! Long-tether case input shared by `long` and `long-study`: the case flags, and the control
//! (notes on stderr) of the commands run through `tetherdyn_analysis::api` here. Case files,
//! body tables and the refusal of failed integrations are the library's
//! (`tetherdyn_analysis::api::long`, `tetherdyn_analysis::long::CaseFile`); the case file format
//! is documented in `commands/long.rs`.

use tetherdyn_analysis::api::{Cancel, Control, Observer};
use tetherdyn_analysis::long::CaseInput;

/// Case flags shared by `long` and `long-study` (all optional; defaults in the help).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct CaseArgs {
    /// Total mass m: end bodies plus all tether [default: 20t].
    #[arg(long, allow_hyphen_values = true, value_name = "MASS", help_heading = "Case")]
    pub mass: Option<String>,
    /// Mass ratio m~ = (ma - mb)/m in (-1, 1); A is the upper body [default: 0].
    #[arg(long, value_name = "X", allow_hyphen_values = true, help_heading = "Case")]
    pub mass_ratio: Option<String>,
    /// Deployment rate L'0, e.g. 10m/s (0: fixed length) [default: 10m/s].
    #[arg(long, allow_hyphen_values = true, value_name = "SPEED", help_heading = "Case")]
    pub speed: Option<String>,
    /// Initial deployed length L(0) [default: 100m].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LENGTH",
        help_heading = "Case"
    )]
    pub initial_length: Option<String>,
    /// Final length Lf, after which L stays fixed [default: 100000km].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LENGTH",
        help_heading = "Case"
    )]
    pub final_length: Option<String>,
    /// Altitude of C at the start (perigee or apogee altitude if elliptical) [default: 35786km, GEO].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LENGTH",
        help_heading = "Case"
    )]
    pub altitude: Option<String>,
    /// Eccentricity e of C's initial orbit, [0, 0.99) [default: 0].
    #[arg(long, allow_hyphen_values = true, value_name = "E", help_heading = "Case")]
    pub eccentricity: Option<String>,
    /// Where C starts on an elliptical orbit: perigee or apogee [default: perigee].
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::START), value_name = "WHERE", help_heading = "Case")]
    pub start: Option<String>,
    /// Initial tether angle theta(0) from the local vertical, deg (10 or 10deg), in (-90, 90) [default: 0].
    #[arg(long, value_name = "ANGLE", allow_hyphen_values = true, help_heading = "Case")]
    pub theta: Option<String>,
    /// Time limit, e.g. 30d [default: stop when the full length is reached].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "DURATION",
        help_heading = "Case"
    )]
    pub duration: Option<String>,
    /// Tether linear density lambda, e.g. 0.05kg/km: the bead model's tether mass, and with
    /// --material the cross-section lambda/density [default: 0.05kg/km = 5e-5 kg/m].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "DENSITY",
        help_heading = "Bead model"
    )]
    pub linear_density: Option<String>,
    /// Bead spacing d for the bead model [default: 1000km].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LENGTH",
        help_heading = "Bead model"
    )]
    pub bead_spacing: Option<String>,
    /// Thruster force on A along the tether, away from B [default: 0N].
    #[arg(long, value_name = "FORCE", allow_hyphen_values = true, help_heading = "Case")]
    pub thrust_a: Option<String>,
    /// Thruster force on B along the tether, away from A [default: 0N].
    #[arg(long, value_name = "FORCE", allow_hyphen_values = true, help_heading = "Case")]
    pub thrust_b: Option<String>,
    /// C has escaped when its orbital energy is positive and R exceeds this [default: 5 x R(0)].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LENGTH",
        help_heading = "Case"
    )]
    pub escape_radius: Option<String>,
    /// Central body: earth, mantri2007, mars, moon [default: earth].
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::BODY), value_name = "NAME", help_heading = "Case")]
    pub body: Option<String>,
    /// Relative tolerance of the DOP853 integrator [default: 1e-10].
    #[arg(long, allow_hyphen_values = true, value_name = "X", help_heading = "Numerics")]
    pub rtol: Option<String>,
    /// Most trajectory samples kept per run [default: 2000].
    #[arg(long, allow_hyphen_values = true, value_name = "N", help_heading = "Numerics")]
    pub samples: Option<String>,
}

impl CaseArgs {
    /// The library's case input from these flags (a case file's go under them with
    /// [`CaseInput::over`]).
    pub(crate) fn input(&self) -> CaseInput {
        CaseInput {
            mass: self.mass.clone(),
            mass_ratio: self.mass_ratio.clone(),
            speed: self.speed.clone(),
            initial_length: self.initial_length.clone(),
            final_length: self.final_length.clone(),
            altitude: self.altitude.clone(),
            eccentricity: self.eccentricity.clone(),
            start: self.start.clone(),
            theta: self.theta.clone(),
            duration: self.duration.clone(),
            linear_density: self.linear_density.clone(),
            bead_spacing: self.bead_spacing.clone(),
            thrust_a: self.thrust_a.clone(),
            thrust_b: self.thrust_b.clone(),
            escape_radius: self.escape_radius.clone(),
            body: self.body.clone(),
            custom_body: None,
            rtol: self.rtol.clone(),
            samples: self.samples.clone(),
            model: None,
            material: None,
            area: None,
        }
    }
}

/// The control of a command run by the CLI: Ctrl-C ends the process as before (nothing to save),
/// so the token is never set; notes go to `observer`.
pub(crate) fn control(observer: &dyn Observer) -> Control<'_> {
    Control::new(Cancel::new(), observer)
}
