//! The studio's routes, behind the viewer's loopback [`Gate`] (Host must name this server,
//! state-changing requests must come from its own page, bodies at most
//! [`StudioOptions::max_upload`](crate::StudioOptions)).
//!
//! | route | answer |
//! |---|---|
//! | `GET /` | the studio page; `GET /studio/{path}` its files |
//! | `GET /view`, `GET /assets/{path}` | the viewer's page and files, shown in a frame over the current puzzle |
//! | `GET /api/puzzle`, `/api/plan`, `/api/graph`, `/api/smooth`, `POST /api/move` | the viewer's API over the current puzzle (409 before there is one) |
//! | `GET /api/state` | the current verdict (`{"empty": true}` before anything) and the limits |
//! | `POST /api/open?name=F&resolution=N` | an uploaded file (raw bytes): puzzle, volume or mesh (voxelised at once) |
//! | `POST /api/voxelize` | `{resolution, optimize}`: the last mesh again; with `optimize`, as a job |
//! | `POST /api/verdict` | a [`GridInput`]: made current, with the solver's verdict; 422 when a piece would split |
//! | `POST /api/design` | starts a design or modify job: `{job}` |
//! | `GET /api/job/events?id=N` | the job's events as Server-Sent Events (resumes after `Last-Event-ID`) |
//! | `POST /api/job/cancel` | stops the running job |
//! | `GET /api/export/{kind}` | the current puzzle as `puz`, `xmpuzzle`, `report`, `png`, `3mf`, `stl` or (from a mesh) `smooth3mf`, the mechanical check in `X-Mechanical-Check` |
//!
//! Every refusal is JSON `{"error": …}` with 400 (malformed, a query string included), 404, 409
//! (nothing open), 413 (too large, chunked bodies included), 415 (wrong type), 422 (a file or
//! edit the studio cannot take) or 503 (busy: more than
//! [`StudioOptions::max_work`](crate::StudioOptions) uploads, voxelisations, verdicts and exports
//! at once; `Retry-After: 1`). Every answer carries the viewer's security headers (no framing
//! by other sites, a strict Content-Security-Policy), and connections have the viewer's
//! deadlines ([`interlock_viewer::serve_on`]).

use std::convert::Infallible;
use std::net::{Ipv4Addr, SocketAddr};
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::body::{Body, Bytes};
use axum::extract::{DefaultBodyLimit, Path, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use interlock_design::{HUNT, Job, Request};
use interlock_viewer::{
    ApiQuery, Gate, PuzzleView, ViewSource, WorkSlot, asset, discard_body, embedded, error, json_text, not_found,
    read_body, view_api,
};
use serde::Deserialize;

use crate::api::{self, Cancelled, DesignDone, JobStarted, Limits, StageEvent, Verdict, VoxelizeDone};
use crate::files::{
    DEFAULT_RESOLUTION, ExportQuery, content_disposition, export, open_upload, voxelize_current_mesh,
    voxelize_mesh_into,
};
use crate::grid::{GridInput, edit_refusal};
use crate::jobs::{JobProgress, Watching};
use crate::verdict::set_current;
use crate::{Refusal, Studio, StudioError, lock};

/// How long a connection may stay silent. Longer than the viewer's: an event stream only
/// receives, and the page reconnects after `Last-Event-ID` if it is cut anyway.
pub const STUDIO_IDLE: Duration = Duration::from_secs(120);

#[derive(rust_embed::Embed)]
#[folder = "assets/"]
struct Assets;

/// The router's state: the session.
#[derive(Clone)]
pub struct StudioState(Arc<Studio>);

impl ViewSource for StudioState {
    fn current(&self) -> Option<Arc<PuzzleView>> {
        lock(&self.0.current).as_ref().map(|c| c.view.clone())
    }
}

fn refused(r: Refusal) -> Response {
    error(StatusCode::from_u16(r.status).unwrap_or(StatusCode::UNPROCESSABLE_ENTITY), &r.message)
}

fn answer(result: Result<Verdict, Refusal>) -> Response {
    match result {
        Ok(v) => json_text(StatusCode::OK, interlock_output::json_line(&v)),
        Err(r) => refused(r),
    }
}

fn parse<T: serde::de::DeserializeOwned>(body: &[u8], what: &str) -> Result<T, Refusal> {
    serde_json::from_slice(body).map_err(|e| Refusal::bad(format!("bad {what} request: {e}")))
}

fn studio_asset(name: &str) -> Response {
    embedded::<Assets>(name)
}

async fn state(State(s): State<StudioState>) -> Response {
    let o = s.0.options;
    let limits = Limits {
        max_upload: o.max_upload,
        max_cells: o.max_cells,
        max_seconds: o.max_seconds,
        max_dim: interlock_solver::MAX_SOLVER_DIM,
        max_pieces: interlock_solver::MAX_SOLVER_PIECES,
    };
    let body = match s.0.verdict() {
        Some(verdict) => api::State::Open { verdict: Box::new(verdict), limits },
        None => api::State::Empty { empty: true, limits },
    };
    json_text(StatusCode::OK, interlock_output::json_line(&body))
}

#[derive(Deserialize)]
struct OpenQuery {
    name: String,
    #[serde(default)]
    resolution: Option<usize>,
}

/// Runs blocking work (the solver, readers) off the async threads, holding `slot` (a share of
/// the studio's [`WorkLimit`](interlock_viewer::WorkLimit)) until it is done.
async fn blocking<T: Send + 'static>(
    slot: WorkSlot,
    work: impl FnOnce() -> Result<T, Refusal> + Send + 'static,
) -> Result<T, Refusal> {
    tokio::task::spawn_blocking(move || {
        let _slot = slot;
        work()
    })
    .await
    .unwrap_or_else(|_| Err(Refusal::unprocessable("internal error")))
}

/// A share of the bound on blocking work and the request's body, kept only once the share is
/// held (a request refused for a full studio has its body read and dropped); or the refusal.
async fn start_work(studio: &Studio, body: Body) -> Result<(WorkSlot, Bytes), Response> {
    let slot = match studio.work_limit.try_start() {
        Ok(slot) => slot,
        Err(busy) => {
            discard_body(body, studio.options.max_upload).await;
            return Err(busy);
        }
    };
    let bytes = read_body(body, studio.options.max_upload).await?;
    Ok((slot, bytes))
}

async fn open(State(s): State<StudioState>, ApiQuery(q): ApiQuery<OpenQuery>, body: Body) -> Response {
    let (slot, body) = match start_work(&s.0, body).await {
        Ok(w) => w,
        Err(refused) => return refused,
    };
    answer(blocking(slot, move || open_upload(&s.0, &q.name, &body, q.resolution.unwrap_or(DEFAULT_RESOLUTION))).await)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VoxelizeRequest {
    resolution: usize,
    #[serde(default)]
    optimize: bool,
    #[serde(default)]
    seed: Option<u64>,
}

async fn voxelize(State(s): State<StudioState>, body: Body) -> Response {
    let (slot, body) = match start_work(&s.0, body).await {
        Ok(w) => w,
        Err(refused) => return refused,
    };
    let request: VoxelizeRequest = match parse(&body, "voxelize") {
        Ok(r) => r,
        Err(r) => return refused(r),
    };
    if !request.optimize {
        return answer(blocking(slot, move || voxelize_current_mesh(&s.0, request.resolution)).await);
    }
    if lock(&s.0.mesh).is_none() {
        return refused(Refusal::unprocessable("open a mesh first"));
    }
    let studio = s.0.clone();
    let job = s.0.jobs.start(move |job| {
        let stage =
            |st: interlock_deform::Stage| job.push("stage", api::value(&StageEvent { stage: format!("{st:?}") }));
        voxelize_mesh_into(&studio, request.resolution, true, request.seed.unwrap_or(1), &stage)
            .map(|verdict| api::value(&VoxelizeDone { verdict }))
            .map_err(|r| r.message)
    });
    started(job.id)
}

async fn verdict(State(s): State<StudioState>, body: Body) -> Response {
    let (slot, body) = match start_work(&s.0, body).await {
        Ok(w) => w,
        Err(refused) => return refused,
    };
    let grid: GridInput = match parse(&body, "verdict") {
        Ok(g) => g,
        Err(r) => return refused(r),
    };
    let verdict = blocking(slot, move || {
        let puzzle = grid.to_puzzle(&s.0.options)?;
        if let Some(r) = edit_refusal(&puzzle) {
            return Err(r);
        }
        let name = grid.name.as_deref().map(str::trim).filter(|n| !n.is_empty()).unwrap_or("puzzle").to_string();
        let mesh = s.0.mesh_for(puzzle.dims());
        set_current(&s.0, puzzle, &name, mesh)
    });
    answer(verdict.await)
}

/// A design or modify job as the page asks for it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignRequest {
    /// The shape (any non-zero label is filled); for `modify`, the current puzzle is used.
    #[serde(default)]
    shape: Option<GridInput>,
    #[serde(default)]
    modify: bool,
    /// K (design only).
    #[serde(default)]
    pieces: usize,
    /// L; `None`: as high as possible within `seconds`.
    #[serde(default)]
    level: Option<usize>,
    #[serde(default)]
    unique: bool,
    /// Only puzzles whose level stays at least L when the printed pieces (gap 0.02) may turn.
    #[serde(default)]
    rotation_safe: bool,
    #[serde(default = "one")]
    seed: u64,
    /// Time limit.
    #[serde(default)]
    seconds: Option<f64>,
    /// `big` or `small`: shape the kernel graph once the level is reached.
    #[serde(default)]
    graph: Option<String>,
    /// With `graph`: stop once the kernel graph has at least (big) or at most (small) this many
    /// nodes.
    #[serde(default)]
    graph_nodes: Option<usize>,
}

fn one() -> u64 {
    1
}

async fn design(State(s): State<StudioState>, body: Body) -> Response {
    let body = match read_body(body, s.0.options.max_upload).await {
        Ok(b) => b,
        Err(refused) => return refused,
    };
    let request: DesignRequest = match parse(&body, "design") {
        Ok(r) => r,
        Err(r) => return refused(r),
    };
    match start_design(&s.0, request) {
        Ok(id) => started(id),
        Err(r) => refused(r),
    }
}

/// Checks a design request and starts its job.
fn start_design(studio: &Arc<Studio>, request: DesignRequest) -> Result<u64, Refusal> {
    // The studio's own bound on a job, never past the library's cap on any time limit.
    let max_seconds = studio.options.max_seconds.min(interlock_design::MAX_TIME_LIMIT);
    let seconds = request.seconds.unwrap_or(if request.level.is_none() { 30.0 } else { max_seconds });
    if !(seconds > 0.0 && seconds <= max_seconds) {
        return Err(Refusal::unprocessable(format!(
            "time limit {seconds} s: give more than 0 and at most {max_seconds}"
        )));
    }
    if request.level == Some(0) {
        return Err(Refusal::unprocessable(
            "target level 0: give a level of 1 or more, or none for as high as possible",
        ));
    }
    let target = request.level.unwrap_or(HUNT);
    let (mut asked, mesh, name) = if request.modify {
        let guard = lock(&studio.current);
        let Some(c) = guard.as_ref().filter(|c| c.puzzle.num_pieces() >= 2) else {
            return Err(Refusal::unprocessable("modify needs a puzzle of two or more pieces: design one first"));
        };
        (Request::modify(&c.name, c.puzzle.clone(), target), c.mesh.clone(), c.name.clone())
    } else {
        let Some(grid) = request.shape.as_ref() else {
            return Err(Refusal::bad("a design request needs the shape"));
        };
        let filled = GridInput { labels: grid.labels.iter().map(|&l| u8::from(l > 0)).collect(), ..grid.clone() };
        let shape = filled.to_puzzle(&studio.options)?;
        let name = grid.name.clone().unwrap_or_else(|| "puzzle".into());
        let asked = Request::design(&name, shape, request.pieces, target);
        // The library's own rule (K from 2 to 20, at most half the voxels), asked before the job.
        interlock_design::check_request(asked.start.filled_voxels(), &asked.options)
            .map_err(|e| Refusal::unprocessable(e.to_string()))?;
        let mesh = studio.mesh_for(asked.start.dims());
        (asked, mesh, name)
    };
    if let Some(g) = &request.graph {
        asked.options.graph = g.parse().map_err(Refusal::unprocessable)?;
    }
    asked.options.graph_nodes = request.graph_nodes;
    asked.options.rotation_safe =
        request.rotation_safe.then_some(interlock_design::RotationSafety { gap: 0.02, bevel: 0.0 });
    interlock_design::check_goal(&asked.options).map_err(|e| Refusal::unprocessable(e.to_string()))?;
    let pieces = asked.options.pieces;
    let studio = studio.clone();
    let job = studio.clone().jobs.start(move |job| {
        let mut asked = asked.with(request.seed, request.unique, Some(job.cancel.clone()));
        asked.time_limit = seconds;
        asked.started = std::time::Instant::now();
        // The library's job, as the CLI runs it: the puzzle is verified from scratch (the
        // shape's cells, K pieces each in one part, interlocking, coming fully apart) before the
        // page gets it, and the report is the CLI's report.json.
        let designed =
            Job::new(asked).and_then(|j| j.run(&JobProgress::new(job.clone()))).map_err(|e| e.to_string())?;
        let cancelled = job.cancel.load(std::sync::atomic::Ordering::SeqCst);
        let Some(puzzle) = designed.puzzle else {
            return Err(if cancelled {
                "cancelled before a valid puzzle was found".to_string()
            } else {
                format!("no valid {pieces}-piece puzzle found in {seconds:.0} s: try fewer pieces or more time")
            });
        };
        let verdict = set_current(&studio, puzzle.puzzle, &name, mesh).map_err(|r| r.message)?;
        let outcome = &designed.outcome;
        Ok(api::value(&DesignDone {
            verdict,
            level: outcome.level,
            reached: outcome.reached,
            cancelled,
            trials: outcome.trials,
            evaluations: outcome.evaluations,
            seconds: outcome.seconds,
            history: outcome.history.clone(),
            report: designed.report,
        }))
    });
    Ok(job.id)
}

#[derive(Deserialize)]
struct JobQuery {
    #[serde(default)]
    id: Option<u64>,
}

async fn job_events(State(s): State<StudioState>, ApiQuery(q): ApiQuery<JobQuery>, headers: HeaderMap) -> Response {
    let Some(job) = s.0.jobs.get(q.id) else {
        return error(StatusCode::NOT_FOUND, "no such job: start one first");
    };
    // A reconnecting page resumes after the last event it saw (an id past every event, the
    // largest number included, waits for new ones: it must never wrap around to the first).
    let from = headers
        .get("last-event-id")
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.trim().parse::<u64>().ok())
        .map_or(0, |last| usize::try_from(last).unwrap_or(usize::MAX).saturating_add(1));
    let watching = Watching::new(job.clone());
    let rx = job.subscribe();
    let stream = futures_util::stream::unfold((watching, from, rx), |(watching, from, mut rx)| async move {
        loop {
            // Finished is read before the event, so a finished job's last event is never missed.
            let done = watching.0.is_done();
            if let Some((kind, data)) = watching.0.event(from) {
                let event = Event::default().event(kind).id(from.to_string()).data(data.to_string());
                return Some((Ok::<Event, Infallible>(event), (watching, from + 1, rx)));
            }
            if done || rx.changed().await.is_err() {
                return None;
            }
        }
    });
    Sse::new(stream).keep_alive(KeepAlive::new().interval(Duration::from_secs(5))).into_response()
}

/// 202 with the id of the job just started.
fn started(job: u64) -> Response {
    json_text(StatusCode::ACCEPTED, interlock_output::json_line(&JobStarted { job }))
}

async fn cancel(State(s): State<StudioState>) -> Response {
    json_text(StatusCode::OK, interlock_output::json_line(&Cancelled { cancelled: s.0.jobs.cancel() }))
}

/// The header with the mechanical check of a smooth-pieces download.
const MECHANICAL_CHECK: header::HeaderName = header::HeaderName::from_static("x-mechanical-check");

async fn download(
    State(s): State<StudioState>,
    Path(kind): Path<String>,
    ApiQuery(q): ApiQuery<ExportQuery>,
) -> Response {
    let slot = match s.0.work_limit.try_start() {
        Ok(slot) => slot,
        Err(refused) => return refused,
    };
    match blocking(slot, move || export(&s.0, &kind, q)).await {
        Ok(d) => {
            let disposition = content_disposition(&d.file_name);
            let mut response = (
                [
                    (header::CONTENT_TYPE, d.media_type.to_string()),
                    (header::CONTENT_DISPOSITION, disposition),
                    (header::CACHE_CONTROL, "no-store".to_string()),
                ],
                d.bytes,
            )
                .into_response();
            if let Some(value) = d.check.and_then(|c| header::HeaderValue::from_str(&c).ok()) {
                response.headers_mut().insert(MECHANICAL_CHECK, value);
            }
            response
        }
        Err(r) => refused(r),
    }
}

/// The studio's routes over `studio`, answering only to requests addressed to `addr`.
pub fn router(studio: Arc<Studio>, addr: SocketAddr) -> Router {
    let max_body = studio.options.max_upload;
    let routes = Router::new()
        .route("/", get(|| async { studio_asset("studio.html") }))
        .route("/studio/{*path}", get(|Path(p): Path<String>| async move { studio_asset(&p) }))
        .route("/view", get(|| async { asset("index.html") }))
        .route("/assets/{*path}", get(|Path(p): Path<String>| async move { asset(&p) }))
        .merge(view_api::<StudioState>())
        .route("/api/state", get(state))
        .route("/api/open", post(open))
        .route("/api/voxelize", post(voxelize))
        .route("/api/verdict", post(verdict))
        .route("/api/design", post(design))
        .route("/api/job/events", get(job_events))
        .route("/api/job/cancel", post(cancel))
        .route("/api/export/{kind}", get(download))
        .fallback(|| async { not_found() })
        .with_state(StudioState(studio))
        .layer(DefaultBodyLimit::max(max_body));
    Gate::for_address(addr, max_body).with_binary_path("/api/open").guard(routes)
}

/// Serves `router` on `listener` until `shutdown` (the tests' entry).
///
/// # Errors
/// The server's I/O errors.
pub async fn serve_on(
    listener: tokio::net::TcpListener,
    router: Router,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    interlock_viewer::serve_on(listener, router, STUDIO_IDLE, shutdown).await
}

/// Serves `studio` on 127.0.0.1:`port` (0: a free port) until Ctrl-C, SIGTERM or SIGHUP;
/// `ready` gets the address once the socket is bound. The running job is cancelled and the
/// work folder removed before it returns, whatever still holds the session.
///
/// # Errors
/// [`StudioError::Io`] when the port cannot be bound or the runtime cannot start.
pub fn serve(studio: Studio, port: u16, ready: impl FnOnce(SocketAddr)) -> Result<(), StudioError> {
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build()?;
    let studio = Arc::new(studio);
    let served = runtime.block_on({
        let studio = studio.clone();
        async move {
            let listener = tokio::net::TcpListener::bind((Ipv4Addr::LOCALHOST, port)).await?;
            let addr = listener.local_addr()?;
            ready(addr);
            serve_on(listener, router(studio, addr), stop_signal()).await?;
            Ok::<(), StudioError>(())
        }
    });
    studio.jobs.cancel();
    studio.work.remove();
    runtime.shutdown_timeout(Duration::from_secs(1));
    served
}

/// Ctrl-C, or SIGTERM or SIGHUP on Unix (a service manager stopping the studio, a closed
/// terminal): each ends the studio cleanly.
async fn stop_signal() {
    #[cfg(unix)]
    {
        use tokio::signal::unix::{SignalKind, signal};
        let (Ok(mut term), Ok(mut hangup)) = (signal(SignalKind::terminate()), signal(SignalKind::hangup())) else {
            let _ = tokio::signal::ctrl_c().await;
            return;
        };
        tokio::select! {
            _ = tokio::signal::ctrl_c() => {}
            _ = term.recv() => {}
            _ = hangup.recv() => {}
        }
    }
    #[cfg(not(unix))]
    let _ = tokio::signal::ctrl_c().await;
}
