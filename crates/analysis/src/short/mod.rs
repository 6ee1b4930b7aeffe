//! The short tether (the dissertation's chapter 2): one deployment of the dumbbell under any
//! deployer law, sweeps over initial positions and their AD/PFD metrics, grids over
//! (T~0, L~'0), the parametric study of Table 2.1, and mission design and identification.
//!
//! - [`deploy`]: one deployment of a dimensional mission, resampled, in SI units;
//! - [`sweep`]: the IP sweep of the passive laws and the metrics (AD, PFD, bands, solid angles);
//! - [`brake`]: the stick-slip (static/kinetic friction) brake;
//! - [`control`]: the feedback and prescribed deployer laws;
//! - [`grid`]: AD/PFD over (T~0, L~'0), sharded;
//! - [`checkpoint`]: resumable grid runs with a stop flag and a checkpoint store;
//! - [`study`]: one-parameter studies and Table 2.1;
//! - [`design`]: adjusting a mission to a target, and identifying the deployer of a design.

pub mod brake;
pub mod checkpoint;
pub mod control;
pub mod deploy;
pub mod design;
pub mod grid;
pub mod ip;
/// SIMD-lane internals (public only with the `internals` feature, for the throughput bench).
#[cfg(feature = "internals")]
pub mod lanes;
#[cfg(not(feature = "internals"))]
mod lanes;
pub mod study;
pub mod sweep;
