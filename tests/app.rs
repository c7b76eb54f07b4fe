//! The app's real panels driven with egui_kittest: the speed slider changes the
//! simulation's target and moves the spectrum's strongest line to the new BPF; a full sweep
//! starts and is cancelled; an invalid value is refused. The analysis runs inline here, so
//! simulated time advances only when the test ticks the controller.

use ballpass::app::controller::Controller;
use ballpass::scenario::params::Key;
use ballpass::ui::{PlotCache, UiState};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

#[path = "support/cwru.rs"]
mod cwru;

type Ctx = (Controller, PlotCache);

fn harness() -> Harness<'static, Ctx> {
    let ctrl = Controller::new(UiState::default(), false);
    Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .build_ui_state(
            |ui, c: &mut Ctx| c.0.ui(ui, &mut c.1, None),
            (ctrl, PlotCache::default()),
        )
}

/// Ticks the controller (without drawing) while `busy` says a background job runs, for at
/// most 10 s.
fn wait_while(h: &mut Harness<'static, Ctx>, busy: fn(&Controller) -> bool) {
    for _ in 0..1000 {
        h.state_mut().0.tick(0.01);
        if !busy(&h.state().0) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// Advances the inline analysis and the animation by `seconds` of wall time, in frames.
fn run_for(h: &mut Harness<'static, Ctx>, seconds: f64) {
    let frames = (seconds / 0.05).round() as usize;
    for _ in 0..frames {
        h.state_mut().0.tick(0.05);
    }
    h.step();
}

#[test]
fn slider_sets_the_speed_and_the_spectrum_follows() {
    let mut h = harness();
    h.step();
    run_for(&mut h, 1.0);
    let before = h.state_mut().0.panel_data(None).spectrum.expect("spectrum");
    assert!((before.strongest_x_hz().expect("line") - 212.5).abs() <= 2.0);

    h.get_by_role_and_label(egui::accesskit::Role::Slider, "target speed")
        .set_value_accesskit(2000.0);
    h.step();
    assert_eq!(h.state().0.state.target_rpm(), 2000.0);
    // The simulation holds the target in rad/s: equal to rounding.
    assert!((h.state().0.display().sim().target_shaft_speed_rpm() - 2000.0).abs() < 1e-9);

    // The ramp (4000 rpm/s) takes 0.26 s, then the 0.5 s window fills with the new speed.
    run_for(&mut h, 1.2);
    let after = h.state_mut().0.panel_data(None).spectrum.expect("spectrum");
    assert!((after.rpm - 2000.0).abs() < 1e-6, "speed now {}", after.rpm);
    let bpf = 10.0 * 2000.0 / 60.0 * (1.0 - 4.26 / 25.995) / 2.0;
    let f = after.strongest_x_hz().expect("line");
    assert!(
        (f - bpf).abs() <= 2.0,
        "strongest line {f} Hz, BPF {bpf} Hz"
    );
    // The slider cannot go past its range.
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "target speed")
        .set_value_accesskit(9000.0);
    h.step();
    assert!(h.state().0.state.target_rpm() <= 6000.0);
}

#[test]
fn full_sweep_starts_and_cancels() {
    let mut h = harness();
    h.step();
    h.get_by_label("full sweep").click();
    h.step();
    assert!(h.state().0.sweep_running(), "the sweep started");
    // The UI keeps working while it runs: a progress bar and a cancel button are shown.
    h.step();
    h.get_by_label("cancel").click();
    h.step();
    for _ in 0..200 {
        h.state_mut().0.tick(0.01);
        if !h.state().0.sweep_running() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert!(
        !h.state().0.sweep_running(),
        "the sweep stopped after cancel"
    );
    let data = h.state_mut().0.panel_data(None);
    assert_eq!(data.status.as_deref(), Some("full sweep cancelled"));
    assert!(
        data.waterfall.rows.len() < 5,
        "a cancelled sweep leaves the waterfall alone"
    );
}

#[test]
fn an_invalid_scenario_is_refused_in_the_ui() {
    let dir = std::env::temp_dir().join(format!("ballpass-app-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let bad = dir.join("bad.toml");
    let text = ballpass::scenario::PRESETS[0]
        .1
        .replace("mass_kg = 0.61458", "mass_kg = -1.0");
    assert!(text.contains("mass_kg = -1.0"));
    std::fs::write(&bad, text).expect("write");

    let mut h = harness();
    h.step();
    h.state_mut().0.state.scenario_path = bad.display().to_string();
    h.get_by_label("open").click();
    h.step();
    let err = h.state().0.error().expect("an error is shown").to_string();
    assert!(err.contains("shaft.mass_kg = -1"), "{err}");
    assert!(err.contains("[1e-6, 10000] kg"), "{err}");
    // The running bearing is unchanged.
    assert_eq!(h.state().0.scenario().assembly.shaft.mass_kg, 0.61458);
    // And the message is on screen.
    h.step();
    assert!(h.query_by_label_contains("shaft.mass_kg = -1").is_some());
}

/// Save writes the scenario that runs, speed included (it used to write the preset's
/// speed), and opening that file runs it at that speed.
#[test]
fn save_round_trips_the_running_state() {
    use ballpass::ui::UiAction;
    let dir = std::env::temp_dir().join(format!("ballpass-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("saved.toml");
    let mut h = harness();
    h.step();
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "target speed")
        .set_value_accesskit(2000.0);
    h.step();
    {
        let c = &mut h.state_mut().0;
        c.state.scenario.shaft.mass_kg = 0.7;
        c.handle(UiAction::ScenarioEdited);
        assert_eq!(c.scenario().assembly.shaft.mass_kg, 0.7, "the edit runs");
        c.handle(UiAction::SaveScenario(path.display().to_string()));
        assert!(c.error().is_none(), "{:?}", c.error());
    }
    let saved = ballpass::scenario::Scenario::from_path(&path, &[]).expect("saved file valid");
    assert_eq!(saved.shaft_speed_rpm, 2000.0);
    assert_eq!(saved.assembly.shaft.mass_kg, 0.7);

    // A fresh app opening it runs that speed and mass.
    let mut c = Controller::new(UiState::default(), false);
    c.handle(UiAction::OpenScenario(path.display().to_string()));
    assert!(c.error().is_none(), "{:?}", c.error());
    assert_eq!(c.state.target_rpm(), 2000.0);
    assert!((c.display().sim().target_shaft_speed_rpm() - 2000.0).abs() < 1e-9);
    assert_eq!(c.scenario().assembly.shaft.mass_kg, 0.7);
    // Saving again writes the same scenario.
    let again = dir.join("again.toml");
    c.handle(UiAction::SaveScenario(again.display().to_string()));
    assert_eq!(
        std::fs::read_to_string(&path).expect("a"),
        std::fs::read_to_string(&again).expect("b")
    );
}

/// An edit is carried out with the least work its kind needs: a speed change builds nothing and
/// solves no equilibrium; a mass change builds nothing and solves the static equilibria of the
/// feasibility check (a ball at the bottom, then 13 positions over half a ball pass, each
/// started from its neighbour); a material change builds the model once.
/// Counted with the physics' work counters, analysis inline.
#[test]
fn edits_cost_what_their_kind_needs() {
    use ballpass::physics::counters;
    use ballpass::ui::UiAction;
    let mut c = Controller::new(UiState::default(), false);
    c.tick(0.05);
    let count = |c: &mut Controller, f: &dyn Fn(&mut Controller)| {
        let (b0, e0) = counters::snapshot();
        f(c);
        let (b1, e1) = counters::snapshot();
        (b1 - b0, e1 - e0)
    };
    // Other tests in this binary run in parallel and count too: take the least of a few tries.
    let least = |c: &mut Controller, f: &dyn Fn(&mut Controller)| {
        (0..5).map(|_| count(c, f)).min().expect("tries")
    };
    let speed = least(&mut c, &|c| {
        let rpm = if c.state.target_rpm() == 2000.0 {
            2100.0
        } else {
            2000.0
        };
        c.handle(UiAction::SetTargetRpm(rpm));
    });
    assert_eq!(speed, (0, 0), "speed change: (model builds, equilibria)");
    let mass = least(&mut c, &|c| {
        c.state.scenario.shaft.mass_kg *= 1.001;
        c.handle(UiAction::ScenarioEdited);
    });
    // The static equilibrium with a ball at the bottom (the modal analysis) and the 13 of the
    // feasibility check's scan of a ball pass, which the derived panel's range reuses.
    assert_eq!(mass, (0, 14), "mass change");
    let material = least(&mut c, &|c| {
        let next = if c.state.scenario.materials.ball.to_string() == "Si3N4" {
            "AISI52100"
        } else {
            "Si3N4"
        };
        c.state.scenario.materials.ball = ballpass::scenario::MaterialSpec::Named(next.into());
        c.handle(UiAction::ScenarioEdited);
    });
    assert_eq!(material, (1, 14), "material change");
}

/// A speed off any round grid (given on the command line, typed, or read from a file) is kept
/// as it is: drawing the slider does not snap it (egui's default clamping rounded 1234 rpm to
/// 1230 on the first frame).
#[test]
fn drawing_the_slider_keeps_an_exact_speed() {
    let mut state = UiState::default();
    state.scenario.operation.shaft_speed_rpm = 1234.5;
    let ctrl = Controller::new(state, false);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .build_ui_state(
            |ui, c: &mut Ctx| c.0.ui(ui, &mut c.1, None),
            (ctrl, PlotCache::default()),
        );
    for _ in 0..5 {
        h.step();
    }
    assert_eq!(h.state().0.state.target_rpm(), 1234.5);
    assert!((h.state().0.display().sim().target_shaft_speed_rpm() - 1234.5).abs() < 1e-9);
}

/// A measured record opened in the app: typed into the "Measured record" section
/// and opened with its button, it is compared in the background while the UI keeps drawing;
/// then the window shows both verdicts, and the record's is the literature's (record 105:
/// inner race) beside the running 6205's healthy simulation ("none").
#[test]
fn a_measured_record_opens_beside_the_simulation() {
    let Some(rec) = cwru::record("12k_Drive_End_IR007_0_105.mat") else {
        return;
    };
    let state = UiState {
        scenario: ballpass::scenario::ScenarioFile::from_preset("6205-2rs-steel", &[]).unwrap(),
        preset: "6205-2rs-steel".into(),
        measured_path: rec.display().to_string(),
        ..UiState::default()
    };
    let ctrl = Controller::new(state, false);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(
            |ui, c: &mut Ctx| c.0.ui(ui, &mut c.1, None),
            (ctrl, PlotCache::default()),
        );
    h.step();
    // The section sits below the fold of the left panel's scroll area (tests/layout.rs scrolls
    // to every control): its button is found, and its action handed to the controller.
    h.get_by_label("open record");
    h.state_mut().0.handle(ballpass::ui::UiAction::OpenMeasured);
    h.step();
    assert!(
        h.state().0.measured_running(),
        "the comparison runs in the background: {:?}",
        h.state_mut().0.panel_data(None).error
    );
    let mut frames = 0;
    for _ in 0..600 {
        h.state_mut().0.tick(0.01);
        h.step();
        frames += 1;
        if !h.state().0.measured_running() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(!h.state().0.measured_running(), "done");
    assert!(frames > 1, "the UI drew {frames} frames meanwhile");
    let c = h.state().0.measured().cloned().expect("a comparison");
    assert_eq!(c.measured.diagnosis.verdict, "inner");
    assert_eq!(c.simulated.diagnosis.verdict, "none");
    assert_eq!(c.rpm, 1797.0);
    h.step();
    // The window is up, with its controls.
    h.get_by_label("Measured record beside the simulation");
    h.get_by_label("envelope spectra");
    h.get_by_label("close record");
    h.state_mut()
        .0
        .handle(ballpass::ui::UiAction::CloseMeasured);
    h.step();
    assert!(h.state().0.measured().is_none());
}

/// The "listen" toggle plays: with ALSA's default PCM set to its null device
/// (`tests/support/alsa-null.conf`, set before anything in this process opens ALSA) the stream
/// opens on any machine, the sound runs through a speed change and stops with the toggle; the
/// toggle never blocks the frame. (Underruns are printed, not bounded: the null device asks for
/// samples as fast as the callback returns; the sound's continuity through a speed change is
/// tested on `LiveAudio` itself, in `analysis::audio`.) Without a sound card the toggle says
/// why and switches itself off: `tests/audio.rs`.
#[test]
fn listen_toggle_plays_through_the_null_device() {
    let conf =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/support/alsa-null.conf");
    // SAFETY: no other test of this binary reads the environment or opens ALSA.
    unsafe { std::env::set_var("ALSA_CONFIG_PATH", &conf) };
    let mut c = Controller::new(UiState::default(), false);
    c.state.listen = true;
    let t0 = std::time::Instant::now();
    c.tick(0.01);
    assert!(
        t0.elapsed() < std::time::Duration::from_secs(2),
        "the toggle blocks"
    );
    assert!(
        c.listening(),
        "no sound through the null device: {:?}",
        c.error()
    );
    std::thread::sleep(std::time::Duration::from_millis(250));
    c.state.scenario.operation.shaft_speed_rpm = 2000.0;
    c.handle(ballpass::ui::UiAction::ScenarioEdited);
    c.tick(0.01);
    std::thread::sleep(std::time::Duration::from_millis(250));
    let under = c.listen_underruns().expect("listening");
    eprintln!("listening: {under} underrun callbacks in 0.5 s");
    assert!(
        c.listening(),
        "the sound stopped at the speed change: {:?}",
        c.error()
    );
    c.state.listen = false;
    c.tick(0.01);
    assert!(!c.listening());
    c.tick(0.01);
}

/// The Dynamics section: at the paper's 3050 rpm the live Poincaré section fills and
/// is classified period-1; a bifurcation diagram started from the panel runs in the background
/// with a progress bar, the UI still drawing, and arrives with both branches at every speed.
#[test]
fn dynamics_section_shows_the_live_section_and_a_bifurcation_diagram() {
    let mut h = harness();
    h.step();
    run_for(&mut h, 1.5);
    let data = h.state_mut().0.panel_data(None);
    assert!(
        data.section.len() >= 24,
        "{} section points",
        data.section.len()
    );
    assert_eq!(data.section_class.as_deref(), Some("period-1"));
    // A short diagram: 3 speeds.
    h.state_mut().0.state.bifurcation_from_rpm = 2900.0;
    h.state_mut().0.state.bifurcation_to_rpm = 3100.0;
    h.state_mut().0.state.bifurcation_steps = 3;
    h.step();
    // The button is drawn (below the fold of the left panel); its action is sent directly.
    let _ = h.get_by_label("bifurcation diagram");
    h.state_mut()
        .0
        .handle(ballpass::ui::UiAction::StartBifurcation {
            param: Key::ShaftSpeedRpm,
            from: 2900.0,
            to: 3100.0,
            steps: 3,
        });
    h.step();
    assert!(h.state().0.bifurcation_running(), "started");
    // While it runs the section shows a progress bar and a cancel button.
    let _ = h.get_by_label("cancel");
    for _ in 0..600 {
        h.state_mut().0.tick(0.01);
        h.step();
        if !h.state().0.bifurcation_running() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert!(!h.state().0.bifurcation_running(), "finished");
    let data = h.state_mut().0.panel_data(None);
    let b = data.bifurcation.expect("diagram");
    assert_eq!(b.len(), 2);
    for branch in b.iter() {
        assert_eq!(branch.points.len(), 3);
        assert!(branch.points.iter().all(|p| p.x_m.len() == 48));
    }
    assert_eq!(data.status.as_deref(), Some("bifurcation diagram done"));
}

/// A bifurcation diagram against a key other than the speed: the radial clearance
/// from 0 to 10 µm at the running speed, each value's model built from the running scenario in
/// the background; the diagram's values are the clearances (m), and the running scenario's
/// clearance is the value marked on it.
#[test]
fn a_bifurcation_diagram_varies_any_editor_key() {
    let mut h = harness();
    h.step();
    let key = Key::RadialClearanceM;
    h.state_mut().0.state.bifurcation_param = key;
    h.step();
    let _ = h.get_by_label("against");
    h.state_mut()
        .0
        .handle(ballpass::ui::UiAction::StartBifurcation {
            param: key,
            from: 0.0,
            to: 10e-6,
            steps: 2,
        });
    h.step();
    assert!(h.state().0.bifurcation_running(), "started");
    wait_while(&mut h, Controller::bifurcation_running);
    h.step();
    let data = h.state_mut().0.panel_data(None);
    assert_eq!(data.error, None);
    let b = data.bifurcation.expect("diagram");
    for branch in b.iter() {
        let values: Vec<f64> = branch.points.iter().map(|p| p.value).collect();
        assert_eq!(values, [0.0, 10e-6]);
    }
    assert_eq!(data.bifurcation_param, key);
    let running = ballpass::scenario::ScenarioFile::from_preset("6203-polymer-hybrid", &[])
        .expect("preset")
        .geometry
        .radial_clearance_m;
    assert_eq!(data.bifurcation_mark, Some(running));
    // Two equal values are refused naming the key and its unit (a key that is not one no
    // longer compiles).
    h.state_mut()
        .0
        .handle(ballpass::ui::UiAction::StartBifurcation {
            param: Key::LoadXN,
            from: 5.0,
            to: 5.0,
            steps: 2,
        });
    let data = h.state_mut().0.panel_data(None);
    assert!(
        data.error
            .as_deref()
            .is_some_and(|e| e.contains("shaft.load_x_n from 5 to 5 N")),
        "{:?}",
        data.error
    );
}

/// A full sweep continued up and down: the panel's mode runs both continuations in
/// the background; the waterfall takes the up sweep and the right panel draws both resonance
/// curves (one per direction, every speed).
#[test]
fn a_full_sweep_continued_both_ways_draws_both_resonance_curves() {
    let mut h = harness();
    h.step();
    h.state_mut().0.handle(ballpass::ui::UiAction::StartSweep {
        from_rpm: 2900.0,
        to_rpm: 3100.0,
        step_rpm: 100.0,
        mode: ballpass::ui::SweepMode::Both,
    });
    h.step();
    assert!(h.state().0.sweep_running());
    wait_while(&mut h, Controller::sweep_running);
    h.state_mut().0.tick(0.05);
    h.step();
    let data = h.state_mut().0.panel_data(None);
    let curves = data.sweep_curves.expect("curves");
    let labels: Vec<&str> = curves.iter().map(|(l, _)| l.as_str()).collect();
    assert_eq!(labels, ["continued up", "continued down"]);
    for (_, r) in curves.iter() {
        assert_eq!(r.points.len(), 3);
    }
    assert_eq!(
        data.status
            .as_deref()
            .map(|s| s.starts_with("full sweep done (continued up)")),
        Some(true),
        "{:?}",
        data.status
    );
    assert_eq!(data.waterfall.rows.len(), 3);
    // The waterfall shows one run at a time, the first at the end of the sweep; the run
    // selector under it swaps in the other (the status says which).
    let at = |rows: &[ballpass::analysis::spectrum::SpeedSpectrum], rpm: f64| {
        rows.iter()
            .find(|r| (r.rpm - rpm).abs() < 1e-6)
            .map(|r| r.amplitude_at_bpf_m)
            .expect("speed in the waterfall")
    };
    let (up, down) = (&curves[0].1.points, &curves[1].1.points);
    assert!(
        [2900.0, 3000.0, 3100.0]
            .iter()
            .any(|&rpm| at(up, rpm) != at(down, rpm)),
        "the two runs must differ for this test to tell them apart"
    );
    for rpm in [2900.0, 3000.0, 3100.0] {
        assert_eq!(at(&data.waterfall.rows, rpm), at(up, rpm));
    }
    h.get_by_role_and_label(egui::accesskit::Role::Button, "continued down")
        .click();
    h.step();
    h.state_mut().0.tick(0.05);
    h.step();
    let data = h.state_mut().0.panel_data(None);
    for rpm in [2900.0, 3000.0, 3100.0] {
        assert_eq!(at(&data.waterfall.rows, rpm), at(down, rpm));
    }
    assert_eq!(data.sweep_run_shown, 1);
    assert!(
        data.status
            .as_deref()
            .is_some_and(|s| s.contains("continued down run")),
        "{:?}",
        data.status
    );
}

/// The "diagnose the simulation" button, clicked as a student would: on the healthy seed
/// bearing at 2500 rpm (the lesson "Resonance", step 2) the window says no fault, with the
/// explanation of the varying-compliance lines every bearing has; on the outer-race fault it
/// names the fault.
#[test]
fn the_diagnose_button_tells_health_from_a_fault() {
    for (preset, rpm, want) in [
        ("6203-polymer-hybrid", 2500.0, "none"),
        ("6203-outer-race-fault", 1800.0, "outer"),
    ] {
        let state = UiState {
            scenario: ballpass::scenario::ScenarioFile::from_preset(preset, &[]).unwrap(),
            preset: preset.into(),
            ..UiState::default()
        };
        let mut ctrl = Controller::new(state, false);
        ctrl.handle(ballpass::ui::UiAction::SetTargetRpm(rpm));
        let mut h = Harness::builder()
            .with_size(egui::vec2(1280.0, 800.0))
            .build_ui_state(
                |ui, c: &mut Ctx| c.0.ui(ui, &mut c.1, None),
                (ctrl, PlotCache::default()),
            );
        h.step();
        h.get_by_label("diagnose the simulation").click();
        h.step();
        assert!(h.state().0.diagnosis_running(), "{preset}: the job started");
        wait_while(&mut h, Controller::diagnosis_running);
        let d = h
            .state()
            .0
            .simulated_diagnosis()
            .cloned()
            .expect("the window's diagnosis");
        assert_eq!(
            d.diagnosis.verdict, want,
            "{preset}: {:?}",
            d.diagnosis.scores
        );
        assert!(d.diagnosis.ambiguous_with.is_empty(), "{preset}");
        assert!(d.label.contains("0.05 m/s²"), "{preset}: {}", d.label);
        h.run_steps(2);
        // The window shows the verdict and the explanation.
        let shown = if want == "none" {
            "no fault found"
        } else {
            "outer race fault"
        };
        h.get_by_label(shown);
        h.get_by_label_contains("Every bearing, healthy or not");
    }
}

/// The lab's branch (#27): on the loose bearing (20 µm clearance, 4 N·s/m) the period-1 branch
/// through 2100–2400 rpm is followed in the background from the Dynamics section's action, a
/// progress bar and cancel drawn meanwhile; it arrives with its period doubling near 2217 rpm
/// and the period-2 branch switched onto there, both ready to be drawn over the bifurcation
/// diagram (and, through the speed, the resonance curves); one cancelled says so.
#[test]
fn the_lab_follows_a_branch_of_orbits_in_the_background() {
    let mut h = harness();
    h.step();
    {
        let c = &mut h.state_mut().0;
        c.state.scenario.geometry.radial_clearance_m = 20e-6;
        c.state.scenario.shaft.damping_n_s_per_m = 4.0;
        c.handle(ballpass::ui::UiAction::ScenarioEdited);
    }
    h.step();
    let _ = h.get_by_label("branch");
    let start = ballpass::ui::UiAction::StartContinuation {
        param: Key::ShaftSpeedRpm,
        from: 2100.0,
        to: 2400.0,
        period: 1,
    };
    h.state_mut().0.handle(start.clone());
    h.step();
    assert!(h.state().0.continuation_running(), "started");
    let _ = h.get_by_label("cancel");
    wait_while(&mut h, Controller::continuation_running);
    h.step();
    let data = h.state_mut().0.panel_data(None);
    assert_eq!(data.error, None);
    let (c, key) = data.continuation.clone().expect("a branch");
    assert_eq!(key, Key::ShaftSpeedRpm);
    let pd: Vec<f64> = c
        .branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == "period-doubling")
        .map(|b| b.value)
        .collect();
    assert!(pd.iter().any(|v| (2210.0..2225.0).contains(v)), "{pd:?}");
    assert_eq!(c.switched.len(), pd.len());
    assert!(
        c.switched[0]
            .branch
            .points
            .iter()
            .all(|p| p.orbit.period == 2)
    );
    assert_eq!(ballpass::ui::lab::continued_curves(&data, key).len(), 2);
    assert!(
        data.status
            .as_deref()
            .is_some_and(|s| s.starts_with("branch: ")),
        "{:?}",
        data.status
    );
    // Cancelled, it says so and keeps the last branch.
    h.state_mut().0.handle(start);
    h.state_mut()
        .0
        .handle(ballpass::ui::UiAction::CancelContinuation);
    wait_while(&mut h, Controller::continuation_running);
    let data = h.state_mut().0.panel_data(None);
    assert_eq!(data.status.as_deref(), Some("branch cancelled"));
    assert!(data.continuation.is_some());
}

/// #31: the axial switches in the editor, clicked as a user would. The seed's radial bearing
/// shows none; the preloaded pair shows its mounting and row spacing, turns face to face
/// (several times less stiff in tilt), and shows "free" and "speed
/// effects"; "free" makes z a degree of
/// freedom of the running model; "speed effects" is taken too; a defect then runs with the
/// shaft free, and an edit the validator refuses (a negative mass) is shown, the running
/// bearing kept.
#[test]
fn the_axial_switches_free_the_shaft_along_its_axis() {
    use ballpass::ui::UiAction;
    let mut h = harness();
    h.step();
    assert!(
        h.query_by_label("speed effects").is_none(),
        "the seed has no axial model"
    );
    h.state_mut()
        .0
        .handle(UiAction::LoadPreset("7205-b-pair".into()));
    h.step();
    assert!(!h.state().0.model().axial_freedom);
    // The pair's row spacing in the editor, the preset still named.
    assert!(h.query_by_label("row spacing").is_some());
    assert_eq!(h.state_mut().0.panel_data(None).preset_label, "7205-b-pair");
    let k_db = ballpass::sim::summary::BearingSummary::of(&h.state().0.scenario().assembly)
        .expect("summary")
        .tilting_stiffness_n_m_per_rad;
    // Turned face to face (the mounting's menu edits this field): the same pair, far less
    // stiff in tilt.
    assert!(h.query_by_label("mounting").is_some());
    h.state_mut().0.state.scenario.geometry.arrangement =
        ballpass::bearing::Arrangement::FaceToFace;
    h.state_mut().0.handle(UiAction::ScenarioEdited);
    h.step();
    assert!(h.state().0.error().is_none(), "{:?}", h.state().0.error());
    let a = &h.state().0.scenario().assembly;
    assert_eq!(
        a.geometry.arrangement,
        ballpass::bearing::Arrangement::FaceToFace
    );
    let k_df = ballpass::sim::summary::BearingSummary::of(a)
        .expect("summary")
        .tilting_stiffness_n_m_per_rad;
    assert!(
        k_db > 3.0 * k_df,
        "k_θ back to back {k_db}, face to face {k_df}"
    );
    h.get_by_label("free").click();
    h.step();
    h.step();
    assert!(h.state().0.running_file().operation.axial_freedom);
    assert!(
        h.state().0.model().axial_freedom,
        "the running model is free"
    );
    assert!(h.state().0.error().is_none(), "{:?}", h.state().0.error());
    // The speed effects' switch is taken as well (a rebuild of the model).
    h.get_by_label("speed effects").click();
    h.step();
    h.step();
    assert!(h.state().0.running_file().operation.speed_effects);
    assert!(h.state().0.error().is_none(), "{:?}", h.state().0.error());
    // A defect with the shaft free.
    h.state_mut()
        .0
        .state
        .scenario
        .apply("defect.0.kind=outer")
        .expect("defect");
    h.state_mut().0.handle(UiAction::ScenarioEdited);
    assert!(h.state().0.error().is_none(), "{:?}", h.state().0.error());
    assert_eq!(h.state().0.model().defects.len(), 1);
    assert!(h.state().0.model().axial_freedom);
    run_for(&mut h, 0.5);
    assert!(h.state().0.error().is_none(), "{:?}", h.state().0.error());
    h.state_mut().0.state.scenario.shaft.mass_kg = -1.0;
    h.state_mut().0.handle(UiAction::ScenarioEdited);
    let err = h.state().0.error().expect("refused").to_string();
    assert!(err.contains("shaft.mass_kg"), "{err}");
    assert!(
        h.state().0.model().axial_freedom,
        "the running bearing kept"
    );
}
