//! PNG plots of demonstrations and their median (plotters, DejaVu via fontconfig).
//!
//! Owns [`plot_demos`] and [`PlotReport`]. For each family it writes
//! `<family>_joints.png` (six panels, one per joint: every demo thin, the
//! median thick, on normalised time) and `<family>_tip.png` (spoon-tip path in
//! the bowl frame from above and from the side, with the bowl outline).
//! Invariants: all input (manifest, demos, library) is read and validated
//! before the first file is created; plots are drawn from the same aligned
//! data the fitter uses.

mod joints;
mod tip_path;

use crate::demo_reader::load_demo_set;
use crate::error::BcError;
use crate::fit::{aligned_demo, fit_demo_set, FitConfig};
use crate::library::TrajectoryLibrary;
use std::fs;
use std::path::{Path, PathBuf};

/// Files written by [`plot_demos`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlotReport {
    /// Every PNG written.
    pub files: Vec<PathBuf>,
}

pub(crate) fn plot_error(path: &Path) -> impl Fn(String) -> BcError + '_ {
    move |message| BcError::Plot {
        path: path.to_path_buf(),
        message,
    }
}

/// Plot the demos of `manifest` and the median from `library` (fitted in
/// memory with the default configuration when `None`) into `out_dir`.
pub fn plot_demos(
    manifest: &Path,
    library: Option<&Path>,
    out_dir: &Path,
) -> Result<PlotReport, BcError> {
    let set = load_demo_set(manifest)?;
    let library = match library {
        Some(path) => TrajectoryLibrary::load(path)?,
        None => fit_demo_set(&set, &FitConfig::default())?.0,
    };
    let trim = FitConfig::default().trim;
    fs::create_dir_all(out_dir).map_err(|source| BcError::Io {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let mut files = Vec::new();
    for (family, demos) in &set.families {
        let median = library.family(*family);
        let n = median.map_or(library.samples, |m| m.joints.len()).max(2);
        let aligned: Vec<Vec<[f64; 6]>> = demos.iter().map(|d| aligned_demo(d, n, trim)).collect();
        let joints_png = out_dir.join(format!("{family}_joints.png"));
        joints::plot_joints(
            &joints_png,
            *family,
            &aligned,
            median.map(|m| m.joints.as_slice()),
        )?;
        files.push(joints_png);
        let tip_png = out_dir.join(format!("{family}_tip.png"));
        let bowl_poses: Vec<_> = demos.iter().map(|d| d.entry.meta.bowl_pose).collect();
        tip_path::plot_tip_paths(
            &tip_png,
            *family,
            &aligned,
            &bowl_poses,
            &library.tool,
            median,
        )?;
        files.push(tip_png);
    }
    Ok(PlotReport { files })
}
