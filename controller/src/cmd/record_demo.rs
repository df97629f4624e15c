//! `lava-controller record-demo`: records a kinesthetic demonstration from the robot's RTDE
//! stream (the arm in freedrive, moved by hand) until Ctrl-C, into a CSV and a manifest entry.
//! It uploads no program and sends no command: it only reads `actual_q` at the output rate.

use anyhow::Context;
use lava_bc::{BowlPose, DemoMetadata, DemoWriter, TrajectoryFamily};
use lava_config::ControllerConfig;
use lava_controller::link::RtdeClient;
use std::net::SocketAddr;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// What to record.
#[derive(Debug, Clone)]
pub struct RecordArgs<'a> {
    /// The manifest to add the demonstration to (created if missing).
    pub manifest: &'a Path,
    /// The CSV's file name, relative to the manifest's folder.
    pub file: &'a Path,
    /// Trajectory family.
    pub family: TrajectoryFamily,
    /// Food.
    pub food: String,
    /// Food depth, m.
    pub depth: f64,
    /// Bowl pose in the base frame.
    pub bowl: BowlPose,
    /// Stop after this long even without Ctrl-C.
    pub max_seconds: f64,
}

/// Records until Ctrl-C (or `max_seconds`).
pub fn run(cfg: &ControllerConfig, args: RecordArgs<'_>) -> anyhow::Result<()> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
        .context("installing the Ctrl-C handler")?;
    let addr = SocketAddr::from((cfg.robot.host, cfg.robot.rtde_port));
    let mut rtde = RtdeClient::connect(addr, cfg.robot.timeout, 1.0 / cfg.servo.period_s)
        .with_context(|| format!("connecting to {addr}"))?;
    let meta = DemoMetadata {
        family: args.family,
        food: args.food,
        food_depth_m: args.depth,
        bowl_pose: args.bowl,
    };
    let mut writer = DemoWriter::create(args.manifest, args.file, meta)
        .with_context(|| format!("creating {}", args.file.display()))?;
    eprintln!(
        "recording {} from {addr}: move the arm in freedrive, Ctrl-C to finish",
        args.file.display()
    );
    let started = Instant::now();
    let mut t0 = None;
    let mut last_stamp = f64::NEG_INFINITY;
    while !stop.load(Ordering::SeqCst) && started.elapsed().as_secs_f64() < args.max_seconds {
        rtde.poll().context("reading the robot state")?;
        rtde.check_fresh(Instant::now(), Duration::from_secs(1))?;
        let s = *rtde.state();
        if rtde.has_state() && s.timestamp > last_stamp {
            last_stamp = s.timestamp;
            let t = s.timestamp - *t0.get_or_insert(s.timestamp);
            writer.push(t, &s.actual_q).context("writing a sample")?;
        }
        std::thread::sleep(Duration::from_micros(500));
    }
    let samples = writer.samples();
    let entry = writer.finish().context("finishing the demonstration")?;
    println!(
        "recorded {samples} samples into {} ({})",
        entry.file.display(),
        args.manifest.display()
    );
    Ok(())
}

/// Parses `--bowl x,y,z,yaw` (metres, radians; negative values allowed): four finite numbers
/// separated by commas. The error names what is wrong.
pub fn parse_bowl(text: &str) -> Result<BowlPose, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [x, y, z, yaw] = parts.as_slice() else {
        return Err(format!(
            "needs 4 numbers x,y,z,yaw (m, m, m, rad), got {} in {text:?}",
            parts.len()
        ));
    };
    let number = |name: &str, s: &str| -> Result<f64, String> {
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("{name} is not a finite number: {s:?}")),
        }
    };
    Ok(BowlPose {
        x: number("x", x)?,
        y: number("y", y)?,
        z: number("z", z)?,
        yaw: number("yaw", yaw)?,
    })
}

#[cfg(test)]
mod tests {
    use super::parse_bowl;

    #[test]
    fn negative_values_in_the_comma_form_parse() {
        let b = parse_bowl("-0.49,-0.13,0.05,0").unwrap();
        assert_eq!((b.x, b.y, b.z, b.yaw), (-0.49, -0.13, 0.05, 0.0));
    }

    #[test]
    fn bad_bowl_poses_are_refused_naming_what_is_wrong() {
        assert!(parse_bowl("1,2,3").unwrap_err().contains("got 3"));
        assert!(parse_bowl("1,2,3,nan").unwrap_err().contains("yaw"));
        assert!(parse_bowl("1,a,3,4").unwrap_err().contains("y is not"));
    }
}
