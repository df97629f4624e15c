//! A headless Chromium for the system tests, driven over the Chrome DevTools Protocol (CDP) on
//! one synchronous WebSocket (no async runtime).
//!
//! [`Browser`] owns three things: the `chromium` child process (leader of its own process
//! group, so its renderer, GPU and utility processes go with it), a fresh temporary
//! user-data directory, and the DevTools connection to one page target, attached with
//! `flatten: true` so that page commands travel on the browser socket with a `sessionId`.
//!
//! Invariants:
//! - every command waits a bounded time for its reply: the socket has a read timeout, so no
//!   call blocks forever, even if chromium hangs;
//! - message ids only increase; while a reply to id N is awaited, events and late replies to
//!   earlier (timed-out) commands are read and dropped, never queued without bound;
//! - dropping a [`Browser`] (or a launch that fails half way) kills the whole process group
//!   with `SIGKILL`, reaps the child and removes the user-data directory.
//!
//! The browser is found at `$LAVA_CHROMIUM`, else `/usr/bin/chromium` (`scripts/setup`
//! installs Debian's `chromium` package).

use base64::Engine as _;
use serde_json::{json, Value};
use std::fs::File;
use std::io::{self, Read as _, Seek as _, SeekFrom};
use std::net::{Ipv4Addr, SocketAddr, TcpStream};
use std::os::unix::process::CommandExt as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};
use tungstenite::handshake::HandshakeError;
use tungstenite::{Message, WebSocket};

/// Where chromium is looked for when `$LAVA_CHROMIUM` is not set.
const DEFAULT_CHROMIUM: &str = "/usr/bin/chromium";
/// How to get chromium, for the error that says it is missing.
const INSTALL_HINT: &str = "install it with `apt-get install -y chromium chromium-driver` \
     (scripts/setup does), or point $LAVA_CHROMIUM at a chromium binary";
/// How long chromium may take to start and write `DevToolsActivePort`.
const STARTUP_TIMEOUT: Duration = Duration::from_secs(20);
/// How long one CDP command may wait for its reply.
const COMMAND_TIMEOUT: Duration = Duration::from_secs(15);
/// How long [`Browser::navigate`] waits for the new document to be complete.
const NAVIGATION_TIMEOUT: Duration = Duration::from_secs(20);
/// Interval of every polling loop (the port file, `readyState`, [`Browser::wait_for`]).
const POLL_INTERVAL: Duration = Duration::from_millis(50);
/// How long a blocked write to the DevTools socket may take.
const WRITE_TIMEOUT: Duration = Duration::from_secs(5);
/// How much of chromium's stderr a launch error quotes.
const STDERR_TAIL_BYTES: u64 = 2000;

/// Why [`Browser::launch`] could not give a ready page.
#[derive(Debug, thiserror::Error)]
pub enum BrowserLaunchError {
    /// There is no chromium binary where it was looked for.
    #[error("chromium not found at {}: {INSTALL_HINT}", path.display())]
    NotInstalled {
        /// Where it was looked for.
        path: PathBuf,
    },
    /// The temporary user-data directory (or chromium's stderr log in it) could not be made.
    #[error("cannot prepare chromium's user-data directory: {}: {source}", path.display())]
    UserDataDir {
        /// The directory or file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// The chromium process could not be started.
    #[error("cannot start {}: {source}", path.display())]
    Spawn {
        /// The binary.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// Chromium exited before it opened its DevTools port.
    #[error("chromium exited ({status}) before opening its DevTools port; stderr ends with:\n{stderr_tail}")]
    ExitedEarly {
        /// How it exited.
        status: ExitStatus,
        /// The end of its stderr.
        stderr_tail: String,
    },
    /// Chromium did not write `DevToolsActivePort` in time.
    #[error(
        "chromium wrote no DevToolsActivePort within {timeout:?}; stderr ends with:\n{stderr_tail}"
    )]
    NoDevToolsPort {
        /// How long it was given.
        timeout: Duration,
        /// The end of its stderr.
        stderr_tail: String,
    },
    /// The DevTools WebSocket could not be opened.
    #[error("cannot open the DevTools WebSocket {url}: {reason}")]
    Connect {
        /// The browser's WebSocket URL.
        url: String,
        /// Why.
        reason: String,
    },
    /// The page target could not be created or attached.
    #[error("cannot set up the page target: {0}")]
    Page(#[source] BrowserError),
}

/// Why a [`Browser`] command failed.
#[derive(Debug, thiserror::Error)]
pub enum BrowserError {
    /// No reply to a command within its time.
    #[error("{method}: no reply from chromium within {timeout:?}")]
    Timeout {
        /// The CDP method.
        method: &'static str,
        /// How long it waited.
        timeout: Duration,
    },
    /// Chromium answered a command with a protocol error.
    #[error("{method}: chromium answered error {code}: {message}")]
    Protocol {
        /// The CDP method.
        method: &'static str,
        /// The error code.
        code: i64,
        /// The error message.
        message: String,
    },
    /// A reply lacked what the command returns.
    #[error("{method}: unexpected reply {reply}")]
    UnexpectedReply {
        /// The CDP method.
        method: &'static str,
        /// The reply's `result`.
        reply: String,
    },
    /// The evaluated JavaScript threw (or its promise rejected).
    #[error("JavaScript threw: {text}")]
    JavaScript {
        /// The exception's text and description.
        text: String,
    },
    /// The page failed to navigate.
    #[error("navigation to {url} failed: {error_text}")]
    Navigation {
        /// The URL.
        url: String,
        /// Chromium's reason (e.g. `net::ERR_CONNECTION_REFUSED`).
        error_text: String,
    },
    /// The new document did not reach `readyState == "complete"` in time.
    #[error("{url} not loaded within {timeout:?}")]
    NavigationTimeout {
        /// The URL.
        url: String,
        /// How long it waited.
        timeout: Duration,
    },
    /// [`Browser::key`] does not know this key.
    #[error("unknown key {0:?}: use one printable ASCII character or Enter, Tab, Escape, Backspace, Delete, Home, End, PageUp, PageDown, ArrowLeft, ArrowUp, ArrowRight, ArrowDown")]
    UnknownKey(String),
    /// The screenshot was not valid base64.
    #[error("screenshot data is not valid base64: {0}")]
    ScreenshotData(#[from] base64::DecodeError),
    /// The screenshot file could not be written.
    #[error("cannot write the screenshot {}: {source}", path.display())]
    ScreenshotFile {
        /// The file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// Chromium closed the DevTools connection (it exited or crashed).
    #[error("chromium closed the DevTools connection")]
    Closed,
    /// The DevTools socket failed.
    #[error("DevTools socket: {0}")]
    Socket(String),
}

/// A headless chromium with one page, killed (with its user-data directory removed) on drop.
#[derive(Debug)]
pub struct Browser {
    // Field order is drop order: the socket closes before the process is killed.
    devtools: DevTools,
    page_session: String,
    process: ChromiumProcess,
}

impl Browser {
    /// Starts chromium (`$LAVA_CHROMIUM`, else `/usr/bin/chromium`) headless, connects to its
    /// DevTools port and opens one `about:blank` page.
    pub fn launch() -> Result<Browser, BrowserLaunchError> {
        let path = chromium_path();
        if !path.is_file() {
            return Err(BrowserLaunchError::NotInstalled { path });
        }
        let mut process = ChromiumProcess::spawn(&path)?;
        let endpoint = process.wait_for_devtools()?;
        let mut devtools = DevTools::connect(&endpoint)?;
        let page_session = devtools.open_page().map_err(BrowserLaunchError::Page)?;
        Ok(Browser {
            devtools,
            page_session,
            process,
        })
    }

    /// The chromium process id (also its process group id).
    pub fn pid(&self) -> u32 {
        self.process.child.id()
    }

    /// The temporary user-data directory (removed on drop).
    pub fn user_data_dir(&self) -> &Path {
        &self.process.user_data_dir
    }

    /// Loads `url` in the page and waits until the new document's `readyState` is `complete`.
    pub fn navigate(&mut self, url: &str) -> Result<(), BrowserError> {
        self.page_call("Page.enable", json!({}))?;
        let old_loader = self.main_frame_loader_id()?;
        let reply = self.page_call("Page.navigate", json!({ "url": url }))?;
        if let Some(error_text) = reply.get("errorText").and_then(Value::as_str) {
            return Err(BrowserError::Navigation {
                url: url.to_owned(),
                error_text: error_text.to_owned(),
            });
        }
        // A same-document navigation (a #fragment) has no loader: the document stays.
        let new_document = reply.get("loaderId").is_some();
        let deadline = Instant::now() + NAVIGATION_TIMEOUT;
        while Instant::now() < deadline {
            if self.document_complete(new_document.then_some(old_loader.as_str()))? {
                return Ok(());
            }
            std::thread::sleep(POLL_INTERVAL);
        }
        Err(BrowserError::NavigationTimeout {
            url: url.to_owned(),
            timeout: NAVIGATION_TIMEOUT,
        })
    }

    /// Evaluates `js` in the page (awaiting a promise) and returns its value as JSON:
    /// `undefined` is `null`; `NaN`, `Infinity`, `-0` and bigints are their text.
    pub fn evaluate(&mut self, js: &str) -> Result<Value, BrowserError> {
        self.evaluate_within(js, COMMAND_TIMEOUT)
    }

    /// Polls `js_predicate` every 50 ms until it evaluates to `true` (true) or `timeout`
    /// passes (false); it is evaluated at least once, and a slow last answer may overrun
    /// `timeout` by up to a second. While the page changes, a throwing predicate counts as
    /// not yet true; one still throwing at the deadline is the error.
    pub fn wait_for(
        &mut self,
        js_predicate: &str,
        timeout: Duration,
    ) -> Result<bool, BrowserError> {
        let deadline = Instant::now() + timeout;
        loop {
            let remaining = deadline.saturating_duration_since(Instant::now());
            let attempt_timeout = remaining.clamp(Duration::from_secs(1), COMMAND_TIMEOUT);
            let attempt = self.evaluate_within(js_predicate, attempt_timeout);
            let expired = Instant::now() >= deadline;
            match attempt {
                Ok(Value::Bool(true)) => return Ok(true),
                Ok(_) if expired => return Ok(false),
                Err(e) if expired || !is_page_level(&e) => return Err(e),
                _ => std::thread::sleep(POLL_INTERVAL),
            }
        }
    }

    /// Clicks the left mouse button at viewport coordinates (`x`, `y`) in CSS pixels.
    pub fn click(&mut self, x: f64, y: f64) -> Result<(), BrowserError> {
        let at =
            |kind: &str| json!({ "type": kind, "x": x, "y": y, "button": "left", "clickCount": 1 });
        self.page_call(
            "Input.dispatchMouseEvent",
            json!({ "type": "mouseMoved", "x": x, "y": y }),
        )?;
        self.page_call("Input.dispatchMouseEvent", at("mousePressed"))?;
        self.page_call("Input.dispatchMouseEvent", at("mouseReleased"))?;
        Ok(())
    }

    /// Presses and releases one key: a printable ASCII character (`" "` is Space) or one of
    /// Enter, Tab, Escape, Backspace, Delete, Home, End, PageUp, PageDown and the arrows.
    pub fn key(&mut self, key: &str) -> Result<(), BrowserError> {
        let definition =
            KeyDefinition::of(key).ok_or_else(|| BrowserError::UnknownKey(key.to_owned()))?;
        self.page_call("Input.dispatchKeyEvent", definition.event(KeyPhase::Down))?;
        self.page_call("Input.dispatchKeyEvent", definition.event(KeyPhase::Up))?;
        Ok(())
    }

    /// Captures the viewport as a PNG file at `path`.
    pub fn screenshot_png(&mut self, path: &Path) -> Result<(), BrowserError> {
        let method = "Page.captureScreenshot";
        let reply = self.page_call(method, json!({ "format": "png" }))?;
        let data = reply
            .get("data")
            .and_then(Value::as_str)
            .ok_or_else(|| unexpected_reply(method, &reply))?;
        let png = base64::engine::general_purpose::STANDARD.decode(data)?;
        std::fs::write(path, png).map_err(|source| BrowserError::ScreenshotFile {
            path: path.to_owned(),
            source,
        })
    }

    /// Sets the page's viewport to `width` x `height` CSS pixels (scale 1, desktop).
    pub fn set_viewport(&mut self, width: u32, height: u32) -> Result<(), BrowserError> {
        let metrics = json!({
            "width": width, "height": height, "deviceScaleFactor": 1, "mobile": false
        });
        self.page_call("Emulation.setDeviceMetricsOverride", metrics)?;
        Ok(())
    }

    fn page_call(&mut self, method: &'static str, params: Value) -> Result<Value, BrowserError> {
        self.devtools
            .call(method, params, Some(&self.page_session), COMMAND_TIMEOUT)
    }

    fn evaluate_within(&mut self, js: &str, timeout: Duration) -> Result<Value, BrowserError> {
        let params = json!({ "expression": js, "returnByValue": true, "awaitPromise": true });
        let reply = self.devtools.call(
            "Runtime.evaluate",
            params,
            Some(&self.page_session),
            timeout,
        )?;
        if let Some(details) = reply.get("exceptionDetails") {
            return Err(BrowserError::JavaScript {
                text: exception_text(details),
            });
        }
        let result = reply.get("result").unwrap_or(&Value::Null);
        Ok(remote_object_value(result))
    }

    /// The loader id of the page's main frame (it changes with each new document).
    fn main_frame_loader_id(&mut self) -> Result<String, BrowserError> {
        let method = "Page.getFrameTree";
        let reply = self.page_call(method, json!({}))?;
        reply
            .pointer("/frameTree/frame/loaderId")
            .and_then(Value::as_str)
            .map(str::to_owned)
            .ok_or_else(|| unexpected_reply(method, &reply))
    }

    /// Whether the document is complete (and, given the loader navigated from, is a new one).
    /// While the documents swap, evaluation may fail: that counts as not complete yet.
    fn document_complete(&mut self, navigated_from: Option<&str>) -> Result<bool, BrowserError> {
        if let Some(old_loader) = navigated_from {
            if self.main_frame_loader_id()? == old_loader {
                return Ok(false);
            }
        }
        match self.evaluate("document.readyState") {
            Ok(state) => Ok(state == "complete"),
            Err(e) if is_page_level(&e) => Ok(false),
            Err(e) => Err(e),
        }
    }
}

/// Whether an error comes from the page (its script, a context that went away) rather than
/// from the connection.
fn is_page_level(error: &BrowserError) -> bool {
    matches!(
        error,
        BrowserError::JavaScript { .. } | BrowserError::Protocol { .. }
    )
}

/// `$LAVA_CHROMIUM`, else `/usr/bin/chromium`.
fn chromium_path() -> PathBuf {
    std::env::var_os("LAVA_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(DEFAULT_CHROMIUM))
}

/// The chromium child and its user-data directory; on drop, kills its process group and
/// removes the directory.
#[derive(Debug)]
struct ChromiumProcess {
    child: Child,
    user_data_dir: PathBuf,
}

impl ChromiumProcess {
    /// Starts chromium headless in its own process group with a fresh user-data directory.
    fn spawn(binary: &Path) -> Result<ChromiumProcess, BrowserLaunchError> {
        let user_data_dir = fresh_user_data_dir()?;
        match start_chromium(binary, &user_data_dir) {
            Ok(child) => Ok(ChromiumProcess {
                child,
                user_data_dir,
            }),
            Err(e) => {
                remove_dir_patiently(&user_data_dir);
                Err(e)
            }
        }
    }

    /// Waits (bounded) for `DevToolsActivePort` and returns the endpoint it names.
    fn wait_for_devtools(&mut self) -> Result<DevToolsEndpoint, BrowserLaunchError> {
        let port_file = self.user_data_dir.join("DevToolsActivePort");
        let deadline = Instant::now() + STARTUP_TIMEOUT;
        while Instant::now() < deadline {
            if let Some(endpoint) = DevToolsEndpoint::read(&port_file) {
                return Ok(endpoint);
            }
            if let Ok(Some(status)) = self.child.try_wait() {
                return Err(BrowserLaunchError::ExitedEarly {
                    status,
                    stderr_tail: self.stderr_tail(),
                });
            }
            std::thread::sleep(POLL_INTERVAL);
        }
        Err(BrowserLaunchError::NoDevToolsPort {
            timeout: STARTUP_TIMEOUT,
            stderr_tail: self.stderr_tail(),
        })
    }

    fn stderr_tail(&self) -> String {
        tail_of_file(&stderr_log(&self.user_data_dir), STDERR_TAIL_BYTES)
    }

    /// Kills the whole process group, then reaps the child.
    fn kill_group(&mut self) {
        match i32::try_from(self.child.id()) {
            // SAFETY: kill(2) takes plain integers and touches no memory of ours. The child was
            // made leader of its own process group (process_group(0)), so -pid names exactly
            // that group; the child is not reaped yet, so its pid (and the group id) cannot
            // have been reused by another process.
            Ok(pid) => unsafe {
                libc::kill(-pid, libc::SIGKILL);
            },
            Err(_) => {
                let _ = self.child.kill();
            }
        }
        let _ = self.child.wait();
    }
}

impl Drop for ChromiumProcess {
    fn drop(&mut self) {
        self.kill_group();
        remove_dir_patiently(&self.user_data_dir);
    }
}

/// Starts chromium as the leader of a new process group, its stderr into the user-data dir.
fn start_chromium(binary: &Path, user_data_dir: &Path) -> Result<Child, BrowserLaunchError> {
    let log = stderr_log(user_data_dir);
    let stderr = File::create(&log)
        .map_err(|source| BrowserLaunchError::UserDataDir { path: log, source })?;
    Command::new(binary)
        .args(chromium_args(user_data_dir))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(stderr)
        .process_group(0)
        .spawn()
        .map_err(|source| BrowserLaunchError::Spawn {
            path: binary.to_owned(),
            source,
        })
}

/// The command line: headless, no sandbox (root), no GPU, nothing that calls outside hosts,
/// the DevTools port chosen by chromium and written into the user-data directory.
fn chromium_args(user_data_dir: &Path) -> Vec<String> {
    let fixed = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--no-default-browser-check",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        // Containers often have a tiny /dev/shm; chromium's renderers then crash.
        "--disable-dev-shm-usage",
        "--remote-debugging-port=0",
    ];
    let mut args: Vec<String> = fixed.iter().map(|a| (*a).to_owned()).collect();
    args.push(format!("--user-data-dir={}", user_data_dir.display()));
    args.push("about:blank".to_owned());
    args
}

/// Makes a new, empty directory under the system temp directory.
fn fresh_user_data_dir() -> Result<PathBuf, BrowserLaunchError> {
    static COUNTER: AtomicU32 = AtomicU32::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or_default();
    let name = format!(
        "lava-chromium-{}-{}-{nanos}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    );
    let path = std::env::temp_dir().join(name);
    std::fs::create_dir(&path).map_err(|source| BrowserLaunchError::UserDataDir {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

fn stderr_log(user_data_dir: &Path) -> PathBuf {
    user_data_dir.join("chromium-stderr.log")
}

/// Removes a directory, retrying briefly while dying processes may still write into it.
fn remove_dir_patiently(dir: &Path) {
    for _ in 0..20 {
        match std::fs::remove_dir_all(dir) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => std::thread::sleep(POLL_INTERVAL),
            _ => return,
        }
    }
}

/// The last `bytes` of a file, lossily as text (empty if it cannot be read).
fn tail_of_file(path: &Path, bytes: u64) -> String {
    let mut buf = Vec::new();
    let read = File::open(path).and_then(|mut file| {
        let len = file.metadata()?.len();
        file.seek(SeekFrom::Start(len.saturating_sub(bytes)))?;
        file.read_to_end(&mut buf)
    });
    match read {
        Ok(_) => String::from_utf8_lossy(&buf).into_owned(),
        Err(_) => String::new(),
    }
}

/// Where the browser's DevTools WebSocket listens, from `DevToolsActivePort`.
#[derive(Debug, PartialEq, Eq)]
struct DevToolsEndpoint {
    port: u16,
    /// `/devtools/browser/<id>`.
    path: String,
}

impl DevToolsEndpoint {
    /// The endpoint named by a complete `DevToolsActivePort` (the port, then the path).
    fn read(port_file: &Path) -> Option<DevToolsEndpoint> {
        let contents = std::fs::read_to_string(port_file).ok()?;
        let mut lines = contents.lines();
        let port: u16 = lines.next()?.trim().parse().ok()?;
        let path = lines.next()?.trim();
        if port == 0 || !path.starts_with("/devtools/browser/") {
            return None;
        }
        Some(DevToolsEndpoint {
            port,
            path: path.to_owned(),
        })
    }

    fn url(&self) -> String {
        format!("ws://127.0.0.1:{}{}", self.port, self.path)
    }
}

/// The DevTools WebSocket: numbered commands, replies matched by id, everything else dropped.
#[derive(Debug)]
struct DevTools {
    socket: WebSocket<TcpStream>,
    next_id: u64,
}

impl DevTools {
    /// Opens the browser's DevTools WebSocket, with timeouts on the stream under it.
    fn connect(endpoint: &DevToolsEndpoint) -> Result<DevTools, BrowserLaunchError> {
        let url = endpoint.url();
        let failed = |reason: String| BrowserLaunchError::Connect {
            url: url.clone(),
            reason,
        };
        let address = SocketAddr::from((Ipv4Addr::LOCALHOST, endpoint.port));
        let stream = TcpStream::connect_timeout(&address, COMMAND_TIMEOUT)
            .map_err(|e| failed(e.to_string()))?;
        stream
            .set_read_timeout(Some(POLL_INTERVAL))
            .and_then(|()| stream.set_write_timeout(Some(WRITE_TIMEOUT)))
            .and_then(|()| stream.set_nodelay(true))
            .map_err(|e| failed(e.to_string()))?;
        let socket = handshake(&url, stream).map_err(failed)?;
        Ok(DevTools { socket, next_id: 1 })
    }

    /// Creates an `about:blank` page target and attaches to it (flattened); returns the
    /// session id for page commands.
    fn open_page(&mut self) -> Result<String, BrowserError> {
        let create = "Target.createTarget";
        let created = self.call(
            create,
            json!({ "url": "about:blank" }),
            None,
            COMMAND_TIMEOUT,
        )?;
        let target_id = string_field(create, &created, "targetId")?;
        let attach = "Target.attachToTarget";
        let params = json!({ "targetId": target_id, "flatten": true });
        let attached = self.call(attach, params, None, COMMAND_TIMEOUT)?;
        string_field(attach, &attached, "sessionId")
    }

    /// Sends one command (to the browser, or to a page session) and returns its `result`.
    fn call(
        &mut self,
        method: &'static str,
        params: Value,
        session: Option<&str>,
        timeout: Duration,
    ) -> Result<Value, BrowserError> {
        let deadline = Instant::now() + timeout;
        let id = self.next_id;
        self.next_id += 1;
        let mut command = json!({ "id": id, "method": method, "params": params });
        if let Some(session) = session {
            command["sessionId"] = json!(session);
        }
        self.send(command.to_string(), deadline, method, timeout)?;
        let reply = self.reply_to(id, deadline, method, timeout)?;
        reply_result(method, reply)
    }

    fn send(
        &mut self,
        text: String,
        deadline: Instant,
        method: &'static str,
        timeout: Duration,
    ) -> Result<(), BrowserError> {
        let mut outcome = self.socket.send(Message::text(text));
        // A write that timed out stays queued in the socket; flushing resumes it.
        while let Err(tungstenite::Error::Io(e)) = &outcome {
            if !is_timeout(e) {
                break;
            }
            if Instant::now() >= deadline {
                return Err(BrowserError::Timeout { method, timeout });
            }
            outcome = self.socket.flush();
        }
        outcome.map_err(socket_error)
    }

    /// Reads messages until the reply with `id`, dropping events and other replies.
    fn reply_to(
        &mut self,
        id: u64,
        deadline: Instant,
        method: &'static str,
        timeout: Duration,
    ) -> Result<Value, BrowserError> {
        while Instant::now() < deadline {
            let text = match self.socket.read() {
                Ok(Message::Text(text)) => text,
                Ok(Message::Close(_)) => return Err(BrowserError::Closed),
                Ok(_) => continue,
                Err(tungstenite::Error::Io(e)) if is_timeout(&e) => continue,
                Err(e) => return Err(socket_error(e)),
            };
            let Ok(message) = serde_json::from_str::<Value>(text.as_str()) else {
                continue;
            };
            if message.get("id").and_then(Value::as_u64) == Some(id) {
                return Ok(message);
            }
        }
        Err(BrowserError::Timeout { method, timeout })
    }
}

/// The WebSocket handshake over `stream`, resumed across read timeouts until it is done.
fn handshake(url: &str, stream: TcpStream) -> Result<WebSocket<TcpStream>, String> {
    let deadline = Instant::now() + COMMAND_TIMEOUT;
    let mut attempt = tungstenite::client(url, stream);
    loop {
        match attempt {
            Ok((socket, _response)) => return Ok(socket),
            Err(HandshakeError::Failure(e)) => return Err(e.to_string()),
            Err(HandshakeError::Interrupted(_)) if Instant::now() >= deadline => {
                return Err(format!("no handshake reply within {COMMAND_TIMEOUT:?}"));
            }
            Err(HandshakeError::Interrupted(mid)) => attempt = mid.handshake(),
        }
    }
}

fn is_timeout(error: &io::Error) -> bool {
    matches!(
        error.kind(),
        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
    )
}

fn socket_error(error: tungstenite::Error) -> BrowserError {
    match error {
        tungstenite::Error::ConnectionClosed | tungstenite::Error::AlreadyClosed => {
            BrowserError::Closed
        }
        other => BrowserError::Socket(other.to_string()),
    }
}

/// The `result` of a reply, or its `error` as [`BrowserError::Protocol`].
fn reply_result(method: &'static str, mut reply: Value) -> Result<Value, BrowserError> {
    if let Some(error) = reply.get("error") {
        return Err(BrowserError::Protocol {
            method,
            code: error
                .get("code")
                .and_then(Value::as_i64)
                .unwrap_or_default(),
            message: error
                .get("message")
                .and_then(Value::as_str)
                .unwrap_or_default()
                .to_owned(),
        });
    }
    Ok(reply
        .get_mut("result")
        .map(Value::take)
        .unwrap_or(Value::Null))
}

fn string_field(method: &'static str, reply: &Value, field: &str) -> Result<String, BrowserError> {
    reply
        .get(field)
        .and_then(Value::as_str)
        .map(str::to_owned)
        .ok_or_else(|| unexpected_reply(method, reply))
}

fn unexpected_reply(method: &'static str, reply: &Value) -> BrowserError {
    BrowserError::UnexpectedReply {
        method,
        reply: reply.to_string(),
    }
}

/// The JSON value of a `Runtime.RemoteObject` evaluated with `returnByValue`.
fn remote_object_value(object: &Value) -> Value {
    if let Some(value) = object.get("value") {
        return value.clone();
    }
    match object.get("unserializableValue") {
        Some(text) => text.clone(),
        None => Value::Null,
    }
}

/// "Uncaught Error: boom ..." from `Runtime.ExceptionDetails`.
fn exception_text(details: &Value) -> String {
    let text = details
        .get("text")
        .and_then(Value::as_str)
        .unwrap_or("exception");
    let exception = details.get("exception");
    let description = exception
        .and_then(|e| e.get("description"))
        .and_then(Value::as_str)
        .map(str::to_owned)
        .or_else(|| exception.and_then(|e| e.get("value")).map(Value::to_string));
    let Some(description) = description else {
        return text.to_owned();
    };
    // A rejected promise's text already holds the description's first line.
    let first_line = description.lines().next().unwrap_or_default();
    match description.strip_prefix(first_line) {
        Some(rest) if !first_line.is_empty() && text.contains(first_line) => {
            format!("{text}{rest}")
        }
        _ => format!("{text} {description}"),
    }
}

#[derive(Debug, Clone, Copy)]
enum KeyPhase {
    Down,
    Up,
}

/// What `Input.dispatchKeyEvent` needs to know about one key (US layout).
#[derive(Debug)]
struct KeyDefinition {
    key: String,
    code: String,
    virtual_key_code: u32,
    text: Option<String>,
}

impl KeyDefinition {
    fn of(key: &str) -> Option<KeyDefinition> {
        Self::named(key).or_else(|| Self::printable(key))
    }

    /// The non-character keys (Enter types "\r", as a real keyboard does).
    fn named(key: &str) -> Option<KeyDefinition> {
        let (virtual_key_code, text) = match key {
            "Enter" => (13, Some("\r")),
            "Tab" => (9, None),
            "Escape" => (27, None),
            "Backspace" => (8, None),
            "Delete" => (46, None),
            "Home" => (36, None),
            "End" => (35, None),
            "PageUp" => (33, None),
            "PageDown" => (34, None),
            "ArrowLeft" => (37, None),
            "ArrowUp" => (38, None),
            "ArrowRight" => (39, None),
            "ArrowDown" => (40, None),
            "F1" => (112, None),
            "F2" => (113, None),
            "F3" => (114, None),
            _ => return None,
        };
        Some(KeyDefinition {
            key: key.to_owned(),
            code: key.to_owned(),
            virtual_key_code,
            text: text.map(str::to_owned),
        })
    }

    /// One printable ASCII character, on the key that types it.
    fn printable(key: &str) -> Option<KeyDefinition> {
        let mut chars = key.chars();
        let c = chars.next()?;
        if chars.next().is_some() || !(c == ' ' || c.is_ascii_graphic()) {
            return None;
        }
        let (code, virtual_key_code) = Self::physical_key(c)?;
        Some(KeyDefinition {
            key: key.to_owned(),
            code,
            virtual_key_code,
            text: Some(key.to_owned()),
        })
    }

    /// The `code` and Windows virtual key code of the key that types `c` on a US keyboard.
    fn physical_key(c: char) -> Option<(String, u32)> {
        if c.is_ascii_alphabetic() {
            let upper = c.to_ascii_uppercase();
            return Some((format!("Key{upper}"), u32::from(upper)));
        }
        let (code, vk) = match c {
            ' ' => ("Space", 32),
            '0' | ')' => ("Digit0", 48),
            '1' | '!' => ("Digit1", 49),
            '2' | '@' => ("Digit2", 50),
            '3' | '#' => ("Digit3", 51),
            '4' | '$' => ("Digit4", 52),
            '5' | '%' => ("Digit5", 53),
            '6' | '^' => ("Digit6", 54),
            '7' | '&' => ("Digit7", 55),
            '8' | '*' => ("Digit8", 56),
            '9' | '(' => ("Digit9", 57),
            ';' | ':' => ("Semicolon", 186),
            '=' | '+' => ("Equal", 187),
            ',' | '<' => ("Comma", 188),
            '-' | '_' => ("Minus", 189),
            '.' | '>' => ("Period", 190),
            '/' | '?' => ("Slash", 191),
            '`' | '~' => ("Backquote", 192),
            '[' | '{' => ("BracketLeft", 219),
            '\\' | '|' => ("Backslash", 220),
            ']' | '}' => ("BracketRight", 221),
            '\'' | '"' => ("Quote", 222),
            _ => return None,
        };
        Some((code.to_owned(), vk))
    }

    /// The `Input.dispatchKeyEvent` parameters. A key that types text goes down as `keyDown`
    /// (which also sends `keypress` and the input); one that does not as `rawKeyDown`.
    fn event(&self, phase: KeyPhase) -> Value {
        let kind = match (phase, &self.text) {
            (KeyPhase::Down, Some(_)) => "keyDown",
            (KeyPhase::Down, None) => "rawKeyDown",
            (KeyPhase::Up, _) => "keyUp",
        };
        let mut event = json!({
            "type": kind,
            "key": self.key,
            "code": self.code,
            "windowsVirtualKeyCode": self.virtual_key_code,
            "nativeVirtualKeyCode": self.virtual_key_code,
        });
        if let (KeyPhase::Down, Some(text)) = (phase, &self.text) {
            event["text"] = json!(text);
            event["unmodifiedText"] = json!(text);
        }
        event
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn space_is_a_printable_key_with_its_code() {
        let event = KeyDefinition::of(" ").unwrap().event(KeyPhase::Down);
        assert_eq!(event["type"], "keyDown");
        assert_eq!(event["code"], "Space");
        assert_eq!(event["key"], " ");
        assert_eq!(event["windowsVirtualKeyCode"], 32);
        assert_eq!(event["text"], " ");
    }

    #[test]
    fn tab_has_no_text_and_goes_down_raw() {
        let event = KeyDefinition::of("Tab").unwrap().event(KeyPhase::Down);
        assert_eq!(event["type"], "rawKeyDown");
        assert_eq!(event["windowsVirtualKeyCode"], 9);
        assert!(event.get("text").is_none());
    }

    #[test]
    fn key_up_carries_no_text() {
        let event = KeyDefinition::of("a").unwrap().event(KeyPhase::Up);
        assert_eq!(event["type"], "keyUp");
        assert_eq!(event["code"], "KeyA");
        assert_eq!(event["windowsVirtualKeyCode"], 65);
        assert!(event.get("text").is_none());
    }

    #[test]
    fn unknown_keys_are_refused() {
        assert!(KeyDefinition::of("F13").is_none());
        assert!(KeyDefinition::of("é").is_none());
        assert!(KeyDefinition::of("").is_none());
    }

    #[test]
    fn devtools_url_needs_both_lines() {
        let dir = std::env::temp_dir().join(format!("lava-devtools-port-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("DevToolsActivePort");
        std::fs::write(&file, "9222\n").unwrap();
        assert_eq!(DevToolsEndpoint::read(&file), None);
        std::fs::write(&file, "9222\n/devtools/browser/abc\n").unwrap();
        assert_eq!(
            DevToolsEndpoint::read(&file).map(|e| e.url()).as_deref(),
            Some("ws://127.0.0.1:9222/devtools/browser/abc")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn exception_text_includes_the_description() {
        let details = json!({
            "text": "Uncaught",
            "exception": { "type": "object", "description": "Error: boom\n    at <anonymous>:1:7" }
        });
        assert!(exception_text(&details).contains("Error: boom"));
        let rejected = json!({
            "text": "Uncaught (in promise) Error: nope",
            "exception": { "type": "object", "description": "Error: nope\n    at <anonymous>:1:16" }
        });
        assert_eq!(
            exception_text(&rejected),
            "Uncaught (in promise) Error: nope\n    at <anonymous>:1:16"
        );
        let thrown_string =
            json!({ "text": "Uncaught", "exception": { "type": "string", "value": "oops" } });
        assert!(exception_text(&thrown_string).contains("oops"));
    }
}
