//! The binary's handling of bad input: every class of invalid value is
//! rejected before anything runs, with a message naming the key, the value and the allowed
//! range, exit code 2, and no panic or backtrace. Also the happy paths' output shape.

use std::process::{Command, Output};

fn ballpass(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("run ballpass")
}

/// Runs `modal` with the overrides and checks the failure: exit code 2, every expected piece
/// in stderr, no panic.
fn rejects(sets: &[&str], expected: &[&str]) {
    let mut args = vec!["modal"];
    for s in sets {
        args.push("--set");
        args.push(s);
    }
    let out = ballpass(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{sets:?}: exit {:?}, stderr:\n{err}",
        out.status
    );
    for e in expected {
        assert!(err.contains(e), "{sets:?}: stderr lacks {e:?}:\n{err}");
    }
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
    assert!(
        out.stdout.is_empty(),
        "nothing runs: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn unknown_key() {
    rejects(
        &["geometry.ballz=1"],
        &["geometry.ballz", "unknown field", "ball_diameter_m"],
    );
    rejects(&["shaft.mas_kg=1"], &["shaft.mas_kg", "unknown field"]);
}

#[test]
fn unknown_material() {
    rejects(
        &["materials.ball=unobtainium"],
        &["materials.ball", "unobtainium", "Si3N4"],
    );
}

#[test]
fn non_finite_numbers() {
    rejects(
        &["shaft.mass_kg=nan"],
        &["shaft.mass_kg = nan", "finite", "[1e-6, 10000] kg"],
    );
    rejects(&["shaft.load_x_n=inf"], &["shaft.load_x_n = inf", "finite"]);
    rejects(
        &["geometry.ball_diameter_m=-inf"],
        &["geometry.ball_diameter_m = -inf"],
    );
}

#[test]
fn too_few_balls() {
    rejects(
        &["geometry.ball_count=2"],
        &["geometry.ball_count = 2", "at least 3"],
    );
}

#[test]
fn overlapping_balls() {
    rejects(
        &["geometry.ball_count=25"],
        &["geometry.ball_count = 25", "overlap", "at most 19"],
    );
}

#[test]
fn non_positive_sizes() {
    rejects(
        &["geometry.ball_diameter_m=0"],
        &["geometry.ball_diameter_m = 0", "[1e-4, 1] m"],
    );
    rejects(
        &["geometry.pitch_diameter_m=-0.02"],
        &["geometry.pitch_diameter_m = -0.02"],
    );
    rejects(&["geometry.width_m=0"], &["geometry.width_m = 0"]);
}

#[test]
fn groove_not_larger_than_ball() {
    rejects(
        &["geometry.outer_groove_radius_m=0.00213"],
        &[
            "geometry.outer_groove_radius_m = 0.00213",
            "larger than the ball radius 0.00213 m",
        ],
    );
}

#[test]
fn poisson_ratio_out_of_range() {
    let inline = "materials.ball={ youngs_modulus_pa = 2.1e11, poisson_ratio = 0.5, \
                  yield_strength_pa = 2.0e9, density_kg_m3 = 7810 }";
    rejects(
        &[inline],
        &["materials.ball.poisson_ratio = 0.5", "(-1, 0.5)"],
    );
    let inline = "materials.inner_race={ youngs_modulus_pa = 3e9, poisson_ratio = -1, \
                  yield_strength_pa = 7e7, density_kg_m3 = 1410 }";
    rejects(&[inline], &["materials.inner_race.poisson_ratio = -1"]);
}

#[test]
fn non_positive_modulus() {
    let inline = "materials.outer_race={ youngs_modulus_pa = 0, poisson_ratio = 0.35, \
                  yield_strength_pa = 7e7, density_kg_m3 = 1410 }";
    rejects(
        &[inline],
        &[
            "materials.outer_race.youngs_modulus_pa = 0",
            "[1e6, 1e13] Pa",
        ],
    );
}

#[test]
fn bad_time_step() {
    rejects(
        &["solver.time_step_s=0"],
        &["solver.time_step_s = 0", "[1e-8, 0.001] s"],
    );
    rejects(
        &["solver.time_step_s=-1e-5"],
        &["solver.time_step_s = -1e-5"],
    );
    // Within the field's range but too coarse for the 212.4 Hz natural period (4.7 ms / 20).
    rejects(
        &["solver.time_step_s=5e-4"],
        &[
            "solver.time_step_s = 5e-4",
            "too coarse",
            "212.4 Hz",
            "at most 2.35405e-4 s",
        ],
    );
}

#[test]
fn negative_mass() {
    rejects(
        &["shaft.mass_kg=-1"],
        &["shaft.mass_kg = -1", "[1e-6, 10000] kg"],
    );
}

/// A wrong type is named in words, not Rust's ("expected f64", "struct
/// GeometryFile").
#[test]
fn wrong_type() {
    rejects(
        &["shaft.mass_kg=abc"],
        &["shaft.mass_kg", "invalid type", "expected a number"],
    );
    rejects(&["geometry=3"], &["geometry", "expected a table of keys"]);
    let out = ballpass(&[
        "modal",
        "--set",
        "shaft.mass_kg=abc",
        "--set",
        "geometry.ball_count=x",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !err.contains("f64") && !err.contains("i64") && !err.contains("struct"),
        "{err}"
    );
}

/// The literal Table 1 raceway diameters (docs/model.md §2) are caught as inconsistent.
#[test]
fn literal_table_1_is_caught() {
    rejects(
        &[
            "geometry.inner_raceway_diameter_m=0.02358",
            "geometry.outer_raceway_diameter_m=0.02841",
        ],
        &[
            "geometry.outer_raceway_diameter_m = 0.02841",
            "4.830 mm",
            "8.520 mm",
            "Table 1",
        ],
    );
    // Consistent raceways are accepted.
    let out = ballpass(&[
        "modal",
        "--set",
        "geometry.inner_raceway_diameter_m=0.021735",
        "--set",
        "geometry.outer_raceway_diameter_m=0.030255",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn static_overload_names_the_load() {
    rejects(
        &["shaft.load_x_n=1000"],
        &["shaft.load_x_n = 1000", "limit", "about 200 N"],
    );
}

#[test]
fn all_problems_reported_at_once() {
    rejects(
        &[
            "geometry.ball_count=2",
            "shaft.mass_kg=-3",
            "materials.ball=wood",
        ],
        &[
            "geometry.ball_count = 2",
            "shaft.mass_kg = -3",
            "materials.ball = \"wood\"",
        ],
    );
}

#[test]
fn unknown_preset_and_missing_file() {
    let out = ballpass(&["--preset", "nope", "modal"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("6203-polymer-hybrid"));
    let out = ballpass(&["--scenario", "/nonexistent/x.toml", "modal"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.toml"));
}

#[test]
fn bad_command_line_values() {
    for (args, want) in [
        (vec!["spectrum", "--rpm=-5"], "--rpm = -5"),
        (
            vec!["spectrum", "--rpm", "3000", "--record", "0"],
            "--record = 0",
        ),
        (vec!["sweep", "--from", "100", "--to", "50"], "--to = 50"),
        (vec!["sweep", "--step", "0"], "--step = 0"),
        (vec!["contact", "--load-n=-1"], "--load-n = -1"),
        (
            vec!["simulate", "--duration", "nan", "--out", "/tmp/x.csv"],
            "--duration = NaN",
        ),
    ] {
        let out = ballpass(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn modal_json_has_the_documented_fields() {
    let out = ballpass(&["modal", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let fx = v["natural_frequencies_hz"]["x"].as_f64().expect("x");
    assert!((fx - 212.40).abs() < 0.05, "{fx}");
    assert!(v["natural_frequencies_hz"]["y"].as_f64().is_some());
    let dx = v["static_deflection_m"]["x"].as_f64().expect("dx");
    assert!((dx - 8.262e-6).abs() < 0.01e-6, "{dx}");
}

#[test]
fn contact_json_has_the_documented_fields() {
    let out = ballpass(&["contact", "--load-n", "5", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    for side in ["inner", "outer"] {
        for k in [
            "kappa",
            "delta_star",
            "a_star",
            "b_star",
            "stiffness_n_per_m1_5",
        ] {
            assert!(v[side][k].as_f64().is_some(), "{side}.{k}");
        }
    }
    for k in [
        "stiffness_n_per_m1_5",
        "critical_interference_m",
        "critical_load_n",
    ] {
        assert!(v[k].as_f64().is_some(), "{k}");
    }
    // Q = 5 N is below both critical loads (10.1 and 14.0 N): elastic.
    assert_eq!(v["inner"]["regime"], "elastic");
    assert_eq!(v["inner"]["plastic_model"], "indentation");
}

#[test]
fn spectrum_json_peaks_at_the_bpf() {
    let out = ballpass(&[
        "spectrum", "--rpm", "3050", "--settle", "0.3", "--record", "0.5", "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let bpf = v["bpf_hz"].as_f64().expect("bpf");
    // 10 · (3050/60) · (1 − 4.26/25.995)/2 = 212.51443 Hz; the JSON carries it to full precision.
    assert!((bpf - 212.514_43).abs() < 1e-4, "{bpf}");
    let f = v["freq_hz"].as_array().expect("freq");
    let x = v["amplitude_m"]["x"].as_array().expect("x");
    assert_eq!(f.len(), x.len());
    let (imax, _) = x
        .iter()
        .enumerate()
        .skip(2)
        .max_by(|a, b| {
            a.1.as_f64()
                .unwrap_or(0.0)
                .total_cmp(&b.1.as_f64().unwrap_or(0.0))
        })
        .expect("max");
    let fpeak = f[imax].as_f64().expect("f");
    assert!(
        (fpeak - bpf).abs() <= 2.0,
        "strongest x line at {fpeak} Hz, BPF {bpf}"
    );
}

/// `simulate` with `operation.axial_freedom` writes the axial position last: the header ends
/// in `z_m`, and from the static equilibrium of the 7205 B (1 kN axial) z starts at the static
/// state's 8.258 µm (`modal`'s axial displacement) and stays within 1 % of it while the balls
/// pass (the axial vibration at the BPF is nanometres). Without the key there is no column.
#[test]
fn simulate_writes_the_axial_position_with_axial_freedom() {
    let dir = std::env::temp_dir().join(format!("ballpass-cli-axial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("z.csv");
    let p = path.to_str().expect("utf8");
    let args = |free: bool| {
        let mut v = vec!["--preset", "7205-b-steel"];
        if free {
            v.extend(["--set", "operation.axial_freedom=true"]);
        }
        v.extend([
            "simulate",
            "--duration",
            "0.01",
            "--from-equilibrium",
            "--out",
            p,
        ]);
        v
    };
    let out = ballpass(&args(true));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).expect("csv");
    let mut lines = text.lines();
    assert!(lines.next().expect("header").ends_with(",force_12_n,z_m"));
    let z: Vec<f64> = lines
        .map(|l| l.rsplit(',').next().expect("z").parse().expect("number"))
        .collect();
    assert!(z.len() > 1000);
    assert!((z[0] / 8.258e-6 - 1.0).abs() < 1e-3, "z(0) = {:e} m", z[0]);
    for v in &z {
        assert!((v / z[0] - 1.0).abs() < 0.01, "{v:e} against {:e}", z[0]);
    }
    let out = ballpass(&args(false));
    assert!(out.status.success());
    let text = std::fs::read_to_string(&path).expect("csv");
    assert!(
        text.lines()
            .next()
            .expect("header")
            .ends_with(",force_12_n")
    );
}

/// A failed export leaves no file behind (write, then rename).
#[test]
fn failed_export_leaves_no_file() {
    let dir = std::env::temp_dir().join(format!("ballpass-cli-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let out_path = dir.join("run.csv");
    // A huge load diverges after the file was opened: nothing must remain.
    let out = ballpass(&[
        "simulate",
        "--duration",
        "0.05",
        "--set",
        "shaft.load_x_n=150",
        "--set",
        "shaft.damping_n_s_per_m=0",
        "--out",
        out_path.to_str().expect("utf8"),
    ]);
    let entries: Vec<_> = std::fs::read_dir(&dir).expect("dir").collect();
    // From the centre, undamped, 150 N overshoots the 85 µm deflection limit within 1 ms.
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("diverged"));
    assert!(entries.is_empty(), "left behind: {entries:?}");
}

/// `sweep --compare-preset` sweeps both bearings on the same speeds (healthy against faulty):
/// the JSON holds both, on the same speed grid, and the outer-race defect raises the amplitude
/// at the BPF (= BPFO for a fixed outer race) far above the healthy bearing's.
#[test]
fn sweep_compares_healthy_and_faulty() {
    let out = ballpass(&[
        "sweep",
        "--from",
        "2000",
        "--to",
        "3000",
        "--step",
        "500",
        "--settle",
        "0.2",
        "--record",
        "0.3",
        "--compare-preset",
        "6203-outer-race-fault",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["rpm"], v["compare"]["rpm"]);
    let a = v["amplitude_at_bpf_m"]["x"].as_array().expect("a");
    let b = v["compare"]["amplitude_at_bpf_m"]["x"]
        .as_array()
        .expect("b");
    assert_eq!(a.len(), 3);
    for (h, f) in a.iter().zip(b) {
        let (h, f) = (h.as_f64().expect("h"), f.as_f64().expect("f"));
        assert!(f > 3.0 * h, "faulty {f:e} vs healthy {h:e}");
    }
}

/// The JSON `ballpass ARGS` prints (it must succeed).
fn json_of(args: &[&str]) -> serde_json::Value {
    let out = ballpass(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("json")
}

/// `runup` and `spectrum --envelope` run and print what the README shows.
#[test]
fn runup_and_envelope_commands() {
    let out = ballpass(&[
        "runup",
        "--from",
        "2800",
        "--to",
        "3300",
        "--duration",
        "2",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let ridge = v["ridge_rpm"]["x"].as_f64().expect("ridge");
    // Where the ridge must be: at the speed where the BPF meets f_x (from `modal`), give or
    // take the frames' spacing (`resolution_rpm`), moved down by the damped peak's offset
    // (r = √(1 − 2ζ²): ζ² of the speed) and up by the resonance's build-up time, about
    // 2/(ζ ω_x) s, at the ramp's 250 rpm/s. (Measured: 3062.5 rpm in a 3034.9–3081.4 window.)
    let modal = json_of(&["modal", "--json"]);
    let crossing = modal["bpf_crossing_rpm"]["x"].as_f64().expect("crossing");
    let zeta = modal["damping_ratio"]["x"].as_f64().expect("ζ");
    let omega = std::f64::consts::TAU * modal["natural_frequencies_hz"]["x"].as_f64().expect("f_x");
    let frames = v["resolution_rpm"].as_f64().expect("resolution");
    let build_up = 2.0 / (zeta * omega) * (3300.0 - 2800.0) / 2.0;
    let (lo, hi) = (
        crossing * (1.0 - zeta * zeta) - frames,
        crossing + frames + build_up,
    );
    assert!(
        (lo..=hi).contains(&ridge),
        "ridge at {ridge}, expected {lo:.1}–{hi:.1} rpm"
    );
    let out = ballpass(&[
        "--preset",
        "6203-inner-race-fault",
        "spectrum",
        "--rpm",
        "3050",
        "--envelope",
        "--record",
        "1",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("envelope of the acceleration"), "{text}");
}

/// The paper's figures appear beside the model's only for a scenario that reproduces the paper
/// (the seed's preset says so), not for every bearing.
#[test]
fn paper_comparison_only_for_the_seed_case() {
    let out = ballpass(&["modal"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("(paper 212.40 Hz, 3050 rpm)"), "{text}");
    let out = ballpass(&["--preset", "6201-polymer-hybrid", "modal"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(!text.contains("(paper "), "{text}");
    let out = ballpass(&["--preset", "6201-polymer-hybrid", "modal", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert!(v.get("paper").is_none(), "{v}");
}

/// `spectrum --envelope` reports the envelope at the fault frequencies in m/s², not a
/// displacement at the BPF.
#[test]
fn envelope_reports_fault_lines_in_its_unit() {
    let out = ballpass(&[
        "--preset",
        "6203-outer-race-fault",
        "spectrum",
        "--rpm",
        "3050",
        "--envelope",
        "--settle",
        "0.3",
        "--record",
        "0.5",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("envelope amplitude at the fault frequencies"),
        "{text}"
    );
    assert!(text.contains("BPFO") && text.contains("m/s²"), "{text}");
    assert!(!text.contains("amplitude at the BPF"), "{text}");
    let out = ballpass(&[
        "--preset",
        "6203-outer-race-fault",
        "spectrum",
        "--rpm",
        "3050",
        "--envelope",
        "--settle",
        "0.3",
        "--record",
        "0.5",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let lines = v["envelope_at_m_s2"].as_array().expect("lines");
    let bpfo = lines.iter().find(|l| l["line"] == "BPFO").expect("BPFO");
    let bpfi = lines.iter().find(|l| l["line"] == "BPFI").expect("BPFI");
    // An outer-race spall: its line stands far above the inner race's.
    assert!(
        bpfo["x"].as_f64().expect("x") > 5.0 * bpfi["x"].as_f64().expect("x"),
        "{lines:?}"
    );
    assert!(v.get("amplitude_at_bpf_m").is_none());
}

/// The drawing-only keys may be left out (defaults from the geometry); given, they are still
/// checked.
#[test]
fn drawing_keys_are_optional() {
    let dir = std::env::temp_dir().join(format!("ballpass-drawing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let text: String = ballpass::scenario::PRESETS[0]
        .1
        .lines()
        .filter(|l| {
            !(l.starts_with("bore_diameter_m")
                || l.starts_with("outside_diameter_m")
                || l.starts_with("width_m"))
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let path = dir.join("no-drawing.toml");
    std::fs::write(&path, text).expect("write");
    let out = ballpass(&[
        "--scenario",
        path.to_str().expect("utf8"),
        "modal",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    rejects(
        &["geometry.bore_diameter_m=0.03"],
        &[
            "geometry.bore_diameter_m = 0.03",
            "smaller than the inner raceway",
        ],
    );
}

/// With no static load and no clearance a Hertz contact has no stiffness, so there is no
/// linear natural frequency: `modal` says so instead of printing 0 Hz or a free-vibration peak
/// that is not there.
#[test]
fn no_preload_means_no_natural_frequency_and_says_so() {
    let out = ballpass(&["modal", "--set", "shaft.gravity_m_s2=0"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("no static load"), "{text}");
    assert!(text.contains("not found"), "{text}");
    let out = ballpass(&["modal", "--set", "shaft.gravity_m_s2=0", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert!(v["free_vibration_hz"]["x"].is_null(), "{v}");
}

/// `calibrate --json`: the mass that puts f_x at the target, and the target reached; the
/// preset's 0.61458 kg for the paper's 212.40 Hz, a lighter shaft for a higher target (the
/// contact stiffens with the gravity load, so f ∝ 1/√M only roughly: the order is checked, not
/// the ratio).
#[test]
fn calibrate_json_reaches_its_target() {
    let paper = json_of(&["calibrate", "--json"]);
    assert_eq!(paper["target_fx_hz"].as_f64(), Some(212.4));
    let m = paper["mass_kg"].as_f64().expect("mass");
    assert!((m - 0.61458).abs() < 5e-6, "{paper}");
    let fx = paper["natural_frequencies_hz"]["x"].as_f64().expect("f_x");
    assert!((fx / 212.4 - 1.0).abs() < 1e-9, "{paper}");
    let high = json_of(&["calibrate", "--fx-hz", "230", "--json"]);
    let fx = high["natural_frequencies_hz"]["x"].as_f64().expect("f_x");
    assert!((fx / 230.0 - 1.0).abs() < 1e-9, "{high}");
    assert!(high["mass_kg"].as_f64().expect("mass") < m, "{high}");
}

/// `bench --quick --json`: every figure consistent with the others it is made of (steps per
/// second and nanoseconds per step, the sweep's steps over its seconds, the slowdowns against
/// the healthy Hertz case, the ratio to the stated C reference).
#[test]
fn bench_json_is_consistent() {
    let v = json_of(&["bench", "--quick", "--json"]);
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
    let steps = v["step"].as_array().expect("step cases");
    assert!(steps.len() >= 5, "{v}");
    let ns: Vec<f64> = steps
        .iter()
        .map(|c| {
            let ns = c["ns_per_step"].as_f64().expect("ns");
            assert!(
                close(c["steps_per_s"].as_f64().expect("rate"), 1e9 / ns),
                "{c}"
            );
            ns
        })
        .collect();
    assert_eq!(steps[0]["case"], "healthy, Hertz");
    let slow = v["slowdown_vs_healthy_hertz"]
        .as_array()
        .expect("slowdowns");
    assert_eq!(slow.len(), ns.len());
    for (s, n) in slow.iter().zip(&ns) {
        let s = s.as_f64().expect("slowdown");
        assert!((s - (n / ns[0] - 1.0)).abs() < 1e-9, "{s} vs {n}/{}", ns[0]);
    }
    let c = v["reference_steps_per_s"]["c_scalar_one_core"]
        .as_f64()
        .expect("C reference");
    assert!(
        close(
            v["ratio_to_c_reference"].as_f64().expect("ratio"),
            1e9 / ns[0] / c
        ),
        "{v}"
    );
    let p = &v["paper_sweep"];
    let rate = p["rk4_steps"].as_f64().expect("steps") / p["seconds"].as_f64().expect("s");
    assert!(close(p["steps_per_s"].as_f64().expect("rate"), rate), "{p}");
}

/// `soak --json` over two seconds: no panic, frames drawn, actions taken, the growth the
/// settled memory's final over its baseline, the peak at least every sample, samples in time
/// order.
#[test]
fn soak_json_is_consistent() {
    let v = json_of(&["soak", "--duration-s", "2", "--seed", "3", "--json"]);
    assert_eq!(v["panics"], 0, "{v}");
    assert!(v["frames"].as_u64().expect("frames") > 10, "{v}");
    let actions: u64 = v["actions"]
        .as_object()
        .expect("actions")
        .values()
        .map(|n| n.as_u64().expect("count"))
        .sum();
    assert!(actions > 0, "{v}");
    let (base, fin, peak) = (
        v["baseline_rss_mb"].as_f64().expect("baseline"),
        v["final_rss_mb"].as_f64().expect("final"),
        v["peak_rss_mb"].as_f64().expect("peak"),
    );
    assert!(
        (v["growth"].as_f64().expect("growth") - fin / base).abs() < 1e-9,
        "{v}"
    );
    let samples = v["memory"].as_array().expect("memory");
    let mut last = -1.0;
    for s in samples {
        let t = s["time_s"].as_f64().expect("time");
        assert!(t > last, "{samples:?}");
        last = t;
        assert!(
            s["rss_mb"].as_f64().expect("rss") <= peak + 1e-9,
            "{s} above the peak {peak}"
        );
    }
    assert!(
        v["max_frame_ms"].as_f64() >= v["p99_frame_ms"].as_f64(),
        "{v}"
    );
}

/// `life --json` carries the keys docs/cli.md names, for a preset of each kind; its C is ISO
/// 281's by hand for the CWRU 6205 (C = 1.3 f_c Z^{2/3} D^{1.8}, f_c at γ = 0.20338 between the
/// table's 59.9 and 59.8: 1e-9), L10 = (C/P)³ and its hours at the speed follow from it, and
/// `kinematics --json` of an axially loaded bearing names its operating contact angle.
#[test]
fn life_and_contact_angles_as_json() {
    let keys = [
        "dynamic_load_rating_n",
        "static_load_rating_n",
        "equivalent_load_n",
        "l10_million_rev",
        "l10_hours",
        "s0",
        "catalogue_equivalent_load_n",
        "operating_contact_angle_deg",
        "contact_angles",
    ];
    for preset in ["6205-2rs-steel", "7205-b-steel", "7205-b-pair"] {
        let out = ballpass(&["--preset", preset, "life", "--json", "--rpm", "1800"]);
        assert!(
            out.status.success(),
            "{preset}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        for k in keys {
            assert!(!v[k].is_null(), "{preset}: no {k}");
        }
        let c = v["dynamic_load_rating_n"].as_f64().expect("C");
        let p = v["equivalent_load_n"].as_f64().expect("P");
        let l10 = v["l10_million_rev"].as_f64().expect("L10");
        assert!((l10 / (c / p).powi(3) - 1.0).abs() < 1e-12, "{preset}");
        let h = v["l10_hours"].as_f64().expect("h");
        assert!((h / (l10 * 1e6 / (60.0 * 1800.0)) - 1.0).abs() < 1e-12);
        if preset == "6205-2rs-steel" {
            let gamma = 7.94 / 39.0398;
            let fc = 59.9 + (gamma - 0.20) / 0.01 * (59.8 - 59.9);
            let by_hand = 1.3 * fc * 9f64.powf(2.0 / 3.0) * 7.94f64.powf(1.8);
            assert!((c / by_hand - 1.0).abs() < 1e-9, "{c} vs {by_hand}");
        }
    }
    let out = ballpass(&["--preset", "7205-b-steel", "kinematics", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let op = v["contact_angles"]["operating_deg"]
        .as_f64()
        .expect("operating angle");
    assert!(op > 40.0 && op < 42.0, "{op}");
    let gamma = v["gamma"].as_f64().expect("gamma");
    assert!((gamma - 0.0079375 * op.to_radians().cos() / 0.0385).abs() < 1e-12);
    // The seed paper's bearing has none of it: its answers stay as they were.
    let out = ballpass(&["kinematics", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert!(v.get("contact_angles").is_none());
    // A single angular-contact bearing without axial load is refused at the key.
    rejects(
        &["geometry.contact_angle_deg=25"],
        &["shaft.load_z_n = 0", "single angular-contact bearing"],
    );
    rejects(
        &["shaft.preload_n=100"],
        &["shaft.preload_n = 100", "back-to-back"],
    );
    // Speed effects beyond the model's range are refused at the speed, with what to change.
    let out = ballpass(&[
        "--preset",
        "7205-b-steel",
        "--set",
        "operation.speed_effects=true",
        "--set",
        "operation.shaft_speed_rpm=40000",
        "life",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("operation.shaft_speed_rpm = 40000") && err.contains("within 20°"),
        "{err}"
    );
}
