//! Removing a service that a killed process left half-created, so that the next start opens
//! it instead of failing with `HangsInCreation` forever.
//!
//! iceoryx2 0.10 creates a service by writing its static details to
//! `<root>/services/iox2_<hash>.service` with the owner allowed to write (`0600`), creating
//! the shared memory, and only then making the file read-only: that last step is how an
//! opener knows the service is ready. A process killed between the two (seen here: a test
//! run torn down mid-start) leaves a writable file that no node owns, so the dead-node
//! cleanup never removes it, and every later open of that name waits out the creation
//! timeout and fails. iceoryx2 has no public call to remove it (eclipse-iceoryx/iceoryx2
//! issue 1584), so this module removes the file itself.
//!
//! Invariant: a file is removed only when all of these hold: it is in iceoryx2's service
//! directory with iceoryx2's prefix and static-config suffix, it is still writable by its
//! owner (creation never finished), it was last written longer ago than
//! [`ORPHAN_AGE`] (a live creator finishes in milliseconds), and its details name exactly
//! the service being opened. A finished service is never touched. Other processes create and
//! remove services in the same directory meanwhile: a file that vanishes between the listing
//! and the look is skipped, not an error (`scripts/test` once failed the orphan test so, its
//! other test's service dropped mid-scan: "remove orphaned service ... NotFound").

use iceoryx2::config::Config;
use std::io::ErrorKind;
use std::os::unix::fs::PermissionsExt;
use std::path::PathBuf;
use std::time::Duration;

/// How long a service may stay half-created before it counts as orphaned.
pub const ORPHAN_AGE: Duration = Duration::from_secs(5);

/// Removes the half-created static details of service `name` left by a dead creator and
/// returns the files removed (empty when there were none).
pub fn remove_orphaned_creation(name: &str) -> std::io::Result<Vec<PathBuf>> {
    let global = &Config::global_config().global;
    let dir = PathBuf::from(global.service_dir().to_string());
    let prefix = global.prefix.to_string();
    let suffix = global.service.static_config_storage_suffix.to_string();
    let wanted = format!("service_name = {name:?}");
    let mut removed = Vec::new();
    for entry in std::fs::read_dir(&dir)? {
        let path = entry?.path();
        let file = path.file_name().and_then(|f| f.to_str()).unwrap_or("");
        if !(file.starts_with(&prefix) && file.ends_with(&suffix)) {
            continue;
        }
        match is_orphaned(&path, &wanted) {
            Ok(true) => {}
            Ok(false) => continue,
            // Its owner removed it between the listing and the look: not ours to remove.
            Err(e) if e.kind() == ErrorKind::NotFound => continue,
            Err(e) => return Err(e),
        }
        match std::fs::remove_file(&path) {
            // Another opener of the same name removed the orphan first: it is gone either way.
            Ok(()) => removed.push(path),
            Err(e) if e.kind() == ErrorKind::NotFound => removed.push(path),
            Err(e) => return Err(e),
        }
    }
    Ok(removed)
}

fn is_orphaned(path: &std::path::Path, wanted_line: &str) -> std::io::Result<bool> {
    let meta = std::fs::metadata(path)?;
    let still_writable = meta.permissions().mode() & 0o200 != 0;
    let age = meta.modified()?.elapsed().unwrap_or(Duration::ZERO);
    if !still_writable || age < ORPHAN_AGE {
        return Ok(false);
    }
    let text = std::fs::read_to_string(path).unwrap_or_default();
    Ok(text.lines().any(|l| l.trim() == wanted_line))
}
