//! Projector sizes: the app's real panels laid out by egui at the sizes a classroom
//! uses — 1280×720, 1366×768 and 1920×1080 pixels, each at UI scale 1 and 1.5 — and checked
//! through egui's own layout (the AccessKit tree egui_kittest reads, widget rects in points):
//!
//! - every control and value of the left panel lies inside the panel's width, clear of its
//!   scroll bar (nothing clipped at the right edge);
//! - every one of them can be brought into view by scrolling the panel (mouse-wheel events over
//!   it, as a user does) and then lies inside the panel's height;
//! - the same for the spectrum's and the waterfall's controls in the right panel;
//! - nothing in the bottom panel (time signal, orbit, contact table) runs past its width;
//! - the labels of the spectrum's and the waterfall's lines never overlap, on the faulty presets
//!   (where BPFO, BPFI and 2·BSF lie a few pixels apart), and lie inside their plot.

use ballpass::app::controller::Controller;
use ballpass::scenario::ScenarioFile;
use ballpass::ui::{PlotCache, SPECTRUM_LABELS, UiState, WATERFALL_LABELS, labels, layout_ids};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::NodeT;

type Ctx = (Controller, PlotCache);

/// The six classroom size/scale pairs: window pixels and UI scale (pixels per point).
const SIZES: [([f32; 2], f32); 6] = [
    ([1280.0, 720.0], 1.0),
    ([1280.0, 720.0], 1.5),
    ([1366.0, 768.0], 1.0),
    ([1366.0, 768.0], 1.5),
    ([1920.0, 1080.0], 1.0),
    ([1920.0, 1080.0], 1.5),
];

/// Width the solid scroll bar takes at the panel's right edge, with its inner margin (egui's
/// `ScrollStyle::solid`: bar 6 + margin 4, points). Content under it would be hidden by it.
const BAR_PT: f32 = 10.0;

fn harness(size_px: [f32; 2], scale: f32, preset: &str) -> Harness<'static, Ctx> {
    let mut state = UiState {
        preset: preset.to_string(),
        scenario: ScenarioFile::from_preset(preset, &[]).expect("preset"),
        ..UiState::default()
    };
    state.ui_scale = scale;
    let ctrl = Controller::new(state, false);
    let mut h = Harness::builder()
        .with_size(egui::vec2(size_px[0] / scale, size_px[1] / scale))
        .with_pixels_per_point(scale)
        .build_ui_state(
            |ui, c: &mut Ctx| c.0.ui(ui, &mut c.1, None),
            (ctrl, PlotCache::default()),
        );
    // Half a second of simulation, so that the spectrum (and its labels) is shown.
    for _ in 0..12 {
        h.state_mut().0.tick(0.05);
    }
    h.run_steps(3);
    h
}

fn recorded<T: Clone + Send + Sync + 'static>(h: &Harness<'static, Ctx>, key: &str) -> T {
    h.ctx
        .data(|d| d.get_temp::<T>(egui::Id::unique(key)))
        .unwrap_or_else(|| panic!("{key} was recorded"))
}

/// A widget the user reads or works (not a container), with its AccessKit id, role, name and
/// rect (points).
#[derive(Debug, Clone)]
struct Widget {
    id: String,
    role: Role,
    name: String,
    value: String,
    rect: egui::Rect,
}

impl Widget {
    /// What names it in a message: its label, or its text.
    fn text(&self) -> String {
        format!(
            "{}{}",
            self.name,
            if self.name.is_empty() {
                &self.value
            } else {
                ""
            }
        )
    }
}

fn widgets(h: &Harness<'static, Ctx>) -> Vec<Widget> {
    h.root()
        .children_recursive()
        .filter_map(|n| {
            let a = n.accesskit_node();
            let role = a.role();
            let shown = matches!(
                role,
                Role::Button
                    | Role::Slider
                    | Role::ComboBox
                    | Role::TextInput
                    | Role::SpinButton
                    | Role::CheckBox
                    | Role::Label
                    | Role::ProgressIndicator
                    | Role::Tab
                    | Role::RadioButton
            );
            (shown && a.bounding_box().is_some()).then(|| Widget {
                id: format!("{:?}", a.id()),
                role,
                name: a.label().unwrap_or_default(),
                value: a.value().unwrap_or_default(),
                rect: n.rect(),
            })
        })
        .collect()
}

/// Widgets that belong to `panel`: their left edge is inside it (a widget cut at the right
/// edge still starts inside), below its top.
fn in_panel(all: &[Widget], panel: egui::Rect) -> Vec<Widget> {
    all.iter()
        .filter(|w| {
            w.rect.min.x >= panel.min.x - 0.5
                && w.rect.min.x < panel.max.x
                && w.rect.min.y >= panel.min.y - 0.5
        })
        .cloned()
        .collect()
}

/// Scrolls each widget of `panel` into view and checks that it then lies inside the panel.
fn check_reachable(h: &mut Harness<'static, Ctx>, panel_key: &str, what: &str, min_count: usize) {
    let panel: egui::Rect = recorded(h, panel_key);
    let list = in_panel(&widgets(h), panel);
    assert!(
        list.len() >= min_count,
        "{what}: {} widgets found, expected at least {min_count}: {list:#?}",
        list.len()
    );
    for w in &list {
        assert!(
            w.rect.max.x <= panel.max.x - BAR_PT + 0.5,
            "{what}: {:?} \"{}\" ends at x = {:.1}, past the panel's usable width (right edge \
             {:.1}, scroll bar {BAR_PT})",
            w.role,
            w.text(),
            w.rect.max.x,
            panel.max.x
        );
    }
    let mut below = 0;
    for w in &list {
        if w.rect.max.y <= panel.max.y + 0.5 && w.rect.min.y >= panel.min.y - 0.5 {
            continue;
        }
        below += 1;
        // Wheel-scroll the panel (the pointer over it) until the widget is in view. (AccessKit's
        // scroll-into-view does not move an egui 0.37 scroll area under egui_kittest: the
        // request is not consumed, tried on a bare scroll area of buttons.)
        let mut last = w.rect;
        for _ in 0..80 {
            h.event(egui::Event::PointerMoved(panel.center()));
            let down = last.max.y > panel.max.y;
            h.event(egui::Event::MouseWheel {
                unit: egui::MouseWheelUnit::Point,
                delta: egui::vec2(0.0, if down { -60.0 } else { 60.0 }),
                phase: egui::TouchPhase::Move,
                source: egui::MouseWheelSource::Unknown,
                modifiers: egui::Modifiers::NONE,
            });
            h.run_steps(3);
            let Some(now) = widgets(h).into_iter().find(|x| x.id == w.id) else {
                break;
            };
            if now.rect.min.y >= panel.min.y - 0.5 && now.rect.max.y <= panel.max.y + 0.5 {
                break;
            }
            if now.rect == last {
                break; // the scroll area is at its end
            }
            last = now.rect;
        }
        let now = widgets(h)
            .into_iter()
            .find(|x| x.id == w.id)
            .unwrap_or_else(|| panic!("{what}: \"{}\" after scrolling", w.text()));
        assert!(
            now.rect.min.y >= panel.min.y - 0.5 && now.rect.max.y <= panel.max.y + 0.5,
            "{what}: {:?} \"{}\" at y {:.1}–{:.1} after scrolling to it, panel {:.1}–{:.1}",
            w.role,
            w.text(),
            now.rect.min.y,
            now.rect.max.y,
            panel.min.y,
            panel.max.y
        );
    }
    eprintln!(
        "{what}: {} widgets, {below} below the fold reached by scrolling",
        list.len()
    );
}

/// Every control reachable and unclipped at all six sizes, on the preset with the most controls shown (a
/// faulty bearing adds the "defects on" switch and the fault frequencies).
#[test]
fn every_control_is_reachable_and_unclipped_at_classroom_sizes() {
    for (size, scale) in SIZES {
        let what = format!("{}×{} at UI scale {scale}", size[0], size[1]);
        let mut h = harness(size, scale, "6203-inner-race-fault");
        let names: Vec<String> = {
            let panel: egui::Rect = recorded(&h, layout_ids::LEFT_PANEL);
            in_panel(&widgets(&h), panel)
                .into_iter()
                .flat_map(|w| [w.name, w.value])
                .collect()
        };
        // The derived quantities once found hidden are in the panel (reachable is checked
        // below), and so is the screenshot button.
        for needed in [
            "target speed",
            "BPF:",
            "natural freq. f_x:",
            "natural freq. f_y:",
            "critical speeds:",
            "contact stiffness K:",
            "screenshot",
            "defects on",
        ] {
            assert!(
                names.iter().any(|n| n == needed),
                "{what}: no \"{needed}\" in the left panel: {names:?}"
            );
        }
        check_reachable(&mut h, layout_ids::LEFT_PANEL, &format!("{what}, left"), 40);
        check_reachable(
            &mut h,
            layout_ids::RIGHT_PANEL,
            &format!("{what}, right"),
            10,
        );
        let bottom: egui::Rect = recorded(&h, layout_ids::BOTTOM_PANEL);
        let inside: Vec<Widget> = widgets(&h)
            .into_iter()
            .filter(|w| bottom.contains(w.rect.min))
            .collect();
        assert!(inside.len() >= 40, "{what}: bottom panel: {inside:#?}");
        for w in inside {
            assert!(
                w.rect.max.x <= bottom.max.x + 0.5,
                "{what}: bottom panel: {:?} \"{}\" ends at x = {:.1}, past {:.1}",
                w.role,
                w.text(),
                w.rect.max.x,
                bottom.max.x
            );
        }
    }
}

/// Requirement 3: on each faulty preset and at each size, the placed line labels of both plots
/// are clear of each other and inside their plot, and the spectrum shows the fault labels.
#[test]
fn line_labels_never_collide_on_the_faulty_presets() {
    for preset in [
        "6203-outer-race-fault",
        "6203-inner-race-fault",
        "6203-ball-fault",
    ] {
        for (size, scale) in SIZES {
            let what = format!("{preset} at {}×{} ×{scale}", size[0], size[1]);
            let h = harness(size, scale, preset);
            let right: egui::Rect = recorded(&h, layout_ids::RIGHT_PANEL);
            for key in [SPECTRUM_LABELS, WATERFALL_LABELS] {
                let placed: Vec<(String, egui::Rect)> = recorded(&h, key);
                let rects: Vec<egui::Rect> = placed.iter().map(|p| p.1).collect();
                assert!(
                    !labels::any_overlap(&rects),
                    "{what}: overlapping labels in {key}: {placed:?}"
                );
                for (t, r) in &placed {
                    assert!(
                        right.contains_rect(*r),
                        "{what}: label {t} at {r:?} outside the right panel {right:?}"
                    );
                }
                // Labels that must be there, so that "no overlap" is not passed by having none.
                let names: Vec<&str> = placed.iter().map(|p| p.0.as_str()).collect();
                let needed: &[&str] = if key == SPECTRUM_LABELS {
                    &["BPF", "f_x", "f_y", "BPFO", "BPFI", "2·BSF"]
                } else {
                    // The BPF lines, the x mode's frequency and the speed where they cross (3×BPF
                    // gives way where the plot is short).
                    &["BPF", "2×BPF", "f_x = ", "critical speed "]
                };
                for needed in needed {
                    assert!(
                        names
                            .iter()
                            .any(|n| n == needed || needed.ends_with(' ') && n.starts_with(needed)),
                        "{what}: {key} has no {needed} label: {names:?}"
                    );
                }
            }
        }
    }
}

/// Requirement 4: the selector names the running preset, and "custom" after an edit.
#[test]
fn the_selector_names_the_running_preset() {
    let mut h = harness([1280.0, 720.0], 1.0, "6203-inner-race-fault");
    let selector = |h: &Harness<'static, Ctx>| {
        widgets(h)
            .into_iter()
            .find(|w| w.role == Role::ComboBox && w.name.starts_with("A shipped bearing case"))
            .map(|w| w.value)
            .expect("the preset selector")
    };
    assert_eq!(selector(&h), "6203-inner-race-fault");
    h.state_mut().0.state.scenario.shaft.damping_n_s_per_m = 45.0;
    h.state_mut()
        .0
        .handle(ballpass::ui::UiAction::ScenarioEdited);
    h.run_steps(2);
    assert_eq!(selector(&h), "custom");
}
