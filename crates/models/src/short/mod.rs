//! The short/medium-tether deployment model of chapter 2: two end bodies joined by a massless
//! tether paid out against deployer friction, centre of mass on a circular orbit, gravity
//! linearised about the centre of mass (L << R).
//!
//! Two equivalent formulations of the nondimensional equations (2.7–2.9) are provided:
//! [`cartesian::Cartesian`] (orbital/Hill frame, no singularity at phi = ±90°, no trigonometry;
//! the default) and [`spherical::Spherical`] (the dissertation's own angles).
//! Nondimensional time t~ = Omega·t and length L~ = L/Lf (eq. 2.10).

pub mod brake;
pub mod cartesian;
pub mod dimensional;
pub mod lanes;
pub mod mission;
pub mod prescribed;
pub mod spherical;
pub mod tension;

pub use brake::Brake;
pub use mission::{DimMission, MissionError, NdMission};
pub use tension::TensionLaw;

/// Which form of the equations of motion to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Formulation {
    /// Cartesian orbital-frame form (docs/model.md §2.4).
    #[default]
    Cartesian,
    /// Spherical-angle form, eqs. 2.7–2.9.
    Spherical,
}

/// An initial position (IP): in-plane angle theta0 and out-of-plane angle phi0, in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialPosition {
    /// In-plane angle theta(0) from the local vertical, in rad.
    pub theta0_rad: f64,
    /// Out-of-plane angle phi(0), in rad.
    pub phi0_rad: f64,
}

impl InitialPosition {
    /// From angles in degrees.
    pub fn from_deg(theta0_deg: f64, phi0_deg: f64) -> Self {
        Self {
            theta0_rad: theta0_deg.to_radians(),
            phi0_rad: phi0_deg.to_radians(),
        }
    }

    /// Unit vector of the tether direction in the orbital frame
    /// e = (cos phi cos theta, cos phi sin theta, sin phi).
    pub fn unit_vector(&self) -> [f64; 3] {
        let (st, ct) = self.theta0_rad.sin_cos();
        let (sp, cp) = self.phi0_rad.sin_cos();
        [cp * ct, cp * st, sp]
    }
}
