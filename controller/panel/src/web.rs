//! The panel's web side (axum on a small tokio runtime): the page and its script (embedded in
//! the binary), a WebSocket that pushes the [`crate::view::Snapshot`] a few times a second
//! and each new preview frame, and `POST /api/control` for the operator's actions.
//!
//! Security invariants:
//! - a control request needs the token when one is configured (always on a non-loopback
//!   binding; `main` refuses to start without it), sent in the `X-Lava-Token` header, never
//!   in a cookie, so another site cannot ride a session;
//! - a control request must be JSON (a cross-site form cannot send it without a CORS
//!   preflight, which is never answered) and, when the browser sends an `Origin`, come from
//!   the page's own origin;
//! - control requests are rate-limited ([`CONTROL_PER_SECOND`]);
//! - the only thing a request can cause is one of the [`OperatorAction`]s or a request to
//!   vision (mode, approval, pick, start); an unlock needs `"confirm": true` as well.

use crate::bus::{lock, BusRequest, Latest};
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::http::{header, HeaderMap, StatusCode};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use lava_msg::clock;
use lava_msg::operator::OperatorAction;
use serde::{Deserialize, Serialize};
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Control requests accepted per second (a burst of this many, refilled at this rate).
pub const CONTROL_PER_SECOND: f64 = 5.0;

const PAGE: &str = include_str!("../assets/index.html");
const SCRIPT: &str = include_str!("../assets/panel.js");
const STYLE: &str = include_str!("../assets/panel.css");

/// What the handlers share.
#[derive(Debug)]
pub struct AppState {
    /// The bus thread's newest state.
    pub latest: Arc<Mutex<Latest>>,
    /// Requests to the bus thread.
    pub requests: Mutex<Sender<BusRequest>>,
    /// The token control requests need, if any.
    pub token: Option<String>,
    /// The rate limiter: (last refill, tokens left).
    pub bucket: Mutex<(Instant, f64)>,
}

/// The router.
pub fn router(state: Arc<AppState>) -> Router {
    Router::new()
        .route("/", get(|| async { Html(PAGE) }))
        .route(
            "/panel.js",
            get(|| async { ([(header::CONTENT_TYPE, "text/javascript")], SCRIPT) }),
        )
        .route(
            "/panel.css",
            get(|| async { ([(header::CONTENT_TYPE, "text/css")], STYLE) }),
        )
        .route("/api/state", get(state_json))
        .route("/api/session", get(session))
        .route("/api/control", post(control))
        .route("/ws", get(ws))
        .with_state(state)
}

#[derive(Serialize)]
struct Session {
    /// Whether control requests need the token.
    token_required: bool,
}

async fn session(State(s): State<Arc<AppState>>) -> Json<Session> {
    Json(Session {
        token_required: s.token.is_some(),
    })
}

fn state_text(s: &AppState) -> String {
    let latest = lock(&s.latest);
    let mut v = serde_json::to_value(&latest.snapshot).unwrap_or_default();
    if let Some(obj) = v.as_object_mut() {
        obj.insert("type".into(), "state".into());
        obj.insert("now_ns".into(), clock::now_ns().into());
        obj.insert("commands_sent".into(), latest.commands_sent.into());
        obj.insert("token_required".into(), s.token.is_some().into());
    }
    v.to_string()
}

async fn state_json(State(s): State<Arc<AppState>>) -> Response {
    ([(header::CONTENT_TYPE, "application/json")], state_text(&s)).into_response()
}

/// A control request's body.
#[derive(Debug, Deserialize)]
pub struct ControlRequest {
    /// `pause`, `resume`, `stop`, `unlock` (with `confirm: true`), `start`, `ask`,
    /// `autonomous`, `approve` (with `proposal`) or `pick` (with `u`, `v`: a pixel of the
    /// 640 x 480 frame).
    pub action: String,
    /// An `unlock` must carry `true`: the operator confirmed that the cause of the stop is
    /// cleared and the arm may move again.
    pub confirm: Option<bool>,
    /// The proposal an `approve` names.
    pub proposal: Option<u64>,
    /// The chosen pixel of a `pick`.
    pub u: Option<f32>,
    /// See `u`.
    pub v: Option<f32>,
}

/// Why a control body is refused.
const UNLOCK_UNCONFIRMED: &str =
    "unlock needs \"confirm\": true (the operator has checked that the arm may move again)";

/// The request a control body names, if it is a valid one.
fn bus_request(req: &ControlRequest) -> Result<BusRequest, &'static str> {
    const BAD: &str = "unknown action or bad arguments";
    match OperatorAction::from_name(&req.action) {
        Some(OperatorAction::Unlock) if req.confirm != Some(true) => {
            return Err(UNLOCK_UNCONFIRMED)
        }
        Some(a) => return Ok(BusRequest::Operator(a)),
        None => {}
    }
    let in_frame = |u: f32, v: f32| {
        (0.0..lava_msg::frame::FRAME_WIDTH as f32).contains(&u)
            && (0.0..lava_msg::frame::FRAME_HEIGHT as f32).contains(&v)
    };
    match (req.action.as_str(), req.proposal, req.u, req.v) {
        ("ask", ..) => Ok(BusRequest::Ask(true)),
        ("autonomous", ..) => Ok(BusRequest::Ask(false)),
        ("start", ..) => Ok(BusRequest::Start),
        ("approve", Some(id), ..) if id > 0 => Ok(BusRequest::Approve(id)),
        ("pick", _, Some(u), Some(v)) if in_frame(u, v) => Ok(BusRequest::Pick([u, v])),
        _ => Err(BAD),
    }
}

fn refusal(code: StatusCode, why: &str) -> Response {
    (code, Json(serde_json::json!({ "ok": false, "error": why }))).into_response()
}

/// Compares without stopping at the first difference.
fn same_token(a: &str, b: &str) -> bool {
    a.len() == b.len()
        && a.bytes()
            .zip(b.bytes())
            .fold(0u8, |acc, (x, y)| acc | (x ^ y))
            == 0
}

fn origin_is_own(headers: &HeaderMap) -> bool {
    let Some(origin) = headers.get(header::ORIGIN).and_then(|v| v.to_str().ok()) else {
        return true; // not a browser's cross-origin request
    };
    let host = headers
        .get(header::HOST)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    origin == format!("http://{host}")
}

fn take_from_bucket(s: &AppState) -> bool {
    let mut b = s.bucket.lock().unwrap_or_else(|e| e.into_inner());
    let now = Instant::now();
    let refill = now.duration_since(b.0).as_secs_f64() * CONTROL_PER_SECOND;
    b.1 = (b.1 + refill).min(CONTROL_PER_SECOND);
    b.0 = now;
    if b.1 >= 1.0 {
        b.1 -= 1.0;
        true
    } else {
        false
    }
}

async fn control(
    State(s): State<Arc<AppState>>,
    headers: HeaderMap,
    Json(req): Json<ControlRequest>,
) -> Response {
    if !origin_is_own(&headers) {
        return refusal(StatusCode::FORBIDDEN, "cross-origin control request");
    }
    if let Some(token) = &s.token {
        let given = headers
            .get("x-lava-token")
            .and_then(|v| v.to_str().ok())
            .unwrap_or("");
        if !same_token(given, token) {
            tracing::warn!("control request without a valid token refused");
            return refusal(
                StatusCode::FORBIDDEN,
                "this page is read-only without the token",
            );
        }
    }
    if !take_from_bucket(&s) {
        return refusal(StatusCode::TOO_MANY_REQUESTS, "too many control requests");
    }
    let request = match bus_request(&req) {
        Ok(r) => r,
        Err(why) => return refusal(StatusCode::BAD_REQUEST, why),
    };
    let sent = s
        .requests
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .send(request);
    if sent.is_err() {
        return refusal(
            StatusCode::SERVICE_UNAVAILABLE,
            "the bus thread has stopped",
        );
    }
    tracing::info!("operator: {}", req.action);
    Json(serde_json::json!({ "ok": true, "action": req.action })).into_response()
}

async fn ws(State(s): State<Arc<AppState>>, upgrade: WebSocketUpgrade) -> Response {
    upgrade.on_upgrade(move |socket| push(socket, s))
}

fn wall_ms() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64() * 1e3)
}

/// Pushes the state every 200 ms and each new preview frame (a JSON line, then the JPEG).
async fn push(mut socket: WebSocket, s: Arc<AppState>) {
    let mut tick = tokio::time::interval(Duration::from_millis(40));
    let mut sent_frame = 0u64;
    let mut sent_decision = 0u64;
    let mut n = 0u64;
    loop {
        tick.tick().await;
        n += 1;
        if n % 5 == 1
            && socket
                .send(Message::Text(state_text(&s).into()))
                .await
                .is_err()
        {
            return;
        }
        let (preview, decision) = {
            let l = lock(&s.latest);
            (l.preview.clone(), l.decision.clone())
        };
        if let Some(p) = preview.filter(|p| p.sequence != sent_frame) {
            sent_frame = p.sequence;
            if send_picture(&mut socket, "frame", &p).await.is_err() {
                return;
            }
        }
        if let Some(d) = decision.filter(|d| d.sequence != sent_decision) {
            sent_decision = d.sequence;
            if send_picture(&mut socket, "decision", &d).await.is_err() {
                return;
            }
        }
    }
}

/// A picture: a JSON line saying what it is, then the JPEG.
async fn send_picture(
    socket: &mut WebSocket,
    kind: &str,
    p: &crate::bus::Preview,
) -> Result<(), axum::Error> {
    let meta = serde_json::json!({
        "type": kind,
        "sequence": p.sequence,
        "age_ms": clock::now_ns().saturating_sub(p.capture_ns) as f64 / 1e6,
        "sent_wall_ms": wall_ms(),
    });
    socket.send(Message::Text(meta.to_string().into())).await?;
    socket.send(Message::Binary(p.jpeg.to_vec().into())).await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_compare_whole() {
        assert!(same_token("abc123", "abc123"));
        assert!(!same_token("abc124", "abc123"));
        assert!(!same_token("abc", "abc123"));
    }

    fn body(json: &str) -> ControlRequest {
        serde_json::from_str(json).unwrap()
    }

    #[test]
    fn an_unlock_needs_its_confirmation() {
        assert_eq!(
            bus_request(&body(r#"{"action":"unlock"}"#)),
            Err(UNLOCK_UNCONFIRMED)
        );
        assert_eq!(
            bus_request(&body(r#"{"action":"unlock","confirm":false}"#)),
            Err(UNLOCK_UNCONFIRMED)
        );
        assert_eq!(
            bus_request(&body(r#"{"action":"unlock","confirm":true}"#)),
            Ok(BusRequest::Operator(OperatorAction::Unlock))
        );
        assert_eq!(
            bus_request(&body(r#"{"action":"start"}"#)),
            Ok(BusRequest::Start)
        );
        assert!(bus_request(&body(r#"{"action":"pick","u":700,"v":10}"#)).is_err());
    }

    #[test]
    fn a_foreign_origin_is_not_own() {
        let mut h = HeaderMap::new();
        h.insert(header::HOST, "127.0.0.1:8088".parse().unwrap());
        assert!(origin_is_own(&h));
        h.insert(header::ORIGIN, "http://127.0.0.1:8088".parse().unwrap());
        assert!(origin_is_own(&h));
        h.insert(header::ORIGIN, "http://evil.example".parse().unwrap());
        assert!(!origin_is_own(&h));
    }
}
