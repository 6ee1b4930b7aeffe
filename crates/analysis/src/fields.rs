//! The mission's field table ([`FIELDS`]: every field's name, section, kind, unit, range, default,
//! help and group, defined once, with [`MissionInput`] generated from it), the one conversion of
//! front ends' values ([`Value`], [`MissionInput::from_fields`]), and parsers of user-input fields
//! shared by every input type (missions, long-tether cases, elevator requests): each names its
//! field in the one-line [`InputError`].

mod accepts;
mod field;
mod options;
mod table;
mod value;

pub use accepts::{accepts, refuse};
pub use options::{
    angle_pair, grid_spec_from, ip_grid_from, option, options_from, pair, OptionInput, OPTIONS,
};

pub use table::{
    field, server_count, server_names, toml_field, Field, FlexFields, Group, Kind, MissionInput, Section,
    COMMANDS, FIELDS,
};
pub use value::{unknown_key, values_of, Dialect, FromValue, Value};

use crate::error::input;
use crate::units::{parse, Dim};
use crate::InputError;
use tetherdyn_models::body::Body;
use tetherdyn_models::material::Material;

/// The allowed names of every choice field, one list each: the library's parsers name them in
/// their errors, and front ends show them (the CLI's `--help` and shell completions).
pub mod choices {
    /// `formulation`: the orbital-frame (Cartesian) or the dissertation's spherical equations.
    pub const FORMULATION: &[&str] = &["cartesian", "spherical"];
    /// `method`: the scalar integrator (`rk45` and `dp5` are accepted as aliases of dopri5).
    pub const METHOD: &[&str] = &["dopri5", "dop853"];
    /// `constants`: the physical constants set (`modern` is an alias of earth).
    pub const CONSTANTS: &[&str] = &["earth", "mantri2007"];
    /// `law`: the deployer tension law.
    pub const LAW: &[&str] = &[
        "constant",
        "quadratic",
        "barberpole",
        "feedback",
        "reference",
        "prescribed",
    ];
    /// `brake`: what happens at L' = 0 under a friction law.
    pub const BRAKE: &[&str] = &["locking", "stick-slip"];
    /// `start`: where the centre of mass starts on an elliptic orbit (long tethers).
    pub const START: &[&str] = &["perigee", "apogee"];
    /// `model`: the long-tether model(s) to run.
    pub const LONG_MODEL: &[&str] = &["massless", "bead", "both"];
    /// `model` of `deploy` and `map`: the short-tether dumbbell or the flexible tether.
    pub const SHORT_MODEL: &[&str] = &["dumbbell", "flexible"];
    /// `start` of the flexible model: paying out, or fully deployed on the local vertical.
    pub const FLEX_START: &[&str] = &["deploying", "deployed"];
    /// `integrator` of the flexible model (docs/flexible.md §6).
    pub const FLEX_INTEGRATOR: &[&str] = &["auto", "implicit", "explicit"];
    /// `material` of the flexible model: the materials with a Young's modulus.
    pub const ELASTIC_MATERIAL: &[&str] = tetherdyn_models::material::ElasticMaterial::NAMES;
    /// `body`: the built-in central bodies.
    pub const BODY: &[&str] = tetherdyn_models::body::Body::NAMES;
    /// `material`: the built-in tether materials.
    pub const MATERIAL: &[&str] = tetherdyn_models::material::Material::NAMES;

    /// `field: unknown 'value' (allowed: a, b, c)`.
    pub fn unknown(field: &str, value: &str, allowed: &[&str]) -> crate::InputError {
        crate::error::input(format!(
            "{field}: unknown '{value}' (allowed: {})",
            allowed.join(", ")
        ))
    }
}

/// An optional quantity of `dim` (text with a unit or a bare SI number).
pub fn quantity(field: &str, text: &Option<String>, dim: Dim) -> Result<Option<f64>, InputError> {
    text.as_deref()
        .map(|t| parse(t, dim).map_err(|e| input(format!("{field}: {e}"))))
        .transpose()
}

/// An optional plain finite number.
pub fn number(field: &str, text: &Option<String>) -> Result<Option<f64>, InputError> {
    text.as_deref()
        .map(|t| match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(input(format!("{field}: '{t}' is not a finite number"))),
        })
        .transpose()
}

/// A built-in body by name (`body: unknown 'x' (allowed: ...)` otherwise).
pub fn body(name: &str) -> Result<Body, InputError> {
    Body::by_name(name).ok_or_else(|| {
        input(format!(
            "body: unknown '{name}' (allowed: {})",
            Body::NAMES.join(", ")
        ))
    })
}

/// A built-in material by name (`material: unknown 'x' (allowed: ...)` otherwise).
pub fn material(name: &str) -> Result<Material, InputError> {
    Material::by_name(name).ok_or_else(|| {
        input(format!(
            "material: unknown '{name}' (allowed: {})",
            Material::NAMES.join(", ")
        ))
    })
}
