//! Spoon-tip paths in the bowl frame, from above (x–y) and from the side (x–z).

use super::plot_error;
use crate::bowl::{BowlGeometry, BowlPose};
use crate::error::BcError;
use crate::family::TrajectoryFamily;
use crate::library::FamilyTrajectory;
use crate::spoon::SpoonTool;
use lava_kinematics::Ur5e;
use plotters::prelude::*;
use std::path::Path;

type Xyz = [f64; 3];

fn tip_path(joints: &[[f64; 6]], bowl: &BowlPose, arm: &Ur5e) -> Vec<Xyz> {
    let inv = bowl.to_isometry().inverse();
    joints
        .iter()
        .map(|q| {
            let p = (inv * arm.tool_pose(q)).translation.vector;
            [p.x * 1000.0, p.y * 1000.0, p.z * 1000.0]
        })
        .collect()
}

/// Draw demo tip paths (thin) and the median's (thick) with the bowl outline.
pub fn plot_tip_paths(
    path: &Path,
    family: TrajectoryFamily,
    demos: &[Vec<[f64; 6]>],
    bowl_poses: &[BowlPose],
    tool: &SpoonTool,
    median: Option<&FamilyTrajectory>,
) -> Result<(), BcError> {
    let err = plot_error(path);
    let arm = Ur5e::with_tool(tool.to_isometry());
    let demo_paths: Vec<Vec<Xyz>> = demos
        .iter()
        .zip(bowl_poses)
        .map(|(d, b)| tip_path(d, b, &arm))
        .collect();
    let median_path: Option<Vec<Xyz>> = median.map(|m| {
        m.tip_in_bowl
            .iter()
            .map(|p| p.position.map(|v| v * 1000.0))
            .collect()
    });
    let bowl = BowlGeometry::default();
    let (rim, floor, height) = (
        bowl.rim_radius * 1000.0,
        bowl.floor_radius * 1000.0,
        bowl.height * 1000.0,
    );

    let root = BitMapBackend::new(path, (1500, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let root = root
        .titled(
            &format!("{family}: spoon-tip path in the bowl frame (mm)"),
            ("sans-serif", 26),
        )
        .map_err(|e| err(e.to_string()))?;
    let (left, right) = root.split_horizontally(700);
    let extent = rim * 1.4;
    let views: [(&DrawingArea<_, _>, &str, usize, std::ops::Range<f64>); 2] = [
        (&left, "from above (x, y)", 1, -extent..extent),
        (&right, "from the side (x, z)", 2, -20.0..200.0),
    ];
    for (area, caption, axis, y_range) in views {
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(-extent..extent, y_range)
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("x (mm)")
            .y_desc(if axis == 1 { "y (mm)" } else { "z (mm)" })
            .draw()
            .map_err(|e| err(e.to_string()))?;
        let outline: Vec<(f64, f64)> = if axis == 1 {
            (0..=72)
                .flat_map(|i| {
                    let a = i as f64 * std::f64::consts::TAU / 72.0;
                    [(rim * a.cos(), rim * a.sin())]
                })
                .collect()
        } else {
            vec![(-rim, height), (-floor, 0.0), (floor, 0.0), (rim, height)]
        };
        chart
            .draw_series(LineSeries::new(outline, BLACK.stroke_width(2)))
            .map_err(|e| err(e.to_string()))?;
        if axis == 1 {
            let floor_circle: Vec<(f64, f64)> = (0..=72)
                .map(|i| {
                    let a = i as f64 * std::f64::consts::TAU / 72.0;
                    (floor * a.cos(), floor * a.sin())
                })
                .collect();
            chart
                .draw_series(LineSeries::new(
                    floor_circle,
                    BLACK.mix(0.4).stroke_width(1),
                ))
                .map_err(|e| err(e.to_string()))?;
        }
        for d in &demo_paths {
            chart
                .draw_series(LineSeries::new(
                    d.iter().map(|p| (p[0], p[axis])),
                    BLUE.mix(0.35).stroke_width(1),
                ))
                .map_err(|e| err(e.to_string()))?;
        }
        if let Some(m) = &median_path {
            chart
                .draw_series(LineSeries::new(
                    m.iter().map(|p| (p[0], p[axis])),
                    RED.stroke_width(3),
                ))
                .map_err(|e| err(e.to_string()))?;
        }
    }
    root.present().map_err(|e| err(e.to_string()))
}
