//! What differs between the native app and the browser edition, chosen in this one place (as
//! eframe chooses `native` or `web`): writing and reading files (a file, or a download and a
//! file dialog), the link, clip recording, where a background job runs (a thread, or a Web
//! Worker), where the settings are kept (a file, or localStorage), the sound card (cpal, or
//! Web Audio), the frame's target (the surface, or the page's WebGL canvas) and who paces
//! frames. Both sides offer the same functions with the same signatures; the controller, the
//! background jobs and the surface call them and carry no `cfg(target_arch)` of their own. The
//! window's two sides (`window/native.rs`, `window/web.rs`: opening the window or the canvas's
//! device, the page's hook, screenshots, quitting, the loop's pace) are the other place the
//! two differ.

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(not(target_arch = "wasm32"))]
pub use native::*;

#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
pub use web::*;

#[cfg(not(target_arch = "wasm32"))]
pub mod listen;
#[cfg(target_arch = "wasm32")]
#[path = "listen_web.rs"]
pub mod listen;

/// The localStorage key of the browser build's settings.
pub const STORAGE_KEY: &str = "ballpass.state";
