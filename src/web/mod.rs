//! What the browser gives the app in place of a process: its test hook (`window.ballpass`,
//! [`hook`]), its address ([`link`]), files the web way ([`files`]: an open dialog, downloads)
//! and Web Workers for long jobs ([`jobs`]). The page's entry is `app::start` (wasm32), and
//! everything else — the controller, the panels, the renderer, the physics — is the native
//! app's code.

pub mod files;
pub mod hook;
pub mod jobs;
pub mod link;
pub mod record;

use wasm_bindgen::JsCast;

/// The id of the page's canvas (`web/index.html`).
pub const CANVAS_ID: &str = "ballpass-canvas";

/// The page's canvas.
pub(crate) fn canvas() -> Option<web_sys::HtmlCanvasElement> {
    web_sys::window()?
        .document()?
        .get_element_by_id(CANVAS_ID)?
        .dyn_into()
        .ok()
}

/// Creates `canvas`'s WebGL2 context with the attributes the page wants, before wgpu asks for
/// it (a canvas keeps the attributes of its first `getContext`; wgpu's GL backend asks only for
/// `antialias: false`). Opaque (`alpha: false`): Chromium composites an opaque canvas without
/// blending it over the page. No depth or stencil buffer: the 3D view draws into a texture of
/// its own with its own depth buffer, and egui needs neither, so the browser does not clear
/// (and keep) a 1280×720 depth-stencil buffer every frame.
pub(crate) fn prepare_webgl2_context(canvas: &web_sys::HtmlCanvasElement) {
    let options = js_sys::Object::new();
    for (key, value) in [
        ("antialias", wasm_bindgen::JsValue::FALSE),
        ("alpha", wasm_bindgen::JsValue::FALSE),
        ("depth", wasm_bindgen::JsValue::TRUE),
        ("stencil", wasm_bindgen::JsValue::FALSE),
        ("preserveDrawingBuffer", wasm_bindgen::JsValue::TRUE),
        ("powerPreference", "high-performance".into()),
    ] {
        let _ = js_sys::Reflect::set(&options, &key.into(), &value);
    }
    // A failure here leaves the context to wgpu, which reports it.
    let _ = canvas.get_context_with_context_options("webgl2", &options);
}
