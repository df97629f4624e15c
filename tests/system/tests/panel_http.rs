//! `lava-panel`'s security at the HTTP level (no browser): a non-loopback binding needs a
//! token file; with one, control requests without the token are refused while the page and
//! its state stay readable; a control request must be JSON from the page's own origin; an
//! unknown action is refused; requests beyond the rate limit are refused.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_system_tests::controller::scratch;
use lava_system_tests::panel::{control, http, PanelProcess};

const TOKEN: &str = "0123456789abcdef-panel-test";

fn prefix(name: &str) -> String {
    format!("lava-panel-{}-{name}", std::process::id())
}

#[test]
fn a_lan_binding_without_a_token_file_does_not_start() {
    let err = PanelProcess::start(&["--bind", "0.0.0.0:0", "--service-prefix", &prefix("a")])
        .unwrap_err();
    assert!(err.contains("--token-file"), "{err}");
}

#[test]
fn without_the_token_the_page_is_read_only() {
    let p = prefix("b");
    let token_file = scratch(&p).join("token");
    std::fs::write(&token_file, format!("{TOKEN}\n")).unwrap();
    let panel = PanelProcess::start(&[
        "--bind",
        "0.0.0.0:0",
        "--token-file",
        token_file.to_str().unwrap(),
        "--service-prefix",
        &p,
    ])
    .unwrap();
    let addr = std::net::SocketAddr::from(([127, 0, 0, 1], panel.addr.port()));
    let (code, page) = http(addr, "GET", "/", &[], "").unwrap();
    assert_eq!(code, 200);
    assert!(page.contains("LAVA feeding"), "{page}");
    let (code, state) = http(addr, "GET", "/api/state", &[], "").unwrap();
    assert_eq!(code, 200);
    assert!(state.contains("\"token_required\":true"), "{state}");

    let (code, body) = control(addr, "stop", None).unwrap();
    assert_eq!(code, 403, "{body}");
    assert!(body.contains("read-only"), "{body}");
    let (code, _) = control(addr, "stop", Some("0123456789abcdef-wrong-token")).unwrap();
    assert_eq!(code, 403);
    let (code, body) = control(addr, "pause", Some(TOKEN)).unwrap();
    assert_eq!(code, 200, "{body}");

    // A cross-site form post: not JSON, or from another origin.
    let (code, _) = http(
        addr,
        "POST",
        "/api/control",
        &[("X-Lava-Token", TOKEN)],
        "action=stop",
    )
    .unwrap();
    assert_eq!(code, 415);
    let (code, _) = http(
        addr,
        "POST",
        "/api/control",
        &[
            ("Content-Type", "application/json"),
            ("X-Lava-Token", TOKEN),
            ("Origin", "http://evil.example"),
        ],
        "{\"action\":\"stop\"}",
    )
    .unwrap();
    assert_eq!(code, 403);
    let (code, body) = control(addr, "movej", Some(TOKEN)).unwrap();
    assert_eq!(code, 400, "{body}");
    // A burst beyond the limit.
    let codes: Vec<u16> = (0..12)
        .map(|_| control(addr, "resume", Some(TOKEN)).unwrap().0)
        .collect();
    assert!(codes.contains(&429), "{codes:?}");
}
