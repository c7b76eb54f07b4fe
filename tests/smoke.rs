//! The real binary in a real window under Xvfb: it starts, changes the speed by itself
//! (`--script-after-s`), writes a screenshot through the headless path, and exits cleanly. CI
//! installs `xvfb` (see `.ci/run`); without `xvfb-run` this test fails and says so.

use std::process::Command;

#[test]
fn window_changes_speed_screenshots_and_exits() {
    let dir = std::env::temp_dir().join(format!("ballpass-smoke-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let runtime = dir.join("runtime");
    std::fs::create_dir_all(&runtime).expect("runtime dir");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700)).expect("chmod");
    }
    let shot = dir.join("shot.png");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(env!("CARGO_BIN_EXE_ballpass"))
        .args([
            "app",
            "--script-after-s",
            "1.0",
            "--script-rpm",
            "2500",
            "--screenshot",
        ])
        .arg(&shot)
        // Settings of this run go to a scratch folder, not the user's.
        .env("XDG_CONFIG_HOME", dir.join("config"))
        .env("XDG_RUNTIME_DIR", &runtime)
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run xvfb-run ({e}): install the `xvfb` and `xauth` packages")
        });
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "exit {:?}\nstdout:\n{stdout}\nstderr:\n{stderr}",
        out.status
    );
    assert!(stdout.contains("screenshot written to"), "{stdout}");
    assert!(!stderr.contains("panicked"), "{stderr}");

    let img = image::open(&shot).expect("screenshot PNG").to_rgba8();
    assert_eq!(img.dimensions(), (1280, 720));
    // Not blank: many distinct colours.
    let mut colours = std::collections::HashSet::new();
    for p in img.pixels().step_by(7) {
        colours.insert(p.0);
    }
    assert!(colours.len() > 200, "only {} colours", colours.len());
    // The panels are there: the x and y line colours of the spectrum in the top right, and the
    // panel text (light grey on the dark panel) on the left.
    let near = |c: [u8; 4], t: [i32; 3]| (0..3).all(|k| (c[k] as i32 - t[k]).abs() < 30);
    let (mut lines, mut text) = (0, 0);
    for (x, y, p) in img.enumerate_pixels() {
        if x > 860 && y > 40 && y < 340 && (near(p.0, [80, 170, 255]) || near(p.0, [255, 150, 60]))
        {
            lines += 1;
        }
        if x < 270 && p.0[0] > 180 && p.0[1] > 180 && p.0[2] > 180 {
            text += 1;
        }
    }
    assert!(lines > 100, "spectrum line pixels: {lines}");
    assert!(text > 500, "left panel text pixels: {text}");
    // The speed change happened before the screenshot: the title bar shows the new target.
    // (The saved settings record it.)
    let saved =
        std::fs::read_to_string(dir.join("config/ballpass/state.json")).expect("saved state");
    let v: serde_json::Value = serde_json::from_str(&saved).expect("json");
    assert_eq!(
        v["scenario"]["operation"]["shaft_speed_rpm"].as_f64(),
        Some(2500.0)
    );
}

/// SIGTERM ends the app as closing its window does: the settings are saved (here the
/// speed given on the command line), it says so, and it exits with 0. The app runs directly on
/// an Xvfb display (xvfb-run would not pass the signal on).
#[cfg(unix)]
#[test]
fn sigterm_saves_the_settings() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let dir = std::env::temp_dir().join(format!("ballpass-sigterm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let runtime = dir.join("runtime");
    std::fs::create_dir_all(&runtime).expect("runtime dir");
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700)).expect("chmod");
    }
    // Xvfb picks a free display and writes its number to stdout.
    let mut xvfb = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x720x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run Xvfb ({e}): install the `xvfb` package"));
    let mut line = String::new();
    BufReader::new(xvfb.stdout.take().expect("stdout"))
        .read_line(&mut line)
        .expect("display number");
    let display = format!(":{}", line.trim());
    let child = Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args(["app", "--rpm", "1234"])
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_CONFIG_HOME", dir.join("config"))
        .env("XDG_RUNTIME_DIR", &runtime)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn the app");
    // Let it open its window and draw (lavapipe starts in about a second).
    std::thread::sleep(Duration::from_secs(4));
    let st = Command::new("kill")
        .args(["-15", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(st.success());
    let t0 = Instant::now();
    let out = child.wait_with_output().expect("wait");
    let _ = xvfb.kill();
    let _ = xvfb.wait();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(t0.elapsed() < Duration::from_secs(10), "slow to end");
    assert!(
        out.status.success(),
        "exit {:?}\nstdout:\n{stdout}\nstderr:\n{stderr}",
        out.status
    );
    assert!(
        stdout.contains("ended by SIGTERM: settings saved"),
        "{stdout}"
    );
    let saved =
        std::fs::read_to_string(dir.join("config/ballpass/state.json")).expect("saved state");
    let v: serde_json::Value = serde_json::from_str(&saved).expect("json");
    assert_eq!(
        v["scenario"]["operation"]["shaft_speed_rpm"].as_f64(),
        Some(1234.0)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
