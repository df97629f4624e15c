//! The behaviour-cloning commands of `lava-controller` as a user runs them: record a
//! demonstration from a real `lava-sim` until Ctrl-C, generate, fit and refuse bad files.

use lava_system_tests::{binary, SimProcess};
use std::net::Ipv4Addr;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Duration;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lava-bc-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn record_demo_records_the_rtde_stream_until_ctrl_c() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 110), &[]);
    let dir = scratch("record");
    let manifest = dir.join("manifest.toml");
    let child = Command::new(binary("lava-controller"))
        .args([
            "record-demo",
            "--host",
            &sim.host.to_string(),
            "--family",
            "direct-scoop",
            "--food",
            "yogurt",
        ])
        .args([
            "--depth",
            "0.04",
            "--file",
            "demo_000.csv",
            "--manifest",
            manifest.to_str().unwrap(),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    // SAFETY: sending SIGINT to our own child process, whose pid we hold.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("demo_000.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "t,q0,q1,q2,q3,q4,q5");
    // About 1.5 s at 500 Hz (less while connecting).
    assert!(rows.len() > 300, "only {} rows", rows.len());
    let last: Vec<f64> = rows
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        (last[2] - (-std::f64::consts::FRAC_PI_2)).abs() < 1e-6,
        "q1 should be the sim's home pose: {last:?}"
    );
    let manifest_text = std::fs::read_to_string(&manifest).unwrap();
    assert!(
        manifest_text.contains("demo_000.csv") && manifest_text.contains("yogurt"),
        "{manifest_text}"
    );
}

#[test]
fn fit_bc_refuses_a_bad_demonstration_naming_file_and_line_and_writes_nothing() {
    let dir = scratch("fit");
    let status = Command::new(binary("lava-controller"))
        .args([
            "gen-demos",
            "--out",
            dir.to_str().unwrap(),
            "--seed",
            "3",
            "--per-family",
            "3",
        ])
        .status()
        .unwrap();
    assert!(status.success());
    let library = dir.join("library.json");
    let fit = |lib: &PathBuf| {
        Command::new(binary("lava-controller"))
            .args([
                "fit-bc",
                "--manifest",
                dir.join("manifest.toml").to_str().unwrap(),
                "--out",
                lib.to_str().unwrap(),
            ])
            .output()
            .unwrap()
    };
    let ok = fit(&library);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(library.exists());

    // Corrupt one sample of one demonstration: line 10 of its CSV gets a NaN.
    let victim = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "csv"))
        .unwrap();
    let text = std::fs::read_to_string(&victim).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[9] = "0.018,NaN,0,0,0,0,0".to_owned();
    std::fs::write(&victim, lines.join("\n") + "\n").unwrap();
    let second = dir.join("library2.json");
    let bad = fit(&second);
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success());
    let name = victim.file_name().unwrap().to_str().unwrap();
    assert!(
        stderr.contains(name) && stderr.contains("10"),
        "the error must name {name} and line 10: {stderr}"
    );
    assert!(!second.exists(), "nothing may be written on a bad input");
}
