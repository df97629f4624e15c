//! The paper's four bar charts (success rate, time to clear, spillage, breakage), one bar per
//! policy in each food family, with one standard deviation as a whisker; one PNG of four
//! panels (`results.png`) and one PNG per metric.
//!
//! Owns [`draw_all`]. Invariant: the families are in the grid's order and the policies in the
//! paper's (LAVA, LAVA-low, FTS), the same colours in every panel.

use crate::bowl::BowlRow;
use crate::results::{summarise, Stat, Summary};
use lava_vision::policy::PolicyKind;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

const COLOURS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
];

/// A metric of the charts.
struct Metric {
    file: &'static str,
    title: &'static str,
    axis: &'static str,
    /// `None`: no bar (a policy that cleared none of a family's bowls has no time to clear).
    get: fn(&Summary) -> Option<Stat>,
}

const METRICS: [Metric; 4] = [
    Metric {
        file: "success.png",
        title: "Success rate (higher is better)",
        axis: "success",
        get: |s| Some(s.success),
    },
    Metric {
        file: "time.png",
        title: "Time to clear, over the cleared bowls (lower is better)",
        axis: "s",
        get: |s| s.time_s,
    },
    Metric {
        file: "spillage.png",
        title: "Spillage (lower is better)",
        axis: "fraction of the food",
        get: |s| Some(s.spillage),
    },
    Metric {
        file: "breakage.png",
        title: "Breakage (lower is better)",
        axis: "broken chunks / chunks",
        get: |s| Some(s.breakage),
    },
];

fn draw_metric<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &Metric,
    summary: &[Summary],
    families: &[String],
) -> Result<(), String> {
    let top = summary
        .iter()
        .filter_map(|s| (m.get)(s).map(|v| v.mean + v.sd))
        .fold(0.0f64, f64::max)
        .max(if m.axis == "success" { 1.0 } else { 1e-3 })
        * 1.4;
    let n = families.len().max(1);
    let mut chart = ChartBuilder::on(area)
        .caption(m.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        // Family i is centred on x = i, so the axis' whole-number ticks name every family
        // (on 0..n plotters ticked every other one and left water, jelly and fruit unnamed).
        .build_cartesian_2d(-0.5..n as f64 - 0.5, 0.0..top)
        .map_err(|e| e.to_string())?;
    let fams = families.to_vec();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n + 1)
        .x_label_formatter(&move |x| family_at(&fams, *x))
        .y_desc(m.axis)
        .draw()
        .map_err(|e| e.to_string())?;
    for (pi, policy) in PolicyKind::ALL.iter().enumerate() {
        let colour = COLOURS[pi % COLOURS.len()];
        let bars: Vec<(f64, Stat)> = families
            .iter()
            .enumerate()
            .filter_map(|(fi, f)| {
                summary
                    .iter()
                    .find(|s| &s.group == f && s.policy == policy.name())
                    .and_then(|s| (m.get)(s))
                    .map(|v| (fi as f64 - 0.35 + 0.25 * pi as f64, v))
            })
            .collect();
        chart
            .draw_series(
                bars.iter()
                    .map(|(x, v)| Rectangle::new([(*x, 0.0), (x + 0.22, v.mean)], colour.filled())),
            )
            .map_err(|e| e.to_string())?
            .label(policy.name())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour.filled()));
        chart
            .draw_series(bars.iter().map(|(x, v)| {
                PathElement::new(
                    vec![
                        (x + 0.11, (v.mean - v.sd).max(0.0)),
                        (x + 0.11, v.mean + v.sd),
                    ],
                    BLACK,
                )
            }))
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

/// The family name of the tick at `x`: family `i` is centred on `x = i`; other ticks unnamed.
fn family_at(families: &[String], x: f64) -> String {
    let i = x.round();
    if (x - i).abs() > 1e-6 || i < 0.0 {
        return String::new();
    }
    families.get(i as usize).cloned().unwrap_or_default()
}

/// Draws the charts of `rows` into `dir`; the files written.
pub fn draw_all(dir: &Path, rows: &[BowlRow]) -> Result<Vec<PathBuf>, String> {
    let summary = summarise(rows, |r| r.family.clone());
    let mut families: Vec<String> = Vec::new();
    for s in &summary {
        if !families.contains(&s.group) {
            families.push(s.group.clone());
        }
    }
    let mut files = Vec::new();
    for m in &METRICS {
        let path = dir.join(m.file);
        {
            let root = BitMapBackend::new(&path, (900, 420)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            draw_metric(&root, m, &summary, &families)?;
            root.present().map_err(|e| e.to_string())?;
        }
        files.push(path);
    }
    let path = dir.join("results.png");
    {
        let root = BitMapBackend::new(&path, (1600, 840)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        for (panel, m) in root.split_evenly((2, 2)).iter().zip(&METRICS) {
            draw_metric(panel, m, &summary, &families)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    files.push(path);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_family_is_named_at_its_own_tick() {
        let fams: Vec<String> = [
            "cereal",
            "water",
            "yogurt",
            "jelly",
            "tofu",
            "fruit",
            "soup_tofu",
        ]
        .iter()
        .map(|f| (*f).to_owned())
        .collect();
        let named: Vec<String> = (0..fams.len())
            .map(|i| family_at(&fams, i as f64))
            .collect();
        assert_eq!(named, fams);
        assert_eq!(family_at(&fams, 0.5), "");
        assert_eq!(family_at(&fams, -1.0), "");
        assert_eq!(family_at(&fams, 7.0), "");
    }
}
