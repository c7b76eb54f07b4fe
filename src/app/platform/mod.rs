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

/// The settings saved in `text` (from `origin`: the file, or localStorage), or why they are
/// not used: text that is not the settings' JSON (the parser's line and column). Keys missing
/// from an older save take their defaults; a saved scenario is kept as it was, valid or not
/// (the app validates it as any edit and shows what is wrong).
pub fn parse_state(text: &str, origin: &str) -> Result<crate::ui::UiState, String> {
    serde_json::from_str(text).map_err(|e| {
        format!("{origin}: not ballpass's settings ({e}); the default settings are used")
    })
}

#[cfg(test)]
mod tests {
    use super::parse_state;
    use crate::ui::UiState;

    /// Saved settings come back as they were; an older save missing keys takes the defaults;
    /// a corrupt save is refused with where and why, not dropped in silence.
    #[test]
    fn saved_settings_come_back_or_say_why_not() {
        let mut s = UiState::default();
        s.scenario.operation.shaft_speed_rpm = 2345.0;
        s.scenario.shaft.mass_kg = 0.7;
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(parse_state(&text, "state.json").unwrap(), s);
        assert_eq!(parse_state("{}", "state.json").unwrap(), UiState::default());
        let e = parse_state(
            &text[..text.len() / 2],
            "/home/u/.config/ballpass/state.json",
        )
        .unwrap_err();
        assert!(
            e.contains("/home/u/.config/ballpass/state.json") && e.contains("line 1"),
            "{e}"
        );
        let e = parse_state("{\"scenario\": 3}", "state.json").unwrap_err();
        assert!(
            e.contains("state.json") && e.contains("default settings"),
            "{e}"
        );
    }
}
