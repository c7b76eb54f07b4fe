//! Headless rendering on the machine's adapter (lavapipe in CI), checked for content: size, a
//! non-blank 3D view, balls where the cage angle puts them, motion between frames, the ball
//! count of another preset, plot pixels in the spectrum panel, and a reference image.
//!
//! Colours are compared in sRGB bytes as the PNG holds them.

use std::path::PathBuf;
use std::sync::Arc;

use ballpass::export::png::write_png;
use ballpass::frame::Headless;
use ballpass::frame::job::ui_state_for;
use ballpass::physics::BearingModel;
use ballpass::render::View;
use ballpass::render::renderer::Msaa;
use ballpass::render::scene::ball_center;
use ballpass::scenario::{Scenario, ScenarioFile};
use ballpass::sim::{LiveSettings, LiveSim, ModalSummary};
use ballpass::ui::{PanelData, UiState};
use ballpass::view::BallColoring;
use glam::Vec2;

#[path = "support/cwru.rs"]
mod cwru;

type Rgba = [u8; 4];

struct Frame {
    size: [u32; 2],
    px: Vec<u8>,
}

impl Frame {
    fn at(&self, x: f32, y: f32) -> Rgba {
        let (x, y) = (x.round() as i64, y.round() as i64);
        if x < 0 || y < 0 || x >= self.size[0] as i64 || y >= self.size[1] as i64 {
            return [0, 0, 0, 0];
        }
        let i = 4 * (y as usize * self.size[0] as usize + x as usize);
        [self.px[i], self.px[i + 1], self.px[i + 2], self.px[i + 3]]
    }
}

fn live(preset: &str, rpm: f64, t: f64) -> (ScenarioFile, LiveSim) {
    let f = ScenarioFile::from_preset(preset, &[format!("operation.shaft_speed_rpm={rpm}")])
        .expect("preset");
    let s = Scenario::from_file(f.clone(), preset).expect("valid");
    let m = Arc::new(BearingModel::new(&s.assembly).expect("model"));
    let mut l =
        LiveSim::at_equilibrium(m, s.shaft_speed_rpm, LiveSettings::default()).expect("live");
    l.advance(t).expect("advance");
    (f, l)
}

/// The panels' data of `live` as a render shows it, with the model's summary (`summary`) or
/// without.
fn panel_data(live: &mut LiveSim, state: &UiState, summary: bool) -> PanelData {
    let m = Arc::clone(live.model());
    let summary = summary.then(|| ModalSummary::compute(&m).expect("summary").with_range(&m));
    PanelData::of_single(
        live,
        Default::default(),
        summary.as_ref(),
        state,
        "6203 polymer hybrid (seed Table 1)",
        "6203-polymer-hybrid",
    )
}

/// Renders the 3D view alone (no MSAA, so pixel tests see hard edges).
fn render_3d(live: &mut LiveSim, state: &mut UiState, size: [u32; 2]) -> (Frame, PanelData) {
    let mut hl =
        Headless::new(size, false, Msaa::Off).expect("adapter: install mesa-vulkan-drivers");
    let data = panel_data(live, state, false);
    let px = hl.render(state, &data).expect("render");
    assert_eq!(px.len(), (size[0] * size[1] * 4) as usize);
    (Frame { size, px }, data)
}

fn is_background(c: Rgba) -> bool {
    // palette::BACKGROUND is (0.075, 0.085, 0.105) → (19, 22, 27) in bytes.
    (c[0] as i32 - 19).abs() < 6 && (c[1] as i32 - 22).abs() < 6 && (c[2] as i32 - 27).abs() < 6
}

/// Loaded balls are green (regime "elastic"); unloaded grey. Lit colours vary, so the tests look
/// at hue: green clearly dominant, or a low-saturation mid grey.
fn is_green(c: Rgba) -> bool {
    c[1] as i32 > c[0] as i32 + 40 && c[1] as i32 > c[2] as i32 + 40
}
fn is_grey_ball(c: Rgba) -> bool {
    let (r, g, b) = (c[0] as i32, c[1] as i32, c[2] as i32);
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    (90..=255).contains(&max) && max - min < 40 && b >= r
}
fn is_orange(c: Rgba) -> bool {
    c[0] as i32 > 120 && c[0] as i32 > c[2] as i32 + 60
}

/// The PNG the CLI writes has the requested size.
#[test]
fn cli_png_has_the_requested_size() {
    let dir = std::env::temp_dir().join(format!("ballpass-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let out = dir.join("f.png");
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args(["render", "--time", "0.2", "--size", "320x200", "--out"])
        .arg(&out)
        .status()
        .expect("run");
    assert!(st.success());
    let img = image::open(&out).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (320, 200));
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args(["render", "--size", "10x10000", "--out"])
        .arg(dir.join("g.png"))
        .output()
        .expect("run");
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--size"));
    assert!(!dir.join("g.png").exists());
}

/// The 3D view is not blank, and every ball is where the cage angle puts it: the projected
/// centre of each ball is ball-coloured, green where the ball is loaded (δ > 0), grey where not.
#[test]
fn balls_appear_where_the_cage_angle_puts_them() {
    let size = [640, 480];
    let (s, mut l) = live("6203-polymer-hybrid", 3050.0, 0.25);
    let mut state = ui_state_for(&s, View::Front, BallColoring::Regime, 40.0);
    // The lines of contact cross the balls' centres (their own test below).
    state.view_options.contact_lines = false;
    let (f, data) = render_3d(&mut l, &mut state, size);
    let non_bg =
        f.px.chunks_exact(4)
            .filter(|c| !is_background([c[0], c[1], c[2], c[3]]))
            .count();
    let frac = non_bg as f64 / (size[0] * size[1]) as f64;
    // The bearing (OD 40 mm) fills 80 % of the height: a disc covering about 37 % of the frame.
    assert!(
        (0.25..0.5).contains(&frac),
        "non-background fraction {frac}"
    );
    let scene = data.scene.expect("scene");
    let contacts = l.contacts();
    let mut loaded = 0;
    for (j, b) in contacts.iter().enumerate() {
        let c = ball_center(&scene, j) + glam::Vec3::new(0.0, 0.0, 0.5 * scene.dims.ball_diameter);
        let p = state
            .camera
            .project(c, Vec2::new(size[0] as f32, size[1] as f32))
            .expect("in front");
        let px = f.at(p.x, p.y);
        if b.load_n > 0.0 {
            loaded += 1;
            assert!(is_green(px), "ball {j} (loaded) at {p}: {px:?}");
        } else {
            assert!(is_grey_ball(px), "ball {j} (unloaded) at {p}: {px:?}");
        }
    }
    assert!(
        (3..=6).contains(&loaded),
        "{loaded} balls loaded under gravity"
    );
}

/// The lines of contact's colour (palette::CONTACT_LINE, a dark navy) as the PNG holds it.
fn is_navy(c: Rgba) -> bool {
    let (r, g, b) = (c[0] as i32, c[1] as i32, c[2] as i32);
    b > r + 20 && b > g + 15 && r.max(g).max(b) < 110
}

/// The load zone's band: towards orange from the ring's cream.
fn is_load_orange(c: Rgba) -> bool {
    c[0] as i32 > 200 && c[0] as i32 > c[2] as i32 + 90
}

/// Each loaded ball's line of contact is drawn over the outer ring, 0.7 D out from the ball's
/// centre along its radius (the line runs 0.8 D either way for α = 0; the ball's edge is at
/// 0.5 D): navy where the ball carries more than half the largest load (the line at least
/// 0.09 D ≈ 4 px thick here), and not where the ball is unloaded. The load zone's band on the
/// outer ring's face is orange under the load (the bottom, gravity) and the ring's own colour
/// on the unloaded top; with the option off, neither is drawn.
#[test]
fn lines_of_contact_and_the_load_zone_are_drawn() {
    let size = [640, 480];
    let (s, mut l) = live("6203-polymer-hybrid", 3050.0, 0.25);
    let mut state = ui_state_for(&s, View::Front, BallColoring::Regime, 40.0);
    let (f, data) = render_3d(&mut l, &mut state, size);
    let scene = data.scene.expect("scene");
    let contacts = l.contacts();
    let max = contacts.iter().map(|b| b.load_n).fold(0.0, f64::max);
    let px = |w: glam::Vec3| {
        let p = state
            .camera
            .project(w, Vec2::new(size[0] as f32, size[1] as f32))
            .expect("in front");
        f.at(p.x, p.y)
    };
    let z = scene.dims.ball_count as f32;
    let (mut lined, mut bare) = (0, 0);
    for (j, b) in contacts.iter().enumerate() {
        let theta = scene.cage_angle_rad + std::f32::consts::TAU * j as f32 / z;
        let radial = ballpass::render::scene::model_direction(theta);
        let c = px(ball_center(&scene, j) + radial * (0.7 * scene.dims.ball_diameter));
        if b.load_n > 0.5 * max {
            lined += 1;
            assert!(is_navy(c), "ball {j} ({:.2} N): {c:?}", b.load_n);
        } else if b.load_n == 0.0 {
            bare += 1;
            assert!(!is_navy(c), "ball {j} (unloaded): {c:?}");
        }
    }
    assert!(lined >= 2 && bare >= 3, "{lined} lined, {bare} bare");
    let d = &scene.dims;
    let r0 = d.outer_land_radius();
    let band = r0 + 0.3 * (0.5 * d.outside_diameter - r0);
    let front = glam::Vec3::new(0.0, 0.0, 0.5 * d.width + 0.05);
    let bottom = px(ballpass::render::scene::model_direction(0.0) * band + front);
    let top = px(ballpass::render::scene::model_direction(std::f32::consts::PI) * band + front);
    assert!(is_load_orange(bottom), "bottom of the band: {bottom:?}");
    assert!(!is_load_orange(top), "top of the ring: {top:?}");
    state.view_options.contact_lines = false;
    let (f, _) = render_3d(&mut l, &mut state, size);
    let p = state
        .camera
        .project(
            ballpass::render::scene::model_direction(0.0) * band + front,
            Vec2::new(size[0] as f32, size[1] as f32),
        )
        .expect("in front");
    let off = f.at(p.x, p.y);
    assert!(!is_load_orange(off), "no band with the option off: {off:?}");
}

/// Counts the balls met going once round the pitch circle in the front view.
fn balls_on_pitch_circle(
    f: &Frame,
    state: &UiState,
    pitch_radius_mm: f32,
    size: [u32; 2],
) -> usize {
    let n = 1440;
    let hits: Vec<bool> = (0..n)
        .map(|i| {
            let a = std::f32::consts::TAU * i as f32 / n as f32;
            let w = glam::Vec3::new(pitch_radius_mm * a.sin(), -pitch_radius_mm * a.cos(), 2.0);
            let p = state
                .camera
                .project(w, Vec2::new(size[0] as f32, size[1] as f32))
                .expect("in front");
            let c = f.at(p.x, p.y);
            (is_green(c) || is_grey_ball(c)) && !is_orange(c)
        })
        .collect();
    // Close gaps narrower than 3° (a highlight or a dark rim inside one ball), then count the
    // runs (cyclic) wider than 8° (a ball spans 25–35° of the pitch circle here; the cage
    // prongs between balls, 15–25°, are orange and split the runs).
    let gap = n / 120;
    let mut closed = hits.clone();
    for i in 0..n {
        if !hits[i] {
            let before = (1..=gap).any(|k| hits[(i + n - k) % n]);
            let after = (1..=gap).any(|k| hits[(i + k) % n]);
            closed[i] = before && after;
        }
    }
    let min_run = n / 45;
    let start = (0..n).find(|&i| !closed[i]).unwrap_or(0);
    let mut runs = 0;
    let mut len = 0;
    for k in 1..=n {
        let i = (start + k) % n;
        if closed[i] {
            len += 1;
        } else {
            if len >= min_run {
                runs += 1;
            }
            len = 0;
        }
    }
    runs
}

/// A preset with another ball count shows that many balls (7 for the 6201, 9 for the 6205,
/// 10 for the default), counted round the pitch circle in the rendered image.
#[test]
fn another_preset_shows_its_ball_count() {
    let size = [640, 480];
    for (preset, z) in [
        ("6201-polymer-hybrid", 7),
        ("6205-polymer-hybrid", 9),
        ("6203-polymer-hybrid", 10),
    ] {
        let (s, mut l) = live(preset, 1000.0, 0.05);
        // No magnification, so the balls sit exactly on the pitch circle.
        let mut state = ui_state_for(&s, View::Front, BallColoring::Regime, 1.0);
        // The lines of contact cross the balls' centres (their own test below).
        state.view_options.contact_lines = false;
        let (f, data) = render_3d(&mut l, &mut state, size);
        let r = 0.5 * data.scene.expect("scene").dims.pitch_diameter;
        let n = balls_on_pitch_circle(&f, &state, r, size);
        assert_eq!(n, z, "{preset}: counted {n} balls");
    }
}

/// Two frames 3 ms apart differ where the balls moved: the cage turns 23° in that time at
/// 3050 rpm (f_cage = 21.25 Hz), so each ball's old centre is no longer ball-coloured… and the
/// pixels near the balls changed while the outer ring did not.
#[test]
fn frames_a_few_milliseconds_apart_differ_where_the_balls_moved() {
    let size = [640, 480];
    let (s, mut l) = live("6203-polymer-hybrid", 3050.0, 0.25);
    let mut state = ui_state_for(&s, View::Front, BallColoring::Regime, 40.0);
    let (f1, d1) = render_3d(&mut l, &mut state, size);
    l.advance(0.003).expect("advance");
    let (f2, d2) = render_3d(&mut l, &mut state, size);
    let (s1, s2) = (d1.scene.expect("1"), d2.scene.expect("2"));
    let turned = (s2.cage_angle_rad - s1.cage_angle_rad).rem_euclid(std::f32::consts::TAU);
    assert!(
        (turned.to_degrees() - 22.95).abs() < 0.1,
        "cage turned {}°",
        turned.to_degrees()
    );
    let sz = Vec2::new(size[0] as f32, size[1] as f32);
    let mut moved = 0;
    for j in 0..s1.dims.ball_count {
        let p1 = state.camera.project(ball_center(&s1, j), sz).expect("p1");
        let p2 = state.camera.project(ball_center(&s2, j), sz).expect("p2");
        assert!(
            (p2 - p1).length() > 20.0,
            "ball {j} moved {} px",
            (p2 - p1).length()
        );
        if f1.at(p1.x, p1.y) != f2.at(p1.x, p1.y) {
            moved += 1;
        }
    }
    assert!(moved >= 8, "only {moved} of 10 ball positions changed");
    // Far from the balls (the outer ring's face) nothing changed.
    let ring = state
        .camera
        .project(glam::Vec3::new(0.0, 18.5, 6.0), sz)
        .expect("ring");
    assert_eq!(f1.at(ring.x, ring.y), f2.at(ring.x, ring.y));
}

/// With the panels, the spectrum panel (top of the right-hand panel) contains plot pixels in
/// the x and y line colours.
#[test]
fn spectrum_panel_has_plot_pixels() {
    let size = [1280, 720];
    let (s, mut l) = live("6203-polymer-hybrid", 3050.0, 0.6);
    let mut state = ui_state_for(&s, View::Front, BallColoring::Regime, 40.0);
    let data = panel_data(&mut l, &state, true);
    let mut hl = Headless::new(size, true, Msaa::Off).expect("adapter");
    let px = hl.render(&mut state, &data).expect("render");
    let f = Frame { size, px };
    let near = |c: Rgba, t: [i32; 3]| {
        (c[0] as i32 - t[0]).abs() < 30
            && (c[1] as i32 - t[1]).abs() < 30
            && (c[2] as i32 - t[2]).abs() < 30
    };
    let (mut xs, mut ys) = (0, 0);
    for y in 40..340 {
        for x in 860..1270 {
            let c = f.at(x as f32, y as f32);
            xs += usize::from(near(c, [80, 170, 255]));
            ys += usize::from(near(c, [255, 150, 60]));
        }
    }
    assert!(
        xs > 100 && ys > 100,
        "x-line pixels {xs}, y-line pixels {ys}"
    );
}

/// What the reference frame must show, checked on every render and before a reference may be
/// rewritten (`UPDATE_SNAPSHOTS`): the outer ring's beige in the 3D view (its extent gives the
/// bearing's centre and outer radius in pixels), the loaded balls' green below the centre and
/// the unloaded balls' grey above it (gravity loads the lower balls), and the x and y traces
/// of the live spectrum (blue, orange) in the right panel. Returns the ring's outer radius, px.
fn reference_content(px: &[u8], size: [u32; 2]) -> Result<f64, String> {
    let (w, h) = (size[0] as usize, size[1] as usize);
    let at = |x: usize, y: usize| -> Rgba {
        let i = 4 * (y * w + x);
        [px[i], px[i + 1], px[i + 2], px[i + 3]]
    };
    let beige = |c: Rgba| {
        let (r, g, b) = (c[0] as i32, c[1] as i32, c[2] as i32);
        r > 200 && g > 195 && b > 170 && r - b > 10 && r - b < 50
    };
    // The 3D view lies between the side panels: x 22–66 % of the width.
    let (vx0, vx1) = (w * 22 / 100, w * 66 / 100);
    let (mut x_lo, mut x_hi, mut y_lo, mut y_hi, mut n) = (usize::MAX, 0, usize::MAX, 0, 0usize);
    for y in 0..h * 3 / 4 {
        for x in vx0..vx1 {
            if beige(at(x, y)) {
                (x_lo, x_hi, y_lo, y_hi) = (x_lo.min(x), x_hi.max(x), y_lo.min(y), y_hi.max(y));
                n += 1;
            }
        }
    }
    if n < 2000 {
        return Err(format!("no outer ring in the 3D view ({n} beige pixels)"));
    }
    let (cx, cy) = ((x_lo + x_hi) as f64 / 2.0, (y_lo + y_hi) as f64 / 2.0);
    let radius = (x_hi - x_lo).max(y_hi - y_lo) as f64 / 2.0;
    let (mut gy, mut gn, mut ey, mut en) = (0.0, 0usize, 0.0, 0usize);
    for y in y_lo..=y_hi {
        for x in x_lo..=x_hi {
            let (dx, dy) = (x as f64 - cx, y as f64 - cy);
            if dx.hypot(dy) > radius {
                continue;
            }
            let c = at(x, y);
            if is_green(c) {
                gy += dy;
                gn += 1;
            } else if is_grey_ball(c) && !beige(c) {
                ey += dy;
                en += 1;
            }
        }
    }
    let (g_mean, e_mean) = (gy / gn.max(1) as f64, ey / en.max(1) as f64);
    if gn < 300 || g_mean < 0.3 * radius || e_mean > g_mean - 0.3 * radius {
        return Err(format!(
            "loaded balls (green, {gn} px, mean {g_mean:.1} px below the centre) are not below \
             the unloaded ones (grey, {en} px, mean {e_mean:.1} px) in a ring of radius {radius:.1} px"
        ));
    }
    let near = |c: Rgba, t: [i32; 3]| (0..3).all(|k| (c[k] as i32 - t[k]).abs() < 30);
    let (mut xs, mut ys) = (0, 0);
    for y in h * 5 / 100..h * 45 / 100 {
        for x in w * 67 / 100..w {
            let c = at(x, y);
            xs += usize::from(near(c, [80, 170, 255]));
            ys += usize::from(near(c, [255, 150, 60]));
        }
    }
    if xs < 100 || ys < 100 {
        return Err(format!("the live spectrum's traces: x {xs}, y {ys} pixels"));
    }
    Ok(radius)
}

/// The default preset at t = 0.5 s, 1280×720 (the desktop layout: a smaller window gets the
/// compact one), 3D view and panels, against the reference image,
/// its content checked on its own ([`reference_content`]) and its ball colours counted.
///
/// Tolerance: a pixel differs when a channel differs by more than 24 of 255, and the differing
/// pixels must number less than half of one ball's disc (its radius in pixels from the ring's:
/// r_ball = r_ring · D / outside diameter), so that a ball moved, recoloured or missing fails.
/// What else differs: llvmpipe's rasterisation varies with its SIMD width (the CPU) and LLVM
/// version at triangle edges and in egui's anti-aliased text, a pixel or two wide, while the
/// physics and the layout are deterministic.
#[test]
fn reference_image() {
    let size = [1280, 720];
    let (s, mut l) = live("6203-polymer-hybrid", 3050.0, 0.5);
    let mut state = ui_state_for(&s, View::Front, BallColoring::Regime, 40.0);
    let data = panel_data(&mut l, &state, true);
    let mut hl = Headless::new(size, true, Msaa::Off).expect("adapter");
    let px = hl.render(&mut state, &data).expect("render");
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    let reference = dir.join("default_preset_t0.5.png");
    let ring_px = reference_content(&px, size).unwrap_or_else(|e| {
        write_png(&dir.join("default_preset_t0.5-actual.png"), size, &px).expect("actual");
        panic!("the frame does not show what it must ({e}); wrote -actual.png");
    });
    if std::env::var("UPDATE_SNAPSHOTS").is_ok() {
        write_png(&reference, size, &px).expect("write reference");
        return;
    }
    let refimg = image::open(&reference)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e}; run with UPDATE_SNAPSHOTS=1 to create it",
                reference.display()
            )
        })
        .to_rgba8();
    assert_eq!(refimg.dimensions(), (size[0], size[1]));
    let mut diff = vec![0u8; px.len()];
    let mut differing = 0usize;
    for (i, (a, b)) in px
        .chunks_exact(4)
        .zip(refimg.as_raw().chunks_exact(4))
        .enumerate()
    {
        let d = (0..3)
            .map(|k| (a[k] as i32 - b[k] as i32).abs())
            .max()
            .unwrap_or(0);
        if d > 24 {
            differing += 1;
            diff[4 * i..4 * i + 4].copy_from_slice(&[255, 0, 255, 255]);
        } else {
            diff[4 * i..4 * i + 4].copy_from_slice(&[a[0] / 3, a[1] / 3, a[2] / 3, 255]);
        }
    }
    let frac = differing as f64 / (size[0] * size[1]) as f64;
    let d = &s.geometry;
    let od = d.outside_diameter_m.unwrap_or(0.04);
    let ball_px = ring_px * d.ball_diameter_m / od;
    let budget = 0.5 * std::f64::consts::PI * ball_px * ball_px;
    eprintln!(
        "reference: {differing} pixels differ (budget {budget:.0}: half a ball of radius \
         {ball_px:.1} px in a ring of {ring_px:.1} px)"
    );
    // Colours are also counted: the green of loaded balls (with the legend's and the table's
    // dots and the spectrum's BPF lines, which are the same in both) and the grey of unloaded
    // ones must be within 10 % of the reference's counts. Recolouring every ball moves the
    // green count by about half.
    let count = |px: &[u8], f: fn(Rgba) -> bool| {
        px.chunks_exact(4)
            .filter(|c| f([c[0], c[1], c[2], c[3]]))
            .count() as f64
    };
    let colours_off = [is_green as fn(Rgba) -> bool, is_grey_ball]
        .iter()
        .map(|f| count(&px, *f) / count(refimg.as_raw(), *f).max(1.0))
        .find(|r| (r - 1.0).abs() > 0.10);
    if differing as f64 >= budget || colours_off.is_some() {
        write_png(&dir.join("default_preset_t0.5-actual.png"), size, &px).expect("actual");
        write_png(&dir.join("default_preset_t0.5-difference.png"), size, &diff).expect("diff");
        panic!(
            "{differing} pixels ({:.3} %) differ from {} (tolerance {budget:.0}, half a ball), \
             ball-colour count ratio {:?} (tolerance 10 %); wrote -actual.png and \
             -difference.png beside it",
            100.0 * frac,
            reference.display(),
            colours_off
        );
    }
}

/// The renderer draws a defect on its race: the outer-race defect of the fault preset (at the
/// bottom, model angle 0) shows its colour (palette::DEFECT, magenta-red) just inside the outer
/// ring's shoulder, and the healthy bearing shows none there.
#[test]
fn defect_is_drawn_on_its_race() {
    let size = [640, 480];
    let probe = |preset: &str| {
        let (s, mut l) = live(preset, 1000.0, 0.05);
        let mut state = ui_state_for(&s, View::Front, BallColoring::Regime, 1.0);
        let (f, data) = render_3d(&mut l, &mut state, size);
        let d = data.scene.expect("scene").dims;
        let p = state
            .camera
            .project(
                glam::Vec3::new(0.0, -d.outer_land_radius(), 0.5 * d.width + 0.1),
                Vec2::new(size[0] as f32, size[1] as f32),
            )
            .expect("visible");
        // palette::DEFECT is (0.85, 0.05, 0.35): red dominant, green low.
        let mut hits = 0;
        for dy in -3..=3 {
            for dx in -3..=3 {
                let c = f.at(p.x + dx as f32, p.y + dy as f32);
                if c[0] > 120 && (c[1] as i32) < 60 && c[2] > 40 {
                    hits += 1;
                }
            }
        }
        hits
    };
    assert!(probe("6203-outer-race-fault") > 10, "no defect pixels");
    assert_eq!(probe("6203-polymer-hybrid"), 0);
}

/// Without an adapter `render` says which packages to install and exits with 1, writing
/// nothing. (Vulkan only, with the loader pointed at no driver.)
#[test]
fn missing_adapter_names_the_packages() {
    let out_file =
        std::env::temp_dir().join(format!("ballpass-noadapter-{}.png", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args(["render", "--time", "0.1", "--out"])
        .arg(&out_file)
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("no graphics adapter") && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out_file.exists());
}

/// How many RGBA pixels of `a` and `b` differ by more than 2 levels in a colour channel.
fn pixels_differing_by_more_than_2(a: &[u8], b: &[u8]) -> usize {
    a.chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| (0..3).any(|k| (p[k] as i32 - q[k] as i32).abs() > 2))
        .count()
}

/// Nine frames of `6203-inner-race-fault` at 3050 rpm drawn through `kept` (a renderer that
/// keeps its panels) and by one that draws everything every frame: each frame's pixels are the
/// same (at most 20 differ by more than 2 levels: rounding where blends meet) and the regions
/// drawn again are those that changed ([`check_redraws`]). Between frames the simulation
/// advances 1/60 s (the animation, the contact table and the top bar change every frame); the
/// analysis publishes every third frame (as the app's worker does, every 40 ms), so the plots
/// change then; the left panel does not change at all. Returns `kept`'s regions drawn and
/// frames.
fn nine_frames_as_drawn_in_full(kept: &mut Headless, what: &str) -> (u64, u64) {
    let size = kept.size();
    let (s, mut l) = live("6203-inner-race-fault", 3050.0, 0.5);
    let state = ui_state_for(&s, View::Front, BallColoring::Regime, 40.0);
    let mut full = Headless::new(size, true, Msaa::Off).expect("adapter");
    full.set_panel_cache(false);
    let mut data = panel_data(&mut l, &state, true);
    for i in 0..9 {
        l.advance(1.0 / 60.0).expect("advance");
        let fresh = panel_data(&mut l, &state, true);
        if i % 3 == 0 {
            data = fresh;
        } else {
            // Only what the display simulation shows each frame.
            data.scene = fresh.scene;
            data.contacts = fresh.contacts;
            data.rpm_now = fresh.rpm_now;
        }
        let a = kept.render(&mut state.clone(), &data).expect("kept");
        let b = full.render(&mut state.clone(), &data).expect("full");
        let differing = pixels_differing_by_more_than_2(&a, &b);
        assert!(
            differing <= 20,
            "frame {i}: {differing} pixels differ between {what} and the full drawing"
        );
        check_redraws(i, &kept.last_panel_redraws());
    }
    assert_eq!(full.panel_redraws(), (0, 0));
    kept.panel_redraws()
}

/// What the kept-panel tests expect of frame `i`'s redrawn regions (0 top bar, 1 left, 2 right,
/// 3 contact table, 4 bottom, 5 spectrum), from the third frame on (the first ones, egui
/// measuring and uploading its font, draw everything): a frame without a publication draws
/// only the contact table again; one with a publication also the plots (the spectrum and the
/// bottom panel) and the top bar (its time), never the left panel nor the rest of the right
/// one (the waterfall).
fn check_redraws(i: usize, redrawn: &[usize]) {
    if i < 2 {
        return;
    }
    if i.is_multiple_of(3) {
        assert!(
            !redrawn.contains(&1) && !redrawn.contains(&2),
            "frame {i}: {redrawn:?}"
        );
        assert!(
            redrawn.contains(&5) && redrawn.contains(&4),
            "frame {i}: {redrawn:?}"
        );
    } else {
        assert_eq!(redrawn, [3], "frame {i}");
    }
}

/// Kept panels: frames drawn through the panel cache (a texture of kept panels
/// copied into the target) are the frames drawn in full, and panels that did not change were
/// not drawn again.
#[test]
fn kept_panels_give_the_frames_drawn_in_full() {
    let mut cached = Headless::new([1280, 720], true, Msaa::Off).expect("adapter");
    let (_, frames) = nine_frames_as_drawn_in_full(&mut cached, "the kept panels");
    assert_eq!(frames, 9);
}

/// Panels kept in the target itself (the browser's canvas, which keeps its pixels between
/// frames and cannot be copied into): the same frames, each drawn over what the
/// target already holds, are the frames drawn in full, and only what changed is drawn again.
/// (What crosses a panel's edge and goes, a tooltip, is `frame::cache`'s unit test.)
#[test]
fn panels_kept_in_the_target_give_the_frames_drawn_in_full() {
    let mut kept = Headless::new([1280, 720], true, Msaa::Off).expect("adapter");
    kept.set_target_keeps_pixels(true);
    let (redraws, frames) =
        nine_frames_as_drawn_in_full(&mut kept, "the panels kept in the target");
    assert_eq!(frames, 9);
    assert!(
        redraws < 9 * 6,
        "{redraws} regions drawn in 9 frames: all of them every frame"
    );
}

/// The browser's canvas path natively: the 3D view drawn straight into the target
/// (its own pass before egui's, the shader encoding sRGB into the non-sRGB target) with the
/// panels kept in the target, frame after frame, gives the frames drawn the ordinary way (the
/// view into an offscreen sRGB texture at full resolution, copied in by egui's pass). Both
/// encode the same linear colours to 8 bits, so a channel may differ by a rounding step (the
/// bound of 2 per channel is the kept-panel tests' own).
#[test]
fn scene_drawn_into_the_target_gives_the_copied_frames() {
    let size = [1280, 720];
    let (s, mut l) = live("6203-inner-race-fault", 3050.0, 0.5);
    let state = ui_state_for(&s, View::Front, BallColoring::Regime, 40.0);
    let mut direct = Headless::new(size, true, Msaa::Off).expect("adapter");
    direct.set_target_keeps_pixels(true);
    direct.set_scene_direct(true);
    let mut full = Headless::new(size, true, Msaa::Off).expect("adapter");
    full.set_panel_cache(false);
    for i in 0..4 {
        l.advance(1.0 / 60.0).expect("advance");
        let mut data = panel_data(&mut l, &state, true);
        // Without the orbit trail: its translucent quads are blended on encoded values there
        // (on linear ones through the sRGB texture), up to about 17 levels darker on its few
        // hundred pixels.
        if let Some(scene) = &mut data.scene {
            scene.trail_mm.clear();
        }
        let a = direct.render(&mut state.clone(), &data).expect("direct");
        let b = full.render(&mut state.clone(), &data).expect("full");
        let differing = pixels_differing_by_more_than_2(&a, &b);
        assert!(
            differing <= 20,
            "frame {i}: {differing} pixels differ between the 3D view drawn into the target \
             and the copied one"
        );
        // The bearing is there (not only the background): many distinct colours in the view.
        let (w, h) = (size[0] as usize, size[1] as usize);
        let mut colours = std::collections::HashSet::new();
        for y in h / 4..h / 2 {
            for x in w / 3..w / 2 {
                let p = &a[4 * (y * w + x)..4 * (y * w + x) + 3];
                colours.insert([p[0], p[1], p[2]]);
            }
        }
        assert!(
            colours.len() > 50,
            "frame {i}: {} colours in the 3D view",
            colours.len()
        );
    }
}

/// The app's measured window as drawn: record 105 opened beside the running 6205,
/// rendered headless at 1280×800 — the window's measured trace (light grey) and simulated
/// trace (green) are both in the centre, where the 3D view would otherwise be.
#[test]
fn measured_window_shows_both_traces() {
    let Some(rec) = cwru::record("12k_Drive_End_IR007_0_105.mat") else {
        return;
    };
    let state = UiState {
        scenario: ScenarioFile::from_preset("6205-2rs-steel", &[]).unwrap(),
        preset: "6205-2rs-steel".into(),
        measured_path: rec.display().to_string(),
        ..UiState::default()
    };
    let mut c = ballpass::app::controller::Controller::new(state, false);
    c.handle(ballpass::ui::UiAction::OpenMeasured);
    for _ in 0..1000 {
        c.tick(0.01);
        if !c.measured_running() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(c.measured().is_some(), "{:?}", c.error());
    let size = [1280, 800];
    let mut hl = Headless::new(size, true, Msaa::Off).expect("adapter");
    let data = c.panel_data(None);
    let mut st = c.state.clone();
    let _ = hl.render(&mut st, &data).expect("render");
    let px = hl.render(&mut st, &data).expect("render");
    if let Some(dir) = std::env::var_os("BALLPASS_KEEP_RENDERS") {
        write_png(&PathBuf::from(dir).join("measured-window.png"), size, &px).unwrap();
    }
    let f = Frame { size, px };
    let (mut light, mut green) = (0, 0);
    for y in 200..700 {
        for x in 400..900 {
            let p = f.at(x as f32, y as f32);
            if p[0] > 215 && p[1] > 215 && p[2] > 215 {
                light += 1;
            }
            if (p[0] as i32 - 120).abs() < 30 && p[1] > 200 && (p[2] as i32 - 120).abs() < 30 {
                green += 1;
            }
        }
    }
    assert!(light > 300 && green > 300, "light {light}, green {green}");
}

/// `render --frames 12 --out a.gif`: a looping GIF of 12 frames of the requested
/// size, and consecutive frames differ where the balls moved — in the bearing, not in the
/// background corners (the 3D view alone, slow motion 0.02: the cage turns 5° a frame).
#[test]
fn gif_has_its_frames_and_they_move() {
    let dir = std::env::temp_dir().join(format!("ballpass-gif-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("a.gif");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args([
            "render",
            "--frames",
            "12",
            "--fps",
            "30",
            "--slow-motion",
            "0.02",
            "--size",
            "320x180",
            "--no-panels",
            "--out",
        ])
        .arg(&out)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&out).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(&bytes[..]).unwrap();
    assert_eq!(d.repeat(), gif::Repeat::Infinite);
    let mut frames = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        assert_eq!((f.width, f.height), (320, 180));
        frames.push(f.buffer.to_vec());
    }
    assert_eq!(frames.len(), 12);
    for w in frames.windows(2) {
        let (mut inside, mut corners) = (0, 0);
        for y in 0..180 {
            for x in 0..320 {
                let i = 4 * (y * 320 + x);
                let diff = (0..3).any(|k| (w[0][i + k] as i32 - w[1][i + k] as i32).abs() > 40);
                if diff {
                    let (dx, dy) = (x as f32 - 160.0, y as f32 - 90.0);
                    if (dx * dx + dy * dy).sqrt() < 90.0 {
                        inside += 1;
                    } else if !(40..=280).contains(&x) && !(30..=150).contains(&y) {
                        corners += 1;
                    }
                }
            }
        }
        assert!(inside > 30, "{inside} pixels changed in the bearing");
        assert_eq!(corners, 0, "the background corners stay");
    }
}

/// Where ffmpeg is installed, `render --frames 12 --out a.mp4` writes an H.264 MP4 (an ISO
/// media file: `ftyp` at byte 4) and leaves no temporary; without it, see `tests/faults_io.rs`
/// (refused before any work).
#[test]
fn mp4_through_ffmpeg_where_installed() {
    if !ballpass::export::anim::ffmpeg_available() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI: ffmpeg is not installed (.ci/run installs it)"
        );
        eprintln!("ffmpeg is not installed: the MP4 path is not checked here");
        return;
    }
    let dir = std::env::temp_dir().join(format!("ballpass-mp4-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("a.mp4");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args(["render", "--frames", "12", "--size", "320x180", "--out"])
        .arg(&out)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[4..8], b"ftyp");
    assert!(bytes.len() > 1000);
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 1, "only the MP4");
    let _ = std::fs::remove_dir_all(&dir);
}
