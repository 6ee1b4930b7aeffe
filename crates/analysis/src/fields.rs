//! Parsers of user-input fields shared by every input type (missions, long-tether cases, elevator
//! requests): each names its field in the one-line [`InputError`].

use crate::error::input;
use crate::units::{parse, Dim};
use crate::InputError;
use tetherdyn_models::body::Body;
use tetherdyn_models::material::Material;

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
