//! An orbit camera (glam): yaw and pitch about a target, distance, pan; named views.

use glam::{Mat4, Vec2, Vec3, Vec4};

/// The named views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum View {
    /// Along the shaft axis: the ball pass and the orbit are clearest.
    #[default]
    Front,
    /// Isometric.
    Iso,
    /// Oblique, with the rings cut open along a plane through the axis.
    Section,
}

impl View {
    /// All views, for menus.
    pub const ALL: [View; 3] = [View::Front, View::Iso, View::Section];

    /// A label.
    pub fn label(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Iso => "isometric",
            View::Section => "section",
        }
    }
}

/// An orbit camera; all lengths in millimetres, angles in radians.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Camera {
    /// Rotation about the world y axis (0: looking along −z).
    pub yaw_rad: f32,
    /// Elevation above the xz plane.
    pub pitch_rad: f32,
    /// Distance from the target.
    pub distance_mm: f32,
    /// Point looked at.
    pub target_mm: [f32; 3],
    /// Vertical field of view.
    pub fov_y_rad: f32,
}

impl Camera {
    /// The camera of a named view for a bearing of outside diameter `od_mm`, framing it with a
    /// margin.
    pub fn for_view(view: View, od_mm: f32) -> Self {
        let fov = 30f32.to_radians();
        // Distance so that 1.25 × OD fills the height.
        let distance = 1.25 * od_mm / (2.0 * (0.5 * fov).tan());
        let (yaw, pitch) = match view {
            View::Front => (0.0, 0.0),
            View::Iso => (35f32.to_radians(), 28f32.to_radians()),
            View::Section => (62f32.to_radians(), 20f32.to_radians()),
        };
        Self {
            yaw_rad: yaw,
            pitch_rad: pitch,
            distance_mm: distance * if view == View::Front { 1.0 } else { 1.15 },
            target_mm: [0.0, 0.0, 0.0],
            fov_y_rad: fov,
        }
    }

    /// Eye position.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        Vec3::from(self.target_mm) + self.distance_mm * Vec3::new(sy * cp, sp, cy * cp)
    }

    /// View matrix (right-handed, y up).
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), Vec3::from(self.target_mm), Vec3::Y)
    }

    /// Projection for a viewport aspect ratio (width / height), depth in [0, 1] as wgpu wants.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let near = (0.05 * self.distance_mm).max(0.1);
        let far = 10.0 * self.distance_mm + 200.0;
        glam::camera::rh::proj::directx::perspective(self.fov_y_rad, aspect.max(1e-3), near, far)
    }

    /// Projection × view.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Pixel position (x right, y down, from the viewport's top-left) of a world point in a
    /// viewport of `size_px`, or `None` behind the camera.
    pub fn project(&self, world: Vec3, size_px: Vec2) -> Option<Vec2> {
        let clip =
            self.view_proj(size_px.x / size_px.y) * Vec4::new(world.x, world.y, world.z, 1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec2::new(
            (ndc.x * 0.5 + 0.5) * size_px.x,
            (0.5 - ndc.y * 0.5) * size_px.y,
        ))
    }

    /// Orbits by a drag of (dx, dy) pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw_rad -= dx * 0.008;
        self.pitch_rad = (self.pitch_rad + dy * 0.008).clamp(-1.45, 1.45);
    }

    /// Pans by a drag of (dx, dy) pixels in a viewport `height_px` tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height_px: f32) {
        let scale = 2.0 * self.distance_mm * (0.5 * self.fov_y_rad).tan() / height_px.max(1.0);
        let view = self.view();
        let right = Vec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
        let up = Vec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
        let t = Vec3::from(self.target_mm) - right * dx * scale + up * dy * scale;
        self.target_mm = t.to_array();
    }

    /// Zooms by a factor (> 1 moves closer).
    pub fn zoom(&mut self, factor: f32) {
        if factor > 0.0 {
            self.distance_mm = (self.distance_mm / factor).clamp(5.0, 5000.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The front view looks along −z: the origin projects to the viewport centre, world +y is
    /// up on screen and +x is right.
    #[test]
    fn front_view_orientation() {
        let c = Camera::for_view(View::Front, 40.0);
        let size = Vec2::new(800.0, 600.0);
        let o = c.project(Vec3::ZERO, size).expect("visible");
        assert!((o - Vec2::new(400.0, 300.0)).length() < 1e-3);
        let up = c.project(Vec3::new(0.0, 10.0, 0.0), size).expect("visible");
        assert!(up.y < o.y && (up.x - o.x).abs() < 1e-3);
        let right = c.project(Vec3::new(10.0, 0.0, 0.0), size).expect("visible");
        assert!(right.x > o.x);
        // 1.25 OD fills the height: the outside diameter spans 80 % of it.
        let top = c.project(Vec3::new(0.0, 20.0, 0.0), size).expect("visible");
        let frac = 2.0 * (o.y - top.y) / size.y;
        assert!((frac - 0.8).abs() < 0.02, "OD spans {frac} of the height");
    }
}
