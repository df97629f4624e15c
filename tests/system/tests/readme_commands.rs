//! Every command line in the README's `sh` code blocks runs as documented, in a scratch
//! folder, against a real `lava-sim`, so the README cannot rot.
//!
//! The test reads `README.md`, joins continued lines, and runs each command in the order the
//! README gives them (the documented `lava-sim serve` first, since the other commands talk to
//! it). The only edits: the README's example address `127.0.0.2` becomes this test's own
//! loopback address, and `[optional]` parts are run with the option given. A command this
//! test does not know how to run fails the test, naming it: add it below when you document
//! a new one. `scripts/test` is not run (it runs this test).

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The README's example simulator address, replaced by [`host`]'s.
const README_HOST: &str = "127.0.0.2";

/// This run's own loopback address ending in `last` (the simulator the documented commands
/// talk to: 181; scripts/demo's own: 182), picked from the process id so that a simulator
/// left behind by an earlier, killed run cannot hold this run's ports.
fn host(last: u8) -> String {
    let id = std::process::id();
    format!("127.{}.{}.{last}", 100 + id % 150, (id / 150) % 250)
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The README's commands: lines of `sh` blocks, continuations joined, comments dropped.
fn documented() -> Vec<String> {
    let text = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let (mut out, mut in_sh, mut line) = (Vec::new(), false, String::new());
    for raw in text.lines() {
        if raw.starts_with("```") {
            in_sh = raw.trim() == "```sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        let code = raw.split(" #").next().unwrap_or("").trim();
        if code.starts_with('#') || code.is_empty() {
            continue;
        }
        line.push_str(code.trim_end_matches('\\').trim_end());
        if code.ends_with('\\') {
            line.push(' ');
        } else {
            out.push(std::mem::take(&mut line));
        }
    }
    out
}

/// A documented line as it runs here: `[x]` -> `x`, the example address -> ours.
fn words(line: &str) -> Vec<String> {
    line.replace(['[', ']'], "")
        .replace(README_HOST, &host(181))
        .split_whitespace()
        .map(str::to_owned)
        .collect()
}

/// A scratch folder that looks like the repository to the commands (its binaries, configs,
/// models and runtime library linked in), where their outputs land.
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lava-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let root = repo().canonicalize().unwrap();
    for name in ["target", "config", "vision", "vendor-runtime", "scripts"] {
        std::os::unix::fs::symlink(root.join(name), dir.join(name)).unwrap();
    }
    dir
}

fn command(dir: &Path, w: &[String]) -> Command {
    let mut c = Command::new(dir.join(&w[0]));
    c.args(&w[1..]).current_dir(dir);
    c
}

fn check(what: &str, out: Output) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "README command failed: {what}\n--- stdout ---\n{stdout}\n--- stderr ---\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

fn run_to_end(dir: &Path, line: &str) -> String {
    let out = command(dir, &words(line)).output().unwrap();
    check(line, out)
}

/// A child process killed when dropped (a failing assertion must not leave a simulator holding
/// the test's ports).
struct KillOnDrop(Child);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Runs until it prints `lava-sim ready`; killed when the guard drops. Its stderr goes to
/// `sim.stderr` in the scratch folder and is shown if it never gets ready.
fn serve(dir: &Path, line: &str) -> KillOnDrop {
    let log = dir.join("sim.stderr");
    let mut child = command(dir, &words(line))
        .stdout(Stdio::piped())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    let mut child = KillOnDrop(child);
    if !first.contains("lava-sim ready") {
        let status = child.0.wait();
        let stderr = std::fs::read_to_string(&log).unwrap_or_default();
        panic!("{line}: printed {first:?}, exited {status:?}, stderr:\n{stderr}");
    }
    child
}

/// Runs until Ctrl-C, as the README says: SIGINT after `after`.
fn until_ctrl_c(dir: &Path, line: &str, after: Duration) -> String {
    let child = command(dir, &words(line))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    // SAFETY: sends SIGINT to our own child process, whose pid we hold.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    check(line, child.wait_with_output().unwrap())
}

#[test]
fn every_readme_command_runs_as_documented() {
    let lines = documented();
    assert!(lines.len() >= 10, "README commands found: {lines:?}");
    let dir = scratch();
    let started = Instant::now();
    // The documented simulator first: the other commands talk to it.
    let serve_line = lines
        .iter()
        .find(|l| l.starts_with("target/release/lava-sim serve"))
        .expect("the README documents lava-sim serve");
    let sim = serve(&dir, serve_line);
    let mut ran = Vec::new();
    for line in &lines {
        let w = words(line);
        let key = format!("{} {}", w[0], w.get(1).map_or("", String::as_str));
        match key.trim() {
            "scripts/test" => continue, // it runs this test
            "scripts/demo" => {
                let out = command(&dir, &w)
                    .env("LAVA_DEMO_HOST", host(182))
                    .env("LAVA_DEMO_TIMEOUT", "300")
                    .output()
                    .unwrap();
                let stdout = check(line, out);
                assert!(stdout.contains("bite  1 at"), "{stdout}");
                assert!(stdout.contains("tally:"), "{stdout}");
                assert!(stdout.contains("operator panel"), "{stdout}");
                let report = std::fs::read_to_string(dir.join("out/demo/report.md")).unwrap();
                assert!(report.contains("spoon_path.png"), "{report}");
                assert!(dir.join("out/demo/bites.png").is_file());
            }
            "target/release/lava-sim serve" => {} // running since the start
            "target/release/lava-controller record-demo" => {
                until_ctrl_c(&dir, line, Duration::from_millis(1500));
                let manifest = std::fs::read_to_string(dir.join("demos/manifest.toml")).unwrap();
                assert!(manifest.contains("-0.49"), "{manifest}");
            }
            "target/release/lava-controller gen-demos"
            | "target/release/lava-controller fit-bc"
            | "target/release/lava-controller plot-demos"
            | "target/release/lava-controller servo-test"
            | "target/release/lava-sim dataset"
            | "target/release/lava-vision eval" => {
                run_to_end(&dir, line);
            }
            other => panic!(
                "README command {line:?} ({other}) is not covered by tests/system/tests/readme_commands.rs: add how to run it"
            ),
        }
        ran.push(line.clone());
    }
    drop(sim);
    for file in [
        "demos/library.json",
        "demos/plots",
        "out/eval/scoopnet",
        "demos/wall_000.csv",
    ] {
        assert!(dir.join(file).exists(), "{file} was not written");
    }
    println!(
        "{} README commands ran in {:.1} s: {ran:#?}",
        ran.len(),
        started.elapsed().as_secs_f64()
    );
    let _ = std::fs::remove_dir_all(&dir);
}
