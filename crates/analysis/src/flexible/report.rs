//! The report of one flexible run (`deploy --model flexible --json` and summary.json without
//! the run time and output folder; the Python `deploy` summary): the mission, the run's
//! [`FlexSummary`] and its derived numbers, in SI units. One definition, so every front end
//! prints the same keys and numbers.

use serde::Serialize;

use super::input::Start;
use super::mission::FlexMission;
use super::run::{FlexOutcome, FlexRun};
use crate::error::{bail_input, InputError};
use crate::mission::body_constants;

/// The report of one flexible run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlexReport {
    /// Always `flexible`.
    pub model: &'static str,
    /// The mission's description.
    pub label: String,
    /// The body's constants (`earth (GM = ..., R = ...)`).
    pub constants: String,
    /// The deployer law's name.
    pub law: String,
    /// `deploying` or `deployed`.
    pub start: &'static str,
    /// Initial in-plane angle, deg.
    pub theta0_deg: f64,
    /// Initial out-of-plane angle, deg.
    pub phi0_deg: f64,
    /// Segments N of the full tether.
    pub segments: usize,
    /// Mass of A, kg.
    pub mass_a_kg: f64,
    /// Mass of B, kg.
    pub mass_b_kg: f64,
    /// mbar = ma mb / (ma + mb), kg.
    pub mbar_kg: f64,
    /// Full tether length Lf, m.
    pub length_full_m: f64,
    /// Linear density, kg/m.
    pub linear_density_kg_m: f64,
    /// EA, N.
    pub axial_stiffness_n: f64,
    /// The outcome's name ([`FlexOutcome::name`]).
    pub outcome: &'static str,
    /// The integrator's reason when the outcome is `integration-failed`.
    pub integration_message: Option<String>,
    /// Paid-out length at the end, m.
    pub final_length_m: f64,
    /// Paid-out length at the end over Lf.
    pub final_length_fraction: f64,
    /// Time at the end, s.
    pub final_time_s: f64,
    /// Time the full length was out, s.
    pub deployed_at_s: Option<f64>,
    /// Largest link tension, N.
    pub max_tension_n: f64,
    /// Its time, s.
    pub max_tension_t_s: f64,
    /// Its link, counted from A.
    pub max_tension_link: usize,
    /// Its arc position from A, m.
    pub max_tension_arc_m: f64,
    /// Largest tension after the lock, N.
    pub snap_peak_n: f64,
    /// Taut-to-slack transitions.
    pub slack_events: usize,
    /// First slack time, s.
    pub first_slack_t_s: Option<f64>,
    /// Nodes released.
    pub releases: usize,
    /// Times the deployer held the line.
    pub holds: usize,
    /// Spool catches.
    pub spool_catches: usize,
    /// Energy at the start, J.
    pub energy_initial_j: f64,
    /// Energy at the end, J.
    pub energy_final_j: f64,
    /// (E_end - E_0) / |E_0|.
    pub energy_drift_rel: f64,
    /// Relative angular-momentum drift.
    pub angular_momentum_drift_rel: f64,
    /// Total mass at the start, kg.
    pub mass_initial_kg: f64,
    /// Total mass at the end, kg.
    pub mass_final_kg: f64,
    /// Largest relative momentum change over a release.
    pub release_momentum_jump_rel: f64,
    /// The integrator asked for (`auto`, `implicit` or `explicit`, docs/flexible.md §6).
    pub integrator: &'static str,
    /// Switches between the implicit and the explicit integrator (`auto`).
    pub integrator_switches: usize,
    /// Accepted steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
}

impl FlexReport {
    /// The report of run `r` of mission `fm`.
    pub fn new(fm: &FlexMission, r: &FlexRun) -> FlexReport {
        let i = &fm.input;
        let s = &r.summary;
        let (start, theta, phi) = match i.start {
            Start::Deploying {
                theta_deg, phi_deg, ..
            } => ("deploying", theta_deg, phi_deg),
            Start::Deployed {
                theta_deg, phi_deg, ..
            } => ("deployed", theta_deg, phi_deg),
        };
        FlexReport {
            model: "flexible",
            label: fm.label.clone(),
            constants: body_constants(&i.body, false),
            law: fm.short.law.name().to_string(),
            start,
            theta0_deg: theta,
            phi0_deg: phi,
            segments: i.segments,
            mass_a_kg: i.mass_a_kg,
            mass_b_kg: i.mass_b_kg,
            mbar_kg: fm.mbar_kg,
            length_full_m: i.length_m,
            linear_density_kg_m: i.density_kg_m,
            axial_stiffness_n: i.ea_n(),
            outcome: s.outcome.name(),
            integration_message: match &s.outcome {
                FlexOutcome::IntegrationFailed(m) => Some(m.clone()),
                _ => None,
            },
            final_length_m: s.final_length_m,
            final_length_fraction: s.final_length_m / i.length_m,
            final_time_s: s.final_time_s,
            deployed_at_s: s.deployed_at_s,
            max_tension_n: s.max_tension_n,
            max_tension_t_s: s.max_tension_t_s,
            max_tension_link: s.max_tension_link,
            max_tension_arc_m: s.max_tension_arc_m,
            snap_peak_n: s.snap_peak_n,
            slack_events: s.slack_events,
            first_slack_t_s: s.first_slack_t_s,
            releases: s.releases,
            holds: s.holds,
            spool_catches: s.spool_catches,
            energy_initial_j: s.energy_initial_j,
            energy_final_j: s.energy_final_j,
            energy_drift_rel: s.energy_drift_rel,
            angular_momentum_drift_rel: s.angular_momentum_drift_rel,
            mass_initial_kg: s.mass_initial_kg,
            mass_final_kg: s.mass_final_kg,
            release_momentum_jump_rel: s.release_momentum_jump_rel,
            integrator: i.integrator.name(),
            integrator_switches: s.integrator_switches,
            steps: s.steps,
            rhs_evaluations: s.rhs_evals,
        }
    }
}

/// Refuses the dumbbell's numerics options that the flexible model has no use for, by their
/// flag names (`formulation`, `method`, `eps`, `time-limit`), with the message every front end
/// prints.
pub fn refuse_dumbbell_numerics(
    formulation: bool,
    method: bool,
    eps: bool,
    time_limit: bool,
) -> Result<(), InputError> {
    for (f, given) in [("formulation", formulation), ("method", method), ("eps", eps)] {
        if given {
            bail_input!(
                field = f,
                "not used by the flexible model (it has its own integrators, --integrator, docs/flexible.md §6)"
            );
        }
    }
    if time_limit {
        bail_input!(
            field = "time-limit",
            "not used by the flexible model (give --max-duration, e.g. 6h)"
        );
    }
    Ok(())
}

/// The flexible mission of `input` (the fields over the mission file, deploy's theta and phi
/// among them) with the front end's numerics: the dumbbell's settings refused by name, then the
/// mission resolved, `rtol`, `atol` and the integrator applied and the whole input validated
/// (the order every front end reports the first error in).
pub fn resolve_with_numerics(
    input: &crate::mission::MissionInput,
    n: &crate::short::sweep::Numerics,
) -> Result<FlexMission, InputError> {
    refuse_dumbbell_numerics(
        n.formulation.is_some(),
        n.method.is_some(),
        n.eps.is_some(),
        n.time_limit.is_some(),
    )?;
    let mut fm = super::mission::resolve_mission(input)?;
    if let Some(v) = n.rtol {
        fm.input.rtol = v;
    }
    if let Some(v) = n.atol {
        fm.input.atol = v;
    }
    if let Some(name) = &n.integrator {
        fm.input.integrator = super::input::FlexIntegrator::from_name(name).ok_or_else(|| {
            crate::fields::choices::unknown("integrator", name, crate::fields::choices::FLEX_INTEGRATOR)
        })?;
    }
    fm.input.validate()?;
    Ok(fm)
}

/// The first non-finite value of a flexible run's samples or node snapshots, as the message of
/// a failed integration (no NaN or infinity reaches an output: the project's rule).
pub fn first_non_finite(r: &FlexRun) -> Option<String> {
    let bad_sample = r.samples.iter().find(|s| {
        ![
            s.t_s,
            s.length_deployed_m,
            s.exit_speed_m_s,
            s.distance_ab_m,
            s.theta_deg,
            s.phi_deg,
            s.tension_a_n,
            s.tension_b_n,
            s.max_strain,
            s.energy_j,
        ]
        .iter()
        .all(|v| v.is_finite())
    });
    if let Some(s) = bad_sample {
        return Some(format!(
            "integration: a non-finite value in the sample at t = {} s",
            s.t_s
        ));
    }
    let bad_node = r.snapshots.iter().find(|s| {
        !s.positions_m.iter().flatten().all(|v| v.is_finite()) || !s.tensions_n.iter().all(|v| v.is_finite())
    });
    bad_node.map(|s| format!("integration: a non-finite node position at t = {} s", s.t_s))
}
