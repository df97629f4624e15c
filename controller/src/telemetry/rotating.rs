//! [`RotatingCsv`]: the telemetry file, kept to a bounded size on disk.
//!
//! Rows go to `FILE` until it holds `max_bytes`; then `FILE` becomes `FILE.1` (replacing the
//! previous `FILE.1`) and a new `FILE` starts with the header. At most two files, so a meal, a
//! night or a week of ticks takes at most about `2 * max_bytes`. A write that fails (the disk
//! full) is reported once by the caller and the file is dropped: the control loop never waits
//! on the disk (rows are written on the drain thread, off the real-time thread).

use crate::telemetry::csv_row;
use lava_msg::TickTelemetry;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A CSV telemetry file that rotates at a size.
#[derive(Debug)]
pub struct RotatingCsv {
    path: PathBuf,
    max_bytes: u64,
    out: BufWriter<Counting>,
    rotations: u64,
}

/// A file that counts the bytes written to it.
#[derive(Debug)]
struct Counting {
    file: File,
    bytes: u64,
}

impl Write for Counting {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.bytes = self.bytes.saturating_add(n as u64);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

fn create(path: &Path) -> std::io::Result<BufWriter<Counting>> {
    let file = File::create(path)?;
    let mut out = BufWriter::new(Counting { file, bytes: 0 });
    writeln!(out, "{}", csv_row::HEADER)?;
    Ok(out)
}

impl RotatingCsv {
    /// Creates `path` (truncating it) with the header; rotates at `max_bytes` (at least 4 KiB).
    pub fn create(path: &Path, max_bytes: u64) -> std::io::Result<RotatingCsv> {
        Ok(RotatingCsv {
            path: path.to_owned(),
            max_bytes: max_bytes.max(4096),
            out: create(path)?,
            rotations: 0,
        })
    }

    /// Appends one row, rotating first when the file is full.
    pub fn write_row(&mut self, t: &TickTelemetry) -> std::io::Result<()> {
        let written = self.out.get_ref().bytes + self.out.buffer().len() as u64;
        if written >= self.max_bytes {
            self.rotate()?;
        }
        csv_row::write_row(&mut self.out, t)
    }

    fn rotate(&mut self) -> std::io::Result<()> {
        self.out.flush()?;
        let mut old = self.path.clone().into_os_string();
        old.push(".1");
        std::fs::rename(&self.path, &old)?;
        self.out = create(&self.path)?;
        self.rotations += 1;
        Ok(())
    }

    /// How many times the file rotated.
    pub fn rotations(&self) -> u64 {
        self.rotations
    }

    /// Flushes what is buffered.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn the_file_rotates_and_two_files_stay_bounded() {
        let dir = std::env::temp_dir().join(format!("lava-rot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        let mut f = RotatingCsv::create(&path, 8192).unwrap();
        let t = TickTelemetry::default();
        for i in 0..5000u64 {
            let mut row = t;
            row.header.sequence = i;
            f.write_row(&row).unwrap();
        }
        f.flush().unwrap();
        assert!(f.rotations() >= 3, "{}", f.rotations());
        let now = std::fs::metadata(&path).unwrap().len();
        let old = std::fs::metadata(dir.join("t.csv.1")).unwrap().len();
        assert!(now <= 8192 + 512 && old <= 8192 + 512, "{now} {old}");
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with(csv_row::HEADER),
            "no header after rotation"
        );
        let last = text.lines().last().unwrap();
        assert!(last.starts_with("4999,"), "{last}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
