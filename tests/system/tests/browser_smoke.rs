//! The headless-Chromium driver end to end: a real chromium loads a `data:` page with a button
//! and a key listener; evaluation, a mouse click at the button's centre, a Space key press and
//! a PNG screenshot all reach the page, and dropping the browser leaves no process and no
//! user-data directory behind. Without chromium installed the test fails with the install hint.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_system_tests::browser::{Browser, BrowserError};
use lava_system_tests::controller::scratch;
use lava_system_tests::eventually;
use serde_json::json;
use std::time::Duration;

const PAGE: &str = r#"<!doctype html>
<html><head><title>start</title></head>
<body style="margin:0">
<button id="target" style="position:absolute; left:40px; top:60px; width:160px; height:50px"
        onclick="document.title = 'clicked'">Press me</button>
<script>
  window.lastKey = null;
  document.addEventListener('keydown', (e) => { window.lastKey = e.key; });
</script>
</body></html>"#;

const PNG_MAGIC: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

/// `data:text/html,` with everything but unreserved characters percent-encoded.
fn data_url(html: &str) -> String {
    let mut url = String::from("data:text/html,");
    for byte in html.bytes() {
        if byte.is_ascii_alphanumeric() || b"-_.~".contains(&byte) {
            url.push(char::from(byte));
        } else {
            url.push_str(&format!("%{byte:02X}"));
        }
    }
    url
}

/// Ids of the live (not zombie) processes in process group `pgid`, from `/proc/*/stat`.
fn live_processes_in_group(pgid: u32) -> Vec<u32> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else {
            continue;
        };
        // pid (comm) state ppid pgrp ...; comm may hold spaces, so split after its ')'.
        let Some((pid, rest)) = stat
            .split_once(" (")
            .and_then(|(pid, rest)| rest.rsplit_once(") ").map(|(_, fields)| (pid, fields)))
        else {
            continue;
        };
        let fields: Vec<&str> = rest.split_whitespace().collect();
        if fields.get(2) == Some(&pgid.to_string().as_str()) && fields.first() != Some(&"Z") {
            found.push(pid.parse().unwrap());
        }
    }
    found
}

#[test]
fn chromium_evaluates_clicks_types_and_screenshots() {
    let mut browser = Browser::launch().unwrap_or_else(|e| panic!("{e}"));
    browser.set_viewport(800, 600).unwrap();
    browser.navigate(&data_url(PAGE)).unwrap();

    assert_eq!(browser.evaluate("1 + 2").unwrap(), json!(3));
    assert_eq!(browser.evaluate("document.title").unwrap(), json!("start"));
    assert_eq!(
        browser
            .evaluate("Promise.resolve({ a: [1, 'b'] })")
            .unwrap(),
        json!({ "a": [1, "b"] })
    );
    match browser.evaluate("throw new Error('boom')") {
        Err(BrowserError::JavaScript { text }) => assert!(text.contains("boom"), "{text}"),
        other => panic!("a throwing script gave {other:?}"),
    }

    let centre = browser
        .evaluate(
            "(() => { const r = document.getElementById('target').getBoundingClientRect();
                      return { x: r.x + r.width / 2, y: r.y + r.height / 2 }; })()",
        )
        .unwrap();
    let (x, y) = (centre["x"].as_f64().unwrap(), centre["y"].as_f64().unwrap());
    browser.click(x, y).unwrap();
    assert!(browser
        .wait_for("document.title === 'clicked'", Duration::from_secs(5))
        .unwrap());

    browser.key(" ").unwrap();
    assert!(browser
        .wait_for("window.lastKey !== null", Duration::from_secs(5))
        .unwrap());
    assert_eq!(browser.evaluate("window.lastKey").unwrap(), json!(" "));
    assert!(!browser
        .wait_for("false", Duration::from_millis(200))
        .unwrap());

    let png = scratch("browser-smoke").join("page.png");
    let _ = std::fs::remove_file(&png);
    browser.screenshot_png(&png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.starts_with(&PNG_MAGIC),
        "not a PNG: {:?}",
        &bytes[..8.min(bytes.len())]
    );

    let (pid, user_data_dir) = (browser.pid(), browser.user_data_dir().to_owned());
    assert!(user_data_dir.join("DevToolsActivePort").exists());
    drop(browser);
    assert!(
        !user_data_dir.exists(),
        "{} left behind",
        user_data_dir.display()
    );
    assert!(
        eventually(Duration::from_secs(5), || live_processes_in_group(pid)
            .is_empty()),
        "chromium processes left: {:?}",
        live_processes_in_group(pid)
    );
}
