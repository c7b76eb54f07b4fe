//! The page's address: its parameters ([`crate::ui::link`]) and the link that sets the
//! running state up.

pub use crate::ui::link::LinkParams;

/// The parameters of the page's URL.
pub fn from_location() -> LinkParams {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    crate::ui::link::parse_query(&search)
}

/// The page's address with `query` (`?…`).
pub fn state_url(query: &str) -> String {
    let base = web_sys::window()
        .and_then(|w| {
            let l = w.location();
            Some(format!("{}{}", l.origin().ok()?, l.pathname().ok()?))
        })
        .unwrap_or_default();
    format!("{base}{query}")
}

/// Shows `query` in the address bar (no reload) and writes the whole link to the clipboard;
/// returns the link.
pub fn copy_link(query: &str) -> String {
    let url = state_url(query);
    if let Some(w) = web_sys::window() {
        if let Ok(h) = w.history() {
            let _ = h.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(query));
        }
        let _ = w.navigator().clipboard().write_text(&url);
    }
    url
}
