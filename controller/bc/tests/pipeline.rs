//! End to end: generate → write → read → fit → save/load → plot → plan.

mod common;

use common::TempDir;
use lava_bc::{
    fit_library, generate_demos, plot_demos, FitConfig, Planner, PlannerConfig, Primitive,
    TrajectoryLibrary,
};

#[test]
fn generate_fit_plot_and_plan() {
    let dir = TempDir::new("pipeline");
    let keep = std::env::var_os("LAVA_KEEP_PLOTS").map(std::path::PathBuf::from);
    let report = generate_demos(dir.path(), 42, 5).unwrap();
    assert_eq!(report.per_family, 5);
    let lib_path = dir.path().join("library.json");
    let fit = fit_library(&report.manifest, &lib_path, &FitConfig::default()).unwrap();
    for f in &fit.families {
        eprintln!(
            "{}: {} demos, {} iterations, final step {:.3e}, converged {}, rms {:?}",
            f.family,
            f.demos,
            f.stats.iterations,
            f.stats.final_step,
            f.stats.converged,
            f.rms_distance_per_demo
        );
        assert!(f.stats.converged);
    }
    let lib = TrajectoryLibrary::load(&lib_path).unwrap();
    let plots = plot_demos(&report.manifest, Some(&lib_path), &dir.path().join("plots")).unwrap();
    assert_eq!(plots.files.len(), 4);
    if let Some(keep) = &keep {
        std::fs::create_dir_all(keep).unwrap();
        for f in &plots.files {
            std::fs::copy(f, keep.join(f.file_name().unwrap())).unwrap();
        }
    }
    for f in &plots.files {
        assert!(std::fs::metadata(f).unwrap().len() > 10_000, "{f:?}");
    }
    let planner = Planner::new(lib, PlannerConfig::default()).unwrap();
    let home = lava_bc::generator::HOME_JOINTS;
    for p in [
        Primitive::WallGuidedScoop {
            delta: 0.03,
            gamma: 2.5,
        },
        Primitive::DirectScoop { depth: 0.04 },
        Primitive::Align {
            delta: 0.02,
            gamma: -1.0,
            push_distance: 0.02,
        },
    ] {
        let mut buf = planner.new_buffer();
        let s = planner.plan_into(&p, &home, &mut buf).unwrap();
        eprintln!("{p:?}: {s:?}");
    }
}
