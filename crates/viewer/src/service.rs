//! The local servers as services that a page, a script or an attacker cannot knock over: the
//! connection loop with its deadlines, the headers every answer carries, JSON for every
//! refusal, bodies read within their limit, and a bound on how much blocking work runs at once.
//! Both `interlock view` and `interlock studio` are served through it.
//!
//! * **Deadlines.** A connection silent for its idle time is closed (both ways, as before); a
//!   request whose head has not arrived whole within [`HEADER_DEADLINE`] is closed too, so a
//!   client trickling one header byte every few seconds cannot hold a connection forever
//!   (hyper's `header_read_timeout`, which only runs with a timer: `axum::serve` sets none,
//!   hence this loop). At most [`MAX_CONNECTIONS`] are served at once; more wait in the
//!   kernel's backlog.
//! * **Headers.** Every answer forbids framing by other sites (`Content-Security-Policy:
//!   frame-ancestors 'self'`, `X-Frame-Options: SAMEORIGIN`), loads scripts, styles and data
//!   only from the server itself, and is never sniffed as another type.
//! * **JSON refusals.** Whatever refuses a request (a handler, a query string that does not
//!   parse, a body over its limit, a wrong method) answers `{"error": …}` as JSON.
//! * **Work.** [`WorkLimit`] bounds the requests doing blocking work (reading an upload,
//!   voxelising, exporting, a verdict): one over the bound is refused at once with 503 and
//!   `Retry-After`, its body read and dropped rather than kept, so memory stays bounded by the
//!   bound, not by the number of clients.

use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::body::{Body, Bytes};
use axum::extract::{FromRequestParts, Query};
use axum::http::request::Parts;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::Response;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};
use tokio_io_timeout::TimeoutStream;

use crate::server::error;

/// How long a client may take to send a request's head (request line and headers).
pub const HEADER_DEADLINE: Duration = Duration::from_secs(10);

/// Most connections served at once.
pub const MAX_CONNECTIONS: usize = 512;

/// How long a shutdown waits for open connections (an event stream, a download) to finish.
const SHUTDOWN_GRACE: Duration = Duration::from_secs(2);

/// The policy of every page: everything from the server itself, nothing inline but styles set
/// by script (three.js sizes its canvas that way), no plugins, no framing by other sites.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; script-src 'self'; style-src 'self'; \
     img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; \
     frame-ancestors 'self'";

/// Serves `router` on `listener` (bound on loopback) until `shutdown`, with the deadlines of
/// the module text: connections silent for `idle` are closed, heads must arrive within
/// [`HEADER_DEADLINE`]. After `shutdown`, open connections get 2 s to end.
///
/// # Errors
/// The listener's I/O errors (none once bound: a failed accept is retried).
pub async fn serve_on(
    listener: tokio::net::TcpListener,
    router: Router,
    idle: Duration,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let graceful = hyper_util::server::graceful::GracefulShutdown::new();
    let connections = Arc::new(Semaphore::new(MAX_CONNECTIONS));
    let mut shutdown = std::pin::pin!(shutdown);
    loop {
        let Ok(permit) = connections.clone().acquire_owned().await else { break };
        let (stream, _) = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok(a) => a,
                // Out of descriptors or a reset before accept: wait a moment, go on.
                Err(_) => {
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            () = &mut shutdown => break,
        };
        let _ = stream.set_nodelay(true);
        let mut timed = TimeoutStream::new(stream);
        timed.set_read_timeout(Some(idle));
        timed.set_write_timeout(Some(idle));
        let io = TokioIo::new(Box::pin(timed));
        let service = TowerToHyperService::new(router.clone());
        let connection = hyper::server::conn::http1::Builder::new()
            .timer(TokioTimer::new())
            .header_read_timeout(HEADER_DEADLINE)
            .serve_connection(io, service);
        let watched = graceful.watch(connection);
        tokio::spawn(async move {
            let _ = watched.await;
            drop(permit);
        });
    }
    let _ = tokio::time::timeout(SHUTDOWN_GRACE, graceful.shutdown()).await;
    Ok(())
}

/// Adds the security headers of the module text to `response`, and turns a refusal that is not
/// JSON (axum's own: a query that does not parse, 405, a body over its limit) into
/// `{"error": …}` with the same status.
pub(crate) async fn harden(response: Response) -> Response {
    let status = response.status();
    let is_json = response
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|t| t.to_str().ok())
        .is_some_and(|t| t.starts_with("application/json"));
    let mut response = if (status.is_client_error() || status.is_server_error()) && !is_json {
        let text = axum::body::to_bytes(response.into_body(), 4096).await.unwrap_or_default();
        let said = String::from_utf8_lossy(&text);
        let said = said.trim();
        let message = if said.is_empty() { status.canonical_reason().unwrap_or("refused") } else { said };
        error(status, message)
    } else {
        response
    };
    let headers = response.headers_mut();
    headers.insert(header::CONTENT_SECURITY_POLICY, HeaderValue::from_static(CONTENT_SECURITY_POLICY));
    headers.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("SAMEORIGIN"));
    headers.insert(header::X_CONTENT_TYPE_OPTIONS, HeaderValue::from_static("nosniff"));
    headers.insert(header::REFERRER_POLICY, HeaderValue::from_static("no-referrer"));
    headers.insert("cross-origin-resource-policy", HeaderValue::from_static("same-origin"));
    response
}

/// The bytes of `body`, at most `limit` of them: a longer body (announced or not, chunked
/// included) is a 413 with a JSON message, a body cut short a 400.
///
/// # Errors
/// The refusal to send back.
pub async fn read_body(body: Body, limit: usize) -> Result<Bytes, Response> {
    axum::body::to_bytes(body, limit).await.map_err(|e| {
        let too_long = std::error::Error::source(&e).is_some_and(|s| s.is::<http_body_util::LengthLimitError>());
        if too_long {
            error(StatusCode::PAYLOAD_TOO_LARGE, &format!("a request body is at most {limit} bytes"))
        } else {
            error(StatusCode::BAD_REQUEST, &format!("the request body could not be read: {e}"))
        }
    })
}

/// Reads `body` to its end (at most `limit` bytes) and forgets it: a request refused before its
/// body was wanted (a full [`WorkLimit`]) still gets its answer read by the client, which a
/// connection closed on an unread upload would reset instead. Nothing of it is kept.
pub async fn discard_body(body: Body, limit: usize) {
    use http_body_util::BodyExt;
    let mut body = body;
    let mut seen = 0usize;
    while let Some(Ok(frame)) = body.frame().await {
        seen += frame.data_ref().map_or(0, Bytes::len);
        if seen > limit {
            break;
        }
    }
}

/// A query string parsed into `T`, refused with a JSON 400 naming what is wrong.
pub struct ApiQuery<T>(pub T);

impl<T: serde::de::DeserializeOwned, S: Send + Sync> FromRequestParts<S> for ApiQuery<T> {
    type Rejection = Response;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, Self::Rejection> {
        match Query::<T>::from_request_parts(parts, state).await {
            Ok(Query(q)) => Ok(ApiQuery(q)),
            Err(e) => Err(error(StatusCode::BAD_REQUEST, &format!("bad query string: {}", e.body_text()))),
        }
    }
}

/// A bound on the requests doing blocking work at once (see the module text).
#[derive(Clone, Debug)]
pub struct WorkLimit {
    slots: Arc<Semaphore>,
    size: usize,
}

/// One request's share of a [`WorkLimit`], given back when dropped.
#[derive(Debug)]
pub struct WorkSlot(#[allow(dead_code)] OwnedSemaphorePermit);

impl WorkLimit {
    /// At most `size` (at least 1) requests at once.
    pub fn new(size: usize) -> WorkLimit {
        let size = size.max(1);
        WorkLimit { slots: Arc::new(Semaphore::new(size)), size }
    }

    /// A slot, or the 503 to send when all are taken.
    ///
    /// # Errors
    /// The refusal to send back.
    pub fn try_start(&self) -> Result<WorkSlot, Response> {
        self.slots.clone().try_acquire_owned().map(WorkSlot).map_err(|_| {
            let mut refused = error(
                StatusCode::SERVICE_UNAVAILABLE,
                &format!(
                    "the server is busy with {} requests (uploads, voxelisations, exports, verdicts); try again in a moment",
                    self.size
                ),
            );
            refused.headers_mut().insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
            refused
        })
    }

    /// How many requests may work at once.
    pub fn size(&self) -> usize {
        self.size
    }
}
