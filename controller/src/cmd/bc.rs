//! `gen-demos`, `fit-bc` and `plot-demos`: behaviour cloning from files to files.

use anyhow::Context;
use lava_bc::{fit_library, generate_demos, plot_demos, FitConfig};
use std::path::Path;

/// Writes `per_family` synthetic demonstrations per family with `seed` into `out`.
pub fn gen_demos(out: &Path, seed: u64, per_family: usize) -> anyhow::Result<()> {
    let r = generate_demos(out, seed, per_family)
        .with_context(|| format!("generating demonstrations into {}", out.display()))?;
    println!(
        "wrote {} demonstrations per family ({} samples, {} outliers) and {}",
        r.per_family,
        r.samples,
        r.outliers.len(),
        r.manifest.display()
    );
    Ok(())
}

/// Fits the library of median trajectories from a manifest.
pub fn fit_bc(manifest: &Path, out: &Path) -> anyhow::Result<()> {
    let r = fit_library(manifest, out, &FitConfig::default())
        .with_context(|| format!("fitting {}", manifest.display()))?;
    for f in &r.families {
        println!(
            "{}: {} demonstrations, Weiszfeld {} iterations (final step {:.2e}, converged {}), median duration {:.2} s",
            f.family.name(),
            f.demos,
            f.stats.iterations,
            f.stats.final_step,
            f.stats.converged,
            f.duration_s
        );
    }
    println!("wrote {}", r.library.display());
    Ok(())
}

/// Plots demonstrations and medians.
pub fn plot(manifest: &Path, library: Option<&Path>, out: &Path) -> anyhow::Result<()> {
    let r = plot_demos(manifest, library, out)
        .with_context(|| format!("plotting {}", manifest.display()))?;
    for f in &r.files {
        println!("wrote {}", f.display());
    }
    Ok(())
}
