//! Nothing half-written, nothing unbounded, tried on the binary: a failed or
//! interrupted export (an error, SIGINT, SIGTERM, a full disk, a failed rename) leaves no file
//! and no temporary file; output paths and costs are checked before any work (exit 2, the flag
//! named, within a second); messages name files once and use no Rust type names.
//!
//! The full disk and the failed rename are injected (`BALLPASS_FAULT_INJECT`, see
//! `src/export/atomic.rs`): a test cannot fill a real disk safely.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ballpass"));
    c.env("RUST_BACKTRACE", "1");
    c
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ballpass-io-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

fn entries(d: &Path) -> Vec<String> {
    std::fs::read_dir(d)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Output problems are usage errors found before any work: a folder given as `--out`, a missing
/// folder, a non-empty `--out-dir`. Each exits 2 within a second naming the flag, and leaves
/// nothing (the old code ran the whole job and left `.DIR.tmp-PID`).
#[test]
fn output_paths_are_refused_before_any_work() {
    let d = scratch("paths");
    let folder = d.join("adir");
    std::fs::create_dir(&folder).expect("folder");
    let full = d.join("full");
    std::fs::create_dir(&full).expect("folder");
    std::fs::write(full.join("frame_0000.png"), b"x").expect("file");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "simulate".into(),
                "--duration".into(),
                "1".into(),
                "--out".into(),
                folder.display().to_string(),
            ],
            "--out",
        ),
        (
            vec![
                "sweep".into(),
                "--out".into(),
                d.join("missing/w.csv").display().to_string(),
            ],
            "--out",
        ),
        (
            vec![
                "spectrum".into(),
                "--rpm".into(),
                "3050".into(),
                "--record".into(),
                "5".into(),
                "--out".into(),
                folder.display().to_string(),
            ],
            "--out",
        ),
        (
            vec![
                "runup".into(),
                "--out".into(),
                d.join("nope/r.csv").display().to_string(),
            ],
            "--out",
        ),
        (
            vec![
                "render".into(),
                "--out".into(),
                folder.display().to_string(),
            ],
            "--out",
        ),
        (
            vec![
                "render".into(),
                "--frames".into(),
                "3".into(),
                "--out-dir".into(),
                full.display().to_string(),
            ],
            "--out-dir",
        ),
    ];
    for (args, flag) in cases {
        let t0 = Instant::now();
        let out = bin().args(&args).output().expect("run");
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert!(
            t0.elapsed() < Duration::from_secs(2),
            "{args:?} took {:?}",
            t0.elapsed()
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    assert_eq!(entries(&d).len(), 2, "left: {:?}", entries(&d));
    assert!(entries(&folder).is_empty());
    assert_eq!(entries(&full), vec!["frame_0000.png".to_string()]);
}

/// A disk that fills up mid-write (and at the final flush) leaves no file, and the error names
/// the file once.
#[test]
fn a_full_disk_leaves_nothing() {
    let d = scratch("full");
    for limit in ["1000", "200000"] {
        let path = d.join("run.csv");
        let out = bin()
            .env("BALLPASS_FAULT_INJECT", format!("disk-full-after:{limit}"))
            .args(["simulate", "--duration", "0.05", "--out"])
            .arg(&path)
            .output()
            .expect("run");
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            err.contains("run.csv") && err.contains("No space left"),
            "{err}"
        );
        assert_eq!(err.matches("No space left").count(), 1, "{err}");
        assert!(entries(&d).is_empty(), "left: {:?}", entries(&d));
    }
}

/// A rename that fails at the very end leaves neither the target nor the temporary file.
#[test]
fn a_failed_rename_leaves_nothing() {
    let d = scratch("rename");
    let out = bin()
        .env("BALLPASS_FAULT_INJECT", "rename")
        .args(["spectrum", "--rpm", "3050", "--record", "0.2", "--out"])
        .arg(d.join("s.csv"))
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(entries(&d).is_empty(), "left: {:?}", entries(&d));
}

/// SIGTERM and SIGINT during a long `simulate` remove the unfinished file (it used to leave
/// 216 MB after 5 s) and exit with 128 + the signal.
#[cfg(unix)]
#[test]
fn signals_leave_nothing() {
    for (sig, code) in [(libc_sigterm(), 143), (libc_sigint(), 130)] {
        let d = scratch(&format!("sig{sig}"));
        let child = bin()
            .args(["simulate", "--duration", "600", "--every", "1000", "--out"])
            .arg(d.join("long.csv"))
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("spawn");
        // Wait until the temporary file exists (the run is under way).
        let t0 = Instant::now();
        while entries(&d).is_empty() && t0.elapsed() < Duration::from_secs(10) {
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(300));
        assert!(!entries(&d).is_empty(), "the run never started writing");
        let st = Command::new("kill")
            .args([format!("-{sig}"), child.id().to_string()])
            .status()
            .expect("kill");
        assert!(st.success());
        let out = child.wait_with_output().expect("wait");
        assert_eq!(out.status.code(), Some(code), "{}", stderr(&out));
        assert!(
            stderr(&out).contains("nothing half-written"),
            "{}",
            stderr(&out)
        );
        assert!(entries(&d).is_empty(), "left: {:?}", entries(&d));
    }
}

#[cfg(unix)]
fn libc_sigterm() -> i32 {
    15
}
#[cfg(unix)]
fn libc_sigint() -> i32 {
    2
}

/// A frame sequence that runs out of disk leaves no frames and no temporary folder (it used to
/// leave frames 0–3).
#[test]
fn a_failed_sequence_leaves_no_frames() {
    let d = scratch("seq");
    let out = bin()
        .env("BALLPASS_FAULT_INJECT", "disk-full-after:150000")
        .args([
            "render",
            "--frames",
            "6",
            "--size",
            "320x200",
            "--time",
            "0.1",
            "--out-dir",
        ])
        .arg(d.join("seq"))
        .output()
        .expect("run");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("No space left"), "{err}");
    assert!(entries(&d).is_empty(), "left: {:?}", entries(&d));
    // Without the fault the folder appears whole.
    let out = bin()
        .args([
            "render",
            "--frames",
            "3",
            "--size",
            "160x100",
            "--time",
            "0.1",
            "--out-dir",
        ])
        .arg(d.join("seq"))
        .output()
        .expect("run");
    assert!(out.status.success(), "{}", stderr(&out));
    let mut frames = entries(&d.join("seq"));
    frames.sort();
    assert_eq!(
        frames,
        ["frame_0000.png", "frame_0001.png", "frame_0002.png"]
    );
    assert_eq!(entries(&d), vec!["seq".to_string()]);
}

/// Unbounded work is refused up front with the estimate, the flags and a way out: a 1000 s
/// simulation (16 GB of CSV), a step of 1e-8 s on a long sweep; `--allow-large` is the
/// documented override.
#[test]
fn unbounded_work_is_refused_with_the_estimate() {
    let d = scratch("big");
    let t0 = Instant::now();
    let out = bin()
        .args(["simulate", "--duration", "1000", "--out"])
        .arg(d.join("big.csv"))
        .output()
        .expect("run");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for want in ["--duration", "GB written", "--every", "--allow-large"] {
        assert!(err.contains(want), "{want}: {err}");
    }
    let out = bin()
        .args(["sweep", "--set", "solver.time_step_s=1e-8"])
        .output()
        .expect("run");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("RK4 steps") && err.contains("solver.time_step_s"),
        "{err}"
    );
    assert!(t0.elapsed() < Duration::from_secs(3), "{:?}", t0.elapsed());
    assert!(entries(&d).is_empty());
}

/// Messages a person understands: a negative number after a space is answered with its range
/// (clap used to say "unexpected argument"); a wrong type names no Rust type; a defect key has
/// one spelling; a huge whole number is not called a string.
#[test]
fn messages_a_person_understands() {
    let out = bin()
        .args(["spectrum", "--rpm", "-5"])
        .output()
        .expect("run");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--rpm = -5: must be in [0, 100000] rpm"),
        "{err}"
    );
    let out = bin()
        .args([
            "modal",
            "--set",
            "defect.0.kind=outer",
            "--set",
            "defect.0.depth_m=deep",
        ])
        .output()
        .expect("run");
    let err = stderr(&out);
    assert!(
        err.contains("defect.0.depth_m") && !err.contains("defect[0]"),
        "{err}"
    );
    assert!(
        err.contains("expected a number") && !err.contains("f64"),
        "{err}"
    );
    let out = bin()
        .args(["modal", "--set", "geometry.ball_count=99999999999999999999"])
        .output()
        .expect("run");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("too large for a whole number") && !err.contains("string"),
        "{err}"
    );
    let out = bin()
        .args(["--scenario", "/nonexistent/s.toml", "modal"])
        .output()
        .expect("run");
    let err = stderr(&out);
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
}

/// Animations, WAVs and sensor exports are written whole or not at all: a disk that
/// fills up leaves no GIF, animated PNG, WAV or CSV and no temporary; an MP4 without ffmpeg is
/// refused before any work, naming the package.
#[test]
fn animations_and_sounds_leave_nothing_on_a_full_disk() {
    let d = scratch("anim");
    let runs: [&[&str]; 4] = [
        &["render", "--frames", "4", "--size", "160x100", "--out"],
        &[
            "render",
            "--frames",
            "4",
            "--size",
            "160x100",
            "--no-panels",
            "--out",
        ],
        &["audio", "--duration", "0.5", "--out"],
        &[
            "--preset",
            "6205-2rs-steel",
            "simulate",
            "--sensor",
            "--duration",
            "0.5",
            "--out",
        ],
    ];
    for (args, name) in runs.iter().zip(["a.gif", "a.png", "a.wav", "s.csv"]) {
        let out = bin()
            .env("BALLPASS_FAULT_INJECT", "disk-full-after:2000")
            .args(*args)
            .arg(d.join(name))
            .output()
            .expect("run");
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains("No space left") && err.contains(name), "{err}");
        assert!(entries(&d).is_empty(), "{name} left: {:?}", entries(&d));
    }
    if !std::process::Command::new("ffmpeg")
        .arg("-version")
        .output()
        .is_ok_and(|o| o.status.success())
    {
        let t0 = Instant::now();
        let out = bin()
            .args(["render", "--frames", "4", "--out"])
            .arg(d.join("a.mp4"))
            .output()
            .expect("run");
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("ffmpeg") && err.contains("apt-get install ffmpeg"),
            "{err}"
        );
        assert!(t0.elapsed() < Duration::from_secs(5));
        assert!(entries(&d).is_empty());
    }
}
