//! The adapter between the simulation and the 3D view: how the running state becomes the
//! renderer's plain [`SceneSnapshot`] (model axes to world axes, magnification, colours by
//! regime or force), and the palette the panels share. Above [`crate::sim`], below
//! [`crate::ui`]; the renderer knows none of it.

pub mod palette;

use crate::bearing::DefectKind;
use crate::physics::BallContact;
use crate::render::scene::{BearingDims, ContactLine, DefectMark, SceneSnapshot};
use crate::sim::LiveSim;

pub use palette::{color_ramp, force_color, heat_color, regime_color};

/// How balls are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BallColoring {
    /// By contact regime (δ/δc).
    #[default]
    Regime,
    /// By contact force.
    Force,
}

/// The trail keeps a point only once it is this fraction of the outside diameter from the last
/// kept one: half the trail's drawn width (`render::scene`, 1.2 % of the OD), so the thinned
/// line is indistinguishable, while a 0.06 s trail of 600 samples going round the same small
/// orbit many times becomes about a hundred segments (each an alpha-blended quad, and
/// overlapping quads are what a software rasteriser pays for).
pub const TRAIL_STEP_OF_OD: f32 = 0.006;

/// The points of a polyline, each kept once it is at least `min_step` from the last kept one;
/// the first and the last are always kept.
pub fn thin_polyline(points: impl IntoIterator<Item = [f32; 2]>, min_step: f32) -> Vec<[f32; 2]> {
    let mut out: Vec<[f32; 2]> = Vec::new();
    let mut last_seen = None;
    for p in points {
        match out.last() {
            Some(q) if (p[0] - q[0]).hypot(p[1] - q[1]) < min_step => last_seen = Some(p),
            _ => {
                out.push(p);
                last_seen = None;
            }
        }
    }
    if let Some(p) = last_seen {
        out.push(p);
    }
    out
}

/// What the 3D view shows besides the state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ViewOptions {
    /// Magnification of the shaft's displacement (the motion is micrometres).
    pub magnification: f32,
    /// Magnification of the orbit trail about its mean.
    pub orbit_magnification: f32,
    /// Ball colouring.
    pub coloring: BallColoring,
    /// Cut the rings open.
    pub section: bool,
    /// Draw the loaded balls' lines of contact and the load zone.
    #[serde(default = "yes")]
    pub contact_lines: bool,
}

fn yes() -> bool {
    true
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            magnification: 40.0,
            orbit_magnification: 3000.0,
            coloring: BallColoring::Regime,
            section: false,
            contact_lines: true,
        }
    }
}

/// The renderer's snapshot of `live` now. `contacts` are [`LiveSim::contacts`] (computed once
/// per frame by the caller, who shows them in the contact table too); `force_scale_n` is the
/// force at the top of the colour scale.
pub fn scene_snapshot(
    live: &LiveSim,
    view: &ViewOptions,
    contacts: &[BallContact],
    force_scale_n: f64,
) -> SceneSnapshot {
    let model = live.model();
    let g = &model.geometry;
    let mm = |m: f64| (m * 1e3) as f32;
    let ball_colors = contacts
        .iter()
        .map(|b| match view.coloring {
            BallColoring::Regime => regime_color(b.regime),
            BallColoring::Force => force_color(b.load_n / force_scale_n),
        })
        .collect();
    // Model (x down, y right) → world (x = y, y = −x), mm, magnified.
    let to_world = |x: f64, y: f64, mag: f32| [mm(y) * mag, -mm(x) * mag];
    let [x, y, _, _] = live.sim().state();
    let mean = live.mean_displacement_m();
    let centre = to_world(mean[0], mean[1], view.magnification);
    let recent = live.recent(live.settings().trail_s);
    let orbit_mag =
        orbit_magnification_used(view.orbit_magnification, &recent, mean, g.bore_diameter_m);
    let trail = thin_polyline(
        recent.iter().map(|p| {
            let d = to_world(p[1] - mean[0], p[2] - mean[1], orbit_mag);
            [centre[0] + d[0], centre[1] + d[1]]
        }),
        TRAIL_STEP_OF_OD * mm(g.outside_diameter_m),
    );
    let angles = live.sim().angles();
    let defects = model
        .defects
        .iter()
        .map(|d| match d.kind {
            DefectKind::Outer => DefectMark::Outer {
                angle_rad: d.angle_rad as f32,
                width_rad: (2.0 * d.half_width_rad) as f32,
            },
            DefectKind::Inner => DefectMark::Inner {
                angle_rad: d.angle_rad as f32,
                width_rad: (2.0 * d.half_width_rad) as f32,
            },
            DefectKind::Ball => DefectMark::Ball {
                ball: d.ball,
                angle_rad: d.angle_rad as f32,
            },
        })
        .collect();
    SceneSnapshot {
        dims: BearingDims {
            ball_diameter: mm(g.ball_diameter_m),
            pitch_diameter: mm(g.pitch_diameter_m),
            inner_raceway_diameter: mm(g.inner_raceway_diameter_m()),
            outer_raceway_diameter: mm(g.outer_raceway_diameter_m()),
            inner_groove_radius: mm(g.inner_groove_radius_m),
            outer_groove_radius: mm(g.outer_groove_radius_m),
            bore_diameter: mm(g.bore_diameter_m),
            outside_diameter: mm(g.outside_diameter_m),
            width: mm(g.width_m),
            ball_count: g.ball_count,
        },
        cage_angle_rad: angles.cage_rad as f32,
        shaft_angle_rad: angles.shaft_rad as f32,
        outer_angle_rad: angles.outer_rad as f32,
        spin_angle_rad: angles.spin_rad as f32,
        ball_colors,
        shaft_offset_mm: to_world(x, y, view.magnification),
        trail_mm: trail,
        orbit_magnification: orbit_mag,
        defects,
        section: view.section,
        contact_lines: if view.contact_lines {
            contact_lines(contacts)
        } else {
            Vec::new()
        },
        load_zone: if view.contact_lines {
            load_zone(model, x, y, LOAD_ZONE_SAMPLES)
        } else {
            Vec::new()
        },
    }
}

/// Samples of the load zone around the bearing (5° apart).
pub const LOAD_ZONE_SAMPLES: usize = 72;

/// The loaded balls' lines of contact, each at its contact angle, their loads over the largest.
pub fn contact_lines(contacts: &[BallContact]) -> Vec<ContactLine> {
    let max = contacts.iter().map(|b| b.load_n).fold(0.0, f64::max);
    if !(max > 0.0) {
        return Vec::new();
    }
    contacts
        .iter()
        .enumerate()
        .filter(|(_, b)| b.load_n > 0.0)
        .map(|(j, b)| ContactLine {
            ball: j,
            contact_angle_rad: b.contact_angle_rad as f32,
            load_fraction: (b.load_n / max) as f32,
        })
        .collect()
}

/// The load a ball would carry at each of `n` model angles θ_k = 2πk/n with the shaft at
/// (x, y), m (model axes), by the model's law: Q(x cos θ + y sin θ − c_r) (the radial law of
/// the held axial state for an angular-contact bearing, whose c_r is its onset, negative under
/// preload: a zone all round), over the largest; 0 where unloaded. Defects are left out: the
/// zone is the nominal bearing's.
pub fn load_zone(model: &crate::physics::BearingModel, x_m: f64, y_m: f64, n: usize) -> Vec<f32> {
    let q: Vec<f64> = (0..n)
        .map(|k| {
            let (s, c) = (std::f64::consts::TAU * k as f64 / n as f64).sin_cos();
            let d = x_m * c + y_m * s - model.clearance_m;
            if d > 0.0 { model.law.load_n(d) } else { 0.0 }
        })
        .collect();
    let max = q.iter().copied().fold(0.0, f64::max);
    if !(max > 0.0) {
        return vec![0.0; n];
    }
    q.iter().map(|v| (v / max) as f32).collect()
}

/// The orbit magnification actually drawn: the requested one, reduced when the orbit would
/// leave the shaft's end face (80 % of its radius), so a faulty bearing's large vibration stays
/// on screen; the overlay shows the factor used.
fn orbit_magnification_used(
    requested: f32,
    recent: &[[f64; 3]],
    mean: [f64; 2],
    bore_diameter_m: f64,
) -> f32 {
    let max_dev_m = recent
        .iter()
        .map(|p| (p[1] - mean[0]).hypot(p[2] - mean[1]))
        .fold(0.0, f64::max);
    let room_m = 0.8 * 0.5 * bore_diameter_m;
    if max_dev_m * f64::from(requested) > room_m && max_dev_m > 0.0 {
        (room_m / max_dev_m) as f32
    } else {
        requested
    }
}

#[cfg(test)]
mod thin_tests {
    use super::thin_polyline;

    /// Points closer than the step are dropped, the ends kept, and no kept segment is shorter
    /// than the step but the last.
    #[test]
    fn thinning_keeps_the_shape() {
        let circle: Vec<[f32; 2]> = (0..=600)
            .map(|i| {
                let a = i as f32 * std::f32::consts::TAU * 13.0 / 600.0;
                [a.cos(), a.sin()]
            })
            .collect();
        let step = 0.2;
        let t = thin_polyline(circle.iter().copied(), step);
        assert_eq!(t.first(), circle.first());
        assert_eq!(t.last(), circle.last());
        // 13 turns of circumference 2π at 0.2 apart: about 13·2π/0.2 ≈ 408 if the step were
        // exact; samples are 0.136 apart, so each kept segment is two samples (0.27).
        assert!(t.len() < 320 && t.len() > 250, "{}", t.len());
        for w in t.windows(2).take(t.len() - 2) {
            assert!((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) >= step);
        }
        // Every dropped point lies within one step of the thinned line's vertices.
        for p in &circle {
            let near = t
                .iter()
                .map(|q| (p[0] - q[0]).hypot(p[1] - q[1]))
                .fold(f32::INFINITY, f32::min);
            assert!(near < step, "{p:?} is {near} from the thinned line");
        }
    }
}
