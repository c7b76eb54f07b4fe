//! Files the web way: downloads (a Blob behind an `<a download>`) and an open dialog (a file
//! `<input>`); the bytes read arrive later, through [`take_opened`], tagged with what they were
//! opened for.

use std::cell::RefCell;

use wasm_bindgen::prelude::*;

/// What a file was opened for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// A scenario (TOML text).
    Scenario,
    /// A measured record (MAT, WAV or CSV).
    Record,
}

/// A file read: what for, its name, and its bytes or why they could not be read.
pub type Opened = (Purpose, String, Result<Vec<u8>, String>);

thread_local! {
    static OPENED: RefCell<Vec<Opened>> = const { RefCell::new(Vec::new()) };
}

/// Offers `bytes` as a download named `name` of type `mime`.
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    let fail = |e: JsValue| format!("download of {name} failed: {e:?}");
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts).map_err(fail)?;
    download_blob(name, &blob)
}

/// Offers `blob` as a download named `name`.
pub fn download_blob(name: &str, blob: &web_sys::Blob) -> Result<(), String> {
    let fail = |e: JsValue| format!("download of {name} failed: {e:?}");
    let url = web_sys::Url::create_object_url_with_blob(blob).map_err(fail)?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(fail)?
        .dyn_into()
        .map_err(|_| "not an anchor".to_string())?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

/// Opens the browser's file dialog for `accept` (e.g. ".toml"); the chosen file arrives
/// through [`take_opened`] tagged `purpose`.
pub fn open_dialog(accept: &str, purpose: Purpose) -> Result<(), String> {
    let fail = |e: JsValue| format!("cannot open a file dialog: {e:?}");
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let input: web_sys::HtmlInputElement = document
        .create_element("input")
        .map_err(fail)?
        .dyn_into()
        .map_err(|_| "not an input".to_string())?;
    input.set_type("file");
    input.set_accept(accept);
    let i2 = input.clone();
    let onchange = Closure::<dyn FnMut()>::new(move || {
        let Some(file) = i2.files().and_then(|f| f.get(0)) else {
            return;
        };
        let name = file.name();
        let promise = file.array_buffer();
        wasm_bindgen_futures::spawn_local(async move {
            let r = wasm_bindgen_futures::JsFuture::from(promise)
                .await
                .map(|b| js_sys::Uint8Array::new(&b).to_vec())
                .map_err(|e| format!("{name}: cannot be read: {e:?}"));
            OPENED.with(|o| o.borrow_mut().push((purpose, name, r)));
        });
    });
    input.set_onchange(Some(onchange.as_ref().unchecked_ref()));
    // The input (and its handler) live as long as the page: one per dialog opened.
    onchange.forget();
    input.click();
    Ok(())
}

/// Files read since the last call.
pub fn take_opened() -> Vec<Opened> {
    OPENED.with(|o| std::mem::take(&mut *o.borrow_mut()))
}

/// Offers the page's canvas, as drawn this frame, as a PNG download named `name`.
pub fn download_canvas(name: &str) -> Result<(), String> {
    let canvas = super::canvas().ok_or("the page has no canvas")?;
    let name = name.to_string();
    let cb = Closure::once_into_js(move |blob: Option<web_sys::Blob>| {
        if let Some(b) = blob {
            let _ = download_blob(&name, &b);
        }
    });
    canvas
        .to_blob(cb.unchecked_ref())
        .map_err(|e| format!("{e:?}"))
}
