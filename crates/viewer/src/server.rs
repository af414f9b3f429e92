//! The HTTP side: the embedded page and assets, and the JSON API.
//!
//! | route | answer |
//! |---|---|
//! | `GET /` | the page |
//! | `GET /assets/{path}` | an embedded file; anything else, `..` included, is 404 |
//! | `GET /api/puzzle` | dims, pieces (cells, colours, sizes), level, graph sizes |
//! | `GET /api/plan` | the disassembly plan with every piece's offset after each step |
//! | `GET /api/graph` | the kernel graph laid out, with each node's configuration and distance to removal |
//! | `GET /api/smooth` | the smooth pieces in grid units (404 when there are none) |
//! | `GET /api/rotation-plan` | with `view --rotations`: the plan with turns, every piece's pose after each step (404 otherwise) |
//! | `POST /api/move` | a [`MoveRequest`](crate::MoveRequest) checked by the solver: 200 with the result, 422 with the reason, 400 for bad JSON |
//!
//! Assets are looked up by name in the embedded table, never on disk, so no path can reach
//! outside them; suspicious names are refused before the lookup anyway.
//!
//! A page on another site must not reach this server through the user's browser: every request
//! must name the server itself in `Host` (`127.0.0.1:PORT` or `localhost:PORT`), which defeats
//! DNS rebinding (421 otherwise), and a request that changes anything (`POST`) must come from
//! the server's own page (`Origin`, 403 otherwise) with a JSON body (415 otherwise), which a
//! cross-site form or `text/plain` fetch cannot send without the browser asking first. A
//! connection silent for [`IDLE_TIMEOUT`] is closed; bodies over 64 KiB are refused (413); an
//! error message never repeats more than a line of what was sent.

use std::net::{Ipv4Addr, SocketAddr};
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::body::Body;
use axum::extract::{DefaultBodyLimit, Path, Request, State};
use axum::http::{Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};

use crate::ViewError;
use crate::service::{read_body, serve_on};
use crate::session::{MoveError, MoveRequest, PuzzleView};

#[derive(rust_embed::Embed)]
#[folder = "assets/"]
struct Assets;

/// A JSON answer that is never cached.
pub fn json_text(status: StatusCode, body: String) -> Response {
    (status, [(header::CONTENT_TYPE, "application/json"), (header::CACHE_CONTROL, "no-store")], body).into_response()
}

/// How long a connection may stay silent (an idle keep-alive, a request trickled in byte by
/// byte) before the server closes it.
pub const IDLE_TIMEOUT: Duration = Duration::from_secs(20);

/// Largest request body: a move request is a few hundred bytes.
const MAX_BODY: usize = 64 << 10;

/// Longest error message sent back, so that nothing the client sent is echoed at length.
const MAX_MESSAGE: usize = 300;

/// `{"error": message}` with `status`, the message cut to a line or so.
pub fn error(status: StatusCode, message: &str) -> Response {
    let mut end = message.len().min(MAX_MESSAGE);
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    let shown = if end < message.len() { format!("{}…", &message[..end]) } else { message.to_string() };
    json_text(status, interlock_output::json_line(&crate::api::ErrorAnswer { error: shown, legal: None }))
}

/// Who may talk to a local server: the `Host` values naming it and the page origins it serves
/// (the module text says why). The studio guards its own routes with it too.
#[derive(Clone, Debug)]
pub struct Gate {
    hosts: Vec<String>,
    origins: Vec<String>,
    /// Largest body announced in `Content-Length`.
    max_body: u64,
    /// Paths whose `POST` may carry raw bytes (`application/octet-stream`), not only JSON.
    binary_paths: Vec<&'static str>,
}

impl Gate {
    /// The gate of a server bound at `addr`, taking bodies of at most `max_body` bytes.
    pub fn for_address(addr: SocketAddr, max_body: usize) -> Gate {
        let port = addr.port();
        let hosts = vec![format!("127.0.0.1:{port}"), format!("localhost:{port}")];
        let origins = hosts.iter().map(|h| format!("http://{h}")).collect();
        Gate { hosts, origins, max_body: max_body as u64, binary_paths: Vec::new() }
    }

    /// Lets `POST`s to `path` send `application/octet-stream` (an upload).
    pub fn with_binary_path(mut self, path: &'static str) -> Gate {
        self.binary_paths.push(path);
        self
    }

    /// `router` behind this gate.
    pub fn guard<S: Clone + Send + Sync + 'static>(self, router: Router<S>) -> Router<S> {
        router.layer(axum::middleware::from_fn_with_state(Arc::new(self), guard))
    }
}

/// Refuses requests from anywhere but the server's own page (see the module text).
async fn guard(State(allowed): State<Arc<Gate>>, request: Request, next: Next) -> Response {
    let response = match refusal(&allowed, &request) {
        Some(refused) => refused,
        None => next.run(request).await,
    };
    crate::service::harden(response).await
}

/// Why `request` is refused, if it is.
fn refusal(allowed: &Gate, request: &Request) -> Option<Response> {
    let header_text = |name: header::HeaderName| request.headers().get(name).and_then(|v| v.to_str().ok());
    let host = header_text(header::HOST);
    if !host.is_some_and(|h| allowed.hosts.iter().any(|a| a.eq_ignore_ascii_case(h))) {
        return Some(error(
            StatusCode::MISDIRECTED_REQUEST,
            &format!("this server answers only to {}", allowed.hosts[0]),
        ));
    }
    let announced = header_text(header::CONTENT_LENGTH).and_then(|l| l.trim().parse::<u64>().ok());
    if announced.is_some_and(|l| l > allowed.max_body) {
        return Some(error(
            StatusCode::PAYLOAD_TOO_LARGE,
            &format!("a request body is at most {} bytes", allowed.max_body),
        ));
    }
    if request.method() != Method::GET && request.method() != Method::HEAD {
        let origin = header_text(header::ORIGIN);
        if !origin.is_some_and(|o| allowed.origins.iter().any(|a| a.eq_ignore_ascii_case(o))) {
            return Some(error(StatusCode::FORBIDDEN, "changes are accepted only from the server's own page"));
        }
        let media = header_text(header::CONTENT_TYPE)
            .and_then(|t| t.split(';').next())
            .map(|m| m.trim().to_ascii_lowercase())
            .unwrap_or_default();
        let binary_ok = allowed.binary_paths.contains(&request.uri().path());
        if media != "application/json" && !(binary_ok && media == "application/octet-stream") {
            let wanted = if binary_ok { "application/json or application/octet-stream" } else { "application/json" };
            return Some(error(StatusCode::UNSUPPORTED_MEDIA_TYPE, &format!("send the request as {wanted}")));
        }
    }
    None
}

/// A 404 with a JSON message.
pub fn not_found() -> Response {
    error(StatusCode::NOT_FOUND, "not found")
}

fn content_type(name: &str) -> &'static str {
    match name.rsplit('.').next().unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "svg" => "image/svg+xml",
        "json" => "application/json",
        "png" => "image/png",
        _ => "text/plain; charset=utf-8",
    }
}

/// The file `name` of the embedded folder `E` with its media type (404 for anything else,
/// suspicious names refused before the lookup). The studio serves its own folder with it.
pub fn embedded<E: rust_embed::RustEmbed>(name: &str) -> Response {
    let suspicious = name.is_empty()
        || name.starts_with('/')
        || name.contains('\\')
        || name.contains(':')
        || name.split('/').any(|s| s == ".." || s == "." || s.is_empty());
    match E::get(name).filter(|_| !suspicious) {
        Some(file) => ([(header::CONTENT_TYPE, content_type(name))], file.data.into_owned()).into_response(),
        None => not_found(),
    }
}

/// The viewer's embedded file `name` (404 for anything else).
pub fn asset(name: &str) -> Response {
    embedded::<Assets>(name)
}

/// Where the viewer's API finds the puzzle it shows: the viewer's one fixed puzzle, or the
/// studio's current one (which changes with every edit, and may not exist yet).
pub trait ViewSource: Clone + Send + Sync + 'static {
    /// The puzzle to show now.
    fn current(&self) -> Option<Arc<PuzzleView>>;
}

impl ViewSource for Arc<PuzzleView> {
    fn current(&self) -> Option<Arc<PuzzleView>> {
        Some(self.clone())
    }
}

fn with_view<S: ViewSource>(source: &S, answer: impl FnOnce(&PuzzleView) -> Response) -> Response {
    match source.current() {
        Some(view) => answer(&view),
        None => error(StatusCode::CONFLICT, "there is no puzzle yet: make or open one first"),
    }
}

async fn move_piece<S: ViewSource>(State(source): State<S>, body: Body) -> Response {
    let body = match read_body(body, MAX_BODY).await {
        Ok(b) => b,
        Err(refused) => return refused,
    };
    let request: MoveRequest = match serde_json::from_slice(&body) {
        Ok(r) => r,
        Err(e) => return error(StatusCode::BAD_REQUEST, &format!("bad move request: {e}")),
    };
    with_view(&source, |view| match view.check_move(&request) {
        Ok(reply) => json_text(StatusCode::OK, interlock_output::json_line(&reply)),
        Err(e @ MoveError::Direction(_)) => error(StatusCode::BAD_REQUEST, &e.to_string()),
        Err(e) => {
            let refused = crate::api::ErrorAnswer { error: e.to_string(), legal: Some(false) };
            json_text(StatusCode::UNPROCESSABLE_ENTITY, interlock_output::json_line(&refused))
        }
    })
}

/// The viewer's JSON API (`/api/puzzle`, `/api/plan`, `/api/graph`, `/api/smooth`,
/// `/api/move`) over whatever puzzle `S` holds.
pub fn view_api<S: ViewSource>() -> Router<S> {
    Router::new()
        .route(
            "/api/puzzle",
            get(
                |State(s): State<S>| async move { with_view(&s, |v| json_text(StatusCode::OK, v.puzzle_json.clone())) },
            ),
        )
        .route(
            "/api/plan",
            get(|State(s): State<S>| async move { with_view(&s, |v| json_text(StatusCode::OK, v.plan_json.clone())) }),
        )
        .route(
            "/api/graph",
            get(|State(s): State<S>| async move { with_view(&s, |v| json_text(StatusCode::OK, v.graph_json.clone())) }),
        )
        .route(
            "/api/smooth",
            get(|State(s): State<S>| async move {
                with_view(&s, |v| v.smooth_json.clone().map_or_else(not_found, |j| json_text(StatusCode::OK, j)))
            }),
        )
        .route(
            "/api/rotation-plan",
            get(|State(s): State<S>| async move {
                with_view(&s, |v| v.rotation_plan_json.clone().map_or_else(not_found, |j| json_text(StatusCode::OK, j)))
            }),
        )
        .route("/api/move", post(move_piece::<S>))
}

/// The viewer's routes over `view`, answering only to requests addressed to `addr` (where it
/// is bound).
pub fn router(view: Arc<PuzzleView>, addr: SocketAddr) -> Router {
    let routes = Router::new()
        .route("/", get(|| async { asset("index.html") }))
        .route("/assets/{*path}", get(|Path(p): Path<String>| async move { asset(&p) }))
        .merge(view_api::<Arc<PuzzleView>>())
        .fallback(|| async { not_found() })
        .with_state(view)
        .layer(DefaultBodyLimit::max(MAX_BODY));
    Gate::for_address(addr, MAX_BODY).guard(routes)
}

/// Serves `view` on 127.0.0.1:`port` (0: a free port) until Ctrl-C; `ready` gets the address
/// once the socket is bound.
///
/// # Errors
/// [`ViewError::Io`] when the port cannot be bound or the runtime cannot start.
pub fn serve(view: PuzzleView, port: u16, ready: impl FnOnce(SocketAddr)) -> Result<(), ViewError> {
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind((Ipv4Addr::LOCALHOST, port)).await?;
        let addr = listener.local_addr()?;
        ready(addr);
        serve_on(listener, router(Arc::new(view), addr), IDLE_TIMEOUT, async {
            let _ = tokio::signal::ctrl_c().await;
        })
        .await?;
        Ok(())
    })
}
