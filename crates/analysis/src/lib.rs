//! Analyses composed from models and numerics: IP sweeps, AD/PFD metrics, grids, studies,
//! mission design and identification, elevator sizing. Pure functions from typed inputs to typed
//! results; no terminal I/O here. Files are read and written only where every front end needs the
//! same bytes: the input files (mission and case files), the output formats ([`formats`]) and the
//! run folders of resumable and sharded runs ([`resume`]).
//!
//! A whole map of one dimensional mission (the dissertation's Table 2.1, row 5):
//!
//! ```
//! use tetherdyn_analysis::fixtures::table_2_1_base;
//! use tetherdyn_analysis::short::sweep::{sweep, IpGrid, SweepOptions};
//! use tetherdyn_models::short::TensionLaw;
//!
//! let mission = table_2_1_base(); // T0 = 75 mN, mbar = 17.5 kg, L'0 = 4 m/s, h = 1200 km, Lf = 2.85 km
//! let nd = mission.nondimensional(); // eq. 2.10
//! let law = TensionLaw::Constant { nd_tension: nd.nd_tension };
//! let map = sweep(&law, nd.nd_speed, &IpGrid::default(), &SweepOptions::default());
//! assert_eq!(map.summary.n_ips, 1369);
//! assert!((map.summary.pfd - 18.41).abs() < 0.15); // published: PFD 18.41 %, AD 68.65 %
//! assert!((map.summary.ad - 68.65).abs() < 0.3);
//! ```
#![warn(missing_docs)]

pub mod api;
pub mod elevator;
pub mod error;
pub mod fields;
pub mod fixtures;
pub mod flexible;
pub mod flights;
pub mod formats;
pub mod long;
pub mod map;
pub mod mission;
pub mod numfmt;
pub mod reference;
pub mod resume;
pub mod short;
pub mod units;
pub mod validation;

pub use error::{Error, ErrorKind, InputError};
pub use tetherdyn_numerics::RangeError;
