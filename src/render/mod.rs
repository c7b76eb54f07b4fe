//! The 3D view (wgpu, glam): meshes, camera, shaders, and one render function that draws a plain
//! [`scene::SceneSnapshot`] into any texture view. Knows nothing of the physics or of the UI; the
//! egui bridge ([`bridge`]) is the only place where the two meet.

pub mod bridge;
pub mod camera;
pub mod gpu;
pub mod mesh;
pub mod readback;
pub mod renderer;
pub mod scene;

pub use camera::{Camera, View};
pub use gpu::{Gpu, RenderError};
pub use renderer::SceneRenderer;
pub use scene::SceneSnapshot;
