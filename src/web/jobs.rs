//! Long jobs in Web Workers, the page's side: [`WorkerJob`] starts `worker.js` (a module worker
//! that loads this same wasm module), posts it a job as JSON text and collects its progress
//! messages (`{progress, total}`) and its end (`{result}`: JSON text, or `{error}`). What the
//! text means, and the worker's side (`worker_run`), is `app::background`'s and `app::platform`'s.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use wasm_bindgen::prelude::*;

/// The worker script, next to the page.
pub const WORKER_URL: &str = "./worker.js";

type Slot = Rc<RefCell<Option<Result<String, String>>>>;

/// A job running in a Web Worker.
pub struct WorkerJob {
    worker: web_sys::Worker,
    slot: Slot,
    _onmessage: Closure<dyn FnMut(web_sys::MessageEvent)>,
    _onerror: Closure<dyn FnMut(web_sys::Event)>,
}

impl WorkerJob {
    /// Starts a worker on the job `text`; `done` follows its progress.
    pub fn start(text: &str, done: Arc<AtomicUsize>) -> Result<Self, String> {
        let opts = web_sys::WorkerOptions::new();
        opts.set_type(web_sys::WorkerType::Module);
        let worker = web_sys::Worker::new_with_options(WORKER_URL, &opts)
            .map_err(|e| format!("cannot start a Web Worker: {e:?}"))?;
        let slot: Slot = Rc::new(RefCell::new(None));
        let s2 = Rc::clone(&slot);
        let onmessage =
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |ev: web_sys::MessageEvent| {
                let data = ev.data();
                let get = |k: &str| js_sys::Reflect::get(&data, &JsValue::from_str(k)).ok();
                if let Some(p) = get("progress").and_then(|v| v.as_f64()) {
                    done.store(p as usize, Ordering::Relaxed);
                } else if let Some(r) = get("result").and_then(|v| v.as_string()) {
                    *s2.borrow_mut() = Some(Ok(r));
                } else if let Some(e) = get("error").and_then(|v| v.as_string()) {
                    *s2.borrow_mut() = Some(Err(e));
                }
            });
        let s3 = Rc::clone(&slot);
        let onerror = Closure::<dyn FnMut(web_sys::Event)>::new(move |ev: web_sys::Event| {
            let msg = js_sys::Reflect::get(&ev, &JsValue::from_str("message"))
                .ok()
                .and_then(|m| m.as_string())
                .unwrap_or_else(|| "the worker failed to load".into());
            *s3.borrow_mut() = Some(Err(format!("Web Worker: {msg}")));
        });
        worker.set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
        worker.set_onerror(Some(onerror.as_ref().unchecked_ref()));
        worker
            .post_message(&JsValue::from_str(text))
            .map_err(|e| format!("cannot send the job: {e:?}"))?;
        Ok(Self {
            worker,
            slot,
            _onmessage: onmessage,
            _onerror: onerror,
        })
    }

    /// Whether the worker has posted its end.
    pub fn is_finished(&self) -> bool {
        self.slot.borrow().is_some()
    }

    /// Stops the worker at once.
    pub fn terminate(&mut self) {
        self.worker.terminate();
    }

    /// The worker's result text, or its error.
    pub fn take(self) -> Result<String, String> {
        let r = self.slot.borrow_mut().take();
        self.worker.terminate();
        r.unwrap_or_else(|| Err("the job's worker stopped".into()))
    }
}
