//! Six-panel joint plot: demos thin, median thick, on normalised time.

use super::plot_error;
use crate::error::BcError;
use crate::family::TrajectoryFamily;
use plotters::prelude::*;
use std::path::Path;

/// Draw `demos` (each resampled to the same length) and the optional median.
pub fn plot_joints(
    path: &Path,
    family: TrajectoryFamily,
    demos: &[Vec<[f64; 6]>],
    median: Option<&[[f64; 6]]>,
) -> Result<(), BcError> {
    let err = plot_error(path);
    let root = BitMapBackend::new(path, (1500, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let root = root
        .titled(
            &format!("{family}: demonstrations (thin) and Weiszfeld median (thick)"),
            ("sans-serif", 26),
        )
        .map_err(|e| err(e.to_string()))?;
    let panels = root.split_evenly((3, 2));
    for (j, panel) in panels.iter().enumerate() {
        let values = demos
            .iter()
            .flat_map(|d| d.iter().map(move |q| q[j]))
            .chain(median.into_iter().flat_map(|m| m.iter().map(move |q| q[j])));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let (lo, hi) = if lo.is_finite() && hi > lo {
            (lo, hi)
        } else {
            (-1.0, 1.0)
        };
        let pad = 0.05 * (hi - lo).max(1e-3);
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("q{j}"), ("sans-serif", 20))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..1.0, (lo - pad)..(hi + pad))
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("normalised time")
            .y_desc("rad")
            .draw()
            .map_err(|e| err(e.to_string()))?;
        for d in demos {
            let n = d.len().max(2) - 1;
            chart
                .draw_series(LineSeries::new(
                    d.iter()
                        .enumerate()
                        .map(|(i, q)| (i as f64 / n as f64, q[j])),
                    BLUE.mix(0.35).stroke_width(1),
                ))
                .map_err(|e| err(e.to_string()))?;
        }
        if let Some(m) = median {
            let n = m.len().max(2) - 1;
            chart
                .draw_series(LineSeries::new(
                    m.iter()
                        .enumerate()
                        .map(|(i, q)| (i as f64 / n as f64, q[j])),
                    RED.stroke_width(3),
                ))
                .map_err(|e| err(e.to_string()))?;
        }
    }
    root.present().map_err(|e| err(e.to_string()))
}
