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
//! | `POST /api/move` | a [`MoveRequest`](crate::MoveRequest) checked by the solver: 200 with the result, 422 with the reason, 400 for bad JSON |
//!
//! Assets are looked up by name in the embedded table, never on disk, so no path can reach
//! outside them; suspicious names are refused before the lookup anyway.

use std::net::{Ipv4Addr, SocketAddr};
use std::sync::Arc;

use axum::Router;
use axum::body::Bytes;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde_json::json;

use crate::ViewError;
use crate::session::{MoveError, MoveRequest, PuzzleView};

#[derive(rust_embed::Embed)]
#[folder = "assets/"]
struct Assets;

fn json_text(status: StatusCode, body: String) -> Response {
    (status, [(header::CONTENT_TYPE, "application/json"), (header::CACHE_CONTROL, "no-store")], body).into_response()
}

fn error(status: StatusCode, message: &str) -> Response {
    json_text(status, json!({ "error": message }).to_string())
}

fn not_found() -> Response {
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

fn asset(name: &str) -> Response {
    let suspicious = name.is_empty()
        || name.starts_with('/')
        || name.contains('\\')
        || name.contains(':')
        || name.split('/').any(|s| s == ".." || s == "." || s.is_empty());
    match Assets::get(name).filter(|_| !suspicious) {
        Some(file) => ([(header::CONTENT_TYPE, content_type(name))], file.data.into_owned()).into_response(),
        None => not_found(),
    }
}

async fn move_piece(State(view): State<Arc<PuzzleView>>, body: Bytes) -> Response {
    let request: MoveRequest = match serde_json::from_slice(&body) {
        Ok(r) => r,
        Err(e) => return error(StatusCode::BAD_REQUEST, &format!("bad move request: {e}")),
    };
    match view.check_move(&request) {
        Ok(reply) => json_text(StatusCode::OK, reply.to_string()),
        Err(e @ MoveError::Direction(_)) => error(StatusCode::BAD_REQUEST, &e.to_string()),
        Err(e) => {
            json_text(StatusCode::UNPROCESSABLE_ENTITY, json!({ "error": e.to_string(), "legal": false }).to_string())
        }
    }
}

/// The viewer's routes over `view`.
pub fn router(view: Arc<PuzzleView>) -> Router {
    Router::new()
        .route("/", get(|| async { asset("index.html") }))
        .route("/assets/{*path}", get(|Path(p): Path<String>| async move { asset(&p) }))
        .route(
            "/api/puzzle",
            get(|State(v): State<Arc<PuzzleView>>| async move { json_text(StatusCode::OK, v.puzzle_json.clone()) }),
        )
        .route(
            "/api/plan",
            get(|State(v): State<Arc<PuzzleView>>| async move { json_text(StatusCode::OK, v.plan_json.clone()) }),
        )
        .route(
            "/api/graph",
            get(|State(v): State<Arc<PuzzleView>>| async move { json_text(StatusCode::OK, v.graph_json.clone()) }),
        )
        .route(
            "/api/smooth",
            get(|State(v): State<Arc<PuzzleView>>| async move {
                v.smooth_json.clone().map_or_else(not_found, |s| json_text(StatusCode::OK, s))
            }),
        )
        .route("/api/move", post(move_piece))
        .fallback(|| async { not_found() })
        .with_state(view)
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
        ready(listener.local_addr()?);
        axum::serve(listener, router(Arc::new(view)))
            .with_graceful_shutdown(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await?;
        Ok(())
    })
}
