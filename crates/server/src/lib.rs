//! The tetherdyn server (`tetherdyn serve`): a local web server with the one-page design-space
//! explorer and a JSON API that mirrors the library (`/api/map`, `/api/deploy`, `/api/grid`),
//! documented in docs/serve.md. It depends on the library only; the CLI starts it with [`run`].
//!
//! Requests take the command's flag names as JSON fields (`request`): the library's field
//! tables, converted by the library's conversions and checked by its rules (what each command
//! accepts, [`tetherdyn_analysis::fields::refuse`]) as the CLI's flags are, so a result is the
//! CLI's to the last bit and bad input gets the CLI's one-line message (HTTP 400). The endpoints
//! call the command layer (`tetherdyn_analysis::api::{map, deploy, grid}`), as the CLI does. The downloads
//! (`?format=csv|json`) are the CLI's files, written by the same code
//! (`tetherdyn_analysis::formats`). Work is bounded per request (IP count, grid size, the
//! nondimensional time limit, a wall-clock limit on grids) and at most `--max-heavy` computations run at once;
//! others wait up to `--queue-seconds` and then get HTTP 503. Every asset is embedded in the binary.

#![warn(missing_docs)]

mod request;

use axum::body::Bytes;
use axum::extract::{Query, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use request::Fields;
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tetherdyn_analysis::api::{self, Cancel, Control, Observer, Silent};
use tetherdyn_analysis::error::{compact_numbers, input, Failures};
use tetherdyn_analysis::fields::Dialect;
use tetherdyn_analysis::formats::{
    csv_bytes, grid_csv_bytes, ip_rows, ips_csv_bytes, map_report, IpRow, MapHead, MapReport,
};
use tetherdyn_analysis::short::deploy::{DeploySummary, TrajectoryRow};
use tetherdyn_analysis::short::grid::GridSpec;
use tetherdyn_analysis::short::sweep::{band_of, Summary, BAND_LABELS};
use tetherdyn_analysis::{Error, ErrorKind, InputError};
use tokio::sync::Semaphore;

/// Finished grids kept for repeated requests (the page asks again after a reload).
const GRID_CACHE: usize = 8;

/// How the server runs (the flags of `tetherdyn serve`, whose help documents each).
#[derive(Debug, Clone)]
pub struct Config {
    /// Address to listen on (a warning when it is not a loopback address).
    pub host: String,
    /// Port to listen on (0: any free port).
    pub port: u16,
    /// Heavy requests (map, deploy, grid) computed at once, in [1, 64].
    pub max_heavy: usize,
    /// Most IPs in one map, and per grid point.
    pub max_ips: usize,
    /// Most deployments in one grid request.
    pub max_grid_ips: usize,
    /// Wall-clock limit of one grid request in seconds.
    pub grid_seconds: f64,
    /// How long a heavy request waits for a free slot, in s, in [0, 3600].
    pub queue_seconds: f64,
    /// Worker threads of the computations (default: all cores), in [1, 1024].
    pub threads: Option<usize>,
}

/// The per-request bounds, as `/api/limits` reports them.
#[derive(Debug, Clone, Copy, Serialize)]
struct Limits {
    max_heavy: usize,
    max_ips: usize,
    max_grid_ips: usize,
    grid_seconds: f64,
    max_time_limit_nd: f64,
    queue_wait_s: f64,
}

/// One grid's progress, polled by the page through `/api/progress?job=ID`.
struct Progress {
    done: AtomicUsize,
    total: usize,
}

/// A finished grid: its points and its summary, rendered (the response and summary.json).
struct GridDone {
    spec: GridSpec,
    points: Vec<(usize, Summary)>,
    /// The response: the summary with every point.
    response: String,
    /// summary.json.
    summary_json: String,
}

struct App {
    limits: Limits,
    heavy: Arc<Semaphore>,
    jobs: Mutex<HashMap<String, Arc<Progress>>>,
    grids: Mutex<VecDeque<Arc<GridDone>>>,
}

type Shared = Arc<App>;

/// An API error: its status, the one-line message and the field it names (`""` when none), as
/// the JSON `{"error": ..., "field": ...}`.
struct ApiError {
    status: StatusCode,
    message: String,
    field: String,
}

impl ApiError {
    /// An error of this server about `field`: the message reads `field: what`.
    fn at(status: StatusCode, field: &str, what: impl std::fmt::Display) -> Self {
        ApiError {
            status,
            message: format!("{field}: {what}"),
            field: field.to_string(),
        }
    }

    /// An error of this server that names no field.
    fn plain(status: StatusCode, message: impl Into<String>) -> Self {
        ApiError {
            status,
            message: message.into(),
            field: String::new(),
        }
    }
}

impl From<Error> for ApiError {
    fn from(e: Error) -> Self {
        // One line, as the CLI prints it after "error: ".
        let message = compact_numbers(&e.to_string().replace('\n', " "));
        // The status from the library's table of kinds; the field the error names, for the page
        // to show it there.
        let status =
            StatusCode::from_u16(e.kind().http_status()).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
        let field = e.field_name().unwrap_or("").to_string();
        ApiError {
            status,
            message,
            field,
        }
    }
}

impl From<InputError> for ApiError {
    fn from(e: InputError) -> Self {
        Error::from(e).into()
    }
}

/// An internal failure (writing a response), HTTP 500.
fn internal(e: impl std::fmt::Display) -> ApiError {
    Error::Internal(e.to_string()).into()
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = serde_json::json!({ "error": self.message, "field": self.field });
        (self.status, axum::Json(body)).into_response()
    }
}

type ApiResult = std::result::Result<Response, ApiError>;

/// `?format=` of the API: the response (default), or the CLI's CSV or JSON file.
#[derive(Deserialize, Default)]
struct Format {
    format: Option<String>,
    job: Option<String>,
}

impl Format {
    fn kind(&self) -> std::result::Result<&str, ApiError> {
        match self.format.as_deref().unwrap_or("api") {
            f @ ("api" | "csv" | "json") => Ok(f),
            other => Err(ApiError::at(
                StatusCode::BAD_REQUEST,
                "format",
                format!("must be api, csv or json, got '{other}'"),
            )),
        }
    }
}

fn file(bytes: Vec<u8>, mime: &'static str, name: &str) -> Response {
    (
        [
            (header::CONTENT_TYPE, mime.to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("attachment; filename=\"{name}\""),
            ),
        ],
        bytes,
    )
        .into_response()
}

fn json_response<T: Serialize>(v: &T) -> ApiResult {
    let text = serde_json::to_string(v).map_err(internal)?;
    Ok(([(header::CONTENT_TYPE, "application/json")], text).into_response())
}

/// Cancels its token when dropped: held by a request's future, so that a client that
/// disconnects (the server drops the future of its request) cancels the computation it started.
struct CancelOnDrop(Cancel);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.cancel();
    }
}

/// Runs `f` on the blocking pool once a heavy slot is free (waiting at most `--queue-seconds`),
/// with the request's cancellation token. The slot goes with the computation, not with the
/// request; a client that disconnects cancels the token, so the run stops at its next check
/// (between blocks of IPs, chunks of grid points or integration steps) and frees the slot.
async fn heavy<T: Send + 'static>(
    app: &Shared,
    f: impl FnOnce(Cancel) -> std::result::Result<T, ApiError> + Send + 'static,
) -> std::result::Result<T, ApiError> {
    let cancel = Cancel::new();
    let _on_disconnect = CancelOnDrop(cancel.clone());
    let wait = Duration::from_secs_f64(app.limits.queue_wait_s);
    let permit = tokio::time::timeout(wait, app.heavy.clone().acquire_owned())
        .await
        .map_err(|_| {
            ApiError::at(
                StatusCode::SERVICE_UNAVAILABLE,
                "busy",
                format!(
                    "{} heavy requests are running (serve --max-heavy) and none finished within {} s; try again",
                    app.limits.max_heavy,
                    app.limits.queue_wait_s
                ),
            )
        })?
        .map_err(|_| ApiError::at(StatusCode::SERVICE_UNAVAILABLE, "busy", "shutting down"))?;
    tokio::task::spawn_blocking(move || {
        let _slot = permit;
        f(cancel)
    })
    .await
    .map_err(|e| ApiError::at(StatusCode::INTERNAL_SERVER_ERROR, "internal", e))?
}

/// The response of `/api/map`: summary.json and the rows of ips.csv.
#[derive(Serialize)]
struct MapResponse<'a> {
    summary: MapReport<'a>,
    band_labels: [&'static str; 5],
    ips: Vec<IpRow>,
    /// Each IP's band (index into `band_labels`), as the library assigns it.
    bands: Vec<usize>,
}

/// The server's [`Observer`] of a run: the progress of its job (if any) for `/api/progress`,
/// the library's notes and warnings on the server's stderr, and (grids) the wall-clock limit,
/// past which it cancels the run.
struct Watch {
    progress: Option<Arc<Progress>>,
    cancel: Cancel,
    start: Instant,
    limit_s: f64,
}

impl Watch {
    /// An observer of a run without a job or a time limit, with the request's token.
    fn quiet(cancel: Cancel) -> Self {
        Watch {
            progress: None,
            cancel,
            start: Instant::now(),
            limit_s: f64::INFINITY,
        }
    }

    /// The run's control: this observer and its token.
    fn control(&self) -> Control<'_> {
        Control::new(self.cancel.clone(), self)
    }
}

impl Observer for Watch {
    fn advance(&self, n: u64) {
        if let Some(p) = &self.progress {
            p.done.fetch_add(n as usize, Ordering::Relaxed);
        }
        if self.start.elapsed().as_secs_f64() > self.limit_s {
            self.cancel.cancel();
        }
    }

    fn note(&self, line: &str) {
        eprintln!("{line}");
    }
}

async fn api_map(State(app): State<Shared>, Query(q): Query<Format>, body: Bytes) -> ApiResult {
    let kind = q.kind()?.to_string();
    let mut f = Fields::parse(&body)?;
    f.accepted_by("map")?;
    let mission = f.mission(true)?.input();
    let (ips, num) = (request::ip_fields(), request::num_fields("map"));
    let o = f.options(&[&ips, &num])?;
    f.finish(&[&request::mission_fields(), &ips, &num])?;
    // The mission's errors come before the grid's size, as they did.
    mission.resolve_sweepable()?;
    let grid = o.ip_grid()?;
    let n = grid.points().len();
    if n > app.limits.max_ips {
        return Err(input(format!(
            "ip-step: the grid has {n} IPs, more than serve's limit of {} per map (serve --max-ips); use a larger ip-step or smaller ranges",
            app.limits.max_ips
        ))
        .into());
    }
    // The numerics' errors too are answered at once, never queued behind the heavy work.
    let numerics = o.numerics(None);
    numerics.sweep_options()?;
    let req = api::map::Request {
        mission,
        grid,
        numerics,
        keep_going: o.keep_going(),
        dialect: Dialect::Json,
        ..api::map::Request::default()
    };
    heavy(&app, move |cancel| {
        let watch = Watch::quiet(cancel);
        let api::map::Report::Whole(w) = api::map::run(&req, &watch.control())? else {
            return Err(internal("an unsharded map gives the whole map"));
        };
        let MapHead::Dumbbell(head) = &w.head else {
            return Err(internal("the server maps the dumbbell"));
        };
        let dim = head.mission.as_ref();
        let sw = w.sweep();
        let summary = map_report(&w.head, &w.result, w.runtime_s);
        Ok(match kind.as_str() {
            "csv" => file(
                ips_csv_bytes(&sw.ips, dim).map_err(internal)?,
                "text/csv",
                "ips.csv",
            ),
            "json" => file(
                serde_json::to_string_pretty(&summary)
                    .map_err(internal)?
                    .into_bytes(),
                "application/json",
                "summary.json",
            ),
            _ => json_response(&MapResponse {
                summary,
                band_labels: BAND_LABELS,
                ips: ip_rows(&sw.ips, dim).collect(),
                bands: sw.ips.iter().map(|ip| band_of(&ip.end)).collect(),
            })?,
        })
    })
    .await
}

/// The response of `/api/deploy`: the library's summary, the rows of trajectory.csv and the path
/// of the end body in the orbital frame.
#[derive(Serialize)]
struct DeployResponse<'a> {
    summary: &'a DeploySummary,
    theta0_deg: f64,
    phi0_deg: f64,
    with_tension: bool,
    rows: &'a [TrajectoryRow],
    /// (x, y, z) of the end body relative to the deployer, in units of Lf, one per row.
    path_nd: Vec<[f64; 3]>,
}

async fn api_deploy(State(app): State<Shared>, Query(q): Query<Format>, body: Bytes) -> ApiResult {
    let kind = q.kind()?.to_string();
    let mut f = Fields::parse(&body)?;
    f.accepted_by("deploy")?;
    let mission = f.mission(true)?.input();
    let (theta, phi) = f.position()?;
    let num = request::num_fields("deploy");
    let o = f.options(&[&num])?;
    f.finish(&[&request::mission_fields(), request::DEPLOY_FIELDS, &num])?;
    let req = api::deploy::Request {
        mission,
        theta: Some(theta),
        phi: Some(phi),
        numerics: o.numerics(None),
        dialect: Dialect::Json,
        ..api::deploy::Request::default()
    };
    // Every check of the library before the request waits for a slot: a run whose token is
    // already cancelled checks everything and stops before it integrates. Bad input is 400.
    let dry = Control::new(cancel_first(), &Silent);
    match api::deploy::run(&req, &dry) {
        Err(e) if e.kind() == ErrorKind::Interrupted => {}
        Err(e) => return Err(e.into()),
        Ok(_) => {}
    }
    heavy(&app, move |cancel| {
        let watch = Watch::quiet(cancel);
        // A failed integration is 422: the library's kind decides.
        let api::deploy::Report::Dumbbell(d) = api::deploy::run(&req, &watch.control())? else {
            return Err(internal("the server deploys the dumbbell"));
        };
        let dep = &d.deployment;
        Ok(match kind.as_str() {
            "csv" => file(
                csv_bytes(&dep.rows).map_err(internal)?,
                "text/csv",
                "trajectory.csv",
            ),
            "json" => file(
                serde_json::to_string(&dep.summary)
                    .map_err(internal)?
                    .into_bytes(),
                "application/json",
                "deploy.json",
            ),
            _ => json_response(&DeployResponse {
                summary: &dep.summary,
                theta0_deg: d.theta,
                phi0_deg: d.phi,
                with_tension: dep.with_tension,
                rows: &dep.rows,
                path_nd: dep.rows.iter().map(TrajectoryRow::orbital_position_nd).collect(),
            })?,
        })
    })
    .await
}

/// A token cancelled from the start: a run checks its request and stops before any work.
fn cancel_first() -> Cancel {
    let c = Cancel::new();
    c.cancel();
    c
}

/// A job id from the page: letters, digits, `-`, `_`, at most 64.
fn job_id(q: &Format) -> std::result::Result<Option<String>, ApiError> {
    match &q.job {
        None => Ok(None),
        Some(j)
            if !j.is_empty()
                && j.len() <= 64
                && j.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') =>
        {
            Ok(Some(j.clone()))
        }
        Some(_) => Err(ApiError::at(
            StatusCode::BAD_REQUEST,
            "job",
            "must be 1 to 64 letters, digits, '-' or '_'",
        )),
    }
}

async fn api_grid(State(app): State<Shared>, Query(q): Query<Format>, body: Bytes) -> ApiResult {
    let kind = q.kind()?.to_string();
    let job = job_id(&q)?;
    let mut f = Fields::parse(&body)?;
    let groups = [
        request::grid_fields(),
        request::ip_fields(),
        request::num_fields("grid"),
    ];
    let groups: Vec<&[&str]> = groups.iter().map(Vec::as_slice).collect();
    let o = f.options(&groups)?;
    f.finish(&groups)?;
    let spec = o.grid_spec()?;
    let per = spec.ips_per_point();
    if per > app.limits.max_ips {
        return Err(input(format!(
            "ip-step: each grid point has {per} IPs, more than serve's limit of {} (serve --max-ips)",
            app.limits.max_ips
        ))
        .into());
    }
    let total_ips = spec.len().saturating_mul(per);
    if total_ips > app.limits.max_grid_ips {
        return Err(input(format!(
            "points: the grid has {} points x {per} IPs = {total_ips} deployments, more than serve's limit of {} (serve --max-grid-ips); use fewer points or a larger ip-step",
            spec.len(),
            app.limits.max_grid_ips
        ))
        .into());
    }
    let cached = app
        .grids
        .lock()
        .expect("grid cache")
        .iter()
        .find(|g| g.spec == spec)
        .cloned();
    let done = match cached {
        Some(g) => g,
        None => {
            let g = compute_grid(&app, job, spec, o.keep_going()).await?;
            let mut cache = app.grids.lock().expect("grid cache");
            cache.push_front(g.clone());
            cache.truncate(GRID_CACHE);
            g
        }
    };
    match kind.as_str() {
        "csv" => Ok(file(
            grid_csv_bytes(&done.spec, &done.points).map_err(internal)?,
            "text/csv",
            "grid.csv",
        )),
        "json" => Ok(file(
            done.summary_json.clone().into_bytes(),
            "application/json",
            "summary.json",
        )),
        _ => Ok((
            [(header::CONTENT_TYPE, "application/json")],
            done.response.clone(),
        )
            .into_response()),
    }
}

/// Runs the grid through the command layer (in memory) once a heavy slot is free, its progress
/// under `job`, cancelled once `--grid-seconds` have passed (HTTP 503).
async fn compute_grid(
    app: &Shared,
    job: Option<String>,
    spec: GridSpec,
    keep_going: bool,
) -> std::result::Result<Arc<GridDone>, ApiError> {
    let progress = Arc::new(Progress {
        done: AtomicUsize::new(0),
        total: spec.len() * spec.trajectories_per_point(),
    });
    if let Some(j) = &job {
        app.jobs.lock().expect("jobs").insert(j.clone(), progress.clone());
    }
    let limit = app.limits.grid_seconds;
    let req = api::grid::Request {
        spec,
        failures: Failures {
            keep_going,
            remedy: "pass --keep-going to write the results anyway".into(),
            kept: Some("written as integration_failed (--keep-going)".into()),
        },
        ..api::grid::Request::default()
    };
    let r = heavy(app, move |cancel| {
        let watch = Watch {
            progress: Some(progress),
            cancel,
            start: Instant::now(),
            limit_s: limit,
        };
        match api::grid::run(&req, &watch.control()) {
            Ok(rep) => {
                let mut summary = rep.summary;
                let response = serde_json::to_string(&summary).map_err(internal)?;
                summary.points = None;
                let summary_json = serde_json::to_string_pretty(&summary).map_err(internal)?;
                Ok(Arc::new(GridDone {
                    spec: rep.spec,
                    points: rep.points,
                    response,
                    summary_json,
                }))
            }
            Err(e) if e.kind() == ErrorKind::Interrupted => Err(ApiError::at(
                StatusCode::SERVICE_UNAVAILABLE,
                "grid",
                format!(
                    "stopped after {limit} s with {} of {} points done (serve --grid-seconds); use fewer points or a larger ip-step",
                    points_done(&e.to_string()),
                    spec.len()
                ),
            )),
            Err(e) => Err(e.into()),
        }
    })
    .await;
    if let Some(j) = &job {
        app.jobs.lock().expect("jobs").remove(j);
    }
    r
}

/// The points done of the library's message of an interrupted grid in memory
/// (`interrupted: K of N points computed`).
fn points_done(msg: &str) -> &str {
    msg.strip_prefix("interrupted: ")
        .and_then(|m| m.split(' ').next())
        .unwrap_or("?")
}

async fn api_progress(State(app): State<Shared>, Query(q): Query<Format>) -> ApiResult {
    let job = job_id(&q)?.ok_or_else(|| ApiError::at(StatusCode::BAD_REQUEST, "job", "missing (?job=ID)"))?;
    let p = app.jobs.lock().expect("jobs").get(&job).cloned();
    match p {
        Some(p) => json_response(&serde_json::json!({
            "state": "running",
            "done": p.done.load(Ordering::Relaxed).min(p.total),
            "total": p.total,
        })),
        None => json_response(&serde_json::json!({ "state": "unknown" })),
    }
}

async fn api_limits(State(app): State<Shared>) -> ApiResult {
    let (mission, ips) = (request::mission_fields(), request::ip_fields());
    let map = [&mission[..], &ips, &request::num_fields("map")].concat();
    let deploy = [
        &mission[..],
        request::DEPLOY_FIELDS,
        &request::num_fields("deploy"),
    ]
    .concat();
    let grid = [&request::grid_fields()[..], &ips, &request::num_fields("grid")].concat();
    json_response(&serde_json::json!({
        "limits": app.limits,
        "fields": {
            "map": map,
            "deploy": deploy,
            "grid": grid,
        },
        "version": env!("CARGO_PKG_VERSION"),
    }))
}

const INDEX_HTML: &str = include_str!("assets/index.html");
const APP_JS: &str = include_str!("assets/app.js");
const APP_CSS: &str = include_str!("assets/app.css");

fn asset(mime: &'static str, body: &'static str) -> Response {
    (
        [(header::CONTENT_TYPE, mime), (header::CACHE_CONTROL, "no-cache")],
        body,
    )
        .into_response()
}

async fn not_found() -> ApiResult {
    Err(ApiError::plain(
        StatusCode::NOT_FOUND,
        "not found: see docs/serve.md for the API",
    ))
}

/// The router (public to the tests through the binary only).
fn router(app: Shared) -> Router {
    Router::new()
        .route(
            "/",
            get(|| async { asset("text/html; charset=utf-8", INDEX_HTML) }),
        )
        .route(
            "/app.js",
            get(|| async { asset("text/javascript; charset=utf-8", APP_JS) }),
        )
        .route(
            "/app.css",
            get(|| async { asset("text/css; charset=utf-8", APP_CSS) }),
        )
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .route("/api/map", post(api_map))
        .route("/api/deploy", post(api_deploy))
        .route("/api/grid", post(api_grid))
        .route("/api/progress", get(api_progress))
        .route("/api/limits", get(api_limits))
        .fallback(not_found)
        .with_state(app)
}

/// Checks the configuration's bounds (one line naming the flag).
fn check(c: &Config) -> Result<(), InputError> {
    if c.max_heavy == 0 || c.max_heavy > 64 {
        return Err(input(format!(
            "max-heavy: must be in [1, 64], got {}",
            c.max_heavy
        )));
    }
    if c.max_ips == 0 {
        return Err(input("max-ips: must be at least 1, got 0"));
    }
    if !(c.grid_seconds.is_finite() && c.grid_seconds > 0.0) {
        return Err(input(format!(
            "grid-seconds: must be > 0, got {}",
            c.grid_seconds
        )));
    }
    if !(c.queue_seconds.is_finite() && (0.0..=3600.0).contains(&c.queue_seconds)) {
        return Err(input(format!(
            "queue-seconds: must be in [0, 3600], got {}",
            c.queue_seconds
        )));
    }
    if let Some(n) = c.threads {
        if n == 0 || n > 1024 {
            return Err(input(format!("threads: must be in [1, 1024], got {n}")));
        }
    }
    Ok(())
}

/// Serves until killed: prints `serving   http://HOST:PORT/ (Ctrl-C to stop)` on stdout once it
/// listens (and a warning on stderr when the address is not a loopback one).
pub fn run(config: Config) -> Result<(), Error> {
    check(&config)?;
    if let Some(n) = config.threads {
        let _ = rayon::ThreadPoolBuilder::new().num_threads(n).build_global();
    }
    let limits = Limits {
        max_heavy: config.max_heavy,
        max_ips: config.max_ips,
        max_grid_ips: config.max_grid_ips,
        grid_seconds: config.grid_seconds,
        max_time_limit_nd: request::MAX_TIME_LIMIT,
        queue_wait_s: config.queue_seconds,
    };
    let app = Arc::new(App {
        limits,
        heavy: Arc::new(Semaphore::new(config.max_heavy)),
        jobs: Mutex::new(HashMap::new()),
        grids: Mutex::new(VecDeque::new()),
    });
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .max_blocking_threads(config.max_heavy + 2)
        .enable_all()
        .build()?;
    rt.block_on(serve(config, app))
}

/// Listens and serves `app` (the runtime's task of [`run`]).
async fn serve(config: Config, app: Shared) -> Result<(), Error> {
    use std::io::Write;
    let listener = tokio::net::TcpListener::bind((config.host.as_str(), config.port))
        .await
        .map_err(|e| {
            input(format!(
                "host: cannot listen on {}:{}: {e}",
                config.host, config.port
            ))
        })?;
    let addr = listener.local_addr()?;
    if !addr.ip().is_loopback() {
        eprintln!(
            "warning: listening on {addr}, not a loopback address: anyone who can reach it can run computations here (there is no authentication)"
        );
    }
    let host = match addr {
        std::net::SocketAddr::V6(a) => format!("[{}]", a.ip()),
        std::net::SocketAddr::V4(a) => a.ip().to_string(),
    };
    let mut out = std::io::stdout().lock();
    writeln!(out, "serving   http://{host}:{}/ (Ctrl-C to stop)", addr.port())?;
    out.flush()?;
    drop(out);
    axum::serve(listener, router(app)).await?;
    Ok(())
}
