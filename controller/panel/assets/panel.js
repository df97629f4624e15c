// The operator panel's page: a WebSocket brings the state (JSON) and preview frames (a JSON
// line, then the JPEG); buttons and keys send the operator's actions to /api/control.
// The token, when the panel needs one, comes from the address's fragment (#token=...) and
// stays in memory: no cookie, no storage.
"use strict";

const token = new URLSearchParams(location.hash.slice(1)).get("token") || "";
const $ = (id) => document.getElementById(id);
window.lava = { frames: [], states: 0, last: null, controls: [] };

let tokenRequired = false;
let pendingFrame = null;

function readOnly() {
  return tokenRequired && !token;
}

function renderState(s) {
  window.lava.states += 1;
  window.lava.last = s;
  tokenRequired = !!s.token_required;
  $("readonly").hidden = !readOnly();
  for (const b of document.querySelectorAll("button[data-action], button[data-needs-token]")) b.disabled = readOnly();
  const c = s.controller;
  $("phase").textContent = c ? c.phase : "no controller";
  $("phase").dataset.state = c ? c.state : "";
  $("bites").textContent = c ? String(c.scoops) : "–";
  $("vision").textContent = s.vision ? s.vision.state.replaceAll("_", " ") : "–";
  if (s.meal) {
    const pct = Math.round(100 * s.meal.food_left);
    $("food").textContent = s.meal.chunks > 0 ? `${pct} % (${s.meal.chunks - s.meal.chunks_eaten} ${s.meal.chunks - s.meal.chunks_eaten === 1 ? "piece" : "pieces"} left)` : `${pct} %`;
  }
  const fault = c && c.fault ? c.fault : (s.vision && s.vision.error ? s.vision.error : "");
  $("fault").hidden = !fault;
  $("fault").textContent = fault;
  $("unlock").hidden = !(c && c.unlockable);
  $("confirm-why").textContent = c && c.fault ? c.fault : "";
  if (!(c && c.unlockable) && $("confirm-unlock").open) $("confirm-unlock").close();
  $("start").hidden = !(s.vision && s.vision.state === "waiting_for_start");
  const d = s.decision;
  $("ask").setAttribute("aria-pressed", String(!!s.ask));
  const awaiting = !!(d && d.status === "awaiting_approval" && s.ask);
  $("approve").hidden = !awaiting;
  if (d) {
    const pick = d.pick === "taken" ? " (the piece you chose)" : d.pick === "not_found" ? " (the point you chose is on no piece vision found)" : "";
    $("decision-text").textContent = `${awaiting ? "Proposed" : "Decided"}: ${d.primitive}${pick}`;
  }
  const tl = $("timeline");
  tl.replaceChildren(...(s.timeline || []).slice(-8).map((e) => {
    const li = document.createElement("li");
    li.textContent = e.phase;
    li.title = e.state;
    return li;
  }));
}

function showFrame(blob) {
  const meta = pendingFrame;
  pendingFrame = null;
  const url = URL.createObjectURL(blob);
  if (meta && meta.type === "decision") {
    const d = $("decision");
    d.onload = () => URL.revokeObjectURL(url);
    d.src = url;
    window.lava.decisions = (window.lava.decisions || 0) + 1;
    return;
  }
  const img = $("live");
  img.onload = () => {
    URL.revokeObjectURL(url);
    if (!meta) return;
    const latency = meta.age_ms + (Date.now() - meta.sent_wall_ms);
    window.lava.frames.push({ sequence: meta.sequence, latency_ms: latency });
    if (window.lava.frames.length > 1000) window.lava.frames.shift();
    $("latency").textContent = `${Math.round(latency)} ms`;
  };
  img.src = url;
}

function connect() {
  const ws = new WebSocket(`ws://${location.host}/ws`);
  ws.binaryType = "blob";
  ws.onopen = () => { $("link").textContent = "live"; };
  ws.onclose = () => { $("link").textContent = "reconnecting…"; setTimeout(connect, 1000); };
  ws.onmessage = (ev) => {
    if (typeof ev.data !== "string") return showFrame(ev.data);
    const m = JSON.parse(ev.data);
    if (m.type === "state") renderState(m);
    else if (m.type === "frame" || m.type === "decision") pendingFrame = m;
  };
}

async function send(action, extra) {
  const headers = { "Content-Type": "application/json" };
  if (token) headers["X-Lava-Token"] = token;
  const request = JSON.stringify(Object.assign({ action }, extra || {}));
  const r = await fetch("/api/control", { method: "POST", headers, body: request });
  const body = await r.json().catch(() => ({}));
  window.lava.controls.push({ action, status: r.status, body });
  $("result").textContent = r.ok ? `Sent: ${action}` : `Refused (${r.status}): ${body.error || ""}`;
  return r.status;
}
window.lava.send = send;

// One switch: in scanning mode the highlight steps through the controls every 1.5 s and the
// switch (Space or Enter) presses the highlighted one.
let scanTimer = null;
let scanIndex = -1;
function scanTargets() {
  const scope = dialogOpen() ? "#confirm-unlock button" : "nav.controls button";
  return [...document.querySelectorAll(scope)].filter((b) => !b.disabled && !b.hidden);
}
function dialogOpen() {
  return $("confirm-unlock").open;
}

// Unlock moves the arm again: it asks first, in a dialog whose buttons take the focus (and
// the switch's scanning); only "Yes" sends it, with its confirmation.
function askUnlock() {
  if (readOnly() || $("unlock").hidden) return;
  $("confirm-unlock").showModal();
  $("confirm-no").focus();
}
$("confirm-yes").addEventListener("click", () => {
  $("confirm-unlock").close();
  send("unlock", { confirm: true });
});
$("confirm-no").addEventListener("click", () => $("confirm-unlock").close());
function setScanning(on) {
  $("scan").setAttribute("aria-pressed", String(on));
  clearInterval(scanTimer);
  for (const b of scanTargets()) b.classList.remove("scanned");
  scanTimer = null;
  if (!on) return;
  scanTimer = setInterval(() => {
    const t = scanTargets();
    for (const b of t) b.classList.remove("scanned");
    if (t.length === 0) return;
    scanIndex = (scanIndex + 1) % t.length;
    t[scanIndex].classList.add("scanned");
    t[scanIndex].focus();
  }, 1500);
}

function pausedOrWaiting() {
  const c = window.lava.last && window.lava.last.controller;
  return c && c.state === "paused";
}

document.addEventListener("click", (ev) => {
  const b = ev.target.closest("button");
  if (!b) return;
  if (b.id === "scan") return setScanning(b.getAttribute("aria-pressed") !== "true");
  if (b.id === "ask") return send(b.getAttribute("aria-pressed") === "true" ? "autonomous" : "ask");
  if (b.id === "approve") return approve();
  if (b.id === "unlock") return askUnlock();
  if (b.closest("dialog")) return;
  if (b.dataset.action) send(b.dataset.action);
});

function approve() {
  const d = window.lava.last && window.lava.last.decision;
  if (d && d.status === "awaiting_approval" && !readOnly()) send("approve", { proposal: d.id });
}

// Tapping the live image chooses the piece there (pixels of the 640 x 480 frame).
$("live").addEventListener("click", (ev) => {
  if (readOnly()) return;
  const img = ev.currentTarget;
  const u = (ev.offsetX / img.clientWidth) * 640;
  const v = (ev.offsetY / img.clientHeight) * 480;
  send("pick", { u, v });
});

document.addEventListener("keyup", (ev) => {
  if (ev.key === " ") ev.preventDefault();
});

document.addEventListener("keydown", (ev) => {
  if (scanTimer && (ev.key === " " || ev.key === "Enter")) {
    ev.preventDefault();
    const t = scanTargets()[scanIndex];
    if (t) t.click();
    return;
  }
  // In the unlock dialog only its own keys count: Enter presses the focused button (Cancel
  // at first), Esc cancels (the dialog's own behaviour).
  if (dialogOpen()) return;
  // Space always pauses or resumes (never "presses" the focused button); Enter approves
  // a proposed bite, else presses the focused button.
  if (ev.key === " ") {
    ev.preventDefault();
    if (!readOnly()) send(pausedOrWaiting() ? "resume" : "pause");
  } else if (ev.key === "Enter" && !$("approve").hidden) {
    // Enter approves a proposed bite wherever the focus is.
    ev.preventDefault();
    approve();
  } else if (ev.key === "a" || ev.key === "A") {
    if (!readOnly()) $("ask").click();
  } else if (ev.key === "u" || ev.key === "U") {
    askUnlock();
  } else if (ev.key === "m" || ev.key === "M") {
    if (!readOnly() && !$("start").hidden) send("start");
  } else if (ev.key === "Escape") {
    if (!readOnly()) send("stop");
  } else if (ev.key === "F2") {
    ev.preventDefault();
    setScanning(!scanTimer);
  }
});

connect();
