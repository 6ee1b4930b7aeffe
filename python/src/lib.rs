//! `tetherdyn._core`: the Python extension. Thin, like the CLI: it converts Python arguments to
//! the library's inputs ([`MissionInput`], [`SweepOptions`], [`IpGrid`], [`GridSpec`]), calls the
//! library with the GIL released, and returns numpy arrays and the library's serde JSON (which is
//! what the CLI writes, so the two agree to the last bit). The Python classes live in
//! `tetherdyn/__init__.py`.

use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use serde::Serialize;
use tetherdyn_analysis::api::{self, Cancel, Control, Observer};
use tetherdyn_analysis::elevator::{self as el, ElevatorRequest};
use tetherdyn_analysis::error::compact_numbers;
use tetherdyn_analysis::fields::{choices, Dialect, Value};
use tetherdyn_analysis::flexible::{self as flex, refuse_dumbbell_numerics, FlexMission};
use tetherdyn_analysis::long::{CaseInput, Sample as LongSample};
use tetherdyn_analysis::map::MapModel;
use tetherdyn_analysis::mission::{constants_line, MissionInput, Resolved};
use tetherdyn_analysis::short::deploy::deploy as deploy_run;
use tetherdyn_analysis::short::design::RangeRequest;
use tetherdyn_analysis::short::grid::{Axis, GridSpec};
use tetherdyn_analysis::short::sweep::Numerics;
use tetherdyn_analysis::short::sweep::{IpGrid, Outcome, Summary, SweepOptions};
use tetherdyn_analysis::ErrorKind;
use tetherdyn_models::short::{DimMission, TensionLaw};

create_exception!(
    _core,
    IntegrationError,
    PyRuntimeError,
    "An integration failed (step-size underflow, a non-finite state or the step budget spent)."
);

/// The exception of `kind`, as the library's table names it ([`ErrorKind::python_exception`]),
/// with the CLI's one-line message (long decimals in scientific notation).
fn py_error(kind: ErrorKind, msg: impl std::fmt::Display) -> PyErr {
    let msg = compact_numbers(&msg.to_string());
    match kind.python_exception() {
        "ValueError" => PyValueError::new_err(msg),
        "IntegrationError" => IntegrationError::new_err(msg),
        "OSError" => PyOSError::new_err(msg),
        "KeyboardInterrupt" => PyKeyboardInterrupt::new_err(msg),
        _ => PyRuntimeError::new_err(msg),
    }
}

/// The exception of one of the library's errors, by its kind.
fn lib_error(e: tetherdyn_analysis::Error) -> PyErr {
    py_error(e.kind(), e)
}

/// Bad input: a `ValueError` ([`ErrorKind::Input`]) with the CLI's one-line message.
fn value_error(msg: impl std::fmt::Display) -> PyErr {
    py_error(ErrorKind::Input, msg)
}

/// Every IP outcome, in the order of the codes `map` returns.
const OUTCOMES: [Outcome; 5] = [
    Outcome::Stopped,
    Outcome::Full,
    Outcome::DidNotFinish,
    Outcome::Held,
    Outcome::Failed,
];

/// A keyword's value as the library's loosely typed [`Value`] (the library converts it by the
/// field's kind, as it converts a flag, a JSON field or a mission-file key).
fn py_value(v: &Bound<'_, PyAny>) -> Value {
    if v.is_instance_of::<PyBool>() {
        return Value::Bool(v.extract().unwrap_or(false));
    }
    if let Ok(s) = v.extract::<String>() {
        return Value::Text(s);
    }
    if let Ok(i) = v.extract::<i128>() {
        return Value::Int(i);
    }
    if let Ok(x) = v.extract::<f64>() {
        return Value::Float(x);
    }
    Value::Other(type_name(v))
}

/// The flag spelling of a keyword (`nd_tension` -> `nd-tension`), as the library's messages use.
fn flag(field: &str) -> String {
    field.replace('_', "-")
}

/// Calls `f(key, value)` for each keyword given (a value of None is "not given").
fn each_given<'py>(
    d: &Bound<'py, PyDict>,
    mut f: impl FnMut(&str, &Bound<'py, PyAny>) -> PyResult<()>,
) -> PyResult<()> {
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        if !v.is_none() {
            f(&key, &v)?;
        }
    }
    Ok(())
}

/// A quantity: a string as given ("75mN"), a number as its shortest round-trip decimal in SI.
fn quantity(v: &Bound<'_, PyAny>, field: &str) -> PyResult<String> {
    if let Ok(s) = v.extract::<String>() {
        return Ok(s);
    }
    if !v.is_instance_of::<PyBool>() {
        if let Ok(x) = v.extract::<f64>() {
            return Ok(format!("{x}"));
        }
    }
    Err(value_error(format!(
        "{}: expected a number (SI) or a string with a unit such as \"75mN\", got {}",
        flag(field),
        v.get_type().name()?
    )))
}

/// A plain number (nondimensional values, gains).
fn number(v: &Bound<'_, PyAny>, field: &str) -> PyResult<f64> {
    if !v.is_instance_of::<PyBool>() {
        if let Ok(x) = v.extract::<f64>() {
            return Ok(x);
        }
    }
    Err(value_error(format!(
        "{}: expected a number, got {}",
        flag(field),
        v.get_type().name()?
    )))
}

fn text(v: &Bound<'_, PyAny>, field: &str) -> PyResult<String> {
    v.extract::<String>().map_err(|_| {
        value_error(format!(
            "{}: expected a string, got {}",
            flag(field),
            type_name(v)
        ))
    })
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// Whether the fields choose the flexible model (`model="flexible"`; default the dumbbell); an
/// unknown model is the CLI's `model: unknown ...` error.
fn is_flexible(fields: &Bound<'_, PyDict>) -> PyResult<bool> {
    match fields.get_item("model")? {
        Some(v) if !v.is_none() => {
            let name = text(&v, "model")?;
            if !choices::SHORT_MODEL.contains(&name.as_str()) {
                return Err(value_error(choices::unknown(
                    "model",
                    &name,
                    choices::SHORT_MODEL,
                )));
            }
            Ok(name == "flexible")
        }
        _ => Ok(false),
    }
}

/// The library's mission input from keyword fields (None = not given); `file` is read first and
/// the fields override it, as the CLI's flags override `--mission`. `model` is read by
/// [`is_flexible`]; the flexible model's fields go into [`MissionInput::flex`] (the dumbbell
/// refuses them by name when it resolves).
fn mission_input(fields: &Bound<'_, PyDict>) -> PyResult<(MissionInput, Option<String>)> {
    mission_input_with(fields, |_| {})
}

/// [`mission_input`] with more fields set before the file is read under them (`deploy`'s theta
/// and phi of the flexible model).
fn mission_input_with(
    fields: &Bound<'_, PyDict>,
    extra: impl FnOnce(&mut MissionInput),
) -> PyResult<(MissionInput, Option<String>)> {
    let mut m = MissionInput::default();
    let mut file = None;
    each_given(fields, |key, v| {
        if key == "file" {
            file = Some(std::path::PathBuf::from(text(v, "mission")?));
            return Ok(());
        }
        m.set_fields([(key, py_value(v))], Dialect::Python)
            .map_err(value_error)
    })?;
    extra(&mut m);
    match file {
        Some(p) => {
            let f = MissionInput::from_file(&p).map_err(value_error)?;
            Ok((m.over(f.input), f.note))
        }
        None => Ok((m, None)),
    }
}

/// Refuses the first keyword of `fields` and `opts` that `command` does not accept: the
/// library's rule, as the CLI applies it to its flags and the server to its fields
/// ([`tetherdyn_analysis::fields::refuse`]).
fn accepted_by(command: &str, fields: &Bound<'_, PyDict>, opts: &Bound<'_, PyDict>) -> PyResult<()> {
    let mut given = Vec::new();
    for d in [fields, opts] {
        each_given(d, |key, _| {
            given.push(key.to_string());
            Ok(())
        })?;
    }
    tetherdyn_analysis::fields::refuse(command, given).map_err(value_error)
}

/// Refuses a flexible mission where only the dumbbell runs (`what`: the function's name).
fn dumbbell_only(fields: &Bound<'_, PyDict>, what: &str) -> PyResult<()> {
    if is_flexible(fields)? {
        return Err(value_error(format!(
            "model: {what} runs the dumbbell; the flexible model runs in deploy and map"
        )));
    }
    Ok(())
}

fn resolved(fields: &Bound<'_, PyDict>, sweepable: bool) -> PyResult<Resolved> {
    dumbbell_only(fields, "this function")?;
    let (m, _note) = mission_input(fields)?;
    if sweepable {
        m.resolve_sweepable()
    } else {
        m.resolve()
    }
    .map_err(value_error)
}

/// Integrator options from keywords: rtol, atol, eps, time_limit, formulation, method.
fn options(o: &Bound<'_, PyDict>) -> PyResult<SweepOptions> {
    let mut s = SweepOptions::default();
    each_given(o, |key, v| {
        match key {
            "rtol" => s.rtol = number(v, key)?,
            "atol" => s.atol = number(v, key)?,
            "eps" => s.eps = number(v, key)?,
            "time_limit" => s.t_max = number(v, key)?,
            "formulation" => s.set_formulation(&text(v, key)?).map_err(value_error)?,
            "method" => s.set_method(&text(v, key)?).map_err(value_error)?,
            other => {
                return Err(value_error(format!(
                    "options: unknown option '{other}' (allowed: rtol, atol, eps, time_limit, formulation, method)"
                )))
            }
        }
        Ok(())
    })?;
    s.validate().map_err(value_error)?;
    Ok(s)
}

/// A (min, max) pair.
fn pair(v: &Bound<'_, PyAny>, field: &str) -> PyResult<(f64, f64)> {
    v.extract::<(f64, f64)>().map_err(|_| {
        value_error(format!(
            "{}: expected (min, max), got {}",
            flag(field),
            type_name(v)
        ))
    })
}

/// The IP grid: ip_step (degrees), theta_range, phi_range.
fn ip_grid(
    ip_step: Option<f64>,
    theta: Option<&Bound<'_, PyAny>>,
    phi: Option<&Bound<'_, PyAny>>,
) -> PyResult<IpGrid> {
    let mut g = IpGrid::default();
    if let Some(s) = ip_step {
        g.step_deg = s;
    }
    if let Some(t) = theta.filter(|t| !t.is_none()) {
        (g.theta_min_deg, g.theta_max_deg) = pair(t, "theta_range")?;
    }
    if let Some(p) = phi.filter(|p| !p.is_none()) {
        (g.phi_min_deg, g.phi_max_deg) = pair(p, "phi_range")?;
    }
    g.validate().map_err(value_error)?;
    Ok(g)
}

/// Keyword `key` of the grouped keywords `args` as a `T`, `default` when absent. A value of the
/// wrong type fails exactly as pyo3's own keyword extraction does (`argument 'key': ...`), so a
/// grouped keyword reads as it did when it was a keyword of its own.
fn arg<'py, T: FromPyObject<'py>>(args: &Bound<'py, PyDict>, key: &str, default: T) -> PyResult<T> {
    match args.get_item(key)? {
        None => Ok(default),
        Some(v) => v
            .extract()
            .map_err(|e| pyo3::impl_::extract_argument::argument_extraction_error(args.py(), key, e)),
    }
}

/// The IP-grid and failure keywords of the map-like functions, grouped in one dict `ips`:
/// ip_step (None), theta_range (None), phi_range (None) and keep_going (false).
struct IpArgs<'py> {
    ip_step: Option<f64>,
    theta_range: Option<Bound<'py, PyAny>>,
    phi_range: Option<Bound<'py, PyAny>>,
    keep_going: bool,
}

impl<'py> IpArgs<'py> {
    /// The keywords of `ips`, read in the order of the former keyword signature.
    fn from_dict(ips: &Bound<'py, PyDict>) -> PyResult<Self> {
        Ok(IpArgs {
            ip_step: arg(ips, "ip_step", None)?,
            theta_range: arg(ips, "theta_range", None)?,
            phi_range: arg(ips, "phi_range", None)?,
            keep_going: arg(ips, "keep_going", false)?,
        })
    }

    /// The IP grid of these keywords ([`ip_grid`]).
    fn grid(&self) -> PyResult<IpGrid> {
        ip_grid(self.ip_step, self.theta_range.as_ref(), self.phi_range.as_ref())
    }
}

/// Python's failure policy for the command layer (`tetherdyn_analysis::api`): failed
/// integrations are an `IntegrationError` unless `keep_going`, which keeps them silently.
fn failures(keep_going: bool) -> tetherdyn_analysis::error::Failures {
    tetherdyn_analysis::error::Failures {
        keep_going,
        remedy: "pass keep_going=True".into(),
        kept: None,
    }
}

/// The mission's keyword fields (None = not given) and the mission file (`file`), not yet read:
/// the command layer reads it under the fields (`tetherdyn_analysis::api`).
fn mission_fields(fields: &Bound<'_, PyDict>) -> PyResult<(MissionInput, Option<std::path::PathBuf>)> {
    let mut m = MissionInput::default();
    let mut file = None;
    each_given(fields, |key, v| {
        if key == "file" {
            file = Some(std::path::PathBuf::from(text(v, "mission")?));
            return Ok(());
        }
        m.set_fields([(key, py_value(v))], Dialect::Python)
            .map_err(value_error)
    })?;
    Ok((m, file))
}

fn json<T: Serialize>(v: &T) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// What a resolved mission is: its label, nondimensional point, law and dimensional fields.
#[derive(Serialize)]
struct MissionInfo<'a> {
    label: &'a str,
    nd_tension: f64,
    nd_speed: f64,
    law: &'a str,
    tension_law: TensionLaw,
    brake: &'static str,
    mission: Option<&'a DimMission>,
    constants: String,
}

/// Resolves and validates a mission; returns its description as JSON and the file's
/// deprecation note (or None).
#[pyfunction]
#[pyo3(signature = (fields, sweepable=false))]
fn resolve_mission(fields: &Bound<'_, PyDict>, sweepable: bool) -> PyResult<(String, Option<String>)> {
    if is_flexible(fields)? {
        let (m, note) = mission_input(fields)?;
        let fm = flex::resolve_mission(&m).map_err(value_error)?;
        return Ok((json(&FlexInfo::new(&fm))?, note));
    }
    let (m, note) = mission_input(fields)?;
    let r = if sweepable {
        m.resolve_sweepable()
    } else {
        m.resolve()
    }
    .map_err(value_error)?;
    let info = MissionInfo {
        label: &r.label,
        nd_tension: r.nd.nd_tension,
        nd_speed: r.nd.nd_speed,
        law: if r.prescribed.is_some() {
            "prescribed"
        } else {
            r.law.name()
        },
        tension_law: r.law,
        brake: r.brake.name(),
        mission: r.dim.as_ref(),
        constants: constants_line(&r),
    };
    Ok((json(&info)?, note))
}

/// One deployment: the summary as JSON (the CLI's `deploy --json` without `out_dir`) and the
/// time-series columns as numpy arrays (dimensional columns only for a dimensional mission).
#[pyfunction]
fn deploy<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    theta: f64,
    phi: f64,
    opts: &Bound<'py, PyDict>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    accepted_by("deploy", fields, opts)?;
    dumbbell_only(fields, "this function")?;
    let (mission, _note) = mission_input(fields)?;
    let req = api::deploy::Request {
        mission,
        theta: Some(theta),
        phi: Some(phi),
        numerics: numerics(opts)?,
        dialect: Dialect::Python,
        ..api::deploy::Request::default()
    };
    let r = py
        .allow_threads(|| api::deploy::run(&req, &Control::quiet()))
        .map_err(lib_error)?;
    let api::deploy::Report::Dumbbell(d) = r else {
        unreachable!("a dumbbell request")
    };
    let d = d.deployment;
    let cols = PyDict::new(py);
    let rows = &d.rows;
    macro_rules! col {
        ($name:ident) => {
            cols.set_item(
                stringify!($name),
                rows.iter()
                    .map(|r| r.$name)
                    .collect::<Vec<f64>>()
                    .into_pyarray(py),
            )?;
        };
        (opt $name:ident) => {
            if rows.first().is_some_and(|r| r.$name.is_some()) {
                cols.set_item(
                    stringify!($name),
                    rows.iter()
                        .map(|r| r.$name.unwrap_or(0.0))
                        .collect::<Vec<f64>>()
                        .into_pyarray(py),
                )?;
            }
        };
    }
    col!(t_nd);
    col!(opt t_s);
    col!(length_frac);
    col!(opt length_m);
    col!(length_rate_nd);
    col!(opt length_rate_m_s);
    col!(theta_deg);
    col!(phi_deg);
    col!(theta_rate_nd);
    col!(phi_rate_nd);
    col!(tension_nd);
    col!(opt tension_n);
    Ok((json(&d.summary)?, cols))
}

/// A map's summary as JSON: the library's [`Summary`] with the mission's point and the grid.
#[derive(Serialize)]
struct MapOut<'a> {
    label: &'a str,
    nd_tension: f64,
    nd_speed: f64,
    summary: &'a Summary,
    trajectories_integrated: usize,
    ip_grid: IpGrid,
    options: SweepOptions,
}

/// The per-IP arrays of a map, either model: theta0 and phi0, and the final length fraction, the
/// nondimensional stop time and the outcome code (into OUTCOMES) with theta0 rows, phi0 columns.
fn sweep_arrays<'py>(
    py: Python<'py>,
    grid: &IpGrid,
    sw: &tetherdyn_analysis::short::sweep::Sweep,
) -> PyResult<Bound<'py, PyDict>> {
    let (thetas, phis) = (grid.thetas(), grid.phis());
    let shape = [thetas.len(), phis.len()];
    let arrays = PyDict::new(py);
    arrays.set_item("theta_deg", thetas.into_pyarray(py))?;
    arrays.set_item("phi_deg", phis.into_pyarray(py))?;
    let put = |name: &str, v: Vec<f64>| -> PyResult<()> {
        arrays.set_item(name, v.into_pyarray(py).reshape(shape)?)
    };
    put(
        "final_length",
        sw.ips.iter().map(|r| r.end.final_fraction).collect(),
    )?;
    put("stop_time_nd", sw.ips.iter().map(|r| r.end.stop_time).collect())?;
    // Outcomes as codes into OUTCOMES (a string per IP would cost more than the map).
    let codes: Vec<u8> = sw
        .ips
        .iter()
        .map(|r| OUTCOMES.iter().position(|&o| o == r.end.outcome).unwrap_or(0) as u8)
        .collect();
    arrays.set_item("outcome_code", codes.into_pyarray(py).reshape(shape)?)?;
    Ok(arrays)
}

/// A whole IP map: the summary as JSON and per-IP arrays (theta0 rows, phi0 columns).
#[pyfunction]
#[pyo3(signature = (fields, opts, ips))]
fn map<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    opts: &Bound<'py, PyDict>,
    ips: &Bound<'py, PyDict>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let ips = IpArgs::from_dict(ips)?;
    accepted_by("map", fields, opts)?;
    dumbbell_only(fields, "this function")?;
    let (mission, _note) = mission_input(fields)?;
    let numerics = numerics(opts)?;
    let grid = ips.grid()?;
    let w = run_map(py, mission, numerics, grid, ips.keep_going, None)?;
    let tetherdyn_analysis::formats::MapHead::Dumbbell(h) = &w.head else {
        unreachable!("a dumbbell map")
    };
    let sw = w.sweep();
    let arrays = sweep_arrays(py, &grid, sw)?;
    let out = MapOut {
        label: &h.label,
        nd_tension: h.nd_tension,
        nd_speed: h.nd_speed,
        summary: &sw.summary,
        trajectories_integrated: sw.trajectories,
        ip_grid: grid,
        options: h.options,
    };
    Ok((json(&out)?, arrays))
}

/// Integrator options from keywords (rtol, atol, eps, time_limit, formulation, method) as the
/// library's [`Numerics`]; the command layer validates them.
fn numerics(o: &Bound<'_, PyDict>) -> PyResult<Numerics> {
    let mut n = Numerics::default();
    each_given(o, |key, v| {
        match key {
            "rtol" => n.rtol = Some(number(v, key)?),
            "atol" => n.atol = Some(number(v, key)?),
            "eps" => n.eps = Some(number(v, key)?),
            "time_limit" => n.time_limit = Some(number(v, key)?),
            "formulation" => n.formulation = Some(text(v, key)?),
            "method" => n.method = Some(text(v, key)?),
            other => {
                return Err(value_error(format!(
                    "options: unknown option '{other}' (allowed: rtol, atol, eps, time_limit, formulation, method)"
                )))
            }
        }
        Ok(())
    })?;
    Ok(n)
}

/// The whole map of `mission` (the flexible model when `model` says so) through the command
/// layer ([`api::map::run`]), with the GIL released.
fn run_map(
    py: Python<'_>,
    mission: MissionInput,
    numerics: Numerics,
    grid: IpGrid,
    keep_going: bool,
    model: Option<&str>,
) -> PyResult<api::map::WholeMap> {
    let req = api::map::Request {
        mission,
        model: model.map(str::to_string),
        grid,
        numerics,
        keep_going,
        dialect: Dialect::Python,
        ..api::map::Request::default()
    };
    // A flexible map takes seconds to minutes: it runs on a worker thread so that Ctrl-C
    // (`KeyboardInterrupt`) cancels it ([`run_api`]). A dumbbell map takes about a millisecond
    // at the default grid, where a worker thread's start would be a visible part of the cost.
    let report = if model == Some("flexible") {
        run_api(py, |ctl| api::map::run(&req, ctl))?.0
    } else {
        py.allow_threads(|| api::map::run(&req, &Control::quiet()))
            .map_err(lib_error)?
    };
    match report {
        api::map::Report::Whole(w) => Ok(*w),
        api::map::Report::Shard(_) => unreachable!("an unsharded map"),
    }
}

/// An AD/PFD grid over (T~0, L~'0): the spec as JSON and 2D arrays (T~0 rows, L~'0 columns).
///
/// `args` groups the keywords (each optional, defaults as the wrapper's): nd_tension_range
/// ((0.1, 220.0)), nd_speed_range ((0.2, 22.0)), tension_points (30), speed_points (30),
/// log_tension, log_speed (false), friction_k_nd, ip_step, theta_range, phi_range (None),
/// keep_going (false), law, brake, nd_static_friction (None).
#[pyfunction]
#[pyo3(signature = (opts, args))]
fn grid<'py>(
    py: Python<'py>,
    opts: &Bound<'py, PyDict>,
    args: &Bound<'py, PyDict>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let nd_tension_range: (f64, f64) = arg(args, "nd_tension_range", (0.1, 220.0))?;
    let nd_speed_range: (f64, f64) = arg(args, "nd_speed_range", (0.2, 22.0))?;
    let tension_points: usize = arg(args, "tension_points", 30)?;
    let speed_points: usize = arg(args, "speed_points", 30)?;
    let log_tension: bool = arg(args, "log_tension", false)?;
    let log_speed: bool = arg(args, "log_speed", false)?;
    let friction_k_nd: Option<f64> = arg(args, "friction_k_nd", None)?;
    let ips = IpArgs::from_dict(args)?;
    let law: Option<String> = arg(args, "law", None)?;
    let brake: Option<String> = arg(args, "brake", None)?;
    let nd_static_friction: Option<f64> = arg(args, "nd_static_friction", None)?;
    let mut spec = GridSpec {
        nd_tension: Axis {
            min: nd_tension_range.0,
            max: nd_tension_range.1,
            points: tension_points,
            log: log_tension,
        },
        nd_speed: Axis {
            min: nd_speed_range.0,
            max: nd_speed_range.1,
            points: speed_points,
            log: log_speed,
        },
        ip_grid: ips.grid()?,
        options: options(opts)?,
        nd_k: friction_k_nd,
    };
    // The library's law and brake rules (those of the CLI's grid flags).
    spec.check_law(law.as_deref()).map_err(value_error)?;
    spec.set_brake(brake.as_deref(), nd_static_friction)
        .map_err(value_error)?;
    spec.validate().map_err(value_error)?;
    // No output folder: the command layer computes the grid in memory.
    let req = api::grid::Request {
        spec,
        failures: failures(ips.keep_going),
        ..api::grid::Request::default()
    };
    let rep = run_api(py, |ctl| api::grid::run(&req, ctl))?.0;
    let sums: Vec<Summary> = rep.points.iter().map(|(_, s)| *s).collect();
    let shape = [spec.nd_tension.points, spec.nd_speed.points];
    let arrays = PyDict::new(py);
    arrays.set_item("nd_tension", spec.nd_tension.values().into_pyarray(py))?;
    arrays.set_item("nd_speed", spec.nd_speed.values().into_pyarray(py))?;
    let put = |name: &str, f: &dyn Fn(&Summary) -> f64| -> PyResult<()> {
        let v: Vec<f64> = sums.iter().map(f).collect();
        arrays.set_item(name, v.into_pyarray(py).reshape(shape)?)
    };
    put("ad", &|s| s.ad)?;
    put("pfd", &|s| s.pfd)?;
    put("ad_solid_angle", &|s| s.ad_solid_angle)?;
    put("pfd_solid_angle", &|s| s.pfd_solid_angle)?;
    put("did_not_finish", &|s| s.did_not_finish as f64)?;
    put("grazing", &|s| s.grazing as f64)?;
    Ok((json(&spec)?, arrays))
}

/// Space-elevator sizing (chapter 3): the sizing as JSON (with the body and material used) and
/// the taper profile's columns as numpy arrays.
#[pyfunction]
#[pyo3(signature = (fields, points=501))]
fn elevator<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    points: usize,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let mut req = ElevatorRequest::default();
    each_given(fields, |key, v| {
        let q = || quantity(v, key);
        match key {
            "body" => req.body = Some(text(v, key)?),
            "gm" => req.gm = Some(q()?),
            "radius" => req.radius = Some(q()?),
            "rotation_period" => req.rotation_period = Some(q()?),
            "material" => req.material = Some(text(v, key)?),
            "strength" => req.strength = Some(q()?),
            "density" => req.density = Some(q()?),
            "safety_factor" => req.safety_factor = Some(number(v, key)?),
            "top_radius" => req.top_radius = Some(q()?),
            "payload" => req.payload = Some(q()?),
            "anchor_tension" => req.anchor_tension = Some(q()?),
            other => {
                return Err(value_error(format!(
                    "elevator: unknown field '{other}' (allowed: body, gm, radius, rotation_period, \
                     material, strength, density, safety_factor, top_radius, payload, anchor_tension)"
                )))
            }
        }
        Ok(())
    })?;
    let ereq = api::elevator::Request {
        elevator: req,
        points,
        ..api::elevator::Request::default()
    };
    let (r, _notes) = run_api(py, |ctl| api::elevator::run(&ereq, ctl))?;
    let inp = &r.input;
    #[derive(Serialize)]
    struct Out<'a> {
        body: &'a str,
        material: &'a str,
        strength_pa: f64,
        density_kg_m3: f64,
        safety_factor: f64,
        top_radius_default: bool,
        sizing: &'a el::Sizing,
    }
    let out = Out {
        body: &inp.body.name,
        material: &inp.material.name,
        strength_pa: inp.material.strength_pa,
        density_kg_m3: inp.material.density_kg_m3,
        safety_factor: inp.safety_factor,
        top_radius_default: r.top_default,
        sizing: &r.sizing,
    };
    let cols = PyDict::new(py);
    let col = |f: &dyn Fn(&el::ProfilePoint) -> f64| -> Vec<f64> { r.profile.iter().map(f).collect() };
    cols.set_item("radius_m", col(&|p| p.radius_m).into_pyarray(py))?;
    cols.set_item("altitude_m", col(&|p| p.altitude_m).into_pyarray(py))?;
    cols.set_item("area_ratio", col(&|p| p.area_ratio).into_pyarray(py))?;
    Ok((json(&out)?, cols))
}

/// The notes of a run through the library's command layer (a case file's deprecation note), in
/// the order they came.
#[derive(Default)]
struct Notes(std::sync::Mutex<Vec<String>>);

impl Observer for Notes {
    fn note(&self, line: &str) {
        if let Ok(mut v) = self.0.lock() {
            v.push(line.to_string());
        }
    }
}

/// Runs one command of the library's command layer ([`api`]) on a worker thread, the GIL
/// released: its report and its notes, or its error as the exception of its kind. Ctrl-C
/// (Python's `KeyboardInterrupt`, seen by `check_signals` while waiting) sets the run's
/// [`Cancel`]; the run stops at its next check and the `KeyboardInterrupt` is raised.
fn run_api<R: Send>(
    py: Python<'_>,
    f: impl FnOnce(&Control) -> Result<R, tetherdyn_analysis::Error> + Send,
) -> PyResult<(R, Vec<String>)> {
    use std::sync::mpsc::{channel, RecvTimeoutError};
    let notes = Notes::default();
    let cancel = Cancel::new();
    let (tx, mut rx) = channel();
    let mut signal = None;
    let r = std::thread::scope(|s| {
        let ctl = Control::new(cancel.clone(), &notes);
        s.spawn(move || {
            let _ = tx.send(f(&ctl));
        });
        loop {
            let (got, back) = py.allow_threads(move || {
                let got = rx.recv_timeout(std::time::Duration::from_millis(50));
                (got, rx)
            });
            rx = back;
            match got {
                Ok(r) => break Some(r),
                // The worker panicked: the scope passes the panic on.
                Err(RecvTimeoutError::Disconnected) => break None,
                Err(RecvTimeoutError::Timeout) => {
                    if signal.is_none() {
                        if let Err(e) = py.check_signals() {
                            cancel.cancel();
                            signal = Some(e);
                        }
                    }
                }
            }
        }
    });
    if let Some(e) = signal {
        return Err(e);
    }
    let r = r.ok_or_else(|| PyRuntimeError::new_err("the run's worker thread panicked"))?;
    let notes = notes.0.into_inner().unwrap_or_default();
    Ok((r.map_err(lib_error)?, notes))
}

/// Sets the case field `key` of `c` from a keyword (`false`: not a case field).
fn case_field(c: &mut CaseInput, key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    let q = || quantity(v, key).map(Some);
    let slot = match key {
        "mass" => &mut c.mass,
        "mass_ratio" => &mut c.mass_ratio,
        "speed" => &mut c.speed,
        "initial_length" => &mut c.initial_length,
        "final_length" => &mut c.final_length,
        "altitude" => &mut c.altitude,
        "eccentricity" => &mut c.eccentricity,
        "start" => {
            c.start = Some(text(v, key)?);
            return Ok(true);
        }
        "theta" => &mut c.theta,
        "duration" => &mut c.duration,
        "linear_density" => &mut c.linear_density,
        "bead_spacing" => &mut c.bead_spacing,
        "thrust_a" => &mut c.thrust_a,
        "thrust_b" => &mut c.thrust_b,
        "escape_radius" => &mut c.escape_radius,
        "body" => {
            c.body = Some(text(v, key)?);
            return Ok(true);
        }
        "rtol" => &mut c.rtol,
        "samples" => &mut c.samples,
        _ => return Ok(false),
    };
    *slot = q()?;
    Ok(true)
}

/// Long-tether deployments (chapter 4), one per model (`tetherdyn long`, through
/// `tetherdyn_analysis::api::long`): each run's summary as JSON (the CLI's `long --json` run
/// fields) and its sampled trajectory as numpy arrays, and the notes (a case file's deprecation
/// note). `case`: a TOML case file under the keywords.
#[pyfunction]
#[pyo3(signature = (fields, case=None))]
#[allow(clippy::type_complexity)]
fn long<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    case: Option<std::path::PathBuf>,
) -> PyResult<(Vec<(String, Bound<'py, PyDict>)>, Vec<String>)> {
    let mut c = CaseInput::default();
    each_given(fields, |key, v| {
        if case_field(&mut c, key, v)? {
            return Ok(());
        }
        match key {
            "model" => c.model = Some(text(v, key)?),
            "material" => c.material = Some(text(v, key)?),
            "area" => c.area = Some(quantity(v, key)?),
            other => {
                return Err(value_error(format!(
                    "long: unknown field '{other}' (allowed: mass, mass_ratio, speed, initial_length, \
                     final_length, altitude, eccentricity, start, theta, duration, linear_density, \
                     bead_spacing, thrust_a, thrust_b, escape_radius, body, rtol, samples, model, \
                     material, area, case)"
                )))
            }
        }
        Ok(())
    })?;
    let req = api::long::Request {
        case: c,
        case_file: case,
    };
    let (report, notes) = run_api(py, |ctl| api::long::run(&req, ctl))?;
    let mut out = Vec::new();
    for r in &report.runs {
        out.push((json(&r.result)?, long_series(py, &r.result.samples)?));
    }
    Ok((out, notes))
}

/// Mission design (§2.4.1): adjusts a mission's T0, mbar and L'0 inside operating ranges to meet a
/// target; the library's `DesignReport` as JSON (SI units).
#[pyfunction]
#[pyo3(signature = (fields, opts, ranges, ips))]
fn design<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    opts: &Bound<'py, PyDict>,
    ranges: &Bound<'py, PyDict>,
    ips: &Bound<'py, PyDict>,
) -> PyResult<String> {
    let ips = IpArgs::from_dict(ips)?;
    accepted_by("design", fields, opts)?;
    dumbbell_only(fields, "design")?;
    let (mission, file) = mission_fields(fields)?;
    let mut req = RangeRequest::default();
    each_given(ranges, |key, v| {
        if !range_field(&mut req, key, v)? {
            return Err(value_error(format!("design: unknown field '{key}'")));
        }
        Ok(())
    })?;
    let req = api::design::Request {
        mission,
        file,
        ranges: req,
        ip_grid: ips.grid()?,
        options: options(opts)?,
        failures: failures(ips.keep_going),
        ..api::design::Request::default()
    };
    let rep = run_api(py, |ctl| api::design::run(&req, ctl))?.0;
    json(&rep.design)
}

/// Mission identification (§2.4.2): designs for a new mission from operating ranges at h and Lf;
/// the library's `IdentifyReport` as JSON (SI units), with the file's design evaluated when a
/// mission file was given.
#[pyfunction]
#[pyo3(signature = (fields, opts, request, ips))]
fn identify<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    opts: &Bound<'py, PyDict>,
    request: &Bound<'py, PyDict>,
    ips: &Bound<'py, PyDict>,
) -> PyResult<String> {
    let ips = IpArgs::from_dict(ips)?;
    accepted_by("identify", fields, opts)?;
    dumbbell_only(fields, "identify")?;
    let (mission, file) = mission_fields(fields)?;
    let mut req = api::identify::Request {
        mission,
        file,
        failures: failures(ips.keep_going),
        ..api::identify::Request::default()
    };
    each_given(request, |key, v| {
        match key {
            "altitude" => req.altitude = Some(quantity(v, key)?),
            "length" => req.length = Some(quantity(v, key)?),
            "constants" => req.constants = Some(text(v, key)?),
            "subgrid_points" => req.subgrid_points = Some(v.extract()?),
            "designs" => req.designs = Some(v.extract()?),
            other => {
                if !range_field(&mut req.ranges, other, v)? {
                    return Err(value_error(format!("identify: unknown field '{other}'")));
                }
            }
        }
        Ok(())
    })?;
    req.ip_grid = ips.grid()?;
    req.options = options(opts)?;
    let rep = run_api(py, |ctl| api::identify::run(&req, ctl))?.0;
    #[derive(Serialize)]
    struct Out<'a> {
        constants: &'a str,
        report: &'a tetherdyn_analysis::short::design::IdentifyReport,
        file_design: &'a Option<tetherdyn_analysis::short::design::Evaluation>,
    }
    json(&Out {
        constants: &rep.constants,
        report: &rep.identify,
        file_design: &rep.file_design,
    })
}

/// Sets `key` of the operating ranges and target shared by design and identify; false when `key`
/// is none of theirs.
fn range_field(r: &mut RangeRequest, key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    match key {
        "tension_range" => r.tension_range = Some(range_text(v, key)?),
        "speed_range" => r.speed_range = Some(range_text(v, key)?),
        "mass_range" => r.mass_range = Some(range_text(v, key)?),
        "target_pfd" => r.target_pfd = Some(number(v, key)?),
        "target_ad" => r.target_ad = Some(number(v, key)?),
        _ => return Ok(false),
    }
    Ok(true)
}

/// A range as "MIN,MAX" text: a string as given, or a (min, max) pair of strings or SI numbers.
fn range_text(v: &Bound<'_, PyAny>, field: &str) -> PyResult<String> {
    if let Ok(s) = v.extract::<String>() {
        return Ok(s);
    }
    if let Ok((a, b)) = v.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>)>() {
        return Ok(format!("{},{}", quantity(&a, field)?, quantity(&b, field)?));
    }
    Err(value_error(format!(
        "{}: expected (min, max) or \"MIN,MAX\", got {}",
        flag(field),
        type_name(v)
    )))
}

/// What a resolved flexible mission is: the dumbbell mission's description (its nondimensional
/// point, law, dimensional fields with mbar) and the flexible model's own numbers.
#[derive(Serialize)]
struct FlexInfo<'a> {
    model: &'static str,
    label: &'a str,
    nd_tension: f64,
    nd_speed: f64,
    law: &'static str,
    tension_law: TensionLaw,
    brake: &'static str,
    mission: Option<&'a DimMission>,
    constants: String,
    mass_a_kg: f64,
    mass_b_kg: f64,
    mbar_kg: f64,
    segments: usize,
    length_m: f64,
    linear_density_kg_m: f64,
    axial_stiffness_n: f64,
    start: &'static str,
}

impl<'a> FlexInfo<'a> {
    fn new(fm: &'a FlexMission) -> Self {
        let i = &fm.input;
        FlexInfo {
            model: "flexible",
            label: &fm.label,
            nd_tension: fm.short.nd.nd_tension,
            nd_speed: fm.short.nd.nd_speed,
            law: fm.short.law.name(),
            tension_law: fm.short.law,
            brake: fm.short.brake.name(),
            mission: fm.short.dim.as_ref(),
            constants: constants_line(&fm.short),
            mass_a_kg: i.mass_a_kg,
            mass_b_kg: i.mass_b_kg,
            mbar_kg: fm.mbar_kg,
            segments: i.segments,
            length_m: i.length_m,
            linear_density_kg_m: i.density_kg_m,
            axial_stiffness_n: i.ea_n(),
            start: match i.start {
                flex::Start::Deploying { .. } => "deploying",
                flex::Start::Deployed { .. } => "deployed",
            },
        }
    }
}

/// One flexible run (`deploy --model flexible`): the report as JSON (the CLI's `--json` without
/// `runtime_s` and `out_dir`), the samples' columns (trajectory.csv), every body's position at
/// every sample (nodes.csv: `t_s`, `node` from A = 0 to B, `x_m`, `y_m`, `z_m` in the orbital
/// frame relative to A) and every link's tension (`t_s`, `link` from A's = 0, `tension_n`).
#[pyfunction]
#[pyo3(signature = (fields, opts, theta=None, phi=None))]
#[allow(clippy::type_complexity)]
fn flexible_deploy<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    opts: &Bound<'py, PyDict>,
    theta: Option<f64>,
    phi: Option<f64>,
) -> PyResult<(String, Bound<'py, PyDict>, Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let (mission, _note) = mission_input(fields)?;
    let req = api::deploy::Request {
        mission,
        model: Some("flexible".into()),
        theta,
        phi,
        numerics: numerics(opts)?,
        dialect: Dialect::Python,
        ..api::deploy::Request::default()
    };
    let rep = run_api(py, |ctl| api::deploy::run(&req, ctl))?.0;
    let api::deploy::Report::Flexible(d) = rep else {
        unreachable!("a flexible request")
    };
    let r = &d.run;
    let cols = PyDict::new(py);
    macro_rules! col {
        ($name:ident) => {
            cols.set_item(
                stringify!($name),
                r.samples
                    .iter()
                    .map(|x| x.$name)
                    .collect::<Vec<f64>>()
                    .into_pyarray(py),
            )?;
        };
        (int $name:ident) => {
            cols.set_item(
                stringify!($name),
                r.samples
                    .iter()
                    .map(|x| x.$name as i64)
                    .collect::<Vec<i64>>()
                    .into_pyarray(py),
            )?;
        };
    }
    col!(t_s);
    col!(length_deployed_m);
    col!(exit_speed_m_s);
    col!(distance_ab_m);
    col!(theta_deg);
    col!(phi_deg);
    col!(tension_a_n);
    col!(tension_b_n);
    col!(max_strain);
    col!(int slack_segments);
    col!(int nodes);
    col!(energy_j);
    let (mut t, mut node, mut x, mut y, mut z) = (vec![], vec![], vec![], vec![], vec![]);
    let (mut lt, mut link, mut tension) = (vec![], vec![], vec![]);
    for snap in &r.snapshots {
        for (k, p) in snap.positions_m.iter().enumerate() {
            t.push(snap.t_s);
            node.push(k as i64);
            x.push(p[0]);
            y.push(p[1]);
            z.push(p[2]);
        }
        for (k, &f) in snap.tensions_n.iter().enumerate() {
            lt.push(snap.t_s);
            link.push(k as i64);
            tension.push(f);
        }
    }
    let nodes = PyDict::new(py);
    nodes.set_item("t_s", t.into_pyarray(py))?;
    nodes.set_item("node", node.into_pyarray(py))?;
    nodes.set_item("x_m", x.into_pyarray(py))?;
    nodes.set_item("y_m", y.into_pyarray(py))?;
    nodes.set_item("z_m", z.into_pyarray(py))?;
    let links = PyDict::new(py);
    links.set_item("t_s", lt.into_pyarray(py))?;
    links.set_item("link", link.into_pyarray(py))?;
    links.set_item("tension_n", tension.into_pyarray(py))?;
    Ok((json(&d.report)?, cols, nodes, links))
}

/// A flexible map's summary as JSON: the library's [`Summary`] (as the dumbbell's map), the
/// mission's point, the grid, the tolerances and the flexible model's numbers.
#[derive(Serialize)]
struct FlexMapOut<'a> {
    model: &'static str,
    label: &'a str,
    nd_tension: f64,
    nd_speed: f64,
    summary: &'a Summary,
    segments: usize,
    mass_a_kg: f64,
    mass_b_kg: f64,
    mbar_kg: f64,
    max_tension_n: f64,
    ip_grid: IpGrid,
    options: FlexTolerances,
}

#[derive(Serialize)]
struct FlexTolerances {
    rtol: f64,
    atol: f64,
}

/// A flexible map (`map --model flexible`): the summary as JSON and per-IP arrays as `map`'s
/// (theta0 rows, phi0 columns), with the stop time in s and each IP's largest tension.
#[pyfunction]
#[pyo3(signature = (fields, opts, ips))]
fn flexible_map<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    opts: &Bound<'py, PyDict>,
    ips: &Bound<'py, PyDict>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let ips = IpArgs::from_dict(ips)?;
    let (mission, _note) = mission_input(fields)?;
    let numerics = numerics(opts)?;
    let grid = ips.grid()?;
    let w = run_map(py, mission, numerics, grid, ips.keep_going, Some("flexible"))?;
    let (tetherdyn_analysis::formats::MapHead::Flexible(h), MapModel::Flexible { input, omega_rad_s }) =
        (&w.head, &w.spec.as_ref().expect("an unmerged map").model)
    else {
        unreachable!("a flexible map")
    };
    let omega = *omega_rad_s;
    let sw = w.sweep();
    let arrays = sweep_arrays(py, &grid, sw)?;
    let shape = [grid.thetas().len(), grid.phis().len()];
    let put = |name: &str, v: Vec<f64>| -> PyResult<()> {
        arrays.set_item(name, v.into_pyarray(py).reshape(shape)?)
    };
    put(
        "stop_time_s",
        sw.ips.iter().map(|r| r.end.stop_time / omega).collect(),
    )?;
    let tensions = w.ip_max_tension_n.clone().unwrap_or_default();
    put("max_tension_n", tensions)?;
    let out = FlexMapOut {
        model: "flexible",
        label: &h.label,
        nd_tension: h.nd_tension,
        nd_speed: h.nd_speed,
        summary: &sw.summary,
        segments: h.segments,
        mass_a_kg: h.mass_a_kg,
        mass_b_kg: h.mass_b_kg,
        mbar_kg: h.mbar_kg,
        max_tension_n: w.result.max_tension_n.unwrap_or(0.0),
        ip_grid: grid,
        options: FlexTolerances {
            rtol: input.rtol,
            atol: input.atol,
        },
    };
    Ok((json(&out)?, arrays))
}

// --- study, long_study (parity helper) ---
//
// `study`, `long_study` and `validate` call the command layer, as the CLI does
// (`tetherdyn_analysis::api::{study, long_study, validate}`: the lists, the rules and the rows are
// the library's).

use tetherdyn_analysis::api::study::VaryLists;

/// A list keyword (`vary_tension`, `speeds`, ...) as the CLI's comma-separated text: a string as
/// given, a sequence of strings with units or SI numbers, or one number (a list of one).
fn list_text(v: &Bound<'_, PyAny>, field: &str) -> PyResult<String> {
    if let Ok(s) = v.extract::<String>() {
        return Ok(s);
    }
    if let Ok(items) = v.extract::<Vec<Bound<'_, PyAny>>>() {
        let texts = items
            .iter()
            .map(|x| quantity(x, field))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(texts.join(","));
    }
    if !v.is_instance_of::<PyBool>() {
        if let Ok(x) = v.extract::<f64>() {
            return Ok(format!("{x}"));
        }
    }
    Err(value_error(format!(
        "{}: expected a list of values or \"A,B,...\", got {}",
        flag(field),
        type_name(v)
    )))
}

/// The `vary_*` keywords given, as the lists' text.
fn study_lists(vary: &Bound<'_, PyDict>) -> PyResult<VaryLists> {
    const KEYS: [&str; 7] = [
        "vary_tension",
        "vary_mass",
        "vary_mass_a",
        "vary_mass_b",
        "vary_speed",
        "vary_altitude",
        "vary_length",
    ];
    let mut out = VaryLists::default();
    each_given(vary, |key, v| {
        let slot = match key {
            "vary_tension" => &mut out.tension,
            "vary_mass" => &mut out.mass,
            "vary_mass_a" => &mut out.mass_a,
            "vary_mass_b" => &mut out.mass_b,
            "vary_speed" => &mut out.speed,
            "vary_altitude" => &mut out.altitude,
            "vary_length" => &mut out.length,
            _ => {
                return Err(value_error(format!(
                    "study: unknown field '{key}' (allowed: {})",
                    KEYS.join(", ")
                )))
            }
        };
        *slot = Some(list_text(v, key)?);
        Ok(())
    })?;
    Ok(out)
}

/// One-at-a-time parameter studies and Table 2.1 (`tetherdyn study`; a flexible mission runs
/// `study --model flexible`): the rows of study.csv as JSON (the CLI's `--json`), from the
/// command layer (`tetherdyn_analysis::api::study`).
#[pyfunction]
#[pyo3(signature = (fields, opts, vary, ips, table_2_1=false))]
fn study<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    opts: &Bound<'py, PyDict>,
    vary: &Bound<'py, PyDict>,
    ips: &Bound<'py, PyDict>,
    table_2_1: bool,
) -> PyResult<String> {
    let ips = IpArgs::from_dict(ips)?;
    accepted_by("study", fields, opts)?;
    let vary = study_lists(vary)?;
    let flexible = is_flexible(fields)?;
    let (mut rtol, mut atol) = (None, None);
    if flexible {
        let given = |k: &str| -> PyResult<bool> { Ok(opts.get_item(k)?.is_some_and(|v| !v.is_none())) };
        refuse_dumbbell_numerics(
            given("formulation")?,
            given("method")?,
            given("eps")?,
            given("time_limit")?,
        )
        .map_err(value_error)?;
        each_given(opts, |key, v| {
            match key {
                "rtol" => rtol = Some(number(v, key)?),
                "atol" => atol = Some(number(v, key)?),
                _ => {}
            }
            Ok(())
        })?;
    }
    let ip_grid = ips.grid()?;
    let options = if flexible {
        SweepOptions::default()
    } else {
        options(opts)?
    };
    let (mission, file) = mission_fields(fields)?;
    let req = api::study::Request {
        mission,
        file,
        flexible,
        table_2_1,
        vary,
        ip_grid,
        options,
        rtol,
        atol,
        failures: failures(ips.keep_going),
    };
    let rep = run_api(py, |ctl| api::study::run(&req, ctl))?.0;
    json(&rep.rows)
}

/// The sampled trajectory of a long-tether run as numpy arrays (the columns of `long`).
fn long_series<'py>(py: Python<'py>, samples: &[LongSample]) -> PyResult<Bound<'py, PyDict>> {
    let cols = PyDict::new(py);
    let col = |f: &dyn Fn(&LongSample) -> f64| -> Vec<f64> { samples.iter().map(f).collect() };
    cols.set_item("t_s", col(&|x| x.t_s).into_pyarray(py))?;
    cols.set_item("length_m", col(&|x| x.length_m).into_pyarray(py))?;
    cols.set_item("r_m", col(&|x| x.r_m).into_pyarray(py))?;
    cols.set_item("nu_rad", col(&|x| x.nu_rad).into_pyarray(py))?;
    cols.set_item("theta_rad", col(&|x| x.theta_rad).into_pyarray(py))?;
    cols.set_item("length_rate_m_s", col(&|x| x.length_rate_m_s).into_pyarray(py))?;
    cols.set_item("altitude_a_m", col(&|x| x.altitude_a_m).into_pyarray(py))?;
    cols.set_item("altitude_b_m", col(&|x| x.altitude_b_m).into_pyarray(py))?;
    cols.set_item(
        "angular_momentum_kg_m2_s",
        col(&|x| x.angular_momentum_kg_m2_s).into_pyarray(py),
    )?;
    cols.set_item("energy_j", col(&|x| x.energy_j).into_pyarray(py))?;
    Ok(cols)
}

/// Parametric sweeps of long-tether deployments (`tetherdyn long-study`, through
/// `tetherdyn_analysis::api::long_study`): the rows of summary.csv as JSON (the CLI's `--json`
/// `cases`), per case its run as JSON with its sampled trajectory (at most the study's trace
/// samples), and the notes (a study file's deprecation note). `case`: a TOML study file under the
/// keywords.
#[pyfunction]
#[pyo3(signature = (fields, lists, case=None))]
#[allow(clippy::type_complexity)]
fn long_study<'py>(
    py: Python<'py>,
    fields: &Bound<'py, PyDict>,
    lists: &Bound<'py, PyDict>,
    case: Option<std::path::PathBuf>,
) -> PyResult<(String, Vec<(String, Bound<'py, PyDict>)>, Vec<String>)> {
    let mut study = tetherdyn_analysis::long::StudyInput::default();
    each_given(fields, |key, v| {
        if case_field(&mut study.case, key, v)? {
            return Ok(());
        }
        Err(value_error(format!(
            "long_study: unknown field '{key}' (allowed: mass, mass_ratio, speed, \
             initial_length, final_length, altitude, eccentricity, start, theta, duration, \
             linear_density, bead_spacing, thrust_a, thrust_b, escape_radius, body, rtol, \
             samples, model, mass_ratios, speeds, eccentricities, altitudes, thetas, case)"
        )))
    })?;
    each_given(lists, |key, v| {
        let slot = match key {
            "model" => {
                study.model = Some(text(v, key)?);
                return Ok(());
            }
            "mass_ratios" => &mut study.mass_ratios,
            "speeds" => &mut study.speeds,
            "eccentricities" => &mut study.eccentricities,
            "altitudes" => &mut study.altitudes,
            "thetas" => &mut study.thetas,
            other => return Err(value_error(format!("long_study: unknown field '{other}'"))),
        };
        *slot = Some(list_text(v, key)?);
        Ok(())
    })?;
    let req = api::long_study::Request {
        study,
        case_file: case,
        threads: None,
    };
    let (report, notes) = run_api(py, |ctl| api::long_study::run(&req, ctl))?;
    let mut runs = Vec::with_capacity(report.rows.len());
    for r in &report.rows {
        runs.push((json(&r.result)?, long_series(py, &r.result.samples)?));
    }
    Ok((json(&report.table)?, runs, notes))
}

/// The validation cases (`tetherdyn validate`, through `tetherdyn_analysis::api::validate`): the
/// report as JSON, as the CLI's `--json` and validation.json (checks, failed, unsupported, pass,
/// cases). `cases` empty: every case (`quick`: the quick ones).
#[pyfunction]
#[pyo3(signature = (cases=Vec::new(), quick=false))]
fn validate(py: Python<'_>, cases: Vec<String>, quick: bool) -> PyResult<String> {
    let req = api::validate::Request { cases, quick };
    let (report, _notes) = run_api(py, |ctl| api::validate::run(&req, ctl))?;
    json(&report.json())
}

/// The extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(resolve_mission, m)?)?;
    m.add_function(wrap_pyfunction!(deploy, m)?)?;
    m.add_function(wrap_pyfunction!(map, m)?)?;
    m.add_function(wrap_pyfunction!(grid, m)?)?;
    m.add_function(wrap_pyfunction!(elevator, m)?)?;
    m.add_function(wrap_pyfunction!(long, m)?)?;
    m.add_function(wrap_pyfunction!(design, m)?)?;
    m.add_function(wrap_pyfunction!(identify, m)?)?;
    m.add_function(wrap_pyfunction!(flexible_deploy, m)?)?;
    m.add_function(wrap_pyfunction!(flexible_map, m)?)?;
    m.add_function(wrap_pyfunction!(deploy_figure, m)?)?;
    m.add_function(wrap_pyfunction!(map_figure, m)?)?;
    m.add_function(wrap_pyfunction!(grid_figure, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(long_study, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add("IntegrationError", m.py().get_type::<IntegrationError>())?;
    // The mission's keyword arguments: the library's field table in snake_case.
    let fields: Vec<String> = tetherdyn_analysis::fields::FIELDS
        .iter()
        .filter(|f| f.python)
        .map(|f| f.python_name())
        .collect();
    m.add("MISSION_FIELDS", fields)?;
    m.add("OUTCOMES", OUTCOMES.map(|o| o.as_str()).to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

// The figures (tetherdyn-figures, the CLI's drawing code): `to_png` and `to_svg` of the results
// in `tetherdyn/__init__.py`, byte for byte the CLI's files of the same run.

/// A figure that could not be drawn or written: `OSError` with the message and its cause.
fn figure_error(e: impl std::fmt::Display + std::fmt::Debug) -> PyErr {
    pyo3::exceptions::PyOSError::new_err(format!("{e:#}"))
}

/// The figure of one deployment (the CLI's `deploy.png`, or `deploy.svg` with `svg`) to `path`:
/// the run of `deploy` with the same arguments, drawn (a deployment is quick and reproducible to
/// the last bit, so the run is done again rather than kept).
#[pyfunction]
#[pyo3(signature = (path, fields, ip, opts, svg=false))]
fn deploy_figure(
    py: Python<'_>,
    path: std::path::PathBuf,
    fields: &Bound<'_, PyDict>,
    ip: (f64, f64),
    opts: &Bound<'_, PyDict>,
    svg: bool,
) -> PyResult<()> {
    let (theta, phi) = ip;
    let m = resolved(fields, false)?;
    let o = options(opts)?;
    let d = py
        .allow_threads(|| deploy_run(&m, theta, phi, &o))
        .map_err(lib_error)?;
    let fig = tetherdyn_figures::deploy::Figure {
        rows: &d.rows,
        label: &m.label,
        theta,
        phi,
        with_tension: d.with_tension,
        marker: d.marker,
    };
    py.allow_threads(|| tetherdyn_figures::write_figure_atomic(&path, |p| fig.draw(p, svg)))
        .map_err(figure_error)
}

/// A deployment-map figure (the CLI's `deployment_map.png`, with `surface` its
/// `deployment_surface.png`; SVG with `svg`) to `path`, from a map's result: `ip_grid` and
/// `summary` as the JSON of `map`, each IP's final length L/Lf and outcome name, theta-major, and
/// the mission's label as `title`. Only these are drawn, so the IPs' other numbers are left zero.
/// `head` is (title, ip_grid, summary), `ips` is (final_length, outcome).
#[pyfunction]
#[pyo3(signature = (path, head, ips, surface=false, svg=false))]
fn map_figure(
    py: Python<'_>,
    path: std::path::PathBuf,
    head: (String, String, String),
    ips: (Vec<f64>, Vec<String>),
    surface: bool,
    svg: bool,
) -> PyResult<()> {
    let (title, ip_grid, summary) = head;
    let (title, ip_grid, summary) = (title.as_str(), ip_grid.as_str(), summary.as_str());
    let (final_length, outcome) = ips;
    use tetherdyn_analysis::short::sweep::{DeployEnd, IpResult, Sweep};
    use tetherdyn_figures::figures::{deployment_map, MapFigure};
    let grid: IpGrid = serde_json::from_str(ip_grid).map_err(|e| value_error(format!("ip_grid: {e}")))?;
    let summary: Summary = serde_json::from_str(summary).map_err(|e| value_error(format!("summary: {e}")))?;
    let points = grid.points();
    for (name, n) in [("final_length", final_length.len()), ("outcome", outcome.len())] {
        if n != points.len() {
            return Err(value_error(format!(
                "{name}: {n} values for the {} IPs of the grid",
                points.len()
            )));
        }
    }
    let ips = points
        .iter()
        .zip(final_length.iter().zip(&outcome))
        .map(|(&(theta0_deg, phi0_deg), (&final_fraction, name))| {
            let outcome = OUTCOMES
                .into_iter()
                .find(|o| o.as_str() == name)
                .ok_or_else(|| value_error(format!("outcome: unknown outcome {name:?}")))?;
            Ok(IpResult {
                theta0_deg,
                phi0_deg,
                end: DeployEnd {
                    outcome,
                    final_fraction,
                    stop_time: 0.0,
                    steps: 0,
                    rejected: 0,
                    closest_rate: f64::INFINITY,
                },
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let sweep = Sweep {
        grid,
        ips,
        summary,
        trajectories: points.len(),
    };
    let which = if surface {
        MapFigure::Surface
    } else {
        MapFigure::Bands
    };
    py.allow_threads(|| deployment_map(&path, which, &sweep, title, svg))
        .map_err(figure_error)
}

/// A grid heatmap (the CLI's `grid_ad.png` or, with `metric="pfd"`, `grid_pfd.png`; SVG with
/// `svg`) to `path`, from a grid's result: its spec as the JSON of `grid` and AD, PFD (%) with
/// T~0 rows and L~'0 columns (`values` is (ad, pfd)).
#[pyfunction]
#[pyo3(signature = (path, spec, values, metric="ad", svg=false))]
fn grid_figure(
    py: Python<'_>,
    path: std::path::PathBuf,
    spec: &str,
    values: (Vec<Vec<f64>>, Vec<Vec<f64>>),
    metric: &str,
    svg: bool,
) -> PyResult<()> {
    let (ad, pfd) = values;
    use tetherdyn_figures::heatmap::{grid_figure as draw, grid_title, GridValues, Metric};
    let spec: GridSpec = serde_json::from_str(spec).map_err(|e| value_error(format!("spec: {e}")))?;
    let metric = match metric {
        "ad" => Metric::Ad,
        "pfd" => Metric::Pfd,
        other => return Err(value_error(format!("metric: expected ad or pfd, got {other:?}"))),
    };
    let (nt, ns) = (spec.nd_tension.points, spec.nd_speed.points);
    for (name, v) in [("ad", &ad), ("pfd", &pfd)] {
        if v.len() != nt || v.iter().any(|row| row.len() != ns) {
            return Err(value_error(format!(
                "{name}: expected {nt} rows (T~0) of {ns} values (L~'0)"
            )));
        }
    }
    let values = GridValues { spec: &spec, ad, pfd };
    py.allow_threads(|| draw(&path, &values, metric, &grid_title(&spec), svg))
        .map_err(figure_error)
}
