//! The plain snapshot the renderer draws, and how it becomes instances.
//!
//! Coordinates: world units are millimetres, the bearing axis is +z (towards the viewer in the
//! front view), world +y is up. The simulation's x (down, along gravity) maps to world −y and
//! its y to world +x, so gravity points down on screen. A model angle θ (from the simulation's
//! +x, the bottom) maps to the world direction (sin θ, −cos θ).

use glam::{Mat4, Vec3};

/// Bearing dimensions for drawing, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingDims {
    /// Ball diameter D.
    pub ball_diameter: f32,
    /// Pitch diameter d_m.
    pub pitch_diameter: f32,
    /// Inner raceway diameter d_i.
    pub inner_raceway_diameter: f32,
    /// Outer raceway diameter d_o.
    pub outer_raceway_diameter: f32,
    /// Inner groove radius r_i.
    pub inner_groove_radius: f32,
    /// Outer groove radius r_o.
    pub outer_groove_radius: f32,
    /// Bore.
    pub bore_diameter: f32,
    /// Outside diameter.
    pub outside_diameter: f32,
    /// Width.
    pub width: f32,
    /// Number of balls Z.
    pub ball_count: usize,
}

impl BearingDims {
    /// Groove depth drawn below the shoulders: 18 % of the ball diameter (typical of deep
    /// groove bearings; the model does not depend on it).
    pub fn groove_depth(&self) -> f32 {
        0.18 * self.ball_diameter
    }

    /// Shoulder (land) radius of the inner ring.
    pub fn inner_land_radius(&self) -> f32 {
        0.5 * self.inner_raceway_diameter + self.groove_depth()
    }

    /// Shoulder radius of the outer ring.
    pub fn outer_land_radius(&self) -> f32 {
        0.5 * self.outer_raceway_diameter - self.groove_depth()
    }

    /// Shaft length drawn: three bearing widths.
    pub fn shaft_length(&self) -> f32 {
        3.0 * self.width
    }
}

/// A defect drawn on its surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefectMark {
    /// On the outer ring at this model angle (it turns with the outer race angle), width rad.
    Outer {
        /// Position at t = 0, rad.
        angle_rad: f32,
        /// Angular width, rad.
        width_rad: f32,
    },
    /// On the inner ring (turns with the shaft).
    Inner {
        /// Position at t = 0, rad.
        angle_rad: f32,
        /// Angular width, rad.
        width_rad: f32,
    },
    /// On ball `ball` at spin angle `angle_rad` (turns with the ball's spin).
    Ball {
        /// Ball index.
        ball: usize,
        /// Position on the ball at t = 0, rad.
        angle_rad: f32,
    },
}

/// A loaded ball's line of contact: through its centre, from the inner race's contact to the
/// outer race's, tilted out of the bearing's plane by the contact angle (towards +z, the view's
/// front, the outer contact in front of the inner one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLine {
    /// Ball index.
    pub ball: usize,
    /// Contact angle α, rad (0: radial).
    pub contact_angle_rad: f32,
    /// The ball's load over the largest ball load now, 0–1 (the line's thickness).
    pub load_fraction: f32,
}

/// Everything the renderer needs for one frame: plain data, no physics types.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSnapshot {
    /// Dimensions, mm.
    pub dims: BearingDims,
    /// Cage angle, rad (ball j at cage + 2πj/Z).
    pub cage_angle_rad: f32,
    /// Shaft (inner ring) angle, rad.
    pub shaft_angle_rad: f32,
    /// Outer ring angle, rad.
    pub outer_angle_rad: f32,
    /// Ball spin angle relative to the cage, rad.
    pub spin_angle_rad: f32,
    /// One sRGB colour per ball (RGBA, 0–1).
    pub ball_colors: Vec<[f32; 4]>,
    /// Shaft centre on screen, already magnified: world (x, y), mm.
    pub shaft_offset_mm: [f32; 2],
    /// Orbit trail of the shaft centre, oldest first, world (x, y), mm.
    pub trail_mm: Vec<[f32; 2]>,
    /// The magnification the trail was drawn with (about its mean).
    pub orbit_magnification: f32,
    /// Defects to draw.
    pub defects: Vec<DefectMark>,
    /// Cut the rings along the plane x = 0 (section view).
    pub section: bool,
    /// The loaded balls' lines of contact, drawn over everything (an X-ray of the load path).
    pub contact_lines: Vec<ContactLine>,
    /// The load zone: the load a ball would carry at each of `load_zone.len()` equally spaced
    /// model angles θ_k = 2πk/n (from the bottom), over the largest, 0–1; 0 is unloaded. Drawn
    /// as a band on the outer ring's front face. Empty: none.
    pub load_zone: Vec<f32>,
}

/// The draw list of a snapshot.
#[derive(Debug, Clone, Default)]
pub struct DrawList {
    /// Opaque instances by mesh.
    pub opaque: Vec<(MeshKind, Instance)>,
    /// Blended quads, depth-tested (the orbit trail and the load zone's band).
    pub blended: Vec<Instance>,
    /// Blended cubes drawn over everything (the lines of contact).
    pub overlay: Vec<Instance>,
}

/// Meshes the renderer holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MeshKind {
    /// Outer ring.
    OuterRing,
    /// Inner ring.
    InnerRing,
    /// A ball (unit: ball radius).
    Ball,
    /// The cage.
    Cage,
    /// The shaft.
    Shaft,
    /// A unit quad (trail segments).
    Quad,
    /// A unit cube (defect marks).
    Cube,
}

/// One drawn object. Keep in sync with `InstanceInput` in `shaders/scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Instance {
    /// Model matrix, column-major.
    pub model: [[f32; 4]; 4],
    /// sRGB colour and alpha.
    pub color: [f32; 4],
    /// x: cut by the section plane (1) or not (0); y: unlit (1) or lit (0);
    /// z: specular strength; w: unused.
    pub params: [f32; 4],
}

impl Instance {
    fn new(model: Mat4, color: [f32; 4], cut: bool, unlit: bool, specular: f32) -> Self {
        Self {
            model: model.to_cols_array_2d(),
            color,
            params: [
                f32::from(u8::from(cut)),
                f32::from(u8::from(unlit)),
                specular,
                0.0,
            ],
        }
    }
}

/// Colours of the parts (sRGB).
pub mod palette {
    /// Background.
    pub const BACKGROUND: [f32; 4] = [0.075, 0.085, 0.105, 1.0];
    /// POM outer ring.
    pub const OUTER_RING: [f32; 4] = [0.90, 0.88, 0.82, 1.0];
    /// POM inner ring.
    pub const INNER_RING: [f32; 4] = [0.80, 0.82, 0.86, 1.0];
    /// Cage.
    pub const CAGE: [f32; 4] = [0.85, 0.45, 0.15, 1.0];
    /// Shaft.
    pub const SHAFT: [f32; 4] = [0.42, 0.45, 0.50, 1.0];
    /// Orbit trail.
    pub const TRAIL: [f32; 4] = [0.20, 0.85, 1.00, 1.0];
    /// Defect marks.
    pub const DEFECT: [f32; 4] = [0.85, 0.05, 0.35, 1.0];
    /// Lines of contact.
    pub const CONTACT_LINE: [f32; 4] = [0.08, 0.10, 0.30, 1.0];
    /// The load zone's band (its alpha scaled by the load).
    pub const LOAD_ZONE: [f32; 4] = [1.0, 0.45, 0.05, 1.0];
}

/// World direction of a model angle θ (from the bottom, towards +y of the model).
pub fn model_direction(theta_rad: f32) -> Vec3 {
    Vec3::new(theta_rad.sin(), -theta_rad.cos(), 0.0)
}

/// World centre of ball j, mm: on the pitch circle, carried half way with the inner ring (the
/// balls sit between the displaced inner ring and the fixed outer ring).
pub fn ball_center(s: &SceneSnapshot, j: usize) -> Vec3 {
    let z = s.dims.ball_count.max(1) as f32;
    let theta = s.cage_angle_rad + std::f32::consts::TAU * j as f32 / z;
    let off = Vec3::new(s.shaft_offset_mm[0], s.shaft_offset_mm[1], 0.0);
    model_direction(theta) * (0.5 * s.dims.pitch_diameter) + 0.5 * off
}

/// The draw list of a snapshot: opaque instances by mesh, the blended trail and load zone,
/// the lines of contact over them.
pub fn build_instances(s: &SceneSnapshot) -> DrawList {
    let d = &s.dims;
    let off = Vec3::new(s.shaft_offset_mm[0], s.shaft_offset_mm[1], 0.0);
    let rot = |a: f32| Mat4::from_rotation_z(a);
    let mut out = Vec::with_capacity(d.ball_count + 8);
    out.push((
        MeshKind::OuterRing,
        Instance::new(
            rot(s.outer_angle_rad),
            palette::OUTER_RING,
            true,
            false,
            0.25,
        ),
    ));
    out.push((
        MeshKind::InnerRing,
        Instance::new(
            Mat4::from_translation(off) * rot(s.shaft_angle_rad),
            palette::INNER_RING,
            true,
            false,
            0.25,
        ),
    ));
    out.push((
        MeshKind::Shaft,
        Instance::new(
            Mat4::from_translation(off) * rot(s.shaft_angle_rad),
            palette::SHAFT,
            true,
            false,
            0.6,
        ),
    ));
    out.push((
        MeshKind::Cage,
        Instance::new(
            Mat4::from_translation(0.5 * off) * rot(s.cage_angle_rad),
            palette::CAGE,
            false,
            false,
            0.3,
        ),
    ));
    let rb = 0.5 * d.ball_diameter;
    for j in 0..d.ball_count {
        let c = ball_center(s, j);
        let color = s
            .ball_colors
            .get(j)
            .copied()
            .unwrap_or([0.6, 0.6, 0.6, 1.0]);
        out.push((
            MeshKind::Ball,
            Instance::new(
                Mat4::from_translation(c) * Mat4::from_scale(Vec3::splat(rb)),
                color,
                false,
                false,
                0.9,
            ),
        ));
    }
    for m in &s.defects {
        // A race defect: a mark across the ring's shoulder at its angle in the ring's frame.
        let race_mark = |angle: f32, width_rad: f32, r: f32, origin: Vec3| {
            (
                model_direction(angle) * r + origin,
                Vec3::new((width_rad * r).max(0.7), 0.9, d.width + 0.3),
                angle,
            )
        };
        let (centre, size, angle) = match *m {
            DefectMark::Outer {
                angle_rad,
                width_rad,
            } => race_mark(
                angle_rad + s.outer_angle_rad,
                width_rad,
                d.outer_land_radius(),
                Vec3::ZERO,
            ),
            DefectMark::Inner {
                angle_rad,
                width_rad,
            } => race_mark(
                angle_rad + s.shaft_angle_rad,
                width_rad,
                d.inner_land_radius(),
                off,
            ),
            DefectMark::Ball { ball, angle_rad } => {
                let z = d.ball_count.max(1) as f32;
                let theta = s.cage_angle_rad + std::f32::consts::TAU * ball as f32 / z;
                // Spin angle 0 faces the outer race (outwards); the spin turns it in the plane
                // of the bearing. Drawn on the front hemisphere so the front view shows it.
                let a = theta + std::f32::consts::PI + angle_rad + s.spin_angle_rad;
                let dir = -model_direction(a) * 0.75 + Vec3::new(0.0, 0.0, 0.66);
                (
                    ball_center(s, ball) + dir.normalize() * rb,
                    Vec3::splat(0.55 * rb),
                    a,
                )
            }
        };
        out.push((
            MeshKind::Cube,
            Instance::new(
                Mat4::from_translation(centre) * rot(angle) * Mat4::from_scale(size),
                palette::DEFECT,
                false,
                false,
                0.2,
            ),
        ));
    }
    // Trail: one quad per segment in front of the shaft's end face, fading with age.
    let mut trail = Vec::new();
    let z_front = 0.5 * d.shaft_length() + 0.05;
    let n = s.trail_mm.len();
    let width = 0.012 * d.outside_diameter;
    for (i, w) in s.trail_mm.windows(2).enumerate() {
        let a = Vec3::new(w[0][0], w[0][1], z_front);
        let b = Vec3::new(w[1][0], w[1][1], z_front);
        let seg = b - a;
        let len = seg.length();
        if len <= 1e-6 {
            continue;
        }
        let age = (i + 1) as f32 / (n.max(2) - 1) as f32; // 0 oldest … 1 newest
        let mut color = palette::TRAIL;
        color[3] = 0.08 + 0.92 * age * age;
        let model = Mat4::from_translation(0.5 * (a + b))
            * Mat4::from_rotation_z(seg.y.atan2(seg.x))
            * Mat4::from_scale(Vec3::new(len + width, width, 1.0));
        trail.push(Instance::new(model, color, false, true, 0.0));
    }
    load_zone_band(s, &mut trail);
    DrawList {
        opaque: out,
        blended: trail,
        overlay: contact_lines(s),
    }
}

/// The load zone as quads on the outer ring's front face, from its land outwards over 60 % of
/// the face, one per sample, from the ring's colour towards orange with the load; unloaded
/// samples are not drawn.
fn load_zone_band(s: &SceneSnapshot, out: &mut Vec<Instance>) {
    let n = s.load_zone.len();
    if n == 0 {
        return;
    }
    let d = &s.dims;
    let r0 = d.outer_land_radius();
    let r1 = r0 + 0.6 * (0.5 * d.outside_diameter - r0);
    let z = 0.5 * d.width + 0.04;
    let step = std::f32::consts::TAU / n as f32;
    let chord = 2.0 * r1 * (0.5 * step).sin();
    for (k, &f) in s.load_zone.iter().enumerate() {
        if !(f > 0.0) {
            continue;
        }
        let theta = k as f32 * step;
        let c = model_direction(theta) * (0.5 * (r0 + r1)) + Vec3::new(0.0, 0.0, z);
        // Opaque (overlapping neighbours leave no seams), from the ring's colour to orange.
        let w = 0.3 + 0.7 * f.min(1.0);
        let color: [f32; 4] = std::array::from_fn(|i| {
            if i == 3 {
                1.0
            } else {
                palette::OUTER_RING[i] + w * (palette::LOAD_ZONE[i] - palette::OUTER_RING[i])
            }
        });
        // The quad's x along the tangent, y along the radius.
        let model = Mat4::from_translation(c)
            * Mat4::from_rotation_z(theta)
            * Mat4::from_scale(Vec3::new(chord, r1 - r0, 1.0));
        out.push(Instance::new(model, color, true, true, 0.0));
    }
}

/// Whether the segment from `eye` to `p` (world, mm) passes through the shaft or the inner
/// ring (two cylinders about the displaced shaft's axis): a line of contact there, drawn over
/// everything, would float over the part that hides its ball. Sampled at 64 points (the ends
/// left out): a line is either well inside the cylinders' shadow or not.
pub fn hidden_behind_shaft(s: &SceneSnapshot, eye: Vec3, p: Vec3) -> bool {
    let d = &s.dims;
    let off = Vec3::new(s.shaft_offset_mm[0], s.shaft_offset_mm[1], 0.0);
    let cylinders = [
        (0.49 * d.bore_diameter, 0.5 * d.shaft_length()),
        (d.inner_land_radius(), 0.5 * d.width),
    ];
    (1..64).any(|k| {
        let q = eye + (p - eye) * (k as f32 / 64.0) - off;
        cylinders
            .iter()
            .any(|&(r, hl)| q.z.abs() <= hl && q.x * q.x + q.y * q.y < r * r)
    })
}

/// Each loaded ball's line of contact: a bar through its centre along
/// r̂ cos α + ẑ sin α, 1.6 D long (out of the ball on both sides, into the grooves), as thick as
/// 4–14 % of D with the load.
fn contact_lines(s: &SceneSnapshot) -> Vec<Instance> {
    let d = &s.dims;
    let z = d.ball_count.max(1) as f32;
    s.contact_lines
        .iter()
        .filter(|c| c.ball < d.ball_count && c.load_fraction > 0.0)
        .map(|c| {
            let theta = s.cage_angle_rad + std::f32::consts::TAU * c.ball as f32 / z;
            let radial = model_direction(theta);
            let dir = radial * c.contact_angle_rad.cos() + Vec3::Z * c.contact_angle_rad.sin();
            let thick = d.ball_diameter * (0.04 + 0.10 * c.load_fraction.min(1.0));
            // The cube's x along the line.
            let rot = Mat4::from_quat(glam::Quat::from_rotation_arc(Vec3::X, dir.normalize()));
            let model = Mat4::from_translation(ball_center(s, c.ball))
                * rot
                * Mat4::from_scale(Vec3::new(1.6 * d.ball_diameter, thick, thick));
            Instance::new(model, palette::CONTACT_LINE, false, true, 0.0)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snap() -> SceneSnapshot {
        SceneSnapshot {
            dims: BearingDims {
                ball_diameter: 4.26,
                pitch_diameter: 25.995,
                inner_raceway_diameter: 21.735,
                outer_raceway_diameter: 30.255,
                inner_groove_radius: 2.48,
                outer_groove_radius: 3.34,
                bore_diameter: 17.0,
                outside_diameter: 40.0,
                width: 12.0,
                ball_count: 10,
            },
            cage_angle_rad: 0.0,
            shaft_angle_rad: 0.0,
            outer_angle_rad: 0.0,
            spin_angle_rad: 0.0,
            ball_colors: vec![[0.0, 1.0, 0.0, 1.0]; 10],
            shaft_offset_mm: [0.0, -1.0],
            trail_mm: vec![[0.0, 0.0], [0.1, 0.0], [0.1, 0.1]],
            orbit_magnification: 3000.0,
            defects: vec![],
            section: false,
            contact_lines: vec![ContactLine {
                ball: 0,
                contact_angle_rad: 0.7,
                load_fraction: 1.0,
            }],
            load_zone: (0..8).map(|k| if k == 0 { 1.0 } else { 0.0 }).collect(),
        }
    }

    /// Ball 0 sits at the bottom (gravity side) at cage angle 0, ball 1 a tenth of a turn
    /// counter-clockwise (towards +x on screen, the model's +y).
    #[test]
    fn balls_follow_the_cage_angle() {
        let s = snap();
        let b0 = ball_center(&s, 0);
        assert!(
            (b0.x).abs() < 1e-5 && (b0.y + 12.9975 + 0.5).abs() < 1e-4,
            "{b0}"
        );
        let b1 = ball_center(&s, 1);
        assert!(b1.x > 0.0 && b1.y < 0.0);
    }

    #[test]
    fn instance_list_has_every_part() {
        let list = build_instances(&snap());
        let balls = list
            .opaque
            .iter()
            .filter(|(k, _)| *k == MeshKind::Ball)
            .count();
        assert_eq!(balls, 10);
        // Two trail segments, then one loaded sample of the load zone.
        assert_eq!(list.blended.len(), 3);
        let trail = &list.blended[..2];
        assert!(trail[1].color[3] > trail[0].color[3], "newest is brightest");
        assert_eq!(list.overlay.len(), 1);
    }

    /// The line of contact runs through its ball's centre along r̂ cos α + ẑ sin α: ball 0 at
    /// the bottom, α = 0.7 rad, so the cube's x axis maps to (0, −cos α, sin α) × its length.
    #[test]
    fn the_contact_line_is_tilted_by_the_contact_angle() {
        let s = snap();
        let list = build_instances(&s);
        let m = Mat4::from_cols_array_2d(&list.overlay[0].model);
        let centre = m.transform_point3(Vec3::ZERO);
        assert!((centre - ball_center(&s, 0)).length() < 1e-4, "{centre}");
        let axis = m.transform_vector3(Vec3::X) / (1.6 * s.dims.ball_diameter);
        let want = Vec3::new(0.0, -0.7f32.cos(), 0.7f32.sin());
        assert!((axis - want).length() < 1e-4, "{axis} against {want}");
        // The load zone's one loaded sample sits at the bottom, on the outer ring's face.
        let q = Mat4::from_cols_array_2d(&list.blended[2].model).transform_point3(Vec3::ZERO);
        assert!(q.x.abs() < 1e-4 && q.y < -s.dims.outer_land_radius(), "{q}");
        assert!(q.z > 0.5 * s.dims.width);
    }
}
