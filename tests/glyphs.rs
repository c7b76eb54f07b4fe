//! Every text the app draws has its glyphs in the app's fonts (egui's defaults): a character the
//! fonts lack is drawn as a box ("▯"), as "ẍ" once was in the diagnosis window. Two checks:
//! - the texts as drawn: the app's real panels run in egui_kittest on the default preset, on a
//!   faulty one with the diagnosis window open, and at every step of every lesson; every
//!   character of every text shape of each frame is looked up;
//! - the texts that may be drawn: every non-ASCII character in the code (outside comments) of
//!   the app and the core, whose messages the app shows, and in the shipped lessons, presets
//!   and materials, including tooltips that no frame above hovers.

use std::path::{Path, PathBuf};

use ballpass::app::controller::Controller;
use ballpass::ui::{PlotCache, UiAction, UiState};
use egui::{FontFamily, FontId};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

type Ctx = (Controller, PlotCache);

/// The characters of `text` that `family` has no glyph for (whitespace and controls aside).
fn missing(ctx: &egui::Context, family: &FontFamily, text: &str) -> Vec<char> {
    let font = FontId::new(14.0, family.clone());
    ctx.fonts_mut(|f| {
        text.chars()
            .filter(|c| !c.is_whitespace() && !c.is_control())
            .filter(|&c| !f.has_glyph(&font, c))
            .collect()
    })
}

/// The texts of a shape list (text shapes, also inside nested shapes) with their font family.
fn texts(shapes: &[egui::epaint::ClippedShape]) -> Vec<(FontFamily, String)> {
    fn walk(s: &egui::Shape, out: &mut Vec<(FontFamily, String)>) {
        match s {
            egui::Shape::Text(t) => {
                let job = &t.galley.job;
                for sec in &job.sections {
                    let r = sec.byte_range.start.0..sec.byte_range.end.0;
                    let text = job.text.get(r).unwrap_or_default();
                    out.push((sec.format.font_id.family.clone(), text.to_string()));
                }
            }
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for c in shapes {
        walk(&c.shape, &mut out);
    }
    out
}

/// The characters missing from the texts of the harness's last frame, with their text.
fn missing_in_frame(h: &Harness<'static, Ctx>, what: &str) -> Vec<String> {
    let shown = texts(&h.output().shapes);
    assert!(
        shown.len() > 20,
        "{what}: the frame has texts ({})",
        shown.len()
    );
    shown
        .iter()
        .filter_map(|(fam, t)| {
            let m = missing(&h.ctx, fam, t);
            (!m.is_empty()).then(|| format!("{what}: {m:?} in {t:?}"))
        })
        .collect()
}

fn harness(preset: &str) -> Harness<'static, Ctx> {
    let state = UiState {
        scenario: ballpass::scenario::ScenarioFile::from_preset(preset, &[]).expect("preset"),
        preset: preset.into(),
        ..UiState::default()
    };
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(
            |ui, c: &mut Ctx| c.0.ui(ui, &mut c.1, None),
            (Controller::new(state, false), PlotCache::default()),
        )
}

fn run_for(h: &mut Harness<'static, Ctx>, seconds: f64) {
    for _ in 0..(seconds / 0.05).round() as usize {
        h.state_mut().0.tick(0.05);
    }
    h.run_steps(2);
}

#[test]
fn every_drawn_text_has_its_glyphs() {
    let mut bad = Vec::new();
    // The default preset, every section open (their default), spectrum and waterfall drawn.
    let mut h = harness("6203-polymer-hybrid");
    run_for(&mut h, 1.0);
    bad.extend(missing_in_frame(&h, "default preset"));
    // A faulty bearing with the simulated diagnosis window open.
    let mut h = harness("6203-outer-race-fault");
    run_for(&mut h, 0.5);
    h.get_by_label("diagnose the simulation").click();
    h.step();
    for _ in 0..1000 {
        h.state_mut().0.tick(0.01);
        if !h.state().0.diagnosis_running() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    h.run_steps(3);
    assert!(h.state().0.simulated_diagnosis().is_some(), "diagnosed");
    h.get_by_label_contains("Every bearing, healthy or not");
    bad.extend(missing_in_frame(&h, "the diagnosis window"));
    // Every step of every lesson.
    for name in ballpass::scenario::lesson::LESSONS.iter().map(|l| l.0) {
        let lesson = ballpass::scenario::lesson::Lesson::load(name).expect("lesson");
        let mut h = harness("6203-polymer-hybrid");
        h.state_mut()
            .0
            .handle(UiAction::StartLesson(name.to_string()));
        for i in 0..lesson.steps.len() {
            if i > 0 {
                h.state_mut().0.handle(UiAction::LessonStep(1));
            }
            run_for(&mut h, 0.2);
            bad.extend(missing_in_frame(
                &h,
                &format!("lesson {name}, step {}", i + 1),
            ));
        }
    }
    assert!(bad.is_empty(), "missing glyphs:\n{}", bad.join("\n"));
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("a folder").flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs" || x == "toml") {
            out.push(p);
        }
    }
}

/// A line's code: without a `//` comment (unless inside a string) and, in TOML, without a `#`
/// comment line.
fn code_of(line: &str, toml: bool) -> &str {
    let t = line.trim_start();
    if (toml && t.starts_with('#')) || (!toml && t.starts_with("//")) {
        return "";
    }
    if !toml
        && let Some(i) = line.find("//")
        && line[..i].matches('"').count().is_multiple_of(2)
    {
        return &line[..i];
    }
    line
}

#[test]
fn every_character_the_app_may_draw_has_its_glyph() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    for d in [
        "src",
        "crates/ballpass-core/src",
        "assets/lessons",
        "assets/presets",
    ] {
        files(&root.join(d), &mut all);
    }
    all.push(root.join("assets/materials.toml"));
    // What only a terminal shows: the command line and the benchmarks' reports.
    all.retain(|p| {
        let rel = p.strip_prefix(root).unwrap_or(p);
        !(rel.starts_with("src/cli") || rel.starts_with("src/bench"))
    });
    assert!(all.len() > 80, "the sources were found: {}", all.len());
    let ctx = egui::Context::default();
    let _ = ctx.run_ui(egui::RawInput::default(), |_| {});
    let mut bad = Vec::new();
    let mut seen = 0;
    for p in &all {
        let toml = p.extension().is_some_and(|x| x == "toml");
        let text = std::fs::read_to_string(p).expect("read");
        let text = match text.find("#[cfg(test)]") {
            Some(i) if !toml => &text[..i],
            _ => &text[..],
        };
        for (n, line) in text.lines().enumerate() {
            let code = code_of(line, toml);
            let wide: String = code.chars().filter(|c| !c.is_ascii()).collect();
            if wide.is_empty() {
                continue;
            }
            seen += wide.chars().count();
            let m = missing(&ctx, &FontFamily::Proportional, &wide);
            if !m.is_empty() {
                bad.push(format!("{}:{}: {m:?}", p.display(), n + 1));
            }
        }
    }
    assert!(seen > 100, "non-ASCII characters were seen: {seen}");
    assert!(
        bad.is_empty(),
        "characters the app's font lacks:\n{}",
        bad.join("\n")
    );
}

/// The lookup itself tells a missing glyph: "ẍ" (x with a diaeresis) is not in egui's fonts,
/// "δ" is.
#[test]
fn the_lookup_sees_a_missing_glyph() {
    let ctx = egui::Context::default();
    let _ = ctx.run_ui(egui::RawInput::default(), |_| {});
    assert_eq!(
        missing(&ctx, &FontFamily::Proportional, "shaft ẍ, δ/δc"),
        vec!['ẍ']
    );
}
