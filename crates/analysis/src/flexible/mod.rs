//! Runs of the flexible lumped-mass tether model ([`tetherdyn_models::flexible`];
//! docs/flexible.md): typed input in SI units, validation with one-line errors, and [`run`],
//! which returns samples, node snapshots in the orbital frame and a summary; [`map`] over the IP
//! grid, [`study`] over one-at-a-time mission changes, [`FlexReport`] for the reports.
//!
//! ```
//! use tetherdyn_analysis::flexible::{run, FlexInput, Start};
//! let mut input = FlexInput::seds_class();
//! input.length_m = 2_000.0;
//! input.segments = 4;
//! input.max_duration_s = 600.0;
//! let out = run(&input).unwrap();
//! assert!(out.summary.final_length_m > 100.0);
//! ```

mod input;
mod map;
mod mission;
mod report;
mod run;
mod study;

pub use input::{law_from_short, DragInput, FlexInput, FlexIntegrator, Orbit, Start, Stiffness};
pub use map::{deploy_end, map, map_base, map_with_stop, run_ip, FlexIp, FlexMap};
pub use mission::{resolve_mission, FlexMission};
pub use report::{first_non_finite, refuse_dumbbell_numerics, resolve_with_numerics, FlexReport};
pub use run::{run, run_with_stop, FlexOutcome, FlexRun, FlexSample, FlexSnapshot, FlexSummary};
pub use study::{one_at_a_time, study, FlexParameter, FlexStudyRow};
pub use tetherdyn_models::flexible::ExitLaw;
