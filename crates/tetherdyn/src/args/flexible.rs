//! The flexible tether model's flags (`deploy` and `map` with `--model flexible`; the model is
//! docs/flexible.md): end masses, tether, orbit and start. They map onto the library's
//! [`MissionInput`] fields (`mass_a`, `mass_b`, [`FlexFields`]) and override the mission file's
//! keys of the same names (top level, `[tether]`, `[orbit]`); the library checks every value.

use crate::args::num::NumArgs;
use crate::input_bail;
use anyhow::Result;
use tetherdyn_analysis::fields::{values_of, Dialect};
use tetherdyn_analysis::flexible as flexible_lib;
use tetherdyn_analysis::mission::MissionInput;

/// Model choice and the flexible model's flags (serialised by their names onto the library's
/// field table; `--integrator` is a numerics flag, not a mission field).
#[derive(clap::Args, Debug, Clone, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
#[command(next_help_heading = "Flexible tether (--model flexible; docs/flexible.md)")]
pub struct FlexArgs {
    /// Model: dumbbell (the short-tether model of docs/model.md §2, default) or flexible (lumped
    /// masses on elastic segments, docs/flexible.md).
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::SHORT_MODEL), value_name = "MODEL", help_heading = None)]
    pub model: Option<String>,
    /// Mass of A, the deployer side with the undeployed tether, e.g. 900kg (with --mass-b instead
    /// of --mass: mbar = ma mb/(ma+mb); required by the flexible model).
    #[arg(long, value_name = "MASS", allow_hyphen_values = true)]
    pub mass_a: Option<String>,
    /// Mass of the end body B, e.g. 25kg.
    #[arg(long, value_name = "MASS", allow_hyphen_values = true)]
    pub mass_b: Option<String>,
    /// Tether linear density, e.g. 0.33kg/km [default: 0.33 kg/km].
    #[arg(long, value_name = "KG/M", allow_hyphen_values = true)]
    pub linear_density: Option<String>,
    /// Axial stiffness EA, e.g. 5e4N (instead of --material).
    #[arg(long, value_name = "FORCE", allow_hyphen_values = true)]
    pub stiffness: Option<String>,
    /// Tether material for EA = E pi d^2/4 with --diameter [default: spectra].
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::ELASTIC_MATERIAL), value_name = "NAME")]
    pub material: Option<String>,
    /// Tether diameter (EA with --material; drag width), e.g. 0.75mm [default: 0.75 mm].
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub diameter: Option<String>,
    /// Damping ratio of a segment's axial mode, in [0, 10] [default: 0.1].
    #[arg(long, value_name = "ZETA", allow_hyphen_values = true)]
    pub damping_ratio: Option<f64>,
    /// Segments N of the full tether, in [1, 2000] [default: 10].
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub segments: Option<u64>,
    /// Perigee altitude (instead of --altitude; with --apogee or --eccentricity), e.g. 300km.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub perigee: Option<String>,
    /// Apogee altitude (with --perigee), e.g. 800km.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub apogee: Option<String>,
    /// Eccentricity in [0, 0.9] (with --perigee).
    #[arg(long, value_name = "E", allow_hyphen_values = true)]
    pub eccentricity: Option<f64>,
    /// Orbit inclination in degrees (34.9 or 34.9deg) [default: 0].
    #[arg(long, value_name = "ANGLE", allow_hyphen_values = true, value_parser = crate::units::angle_deg)]
    pub inclination: Option<f64>,
    /// Include the body's J2 (--j2, or --j2=false to turn off a mission file's).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true", require_equals = true)]
    pub j2: Option<bool>,
    /// Aerodynamic drag (exponential atmosphere; perigee >= 100 km) (--drag or --drag=false).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true", require_equals = true)]
    pub drag: Option<bool>,
    /// Drag: A's area, e.g. 1m2 [default: 1 m^2].
    #[arg(long, value_name = "AREA", allow_hyphen_values = true)]
    pub area_a: Option<String>,
    /// Drag: B's area, e.g. 0.25m2 [default: 0.25 m^2].
    #[arg(long, value_name = "AREA", allow_hyphen_values = true)]
    pub area_b: Option<String>,
    /// Drag: A's drag coefficient [default: 2.2].
    #[arg(long, value_name = "CD", allow_hyphen_values = true)]
    pub cd_a: Option<f64>,
    /// Drag: B's drag coefficient [default: 2.2].
    #[arg(long, value_name = "CD", allow_hyphen_values = true)]
    pub cd_b: Option<f64>,
    /// Drag: the tether's coefficient on the normal wind [default: 2.2].
    #[arg(long, value_name = "CD", allow_hyphen_values = true)]
    pub tether_cd: Option<f64>,
    /// Start (deploy): deploying (B leaves A at --speed along --theta, --phi, default) or deployed
    /// (the full length on the local vertical, tilted to --theta, --phi and stretched by --stretch).
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::FLEX_START), value_name = "START")]
    pub start: Option<String>,
    /// Deployed start: extra relative stretch of every segment, in (-0.5, 1] [default: 0].
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub stretch: Option<f64>,
    /// Deployed start: run length, e.g. 2h [default: one orbit].
    #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
    pub duration: Option<String>,
    /// Deploying start: time limit, e.g. 6h [default: 4 h].
    #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
    pub max_duration: Option<String>,
    /// Interval between samples of trajectory.csv and nodes.csv, e.g. 10s [default: 10 s].
    #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
    pub sample_interval: Option<String>,
    /// Integrator: auto (implicit Rosenbrock-W while the motion is smooth, explicit DOP853 while
    /// waves are resolved; default), implicit, or explicit (docs/flexible.md §6).
    #[arg(long, value_parser = crate::args::choices::OneOf(crate::args::choices::FLEX_INTEGRATOR), value_name = "NAME")]
    #[serde(skip)]
    pub integrator: Option<String>,
}

impl FlexArgs {
    /// Whether the flexible model was chosen.
    pub fn flexible(&self) -> bool {
        self.model.as_deref() == Some("flexible")
    }

    /// Checks the model name (the library's list; a bad name is a one-line input error).
    pub fn check_model(&self) -> anyhow::Result<()> {
        if let Some(m) = &self.model {
            if !crate::args::choices::SHORT_MODEL.contains(&m.as_str()) {
                return Err(
                    crate::args::choices::unknown("model", m, crate::args::choices::SHORT_MODEL).into(),
                );
            }
        }
        Ok(())
    }

    /// The dumbbell refuses the flexible model's flag-only options (the mission keys are refused
    /// by the library).
    pub fn refuse_for_dumbbell(&self) -> Result<()> {
        if self.integrator.is_some() {
            input_bail!("integrator: only used by the flexible model (--model flexible; the dumbbell's integrator is --method)");
        }
        Ok(())
    }

    /// Puts the flags into `m` (a flag-only input, laid over the file afterwards): each flag is
    /// the table's field of its name ([`tetherdyn_analysis::fields::FIELDS`]). Clap has typed
    /// the values, so only a flag missing from the table could fail: the test
    /// `every_flag_is_a_field` rules that out.
    pub fn fill(&self, m: &mut MissionInput) {
        let set = values_of(self).and_then(|v| m.set_fields(v, Dialect::Cli));
        debug_assert!(set.is_ok(), "{set:?}");
    }
}

/// Refuses the dumbbell's numerics flags that the flexible model has no use for (the library's
/// messages, shared with the Python package).
pub(crate) fn refuse_dumbbell_numerics(num: &NumArgs) -> Result<()> {
    flexible_lib::refuse_dumbbell_numerics(
        num.formulation.is_some(),
        num.method.is_some(),
        num.eps.is_some(),
        num.time_limit.is_some(),
    )?;
    Ok(())
}
