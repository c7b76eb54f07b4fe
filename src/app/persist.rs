//! The last session's settings: `$XDG_CONFIG_HOME/ballpass/state.json`, else
//! `$HOME/.config/ballpass/state.json`, written completely or not at all.

use std::path::PathBuf;

use crate::ui::UiState;

/// Where the settings are kept.
pub fn state_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("ballpass").join("state.json"))
}

/// The saved state, if there is a readable one.
pub fn load_state() -> Option<UiState> {
    let text = std::fs::read_to_string(state_path()?).ok()?;
    serde_json::from_str(&text).ok()
}

/// Saves the state; failures are reported on stderr, not fatal.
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
