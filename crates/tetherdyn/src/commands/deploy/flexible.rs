//! `deploy --model flexible`: the flexible lumped-mass tether (docs/flexible.md) from the mission
//! flags and file; writes trajectory.csv, nodes.csv (every body's position in the orbital frame at
//! the sample times), summary.json and two figures.

use crate::outln;
use crate::output::{csv_bytes, num, num_sig, short, OutputArgs, OutputGuard};
use anyhow::Result;
use serde::Serialize;
use tetherdyn_analysis::api::deploy::FlexDeploy;
use tetherdyn_analysis::flexible::{FlexInput, FlexReport};
use tetherdyn_figures::flexible::{HistoryFigure, ShapeFigure};
use tetherdyn_figures::write_figure_atomic;

/// One row of trajectory.csv.
#[derive(Serialize)]
struct Row {
    t_s: f64,
    length_deployed_m: f64,
    exit_speed_m_s: f64,
    distance_ab_m: f64,
    theta_deg: f64,
    phi_deg: f64,
    tension_a_n: f64,
    tension_b_n: f64,
    max_strain: f64,
    slack_segments: usize,
    nodes: usize,
    energy_j: f64,
}

/// One row of nodes.csv: body `node` (0 = A, last = B) in the orbital frame, relative to A.
#[derive(Serialize)]
struct NodeRow {
    t_s: f64,
    node: usize,
    x_m: f64,
    y_m: f64,
    z_m: f64,
    /// Tension of the link from this body toward B (empty for B), N.
    tension_to_b_n: Option<f64>,
}

/// summary.json and the `--json` line of `deploy --model flexible`: the library's report, the
/// run time and the output folder.
#[derive(Serialize)]
struct Report {
    #[serde(flatten)]
    report: FlexReport,
    runtime_s: f64,
    out_dir: String,
}

impl std::ops::Deref for Report {
    type Target = FlexReport;
    fn deref(&self) -> &FlexReport {
        &self.report
    }
}

/// Writes trajectory.csv, nodes.csv, summary.json and the figures of a flexible run and prints
/// the report.
pub fn write(o: &OutputArgs, d: &FlexDeploy) -> Result<()> {
    let (fm, r) = (&d.mission, &d.run);
    let rows = r.samples.iter().map(|s| Row {
        t_s: s.t_s,
        length_deployed_m: s.length_deployed_m,
        exit_speed_m_s: s.exit_speed_m_s,
        distance_ab_m: s.distance_ab_m,
        theta_deg: s.theta_deg,
        phi_deg: s.phi_deg,
        tension_a_n: s.tension_a_n,
        tension_b_n: s.tension_b_n,
        max_strain: s.max_strain,
        slack_segments: s.slack_segments,
        nodes: s.nodes,
        energy_j: s.energy_j,
    });
    let nodes = r.snapshots.iter().flat_map(|snap| {
        snap.positions_m.iter().enumerate().map(move |(k, p)| NodeRow {
            t_s: snap.t_s,
            node: k,
            x_m: p[0],
            y_m: p[1],
            z_m: p[2],
            tension_to_b_n: snap.tensions_n.get(k).copied(),
        })
    });
    let mut files = OutputGuard::create(o.out.as_deref(), "deploy")?;
    let dir = files.dir().to_path_buf();
    files.write("trajectory.csv", &csv_bytes(rows)?)?;
    files.write("nodes.csv", &csv_bytes(nodes)?)?;
    let rep = Report {
        report: d.report.clone(),
        runtime_s: d.runtime_s,
        out_dir: dir.display().to_string(),
    };
    files.write("summary.json", serde_json::to_string_pretty(&rep)?.as_bytes())?;
    let shape = ShapeFigure {
        snapshots: &r.snapshots,
        label: &fm.label,
    };
    let hist = HistoryFigure {
        samples: &r.samples,
        label: &fm.label,
        length_m: fm.input.length_m,
    };
    write_figure_atomic(&files.track("flexible_shape.png"), |p| shape.draw(p, false))?;
    write_figure_atomic(&files.track("flexible_history.png"), |p| hist.draw(p, false))?;
    if o.svg {
        write_figure_atomic(&files.track("flexible_shape.svg"), |p| shape.draw(p, true))?;
        write_figure_atomic(&files.track("flexible_history.svg"), |p| hist.draw(p, true))?;
    }
    files.commit();
    if o.json {
        outln!("{}", serde_json::to_string(&rep)?)?;
    } else {
        print_report(&rep, &fm.input)?;
    }
    Ok(())
}

fn print_report(r: &Report, i: &FlexInput) -> Result<()> {
    outln!("mission      {}", r.label)?;
    outln!("constants    {}", r.constants)?;
    outln!(
        "model        flexible: {} segments, EA = {:.4e} N, {} kg/km, damping ratio {}{}{}",
        r.segments,
        r.axial_stiffness_n,
        short(r.linear_density_kg_m * 1e3),
        short(i.damping_ratio),
        if i.j2 { ", J2" } else { "" },
        if i.drag.is_some() { ", drag" } else { "" }
    )?;
    outln!("law          {}", r.law)?;
    outln!(
        "start        {}: theta0 = {} deg, phi0 = {} deg",
        r.start,
        short(r.theta0_deg),
        short(r.phi0_deg)
    )?;
    outln!("outcome      {}", r.outcome)?;
    outln!(
        "final length {} m ({} % of Lf)",
        num_sig(r.final_length_m, 1, 4),
        num_sig(100.0 * r.final_length_fraction, 4, 3)
    )?;
    let deployed = r
        .deployed_at_s
        .map(|t| format!(", full length out at {} s", num_sig(t, 3, 4)))
        .unwrap_or_default();
    outln!(
        "time         {} s = {} min{deployed}",
        num_sig(r.final_time_s, 3, 4),
        num_sig(r.final_time_s / 60.0, 2, 3)
    )?;
    let snap = if r.start == "deploying" && r.deployed_at_s.is_some() {
        format!("; after the lock {} N", num_sig(r.snap_peak_n, 5, 3))
    } else {
        String::new()
    };
    outln!(
        "max tension  {} N at {} s, link {} from A ({} m of tether from A){snap}",
        num_sig(r.max_tension_n, 5, 3),
        num_sig(r.max_tension_t_s, 3, 4),
        r.max_tension_link,
        num_sig(r.max_tension_arc_m, 1, 4),
    )?;
    match r.first_slack_t_s {
        Some(t) => outln!(
            "slack        {} events (first at {} s)",
            r.slack_events,
            num_sig(t, 3, 4)
        )?,
        None => outln!("slack        none")?,
    }
    outln!(
        "bookkeeping  energy drift {:.2e}, angular momentum drift {:.2e}, mass {} kg -> {} kg{}",
        r.energy_drift_rel,
        r.angular_momentum_drift_rel,
        short(r.mass_initial_kg),
        short(r.mass_final_kg),
        if r.start == "deploying" {
            format!(", {} node releases, {} holds of the line", r.releases, r.holds)
        } else {
            String::new()
        }
    )?;
    outln!(
        "steps        {} accepted ({} integrator, {} switches), {} RHS evaluations, {} s",
        r.steps,
        r.integrator,
        r.integrator_switches,
        r.rhs_evaluations,
        num(r.runtime_s, 2)
    )?;
    outln!(
        "wrote        {}/trajectory.csv, nodes.csv, summary.json, flexible_shape.png, flexible_history.png",
        r.out_dir
    )?;
    Ok(())
}
