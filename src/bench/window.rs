//! The real app in a real window: `ballpass bench --window` starts an Xvfb display, runs this
//! binary's `app` on it with a scripted speed change (3050 → 2500 rpm after 1 s, then `then_s`
//! more seconds, every panel open, settings not persisted) and reads the frame statistics the
//! scripted run prints at its end. On this machine the window presents through lavapipe and
//! the X server in software, so this is the frame rate a classroom PC without a GPU shows.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

use anyhow::{Context, Result, bail};
use serde::Serialize;

/// One windowed run's figures.
#[derive(Debug, Clone, Serialize)]
pub struct WindowRun {
    /// What was run.
    pub case: String,
    /// Frames drawn.
    pub frames: usize,
    /// Mean frame time after the first five (shader compilation), ms.
    pub mean_frame_ms: f64,
    /// Frames per second from it.
    pub frames_per_s: f64,
    /// Where a frame's time went, as the app prints it ("tick …, acquire …, …" in ms).
    pub stages: String,
}

/// Runs `exe app` under a fresh Xvfb display of `size` with `extra` arguments, `then_s` seconds
/// after the scripted speed change.
pub fn run(
    exe: &Path,
    case: &str,
    size: [u32; 2],
    extra: &[&str],
    then_s: f64,
) -> Result<WindowRun> {
    let dir = std::env::temp_dir().join(format!("ballpass-bench-window-{}", std::process::id()));
    let runtime = dir.join("runtime");
    std::fs::create_dir_all(&runtime)?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700))?;
    }
    let mut xvfb = Command::new("Xvfb")
        .args(["-displayfd", "1", "-screen", "0"])
        .arg(format!("{}x{}x24", size[0], size[1]))
        .args(["-nolisten", "tcp"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .context("cannot run Xvfb: install the `xvfb` package")?;
    let mut line = String::new();
    if let Some(out) = xvfb.stdout.take() {
        BufReader::new(out).read_line(&mut line)?;
    }
    let display = format!(":{}", line.trim());
    let then = format!("{then_s}");
    let shot = dir.join("shot.png");
    let out = Command::new(exe)
        .args([
            "app",
            "--no-persist",
            "--script-after-s",
            "1",
            "--script-rpm",
            "2500",
        ])
        .args(["--script-then-s", &then])
        .arg("--screenshot")
        .arg(&shot)
        .args(extra)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", &runtime)
        .env("XDG_CONFIG_HOME", dir.join("config"))
        .output();
    let _ = xvfb.kill();
    let _ = xvfb.wait();
    let _ = std::fs::remove_dir_all(&dir);
    let out = out.context("cannot run the app")?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        bail!(
            "the app failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    parse(case, &stdout)
        .with_context(|| format!("no frame statistics in the app's output: {stdout}"))
}

/// Reads "frames: N, mean frame time X ms (Y frames/s) after the first 5".
fn parse(case: &str, stdout: &str) -> Option<WindowRun> {
    let l = stdout.lines().find(|l| l.starts_with("frames: "))?;
    let frames = l
        .strip_prefix("frames: ")?
        .split(',')
        .next()?
        .trim()
        .parse()
        .ok()?;
    let ms: f64 = l
        .split("mean frame time ")
        .nth(1)?
        .split(' ')
        .next()?
        .parse()
        .ok()?;
    let stages = stdout
        .lines()
        .find_map(|l| l.strip_prefix("stages (ms): "))
        .unwrap_or("")
        .to_string();
    Some(WindowRun {
        case: case.to_string(),
        frames,
        mean_frame_ms: ms,
        frames_per_s: 1e3 / ms,
        stages,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn reads_the_scripted_runs_line() {
        let r = super::parse(
            "c",
            "screenshot written to x.png\nframes: 412, mean frame time 16.2 ms (61.7 frames/s) after the first 5\n",
        )
        .expect("parsed");
        assert_eq!(r.frames, 412);
        assert!((r.mean_frame_ms - 16.2).abs() < 1e-12);
        assert!(super::parse("c", "nothing").is_none());
    }
}
