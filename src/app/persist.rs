//! The last session's settings: `$XDG_CONFIG_HOME/ballpass/state.json`, else
//! `$HOME/.config/ballpass/state.json`, written completely or not at all; in the browser the
//! page's localStorage, key [`STORAGE_KEY`].

#[cfg(not(target_arch = "wasm32"))]
use std::path::PathBuf;

use crate::ui::UiState;

/// The localStorage key of the browser build's settings.
pub const STORAGE_KEY: &str = "ballpass.state";

#[cfg(target_arch = "wasm32")]
fn storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

/// The saved state, if there is a readable one.
#[cfg(target_arch = "wasm32")]
pub fn load_state() -> Option<UiState> {
    let text = storage()?.get_item(STORAGE_KEY).ok()??;
    serde_json::from_str(&text).ok()
}

/// Saves the state; failures (storage full or disabled) are reported on the console.
#[cfg(target_arch = "wasm32")]
pub fn save_state(state: &UiState) {
    let Some(s) = storage() else { return };
    match serde_json::to_string(state) {
        Ok(text) => {
            if s.set_item(STORAGE_KEY, &text).is_err() {
                web_sys::console::warn_1(&"ballpass: settings not saved (localStorage)".into());
            }
        }
        Err(e) => web_sys::console::warn_1(&format!("ballpass: settings not saved: {e}").into()),
    }
}

/// Where the settings are kept.
#[cfg(not(target_arch = "wasm32"))]
pub fn state_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("ballpass").join("state.json"))
}

/// The saved state, if there is a readable one.
#[cfg(not(target_arch = "wasm32"))]
pub fn load_state() -> Option<UiState> {
    let text = std::fs::read_to_string(state_path()?).ok()?;
    serde_json::from_str(&text).ok()
}

/// Saves the state; failures are reported on stderr, not fatal.
#[cfg(not(target_arch = "wasm32"))]
pub fn save_state(state: &UiState) {
    let Some(path) = state_path() else { return };
    if let Some(dir) = path.parent()
        && std::fs::create_dir_all(dir).is_err()
    {
        return;
    }
    match serde_json::to_vec_pretty(state) {
        Ok(bytes) => {
            if let Err(e) = crate::export::write_atomic(&path, &bytes) {
                eprintln!("warning: settings not saved: {e}");
            }
        }
        Err(e) => eprintln!("warning: settings not saved: {e}"),
    }
}
