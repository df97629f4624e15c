//! `lava-controller report FILE`: reads a telemetry CSV, prints percentiles of the wake-up
//! latency (actual - scheduled wake), the period error (actual period - nominal period) and
//! the compute time, and draws their histograms into one PNG beside the file.

use super::csv_row::{parse_timing, Timing};
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a report failed.
#[derive(Debug, Error)]
pub enum ReportBuildError {
    /// The file could not be read.
    #[error("reading {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// Fewer than two data rows.
    #[error("{0}: fewer than two telemetry rows")]
    TooShort(PathBuf),
    /// The PNG could not be drawn.
    #[error("drawing {path}: {message}")]
    Draw {
        /// The PNG.
        path: PathBuf,
        /// plotters' error.
        message: String,
    },
}

/// Percentiles of one series, µs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Percentiles {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// 99.9th percentile.
    pub p999: f64,
    /// Largest.
    pub max: f64,
}

/// A telemetry file's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingReport {
    /// Rows read.
    pub ticks: usize,
    /// Wake-up latency, µs.
    pub wake_latency: Percentiles,
    /// |period error|, µs.
    pub period_error: Percentiles,
    /// Compute time, µs.
    pub compute: Percentiles,
    /// The PNG written.
    pub png: PathBuf,
}

/// Percentiles of `v` (sorted in place).
pub fn percentiles(v: &mut [f64]) -> Percentiles {
    v.sort_by(f64::total_cmp);
    let at = |p: f64| {
        let i = ((v.len() as f64 - 1.0) * p).round() as usize;
        v.get(i.min(v.len().saturating_sub(1)))
            .copied()
            .unwrap_or(0.0)
    };
    Percentiles {
        p50: at(0.5),
        p99: at(0.99),
        p999: at(0.999),
        max: v.last().copied().unwrap_or(0.0),
    }
}

/// The series of a file: (wake latency, signed period error, compute), µs.
pub fn series(rows: &[Timing]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let wake = rows
        .iter()
        .map(|r| r.woke_ns.saturating_sub(r.scheduled_ns) as f64 / 1e3)
        .collect();
    let period = rows
        .windows(2)
        .filter_map(|w| match w {
            [a, b] => {
                let actual = b.woke_ns as f64 - a.woke_ns as f64;
                let nominal = b.scheduled_ns as f64 - a.scheduled_ns as f64;
                Some((actual - nominal) / 1e3)
            }
            _ => None,
        })
        .collect();
    let compute = rows.iter().map(|r| r.compute_ns as f64 / 1e3).collect();
    (wake, period, compute)
}

/// Reads `file`, writes `<file>.png`, returns the figures.
pub fn report(file: &Path) -> Result<TimingReport, ReportBuildError> {
    let text = std::fs::read_to_string(file).map_err(|source| ReportBuildError::Read {
        path: file.to_path_buf(),
        source,
    })?;
    let rows: Vec<Timing> = text.lines().filter_map(parse_timing).collect();
    if rows.len() < 2 {
        return Err(ReportBuildError::TooShort(file.to_path_buf()));
    }
    let (mut wake, period, mut compute) = series(&rows);
    let png = file.with_extension("png");
    draw_histograms(
        &png,
        &[
            ("period error (µs)", &period, BLUE, "µs", "ticks"),
            ("compute time (µs)", &compute, RED, "µs", "ticks"),
        ],
    )?;
    let mut abs_period: Vec<f64> = period.iter().map(|x| x.abs()).collect();
    Ok(TimingReport {
        ticks: rows.len(),
        wake_latency: percentiles(&mut wake),
        period_error: percentiles(&mut abs_period),
        compute: percentiles(&mut compute),
        png,
    })
}

/// One histogram panel: title, data, colour, x unit, y unit.
pub type Panel<'a> = (&'a str, &'a [f64], RGBColor, &'a str, &'a str);

/// Draws one histogram per panel side by side into `png`.
pub fn draw_histograms(png: &Path, specs: &[Panel<'_>]) -> Result<(), ReportBuildError> {
    let err = |e: String| ReportBuildError::Draw {
        path: png.to_path_buf(),
        message: e,
    };
    let width = 600 * specs.len().max(1) as u32;
    let root = BitMapBackend::new(png, (width, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let panels = root.split_evenly((1, specs.len().max(1)));
    for (panel, &(title, data, colour, x_unit, y_unit)) in panels.iter().zip(specs) {
        let mut sorted = data.to_vec();
        sorted.sort_by(f64::total_cmp);
        // Range: 0.1 % to 99.9 % so that one huge outlier does not flatten the picture.
        let lo = sorted.get(sorted.len() / 1000).copied().unwrap_or(0.0);
        let hi_index = (sorted.len() * 999 / 1000).min(sorted.len().saturating_sub(1));
        let hi = sorted.get(hi_index).copied().unwrap_or(1.0).max(lo + 1.0);
        const BINS: usize = 60;
        let width = (hi - lo) / BINS as f64;
        let mut counts = [0u64; BINS];
        for v in data {
            let bin = ((v - lo) / width).floor();
            if bin >= 0.0 && (bin as usize) < BINS {
                if let Some(c) = counts.get_mut(bin as usize) {
                    *c += 1;
                }
            }
        }
        let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
        let mut chart = ChartBuilder::on(panel)
            .caption(title, ("sans-serif", 22))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(lo..hi, 0.0..top * 1.05)
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(x_unit)
            .y_desc(y_unit)
            .draw()
            .map_err(|e| err(e.to_string()))?;
        chart
            .draw_series(counts.iter().enumerate().map(|(i, c)| {
                let x0 = lo + i as f64 * width;
                Rectangle::new([(x0, 0.0), (x0 + width, *c as f64)], colour.filled())
            }))
            .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))
}
