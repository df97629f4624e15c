//! A service a killed process left half-created (its static details still writable, no shared
//! memory) is removed and recreated by the next open, but only once it is old enough: a
//! young one may belong to a creator still at work and is left alone.
//!
//! The orphan is made the way a kill makes it: a real service is created, its details file
//! copied, the service dropped, and the copy put back writable (as iceoryx2 leaves it until
//! creation finishes).

use lava_msg::ports;
use lava_msg::telemetry::TickTelemetry;
use std::os::unix::fs::PermissionsExt;
use std::path::PathBuf;
use std::time::{Duration, SystemTime};

fn service_dir() -> PathBuf {
    let global = &iceoryx2::config::Config::global_config().global;
    PathBuf::from(global.service_dir().to_string())
}

/// The details file of service `name`, while it exists.
fn details_of(name: &str) -> Option<(PathBuf, Vec<u8>)> {
    let wanted = format!("service_name = {name:?}");
    std::fs::read_dir(service_dir()).ok()?.find_map(|e| {
        let path = e.ok()?.path();
        let bytes = std::fs::read(&path).ok()?;
        String::from_utf8_lossy(&bytes)
            .lines()
            .any(|l| l.trim() == wanted)
            .then_some((path, bytes))
    })
}

/// Leaves service `name` half-created, last written `age` ago; returns its details file.
fn orphan(name: &str, age: Duration) -> PathBuf {
    let (path, bytes) = {
        let node = ports::node().unwrap();
        let _publisher = ports::publisher::<TickTelemetry>(&node, name).unwrap();
        details_of(name).expect("a created service has a details file")
    };
    assert!(
        details_of(name).is_none(),
        "dropping the service removes it"
    );
    std::fs::write(&path, bytes).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
    let file = std::fs::File::options().write(true).open(&path).unwrap();
    file.set_modified(SystemTime::now() - age).unwrap();
    path
}

fn unique(what: &str) -> String {
    format!("lava-test/orphan/{what}/{}", std::process::id())
}

#[test]
fn an_old_half_created_service_is_removed_and_the_open_succeeds() {
    let name = unique("old");
    let path = orphan(&name, Duration::from_secs(60));
    let node = ports::node().unwrap();
    let publisher = ports::publisher::<TickTelemetry>(&node, &name);
    assert!(publisher.is_ok(), "{:?}", publisher.err());
    let mode = std::fs::metadata(&path).unwrap().permissions().mode();
    assert_eq!(
        mode & 0o200,
        0,
        "the recreated service is finished (read-only details)"
    );
}

#[test]
fn a_young_half_created_service_is_left_to_its_creator() {
    let name = unique("young");
    let path = orphan(&name, Duration::ZERO);
    let node = ports::node().unwrap();
    let e = ports::publisher::<TickTelemetry>(&node, &name).unwrap_err();
    assert!(e.message.contains("HangsInCreation"), "{e}");
    assert!(path.exists(), "a young half-created service is not removed");
    std::fs::remove_file(path).unwrap();
}
