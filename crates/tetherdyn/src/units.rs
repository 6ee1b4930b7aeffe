//! Quantities with units: the library's parser ([`tetherdyn_analysis::units`]), re-exported.

pub use tetherdyn_analysis::units::*;
