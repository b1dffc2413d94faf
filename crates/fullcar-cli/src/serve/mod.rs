//! `fullcar serve`: the explorer. One page (HTML, CSS, a script and the uPlot charting
//! library, all embedded in the binary, so that it works offline) and a JSON API over the core
//! ([`api`]), on a local port.
//!
//! Safe by construction: each request's body is size-limited and its work bounded
//! ([`api::Limits`]); computations run on a bounded pool beside the connections, so that a long
//! sweep does not hold a slider's run, and are given up after a timeout; a request reads and
//! writes no file. The API answers only JSON posted as `application/json` (which a page of
//! another site cannot send without the browser asking first, and is not allowed), and a
//! server on a loopback address answers only requests addressed to it by name
//! (`localhost`, `127.0.0.1`), which keeps a site that points its own name at 127.0.0.1 out.

pub mod api;

use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use axum::Router;
use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use fullcar::numerics::Stop;
use serde_json::{Value, json};

pub use api::{ApiError, Limits};

/// How the server takes its requests.
#[derive(Clone, Debug)]
pub struct Options {
    /// The bounds on one request's work.
    pub limits: Limits,
    /// The largest body a request may send, bytes (an uploaded profile's CSV travels in it).
    pub body_bytes: usize,
    /// How long one computation may take before it is given up.
    pub timeout: Duration,
    /// Computations at once (the rest wait their turn).
    pub workers: usize,
    /// Requests that may wait for a worker; past them the server answers that it is busy.
    pub queue: usize,
    /// The address the server is bound to, whose name requests must give (a loopback one).
    pub bound: SocketAddr,
}

impl Options {
    /// The defaults for a server bound to `bound`: 8 MiB bodies, 30 s, one worker per core and
    /// one more (at least 2), 64 waiting.
    pub fn new(bound: SocketAddr) -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Self {
            limits: Limits::default(),
            body_bytes: 8 << 20,
            timeout: Duration::from_secs(30),
            workers: (cores + 1).max(2),
            queue: 64,
            bound,
        }
    }
}

struct Server {
    options: Options,
    permits: Arc<tokio::sync::Semaphore>,
    waiting: AtomicUsize,
}

/// Serves on `listener` until the process is stopped.
pub fn serve(listener: std::net::TcpListener, options: Options) -> std::io::Result<()> {
    listener.set_nonblocking(true)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .max_blocking_threads(options.workers + 2)
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::from_std(listener)?;
        axum::serve(listener, router(options)).await
    })
}

/// The page's files, embedded: path, content type, bytes.
const ASSETS: [(&str, &str, &str); 6] = [
    (
        "/",
        "text/html; charset=utf-8",
        include_str!("page/index.html"),
    ),
    (
        "/app.js",
        "text/javascript; charset=utf-8",
        include_str!("page/app.js"),
    ),
    (
        "/style.css",
        "text/css; charset=utf-8",
        include_str!("page/style.css"),
    ),
    (
        "/uPlot.iife.min.js",
        "text/javascript; charset=utf-8",
        include_str!("page/uPlot.iife.min.js"),
    ),
    (
        "/uPlot.min.css",
        "text/css; charset=utf-8",
        include_str!("page/uPlot.min.css"),
    ),
    (
        "/uPlot-LICENSE.txt",
        "text/plain; charset=utf-8",
        include_str!("page/uPlot-LICENSE.txt"),
    ),
];

/// A computation of the API: the body's bytes in, the answer out.
type Work = fn(&[u8], &Limits, &Stop) -> Result<Value, ApiError>;

/// The routes: the page's files, then the API.
pub fn router(options: Options) -> Router {
    let workers = options.workers;
    let server = Arc::new(Server {
        options,
        permits: Arc::new(tokio::sync::Semaphore::new(workers)),
        waiting: AtomicUsize::new(0),
    });
    let mut router = Router::new();
    for (path, kind, text) in ASSETS {
        router = router.route(path, get(move || async move { asset(kind, text) }));
    }
    let endpoint = |work: Work| {
        post(
            move |State(server): State<Arc<Server>>, headers: HeaderMap, body: Body| {
                compute(server, headers, body, work)
            },
        )
    };
    router
        .route(
            "/api/settings",
            get(|| async { answer(StatusCode::OK, api::settings()) }),
        )
        .route("/api/car", endpoint(|body, _, _| api::car(body)))
        .route("/api/simulate", endpoint(api::simulate))
        .route("/api/sweep", endpoint(api::sweep))
        .route("/api/modes", endpoint(|body, _, _| api::modes(body)))
        .route("/api/frf", endpoint(|body, _, _| api::frf(body)))
        .route("/api/spectral", endpoint(|body, _, _| api::spectral(body)))
        .fallback(not_found)
        .method_not_allowed_fallback(not_allowed)
        .layer(axum::middleware::from_fn_with_state(
            server.clone(),
            addressed,
        ))
        .with_state(server)
}

fn asset(kind: &'static str, text: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, HeaderValue::from_static(kind)),
            (header::CACHE_CONTROL, HeaderValue::from_static("no-cache")),
            (
                header::X_CONTENT_TYPE_OPTIONS,
                HeaderValue::from_static("nosniff"),
            ),
            // The page loads nothing from elsewhere: it works offline, and nothing injected
            // into it could call out.
            (
                header::CONTENT_SECURITY_POLICY,
                HeaderValue::from_static(
                    "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:",
                ),
            ),
        ],
        text,
    )
        .into_response()
}

/// A JSON answer.
fn answer(status: StatusCode, value: Value) -> Response {
    (
        status,
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/json"),
        )],
        value.to_string(),
    )
        .into_response()
}

/// An error's answer: `{"error": "<one line>"}` with its status.
fn refusal(error: ApiError) -> Response {
    let status = StatusCode::from_u16(error.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
    let line: String = error
        .message
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    answer(status, json!({ "error": line }))
}

async fn not_found(request: Request) -> Response {
    refusal(ApiError {
        status: 404,
        message: format!(
            "nothing is at {}: the page is /, the API /api/settings, /api/car, /api/simulate, /api/sweep, /api/modes, /api/frf and /api/spectral",
            fullcar::excerpt(request.uri().path())
        ),
    })
}

async fn not_allowed(request: Request) -> Response {
    refusal(ApiError {
        status: 405,
        message: format!(
            "{} {} is not allowed: the API's computations are POSTed as JSON, /api/settings and the page's files are GET",
            request.method(),
            fullcar::excerpt(request.uri().path())
        ),
    })
}

/// Refuses a request to a loopback server that names another host (a site that points its own
/// name at 127.0.0.1, to reach this server from a visitor's browser).
async fn addressed(State(server): State<Arc<Server>>, request: Request, next: Next) -> Response {
    let bound = server.options.bound;
    if bound.ip().is_loopback() {
        let host = request
            .headers()
            .get(header::HOST)
            .and_then(|h| h.to_str().ok())
            .unwrap_or("");
        if !is_loopback_name(host, bound) {
            return refusal(ApiError {
                status: 421,
                message: format!(
                    "this server answers requests to localhost:{} or {bound}, not to host `{}`",
                    bound.port(),
                    fullcar::excerpt(host)
                ),
            });
        }
    }
    next.run(request).await
}

/// Whether a `Host` header names this loopback server.
fn is_loopback_name(host: &str, bound: SocketAddr) -> bool {
    let (name, port) = match host.strip_prefix('[') {
        Some(rest) => match rest.split_once(']') {
            Some((name, tail)) => (name, tail.strip_prefix(':')),
            None => return false,
        },
        None => match host.rsplit_once(':') {
            Some((name, port)) => (name, Some(port)),
            None => (host, None),
        },
    };
    if port.is_some_and(|p| p != bound.port().to_string()) {
        return false;
    }
    name.eq_ignore_ascii_case("localhost")
        || name.parse::<IpAddr>().is_ok_and(|ip| ip.is_loopback())
}

/// Counts a request waiting for a worker while it lives.
struct Waiting<'a>(&'a AtomicUsize);

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::Relaxed);
    }
}

/// Asks a computation to stop when its request goes (answered, timed out, or the client gone).
struct StopOnDrop(Arc<Stop>);

impl Drop for StopOnDrop {
    fn drop(&mut self) {
        self.0.request();
    }
}

/// One computation: the body read (size-limited), a worker waited for (a bounded queue), the
/// work run on it with a timeout, the answer or the refusal.
async fn compute(server: Arc<Server>, headers: HeaderMap, body: Body, work: Work) -> Response {
    let json = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| {
            v.split(';')
                .next()
                .is_some_and(|m| m.trim().eq_ignore_ascii_case("application/json"))
        });
    if !json {
        return refusal(ApiError {
            status: 415,
            message: "the API takes JSON: send the body with Content-Type: application/json".into(),
        });
    }
    let limit = server.options.body_bytes;
    let bytes = match axum::body::to_bytes(body, limit).await {
        Ok(bytes) => bytes,
        Err(_) => {
            return refusal(ApiError {
                status: 413,
                message: format!(
                    "the request's body is over {} bytes, the most one request may send",
                    limit
                ),
            });
        }
    };
    if server.waiting.fetch_add(1, Ordering::Relaxed) >= server.options.queue {
        server.waiting.fetch_sub(1, Ordering::Relaxed);
        return refusal(ApiError {
            status: 503,
            message: format!(
                "the server is busy: {} requests are waiting; try again",
                server.options.queue
            ),
        });
    }
    let waiting = Waiting(&server.waiting);
    let Ok(permit) = server.permits.clone().acquire_owned().await else {
        return refusal(ApiError {
            status: 503,
            message: "the server is stopping".into(),
        });
    };
    drop(waiting);
    let stop = Arc::new(Stop::default());
    let _stop_on_drop = StopOnDrop(stop.clone());
    let limits = server.options.limits;
    let task = tokio::task::spawn_blocking(move || {
        // The worker is held until the work ends, even when its request has gone.
        let _permit = permit;
        work(&bytes, &limits, &stop)
    });
    let timeout = server.options.timeout;
    match tokio::time::timeout(timeout, task).await {
        Ok(Ok(Ok(value))) => answer(StatusCode::OK, value),
        Ok(Ok(Err(error))) => refusal(error),
        Ok(Err(_)) => refusal(ApiError {
            status: 500,
            message: "the computation ended without a result (a bug in fullcar)".into(),
        }),
        Err(_) => refusal(ApiError {
            status: 503,
            message: format!(
                "the computation took longer than {} s, the most one request may: ask for fewer samples or values",
                fullcar::Num(timeout.as_secs_f64())
            ),
        }),
    }
}
