//! The nonlinear-dynamics lab: Poincaré sections and their classes, the largest
//! Lyapunov exponent against its analytic value, a known period-doubling case, hysteresis
//! between up and down continuation, Stribeck's load distribution, the unbalance force, and the
//! commands' outputs.
//!
//! The period-doubling and hysteresis cases are the default preset with 20 µm radial clearance
//! and 4 N·s/m damping (ζ ≈ 0.3 %): there the ball-pass excitation drives the soft y mode of the
//! clearance-loosened bearing at half the BPF (a 1/2 subharmonic resonance, Mevel & Guyader
//! 1993's first route), and two period-2 orbits of different size coexist around 2400 rpm.

use std::process::Command;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use ballpass::analysis::lab::{BifurcationConfig, ParamSpace, run_bifurcation};
use ballpass::analysis::poincare::{Periodicity, SectionConfig, default_transient_s, section};
use ballpass::analysis::sweep::{Direction, SweepConfig, run_both_directions};
use ballpass::physics::BearingModel;
use ballpass::scenario::params::{DefectKey, Key, ParamKey};
use ballpass::scenario::{Scenario, ScenarioFile};

const LOOSE: [&str; 2] = [
    "geometry.radial_clearance_m=20e-6",
    "shaft.damping_n_s_per_m=4",
];

fn model(sets: &[&str]) -> Arc<BearingModel> {
    let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let s = Scenario::from_preset("6203-polymer-hybrid", &o).expect("scenario");
    Arc::new(BearingModel::new(&s.assembly).expect("model"))
}

/// Pixels of `img` within `tol` of colour `c` in each channel.
fn pixels_near(img: &image::RgbaImage, c: [u8; 3], tol: i32) -> usize {
    img.pixels()
        .filter(|p| (0..3).all(|k| (p[k] as i32 - c[k] as i32).abs() < tol))
        .count()
}

/// `ballpass` with `args` on the loose bearing ([`LOOSE`]), which must succeed.
fn ballpass_loose(args: &[&str]) -> std::process::Output {
    let mut args = args.to_vec();
    for s in LOOSE {
        args.extend(["--set", s]);
    }
    let out = ballpass(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn ballpass(args: &[&str]) -> std::process::Output {
    std::fs::create_dir_all("/tmp/xdg-ballpass-tests").ok();
    Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args(args)
        .env("XDG_RUNTIME_DIR", "/tmp/xdg-ballpass-tests")
        .output()
        .expect("run ballpass")
}

/// The paper's bearing at 3050 rpm moves on a period-1 orbit, and its largest Lyapunov
/// exponent is the decay rate of the damped free vibration, −c/(2M): for ẍ + (c/M)ẋ + K(t)x the
/// Floquet exponents of a parametrically stable orbit all have real part −c/(2M) (Liouville's
/// formula gives their sum −2c/M, and away from a parametric resonance they are equal).
/// −30/(2 · 0.61458) = −24.41 1/s; Benettin's estimate over 200 periods (0.94 s) is within
/// 1 % of it (its finite-time error is the alignment transient, O(1/(|λ| t)) ≈ 4 % of one
/// period's worth, measured 0.2 %).
#[test]
fn the_paper_bearing_is_period_1_with_the_damping_decay_rate() {
    let m = model(&[]);
    let sec = section(&m, 3050.0, &SectionConfig::default(), None).expect("section");
    assert_eq!(sec.periodicity, Periodicity::Period(1));
    let l = sec.lyapunov.expect("lambda");
    let expected = -30.0 / (2.0 * 0.61458);
    assert!(
        (l.exponent_per_s - expected).abs() < 0.01 * expected.abs(),
        "λ₁ = {} 1/s against {expected}",
        l.exponent_per_s
    );
    // The estimate converged: the second half agrees with the whole.
    assert!((l.second_half_per_s - l.exponent_per_s).abs() < 0.02 * expected.abs());
    assert_eq!(l.running_per_s.len(), 200);
}

/// With 20 µm clearance and light damping, 2500 rpm is period-2 (the y mode at BPF/2), and
/// the section's two points lie on either side of y = 0, several µm apart.
#[test]
fn a_subharmonic_resonance_is_period_2() {
    let m = model(&LOOSE);
    let cfg = SectionConfig {
        transient_s: default_transient_s(&m),
        ..SectionConfig::default()
    };
    let sec = section(&m, 2500.0, &cfg, None).expect("section");
    assert_eq!(
        sec.periodicity,
        Periodicity::Period(2),
        "{:?}",
        sec.lyapunov
    );
    let (a, b) = (sec.points[0], sec.points[1]);
    assert!(
        a[1] * b[1] < 0.0,
        "y of the two points: {} and {}",
        a[1],
        b[1]
    );
    assert!(
        (a[1] - b[1]).abs() > 2e-6,
        "{} m apart",
        (a[1] - b[1]).abs()
    );
}

/// Continuation up and down through 2300–2500 rpm on the loose bearing: at 2400 rpm the up
/// branch is on one period-2 orbit (11 µm peak-to-peak in y) and the down branch, coming from
/// 2500 rpm, on a larger one (21 µm); at 2300 and 2500 rpm the two agree (one orbit there).
/// The same band shows in the sweep's amplitude at the BPF (`sweep --direction both`).
#[test]
fn up_and_down_continuation_differ_inside_the_hysteresis_band() {
    let o: Vec<String> = LOOSE.iter().map(|s| s.to_string()).collect();
    let file = ScenarioFile::from_preset("6203-polymer-hybrid", &o).expect("file");
    let space = ParamSpace::new(file, "test").expect("space");
    let m = model(&LOOSE);
    let cfg = BifurcationConfig {
        param: ParamKey::SPEED,
        values: vec![2300.0, 2400.0, 2500.0],
        section: SectionConfig {
            periods: 48,
            transient_s: default_transient_s(&m),
            lyapunov: false,
            ..SectionConfig::default()
        },
        directions: vec![Direction::Up, Direction::Down],
    };
    let b = run_bifurcation(&space, &cfg, &|_, _| {}, &AtomicBool::new(false)).expect("run");
    let ptp = |dir: usize, i: usize| b[dir].points[i].peak_to_peak_m[1];
    assert!(
        ptp(1, 1) > 1.5 * ptp(0, 1),
        "2400 rpm: up {:.3e} m, down {:.3e} m",
        ptp(0, 1),
        ptp(1, 1)
    );
    let r = ptp(1, 0) / ptp(0, 0);
    assert!(
        (0.9..1.1).contains(&r),
        "2300 rpm: up and down differ by {r}"
    );

    let sweep = SweepConfig {
        speeds_rpm: vec![2300.0, 2400.0, 2500.0],
        settle_s: default_transient_s(&m),
        record_s: 0.5,
        max_freq_hz: 1000.0,
        threads: 2,
    };
    let (up, down) =
        run_both_directions(&m, &sweep, &|_, _| {}, &AtomicBool::new(false)).expect("sweeps");
    let (u, d) = (
        up.points[1].amplitude_at_bpf_m.x,
        down.points[1].amplitude_at_bpf_m.x,
    );
    assert!(
        d > 2.0 * u,
        "amplitude at the BPF at 2400 rpm: up {u:e}, down {d:e}"
    );
}

/// Stribeck (1901): with zero clearance the most loaded ball carries Q_max = F_r · Z / Σ
/// cos^{5/2} ψ_j over the loaded half (Hertz's 3/2 law, a ball under the load). For Z = 10,
/// ψ = 0, ±36°, ±72°: Z/Σ = 4.379, the "Stribeck constant" 4.37 of the textbooks. The static
/// equilibrium reproduces it to 0.1 % (Newton's tolerance is far finer; 0.1 % allows for the
/// rounding of the published constant's derivation, not of ours).
#[test]
fn stribeck_ratio_at_zero_clearance() {
    let m = model(&[]);
    let ([x, y], _) = ballpass::physics::modal::static_equilibrium(&m, 0.0).expect("eq");
    let sim = ballpass::physics::Simulation::with_displacement(Arc::clone(&m), x, y);
    let q_max = sim
        .ball_contacts()
        .iter()
        .map(|c| c.load_n)
        .fold(0.0, f64::max);
    let fr = 0.61458 * 9.81;
    let ratio = 10.0 * q_max / fr;
    let sum: f64 = [0.0f64, 36.0, -36.0, 72.0, -72.0]
        .iter()
        .map(|d| d.to_radians().cos().powf(2.5))
        .sum();
    let exact = 10.0 / sum;
    assert!((exact - 4.379).abs() < 1e-3, "{exact}");
    assert!(
        (ratio - exact).abs() < 1e-3 * exact,
        "Z Q_max / F_r = {ratio}, Stribeck {exact}"
    );
    assert!((ratio - 4.37).abs() < 0.01 * 4.37);
}

/// An unbalance m e is a force m e ω² rotating at the shaft speed: well below the natural
/// frequencies (1×, 50.8 Hz at 3050 rpm, against f_x ≈ 212 Hz and f_y 153–179 Hz over a ball
/// pass) the shaft answers with the linearised amplitude F / (k̄ − M ω²) in each direction,
/// k̄ the stiffness averaged over a ball-pass period (the 1× response is four times slower than
/// the ball pass, so it sees the mean of the varying stiffness — the y stiffness varies by 27 %
/// over a ball pass, the x stiffness by 0.3 %). 3 % covers the averaging's neglected terms,
/// O((Δk/k̄)² (ω/Ω_BPF)²) ≈ 0.5 %, and the light damping (ζ ≈ 2 %, off resonance).
#[test]
fn unbalance_gives_the_linearised_one_times_response() {
    let me = 2e-6;
    let m = model(&["shaft.unbalance_kg_m=2e-6"]);
    let rpm = 3050.0;
    let w = rpm * std::f64::consts::TAU / 60.0;
    let rec = ballpass::analysis::steady_record(
        &m,
        rpm,
        0.5,
        1.0,
        ballpass::analysis::RecordSpec::displacement(1000.0),
        None,
    )
    .expect("record");
    // The mean stiffness over one ball spacing of cage rotation, from the linearised modes.
    let samples = 32;
    let mut k = [0.0f64; 2];
    for i in 0..samples {
        let cage = std::f64::consts::TAU / 10.0 * i as f64 / samples as f64;
        let p = ballpass::physics::modal::analyse_at(&m, cage).expect("modal");
        let f = p.natural_frequencies_hz;
        for (kk, fh) in k.iter_mut().zip([f.x, f.y]) {
            let wn = std::f64::consts::TAU * fh;
            *kk += 0.61458 * wn * wn / samples as f64;
        }
    }
    for (sig, kbar, axis) in [(&rec.x_m, k[0], "x"), (&rec.y_m, k[1], "y")] {
        let a = ballpass::analysis::spectrum::amplitude_at(
            sig,
            rec.dt_s,
            w / std::f64::consts::TAU,
            ballpass::analysis::spectrum::Window::Hann,
        );
        let expected = me * w * w / (kbar - 0.61458 * w * w);
        assert!(
            (a - expected).abs() < 0.03 * expected,
            "{axis}: 1× amplitude {a:e} m against {expected:e} m"
        );
    }
}

/// An unbalance that, with the static load, would push a ball past the contact limit at the
/// scenario's speed is refused, naming the key and what to change.
#[test]
fn an_excessive_unbalance_is_refused_naming_the_key() {
    let out = ballpass(&[
        "modal",
        "--set",
        "shaft.unbalance_kg_m=5e-3",
        "--set",
        "operation.shaft_speed_rpm=6000",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("shaft.unbalance_kg_m") && err.contains("m e ω²"),
        "{err}"
    );
}

/// `ballpass poincare --json`: the class, λ₁ and the points.
#[test]
fn poincare_command_reports_class_and_exponent() {
    let out = ballpass(&["poincare", "--rpm", "3050", "--periods", "60", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["periodicity"], "period-1");
    assert_eq!(v["period"], 1);
    assert_eq!(v["points"].as_array().map(Vec::len), Some(60));
    let l = v["lyapunov"]["exponent_per_s"].as_f64().expect("λ");
    // Theory: with the damping c·I on the mass M, x = e^{−ct/2M} y turns the variational
    // equations about a stable periodic orbit into an undamped Hill system, whose exponents
    // have zero real part: every Floquet exponent is −c/(2M) exactly (−24.41 1/s here). The
    // Benettin estimate over 60 periods differs by the perturbation norm's swing within a
    // period over the record's length; 2 % covers it (measured 0.27 %).
    let s = ballpass::scenario::Scenario::from_preset("6203-polymer-hybrid", &[]).expect("preset");
    let sh = &s.assembly.shaft;
    let theory = -(sh.damping_n_s_per_m + sh.support_damping_n_s_per_m) / (2.0 * sh.mass_kg);
    assert!(
        (l / theory - 1.0).abs() < 0.02,
        "λ₁ = {l}, −c/(2M) = {theory}"
    );
}

/// `ballpass bifurcation --png`: both branches' colours are drawn, and the CSV holds both
/// directions; a bad key is a usage error naming the flag.
#[test]
fn bifurcation_command_draws_both_branches() {
    let dir = std::env::temp_dir().join(format!("ballpass-bif-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let (png, csv) = (dir.join("b.png"), dir.join("b.csv"));
    let args = [
        "bifurcation",
        "--from",
        "2300",
        "--to",
        "2500",
        "--steps",
        "3",
        "--periods",
        "24",
        "--png",
        png.to_str().expect("utf-8"),
        "--out",
        csv.to_str().expect("utf-8"),
    ];
    let out = ballpass_loose(&args);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("up:") && text.contains("down:"), "{text}");
    let rows = std::fs::read_to_string(&csv).expect("csv");
    assert!(
        rows.lines().any(|l| l.starts_with("up,")) && rows.lines().any(|l| l.starts_with("down,"))
    );
    let img = image::open(&png).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (1280, 720));
    let near = |c: [u8; 3]| pixels_near(&img, c, 12);
    // The up branch in the x colour, the down branch in the y colour.
    assert!(
        near([80, 170, 255]) > 50,
        "up points: {}",
        near([80, 170, 255])
    );
    assert!(
        near([255, 150, 60]) > 50,
        "down points: {}",
        near([255, 150, 60])
    );
    let bad = ballpass(&[
        "bifurcation",
        "--param",
        "shaft.nothing",
        "--from",
        "1",
        "--to",
        "2",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--param"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `ballpass sweep --direction both --png`: the resonance curves of both continuation runs,
/// the up run in the x colour and the down run in the y colour, each drawn (inside the
/// hysteresis band at 2400 rpm they part: a lost line would leave only its legend dot, under
/// 30 pixels); an output path in a missing folder is refused before any work.
#[test]
fn sweep_png_draws_the_up_and_the_down_run() {
    let dir = std::env::temp_dir().join(format!("ballpass-sweep-png-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let png = dir.join("s.png");
    let args = [
        "sweep",
        "--direction",
        "both",
        "--from",
        "2300",
        "--to",
        "2500",
        "--step",
        "100",
        "--png",
        png.to_str().expect("utf-8"),
    ];
    let out = ballpass_loose(&args);
    assert!(String::from_utf8_lossy(&out.stdout).contains("up and down differ"));
    let img = image::open(&png).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (1280, 720));
    let near = |c: [u8; 3]| pixels_near(&img, c, 12);
    assert!(near([80, 170, 255]) > 150, "up: {}", near([80, 170, 255]));
    assert!(near([255, 150, 60]) > 150, "down: {}", near([255, 150, 60]));
    let missing = dir.join("missing").join("s.png");
    let bad = ballpass(&["sweep", "--png", missing.to_str().expect("utf-8")]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--png"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `ballpass map --lyapunov`: on the loose bearing near 3000 rpm (BPF at f_x) with 7–10 µm
/// clearance, a 3 × 4 map without λ₁ leaves most points "aperiodic" (9 measured); with it none
/// is left so: each carries λ₁ and its class follows λ₁T as the documented criterion says,
/// and this window has chaotic points (λ₁T 0.015–0.037 measured).
#[test]
fn map_lyapunov_splits_the_aperiodic_points() {
    let dir = std::env::temp_dir().join(format!("ballpass-map-l-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let run = |lyapunov: bool| {
        let csv = dir.join(format!("m{lyapunov}.csv"));
        let mut args = vec![
            "map",
            "--x",
            "operation.shaft_speed_rpm",
            "--from",
            "2960",
            "--to",
            "3020",
            "--nx",
            "3",
            "--y",
            "geometry.radial_clearance_m",
            "--from",
            "7e-6",
            "--to",
            "1e-5",
            "--ny",
            "4",
            "--settle",
            "2.5",
            "--record",
            "0.5",
            "--set",
            "shaft.damping_n_s_per_m=4",
            "--out",
        ];
        let path = csv.to_str().expect("utf-8").to_string();
        args.push(&path);
        if lyapunov {
            args.push("--lyapunov");
        }
        let out = ballpass(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&csv).expect("csv");
        text.lines()
            .skip(1)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (f[6].to_string(), f[7].parse::<f64>().ok())
            })
            .collect::<Vec<_>>()
    };
    let plain = run(false);
    assert_eq!(plain.len(), 12);
    // Coverage, not a physics figure: the split below is checked point by point against λ₁'s
    // criterion, and needs aperiodic points to check (9 of 12 measured; at least 5 keeps the
    // window in the regime it was chosen for).
    let aperiodic = plain.iter().filter(|(c, _)| c == "aperiodic").count();
    assert!(aperiodic >= 5, "{plain:?}");
    assert!(plain.iter().all(|(_, l)| l.is_none()));
    let split = run(true);
    assert!(split.iter().all(|(c, _)| c != "aperiodic"), "{split:?}");
    for ((c0, _), (c, l)) in plain.iter().zip(&split) {
        if c0 == "aperiodic" {
            let l = l.expect("λ₁ of an aperiodic point");
            // The criterion (poincare::classify): chaotic needs λ₁T > 0.01 over the run (and
            // its second half), converging λ₁T < −0.01, quasi-periodic neither; a point whose
            // longer run found a period keeps λ₁ beside its period.
            match c.as_str() {
                "chaotic" => assert!(l > 0.01, "{c} {l}"),
                "converging" => assert!(l < -0.01, "{c} {l}"),
                "quasi-periodic" => assert!(l >= -0.01, "{c} {l}"),
                _ => assert!(c.starts_with("period-"), "{c}"),
            }
        } else {
            assert_eq!(c0, c, "a periodic point keeps its class");
            assert!(l.is_none());
        }
    }
    assert!(split.iter().any(|(c, _)| c == "chaotic"), "{split:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `ballpass map`: a small speed–clearance map finds the period-2 tongue of the loose
/// bearing, and its PNG holds the heat map's colours and the classes' legend; the CSV has
/// every grid point.
#[test]
fn map_command_finds_the_period_2_tongue() {
    let dir = std::env::temp_dir().join(format!("ballpass-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let (png, csv) = (dir.join("m.png"), dir.join("m.csv"));
    let out = ballpass(&[
        "map",
        "--x",
        "operation.shaft_speed_rpm",
        "--from",
        "2300",
        "--to",
        "3300",
        "--nx",
        "6",
        "--y",
        "geometry.radial_clearance_m",
        "--from",
        "0",
        "--to",
        "20e-6",
        "--ny",
        "3",
        "--settle",
        "2.5",
        "--record",
        "0.3",
        "--set",
        "shaft.damping_n_s_per_m=4",
        "--png",
        png.to_str().expect("utf-8"),
        "--out",
        csv.to_str().expect("utf-8"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = std::fs::read_to_string(&csv).expect("csv");
    let lines: Vec<&str> = rows.lines().skip(1).collect();
    assert_eq!(lines.len(), 18);
    // Zero clearance: period-1 everywhere; 20 µm at 2300 rpm: period-2.
    for l in &lines {
        let f: Vec<&str> = l.split(',').collect();
        let (rpm, c): (f64, f64) = (f[0].parse().expect("x"), f[1].parse().expect("y"));
        if c == 0.0 {
            assert_eq!(f[6], "period-1", "{l}");
        }
        if c > 19e-6 && (rpm - 2300.0).abs() < 1.0 {
            assert_eq!(f[6], "period-2", "{l}");
        }
    }
    let img = image::open(&png).expect("png").to_rgba8();
    let count = |c: [u8; 3]| pixels_near(&img, c, 6);
    // Period-1 and period-2 cells (and their legend swatches).
    assert!(
        count([40, 70, 160]) > 2000,
        "period-1 pixels {}",
        count([40, 70, 160])
    );
    assert!(
        count([60, 170, 90]) > 500,
        "period-2 pixels {}",
        count([60, 170, 90])
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A whole-number value reaches an integer key as an integer (a parameter space over the ball
/// count builds 9-ball models, where "9e0" was refused as not a whole number).
#[test]
fn integer_keys_take_whole_values() {
    let file = ScenarioFile::from_preset("6203-polymer-hybrid", &[]).expect("file");
    let space = ParamSpace::new(file, "test").expect("space");
    let z = ParamKey::Scenario(Key::BallCount);
    let (m, rpm) = space.at(&[(z, 9.0)]).expect("9 balls");
    assert_eq!(m.ball_count, 9);
    assert_eq!(rpm, 3050.0);
    let e = space.at(&[(z, 8.5)]).expect_err("8.5 balls");
    assert!(
        e.to_string()
            .contains("geometry.ball_count = 8.5: must be a whole number"),
        "{e}"
    );
    let (m, _) = space
        .at(&[(ParamKey::Scenario(Key::RadialClearanceM), 5e-6)])
        .expect("clearance");
    assert_eq!(m.clearance_m, 5e-6);
    // A value out of range is refused by the validator, naming the key.
    let e = space
        .at(&[(ParamKey::Scenario(Key::RadialClearanceM), 1.0)])
        .expect_err("a metre of clearance");
    assert!(e.to_string().contains("geometry.radial_clearance_m"), "{e}");
    // A defect the scenario does not have is refused with the index to add.
    let e = space
        .at(&[(
            ParamKey::Defect {
                index: 0,
                key: DefectKey::DepthM,
            },
            1e-5,
        )])
        .expect_err("no defect");
    assert!(e.to_string().contains("defect.0.depth_m"), "{e}");
}

/// `ballpass orbit`: on the loose bearing at 2400 rpm the period-1 orbit is solved for although
/// no simulation settles on it, and called unstable by a real multiplier below −1 (a period
/// doubling: the text says to try period 2); the period-2 orbit is stable, its peak-to-peak in y
/// the 11 µm of the up branch above. Refusals name the flag or the cause (an unbalance with no
/// common period); an outer-race defect on a still race has its orbit of one ball pass.
#[test]
fn orbit_command_finds_the_doubled_orbit() {
    let one = ballpass_loose(&["orbit", "--rpm", "2400", "--transient", "0", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&one.stdout).expect("json");
    assert_eq!(v["stable"], false);
    let mu = &v["multipliers"][0];
    assert!(mu[0].as_f64().expect("re") < -1.0, "{mu}");
    assert!(mu[1].as_f64().expect("im").abs() < 1e-9, "{mu}");
    let text = ballpass_loose(&["orbit", "--rpm", "2400", "--transient", "0"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("period doubling") && text.contains("--period 2"),
        "{text}"
    );
    let two = ballpass_loose(&[
        "orbit",
        "--rpm",
        "2400",
        "--period",
        "2",
        "--transient",
        "4",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&two.stdout).expect("json");
    assert_eq!(v["stable"], true, "{}", v["multipliers"]);
    assert_eq!(v["period"], 2);
    let ptp = v["peak_to_peak_m"][1].as_f64().expect("ptp");
    assert!((9e-6..13e-6).contains(&ptp), "{ptp}");
    let bad = ballpass(&["orbit", "--period", "0"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--period"));
    // An unbalance on the seed's pitch circle has no common period with the ball pass.
    let bad = ballpass(&["--set", "shaft.unbalance_kg_m=1e-5", "orbit"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("no common period") && err.contains("unbalance"),
        "{err}"
    );
    // An outer-race defect on a still race repeats every ball pass.
    let ok = ballpass(&["--preset", "6203-outer-race-fault", "orbit", "--json"]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&ok.stdout).expect("json");
    assert_eq!(v["ball_passes"], 1);
}

/// `ballpass continuation`: the loose bearing's period-2 branch through 2300–2500 rpm has its two
/// folds (2350.5 and 2480.7 rpm measured; the library test places them against brute force), a
/// stable, an unstable and a stable stretch; the CSV has every point; a bad key is refused by
/// name before any work.
#[test]
fn continuation_command_follows_the_hysteresis_branch() {
    let dir = std::env::temp_dir().join(format!("ballpass-cont-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let csv = dir.join("b.csv");
    let path = csv.to_str().expect("utf-8").to_string();
    let out = ballpass_loose(&[
        "continuation",
        "--from",
        "2300",
        "--to",
        "2500",
        "--period",
        "2",
        "--transient",
        "4",
        "--json",
        "--out",
        &path,
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let folds: Vec<f64> = v["bifurcations"]
        .as_array()
        .expect("bifurcations")
        .iter()
        .filter(|b| b["kind"] == "fold")
        .map(|b| b["value"].as_f64().expect("value"))
        .collect();
    assert_eq!(folds.len(), 2, "{}", v["bifurcations"]);
    assert!(
        folds.iter().any(|f| (2340.0..2360.0).contains(f)),
        "{folds:?}"
    );
    assert!(
        folds.iter().any(|f| (2470.0..2490.0).contains(f)),
        "{folds:?}"
    );
    let points = v["points"].as_array().expect("points");
    let stable: Vec<bool> = points.iter().map(|p| p["stable"] == true).collect();
    assert!(stable[0] && *stable.last().expect("last"));
    assert!(stable.iter().any(|s| !s));
    for p in points {
        assert!(p["multipliers"].as_array().expect("μ").len() == 4);
        assert_eq!(p["period"], 2);
    }
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(text.lines().count(), points.len() + 1);
    assert!(text.starts_with("value,amplitude_at_bpf_x_m"));
    let bad = ballpass(&[
        "continuation",
        "--param",
        "shaft.nonsense",
        "--from",
        "1",
        "--to",
        "2",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("shaft.nonsense"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `ballpass continuation --switch`: at the loose bearing's period doubling near 2217 rpm the
/// period-2 branch is switched onto and followed to the range's end, in the JSON's `switched`
/// (its doubling's value, the parent's period, its points of period 2, stable next to the
/// doubling), and the text says so.
#[test]
fn continuation_switches_onto_the_period_doubled_branch() {
    let args = [
        "continuation",
        "--from",
        "2100",
        "--to",
        "2400",
        "--transient",
        "4",
        "--switch",
    ];
    let out = ballpass_loose(&[&args[..], &["--json"]].concat());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let sw = v["switched"].as_array().expect("switched");
    assert_eq!(sw.len(), 1, "{}", v["switched"]);
    let at = sw[0]["at"].as_f64().expect("at");
    assert!((2210.0..2225.0).contains(&at), "{at}");
    assert_eq!(sw[0]["parent_period"], 1);
    let points = sw[0]["points"].as_array().expect("points");
    assert!(points.len() > 5);
    assert!(points.iter().all(|p| p["period"] == 2));
    assert_eq!(points[0]["stable"], true);
    assert!(points[0]["value"].as_f64().unwrap() > at);
    assert_eq!(sw[0]["stopped"], "the end of the range");
    let png = std::env::temp_dir().join(format!("ballpass-switch-{}.png", std::process::id()));
    let png_arg = png.to_str().expect("utf-8").to_string();
    let text = ballpass_loose(&[&args[..], &["--png", &png_arg]].concat());
    let t = String::from_utf8_lossy(&text.stdout);
    assert!(
        t.contains("switched at operation.shaft_speed_rpm = 22")
            && t.contains("the period-2 branch"),
        "{t}"
    );
    // The figure: 1280×720 with the period-1 branch in the up colour (blue) and the switched
    // one in the compare colour (orange), each over more than 300 pixels.
    let img = image::open(&png).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (1280, 720));
    let near = |c: &image::Rgba<u8>, t: [i32; 3]| (0..3).all(|k| (c[k] as i32 - t[k]).abs() < 30);
    let blue = img.pixels().filter(|c| near(c, [80, 170, 255])).count();
    let orange = img.pixels().filter(|c| near(c, [235, 170, 60])).count();
    assert!(
        blue > 300 && orange > 300,
        "blue {blue}, orange {orange} pixels"
    );
    std::fs::remove_file(&png).ok();
}
