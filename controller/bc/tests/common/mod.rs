//! Shared helpers for the integration tests: temporary directories and a
//! small in-memory library fitted from generated demos.
#![allow(dead_code)]

use lava_bc::generator::GeneratorConfig;
use lava_bc::{fit_generated, FitConfig, TrajectoryLibrary};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A directory removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::SeqCst);
        let dir = std::env::temp_dir().join(format!("lava-bc-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
    pub fn path(&self) -> &Path {
        &self.0
    }
    /// Every file name in the directory, sorted (hidden ones included).
    pub fn files(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A library fitted in memory on `per_family` generated demos per family.
pub fn small_library(per_family: usize, seed: u64) -> TrajectoryLibrary {
    fit_generated(
        seed,
        per_family,
        &GeneratorConfig::default(),
        &FitConfig::default(),
    )
    .unwrap()
}
