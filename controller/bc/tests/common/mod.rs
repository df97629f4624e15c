//! Shared helpers for the integration tests: temporary directories and a
//! small in-memory library fitted from generated demos.
#![allow(dead_code)]

use lava_bc::fit::fit_family;
use lava_bc::generator::{generate_family, GeneratedDemo, GeneratorConfig};
use lava_bc::{
    Demonstration, FitConfig, ManifestEntry, TrajectoryFamily, TrajectoryLibrary, LIBRARY_VERSION,
};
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

pub fn to_demonstration(g: GeneratedDemo) -> Demonstration {
    Demonstration {
        path: g.file.clone(),
        entry: ManifestEntry {
            file: g.file,
            meta: g.meta,
        },
        times: g.times,
        joints: g.joints,
    }
}

/// A library fitted in memory on `per_family` generated demos per family.
pub fn small_library(per_family: usize, seed: u64) -> TrajectoryLibrary {
    let cfg = FitConfig::default();
    let mut lib = TrajectoryLibrary {
        version: LIBRARY_VERSION,
        samples: cfg.samples,
        tool: cfg.tool,
        families: Vec::new(),
    };
    for family in TrajectoryFamily::ALL {
        let demos: Vec<Demonstration> =
            generate_family(family, seed, per_family, &GeneratorConfig::default())
                .unwrap()
                .into_iter()
                .map(to_demonstration)
                .collect();
        lib.families
            .push(fit_family(family, &demos, &cfg).unwrap().0);
    }
    lib
}
