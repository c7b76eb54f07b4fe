//! Every shipped lesson walked as a teacher clicks through it: in the app's real
//! panels (egui_kittest), the lesson starts, each step's scenario validates and runs, the panel
//! says "step k of n", each highlighted line is placed in the step's spectrum panel (and an
//! excitation line — the BPF — is a real line of its spectrum), a step's stated verdict is the
//! diagnosis of its simulated sensor signal with the highlighted fault's line standing out,
//! and every step renders headless. Where a step's text gives a number the simulation's is
//! checked too.

use std::sync::Arc;

use ballpass::analysis::jobs::diagnose_simulation;
use ballpass::app::controller::Controller;
use ballpass::frame::Headless;
use ballpass::render::renderer::Msaa;
use ballpass::scenario::lesson::{LESSONS, Lesson};
use ballpass::ui::{PlotCache, SPECTRUM_LABELS, UiAction, UiState};
use egui_kittest::Harness;

type Ctx = (Controller, PlotCache);

fn harness() -> Harness<'static, Ctx> {
    let ctrl = Controller::new(UiState::default(), false);
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(
            |ui, c: &mut Ctx| c.0.ui(ui, &mut c.1, None),
            (ctrl, PlotCache::default()),
        )
}

/// Ticks the inline analysis through `seconds` of simulated time (the live spectrum's window
/// refills after a speed change).
fn run_for(h: &mut Harness<'static, Ctx>, seconds: f64) {
    for _ in 0..(seconds / 0.05).round() as usize {
        h.state_mut().0.tick(0.05);
    }
    h.run_steps(2);
}

/// The local maximum of `amp` nearest `f_hz` (within `tol_hz`) and how far it stands over the
/// spectrum's median.
fn line_prominence(freq: impl Fn(usize) -> f64, amp: &[f64], f_hz: f64, tol_hz: f64) -> f64 {
    let mut sorted = amp.to_vec();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2].max(1e-30);
    (1..amp.len() - 1)
        .filter(|&k| {
            (freq(k) - f_hz).abs() <= tol_hz && amp[k] >= amp[k - 1] && amp[k] >= amp[k + 1]
        })
        .map(|k| amp[k] / median)
        .fold(0.0, f64::max)
}

#[test]
fn every_lesson_step_holds() {
    for (name, _) in LESSONS {
        let lesson = Lesson::load(name).unwrap();
        let mut h = harness();
        h.step();
        h.state_mut()
            .0
            .handle(UiAction::StartLesson(name.to_string()));
        for (i, step) in lesson.steps.iter().enumerate() {
            if i > 0 {
                h.state_mut().0.handle(UiAction::LessonStep(1));
            }
            let at = format!("lesson {name}, step {} ({})", i + 1, step.title);
            assert_eq!(h.state().0.error(), None, "{at}");
            assert_eq!(h.state().0.lesson().map(|(_, k)| k), Some(i), "{at}");
            if let Some(r) = step.rpm {
                assert_eq!(h.state().0.state.target_rpm(), r, "{at}");
            }
            // The step's view ("iso" fell back to the front view once).
            assert!(
                h.state()
                    .0
                    .state
                    .view
                    .label()
                    .starts_with(step.view.as_str()),
                "{at}: view {:?}, the step asks for {}",
                h.state().0.state.view,
                step.view
            );
            run_for(&mut h, 1.2);
            let data = h.state_mut().0.panel_data(None);
            let lv = data.lesson.clone().expect("the lesson panel");
            assert_eq!((lv.step, lv.steps), (i + 1, lesson.steps.len()), "{at}");
            // Highlighted lines: placed in the spectrum panel, labelled "» NAME".
            let placed: Vec<(String, egui::Rect)> = h
                .ctx
                .data(|d| d.get_temp(egui::Id::unique(SPECTRUM_LABELS)))
                .unwrap_or_default();
            let spectrum = data.spectrum.clone().expect("a spectrum");
            let freqs = data.frequencies.expect("frequencies");
            for key in &step.highlight {
                if key == "contacts" {
                    // The contact table is there, with its balls loaded as the static solution
                    // has them: some loaded and some not where it leaves an unloaded zone (the
                    // texts: only the lower half carries the shaft), all where it has none (a
                    // preloaded pair).
                    let loaded = data.contacts.iter().filter(|b| b.load_n > 0.0).count();
                    let (static_loaded, balls) = data
                        .summary
                        .as_ref()
                        .and_then(|s| s.bearing.as_ref())
                        .map(|b| b.loaded_balls)
                        .expect("the bearing summary");
                    assert!(
                        loaded > 0 && (loaded < data.contacts.len()) == (static_loaded < balls),
                        "{at}: {loaded} of {} balls loaded, {static_loaded} of {balls} at rest",
                        data.contacts.len()
                    );
                    continue;
                }
                let label = match key.as_str() {
                    "bpf" => "BPF",
                    "f_x" => "f_x",
                    "f_y" => "f_y",
                    "bpfo" => "BPFO",
                    "bpfi" => "BPFI",
                    "2bsf" => "2·BSF",
                    _ => "FTF",
                };
                assert!(
                    placed.iter().any(|(t, _)| t == &format!("» {label}")),
                    "{at}: {label} is not labelled in the spectrum: {placed:?}"
                );
                if key == "bpf" {
                    // A line of the live spectrum (x or y) at the BPF, far over its median.
                    let f = |k: usize| spectrum.freq_hz(k);
                    let res = spectrum.freq_hz(1);
                    let p = line_prominence(f, &spectrum.x_m, freqs.bpf_hz, res)
                        .max(line_prominence(f, &spectrum.y_m, freqs.bpf_hz, res));
                    assert!(p > 30.0, "{at}: the BPF line stands {p}× over the median");
                }
            }
            // A stated verdict is the simulated diagnosis', and the highlighted fault's line
            // stands out by the verdict threshold.
            if step.diagnose {
                let c = &h.state().0;
                let model = Arc::clone(c.model());
                let d = diagnose_simulation(&model, c.scenario(), c.state.target_rpm(), None)
                    .unwrap()
                    .diagnosis;
                if let Some(v) = &step.verdict {
                    assert_eq!(d.verdict, v, "{at}: scores {:?}", d.scores);
                }
                for key in &step.highlight {
                    let fault = match key.as_str() {
                        "bpfo" => ballpass::analysis::diagnose::Fault::Outer,
                        "bpfi" => ballpass::analysis::diagnose::Fault::Inner,
                        "2bsf" => ballpass::analysis::diagnose::Fault::Ball,
                        _ => continue,
                    };
                    let l = d.line(fault, 1).expect("the fault's line");
                    assert!(l.prominence_db >= d.threshold_db, "{at}: {l:?}");
                }
                // The app's job gives the same (it runs the same function), in the background.
                for _ in 0..1000 {
                    h.state_mut().0.tick(0.01);
                    if !h.state().0.diagnosis_running() {
                        break;
                    }
                    std::thread::sleep(std::time::Duration::from_millis(5));
                }
                let app = h
                    .state()
                    .0
                    .simulated_diagnosis()
                    .cloned()
                    .expect("the window's");
                // The button's job diagnosed the lesson's own scenario at its speed (its label
                // says so) and gives the step's stated verdict (the lesson file's, not the
                // function's own answer again).
                let c = &h.state().0;
                let (name, rpm) = (c.scenario().name.clone(), c.state.target_rpm());
                assert!(
                    app.label.contains(&name) && app.label.contains(&format!("{rpm:.0} rpm")),
                    "{at}: the job diagnosed {:?}, not {name} at {rpm:.0} rpm",
                    app.label
                );
                if let Some(v) = &step.verdict {
                    assert_eq!(&app.diagnosis.verdict, v, "{at}: the app's job");
                }
                h.run_steps(2);
            }
            // It renders headless (panels, the window when there is one): a frame of many
            // colours.
            let size = [1280, 800];
            let mut hl = Headless::new(size, true, Msaa::Off).expect("adapter");
            let data = h.state_mut().0.panel_data(None);
            let mut st = h.state().0.state.clone();
            let _ = hl.render(&mut st, &data).expect("render");
            let px = hl.render(&mut st, &data).expect("render");
            if let Some(dir) = std::env::var_os("BALLPASS_KEEP_RENDERS") {
                let path =
                    std::path::PathBuf::from(dir).join(format!("lesson-{name}-{}.png", i + 1));
                ballpass::export::png::write_png(&path, size, &px).unwrap();
            }
            // What the frame must hold, by colour and place (1280×800): in the 3D view
            // (x 285–845, y 40–570) the outer ring's beige over more than 20 000 pixels and the
            // loaded balls' green over more than 300; in the live spectrum (x 850–1280, y
            // 40–340) the x trace's blue and the y trace's orange over more than 200 each
            // (measured: ring 28 000–86 000, green 600–3 900 without the diagnosis window,
            // blue 320–7 400, orange 320–3 200).
            let in_view = [285, 845, 40, 570];
            let in_spectrum = [850, 1280, 40, 340];
            let ring = census(&px, size, in_view, |r, g, b| {
                r > 200 && g > 195 && b > 170 && r - b > 10 && r - b < 50
            });
            let loaded = census(&px, size, in_view, |r, g, b| {
                g > 140 && g > r + 60 && g > b + 50
            });
            let x_trace = census(&px, size, in_spectrum, |r, g, b| {
                b > 180 && b > r + 80 && g > 100
            });
            let y_trace = census(&px, size, in_spectrum, |r, g, b| {
                r > 200 && g > 90 && g < 190 && b < 110
            });
            // Where the step opened the diagnosis window it lies over the lower half of the
            // view, where the loaded balls are (how much of them shows depends on the cage
            // angle when the job ends: 80–600 pixels seen), so they are required elsewhere.
            let loaded_needed = if step.diagnose { 0 } else { 300 };
            // The y trace is drawn under the x trace: where the two coincide (an isotropic
            // bearing's circular orbit, within 20 % at the strongest x line) it may be hidden.
            let spectrum = data.spectrum.clone().expect("a spectrum");
            let k = (1..spectrum.x_m.len())
                .max_by(|&a, &b| spectrum.x_m[a].total_cmp(&spectrum.x_m[b]))
                .unwrap_or(0);
            let coincide = (spectrum.y_m[k] / spectrum.x_m[k] - 1.0).abs() < 0.2;
            assert!(
                ring > 20_000
                    && loaded >= loaded_needed
                    && x_trace > 200
                    && (y_trace > 200 || coincide),
                "{at}: ring {ring}, loaded balls {loaded}, x trace {x_trace}, y trace {y_trace} pixels"
            );
        }
        // Past the last step "next" stays there; "end lesson" ends it.
        h.state_mut().0.handle(UiAction::LessonStep(1));
        assert_eq!(
            h.state().0.lesson().map(|(_, k)| k),
            Some(lesson.steps.len() - 1)
        );
        h.state_mut().0.handle(UiAction::EndLesson);
        assert!(h.state().0.lesson().is_none());
    }
}

/// Pixels of the RGBA frame `px` (`size`) inside `[x0, x1, y0, y1]` whose colour passes `pred`.
fn census(
    px: &[u8],
    size: [u32; 2],
    [x0, x1, y0, y1]: [u32; 4],
    pred: impl Fn(i32, i32, i32) -> bool,
) -> usize {
    let w = size[0] as usize;
    (y0 as usize..y1 as usize)
        .flat_map(|y| (x0 as usize..x1 as usize).map(move |x| (y * w + x) * 4))
        .filter(|&i| pred(i32::from(px[i]), i32::from(px[i + 1]), i32::from(px[i + 2])))
        .count()
}

/// The numbers the resonance lesson's text states, from the simulation: the y amplitude at the
/// BPF at 2500 rpm about 14 times its 1000 rpm value, the x amplitude at 3050 rpm about 25
/// times, and at 1500 rpm the strongest x line at 2×BPF (the superharmonic resonance). Within
/// 15 % of the stated ratios (1 s records: the amplitudes read at the exact BPF).
#[test]
fn the_resonance_lesson_says_what_the_model_does() {
    use ballpass::analysis::spectrum::{Window, amplitude_at};
    use ballpass::analysis::{RecordSpec, steady_record};
    let s = ballpass::scenario::Scenario::from_preset("6203-polymer-hybrid", &[]).unwrap();
    let model = Arc::new(ballpass::physics::BearingModel::new(&s.assembly).unwrap());
    let at = |rpm: f64, k: f64| {
        let r = steady_record(
            &model,
            rpm,
            0.5,
            1.0,
            RecordSpec::displacement(1000.0),
            None,
        )
        .unwrap();
        let bpf = model.kinematics.frequencies(rpm, 0.0).bpf_hz;
        (
            amplitude_at(&r.x_m, r.dt_s, k * bpf, Window::Hann),
            amplitude_at(&r.y_m, r.dt_s, k * bpf, Window::Hann),
        )
    };
    let (x1000, y1000) = at(1000.0, 1.0);
    let (_, y2500) = at(2500.0, 1.0);
    let (x3050, _) = at(3050.0, 1.0);
    assert!(
        (y2500 / y1000 / 14.0 - 1.0).abs() < 0.15,
        "{}",
        y2500 / y1000
    );
    assert!(
        (x3050 / x1000 / 25.0 - 1.0).abs() < 0.15,
        "{}",
        x3050 / x1000
    );
    let (x1, _) = at(1500.0, 1.0);
    let (x2, _) = at(1500.0, 2.0);
    assert!(x2 > x1, "2×BPF {x2} over BPF {x1} at 1500 rpm");
}

/// Every frequency a lesson's text states, against the textbook kinematics (Harris, contact
/// angle 0, outer race still) computed here from the preset file's D, d_m and Z — not through
/// the program's `Kinematics` — and printed to the text's own decimals: f_c = (f_s/2)(1 − D/d_m),
/// BPF = BPFO = Z f_c, BPFI = Z (f_s − f_c), 2·BSF = (d_m/D) f_s (1 − (D/d_m)²), FTF = f_c.
#[test]
fn the_lessons_figures_are_the_textbook_kinematics() {
    let text_of = |lesson: &str| -> (String, f64, f64, f64) {
        let l = Lesson::load(lesson).unwrap();
        let f = ballpass::scenario::ScenarioFile::from_preset(&l.preset, &[]).unwrap();
        let g = &f.geometry;
        let text: String = l.steps.iter().map(|s| s.text.replace('\n', " ")).collect();
        (
            text,
            g.ball_diameter_m / g.pitch_diameter_m,
            g.ball_count as f64,
            g.pitch_diameter_m / g.ball_diameter_m,
        )
    };
    let has = |text: &str, s: String| assert!(text.contains(&s), "the lesson does not say {s:?}");
    // The ball-pass lesson: the default preset at 1000 and 2000 rpm.
    let (t, gamma, z, _) = text_of("ball-pass");
    let fs = 1000.0 / 60.0;
    let fc = fs / 2.0 * (1.0 - gamma);
    has(&t, format!("f_s = 1000/60 = {fs:.2} Hz"));
    has(&t, format!("f_c = (f_s/2)(1 − D/d_m) = {fc:.2} Hz"));
    has(&t, format!("BPF = {:.2} Hz", z * fc));
    has(&t, format!("BPF = {:.1} Hz", z * fc));
    has(&t, format!("BPF = {:.2} Hz", 2.0 * z * fc));
    has(&t, format!("BPF = {:.2} f_s", z / 2.0 * (1.0 - gamma)));
    // The spalls lesson: the CWRU 6205 at 1797 rpm.
    let (t, gamma, z, ratio) = text_of("spalls");
    let fs = 1797.0 / 60.0;
    let fc = fs / 2.0 * (1.0 - gamma);
    has(
        &t,
        format!("BPFO = Z f_c = {:.1} Hz ({:.3} f_s)", z * fc, z * fc / fs),
    );
    has(
        &t,
        format!(
            "BPFI = Z (f_s − f_c) = {:.1} Hz ({:.3} f_s)",
            z * (fs - fc),
            z * (fs - fc) / fs
        ),
    );
    has(&t, format!("± f_s = ± {fs:.2} Hz"));
    has(
        &t,
        format!("2·BSF = {:.1} Hz", ratio * fs * (1.0 - gamma * gamma)),
    );
    has(&t, format!("FTF = {fc:.1} Hz"));
    // The resonance lesson: the BPF at its speeds, and the speed where the BPF meets f_y.
    let (t, gamma, z, _) = text_of("resonance");
    let bpf = |rpm: f64| z / 2.0 * (1.0 - gamma) * rpm / 60.0;
    has(&t, format!("At 2500 rpm the BPF is {:.1} Hz", bpf(2500.0)));
    has(&t, format!("At 3050 rpm the BPF is {:.1} Hz", bpf(3050.0)));
    has(&t, format!("At 1500 rpm the BPF ({:.1} Hz)", bpf(1500.0)));
    has(&t, format!("2×BPF = {:.0} Hz", 2.0 * bpf(1500.0)));
    has(
        &t,
        format!("{:.0} rpm where the BPF equals 179.3 Hz", 179.3 / bpf(1.0)),
    );
}
